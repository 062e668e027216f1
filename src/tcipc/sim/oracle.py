"""Eq. (1) of docs/model.md, the plant, written from that page and not from the Rust code: the
one independent oracle of the Python side. The pure-Python plant of
:mod:`tcipc.sim.reference_model`, the plant's fmpy tests and the work-precision reference
(:mod:`tcipc.bench.work_precision`) all integrate this right-hand side.

State ``x = [theta1, dtheta1, theta2, dtheta2]``, inputs ``u = (U1, U2, d1, d2)``::

    ddtheta_i = Xi_i + U_i / (c m l^2) + d_i,   c = 1 - M / (m + M)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

#: The paper's plant parameters (docs/model.md).
PAPER: dict[str, float] = {"g": 9.8, "M": 10.0, "m": 10.0, "l": 1.0, "k": 1.0, "omega": 5.0,
                           "omega1": 2.0, "omega2": 2.0, "F": 1.0}


def xi_terms(p: Mapping[str, float], t: float) -> tuple[float, float, float]:
    """The coupling's time functions ``xi = sin(omega t)``, ``xt1 = sin(omega1 t)``,
    ``xt2 = sin(omega2 t) + F``."""
    xi = math.sin(p["omega"] * t)
    xt1 = math.sin(p["omega1"] * t)
    xt2 = math.sin(p["omega2"] * t) + p["F"]
    return xi, xt1, xt2


def drift(p: Mapping[str, float], t: float, th1: float, dth1: float, th2: float,
          dth2: float) -> tuple[float, float, float]:
    """``(Xi_1, Xi_2, c)``: the right-hand side of eq. (1) without ``U_i`` and ``d_i`` (the
    controller's ``Xi_i``), and ``c``."""
    c = 1.0 - p["M"] / (p["m"] + p["M"])
    l, m, M, g, k = p["l"], p["m"], p["M"], p["g"], p["k"]
    xi, xt1, xt2 = xi_terms(p, t)
    q = k * (xi - c * l) / (c * m * l * l)
    x1 = g / (c * l) * th1 - (m / M) * dth1 * dth1 * math.sin(th1) + q * (-xi * th1 + xi * th2 - xt1 + xt2)
    x2 = g / (c * l) * th2 - (m / M) * dth2 * dth2 * math.sin(th2) + q * (-xi * th2 + xi * th1 - xt2 + xt1)
    return x1, x2, c


def rhs(t: float, x: Sequence[float], u: Sequence[float] = (0.0, 0.0, 0.0, 0.0),
        p: Mapping[str, float] = PAPER) -> list[float]:
    """``dx/dt`` of eq. (1) at ``t``, inputs ``u = (U1, U2, d1, d2)``."""
    th1, dth1, th2, dth2 = x
    U1, U2, d1, d2 = u
    x1, x2, c = drift(p, t, th1, dth1, th2, dth2)
    gain = 1.0 / (c * p["m"] * p["l"] ** 2)
    return [dth1, x1 + gain * U1 + d1, dth2, x2 + gain * U2 + d2]
