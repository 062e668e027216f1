"""The native engine: the closed loop of :mod:`tcipc.sim.master` stepped by the extension module
``tcipc._native`` (the Rust crate ``engine/``, on rust-fmi's importer) instead of fmpy.

:class:`NativePair` instantiates a plant and a controller FMU once (FMI 2.0 or 3.0
co-simulation) on a thread of its own and runs any number of scenarios on them, with the GIL
released while it steps. A run checks and maps the names with the Python master's
:class:`~tcipc.sim.master.ClosedLoop` (``--map``), lays out its data array with the
:class:`~tcipc.sim.scenario.Result`'s columns first, and the native master makes the Python
master's FMI calls in the same order (the references set only when they change): both engines
give the same rows to the bit. :meth:`NativePair.metrics` returns a run's study metrics,
computed natively, without its trajectory. Per-step tables (the references, the plant inputs
``d1, d2`` of a sweep, the robustness study's noise and disturbance) travel as arrays; the
study's input delay is applied natively too.
"""

from __future__ import annotations

import io
import threading
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from tcipc import _native
from tcipc.fmi import FMIError, Slave, status_name
from tcipc.fmi.cache import Source, source_key
from tcipc.sim.master import _READBACK, ClosedLoop
from tcipc.sim.scenario import MEASUREMENTS, REFERENCES, Result, Scenario

if TYPE_CHECKING:
    from typing_extensions import Self

    from tcipc.sim.metrics import RunMetrics

#: The engines of the command lines: ``native`` (this module) and ``fmpy`` (:mod:`tcipc.sim.master`).
ENGINES = ("native", "fmpy")

#: The references in the native data array: yr1, yr2 (the Result's) first.
_REFERENCE_ORDER = ("yr1", "yr2", "dyr1", "ddyr1", "dyr2", "ddyr2")
_REFERENCE_PERM = [REFERENCES.index(n) for n in _REFERENCE_ORDER]


class Description:
    """An FMU's name table from its model description (no instance): the naming methods of
    :class:`~tcipc.fmi.slave.Slave`, which :class:`~tcipc.sim.master.ClosedLoop` checks and lays out by."""

    resolve = Slave.resolve
    has = Slave.has
    var = Slave.var
    vr = Slave.vr
    names_with = Slave.names_with
    canonical = Slave.canonical
    enum_value = Slave.enum_value
    setting = Slave.setting

    def __init__(self, source: Source, name: str,
                 mapping: Mapping[str, str] | None = None, logging_on: bool = False) -> None:
        from fmpy import read_model_description

        if isinstance(source, bytes):
            self.archive = source
            self.md = read_model_description(io.BytesIO(source))
            where = f"{name} FMU"
        else:
            path = Path(source)
            if not path.exists():
                raise FileNotFoundError(f"{path}: no such FMU (run scripts/package first?)")
            self.archive = path.read_bytes()
            self.md = read_model_description(str(path))
            where = str(path)
        if self.md.fmiVersion not in Slave.FMI_VERSIONS or self.md.coSimulation is None:
            raise ValueError(f"{where}: not an FMI 2.0 or 3.0 co-simulation FMU")
        self.fmi3: bool = self.md.fmiVersion == "3.0"
        self.name = name
        self.mapping = dict(mapping or {})
        self.variables = {v.name: v for v in self.md.modelVariables}
        # as Slave: the status categories only, unless the caller asks for every message
        self.categories: list[str] = [
            c.name for c in self.md.logCategories
            if logging_on or any(w in c.name.lower() for w in ("warn", "discard", "error", "fatal"))]

    def load(self) -> tuple[bytes, bool, str, list[str]]:
        """What ``_native.Pair`` instantiates this FMU from."""
        return self.archive, self.fmi3, self.name, self.categories

    def readback(self, name: str) -> tuple[int, str]:
        """``(vr, kind)`` to read a variable back, as :meth:`Slave.get_value` reads it."""
        v = self.var(name)
        kinds = {"Real": "f64", "Float64": "f64", "Integer": "i32", "Int32": "i32",
                 "Boolean": "bool", "Enumeration": "i64" if self.fmi3 else "i32"}
        if v.type not in kinds:
            raise TypeError(f"{self.name}.{name}: unsupported type {v.type}")
        return int(v.valueReference), kinds[v.type]

    def value_of(self, name: str, value: Any) -> Any:
        """A read-back value as :meth:`Slave.get_value` returns it (enumerations by item name)."""
        v = self.var(name)
        if v.type == "Enumeration" and v.declaredType is not None:
            for item in v.declaredType.items:
                if int(item.value) == value:
                    return item.name
        return value


@dataclass
class _Run:
    """What :meth:`NativePair._run` gives back."""

    loop: ClosedLoop
    columns: list[str]
    raw: bytearray
    n_done: int
    ok: bool
    message: str
    parameters: dict[str, Any]
    #: ``(settle_1e-2, settle_1e-3, peak_abs_U, ultimate_bound)``, if asked for
    metrics: tuple[float | None, float | None, float, float | None] | None


def _fmi_error(exc: Exception) -> FMIError:
    instance, function, status, messages = exc.args
    return FMIError(instance, function, status, messages)


class NativePair:
    """A plant and a controller FMU instantiated once by the native master; :meth:`run` runs a
    scenario on them (``fmi2Reset`` between runs), :meth:`close` frees them."""

    def __init__(self, plant: Source, controller: Source,
                 plant_map: Mapping[str, str] | None = None,
                 controller_map: Mapping[str, str] | None = None,
                 logging_on: bool = False) -> None:
        self.plant = Description(plant, "plant", plant_map, logging_on)
        self.controller = Description(controller, "controller", controller_map, logging_on)
        try:
            self._pair = _native.Pair(self.plant.load(), self.controller.load())
        except _native.FmiCallError as exc:
            raise _fmi_error(exc) from None

    def run(self, scenario: Scenario, plant_inputs: tuple[Sequence[str], np.ndarray] | None = None,
            fallen: float | None = None) -> Result:
        """One run. ``plant_inputs`` is ``(names, table)``: plant inputs set before every plant
        step, row ``n`` (of ``N + 1``) before the step from ``t_n`` (the sweep's ``d1, d2``).
        ``fallen``: the run ends as failed once an angle error exceeds it, checked every 0.25 s,
        as :func:`tcipc.studies.compare.run.run_until_fallen` ends it (in the native loop: it stops there). A Discard gives ``ok=False``;
        fmi2Error/Fatal raise :class:`~tcipc.fmi.log.FMIError` with the FMU's messages."""
        t_wall = time.perf_counter()
        run = self._run(scenario, plant_inputs, fallen, None)
        # a view of the bytearray, writable, no copy: the first columns of its rows
        data = np.frombuffer(run.raw, dtype=np.float64).reshape(run.loop.N + 1, -1)[:, :len(run.columns)]
        return Result(columns=run.columns, data=data, ok=run.ok, message=run.message,
                      n_done=run.n_done, scenario=scenario, parameters=run.parameters,
                      wall_time=time.perf_counter() - t_wall)

    def metrics(self, scenario: Scenario, tail: float,
                plant_inputs: tuple[Sequence[str], np.ndarray] | None = None,
                fallen: float | None = None) -> RunMetrics:
        """One run as :meth:`run` makes it, returning only its study metrics, computed natively
        with the arithmetic of :func:`tcipc.sim.metrics.run_metrics` (the same values to the bit; no
        trajectory comes back): ``ok``, ``steps``, ``message``, ``settle_1e-2``,
        ``settle_1e-3``, ``peak_abs_U``, ``ultimate_bound`` (over the last ``tail`` s)."""
        run = self._run(scenario, plant_inputs, fallen, float(tail))
        assert run.metrics is not None
        s2, s3, peak, bound = run.metrics
        return {"ok": run.ok, "steps": run.n_done, "message": run.message, "settle_1e-2": s2,
                "settle_1e-3": s3, "peak_abs_U": peak, "ultimate_bound": bound}

    def _run(self, scenario: Scenario, plant_inputs: tuple[Sequence[str], np.ndarray] | None,
             fallen: float | None, tail: float | None) -> _Run:
        """The native call of :meth:`run` (with the whole trajectory) or of :meth:`metrics`
        (``tail`` given: none of it)."""
        p, c = self.plant, self.controller
        loop = ClosedLoop(p, c, scenario, layout_only=True)  # type: ignore[arg-type]  # the name table of a Slave
        inputs = None
        disturbance = scenario.disturbance_table()
        if plant_inputs is not None and disturbance is not None:
            raise ValueError("a plant input table and the scenario's disturbance exclude each other")
        if plant_inputs is not None:
            names, table = plant_inputs
            table = np.ascontiguousarray(table, dtype=np.float64)
            if table.shape != (loop.N + 1, len(names)):
                raise ValueError(f"expected a plant input table of shape {(loop.N + 1, len(names))} "
                                 f"but was {table.shape}")
            inputs = ([p.vr(n) for n in names], table.tobytes(), False)
        elif disturbance is not None:  # d(t0) also before Initialization Mode, as the fmpy master sets it
            inputs = ([p.vr("d1"), p.vr("d2")], np.ascontiguousarray(disturbance, dtype=np.float64).tobytes(), True)
        noise = scenario.measurement_noise()
        delay = int(scenario.input_delay)
        if delay < 0:
            raise ValueError(f"input_delay must be >= 0 samples but was {delay}")
        # The data array: the time, the measurements, the plant's other outputs, the
        # controller's outputs, the references with yr1, yr2 first, then the outputs the
        # controller lacks (NaN): the Result's columns are the first ones of each row (copied
        # in one piece). A metrics row reads only U1, U2, e1, e2 of the controller and none of
        # the plant's other outputs (nor checks them for non-finite values).
        n_cout = loop.n_cout
        others = loop.columns[loop.c_other:loop.c_ctrl]
        ctrl = loop.columns[loop.c_ctrl:loop.c_ctrl + n_cout]
        missing = loop.columns[loop.c_ctrl + n_cout:]
        vr_other, vr_cout = list(loop.vr_other)[:loop.n_other], list(loop.vr_cout)
        if tail is not None and c.has("e1") and c.has("e2"):
            others, ctrl, missing, vr_other = [], ["U1", "U2", "e1", "e2"], [], []
            vr_cout = [c.vr(n) for n in ctrl]
        layout = ["time", *MEASUREMENTS, *others, *ctrl, *_REFERENCE_ORDER, *missing]
        c_other = 1 + len(MEASUREMENTS)
        c_ctrl = c_other + len(others)
        c_ref = c_ctrl + len(ctrl)
        vr_cin = list(loop.vr_cin)[:4] + [list(loop.vr_cin)[4 + i] for i in _REFERENCE_PERM]
        # zero references (the paper's) are laid out natively: no table to hand over
        references = (None if scenario.reference.kind == "zero"
                      else np.ascontiguousarray(scenario.reference.table(scenario.times())[:, _REFERENCE_PERM]).tobytes())
        columns, _ = loop.result_columns()
        out_columns = [] if tail is not None else [layout.index(n) for n in columns]
        if delay:  # what the plant received, beside what the controller computed
            columns = columns + ["U1_applied", "U2_applied"]
        fallen_cols = [layout.index(n) for n in ("e1", "e2")]
        metrics = None
        if tail is not None:
            metrics = (tail, [layout.index(n) for n in ("e1", "e2", "U1", "U2")])
        settings_p = [p.setting(n, v) for n, v in scenario.plant_settings().items()]
        settings_c = [c.setting(n, v) for n, v in scenario.controller_settings().items()]
        readback = [n for n in _READBACK if c.has(n)]
        try:
            raw, n_done, end, values, row = self._pair.run(
                len(layout), references, out_columns, loop.t0, loop.h, loop.N, scenario.tolerance,
                scenario.order, settings_p, settings_c, list(loop.vr_meas), vr_other,
                list(loop.vr_u), vr_cin, vr_cout, 1, c_other, c_ctrl,
                [c.readback(n) for n in readback], inputs,
                None if fallen is None else (max(1, round(0.25 / loop.h)), float(fallen), fallen_cols),
                None if noise is None else np.ascontiguousarray(noise, dtype=np.float64).tobytes(), delay,
                metrics, c_ref)
        except _native.FmiCallError as exc:
            raise _fmi_error(exc) from None
        ok, message = True, ""

        def time_of(n: int) -> float:
            # the data array's time column, t0 + n h
            return loop.t0 + n * loop.h

        if end[0] == "fallen":
            ok = False
            message = f"fallen: an angle error beyond {fallen:g} rad by t = {time_of(n_done):.6g} s"
        elif end[0] == "nonfinite":
            bad = end[1]
            ok = False
            message = "non-finite value at t0" if bad == 0 else f"non-finite value at t={time_of(bad):.6g}"
        elif end[0] == "discard":
            _, slave, function, status, n, last, texts = end
            name = (p, c)[slave].name
            t = loop.t0 + n * loop.h
            log = "; ".join(texts) or "no FMU message"
            ok = False
            message = (f"{name}: {function} at t={t:.6g} returned {status_name(function, status)}"
                       + (f" (last successful time {last:.6g})" if last is not None else "")
                       + f": {log}")
        return _Run(loop=loop, columns=columns, raw=raw, n_done=n_done, ok=ok, message=message,
                    parameters={n: c.value_of(n, v) for n, v in zip(readback, values)}, metrics=row)

    def close(self) -> None:
        self._pair.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class NativeCache:
    """Native pairs by (plant, controller, thread), made on first use and reused across runs:
    the native counterpart of :class:`~tcipc.fmi.cache.FmuCache`."""

    def __init__(self) -> None:
        self._pairs: dict[tuple[str, int], NativePair] = {}
        self._lock = threading.Lock()

    def __reduce__(self) -> tuple[type[NativeCache], tuple[()]]:
        return (NativeCache, ())  # instances stay in their process

    def __len__(self) -> int:
        return len(self._pairs)

    def get(self, plant: Source, controller: Source, key: str | None = None) -> NativePair:
        """This thread's pair of the FMUs (archives as bytes or paths; ``key``: their
        :func:`~tcipc.fmi.cache.source_key`, if known)."""
        slot = (key or source_key(plant, controller), threading.get_ident())
        with self._lock:
            pair = self._pairs.get(slot)
        if pair is None:
            pair = NativePair(plant, controller)
            with self._lock:
                self._pairs[slot] = pair
        return pair

    def drop(self, plant: Source, controller: Source, key: str | None = None) -> None:
        """Frees this thread's pair (after an FMI error it may be unusable)."""
        slot = (key or source_key(plant, controller), threading.get_ident())
        with self._lock:
            pair = self._pairs.pop(slot, None)
        if pair is not None:
            pair.close()

    def clear(self) -> None:
        with self._lock:
            pairs, self._pairs = list(self._pairs.values()), {}
        for pair in pairs:
            pair.close()


#: The native pairs of this process.
PROCESS = NativeCache()
