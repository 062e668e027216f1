"""Robustness of FTSMC and CSMC where a controller is really used (``tcipc-robustness``,
also run by ``scripts/experiment``): sample period, measurement noise, input delay, model
mismatch and a matched disturbance, each applied alone to the paper scenario, from the FMUs.

The design (:func:`design`) is 3 laws x 24 runs; the master applies noise, delay and disturbance
(:class:`tcipc.sim.scenario.Scenario`'s ``noise_sigma``, ``input_delay``, ``disturbance``), the
mismatch goes through the plant FMU's parameters while the controller keeps its nominal ones.
The runs go over a process pool (each process instantiates the FMUs once: :mod:`tcipc.sim.native`'s
pairs on the native engine, the default, or :mod:`tcipc.fmi.cache`'s slaves with ``--engine fmpy``);
:mod:`tcipc.studies.robustness.metrics` scores them, :mod:`tcipc.studies.robustness.report` plots and reports.
"""

from __future__ import annotations

import multiprocessing as mp
import shutil
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tcipc.fmi import FMIError
from tcipc.fmi.cache import PROCESS
from tcipc.fmi.description import numeric_start_values
from tcipc.paths import DEFAULT_CONTROLLER, DEFAULT_PLANT
from tcipc.sim import native
from tcipc.sim.master import run_scenario
from tcipc.sim.scenario import Result, Scenario
from tcipc.studies.robustness import report as rep
from tcipc.studies.robustness.design import TRACE_STEP, TRACE_WINDOW, Run, design
from tcipc.studies.robustness.metrics import Row, applied_u, row_from_result, write_csv


@dataclass
class Outcome:
    """A scored run, with the U_1 trace when asked for."""

    key: str
    row: Row
    seconds: float
    cpu_seconds: float
    trace: np.ndarray | None = field(default=None, repr=False)  # (time, U1) columns


# ------------------------------------------------------------------------------------------
# running: a process pool, each process with its own FMU instances
# ------------------------------------------------------------------------------------------
_SOURCES: tuple[str, str] = (str(DEFAULT_PLANT), str(DEFAULT_CONTROLLER))
_ENGINE = "native"
_INHERITED: list[native.NativeCache] = []


def _init_worker(plant: str, controller: str, engine: str = "native") -> None:
    global _SOURCES, _ENGINE
    if engine not in native.ENGINES:
        raise ValueError(f"engine must be one of {', '.join(native.ENGINES)} but was {engine!r}")
    _SOURCES, _ENGINE = (plant, controller), engine
    if mp.parent_process() is not None and len(native.PROCESS):
        # a forked process inherits the parent's pairs without their threads: never used (their
        # runs would wait forever) nor freed (joining a thread of another process), only kept
        _INHERITED.append(native.PROCESS)
        native.PROCESS = native.NativeCache()


def _simulate(scenario: Scenario) -> Result:
    """One run on this process's instances of the engine."""
    if _ENGINE == "native":
        return native.PROCESS.get(*_SOURCES).run(scenario)
    plant, ctrl = PROCESS.get(*_SOURCES)
    return run_scenario(plant, ctrl, scenario)


def score(run: Run, res: Result) -> Row:
    return row_from_result(res, run.law.name, run.law.lam, run.effect, run.level, run.seed)


def _run(run: Run) -> Outcome:
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        res = _simulate(run.scenario)
    except FMIError as exc:  # reported as a failed run (its message on stderr), not a crash
        (native.PROCESS if _ENGINE == "native" else PROCESS).drop(*_SOURCES)
        print(f"robustness: {run.key}: {exc}", file=sys.stderr)
        row = Row(run.law.name, run.law.lam, run.effect, run.level, run.seed, run.scenario.step, "discard")
        return Outcome(run.key, row, time.perf_counter() - t0, time.process_time() - c0)
    trace = None
    if run.trace:
        t = res.time
        keep = (t >= TRACE_WINDOW[0] - 1e-9) & (t <= TRACE_WINDOW[1] + 1e-9)
        trace = np.column_stack([t[keep], applied_u(res)[0][keep]])
    return Outcome(run.key, score(run, res), time.perf_counter() - t0, time.process_time() - c0, trace)


def run_study(runs: Sequence[Run], plant: str, controller: str, jobs: int,
              engine: str = "native") -> list[Outcome]:
    """Every run, returned in the design's order (the long ones go first, so that the pool's
    processes end together)."""
    order = sorted(range(len(runs)), key=lambda i: runs[i].scenario.step)
    todo = [runs[i] for i in order]
    if jobs <= 1:
        _init_worker(plant, controller, engine)
        done = [_run(r) for r in todo]
    else:
        ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
        with ctx.Pool(jobs, initializer=_init_worker, initargs=(plant, controller, engine)) as pool:
            done = pool.map(_run, todo, chunksize=1)
    out: list[Outcome] = [done[0]] * len(runs)
    for i, o in zip(order, done):
        out[i] = o
    return out


def study(plant: str, controller: str, jobs: int, results: Path, docs: Path | None,
          engine: str = "native") -> list[Row]:
    """The whole study: results/robustness.csv, its plots, its section of results/REPORT.md;
    the plots the README shows copied to ``docs`` (unless None). Returns the rows."""
    t0 = time.perf_counter()
    ctrl = numeric_start_values(controller, ("lambda", "zeta", "phi"))
    nominal = numeric_start_values(plant, ("m", "M", "k", "l"))
    runs = design(ctrl, nominal)
    outcomes = run_study(runs, plant, controller, jobs, engine)
    rows = [o.row for o in outcomes]
    results.mkdir(parents=True, exist_ok=True)
    write_csv(rows, results / "robustness.csv")
    traces = {o.row.law + ("" if o.row.lam is None else f" lambda={o.row.lam:g}"): o.trace
              for o in outcomes if o.trace is not None}
    files = rep.plot_effects(rows, results) + [rep.plot_trace(traces, TRACE_STEP, results)]
    seconds = time.perf_counter() - t0
    c = 1.0 - nominal["M"] / (nominal["m"] + nominal["M"])  # docs/model.md eq. (1)
    csmc = {"zeta": ctrl["zeta"], "phi": ctrl["phi"], "cml2": c * nominal["m"] * nominal["l"] ** 2}
    rep.write_section(results / "REPORT.md", rep.section(rows, seconds, csmc))
    if docs is not None:
        docs.mkdir(exist_ok=True)
        for f in files:
            shutil.copy2(f, docs / f.name)
    cpu = sum(o.cpu_seconds for o in outcomes)
    procs = f"{jobs} process" + ("es" if jobs > 1 else "")
    print(f"robustness: {len(rows)} runs in {seconds:.1f} s ({procs}, {engine} engine; the runs took {cpu:.1f} s of CPU); "
          f"{results / 'robustness.csv'}", file=sys.stderr)
    return rows
