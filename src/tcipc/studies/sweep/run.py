"""Monte Carlo robustness study of the closed loop on Dask (``tcipc-sweep``, ``scripts/sweep``).

Each sample draws an initial state, a mismatch of the plant's ``m, M, l, k`` against the
controller's nominal values (factors in ``[1 - r, 1 + r]``, ``r = 0.2`` by default) and
sine disturbances ``d_i(t) = A_i sin(w_i t + p_i)`` on the plant's inputs ``d1, d2``; every
sample runs with FTSMC and with CSMC. Per run: settling time to 1e-2 and 1e-3 rad (both
pendulums), peak ``|U|``, the ultimate error bound (``max |e_i|`` over the last 5 s) and
success (the run completed and the ultimate bound is below ``--success-bound``).

Execution on ``dask.distributed``:

* a ``LocalCluster`` by default, one worker process per core, ``threads_per_worker=1``; or any
  cluster by its scheduler's address. Its scheduler and workers import this package (the Dask
  convention: the same software environment everywhere), or, with ``ship_code``, get its code by
  value with every task (:func:`shipped`), for a cluster with fmpy and numpy but not this
  package. The FMUs travel as bytes, in a task of their own that the scheduler can recompute,
  so no shared file system is needed and no worker holds the only copy;
* a task runs a batch of samples in one worker process, on the FMU instances of the worker's
  :class:`~tcipc.fmi.cache.FmuCache` (held by a worker plugin, :class:`FmuCachePlugin`), which
  extracts and instantiates the FMUs once per process and thread; the master's ``fmi2Reset``
  returns them to their fresh state between runs, and instances never leave the process;
* a task is pure: its rows depend on its samples only, so a batch that the scheduler runs again
  elsewhere (its worker died) gives the same rows, and each batch's rows are taken once. The
  samples are drawn up front from ``numpy.random.default_rng(seed)`` by sample index, so a
  seed gives the same rows whatever the number of workers, the batching and the lost workers.

The plant is set and connected by this project's names (:data:`PLANT_VARIABLES`: the
initial-state parameters ``theta1_0, ...``, ``m, M, l, k``, ``d1, d2``); a plant FMU without
them is refused at once, naming what it lacks.

Disturbances: :class:`DisturbedLoop` adds an ``fmi2SetReal`` of the plant's ``d1, d2`` to the
master's step, before the plant's ``fmi2DoStep`` from ``t_n``, with ``d(t_n)`` held over the step.
(fmpy's SSP master holds ``d(t_{n-1})`` instead: it hands a system input on with the connections
after the step; ``tests/test_ssp.py`` compares both.)
"""

from __future__ import annotations

import ctypes
import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from distributed import Client

from tcipc.dask.client import batches, gather, ship_code, shipped
from tcipc.dask.workers import PLUGIN, FmuCachePlugin, worker_cache, worker_native_cache
from tcipc.fmi import FMIError, Slave
from tcipc.fmi.cache import source_key
from tcipc.sim.master import ClosedLoop
from tcipc.sim.metrics import RunMetrics, failed_run, run_metrics
from tcipc.sim.scenario import Scenario
from tcipc.studies.sweep.aggregate import SweepRow
from tcipc.studies.sweep.design import LAWS, MISMATCHED, Sample, check_plant, factor

# --------------------------------------------------------------------------------------------
# One run: the master with disturbances
# --------------------------------------------------------------------------------------------

class DisturbedLoop(ClosedLoop):
    """The master with ``d1, d2`` set on the plant before every plant step.

    ``table`` holds ``d1, d2`` at the communication points ``t_n = t0 + n h`` (rows
    ``0..N``); the value at ``t_n`` is held over the step from ``t_n`` (zero-order hold).
    """

    def __init__(self, plant: Slave, controller: Slave, scenario: Scenario, table: np.ndarray) -> None:
        super().__init__(plant, controller, scenario)
        if table.shape != (self.N + 1, 2):
            raise ValueError(f"expected a disturbance table of shape {(self.N + 1, 2)} but was {table.shape}")
        self.table = np.ascontiguousarray(table, dtype=np.float64)
        self.vr_d = (ctypes.c_uint * 2)(plant.vr("d1"), plant.vr("d2"))

    def step_calls(self) -> list[tuple[Any, ...]]:
        calls = super().step_calls()
        p = self.plant
        at = next(i for i, call in enumerate(calls) if call[6] is p and call[5] is None)  # plant's doStep
        calls.insert(at, (p.fast_set_real, p.component, self.vr_d, 2, self.table.ctypes.data, 16, p, p.function("SetReal")))
        return calls


def disturbance_table(sample: Sample, t: np.ndarray) -> np.ndarray:
    out = np.empty((len(t), 2))
    out[:, 0] = sample["A1"] * np.sin(sample["w1"] * t + sample["p1"])
    out[:, 1] = sample["A2"] * np.sin(sample["w2"] * t + sample["p2"])
    return out


def scenario_for(sample: Sample, law: str, stop: float, step: float, order: str,
                 nominal: dict[str, float]) -> Scenario:
    plant = {name: nominal[name] * factor(sample, name) for name in MISMATCHED}
    # d(t0) before Initialization Mode: the plant's initial derivatives see it
    plant["d1"] = sample["A1"] * math.sin(sample["p1"])
    plant["d2"] = sample["A2"] * math.sin(sample["p2"])
    return Scenario(
        stop=stop, step=step, law=law, beta="consistent",
        x0=(sample["theta1_0"], sample["dtheta1_0"], sample["theta2_0"], sample["dtheta2_0"]), plant_params=plant, order=order)


def run_batch(samples: Sequence[Sample], laws: Sequence[str], stop: float, step: float,
              order: str, tail: float, success_bound: float, plant_fmu: bytes,
              controller_fmu: bytes, engine: str = "native") -> list[SweepRow]:
    """Runs every sample of the batch with every law in this process (a Dask task), on the
    ``native`` or the ``fmpy`` engine (the same rows)."""
    cache: Any = worker_native_cache() if engine == "native" else worker_cache()  # the engine's pairs
    key = source_key(plant_fmu, controller_fmu)
    rows: list[SweepRow] = []
    for sample in samples:
        for law in laws:
            pair = cache.get(plant_fmu, controller_fmu, key)
            controller = pair.controller if engine == "native" else pair[1]
            nominal = {n: float(controller.var(n).start) for n in MISMATCHED}
            sc = scenario_for(sample, law, stop, step, order, nominal)
            t_wall = time.perf_counter()
            metrics: RunMetrics
            try:
                table = disturbance_table(sample, grid(sc))
                if engine == "native":  # the metrics computed natively, no trajectory
                    metrics = pair.metrics(sc, tail, (("d1", "d2"), table))
                else:
                    loop = DisturbedLoop(pair[0], controller, sc, table)
                    loop.initialize()
                    loop.advance()
                    loop.finish()
                    metrics = run_metrics(loop.result(), tail)
            except FMIError as exc:
                # fmi2Error/Fatal (e.g. a parameter the plant refuses): a failed run, not a
                # failed sweep; fresh instances for the next run
                cache.drop(plant_fmu, controller_fmu, key)
                metrics = failed_run(str(exc).replace("\n", " ")[:500])
            b = metrics["ultimate_bound"]
            row: SweepRow = {**sample, "law": law, **metrics,
                             "success": bool(metrics["ok"] and b is not None and b < success_bound),
                             "wall_s": round(time.perf_counter() - t_wall, 4)}
            rows.append(row)
    return rows


def grid(sc: Scenario) -> np.ndarray:
    """The communication points ``t0 + n h``."""
    return sc.start + np.arange(sc.n_steps() + 1) * sc.step


def run_sweep(samples: list[Sample], *, client: Client, plant: Path, controller: Path,
              laws: Sequence[str] = LAWS, stop: float = 10.0, step: float = 1e-3,
              order: str = "gauss-seidel", tail: float = 5.0, success_bound: float = 1e-2,
              batch_size: int | None = None, progress: bool = False,
              ship: bool = False, engine: str = "native") -> list[SweepRow]:
    """Runs the sweep on a ``dask.distributed`` client; rows sorted by sample, then law.

    ``ship``: send this package's code with the tasks (a cluster without the package), which
    needs ``engine="fmpy"``: the native engine is the package's compiled extension module,
    which the workers have when the package (the wheel) is installed there.
    Workers may die and others join while it runs: the scheduler runs a lost worker's batches
    again elsewhere, and the rows are checked to be exactly one per sample and law.
    """
    if ship and engine == "native":
        raise ValueError("--ship-code sends the Python code only: it runs with --engine fmpy; "
                         "for the native engine install the package (the wheel) on the workers")
    Scenario(stop=stop, step=step).n_steps()  # refuse a bad grid or plant before submitting
    check_plant(plant)
    threads = max(1, sum(client.nthreads().values()))
    if batch_size is None:
        # several batches per thread: the last ones balance the load, and a lost worker loses
        # little work
        batch_size = max(1, math.ceil(len(samples) / (8 * threads)))
    task = run_batch
    if ship:
        ship_code()
        task = shipped(run_batch)
    client.register_plugin(FmuCachePlugin(), name=PLUGIN)
    plant_bytes, ctrl_bytes = Path(plant).read_bytes(), Path(controller).read_bytes()
    key = source_key(plant_bytes, ctrl_bytes)[:16]
    # tasks, not scattered data: the scheduler recomputes them should every holder die
    fmus = [client.submit(bytes, data, key=f"tcipc-fmu-{name}-{key}")
            for name, data in (("plant", plant_bytes), ("controller", ctrl_bytes))]
    futures = [
        client.submit(task, batch, tuple(laws), stop, step, order, tail, success_bound,
                      fmus[0], fmus[1], engine, pure=False)
        for batch in batches(samples, batch_size)
    ]
    rows = gather(futures, len(samples) * len(laws), progress)
    order_of = {law: i for i, law in enumerate(laws)}
    rows.sort(key=lambda r: (r["sample"], order_of[r["law"]]))
    expected = [(s["sample"], law) for s in sorted(samples, key=lambda s: s["sample"]) for law in laws]
    if [(r["sample"], r["law"]) for r in rows] != expected:
        raise RuntimeError(f"expected one row per sample and law ({len(expected)}) but got {len(rows)}")
    return rows


