"""The client side of a study on Dask: a function shipped with this package's code by value
(:class:`shipped`, :func:`ship_code`), the batches of a task list, and the rows of the batch
futures as they complete (:func:`gather`)."""

from __future__ import annotations

import pickle
import sys
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, TypeVar

if TYPE_CHECKING:
    from distributed import Client, Future, LocalCluster

T = TypeVar("T")
Row = TypeVar("Row")


class shipped:
    """``fn`` pickled with this package's code by value: unpickling it (on the scheduler, which
    unpickles the task graph, and on the workers) needs the package's dependencies, not the
    package. The pickle is a call of ``pickle.loads`` on cloudpickle's bytes of ``fn``, so the
    task graph that holds it pickles with the standard pickler Dask uses for it."""

    def __init__(self, fn: Callable[..., Any]) -> None:
        self.fn = fn
        self.__name__ = fn.__name__

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return self.fn(*args, **kwargs)

    def __reduce__(self) -> tuple[Callable[[bytes], Any], tuple[bytes]]:
        import cloudpickle

        return pickle.loads, (cloudpickle.dumps(self.fn),)


def ship_code() -> None:
    """Make cloudpickle pickle this package's functions and classes by value (for every later
    Dask call of this process: the worker plugin too)."""
    import cloudpickle

    for name, module in list(sys.modules.items()):
        if module is not None and (name == "tcipc" or name.startswith("tcipc.")):
            cloudpickle.register_pickle_by_value(module)


def gather(futures: Sequence[Future[list[Row]]], total: int, progress: bool, desc: str | None = None) -> list[Row]:
    """The rows of every batch future, in the order they complete (a progress bar of ``total``
    runs on stderr if ``progress``); the caller sorts and checks them."""
    from dask.distributed import as_completed

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=total, unit="run", desc=desc, file=sys.stderr, smoothing=0.1)
    rows: list[Row] = []
    try:
        for future in as_completed(futures):
            got = future.result()
            rows.extend(got)
            if bar is not None:
                bar.update(len(got))
    finally:
        if bar is not None:
            bar.close()
    return rows


def batches(samples: Sequence[T], size: int) -> list[list[T]]:
    samples = list(samples)
    return [samples[i:i + size] for i in range(0, len(samples), size)]


def open_client(scheduler: str | None, workers: int,
                processes: bool = True) -> tuple[Client, LocalCluster | None]:
    """A client of the cluster at ``scheduler``, or of a new LocalCluster (one thread per worker;
    ``processes``: a process per worker, for the fmpy master, which holds the GIL; the native
    engine steps without it); returns (client, cluster or None)."""
    from dask.distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler), None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=processes, dashboard_address=None)
    return Client(cluster), cluster


