"""``tcipc-sweep``: the Monte Carlo sweep's command line (:mod:`tcipc.studies.sweep`)."""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from tcipc.paths import DEFAULT_CONTROLLER, DEFAULT_PLANT, RESULTS
from tcipc.sim.native import ENGINES
from tcipc.sim.scenario import EXCHANGE_ORDERS, Scenario
from tcipc.studies.sweep import aggregate, design
from tcipc.studies.sweep import plots as sweep_plots
from tcipc.studies.sweep import run as sweep


def sweep_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="tcipc-sweep",
                                 description="Monte Carlo robustness study of the closed loop (FTSMC and "
                                             "CSMC) on dask.distributed: samples of the initial state, of the "
                                             "plant's m, M, l, k against the controller's nominal values and of "
                                             "sine disturbances d1, d2; per-run metrics to CSV, plots.",
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--samples", type=int, default=500, help="Monte Carlo samples (each runs with every law)")
    ap.add_argument("--seed", type=int, default=1, help="seed of numpy's default_rng")
    ap.add_argument("--laws", nargs="+", choices=design.LAWS, default=list(design.LAWS))
    ap.add_argument("--stop", type=float, default=10.0, help="stop time [s]")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step h [s]")
    ap.add_argument("--order", choices=tuple(EXCHANGE_ORDERS), default="gauss-seidel")
    ap.add_argument("--theta", type=float, default=design.Ranges.theta, help="initial angles in [-THETA, THETA] rad")
    ap.add_argument("--dtheta", type=float, default=design.Ranges.dtheta, help="initial rates in [-DTHETA, DTHETA] rad/s")
    ap.add_argument("--mismatch", type=float, default=design.Ranges.mismatch,
                    help="plant m, M, l, k times factors in [1-R, 1+R] against the controller's nominal")
    ap.add_argument("--dist-max", type=float, default=design.Ranges.dist_max,
                    help="disturbance amplitudes A_i in [0, DIST_MAX] rad/s^2")
    ap.add_argument("--dist-freq", type=float, nargs=2, default=list(design.Ranges.dist_freq), metavar=("LO", "HI"),
                    help="disturbance angular frequencies in [LO, HI] rad/s")
    ap.add_argument("--tail", type=float, default=5.0, help="window of the ultimate error bound [s]")
    ap.add_argument("--success-bound", type=float, default=1e-2,
                    help="success: completed and max|e| over the tail window below this [rad]")
    ap.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="an existing Dask scheduler (e.g. tcp://host:8786) whose scheduler and workers "
                         "have this package installed; default: a LocalCluster")
    ap.add_argument("--ship-code", action="store_true",
                    help="send this package's code with every task (pickled by value), for a cluster "
                         "whose environment has its dependencies (fmpy, numpy, dask) but not the package")
    ap.add_argument("--engine", choices=ENGINES, default=None,
                    help="native: the Rust master (tcipc._native, which the workers import with the "
                         "package); fmpy: the Python master (the same rows); default native, fmpy "
                         "with --ship-code")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                    help="LocalCluster worker processes (one thread each)")
    ap.add_argument("--batch-size", type=int, default=None,
                    help="samples per task (default: about four tasks per worker)")
    ap.add_argument("--plant", default=str(DEFAULT_PLANT))
    ap.add_argument("--controller", default=str(DEFAULT_CONTROLLER))
    ap.add_argument("--out", default=str(RESULTS / "sweep.csv"), help="results CSV")
    ap.add_argument("--plots", default=None, metavar="DIR",
                    help="directory of the plots (default: beside --out); 'none' for no plots")
    ap.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """``tcipc-sweep``: the Monte Carlo study on Dask."""
    args = sweep_parser().parse_args(argv)
    try:
        Scenario(stop=args.stop, step=args.step).n_steps()
    except ValueError as exc:
        print(f"sweep: {exc}", file=sys.stderr)
        return 2
    for path in (args.plant, args.controller):
        if not Path(path).is_file():
            print(f"sweep: {path}: no such FMU (run scripts/package first?)", file=sys.stderr)
            return 2
    try:
        design.check_plant(Path(args.plant))
    except ValueError as exc:
        print(f"sweep: {exc}", file=sys.stderr)
        return 2
    ranges = design.Ranges(args.theta, args.dtheta, args.mismatch, args.dist_max, tuple(args.dist_freq))
    samples = design.make_samples(args.samples, args.seed, ranges)

    from dask.distributed import Client, LocalCluster

    t0 = time.perf_counter()
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        # the native engine steps without the GIL: worker threads in this process, no processes
        # to start; the fmpy master holds the GIL, so one process per worker
        native = (args.engine or ("fmpy" if args.ship_code else "native")) == "native"
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=not native,
                               dashboard_address=None)
        client = Client(cluster)
    t_ready = time.perf_counter()
    try:
        rows = sweep.run_sweep(samples, client=client, plant=Path(args.plant), controller=Path(args.controller),
                            laws=args.laws, stop=args.stop, step=args.step, order=args.order, tail=args.tail,
                            success_bound=args.success_bound, batch_size=args.batch_size,
                            progress=not args.quiet and sys.stderr.isatty(), ship=args.ship_code,
                            engine=args.engine or ("fmpy" if args.ship_code else "native"))
    except ValueError as exc:
        print(f"sweep: {exc}", file=sys.stderr)
        return 2
    except Exception as exc:
        # the scheduler unpickles the task graph, the workers the plugin and the tasks
        text = str(exc)
        if args.ship_code or not ("deserialization" in text or "No module named 'tcipc'" in text):
            raise
        print(f"sweep: the cluster cannot import the package tcipc ({text.splitlines()[0]}): install it "
              "in the scheduler's and the workers' environment, or pass --ship-code", file=sys.stderr)
        return 1
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    t_done = time.perf_counter()
    out = Path(args.out)
    aggregate.write_csv(rows, out)
    plots = []
    if (args.plots or "").lower() != "none":
        plots = sweep_plots.plot(rows, Path(args.plots) if args.plots else out.parent, args.laws, args.mismatch)
    if not args.quiet:
        n_workers = "scheduler " + args.scheduler if args.scheduler else f"{args.workers} local workers"
        print(f"{len(rows)} runs ({len(samples)} samples x {len(args.laws)} laws, {args.stop:g} s at "
              f"h={args.step:g}) on {n_workers}: {t_done - t_ready:.1f} s "
              f"(+{t_ready - t0:.1f} s cluster start); {out}")
        for law, s in aggregate.summary(rows, args.laws).items():
            def f(x: float | None) -> str:
                return "-" if x is None else f"{x:.3g}"
            print(f"  {law}: success {100 * s['success_rate']:.1f} %, settled to 1e-2 in {s['settled_1e-2']}, "
                  f"to 1e-3 in {s['settled_1e-3']} runs; settle 1e-2 median {f(s['settle_1e-2_median'])} s "
                  f"(p95 {f(s['settle_1e-2_p95'])}), 1e-3 median {f(s['settle_1e-3_median'])} s; "
                  f"peak |U| median {f(s['peak_abs_U_median'])} N.m (max {f(s['peak_abs_U_max'])}); "
                  f"ultimate bound median {f(s['ultimate_bound_median'])} rad")
        for p in plots:
            print(f"  plot: {p}")
    return 0


