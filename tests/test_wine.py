"""The FMUs' win64 DLLs executed, not only inspected: the C master of tests/wine/closed_loop.c,
cross-built with mingw-w64, drives the closed loop through the DLLs under Wine, and the same
source built with the host's C compiler drives it through the linux64 .so files; the two
trajectories are compared.

Rust's standard library imports ProcessPrng from bcryptprimitives.dll, which Windows 10 and
later have and Wine 8.0 lacks: the test builds a stand-in (tests/wine/bcryptprimitives.c) beside
the test executable, never inside an FMU. Without Wine (scripts/install-wine installs it) or
mingw-w64 the Wine test is skipped, saying why.
"""

from __future__ import annotations

import io
import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

SOURCES = Path(__file__).resolve().parent / "wine"
STOP = 2.0
STEP = 1e-3
MEASUREMENTS = ("theta1", "dtheta1", "theta2", "dtheta2")
TORQUES = ("U1", "U2")


def _program(name: str, debian_path: str) -> str | None:
    if found := shutil.which(name):
        return found
    return debian_path if os.access(debian_path, os.X_OK) else None


# wine64 itself (Debian's wine64 package, which installs it outside PATH) rather than the wine
# wrapper, which comes only with the package's recommends and asks for wine32.
WINE64 = _program("wine64", "/usr/lib/wine/wine64")
WINESERVER = _program("wineserver", "/usr/lib/wine/wineserver64")
MINGW = shutil.which("x86_64-w64-mingw32-gcc")
CC = shutil.which("gcc") or shutil.which("cc")

# wineboot creates the prefix: measured 8 s on a busy 2-core machine.
WINEBOOT_TIMEOUT = 180
# the closed loop itself: measured 0.3 s under Wine
RUN_TIMEOUT = 120

# Both binaries come from the same Rust source; the DLLs import pow, sin and cos from msvcrt
# (Wine's), the .so files from glibc, and the two differ in the last bits. Measured over the
# 2 s: at most 1.1e-15 in the angles and rates and 6.3e-12 N.m in U (the law's fractional powers
# sig^alpha(e), alpha < 1, amplify last-bit differences as e -> 0). The bounds leave 1000x and
# 160x of that; a change of the loop itself (e.g. the Jacobi order's one-step delay) moves the
# angles by 1.8e-3 rad and U by 5 N.m.
STATE_TOLERANCE = 1e-12
TORQUE_TOLERANCE = 1e-9


class Model:
    """What the C master needs of one FMU, and its binaries extracted into ``folder``."""

    def __init__(self, fmu: Path, folder: Path, inputs: tuple[str, ...], outputs: tuple[str, ...]):
        md = read_model_description(fmu)
        self.identifier = md.coSimulation.modelIdentifier
        self.guid = md.guid
        vrs = {v.name: v.valueReference for v in md.modelVariables}
        self.inputs = ",".join(str(vrs[n]) for n in inputs)
        self.outputs = ",".join(str(vrs[n]) for n in outputs)
        with zipfile.ZipFile(fmu) as z:
            self.members = z.namelist()
            self.so = self._extract(z, f"binaries/linux64/{self.identifier}.so", folder)
            self.dll = self._extract(z, f"binaries/win64/{self.identifier}.dll", folder)

    @staticmethod
    def _extract(z: zipfile.ZipFile, member: str, folder: Path) -> Path | None:
        if member not in z.namelist():
            return None
        path = folder / Path(member).name
        path.write_bytes(z.read(member))
        return path


def _arguments(plant: Model, ctrl: Model, plant_lib: str, ctrl_lib: str) -> list[str]:
    return [plant_lib, plant.guid, ctrl_lib, ctrl.guid, repr(STOP), repr(STEP),
            plant.outputs, plant.inputs, ctrl.inputs, ctrl.outputs]


def _trajectory(stdout: str) -> np.ndarray:
    rows = np.loadtxt(io.StringIO(stdout), ndmin=2)
    assert rows.shape == (round(STOP / STEP) + 1, 7), rows.shape
    return rows


def _compile(compiler: str, source: str, output: Path, *flags: str):
    r = subprocess.run([compiler, "-O2", "-Wall", "-Wextra", "-o", str(output),
                        str(SOURCES / source), *flags], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, f"{compiler} {source}:\n{r.stderr}"


@pytest.fixture(scope="module")
def models(plant_fmu, controller_fmu, tmp_path_factory):
    folder = tmp_path_factory.mktemp("binaries")
    plant = Model(plant_fmu, folder, TORQUES, MEASUREMENTS)
    ctrl = Model(controller_fmu, folder, MEASUREMENTS, TORQUES)
    return plant, ctrl


@pytest.fixture(scope="module")
def linux64_run(models, tmp_path_factory) -> np.ndarray:
    if CC is None:
        pytest.skip("no C compiler (gcc or cc) for the linux64 run of tests/wine/closed_loop.c")
    plant, ctrl = models
    exe = tmp_path_factory.mktemp("linux64") / "closed_loop"
    _compile(CC, "closed_loop.c", exe, "-ldl", "-lm")
    r = subprocess.run([str(exe), *_arguments(plant, ctrl, str(plant.so), str(ctrl.so))],
                       capture_output=True, text=True, timeout=RUN_TIMEOUT)
    assert r.returncode == 0, r.stderr
    return _trajectory(r.stdout)


def test_the_c_master_runs_the_papers_closed_loop_on_linux64(linux64_run):
    # the plant's default initial state and, measured, settling (|theta1|, |theta2| < 1e-3 rad
    # for good) at 0.881 s, as the project's own master (tests/test_closed_loop.py)
    np.testing.assert_array_equal(linux64_run[0, 1:5], [0.3, -0.3, -0.5, 0.5])
    np.testing.assert_array_equal(linux64_run[:, 0], np.arange(len(linux64_run)) * STEP)
    late = linux64_run[linux64_run[:, 0] >= 1.0]
    assert np.abs(late[:, [1, 3]]).max() < 1e-3


@pytest.fixture(scope="module")
def wine_run(models, tmp_path_factory) -> np.ndarray:
    plant, ctrl = models
    missing = [what for what, have in (("wine64 (scripts/install-wine)", WINE64),
                                       ("wineserver", WINESERVER),
                                       ("x86_64-w64-mingw32-gcc (scripts/setup)", MINGW)) if not have]
    if missing:
        pytest.skip("cannot run the win64 DLLs: no " + ", no ".join(missing))
    if plant.dll is None or ctrl.dll is None:
        pytest.skip("the FMUs carry no binaries/win64 (scripts/package without mingw-w64)")

    win = tmp_path_factory.mktemp("win64")
    _compile(MINGW, "closed_loop.c", win / "closed_loop.exe")
    # beside the executable: the DLL search order of Windows (and Wine) looks there first
    _compile(MINGW, "bcryptprimitives.c", win / "bcryptprimitives.dll", "-shared", "-lbcrypt")
    for dll in (plant.dll, ctrl.dll):
        shutil.copy(dll, win / dll.name)

    prefix = tmp_path_factory.mktemp("wineprefix")
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    env.update(WINEPREFIX=str(prefix), WINEDEBUG="-all",
               # no Mono or Gecko installer in the new prefix
               WINEDLLOVERRIDES="mscoree,mshtml=")
    try:
        try:
            boot = subprocess.run([WINE64, "wineboot", "--init"], env=env, capture_output=True,
                                  text=True, timeout=WINEBOOT_TIMEOUT)
            assert boot.returncode == 0, f"wineboot failed:\n{boot.stderr}"
            r = subprocess.run([WINE64, "closed_loop.exe",
                                *_arguments(plant, ctrl, plant.dll.name, ctrl.dll.name)],
                               cwd=win, env=env, capture_output=True, text=True,
                               timeout=RUN_TIMEOUT)
        except subprocess.TimeoutExpired as e:
            pytest.fail(f"{' '.join(map(str, e.cmd[:2]))} did not finish within {e.timeout} s")
        assert r.returncode == 0, f"closed_loop.exe under Wine failed:\n{r.stderr}"
        return _trajectory(r.stdout)
    finally:
        # every process of this prefix (wineserver, services, winedevice...)
        subprocess.run([WINESERVER, "-k"], env=env, capture_output=True, timeout=60)
        shutil.rmtree(prefix, ignore_errors=True)  # some 700 MB


def test_the_win64_dlls_under_wine_reproduce_the_linux64_closed_loop(wine_run, linux64_run):
    np.testing.assert_array_equal(wine_run[:, 0], linux64_run[:, 0])
    np.testing.assert_allclose(wine_run[:, 1:5], linux64_run[:, 1:5], rtol=0, atol=STATE_TOLERANCE)
    np.testing.assert_allclose(wine_run[:, 5:7], linux64_run[:, 5:7], rtol=0, atol=TORQUE_TOLERANCE)


def test_the_stand_in_for_bcryptprimitives_is_not_in_an_fmu(models):
    for model in models:
        assert not [m for m in model.members if "bcryptprimitives" in m.lower()], model.members
