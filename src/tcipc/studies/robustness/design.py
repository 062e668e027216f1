"""The robustness study's design: 3 laws x 24 runs, each effect (sample period, noise, delay,
mismatch, disturbance) applied alone to the paper scenario."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from tcipc.sim.scenario import PAPER_X0, Disturbance, Scenario

STOP = 10.0
NOMINAL_STEP = 1e-3
SAMPLE_PERIODS = (1e-3, 5e-3, 1e-2, 2e-2, 5e-2)
NOISE_SIGMAS = (1e-5, 1e-4, 1e-3)
NOISE_SEEDS = (0, 1, 2)
DELAYS = (1, 2, 5, 10)
#: (level, factors on the plant's nominal parameters)
MISMATCHES: tuple[tuple[str, dict[str, float]], ...] = (
    ("m,M x0.8", {"m": 0.8, "M": 0.8}),
    ("m,M x1.2", {"m": 1.2, "M": 1.2}),
    ("k x2", {"k": 2.0}),
    ("m,M x0.8 k x2", {"m": 0.8, "M": 0.8, "k": 2.0}),
    ("m,M x1.2 k x2", {"m": 1.2, "M": 1.2, "k": 2.0}),
)
DISTURBANCE = Disturbance(amplitude=2.0, frequency=3.0, offset=1.0)
DISTURBANCE_LEVEL = "2 sin 3t + 1"
#: CSMC's lambda at about the FTSMC's settling speed (besides the controller's default).
FAST_LAMBDA = 12.0
#: The trace kept for the U_1 plot: this sample period, over this window.
TRACE_STEP = 1e-2
TRACE_WINDOW = (5.0, 6.0)


@dataclass(frozen=True)
class Law:
    """A control law: FTSMC with the controller's defaults, or CSMC with a lambda."""

    name: str
    lam: float | None = None

    @property
    def label(self) -> str:
        return self.name if self.lam is None else f"{self.name} lambda={self.lam:g}"

    def controller_params(self) -> dict[str, Any]:
        return {} if self.lam is None else {"lambda": self.lam}


@dataclass
class Run:
    """One run of the design: the law, the effect and its level, and the scenario."""

    law: Law
    effect: str
    level: str
    seed: int | None
    scenario: Scenario
    trace: bool = False  # keep U_1 over TRACE_WINDOW for the plot

    @property
    def key(self) -> str:
        return f"{self.law.label}|{self.effect}|{self.level}|{self.seed}"


def laws(controller_defaults: Mapping[str, float]) -> tuple[Law, ...]:
    """FTSMC, CSMC with the controller's default lambda (the paper's 3) and with FAST_LAMBDA."""
    return Law("FTSMC"), Law("CSMC", controller_defaults["lambda"]), Law("CSMC", FAST_LAMBDA)


def design(controller_defaults: Mapping[str, float], plant_nominal: Mapping[str, float]) -> list[Run]:
    """The 3 x 24 runs: per law: sample period, noise, delay, mismatch, disturbance."""
    runs: list[Run] = []

    def scenario(law: Law, **kw: Any) -> Scenario:
        kw.setdefault("step", NOMINAL_STEP)
        return Scenario(stop=STOP, law=law.name, beta="consistent", x0=PAPER_X0,
                        controller_params=law.controller_params(), **kw)

    for law in laws(controller_defaults):
        for h in SAMPLE_PERIODS:
            runs.append(Run(law, "sample_period", f"{h:g}", None, scenario(law, step=h), trace=h == TRACE_STEP))
        for sigma in NOISE_SIGMAS:
            for seed in NOISE_SEEDS:
                runs.append(Run(law, "noise", f"{sigma:g}", seed, scenario(law, noise_sigma=sigma, noise_seed=seed)))
        for d in DELAYS:
            runs.append(Run(law, "delay", f"{d}", None, scenario(law, input_delay=d)))
        for level, factors in MISMATCHES:
            plant = {name: plant_nominal[name] * f for name, f in factors.items()}
            runs.append(Run(law, "mismatch", level, None, scenario(law, plant_params=plant)))
        runs.append(Run(law, "disturbance", DISTURBANCE_LEVEL, None, scenario(law, disturbance=DISTURBANCE)))
    return runs


