"""``tcipc-experiment``: the paper's experiment, the fixed-time study, the robustness study and
the comparison at equal effort, with their plots and REPORT.md."""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from tcipc.cli import compare as cmp
from tcipc.fmi.cache import PYTHON_MODELS
from tcipc.fmi.description import start_values
from tcipc.paths import DEFAULT_CONTROLLER, DEFAULT_PLANT, DOCS, RESULTS
from tcipc.sim.metrics import fixed_time_reaching_bound, to_json
from tcipc.sim.native import ENGINES
from tcipc.studies.compare.design import GRIDS
from tcipc.studies.experiment import aggregate, design, plots, report
from tcipc.studies.experiment import run as ex
from tcipc.studies.robustness import run as robust


def main(argv: Sequence[str] | None = None) -> int:
    """``tcipc-experiment``: the paper's experiment, its plots and report."""
    ap = argparse.ArgumentParser(prog="tcipc-experiment", description=design.__doc__.split("\n")[0])
    ap.add_argument("--plant", default=str(DEFAULT_PLANT))
    ap.add_argument("--controller", default=str(DEFAULT_CONTROLLER))
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--steps", type=float, nargs="+", default=[1e-3, 1e-4],
                    help="communication steps of the paper scenario (default 1e-3 1e-4)")
    ap.add_argument("--no-study", action="store_true", help="skip the fixed-time study")
    ap.add_argument("--no-docs", action="store_true", help="do not copy the PNGs into docs/")
    ap.add_argument("--reference-models", action="store_true",
                    help="run the pure-Python models of tcipc.sim.reference_model instead of the FMUs "
                         "(a check of the master and of the pipeline; slow)")
    ap.add_argument("--results", default=str(RESULTS), help="output directory (default: %(default)s)")
    ap.add_argument("--comparison", choices=(*GRIDS, "none"), default="reduced",
                    help="grid of the comparison at equal effort (tcipc-compare --grid) after the study; "
                         "full: the whole study")
    ap.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="the comparison's Dask scheduler; default: a LocalCluster")
    ap.add_argument("--engine", choices=ENGINES, default="native",
                    help="native: the Rust master (tcipc._native); fmpy: the Python master (the same "
                         "figures); --reference-models always runs on the fmpy master's code")
    args = ap.parse_args(argv)
    if args.reference_models:
        args.plant = args.controller = PYTHON_MODELS
    results = Path(args.results)

    t_start = time.perf_counter()
    controller = start_values(args.controller)  # its zeta and kappa: the V0-free reaching bound
    ft_bound = fixed_time_reaching_bound(controller["zeta"], controller["kappa"], design.ZETA2, design.KAPPA2)
    results.mkdir(parents=True, exist_ok=True)
    steps = tuple(args.steps)
    paper = ex.run_all(design.paper_tasks(steps, results), args.jobs, args.plant, args.controller, "paper scenario", args.engine)
    h_plot = min(steps)
    files = plots.plot_paper(paper, h_plot, results)
    study: dict[str, ex.RunRecord] = {}
    table: list[aggregate.StudyRow] = []
    summary: dict[str, aggregate.VariantSummary] = {}
    if not args.no_study:
        study = ex.run_all(design.study_tasks(), args.jobs, args.plant, args.controller, "fixed-time study", args.engine)
        files += plots.plot_study(study, results, ft_bound)
        table = aggregate.study_table(study)
        summary = aggregate.summary(table)
        extra = ex.run_all(design.extra_tasks(), args.jobs, args.plant, args.controller, "beyond the study", args.engine)
    else:
        extra = {}
    runtime = time.perf_counter() - t_start
    metrics = {
        "paper_scenario": {k: v["metrics"] for k, v in paper.items()},
        "study": {"step": design.STUDY_STEP, "seed": design.SEED, "zeta2": design.ZETA2, "kappa2": design.KAPPA2,
                  "scales": list(design.SCALES), "table": table, "summary": summary,
                  "fixed_time_reaching_bound": ft_bound},
        "beyond_the_study": [{**r["meta"], **{k: r["metrics"].get(k) for k in
                              ("ok", "message", "settle_1e-3", "reach_S_1e-3", "T_reach_bound", "peak_abs_U")}}
                             for r in extra.values()],
        "runtime_s": runtime,
    }
    (results / "metrics.json").write_text(to_json(metrics) + "\n")
    if not args.no_study:
        report.write_report(paper, table, summary, h_plot, runtime, results / "REPORT.md", extra,
                            ft_bound=ft_bound)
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


