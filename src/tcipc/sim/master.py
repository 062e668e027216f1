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

``run_scenario`` runs one scenario on instantiated :class:`~tcipc.fmi.slave.Slave` objects and
calls ``fmi2Reset`` between runs, so that sweeps instantiate each FMU once per worker
(``tcipc-cosim``, ``scripts/cosim``). Its step loop calls ``fmi2DoStep``/``fmi2GetReal``/
``fmi2SetReal`` through ctypes prototypes that take raw addresses, straight into rows of one
preallocated numpy array: a handful of foreign calls per step and no Python object churn.
"""

from __future__ import annotations

import ctypes
import sys
import time as _time
from typing import Any

import numpy as np

from tcipc.fmi import FMI_DISCARD, FMI_WARNING, FMIError, Slave, status_name
from tcipc.sim.scenario import (
    CONTROLLER_INPUTS,
    CONTROLLER_OUTPUTS,
    EXCHANGE_ORDERS,
    MEASUREMENTS,
    PLANT_INPUTS,
    REFERENCES,
    Result,
    Scenario,
    check_x0_parameters,
)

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
                 layout_only: bool = False) -> None:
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

    def initialize(self) -> None:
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
        np.add(self.data[row, self.c_meas:self.c_ref], self.noise[row], out=self.cin[row, :4])  # type: ignore[index]  # only with noise
        return 0

    def _add_effect_calls(self, calls: dict[str, list[tuple[Any, ...]]]) -> None:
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
    def _check(slave: Slave, function: str, status: int) -> None:
        if status > FMI_WARNING:
            raise slave.fail(function, status)

    def step_calls(self) -> list[tuple[Any, ...]]:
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
        calls: dict[str, list[tuple[Any, ...]]] = {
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

    def advance(self, n_end: int | None = None, progress: Any = None) -> None:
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

    def _clear_from(self, row: int) -> None:
        """NaN in every simulated column (not time, not the references) from ``row`` on."""
        self.data[row:, self.c_meas:self.c_ref] = np.nan
        self.data[row:, self.c_other:] = np.nan

    def save_state(self) -> tuple[int, Any, Any]:
        """Both FMUs' states and the master's position."""
        return (self.n, self.plant.get_state(), self.controller.get_state())

    def restore_state(self, saved: tuple[int, Any, Any]) -> None:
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

    def free_state(self, saved: tuple[int, Any, Any]) -> None:
        _, ps, cs = saved
        self.plant.free_state(ps)
        self.controller.free_state(cs)

    def finish(self) -> None:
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
    def __init__(self, slave: Slave, function: str, status: int, n: int) -> None:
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

