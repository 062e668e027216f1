"""The sweep's rows: results/sweep.csv written and read back, and the summary per law."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Literal, TypedDict, cast

import numpy as np

from tcipc import table
from tcipc.studies.sweep.design import LAWS

#: One run of the sweep, a row of results/sweep.csv: the :class:`~tcipc.studies.sweep.design.Sample`,
#: the law, its :class:`~tcipc.sim.metrics.RunMetrics`, success and the run's wall time, in CSV
#: order. ``wall_s`` is the only column that may differ between runs of the same sweep.
SweepRow = TypedDict("SweepRow", {
    "sample": int, "law": str,
    "theta1_0": float, "dtheta1_0": float, "theta2_0": float, "dtheta2_0": float,
    "f_m": float, "f_M": float, "f_l": float, "f_k": float, "mismatch": float,
    "A1": float, "w1": float, "p1": float, "A2": float, "w2": float, "p2": float,
    "ok": bool, "settle_1e-2": "float | None", "settle_1e-3": "float | None", "peak_abs_U": "float | None",
    "ultimate_bound": "float | None", "success": bool,
    "steps": int, "message": str, "wall_s": float})

#: The columns of results/sweep.csv.
COLUMNS = tuple(SweepRow.__annotations__)

#: The summary of one law's runs (:func:`summary`): counts, and percentiles over the completed runs.
LawSummary = TypedDict("LawSummary", {
    "runs": int, "success_rate": float, "completed": int, "settled_1e-2": int, "settled_1e-3": int,
    "settle_1e-2_median": "float | None", "settle_1e-2_p95": "float | None",
    "settle_1e-3_median": "float | None", "settle_1e-3_p95": "float | None",
    "peak_abs_U_median": "float | None", "peak_abs_U_max": "float | None",
    "ultimate_bound_median": "float | None", "ultimate_bound_max": "float | None"})

#: The columns of a row that :func:`summary` takes percentiles of.
Measured = Literal["settle_1e-2", "settle_1e-3", "peak_abs_U", "ultimate_bound"]


def write_csv(rows: Sequence[SweepRow], path: Path) -> None:
    """results/sweep.csv."""
    table.write_csv(rows, COLUMNS, path)


def read_csv(path: Path) -> list[SweepRow]:
    """The rows of :func:`write_csv`, typed back."""
    return cast("list[SweepRow]", table.read_csv(path, text=("law", "message"), ints=("sample", "steps")))


def summary(rows: Sequence[SweepRow], laws: Sequence[str] = LAWS) -> dict[str, LawSummary]:
    """:class:`LawSummary` per law of ``laws`` that has runs."""
    out: dict[str, LawSummary] = {}
    for law in laws:
        rs = [r for r in rows if r["law"] == law]
        if not rs:
            continue

        def q(key: Measured, p: float, rs: list[SweepRow] = rs) -> float | None:
            # over the completed runs: a diverged run's last values are no property of the law
            v = [x for r in rs if (x := r[key]) is not None and r["ok"]]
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


