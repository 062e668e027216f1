"""The plant FMU (dist/TcipcPlant.fmu) through fmpy: it validates and simulates, its trajectory
agrees with scipy on docs/model.md eq. (1) written independently (tcipc.sim.oracle), FMU states
restore exactly, input derivatives are followed, output and directional derivatives are right, and a diverging
state ends the step with fmi2Discard at the last good time.

FMI rule followed throughout: outputs are read only after a doStep, never between setting
inputs and the next doStep (FMI 2.0.5 section 4.2.4)."""

from __future__ import annotations

from math import cos, sin

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2Discard, fmi2LastSuccessfulTime
from fmpy.validation import validate_fmu
from scipy.integrate import solve_ivp

from tcipc.fmi import log_callbacks
from tcipc.sim.oracle import PAPER, rhs

STATES = ["theta1", "dtheta1", "theta2", "dtheta2"]
OUTPUTS = STATES + ["xi", "xt1", "xt2"]
INPUTS = ["U1", "U2", "d1", "d2"]
DERIVATIVES = ["der_theta1", "der_dtheta1", "der_theta2", "der_dtheta2"]
X0 = [0.3, -0.3, -0.5, 0.5]
STEPS = [1e-4, 1e-3, 1e-2, 0.1]
REF_TOL = dict(method="DOP853", rtol=1e-12, atol=1e-12)


# ---- log capture --------------------------------------------------------------------------------
# fmpy's native proxy (which formats the FMU's variadic messages) has one process-global target;
# tcipc.fmi.log.log_callbacks routes each instance's messages to its own receiver, whatever other test
# modules register.

LOG: list[str] = []
CALLBACKS = log_callbacks(lambda status, category, message: LOG.append(message))


@pytest.fixture(scope="module")
def md(plant_fmu):
    return read_model_description(plant_fmu)


@pytest.fixture(scope="module")
def vr(md):
    return {v.name: v.valueReference for v in md.modelVariables}


@pytest.fixture(scope="module")
def unzipped(plant_fmu, tmp_path_factory):
    return extract(plant_fmu, unzipdir=tmp_path_factory.mktemp("plant"))


@pytest.fixture
def slave(md, unzipped):
    """A fresh, initialized instance at t = 0 (paper parameters); freed afterwards."""
    made = []

    def make(start_values=None, logging=False):
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                        modelIdentifier=md.coSimulation.modelIdentifier,
                        instanceName=f"plant{len(made)}")
        fmu.instantiate(callbacks=CALLBACKS, loggingOn=logging)
        made.append(fmu)
        initialize(fmu, md, start_values)
        return fmu

    yield make
    for fmu in made:
        fmu.terminate()
        fmu.freeInstance()


def initialize(fmu, md, start_values=None):
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in (start_values or {}).items():
        fmu.setReal([vr[name]], [value])
    fmu.exitInitializationMode()


# ---- a prescribed piecewise-constant input schedule and its reference -------------------------

SEGMENT = 0.1  # the inputs change every 0.1 s


def _schedule_and_reference():
    """Ten 0.1-s segments over [0, 1] s. U is a sampled PD law with gravity compensation,
    evaluated once per segment on the reference trajectory and then frozen into a table (so the
    unstable pendulums stay O(1) and an absolute 1e-8 is a meaningful bar); d1, d2 nonzero.
    The reference restarts solve_ivp at each input discontinuity."""
    x = np.array(X0)
    table, pieces = [], []
    for n in range(10):
        u = (-5.0 * (44.6 * x[0] + 10.0 * x[1]), -5.0 * (44.6 * x[2] + 10.0 * x[3]),
             0.5 * sin(n + 1.0), -0.3 + 0.1 * n)
        sol = solve_ivp(rhs, (n * SEGMENT, (n + 1) * SEGMENT), x, args=(u,),
                        dense_output=True, **REF_TOL)
        assert sol.success
        table.append(u)
        pieces.append(sol.sol)
        x = sol.y[:, -1]
    return table, pieces


TABLE, PIECES = _schedule_and_reference()


def segment(t):
    return min(int(np.floor(t / SEGMENT + 1e-6)), len(TABLE) - 1)


def reference(t):
    # At a segment boundary both pieces agree (the state is continuous); use the one ending there.
    return PIECES[min(max(int(np.ceil(t / SEGMENT - 1e-6)) - 1, 0), len(PIECES) - 1)](t)


def run_schedule(fmu, vr, h, t0=0.0, t1=1.0, names=STATES):
    """Steps from t0 to t1 with the schedule's inputs; returns the outputs after each step."""
    out = []
    n0, n1 = round(t0 / h), round(t1 / h)
    for n in range(n0, n1):
        t = n * h
        fmu.setReal([vr[v] for v in INPUTS], list(TABLE[segment(t)]))
        fmu.doStep(t, h)
        out.append(fmu.getReal([vr[v] for v in names]))
    return np.array(out)


# ---- the tests -----------------------------------------------------------------------------------

def test_validates(plant_fmu):
    assert validate_fmu(str(plant_fmu)) == []


def test_model_description(md, vr):
    ce = md.coSimulation
    assert ce.modelIdentifier == "TcipcPlant"
    assert ce.canInterpolateInputs and ce.maxOutputDerivativeOrder == 1
    assert ce.providesDirectionalDerivative and ce.canGetAndSetFMUstate
    de = md.defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, 10.0, 1e-3)
    variables = {v.name: v for v in md.modelVariables}
    for name, value in PAPER.items():
        assert float(variables[name].start) == value, name
    for name, value in zip(["theta1_0", "dtheta1_0", "theta2_0", "dtheta2_0"], X0):
        assert float(variables[name].start) == value
    assert variables["c"].causality == "calculatedParameter"
    for v in md.modelVariables:
        assert v.description, v.name
        assert v.unit or v.declaredType, v.name
    # Outputs depend on the states only: no direct feedthrough of the inputs.
    assert all(u.dependencies == [] for u in md.outputs)
    derivatives = {u.variable.name: {d.name for d in u.dependencies} for u in md.derivatives}
    assert derivatives["der_dtheta1"] == {"theta1", "dtheta1", "theta2", "U1", "d1"}
    initial = {u.variable.name: {d.name for d in u.dependencies} for u in md.initialUnknowns}
    assert initial["theta1"] == {"theta1_0"} and initial["c"] == {"m", "M"}


@pytest.mark.parametrize("interval", [None] + STEPS)
def test_simulate_fmu_open_loop(plant_fmu, interval):
    """fmpy's own driver, the default experiment's start, step and tolerance, stopped at 1 s
    (before the open-loop pendulums fall), at every output interval; the end state agrees with
    the reference."""
    result = simulate_fmu(plant_fmu, stop_time=1.0, output_interval=interval)
    assert result["time"][0] == 0.0 and result["time"][-1] == pytest.approx(1.0, abs=1e-12)
    expected_rows = round(1.0 / (interval or 1e-3)) + 1
    assert len(result) == expected_rows
    ref = solve_ivp(rhs, (0, 1), X0, args=((0, 0, 0, 0),), **REF_TOL).y[:, -1]
    got = np.array([result[s][-1] for s in STATES])
    np.testing.assert_allclose(got, ref, rtol=1e-8, atol=1e-9)  # states grow ~100x open loop
    np.testing.assert_allclose(result["xi"], np.sin(5 * result["time"]), atol=1e-14)
    np.testing.assert_allclose(result["xt2"], np.sin(2 * result["time"]) + 1, atol=1e-14)


def test_default_experiment_ends_when_the_pendulums_fall(slave, vr, md):
    """Open loop the inverted pendulums fall: over the default experiment (0..10 s, 1e-3) the
    state leaves the documented bound (1e6) after ~2.5 s, and the step is discarded there."""
    fmu = slave()
    h = float(md.defaultExperiment.stepSize)
    t = 0.0
    with pytest.raises(FMICallException) as e:
        for n in range(round(10.0 / h)):
            t = n * h
            fmu.doStep(t, h)
    assert e.value.status == fmi2Discard
    last = fmu.getRealStatus(fmi2LastSuccessfulTime)
    assert 2.0 < last < 4.0 and t <= last < t + h
    x = np.array(fmu.getReal([vr[s] for s in STATES]))
    assert np.all(np.isfinite(x)) and np.all(np.abs(x) <= 1e6)


def test_simulate_fmu_default_experiment_ends_when_the_pendulums_fall(plant_fmu):
    """The full default experiment in fmpy's driver: the discarded step reports fmi2Terminated,
    so fmpy ends the run at fmi2LastSuccessfulTime, every output finite and within the bound."""
    result = simulate_fmu(plant_fmu)
    assert result["time"][0] == 0.0 and 2.0 < result["time"][-1] < 4.0
    for name in OUTPUTS:
        assert np.all(np.isfinite(result[name])) and np.all(np.abs(result[name]) <= 1e6), name
    i = np.searchsorted(result["time"], 1.0)
    t = result["time"][i]
    ref = solve_ivp(rhs, (0, t), X0, args=((0, 0, 0, 0),), **REF_TOL).y[:, -1]
    np.testing.assert_allclose([result[s][i] for s in STATES], ref, rtol=1e-8, atol=1e-9)


@pytest.mark.parametrize("h", STEPS)
def test_agrees_with_solve_ivp_at_every_step(slave, vr, h):
    fmu = slave()
    got = run_schedule(fmu, vr, h)
    times = (np.arange(len(got)) + 1) * h
    expected = np.array([reference(t) for t in times])
    assert np.max(np.abs(expected)) < 10  # the schedule keeps the states O(1)
    err = np.abs(got - expected)
    worst = np.unravel_index(np.argmax(err), err.shape)
    assert err.max() < 1e-8, f"{STATES[worst[1]]} off by {err.max():.2e} at t = {times[worst[0]]}"


def test_fmu_state_restores_exactly(slave, vr):
    fmu = slave()
    h = 1e-3
    run_schedule(fmu, vr, h, 0.0, 0.5)
    state = fmu.getFMUstate()
    first = run_schedule(fmu, vr, h, 0.5, 1.0, OUTPUTS)
    fmu.setFMUstate(state)
    again = run_schedule(fmu, vr, h, 0.5, 1.0, OUTPUTS)
    assert np.array_equal(first, again)
    # Through the serialized form too, into a fresh instance.
    blob = fmu.serializeFMUstate(state)
    fmu.freeFMUstate(state)
    other = slave()
    restored = other.deSerializeFMUstate(blob)
    other.setFMUstate(restored)
    other.freeFMUstate(restored)
    assert np.array_equal(first, run_schedule(other, vr, h, 0.5, 1.0, OUTPUTS))


def test_input_derivatives_are_followed(slave, vr):
    """U1 = 2 + 30 t (order 1) and U2 = 1 - 5 t^2 (orders 1 and 2), given at each
    communication point: the FMU follows the ramps within its steps."""
    def u(t):
        return (2.0 + 30.0 * t, 1.0 - 5.0 * t * t, 0.2, 0.0)

    ref = solve_ivp(lambda t, x: rhs(t, x, u(t)), (0, 0.5), X0, dense_output=True, **REF_TOL)
    h = 0.05
    for use_derivatives in (True, False):
        fmu = slave()
        got = []
        for n in range(10):
            t = n * h
            fmu.setReal([vr[v] for v in INPUTS], list(u(t)))
            if use_derivatives:
                fmu.setRealInputDerivatives([vr["U1"], vr["U2"], vr["U2"]], [1, 1, 2],
                                            [30.0, -10.0 * t, -10.0])
            fmu.doStep(t, h)
            got.append(fmu.getReal([vr[s] for s in STATES]))
        err = np.abs(np.array(got) - ref.sol((np.arange(10) + 1) * h).T).max()
        if use_derivatives:
            assert err < 1e-8
        else:
            assert err > 1e-3  # holding the inputs is measurably different: the test has teeth


def _step_from_zero(fmu, vr, u, t):
    """One step of `fmu` from 0 to `t` at the inputs `u`; the state it ends in."""
    fmu.setReal([vr[v] for v in INPUTS], list(u))
    fmu.doStep(0.0, t)
    return np.array(fmu.getReal([vr[s] for s in STATES]))


def test_output_derivatives(slave, vr):
    fmu = slave()
    u, t = (3.0, -2.0, 0.1, 0.4), 0.2
    x = _step_from_zero(fmu, vr, u, t)
    d = fmu.getRealOutputDerivatives([vr[o] for o in OUTPUTS], [1] * len(OUTPUTS))
    f = rhs(t, x, u)
    np.testing.assert_allclose(d[:4], f, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(d[4:], [5 * cos(5 * t), 2 * cos(2 * t), 2 * cos(2 * t)],
                               rtol=1e-12, atol=1e-12)


def test_directional_derivatives_are_the_jacobian(slave, vr):
    fmu = slave()
    u, t = (3.0, -2.0, 0.1, 0.4), 0.3
    x = _step_from_zero(fmu, vr, u, t)
    knowns = STATES + INPUTS
    eps = 1e-6
    for j, known in enumerate(knowns):
        column = fmu.getDirectionalDerivative([vr[d] for d in DERIVATIVES], [vr[known]], [1.0])
        dx, du = np.zeros(4), np.zeros(4)
        (dx if j < 4 else du)[j % 4] = eps
        fd = (np.array(rhs(t, x + dx, np.add(u, du))) -
              np.array(rhs(t, x - dx, np.subtract(u, du)))) / (2 * eps)
        np.testing.assert_allclose(column, fd, rtol=1e-7, atol=1e-7, err_msg=known)


def test_divergence_is_a_discard_at_the_last_good_time(slave, vr, md):
    fmu = slave(logging=True)
    LOG.clear()
    fmu.setReal([vr["U1"]], [1e9])
    with pytest.raises(FMICallException) as e:
        fmu.doStep(0.0, 1.0)
    assert e.value.status == fmi2Discard
    last = fmu.getRealStatus(fmi2LastSuccessfulTime)
    assert 0.0 < last < 1.0
    x = np.array(fmu.getReal([vr[s] for s in STATES]))
    assert np.all(np.isfinite(x)) and np.all(np.abs(x) <= 1e6) and abs(x[1]) > 1e3
    log = "\n".join(LOG)
    assert "diverged" in log and "dtheta1" in log and f"t = {last}" in log, log
    # Usable after fmi2Reset: a normal run from the start again.
    fmu.reset()
    initialize(fmu, md)
    got = run_schedule(fmu, vr, 0.1, 0.0, 0.3)
    np.testing.assert_allclose(got[-1], reference(0.3), atol=1e-8)
