#!/usr/bin/env python3
"""Closed-loop co-simulation master for a plant FMU and a controller FMU (FMI 2.0 co-simulation).

The master implements the "Co-simulation semantics" of the specification, ``docs/model.md``:

* **Initialization Mode.** Parameters (and constant inputs such as ``d1, d2``) are set before
  ``fmi2EnterInitializationMode``. In Initialization Mode the master reads the plant outputs
  (the measurements at ``t0``), sets them and the references at ``t0`` on the controller, reads
  ``U(t0)`` from the controller (an initial unknown that depends on those inputs, so the read
  is allowed in Initialization Mode), sets ``U`` on the plant, and leaves Initialization Mode on
  both FMUs.
* **Gauss-Seidel order** (default), per communication step ``n`` with ``t_n = t0 + n*h``
  (always a product, never a running sum)::

      plant.doStep(t_n, h)              # U(t_n) held over the step
      y = plant outputs at t_{n+1}
      controller inputs <- y, yr(t_{n+1}), dyr(t_{n+1}), ddyr(t_{n+1})
      controller.doStep(t_n, h)         # takes the inputs as the sample at t_{n+1}
      U, S, e, de = controller outputs at t_{n+1}
      plant inputs <- U

  This applies the sampled law without delay.
* **Jacobi order**: both FMUs step in parallel from the previous exchange, then outputs are read
  and inputs set on both. The controller then computes ``U(t_{n+1})`` from ``y(t_n)``: the one
  step delay that every parallel master has.

Outside Initialization Mode the master never reads an output of an FMU after setting one of its
inputs without an ``fmi2DoStep`` in between (FMI 2.0.5, 4.2.4).

The module is meant to be imported (``run_scenario`` runs one scenario on already instantiated
:class:`Slave` objects and calls ``fmi2Reset`` between runs, so that sweeps instantiate each FMU
once per worker) and has a command line front end (``scripts/cosim --help``).

Performance: the step loop calls the FMUs' ``fmi2DoStep``/``fmi2GetReal``/``fmi2SetReal``
through ctypes prototypes that take raw addresses, reading and writing straight into rows of
one preallocated numpy array, so that a step costs a handful of foreign calls and no Python
object churn (100,000 steps take a few seconds).
"""

from __future__ import annotations

import argparse
import collections
import ctypes
import json
import math
import os
import shutil
import sys
import time as _time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_PLANT = ROOT / "dist" / "TcipcPlant.fmu"
DEFAULT_CONTROLLER = ROOT / "dist" / "FtsmcController.fmu"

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

FMI_OK, FMI_WARNING, FMI_DISCARD, FMI_ERROR, FMI_FATAL, FMI_PENDING = range(6)
STATUS_LABELS = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")
FMI2_LAST_SUCCESSFUL_TIME = 2


class FMIError(Exception):
    """An FMI call returned fmi2Error/fmi2Fatal (or fmi2Discard where the master cannot go on).

    The message contains the FMU's own log messages collected by the logger callback.
    """

    def __init__(self, instance: str, function: str, status: int, messages: Sequence[str]):
        self.instance = instance
        self.function = function
        self.status = status
        self.messages = list(messages)
        label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)
        text = f"{instance}: {function} returned fmi2{label}"
        if self.messages:
            text += "; FMU log:\n  " + "\n  ".join(self.messages)
        else:
            text += " (the FMU logged no message)"
        super().__init__(text)


# --------------------------------------------------------------------------------------------
# One FMU instance
# --------------------------------------------------------------------------------------------

_DoStep = (ctypes.c_int, [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int])
_GetSetReal = (ctypes.c_int, [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p])


# One process-wide logger, with a private copy of fmpy's native logger proxy. The proxy (which
# formats the FMU's variadic message before it reaches Python) keeps a single global pointer to
# the Python logger: the last one registered would receive the messages of every instance in the
# process, ours and those of any other fmpy user. A copy of the proxy library loaded from
# another file has its own global, so we neither steal nor lose messages. Our logger dispatches
# by the componentEnvironment each instance was given (FMI 2.0 hands it back to the logger).
_LOG_SINKS: dict[int, Callable[[int, str, str], None]] = {}
_LOGGER = None
_PROXY = None


def _dispatch_log(env, instance, status, category, message):
    cat = category.decode("utf-8", "replace") if category else ""
    msg = message.decode("utf-8", "replace") if message else ""
    receive = _LOG_SINKS.get(env or 0)
    if receive is None:
        label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)
        print(f"[{label}] {msg}")
        return
    receive(status, cat, msg)


def _logger_cfunc():
    global _LOGGER
    if _LOGGER is None:
        from fmpy.fmi2 import fmi2CallbackLoggerTYPE

        _LOGGER = fmi2CallbackLoggerTYPE(_dispatch_log)  # lives as long as the process
    return _LOGGER


def _install_logger_proxy(callbacks):
    """Replace ``callbacks.logger`` (our Python logger) by our private copy of fmpy's proxy."""
    global _PROXY
    if _PROXY is None:
        import tempfile

        import fmpy

        src = Path(fmpy.__file__).parent / "logging" / fmpy.platform / ("logging" + fmpy.sharedLibraryExtension)
        try:
            tmp = Path(tempfile.mkdtemp(prefix="cosim-logging-"))
            dst = tmp / ("cosim_logging" + fmpy.sharedLibraryExtension)
            shutil.copyfile(src, dst)
            lib = ctypes.CDLL(str(dst))
            shutil.rmtree(tmp, ignore_errors=True)  # the loaded copy stays mapped
            _PROXY = lib.addLoggerProxy
            _PROXY.argtypes = [ctypes.c_void_p]
            _PROXY.restype = None
        except OSError:  # pragma: no cover - no proxy: messages arrive unformatted
            _PROXY = False
    if _PROXY:
        _PROXY(ctypes.addressof(callbacks))


def log_callbacks(receive: Callable[[int, str, str], None]):
    """FMI 2.0 callbacks whose logger calls ``receive(status, category, message)`` with the
    formatted message of every instance instantiated with them. Keep the returned struct alive
    as long as the instance."""
    from fmpy import calloc, free
    from fmpy.fmi2 import fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions

    env = 0x5A000000 + len(_LOG_SINKS) + 1
    _LOG_SINKS[env] = receive
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _logger_cfunc()
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    callbacks.componentEnvironment = env
    _install_logger_proxy(callbacks)
    return callbacks


def _append_labelled(sink):
    def receive(status, category, message):
        label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)
        sink.append(f"[{label}] {category}: {message}" if category else f"[{label}] {message}")

    return receive


class Slave:
    """An instantiated FMI 2.0 co-simulation FMU (fmpy ``FMU2Slave``) with a name table.

    * ``mapping`` maps canonical names to the FMU's names (``{"theta1": "phi1"}``).
    * A logger callback collects the FMU's log messages (``self.messages``); every failing call
      raises :class:`FMIError` with them.
    * ``fast_*`` are ctypes functions of the FMU's shared library that take raw addresses (no
      argument conversion beyond ints and floats), used in the step loop.
    """

    def __init__(
        self,
        path: str | os.PathLike,
        instance_name: str | None = None,
        mapping: Mapping[str, str] | None = None,
        logging_on: bool = False,
        max_messages: int = 200,
    ):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        self.path = Path(path)
        if not self.path.exists():
            raise FileNotFoundError(f"{self.path}: no such FMU (run scripts/package first?)")
        self.md = read_model_description(str(self.path))
        if self.md.fmiVersion != "2.0" or self.md.coSimulation is None:
            raise ValueError(f"{self.path}: not an FMI 2.0 co-simulation FMU")
        self.name = instance_name or self.md.coSimulation.modelIdentifier
        self.mapping = dict(mapping or {})
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.messages: collections.deque[str] = collections.deque(maxlen=max_messages)
        self._unzipdir = extract(str(self.path)) if self.path.is_file() else str(self.path)
        self._own_unzipdir = self.path.is_file()

        callbacks = log_callbacks(_append_labelled(self.messages))
        self._callbacks = callbacks  # keep alive as long as the instance

        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self._unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=self.name,
        )
        self._call("fmi2Instantiate", self.fmu.instantiate, callbacks=callbacks, loggingOn=logging_on)
        self.component = self.fmu.component
        self._log_categories: list[str] = []
        if not logging_on:
            # Status messages only (a Discard's reason, warnings), not a trace of every call:
            # the categories the FMU declares for them, if any (FMI 2.0 leaves names to the FMU).
            self._log_categories = [c.name for c in self.md.logCategories
                                    if any(w in c.name.lower() for w in ("warn", "discard", "error", "fatal"))]
        self._enable_status_logging()
        self.used = False  # set once a run has started; run_scenario calls fmi2Reset then
        self._bind_fast_calls()

    @classmethod
    def adopt(cls, fmu, model_description, mapping: Mapping[str, str] | None = None,
              name: str | None = None) -> "Slave":
        """Wrap an fmpy ``FMU2Slave`` that is already instantiated (by its owner, with its own
        callbacks), e.g. in a sweep worker that instantiates once. The FMU's log messages then
        go to the owner's logger, not to ``self.messages``; ``close()`` does not free it."""
        self = cls.__new__(cls)
        self.path = Path(fmu.unzipDirectory)
        self.md = model_description
        self.name = name or fmu.instanceName
        self.mapping = dict(mapping or {})
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.messages = collections.deque(maxlen=200)
        self._unzipdir, self._own_unzipdir = fmu.unzipDirectory, False
        self.fmu = fmu
        self.component = fmu.component
        self._log_categories = []
        self.used = True  # unknown history: reset before the first run
        self._owned = False
        self._bind_fast_calls()
        return self

    def _bind_fast_calls(self):
        lib = ctypes.CDLL(self.fmu.dll._name)  # own function objects: fmpy's keep their argtypes

        def proto(fname, sig):
            f = getattr(lib, fname)
            f.restype, f.argtypes = sig[0], sig[1]
            return f

        self.fast_do_step = proto("fmi2DoStep", _DoStep)
        self.fast_get_real = proto("fmi2GetReal", _GetSetReal)
        self.fast_set_real = proto("fmi2SetReal", _GetSetReal)
        self._lib = lib

    def _enable_status_logging(self):
        """fmi2SetDebugLogging for the status categories (again after fmi2Reset, which returns
        an FMU to the state fmi2Instantiate left it in, logging settings included)."""
        if self._log_categories:
            try:
                self.fmu.setDebugLogging(True, self._log_categories)
            except Exception:
                self.messages.clear()

    # -- names --------------------------------------------------------------------------------
    def resolve(self, name: str) -> str:
        """The FMU's name of a canonical name (identity unless mapped)."""
        return self.mapping.get(name, name)

    def has(self, name: str) -> bool:
        return self.resolve(name) in self.variables

    def var(self, name: str):
        actual = self.resolve(name)
        try:
            return self.variables[actual]
        except KeyError:
            known = ", ".join(sorted(self.variables))
            shown = name if actual == name else f"{name} (mapped to {actual})"
            raise KeyError(f"{self.name}: no variable {shown}; the FMU has: {known}") from None

    def vr(self, name: str) -> int:
        return self.var(name).valueReference

    def names_with(self, causality: str) -> list[str]:
        return [v.name for v in self.md.modelVariables if v.causality == causality]

    def canonical(self, actual: str) -> str:
        """The canonical name of an FMU name (inverse of the mapping)."""
        for k, v in self.mapping.items():
            if v == actual:
                return k
        return actual

    # -- calls --------------------------------------------------------------------------------
    def fail(self, function: str, status: int) -> FMIError:
        return FMIError(self.name, function, status, list(self.messages))

    def _call(self, function: str, method, *args, **kwargs):
        from fmpy.fmi1 import FMICallException

        try:
            result = method(*args, **kwargs)
        except FMICallException as exc:
            raise self.fail(exc.function, exc.status) from None
        except Exception as exc:
            if function == "fmi2Instantiate":
                raise FMIError(self.name, function, FMI_ERROR, list(self.messages)) from exc
            raise
        return result

    def setup_experiment(self, start: float, stop: float | None, tolerance: float | None = None):
        self._call("fmi2SetupExperiment", self.fmu.setupExperiment, tolerance=tolerance, startTime=start, stopTime=stop)

    def enter_initialization_mode(self):
        self._call("fmi2EnterInitializationMode", self.fmu.enterInitializationMode)

    def exit_initialization_mode(self):
        self._call("fmi2ExitInitializationMode", self.fmu.exitInitializationMode)

    def terminate(self):
        self._call("fmi2Terminate", self.fmu.terminate)

    def reset(self):
        self._call("fmi2Reset", self.fmu.reset)
        self._enable_status_logging()
        self.used = False

    def get_real(self, names: Iterable[str]) -> list[float]:
        return self._call("fmi2GetReal", self.fmu.getReal, [self.vr(n) for n in names])

    def set_real(self, names: Iterable[str], values: Iterable[float]):
        self._call("fmi2SetReal", self.fmu.setReal, [self.vr(n) for n in names], [float(v) for v in values])

    def get_value(self, name: str) -> Any:
        v = self.var(name)
        if v.type == "Real":
            return self._call("fmi2GetReal", self.fmu.getReal, [v.valueReference])[0]
        if v.type in ("Integer", "Enumeration"):
            value = self._call("fmi2GetInteger", self.fmu.getInteger, [v.valueReference])[0]
            if v.type == "Enumeration" and v.declaredType is not None:
                for item in v.declaredType.items:
                    if int(item.value) == value:
                        return item.name
            return value
        if v.type == "Boolean":
            return bool(self._call("fmi2GetBoolean", self.fmu.getBoolean, [v.valueReference])[0])
        if v.type == "String":
            return self._call("fmi2GetString", self.fmu.getString, [v.valueReference])[0].decode()
        raise TypeError(f"{self.name}.{name}: unsupported type {v.type}")

    def set_value(self, name: str, value: Any):
        """Set a variable by name; enumerations take an item name or its integer value,
        booleans true/false/1/0; strings from the command line are converted by type."""
        v = self.var(name)
        vr = [v.valueReference]
        if v.type == "Real":
            self._call("fmi2SetReal", self.fmu.setReal, vr, [float(value)])
        elif v.type == "Integer":
            self._call("fmi2SetInteger", self.fmu.setInteger, vr, [int(value)])
        elif v.type == "Enumeration":
            self._call("fmi2SetInteger", self.fmu.setInteger, vr, [self.enum_value(name, value)])
        elif v.type == "Boolean":
            if isinstance(value, str):
                low = value.strip().lower()
                if low not in ("true", "false", "1", "0"):
                    raise ValueError(f"{self.name}.{name}: expected true/false but was {value!r}")
                value = low in ("true", "1")
            self._call("fmi2SetBoolean", self.fmu.setBoolean, vr, [bool(value)])
        elif v.type == "String":
            self._call("fmi2SetString", self.fmu.setString, vr, [str(value)])
        else:
            raise TypeError(f"{self.name}.{name}: unsupported type {v.type}")

    def enum_value(self, name: str, value: Any) -> int:
        v = self.var(name)
        items = v.declaredType.items if v.declaredType is not None else []
        if isinstance(value, str):
            for item in items:
                if item.name == value:
                    return int(item.value)
            try:
                return int(value)
            except ValueError:
                names = ", ".join(i.name for i in items)
                raise ValueError(f"{self.name}.{name}: no enumeration item {value!r}; items: {names}") from None
        return int(value)

    def get_state(self):
        return self._call("fmi2GetFMUstate", self.fmu.getFMUstate)

    def set_state(self, state):
        self._call("fmi2SetFMUstate", self.fmu.setFMUstate, state)

    def free_state(self, state):
        self._call("fmi2FreeFMUstate", self.fmu.freeFMUstate, state)

    def last_successful_time(self) -> float | None:
        try:
            return self.fmu.getRealStatus(FMI2_LAST_SUCCESSFUL_TIME)
        except Exception:
            return None

    def close(self):
        """Free the instance and delete the extracted files (not for adopted instances)."""
        if not getattr(self, "_owned", True):
            self.fmu = None
            return
        if getattr(self, "fmu", None) is not None:
            try:
                self.fmu.freeInstance()
            except Exception:
                pass
            self.fmu = None
        if self._own_unzipdir:
            shutil.rmtree(self._unzipdir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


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
class Scenario:
    """One closed-loop run. ``law``/``beta`` are ``None`` to keep the controller's values;
    ``x0`` ``None`` keeps the plant's start values. ``plant_params``/``controller_params`` are
    set by name (after law, beta and x0, so they win) before Initialization Mode."""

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
        }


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

    def __init__(self, plant: Slave, controller: Slave, scenario: Scenario, rollback: bool = False):
        if scenario.order not in ("gauss-seidel", "jacobi"):
            raise ValueError(f"order must be gauss-seidel or jacobi but was {scenario.order!r}")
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

        self.data = np.full((self.N + 1, self.ncol), np.nan)
        self.data[:, 0] = self.t0 + np.arange(self.N + 1) * self.h  # t_n = t0 + n h
        self.data[:, self.c_ref:self.c_ref + 6] = scenario.reference.table(self.data[:, 0])
        self.n = 0
        self.ok = True
        self.message = ""
        self.parameters: dict[str, Any] = {}
        self._initialized = False

    # raw addresses into the data array
    def _addr(self, row: int, col: int) -> int:
        return self._base + (row * self.ncol + col) * 8

    def initialize(self):
        p, c, sc = self.plant, self.controller, self.sc
        for s in (p, c):
            s.messages.clear()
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
        p.enter_initialization_mode()
        c.enter_initialization_mode()

        self._base = self.data.ctypes.data
        self._check(p, "fmi2GetReal", p.fast_get_real(p.component, self.vr_meas, 4, self._addr(0, self.c_meas)))
        if self.n_other:
            self._check(p, "fmi2GetReal", p.fast_get_real(p.component, self.vr_other, self.n_other, self._addr(0, self.c_other)))
        self._check(c, "fmi2SetReal", c.fast_set_real(c.component, self.vr_cin, 10, self._addr(0, self.c_meas)))
        self._check(c, "fmi2GetReal", c.fast_get_real(c.component, self.vr_cout, self.n_cout, self._addr(0, self.c_ctrl)))
        self._check(p, "fmi2SetReal", p.fast_set_real(p.component, self.vr_u, 2, self._addr(0, self.c_ctrl)))
        for name in _READBACK:
            if c.has(name):
                self.parameters[name] = c.get_value(name)
        p.exit_initialization_mode()
        c.exit_initialization_mode()
        self._initialized = True
        if not np.all(np.isfinite(self.data[0, 1:self.c_ctrl + self.n_cout])):
            self.ok = False
            self.message = "non-finite value at t0"

    @staticmethod
    def _check(slave: Slave, function: str, status: int):
        if status > FMI_WARNING:
            raise slave.fail(function, status)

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
        p, c = self.plant, self.controller
        pc, cc = p.component, c.component
        p_step, p_get, p_set = p.fast_do_step, p.fast_get_real, p.fast_set_real
        c_step, c_get, c_set = c.fast_do_step, c.fast_get_real, c.fast_set_real
        vr_meas, vr_other, vr_u, vr_cin, vr_cout = self.vr_meas, self.vr_other, self.vr_u, self.vr_cin, self.vr_cout
        n_other, n_cout = self.n_other, self.n_cout
        h, t0 = self.h, self.t0
        no_prior = 0 if self.rollback else 1
        rowb = self.ncol * 8
        base = self.data.ctypes.data
        a_meas, a_other, a_ctrl = base + 8 * self.c_meas, base + 8 * self.c_other, base + 8 * self.c_ctrl
        jacobi = self.sc.order == "jacobi"
        chunk = 2000 if progress is not None else n_end
        n = self.n
        while n < n_end:
            stop = min(n_end, n + chunk)
            start_n = n
            try:
                if not jacobi:
                    while n < stop:
                        t = t0 + n * h
                        r = (n + 1) * rowb
                        s = p_step(pc, t, h, no_prior)
                        if s > 1:
                            raise _StepStatus(p, "fmi2DoStep", s, n)
                        s = p_get(pc, vr_meas, 4, a_meas + r)
                        if n_other:
                            s = max(s, p_get(pc, vr_other, n_other, a_other + r))
                        if s > 1:
                            raise _StepStatus(p, "fmi2GetReal", s, n)
                        s = c_set(cc, vr_cin, 10, a_meas + r)
                        if s > 1:
                            raise _StepStatus(c, "fmi2SetReal", s, n)
                        s = c_step(cc, t, h, no_prior)
                        if s > 1:
                            raise _StepStatus(c, "fmi2DoStep", s, n)
                        s = c_get(cc, vr_cout, n_cout, a_ctrl + r)
                        if s > 1:
                            raise _StepStatus(c, "fmi2GetReal", s, n)
                        s = p_set(pc, vr_u, 2, a_ctrl + r)
                        if s > 1:
                            raise _StepStatus(p, "fmi2SetReal", s, n)
                        n += 1
                else:
                    while n < stop:
                        t = t0 + n * h
                        r = (n + 1) * rowb
                        s = p_step(pc, t, h, no_prior)
                        if s > 1:
                            raise _StepStatus(p, "fmi2DoStep", s, n)
                        s = c_step(cc, t, h, no_prior)
                        if s > 1:
                            raise _StepStatus(c, "fmi2DoStep", s, n)
                        s = p_get(pc, vr_meas, 4, a_meas + r)
                        if n_other:
                            s = max(s, p_get(pc, vr_other, n_other, a_other + r))
                        if s > 1:
                            raise _StepStatus(p, "fmi2GetReal", s, n)
                        s = c_get(cc, vr_cout, n_cout, a_ctrl + r)
                        if s > 1:
                            raise _StepStatus(c, "fmi2GetReal", s, n)
                        s = p_set(pc, vr_u, 2, a_ctrl + r)
                        if s > 1:
                            raise _StepStatus(p, "fmi2SetReal", s, n)
                        s = c_set(cc, vr_cin, 10, a_meas + r)
                        if s > 1:
                            raise _StepStatus(c, "fmi2SetReal", s, n)
                        n += 1
            except _StepStatus as st:
                n = st.n
                self.n = n
                self._clear_from(n + 1)
                if st.status == FMI_DISCARD:
                    self.ok = False
                    last = st.slave.last_successful_time()
                    t = t0 + n * h
                    log = "; ".join(st.slave.messages) or "no FMU message"
                    self.message = (f"{st.slave.name}: {st.function} at t={t:.6g} returned fmi2Discard"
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
        self.plant.fast_set_real(self.plant.component, self.vr_u, 2, self._addr(n, self.c_ctrl))
        self.controller.fast_set_real(self.controller.component, self.vr_cin, 10, self._addr(n, self.c_meas))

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

    def result(self, wall_time: float = 0.0) -> Result:
        ctrl_cols = [n for n in CONTROLLER_OUTPUTS if n in self.columns]
        plant_cols = [col for col in self.columns[1:self.c_ctrl] if col not in REFERENCES]
        ref_cols = ["yr1", "yr2"]
        order = ["time"] + plant_cols + ctrl_cols + ref_cols
        idx = [self.columns.index(n) for n in order]
        return Result(columns=order, data=self.data[:, idx], ok=self.ok, message=self.message,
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


# --------------------------------------------------------------------------------------------
# Metrics
# --------------------------------------------------------------------------------------------

def reaching_bound(v0: float, zeta: float, kappa: float) -> float:
    """Finite-time reaching bound of docs/model.md ("What the theory promises").

    With ``V = (S1^2 + S2^2)/2`` the FTSMC law gives ``dV/dt <= -a V - b V^rho``, with
    ``a = 2``, ``b = zeta 2^rho``, ``rho = (kappa + 1)/2``, so ``S = 0`` is reached by::

        T_reach <= ln(1 + a V0^(1-rho) / b) / (a (1 - rho))

    It grows (slowly, as ``ln V0^(1-rho)``) with ``V0``; ``V0 = 0`` gives 0.
    """
    a = 2.0
    rho = (kappa + 1.0) / 2.0
    b = zeta * 2.0 ** rho
    if v0 <= 0.0:
        return 0.0
    return math.log1p(a * v0 ** (1.0 - rho) / b) / (a * (1.0 - rho))


def fixed_time_reaching_bound(zeta: float, kappa: float, zeta2: float, kappa2: float) -> float | None:
    """V0-free reaching bound of docs/model.md's fixed-time reaching extension.

    With ``zeta2 sig^kappa2(S_i)`` added (``kappa2 > 1``)::

        dV/dt <= -2V - zeta 2^rho V^rho - 2 zeta2 V^rho2,   rho2 = (kappa2 + 1)/2
        T_reach <= 1/(zeta 2^rho (1 - rho)) + 1/(2 zeta2 (rho2 - 1))

    whatever ``V0`` is. ``None`` when the extension is off (``zeta2 <= 0``).
    """
    if zeta2 is None or zeta2 <= 0.0:
        return None
    rho = (kappa + 1.0) / 2.0
    rho2 = (kappa2 + 1.0) / 2.0
    return 1.0 / (zeta * 2.0 ** rho * (1.0 - rho)) + 1.0 / (2.0 * zeta2 * (rho2 - 1.0))


def settle_time(t: np.ndarray, x: np.ndarray, tol: float) -> float | None:
    """The time after which ``|x| < tol`` holds up to the end of the record, None if never
    (including when the last sample is not below ``tol`` or is NaN)."""
    below = np.abs(x) < tol  # NaN compares False
    if len(below) == 0 or not below[-1]:
        return None
    bad = np.nonzero(~below)[0]
    if len(bad) == 0:
        return float(t[0])
    return float(t[bad[-1] + 1])


def first_time(t: np.ndarray, x: np.ndarray, tol: float) -> float | None:
    hit = np.nonzero(np.abs(x) < tol)[0]
    return float(t[hit[0]]) if len(hit) else None


def _f(x) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def compute_metrics(res: Result) -> dict[str, Any]:
    """Metrics of one run (JSON-ready: None where undefined)."""
    t = res.time[: res.n_done + 1]
    m: dict[str, Any] = {"ok": res.ok, "message": res.message, "t_end": _f(t[-1]),
                         "steps": res.n_done, "wall_time_s": round(res.wall_time, 4),
                         "parameters": res.parameters, "scenario": res.scenario.to_dict()}
    law = res.parameters.get("law", res.scenario.law)
    for i in (1, 2):
        e = res[f"e{i}"][: res.n_done + 1]
        S = res[f"S{i}"][: res.n_done + 1]
        U = res[f"U{i}"][: res.n_done + 1]
        de = res[f"de{i}"][: res.n_done + 1]
        tail = t >= t[-1] - 0.5 * (t[-1] - t[0])
        m[f"pendulum{i}"] = {
            "e0": _f(e[0]), "de0": _f(de[0]), "S0": _f(S[0]),
            "settle_1e-2": settle_time(t, e, 1e-2) if res.ok else None,
            "settle_1e-3": settle_time(t, e, 1e-3) if res.ok else None,
            "first_S_below_1e-3": first_time(t, S, 1e-3),
            "peak_abs_U": _f(np.nanmax(np.abs(U))),
            "final_e": _f(e[-1]), "final_de": _f(de[-1]), "final_S": _f(S[-1]),
            "max_abs_e_second_half": _f(np.nanmax(np.abs(e[tail]))),
        }
    p1, p2 = m["pendulum1"], m["pendulum2"]

    def both(key):
        a, b = p1[key], p2[key]
        return None if a is None or b is None else max(a, b)

    m["settle_1e-2"] = both("settle_1e-2")
    m["settle_1e-3"] = both("settle_1e-3")
    m["reach_S_1e-3"] = both("first_S_below_1e-3")
    m["peak_abs_U"] = max(p1["peak_abs_U"] or 0.0, p2["peak_abs_U"] or 0.0) if res.n_done >= 0 else None
    S10, S20 = res["S1"][0], res["S2"][0]
    v0 = 0.5 * (S10 ** 2 + S20 ** 2)
    m["V0"] = _f(v0)
    zeta, kappa = res.parameters.get("zeta"), res.parameters.get("kappa")
    zeta2, kappa2 = res.parameters.get("zeta2", 0.0), res.parameters.get("kappa2", 1.5)
    if law == "FTSMC" and zeta is not None and kappa is not None and math.isfinite(v0):
        tb = reaching_bound(v0, zeta, kappa)
        tf = fixed_time_reaching_bound(zeta, kappa, zeta2, kappa2)
        m["T_reach_bound_V0"] = tb
        m["T_reach_bound_fixed"] = tf
        m["T_reach_bound"] = tb if tf is None else min(tb, tf)
    else:  # the docs/model.md bound is for the FTSMC reaching law only
        m["T_reach_bound_V0"] = m["T_reach_bound_fixed"] = m["T_reach_bound"] = None
    return m


# --------------------------------------------------------------------------------------------
# Command line
# --------------------------------------------------------------------------------------------

def _parse_assignments(items: Sequence[str], what: str) -> dict[str, dict[str, str]]:
    out: dict[str, dict[str, str]] = {"plant": {}, "controller": {}}
    for item in items or []:
        lhs, sep, rhs = item.partition("=")
        fmu, dot, name = lhs.partition(".")
        if not sep or not dot or fmu not in out or not name:
            raise SystemExit(f"{what} expects plant.NAME=VALUE or controller.NAME=VALUE but was {item!r}")
        out[fmu][name.strip()] = rhs.strip()
    return out


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="scripts/cosim",
        description="Run a controller FMU and a plant FMU in closed loop (FMI 2.0 co-simulation, "
                    "docs/model.md 'Co-simulation semantics').")
    ap.add_argument("--plant", default=str(DEFAULT_PLANT), help="plant FMU (default: %(default)s)")
    ap.add_argument("--controller", default=str(DEFAULT_CONTROLLER), help="controller FMU (default: %(default)s)")
    ap.add_argument("--start", type=float, default=0.0, help="start time [s] (default 0)")
    ap.add_argument("--stop", type=float, default=10.0, help="stop time [s] (default 10)")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step h [s] (default 1e-3)")
    ap.add_argument("--law", choices=("FTSMC", "CSMC"), default="FTSMC")
    ap.add_argument("--beta", choices=tuple(BETA_SETS), default="consistent",
                    help="consistent: beta11=beta21=21/19, beta12=beta22=21/20 (the controller's "
                         "defaults); printed: the paper's print (swapped)")
    ap.add_argument("--x0", type=float, nargs=4, metavar=("THETA1", "DTHETA1", "THETA2", "DTHETA2"),
                    default=list(PAPER_X0), help="initial plant state (default: the paper's)")
    ap.add_argument("--ref", choices=("zero", "sine"), default="zero",
                    help="references: zero, or yr_i = A_i sin(w_i t) with analytic derivatives")
    ap.add_argument("--ref-amp", type=float, nargs=2, default=[0.1, 0.1], metavar=("A1", "A2"),
                    help="sine amplitudes [rad] (default 0.1 0.1)")
    ap.add_argument("--ref-freq", type=float, nargs=2, default=[1.0, 1.0], metavar=("W1", "W2"),
                    help="sine angular frequencies [rad/s] (default 1 1)")
    ap.add_argument("--set", action="append", default=[], metavar="FMU.NAME=VALUE",
                    help="parameter override by name, e.g. plant.m=12, controller.law=CSMC, "
                         "controller.integral_start=on_manifold (repeatable; applied last)")
    ap.add_argument("--map", action="append", default=[], metavar="FMU.CANONICAL=ACTUAL",
                    help="variable-name mapping, e.g. plant.theta1=phi1 (repeatable)")
    ap.add_argument("--order", choices=("gauss-seidel", "jacobi"), default="gauss-seidel")
    ap.add_argument("--tolerance", type=float, default=None, help="tolerance passed to the plant's fmi2SetupExperiment")
    ap.add_argument("--out", default=None, help="trajectory CSV (e.g. results/run.csv)")
    ap.add_argument("--out-every", type=int, default=1, help="write every k-th row to the CSV")
    ap.add_argument("--metrics", default=None, help="metrics JSON (e.g. results/run.json)")
    ap.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    ap.add_argument("--fmi-logging", action="store_true", help="instantiate the FMUs with loggingOn=true")
    return ap


def scenario_from_args(args, sets: dict[str, dict[str, str]]) -> Scenario:
    return Scenario(
        start=args.start, stop=args.stop, step=args.step, law=args.law, beta=args.beta,
        x0=tuple(args.x0), reference=Reference(args.ref, tuple(args.ref_amp), tuple(args.ref_freq)),
        plant_params=sets["plant"], controller_params=sets["controller"], order=args.order,
        tolerance=args.tolerance)


def to_json(obj) -> str:
    def clean(o):
        if isinstance(o, float):
            return o if math.isfinite(o) else None
        if isinstance(o, dict):
            return {str(k): clean(v) for k, v in o.items()}
        if isinstance(o, (list, tuple)):
            return [clean(v) for v in o]
        if isinstance(o, (np.floating,)):
            return clean(float(o))
        if isinstance(o, (np.integer,)):
            return int(o)
        return o

    return json.dumps(clean(obj), indent=2, allow_nan=False)


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    sets = _parse_assignments(args.set, "--set")
    maps = _parse_assignments(args.map, "--map")
    try:
        sc = scenario_from_args(args, sets)
        sc.n_steps()
    except ValueError as exc:
        print(f"cosim: {exc}", file=sys.stderr)
        return 2
    progress = not args.quiet and sys.stderr.isatty() and sc.n_steps() >= 20000
    try:
        with Slave(args.plant, "plant", maps["plant"], args.fmi_logging) as plant, \
                Slave(args.controller, "controller", maps["controller"], args.fmi_logging) as ctrl:
            res = run_scenario(plant, ctrl, sc, progress=progress)
    except FMIError as exc:
        print(f"cosim: FMI error: {exc}", file=sys.stderr)
        return 1
    except (KeyError, ValueError, FileNotFoundError) as exc:
        print(f"cosim: {exc.args[0] if exc.args else exc}", file=sys.stderr)
        return 2
    metrics = compute_metrics(res)
    if args.out:
        res.write_csv(args.out, args.out_every)
    if args.metrics:
        Path(args.metrics).parent.mkdir(parents=True, exist_ok=True)
        Path(args.metrics).write_text(to_json(metrics) + "\n")
    if not args.quiet:
        p1, p2 = metrics["pendulum1"], metrics["pendulum2"]
        status = "ok" if res.ok else f"FAILED: {res.message}"
        print(f"{sc.law or '-'} beta={sc.beta} h={sc.step:g} {sc.order}: {res.n_done} steps in "
              f"{res.wall_time:.2f} s, {status}")
        def g(x, unit="s"):
            return "never" if x is None else f"{x:.6g} {unit}"

        for i, p in ((1, p1), (2, p2)):
            print(f"  pendulum {i}: |e|<1e-2 after {g(p['settle_1e-2'])}, <1e-3 after {g(p['settle_1e-3'])}, "
                  f"|S|<1e-3 first at {g(p['first_S_below_1e-3'])}, peak |U| {g(p['peak_abs_U'], 'N m')}, "
                  f"final e {g(p['final_e'], 'rad')}")
        if metrics["T_reach_bound"] is not None:
            print(f"  reaching bound T_reach = {metrics['T_reach_bound']:.6g} s (V0 = {metrics['V0']:.6g})")
    return 0 if res.ok else 3


if __name__ == "__main__":
    sys.exit(main())
