"""The robustness study (tcipc.studies.robustness): the metric functions on hand-made series,
the master's noise, delay and disturbance hooks (tcipc.sim.scenario.Scenario), one row of each effect
recomputed by a loop written out here on the reference models of docs/model.md, and the study's
CSV, plots and report section."""

from __future__ import annotations

import csv
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from tcipc import paths
from tcipc.cli import robustness as rb_cli
from tcipc.fmi.description import numeric_start_values
from tcipc.sim.master import run_scenario
from tcipc.sim.reference_model import PyController, PyPlant
from tcipc.sim.scenario import Disturbance, Scenario
from tcipc.studies.robustness import design as rb_design
from tcipc.studies.robustness import metrics as rm
from tcipc.studies.robustness import report as rep
from tcipc.studies.robustness import run as rb

# --------------------------------------------------------------------------------------------
# metrics on hand-made series
# --------------------------------------------------------------------------------------------

H = 0.5
T = np.arange(21) * H  # 0, 0.5, .., 10 s: the tail 5..10 s is samples 10..20


def test_rms_and_max_e_pool_both_angles_over_the_closed_tail():
    theta = np.zeros((2, 21))
    theta[0, 9] = 100.0  # t = 4.5 s: outside
    theta[0, 10] = 3.0   # t = 5 s: inside
    theta[1, 20] = -4.0  # t = 10 s: inside
    assert rm.max_e(T, theta) == 4.0
    assert rm.rms_e(T, theta) == pytest.approx(math.sqrt((9.0 + 16.0) / 22))


def test_settle_is_the_first_sample_after_which_both_stay_below():
    theta = np.zeros((2, 21))
    theta[1, 6] = 2e-3
    theta[0, 3] = -5e-3
    assert rm.settle(T, theta) == 3.5
    theta[0, 20] = 1e-3  # not below at the end: never settled
    assert rm.settle(T, theta) is None
    assert rm.settle(T, np.zeros((2, 21))) == 0.0


def test_tv_u1_sums_consecutive_samples_of_the_half_open_tail_per_second():
    u1 = np.zeros(21)
    u1[10:20] = [0, 1, -1, -1, 2, 2, 2, 0, 0, 1]  # samples 5 .. 9.5 s
    u1[9] = 50.0   # 4.5 s: outside, and so is its jump to t = 5 s
    u1[20] = 99.0  # 10 s: outside (applied over no interval)
    assert rm.tv_u1(T, u1) == pytest.approx((1 + 2 + 0 + 3 + 0 + 0 + 2 + 0 + 1) / 5.0)


def test_peak_u_is_over_both_inputs_applied_after_0_1_s():
    t = np.arange(11) * 0.05  # 0 .. 0.5 s
    u = np.zeros((2, 11))
    u[0, 0], u[1, 2] = 500.0, 400.0  # t = 0, 0.1 s: not after 0.1 s
    u[1, 3], u[0, 7] = -7.0, 6.0
    u[0, 10] = 1e3  # the last sample is applied over no interval
    assert rm.peak_u(t, u) == 7.0


def _result(theta1, ok=True, message=""):
    n = len(theta1)
    cols = ["time", "theta1", "dtheta1", "theta2", "dtheta2", "U1", "U2"]
    data = np.zeros((n, len(cols)))
    data[:, 0] = np.arange(n) * H
    data[:, 1] = theta1
    from tcipc.sim.scenario import Result
    return Result(cols, data, ok, message, n - 1, Scenario(stop=10.0, step=H), {})


def test_status_ok_diverged_and_discard():
    assert rm.status(_result(np.zeros(21))) == "ok"
    assert rm.status(_result(np.r_[np.zeros(20), 50.5])) == "diverged"
    assert rm.status(_result(np.r_[np.zeros(20), np.nan])) == "diverged"
    assert rm.status(_result(np.zeros(21), ok=False, message="plant: fmi2DoStep returned fmi2Discard")) == "discard"
    row = rm.row_from_result(_result(np.r_[np.zeros(20), 60.0]), "FTSMC", None, "delay", "1", None)
    assert row.status == "diverged" and row.rms_e is None and row.tv_u1 is None


def test_csv_has_the_issues_columns_and_17_significant_digits(tmp_path):
    rows = [rm.Row("CSMC", 3.0, "noise", "1e-05", 2, 1e-3, "ok", 1 / 3, 2 / 3, None, 100 / 7, 55.0),
            rm.Row("FTSMC", None, "mismatch", "m,M x0.8", None, 1e-3, "diverged")]
    path = tmp_path / "r.csv"
    rm.write_csv(rows, path)
    with path.open() as f:
        lines = list(csv.reader(f))
    assert tuple(lines[0]) == ("law", "lambda", "effect", "level", "seed", "h", "status", "rms_e", "max_e",
                               "settle_1e-3", "tv_u1", "peak_u")
    assert lines[1] == ["CSMC", "3", "noise", "1e-05", "2", "0.001", "ok", "0.33333333333333331",
                        "0.66666666666666663", "", "14.285714285714286", "55"]
    assert lines[2][1] == "" and lines[2][3] == "m,M x0.8" and lines[2][4] == "" and lines[2][7:] == [""] * 5
    assert rm.read_csv(path) == rows


# --------------------------------------------------------------------------------------------
# the master's hooks
# --------------------------------------------------------------------------------------------

SHORT = dict(stop=1.0, step=1e-3)


def test_scenario_effects_as_plain_arrays():
    sc = Scenario(noise_sigma=1e-4, noise_seed=3, disturbance=Disturbance(), **SHORT)
    w = sc.measurement_noise()
    assert w.shape == (1001, 4)
    assert np.array_equal(w, Scenario(noise_sigma=1e-4, noise_seed=3, **SHORT).measurement_noise())
    assert not np.array_equal(w, Scenario(noise_sigma=1e-4, noise_seed=4, **SHORT).measurement_noise())
    assert np.std(w[:, [0, 2]]) == pytest.approx(1e-4, rel=0.05)
    assert np.std(w[:, [1, 3]]) == pytest.approx(1e-3, rel=0.05)
    d = sc.disturbance_table()
    assert d.shape == (1001, 2) and np.array_equal(d[:, 0], d[:, 1])
    assert d[500, 0] == 2 * math.sin(3 * 0.5) + 1
    assert Scenario(**SHORT).measurement_noise() is None and Scenario(**SHORT).disturbance_table() is None
    assert not Scenario(noise_sigma=0.0, input_delay=0, **SHORT).has_effects()
    with pytest.raises(ValueError):
        Scenario(input_delay=-1, **SHORT).has_effects()


@dataclasses.dataclass
class ZeroNoise(Scenario):
    """Noise switched on (the effects path) with offsets that are all zero."""

    def measurement_noise(self):
        return np.zeros((self.n_steps() + 1, 4))


@pytest.fixture(scope="module")
def nominal(slaves):
    return run_scenario(*slaves, Scenario(law="CSMC", **SHORT))


def test_zero_sigma_and_no_delay_give_the_nominal_run_bit_for_bit(slaves, nominal):
    off = run_scenario(*slaves, Scenario(law="CSMC", noise_sigma=0.0, input_delay=0, **SHORT))
    assert off.columns == nominal.columns and np.array_equal(off.data, nominal.data)
    # the effects path itself: zero offsets, and a zero disturbance, change nothing either
    zero = run_scenario(*slaves, ZeroNoise(law="CSMC", noise_sigma=1.0,
                                           disturbance=Disturbance(0.0, 3.0, 0.0), **SHORT))
    assert zero.columns == nominal.columns and np.array_equal(zero.data, nominal.data)


def test_the_effects_path_keeps_the_jacobi_order_too(slaves):
    nominal = run_scenario(*slaves, Scenario(law="CSMC", order="jacobi", **SHORT))
    zero = run_scenario(*slaves, ZeroNoise(law="CSMC", order="jacobi", noise_sigma=1.0,
                                           disturbance=Disturbance(0.0, 3.0, 0.0), **SHORT))
    assert np.array_equal(zero.data, nominal.data)
    delayed = run_scenario(*slaves, Scenario(law="CSMC", order="jacobi", input_delay=2, **SHORT))
    assert delayed.ok and np.array_equal(delayed["U1_applied"][2:], delayed["U1"][:-2])


def test_every_effect_at_once_is_the_same_on_the_fmi3_fmus(slaves, plant_fmu, controller_fmu):
    """The hooks use only the master's raw calls, which both FMI versions have: the FMI 3.0 FMUs
    (dist/fmi3/) give the FMI 2.0 run bit for bit."""
    from tcipc.fmi import Slave

    sc = Scenario(law="FTSMC", noise_sigma=1e-4, noise_seed=5, input_delay=3, disturbance=Disturbance(),
                  plant_params={"k": 2.0}, **SHORT)
    two = run_scenario(*slaves, sc)
    plant = Slave(plant_fmu.parent / "fmi3" / plant_fmu.name, "plant")
    ctrl = Slave(controller_fmu.parent / "fmi3" / controller_fmu.name, "controller")
    try:
        three = run_scenario(plant, ctrl, sc)
    finally:
        plant.close()
        ctrl.close()
    assert two.ok and three.columns == two.columns and np.array_equal(three.data, two.data)


@pytest.mark.parametrize("d", [1, 3, 10])
def test_a_delay_of_d_samples_shifts_the_applied_u_by_d_exactly(slaves, nominal, d):
    res = run_scenario(*slaves, Scenario(law="CSMC", input_delay=d, **SHORT))
    assert res.ok
    for i in (1, 2):
        u, applied = res[f"U{i}"], res[f"U{i}_applied"]
        assert np.all(applied[:d] == 0.0)
        assert np.array_equal(applied[d:], u[:-d])
    assert not np.array_equal(res["U1"], nominal["U1"])  # the loop did change
    # the plant received exactly that: a plant that records its inputs at each step
    plant = RecordingPlant(substeps=1)
    py = run_scenario(plant, PyController(), Scenario(law="CSMC", input_delay=d, **SHORT))
    got = np.array(plant.received)
    assert np.array_equal(got[:, 0], py["U1_applied"][:-1]) and np.array_equal(got[:, 1], py["U2_applied"][:-1])
    assert np.all(got[:d] == 0.0) and np.array_equal(got[d:, 0], py["U1"][:-d - 1])


class RecordingPlant(PyPlant):
    def reset(self):
        super().reset()
        self.received: list[tuple[float, float]] = []

    def do_step(self, t, h):
        self.received.append((self.values["U1"], self.values["U2"]))
        return super().do_step(t, h)


def test_noise_reaches_the_controller_only_and_the_disturbance_the_plant(slaves, nominal):
    noisy = run_scenario(*slaves, Scenario(law="CSMC", noise_sigma=1e-3, **SHORT))
    w = Scenario(noise_sigma=1e-3, **SHORT).measurement_noise()
    # the controller's errors are of the measurement (references 0): true state + noise
    assert np.allclose(noisy["e1"], noisy["theta1"] + w[:, 0], rtol=0, atol=1e-15)
    assert np.allclose(noisy["de2"], noisy["dtheta2"] + w[:, 3], rtol=0, atol=1e-15)
    dist = run_scenario(*slaves, Scenario(law="CSMC", disturbance=Disturbance(), **SHORT))
    assert np.max(np.abs(dist["theta1"] - nominal["theta1"])) > 1e-4


# --------------------------------------------------------------------------------------------
# one row of each effect, recomputed by a loop written out here on the reference models
# --------------------------------------------------------------------------------------------

def independent_loop(sc: Scenario, substeps: int) -> rm.Row:
    """The issue's loop on tcipc.sim.reference_model's plant (RK4 of eq. (1)) and controller, without
    the master: Gauss-Seidel order, the noise added to what the controller reads, U delayed by
    the input delay (0 before the first command), d held over each step."""
    plant, ctrl = PyPlant(substeps=substeps), PyController()
    for k, v in sc.plant_settings().items():
        plant.set_value(k, v)
    for k, v in sc.controller_settings().items():
        ctrl.set_value(k, v)
    n_steps, h, d = sc.n_steps(), sc.step, sc.input_delay
    w = sc.measurement_noise()
    w = np.zeros((n_steps + 1, 4)) if w is None else w
    dist = sc.disturbance_table()
    dist = np.zeros((n_steps + 1, 2)) if dist is None else dist
    names = ("theta1", "dtheta1", "theta2", "dtheta2")
    plant.setup_experiment(0.0, sc.stop)
    ctrl.setup_experiment(0.0, sc.stop)
    plant.values["d1"], plant.values["d2"] = dist[0]
    plant.enter_initialization_mode()
    ctrl.enter_initialization_mode()
    x = np.empty((n_steps + 1, 4))
    u = np.zeros((n_steps + 1, 2))  # the controller's outputs

    def read(n: int) -> None:
        x[n] = plant.x
        for j, name in enumerate(names):
            ctrl.values[name] = x[n, j] + w[n, j]
        ctrl.dirty = True
        ctrl._prepare_outputs()
        u[n] = ctrl.values["U1"], ctrl.values["U2"]

    def applied(n: int) -> np.ndarray:
        return u[n - d] if n >= d else np.zeros(2)

    read(0)
    ctrl.mode = plant.mode = "step"
    for n in range(n_steps):
        plant.values["U1"], plant.values["U2"] = applied(n)
        plant.values["d1"], plant.values["d2"] = dist[n]
        assert plant.do_step(n * h, h) == 0
        x[n + 1] = plant.x
        for j, name in enumerate(names):
            ctrl.values[name] = x[n + 1, j] + w[n + 1, j]
        ctrl.do_step(n * h, h)
        u[n + 1] = ctrl.values["U1"], ctrl.values["U2"]
    t = np.arange(n_steps + 1) * h
    theta = x[:, [0, 2]].T
    ua = np.array([applied(n) for n in range(n_steps + 1)]).T
    return rm.Row("", None, "", "", None, h, "ok", rm.rms_e(t, theta), rm.max_e(t, theta), rm.settle(t, theta),
                  rm.tv_u1(t, ua[0]), rm.peak_u(t, ua))


def _pick(runs, law, lam, effect, level, seed=None):
    (run,) = [r for r in runs if r.law.name == law and r.law.lam == lam and r.effect == effect
              and r.level == level and r.seed == seed]
    return run


@pytest.fixture(scope="module")
def design(controller_fmu, plant_fmu):
    return rb_design.design(numeric_start_values(controller_fmu, ("lambda",)), numeric_start_values(plant_fmu, ("m", "M", "k")))


# (law, lambda, effect, level, seed, RK4 substeps of the reference plant, tolerance on the errors)
ROWS = [
    ("FTSMC", None, "sample_period", "0.05", None, 50, 1e-9),
    ("CSMC", 3.0, "noise", "0.0001", 1, 2, 1e-9),
    ("CSMC", 12.0, "delay", "5", None, 2, 1e-9),
    ("FTSMC", None, "mismatch", "m,M x1.2 k x2", None, 2, 1e-9),
    ("CSMC", 12.0, "disturbance", "2 sin 3t + 1", None, 2, 1e-9),
]


@pytest.mark.parametrize("law,lam,effect,level,seed,substeps,tol", ROWS, ids=[r[2] for r in ROWS])
def test_a_row_of_each_effect_agrees_with_an_independent_loop(slaves, design, law, lam, effect, level, seed,
                                                               substeps, tol):
    run = _pick(design, law, lam, effect, level, seed)
    row = rb.score(run, run_scenario(*slaves, run.scenario))
    ref = independent_loop(run.scenario, substeps)
    assert row.status == "ok"
    assert abs(row.rms_e - ref.rms_e) < tol and abs(row.max_e - ref.max_e) < tol, (row, ref)
    assert row.settle == ref.settle
    # U is ~1e2 N m, so its figures agree to 1e-9 relative
    assert row.tv_u1 == pytest.approx(ref.tv_u1, rel=1e-9, abs=1e-9)
    assert row.peak_u == pytest.approx(ref.peak_u, rel=1e-9)


# (law, lambda, effect, level, seed): the master-side effects, each a full 10 s run of the design
ENGINE_ROWS = [
    ("FTSMC", None, "noise", "0.001", 2),
    ("CSMC", 3.0, "delay", "10", None),
    ("FTSMC", None, "delay", "1", None),
    ("CSMC", 12.0, "disturbance", "2 sin 3t + 1", None),
    ("CSMC", 3.0, "sample_period", "0.05", None),
]


@pytest.fixture(scope="module")
def native_pair(plant_fmu, controller_fmu):
    from tcipc.sim.native import NativePair

    with NativePair(plant_fmu, controller_fmu) as pair:
        yield pair


@pytest.mark.parametrize("law,lam,effect,level,seed", ENGINE_ROWS, ids=[f"{r[2]}-{r[3]}" for r in ENGINE_ROWS])
def test_both_engines_give_the_same_robustness_rows_bit_for_bit(slaves, native_pair, design, tmp_path,
                                                                 law, lam, effect, level, seed):
    run = _pick(design, law, lam, effect, level, seed)
    fmpy = run_scenario(*slaves, run.scenario)
    native = native_pair.run(run.scenario)
    assert native.columns == fmpy.columns and native.n_done == fmpy.n_done
    assert native.data.tobytes() == fmpy.data.tobytes()
    rm.write_csv([rb.score(run, fmpy)], tmp_path / "fmpy.csv")
    rm.write_csv([rb.score(run, native)], tmp_path / "native.csv")
    assert (tmp_path / "native.csv").read_bytes() == (tmp_path / "fmpy.csv").read_bytes()
    assert rb.score(run, native).status == "ok"


def test_every_effect_at_once_in_jacobi_order_and_a_failing_run_alike_on_both_engines(slaves, native_pair):
    sc = Scenario(law="FTSMC", order="jacobi", noise_sigma=1e-4, noise_seed=5, input_delay=3,
                  disturbance=Disturbance(), plant_params={"k": 2.0}, **SHORT)
    fmpy, native = run_scenario(*slaves, sc), native_pair.run(sc)
    assert fmpy.ok and native.columns == fmpy.columns and native.data.tobytes() == fmpy.data.tobytes()
    # a delay the loop cannot take at this sample period: both end the same way at the same row
    sc = Scenario(law="CSMC", input_delay=10, stop=10.0, step=5e-2)
    fmpy, native = run_scenario(*slaves, sc), native_pair.run(sc)
    assert not fmpy.ok and "fmi2Discard" in fmpy.message
    assert (native.ok, native.message, native.n_done) == (fmpy.ok, fmpy.message, fmpy.n_done)
    assert np.array_equal(native.data, fmpy.data, equal_nan=True)


def test_the_command_runs_on_the_native_engine_by_default_and_fmpy_on_request(monkeypatch):
    engines = []
    monkeypatch.setattr(rb, "study", lambda *a: engines.append(a[5]) or [])
    fmu = str(paths.DEFAULT_PLANT)
    assert rb_cli.main(["--plant", fmu, "--controller", str(paths.DEFAULT_CONTROLLER), "--no-docs"]) == 0
    assert rb_cli.main(["--plant", fmu, "--controller", str(paths.DEFAULT_CONTROLLER), "--engine", "fmpy"]) == 0
    assert engines == ["native", "fmpy"]


# --------------------------------------------------------------------------------------------
# the design and the whole study
# --------------------------------------------------------------------------------------------

def test_design_is_3_laws_by_24_runs_with_the_issues_levels(design):
    assert len(design) == 72
    assert {(r.law.name, r.law.lam) for r in design} == {("FTSMC", None), ("CSMC", 3.0), ("CSMC", 12.0)}
    ftsmc = [r for r in design if r.law.name == "FTSMC"]
    assert [r.level for r in ftsmc if r.effect == "sample_period"] == ["0.001", "0.005", "0.01", "0.02", "0.05"]
    assert [(r.level, r.seed) for r in ftsmc if r.effect == "noise"] == [
        (s, k) for s in ("1e-05", "0.0001", "0.001") for k in (0, 1, 2)]
    assert [r.scenario.input_delay for r in ftsmc if r.effect == "delay"] == [1, 2, 5, 10]
    mism = {r.level: r.scenario.plant_params for r in ftsmc if r.effect == "mismatch"}
    assert mism["m,M x0.8 k x2"] == {"m": 8.0, "M": 8.0, "k": 2.0} and mism["k x2"] == {"k": 2.0}
    for r in design:  # every effect alone, on the paper scenario, the controller nominal
        sc = r.scenario
        assert sc.stop == 10.0 and sc.x0 == (0.3, -0.3, -0.5, 0.5) and sc.order == "gauss-seidel"
        assert (sc.step != 1e-3) + (sc.noise_sigma > 0) + (sc.input_delay > 0) + bool(sc.plant_params) \
            + (sc.disturbance is not None) <= 1
        assert set(sc.controller_params) <= {"lambda"}


def test_the_study_writes_its_csv_plots_and_report_section(plant_fmu, controller_fmu, tmp_path):
    (tmp_path / "REPORT.md").write_text("# Report\n\n## Earlier\n\ntext\n")
    rows = rb.study(str(plant_fmu), str(controller_fmu), 2, tmp_path, None)
    assert len(rows) == 72 and all(r.status == "ok" for r in rows)
    assert rm.read_csv(tmp_path / "robustness.csv") == rows
    for name in ("robustness_effects.png", "robustness_u1_h0.01.png"):
        assert (tmp_path / name).stat().st_size > 10_000
    text = (tmp_path / "REPORT.md").read_text()
    assert text.startswith("# Report\n\n## Earlier\n\ntext\n\n" + rep.BEGIN + "\n" + rep.SECTION)
    # run again with another section after it (the comparison's): replaced in place, the other kept
    later = "<!-- comparison: begin -->\n## Later\n\nmore\n<!-- comparison: end -->\n"
    (tmp_path / "REPORT.md").write_text(text + "\n" + later)
    rep.write_section(tmp_path / "REPORT.md", rep.section(rows, 1.0, {"zeta": 5.0, "phi": 0.01, "cml2": 5.0}))
    again = (tmp_path / "REPORT.md").read_text()
    assert again.count(rep.SECTION) == 1 and again.endswith(rep.END + "\n" + later)
    assert "72 runs in 1.0 s" in again and "zeta/phi = 500 1/s" in again and "+-25 N m" in again
    assert "zeta/phi = 500 1/s" in text and "+-25 N m" in text  # from the FMUs' start values
    # the answers follow the rows: the bars hold for FTSMC at h = 1e-3 s and not for CSMC at 5e-3 s
    ft = [r for r in rows if r.law == "FTSMC" and r.effect == "sample_period"]
    assert rep.largest_within_bars(rows, "FTSMC", "sample_period") is not None
    assert rep.meets_bars(ft[:1]) and ft[0].max_e < rep.MAX_E_BAR
    # what the README and the report's reading say in words, pinned on the rows
    c3, c12 = "CSMC lambda=3", "CSMC lambda=12"
    assert rep.largest_within_bars(rows, "FTSMC", "sample_period") == "0.02"
    assert rep.largest_within_bars(rows, c3, "sample_period") == rep.largest_within_bars(rows, c12, "sample_period") \
        == "0.001"
    assert rep.largest_within_bars(rows, "FTSMC", "delay") == "5"
    assert all(rep.largest_within_bars(rows, law, "noise") is None for law in ("FTSMC", c3, c12))
    for sigma in ("1e-05", "0.0001", "0.001"):
        assert rep.lowest(rows, "noise", sigma, "tv_u1") == "FTSMC"
        assert rep.lowest(rows, "noise", sigma, "max_e") == c12
    for effect, lv in (("sample_period", ("0.005", "0.01", "0.02")), ("delay", ("1", "2", "5", "10")),
                       ("mismatch", rep.levels(rows, "mismatch"))):
        assert all(rep.lowest(rows, effect, v, "max_e") == "FTSMC" for v in lv), effect
    for law in (c3, c12):  # the CSMC's boundary layer chatters from 5 ms and from a delay of 5 samples
        assert rep.worst(rep.cell(rows, law, "sample_period", "0.005"), "tv_u1") > 1e3
        assert rep.worst(rep.cell(rows, law, "delay", "5"), "tv_u1") > 1e3
    assert rep.lowest(rows, "disturbance", "2 sin 3t + 1", "max_e") == c12
    assert all(r.max_e > rep.MAX_E_BAR for r in rows if r.effect == "disturbance")


def test_bars_and_winners_from_hand_made_rows():
    def row(law, lam, level, max_e, tv):
        return rm.Row(law, lam, "delay", level, None, 1e-3, "ok", max_e, max_e, 0.5, tv, 10.0)

    rows = [row("FTSMC", None, "1", 1e-6, 10.0), row("FTSMC", None, "2", 1e-5, 50.0),
            row("FTSMC", None, "10", 1e-3, 50.0), row("CSMC", 3.0, "1", 1e-7, 200.0),
            row("CSMC", 3.0, "2", 1e-7, 3.0), row("CSMC", 3.0, "10", 1e-7, 3.0)]
    assert rep.largest_within_bars(rows, "FTSMC", "delay") == "2"
    assert rep.largest_within_bars(rows, "CSMC lambda=3", "delay") is None  # fails at the first
    assert rep.lowest(rows, "delay", "1", "max_e") == "CSMC lambda=3"
    assert rep.lowest(rows, "delay", "1", "tv_u1") == "FTSMC"
    rows.append(dataclasses.replace(rows[0], level="5", status="diverged", max_e=None, tv_u1=None))
    assert rep.largest_within_bars(rows, "FTSMC", "delay") == "2"
    assert rep.worst(rep.cell(rows, "FTSMC", "delay", "5"), "max_e") == np.inf



def test_readme_and_docs_show_the_committed_plots():
    root = Path(__file__).resolve().parents[1]
    readme = (root / "README.md").read_text()
    for name in ("robustness_effects.png", "robustness_u1_h0.01.png"):
        assert f"docs/{name}" in readme and (root / "docs" / name).is_file()


def test_the_command_refuses_a_missing_fmu(tmp_path, capsys):
    from tcipc.cli import robustness

    assert robustness.main(["--plant", str(tmp_path / "none.fmu"), "--results", str(tmp_path)]) == 2
    assert "none.fmu: no such FMU" in capsys.readouterr().err
    assert not (tmp_path / "robustness.csv").exists()
