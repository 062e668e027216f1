#!/usr/bin/env python3
"""Monte Carlo robustness study of the closed loop on Dask: ``scripts/sweep --help``.

Each sample draws an initial state, a mismatch of the plant's ``m, M, l, k`` against the
controller's nominal values (factors in ``[1 - r, 1 + r]``, ``r = 0.2`` by default) and
sine disturbances ``d_i(t) = A_i sin(w_i t + p_i)`` on the plant's inputs ``d1, d2``; every
sample runs with FTSMC and with CSMC. Per run: settling time to 1e-2 and 1e-3 rad (both
pendulums), peak ``|U|``, the ultimate error bound (``max |e_i|`` over the last 5 s) and
success (the run completed and the ultimate bound is below ``--success-bound``).

Execution on ``dask.distributed``:

* a ``LocalCluster`` by default, one worker process per core, ``threads_per_worker=1``; with
  ``--scheduler ADDRESS`` an existing cluster, unchanged (this module and ``cosim.py`` are
  uploaded to its workers, the FMUs are scattered to them as bytes, so no shared file system
  is needed);
* a task runs a batch of samples in one worker process. The process extracts and
  instantiates the FMUs once (a cache keyed by the FMUs' hash and the thread) and
  :func:`cosim.run_scenario`'s ``fmi2Reset`` returns them to their fresh state between runs;
  FMU instances never leave the process (never pickled);
* the samples are drawn up front from ``numpy.random.default_rng(seed)`` by sample index, so a
  seed gives the same samples, and the same results, whatever the number of workers and the
  batching.

Disturbances: :class:`DisturbedLoop` wraps the master's plant ``fmi2DoStep`` so that before
each step from ``t_n`` the plant's ``d1, d2`` are set to ``d(t_n)`` and held over the step,
without changing ``cosim.py``. (fmpy's SSP master holds ``d(t_{n-1})`` instead: it hands a
system input on with the connections after the step; ``tests/test_ssp.py`` compares both.)
"""

from __future__ import annotations

import argparse
import csv
import ctypes
import hashlib
import math
import os
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import cosim  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
LAWS = ("FTSMC", "CSMC")
MISMATCHED = ("m", "M", "l", "k")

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

class DisturbedLoop(cosim.ClosedLoop):
    """The master of ``cosim.py`` with ``d1, d2`` set on the plant before every step.

    ``table`` holds ``d1, d2`` at the communication points ``t_n = t0 + n h`` (rows
    ``0..N``); the value at ``t_n`` is held over the step from ``t_n`` (zero-order hold).
    """

    def __init__(self, plant, controller, scenario, table: np.ndarray):
        super().__init__(plant, controller, scenario)
        if table.shape != (self.N + 1, 2):
            raise ValueError(f"expected a disturbance table of shape {(self.N + 1, 2)} but was {table.shape}")
        self.table = np.ascontiguousarray(table, dtype=np.float64)
        self.vr_d = (ctypes.c_uint * 2)(plant.vr("d1"), plant.vr("d2"))

    def advance(self, n_end=None, progress=None):
        p = self.plant
        step, set_real = p.fast_do_step, p.fast_set_real
        vr_d, base, t0, h = self.vr_d, self.table.ctypes.data, self.t0, self.h

        def step_with_disturbance(component, t, dt, no_prior):
            n = int(round((t - t0) / h))  # the master calls with t = t0 + n h
            s = set_real(component, vr_d, 2, base + 16 * n)
            if s > cosim.FMI_WARNING:
                return s
            return step(component, t, dt, no_prior)

        p.fast_do_step = step_with_disturbance
        try:
            super().advance(n_end, progress)
        finally:
            p.fast_do_step = step


def disturbance_table(sample: dict[str, float], t: np.ndarray) -> np.ndarray:
    out = np.empty((len(t), 2))
    for k in (1, 2):
        out[:, k - 1] = sample[f"A{k}"] * np.sin(sample[f"w{k}"] * t + sample[f"p{k}"])
    return out


def scenario_for(sample: dict[str, float], law: str, stop: float, step: float, order: str,
                 nominal: dict[str, float]) -> cosim.Scenario:
    plant = {name: nominal[name] * sample[f"f_{name}"] for name in MISMATCHED}
    # d(t0) before Initialization Mode: the plant's initial derivatives see it
    plant["d1"] = sample["A1"] * math.sin(sample["p1"])
    plant["d2"] = sample["A2"] * math.sin(sample["p2"])
    return cosim.Scenario(
        stop=stop, step=step, law=law, beta="consistent",
        x0=tuple(sample[n] for n in cosim.PLANT_X0), plant_params=plant, order=order)


def run_metrics(res: cosim.Result, tail: float) -> dict[str, Any]:
    """The per-run metrics from a result (``None`` where undefined)."""
    n = res.n_done
    t = res.time[: n + 1]
    e = np.stack([res["e1"][: n + 1], res["e2"][: n + 1]])
    u = np.stack([res["U1"][: n + 1], res["U2"][: n + 1]])
    err = np.max(np.abs(e), axis=0)  # both pendulums
    out: dict[str, Any] = {"ok": bool(res.ok), "steps": int(n), "message": res.message}
    for tol in (1e-2, 1e-3):
        out[f"settle_{tol:.0e}".replace("e-0", "e-")] = cosim.settle_time(t, err, tol) if res.ok else None
    out["peak_abs_U"] = float(np.nanmax(np.abs(u))) if n >= 0 else None
    window = t >= t[-1] - tail - 1e-12
    bound = float(np.max(err[window])) if res.ok else None
    out["ultimate_bound"] = bound if bound is None or math.isfinite(bound) else None
    return out


# --------------------------------------------------------------------------------------------
# Worker side
# --------------------------------------------------------------------------------------------

_SLAVES: dict[tuple[str, int], tuple[cosim.Slave, cosim.Slave, dict[str, float], Path]] = {}
_SLAVES_LOCK = threading.Lock()


def fmu_key(plant_fmu: bytes, controller_fmu: bytes) -> str:
    return hashlib.sha256(plant_fmu + b"\0" + controller_fmu).hexdigest()


def _slaves(key: str, plant_fmu: bytes, controller_fmu: bytes):
    """This process's (and thread's) instances of the two FMUs, created on first use, with
    the controller's nominal parameters."""
    slot = (key, threading.get_ident())
    with _SLAVES_LOCK:
        cached = _SLAVES.get(slot)
    if cached is not None:
        return cached[:3]
    folder = Path(tempfile.mkdtemp(prefix=f"sweep-{key[:12]}-"))
    paths = []
    for name, data in (("plant.fmu", plant_fmu), ("controller.fmu", controller_fmu)):
        (folder / name).write_bytes(data)
        paths.append(folder / name)
    plant = cosim.Slave(paths[0], "plant")
    controller = cosim.Slave(paths[1], "controller")
    nominal = {n: float(controller.var(n).start) for n in MISMATCHED}
    with _SLAVES_LOCK:
        _SLAVES[slot] = (plant, controller, nominal, folder)
    return plant, controller, nominal


def _evict(key: str):
    """Frees this thread's instances (the next :func:`_slaves` creates new ones)."""
    import shutil

    with _SLAVES_LOCK:
        cached = _SLAVES.pop((key, threading.get_ident()), None)
    if cached is not None:
        for s in cached[:2]:
            s.close()
        shutil.rmtree(cached[3], ignore_errors=True)


def run_batch(samples: Sequence[dict[str, float]], laws: Sequence[str], stop: float, step: float,
              order: str, tail: float, success_bound: float, plant_fmu: bytes,
              controller_fmu: bytes) -> list[dict[str, Any]]:
    """Runs every sample of the batch with every law in this process (a Dask task)."""
    key = fmu_key(plant_fmu, controller_fmu)
    rows = []
    for sample in samples:
        for law in laws:
            plant, controller, nominal = _slaves(key, plant_fmu, controller_fmu)
            sc = scenario_for(sample, law, stop, step, order, nominal)
            t_wall = time.perf_counter()
            row = dict(sample)
            row["law"] = law
            try:
                for s in (plant, controller):
                    s.messages.clear()
                    if s.used:
                        s.reset()
                    s.used = False
                loop = DisturbedLoop(plant, controller, sc, disturbance_table(sample, _grid(sc)))
                loop.initialize()
                loop.advance()
                loop.finish()
                row.update(run_metrics(loop.result(), tail))
            except cosim.FMIError as exc:
                # fmi2Error/Fatal (e.g. a parameter the plant refuses): a failed run, not a
                # failed sweep; fresh instances for the next run
                _evict(key)
                row.update({"ok": False, "steps": 0, "message": str(exc).replace("\n", " ")[:500],
                            "settle_1e-2": None, "settle_1e-3": None, "peak_abs_U": None,
                            "ultimate_bound": None})
            b = row["ultimate_bound"]
            row["success"] = bool(row["ok"] and b is not None and b < success_bound)
            row["wall_s"] = round(time.perf_counter() - t_wall, 4)
            rows.append(row)
    return rows


def _grid(sc: cosim.Scenario) -> np.ndarray:
    return sc.start + np.arange(sc.n_steps() + 1) * sc.step


# --------------------------------------------------------------------------------------------
# Client side
# --------------------------------------------------------------------------------------------

def batches(samples: list, size: int) -> list[list]:
    return [samples[i:i + size] for i in range(0, len(samples), size)]


def run_sweep(samples: list[dict[str, float]], *, client, plant: Path, controller: Path,
              laws: Sequence[str] = LAWS, stop: float = 10.0, step: float = 1e-3,
              order: str = "gauss-seidel", tail: float = 5.0, success_bound: float = 1e-2,
              batch_size: int | None = None, progress: bool = False) -> list[dict[str, Any]]:
    """Runs the sweep on a ``dask.distributed`` client; rows sorted by sample, then law."""
    from dask.distributed import as_completed

    cosim.Scenario(stop=stop, step=step).n_steps()  # refuse a bad grid before submitting
    n_workers = max(1, len(client.scheduler_info().get("workers", {})))
    if batch_size is None:
        # a few batches per worker, so that the last ones balance the load
        batch_size = max(1, math.ceil(len(samples) / (4 * n_workers)))
    plant_bytes, ctrl_bytes = Path(plant).read_bytes(), Path(controller).read_bytes()
    fmus = client.scatter([plant_bytes, ctrl_bytes], broadcast=True)
    futures = [
        client.submit(run_batch, batch, tuple(laws), stop, step, order, tail, success_bound,
                      fmus[0], fmus[1], pure=False)
        for batch in batches(samples, batch_size)
    ]
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(samples) * len(laws), unit="run", file=sys.stderr, smoothing=0.1)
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
    order_of = {law: i for i, law in enumerate(laws)}
    rows.sort(key=lambda r: (r["sample"], order_of[r["law"]]))
    return rows


_HERE = Path(__file__).resolve().parent


def prepare_workers(client):
    """Makes this module and cosim.py importable on the workers of an existing cluster, which
    may have neither on their path (a LocalCluster's workers inherit this process's path).

    A worker plugin, not ``client.upload_file``: that also imports the files on the scheduler,
    which for a scheduler in this process would replace these very modules by copies in its
    scratch directory."""
    from distributed.diagnostics.plugin import UploadFile

    for name in ("cosim.py", "sweep.py"):
        client.register_plugin(UploadFile(str(_HERE / name)), name=f"tcipc-upload-{name}")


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


# --------------------------------------------------------------------------------------------
# Command line
# --------------------------------------------------------------------------------------------

def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="scripts/sweep",
                                 description="Monte Carlo robustness study of the closed loop (FTSMC and "
                                             "CSMC) on dask.distributed: samples of the initial state, of the "
                                             "plant's m, M, l, k against the controller's nominal values and of "
                                             "sine disturbances d1, d2; per-run metrics to CSV, plots.",
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--samples", type=int, default=500, help="Monte Carlo samples (each runs with every law)")
    ap.add_argument("--seed", type=int, default=1, help="seed of numpy's default_rng")
    ap.add_argument("--laws", nargs="+", choices=LAWS, default=list(LAWS))
    ap.add_argument("--stop", type=float, default=10.0, help="stop time [s]")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step h [s]")
    ap.add_argument("--order", choices=("gauss-seidel", "jacobi"), default="gauss-seidel")
    ap.add_argument("--theta", type=float, default=Ranges.theta, help="initial angles in [-THETA, THETA] rad")
    ap.add_argument("--dtheta", type=float, default=Ranges.dtheta, help="initial rates in [-DTHETA, DTHETA] rad/s")
    ap.add_argument("--mismatch", type=float, default=Ranges.mismatch,
                    help="plant m, M, l, k times factors in [1-R, 1+R] against the controller's nominal")
    ap.add_argument("--dist-max", type=float, default=Ranges.dist_max,
                    help="disturbance amplitudes A_i in [0, DIST_MAX] rad/s^2")
    ap.add_argument("--dist-freq", type=float, nargs=2, default=list(Ranges.dist_freq), metavar=("LO", "HI"),
                    help="disturbance angular frequencies in [LO, HI] rad/s")
    ap.add_argument("--tail", type=float, default=5.0, help="window of the ultimate error bound [s]")
    ap.add_argument("--success-bound", type=float, default=1e-2,
                    help="success: completed and max|e| over the tail window below this [rad]")
    ap.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="an existing Dask scheduler (e.g. tcp://host:8786); default: a LocalCluster")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                    help="LocalCluster worker processes (one thread each)")
    ap.add_argument("--batch-size", type=int, default=None,
                    help="samples per task (default: about four tasks per worker)")
    ap.add_argument("--plant", default=str(cosim.DEFAULT_PLANT))
    ap.add_argument("--controller", default=str(cosim.DEFAULT_CONTROLLER))
    ap.add_argument("--out", default=str(ROOT / "results" / "sweep.csv"), help="results CSV")
    ap.add_argument("--plots", default=None, metavar="DIR",
                    help="directory of the plots (default: beside --out); 'none' for no plots")
    ap.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        cosim.Scenario(stop=args.stop, step=args.step).n_steps()
    except ValueError as exc:
        print(f"sweep: {exc}", file=sys.stderr)
        return 2
    for path in (args.plant, args.controller):
        if not Path(path).is_file():
            print(f"sweep: {path}: no such FMU (run scripts/package first?)", file=sys.stderr)
            return 2
    ranges = Ranges(args.theta, args.dtheta, args.mismatch, args.dist_max, tuple(args.dist_freq))
    samples = make_samples(args.samples, args.seed, ranges)

    from dask.distributed import Client, LocalCluster

    # the tasks must refer to the importable module ``sweep``, not to ``__main__``: functions
    # of __main__ are pickled by value, with a fresh (empty) copy of the FMU cache each time
    import sweep as module

    t0 = time.perf_counter()
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    t_ready = time.perf_counter()
    try:
        if args.scheduler:
            module.prepare_workers(client)
        rows = module.run_sweep(samples, client=client, plant=Path(args.plant), controller=Path(args.controller),
                         laws=args.laws, stop=args.stop, step=args.step, order=args.order, tail=args.tail,
                         success_bound=args.success_bound, batch_size=args.batch_size,
                         progress=not args.quiet and sys.stderr.isatty())
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    t_done = time.perf_counter()
    out = Path(args.out)
    write_csv(rows, out)
    plots = []
    if (args.plots or "").lower() != "none":
        plots = plot(rows, Path(args.plots) if args.plots else out.parent, args.laws, args.mismatch)
    if not args.quiet:
        n_workers = "scheduler " + args.scheduler if args.scheduler else f"{args.workers} local workers"
        print(f"{len(rows)} runs ({len(samples)} samples x {len(args.laws)} laws, {args.stop:g} s at "
              f"h={args.step:g}) on {n_workers}: {t_done - t_ready:.1f} s "
              f"(+{t_ready - t0:.1f} s cluster start); {out}")
        for law, s in summary(rows, args.laws).items():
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


if __name__ == "__main__":
    sys.exit(main())
