"""The command lines: ``tcipc-cosim``, ``tcipc-sweep``, ``tcipc-experiment`` (and the
``scripts/`` wrappers of the same names)."""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import time
from pathlib import Path
from typing import Any, Sequence

from . import compare as cmp
from . import experiment as ex
from . import report
from . import robustness as robust
from . import sweep as sw
from .fmu import FMIError, Slave
from .master import BETA_SETS, EXCHANGE_ORDERS, PAPER_X0, Reference, Scenario, run_scenario
from .model_exchange import IntegratedPlant
from .native import ENGINES, NativePair
from .metrics import compute_metrics, fixed_time_reaching_bound, to_json
from .paths import DEFAULT_CONTROLLER, DEFAULT_PLANT, DOCS, RESULTS

# --------------------------------------------------------------------------------------------
# tcipc-cosim
# --------------------------------------------------------------------------------------------

def _parse_assignments(items: Sequence[str], what: str) -> dict[str, dict[str, str]]:
    out: dict[str, dict[str, str]] = {"plant": {}, "controller": {}}
    for item in items or []:
        lhs, sep, rhs = item.partition("=")
        fmu, dot, name = lhs.partition(".")
        if not sep or not dot or fmu not in out or not name:
            raise SystemExit(f"{what} expects plant.NAME=VALUE or controller.NAME=VALUE but was {item!r}")
        out[fmu][name.strip()] = rhs.strip()
    return out


def cosim_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="tcipc-cosim",
        description="Run a controller FMU and a plant FMU in closed loop (FMI 2.0 co-simulation, "
                    "docs/model.md 'Co-simulation semantics').")
    ap.add_argument("--plant", default=str(DEFAULT_PLANT), help="plant FMU (default: %(default)s)")
    ap.add_argument("--controller", default=str(DEFAULT_CONTROLLER), help="controller FMU (default: %(default)s)")
    ap.add_argument("--start", type=float, default=0.0, help="start time [s] (default 0)")
    ap.add_argument("--stop", type=float, default=10.0, help="stop time [s] (default 10)")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step h [s] (default 1e-3)")
    ap.add_argument("--law", choices=("FTSMC", "CSMC"), default="FTSMC")
    ap.add_argument("--beta", choices=tuple(BETA_SETS), default="consistent",
                    help="consistent: beta11=beta21=21/19, beta12=beta22=21/20 (the controller's "
                         "defaults); printed: the paper's print (swapped)")
    ap.add_argument("--x0", type=float, nargs=4, metavar=("THETA1", "DTHETA1", "THETA2", "DTHETA2"),
                    default=None,
                    help="initial plant state, set on the plant's parameters theta1_0, dtheta1_0, "
                         "theta2_0, dtheta2_0 (--map plant.theta1_0=NAME for other names); default: "
                         "the plant's own (for TcipcPlant the paper's, %s)" % " ".join(map(str, PAPER_X0)))
    ap.add_argument("--ref", choices=("zero", "sine"), default="zero",
                    help="references: zero, or yr_i = A_i sin(w_i t) with analytic derivatives")
    ap.add_argument("--ref-amp", type=float, nargs=2, default=[0.1, 0.1], metavar=("A1", "A2"),
                    help="sine amplitudes [rad] (default 0.1 0.1)")
    ap.add_argument("--ref-freq", type=float, nargs=2, default=[1.0, 1.0], metavar=("W1", "W2"),
                    help="sine angular frequencies [rad/s] (default 1 1)")
    ap.add_argument("--set", action="append", default=[], metavar="FMU.NAME=VALUE",
                    help="parameter override by name, e.g. plant.m=12, controller.law=CSMC, "
                         "controller.integral_start=on_manifold (repeatable; applied last)")
    ap.add_argument("--map", action="append", default=[], metavar="FMU.CANONICAL=ACTUAL",
                    help="variable-name mapping, e.g. plant.theta1=phi1 (repeatable)")
    ap.add_argument("--order", choices=tuple(EXCHANGE_ORDERS), default="gauss-seidel")
    ap.add_argument("--engine", choices=ENGINES, default="native",
                    help="native: the Rust master on rust-fmi (tcipc._native); fmpy: the Python master "
                         "on fmpy (the same rows to the bit; --plant-interface me always runs on it)")
    ap.add_argument("--plant-interface", choices=("cs", "me"), default="cs",
                    help="cs: the plant FMU steps itself (co-simulation); me: the master integrates it "
                         "through its Model Exchange interface with scipy's solve_ivp (default cs)")
    ap.add_argument("--plant-solver", default="DOP853",
                    help="solve_ivp method for --plant-interface me; BDF, Radau and LSODA use the "
                         "FMU's Jacobian (default DOP853)")
    ap.add_argument("--plant-rtol", type=float, default=1e-10, help="solve_ivp rtol for --plant-interface me")
    ap.add_argument("--plant-atol", type=float, default=1e-12, help="solve_ivp atol for --plant-interface me")
    ap.add_argument("--tolerance", type=float, default=None, help="tolerance passed to the plant's fmi2SetupExperiment")
    ap.add_argument("--out", default=None, help="trajectory CSV (e.g. results/run.csv)")
    ap.add_argument("--out-every", type=int, default=1, help="write every k-th row to the CSV")
    ap.add_argument("--metrics", default=None, help="metrics JSON (e.g. results/run.json)")
    ap.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    ap.add_argument("--fmi-logging", action="store_true", help="instantiate the FMUs with loggingOn=true")
    return ap


def scenario_from_args(args, sets: dict[str, dict[str, str]]) -> Scenario:
    return Scenario(
        start=args.start, stop=args.stop, step=args.step, law=args.law, beta=args.beta,
        x0=None if args.x0 is None else tuple(args.x0),
        reference=Reference(args.ref, tuple(args.ref_amp), tuple(args.ref_freq)),
        plant_params=sets["plant"], controller_params=sets["controller"], order=args.order,
        tolerance=args.tolerance)


def cosim(argv: Sequence[str] | None = None) -> int:
    """``tcipc-cosim``: one closed-loop run."""
    args = cosim_parser().parse_args(argv)
    sets = _parse_assignments(args.set, "--set")
    maps = _parse_assignments(args.map, "--map")
    try:
        sc = scenario_from_args(args, sets)
        sc.n_steps()
    except ValueError as exc:
        print(f"cosim: {exc}", file=sys.stderr)
        return 2
    progress = not args.quiet and sys.stderr.isatty() and sc.n_steps() >= 20000
    try:
        if args.engine == "native" and args.plant_interface == "cs":
            with NativePair(args.plant, args.controller, maps["plant"], maps["controller"],
                            args.fmi_logging) as pair:
                res = pair.run(sc)
        elif args.plant_interface == "me":
            plant_fmu = IntegratedPlant(args.plant, "plant", maps["plant"], args.fmi_logging,
                                        method=args.plant_solver, rtol=args.plant_rtol, atol=args.plant_atol)
        else:
            plant_fmu = Slave(args.plant, "plant", maps["plant"], args.fmi_logging)
        if args.engine == "fmpy" or args.plant_interface == "me":
            with plant_fmu as plant, \
                    Slave(args.controller, "controller", maps["controller"], args.fmi_logging) as ctrl:
                res = run_scenario(plant, ctrl, sc, progress=progress)
    except FMIError as exc:
        print(f"cosim: FMI error: {exc}", file=sys.stderr)
        return 1
    except (KeyError, ValueError, FileNotFoundError) as exc:
        print(f"cosim: {exc.args[0] if exc.args else exc}", file=sys.stderr)
        return 2
    metrics = compute_metrics(res)
    if args.out:
        res.write_csv(args.out, args.out_every)
    if args.metrics:
        Path(args.metrics).parent.mkdir(parents=True, exist_ok=True)
        Path(args.metrics).write_text(to_json(metrics) + "\n")
    if not args.quiet:
        p1, p2 = metrics["pendulum1"], metrics["pendulum2"]
        status = "ok" if res.ok else f"FAILED: {res.message}"
        print(f"{sc.law or '-'} beta={sc.beta} h={sc.step:g} {sc.order} plant {args.plant_interface}: "
              f"{res.n_done} steps in "
              f"{res.wall_time:.2f} s, {status}")
        def g(x, unit="s"):
            return "never" if x is None else f"{x:.6g} {unit}"

        for i, p in ((1, p1), (2, p2)):
            print(f"  pendulum {i}: |e|<1e-2 after {g(p['settle_1e-2'])}, <1e-3 after {g(p['settle_1e-3'])}, "
                  f"|S|<1e-3 first at {g(p['first_S_below_1e-3'])}, peak |U| {g(p['peak_abs_U'], 'N m')}, "
                  f"final e {g(p['final_e'], 'rad')}")
        if metrics["T_reach_bound"] is not None:
            print(f"  reaching bound T_reach = {metrics['T_reach_bound']:.6g} s (V0 = {metrics['V0']:.6g})")
    return 0 if res.ok else 3


# --------------------------------------------------------------------------------------------
# tcipc-sweep
# --------------------------------------------------------------------------------------------

def sweep_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="tcipc-sweep",
                                 description="Monte Carlo robustness study of the closed loop (FTSMC and "
                                             "CSMC) on dask.distributed: samples of the initial state, of the "
                                             "plant's m, M, l, k against the controller's nominal values and of "
                                             "sine disturbances d1, d2; per-run metrics to CSV, plots.",
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--samples", type=int, default=500, help="Monte Carlo samples (each runs with every law)")
    ap.add_argument("--seed", type=int, default=1, help="seed of numpy's default_rng")
    ap.add_argument("--laws", nargs="+", choices=sw.LAWS, default=list(sw.LAWS))
    ap.add_argument("--stop", type=float, default=10.0, help="stop time [s]")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step h [s]")
    ap.add_argument("--order", choices=tuple(EXCHANGE_ORDERS), default="gauss-seidel")
    ap.add_argument("--theta", type=float, default=sw.Ranges.theta, help="initial angles in [-THETA, THETA] rad")
    ap.add_argument("--dtheta", type=float, default=sw.Ranges.dtheta, help="initial rates in [-DTHETA, DTHETA] rad/s")
    ap.add_argument("--mismatch", type=float, default=sw.Ranges.mismatch,
                    help="plant m, M, l, k times factors in [1-R, 1+R] against the controller's nominal")
    ap.add_argument("--dist-max", type=float, default=sw.Ranges.dist_max,
                    help="disturbance amplitudes A_i in [0, DIST_MAX] rad/s^2")
    ap.add_argument("--dist-freq", type=float, nargs=2, default=list(sw.Ranges.dist_freq), metavar=("LO", "HI"),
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


def sweep(argv: Sequence[str] | None = None) -> int:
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
        sw.check_plant(Path(args.plant))
    except ValueError as exc:
        print(f"sweep: {exc}", file=sys.stderr)
        return 2
    ranges = sw.Ranges(args.theta, args.dtheta, args.mismatch, args.dist_max, tuple(args.dist_freq))
    samples = sw.make_samples(args.samples, args.seed, ranges)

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
        rows = sw.run_sweep(samples, client=client, plant=Path(args.plant), controller=Path(args.controller),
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
    sw.write_csv(rows, out)
    plots = []
    if (args.plots or "").lower() != "none":
        plots = sw.plot(rows, Path(args.plots) if args.plots else out.parent, args.laws, args.mismatch)
    if not args.quiet:
        n_workers = "scheduler " + args.scheduler if args.scheduler else f"{args.workers} local workers"
        print(f"{len(rows)} runs ({len(samples)} samples x {len(args.laws)} laws, {args.stop:g} s at "
              f"h={args.step:g}) on {n_workers}: {t_done - t_ready:.1f} s "
              f"(+{t_ready - t0:.1f} s cluster start); {out}")
        for law, s in sw.summary(rows, args.laws).items():
            def f(x):
                return "-" if x is None else f"{x:.3g}"
            print(f"  {law}: success {100 * s['success_rate']:.1f} %, settled to 1e-2 in {s['settled_1e-2']}, "
                  f"to 1e-3 in {s['settled_1e-3']} runs; settle 1e-2 median {f(s['settle_1e-2_median'])} s "
                  f"(p95 {f(s['settle_1e-2_p95'])}), 1e-3 median {f(s['settle_1e-3_median'])} s; "
                  f"peak |U| median {f(s['peak_abs_U_median'])} N.m (max {f(s['peak_abs_U_max'])}); "
                  f"ultimate bound median {f(s['ultimate_bound_median'])} rad")
        for p in plots:
            print(f"  plot: {p}")
    return 0


# --------------------------------------------------------------------------------------------
# tcipc-experiment
# --------------------------------------------------------------------------------------------

def experiment(argv: Sequence[str] | None = None) -> int:
    """``tcipc-experiment``: the paper's experiment, its plots and report."""
    ap = argparse.ArgumentParser(prog="tcipc-experiment", description=ex.__doc__.split("\n")[0])
    ap.add_argument("--plant", default=str(DEFAULT_PLANT))
    ap.add_argument("--controller", default=str(DEFAULT_CONTROLLER))
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--steps", type=float, nargs="+", default=[1e-3, 1e-4],
                    help="communication steps of the paper scenario (default 1e-3 1e-4)")
    ap.add_argument("--no-study", action="store_true", help="skip the fixed-time study")
    ap.add_argument("--no-docs", action="store_true", help="do not copy the PNGs into docs/")
    ap.add_argument("--reference-models", action="store_true",
                    help="run the pure-Python models of tcipc.reference_model instead of the FMUs "
                         "(a check of the master and of the pipeline; slow)")
    ap.add_argument("--results", default=str(RESULTS), help="output directory (default: %(default)s)")
    ap.add_argument("--comparison", choices=(*cmp.GRIDS, "none"), default="reduced",
                    help="grid of the comparison at equal effort (tcipc-compare --grid) after the study; "
                         "full: the whole study")
    ap.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="the comparison's Dask scheduler; default: a LocalCluster")
    ap.add_argument("--engine", choices=ENGINES, default="native",
                    help="native: the Rust master (tcipc._native); fmpy: the Python master (the same "
                         "figures); --reference-models always runs on the fmpy master's code")
    args = ap.parse_args(argv)
    if args.reference_models:
        args.plant = args.controller = ex.PYTHON_MODELS
    results = Path(args.results)

    t_start = time.perf_counter()
    results.mkdir(parents=True, exist_ok=True)
    steps = tuple(args.steps)
    paper = ex.run_all(ex.paper_tasks(steps, results), args.jobs, args.plant, args.controller, "paper scenario", args.engine)
    h_plot = min(steps)
    files = ex.plot_paper(paper, h_plot, results)
    study = {}
    table: list[dict[str, Any]] = []
    summary: dict[str, Any] = {}
    if not args.no_study:
        study = ex.run_all(ex.study_tasks(), args.jobs, args.plant, args.controller, "fixed-time study", args.engine)
        files += ex.plot_study(study, results)
        table = report.study_table(study)
        for v in ex.VARIANTS:
            rows = [r for r in table if r["variant"] == v]
            scale_rows = [r for r in rows if r["init"].startswith("scale")]
            peaks = [r["peak_abs_U"] for r in rows if r["peak_abs_U"] is not None]
            reach = [r["reach_S_1e-3"] for r in rows if r["reach_S_1e-3"] is not None]
            summary[v] = {"all": report.growth(rows), "scales": report.growth(scale_rows),
                          "max_peak_U": max(peaks) if peaks else None, "max_reach": max(reach) if reach else None}
        extra = ex.run_all(ex.extra_tasks(), args.jobs, args.plant, args.controller, "beyond the study", args.engine)
    else:
        extra = {}
    runtime = time.perf_counter() - t_start
    metrics = {
        "paper_scenario": {k: v["metrics"] for k, v in paper.items()},
        "study": {"step": ex.STUDY_STEP, "seed": ex.SEED, "zeta2": ex.ZETA2, "kappa2": ex.KAPPA2,
                  "scales": list(ex.SCALES), "table": table, "summary": summary,
                  "fixed_time_reaching_bound": fixed_time_reaching_bound(5.0, 0.9, ex.ZETA2, ex.KAPPA2)},
        "beyond_the_study": [{**r["meta"], **{k: r["metrics"].get(k) for k in
                              ("ok", "message", "settle_1e-3", "reach_S_1e-3", "T_reach_bound", "peak_abs_U")}}
                             for r in extra.values()],
        "runtime_s": runtime,
    }
    (results / "metrics.json").write_text(to_json(metrics) + "\n")
    if not args.no_study:
        report.write_report(paper, table, summary, h_plot, runtime, results / "REPORT.md", extra)
    if not args.reference_models:  # the robustness study: its CSV, plots, REPORT.md section
        robust.study(args.plant, args.controller, args.jobs, results, None if args.no_docs else DOCS, args.engine)
    if not args.no_docs and DOCS is not None:
        DOCS.mkdir(exist_ok=True)
        for f in files:
            shutil.copy2(f, DOCS / f.name)
    if args.comparison != "none" and not args.reference_models and not args.no_study:
        cargs = argparse.Namespace(grid=args.comparison, scheduler=args.scheduler, ship_code=False,
                                   workers=args.jobs, plant=args.plant, controller=args.controller,
                                   results=str(results), no_docs=args.no_docs, engine=args.engine)
        status = cmp.compare(cargs, cmp.command_line("scripts/experiment", argv))
        if status:
            return status
    runtime = time.perf_counter() - t_start
    print(f"experiment: done in {runtime:.0f} s; results in {results}", file=sys.stderr)
    return 0


def robustness(argv: Sequence[str] | None = None) -> int:
    """``tcipc-robustness``: the robustness study (:mod:`tcipc.robustness`; also run by
    ``tcipc-experiment``)."""
    return robust.main(argv)
