"""Metrics of a closed-loop run and the reaching bounds of docs/model.md ("What the theory
promises")."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, TypedDict

import numpy as np

if TYPE_CHECKING:
    from typing_extensions import NotRequired  # typing has it from Python 3.11 on

    from tcipc.sim.scenario import Result

def reaching_bound(v0: float, zeta: float, kappa: float) -> float:
    """Finite-time reaching bound of docs/model.md ("What the theory promises").

    With ``V = (S1^2 + S2^2)/2`` the FTSMC law gives ``dV/dt <= -a V - b V^rho``, with
    ``a = 2``, ``b = zeta 2^rho``, ``rho = (kappa + 1)/2``, so ``S = 0`` is reached by::

        T_reach <= ln(1 + a V0^(1-rho) / b) / (a (1 - rho))

    It grows (slowly, as ``ln V0^(1-rho)``) with ``V0``; ``V0 = 0`` gives 0.
    """
    a = 2.0
    rho = (kappa + 1.0) / 2.0
    b = zeta * 2.0 ** rho
    if v0 <= 0.0:
        return 0.0
    return math.log1p(a * v0 ** (1.0 - rho) / b) / (a * (1.0 - rho))


def fixed_time_reaching_bound(zeta: float, kappa: float, zeta2: float, kappa2: float) -> float | None:
    """V0-free reaching bound of docs/model.md's fixed-time reaching extension.

    With ``zeta2 sig^kappa2(S_i)`` added (``kappa2 > 1``)::

        dV/dt <= -2V - zeta 2^rho V^rho - 2 zeta2 V^rho2,   rho2 = (kappa2 + 1)/2
        T_reach <= 1/(zeta 2^rho (1 - rho)) + 1/(2 zeta2 (rho2 - 1))

    whatever ``V0`` is. ``None`` when the extension is off (``zeta2 <= 0``).
    """
    if zeta2 is None or zeta2 <= 0.0:
        return None
    rho = (kappa + 1.0) / 2.0
    rho2 = (kappa2 + 1.0) / 2.0
    bound: float = 1.0 / (zeta * 2.0 ** rho * (1.0 - rho)) + 1.0 / (2.0 * zeta2 * (rho2 - 1.0))
    return bound


def slope_per_decade(x: Sequence[float], y: Sequence[float]) -> float:
    """The least-squares slope of ``y`` against ``log10(x)`` (a time's growth per decade of
    initial error or scale)."""
    pts = [(math.log10(a), b) for a, b in zip(x, y)]
    lx, ly = np.array(pts).T
    return float(np.polyfit(lx, ly, 1)[0])


def settle_time(t: np.ndarray, x: np.ndarray, tol: float) -> float | None:
    """The time after which ``|x| < tol`` holds up to the end of the record, None if never
    (including when the last sample is not below ``tol`` or is NaN)."""
    below = np.abs(x) < tol  # NaN compares False
    if len(below) == 0 or not below[-1]:
        return None
    bad = np.nonzero(~below)[0]
    if len(bad) == 0:
        return float(t[0])
    return float(t[bad[-1] + 1])


def first_time(t: np.ndarray, x: np.ndarray, tol: float) -> float | None:
    hit = np.nonzero(np.abs(x) < tol)[0]
    return float(t[hit[0]]) if len(hit) else None


def _f(x: Any) -> float | None:
    v = float(x)
    return v if math.isfinite(v) else None


#: The metrics of one pendulum in :class:`ScenarioMetrics`.
PendulumMetrics = TypedDict("PendulumMetrics", {
    "e0": "float | None", "de0": "float | None", "S0": "float | None",
    "settle_1e-2": "float | None", "settle_1e-3": "float | None", "first_S_below_1e-3": "float | None",
    "peak_abs_U": "float | None", "final_e": "float | None", "final_de": "float | None",
    "final_S": "float | None", "max_abs_e_second_half": "float | None"})

#: The metrics of one run of the experiment (:func:`compute_metrics`, JSON-ready: None where
#: undefined). A run that an FMI error ended has the required keys only; the experiment adds
#: ``settle_by_tol`` (the settling time per tolerance) and ``floor_last_2s`` (``max |e|`` over
#: the last 2 s).
ScenarioMetrics = TypedDict("ScenarioMetrics", {
    "ok": bool, "message": str, "t_end": "NotRequired[float | None]", "steps": "NotRequired[int]",
    "wall_time_s": "NotRequired[float]", "parameters": "NotRequired[dict[str, Any]]",
    "scenario": "NotRequired[dict[str, Any]]",
    "pendulum1": "NotRequired[PendulumMetrics]", "pendulum2": "NotRequired[PendulumMetrics]",
    "settle_1e-2": "float | None", "settle_1e-3": "float | None", "reach_S_1e-3": "float | None",
    "peak_abs_U": "float | None", "V0": "NotRequired[float | None]",
    "T_reach_bound_V0": "float | None", "T_reach_bound_fixed": "float | None", "T_reach_bound": "float | None",
    "settle_by_tol": "NotRequired[dict[str, float | None]]", "floor_last_2s": "NotRequired[float | None]"})


def failed_scenario(message: str) -> ScenarioMetrics:
    """The metrics of a run of the experiment that an FMI error ended."""
    return {"ok": False, "message": message, "settle_1e-2": None, "settle_1e-3": None,
            "reach_S_1e-3": None, "peak_abs_U": None, "T_reach_bound": None,
            "T_reach_bound_V0": None, "T_reach_bound_fixed": None}


def _pendulum(res: Result, i: int) -> PendulumMetrics:
    t = res.time[: res.n_done + 1]
    e = res[f"e{i}"][: res.n_done + 1]
    S = res[f"S{i}"][: res.n_done + 1]
    U = res[f"U{i}"][: res.n_done + 1]
    de = res[f"de{i}"][: res.n_done + 1]
    tail = t >= t[-1] - 0.5 * (t[-1] - t[0])
    return {
        "e0": _f(e[0]), "de0": _f(de[0]), "S0": _f(S[0]),
        "settle_1e-2": settle_time(t, e, 1e-2) if res.ok else None,
        "settle_1e-3": settle_time(t, e, 1e-3) if res.ok else None,
        "first_S_below_1e-3": first_time(t, S, 1e-3),
        "peak_abs_U": _f(np.nanmax(np.abs(U))),
        "final_e": _f(e[-1]), "final_de": _f(de[-1]), "final_S": _f(S[-1]),
        "max_abs_e_second_half": _f(np.nanmax(np.abs(e[tail]))),
    }


def _both(a: float | None, b: float | None) -> float | None:
    return None if a is None or b is None else max(a, b)


def compute_metrics(res: Result) -> ScenarioMetrics:
    """Metrics of one run (JSON-ready: None where undefined)."""
    t = res.time[: res.n_done + 1]
    p1, p2 = _pendulum(res, 1), _pendulum(res, 2)
    law = res.parameters.get("law", res.scenario.law)
    S10, S20 = res["S1"][0], res["S2"][0]
    v0 = 0.5 * (S10 ** 2 + S20 ** 2)
    zeta, kappa = res.parameters.get("zeta"), res.parameters.get("kappa")
    zeta2, kappa2 = res.parameters.get("zeta2", 0.0), res.parameters.get("kappa2", 1.5)
    tb: float | None = None
    tf: float | None = None
    bound: float | None = None
    if law == "FTSMC" and zeta is not None and kappa is not None and math.isfinite(v0):
        tb = reaching_bound(v0, zeta, kappa)
        tf = fixed_time_reaching_bound(zeta, kappa, zeta2, kappa2)
        bound = tb if tf is None else min(tb, tf)
    # else: the docs/model.md bound is for the FTSMC reaching law only
    return {"ok": res.ok, "message": res.message, "t_end": _f(t[-1]),
            "steps": res.n_done, "wall_time_s": round(res.wall_time, 4),
            "parameters": res.parameters, "scenario": res.scenario.to_dict(),
            "pendulum1": p1, "pendulum2": p2,
            "settle_1e-2": _both(p1["settle_1e-2"], p2["settle_1e-2"]),
            "settle_1e-3": _both(p1["settle_1e-3"], p2["settle_1e-3"]),
            "reach_S_1e-3": _both(p1["first_S_below_1e-3"], p2["first_S_below_1e-3"]),
            "peak_abs_U": max(p1["peak_abs_U"] or 0.0, p2["peak_abs_U"] or 0.0) if res.n_done >= 0 else None,
            "V0": _f(v0), "T_reach_bound_V0": tb, "T_reach_bound_fixed": tf, "T_reach_bound": bound}


#: The metrics of one run of a study (:func:`run_metrics`): settling times to 1e-2 and 1e-3 rad of
#: both pendulums, the peak ``|U|`` and the ultimate bound (``max |e|`` over the tail window).
RunMetrics = TypedDict("RunMetrics", {
    "ok": bool, "steps": int, "message": str, "settle_1e-2": "float | None", "settle_1e-3": "float | None",
    "peak_abs_U": "float | None", "ultimate_bound": "float | None"})


def failed_run(message: str) -> RunMetrics:
    """The metrics of a run that an FMI error ended before it stepped."""
    return {"ok": False, "steps": 0, "message": message, "settle_1e-2": None, "settle_1e-3": None,
            "peak_abs_U": None, "ultimate_bound": None}


def run_metrics(res: Result, tail: float) -> RunMetrics:
    """The per-run metrics from a result (``None`` where undefined)."""
    n = res.n_done
    t = res.time[: n + 1]
    e = np.stack([res["e1"][: n + 1], res["e2"][: n + 1]])
    u = np.stack([res["U1"][: n + 1], res["U2"][: n + 1]])
    err = np.max(np.abs(e), axis=0)  # both pendulums
    window = t >= t[-1] - tail - 1e-12
    bound = float(np.max(err[window])) if res.ok else None
    return {"ok": bool(res.ok), "steps": int(n), "message": res.message,
            "settle_1e-2": settle_time(t, err, 1e-2) if res.ok else None,
            "settle_1e-3": settle_time(t, err, 1e-3) if res.ok else None,
            "peak_abs_U": float(np.nanmax(np.abs(u))) if n >= 0 else None,
            "ultimate_bound": bound if bound is None or math.isfinite(bound) else None}


def to_json(obj: object) -> str:
    def clean(o: object) -> object:
        if isinstance(o, float):
            return o if math.isfinite(o) else None
        if isinstance(o, dict):
            return {str(k): clean(v) for k, v in o.items()}
        if isinstance(o, (list, tuple)):
            return [clean(v) for v in o]
        if isinstance(o, (np.floating,)):
            return clean(float(o))
        if isinstance(o, (np.integer,)):
            return int(o)
        return o

    return json.dumps(clean(obj), indent=2, allow_nan=False)

