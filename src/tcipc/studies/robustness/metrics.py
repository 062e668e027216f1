"""The robustness study's metrics and rows (:mod:`tcipc.studies.robustness` runs the study).

Every metric is taken on the sample grid ``t_n = n h`` of one run, from the plant's true
angles and the U the plant received (the applied U: the controller's output delayed by the
input delay, if any). The U applied over ``[t_n, t_n + h]`` is the one at ``t_n``, so the
applied U are the samples ``t_n < t_N``.

- ``status``: ``ok``; ``discard`` (the plant ended a step with ``fmi2Discard``); ``diverged``
  (any |state| > :data:`DIVERGED`, or a non-finite value).
- ``rms_e``: RMS of theta_1 and theta_2 pooled over the samples 5 <= t_n <= 10 s.
- ``max_e``: the largest |theta_i| over the same samples.
- ``settle_1e-3``: the first sample time after which max_i |theta_i| stays below 1e-3 rad.
- ``tv_u1``: the total variation of the applied U_1 over the samples 5 <= t_n < 10 s, per
  second (N m/s): chattering.
- ``peak_u``: the largest applied |U_i| with t_n > 0.1 s.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from tcipc import table
from tcipc.sim.metrics import settle_time
from tcipc.sim.scenario import Result

#: |state| above which a run counts as diverged.
DIVERGED = 50.0
#: The scored window [TAIL_START, TAIL_END] s and the settling tolerance.
TAIL_START = 5.0
TAIL_END = 10.0
SETTLE_TOL = 1e-3
#: peak_u ignores the first PEAK_AFTER s (the reaching transient).
PEAK_AFTER = 0.1

CSV_COLUMNS = ("law", "lambda", "effect", "level", "seed", "h", "status", "rms_e", "max_e", "settle_1e-3",
               "tv_u1", "peak_u")


def _eps(t: np.ndarray) -> float:
    """A tolerance for comparing sample times (t_n = n h carries rounding of n h)."""
    return 1e-9 * max(1.0, float(np.max(np.abs(t)))) if len(t) else 0.0


def tail_mask(t: np.ndarray, closed: bool = True) -> np.ndarray:
    """The samples TAIL_START <= t_n <= TAIL_END (``closed``) or < TAIL_END."""
    eps = _eps(t)
    upper = t <= TAIL_END + eps if closed else t < TAIL_END - eps
    return (t >= TAIL_START - eps) & upper


def rms_e(t: np.ndarray, theta: np.ndarray) -> float:
    """RMS of both angles (``theta`` of shape (2, len(t))) pooled over the tail."""
    x = theta[:, tail_mask(t)]
    return float(np.sqrt(np.mean(x * x)))


def max_e(t: np.ndarray, theta: np.ndarray) -> float:
    return float(np.max(np.abs(theta[:, tail_mask(t)])))


def settle(t: np.ndarray, theta: np.ndarray, tol: float = SETTLE_TOL) -> float | None:
    return settle_time(t, np.max(np.abs(theta), axis=0), tol)


def tv_u1(t: np.ndarray, u1: np.ndarray) -> float:
    """Total variation of U_1 over consecutive samples TAIL_START <= t_n < TAIL_END, divided by
    the window's length."""
    u = u1[tail_mask(t, closed=False)]
    return float(np.sum(np.abs(np.diff(u)))) / (TAIL_END - TAIL_START)


def peak_u(t: np.ndarray, u: np.ndarray) -> float:
    """The largest |U_i| (``u`` of shape (2, len(t))) applied with t_n > PEAK_AFTER, that is
    over the intervals that start at PEAK_AFTER < t_n < t_N."""
    mask = t > PEAK_AFTER + _eps(t)
    mask[-1] = False
    return float(np.max(np.abs(u[:, mask])))


def applied_u(res: Result) -> np.ndarray:
    """The U the plant received, shape (2, N+1)."""
    names = ("U1_applied", "U2_applied") if "U1_applied" in res.columns else ("U1", "U2")
    return np.stack([res[n] for n in names])


def status(res: Result) -> str:
    if not res.ok:
        return "discard" if "Discard" in res.message else "diverged"
    states = np.stack([res[n] for n in ("theta1", "dtheta1", "theta2", "dtheta2")])
    if not np.all(np.isfinite(states)) or float(np.max(np.abs(states))) > DIVERGED:
        return "diverged"
    return "ok"


@dataclass
class Row:
    """One run of the study, a row of ``results/robustness.csv`` (metrics None unless ok)."""

    law: str
    lam: float | None
    effect: str
    level: str
    seed: int | None
    h: float
    status: str
    rms_e: float | None = None
    max_e: float | None = None
    settle: float | None = None
    tv_u1: float | None = None
    peak_u: float | None = None


def row_from_result(res: Result, law: str, lam: float | None, effect: str, level: str,
                    seed: int | None) -> Row:
    st = status(res)
    row = Row(law=law, lam=lam, effect=effect, level=level, seed=seed, h=float(res.scenario.step), status=st)
    if st != "ok":
        return row
    t = res.time
    theta = np.stack([res["theta1"], res["theta2"]])
    u = applied_u(res)
    row.rms_e, row.max_e, row.settle = rms_e(t, theta), max_e(t, theta), settle(t, theta)
    row.tv_u1, row.peak_u = tv_u1(t, u[0]), peak_u(t, u)
    return row


def write_csv(rows: Sequence[Row], path: Path) -> None:
    table.write_csv([dict(zip(CSV_COLUMNS, (getattr(r, fl.name) for fl in fields(Row)))) for r in rows],
                    CSV_COLUMNS, path, fmt=table.cell17)


def read_csv(path: Path) -> list[Row]:
    def num(s: str) -> float | None:
        return None if s == "" else float(s)

    out = []
    with path.open(newline="") as f:
        for d in csv.DictReader(f):
            out.append(Row(law=d["law"], lam=num(d["lambda"]), effect=d["effect"], level=d["level"],
                           seed=None if d["seed"] == "" else int(d["seed"]), h=float(d["h"]), status=d["status"],
                           rms_e=num(d["rms_e"]), max_e=num(d["max_e"]), settle=num(d["settle_1e-3"]),
                           tv_u1=num(d["tv_u1"]), peak_u=num(d["peak_u"])))
    return out


def finite(x: float | None) -> bool:
    return x is not None and math.isfinite(x)
