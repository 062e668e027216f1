"""tcipc.studies.sweep (scripts/sweep): samples, the disturbed master, per-run metrics, and the Dask
execution (same seed, same results on 1 and on 2 workers; the CLI's CSV and plots). A cluster of
separate processes, with a lost worker: tests/test_cluster.py."""

from __future__ import annotations

import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

from tcipc.dask import workers
from tcipc.sim.master import run_scenario
from tcipc.sim.scenario import Scenario
from tcipc.studies.sweep import aggregate as sweep_aggregate
from tcipc.studies.sweep import design as sweep_design
from tcipc.studies.sweep import run as sweep

ROOT = Path(__file__).resolve().parents[1]
SWEEP = str(ROOT / "scripts" / "sweep")
#: Small sweep of the tests: short runs, so that the whole file stays well under a minute.
SMALL = dict(stop=1.0, step=1e-3, tail=0.5)


def comparable(rows):
    """Rows without the wall time, the only column that may differ between sweeps."""
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]


# --------------------------------------------------------------------------------------------
# Samples
# --------------------------------------------------------------------------------------------

def test_samples_follow_the_seed_and_stay_in_their_ranges():
    a = sweep_design.make_samples(50, seed=7)
    assert a == sweep_design.make_samples(50, seed=7)
    assert a != sweep_design.make_samples(50, seed=8)
    assert sweep_design.make_samples(10, seed=7) == a[:10]  # sample i does not depend on n
    r = sweep_design.Ranges()
    for s in a:
        for name in sweep_design.MISMATCHED:
            assert abs(s[f"f_{name}"] - 1.0) <= r.mismatch
        assert s["mismatch"] == max(abs(s[f"f_{n}"] - 1.0) for n in sweep_design.MISMATCHED)
        assert abs(s["theta1_0"]) <= r.theta and abs(s["dtheta2_0"]) <= r.dtheta
        assert 0 <= s["A1"] <= r.dist_max and r.dist_freq[0] <= s["w2"] <= r.dist_freq[1]
    # the draws cover the +-20 % range, not a corner of it
    f = np.array([s["f_m"] for s in a])
    assert f.min() < 0.9 and f.max() > 1.1
    with pytest.raises(ValueError):
        sweep_design.make_samples(-1, seed=0)


# --------------------------------------------------------------------------------------------
# One run
# --------------------------------------------------------------------------------------------

def test_without_disturbance_the_disturbed_master_is_the_master(slaves):
    plant, ctrl = slaves
    sc = Scenario(stop=1.0, step=1e-3)
    ref = run_scenario(plant, ctrl, sc)
    for s in (plant, ctrl):
        s.reset()
        s.used = False
    loop = sweep.DisturbedLoop(plant, ctrl, sc, np.zeros((sc.n_steps() + 1, 2)))
    loop.initialize()
    loop.advance()
    loop.finish()
    res = loop.result()
    assert np.array_equal(res.data, ref.data, equal_nan=True)


def test_a_disturbance_moves_its_pendulum_and_is_held_over_each_step(slaves):
    """d1 = const is the same as setting d1 as a parameter-like input before the run: the
    hold of d(t_n) over each step is then exact, so the two runs agree to the last bit."""
    plant, ctrl = slaves
    sc_const = Scenario(stop=1.0, step=1e-3, plant_params={"d1": 2.0})
    ref = run_scenario(plant, ctrl, sc_const)
    for s in (plant, ctrl):
        s.reset()
        s.used = False
    table = np.zeros((sc_const.n_steps() + 1, 2))
    table[:, 0] = 2.0
    loop = sweep.DisturbedLoop(plant, ctrl, sc_const, table)
    loop.initialize()
    loop.advance()
    loop.finish()
    assert np.array_equal(loop.result().data, ref.data, equal_nan=True)
    calm = run_scenario(plant, ctrl, Scenario(stop=1.0, step=1e-3))
    assert np.max(np.abs(ref["theta1"] - calm["theta1"])) > 1e-5
    with pytest.raises(ValueError, match="disturbance table"):
        sweep.DisturbedLoop(plant, ctrl, sc_const, np.zeros((3, 2)))


def test_metrics_of_a_run(plant_fmu, controller_fmu):
    """Metrics against their definitions, recomputed here from the trajectories."""
    sample = sweep_design.make_samples(1, seed=3)[0]
    plant_b, ctrl_b = Path(plant_fmu).read_bytes(), Path(controller_fmu).read_bytes()
    (row,) = sweep.run_batch([sample], ("FTSMC",), 2.0, 1e-3, "gauss-seidel", 0.5, 1e-2, plant_b, ctrl_b)
    plant, ctrl = workers.worker_cache().get(plant_b, ctrl_b)  # the instances run_batch used
    nominal = {n: float(ctrl.var(n).start) for n in sweep_design.MISMATCHED}
    assert nominal == {"m": 10.0, "M": 10.0, "l": 1.0, "k": 1.0}
    sc = sweep.scenario_for(sample, "FTSMC", 2.0, 1e-3, "gauss-seidel", nominal)
    assert sc.plant_params["m"] == pytest.approx(10.0 * sample["f_m"])
    for s in (plant, ctrl):
        s.reset()
        s.used = False
    loop = sweep.DisturbedLoop(plant, ctrl, sc, sweep.disturbance_table(sample, sweep.grid(sc)))
    loop.initialize()
    loop.advance()
    loop.finish()
    res = loop.result()
    t = res.time
    err = np.maximum(np.abs(res["e1"]), np.abs(res["e2"]))
    assert row["peak_abs_U"] == np.max(np.abs(np.concatenate([res["U1"], res["U2"]])))
    assert row["ultimate_bound"] == np.max(err[t >= 1.5 - 1e-12])
    below = np.nonzero(err >= 1e-2)[0]
    assert row["settle_1e-2"] == pytest.approx(t[below[-1] + 1])
    assert row["success"] == (row["ok"] and row["ultimate_bound"] < 1e-2)
    assert row["law"] == "FTSMC" and row["sample"] == 0


def test_a_run_the_fmu_refuses_is_a_failed_row_not_a_failed_batch(plant_fmu, controller_fmu):
    """A negative pendulum mass: the plant answers fmi2Error; the batch goes on, on fresh
    instances, and the next sample's row equals that of a batch without the bad one."""
    good = sweep_design.make_samples(2, seed=4)[1]
    bad = dict(good, sample=0, f_m=-1.0)
    plant_b, ctrl_b = Path(plant_fmu).read_bytes(), Path(controller_fmu).read_bytes()
    args = (("CSMC",), 0.5, 1e-3, "gauss-seidel", 0.25, 1e-2, plant_b, ctrl_b)
    failed, after = sweep.run_batch([bad, good], *args)
    assert not failed["ok"] and not failed["success"] and failed["peak_abs_U"] is None
    assert "fmi2Error" in failed["message"] and "plant" in failed["message"], failed["message"]
    (alone,) = sweep.run_batch([good], *args)
    assert after["ok"] and comparable([after]) == comparable([alone])


# --------------------------------------------------------------------------------------------
# On Dask
# --------------------------------------------------------------------------------------------

def _cached_pairs(dask_worker) -> int:
    """The worker's instance pairs of the engine that ran (the native one by default)."""
    plugin = dask_worker.plugins[workers.PLUGIN]
    return len(plugin.native) if plugin.native is not None else len(plugin.cache)


def _sweep_on(n_workers, samples, plant_fmu, controller_fmu, batch_size=None):
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        rows = sweep.run_sweep(samples, client=client, plant=plant_fmu, controller=controller_fmu,
                               batch_size=batch_size, **SMALL)
        # each worker process instantiated the FMUs once, whatever its number of batches
        counts = client.run(_cached_pairs)
    return rows, counts


def test_same_seed_same_results_on_one_and_on_two_workers(plant_fmu, controller_fmu):
    samples = sweep_design.make_samples(6, seed=11)
    one, counts1 = _sweep_on(1, samples, plant_fmu, controller_fmu)
    two, counts2 = _sweep_on(2, samples, plant_fmu, controller_fmu, batch_size=1)
    assert [(r["sample"], r["law"]) for r in one] == [(i, law) for i in range(6) for law in sweep_design.LAWS]
    assert comparable(one) == comparable(two)
    assert list(counts1.values()) == [1]
    assert all(c <= 1 for c in counts2.values()) and sum(counts2.values()) >= 1
    # the batches ran on instances that had run other samples before: fmi2Reset made that moot
    assert all(r["ok"] for r in one)


def test_the_fmi3_fmus_and_a_mixed_pair_give_the_fmi2_rows(plant_fmu, controller_fmu):
    """The sweep runs FMI 3.0 FMUs (fmpy's FMU3Slave) and mixed versions: the same model code,
    so the same rows, disturbances set through fmi3SetFloat64 included."""
    fmi3 = plant_fmu.parent / "fmi3"
    samples = sweep_design.make_samples(2, seed=5)
    fmi2_rows, _ = _sweep_on(1, samples, plant_fmu, controller_fmu)
    fmi3_rows, _ = _sweep_on(1, samples, fmi3 / plant_fmu.name, fmi3 / controller_fmu.name)
    mixed_rows, _ = _sweep_on(1, samples, fmi3 / plant_fmu.name, controller_fmu)
    assert all(r["ok"] for r in fmi2_rows) and len(fmi2_rows) == 2 * len(sweep_design.LAWS)
    assert comparable(fmi3_rows) == comparable(fmi2_rows)
    assert comparable(mixed_rows) == comparable(fmi2_rows)


def test_cli_on_an_existing_scheduler_writes_csv_and_plots(tmp_path, plant_fmu, controller_fmu):
    from dask.distributed import LocalCluster

    args = ["--samples", "3", "--seed", "5", "--stop", "1", "--tail", "0.5", "--plant", str(plant_fmu),
            "--controller", str(controller_fmu)]
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        out = subprocess.run([SWEEP, *args,
                              "--scheduler", cluster.scheduler_address, "--out", str(tmp_path / "a.csv")],
                             capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "6 runs (3 samples x 2 laws" in out.stdout
    rows = sweep_aggregate.read_csv(tmp_path / "a.csv")
    assert len(rows) == 6
    for name in ("sweep_settling.png", "sweep_success.png", "sweep_peak_u.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
    # the same sweep in this process, on a fresh LocalCluster, gives the CSV's values
    direct, _ = _sweep_on(1, sweep_design.make_samples(3, seed=5), plant_fmu, controller_fmu)
    for a, b in zip(comparable(rows), comparable(direct)):
        for k, v in a.items():
            if isinstance(v, float):
                assert v == b[k] or (math.isnan(v) and math.isnan(b[k])), k
            else:
                assert v == b[k], k


def test_cli_refuses_a_bad_grid():
    out = subprocess.run([SWEEP, "--stop", "1", "--step", "0.3"],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and "integer" in out.stderr
