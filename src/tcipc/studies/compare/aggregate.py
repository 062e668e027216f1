"""The comparison's aggregation: per setting and state set the settling statistics, the Pareto
fronts, the two laws' fronts at equal torque, the fixed-time summary per candidate; and its two
CSV tables written and read back."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, TypedDict, TypeVar, cast

import numpy as np

from tcipc import table
from tcipc.sim.metrics import RunMetrics, slope_per_decade
from tcipc.studies.compare.design import LEVEL_SLOPE, Setting, Spec

#: A row of results/comparison.csv: one setting on one state set (under one actuator limit).
ComparisonRow = TypedDict("ComparisonRow", {
    "law": str, "setting": str, "params": str, "u_max": float, "states": str, "n_states": int, "selection": str,
    "settled_1e-3": int, "settle_1e-3_worst": "float | None", "settle_1e-3_median": "float | None",
    "settled_1e-2": int, "settle_1e-2_worst": "float | None", "settle_1e-2_median": "float | None",
    "peak_abs_U": "float | None", "failed": int, "stop": float, "step": float})
#: A row of results/fixed_time.csv: one part-3 candidate from one scale of the paper's x0.
FixedTimeRow = TypedDict("FixedTimeRow", {
    "candidate": str, "beta_i2": float, "beta_i1": float, "B_factor": float, "params": str, "scale": float,
    "theta1_0": float, "dtheta1_0": float, "theta2_0": float, "dtheta2_0": float, "ok": bool,
    "settle_1e-3": "float | None", "settle_1e-2": "float | None", "peak_abs_U": "float | None", "steps": int,
    "stop": float, "step": float, "message": str})
#: Columns of results/comparison.csv and results/fixed_time.csv, in order.
COLUMNS = tuple(ComparisonRow.__annotations__)
FT_COLUMNS = tuple(FixedTimeRow.__annotations__)

Row = TypeVar("Row", bound=Mapping[str, Any])


class TorquePoint(TypedDict):
    """The two laws' best ``y`` within the peak torque ``peak`` (each front has a point within:
    ``peak`` is in the range both cover)."""

    peak: float
    FTSMC: float
    CSMC: float


class EqualTorque(TypedDict):
    """:func:`equal_torque`: the torque range both fronts cover, the points, how many favour
    each law, and the ratios CSMC / FTSMC and differences CSMC - FTSMC over them."""

    lo: float
    hi: float
    points: list[TorquePoint]
    ftsmc_faster: int
    csmc_faster: int
    n: int
    ratio_min: float
    ratio_median: float
    ratio_max: float
    diff_min: float
    diff_median: float
    diff_max: float


class FixedTimeSummary(TypedDict):
    """:func:`fixed_time_summary` of one part-3 candidate over the scales of the paper's x0."""

    candidate: str
    beta_i2: float
    beta_i1: float
    B_factor: float
    params: str
    settled: int
    n: int
    failed: int
    settle_by_scale: dict[float, float | None]
    peak_by_scale: dict[float, float | None]
    slope_large: float | None
    slope_last_decade: float | None
    max_settle: float | None
    levels_off: bool
    peak_max: float | None
    peak_x1: float | None


class PartStats(TypedDict):
    """A part's runs, their steps and their summed wall time on the workers."""

    runs: int
    steps: int
    worker_s: float


#: The wall times of the comparison's parts, their :class:`PartStats` and the Dask threads.
Timing = TypedDict("Timing", {
    "parts 1+3 wall_s": float, "part 2 wall_s": float, "part 1": PartStats, "part 2": PartStats,
    "part 3": PartStats, "threads": int})


class CompareRun(Spec, RunMetrics):
    """A run of the comparison: its spec, its metrics and its wall time on the worker."""

    wall_s: float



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


def aggregate(runs: Sequence[CompareRun], setting: Setting, u_max: float, states: str,
              selection: str = "") -> ComparisonRow:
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


def pareto_front(rows: Sequence[Row], x: str = "peak_abs_U", y: str = "settle_1e-3_worst") -> list[Row]:
    """The rows no other row beats in both ``x`` and ``y`` (lower is better; a row without
    either is on no front), sorted by ``x``: along it, ``y`` falls strictly."""
    pts = sorted((r for r in rows if r.get(x) is not None and r.get(y) is not None), key=lambda r: (r[x], r[y]))
    front: list[Row] = []
    for r in pts:
        if not front or r[y] < front[-1][y]:
            front.append(r)
    return front


def best_within(front: Sequence[Mapping[str, Any]], peak: float, x: str = "peak_abs_U", y: str = "settle_1e-3_worst") -> Any:
    """The front's best ``y`` with ``x <= peak``, None when no point is within."""
    within = [r[y] for r in front if r[x] <= peak]
    return min(within) if within else None


class Comparison(TypedDict):
    """What :func:`~tcipc.studies.compare.run.run_comparison` gives: the rows of
    results/comparison.csv and results/fixed_time.csv, the runs of parts 1 and 2, the Pareto
    fronts and the fronts at equal torque per state set and law, the fixed-time summary, the
    state sets, the controller's ``zeta``, ``kappa``, a pendulum's gravity torque at the box's
    edge, and the timing."""

    rows: list[ComparisonRow]
    fronts: dict[str, dict[str, list[ComparisonRow]]]
    runs1: list[CompareRun]
    gravity_torque: float
    zeta: float
    kappa: float
    runs2: list[CompareRun]
    ft_rows: list[FixedTimeRow]
    ft_summary: list[FixedTimeSummary]
    states: dict[str, list[tuple[float, float, float, float]]]
    equal_torque: dict[str, EqualTorque | None]
    equal_torque_median: dict[str, EqualTorque | None]
    timing: Timing


def equal_torque(fronts: Mapping[str, Sequence[Mapping[str, Any]]], n: int = 25,
                 y: str = "settle_1e-3_worst") -> EqualTorque | None:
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
    pts: list[TorquePoint] = []
    for p in grid:
        ft, cs = best_within(fronts["FTSMC"], p, y=y), best_within(fronts["CSMC"], p, y=y)
        pts.append({"peak": float(p), "FTSMC": ft, "CSMC": cs})
    ratio = [q["CSMC"] / q["FTSMC"] for q in pts]
    diff = [q["CSMC"] - q["FTSMC"] for q in pts]
    return {"lo": float(lo), "hi": float(hi), "points": pts, "ftsmc_faster": sum(d > 0 for d in diff),
            "csmc_faster": sum(d < 0 for d in diff), "n": len(pts),
            "ratio_min": min(ratio), "ratio_median": float(np.median(ratio)), "ratio_max": max(ratio),
            "diff_min": min(diff), "diff_median": float(np.median(diff)), "diff_max": max(diff)}


def growth(rows: Sequence[FixedTimeRow], lo: float, hi: float) -> float | None:
    """Least-squares slope [s/decade] of the 1e-3 settling time against log10(scale) over the
    scales in [lo, hi]; None unless every one of them settled (and there are two)."""
    within = [r for r in rows if lo <= r["scale"] <= hi]
    times = [r["settle_1e-3"] for r in within]
    if len(within) < 2 or any(t is None for t in times):
        return None
    return slope_per_decade([r["scale"] for r in within], [t for t in times if t is not None])


def fixed_time_summary(ft_rows: Sequence[FixedTimeRow]) -> list[FixedTimeSummary]:
    out: list[FixedTimeSummary] = []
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
# Output: CSV, plots, report section
# --------------------------------------------------------------------------------------------

def read_comparison(path: Path) -> list[ComparisonRow]:
    """The rows of results/comparison.csv typed back (empty cells as None)."""
    return cast("list[ComparisonRow]", table.read_csv(
        path, text=("law", "setting", "params", "states", "selection"),
        ints=("n_states", "settled_1e-3", "settled_1e-2", "failed")))


def read_fixed_time(path: Path) -> list[FixedTimeRow]:
    """The rows of results/fixed_time.csv typed back (empty cells as None)."""
    return cast("list[FixedTimeRow]", table.read_csv(path, text=("candidate", "params", "message"), ints=("steps",)))


