"""A plant FMU through FMI 2.0 or FMI 3.0 Model Exchange, integrated by the master:
:class:`IntegratedPlant`.

It is a :class:`~tcipc.fmi.slave.Slave` whose "step" is the master's own integration of the FMU's
derivatives (scipy's ``solve_ivp``) over the communication step, so that the closed-loop
master (:mod:`tcipc.sim.master`) runs it unchanged beside a co-simulation controller. Per step
from ``t`` to ``t + h``, with the inputs held (FMI 2.0.5 chapter 3; FMI 3.0 names the same calls
``fmi3*``, the derivatives ``fmi3GetContinuousStateDerivatives``):

* ``fmi2GetContinuousStates``, then ``solve_ivp`` over ``[t, t + h]`` with
  ``f(t, x) = fmi2SetTime(t); fmi2SetContinuousStates(x); fmi2GetDerivatives()``, and for the
  implicit methods (``BDF``, ``Radau``, ``LSODA``) the Jacobian ``df/dx`` from
  ``fmi2GetDirectionalDerivative``, one column per state;
* ``fmi2SetTime(t + h)``, ``fmi2SetContinuousStates(x(t + h))``, ``fmi2CompletedIntegratorStep``,
  after which the outputs are read.

A step whose ``t`` (the master's ``t0 + n h``) is the end of the previous step up to rounding
starts at that end: ``SetTime`` must not go back over the last ``CompletedIntegratorStep``
(FMI 2.0.5 section 3.2.2; FMI 3.0.2 section 3.2.1), not even by one unit in the last place.

``fmi2ExitInitializationMode`` leads to event mode; the master then calls
``fmi2NewDiscreteStates`` (``fmi3UpdateDiscreteStates``) until no new discrete states are needed and enters continuous-time
mode, where the inputs set between steps are continuous inputs. A plant whose event handling
asks for more (an event, a state or nominal change, a termination) is refused with a message:
this master integrates continuous plants.
"""

from __future__ import annotations

import ctypes
import math
import os
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.integrate import solve_ivp

from .log import FMI_DISCARD, FMI_ERROR, FMIError
from .slave import Slave

#: solve_ivp's methods that use a Jacobian.
IMPLICIT = ("BDF", "Radau", "LSODA")


class IntegratedPlant(Slave):
    """An FMI 2.0 or FMI 3.0 Model Exchange instance (fmpy ``FMU2Model``, ``FMU3Model``) that
    steps like a slave; the version is the FMU's.

    ``method``, ``rtol`` and ``atol`` are solve_ivp's (DOP853 at 1e-10/1e-12 by default: at
    least as accurate as TcipcPlant's own integrator at its default tolerances); the other
    arguments are :class:`~tcipc.fmi.slave.Slave`'s.
    """

    INTERFACE = "modelExchange"
    INTERFACE_NAME = "Model Exchange"
    INSTANTIATE3 = "fmi3InstantiateModelExchange"

    def __init__(self, path: str | os.PathLike[str], *args: Any, method: str = "DOP853", rtol: float = 1e-10,
                 atol: float = 1e-12, **kwargs: Any) -> None:
        self.method, self.rtol, self.atol = method, rtol, atol
        super().__init__(path, *args, **kwargs)
        derivatives = self.md.derivatives
        self.nx = len(derivatives)
        self.state_vrs = [d.variable.derivative.valueReference for d in derivatives]
        self.derivative_vrs = [d.variable.valueReference for d in derivatives]
        self._x: npt.NDArray[np.float64] = np.zeros(self.nx)
        self._dx: npt.NDArray[np.float64] = np.zeros(self.nx)
        self._px = self._x.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        self._pdx = self._dx.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        self.evaluations = 0
        self._get_dx = self.fmu.getContinuousStateDerivatives if self.fmi3 else self.fmu.getDerivatives

    @staticmethod
    def _fmpy_class(fmi3: bool) -> Any:
        from fmpy.fmi2 import FMU2Model
        from fmpy.fmi3 import FMU3Model

        return FMU3Model if fmi3 else FMU2Model

    def _bind_fast_calls(self) -> None:
        super()._bind_fast_calls()
        # The master's step: the integration over the step.
        self.fast_do_step = self._step
        self._end: float | None = None  # the time of the last CompletedIntegratorStep

    def exit_initialization_mode(self) -> None:
        super().exit_initialization_mode()
        self._end = None
        update = self.function("NewDiscreteStates")
        while True:
            needed, terminate, nominals, values, *_ = self._call(
                update, self.fmu.updateDiscreteStates if self.fmi3 else self.fmu.newDiscreteStates)
            if terminate or nominals or values:
                raise FMIError(self.name, update, FMI_ERROR, list(self.messages) + [
                    ("the plant asks for event handling (termination or changed states or nominals), "
                    "which this master does not do")])
            if not needed:
                break
        self._call(self.function("EnterContinuousTimeMode"), self.fmu.enterContinuousTimeMode)

    # -- the right-hand side and its Jacobian ---------------------------------------------------
    def derivatives(self, t: float, x: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """``der(x)`` at ``(t, x)`` and the inputs set: ``fmi2SetTime``,
        ``fmi2SetContinuousStates``, ``fmi2GetDerivatives``."""
        self.evaluations += 1
        self._x[:] = x
        self.fmu.setTime(float(t))
        self.fmu.setContinuousStates(self._px, self.nx)
        self._get_dx(self._pdx, self.nx)
        dx: npt.NDArray[np.float64] = self._dx.copy()
        return dx

    def jacobian(self, t: float, x: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """``d der(x) / dx`` at ``(t, x)``: one ``fmi2GetDirectionalDerivative`` per state."""
        self._x[:] = x
        self.fmu.setTime(float(t))
        self.fmu.setContinuousStates(self._px, self.nx)
        columns = [self.fmu.getDirectionalDerivative(self.derivative_vrs, [vr], [1.0])
                   for vr in self.state_vrs]
        jac: npt.NDArray[np.float64] = np.array(columns, dtype=np.float64).T
        return jac

    def _step(self, component: object, t: float, h: float, no_prior: int) -> int:
        from fmpy.fmi1 import FMICallException

        start = t
        if self._end is not None and math.isclose(t, self._end, rel_tol=1e-12):
            start = self._end
        try:
            self.fmu.getContinuousStates(self._px, self.nx)
            jac = {"jac": self.jacobian} if self.method in IMPLICIT else {}
            sol = solve_ivp(self.derivatives, (start, t + h), self._x.copy(), method=self.method,
                            rtol=self.rtol, atol=self.atol, **jac)
            if not sol.success:
                text = f"{self.name}: solve_ivp ({self.method}) from t = {t}: {sol.message}"
                self.messages.append(text)
                self.texts.append(text)
                return FMI_DISCARD
            self.fmu.setTime(t + h)
            self._x[:] = sol.y[:, -1]
            self.fmu.setContinuousStates(self._px, self.nx)
            enter_event_mode, terminate = self.fmu.completedIntegratorStep(no_prior)
            self._end = t + h
            if enter_event_mode or terminate:
                self.messages.append(f"{self.name}: {self.function('CompletedIntegratorStep')} asks for an event or the "
                                     "end, which this master does not handle")
                return FMI_ERROR
        except FMICallException as exc:
            return int(exc.status)
        return 0

    def last_successful_time(self) -> float | None:
        return None
