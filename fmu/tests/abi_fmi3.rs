//! The FMI 3.0 functions have exactly the C types `fmi-sys` generates from the standard's
//! headers (`fmi3FunctionTypes.h`): each generic function coerces to `fmi-sys`'s
//! `fmi3…TYPE`, which only compiles if every argument and result type is identical.
mod common;

use common::Osc;
use fmi_sys::fmi3 as sys;
use fmu::fmi3;
use std::mem::size_of;

#[test]
fn generic_functions_have_the_standard_signatures() {
    let _: sys::fmi3GetVersionTYPE = Some(fmi3::fmi3GetVersion);
    let _: sys::fmi3SetUInt8TYPE = Some(fmi3::fmi3SetUInt8::<Osc>);
    let _: sys::fmi3SetUInt64TYPE = Some(fmi3::fmi3SetUInt64::<Osc>);
    let _: sys::fmi3SetUInt32TYPE = Some(fmi3::fmi3SetUInt32::<Osc>);
    let _: sys::fmi3SetUInt16TYPE = Some(fmi3::fmi3SetUInt16::<Osc>);
    let _: sys::fmi3SetInt8TYPE = Some(fmi3::fmi3SetInt8::<Osc>);
    let _: sys::fmi3SetInt64TYPE = Some(fmi3::fmi3SetInt64::<Osc>);
    let _: sys::fmi3SetInt32TYPE = Some(fmi3::fmi3SetInt32::<Osc>);
    let _: sys::fmi3SetInt16TYPE = Some(fmi3::fmi3SetInt16::<Osc>);
    let _: sys::fmi3SetFloat64TYPE = Some(fmi3::fmi3SetFloat64::<Osc>);
    let _: sys::fmi3SetFloat32TYPE = Some(fmi3::fmi3SetFloat32::<Osc>);
    let _: sys::fmi3GetUInt8TYPE = Some(fmi3::fmi3GetUInt8::<Osc>);
    let _: sys::fmi3GetUInt64TYPE = Some(fmi3::fmi3GetUInt64::<Osc>);
    let _: sys::fmi3GetUInt32TYPE = Some(fmi3::fmi3GetUInt32::<Osc>);
    let _: sys::fmi3GetUInt16TYPE = Some(fmi3::fmi3GetUInt16::<Osc>);
    let _: sys::fmi3GetInt8TYPE = Some(fmi3::fmi3GetInt8::<Osc>);
    let _: sys::fmi3GetInt64TYPE = Some(fmi3::fmi3GetInt64::<Osc>);
    let _: sys::fmi3GetInt32TYPE = Some(fmi3::fmi3GetInt32::<Osc>);
    let _: sys::fmi3GetInt16TYPE = Some(fmi3::fmi3GetInt16::<Osc>);
    let _: sys::fmi3GetFloat64TYPE = Some(fmi3::fmi3GetFloat64::<Osc>);
    let _: sys::fmi3GetFloat32TYPE = Some(fmi3::fmi3GetFloat32::<Osc>);
    let _: sys::fmi3ActivateModelPartitionTYPE = Some(fmi3::fmi3ActivateModelPartition::<Osc>);
    let _: sys::fmi3CompletedIntegratorStepTYPE = Some(fmi3::fmi3CompletedIntegratorStep::<Osc>);
    let _: sys::fmi3DeserializeFMUStateTYPE = Some(fmi3::fmi3DeserializeFMUState::<Osc>);
    let _: sys::fmi3DoStepTYPE = Some(fmi3::fmi3DoStep::<Osc>);
    let _: sys::fmi3EnterConfigurationModeTYPE = Some(fmi3::fmi3EnterConfigurationMode::<Osc>);
    let _: sys::fmi3EnterContinuousTimeModeTYPE = Some(fmi3::fmi3EnterContinuousTimeMode::<Osc>);
    let _: sys::fmi3EnterEventModeTYPE = Some(fmi3::fmi3EnterEventMode::<Osc>);
    let _: sys::fmi3EnterInitializationModeTYPE = Some(fmi3::fmi3EnterInitializationMode::<Osc>);
    let _: sys::fmi3EnterStepModeTYPE = Some(fmi3::fmi3EnterStepMode::<Osc>);
    let _: sys::fmi3EvaluateDiscreteStatesTYPE = Some(fmi3::fmi3EvaluateDiscreteStates::<Osc>);
    let _: sys::fmi3ExitConfigurationModeTYPE = Some(fmi3::fmi3ExitConfigurationMode::<Osc>);
    let _: sys::fmi3ExitInitializationModeTYPE = Some(fmi3::fmi3ExitInitializationMode::<Osc>);
    let _: sys::fmi3FreeFMUStateTYPE = Some(fmi3::fmi3FreeFMUState::<Osc>);
    let _: sys::fmi3FreeInstanceTYPE = Some(fmi3::fmi3FreeInstance::<Osc>);
    let _: sys::fmi3GetAdjointDerivativeTYPE = Some(fmi3::fmi3GetAdjointDerivative::<Osc>);
    let _: sys::fmi3GetBinaryTYPE = Some(fmi3::fmi3GetBinary::<Osc>);
    let _: sys::fmi3GetBooleanTYPE = Some(fmi3::fmi3GetBoolean::<Osc>);
    let _: sys::fmi3GetClockTYPE = Some(fmi3::fmi3GetClock::<Osc>);
    let _: sys::fmi3GetContinuousStateDerivativesTYPE =
        Some(fmi3::fmi3GetContinuousStateDerivatives::<Osc>);
    let _: sys::fmi3GetContinuousStatesTYPE = Some(fmi3::fmi3GetContinuousStates::<Osc>);
    let _: sys::fmi3GetDirectionalDerivativeTYPE = Some(fmi3::fmi3GetDirectionalDerivative::<Osc>);
    let _: sys::fmi3GetEventIndicatorsTYPE = Some(fmi3::fmi3GetEventIndicators::<Osc>);
    let _: sys::fmi3GetFMUStateTYPE = Some(fmi3::fmi3GetFMUState::<Osc>);
    let _: sys::fmi3GetIntervalDecimalTYPE = Some(fmi3::fmi3GetIntervalDecimal::<Osc>);
    let _: sys::fmi3GetIntervalFractionTYPE = Some(fmi3::fmi3GetIntervalFraction::<Osc>);
    let _: sys::fmi3GetNominalsOfContinuousStatesTYPE =
        Some(fmi3::fmi3GetNominalsOfContinuousStates::<Osc>);
    let _: sys::fmi3GetNumberOfContinuousStatesTYPE =
        Some(fmi3::fmi3GetNumberOfContinuousStates::<Osc>);
    let _: sys::fmi3GetNumberOfEventIndicatorsTYPE =
        Some(fmi3::fmi3GetNumberOfEventIndicators::<Osc>);
    let _: sys::fmi3GetNumberOfVariableDependenciesTYPE =
        Some(fmi3::fmi3GetNumberOfVariableDependencies::<Osc>);
    let _: sys::fmi3GetOutputDerivativesTYPE = Some(fmi3::fmi3GetOutputDerivatives::<Osc>);
    let _: sys::fmi3GetShiftDecimalTYPE = Some(fmi3::fmi3GetShiftDecimal::<Osc>);
    let _: sys::fmi3GetShiftFractionTYPE = Some(fmi3::fmi3GetShiftFraction::<Osc>);
    let _: sys::fmi3GetStringTYPE = Some(fmi3::fmi3GetString::<Osc>);
    let _: sys::fmi3GetVariableDependenciesTYPE = Some(fmi3::fmi3GetVariableDependencies::<Osc>);
    let _: sys::fmi3InstantiateCoSimulationTYPE = Some(fmi3::fmi3InstantiateCoSimulation::<Osc>);
    let _: sys::fmi3InstantiateModelExchangeTYPE = Some(fmi3::fmi3InstantiateModelExchange::<Osc>);
    let _: sys::fmi3InstantiateScheduledExecutionTYPE =
        Some(fmi3::fmi3InstantiateScheduledExecution::<Osc>);
    let _: sys::fmi3ResetTYPE = Some(fmi3::fmi3Reset::<Osc>);
    let _: sys::fmi3SerializeFMUStateTYPE = Some(fmi3::fmi3SerializeFMUState::<Osc>);
    let _: sys::fmi3SerializedFMUStateSizeTYPE = Some(fmi3::fmi3SerializedFMUStateSize::<Osc>);
    let _: sys::fmi3SetBinaryTYPE = Some(fmi3::fmi3SetBinary::<Osc>);
    let _: sys::fmi3SetBooleanTYPE = Some(fmi3::fmi3SetBoolean::<Osc>);
    let _: sys::fmi3SetClockTYPE = Some(fmi3::fmi3SetClock::<Osc>);
    let _: sys::fmi3SetContinuousStatesTYPE = Some(fmi3::fmi3SetContinuousStates::<Osc>);
    let _: sys::fmi3SetDebugLoggingTYPE = Some(fmi3::fmi3SetDebugLogging::<Osc>);
    let _: sys::fmi3SetFMUStateTYPE = Some(fmi3::fmi3SetFMUState::<Osc>);
    let _: sys::fmi3SetIntervalDecimalTYPE = Some(fmi3::fmi3SetIntervalDecimal::<Osc>);
    let _: sys::fmi3SetIntervalFractionTYPE = Some(fmi3::fmi3SetIntervalFraction::<Osc>);
    let _: sys::fmi3SetShiftDecimalTYPE = Some(fmi3::fmi3SetShiftDecimal::<Osc>);
    let _: sys::fmi3SetShiftFractionTYPE = Some(fmi3::fmi3SetShiftFraction::<Osc>);
    let _: sys::fmi3SetStringTYPE = Some(fmi3::fmi3SetString::<Osc>);
    let _: sys::fmi3SetTimeTYPE = Some(fmi3::fmi3SetTime::<Osc>);
    let _: sys::fmi3TerminateTYPE = Some(fmi3::fmi3Terminate::<Osc>);
    let _: sys::fmi3UpdateDiscreteStatesTYPE = Some(fmi3::fmi3UpdateDiscreteStates::<Osc>);
}

/// The C scalar types are the headers' (`fmi3Boolean` is C's `bool`).
#[test]
fn scalar_types_match_the_standard() {
    assert_eq!(
        size_of::<fmi3::c::fmi3Boolean>(),
        size_of::<sys::fmi3Boolean>()
    );
    assert_eq!(
        size_of::<fmi3::c::fmi3Status>(),
        size_of::<sys::fmi3Status>()
    );
    assert_eq!(fmi3::c::fmi3Status_fmi3Fatal, sys::fmi3Status_fmi3Fatal);
    assert_eq!(
        fmi3::c::fmi3DependencyKind_fmi3Dependent,
        sys::fmi3DependencyKind_fmi3Dependent
    );
}
