"""Reliability checks of the packaged FMUs, through ctypes and fmpy.

* The shared library of each FMU is loaded and unloaded 1,000 times (with an instance made and
  freed each time) without memory growth.
* The plant pushed to diverge answers fmi2Discard with the last good time and is usable after
  fmi2Reset; the controller refuses a NaN measurement with a message and recovers exactly.

Outputs are read only after a doStep (or in Initialization Mode), never after a set without a
step in between.
"""

from __future__ import annotations

import _ctypes  # dlclose
import ctypes
import math
import os
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions

from tcipc.fmi import log_callbacks

PAGE = os.sysconf("SC_PAGE_SIZE")
FMI2_LAST_SUCCESSFUL_TIME = 2


def rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * PAGE


def mapped(path: str) -> bool:
    with open("/proc/self/maps") as f:
        return any(line.rstrip().endswith(path) for line in f)


@pytest.fixture(scope="module", params=["plant", "controller"])
def unpacked(request, plant_fmu, controller_fmu, tmp_path_factory):
    fmu = plant_fmu if request.param == "plant" else controller_fmu
    where = tmp_path_factory.mktemp(request.param)
    extract(str(fmu), str(where))
    md = read_model_description(str(fmu))
    so = where / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    return fmu, md, str(so)


def load_instantiate_free(so: str, guid: bytes) -> bool:
    """dlopen, fmi2Instantiate, fmi2FreeInstance, dlclose; whether the library was unloaded."""
    lib = ctypes.CDLL(so, mode=os.RTLD_LOCAL | os.RTLD_NOW)
    instantiate = lib.fmi2Instantiate
    instantiate.restype = ctypes.c_void_p
    instantiate.argtypes = [
        ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p,
        ctypes.POINTER(fmi2CallbackFunctions), ctypes.c_int, ctypes.c_int,
    ]
    free = lib.fmi2FreeInstance
    free.argtypes = [ctypes.c_void_p]
    callbacks = fmi2CallbackFunctions()  # all NULL: no logger, no memory functions
    c = instantiate(b"load", 1, guid, None, ctypes.byref(callbacks), 0, 0)
    assert c, "fmi2Instantiate failed"
    free(c)
    handle = lib._handle
    del instantiate, free, lib
    _ctypes.dlclose(handle)
    return not mapped(so)


# Under valgrind (scripts/valgrind sets RELIABILITY_SKIP_RSS) RSS means nothing and loads are
# slow: 50 loads, and memcheck's leak report is the check.
UNDER_VALGRIND = bool(os.environ.get("RELIABILITY_SKIP_RSS"))
LOADS = 50 if UNDER_VALGRIND else 1000


def test_load_and_unload_the_shared_library_1000_times(unpacked):
    _, md, so = unpacked
    guid = md.guid.encode()
    for _ in range(20):  # warm up: first-time allocations of the loader and of Python
        load_instantiate_free(so, guid)
    before = rss_bytes()
    unloaded = sum(load_instantiate_free(so, guid) for _ in range(LOADS))
    after = rss_bytes()
    print(f"{so}: RSS {before} -> {after} bytes over {LOADS} loads; unloaded {unloaded}/{LOADS} times")
    assert unloaded == LOADS, "dlclose did not unload the library"
    if not UNDER_VALGRIND:
        assert after - before < 2 << 20, f"RSS grew by {after - before} bytes"


# --- numerical faults through fmpy --------------------------------------------------------


def slave(fmu: Path, name: str, log: list):
    md = read_model_description(str(fmu))
    unzipdir = extract(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    callbacks = log_callbacks(lambda status, category, message: log.append((status, category, message)))
    s.instantiate(callbacks=callbacks, loggingOn=False)
    s._keep_callbacks = callbacks
    return s, vr


def initialize(s):
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()


PLANT_OUT = ["theta1", "dtheta1", "theta2", "dtheta2"]


def clean_plant_run(s, vr, n=100, h=1e-3):
    initialize(s)
    out = []
    for i in range(n):
        s.doStep(currentCommunicationPoint=i * h, communicationStepSize=h)
        out.append(s.getReal([vr[k] for k in PLANT_OUT]))
    return out


def test_plant_diverging_discards_with_last_good_time_and_reset_recovers(plant_fmu):
    log = []
    ref, vr = slave(plant_fmu, "reference", [])
    expected = clean_plant_run(ref, vr)
    ref.terminate()
    ref.freeInstance()

    s, vr = slave(plant_fmu, "plant", log)
    initialize(s)
    h = 1e-3
    for i in range(10):
        s.doStep(currentCommunicationPoint=i * h, communicationStepSize=h)
    s.setReal([vr["U1"], vr["U2"]], [1e12, -1e12])
    with pytest.raises(FMICallException) as failed:
        s.doStep(currentCommunicationPoint=10 * h, communicationStepSize=1.0)
    assert failed.value.status == 2  # fmi2Discard
    last = s.getRealStatus(FMI2_LAST_SUCCESSFUL_TIME)
    assert 10 * h <= last < 10 * h + 1.0
    assert all(math.isfinite(x) for x in s.getReal([vr[k] for k in PLANT_OUT]))
    s.reset()
    assert clean_plant_run(s, vr) == expected
    s.terminate()
    s.freeInstance()


CTL_IN = ["theta1", "dtheta1", "theta2", "dtheta2"]
CTL_OUT = ["U1", "U2", "S1", "S2"]


def measurement(i, h=1e-3):
    t = i * h
    d = math.exp(-t)
    return [0.3 * d * math.cos(3 * t), -0.3 * d * math.sin(3 * t),
            -0.5 * d * math.cos(2 * t), 0.5 * d * math.sin(2 * t)]


def ctl_steps(s, vr, start, stop, h=1e-3):
    out = []
    for i in range(start, stop):
        s.setReal([vr[k] for k in CTL_IN], measurement(i))
        s.doStep(currentCommunicationPoint=i * h, communicationStepSize=h)
        out.append(s.getReal([vr[k] for k in CTL_OUT]))
    return out


def test_controller_refuses_nan_with_a_message_and_restore_recovers(controller_fmu):
    ref, vr = slave(controller_fmu, "reference", [])
    initialize(ref)
    expected = ctl_steps(ref, vr, 0, 200)
    ref.terminate()
    ref.freeInstance()

    log = []
    s, vr = slave(controller_fmu, "ctl", log)
    initialize(s)
    out = ctl_steps(s, vr, 0, 80)
    state = s.getFMUState()
    with pytest.raises(FMICallException) as failed:
        s.setReal([vr["theta1"]], [float("nan")])
    assert failed.value.status == 3  # fmi2Error
    assert any(status == 3 and message.startswith("fmi2SetReal: ") and "'theta1'" in message
               and "finite" in message for status, _, message in log), log
    s.setFMUState(state)
    s.freeFMUState(state)
    out += ctl_steps(s, vr, 80, 200)
    assert out == expected
    s.terminate()
    s.freeInstance()
