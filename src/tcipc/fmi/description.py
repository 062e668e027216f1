"""Start values from an FMU's model description (FMI 2.0 or 3.0), without instantiating it: the
controller's defaults (its gains, ``zeta``, ``kappa``, the betas) and the plant's nominal
parameters, read where the studies need them rather than written out again."""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any


def start_values(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Every variable's start value by name: reals (FMI 3.0's Float64 too) as float, the rest as
    printed; the pure-Python
    models' (:data:`tcipc.fmi.cache.PYTHON_MODELS`) from :mod:`tcipc.sim.reference_model`."""
    from tcipc.fmi.cache import PYTHON_MODELS

    if path == PYTHON_MODELS:
        from tcipc.sim.reference_model import CONTROLLER_DEFAULTS

        return dict(CONTROLLER_DEFAULTS)
    from fmpy import read_model_description

    out: dict[str, Any] = {}
    for v in read_model_description(str(path)).modelVariables:
        if v.start is None:
            continue
        out[v.name] = float(v.start) if v.type in ("Real", "Float64", "Float32") else v.start
    return out


def numeric_start_values(path: str | os.PathLike[str], names: Sequence[str]) -> dict[str, float]:
    """The start values of ``names`` as floats; a ``KeyError`` names those the FMU lacks."""
    found = start_values(path)
    missing = [n for n in names if found.get(n) is None]
    if missing:
        raise KeyError(f"{path}: no start value for {', '.join(missing)}")
    return {n: float(found[n]) for n in names}
