"""``tcipc-sweep-cluster-demo`` (``scripts/sweep-cluster-demo``): a sweep on a scheduler and two
worker processes that loses a worker, against a one-worker run."""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from tcipc.dask.cluster import ProcessCluster, workers_by_name
from tcipc.paths import DEFAULT_CONTROLLER, DEFAULT_PLANT


def comparable_csv(path: Path) -> list[list[str]]:
    """The CSV's rows without the wall-clock column ``wall_s``."""
    import csv

    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    drop = rows[0].index("wall_s")
    return [r[:drop] + r[drop + 1:] for r in rows]


def main(argv: Sequence[str] | None = None) -> int:
    """``tcipc-sweep-cluster-demo``: the sweep on a scheduler and two worker processes, one of
    them killed ``--kill-after`` seconds into the sweep and a new one started; then the same sweep
    on a one-worker ``LocalCluster``; the two CSVs must agree in every column but ``wall_s``."""
    ap = argparse.ArgumentParser(prog="tcipc-sweep-cluster-demo", description=(main.__doc__ or "").split(";")[0])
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
    local = subprocess.run([*sweep_cmd, "--workers", "1", "--out", str(where / "local.csv")], check=False)
    if local.returncode != 0:
        return 1
    print(f"LocalCluster, 1 worker: {time.perf_counter() - t1:.1f} s wall")
    a, b = comparable_csv(where / "cluster.csv"), comparable_csv(where / "local.csv")
    same = a == b
    print(f"{len(a) - 1} rows from the cluster, {len(b) - 1} from the LocalCluster: "
          + ("identical in every column but wall_s" if same else "DIFFERENT"))
    return 0 if same and killed else 1
