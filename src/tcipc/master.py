"""Closed-loop co-simulation master for a plant FMU and a controller FMU (FMI 2.0 co-simulation).

The master implements the "Co-simulation semantics" of the specification, ``docs/model.md``:

* **Initialization Mode.** Parameters (and constant inputs such as ``d1, d2``) are set before
  ``fmi2EnterInitializationMode``. In Initialization Mode the master reads the plant outputs
  (the measurements at ``t0``), sets them and the references at ``t0`` on the controller, reads
  ``U(t0)`` from the controller (an initial unknown that depends on those inputs, so the read
  is allowed in Initialization Mode), sets ``U`` on the plant, and leaves Initialization Mode on
  both FMUs.
* **One step loop, two exchange orders** (:data:`EXCHANGE_ORDERS`), per communication step
  ``n`` with ``t_n = t0 + n*h`` (always a product, never a running sum). Gauss-Seidel
  (default)::

      plant.doStep(t_n, h)              # U(t_n) held over the step
      y = plant outputs at t_{n+1}
      controller inputs <- y, yr(t_{n+1}), dyr(t_{n+1}), ddyr(t_{n+1})
      controller.doStep(t_n, h)         # takes the inputs as the sample at t_{n+1}
      U, S, e, de = controller outputs at t_{n+1}
      plant inputs <- U

  applies the sampled law without delay. Jacobi: both FMUs step from the previous exchange,
  then outputs are read and inputs set on both; the controller then computes ``U(t_{n+1})``
  from ``y(t_n)``: the one step delay that every parallel master has.

Outside Initialization Mode the master never reads an output of an FMU after setting one of its
inputs without an ``fmi2DoStep`` in between (FMI 2.0.5, 4.2.4).

``run_scenario`` runs one scenario on already instantiated :class:`~tcipc.fmu.Slave` objects
and calls ``fmi2Reset`` between runs, so that sweeps instantiate each FMU once per worker; the
command line front end is ``tcipc-cosim`` (``scripts/cosim``).

Performance: the step loop calls the FMUs' ``fmi2DoStep``/``fmi2GetReal``/``fmi2SetReal``
through ctypes prototypes that take raw addresses, reading and writing straight into rows of
one preallocated numpy array, so that a step costs a handful of foreign calls and no Python
object churn.
"""

from __future__ import annotations

import ctypes
import os
import sys
import time as _time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .fmu import FMI_DISCARD, FMI_WARNING, FMIError, Slave, status_name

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
        n = int(round(span / self.step))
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

    def write_csv(self, path: str | os.PathLike, every: int = 1):
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        rows = self.data[: self.n_done + 1 : max(1, every)]
        np.savetxt(path, rows, delimiter=",", header=",".join(self.columns), comments="", fmt="%.12g")


# --------------------------------------------------------------------------------------------
# The master
# --------------------------------------------------------------------------------------------

def check_x0_parameters(plant: Slave):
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


# Controller parameters read back after initialization (those the FMU has).
_READBACK = ("law", "integral_start", "zeta", "kappa", "zeta2", "kappa2", "lambda", "phi",
             "beta11", "beta12", "beta21", "beta22")


class ClosedLoop:
    """The master for one scenario on two instantiated slaves.

    ``initialize()``, then ``advance(n)`` to run up to step index ``n`` (``run()`` does both and
    returns a :class:`Result`). ``save_state()``/``restore_state()`` save and restore both FMUs'
    states (``fmi2GetFMUstate``) with the master's own position; pass ``rollback=True`` so that
    ``fmi2DoStep`` is told that a state before the current point may be restored.
    """

    def __init__(self, plant: Slave, controller: Slave, scenario: Scenario, rollback: bool = False,
                 layout_only: bool = False):
        """``layout_only``: the name checks and the column layout, no data array (the native
        engine lays its array out itself)."""
        if scenario.order not in EXCHANGE_ORDERS:
            raise ValueError(f"order must be one of {', '.join(EXCHANGE_ORDERS)} but was {scenario.order!r}")
        self.plant, self.controller, self.sc = plant, controller, scenario
        self.rollback = rollback
        self.N = scenario.n_steps()
        self.h = float(scenario.step)
        self.t0 = float(scenario.start)

        # Column layout of the data array. The controller input row (4 measurements then
        # 6 references) is contiguous so that the plant writes its measurements straight into
        # it and the controller reads the whole row; U1, U2 are contiguous for the plant input.
        meas_actual = [plant.resolve(n) for n in MEASUREMENTS]
        for n in MEASUREMENTS:
            v = plant.var(n)
            if v.causality != "output":
                raise ValueError(f"{plant.name}.{v.name} must be an output but is a {v.causality}")
        others = [n for n in plant.names_with("output") if n not in meas_actual]
        ctrl_out = [n for n in CONTROLLER_OUTPUTS if controller.has(n)]
        for n in ("U1", "U2"):
            if n not in ctrl_out:
                controller.var(n)  # raises a KeyError naming what exists
        missing = [n for n in CONTROLLER_OUTPUTS if n not in ctrl_out]
        for n in CONTROLLER_INPUTS:
            controller.var(n)
        for n in PLANT_INPUTS:
            plant.var(n)
        if scenario.x0 is not None:
            check_x0_parameters(plant)

        other_names = [plant.canonical(n) for n in others]
        self.columns = (["time"] + list(MEASUREMENTS) + list(REFERENCES) + other_names
                        + ctrl_out + missing)
        self.ncol = len(self.columns)
        self.c_meas = 1
        self.c_ref = 1 + len(MEASUREMENTS)
        self.c_other = self.c_ref + len(REFERENCES)
        self.c_ctrl = self.c_other + len(others)

        self.vr_meas = (ctypes.c_uint * 4)(*[plant.vr(n) for n in MEASUREMENTS])
        self.vr_other = (ctypes.c_uint * max(1, len(others)))(*[plant.variables[n].valueReference for n in others])
        self.n_other = len(others)
        self.vr_u = (ctypes.c_uint * 2)(*[plant.vr(n) for n in PLANT_INPUTS])
        self.vr_cin = (ctypes.c_uint * 10)(*[controller.vr(n) for n in CONTROLLER_INPUTS])
        self.vr_cout = (ctypes.c_uint * len(ctrl_out))(*[controller.vr(n) for n in ctrl_out])
        self.n_cout = len(ctrl_out)
        # the plant's U inputs are the first two controller outputs (U1, U2) of each row
        assert ctrl_out[:2] == ["U1", "U2"]

        self.n = 0
        self.ok = True
        self.message = ""
        self.parameters: dict[str, Any] = {}
        if layout_only:
            return
        self.data = np.full((self.N + 1, self.ncol), np.nan)
        self.data[:, 0] = self.t0 + np.arange(self.N + 1) * self.h  # t_n = t0 + n h
        self.data[:, self.c_ref:self.c_ref + 6] = scenario.reference.table(self.data[:, 0])
        self._initialized = False
        # master-side effects (Scenario.has_effects); without them the calls are the nominal ones
        self.effects = scenario.has_effects()
        self.noise = scenario.measurement_noise()
        self.d_table = scenario.disturbance_table()
        self.delay = int(scenario.input_delay)
        if self.noise is not None:
            # what the controller reads: the plant's measurements plus noise, then the references
            self.cin = np.zeros((self.N + 1, 10))
            self.cin[:, 4:] = self.data[:, self.c_ref:self.c_ref + 6]
        if self.delay:
            # U as the plant receives it: row n holds the controller's output of row n - delay
            self.u_hist = np.zeros((self.N + 1 + self.delay, 2))
        if self.d_table is not None:
            self.d_table = np.ascontiguousarray(self.d_table, dtype=np.float64)
            self.vr_d = (ctypes.c_uint * 2)(plant.vr("d1"), plant.vr("d2"))

    # raw addresses into the data array
    def _addr(self, row: int, col: int) -> int:
        return self._base + (row * self.ncol + col) * 8

    def initialize(self):
        p, c, sc = self.plant, self.controller, self.sc
        for s in (p, c):
            s.messages.clear()
            s.texts.clear()
            if s.used:
                s.reset()
            s.used = True
        stop = self.t0 + self.N * self.h
        p.setup_experiment(self.t0, stop, sc.tolerance)
        c.setup_experiment(self.t0, stop, None)
        for name, value in sc.plant_settings().items():
            p.set_value(name, value)
        for name, value in sc.controller_settings().items():
            c.set_value(name, value)
        if self.d_table is not None:  # d(t0) before Initialization Mode: the plant's start sees it
            self._check(p, p.function("SetReal"), p.fast_set_real(p.component, self.vr_d, 2, self.d_table.ctypes.data))
        p.enter_initialization_mode()
        c.enter_initialization_mode()

        self._base = self.data.ctypes.data
        self._check(p, p.function("GetReal"), p.fast_get_real(p.component, self.vr_meas, 4, self._addr(0, self.c_meas)))
        if self.n_other:
            self._check(p, p.function("GetReal"), p.fast_get_real(p.component, self.vr_other, self.n_other, self._addr(0, self.c_other)))
        if self.noise is not None:
            self._measure(None, None, 0, 0)
        self._check(c, c.function("SetReal"), c.fast_set_real(c.component, self.vr_cin, 10, self._cin_addr(0)))
        self._check(c, c.function("GetReal"), c.fast_get_real(c.component, self.vr_cout, self.n_cout, self._addr(0, self.c_ctrl)))
        if self.delay:
            u_addr = self.u_hist.ctypes.data + 16 * self.delay
            self._check(c, c.function("GetReal"), c.fast_get_real(c.component, self.vr_cout, 2, u_addr))
        self._check(p, p.function("SetReal"), p.fast_set_real(p.component, self.vr_u, 2, self._u_addr(0)))
        for name in _READBACK:
            if c.has(name):
                self.parameters[name] = c.get_value(name)
        p.exit_initialization_mode()
        c.exit_initialization_mode()
        self._initialized = True
        if not np.all(np.isfinite(self.data[0, 1:self.c_ctrl + self.n_cout])):
            self.ok = False
            self.message = "non-finite value at t0"

    def _cin_addr(self, row: int) -> int:
        """The address of the controller's inputs of ``row``."""
        return self._addr(row, self.c_meas) if self.noise is None else self.cin.ctypes.data + row * 80

    def _u_addr(self, row: int) -> int:
        """The address of the U the plant receives at ``row``."""
        return self._addr(row, self.c_ctrl) if not self.delay else self.u_hist.ctypes.data + row * 16

    def _measure(self, _component: Any, _vrs: Any, _count: int, row: int) -> int:
        """The controller's reading of ``row``: the plant's measurements plus the noise (a
        step call whose "address" is the row)."""
        np.add(self.data[row, self.c_meas:self.c_ref], self.noise[row], out=self.cin[row, :4])
        return 0

    def _add_effect_calls(self, calls: dict[str, list[tuple]]):
        """The nominal calls of one step changed for the scenario's effects, in place."""
        p, c = self.plant, self.controller
        if self.d_table is not None:  # d(t_n) held over the step from t_n
            calls["plant.doStep"].insert(0, (p.fast_set_real, p.component, self.vr_d, 2, self.d_table.ctypes.data,
                                             16, p, p.function("SetReal")))
        if self.noise is not None:
            calls["plant.outputs"].append((self._measure, None, None, 0, 1, 1, p, "noise"))
            calls["controller.inputs"] = [(c.fast_set_real, c.component, self.vr_cin, 10, self._cin_addr(1), 80, c,
                                           c.function("SetReal"))]
        if self.delay:
            calls["controller.outputs"].append((c.fast_get_real, c.component, self.vr_cout, 2,
                                                self.u_hist.ctypes.data + 16 * (1 + self.delay), 16, c,
                                                c.function("GetReal")))
            calls["plant.inputs"] = [(p.fast_set_real, p.component, self.vr_u, 2, self._u_addr(1), 16, p,
                                      p.function("SetReal"))]

    @staticmethod
    def _check(slave: Slave, function: str, status: int):
        if status > FMI_WARNING:
            raise slave.fail(function, status)

    def step_calls(self) -> list[tuple]:
        """The FMI calls of one communication step, in the exchange order of the scenario.

        Each is ``(function, component, vrs, count, address, stride, slave, name)``: a
        ``fmi2DoStep`` when ``stride`` is None (called with ``t_n, h``), else a
        ``fmi2GetReal``/``fmi2SetReal`` of ``count`` values at ``address + n * stride``.
        """
        p, c = self.plant, self.controller
        pc, cc = p.component, c.component
        rowb = self.ncol * 8
        # the exchange of step n reads and writes row n + 1
        base = self.data.ctypes.data + rowb
        a_meas, a_other, a_ctrl = base + 8 * self.c_meas, base + 8 * self.c_other, base + 8 * self.c_ctrl
        calls = {
            "plant.doStep": [(p.fast_do_step, pc, None, 0, 0, None, p, p.function("DoStep"))],
            "plant.outputs": [(p.fast_get_real, pc, self.vr_meas, 4, a_meas, rowb, p, p.function("GetReal"))]
            + ([(p.fast_get_real, pc, self.vr_other, self.n_other, a_other, rowb, p, p.function("GetReal"))]
               if self.n_other else []),
            "plant.inputs": [(p.fast_set_real, pc, self.vr_u, 2, a_ctrl, rowb, p, p.function("SetReal"))],
            "controller.doStep": [(c.fast_do_step, cc, None, 0, 0, None, c, c.function("DoStep"))],
            "controller.outputs": [(c.fast_get_real, cc, self.vr_cout, self.n_cout, a_ctrl, rowb, c, c.function("GetReal"))],
            "controller.inputs": [(c.fast_set_real, cc, self.vr_cin, 10, a_meas, rowb, c, c.function("SetReal"))],
        }
        if self.effects:
            self._add_effect_calls(calls)
        return [call for name in EXCHANGE_ORDERS[self.sc.order] for call in calls[name]]

    def advance(self, n_end: int | None = None, progress=None):
        """Run steps ``self.n .. n_end-1`` (to the stop time by default).

        A Discard of either FMU (e.g. the plant's divergence check) ends the run: ``ok`` is
        set False, ``message`` says why (with the FMU's log), the remaining rows stay NaN.
        fmi2Error/Fatal raise :class:`FMIError`.
        """
        if not self._initialized:
            raise RuntimeError("initialize() first")
        n_end = self.N if n_end is None else min(int(n_end), self.N)
        if not self.ok:
            return
        calls = self.step_calls()
        h, t0 = self.h, self.t0
        no_prior = 0 if self.rollback else 1
        chunk = 2000 if progress is not None else n_end
        n = self.n
        while n < n_end:
            stop = min(n_end, n + chunk)
            start_n = n
            try:
                while n < stop:
                    t = t0 + n * h
                    for f, component, vrs, count, address, stride, slave, name in calls:
                        if stride is None:
                            s = f(component, t, h, no_prior)
                        else:
                            s = f(component, vrs, count, address + n * stride)
                        if s > FMI_WARNING:
                            raise _StepStatus(slave, name, s, n)
                    n += 1
            except _StepStatus as st:
                n = st.n
                self.n = n
                self._clear_from(n + 1)
                if st.status == FMI_DISCARD:
                    self.ok = False
                    last = st.slave.last_successful_time()
                    t = t0 + n * h
                    log = "; ".join(st.slave.texts) or "no FMU message"
                    self.message = (f"{st.slave.name}: {st.function} at t={t:.6g} returned {status_name(st.function, st.status)}"
                                    + (f" (last successful time {last:.6g})" if last is not None else "")
                                    + f": {log}")
                    if progress is not None:
                        progress.update(n - start_n)
                    return
                raise st.slave.fail(st.function, st.status) from None
            if progress is not None:
                progress.update(n - start_n)
            # non-finite values end the run (a plant that does not check its own states)
            block = self.data[start_n + 1:n + 1, 1:self.c_ctrl + self.n_cout]
            if not np.all(np.isfinite(block)):
                bad = int(np.argmax(~np.all(np.isfinite(block), axis=1))) + start_n + 1
                self.ok = False
                self.message = f"non-finite value at t={self.data[bad, 0]:.6g}"
                self._clear_from(bad)
                self.n = bad - 1
                return
        self.n = n

    def _clear_from(self, row: int):
        """NaN in every simulated column (not time, not the references) from ``row`` on."""
        self.data[row:, self.c_meas:self.c_ref] = np.nan
        self.data[row:, self.c_other:] = np.nan

    def save_state(self):
        """Both FMUs' states and the master's position."""
        return (self.n, self.plant.get_state(), self.controller.get_state())

    def restore_state(self, saved):
        n, ps, cs = saved
        self.plant.set_state(ps)
        self.controller.set_state(cs)
        self.n = n
        self.ok = True
        self.message = ""
        self._clear_from(n + 1)
        # re-set the inputs of the exchange at t_n (the FMU state need not include them)
        self.plant.fast_set_real(self.plant.component, self.vr_u, 2, self._u_addr(n))
        self.controller.fast_set_real(self.controller.component, self.vr_cin, 10, self._cin_addr(n))

    def free_state(self, saved):
        _, ps, cs = saved
        self.plant.free_state(ps)
        self.controller.free_state(cs)

    def finish(self):
        for s in (self.plant, self.controller):
            try:
                s.terminate()
            except FMIError:
                pass

    def result_columns(self) -> tuple[list[str], list[int]]:
        """The columns of :class:`Result` (without the applied U of a delay) and their indices
        in the data array."""
        ctrl_cols = [n for n in CONTROLLER_OUTPUTS if n in self.columns]
        plant_cols = [col for col in self.columns[1:self.c_ctrl] if col not in REFERENCES]
        ref_cols = ["yr1", "yr2"]
        order = ["time"] + plant_cols + ctrl_cols + ref_cols
        return order, [self.columns.index(n) for n in order]

    def result(self, wall_time: float = 0.0) -> Result:
        order, idx = self.result_columns()
        data = self.data[:, idx]
        if self.delay:  # what the plant received, beside what the controller computed
            applied = self.u_hist[: self.N + 1].copy()
            applied[self.n + 1:] = np.nan
            order, data = order + ["U1_applied", "U2_applied"], np.hstack([data, applied])
        return Result(columns=order, data=data, ok=self.ok, message=self.message,
                      n_done=self.n, scenario=self.sc, parameters=dict(self.parameters),
                      wall_time=wall_time)


class _StepStatus(Exception):
    def __init__(self, slave, function, status, n):
        self.slave, self.function, self.status, self.n = slave, function, status, n


def run_scenario(plant: Slave, controller: Slave, scenario: Scenario, progress: bool = False,
                 rollback: bool = False) -> Result:
    """Run one scenario on already instantiated slaves (``fmi2Reset`` first if they were used).

    Returns a :class:`Result`; a Discard (diverging plant) gives ``ok=False``, not an exception.
    fmi2Error/Fatal raise :class:`FMIError` with the FMU's log messages.
    """
    t_wall = _time.perf_counter()
    loop = ClosedLoop(plant, controller, scenario, rollback=rollback)
    loop.initialize()
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=loop.N, unit="step", unit_scale=True, leave=False, file=sys.stderr)
    try:
        loop.advance(progress=bar)
    finally:
        if bar is not None:
            bar.close()
    loop.finish()
    return loop.result(wall_time=_time.perf_counter() - t_wall)

