"""The fixed-time study's table and its growth of the settling time per decade of initial
error, from the runs' metrics."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Literal, TypedDict

from tcipc.sim.metrics import slope_per_decade
from tcipc.studies.experiment.design import VARIANTS

if TYPE_CHECKING:
    from tcipc.studies.experiment.run import RunRecord

#: One run of the fixed-time study, a row of its table (results/metrics.json, REPORT.md).
StudyRow = TypedDict("StudyRow", {
    "variant": str, "init": str, "x0": "list[float]", "initial_error": float, "ok": bool,
    "message": str, "settle_1e-2": "float | None", "settle_1e-3": "float | None",
    "reach_S_1e-3": "float | None", "peak_abs_U": "float | None", "T_reach_bound": "float | None",
    "T_reach_bound_V0": "float | None", "T_reach_bound_fixed": "float | None", "V0": "float | None"})


class Growth(TypedDict):
    """:func:`growth`: the slope in s per decade of initial error and the range of the times
    over the ``n`` runs that settled (``None`` with fewer than two), and how many did not."""

    slope_s_per_decade: float | None
    min: float | None
    max: float | None
    n: int
    not_settled: int


class VariantSummary(TypedDict):
    """:func:`summary` of one variant."""

    all: Growth
    scales: Growth
    max_peak_U: float | None
    max_reach: float | None


def study_table(study: dict[str, RunRecord]) -> list[StudyRow]:
    rows: list[StudyRow] = []
    for r in study.values():
        m = r["metrics"]
        rows.append({
            "variant": r["meta"]["variant"], "init": r["meta"]["init"], "x0": r["meta"]["x0"],
            "initial_error": r["meta"]["initial_error"], "ok": m.get("ok"),
            "message": m.get("message") or "",
            "settle_1e-2": m.get("settle_1e-2"), "settle_1e-3": m.get("settle_1e-3"),
            "reach_S_1e-3": m.get("reach_S_1e-3"), "peak_abs_U": m.get("peak_abs_U"),
            "T_reach_bound": m.get("T_reach_bound"), "T_reach_bound_V0": m.get("T_reach_bound_V0"),
            "T_reach_bound_fixed": m.get("T_reach_bound_fixed"), "V0": m.get("V0"),
        })
    order = {v: i for i, v in enumerate(VARIANTS)}
    rows.sort(key=lambda r: (order[r["variant"]], r["init"].startswith("random"), r["initial_error"]))
    return rows


def growth(rows: Sequence[StudyRow], key: Literal["settle_1e-2", "settle_1e-3"] = "settle_1e-3") -> Growth:
    """Least-squares slope of a time against log10(initial error), in s per decade, over the
    runs that settled; and the range of the times."""
    settled = [r for r in rows if r[key] is not None]
    failed = len(rows) - len(settled)
    if len(settled) < 2:
        return {"slope_s_per_decade": None, "min": None, "max": None, "n": len(settled), "not_settled": failed}
    times = [float(x) for r in settled if (x := r[key]) is not None]
    return {"slope_s_per_decade": slope_per_decade([r["initial_error"] for r in settled], times),
            "min": min(times), "max": max(times), "n": len(settled), "not_settled": failed}


def summary(table: Sequence[StudyRow]) -> dict[str, VariantSummary]:
    """Per variant: the growth over all initial states and over the scales, the largest peak
    torque and the largest reaching time."""
    out: dict[str, VariantSummary] = {}
    for v in VARIANTS:
        rows = [r for r in table if r["variant"] == v]
        scale_rows = [r for r in rows if r["init"].startswith("scale")]
        peaks = [x for r in rows if (x := r["peak_abs_U"]) is not None]
        reach = [x for r in rows if (x := r["reach_S_1e-3"]) is not None]
        out[v] = {"all": growth(rows), "scales": growth(scale_rows),
                  "max_peak_U": max(peaks) if peaks else None, "max_reach": max(reach) if reach else None}
    return out
