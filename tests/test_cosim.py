"""The co-simulation master (tcipc.sim.master, scripts/cosim) on the two FMUs: FMU state save/restore, reset
between runs, the communication grid, the CLI outputs, FMI error reporting, name mapping of a
plant with other variable names, and agreement with an independent Python closed loop."""

from __future__ import annotations

import json
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

from tcipc.fmi import FMI_ERROR, FMIError, Slave
from tcipc.sim import metrics, reference_model
from tcipc.sim.master import ClosedLoop, run_scenario
from tcipc.sim.scenario import PAPER_X0, Scenario

ROOT = Path(__file__).resolve().parents[1]


def test_time_grid_is_t0_plus_n_h(slaves):
    """Communication points are t0 + n*h (a product, never a running sum)."""
    plant, ctrl = slaves
    sc = Scenario(start=0.25, stop=1.25, step=1e-3)
    res = run_scenario(plant, ctrl, sc)
    assert res.ok, res.message
    n = np.arange(1001)
    assert np.array_equal(res.time, 0.25 + n * 1e-3)
    assert res.n_done == 1000


def test_save_restore_both_fmu_states_gives_identical_trajectories(slaves):
    """getFMUstate on both FMUs at t = 1 s, run to 2 s, restore, run again: identical (bit for
    bit), and identical to a run that never saved."""
    plant, ctrl = slaves
    sc = Scenario(stop=2.0, step=1e-3, law="FTSMC")
    reference = run_scenario(plant, ctrl, sc).data.copy()

    for s in (plant, ctrl):
        s.reset()
    loop = ClosedLoop(plant, ctrl, sc, rollback=True)
    loop.initialize()
    loop.advance(1000)
    saved = loop.save_state()
    loop.advance()
    first = loop.result().data.copy()
    loop.restore_state(saved)
    assert loop.n == 1000
    loop.advance()
    second = loop.result().data.copy()
    loop.free_state(saved)
    loop.finish()
    assert np.all(np.isfinite(first))
    assert np.array_equal(first, second)
    assert np.array_equal(first, reference)


def test_reset_between_runs_reproduces_the_run(slaves):
    """run_scenario on used instances calls fmi2Reset: the same scenario gives the same numbers,
    also after a run with other parameters (nothing leaks from one run into the next)."""
    plant, ctrl = slaves
    sc = Scenario(stop=1.0, step=1e-3, law="FTSMC")
    a = run_scenario(plant, ctrl, sc).data.copy()
    run_scenario(plant, ctrl, Scenario(stop=0.5, step=1e-3, law="CSMC", beta="printed",
                                       x0=(1.0, 0.0, -1.0, 0.0), plant_params={"m": 12.0}))
    b = run_scenario(plant, ctrl, sc).data.copy()
    assert np.array_equal(a, b)


def test_parameters_are_applied_and_read_back(slaves):
    plant, ctrl = slaves
    res = run_scenario(plant, ctrl, Scenario(stop=0.01, step=1e-3, law="CSMC", beta="printed"))
    assert res.parameters["law"] == "CSMC"
    assert res.parameters["beta11"] == pytest.approx(21 / 20)
    assert res.parameters["beta12"] == pytest.approx(21 / 19)
    res = run_scenario(plant, ctrl, Scenario(stop=0.01, step=1e-3, law="FTSMC", beta="consistent"))
    assert res.parameters["law"] == "FTSMC"
    assert res.parameters["beta11"] == pytest.approx(21 / 19)
    assert res.parameters["beta22"] == pytest.approx(21 / 20)
    # initial state and measurements at t0
    assert [res["theta1"][0], res["dtheta1"][0], res["theta2"][0], res["dtheta2"][0]] == pytest.approx(list(PAPER_X0))
    # FTSMC with I(0) = 0: S(0) = e2(0) = dtheta(0)
    assert res["S1"][0] == pytest.approx(-0.3) and res["S2"][0] == pytest.approx(0.5)


def test_bad_override_reports_the_fmus_log_message(slaves):
    """alpha11 = 2 is outside 0 < alpha < 1: the controller refuses it (its fmi2SetReal checks the
    declared range; fmi2ExitInitializationMode checks the design ranges), and the exception
    carries the FMU's own log message."""
    plant, ctrl = slaves
    with pytest.raises(FMIError) as info:
        run_scenario(plant, ctrl, Scenario(stop=0.01, step=1e-3, controller_params={"alpha11": 2.0}))
    err = info.value
    assert err.instance == "controller"
    assert err.status >= FMI_ERROR
    assert err.messages, "the FMU logged nothing"
    assert "alpha11" in str(err)
    # the instances are usable again after fmi2Reset
    assert run_scenario(plant, ctrl, Scenario(stop=0.01, step=1e-3)).ok


def test_cli_writes_csv_and_json(tmp_path):
    csv, js = tmp_path / "run.csv", tmp_path / "run.json"
    proc = subprocess.run([str(ROOT / "scripts" / "cosim"), "--stop", "0.5", "--step", "1e-3", "--law", "FTSMC",
                           "--out", str(csv), "--metrics", str(js), "--quiet"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    header = csv.read_text().splitlines()[0].split(",")
    for col in ["time", "theta1", "dtheta1", "theta2", "dtheta2", "xi", "xt1", "xt2",
                "U1", "U2", "S1", "S2", "e1", "e2", "de1", "de2"]:
        assert col in header
    assert header[0] == "time"
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert data.shape == (501, len(header))
    m = json.loads(js.read_text())
    for key in ["ok", "settle_1e-2", "settle_1e-3", "reach_S_1e-3", "peak_abs_U", "T_reach_bound", "V0"]:
        assert key in m
    for i in (1, 2):
        p = m[f"pendulum{i}"]
        for key in ["settle_1e-2", "settle_1e-3", "first_S_below_1e-3", "peak_abs_U", "final_e", "final_de"]:
            assert key in p
    assert m["ok"] is True
    assert m["T_reach_bound"] == pytest.approx(metrics.reaching_bound(m["V0"], 5.0, 0.9))


def test_cli_reports_fmi_error_with_log(tmp_path):
    proc = subprocess.run([str(ROOT / "scripts" / "cosim"), "--stop", "0.1", "--set", "controller.alpha11=2", "--quiet"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1
    assert "FMI error" in proc.stderr and "alpha11" in proc.stderr
    assert "FMU log" in proc.stderr


def test_cli_enumeration_by_item_name(tmp_path):
    js = tmp_path / "m.json"
    proc = subprocess.run([str(ROOT / "scripts" / "cosim"), "--stop", "0.1", "--set", "controller.law=CSMC",
                           "--set", "controller.integral_start=on_manifold", "--metrics", str(js), "--quiet"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    m = json.loads(js.read_text())
    assert m["parameters"]["law"] == "CSMC"
    assert m["parameters"]["integral_start"] == "on_manifold"


def _renamed_plant(src: Path, dst: Path, renames: dict[str, str]) -> Path:
    """A copy of the plant FMU whose modelDescription.xml names variables differently (same
    value references and binary: a plant FMU 'with other names')."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml":
                text = data.decode("utf-8")
                for old, new in renames.items():
                    assert f'name="{old}"' in text
                    text = text.replace(f'name="{old}"', f'name="{new}"')
                data = text.encode("utf-8")
            zout.writestr(item, data)
    return dst


RENAMES = {"theta1": "phi1", "dtheta1": "dphi1", "theta2": "phi2", "dtheta2": "dphi2",
           "U1": "tau1", "U2": "tau2", "theta1_0": "phi1_start"}


def test_mapping_controls_a_plant_with_other_names(plant_fmu, controller_fmu, tmp_path, slaves):
    renamed = _renamed_plant(plant_fmu, tmp_path / "Renamed.fmu", RENAMES)
    plant, ctrl = slaves
    sc = Scenario(stop=1.0, step=1e-3)
    base = run_scenario(plant, ctrl, sc)
    with pytest.raises(KeyError, match="theta1"):
        with Slave(renamed, "renamed") as other:
            run_scenario(other, ctrl, sc)
    with Slave(renamed, "renamed", mapping=RENAMES) as other:
        res = run_scenario(other, ctrl, sc)
    assert res.ok, res.message
    assert res.columns == base.columns  # canonical names in the output
    assert np.array_equal(res.data, base.data)


def test_cli_map_option(plant_fmu, tmp_path):
    """--x0 goes through the mapped initial-state parameter (theta1_0 is phi1_start)."""
    renamed = _renamed_plant(plant_fmu, tmp_path / "Renamed.fmu", RENAMES)
    csv = tmp_path / "r.csv"
    maps = [a for k, v in RENAMES.items() for a in ("--map", f"plant.{k}={v}")]
    proc = subprocess.run([str(ROOT / "scripts" / "cosim"), "--plant", str(renamed), "--stop", "0.2", "--quiet",
                           "--x0", "0.25", "0", "-0.25", "0", "--out", str(csv)] + maps,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    header = csv.read_text().splitlines()[0].split(",")
    first = np.loadtxt(csv, delimiter=",", skiprows=1)[0]
    assert [first[header.index(n)] for n in ("theta1", "dtheta1", "theta2", "dtheta2")] == [0.25, 0, -0.25, 0]


@pytest.mark.parametrize("law", ["FTSMC", "CSMC"])
def test_agrees_with_an_independent_python_closed_loop(slaves, law):
    """The FMU closed loop equals the same master running the pure-Python models of docs/model.md
    (tcipc.sim.reference_model: RK4 plant with 20 substeps, sampled controller with the
    trapezoid rule), over 1 s at h = 1e-3, for both laws. The Python plant's RK4 error is
    ~1e-14 (20 against 5 substeps); measured differences: states <= 1e-11, U <= 9e-9 (of
    ~190 N m), S <= 7e-12. The tolerances leave room for the FMU's integrator tolerances."""
    plant, ctrl = slaves
    sc = Scenario(stop=1.0, step=1e-3, law=law)
    fmu = run_scenario(plant, ctrl, sc)
    py = run_scenario(reference_model.PyPlant(substeps=20), reference_model.PyController(), sc)
    assert fmu.columns == py.columns
    for name in ("theta1", "dtheta1", "theta2", "dtheta2", "xi", "xt1", "xt2"):
        assert np.max(np.abs(fmu[name] - py[name])) < 1e-9, name
    for name in ("U1", "U2", "S1", "S2", "e1", "e2", "de1", "de2"):
        scale = max(1.0, float(np.max(np.abs(py[name]))))
        assert np.max(np.abs(fmu[name] - py[name])) < 1e-9 * scale, name


def test_discard_of_a_diverging_plant_is_a_failed_run_not_a_crash(slaves):
    """A large initial state with the controller's torque limited to 1 N m (U_max) lets the
    pendulums fall: the plant's divergence check ends the step with fmi2Discard. The run ends
    with ok=False and the plant's own message (not the controller's: the log is per instance),
    and the instances recover with fmi2Reset. Measured: Discard in the step from t = 1.61 s,
    last successful time 1.6131 s, 'dtheta1 would reach 1.00003e6'."""
    plant, ctrl = slaves
    sc = Scenario(stop=10.0, step=1e-2, law="CSMC", x0=(3.0, 50.0, -3.0, -50.0),
                  controller_params={"U_max": 1.0})
    res = run_scenario(plant, ctrl, sc)
    assert not res.ok
    assert 0 < res.n_done < sc.n_steps()
    assert res.message.startswith("plant: fmi2DoStep")
    assert "fmi2Discard" in res.message and "diverged" in res.message
    assert not any("diverged" in m for m in ctrl.messages)
    assert np.all(np.isfinite(res.data[: res.n_done + 1, 1:]))
    assert np.all(np.isnan(res["theta1"][res.n_done + 1:]))
    m = metrics.compute_metrics(res)
    assert m["ok"] is False and m["settle_1e-3"] is None
    assert run_scenario(plant, ctrl, Scenario(stop=0.1, step=1e-3)).ok


def test_bound_formulas_and_metric_helpers():
    """docs/model.md's bounds by hand: rho = 0.95, b = 5 * 2^0.95, a = 2."""
    rho = 0.95
    b = 5.0 * 2.0 ** rho
    v0 = 0.17
    assert metrics.reaching_bound(v0, 5.0, 0.9) == pytest.approx(np.log(1 + 2 * v0 ** (1 - rho) / b) / (2 * (1 - rho)))
    assert metrics.reaching_bound(v0, 5.0, 0.9) == pytest.approx(1.7353, abs=1e-4)
    assert metrics.reaching_bound(0.0, 5.0, 0.9) == 0.0
    assert metrics.fixed_time_reaching_bound(5.0, 0.9, 10.0, 1.5) == pytest.approx(
        1 / (b * (1 - rho)) + 1 / (2 * 10.0 * (1.25 - 1)))
    assert metrics.fixed_time_reaching_bound(5.0, 0.9, 0.0, 1.5) is None
    t = np.arange(6) * 0.1
    assert metrics.settle_time(t, np.array([1, 0.5, 2e-3, 5e-4, 1e-4, 0]), 1e-3) == pytest.approx(0.3)
    assert metrics.settle_time(t, np.array([1, 0, 0, 0, 0, 2e-3]), 1e-3) is None
    assert metrics.settle_time(t, np.zeros(6), 1e-3) == 0.0
    assert metrics.first_time(t, np.array([1, 1, -1e-4, 1, 1, 1]), 1e-3) == pytest.approx(0.2)
    assert metrics.first_time(t, np.ones(6), 1e-3) is None


def test_run_scenario_on_adopted_fmu2slave_objects(plant_fmu, controller_fmu, slaves):
    """A sweep worker may instantiate fmpy FMU2Slave objects itself and hand them over."""
    from fmpy import extract, instantiate_fmu, read_model_description

    sc = Scenario(stop=0.5, step=1e-3)
    own = run_scenario(*slaves, sc).data.copy()
    objs = []
    for path in (plant_fmu, controller_fmu):
        md = read_model_description(str(path))
        fmu = instantiate_fmu(extract(str(path)), md, fmi_type="CoSimulation")
        objs.append((fmu, md))
    plant = Slave.adopt(*objs[0], name="plant")
    ctrl = Slave.adopt(*objs[1], name="controller")
    for _ in range(2):  # fmi2Reset between runs
        assert np.array_equal(run_scenario(plant, ctrl, sc).data, own)
    for fmu, _ in objs:
        fmu.freeInstance()


def test_serialized_fmu_states_restore_the_same_trajectory(slaves):
    """fmi2SerializeFMUstate of both FMUs at t = 0.5 s, run on to 1 s, fmi2DeSerializeFMUstate
    and restore: the same trajectory again, bit for bit."""
    plant, ctrl = slaves
    for s in (plant, ctrl):
        assert s.md.coSimulation.canSerializeFMUstate
        s.reset()
    loop = ClosedLoop(plant, ctrl, Scenario(stop=1.0, step=1e-3, law="CSMC"), rollback=True)
    loop.initialize()
    loop.advance(500)
    blobs = []
    for s in (plant, ctrl):
        st = s.get_state()
        blobs.append(s.fmu.serializeFMUstate(st))
        s.free_state(st)
    loop.advance()
    first = loop.result().data.copy()
    states = [s.fmu.deSerializeFMUstate(b) for s, b in zip((plant, ctrl), blobs)]
    loop.restore_state((500, states[0], states[1]))
    loop.advance()
    assert np.array_equal(loop.result().data, first)
    loop.free_state((500, states[0], states[1]))
    loop.finish()
