"""The fixed-time study's table and its growth of the settling time per decade of initial
error, from the runs' metrics."""

from __future__ import annotations

from typing import Any

from tcipc.sim.metrics import slope_per_decade
from tcipc.studies.experiment.design import VARIANTS


def study_table(study: dict[str, Any]) -> list[dict[str, Any]]:
    rows = []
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


def growth(rows: list[dict[str, Any]], key: str = "settle_1e-3") -> dict[str, Any]:
    """Least-squares slope of a time against log10(initial error), in s per decade, over the
    runs that settled; and the range of the times."""
    settled = [r for r in rows if r[key] is not None]
    failed = len(rows) - len(settled)
    if len(settled) < 2:
        return {"slope_s_per_decade": None, "min": None, "max": None, "n": len(settled), "not_settled": failed}
    times = [float(r[key]) for r in settled]
    return {"slope_s_per_decade": slope_per_decade([r["initial_error"] for r in settled], times),
            "min": min(times), "max": max(times), "n": len(settled), "not_settled": failed}


def summary(table: list[dict[str, Any]]) -> dict[str, Any]:
    """Per variant: the growth over all initial states and over the scales, the largest peak
    torque and the largest reaching time."""
    out: dict[str, Any] = {}
    for v in VARIANTS:
        rows = [r for r in table if r["variant"] == v]
        scale_rows = [r for r in rows if r["init"].startswith("scale")]
        peaks = [r["peak_abs_U"] for r in rows if r["peak_abs_U"] is not None]
        reach = [r["reach_S_1e-3"] for r in rows if r["reach_S_1e-3"] is not None]
        out[v] = {"all": growth(rows), "scales": growth(scale_rows),
                  "max_peak_U": max(peaks) if peaks else None, "max_reach": max(reach) if reach else None}
    return out
