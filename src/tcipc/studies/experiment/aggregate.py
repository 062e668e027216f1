"""The fixed-time study's table and its growth of the settling time per decade of initial
error, from the runs' metrics."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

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
    pts = [(math.log10(r["initial_error"]), r[key]) for r in rows if r[key] is not None]
    failed = sum(1 for r in rows if r[key] is None)
    if len(pts) < 2:
        return {"slope_s_per_decade": None, "min": None, "max": None, "n": len(pts), "not_settled": failed}
    x, y = np.array(pts).T
    slope = float(np.polyfit(x, y, 1)[0])
    return {"slope_s_per_decade": slope, "min": float(y.min()), "max": float(y.max()), "n": len(pts),
            "not_settled": failed}


