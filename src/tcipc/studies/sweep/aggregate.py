"""The sweep's rows: results/sweep.csv written and read back, and the summary per law."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tcipc import table
from tcipc.studies.sweep.design import LAWS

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



def write_csv(rows: list[dict[str, Any]], path: Path) -> None:
    """results/sweep.csv."""
    table.write_csv(rows, COLUMNS, path)


def read_csv(path: Path) -> list[dict[str, Any]]:
    """The rows of :func:`write_csv`, typed back."""
    return table.read_csv(path, text=("law", "message"), ints=("sample", "steps"))


def summary(rows: list[dict[str, Any]], laws: Sequence[str] = LAWS) -> dict[str, dict[str, Any]]:
    out = {}
    for law in laws:
        rs = [r for r in rows if r["law"] == law]
        if not rs:
            continue

        def q(key: str, p: float, rs: list[dict[str, Any]] = rs) -> float | None:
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


