"""One FMI 2.0 co-simulation FMU instance on fmpy's ``FMU2Slave``: :class:`Slave`, with a
name table, the FMU's log messages in every error, and ctypes prototypes of ``fmi2DoStep``,
``fmi2GetReal`` and ``fmi2SetReal`` that take raw addresses, for the master's step loop."""

from __future__ import annotations

import collections
import ctypes
import math
import os
import shutil
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

from .calls import DO_STEP2, DO_STEP3, FMI2_LAST_SUCCESSFUL_TIME, FMI3_RENAMED, GET_SET_FLOAT64, GET_SET_REAL2
from .log import FMI_ERROR, FMIError, _append_labelled, log_callbacks

if TYPE_CHECKING:
    from typing_extensions import Self

class Names(Protocol):
    """What the naming methods of :class:`Slave` use, which :class:`tcipc.sim.native.Description`
    borrows: the instance's name, the mapping and the variables of its model description."""

    name: str
    mapping: dict[str, str]
    variables: dict[str, Any]
    md: Any
    fmi3: bool

    def resolve(self, name: str) -> str: ...

    def var(self, name: str) -> Any: ...

    def enum_value(self, name: str, value: Any) -> int: ...


#: The fmpy setter of each kind of :meth:`Slave.setting`, by version (FMI 3.0: ``True``).
_SETTERS: dict[bool, dict[str, tuple[str, str]]] = {fmi3: {
    kind: (f"fmi{2 + fmi3}Set{t}", f"set{t}") for kind, t in types.items()} for fmi3, types in (
    (False, {"f64": "Real", "i32": "Integer", "bool": "Boolean", "str": "String"}),
    (True, {"f64": "Float64", "i32": "Int32", "i64": "Int64", "bool": "Boolean", "str": "String"}))}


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
        path: str | os.PathLike[str],
        instance_name: str | None = None,
        mapping: Mapping[str, str] | None = None,
        logging_on: bool = False,
        max_messages: int = 200,
    ) -> None:
        from fmpy import extract, read_model_description

        self.path = Path(path)
        if not self.path.exists():
            raise FileNotFoundError(f"{self.path}: no such FMU (run scripts/package first?)")
        self.md = read_model_description(str(self.path))
        interface = getattr(self.md, self.INTERFACE)
        if self.md.fmiVersion not in self.FMI_VERSIONS or interface is None:
            versions = " or ".join(self.FMI_VERSIONS)
            raise ValueError(f"{self.path}: not an FMI {versions} {self.INTERFACE_NAME} FMU")
        self.fmi3 = self.md.fmiVersion == "3.0"
        self.name = instance_name or interface.modelIdentifier
        self.mapping = dict(mapping or {})
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.messages: collections.deque[str] = collections.deque(maxlen=max_messages)
        self.texts: collections.deque[str] = collections.deque(maxlen=max_messages)
        self._unzipdir = extract(str(self.path)) if self.path.is_file() else str(self.path)
        self._own_unzipdir = self.path.is_file()

        self.fmu = self._fmpy_class(self.fmi3)(
            guid=self.md.guid,
            unzipDirectory=self._unzipdir,
            modelIdentifier=interface.modelIdentifier,
            instanceName=self.name,
        )
        if self.fmi3:
            receive = _append_labelled(self.messages, self.texts)

            def log_message(env: object, status: int, category: bytes | None, message: bytes | None) -> None:
                receive(status, (category or b"").decode("utf-8", "replace"),
                        (message or b"").decode("utf-8", "replace"))

            self._call(self.INSTANTIATE3, self.fmu.instantiate, loggingOn=logging_on,
                       logMessage=log_message)
        else:
            callbacks = log_callbacks(_append_labelled(self.messages, self.texts))
            self._callbacks = callbacks  # keep alive as long as the instance
            self._call("fmi2Instantiate", self.fmu.instantiate, callbacks=callbacks, loggingOn=logging_on)
        self._experiment: dict[str, float | None] = {}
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

    #: The model description's element of the interface wrapped, its name in messages, and the
    #: FMI versions wrapped.
    INTERFACE = "coSimulation"
    INTERFACE_NAME = "co-simulation"
    FMI_VERSIONS = ("2.0", "3.0")
    #: The FMI 3.0 instantiation function of the interface.
    INSTANTIATE3 = "fmi3InstantiateCoSimulation"
    #: False for an adopted instance, which its owner frees
    _owned = True

    @staticmethod
    def _fmpy_class(fmi3: bool) -> Any:
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave

        return FMU3Slave if fmi3 else FMU2Slave

    @classmethod
    def adopt(cls, fmu: Any, model_description: Any, mapping: Mapping[str, str] | None = None,
              name: str | None = None) -> Slave:
        """Wrap an fmpy ``FMU2Slave`` that is already instantiated (by its owner, with its own
        callbacks), e.g. in a sweep worker that instantiates once. The FMU's log messages then
        go to the owner's logger, not to ``self.messages``; ``close()`` does not free it."""
        self = cls.__new__(cls)
        self.path = Path(fmu.unzipDirectory)
        self.md = model_description
        self.fmi3 = model_description.fmiVersion == "3.0"
        self._experiment = {}
        self.name = name or fmu.instanceName
        self.mapping = dict(mapping or {})
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.messages = collections.deque(maxlen=200)
        self.texts = collections.deque(maxlen=200)
        self._unzipdir, self._own_unzipdir = fmu.unzipDirectory, False
        self.fmu = fmu
        self.component = fmu.component
        self._log_categories = []
        self.used = True  # unknown history: reset before the first run
        self._owned = False
        self._bind_fast_calls()
        return self

    def _bind_fast_calls(self) -> None:
        lib = ctypes.CDLL(self.fmu.dll._name)  # own function objects: fmpy's keep their argtypes

        def proto(fname: str, sig: tuple[Any, list[Any]]) -> Any:
            f = getattr(lib, fname)
            f.restype, f.argtypes = sig[0], sig[1]
            return f

        self._lib = lib
        if not self.fmi3:
            self.fast_do_step = proto("fmi2DoStep", DO_STEP2)
            self.fast_get_real = proto("fmi2GetReal", GET_SET_REAL2)
            self.fast_set_real = proto("fmi2SetReal", GET_SET_REAL2)
            return
        # The FMI 2.0 shapes of the calls, on the FMI 3.0 functions: every variable is a
        # scalar (nValues = nValueReferences); fmi3DoStep's out-arguments are kept.
        do_step, get, put = (proto("fmi3DoStep", DO_STEP3), proto("fmi3GetFloat64", GET_SET_FLOAT64),
                             proto("fmi3SetFloat64", GET_SET_FLOAT64))
        self._step_out = (ctypes.c_bool(), ctypes.c_bool(), ctypes.c_bool(), ctypes.c_double(float("nan")))
        outs = [ctypes.addressof(o) for o in self._step_out]
        self.fast_do_step = lambda c, t, h, no_prior: do_step(c, t, h, bool(no_prior), *outs)
        self.fast_get_real = lambda c, vr, n, address: get(c, vr, n, address, n)
        self.fast_set_real = lambda c, vr, n, address: put(c, vr, n, address, n)

    def _enable_status_logging(self) -> None:
        """fmi2SetDebugLogging for the status categories (again after fmi2Reset, which returns
        an FMU to the state fmi2Instantiate left it in, logging settings included)."""
        if self._log_categories:
            from fmpy.fmi1 import FMICallException

            try:
                self.fmu.setDebugLogging(True, self._log_categories)
            except FMICallException:
                self.messages.clear()
                self.texts.clear()

    # -- names --------------------------------------------------------------------------------
    def resolve(self: Names, name: str) -> str:
        """The FMU's name of a canonical name (identity unless mapped)."""
        return self.mapping.get(name, name)

    def has(self: Names, name: str) -> bool:
        return self.resolve(name) in self.variables

    def var(self: Names, name: str) -> Any:
        actual = self.resolve(name)
        try:
            return self.variables[actual]
        except KeyError:
            known = ", ".join(sorted(self.variables))
            shown = name if actual == name else f"{name} (mapped to {actual})"
            raise KeyError(f"{self.name}: no variable {shown}; the FMU has: {known}") from None

    def vr(self: Names, name: str) -> int:
        return int(self.var(name).valueReference)

    def names_with(self: Names, causality: str) -> list[str]:
        return [v.name for v in self.md.modelVariables if v.causality == causality]

    def canonical(self: Names, actual: str) -> str:
        """The canonical name of an FMU name (inverse of the mapping)."""
        for k, v in self.mapping.items():
            if v == actual:
                return k
        return actual

    # -- calls --------------------------------------------------------------------------------
    def function(self, name: str) -> str:
        """This FMU's name of the FMI function that FMI 2.0 calls ``fmi2`` + ``name``."""
        return "fmi3" + FMI3_RENAMED.get(name, name) if self.fmi3 else "fmi2" + name

    def fail(self, function: str, status: int) -> FMIError:
        return FMIError(self.name, function, status, list(self.messages))

    def _call(self, function: str, method: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
        from fmpy.fmi1 import FMICallException

        try:
            result = method(*args, **kwargs)
        except FMICallException as exc:
            raise self.fail(exc.function, exc.status) from None
        except Exception as exc:
            if function in ("fmi2Instantiate", self.INSTANTIATE3):
                raise FMIError(self.name, function, FMI_ERROR, list(self.messages)) from exc
            raise
        return result

    def setup_experiment(self, start: float, stop: float | None, tolerance: float | None = None) -> None:
        if self.fmi3:  # FMI 3.0 passes the experiment to fmi3EnterInitializationMode
            self._experiment = {"tolerance": tolerance, "startTime": start, "stopTime": stop}
            return
        self._call("fmi2SetupExperiment", self.fmu.setupExperiment, tolerance=tolerance, startTime=start, stopTime=stop)

    def enter_initialization_mode(self) -> None:
        if self.fmi3:
            self._call("fmi3EnterInitializationMode", self.fmu.enterInitializationMode, **self._experiment)
            return
        self._call("fmi2EnterInitializationMode", self.fmu.enterInitializationMode)

    def exit_initialization_mode(self) -> None:
        self._call(self.function("ExitInitializationMode"), self.fmu.exitInitializationMode)

    def terminate(self) -> None:
        self._call(self.function("Terminate"), self.fmu.terminate)

    def reset(self) -> None:
        self._call(self.function("Reset"), self.fmu.reset)
        self._enable_status_logging()
        self.used = False

    def get_real(self, names: Iterable[str]) -> list[float]:
        get = self.fmu.getFloat64 if self.fmi3 else self.fmu.getReal
        return list(self._call(self.function("GetReal"), get, [self.vr(n) for n in names]))

    def set_real(self, names: Iterable[str], values: Iterable[float]) -> None:
        put = self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal
        self._call(self.function("SetReal"), put, [self.vr(n) for n in names], [float(v) for v in values])

    def get_value(self, name: str) -> Any:
        v = self.var(name)
        if self.fmi3:
            return self._get_value3(v)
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

    def _get_value3(self, v: Any) -> Any:
        vr = [v.valueReference]
        if v.type == "Float64":
            return self._call("fmi3GetFloat64", self.fmu.getFloat64, vr)[0]
        if v.type == "Int32":
            return self._call("fmi3GetInt32", self.fmu.getInt32, vr)[0]
        if v.type == "Enumeration":
            value = self._call("fmi3GetInt64", self.fmu.getInt64, vr)[0]
            for item in (v.declaredType.items if v.declaredType is not None else []):
                if int(item.value) == value:
                    return item.name
            return value
        if v.type == "Boolean":
            return bool(self._call("fmi3GetBoolean", self.fmu.getBoolean, vr)[0])
        raise TypeError(f"{self.name}.{v.name}: unsupported type {v.type}")

    def set_value(self, name: str, value: Any) -> None:
        """Set a variable by name; enumerations take an item name or its integer value,
        booleans true/false/1/0; strings from the command line are converted by type."""
        vr, kind, value = self.setting(name, value)
        function, method = _SETTERS[self.fmi3][kind]
        self._call(function, getattr(self.fmu, method), [vr], [value])

    def setting(self: Names, name: str, value: Any) -> tuple[int, str, Any]:
        """``(vr, kind, value)`` to set a variable: the value converted by the variable's type,
        the kind one of ``_SETTERS``' (the native engine's kinds)."""
        v = self.var(name)
        vr = int(v.valueReference)
        if v.type in ("Real", "Float64"):
            return vr, "f64", float(value)
        if v.type in ("Integer", "Int32"):
            return vr, "i32", int(value)
        if v.type == "Enumeration":
            return vr, "i64" if self.fmi3 else "i32", self.enum_value(name, value)
        if v.type == "Boolean":
            if isinstance(value, str):
                low = value.strip().lower()
                if low not in ("true", "false", "1", "0"):
                    raise ValueError(f"{self.name}.{name}: expected true/false but was {value!r}")
                value = low in ("true", "1")
            return vr, "bool", bool(value)
        if v.type == "String":
            return vr, "str", str(value)
        raise TypeError(f"{self.name}.{name}: unsupported type {v.type}")

    def enum_value(self: Names, name: str, value: Any) -> int:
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

    def get_state(self) -> Any:
        if self.fmi3:
            return self._call("fmi3GetFMUState", self.fmu.getFMUState)
        return self._call("fmi2GetFMUstate", self.fmu.getFMUstate)

    def set_state(self, state: Any) -> None:
        if self.fmi3:
            self._call("fmi3SetFMUState", self.fmu.setFMUState, state)
            return
        self._call("fmi2SetFMUstate", self.fmu.setFMUstate, state)

    def free_state(self, state: Any) -> None:
        if self.fmi3:
            self._call("fmi3FreeFMUState", self.fmu.freeFMUState, state)
            return
        self._call("fmi2FreeFMUstate", self.fmu.freeFMUstate, state)

    def last_successful_time(self) -> float | None:
        if self.fmi3:  # fmi3DoStep's out-argument of the last step
            t = self._step_out[3].value
            return None if math.isnan(t) else float(t)
        from fmpy.fmi1 import FMICallException

        try:
            return float(self.fmu.getRealStatus(FMI2_LAST_SUCCESSFUL_TIME))
        except FMICallException:
            return None

    def close(self) -> None:
        """Free the instance and delete the extracted files (not for adopted instances)."""
        if not getattr(self, "_owned", True):
            self.fmu = None
            return
        if getattr(self, "fmu", None) is not None:
            try:
                self.fmu.freeInstance()
            except Exception:  # noqa: BLE001, S110 - freeing is the last call: whatever fails, close goes on
                pass
            self.fmu = None
        if self._own_unzipdir:
            shutil.rmtree(self._unzipdir, ignore_errors=True)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

