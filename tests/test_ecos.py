"""The closed loop in Ecos (ecospy, a C++ co-simulation engine), a master this project did not
write, compared with a loop of fmpy calls in the same exchange order.

Ecos's fixed-step algorithm is a Jacobi master: each step it sets every instance's inputs, steps
all instances from the same communication point, reads their outputs, and only then copies
outputs to inputs along the connections. Its communication points are a running sum
``t_{n+1} = t_n + h`` (the project's master uses the product ``n h``, which differs in the last
bits). The fmpy loop here makes the same ``fmi2DoStep`` calls with the same arguments and the
same input values, so the trajectories must agree bit for bit: both masters drive the same
deterministic binaries, and the extra calls Ecos makes (inputs set again after the exchange,
outputs read after that) must not change an FMU's state.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure, SimulationListener
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

STEP = 1e-3
STOP = 3.0
MEASUREMENTS = ("theta1", "dtheta1", "theta2", "dtheta2")
TORQUES = ("U1", "U2")


class _Recorder(SimulationListener):
    """Reads the connected signals after every Ecos step (after its exchange)."""

    def __init__(self, sim: EcosSimulation):
        self.sim = sim
        self.rows: list[list[float]] = []

    def post(self, info):
        self.rows.append(_ecos_row(self.sim))


def _ecos_row(sim: EcosSimulation) -> list[float]:
    return ([sim.get_time()] + [sim.get_real(f"plant::{n}") for n in MEASUREMENTS]
            + [sim.get_real(f"controller::{n}") for n in TORQUES])


def ecos_closed_loop(plant_fmu: Path, controller_fmu: Path, stop: float, step: float) -> np.ndarray:
    """Rows ``t, theta1, dtheta1, theta2, dtheta2, U1, U2`` at t0 and after each Ecos step."""
    EcosLib.set_log_level("warn")
    with EcosSimulationStructure() as ss:
        ss.add_model("plant", str(plant_fmu))
        ss.add_model("controller", str(controller_fmu))
        for n in MEASUREMENTS:
            ss.make_real_connection(f"plant::{n}", f"controller::{n}")
        for n in TORQUES:
            ss.make_real_connection(f"controller::{n}", f"plant::{n}")
        with EcosSimulation(structure=ss, step_size=step) as sim:
            sim.init()
            rows = [_ecos_row(sim)]
            recorder = _Recorder(sim)
            sim.add_listener("recorder", recorder)
            sim.step(round(stop / step))
            sim.terminate()
            rows += recorder.rows
    return np.array(rows)


def _slave(path: Path, name: str):
    md = read_model_description(path)
    unzipped = extract(path)
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    slave.instantiate()
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    return slave, vrs, unzipped


def fmpy_closed_loop(plant_fmu: Path, controller_fmu: Path, times: np.ndarray, step: float,
                     order: str) -> np.ndarray:
    """The same rows from a loop of fmpy calls, ``fmi2DoStep(t, step)`` from each of the
    communication points ``times`` but the last: Initialization Mode as the project's master
    (U(t0) from y(t0)), then each step in the Jacobi order (both FMUs step, then the exchange)
    or the Gauss-Seidel order (plant, exchange, controller, exchange)."""
    if order not in ("jacobi", "gauss-seidel"):
        raise ValueError(order)
    plant, pv, plant_dir = _slave(plant_fmu, "plant")
    ctrl, cv, ctrl_dir = _slave(controller_fmu, "controller")
    try:
        p_y, p_u = [pv[n] for n in MEASUREMENTS], [pv[n] for n in TORQUES]
        c_y, c_u = [cv[n] for n in MEASUREMENTS], [cv[n] for n in TORQUES]
        for s in (plant, ctrl):
            s.setupExperiment(startTime=float(times[0]))
            s.enterInitializationMode()
        y = plant.getReal(p_y)
        ctrl.setReal(c_y, y)
        u = ctrl.getReal(c_u)
        plant.setReal(p_u, u)
        for s in (plant, ctrl):
            s.exitInitializationMode()
        rows = [[times[0], *y, *u]]
        for t, t_next in zip(times[:-1].tolist(), times[1:].tolist()):
            if order == "jacobi":
                plant.doStep(t, step)
                ctrl.doStep(t, step)
                y = plant.getReal(p_y)
                u = ctrl.getReal(c_u)
                plant.setReal(p_u, u)
                ctrl.setReal(c_y, y)
            else:
                plant.doStep(t, step)
                y = plant.getReal(p_y)
                ctrl.setReal(c_y, y)
                ctrl.doStep(t, step)
                u = ctrl.getReal(c_u)
                plant.setReal(p_u, u)
            rows.append([t_next, *y, *u])
        for s in (plant, ctrl):
            s.terminate()
    finally:
        for s in (plant, ctrl):
            s.freeInstance()
        shutil.rmtree(plant_dir, ignore_errors=True)
        shutil.rmtree(ctrl_dir, ignore_errors=True)
    return np.array(rows)


def running_sum_times(stop: float, step: float) -> np.ndarray:
    """Ecos's communication points: ``t_{n+1} = t_n + h`` from 0."""
    t = [0.0]
    for _ in range(round(stop / step)):
        t.append(t[-1] + step)
    return np.array(t)


@pytest.fixture(scope="module")
def ecos_run(plant_fmu, controller_fmu):
    return ecos_closed_loop(plant_fmu, controller_fmu, STOP, STEP)


def test_ecos_runs_the_closed_loop_to_the_stop_time_and_it_settles(ecos_run):
    assert ecos_run.shape == (round(STOP / STEP) + 1, 7)
    assert np.all(np.isfinite(ecos_run))
    assert ecos_run[-1, 0] == pytest.approx(STOP, abs=1e-9)
    # From the paper's initial state the loop settles (|theta1|, |theta2| < 1e-3 rad for good)
    # at 0.876 s, measured, in spite of Jacobi's one-step delay: 1.0 s is the bound of the
    # project's own master in tests/test_closed_loop.py.
    np.testing.assert_array_equal(ecos_run[0, 1:5], [0.3, -0.3, -0.5, 0.5])
    late = ecos_run[ecos_run[:, 0] >= 1.0]
    assert np.abs(late[:, [1, 3]]).max() < 1e-3


def test_ecos_agrees_bit_for_bit_with_a_jacobi_loop_over_the_same_time_points(
        ecos_run, plant_fmu, controller_fmu):
    times = running_sum_times(STOP, STEP)
    np.testing.assert_array_equal(ecos_run[:, 0], times)
    ours = fmpy_closed_loop(plant_fmu, controller_fmu, times, STEP, "jacobi")
    np.testing.assert_array_equal(ecos_run, ours)


def test_ecos_is_not_the_gauss_seidel_order(ecos_run, plant_fmu, controller_fmu):
    """The comparison above can tell the orders apart: the Gauss-Seidel loop (no delay) leaves
    Ecos's trajectory by far more than any rounding (measured: 1.8e-3 rad in theta1)."""
    gs = fmpy_closed_loop(plant_fmu, controller_fmu, running_sum_times(STOP, STEP), STEP,
                          "gauss-seidel")
    assert np.abs(gs[:, 1:5] - ecos_run[:, 1:5]).max() > 1e-4
