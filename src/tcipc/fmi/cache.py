"""The FMU instances of one process: each pair of FMUs is extracted and instantiated once per
process and thread, and reused across runs (``fmi2Reset`` in between, by the master).

The experiment's process pool and the sweep's Dask workers share this cache. A pair is named
by its source: the FMU archives as bytes (the sweep ships them to its workers so), as paths,
or :data:`PYTHON_MODELS` for the pure-Python models of :mod:`tcipc.sim.reference_model`.
Instances are never pickled; they stay in the process that made them.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
import threading
from pathlib import Path
from typing import Any, TypeAlias

from tcipc.sim.reference_model import PyController, PyPlant

from .slave import Slave

#: The source of the pure-Python reference models instead of two FMUs.
PYTHON_MODELS = "python"

Source: TypeAlias = bytes | str | os.PathLike[str]
#: A pair's instances (an FMU's :class:`Slave` or a pure-Python model) and its extracted folder.
_Cached: TypeAlias = tuple[Any, Any, Path | None]


def source_key(plant: Source, controller: Source) -> str:
    """A name of the pair: the hash of the archives' bytes, or the paths."""
    if isinstance(plant, bytes) and isinstance(controller, bytes):
        return hashlib.sha256(plant + b"\0" + controller).hexdigest()
    return f"{os.fspath(plant)!s}\0{os.fspath(controller)!s}"


class FmuCache:
    """Instances by (pair, thread): FMI 2.0 allows calls on one instance from one thread at a
    time, and a Dask worker may run tasks on several threads."""

    def __init__(self) -> None:
        self._pairs: dict[tuple[str, int], _Cached] = {}
        self._lock = threading.Lock()

    def __reduce__(self) -> tuple[type[FmuCache], tuple[()]]:
        # instances stay in their process: a copy is an empty cache
        return (FmuCache, ())

    def __len__(self) -> int:
        return len(self._pairs)

    def get(self, plant: Source, controller: Source, key: str | None = None) -> tuple[Any, Any]:
        """This thread's (plant, controller) instances of the pair, made on first use (``key``:
        :func:`source_key` of the pair, if known, spares hashing the archives again)."""
        slot = (key or source_key(plant, controller), threading.get_ident())
        with self._lock:
            cached = self._pairs.get(slot)
        if cached is None:
            cached = _instantiate(plant, controller, slot[0])
            with self._lock:
                self._pairs[slot] = cached
        return cached[0], cached[1]

    def drop(self, plant: Source, controller: Source, key: str | None = None) -> None:
        """Frees this thread's instances of the pair (after an FMI error they may be unusable);
        the next :meth:`get` makes new ones."""
        with self._lock:
            cached = self._pairs.pop((key or source_key(plant, controller), threading.get_ident()), None)
        if cached is not None:
            _free(cached)

    def clear(self) -> None:
        with self._lock:
            pairs, self._pairs = list(self._pairs.values()), {}
        for cached in pairs:
            _free(cached)


def _instantiate(plant: Source, controller: Source, key: str) -> _Cached:
    if plant == PYTHON_MODELS and controller == PYTHON_MODELS:
        return PyPlant(substeps=4), PyController(), None
    folder = None
    if isinstance(plant, bytes):
        folder = Path(tempfile.mkdtemp(prefix=f"tcipc-{key[:12]}-"))
        (folder / "plant.fmu").write_bytes(plant)
        (folder / "controller.fmu").write_bytes(controller)  # type: ignore[arg-type]  # both are bytes
        plant, controller = folder / "plant.fmu", folder / "controller.fmu"
    assert not isinstance(plant, bytes) and not isinstance(controller, bytes)
    return Slave(plant, "plant"), Slave(controller, "controller"), folder


def _free(cached: _Cached) -> None:
    plant, controller, folder = cached
    for s in (plant, controller):
        s.close()
    if folder is not None:
        shutil.rmtree(folder, ignore_errors=True)


#: The cache of this process.
PROCESS = FmuCache()
