"""FTSMC against CSMC at equal actuator effort, under actuator limits, and what it takes for the
FTSMC to be fixed-time in fact (``tcipc-compare``, ``scripts/compare``; ``scripts/experiment``
runs the reduced grid).

1. **Speed against effort.** Families of gain settings: FTSMC with all manifold gains
   ``C_ij, B_ij`` times a factor, and ``zeta``; CSMC with ``lambda`` and ``zeta``. Each setting
   runs from the paper's ``x0`` (the state set ``paper``) and from seeded random states (angles
   in +-``THETA_BOX`` rad, rates in +-``DTHETA_BOX`` rad/s, the set ``random``). Per setting and
   set: the worst and the median settling time to 1e-3 rad (and 1e-2), how many states settled
   by the end, the peak ``|U|`` over all runs; each law's Pareto front of worst settling time
   against peak torque, and the two fronts compared at equal peak torque.
2. **Under an actuator limit** ``U_max``: per limit and law, the fastest setting of part 1 whose
   unsaturated peak torque is within the limit, and the paper's gains, from the random states.
3. **Fixed time, in fact.** FTSMC candidates: ``beta_i2`` with ``beta_i1 = beta_i2/(2 - beta_i2)``
   and the ``B_ij`` times a factor, with the fixed-time reaching extension and the start on the
   manifold, from the paper's ``x0`` times 0.1 .. 1000 at a small step; the slope of the
   settling time per decade of scale over x10 .. x1000, whether it levels off, and the peak torque.

The runs go to ``dask.distributed`` (a ``LocalCluster`` by default, ``--scheduler`` for a real
cluster) on the sweep's worker plugin and FMU cache (:mod:`tcipc.sweep`), with the master of
:mod:`tcipc.master` and the metrics of :func:`tcipc.sweep.run_metrics`. Every figure of the
generated report comes from the runs of the same call, printed with its command line and run time.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import shlex
import shutil
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from . import sweep as sw
from .cache import source_key
from .experiment import KAPPA2, ZETA2
from .fmu import FMIError
from .master import PAPER_X0, ClosedLoop, Result, Scenario, run_scenario
from .metrics import fixed_time_reaching_bound
from .paths import DEFAULT_CONTROLLER, DEFAULT_PLANT, DOCS, RESULTS
from .plots import log_axes, save

LAWS = ("FTSMC", "CSMC")
MANIFOLD_GAINS = ("C11", "C12", "C21", "C22", "B11", "B12", "B21", "B22")
SEED = 20261218
THETA_BOX = 0.6
DTHETA_BOX = 1.0
U_MAX = (25.0, 50.0, 100.0, 200.0)
#: Parts 1-2 end a run as failed when an angle error passes this [rad] (the pendulum is over).
FALLEN = 2 * math.pi
#: A scale's settling time "levels off" when it grows by at most this much per decade over
#: the last decade of scales.
LEVEL_SLOPE = 0.05

#: Columns of results/comparison.csv.
COLUMNS = ("law", "setting", "params", "u_max", "states", "n_states", "selection", "settled_1e-3",
           "settle_1e-3_worst", "settle_1e-3_median", "settled_1e-2", "settle_1e-2_worst",
           "settle_1e-2_median", "peak_abs_U", "failed", "stop", "step")
#: Columns of results/fixed_time.csv.
FT_COLUMNS = ("candidate", "beta_i2", "beta_i1", "B_factor", "params", "scale", "theta1_0", "dtheta1_0",
              "theta2_0", "dtheta2_0", "ok", "settle_1e-3", "settle_1e-2", "peak_abs_U", "steps", "stop",
              "step", "message")


@dataclass(frozen=True)
class Grid:
    """What runs: the gain families and state sets of parts 1-2, the candidates of part 3."""

    ftsmc_factors: tuple[float, ...]
    ftsmc_zetas: tuple[float, ...]
    csmc_lambdas: tuple[float, ...]
    csmc_zetas: tuple[float, ...]
    n_random: int
    stop: float
    step: float
    u_max: tuple[float, ...]
    #: part 3: (beta_i2, B factor) with both extensions; the paper's FTSMC always runs too
    candidates: tuple[tuple[float, float], ...]
    scales: tuple[float, ...]
    ft_stop: float
    ft_step: float
    note: str = ""


GRIDS: dict[str, Grid] = {
    # scripts/experiment: at most 13 million closed-loop steps
    "reduced": Grid(ftsmc_factors=(0.25, 0.5, 1.0, 2.0, 4.0), ftsmc_zetas=(5.0, 20.0),
                    csmc_lambdas=(1.5, 3.0, 6.0, 12.0, 24.0), csmc_zetas=(5.0, 20.0),
                    n_random=30, stop=8.0, step=1e-3, u_max=U_MAX,
                    candidates=((1.4, 1.0),), scales=(0.1, 1.0, 10.0, 100.0, 1000.0),
                    ft_stop=4.0, ft_step=1e-5,
                    note="the reduced grid of scripts/experiment: 30 random states, 5 gain factors and "
                         "lambdas, 2 part-3 candidates on 5 scales; scripts/compare runs the full one"),
    # scripts/compare: at most 52 million closed-loop steps
    "full": Grid(ftsmc_factors=(0.0625, 0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0), ftsmc_zetas=(5.0, 20.0),
                 csmc_lambdas=(1.0, 1.5, 3.0, 6.0, 12.0, 24.0, 48.0), csmc_zetas=(5.0, 20.0),
                 n_random=64, stop=8.0, step=1e-3, u_max=U_MAX,
                 candidates=((1.05, 1.0), (1.2, 1.0), (1.3, 1.0), (1.4, 1.0), (1.5, 1.0),
                             (1.4, 0.25), (1.4, 4.0)),
                 scales=(0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0),
                 ft_stop=4.0, ft_step=1e-5, note="full grid"),
    # the tests: a check of the pipeline in seconds, no figure to report
    "tiny": Grid(ftsmc_factors=(0.5, 1.0), ftsmc_zetas=(5.0,), csmc_lambdas=(3.0, 12.0), csmc_zetas=(5.0,),
                 n_random=2, stop=2.5, step=1e-3, u_max=(50.0,), candidates=((1.5, 1.0),),
                 scales=(1.0, 10.0, 100.0), ft_stop=0.5, ft_step=1e-3,
                 note="tiny grid (a check of the pipeline: horizons too short for the answers)"),
}


# --------------------------------------------------------------------------------------------
# Settings, states, runs
# --------------------------------------------------------------------------------------------

def controller_defaults(controller: Path) -> dict[str, Any]:
    """The controller's start values by name (Real as float, the rest as printed)."""
    from fmpy import read_model_description

    out: dict[str, Any] = {}
    for v in read_model_description(str(controller)).modelVariables:
        if v.start is None:
            continue
        out[v.name] = float(v.start) if v.type == "Real" else v.start
    return out


def differing(params: dict[str, Any], defaults: dict[str, Any]) -> dict[str, Any]:
    """``params`` without the entries equal to their default (to 1e-12 relative): what a row
    records and what its runs set, so that ``--set`` of the row reproduces it."""
    out = {}
    for k, v in params.items():
        d = defaults.get(k)
        if isinstance(v, float) and isinstance(d, float) and abs(v - d) <= 1e-12 * max(1.0, abs(d)):
            continue
        out[k] = v
    return out


@dataclass
class Setting:
    law: str
    label: str
    params: dict[str, Any]
    #: the paper's own gains
    paper: bool = False
    meta: dict[str, float] = field(default_factory=dict)

    def key(self) -> str:
        return json.dumps(self.params, sort_keys=True)


def gain_settings(grid: Grid, defaults: dict[str, Any]) -> list[Setting]:
    out = []
    for f in grid.ftsmc_factors:
        for z in grid.ftsmc_zetas:
            p = {n: defaults[n] * f for n in MANIFOLD_GAINS}
            p["zeta"] = z
            out.append(Setting("FTSMC", f"FTSMC gains x{f:g}, zeta={z:g}", differing(p, defaults),
                               meta={"factor": f, "zeta": z}))
    for lam in grid.csmc_lambdas:
        for z in grid.csmc_zetas:
            p = {"law": "CSMC", "lambda": lam, "zeta": z}
            out.append(Setting("CSMC", f"CSMC lambda={lam:g}, zeta={z:g}", differing(p, defaults),
                               meta={"lambda": lam, "zeta": z}))
    for s in out:
        s.paper = s.params in ({}, {"law": "CSMC"})
    return out


def paper_setting(law: str) -> Setting:
    return Setting(law, f"{law} paper gains", {} if law == "FTSMC" else {"law": "CSMC"}, paper=True)


def random_states(n: int, seed: int = SEED) -> list[tuple[float, float, float, float]]:
    """``n`` states from ``default_rng(seed)``: angles uniform in +-THETA_BOX, rates in +-DTHETA_BOX."""
    u = np.random.default_rng(seed).uniform(-1.0, 1.0, (n, 4))
    box = np.array([THETA_BOX, DTHETA_BOX, THETA_BOX, DTHETA_BOX])
    return [tuple(float(v) for v in row * box) for row in u]


def candidate_params(beta2: float, b_factor: float, defaults: dict[str, Any]) -> dict[str, Any]:
    beta1 = beta2 / (2.0 - beta2)
    p: dict[str, Any] = {"beta11": beta1, "beta21": beta1, "beta12": beta2, "beta22": beta2}
    for n in ("B11", "B12", "B21", "B22"):
        p[n] = defaults[n] * b_factor
    p.update(zeta2=ZETA2, kappa2=KAPPA2, integral_start="on_manifold")
    return differing(p, defaults)


def run_until_fallen(plant, controller, sc: Scenario, fallen: float | None) -> Result:
    """One run, ended as failed once an angle error exceeds ``fallen`` rad (checked every
    0.25 s): a pendulum that far over is not caught again within the torque limits studied,
    and the plant's own divergence check would take far longer to stop the run."""
    if fallen is None:
        return run_scenario(plant, controller, sc)
    t_wall = time.perf_counter()
    loop = ClosedLoop(plant, controller, sc)
    loop.initialize()
    cols = [loop.columns.index(n) for n in ("e1", "e2")]
    chunk = max(1, int(round(0.25 / sc.step)))
    while loop.ok and loop.n < loop.N:
        loop.advance(loop.n + chunk)
        worst = float(np.max(np.abs(loop.data[max(0, loop.n - chunk):loop.n + 1, cols])))
        if loop.ok and worst > fallen:
            loop.ok = False
            loop.message = f"fallen: an angle error beyond {fallen:g} rad by t = {loop.data[loop.n, 0]:.6g} s"
    loop.finish()
    return loop.result(wall_time=time.perf_counter() - t_wall)


def run_batch(specs: Sequence[dict[str, Any]], plant_fmu: bytes, controller_fmu: bytes,
              engine: str = "native") -> list[dict[str, Any]]:
    """Runs each spec (``params``, ``x0``, ``stop``, ``step``) on this worker's FMU instances (a
    Dask task), on the ``native`` or the ``fmpy`` engine (the same rows); returns the spec with
    the run's metrics."""
    cache = sw.worker_native_cache() if engine == "native" else sw.worker_cache()
    key = source_key(plant_fmu, controller_fmu)
    out = []
    for spec in specs:
        pair = cache.get(plant_fmu, controller_fmu, key)
        sc = Scenario(stop=spec["stop"], step=spec["step"], law=None, beta=None, x0=tuple(spec["x0"]),
                      controller_params=dict(spec["params"]))
        t_wall = time.perf_counter()
        try:
            m = (pair.metrics(sc, 0.5 * spec["stop"], fallen=spec.get("fallen")) if engine == "native"
                 else sw.run_metrics(run_until_fallen(pair[0], pair[1], sc, spec.get("fallen")),
                                     tail=0.5 * spec["stop"]))
        except FMIError as exc:
            cache.drop(plant_fmu, controller_fmu, key)
            m = {"ok": False, "steps": 0, "message": str(exc).replace("\n", " ")[:300],
                 "settle_1e-2": None, "settle_1e-3": None, "peak_abs_U": None}
        m.pop("ultimate_bound", None)
        out.append({**spec, **m, "wall_s": time.perf_counter() - t_wall})
    return out


def run_specs(specs: list[dict[str, Any]], client, plant_bytes: bytes, ctrl_bytes: bytes, fmus, label: str,
              progress: bool, ship: bool, engine: str = "native") -> list[dict[str, Any]]:
    """The specs on the Dask client, in batches; results in the order of ``specs``."""
    threads = max(1, sum(client.nthreads().values()))
    indexed = [{**s, "index": i} for i, s in enumerate(specs)]
    # the longest runs first, so that the last batches are short ones
    indexed.sort(key=lambda s: -s["stop"] / s["step"])
    size = max(1, math.ceil(len(indexed) / (6 * threads)))
    task = sw.shipped(run_batch) if ship else run_batch
    futures = [client.submit(task, b, fmus[0], fmus[1], engine, pure=False) for b in sw.batches(indexed, size)]
    got = sw.gather(futures, len(specs), progress, desc=label)
    got.sort(key=lambda r: r["index"])
    if [r["index"] for r in got] != list(range(len(specs))):
        raise RuntimeError(f"expected {len(specs)} runs but got {len(got)}")
    return got


# --------------------------------------------------------------------------------------------
# Tables: aggregation, Pareto fronts, the fronts at equal torque
# --------------------------------------------------------------------------------------------

def _settle_stats(values: list[float | None]) -> tuple[int, float | None, float | None]:
    """(settled, worst, median) of settling times, ``None`` = not settled: the worst only when
    every state settled, the median counting a state that did not as later than any."""
    settled = sorted(v for v in values if v is not None)
    n = len(values)
    worst = settled[-1] if settled and len(settled) == n else None
    full = settled + [math.inf] * (n - len(settled))
    med = float(np.median(full)) if n else None
    return len(settled), worst, (med if med is not None and math.isfinite(med) else None)


def aggregate(runs: list[dict[str, Any]], setting: Setting, u_max: float, states: str,
              selection: str = "") -> dict[str, Any]:
    n1, w1, m1 = _settle_stats([r["settle_1e-3"] for r in runs])
    n2, w2, m2 = _settle_stats([r["settle_1e-2"] for r in runs])
    peaks = [r["peak_abs_U"] for r in runs if r["peak_abs_U"] is not None]
    params = {**setting.params, **({"U_max": float(u_max)} if u_max else {})}
    return {"law": setting.law, "setting": setting.label, "params": json.dumps(params, sort_keys=True),
            "u_max": u_max, "states": states, "n_states": len(runs), "selection": selection,
            "settled_1e-3": n1, "settle_1e-3_worst": w1, "settle_1e-3_median": m1,
            "settled_1e-2": n2, "settle_1e-2_worst": w2, "settle_1e-2_median": m2,
            "peak_abs_U": max(peaks) if peaks else None, "failed": sum(not r["ok"] for r in runs),
            "stop": runs[0]["stop"], "step": runs[0]["step"]}


def pareto_front(rows: list[dict[str, Any]], x: str = "peak_abs_U", y: str = "settle_1e-3_worst") -> list[dict[str, Any]]:
    """The rows no other row beats in both ``x`` and ``y`` (lower is better; a row without
    either is on no front), sorted by ``x``: along it, ``y`` falls strictly."""
    pts = sorted((r for r in rows if r.get(x) is not None and r.get(y) is not None), key=lambda r: (r[x], r[y]))
    front: list[dict[str, Any]] = []
    for r in pts:
        if not front or r[y] < front[-1][y]:
            front.append(r)
    return front


def best_within(front: list[dict[str, Any]], peak: float, x: str = "peak_abs_U", y: str = "settle_1e-3_worst"):
    """The front's best ``y`` with ``x <= peak``, None when no point is within."""
    within = [r[y] for r in front if r[x] <= peak]
    return min(within) if within else None


def equal_torque(fronts: dict[str, list[dict[str, Any]]], n: int = 25,
                 y: str = "settle_1e-3_worst") -> dict[str, Any] | None:
    """The two laws' fronts (of ``y`` against peak torque) at equal peak torque, at ``n``
    log-spaced torques over the range both fronts cover: at each, the best ``y`` of each law with
    a peak within it."""
    if any(len(f) == 0 for f in fronts.values()):
        return None
    lo = max(f[0]["peak_abs_U"] for f in fronts.values())
    hi = min(f[-1]["peak_abs_U"] for f in fronts.values())
    if not hi >= lo:
        return None
    grid = np.geomspace(lo, hi, n) if hi > lo else np.array([lo])
    pts = []
    for p in grid:
        ft, cs = best_within(fronts["FTSMC"], p, y=y), best_within(fronts["CSMC"], p, y=y)
        pts.append({"peak": float(p), "FTSMC": ft, "CSMC": cs})
    ratio = [q["CSMC"] / q["FTSMC"] for q in pts]
    diff = [q["CSMC"] - q["FTSMC"] for q in pts]
    return {"lo": float(lo), "hi": float(hi), "points": pts, "ftsmc_faster": sum(d > 0 for d in diff),
            "csmc_faster": sum(d < 0 for d in diff), "n": len(pts),
            "ratio_min": min(ratio), "ratio_median": float(np.median(ratio)), "ratio_max": max(ratio),
            "diff_min": min(diff), "diff_median": float(np.median(diff)), "diff_max": max(diff)}


def growth(rows: list[dict[str, Any]], lo: float, hi: float) -> float | None:
    """Least-squares slope [s/decade] of the 1e-3 settling time against log10(scale) over the
    scales in [lo, hi]; None unless every one of them settled (and there are two)."""
    pts = [(math.log10(r["scale"]), r["settle_1e-3"]) for r in rows if lo <= r["scale"] <= hi]
    if len(pts) < 2 or any(y is None for _, y in pts):
        return None
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


def fixed_time_summary(ft_rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    out = []
    for cand in dict.fromkeys(r["candidate"] for r in ft_rows):
        rows = sorted((r for r in ft_rows if r["candidate"] == cand), key=lambda r: r["scale"])
        big = [r for r in rows if r["scale"] >= 10]
        top = max(r["scale"] for r in rows)
        last = [r for r in rows if r["scale"] >= top / 10 - 1e-9]
        s_big = growth(rows, 10, top)
        s_last = growth(last, top / 10, top)
        peaks = [r["peak_abs_U"] for r in rows if r["peak_abs_U"] is not None]
        one = next((r for r in rows if r["scale"] == 1.0), None)
        out.append({
            "candidate": cand, "beta_i2": rows[0]["beta_i2"], "beta_i1": rows[0]["beta_i1"],
            "B_factor": rows[0]["B_factor"], "params": rows[0]["params"],
            "settled": sum(r["settle_1e-3"] is not None for r in rows), "n": len(rows),
            "failed": sum(not r["ok"] for r in rows),
            "settle_by_scale": {r["scale"]: r["settle_1e-3"] for r in rows},
            "peak_by_scale": {r["scale"]: r["peak_abs_U"] for r in rows},
            "slope_large": s_big, "slope_last_decade": s_last,
            "max_settle": max((r["settle_1e-3"] for r in rows if r["settle_1e-3"] is not None), default=None),
            "levels_off": s_last is not None and s_last <= LEVEL_SLOPE and all(r["settle_1e-3"] is not None for r in big),
            "peak_max": max(peaks) if peaks else None, "peak_x1": one["peak_abs_U"] if one else None,
        })
    return out


# --------------------------------------------------------------------------------------------
# The whole comparison
# --------------------------------------------------------------------------------------------

def open_client(scheduler: str | None, workers: int, processes: bool = True):
    """A client of the cluster at ``scheduler``, or of a new LocalCluster (one thread per worker;
    ``processes``: a process per worker, for the fmpy master, which holds the GIL; the native
    engine steps without it); returns (client, cluster or None)."""
    from dask.distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler), None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=processes, dashboard_address=None)
    return Client(cluster), cluster


def run_comparison(grid: Grid, *, client, plant: Path, controller: Path, progress: bool = False,
                   ship: bool = False, engine: str = "native") -> dict[str, Any]:
    """Parts 1-3 on the client, on the ``native`` or the ``fmpy`` engine (``ship`` needs
    ``fmpy``: the native engine comes with the installed package); returns the rows, the
    fronts and the timings."""
    if ship and engine == "native":
        raise ValueError("--ship-code sends the Python code only: it runs with --engine fmpy")
    defaults = controller_defaults(controller)
    settings = gain_settings(grid, defaults)
    for law in LAWS:
        if not any(s.paper and s.law == law for s in settings):
            settings.append(paper_setting(law))
    rnd = random_states(grid.n_random)
    state_sets = {"paper": [tuple(PAPER_X0)], "random": rnd}

    if ship:
        sw.ship_code()
    client.register_plugin(sw.FmuCachePlugin(), name=sw.PLUGIN)
    plant_bytes, ctrl_bytes = Path(plant).read_bytes(), Path(controller).read_bytes()
    key = source_key(plant_bytes, ctrl_bytes)[:16]
    fmus = [client.submit(bytes, data, key=f"tcipc-fmu-{name}-{key}")
            for name, data in (("plant", plant_bytes), ("controller", ctrl_bytes))]

    def spec(part, setting, u_max, states, i, x0, stop, step, **extra):
        params = dict(setting.params)
        if u_max:
            params["U_max"] = float(u_max)
        return {"part": part, "setting": setting.key(), "u_max": u_max, "states": states, "i": i,
                "x0": list(x0), "params": params, "stop": stop, "step": step, **extra}

    # part 1 and part 3 together (they are independent), then part 2 from part 1's rows
    specs1 = [spec(1, s, 0.0, name, i, x0, grid.stop, grid.step, fallen=FALLEN)
              for s in settings for name, xs in state_sets.items() for i, x0 in enumerate(xs)]
    candidates = [("paper FTSMC", 21 / 20, 1.0, {})]
    for b2, bf in grid.candidates:
        candidates.append((f"beta_i2={b2:g}, B x{bf:g}, both extensions", b2, bf, candidate_params(b2, bf, defaults)))
    cand_settings = {name: Setting("FTSMC", name, p) for name, _, _, p in candidates}
    specs3 = [spec(3, cand_settings[name], 0.0, "scale", j, tuple(s * v for v in PAPER_X0), grid.ft_stop,
                   grid.ft_step, candidate=name, beta_i2=b2, beta_i1=b2 / (2 - b2), B_factor=bf, scale=s)
              for name, b2, bf, _ in candidates for j, s in enumerate(grid.scales)]
    t0 = time.perf_counter()
    runs13 = run_specs(specs1 + specs3, client, plant_bytes, ctrl_bytes, fmus, "parts 1 and 3", progress, ship, engine)
    t1 = time.perf_counter()
    runs1, runs3 = runs13[:len(specs1)], runs13[len(specs1):]

    by_setting = {s.key(): s for s in settings}
    rows = []
    for s in settings:
        for name in state_sets:
            rs = [r for r in runs1 if r["setting"] == s.key() and r["states"] == name]
            rows.append(aggregate(rs, s, 0.0, name, "paper gains" if s.paper else ""))
    fronts = {name: {law: pareto_front([r for r in rows if r["law"] == law and r["states"] == name
                                        and r["u_max"] == 0.0]) for law in LAWS} for name in state_sets}

    # part 2: per limit and law, the best setting within it (random states) and the paper's gains
    chosen: list[tuple[Setting, float, str]] = []
    for u in grid.u_max:
        for law in LAWS:
            best = None
            for r in fronts["random"][law]:
                if r["peak_abs_U"] <= u and (best is None or r["settle_1e-3_worst"] < best["settle_1e-3_worst"]):
                    best = r
            if best is not None:
                chosen.append((by_setting[best["params"]], u, f"best within U_max={u:g}"))
            paper = next(s for s in settings if s.paper and s.law == law)
            if best is None or by_setting[best["params"]] is not paper:
                chosen.append((paper, u, "paper gains"))
    specs2 = [spec(2, s, u, "random", i, x0, grid.stop, grid.step, selection=sel, fallen=FALLEN)
              for s, u, sel in chosen for i, x0 in enumerate(rnd)]
    t2 = time.perf_counter()
    runs2 = run_specs(specs2, client, plant_bytes, ctrl_bytes, fmus, "part 2", progress, ship, engine) if specs2 else []
    t3 = time.perf_counter()
    for s, u, sel in chosen:
        rs = [r for r in runs2 if r["setting"] == s.key() and r["u_max"] == u and r["selection"] == sel]
        rows.append(aggregate(rs, s, u, "random", sel))

    ft_rows = [{"candidate": r["candidate"], "beta_i2": r["beta_i2"], "beta_i1": r["beta_i1"],
                "B_factor": r["B_factor"], "params": json.dumps(r["params"], sort_keys=True), "scale": r["scale"],
                **dict(zip(("theta1_0", "dtheta1_0", "theta2_0", "dtheta2_0"), r["x0"])),
                "ok": r["ok"], "settle_1e-3": r["settle_1e-3"], "settle_1e-2": r["settle_1e-2"],
                "peak_abs_U": r["peak_abs_U"], "steps": r["steps"], "stop": r["stop"], "step": r["step"],
                "message": r["message"]} for r in runs3]

    def part_stats(runs):
        return {"runs": len(runs), "steps": int(sum(r["steps"] for r in runs)),
                "worker_s": float(sum(r["wall_s"] for r in runs))}

    return {"rows": rows, "fronts": fronts, "runs1": runs1,
            "gravity_torque": defaults["m"] * defaults["g"] * defaults["l"] * THETA_BOX, "runs2": runs2, "ft_rows": ft_rows,
            "ft_summary": fixed_time_summary(ft_rows), "states": state_sets,
            "equal_torque": {name: equal_torque(fronts[name]) for name in state_sets},
            "equal_torque_median": {name: equal_torque({law: pareto_front(
                [r for r in rows if r["law"] == law and r["states"] == name and r["u_max"] == 0.0],
                y="settle_1e-3_median") for law in LAWS}, y="settle_1e-3_median") for name in state_sets},
            "timing": {"parts 1+3 wall_s": t1 - t0, "part 2 wall_s": t3 - t2,
                       "part 1": part_stats(runs1), "part 2": part_stats(runs2), "part 3": part_stats(runs3),
                       "threads": max(1, sum(client.nthreads().values()))}}


# --------------------------------------------------------------------------------------------
# Output: CSV, plots, report section
# --------------------------------------------------------------------------------------------

def _cell(x):
    if x is None:
        return ""
    if isinstance(x, (bool, np.bool_)):
        return "true" if x else "false"
    if isinstance(x, (float, np.floating)):
        return repr(float(x))
    return x


def write_table(rows: list[dict[str, Any]], columns: Sequence[str], path: Path):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([_cell(r.get(c)) for c in columns])


def read_table(path: Path) -> list[dict[str, Any]]:
    """The rows of :func:`write_table`, numbers as float, empty cells as None."""
    text = {"law", "setting", "params", "states", "selection", "candidate", "message"}
    rows = []
    with open(path, newline="") as f:
        for raw in csv.DictReader(f):
            rows.append({k: (v if k in text else None if v == "" else v == "true" if v in ("true", "false")
                             else float(v)) for k, v in raw.items()})
    return rows


COLORS = {"FTSMC": "tab:blue", "CSMC": "tab:orange"}


def plot(out: dict[str, Any], grid: Grid, outdir: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outdir.mkdir(parents=True, exist_ok=True)
    files = []
    rows = out["rows"]
    fig, axes = plt.subplots(1, 2, figsize=(13, 5))
    for ax, name in zip(axes, ("paper", "random")):
        for law in LAWS:
            rs = [r for r in rows if r["law"] == law and r["states"] == name and r["u_max"] == 0.0]
            ok = [r for r in rs if r["settle_1e-3_worst"] is not None]
            ax.scatter([r["peak_abs_U"] for r in ok], [r["settle_1e-3_worst"] for r in ok], color=COLORS[law],
                       alpha=0.35, s=25, label=f"{law} settings")
            nos = [r for r in rs if r["settle_1e-3_worst"] is None and r["peak_abs_U"] is not None]
            if nos:
                ax.scatter([r["peak_abs_U"] for r in nos], [grid.stop] * len(nos), color=COLORS[law], marker="x",
                           label=f"{law}: not every state settled by t = {grid.stop:g} s")
            f = out["fronts"][name][law]
            if f:
                ax.step([r["peak_abs_U"] for r in f], [r["settle_1e-3_worst"] for r in f], where="post",
                        color=COLORS[law], lw=2, marker="o", label=f"{law} Pareto front")
            for r in rs:
                if r["selection"] == "paper gains" and r["settle_1e-3_worst"] is not None:
                    ax.scatter([r["peak_abs_U"]], [r["settle_1e-3_worst"]], color=COLORS[law], marker="*", s=220,
                               edgecolor="k", zorder=5, label=f"{law} paper gains")
        eq = out["equal_torque"][name]
        if eq:
            ax.axvspan(eq["lo"], eq["hi"], color="gray", alpha=0.1, label="range both fronts cover")
        log_axes(ax, "peak |U| over the state set [N m]", "worst settling time to 1e-3 rad [s]")
        n = len(out["states"][name])
        ax.set_title(f"{'the paper x0' if name == 'paper' else f'{n} random states'}")
        ax.legend(fontsize=7)
    fig.suptitle(f"Speed against effort (h = {grid.step:g} s, t = 0..{grid.stop:g} s)")
    files.append(save(fig, outdir / "comparison_pareto.png"))

    runs2 = out["runs2"]
    paper_runs = [r for r in runs2 if r["selection"] == "paper gains"]
    limits = list(grid.u_max)
    fig, axes = plt.subplots(len(LAWS), len(limits), figsize=(3.2 * len(limits), 6.4), sharex=True, sharey=True,
                             squeeze=False)
    for i, law in enumerate(LAWS):
        for j, u in enumerate(limits):
            ax = axes[i, j]
            rs = [r for r in paper_runs if r["u_max"] == u and r["params"].get("law", "FTSMC") == law]
            yes = [r for r in rs if r["settle_1e-3"] is not None]
            no = [r for r in rs if r["settle_1e-3"] is None]
            ax.scatter([r["x0"][0] for r in yes], [r["x0"][2] for r in yes], color="tab:green", s=18,
                       label="settles (1e-3 rad)")
            ax.scatter([r["x0"][0] for r in no], [r["x0"][2] for r in no], color="tab:red", marker="x", s=22,
                       label="does not")
            ax.set_title(f"{law} paper gains, U_max={u:g}: {len(yes)}/{len(rs)}", fontsize=9)
            ax.grid(alpha=0.3)
            if i == len(LAWS) - 1:
                ax.set_xlabel("theta1_0 [rad]")
            if j == 0:
                ax.set_ylabel("theta2_0 [rad]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"Under an actuator limit: the random states that settle by t = {grid.stop:g} s")
    files.append(save(fig, outdir / "comparison_saturation.png"))

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 5))
    for s in out["ft_summary"]:
        rs = sorted((r for r in out["ft_rows"] if r["candidate"] == s["candidate"]), key=lambda r: r["scale"])
        x = [r["scale"] for r in rs]
        y = [r["settle_1e-3"] if r["settle_1e-3"] is not None else np.nan for r in rs]
        line, = a1.plot(x, y, "o-", label=s["candidate"])
        bad = [r["scale"] for r in rs if r["settle_1e-3"] is None]
        if bad:
            a1.scatter(bad, [grid.ft_stop] * len(bad), marker="x", color=line.get_color())
        a2.plot(x, [r["peak_abs_U"] if r["ok"] and r["peak_abs_U"] else np.nan for r in rs], "o-",
                color=line.get_color(), label=s["candidate"])
    log_axes(a1, "scale of the paper's x0", "settling time to 1e-3 rad [s] (x: not settled or failed)")
    a1.legend(fontsize=7)
    log_axes(a2, "scale of the paper's x0", "peak |U| [N m] (completed runs)", log_y=True)
    fig.suptitle(f"Fixed time, in fact? (h = {grid.ft_step:g} s, t = 0..{grid.ft_stop:g} s)")
    files.append(save(fig, outdir / "fixed_time.png"))
    return files


def _f(x, nd=3):
    if x is None:
        return "—"
    if isinstance(x, float) and (abs(x) >= 1e5 or (0 < abs(x) < 1e-3)):
        return f"{x:.{nd}g}"
    return f"{x:.{nd}f}" if isinstance(x, float) and abs(x) < 10 else f"{x:.{max(0, nd - 2)}f}" if isinstance(x, float) else str(x)


BEGIN, END = "<!-- comparison: begin -->", "<!-- comparison: end -->"


def report_section(out: dict[str, Any], grid: Grid, grid_name: str, command: str, runtime: float) -> str:
    L: list[str] = []
    w = L.append
    tm = out["timing"]
    w(BEGIN)
    w("## FTSMC against CSMC at equal effort, under actuator limits, and fixed time in fact\n")
    w(f"Generated by `{command}` ({grid.note}) in {runtime:.0f} s of wall time on {tm['threads']} Dask worker "
      f"threads; every number below comes from these runs. Parts 1-2: h = {grid.step:g} s, t = 0..{grid.stop:g} s; "
      f"part 3: h = {grid.ft_step:g} s, t = 0..{grid.ft_stop:g} s (the settling has happened well before the end "
      "where a run settles; a run that has not settled by then counts as not settled). Gauss-Seidel master, "
      "consistent betas, zero references.\n")
    w("| part | runs | closed-loop steps | worker time [s] |")
    w("|---|---|---|---|")
    for p in ("part 1", "part 2", "part 3"):
        s = tm[p]
        w(f"| {p} | {s['runs']} | {s['steps']:,} | {s['worker_s']:.0f} |")
    w(f"\nWall time: parts 1 and 3 together {tm['parts 1+3 wall_s']:.0f} s, part 2 {tm['part 2 wall_s']:.0f} s. "
      f"States: `paper` = the paper's x0; `random` = {len(out['states']['random'])} states (seed {SEED}), angles "
      f"uniform in +-{THETA_BOX:g} rad, rates in +-{DTHETA_BOX:g} rad/s. Settling = the time after which "
      "|e1| and |e2| stay below the tolerance until the end. Rows: `results/comparison.csv`, "
      "`results/fixed_time.csv`; any row is one `scripts/cosim` per state: `--x0` the state, "
      "`--set controller.NAME=VALUE` for each entry of its `params`, `--stop` and `--step` its own.\n")

    w("### 1. Speed against effort\n")
    w("FTSMC: all manifold gains C_ij, B_ij times a factor, with zeta; CSMC: lambda and zeta. Pareto front: "
      "the settings that no other setting of the same law beats in both worst settling time to 1e-3 rad and "
      "peak |U| (`comparison_pareto.png`).\n")
    for name in ("paper", "random"):
        w(f"Pareto fronts, state set `{name}`:\n")
        w("| law | setting | peak abs U [N m] | worst settle 1e-3 [s] | median [s] | worst settle 1e-2 [s] | settled |")
        w("|---|---|---|---|---|---|---|")
        for law in LAWS:
            for r in out["fronts"][name][law]:
                w(f"| {law} | {r['setting']} | {_f(r['peak_abs_U'])} | {_f(r['settle_1e-3_worst'])} | "
                  f"{_f(r['settle_1e-3_median'])} | {_f(r['settle_1e-2_worst'])} | {r['settled_1e-3']}/{r['n_states']} |")
        w("")
        for law in LAWS:
            p = next(r for r in out["rows"] if r["law"] == law and r["states"] == name and r["u_max"] == 0.0
                     and r["selection"] == "paper gains")
            w(f"- {law} at the paper's gains: peak |U| {_f(p['peak_abs_U'])} N m, worst settling "
              f"{_f(p['settle_1e-3_worst'])} s ({p['settled_1e-3']}/{p['n_states']} settled).")
        w("")
    w("**At equal peak torque, which law settles faster?** At each of 25 log-spaced peak torques P over the range "
      "both fronts cover, the best worst-case settling time of each law among its settings with peak |U| <= P:\n")
    w("| state set | torque range [N m] | FTSMC faster at | CSMC faster at | CSMC / FTSMC time: min, median, max | CSMC - FTSMC [s]: min, median, max |")
    w("|---|---|---|---|---|---|")
    for kind, eqs in (("worst", out["equal_torque"]), ("median", out["equal_torque_median"])):
        for name in ("paper", "random"):
            eq = eqs[name]
            label = name if kind == "worst" else f"{name} (median settling)"
            if name == "paper" and kind == "median":
                continue  # one state: the median is the worst
            if eq is None:
                w(f"| {label} | the fronts do not overlap | | | | |")
                continue
            w(f"| {label} | {_f(eq['lo'])} .. {_f(eq['hi'])} | {eq['ftsmc_faster']}/{eq['n']} | "
              f"{eq['csmc_faster']}/{eq['n']} | {_f(eq['ratio_min'], 2)}, {_f(eq['ratio_median'], 2)}, "
              f"{_f(eq['ratio_max'], 2)} | {_f(eq['diff_min'])}, {_f(eq['diff_median'])}, {_f(eq['diff_max'])} |")
    w("")
    w(answer_equal_torque(out))
    w("")

    w("### 2. Under an actuator limit\n")
    w("Per limit and law: the fastest setting of part 1 (random states) whose unsaturated peak |U| is within "
      "the limit (its runs do not saturate, so they repeat part 1), and the paper's gains, clamped to "
      "+-U_max, from the random states (`comparison_saturation.png`: which states settle with the paper's "
      "gains).\n")
    w("| U_max [N m] | law | selection | setting | settled 1e-3 | worst [s] | median [s] | peak abs U [N m] | failed |")
    w("|---|---|---|---|---|---|---|---|---|")
    for r in out["rows"]:
        if r["u_max"] > 0:
            w(f"| {r['u_max']:g} | {r['law']} | {r['selection']} | {r['setting']} | {r['settled_1e-3']}/{r['n_states']} | "
              f"{_f(r['settle_1e-3_worst'])} | {_f(r['settle_1e-3_median'])} | {_f(r['peak_abs_U'])} | {r['failed']} |")
    w("")
    w(answer_saturation(out, grid))
    w(f"Both laws cancel eq. (1)'s dynamics, and its gravity term alone, m g l theta, needs "
      f"{out['gravity_torque']:.1f} N m at theta = {THETA_BOX:g} rad (the controller's nominal m, g, l).\n")
    missing = [(u, law) for u in grid.u_max for law in LAWS
               if not any(r["u_max"] == u and r["law"] == law and r["selection"].startswith("best") for r in out["rows"])]
    if missing:
        w("No setting of the grid stays within: " + ", ".join(f"U_max={u:g} for {law}" for u, law in missing)
          + " (only the paper's gains, saturated, run there).\n")

    w("### 3. Fixed time, in fact\n")
    w(f"Candidates: `beta_i2` with `beta_i1 = beta_i2/(2 - beta_i2)` and the B_ij times a factor, each with "
      f"fixed-time reaching (zeta2 = {ZETA2:g}, kappa2 = {KAPPA2:g}) and the start on the manifold; and the "
      f"paper's FTSMC as it is. From the paper's x0 times each scale, h = {grid.ft_step:g} s "
      f"(`fixed_time.png`). Slope = least-squares slope of the 1e-3 settling time against log10(scale); "
      f"levels off = at most {LEVEL_SLOPE:g} s per decade over the last decade with every large scale settled.\n")
    w("| candidate | " + " | ".join(f"x{s:g}" for s in grid.scales) + " | slope x10..x" + f"{max(grid.scales):g}"
      + " [s/dec] | slope last decade [s/dec] | levels off | peak abs U at x1 [N m] | max peak abs U [N m] |")
    w("|---|" + "---|" * (len(grid.scales) + 5))
    for s in out["ft_summary"]:
        rs = {r["scale"]: r for r in out["ft_rows"] if r["candidate"] == s["candidate"]}
        cells = [("failed" if not rs[x]["ok"] else _f(rs[x]["settle_1e-3"])) for x in grid.scales]
        w(f"| {s['candidate']} | " + " | ".join(cells) + f" | {_f(s['slope_large'])} | {_f(s['slope_last_decade'])} | "
          f"{'yes' if s['levels_off'] else 'no'} | {_f(s['peak_x1'])} | {_f(s['peak_max'])} |")
    w("")
    fails = [r for r in out["ft_rows"] if not r["ok"]]
    if fails:
        w("Failed runs: " + "; ".join(f"{r['candidate']} x{r['scale']:g}: {r['message'][:160]}" for r in fails) + "\n")
    w(answer_fixed_time(out, grid))
    w(END)
    return "\n".join(L) + "\n"


def answer_equal_torque(out: dict[str, Any]) -> str:
    parts = []
    for name in ("paper", "random"):
        eq = out["equal_torque"][name]
        if eq is None:
            parts.append(f"State set `{name}`: the two fronts cover no common range of peak torque.")
            continue
        if eq["ftsmc_faster"] == eq["n"]:
            verdict = "FTSMC settles faster at every torque"
        elif eq["csmc_faster"] == eq["n"]:
            verdict = "CSMC settles faster at every torque"
        else:
            verdict = (f"neither law wins everywhere (FTSMC faster at {eq['ftsmc_faster']}, CSMC at "
                       f"{eq['csmc_faster']} of {eq['n']} torques)")
        parts.append(f"State set `{name}`, peak torques {_f(eq['lo'])} .. {_f(eq['hi'])} N m: {verdict}; CSMC's "
                     f"worst settling time is {_f(eq['ratio_min'], 2)} .. {_f(eq['ratio_max'], 2)} times FTSMC's "
                     f"(median {_f(eq['ratio_median'], 2)}), a difference CSMC - FTSMC of {_f(eq['diff_min'])} .. "
                     f"{_f(eq['diff_max'])} s (median {_f(eq['diff_median'])} s).")
    return "**Answer.** " + " ".join(parts)


def answer_saturation(out: dict[str, Any], grid: Grid) -> str:
    def share(law, selection):
        cells = []
        for u in grid.u_max:
            r = next((r for r in out["rows"] if r["u_max"] == u and r["law"] == law
                      and r["selection"].startswith(selection)), None)
            cells.append(f"{r['settled_1e-3']}/{r['n_states']}" if r else "none within")
        return ", ".join(cells)

    limits = "/".join(f"{u:g}" for u in grid.u_max)
    return ("**Answer.** Random states that settle to 1e-3 rad at U_max = " + limits + " N m: with the paper's "
            "gains, FTSMC " + share("FTSMC", "paper") + "; CSMC " + share("CSMC", "paper")
            + "; with the best setting within the limit, FTSMC " + share("FTSMC", "best") + "; CSMC "
            + share("CSMC", "best") + ". A failed run is one whose pendulum fell (an angle error beyond "
            f"{FALLEN:.3g} rad, the run ends there) or whose plant left its divergence bound.\n")


def answer_fixed_time(out: dict[str, Any], grid: Grid) -> str:
    summ = out["ft_summary"]
    fixed = [s for s in summ if s["levels_off"]]
    L = []
    bound = fixed_time_reaching_bound(5.0, 0.9, ZETA2, KAPPA2)
    L.append(f"**Bounds from the theory.** Reaching, with fixed-time reaching: T_reach <= {_f(bound)} s whatever "
             "V0 (docs/model.md, with zeta = 5, kappa = 0.9); with the start on the manifold S(0) = 0 and there is "
             "no reaching phase. Sliding phase (eq. 8, a second-order system): the fixed-time argument for it is "
             "one of homogeneity (the high powers dominate far from the origin with a positive degree, "
             "beta_i2 - 1) and gives a bound's existence, no number; none is set beside the measured times.\n")
    if fixed:
        L.append("**Answer.** Fixed-time by the runs (settling time levels off over x10 .. x" + f"{max(grid.scales):g}): "
                 + "; ".join(f"{s['candidate']} (at most {_f(s['max_settle'])} s, last decade "
                             f"{_f(s['slope_last_decade'])} s/decade; peak |U| {_f(s['peak_x1'])} N m at x1, "
                             f"{_f(s['peak_max'])} N m at worst)" for s in fixed) + ".")
    else:
        L.append("**Answer.** No candidate is fixed-time within this range by the criterion above.")
    base = next((s for s in summ if s["candidate"] == "paper FTSMC"), None)
    ranked = sorted((s for s in summ if s["slope_last_decade"] is not None and s is not base),
                    key=lambda s: s["slope_last_decade"])
    if base and base["slope_last_decade"] and ranked:
        b = ranked[0]
        L.append(f" The closest: {b['candidate']}, whose settling time grows by {_f(b['slope_last_decade'])} s "
                 f"per decade over the last decade ({_f(b['slope_last_decade'] / base['slope_last_decade'], 2)} "
                 f"of the paper FTSMC's {_f(base['slope_last_decade'])}), at most {_f(b['max_settle'])} s "
                 f"over the scales, for a peak |U| of {_f(b['peak_x1'])} N m at x1 and {_f(b['peak_max'])} N m "
                 "at the largest scale.")
    rest = [s for s in summ if not s["levels_off"]]
    if rest:
        L.append(" Not levelling off: " + "; ".join(
            f"{s['candidate']} (slope {_f(s['slope_large'])} s/decade over x10 and up, last decade "
            f"{_f(s['slope_last_decade'])}, {s['failed']} failed runs)" for s in rest) + ".")
    return "".join(L) + "\n"


def write_section(path: Path, section: str):
    """Puts ``section`` into the report at ``path``: in place of the previous one, else at the end."""
    text = path.read_text() if path.is_file() else "# Results\n\n"
    if BEGIN in text and END in text:
        head, rest = text.split(BEGIN, 1)
        tail = rest.split(END, 1)[1].lstrip("\n")
        text = head + section + ("\n" + tail if tail else "")
    else:
        text = text.rstrip("\n") + "\n\n" + section
    path.write_text(text)


def summary_json(out: dict[str, Any], grid_name: str, command: str, runtime: float) -> dict[str, Any]:
    return {"grid": grid_name, "command": command, "runtime_s": runtime, "timing": out["timing"],
            "equal_torque": out["equal_torque"], "equal_torque_median": out["equal_torque_median"],
            "fronts": out["fronts"], "fixed_time": out["ft_summary"]}


# --------------------------------------------------------------------------------------------
# tcipc-compare
# --------------------------------------------------------------------------------------------

def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="tcipc-compare", description=__doc__.split("\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    add_arguments(ap)
    return ap


def add_arguments(ap: argparse.ArgumentParser, default_grid: str = "full"):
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


def compare(args, command: str) -> int:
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
    write_table(out["rows"], COLUMNS, results / "comparison.csv")
    write_table(out["ft_rows"], FT_COLUMNS, results / "fixed_time.csv")
    files = plot(out, grid, results)
    from .metrics import to_json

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
