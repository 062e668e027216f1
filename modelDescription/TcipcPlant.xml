<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated from the model's variables! declaration by the fmu-packager write command; edit the declaration, not this file. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="TcipcPlant"
  guid="{d5e80118-5bb5-83cb-b8eb-7328aa46a5a4}"
  description="Two connected inverted pendulums on carts (eq. 1), integrated by an adaptive embedded Runge-Kutta pair inside each communication step"
  author="tcipc contributors"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="fmu (the FMI 2.0 layer of this workspace)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <ModelExchange
    modelIdentifier="TcipcPlant"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>
  <CoSimulation
    modelIdentifier="TcipcPlant"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true"
    maxOutputDerivativeOrder="1"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error (always reported)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (always reported)"/>
    <Category name="logEvents" description="State-machine transitions: initialization, steps, termination, reset, FMU states"/>
    <Category name="logAll" description="A trace of every FMI function call; enabling it enables every category"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="U1" valueReference="0" description="Control torque on pendulum 1" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="U2" valueReference="1" description="Control torque on pendulum 2" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="d1" valueReference="2" description="Disturbance acceleration added to ddtheta1 (not in the paper)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="d2" valueReference="3" description="Disturbance acceleration added to ddtheta2 (not in the paper)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="theta1" valueReference="4" description="Angle of pendulum 1 (state x11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="dtheta1" valueReference="5" description="Angular velocity of pendulum 1 (state x12)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="theta2" valueReference="6" description="Angle of pendulum 2 (state x21)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="dtheta2" valueReference="7" description="Angular velocity of pendulum 2 (state x22)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="xi" valueReference="8" description="Prescribed signal xi = sin(omega t)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="xt1" valueReference="9" description="Prescribed position of cart 1, xt1 = sin(omega1 t)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="xt2" valueReference="10" description="Prescribed position of cart 2, xt2 = sin(omega2 t) + F" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="der_theta1" valueReference="11" description="der(theta1) = dtheta1" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="5"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="der_dtheta1" valueReference="12" description="der(dtheta1): eq. (1), first line" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="6"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="der_theta2" valueReference="13" description="der(theta2) = dtheta2" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="7"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="der_dtheta2" valueReference="14" description="der(dtheta2): eq. (1), second line" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="8"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="g" valueReference="15" description="Gravitational acceleration g" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" start="9.8"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="M" valueReference="16" description="Cart mass M" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="10"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="m" valueReference="17" description="Pendulum mass m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="10"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="l" valueReference="18" description="Pendulum length l" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="1"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="k" valueReference="19" description="Spring constant k of the coupling" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" start="1"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="omega" valueReference="20" description="Frequency omega of xi = sin(omega t)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="5"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="omega1" valueReference="21" description="Frequency omega1 of cart 1, xt1 = sin(omega1 t)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="2"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="omega2" valueReference="22" description="Frequency omega2 of cart 2, xt2 = sin(omega2 t) + F" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="2"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="F" valueReference="23" description="Offset F of cart 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="c" valueReference="24" description="c = 1 - M/(m + M) (eq. 1)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="theta1_0" valueReference="25" description="Initial theta1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.3"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="dtheta1_0" valueReference="26" description="Initial dtheta1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="-0.3"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="theta2_0" valueReference="27" description="Initial theta2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="-0.5"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="dtheta2_0" valueReference="28" description="Initial dtheta2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.5"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="rtol" valueReference="29" description="Relative tolerance of the integrator&apos;s local error per step" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="1e-14" max="0.1" start="1e-10"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="atol" valueReference="30" description="Absolute tolerance of the integrator&apos;s local error per step (rad, rad/s)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="1e-16" max="1" start="1e-12"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="12" dependencies="6"/>
      <Unknown index="13" dependencies="1 3 5 6 7"/>
      <Unknown index="14" dependencies="8"/>
      <Unknown index="15" dependencies="2 4 5 7 8"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="5" dependencies="26"/>
      <Unknown index="6" dependencies="27"/>
      <Unknown index="7" dependencies="28"/>
      <Unknown index="8" dependencies="29"/>
      <Unknown index="9" dependencies="21"/>
      <Unknown index="10" dependencies="22"/>
      <Unknown index="11" dependencies="23 24"/>
      <Unknown index="12" dependencies="27"/>
      <Unknown index="13" dependencies="1 3 16 17 18 19 20 21 22 23 24 26 27 28"/>
      <Unknown index="14" dependencies="29"/>
      <Unknown index="15" dependencies="2 4 16 17 18 19 20 21 22 23 24 26 28 29"/>
      <Unknown index="25" dependencies="17 18"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
