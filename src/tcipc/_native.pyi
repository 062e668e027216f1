"""Types of the extension module ``tcipc._native`` (``engine/python/src/lib.rs``); the typed
wrapper is :mod:`tcipc.sim.native`."""

from typing import Any, TypeAlias

class FmiCallError(Exception):
    """``args``: ``(instance, function, status, messages)``."""

#: ``(archive bytes, FMI 3.0?, instance name, log categories switched on)``
Load: TypeAlias = tuple[bytes, bool, str, list[str]]

class Pair:
    def __init__(self, plant: Load, controller: Load) -> None: ...
    def run(
        self,
        ncol: int,
        references: bytes | None,
        out_columns: list[int],
        t0: float,
        h: float,
        n_steps: int,
        tolerance: float | None,
        order: str,
        plant_settings: list[tuple[int, str, Any]],
        controller_settings: list[tuple[int, str, Any]],
        vr_meas: list[int],
        vr_other: list[int],
        vr_u: list[int],
        vr_cin: list[int],
        vr_cout: list[int],
        c_meas: int,
        c_other: int,
        c_ctrl: int,
        readback: list[tuple[int, str]],
        plant_inputs: tuple[list[int], bytes, bool] | None = None,
        fallen: tuple[int, float, list[int]] | None = None,
        noise: bytes | None = None,
        input_delay: int = 0,
        metrics: tuple[float, list[int]] | None = None,
        c_ref: int | None = None,
    ) -> tuple[bytearray, int, tuple[Any, ...], list[Any],
               tuple[float | None, float | None, float, float | None] | None]: ...
    def close(self) -> None: ...
