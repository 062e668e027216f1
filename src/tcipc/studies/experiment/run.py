"""The experiment's runs on a process pool: each process instantiates the two FMUs once (its
cache, :mod:`tcipc.fmi.cache`, or the native engine's, :mod:`tcipc.sim.native`) and resets them
between runs."""

from __future__ import annotations

import multiprocessing as mp
import sys
import time
from typing import TYPE_CHECKING, Any, TypedDict

import numpy as np

from tcipc.fmi import FMIError
from tcipc.fmi.cache import PROCESS, PYTHON_MODELS
from tcipc.sim.master import run_scenario
from tcipc.sim.metrics import ScenarioMetrics, compute_metrics, failed_scenario, settle_time
from tcipc.studies.experiment.design import TOLS, Task

if TYPE_CHECKING:
    from typing_extensions import NotRequired  # typing has it from Python 3.11 on


class RunRecord(TypedDict):
    """What a run of the experiment gives: its task's key and meta, its metrics, and, when the
    task keeps it, its trajectory (``data[:, j]`` is column ``columns[j]``)."""

    key: str
    meta: dict[str, Any]
    metrics: ScenarioMetrics
    columns: NotRequired[list[str]]
    data: NotRequired[np.ndarray]

# ------------------------------------------------------------------------------------------
# workers: each process instantiates the two FMUs once (tcipc.fmi.cache) and resets them between runs
# ------------------------------------------------------------------------------------------
_SOURCES: tuple[str, str] = (PYTHON_MODELS, PYTHON_MODELS)
_ENGINE = "native"


def _init_worker(plant: str, controller: str, engine: str = "native") -> None:
    global _SOURCES, _ENGINE
    _SOURCES = (plant, controller)
    # the pure-Python reference models run on the fmpy master's code only
    _ENGINE = "fmpy" if plant == PYTHON_MODELS else engine


def _run(task: Task) -> RunRecord:
    sc = task["scenario"]
    from tcipc.sim import native

    cache: Any = native.PROCESS if _ENGINE == "native" else PROCESS
    pair = cache.get(*_SOURCES)
    try:
        res = pair.run(sc) if _ENGINE == "native" else run_scenario(pair[0], pair[1], sc)
    except FMIError as exc:  # reported as a failed run, not a crash
        cache.drop(*_SOURCES)  # after an FMI error the instances may be unusable
        return {"key": task["key"], "meta": task["meta"], "metrics": failed_scenario(str(exc))}
    m = compute_metrics(res)
    t = res.time
    m["settle_by_tol"] = {f"{tol:g}": (settle_time(t, np.maximum(np.abs(res["e1"]), np.abs(res["e2"])), tol)
                                       if res.ok else None) for tol in TOLS}
    m["floor_last_2s"] = (float(np.nanmax(np.maximum(np.abs(res["e1"]), np.abs(res["e2"]))[t >= t[-1] - 2.0]))
                          if res.ok else None)
    out: RunRecord = {"key": task["key"], "meta": task["meta"], "metrics": m}
    if "csv" in task:
        res.write_csv(task["csv"], task.get("csv_every", 1))
    if task.get("keep"):
        every = task.get("keep_every", 1)
        out["columns"] = res.columns
        out["data"] = res.data[::every].copy()
    return out


def run_all(tasks: list[Task], jobs: int, plant: str, controller: str, label: str,
            engine: str = "native") -> dict[str, RunRecord]:
    from tqdm import tqdm

    t0 = time.perf_counter()
    results: dict[str, RunRecord] = {}
    show = sys.stderr.isatty()
    if jobs <= 1:
        _init_worker(plant, controller, engine)
        it = map(_run, tasks)
        for r in tqdm(it, total=len(tasks), desc=label, disable=not show):
            results[r["key"]] = r
    else:
        ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
        with ctx.Pool(jobs, initializer=_init_worker, initargs=(plant, controller, engine)) as pool:
            for r in tqdm(pool.imap_unordered(_run, tasks), total=len(tasks), desc=label, disable=not show):
                results[r["key"]] = r
    print(f"{label}: {len(tasks)} runs in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return results

