"""``tcipc-compare``: the comparison at equal effort (:mod:`tcipc.studies.compare`), its
outputs written."""

from __future__ import annotations

import argparse
import os
import shlex
import shutil
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from tcipc.dask.client import open_client
from tcipc.paths import DEFAULT_CONTROLLER, DEFAULT_PLANT, DOCS, RESULTS
from tcipc.sim.metrics import to_json
from tcipc.studies import compare as study
from tcipc.studies.compare.aggregate import COLUMNS, FT_COLUMNS
from tcipc.studies.compare.design import GRIDS
from tcipc.studies.compare.plots import plot
from tcipc.studies.compare.report import report_section, summary_json, write_section
from tcipc.studies.compare.run import run_comparison
from tcipc.table import write_csv


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="tcipc-compare", description=study.__doc__.split("\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    add_arguments(ap)
    return ap


def add_arguments(ap: argparse.ArgumentParser, default_grid: str = "full") -> None:
    ap.add_argument("--grid", choices=tuple(GRIDS), default=default_grid,
                    help="reduced: the grid of scripts/experiment (minutes); full: the study; tiny: a check of "
                         "the pipeline in seconds")
    ap.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="an existing Dask scheduler (tcp://host:8786); default: a LocalCluster")
    ap.add_argument("--ship-code", action="store_true",
                    help="send this package's code with every task, for a cluster without the package "
                         "(runs the fmpy engine)")
    ap.add_argument("--engine", choices=("native", "fmpy"), default=None,
                    help="native: the Rust master (tcipc._native); fmpy: the Python master (the same rows); "
                         "default native, fmpy with --ship-code")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="LocalCluster worker processes")
    ap.add_argument("--plant", default=str(DEFAULT_PLANT))
    ap.add_argument("--controller", default=str(DEFAULT_CONTROLLER))
    ap.add_argument("--results", default=str(RESULTS), help="output directory")
    ap.add_argument("--no-docs", action="store_true", help="do not copy the PNGs into docs/")


def compare(args: argparse.Namespace, command: str) -> int:
    """Runs the comparison of ``args`` (see :func:`add_arguments`) and writes its outputs."""
    for path in (args.plant, args.controller):
        if not Path(path).is_file():
            print(f"compare: {path}: no such FMU (run scripts/package first?)", file=sys.stderr)
            return 2
    grid = GRIDS[args.grid]
    results = Path(args.results)
    t0 = time.perf_counter()
    engine = args.engine or ("fmpy" if args.ship_code else "native")
    client, cluster = open_client(args.scheduler, args.workers, processes=engine != "native")
    try:
        out = run_comparison(grid, client=client, plant=Path(args.plant), controller=Path(args.controller),
                             progress=sys.stderr.isatty(), ship=args.ship_code, engine=engine)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    runtime = time.perf_counter() - t0
    write_csv(out["rows"], COLUMNS, results / "comparison.csv")
    write_csv(out["ft_rows"], FT_COLUMNS, results / "fixed_time.csv")
    files = plot(out, grid, results)
    (results / "comparison.json").write_text(to_json(summary_json(out, args.grid, command, runtime)) + "\n")
    write_section(results / "REPORT.md", report_section(out, grid, args.grid, command, runtime))
    if not args.no_docs and DOCS is not None:
        DOCS.mkdir(exist_ok=True)
        for f in files:
            shutil.copy2(f, DOCS / f.name)
    tm = out["timing"]
    steps = sum(tm[p]["steps"] for p in ("part 1", "part 2", "part 3"))
    print(f"compare ({args.grid}): {sum(tm[p]['runs'] for p in ('part 1', 'part 2', 'part 3'))} runs, "
          f"{steps:,} steps in {runtime:.1f} s; {results / 'comparison.csv'}, {results / 'fixed_time.csv'}, "
          f"section in {results / 'REPORT.md'}", file=sys.stderr)
    return 0


def command_line(prog: str, argv: Sequence[str] | None) -> str:
    return shlex.join([prog, *(sys.argv[1:] if argv is None else argv)])


def main(argv: Sequence[str] | None = None) -> int:
    """``tcipc-compare``."""
    args = parser().parse_args(argv)
    return compare(args, command_line("scripts/compare", argv))
