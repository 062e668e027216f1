"""FMI statuses, :class:`FMIError`, and the FMU log messages of a process: one logger for every
instance, each instance's messages routed to its own receiver (:func:`log_callbacks`)."""

from __future__ import annotations

import ctypes
import shutil
from collections import deque
from collections.abc import Callable, MutableSequence, Sequence
from pathlib import Path
from typing import Any

FMI_OK, FMI_WARNING, FMI_DISCARD, FMI_ERROR, FMI_FATAL, FMI_PENDING = range(6)
STATUS_LABELS = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")


def status_name(function: str, status: int) -> str:
    """``status`` as the version of ``function`` names it (``fmi3Error`` for an ``fmi3`` function)."""
    label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)
    prefix = function[:4] if function.startswith(("fmi2", "fmi3")) else "fmi2"
    return prefix + label


class FMIError(Exception):
    """An FMI call returned fmi2Error/fmi2Fatal (or fmi2Discard where the master cannot go on).

    The message contains the FMU's own log messages collected by the logger callback.
    """

    def __init__(self, instance: str, function: str, status: int, messages: Sequence[str]) -> None:
        self.instance = instance
        self.function = function
        self.status = status
        self.messages = list(messages)
        text = f"{instance}: {function} returned {status_name(function, status)}"
        if self.messages:
            text += "; FMU log:\n  " + "\n  ".join(self.messages)
        else:
            text += " (the FMU logged no message)"
        super().__init__(text)




class _ProcessLog:
    """One process-wide logger, with a private copy of fmpy's native logger proxy.

    The proxy (which formats the FMU's variadic message before it reaches Python) keeps a single
    global pointer to the Python logger: the last one registered would receive the messages of
    every instance in the process, ours and those of any other fmpy user. A copy of the proxy
    library loaded from another file has its own global, so we neither steal nor lose messages.
    Our logger dispatches by the componentEnvironment each instance was given (FMI 2.0 hands it
    back to the logger). Pickles as a fresh one: ctypes objects stay in their process (a sweep
    that ships this package's code by value pickles the module's globals)."""

    def __init__(self) -> None:
        self.sinks: dict[int, Callable[[int, str, str], None]] = {}
        self.cfunc: Any = None
        self.proxy: Any = None

    def __reduce__(self) -> tuple[type[_ProcessLog], tuple[()]]:
        return (_ProcessLog, ())

    def dispatch(self, env: int | None, instance: object, status: int, category: bytes | None,
                 message: bytes | None) -> None:
        cat = category.decode("utf-8", "replace") if category else ""
        msg = message.decode("utf-8", "replace") if message else ""
        receive = self.sinks.get(env or 0)
        if receive is None:
            label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)
            print(f"[{label}] {msg}")
            return
        receive(status, cat, msg)

    def logger(self) -> Any:
        if self.cfunc is None:
            from fmpy.fmi2 import fmi2CallbackLoggerTYPE

            self.cfunc = fmi2CallbackLoggerTYPE(self.dispatch)  # lives as long as the process
        return self.cfunc

    def install_proxy(self, callbacks: Any) -> None:
        """Replace ``callbacks.logger`` (our Python logger) by our private copy of fmpy's proxy."""
        if self.proxy is None:
            import tempfile

            import fmpy

            src = Path(fmpy.__file__).parent / "logging" / fmpy.platform / ("logging" + fmpy.sharedLibraryExtension)
            try:
                tmp = Path(tempfile.mkdtemp(prefix="tcipc-logging-"))
                dst = tmp / ("tcipc_logging" + fmpy.sharedLibraryExtension)
                shutil.copyfile(src, dst)
                lib = ctypes.CDLL(str(dst))
                shutil.rmtree(tmp, ignore_errors=True)  # the loaded copy stays mapped
                self.proxy = lib.addLoggerProxy
                self.proxy.argtypes = [ctypes.c_void_p]
                self.proxy.restype = None
            except OSError:  # pragma: no cover - no proxy: messages arrive unformatted
                self.proxy = False
        if self.proxy:
            self.proxy(ctypes.addressof(callbacks))


_LOG = _ProcessLog()


def log_callbacks(receive: Callable[[int, str, str], None]) -> Any:
    """FMI 2.0 callbacks whose logger calls ``receive(status, category, message)`` with the
    formatted message of every instance instantiated with them. Keep the returned struct alive
    as long as the instance."""
    from fmpy import calloc, free
    from fmpy.fmi2 import fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions

    env = 0x5A000000 + len(_LOG.sinks) + 1
    _LOG.sinks[env] = receive
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _LOG.logger()
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    callbacks.componentEnvironment = env
    _LOG.install_proxy(callbacks)
    return callbacks


def _append_labelled(sink: MutableSequence[str] | deque[str],
                     texts: MutableSequence[str] | deque[str] | None = None) -> Callable[[int, str, str], None]:
    """A receiver that appends each message to ``sink`` with its status and category, and its
    text alone to ``texts`` (what a run's Discard message quotes, in both engines: rust-fmi
    hands the native master the text only)."""
    def receive(status: int, category: str, message: str) -> None:
        label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)
        sink.append(f"[{label}] {category}: {message}" if category else f"[{label}] {message}")
        if texts is not None:
            texts.append(message)

    return receive
