"""The comparison's design: the grids (:data:`GRIDS`), the gain settings of parts 1-2, the
random states and the fixed-time candidates of part 3, each setting recorded by what differs
from the controller's defaults."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Any, TypedDict

import numpy as np

from tcipc.studies.experiment.design import KAPPA2, ZETA2

LAWS = ("FTSMC", "CSMC")
MANIFOLD_GAINS = ("C11", "C12", "C21", "C22", "B11", "B12", "B21", "B22")
SEED = 20261218
THETA_BOX = 0.6
DTHETA_BOX = 1.0
U_MAX = (25.0, 50.0, 100.0, 200.0)
#: Parts 1-2 end a run as failed when an angle error passes this [rad] (the pendulum is over).
FALLEN = 2 * math.pi
#: A scale's settling time "levels off" when it grows by at most this much per decade over
#: the last decade of scales.
LEVEL_SLOPE = 0.05

#: Columns of results/comparison.csv.
@dataclass(frozen=True)
class Grid:
    """What runs: the gain families and state sets of parts 1-2, the candidates of part 3."""

    ftsmc_factors: tuple[float, ...]
    ftsmc_zetas: tuple[float, ...]
    csmc_lambdas: tuple[float, ...]
    csmc_zetas: tuple[float, ...]
    n_random: int
    stop: float
    step: float
    u_max: tuple[float, ...]
    #: part 3: (beta_i2, B factor) with both extensions; the paper's FTSMC always runs too
    candidates: tuple[tuple[float, float], ...]
    scales: tuple[float, ...]
    ft_stop: float
    ft_step: float
    note: str = ""


GRIDS: dict[str, Grid] = {
    # scripts/experiment: at most 13 million closed-loop steps
    "reduced": Grid(ftsmc_factors=(0.25, 0.5, 1.0, 2.0, 4.0), ftsmc_zetas=(5.0, 20.0),
                    csmc_lambdas=(1.5, 3.0, 6.0, 12.0, 24.0), csmc_zetas=(5.0, 20.0),
                    n_random=30, stop=8.0, step=1e-3, u_max=U_MAX,
                    candidates=((1.4, 1.0),), scales=(0.1, 1.0, 10.0, 100.0, 1000.0),
                    ft_stop=4.0, ft_step=1e-5,
                    note="the reduced grid of scripts/experiment: 30 random states, 5 gain factors and "
                         "lambdas, 2 part-3 candidates on 5 scales; scripts/compare runs the full one"),
    # scripts/compare: at most 52 million closed-loop steps
    "full": Grid(ftsmc_factors=(0.0625, 0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0), ftsmc_zetas=(5.0, 20.0),
                 csmc_lambdas=(1.0, 1.5, 3.0, 6.0, 12.0, 24.0, 48.0), csmc_zetas=(5.0, 20.0),
                 n_random=64, stop=8.0, step=1e-3, u_max=U_MAX,
                 candidates=((1.05, 1.0), (1.2, 1.0), (1.3, 1.0), (1.4, 1.0), (1.5, 1.0),
                             (1.4, 0.25), (1.4, 4.0)),
                 scales=(0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0),
                 ft_stop=4.0, ft_step=1e-5, note="full grid"),
    # the tests: a check of the pipeline in seconds, no figure to report
    "tiny": Grid(ftsmc_factors=(0.5, 1.0), ftsmc_zetas=(5.0,), csmc_lambdas=(3.0, 12.0), csmc_zetas=(5.0,),
                 n_random=2, stop=2.5, step=1e-3, u_max=(50.0,), candidates=((1.5, 1.0),),
                 scales=(1.0, 10.0, 100.0), ft_stop=0.5, ft_step=1e-3,
                 note="tiny grid (a check of the pipeline: horizons too short for the answers)"),
}


# --------------------------------------------------------------------------------------------
# Settings, states, runs
# --------------------------------------------------------------------------------------------

def differing(params: dict[str, Any], defaults: dict[str, Any]) -> dict[str, Any]:
    """``params`` without the entries equal to their default (to 1e-12 relative): what a row
    records and what its runs set, so that ``--set`` of the row reproduces it."""
    out = {}
    for k, v in params.items():
        d = defaults.get(k)
        if isinstance(v, float) and isinstance(d, float) and abs(v - d) <= 1e-12 * max(1.0, abs(d)):
            continue
        out[k] = v
    return out


class SpecExtras(TypedDict, total=False):
    """What a run of the comparison has beyond :class:`Spec`'s required keys: the angle error
    that ends it as fallen (parts 1-2), part 2's selection, part 3's candidate (its betas,
    B factor and scale of the paper's x0), and its place in the list of specs (``index``)."""

    fallen: float
    selection: str
    candidate: str
    beta_i2: float
    beta_i1: float
    B_factor: float
    scale: float
    index: int


class Spec(SpecExtras):
    """One run of the comparison: its part, setting (:meth:`Setting.key`), actuator limit, state
    set and index in it, initial state, the controller's parameters, stop time and step."""

    part: int
    setting: str
    u_max: float
    states: str
    i: int
    x0: list[float]
    params: dict[str, Any]
    stop: float
    step: float


@dataclass
class Setting:
    law: str
    label: str
    params: dict[str, Any]
    #: the paper's own gains
    paper: bool = False
    meta: dict[str, float] = field(default_factory=dict)

    def key(self) -> str:
        return json.dumps(self.params, sort_keys=True)


def gain_settings(grid: Grid, defaults: dict[str, Any]) -> list[Setting]:
    out = []
    for f in grid.ftsmc_factors:
        for z in grid.ftsmc_zetas:
            p = {n: defaults[n] * f for n in MANIFOLD_GAINS}
            p["zeta"] = z
            out.append(Setting("FTSMC", f"FTSMC gains x{f:g}, zeta={z:g}", differing(p, defaults),
                               meta={"factor": f, "zeta": z}))
    for lam in grid.csmc_lambdas:
        for z in grid.csmc_zetas:
            p = {"law": "CSMC", "lambda": lam, "zeta": z}
            out.append(Setting("CSMC", f"CSMC lambda={lam:g}, zeta={z:g}", differing(p, defaults),
                               meta={"lambda": lam, "zeta": z}))
    for s in out:
        s.paper = s.params in ({}, {"law": "CSMC"})
    return out


def paper_setting(law: str) -> Setting:
    return Setting(law, f"{law} paper gains", {} if law == "FTSMC" else {"law": "CSMC"}, paper=True)


def random_states(n: int, seed: int = SEED) -> list[tuple[float, float, float, float]]:
    """``n`` states from ``default_rng(seed)``: angles uniform in +-THETA_BOX, rates in +-DTHETA_BOX."""
    u = np.random.default_rng(seed).uniform(-1.0, 1.0, (n, 4))
    box = np.array([THETA_BOX, DTHETA_BOX, THETA_BOX, DTHETA_BOX])
    return [(float(a), float(b), float(c), float(d)) for a, b, c, d in u * box]


def candidate_params(beta2: float, b_factor: float, defaults: dict[str, Any]) -> dict[str, Any]:
    beta1 = beta2 / (2.0 - beta2)
    p: dict[str, Any] = {"beta11": beta1, "beta21": beta1, "beta12": beta2, "beta22": beta2}
    for n in ("B11", "B12", "B21", "B22"):
        p[n] = defaults[n] * b_factor
    p.update(zeta2=ZETA2, kappa2=KAPPA2, integral_start="on_manifold")
    return differing(p, defaults)


