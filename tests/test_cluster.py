"""scripts/sweep on a Dask cluster of separate processes, started as a user starts them
(``dask scheduler``, ``dask worker``, in a directory of their own, not a LocalCluster): a worker
killed with SIGKILL mid-sweep and another started lose no row and change none; and a cluster
whose environment has the dependencies but not this package runs the sweep with --ship-code (on
the fmpy engine: the native one comes with the installed package, the wheel, which the first
test's scheduler and workers run).
Every process a test starts is ended when it ends, also when it fails."""

from __future__ import annotations

import os
import subprocess
import sys
import sysconfig
import time
from pathlib import Path

import pytest
from dask.distributed import Client

from tcipc.dask.cluster import ProcessCluster, workers_by_name
from tcipc.studies.sweep import aggregate as sweep_aggregate
from tcipc.studies.sweep import design as sweep_design
from tcipc.studies.sweep import run as sweep

ROOT = Path(__file__).resolve().parents[1]
SWEEP = str(ROOT / "scripts" / "sweep")
#: Small sweep: ~0.15 s a run on the fmpy engine, ~0.03 s on the native one, batches of one
#: sample (two runs), so that tasks are running when the worker dies and some are left for the
#: worker that joins (it starts in about 2 s).
SMALL = dict(stop=2.0, step=1e-3, tail=0.5, order="gauss-seidel", success_bound=1e-2)


def sweep_args(samples: int, seed: int, plant_fmu, controller_fmu, out: Path) -> list[str]:
    return ["--samples", str(samples), "--seed", str(seed), "--stop", str(SMALL["stop"]),
            "--tail", str(SMALL["tail"]), "--batch-size", "1", "--plant", str(plant_fmu),
            "--controller", str(controller_fmu), "--out", str(out), "--plots", "none", "--quiet"]


def comparable(rows):
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]


def local_rows(samples, plant_fmu, controller_fmu):
    """The same rows computed in this process, without Dask."""
    return sweep.run_batch(samples, sweep_design.LAWS, SMALL["stop"], SMALL["step"], SMALL["order"], SMALL["tail"],
                           SMALL["success_bound"], Path(plant_fmu).read_bytes(), Path(controller_fmu).read_bytes())


def wait_for(condition, timeout: float, what: str, interval: float = 0.02):
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(interval)


def bare_env(venv: Path) -> tuple[str, dict[str, str]]:
    """A virtual environment that sees this one's site-packages (fmpy, numpy, dask) as a plain
    directory, so that their .pth files, among them the editable install of tcipc, are not
    read: the dependencies import, the package does not (until installed there)."""
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = str(venv / "bin" / "python")
    site = Path(subprocess.run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               capture_output=True, text=True, check=True).stdout.strip())
    (site / "dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return python, dict(os.environ, PYTHONSAFEPATH="1")  # nor from the current directory


@pytest.fixture
def env_with_the_wheel(tmp_path):
    """Workers as the README prepares them: the wheel of scripts/wheel installed (with the native
    engine inside) in an environment of their own, run outside the checkout."""
    wheels = sorted((ROOT / "dist").glob("tcipc-*.whl"))
    assert len(wheels) == 1, f"expected one wheel in dist/ (scripts/wheel) but found {wheels}"
    python, env = bare_env(tmp_path / "workers")
    subprocess.run([sys.executable, "-m", "pip", "--python", python, "install", "--disable-pip-version-check",
                    "-q", "--no-deps", "--no-index", str(wheels[0])], check=True, timeout=300)
    where = subprocess.run([python, "-c", "import tcipc._native, tcipc; print(tcipc.__file__)"], cwd=tmp_path,
                           env=env, capture_output=True, text=True, check=True).stdout.strip()
    assert Path(where).is_relative_to(tmp_path / "workers"), where
    return python, env


def test_a_killed_worker_loses_no_row_and_a_new_worker_takes_work(tmp_path, plant_fmu, controller_fmu,
                                                                   env_with_the_wheel):
    """On the native engine (the default), the scheduler and workers running the installed wheel."""
    python, env = env_with_the_wheel
    samples = sweep_design.make_samples(150, seed=9)
    out = tmp_path / "cluster.csv"
    with ProcessCluster(tmp_path / "cluster", dask=[python, "-m", "dask"], env=env) as cluster:
        address = cluster.start_scheduler()
        cluster.start_worker("a")
        cluster.start_worker("b")
        with Client(address) as monitor:
            monitor.wait_for_workers(2, timeout=60)
            names = workers_by_name(monitor)
            run = cluster.popen("sweep", [SWEEP, "--scheduler", address,
                                          *sweep_args(150, 9, plant_fmu, controller_fmu, out)])

            def running_on(worker: str) -> bool:
                return any(str(k).startswith("run_batch") for k in monitor.processing().get(worker, ()))

            wait_for(lambda: running_on(names["a"]) and running_on(names["b"]), 60, "batches on both workers")
            cluster.kill("a")  # mid-batch: its running and its finished-but-unfetched work are lost
            cluster.start_worker("c")
            wait_for(lambda: "c" in workers_by_name(monitor) or run.poll() is not None, 60, "worker c")
            assert run.poll() is None, "the sweep ended before worker c joined: make it longer"
            c = workers_by_name(monitor)["c"]
            took: list[bool] = []

            def c_busy_or_done() -> bool:
                if running_on(c):
                    took.append(True)
                return bool(took) or run.poll() is not None

            wait_for(c_busy_or_done, 60, "a batch on worker c")
            assert took, "worker c never ran a batch: the scheduler did not hand it queued work"
            assert run.wait(timeout=120) == 0, cluster.log("sweep")
    rows = sweep_aggregate.read_csv(out)
    assert [(r["sample"], r["law"]) for r in rows] == [(s["sample"], law) for s in samples for law in sweep_design.LAWS]
    assert comparable(rows) == comparable(local_rows(samples, plant_fmu, controller_fmu))


@pytest.fixture
def env_without_the_package(tmp_path):
    """The dependencies without the package (:func:`bare_env`)."""
    python, env = bare_env(tmp_path / "bare")
    probe = subprocess.run([python, "-c", "import dask, distributed, fmpy, numpy\ntry:\n import tcipc\nexcept ImportError:\n pass\n"
                            "else:\n raise SystemExit('tcipc is importable')"], cwd=tmp_path, env=env,
                           capture_output=True, text=True)
    assert probe.returncode == 0, probe.stdout + probe.stderr
    return python, env


def test_ship_code_runs_on_a_cluster_without_the_package(tmp_path, plant_fmu, controller_fmu, env_without_the_package):
    python, env = env_without_the_package
    samples = sweep_design.make_samples(3, seed=2)
    with ProcessCluster(tmp_path / "cluster", dask=[python, "-m", "dask"], env=env) as cluster:
        address = cluster.start_scheduler()
        cluster.start_worker("w")
        with Client(address) as monitor:
            monitor.wait_for_workers(1, timeout=60)
        args = sweep_args(3, 2, plant_fmu, controller_fmu, tmp_path / "a.csv")
        refused = subprocess.run([SWEEP, "--scheduler", address, *args], capture_output=True, text=True, timeout=120)
        assert refused.returncode == 1 and "--ship-code" in refused.stderr, refused.stderr
        shipped = subprocess.run([SWEEP, "--scheduler", address, "--ship-code", *args],
                                 capture_output=True, text=True, timeout=120)
        assert shipped.returncode == 0, shipped.stderr + cluster.log("w")
        with Client(address) as monitor:
            # the three batches ran on one instance pair: the worker plugin's cache outlives the
            # tasks, whose code (and module globals) came by value with each
            pairs = monitor.run(lambda dask_worker: len(dask_worker.plugins["tcipc-fmu-cache"].cache))
        assert list(pairs.values()) == [1]
    assert comparable(sweep_aggregate.read_csv(tmp_path / "a.csv")) == comparable(local_rows(samples, plant_fmu, controller_fmu))
