"""``tcipc-robustness``: the robustness study's command line."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from tcipc.paths import DEFAULT_CONTROLLER, DEFAULT_PLANT, DOCS, RESULTS
from tcipc.sim.native import ENGINES
from tcipc.studies.robustness import run as robustness


def main(argv: Sequence[str] | None = None) -> int:
    """``tcipc-robustness``: the robustness study (:mod:`tcipc.studies.robustness`; also run by
    ``tcipc-experiment``)."""
    ap = argparse.ArgumentParser(prog="tcipc-robustness", description=robustness.__doc__.split("\n")[0])
    ap.add_argument("--plant", default=str(DEFAULT_PLANT), help="plant FMU (default: %(default)s)")
    ap.add_argument("--controller", default=str(DEFAULT_CONTROLLER), help="controller FMU (default: %(default)s)")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), help="processes (default: %(default)s)")
    ap.add_argument("--results", default=str(RESULTS), help="output directory (default: %(default)s)")
    ap.add_argument("--no-docs", action="store_true", help="do not copy the plots into docs/")
    ap.add_argument("--engine", choices=ENGINES, default="native",
                    help="native: the Rust master (tcipc._native); fmpy: the Python master (the same rows)")
    args = ap.parse_args(argv)
    for path in (args.plant, args.controller):
        if not Path(path).is_file():
            print(f"tcipc-robustness: {path}: no such FMU (run scripts/package first?)", file=sys.stderr)
            return 2
    robustness.study(args.plant, args.controller, args.jobs, Path(args.results), None if args.no_docs else DOCS, args.engine)
    return 0
