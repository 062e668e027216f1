"""Both engines, one meaning: the native master (tcipc._native, on rust-fmi) and the fmpy master
make the same FMI calls with the same arguments in the same order, so ``tcipc-cosim --engine
native`` and ``--engine fmpy`` write byte-identical trajectory files and the same metrics (a
Discard's status, time and message included), for FMI 2.0 and FMI 3.0 FMUs; the sweep's and the
comparison's rows agree to the bit too."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from tcipc.cli import cosim
from tcipc.fmi import FMIError, Slave
from tcipc.sim.metrics import run_metrics
from tcipc.sim.native import NativePair
from tcipc.sim.scenario import Scenario
from tcipc.studies.compare import design as cmp_design
from tcipc.studies.compare import run as cmp
from tcipc.studies.sweep import design as sw_design
from tcipc.studies.sweep import run as sw

ROOT = Path(__file__).resolve().parents[1]

SCENARIOS = {
    "paper": [],
    "sine": ["--ref", "sine", "--ref-amp", "0.2", "0.1", "--ref-freq", "2", "1"],
    "disturbed": ["--set", "plant.d1=3", "--set", "plant.d2=-2"],
    "mismatch": ["--law", "CSMC", "--set", "plant.m=12", "--set", "plant.l=0.6"],
    "jacobi": ["--order", "jacobi", "--x0", "0.2", "0", "-0.1", "0.3"],
    # U_max = 1 N m lets the pendulums fall: the plant's divergence check discards a step
    "diverging": ["--law", "CSMC", "--x0", "3", "50", "-3", "-50", "--set", "controller.U_max=1",
                  "--step", "1e-2"],
}


def _run(engine: str, args: list[str], out: Path) -> tuple[int, bytes, dict]:
    code = cosim.main(["--engine", engine, "--quiet", "--out", str(out / f"{engine}.csv"),
                      "--metrics", str(out / f"{engine}.json"), *args])
    metrics = json.loads((out / f"{engine}.json").read_text())
    metrics.pop("wall_time_s")
    return code, (out / f"{engine}.csv").read_bytes(), metrics


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
@pytest.mark.parametrize("name", list(SCENARIOS))
def test_cosim_writes_the_same_files_on_both_engines(name, version, plant_fmu, controller_fmu, tmp_path):
    folder = plant_fmu.parent / "fmi3" if version == "fmi3" else plant_fmu.parent
    args = ["--plant", str(folder / plant_fmu.name), "--controller", str(folder / controller_fmu.name),
            *SCENARIOS[name]]
    native = _run("native", args, tmp_path)
    fmpy = _run("fmpy", args, tmp_path)
    assert native[0] == fmpy[0] == (3 if name == "diverging" else 0)
    assert native[1] == fmpy[1], "the trajectory files differ"
    assert native[2] == fmpy[2]
    if name == "diverging":
        m = native[2]
        assert not m["ok"] and 0 < m["steps"] < 1000
        assert m["message"].startswith(f"plant: {version}DoStep at t=") and "Discard" in m["message"], m
        assert "diverged" in m["message"]


def test_the_console_script_writes_byte_identical_files(tmp_path):
    """``tcipc-cosim`` as users call it, in a process of its own per engine."""
    exe = ROOT / ".venv" / "bin" / "tcipc-cosim"
    for engine in ("native", "fmpy"):
        subprocess.run([str(exe), "--engine", engine, "--quiet", "--out", str(tmp_path / f"{engine}.csv")],
                       check=True, cwd=ROOT, timeout=300)
    a, b = (tmp_path / "native.csv").read_bytes(), (tmp_path / "fmpy.csv").read_bytes()
    assert len(a.splitlines()) == 10002 and a == b


def test_an_fmu_error_raises_with_the_fmus_message(plant_fmu, controller_fmu):
    with NativePair(plant_fmu, controller_fmu) as pair:
        with pytest.raises(FMIError, match="zeta = 0 is outside") as err:
            pair.run(Scenario(stop=0.1, controller_params={"zeta": 0.0}))
        assert err.value.instance == "controller" and err.value.status == 3
        assert pair.run(Scenario(stop=0.1)).ok  # fmi2Reset recovers the instances


def test_the_sweeps_disturbed_runs_give_the_same_rows(plant_fmu, controller_fmu):
    samples = sw_design.make_samples(4, seed=3)
    args = (sw_design.LAWS, 2.0, 1e-3, "gauss-seidel", 1.0, 1e-2, plant_fmu.read_bytes(), controller_fmu.read_bytes())
    rows = {e: sw.run_batch(samples, *args, engine=e) for e in ("native", "fmpy")}
    for r in rows["native"] + rows["fmpy"]:
        r.pop("wall_s")
    assert rows["native"] == rows["fmpy"]
    assert all(r["ok"] for r in rows["native"])


def test_the_comparisons_fallen_runs_end_alike(plant_fmu, controller_fmu):
    """A run stopped once an angle error passes ``fallen`` (checked every 0.25 s) ends at the
    same row on both engines."""
    sc = Scenario(stop=4.0, step=1e-3, law="CSMC", x0=(1.5, 3.0, -1.5, -3.0), controller_params={"U_max": 5.0})
    with NativePair(plant_fmu, controller_fmu) as pair, Slave(plant_fmu, "plant") as p, \
            Slave(controller_fmu, "controller") as c:
        ends = []
        for fallen in (0.5, 1e3):
            a = pair.run(sc, fallen=fallen)
            b = cmp.run_until_fallen(p, c, sc, fallen)
            assert (a.ok, a.n_done, a.message) == (b.ok, b.n_done, b.message)
            assert np.array_equal(a.data, b.data, equal_nan=True)
            ends.append(a)
    assert ends[0].message.startswith("fallen: an angle error beyond 0.5 rad") and ends[0].n_done % 250 == 0
    assert ends[1].message.startswith("fallen: an angle error beyond 1000 rad")
    assert ends[0].n_done < ends[1].n_done < sc.n_steps()


def _same(a: dict, b: dict) -> bool:
    """Equal values, NaN equal to NaN (an all-NaN peak)."""
    return a.keys() == b.keys() and all(
        a[k] == b[k] or (isinstance(a[k], float) and isinstance(b[k], float) and np.isnan(a[k]) and np.isnan(b[k]))
        for k in a)


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
def test_the_native_metrics_are_the_python_metrics(version, plant_fmu, controller_fmu):
    """``NativePair.metrics`` (computed in Rust, no trajectory) equals ``tcipc.sim.metrics.run_metrics``
    (the definition) on the same run's trajectory, value for value, on disturbed sweep runs
    with wide ranges (settled, unsettled and discarded ones), the comparison's fallen runs and
    two tails each."""
    folder = plant_fmu.parent / "fmi3" if version == "fmi3" else plant_fmu.parent
    plant, controller = folder / plant_fmu.name, folder / controller_fmu.name
    wide = sw_design.Ranges(theta=1.5, dtheta=3.0, mismatch=0.5, dist_max=60.0)
    seen = {"failed": 0, "unsettled": 0, "settled": 0}
    with NativePair(plant, controller) as pair:
        nominal = {n: float(pair.controller.var(n).start) for n in sw_design.MISMATCHED}
        runs = []
        for s in sw_design.make_samples(20, seed=5, ranges=wide):
            for law in sw_design.LAWS:
                sc = sw.scenario_for(s, law, 3.0, 1e-3, "gauss-seidel", nominal)
                runs.append((sc, (("d1", "d2"), sw.disturbance_table(s, sw.grid(sc))), None))
        for x0, fallen in (((1.5, 3.0, -1.5, -3.0), 0.5), ((0.3, 0.2, -0.3, 0.1), cmp_design.FALLEN)):
            sc = Scenario(stop=2.0, step=1e-3, law="CSMC", x0=x0, controller_params={"U_max": 5.0})
            runs.append((sc, None, fallen))
        for sc, inputs, fallen in runs:
            for tail in (0.5, 1.5):
                native = pair.metrics(sc, tail, inputs, fallen=fallen)
                oracle = run_metrics(pair.run(sc, inputs, fallen=fallen), tail)
                assert _same(native, oracle), (sc, native, oracle)
            seen["failed" if not native["ok"] else "unsettled" if native["settle_1e-3"] is None else "settled"] += 1
    assert all(n > 0 for n in seen.values()), seen


def test_a_pairs_earlier_runs_leave_nothing_in_the_next(plant_fmu, controller_fmu):
    """The pair keeps its data array from run to run: a run that ends early (fallen, a
    Discard) after longer completed ones gives the rows of a fresh pair, NaN after its end."""
    long = Scenario(stop=3.0, step=1e-3, law="CSMC", x0=(0.3, 0.2, -0.3, 0.1))
    fell = Scenario(stop=2.0, step=1e-3, law="CSMC", x0=(1.5, 3.0, -1.5, -3.0), controller_params={"U_max": 5.0})
    diverging = Scenario(stop=5.0, step=1e-2, law="CSMC", x0=(3.0, 50.0, -3.0, -50.0),
                         controller_params={"U_max": 1.0})
    with NativePair(plant_fmu, controller_fmu) as used:
        for sc, fallen in ((fell, 0.5), (diverging, None)):
            used.run(long)
            a = used.run(sc, fallen=fallen)
            with NativePair(plant_fmu, controller_fmu) as fresh:
                b = fresh.run(sc, fallen=fallen)
            assert not a.ok and a.n_done < sc.n_steps()
            assert (a.ok, a.n_done, a.message) == (b.ok, b.n_done, b.message)
            assert np.array_equal(a.data, b.data, equal_nan=True)
            assert np.isnan(a["theta1"][a.n_done + 1:]).all() and np.isnan(a["U1"][a.n_done + 1:]).all()
