"""The sweep's design: the laws, the plant's mismatched parameters, the ranges of the Monte
Carlo samples (initial state, mismatch, disturbances), the samples drawn by index from a seed,
and the check that a plant FMU has every variable the sweep sets."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TypedDict

import numpy as np

from tcipc.sim.scenario import MEASUREMENTS, PLANT_INPUTS, PLANT_X0

LAWS = ("FTSMC", "CSMC")
MISMATCHED = ("m", "M", "l", "k")
#: The plant's variables the sweep sets (the drawn initial state, the mismatched parameters,
#: the disturbances) and connects, by these names: it has no name mapping.
PLANT_VARIABLES = PLANT_X0 + MISMATCHED + ("d1", "d2") + MEASUREMENTS + PLANT_INPUTS

#: One Monte Carlo sample: its index, the initial state, the factors of the plant's
#: :data:`MISMATCHED` parameters (``f_<name>``) and their largest deviation from 1, and the
#: disturbances ``d_k(t) = A_k sin(w_k t + p_k)``.
Sample = TypedDict("Sample", {
    "sample": int, "theta1_0": float, "dtheta1_0": float, "theta2_0": float, "dtheta2_0": float,
    "f_m": float, "f_M": float, "f_l": float, "f_k": float, "mismatch": float,
    "A1": float, "w1": float, "p1": float, "A2": float, "w2": float, "p2": float})


def factor(sample: Sample, name: str) -> float:
    """The sample's factor of the plant's parameter ``name`` (one of :data:`MISMATCHED`)."""
    factors = {"m": sample["f_m"], "M": sample["f_M"], "l": sample["f_l"], "k": sample["f_k"]}
    return factors[name]

# --------------------------------------------------------------------------------------------
# Samples
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Ranges:
    """What is sampled, uniformly: initial angles in ``[-theta, theta]`` rad and rates in
    ``[-dtheta, dtheta]`` rad/s; the plant's ``m, M, l, k`` times factors in
    ``[1 - mismatch, 1 + mismatch]``; disturbance amplitudes in ``[0, dist_max]`` rad/s^2,
    angular frequencies in ``dist_freq`` rad/s, phases in ``[0, 2 pi)``."""

    theta: float = 0.5
    dtheta: float = 0.5
    mismatch: float = 0.2
    dist_max: float = 5.0
    dist_freq: tuple[float, float] = (0.5, 5.0)


def make_samples(n: int, seed: int, ranges: Ranges = Ranges()) -> list[Sample]:
    """``n`` samples from ``default_rng(seed)``, one fixed-size draw per sample, so sample ``i``
    is the same whatever ``n`` is."""
    if n < 0:
        raise ValueError(f"expected a number of samples >= 0 but was {n}")
    rng = np.random.default_rng(seed)
    u = rng.random((n, 14))  # per sample: 4 state, 4 mismatch, 6 disturbance draws
    lo_w, hi_w = ranges.dist_freq
    out = []
    for i in range(n):
        r = [float(x) for x in u[i]]  # plain floats: they go to CSV and over the wire
        f_m, f_M, f_l, f_k = (1.0 + ranges.mismatch * (2 * x - 1) for x in r[4:8])  # MISMATCHED
        s: Sample = {
            "sample": i,
            "theta1_0": ranges.theta * (2 * r[0] - 1), "dtheta1_0": ranges.dtheta * (2 * r[1] - 1),
            "theta2_0": ranges.theta * (2 * r[2] - 1), "dtheta2_0": ranges.dtheta * (2 * r[3] - 1),
            "f_m": f_m, "f_M": f_M, "f_l": f_l, "f_k": f_k,
            "mismatch": max(abs(f - 1.0) for f in (f_m, f_M, f_l, f_k)),
            "A1": ranges.dist_max * r[8], "w1": lo_w + (hi_w - lo_w) * r[9], "p1": 2 * math.pi * r[10],
            "A2": ranges.dist_max * r[11], "w2": lo_w + (hi_w - lo_w) * r[12], "p2": 2 * math.pi * r[13],
        }
        out.append(s)
    return out


def check_plant(plant: Path) -> None:
    """Raises a ``ValueError`` naming what is missing when the plant FMU lacks one of
    :data:`PLANT_VARIABLES`, before any worker runs it."""
    from fmpy import read_model_description

    names = {v.name for v in read_model_description(str(plant)).modelVariables}
    missing = [n for n in PLANT_VARIABLES if n not in names]
    if missing:
        raise ValueError(
            f"{plant}: the sweep sets the plant's initial state ({', '.join(PLANT_X0)}), its "
            f"{', '.join(MISMATCHED)} and its disturbance inputs d1, d2, and connects "
            f"{', '.join(MEASUREMENTS + PLANT_INPUTS)}, by these names (it maps no names), but "
            f"the FMU has no {', '.join(missing)}; scripts/cosim --map runs a plant with other "
            "names, without --x0 from its own initial state")


