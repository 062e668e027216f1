"""The FMUs on fmpy: one instance (:mod:`~tcipc.fmi.slave`), FMI statuses, errors and log
messages (:mod:`~tcipc.fmi.log`), a process's cache of instances (:mod:`~tcipc.fmi.cache`) and a
Model Exchange plant integrated by the master (:mod:`~tcipc.fmi.model_exchange`)."""

from .log import (
    FMI_DISCARD,
    FMI_ERROR,
    FMI_FATAL,
    FMI_OK,
    FMI_PENDING,
    FMI_WARNING,
    FMIError,
    log_callbacks,
    status_name,
)
from .slave import Slave

__all__ = ["FMI_DISCARD", "FMI_ERROR", "FMI_FATAL", "FMI_OK", "FMI_PENDING", "FMI_WARNING", "FMIError", "Slave",
           "log_callbacks", "status_name"]
