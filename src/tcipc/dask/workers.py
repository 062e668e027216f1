"""The worker side of a study on Dask: the worker plugin that holds a worker's FMU instances
(:class:`FmuCachePlugin`, for both engines) and the caches a task runs on."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from distributed.diagnostics.plugin import WorkerPlugin

from tcipc.fmi.cache import PROCESS, FmuCache

if TYPE_CHECKING:
    from distributed import Worker

    from tcipc.sim.native import NativeCache

#: The name of the worker plugin that holds a worker's FMU instances.
PLUGIN = "tcipc-fmu-cache"


class FmuCachePlugin(WorkerPlugin):
    """A Dask worker's :class:`~tcipc.fmi.cache.FmuCache`: it lives as long as the worker (also
    where this package's code comes by value with each task, which gives each task fresh module
    globals) and frees the instances when the worker closes."""

    def __init__(self) -> None:
        self.cache = FmuCache()
        self.native: NativeCache | None = None  # the native engine's pairs, made on the worker on first use

    def teardown(self, worker: Worker) -> None:
        self.cache.clear()
        if self.native is not None:
            self.native.clear()


def worker_cache() -> FmuCache:
    """The FMU cache of this Dask worker, or of this process outside Dask."""
    from distributed import get_worker

    try:
        plugin: Any = get_worker().plugins.get(PLUGIN)  # an FmuCachePlugin, maybe of shipped code
    except ValueError:  # not in a Dask task
        plugin = None
    return plugin.cache if plugin is not None else PROCESS


def worker_native_cache() -> NativeCache:
    """The native engine's pairs of this Dask worker, or of this process outside Dask."""
    from distributed import get_worker

    from tcipc.sim import native

    try:
        plugin: Any = get_worker().plugins.get(PLUGIN)  # an FmuCachePlugin, maybe of shipped code
    except ValueError:  # not in a Dask task
        plugin = None
    if plugin is None:
        return native.PROCESS
    if plugin.native is None:
        plugin.native = native.NativeCache()
    pairs: NativeCache = plugin.native
    return pairs


