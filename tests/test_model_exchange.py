"""The plant FMU as Model Exchange, FMI 2.0 (dist/TcipcPlant.fmu) and FMI 3.0
(dist/fmi3/TcipcPlant.fmu), each the same archive and library as its co-simulation: the model
descriptions, fmpy's CVode through it against the co-simulation interface and FMI 3.0 against
FMI 2.0, the Jacobian against central differences of the derivatives, a BDF integration that
uses it, the closed loop with the master integrating the plant (tcipc.fmi.model_exchange) against
the co-simulation closed loop in both versions, and the controller's refusal to be Model
Exchange in both versions."""

from __future__ import annotations

import ctypes
import subprocess
import zipfile
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest
from conftest import DIST
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model
from fmpy.validation import validate_fmu

from tcipc.fmi import Slave, log_callbacks
from tcipc.fmi.model_exchange import IntegratedPlant
from tcipc.sim.master import run_scenario
from tcipc.sim.scenario import Scenario

STATES = ["theta1", "dtheta1", "theta2", "dtheta2"]
DERIVATIVES = ["der_theta1", "der_dtheta1", "der_theta2", "der_dtheta2"]
INPUTS = ["U1", "U2", "d1", "d2"]
# A constant input, so that the open-loop run is not the free fall alone.
START = {"U1": 3.0, "U2": -2.0, "d1": 0.1, "d2": -0.05}
FMI3_PLANT = DIST / "fmi3" / "TcipcPlant.fmu"
FMI3_CONTROLLER = DIST / "fmi3" / "FtsmcController.fmu"


def test_the_plant_declares_both_interfaces_and_the_controller_one(plant_fmu, controller_fmu):
    md = read_model_description(plant_fmu)
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier == "TcipcPlant"
    assert md.modelExchange.providesDirectionalDerivative
    assert md.numberOfEventIndicators == 0
    assert [d.variable.name for d in md.derivatives] == DERIVATIVES
    assert [d.variable.derivative.name for d in md.derivatives] == STATES
    assert validate_fmu(str(plant_fmu)) == []
    cmd = read_model_description(controller_fmu)
    assert cmd.modelExchange is None


def test_the_fmi3_plant_declares_model_exchange_as_fmi2_does(plant_fmu):
    md2, md3 = read_model_description(plant_fmu), read_model_description(FMI3_PLANT)
    me = md3.modelExchange
    assert me is not None and md3.coSimulation is not None
    assert me.modelIdentifier == md3.coSimulation.modelIdentifier == "TcipcPlant"
    assert not me.needsCompletedIntegratorStep and not me.providesEvaluateDiscreteStates
    # fmpy reads no more of the element: its capability flags from the XML.
    with zipfile.ZipFile(FMI3_PLANT) as z:
        flags = ElementTree.fromstring(z.read("modelDescription.xml")).find("ModelExchange").attrib
    for name in ("providesDirectionalDerivatives", "providesAdjointDerivatives", "canGetAndSetFMUState",
                 "canSerializeFMUState"):
        assert flags[name] == "true", name
    assert md3.numberOfContinuousStates == 4 and md3.numberOfEventIndicators == 0
    assert [d.variable.name for d in md3.derivatives] == [d.variable.name for d in md2.derivatives]
    assert [d.variable.derivative.name for d in md3.derivatives] == STATES
    assert [[k.name for k in d.dependencies] for d in md3.derivatives] == \
        [[k.name for k in d.dependencies] for d in md2.derivatives]
    assert validate_fmu(str(FMI3_PLANT)) == []
    assert read_model_description(FMI3_CONTROLLER).modelExchange is None


def test_the_controller_refuses_model_exchange_with_a_message(controller_fmu):
    for path in (controller_fmu, FMI3_CONTROLLER):
        with pytest.raises(ValueError, match="not an FMI 2.0 or 3.0 Model Exchange FMU"):
            IntegratedPlant(path)
    # And through the C function, past the model description.
    md = read_model_description(controller_fmu)
    messages: list[str] = []
    callbacks = log_callbacks(lambda status, category, message: messages.append(message))
    fmu = FMU2Model(guid=md.guid, unzipDirectory=extract(controller_fmu),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="c")
    with pytest.raises(Exception):
        fmu.instantiate(callbacks=callbacks)
    assert any("expected fmuType fmi2CoSimulation (1) but was 0 (fmi2ModelExchange: this FMU "
               "supports co-simulation only)" in m for m in messages), messages
    # FMI 3.0: fmi3InstantiateModelExchange returns NULL after saying why.
    md = read_model_description(FMI3_CONTROLLER)
    messages.clear()
    fmu = FMU3Model(guid=md.guid, unzipDirectory=extract(FMI3_CONTROLLER),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="c")
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate(logMessage=lambda env, status, category, message: messages.append(message.decode()))
    assert any("fmi3InstantiateModelExchange: this FMI 3.0 FMU offers Co-Simulation only" in m
               for m in messages), messages


def test_cvode_through_model_exchange_agrees_with_co_simulation(plant_fmu):
    # Open loop the pendulums fall (past 1.5 rad by t = 0.5 s, a thousand by t = 2 s): 0.5 s.
    common = dict(start_values=START, stop_time=0.5, output_interval=1e-3, output=STATES)
    me = simulate_fmu(plant_fmu, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10,
                      **common)
    cs = simulate_fmu(plant_fmu, fmi_type="CoSimulation", **common)
    assert len(me) == len(cs) == 501
    np.testing.assert_allclose(me["time"], cs["time"], atol=1e-12)
    for name in STATES:
        # CVode at rtol 1e-10 against the plant's own RK pair at 1e-10/1e-12.
        np.testing.assert_allclose(me[name], cs[name], rtol=0, atol=1e-6, err_msg=name)
    assert np.max(np.abs(cs["theta1"] - 0.3)) > 0.5, "the run moves"


@pytest.fixture(params=[2, 3], ids=["fmi2", "fmi3"])
def model(plant_fmu, request):
    """The plant through IntegratedPlant, in continuous-time mode, of either FMI version."""
    plant = IntegratedPlant(plant_fmu if request.param == 2 else FMI3_PLANT, "me")
    plant.setup_experiment(0.0, None)
    plant.enter_initialization_mode()
    plant.exit_initialization_mode()
    yield plant
    plant.close()


def test_the_jacobian_matches_central_differences_of_get_derivatives(model):
    fmu, vr = model.fmu, {v.name: v.valueReference for v in model.md.modelVariables}
    set_real = fmu.setFloat64 if model.fmi3 else fmu.setReal
    rng = np.random.default_rng(7)
    knowns = STATES + INPUTS
    for _ in range(20):
        t = rng.uniform(0.0, 20.0)
        x = rng.uniform(-2.0, 2.0, 4)
        u = rng.uniform(-20.0, 20.0, 4)
        set_real([vr[n] for n in INPUTS], list(u))

        def f(x_, u_):
            set_real([vr[n] for n in INPUTS], list(u_))
            return model.derivatives(t, x_)

        model.derivatives(t, x)  # time and states of the Jacobian
        exact = np.array([fmu.getDirectionalDerivative([vr[d] for d in DERIVATIVES], [vr[k]], [1.0])
                          for k in knowns]).T
        for j, k in enumerate(knowns):
            z = np.concatenate([x, u])
            step = 1e-6 * (1.0 + abs(z[j]))
            up, down = z.copy(), z.copy()
            up[j] += step
            down[j] -= step
            central = (f(up[:4], up[4:]) - f(down[:4], down[4:])) / (2 * step)
            np.testing.assert_allclose(exact[:, j], central, rtol=1e-6, atol=1e-6,
                                       err_msg=f"d der / d {k} at t = {t}")
        set_real([vr[n] for n in INPUTS], list(u))
        np.testing.assert_array_equal(model.jacobian(t, x), exact[:, :4])


def test_bdf_with_the_fmus_jacobian_agrees_with_co_simulation(plant_fmu):
    from scipy.integrate import solve_ivp

    plant = IntegratedPlant(plant_fmu, "bdf", method="BDF")
    try:
        plant.setup_experiment(0.0, None)
        for name, value in START.items():
            plant.set_value(name, value)
        plant.enter_initialization_mode()
        plant.exit_initialization_mode()
        x0 = np.array(plant.get_real(STATES))
        sol = solve_ivp(plant.derivatives, (0.0, 0.5), x0, method="BDF", jac=plant.jacobian,
                        rtol=1e-10, atol=1e-12, t_eval=[0.5])
        assert sol.success and sol.njev > 0, "BDF used the Jacobian"
    finally:
        plant.close()
    cs = simulate_fmu(plant_fmu, start_values=START, stop_time=0.5, output_interval=1e-2, output=STATES)
    np.testing.assert_allclose(sol.y[:, -1], [cs[n][-1] for n in STATES], rtol=0, atol=1e-6)


@pytest.fixture(scope="module")
def paper_cs(plant_fmu, controller_fmu):
    with Slave(plant_fmu, "plant") as plant, Slave(controller_fmu, "controller") as ctrl:
        return run_scenario(plant, ctrl, Scenario())


@pytest.fixture(scope="module")
def paper_me(plant_fmu, controller_fmu):
    """The paper's scenario with the master integrating the plant, through each FMI version."""
    runs = {}
    for version, path in ((2, plant_fmu), (3, FMI3_PLANT)):
        with IntegratedPlant(path, "plant") as plant, Slave(controller_fmu, "controller") as ctrl:
            runs[version] = run_scenario(plant, ctrl, Scenario())
    return runs


@pytest.mark.parametrize("version", [2, 3])
def test_the_closed_loop_with_the_master_integrating_the_plant_reproduces_co_simulation(
        version, paper_me, paper_cs):
    me = paper_me[version]
    assert me.ok and paper_cs.ok, (me.message, paper_cs.message)
    assert me.n_done == paper_cs.n_done == 10_000
    for name in STATES[0::2]:
        assert np.max(np.abs(me[name] - paper_cs[name])) <= 1e-6, name
    assert abs(paper_cs["theta1"][-1]) < 1e-3, "the loop settles"


def test_the_integrated_fmi3_plant_is_the_fmi2_one_bit_for_bit(paper_me):
    # The same library code computes both versions' derivatives and Jacobians, and solve_ivp
    # makes the same calls in the same order: the trajectories are identical.
    for name in STATES:
        np.testing.assert_array_equal(paper_me[3][name], paper_me[2][name], err_msg=name)


def test_cvode_through_fmi3_model_exchange_agrees_with_fmi2(plant_fmu):
    common = dict(fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10, start_values=START,
                  stop_time=0.5, output_interval=1e-3, output=STATES)
    me2 = simulate_fmu(plant_fmu, **common)
    me3 = simulate_fmu(FMI3_PLANT, **common)
    assert len(me2) == len(me3) == 501
    np.testing.assert_array_equal(me3["time"], me2["time"])
    for name in STATES:
        # The same library code answers both versions' calls, and fmpy's CVode makes the same
        # calls in the same order: bit for bit.
        np.testing.assert_array_equal(me3[name], me2[name], err_msg=name)
    assert np.max(np.abs(me3["theta1"] - 0.3)) > 0.5, "the run moves"


def test_model_exchange_refuses_non_finite_states_through_fmpy(model):
    from fmpy.fmi1 import FMICallException

    x = (ctypes.c_double * 4)(0.0, float("nan"), 0.0, 0.0)
    with pytest.raises(FMICallException):
        model.fmu.setContinuousStates(x, 4)
    states = "continuousStates" if model.fmi3 else "x"  # each version's name of the argument
    assert any(f"expected finite states but {states}[1] ('dtheta1') was NaN" in m for m in model.messages), \
        list(model.messages)



def test_cosim_runs_the_plant_either_way_side_by_side(tmp_path):
    root = Path(__file__).resolve().parents[1]
    runs = {}
    # The FMI version is the plant file's: dist/fmi3/ holds the FMI 3.0 plant.
    for run, interface, plant in (("cs", "cs", []), ("me", "me", []), ("me3", "me", ["--plant", str(FMI3_PLANT)])):
        csv = tmp_path / f"{run}.csv"
        proc = subprocess.run([str(root / "scripts" / "cosim"), "--stop", "0.5", "--plant-interface", interface,
                               *plant, "--out", str(csv)], capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, proc.stderr
        assert f"plant {interface}:" in proc.stdout
        runs[run] = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert runs["cs"].shape == runs["me"].shape == (501, runs["cs"].shape[1])
    # theta1, dtheta1, theta2, dtheta2 follow time; the CSV has 12 significant digits.
    np.testing.assert_allclose(runs["me"][:, 1:5], runs["cs"][:, 1:5], rtol=0, atol=1e-6)
    # Through FMI 3.0 the same library integrated the same way: the same CSV.
    np.testing.assert_array_equal(runs["me3"], runs["me"])
