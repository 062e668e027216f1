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
  :class:`~tcipc.cache.FmuCache` (held by a worker plugin, :class:`FmuCachePlugin`), which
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

import csv
import ctypes
import math
import pickle
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from distributed.diagnostics.plugin import WorkerPlugin

from .cache import PROCESS, FmuCache, source_key
from .fmu import FMIError
from .master import MEASUREMENTS, PLANT_INPUTS, PLANT_X0, ClosedLoop, Result, Scenario
from .metrics import settle_time

LAWS = ("FTSMC", "CSMC")
MISMATCHED = ("m", "M", "l", "k")
#: The plant's variables the sweep sets (the drawn initial state, the mismatched parameters,
#: the disturbances) and connects, by these names: it has no name mapping.
PLANT_VARIABLES = PLANT_X0 + MISMATCHED + ("d1", "d2") + MEASUREMENTS + PLANT_INPUTS

#: Result columns, in CSV order. ``wall_s`` is the only one that may differ between runs of
#: the same sweep.
COLUMNS = (
    "sample", "law",
    "theta1_0", "dtheta1_0", "theta2_0", "dtheta2_0",
    "f_m", "f_M", "f_l", "f_k", "mismatch",
    "A1", "w1", "p1", "A2", "w2", "p2",
    "ok", "settle_1e-2", "settle_1e-3", "peak_abs_U", "ultimate_bound", "success",
    "steps", "message", "wall_s",
)


# --------------------------------------------------------------------------------------------
# Samples
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Ranges:
    """What is sampled, uniformly: initial angles in ``[-theta, theta]`` rad and rates in
    ``[-dtheta, dtheta]`` rad/s; the plant's ``m, M, l, k`` times factors in
    ``[1 - mismatch, 1 + mismatch]``; disturbance amplitudes in ``[0, dist_max]`` rad/s^2,
    angular frequencies in ``dist_freq`` rad/s, phases in ``[0, 2 pi)``."""

    theta: float = 0.5
    dtheta: float = 0.5
    mismatch: float = 0.2
    dist_max: float = 5.0
    dist_freq: tuple[float, float] = (0.5, 5.0)


def make_samples(n: int, seed: int, ranges: Ranges = Ranges()) -> list[dict[str, float]]:
    """``n`` samples from ``default_rng(seed)``, one fixed-size draw per sample, so sample ``i``
    is the same whatever ``n`` is."""
    if n < 0:
        raise ValueError(f"expected a number of samples >= 0 but was {n}")
    rng = np.random.default_rng(seed)
    u = rng.random((n, 14))  # per sample: 4 state, 4 mismatch, 6 disturbance draws
    lo_w, hi_w = ranges.dist_freq
    out = []
    for i in range(n):
        r = [float(x) for x in u[i]]  # plain floats: they go to CSV and over the wire
        s: dict[str, float] = {"sample": i}
        s["theta1_0"] = ranges.theta * (2 * r[0] - 1)
        s["dtheta1_0"] = ranges.dtheta * (2 * r[1] - 1)
        s["theta2_0"] = ranges.theta * (2 * r[2] - 1)
        s["dtheta2_0"] = ranges.dtheta * (2 * r[3] - 1)
        for j, name in enumerate(MISMATCHED):
            s[f"f_{name}"] = 1.0 + ranges.mismatch * (2 * r[4 + j] - 1)
        s["mismatch"] = max(abs(s[f"f_{name}"] - 1.0) for name in MISMATCHED)
        for k, i0 in ((1, 8), (2, 11)):
            s[f"A{k}"] = ranges.dist_max * r[i0]
            s[f"w{k}"] = lo_w + (hi_w - lo_w) * r[i0 + 1]
            s[f"p{k}"] = 2 * math.pi * r[i0 + 2]
        out.append(s)
    return out


# --------------------------------------------------------------------------------------------
# One run: the master with disturbances
# --------------------------------------------------------------------------------------------

class DisturbedLoop(ClosedLoop):
    """The master with ``d1, d2`` set on the plant before every plant step.

    ``table`` holds ``d1, d2`` at the communication points ``t_n = t0 + n h`` (rows
    ``0..N``); the value at ``t_n`` is held over the step from ``t_n`` (zero-order hold).
    """

    def __init__(self, plant, controller, scenario, table: np.ndarray):
        super().__init__(plant, controller, scenario)
        if table.shape != (self.N + 1, 2):
            raise ValueError(f"expected a disturbance table of shape {(self.N + 1, 2)} but was {table.shape}")
        self.table = np.ascontiguousarray(table, dtype=np.float64)
        self.vr_d = (ctypes.c_uint * 2)(plant.vr("d1"), plant.vr("d2"))

    def step_calls(self) -> list[tuple]:
        calls = super().step_calls()
        p = self.plant
        at = next(i for i, call in enumerate(calls) if call[6] is p and call[5] is None)  # plant's doStep
        calls.insert(at, (p.fast_set_real, p.component, self.vr_d, 2, self.table.ctypes.data, 16, p, p.function("SetReal")))
        return calls


def disturbance_table(sample: dict[str, float], t: np.ndarray) -> np.ndarray:
    out = np.empty((len(t), 2))
    for k in (1, 2):
        out[:, k - 1] = sample[f"A{k}"] * np.sin(sample[f"w{k}"] * t + sample[f"p{k}"])
    return out


def scenario_for(sample: dict[str, float], law: str, stop: float, step: float, order: str,
                 nominal: dict[str, float]) -> Scenario:
    plant = {name: nominal[name] * sample[f"f_{name}"] for name in MISMATCHED}
    # d(t0) before Initialization Mode: the plant's initial derivatives see it
    plant["d1"] = sample["A1"] * math.sin(sample["p1"])
    plant["d2"] = sample["A2"] * math.sin(sample["p2"])
    return Scenario(
        stop=stop, step=step, law=law, beta="consistent",
        x0=tuple(sample[n] for n in PLANT_X0), plant_params=plant, order=order)


def run_metrics(res: Result, tail: float) -> dict[str, Any]:
    """The per-run metrics from a result (``None`` where undefined)."""
    n = res.n_done
    t = res.time[: n + 1]
    e = np.stack([res["e1"][: n + 1], res["e2"][: n + 1]])
    u = np.stack([res["U1"][: n + 1], res["U2"][: n + 1]])
    err = np.max(np.abs(e), axis=0)  # both pendulums
    out: dict[str, Any] = {"ok": bool(res.ok), "steps": int(n), "message": res.message}
    for tol in (1e-2, 1e-3):
        out[f"settle_{tol:.0e}".replace("e-0", "e-")] = settle_time(t, err, tol) if res.ok else None
    out["peak_abs_U"] = float(np.nanmax(np.abs(u))) if n >= 0 else None
    window = t >= t[-1] - tail - 1e-12
    bound = float(np.max(err[window])) if res.ok else None
    out["ultimate_bound"] = bound if bound is None or math.isfinite(bound) else None
    return out


# --------------------------------------------------------------------------------------------
# Worker side
# --------------------------------------------------------------------------------------------

#: The name of the worker plugin that holds a worker's FMU instances.
PLUGIN = "tcipc-fmu-cache"


class FmuCachePlugin(WorkerPlugin):
    """A Dask worker's :class:`~tcipc.cache.FmuCache`: it lives as long as the worker (also
    where this package's code comes by value with each task, which gives each task fresh module
    globals) and frees the instances when the worker closes."""

    def __init__(self):
        self.cache = FmuCache()
        self.native = None  # the native engine's pairs, made on the worker on first use

    def teardown(self, worker):
        self.cache.clear()
        if self.native is not None:
            self.native.clear()


def worker_cache() -> FmuCache:
    """The FMU cache of this Dask worker, or of this process outside Dask."""
    from distributed import get_worker

    try:
        plugin = get_worker().plugins.get(PLUGIN)
    except ValueError:  # not in a Dask task
        plugin = None
    return plugin.cache if plugin is not None else PROCESS


def worker_native_cache():
    """The native engine's pairs of this Dask worker, or of this process outside Dask."""
    from distributed import get_worker

    from . import native

    try:
        plugin = get_worker().plugins.get(PLUGIN)
    except ValueError:  # not in a Dask task
        plugin = None
    if plugin is None:
        return native.PROCESS
    if plugin.native is None:
        plugin.native = native.NativeCache()
    return plugin.native


def run_batch(samples: Sequence[dict[str, float]], laws: Sequence[str], stop: float, step: float,
              order: str, tail: float, success_bound: float, plant_fmu: bytes,
              controller_fmu: bytes, engine: str = "native") -> list[dict[str, Any]]:
    """Runs every sample of the batch with every law in this process (a Dask task), on the
    ``native`` or the ``fmpy`` engine (the same rows)."""
    cache = worker_native_cache() if engine == "native" else worker_cache()
    key = source_key(plant_fmu, controller_fmu)
    rows = []
    for sample in samples:
        for law in laws:
            pair = cache.get(plant_fmu, controller_fmu, key)
            controller = pair.controller if engine == "native" else pair[1]
            nominal = {n: float(controller.var(n).start) for n in MISMATCHED}
            sc = scenario_for(sample, law, stop, step, order, nominal)
            t_wall = time.perf_counter()
            row = dict(sample)
            row["law"] = law
            try:
                table = disturbance_table(sample, grid(sc))
                if engine == "native":  # the metrics computed natively, no trajectory
                    row.update(pair.metrics(sc, tail, (("d1", "d2"), table)))
                else:
                    loop = DisturbedLoop(pair[0], controller, sc, table)
                    loop.initialize()
                    loop.advance()
                    loop.finish()
                    row.update(run_metrics(loop.result(), tail))
            except FMIError as exc:
                # fmi2Error/Fatal (e.g. a parameter the plant refuses): a failed run, not a
                # failed sweep; fresh instances for the next run
                cache.drop(plant_fmu, controller_fmu, key)
                row.update({"ok": False, "steps": 0, "message": str(exc).replace("\n", " ")[:500],
                            "settle_1e-2": None, "settle_1e-3": None, "peak_abs_U": None,
                            "ultimate_bound": None})
            b = row["ultimate_bound"]
            row["success"] = bool(row["ok"] and b is not None and b < success_bound)
            row["wall_s"] = round(time.perf_counter() - t_wall, 4)
            rows.append(row)
    return rows


def grid(sc: Scenario) -> np.ndarray:
    """The communication points ``t0 + n h``."""
    return sc.start + np.arange(sc.n_steps() + 1) * sc.step


# --------------------------------------------------------------------------------------------
# Client side
# --------------------------------------------------------------------------------------------

class shipped:
    """``fn`` pickled with this package's code by value: unpickling it (on the scheduler, which
    unpickles the task graph, and on the workers) needs the package's dependencies, not the
    package. The pickle is a call of ``pickle.loads`` on cloudpickle's bytes of ``fn``, so the
    task graph that holds it pickles with the standard pickler Dask uses for it."""

    def __init__(self, fn):
        self.fn = fn
        self.__name__ = fn.__name__

    def __call__(self, *args, **kwargs):
        return self.fn(*args, **kwargs)

    def __reduce__(self):
        import cloudpickle

        return pickle.loads, (cloudpickle.dumps(self.fn),)


def ship_code():
    """Make cloudpickle pickle this package's functions and classes by value (for every later
    Dask call of this process: the worker plugin too)."""
    import cloudpickle

    for name, module in list(sys.modules.items()):
        if module is not None and (name == "tcipc" or name.startswith("tcipc.")):
            cloudpickle.register_pickle_by_value(module)


def check_plant(plant: Path):
    """Raises a ``ValueError`` naming what is missing when the plant FMU lacks one of
    :data:`PLANT_VARIABLES`, before any worker runs it."""
    from fmpy import read_model_description

    names = {v.name for v in read_model_description(str(plant)).modelVariables}
    missing = [n for n in PLANT_VARIABLES if n not in names]
    if missing:
        raise ValueError(
            f"{plant}: the sweep sets the plant's initial state ({', '.join(PLANT_X0)}), its "
            f"{', '.join(MISMATCHED)} and its disturbance inputs d1, d2, and connects "
            f"{', '.join(MEASUREMENTS + PLANT_INPUTS)}, by these names (it maps no names), but "
            f"the FMU has no {', '.join(missing)}; scripts/cosim --map runs a plant with other "
            "names, without --x0 from its own initial state")


def gather(futures, total: int, progress: bool, desc: str | None = None) -> list[dict[str, Any]]:
    """The rows of every batch future, in the order they complete (a progress bar of ``total``
    runs on stderr if ``progress``); the caller sorts and checks them."""
    from dask.distributed import as_completed

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=total, unit="run", desc=desc, file=sys.stderr, smoothing=0.1)
    rows: list[dict[str, Any]] = []
    try:
        for future in as_completed(futures):
            got = future.result()
            rows.extend(got)
            if bar is not None:
                bar.update(len(got))
    finally:
        if bar is not None:
            bar.close()
    return rows


def batches(samples: list, size: int) -> list[list]:
    return [samples[i:i + size] for i in range(0, len(samples), size)]


def run_sweep(samples: list[dict[str, float]], *, client, plant: Path, controller: Path,
              laws: Sequence[str] = LAWS, stop: float = 10.0, step: float = 1e-3,
              order: str = "gauss-seidel", tail: float = 5.0, success_bound: float = 1e-2,
              batch_size: int | None = None, progress: bool = False,
              ship: bool = False, engine: str = "native") -> list[dict[str, Any]]:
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


def write_csv(rows: list[dict[str, Any]], path: Path):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for r in rows:
            w.writerow(["" if r.get(c) is None else _fmt(r.get(c)) for c in COLUMNS])


def _fmt(x):
    if isinstance(x, (bool, np.bool_)):
        return "true" if x else "false"
    if isinstance(x, (float, np.floating)):
        return repr(float(x))  # shortest round-trip digits: the CSV reads back bit for bit
    return x


def read_csv(path: Path) -> list[dict[str, Any]]:
    """The rows of :func:`write_csv`, typed back."""
    ints = {"sample", "steps"}
    bools = {"ok", "success"}
    strs = {"law", "message"}
    rows = []
    with open(path, newline="") as f:
        for raw in csv.DictReader(f):
            r: dict[str, Any] = {}
            for k, v in raw.items():
                if k in strs:
                    r[k] = v
                elif v == "":
                    r[k] = None
                elif k in ints:
                    r[k] = int(v)
                elif k in bools:
                    r[k] = v == "true"
                else:
                    r[k] = float(v)
            rows.append(r)
    return rows


def summary(rows: list[dict[str, Any]], laws: Sequence[str] = LAWS) -> dict[str, dict[str, Any]]:
    out = {}
    for law in laws:
        rs = [r for r in rows if r["law"] == law]
        if not rs:
            continue

        def q(key, p):
            # over the completed runs: a diverged run's last values are no property of the law
            v = [r[key] for r in rs if r[key] is not None and r["ok"]]
            return float(np.percentile(v, p)) if v else None

        out[law] = {
            "runs": len(rs),
            "success_rate": sum(r["success"] for r in rs) / len(rs),
            "completed": sum(r["ok"] for r in rs),
            "settled_1e-2": sum(r["settle_1e-2"] is not None for r in rs),
            "settled_1e-3": sum(r["settle_1e-3"] is not None for r in rs),
            "settle_1e-2_median": q("settle_1e-2", 50), "settle_1e-2_p95": q("settle_1e-2", 95),
            "settle_1e-3_median": q("settle_1e-3", 50), "settle_1e-3_p95": q("settle_1e-3", 95),
            "peak_abs_U_median": q("peak_abs_U", 50), "peak_abs_U_max": q("peak_abs_U", 100),
            "ultimate_bound_median": q("ultimate_bound", 50), "ultimate_bound_max": q("ultimate_bound", 100),
        }
    return out


def plot(rows: list[dict[str, Any]], out_dir: Path, laws: Sequence[str] = LAWS, mismatch: float = 0.2,
         prefix: str = "sweep") -> list[Path]:
    """Settling-time distributions per law, success rate against the parameter mismatch,
    peak |U| distributions. Returns the files written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    colors = {"FTSMC": "tab:blue", "CSMC": "tab:orange"}
    written = []

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, key, label in ((axes[0], "settle_1e-2", "1e-2 rad"), (axes[1], "settle_1e-3", "1e-3 rad")):
        values = [[r[key] for r in rows if r["law"] == law and r[key] is not None] for law in laws]
        top = max([max(v) for v in values if v] + [1e-3])
        bins = np.linspace(0.0, top, 40)
        for law, v in zip(laws, values):
            never = sum(1 for r in rows if r["law"] == law and r[key] is None)
            ax.hist(v, bins=bins, alpha=0.6, color=colors.get(law), label=f"{law} ({never} never settled)")
        ax.set_xlabel(f"settling time to {label} (both pendulums) [s]")
        ax.set_ylabel("runs")
        ax.legend()
    fig.suptitle(f"Settling time, {len(rows) // max(1, len(laws))} Monte Carlo samples per law")
    fig.tight_layout()
    written.append(out_dir / f"{prefix}_settling.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    dist_top = max([max(r["A1"], r["A2"]) for r in rows] + [1e-9])
    for ax, key, top, label in (
            (axes[0], lambda r: r["mismatch"], mismatch, "largest plant-parameter mismatch max|f - 1| of m, M, l, k [%]"),
            (axes[1], lambda r: max(r["A1"], r["A2"]), dist_top, "larger disturbance amplitude max(A1, A2) [rad/s^2]")):
        edges = np.linspace(0.0, top, 6)
        centers = 0.5 * (edges[1:] + edges[:-1])
        scale = 100.0 if ax is axes[0] else 1.0
        for law in laws:
            rate = []
            for lo, hi in zip(edges[:-1], edges[1:]):
                rs = [r for r in rows if r["law"] == law and lo <= key(r) <= hi + 1e-12]
                rate.append(sum(r["success"] for r in rs) / len(rs) if rs else np.nan)
            ax.plot(scale * centers, 100 * np.array(rate), "o-", color=colors.get(law), label=law)
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
        ax.legend()
    axes[0].set_ylabel("success rate [%]")
    axes[0].set_ylim(-5, 105)
    fig.suptitle("Success: the run completes and max|e| over the tail window is below the bound")
    fig.tight_layout()
    written.append(out_dir / f"{prefix}_success.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6.5, 4))
    # completed runs only: a diverging run's last |U| says nothing about the law
    peaks = [[r["peak_abs_U"] for r in rows if r["law"] == law and r["ok"] and r["peak_abs_U"] is not None]
             for law in laws]
    flat = [x for v in peaks for x in v if x > 0]
    if flat:
        bins = np.geomspace(min(flat), max(flat) * 1.0001, 40)
        for law, v in zip(laws, peaks):
            failed = sum(1 for r in rows if r["law"] == law and not r["ok"])
            ax.hist(v, bins=bins, alpha=0.6, color=colors.get(law), label=f"{law} ({failed} runs failed, not shown)")
        ax.set_xscale("log")
    ax.set_xlabel("peak |U| over a completed run (both pendulums) [N.m]")
    ax.set_ylabel("runs")
    ax.legend()
    fig.tight_layout()
    written.append(out_dir / f"{prefix}_peak_u.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)
    return written
