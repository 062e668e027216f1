"""Independent pure-Python models of the plant and the controller of docs/model.md, with the same
interface as :class:`tcipc.fmi.slave.Slave`, so that :class:`tcipc.sim.master.ClosedLoop` can run them.

Uses: a reference closed loop for the tests (the FMUs' closed loop must agree with it), and a
way to exercise the master without the FMUs. Written from docs/model.md only, not from the Rust code.

* :class:`PyPlant` integrates eq. (1) (:mod:`tcipc.sim.oracle`) with the classic fourth-order Runge-Kutta method and
  ``substeps`` equal substeps per communication step, inputs held over the step.
* :class:`PyController` is the sampled controller of "Co-simulation semantics": ``U(t0)`` from
  the inputs in Initialization Mode with ``I(t0) = 0`` (or ``-e2(t0)`` on the manifold); each
  ``doStep(t, h)`` takes the inputs as the sample at ``t + h``, advances ``I`` by the trapezoid
  rule and computes ``U(t + h)`` with ``Xi`` at ``t + h``.
"""

from __future__ import annotations

import ctypes
import math
from collections.abc import Mapping, Sequence
from types import SimpleNamespace
from typing import Any, ClassVar

from tcipc.fmi import FMI_DISCARD, FMI_OK, FMIError
from tcipc.sim.oracle import PAPER, drift, rhs, xi_terms


def sig(x: float, a: float) -> float:
    """sig^a(x) = |x|^a sgn(x), sig^a(0) = 0."""
    if x == 0.0:
        return 0.0
    return math.copysign(abs(x) ** a, x)


def sat(x: float) -> float:
    return x if abs(x) <= 1.0 else math.copysign(1.0, x)


class PySlave:
    """A duck-typed stand-in for :class:`tcipc.fmi.slave.Slave` backed by Python code."""

    VARIABLES: ClassVar[list[tuple[str, str, str, Any]]] = []  # (name, causality, type, start)
    ENUMS: ClassVar[dict[str, list[str]]] = {}

    def __init__(self, name: str = "pyslave", mapping: Mapping[str, str] | None = None) -> None:
        self.name = name
        self.mapping = dict(mapping or {})
        self.variables: dict[str, Any] = {}
        for vr, (n, causality, typ, start) in enumerate(self.VARIABLES):
            self.variables[n] = SimpleNamespace(name=n, valueReference=vr, causality=causality,
                                                type=typ, start=start, declaredType=None)
        self.names_by_vr = [v[0] for v in self.VARIABLES]
        self.messages: list[str] = []
        self.texts = self.messages  # a run's Discard message quotes them as they are
        self.component = 1
        self.used = False
        self.values: dict[str, Any] = {}
        self.reset()

        def get_real(c: object, vrs: Any, n: int, addr: int) -> int:
            self._prepare_outputs()
            buf = (ctypes.c_double * n).from_address(addr)
            for k in range(n):
                buf[k] = float(self.values[self.names_by_vr[vrs[k]]])
            return FMI_OK

        def set_real(c: object, vrs: Any, n: int, addr: int) -> int:
            buf = (ctypes.c_double * n).from_address(addr)
            for k in range(n):
                self.values[self.names_by_vr[vrs[k]]] = float(buf[k])
            self.inputs_changed()
            return FMI_OK

        def do_step(c: object, t: float, h: float, flag: object) -> int:
            return self.do_step(t, h)

        self.fast_get_real, self.fast_set_real, self.fast_do_step = get_real, set_real, do_step

    # names, as in tcipc.fmi.slave.Slave
    def resolve(self, name: str) -> str:
        return self.mapping.get(name, name)

    def has(self, name: str) -> bool:
        return self.resolve(name) in self.variables

    def var(self, name: str) -> Any:
        return self.variables[self.resolve(name)]

    def vr(self, name: str) -> int:
        vr: int = self.var(name).valueReference
        return vr

    def names_with(self, causality: str) -> list[str]:
        return [n for n, c, _, _ in self.VARIABLES if c == causality]

    def canonical(self, actual: str) -> str:
        for k, v in self.mapping.items():
            if v == actual:
                return k
        return actual

    def function(self, name: str) -> str:
        """The name of an FMI 2.0 function, as :meth:`tcipc.fmi.slave.Slave.function` of an FMI 2.0 FMU."""
        return "fmi2" + name

    def fail(self, function: str, status: int) -> FMIError:
        return FMIError(self.name, function, status, self.messages)

    # life cycle
    def reset(self) -> None:
        self.values = {n: s for n, _, _, s in self.VARIABLES}
        self.mode = "instantiated"
        self.used = False

    def setup_experiment(self, start: float, stop: float | None, tol: float | None = None) -> None:
        self.t = float(start)

    def set_value(self, name: str, value: Any) -> None:
        actual = self.resolve(name)
        if actual in self.ENUMS and isinstance(value, str):
            value = self.ENUMS[actual].index(value)
        elif isinstance(value, str):
            value = float(value)
        self.values[actual] = value

    def get_value(self, name: str) -> Any:
        actual = self.resolve(name)
        v = self.values[actual]
        return self.ENUMS[actual][int(v)] if actual in self.ENUMS else v

    def enter_initialization_mode(self) -> None:
        self.mode = "init"
        self.initialize()

    def exit_initialization_mode(self) -> None:
        self.mode = "step"

    def terminate(self) -> None:
        self.mode = "terminated"

    def last_successful_time(self) -> float:
        return self.t

    def get_state(self) -> Any:
        return self.snapshot()

    def set_state(self, s: Any) -> None:
        self.restore(s)

    def free_state(self, s: Any) -> None:
        pass

    def close(self) -> None:
        pass

    # to implement
    def initialize(self) -> None:
        pass

    def inputs_changed(self) -> None:
        pass

    def _prepare_outputs(self) -> None:
        pass

    def do_step(self, t: float, h: float) -> int:
        raise NotImplementedError

    def snapshot(self) -> Any:
        raise NotImplementedError

    def restore(self, s: Any) -> None:
        raise NotImplementedError


PLANT_PARAMS = list(PAPER.items())


class PyPlant(PySlave):
    VARIABLES = ([("U1", "input", "Real", 0.0), ("U2", "input", "Real", 0.0), ("d1", "input", "Real", 0.0),
                  ("d2", "input", "Real", 0.0)]
                 + [(n, "output", "Real", 0.0) for n in ("theta1", "dtheta1", "theta2", "dtheta2", "xi", "xt1", "xt2")]
                 + [(n, "parameter", "Real", v) for n, v in PLANT_PARAMS]
                 + [("theta1_0", "parameter", "Real", 0.3), ("dtheta1_0", "parameter", "Real", -0.3),
                    ("theta2_0", "parameter", "Real", -0.5), ("dtheta2_0", "parameter", "Real", 0.5)])

    def __init__(self, name: str = "pyplant", mapping: Mapping[str, str] | None = None, substeps: int = 10,
                 bound: float = 1e6) -> None:
        self.substeps, self.bound = substeps, bound
        super().__init__(name, mapping)

    def initialize(self) -> None:
        v = self.values
        self.x = [v["theta1_0"], v["dtheta1_0"], v["theta2_0"], v["dtheta2_0"]]

    def f(self, t: float, x: Sequence[float]) -> list[float]:
        v = self.values
        return rhs(t, x, (v["U1"], v["U2"], v["d1"], v["d2"]), v)

    def do_step(self, t: float, h: float) -> int:
        n = self.substeps
        dt = h / n
        x = self.x
        for j in range(n):
            s = t + j * dt
            k1 = self.f(s, x)
            k2 = self.f(s + dt / 2, [a + dt / 2 * b for a, b in zip(x, k1)])
            k3 = self.f(s + dt / 2, [a + dt / 2 * b for a, b in zip(x, k2)])
            k4 = self.f(s + dt, [a + dt * b for a, b in zip(x, k3)])
            xn = [a + dt / 6 * (b1 + 2 * b2 + 2 * b3 + b4) for a, b1, b2, b3, b4 in zip(x, k1, k2, k3, k4)]
            if not all(math.isfinite(a) and abs(a) < self.bound for a in xn):
                self.messages.append(f"[Discard] state diverged at t={s + dt}")
                return FMI_DISCARD
            x = xn
        self.x = x
        self.t = t + h
        return FMI_OK

    def _prepare_outputs(self) -> None:
        v = self.values
        v["theta1"], v["dtheta1"], v["theta2"], v["dtheta2"] = self.x
        v["xi"], v["xt1"], v["xt2"] = xi_terms(v, self.t)

    def snapshot(self) -> Any:
        return (list(self.x), self.t, dict(self.values))

    def restore(self, s: Any) -> None:
        self.x, self.t, self.values = list(s[0]), s[1], dict(s[2])


CONTROLLER_DEFAULTS = [
    ("law", 0), ("integral_start", 0),
    ("B11", 32.0), ("B12", 5.0), ("B21", 32.0), ("B22", 5.0),
    ("C11", 32.0), ("C12", 5.0), ("C21", 32.0), ("C22", 5.0),
    ("alpha11", 7 / 13), ("alpha12", 0.7), ("alpha21", 7 / 13), ("alpha22", 0.7),
    ("beta11", 21 / 19), ("beta12", 21 / 20), ("beta21", 21 / 19), ("beta22", 21 / 20),
    ("zeta", 5.0), ("kappa", 0.9), ("zeta2", 0.0), ("kappa2", 1.5), ("lambda", 3.0), ("phi", 0.01),
] + PLANT_PARAMS


class PyController(PySlave):
    VARIABLES: ClassVar[list[tuple[str, str, str, Any]]] = (
        [(n, "input", "Real", 0.0) for n in ("theta1", "dtheta1", "theta2", "dtheta2",
                                             "yr1", "dyr1", "ddyr1", "yr2", "dyr2", "ddyr2")]
        + [(n, "output", "Real", 0.0) for n in ("U1", "U2", "S1", "S2", "e1", "e2", "de1", "de2")]
        + [(n, "parameter", "Real" if not isinstance(v, int) else "Enumeration", v)
           for n, v in CONTROLLER_DEFAULTS])
    ENUMS: ClassVar[dict[str, list[str]]] = {"law": ["FTSMC", "CSMC"], "integral_start": ["zero", "on_manifold"]}

    def initialize(self) -> None:
        self.I = [0.0, 0.0]
        self.phi_prev = [0.0, 0.0]
        self.dirty = True

    def inputs_changed(self) -> None:
        if self.mode == "init":
            self.dirty = True

    def errors(self) -> list[tuple[float, float, float]]:
        v = self.values
        return [(v["theta1"] - v["yr1"], v["dtheta1"] - v["dyr1"], v["ddyr1"]),
                (v["theta2"] - v["yr2"], v["dtheta2"] - v["dyr2"], v["ddyr2"])]

    def phi(self, i: int, e1: float, e2: float) -> float:
        v = self.values
        j = f"{i + 1}"
        out: float = (v[f"C{j}1"] * sig(e1, v[f"alpha{j}1"]) + v[f"C{j}2"] * sig(e2, v[f"alpha{j}2"])
                + v[f"B{j}1"] * sig(e1, v[f"beta{j}1"]) + v[f"B{j}2"] * sig(e2, v[f"beta{j}2"]))
        return out

    def compute(self, t: float) -> None:
        v = self.values
        X1, X2, c = drift(v, t, v["theta1"], v["dtheta1"], v["theta2"], v["dtheta2"])
        K = 1.0 / (c * v["m"] * v["l"] ** 2)
        for i, (e1, e2, ddyr) in enumerate(self.errors()):
            Xi = (X1, X2)[i]
            if int(v["law"]) == 0:
                S = e2 + self.I[i]
                Phi = self.phi(i, e1, e2)
                U = -(Xi - ddyr + S + v["zeta"] * sig(S, v["kappa"]) + v["zeta2"] * sig(S, v["kappa2"]) + Phi) / K
            else:
                S = e2 + v["lambda"] * e1
                U = -(Xi - ddyr + v["lambda"] * e2 + S + v["zeta"] * sat(S / v["phi"])) / K
            n = f"{i + 1}"
            v[f"U{n}"], v[f"S{n}"], v[f"e{n}"], v[f"de{n}"] = U, S, e1, e2

    def _prepare_outputs(self) -> None:
        if self.mode == "init" and self.dirty:
            self.I = [0.0, 0.0]
            errs = self.errors()
            if int(self.values["integral_start"]) == 1:
                self.I = [-errs[0][1], -errs[1][1]]
            self.phi_prev = [self.phi(i, e[0], e[1]) for i, e in enumerate(errs)]
            self.compute(self.t)
            self.dirty = False

    def do_step(self, t: float, h: float) -> int:
        errs = self.errors()
        phi_new = [self.phi(i, e[0], e[1]) for i, e in enumerate(errs)]
        self.I = [I + h * (a + b) / 2 for I, a, b in zip(self.I, self.phi_prev, phi_new)]
        self.phi_prev = phi_new
        self.t = t + h
        self.compute(self.t)
        return FMI_OK

    def snapshot(self) -> Any:
        return (list(self.I), list(self.phi_prev), self.t, dict(self.values))

    def restore(self, s: Any) -> None:
        self.I, self.phi_prev, self.t, self.values = list(s[0]), list(s[1]), s[2], dict(s[3])
