"""The studies' CSV tables and the numbers in their reports, in one place.

A cell is written so that it reads back bit for bit: ``None`` as an empty cell, booleans as
``true``/``false``, floats in their shortest round-trip digits (``repr``), or in 17 significant
digits for results/robustness.csv (:func:`cell17`)."""

from __future__ import annotations

import csv
from collections.abc import Callable, Collection, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np


def cell(x: object) -> object:
    """``x`` as a CSV cell (see the module)."""
    if x is None:
        return ""
    if isinstance(x, (bool, np.bool_)):
        return "true" if x else "false"
    if isinstance(x, (float, np.floating)):
        return repr(float(x))
    return x


def cell17(x: object) -> str:
    """``x`` as a cell of results/robustness.csv: floats with 17 significant digits."""
    if x is None:
        return ""
    if isinstance(x, float):
        return f"{x:.17g}"
    return str(x)


def write_csv(rows: Sequence[Mapping[str, Any]], columns: Sequence[str], path: Path,
              fmt: Callable[[object], object] = cell) -> None:
    """``rows`` under the header ``columns`` (a missing key is an empty cell), creating the folder;
    ``fmt`` writes a cell (:func:`cell`, or :func:`cell17`)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([fmt(r.get(c)) for c in columns])


def read_csv(path: Path, text: Collection[str], ints: Collection[str] = ()) -> list[dict[str, Any]]:
    """The rows of :func:`write_csv` typed back: the ``text`` columns as written, an empty cell as
    ``None``, the ``ints`` columns as int, ``true``/``false`` as bool, the rest as float."""
    rows = []
    with open(path, newline="") as f:
        for raw in csv.DictReader(f):
            rows.append({k: v if k in text else None if v == "" else int(v) if k in ints
                         else v == "true" if v in ("true", "false") else float(v) for k, v in raw.items()})
    return rows


def fixed(x: object, nd: int = 3) -> str:
    """A number of the experiment's report: ``nd`` decimals, in exponent form below 1e-3 and from
    1e4 on; ``—`` for ``None``, ``yes``/``no`` for a boolean."""
    if x is None:
        return "—"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        if x != 0 and (abs(x) >= 1e4 or abs(x) < 1e-3):
            return f"{x:.{nd}e}"
        return f"{x:.{nd}f}"
    return str(x)


def short(x: object, nd: int = 3) -> str:
    """A number of the comparison's report: ``nd`` significant digits below 1e-3 and from 1e5
    on, ``nd`` decimals below 10, ``nd - 2`` decimals above; ``—`` for ``None``."""
    if x is None:
        return "—"
    if isinstance(x, float) and (abs(x) >= 1e5 or (0 < abs(x) < 1e-3)):
        return f"{x:.{nd}g}"
    return f"{x:.{nd}f}" if isinstance(x, float) and abs(x) < 10 else f"{x:.{max(0, nd - 2)}f}" if isinstance(x, float) else str(x)


def significant(x: float | None, digits: int = 2) -> str:
    """A number of the robustness report: ``digits`` significant digits, ``-`` for ``None`` or a
    non-finite value."""
    if x is None or not np.isfinite(x):
        return "-"
    return f"{x:.{digits}g}"
