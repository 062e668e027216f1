"""What a closed-loop run is and what it gives: the canonical interface names, the paper's
initial state and beta sets, the exchange orders, :class:`Scenario` (with its
:class:`Reference` and :class:`Disturbance`) and :class:`Result`, shared by both masters
(:mod:`tcipc.sim.master` on fmpy, :mod:`tcipc.sim.native` on the extension module)."""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tcipc.fmi import Slave

# Canonical interface names. A plant or controller with other names is
# connected with a mapping canonical -> actual (``--map plant.theta1=phi1``).
MEASUREMENTS = ("theta1", "dtheta1", "theta2", "dtheta2")
REFERENCES = ("yr1", "dyr1", "ddyr1", "yr2", "dyr2", "ddyr2")
CONTROLLER_INPUTS = MEASUREMENTS + REFERENCES
CONTROLLER_OUTPUTS = ("U1", "U2", "S1", "S2", "e1", "e2", "de1", "de2")
PLANT_INPUTS = ("U1", "U2")
PLANT_X0 = ("theta1_0", "dtheta1_0", "theta2_0", "dtheta2_0")

#: The paper's initial state (docs/model.md).
PAPER_X0 = (0.3, -0.3, -0.5, 0.5)

#: The two beta sets of docs/model.md, correction 5. ``consistent`` is the controller's default
#: (b_i1 = b_i2 / (2 - b_i2)); ``printed`` is the paper's print, with the two swapped.
BETA_SETS: dict[str, dict[str, float]] = {
    "consistent": {"beta11": 21 / 19, "beta21": 21 / 19, "beta12": 21 / 20, "beta22": 21 / 20},
    "printed": {"beta11": 21 / 20, "beta21": 21 / 20, "beta12": 21 / 19, "beta22": 21 / 19},
}


#: The calls of one communication step per exchange order: Gauss-Seidel steps the controller on
#: the plant's new outputs, Jacobi steps both from the previous exchange (docs/model.md
#: "Co-simulation semantics").
EXCHANGE_ORDERS: dict[str, tuple[str, ...]] = {
    "gauss-seidel": ("plant.doStep", "plant.outputs", "controller.inputs", "controller.doStep",
                     "controller.outputs", "plant.inputs"),
    "jacobi": ("plant.doStep", "controller.doStep", "plant.outputs", "controller.outputs",
               "plant.inputs", "controller.inputs"),
}

# --------------------------------------------------------------------------------------------
# Scenario and result
# --------------------------------------------------------------------------------------------

@dataclass
class Reference:
    """Reference ``yr_i = A_i sin(w_i t)`` (zero when ``kind == "zero"``), with the analytic
    derivatives ``dyr_i = A_i w_i cos(w_i t)`` and ``ddyr_i = -A_i w_i^2 sin(w_i t)``."""

    kind: str = "zero"
    amplitude: tuple[float, float] = (0.1, 0.1)
    frequency: tuple[float, float] = (1.0, 1.0)  # rad/s

    def table(self, t: np.ndarray) -> np.ndarray:
        """The six reference inputs (yr1, dyr1, ddyr1, yr2, dyr2, ddyr2) at the times ``t``."""
        out = np.zeros((len(t), 6))
        if self.kind == "zero":
            return out
        if self.kind != "sine":
            raise ValueError(f"reference kind must be zero or sine but was {self.kind!r}")
        for i in range(2):
            a, w = float(self.amplitude[i]), float(self.frequency[i])
            s, c = np.sin(w * t), np.cos(w * t)
            out[:, 3 * i] = a * s
            out[:, 3 * i + 1] = a * w * c
            out[:, 3 * i + 2] = -a * w * w * s
        return out


@dataclass
class Disturbance:
    """The matched disturbance ``d_1(t) = d_2(t) = amplitude sin(frequency t) + offset``
    [rad/s^2] on the plant's inputs ``d1, d2``, set at each communication point and held over
    the step."""

    amplitude: float = 2.0
    frequency: float = 3.0  # rad/s
    offset: float = 1.0

    def table(self, t: np.ndarray) -> np.ndarray:
        """``d1, d2`` at the times ``t``: shape ``(len(t), 2)``."""
        d = self.amplitude * np.sin(self.frequency * t) + self.offset
        return np.column_stack([d, d])


@dataclass
class Scenario:
    """One closed-loop run. ``law``/``beta`` are ``None`` to keep the controller's values;
    ``x0`` ``None`` keeps the plant's start values. ``plant_params``/``controller_params`` are
    set by name (after law, beta and x0, so they win) before Initialization Mode.

    The master-side effects (off by default; each as a plain array an engine can take):
    ``noise_sigma``/``noise_seed`` (:meth:`measurement_noise`, added to what the controller
    reads; the recorded states stay the plant's), ``input_delay`` (samples: the U applied over
    ``[t_n, t_n + h]`` is the controller's output of ``t_(n-d)``, 0 before the first) and
    ``disturbance`` (:meth:`disturbance_table`, on the plant's inputs ``d1, d2``)."""

    start: float = 0.0
    stop: float = 10.0
    step: float = 1e-3
    law: str | None = "FTSMC"
    beta: str | None = "consistent"
    x0: Sequence[float] | None = PAPER_X0
    reference: Reference = field(default_factory=Reference)
    plant_params: dict[str, Any] = field(default_factory=dict)
    controller_params: dict[str, Any] = field(default_factory=dict)
    order: str = "gauss-seidel"
    tolerance: float | None = None
    noise_sigma: float = 0.0
    noise_seed: int = 0
    input_delay: int = 0
    disturbance: Disturbance | None = None

    def times(self) -> np.ndarray:
        """The communication points ``t_n = start + n h``, ``n = 0..N``."""
        return self.start + np.arange(self.n_steps() + 1) * self.step

    def measurement_noise(self) -> np.ndarray | None:
        """The ``(N+1) x 4`` offsets added to the controller's (theta1, dtheta1, theta2,
        dtheta2) at each ``t_n``: white Gaussian, standard deviation ``noise_sigma`` on the
        angles and ``10 noise_sigma`` on the rates, from ``default_rng(noise_seed)``; None when
        ``noise_sigma`` is 0."""
        if self.noise_sigma == 0.0:
            return None
        if not self.noise_sigma > 0.0:
            raise ValueError(f"noise_sigma must be >= 0 but was {self.noise_sigma}")
        scale = self.noise_sigma * np.array([1.0, 10.0, 1.0, 10.0])
        return np.random.default_rng(self.noise_seed).standard_normal((self.n_steps() + 1, 4)) * scale

    def disturbance_table(self) -> np.ndarray | None:
        """The ``(N+1) x 2`` plant inputs ``d1, d2`` at each ``t_n``; None without a disturbance."""
        return None if self.disturbance is None else self.disturbance.table(self.times())

    def has_effects(self) -> bool:
        if self.input_delay < 0:
            raise ValueError(f"input_delay must be >= 0 samples but was {self.input_delay}")
        return self.noise_sigma != 0.0 or self.input_delay != 0 or self.disturbance is not None

    def n_steps(self) -> int:
        span = self.stop - self.start
        if not (self.step > 0 and span > 0):
            raise ValueError(f"expected step > 0 and stop > start but was step={self.step}, "
                             f"start={self.start}, stop={self.stop}")
        n = round(span / self.step)
        if abs(n * self.step - span) > 1e-9 * max(1.0, abs(span)):
            raise ValueError(f"(stop - start)/step must be an integer but was {span / self.step}")
        return n

    def controller_settings(self) -> dict[str, Any]:
        s: dict[str, Any] = {}
        if self.law is not None:
            s["law"] = self.law
        if self.beta is not None:
            if self.beta not in BETA_SETS:
                raise ValueError(f"beta set must be one of {', '.join(BETA_SETS)} but was {self.beta!r}")
            s.update(BETA_SETS[self.beta])
        s.update(self.controller_params)
        return s

    def plant_settings(self) -> dict[str, Any]:
        s: dict[str, Any] = {}
        if self.x0 is not None:
            if len(self.x0) != 4:
                raise ValueError(f"x0 needs 4 values but has {len(self.x0)}")
            s.update({n: float(v) for n, v in zip(PLANT_X0, self.x0)})
        s.update(self.plant_params)
        return s

    def to_dict(self) -> dict[str, Any]:
        return {
            "start": self.start, "stop": self.stop, "step": self.step, "law": self.law,
            "beta": self.beta, "x0": None if self.x0 is None else list(map(float, self.x0)),
            "reference": {"kind": self.reference.kind, "amplitude": list(self.reference.amplitude),
                          "frequency": list(self.reference.frequency)},
            "plant_params": dict(self.plant_params), "controller_params": dict(self.controller_params),
            "order": self.order,
        } | ({"noise_sigma": self.noise_sigma, "noise_seed": self.noise_seed, "input_delay": self.input_delay,
              "disturbance": None if self.disturbance is None else vars(self.disturbance)}
             if self.has_effects() else {})


@dataclass
class Result:
    """Trajectories of one run: ``data[:, j]`` is column ``columns[j]`` at ``time``.

    ``ok`` is False when the run ended early (a Discard, e.g. a diverging plant, or a
    non-finite value); ``n_done`` is the number of completed steps and the rows after it are NaN.
    ``parameters`` holds the controller parameters read back from the FMU (law, gains, ...).
    """

    columns: list[str]
    data: np.ndarray
    ok: bool
    message: str
    n_done: int
    scenario: Scenario
    parameters: dict[str, Any]
    wall_time: float = 0.0

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[:, self.columns.index(name)]

    @property
    def time(self) -> np.ndarray:
        return self["time"]

    def csv_columns(self) -> list[str]:
        return self.columns

    def write_csv(self, path: str | os.PathLike[str], every: int = 1) -> None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        rows = self.data[: self.n_done + 1 : max(1, every)]
        np.savetxt(path, rows, delimiter=",", header=",".join(self.columns), comments="", fmt="%.12g")


# --------------------------------------------------------------------------------------------
# The master


def check_x0_parameters(plant: Slave) -> None:
    """Raises a ``KeyError`` that says how to go on when the plant lacks a parameter of
    :data:`PLANT_X0`, through which a scenario's ``x0`` is set."""
    missing = [n for n in PLANT_X0 if not plant.has(n)]
    if not missing:
        return
    shown = ", ".join(n if plant.resolve(n) == n else f"{n} (mapped to {plant.resolve(n)})" for n in missing)
    maps = " ".join(f"--map plant.{n}=NAME" for n in missing)
    known = ", ".join(sorted(plant.variables))
    raise KeyError(
        f"{plant.name}: no initial-state parameter {shown}, through which x0 is set; map them to "
        f"the FMU's own parameters ({maps}), or leave x0 unset (no --x0; Scenario.x0 = None) to "
        f"keep the FMU's own initial state; the FMU has: {known}")
