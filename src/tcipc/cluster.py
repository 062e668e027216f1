"""A Dask cluster of separate processes, started the way a user starts one (``dask scheduler``,
``dask worker``, each its own process, in a directory of its own), with workers that can be
killed and started while a sweep runs; and ``tcipc-sweep-cluster-demo``
(``scripts/sweep-cluster-demo``): a sweep that loses a worker, against a one-worker run.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Sequence

from .paths import DEFAULT_CONTROLLER, DEFAULT_PLANT


def dask_command() -> list[str]:
    """``dask`` of this interpreter's environment."""
    return [sys.executable, "-m", "dask"]


class ProcessCluster:
    """A scheduler and workers as child processes, logs in ``directory``; :meth:`close` (or the
    end of a ``with`` block) ends every process it started, whatever happened."""

    def __init__(self, directory: Path, dask: Sequence[str] | None = None, env: dict | None = None):
        self.dir = Path(directory)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.dask = list(dask or dask_command())
        self.env = env
        self.procs: dict[str, subprocess.Popen] = {}
        self.address: str | None = None

    def popen(self, name: str, cmd: Sequence[str], **kwargs) -> subprocess.Popen:
        """Starts ``cmd`` in the cluster's directory (output to ``name.log``), ended by :meth:`close`."""
        log = open(self.dir / f"{name}.log", "wb")
        kwargs.setdefault("env", self.env)
        proc = subprocess.Popen(list(cmd), cwd=self.dir, stdout=log, stderr=subprocess.STDOUT, **kwargs)
        log.close()
        self.procs[name] = proc
        return proc

    def start_scheduler(self, timeout: float = 60.0) -> str:
        """Starts ``dask scheduler`` on a free local port; returns its address."""
        file = self.dir / "scheduler.json"
        proc = self.popen("scheduler", [*self.dask, "scheduler", "--host", "127.0.0.1", "--port", "0",
                                        "--no-dashboard", "--scheduler-file", str(file)])
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if proc.poll() is not None:
                raise RuntimeError(f"dask scheduler exited with {proc.returncode}: {self.log('scheduler')}")
            try:
                self.address = json.loads(file.read_text())["address"]
                return self.address
            except (OSError, ValueError, KeyError):
                time.sleep(0.1)
        raise TimeoutError(f"dask scheduler did not start in {timeout} s: {self.log('scheduler')}")

    def start_worker(self, name: str) -> subprocess.Popen:
        """Starts ``dask worker`` (one thread: the step loop holds the GIL; no nanny, so that
        killing the process loses the worker, as a lost machine does)."""
        assert self.address is not None, "start_scheduler() first"
        return self.popen(name, [*self.dask, "worker", self.address, "--name", name, "--nthreads", "1",
                                 "--no-nanny", "--local-directory", str(self.dir / f"{name}-space")])

    def kill(self, name: str):
        """SIGKILL: no goodbye to the scheduler, its tasks and data lost."""
        proc = self.procs[name]
        proc.send_signal(signal.SIGKILL)
        proc.wait()

    def log(self, name: str) -> str:
        path = self.dir / f"{name}.log"
        return path.read_text(errors="replace")[-2000:] if path.exists() else ""

    def close(self):
        for proc in self.procs.values():
            if proc.poll() is None:
                proc.terminate()
        for proc in self.procs.values():
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def workers_by_name(client) -> dict[str, str]:
    """Worker name -> address, as the scheduler knows them."""
    info = client.scheduler_info(n_workers=-1)["workers"]
    return {w["name"]: addr for addr, w in info.items()}


def comparable_csv(path: Path) -> list[list[str]]:
    """The CSV's rows without the wall-clock column ``wall_s``."""
    import csv

    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    drop = rows[0].index("wall_s")
    return [r[:drop] + r[drop + 1:] for r in rows]


def demo(argv: Sequence[str] | None = None) -> int:
    """``tcipc-sweep-cluster-demo``: the sweep on a scheduler and two worker processes, one of
    them killed ``--kill-after`` seconds into the sweep and a new one started; then the same sweep
    on a one-worker ``LocalCluster``; the two CSVs must agree in every column but ``wall_s``."""
    ap = argparse.ArgumentParser(prog="tcipc-sweep-cluster-demo", description=demo.__doc__.split(";")[0])
    ap.add_argument("--samples", type=int, default=500)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--stop", type=float, default=10.0)
    ap.add_argument("--kill-after", type=float, default=12.0, help="seconds into the sweep [s]")
    ap.add_argument("--dir", default=None, help="working directory (default: a new temporary one)")
    ap.add_argument("--plant", default=str(DEFAULT_PLANT))
    ap.add_argument("--controller", default=str(DEFAULT_CONTROLLER))
    args = ap.parse_args(argv)
    import tempfile

    from dask.distributed import Client

    where = Path(args.dir or tempfile.mkdtemp(prefix="tcipc-cluster-"))
    sweep_cmd = [str(Path(sys.executable).with_name("tcipc-sweep")), "--samples", str(args.samples),
                 "--seed", str(args.seed), "--stop", str(args.stop), "--plant", str(Path(args.plant).resolve()),
                 "--controller", str(Path(args.controller).resolve()), "--plots", "none", "--quiet"]
    print(f"load before: {os.getloadavg()[0]:.2f} (1-min average), directory {where}")
    with ProcessCluster(where / "cluster") as cluster:
        address = cluster.start_scheduler()
        for name in ("worker-1", "worker-2"):
            cluster.start_worker(name)
        with Client(address) as client:
            client.wait_for_workers(2, timeout=120)
            t0 = time.perf_counter()
            sweep = cluster.popen("sweep", [*sweep_cmd, "--scheduler", address,
                                            "--out", str(where / "cluster.csv")])
            while sweep.poll() is None and time.perf_counter() - t0 < args.kill_after:
                time.sleep(0.05)
            killed = sweep.poll() is None
            if killed:
                cluster.kill("worker-1")
                print(f"{time.perf_counter() - t0:.1f} s: SIGKILL worker-1; starting worker-3")
                cluster.start_worker("worker-3")
                while sweep.poll() is None and "worker-3" not in workers_by_name(client):
                    time.sleep(0.05)
                if "worker-3" in workers_by_name(client):
                    print(f"{time.perf_counter() - t0:.1f} s: worker-3 joined")
                    new = workers_by_name(client)["worker-3"]
                    while sweep.poll() is None and not client.processing().get(new):
                        time.sleep(0.05)
                    if sweep.poll() is None:
                        print(f"{time.perf_counter() - t0:.1f} s: worker-3 runs a batch")
            sweep.wait()
            wall = time.perf_counter() - t0
    if sweep.returncode != 0:
        print(f"sweep failed ({sweep.returncode}):\n{cluster.log('sweep')}", file=sys.stderr)
        return 1
    print(f"cluster sweep: {wall:.1f} s wall (from its start to its CSV), "
          f"{'a worker killed' if killed else 'done before the kill'}; load after: {os.getloadavg()[0]:.2f}")
    t1 = time.perf_counter()
    local = subprocess.run([*sweep_cmd, "--workers", "1", "--out", str(where / "local.csv")])
    if local.returncode != 0:
        return 1
    print(f"LocalCluster, 1 worker: {time.perf_counter() - t1:.1f} s wall")
    a, b = comparable_csv(where / "cluster.csv"), comparable_csv(where / "local.csv")
    same = a == b
    print(f"{len(a) - 1} rows from the cluster, {len(b) - 1} from the LocalCluster: "
          + ("identical in every column but wall_s" if same else "DIFFERENT"))
    return 0 if same and killed else 1
