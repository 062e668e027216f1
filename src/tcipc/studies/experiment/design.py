"""The paper's experiment, reproduced from the two FMUs (``tcipc-experiment``, ``scripts/experiment``).

1. The paper's scenario (docs/model.md values, t = 0..10 s) at h = 1e-3 and 1e-4, for FTSMC and
   CSMC and both beta sets (``consistent``: the controller's default, ``printed``: the paper's
   print). Figures 2-5 of the paper and FTSMC against CSMC on one log-scale error plot.
2. The fixed-time study at h = 1e-3 (consistent betas): the paper's initial state scaled by
   0.1, 0.3, 1, 3, 10, 30 and 20 random initial states, each with CSMC, the paper's FTSMC,
   FTSMC + fixed-time reaching (``zeta2 = ZETA2``, ``kappa2 = 1.5``) and FTSMC started on the
   manifold (``integral_start = on_manifold``). Settling time to 1e-3 rad and peak |U| against
   the initial error, and the reaching time of S against the bounds of docs/model.md.
3. ``results/metrics.json`` and ``results/REPORT.md`` generated from the numbers; the PNGs are
   copied to ``docs/``.

Random initial states (seed ``SEED``): a direction drawn uniformly in [-1, 1]^4 (normalised),
scaled to a 2-norm of ``|x0_paper| * 10^u`` with ``u`` uniform in [-1, 1.5], so that the
random states span the same range of initial errors as the scales (0.1x .. ~30x).

Choice of ``zeta2 = 10`` (fixed-time reaching): docs/model.md's V0-free bound is
``1/(zeta 2^rho (1-rho)) + 1/(2 zeta2 (rho2-1))`` = 2.07 s + 0.20 s with the paper's
``zeta = 5, kappa = 0.9`` and ``kappa2 = 1.5``. ``zeta2 = 10`` makes its own share small
(0.2 s) without making the sampled loop stiff: at the largest initial S of the study
(|S(0)| = |de(0)| ~ 15 rad/s at 30x) the slope of ``zeta2 sig^1.5(S)`` is
``1.5 zeta2 |S|^0.5 ~ 58 1/s``, i.e. 0.06 per step at h = 1e-3, far below the stability
limit of the explicit sampled update (~2).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, TypedDict

import numpy as np

from tcipc.sim.scenario import PAPER_X0, Scenario

if TYPE_CHECKING:
    from typing_extensions import NotRequired  # typing has it from Python 3.11 on

SEED = 20240611
ZETA2 = 10.0
KAPPA2 = 1.5
SCALES = (0.1, 0.3, 1.0, 3.0, 10.0, 30.0)
N_RANDOM = 20
STUDY_STEP = 1e-3
TOLS = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)

class Variant(TypedDict):
    """A controller variant of the study: its law and the controller parameters it sets."""

    law: str
    controller_params: dict[str, Any]


VARIANTS: dict[str, Variant] = {
    "CSMC": {"law": "CSMC", "controller_params": {}},
    "FTSMC": {"law": "FTSMC", "controller_params": {}},
    "FTSMC+fixed-time reaching": {"law": "FTSMC", "controller_params": {"zeta2": ZETA2, "kappa2": KAPPA2}},
    "FTSMC+start on manifold": {"law": "FTSMC", "controller_params": {"integral_start": "on_manifold"}},
}


class Task(TypedDict):
    """One run of the experiment: its key, scenario and ``meta`` (what the report groups it by:
    the paper run's law, beta and step; the study run's variant, initial state and its norm; the
    run beyond the study's variant, scale and step); ``keep``: return the trajectory, every
    ``keep_every``-th sample; ``csv``: write it there, every ``csv_every``-th sample."""

    key: str
    scenario: Scenario
    meta: dict[str, Any]
    keep: NotRequired[bool]
    keep_every: NotRequired[int]
    csv: NotRequired[str]
    csv_every: NotRequired[int]


# ------------------------------------------------------------------------------------------
# the scenarios
# ------------------------------------------------------------------------------------------

def paper_tasks(steps: tuple[float, ...], results: Path | None = None) -> list[Task]:
    """The paper's scenario at each step; with ``results``, each run's CSV goes there."""
    tasks: list[Task] = []
    for h in steps:
        for law in ("FTSMC", "CSMC"):
            for beta in ("consistent", "printed"):
                key = f"{law}/{beta}/h={h:g}"
                sc = Scenario(stop=10.0, step=h, law=law, beta=beta, x0=PAPER_X0)
                every = max(1, round(1e-3 / h))  # plots and CSV at 1 ms resolution
                task: Task = {"key": key, "scenario": sc, "keep": True, "keep_every": every,
                              "meta": {"law": law, "beta": beta, "step": h}}
                if results is not None:
                    task["csv"] = str(results / f"paper_{law}_{beta}_h{h:g}.csv")
                    task["csv_every"] = every
                tasks.append(task)
    return tasks


def initial_states() -> list[tuple[str, np.ndarray]]:
    x0 = np.array(PAPER_X0)
    states = [(f"scale {s:g}", s * x0) for s in SCALES]
    rng = np.random.default_rng(SEED)
    norm0 = float(np.linalg.norm(x0))
    for k in range(N_RANDOM):
        d = rng.uniform(-1.0, 1.0, 4)
        d /= np.linalg.norm(d)
        mag = norm0 * 10.0 ** rng.uniform(-1.0, 1.5)
        states.append((f"random {k}", d * mag))
    return states


EXTRA_SCALES = (30.0, 100.0, 300.0, 1000.0)
EXTRA_STEPS = (1e-3, 1e-4)
EXTRA_VARIANTS = ("CSMC", "FTSMC", "FTSMC+start on manifold")


def extra_tasks() -> list[Task]:
    """Beyond the study's range: does the growth of the settling time stop somewhere? Larger
    scales (physically meaningless angles; the plant's gravity term is linear as printed) at
    both steps."""
    tasks: list[Task] = []
    for s in EXTRA_SCALES:
        for h in EXTRA_STEPS:
            for variant in EXTRA_VARIANTS:
                spec = VARIANTS[variant]
                sc = Scenario(stop=10.0, step=h, law=spec["law"], beta="consistent",
                              x0=tuple(float(v) for v in s * np.array(PAPER_X0)),
                              controller_params=dict(spec["controller_params"]))
                tasks.append({"key": f"{variant}|x{s:g}|h={h:g}", "scenario": sc,
                              "meta": {"variant": variant, "scale": s, "step": h}})
    return tasks


def study_tasks() -> list[Task]:
    tasks: list[Task] = []
    for name, x in initial_states():
        for variant, spec in VARIANTS.items():
            sc = Scenario(stop=10.0, step=STUDY_STEP, law=spec["law"], beta="consistent",
                          x0=tuple(float(v) for v in x), controller_params=dict(spec["controller_params"]))
            tasks.append({"key": f"{variant}|{name}", "scenario": sc,
                          "meta": {"variant": variant, "init": name, "x0": [float(v) for v in x],
                                   "initial_error": float(np.linalg.norm(x))}})
    return tasks


