"""The FMUs' binaries for other platforms, executed where this machine can and inspected where
it cannot.

Executed: the C master of tests/master/closed_loop.c, built for each platform, loads the FMUs'
libraries of that platform and runs the paper's closed loop (h = 1e-3 s, 10 s, the plant's
default initial state) in each FMI version that names the platform, then one misuse call
(fmiXDoStep after fmiXTerminate): the win64 and win32 DLLs under Wine (64- and 32-bit), the
aarch64 Linux libraries under qemu-user, each against the same master built with the host's C
compiler on the x86_64 Linux libraries. The trajectories agree within the bounds below and the
misuse gets the same status and message.

Inspected: the Mach-O libraries (darwin64, x86_64-darwin, aarch64-darwin) through the
packager's own reader (architecture, exports equal to the Linux library's, only libSystem, the
minimum macOS version) and the arm64 library's ad-hoc signature through `rcodesign verify`.

Rust's standard library imports ProcessPrng from bcryptprimitives.dll, which Windows 10 and
later have and Wine 8.0 lacks: the test builds a stand-in (tests/master/bcryptprimitives.c)
beside the test executable, never inside an FMU. What a platform's run needs and this machine
lacks (scripts/install-runners and scripts/setup install it) is named in the skip reason.
"""

from __future__ import annotations

import io
import os
import shutil
import subprocess
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import numpy as np
import pytest
from conftest import DIST, ROOT
from fmpy import read_model_description

SOURCES = ROOT / "tests" / "master"
STOP = 10.0
STEP = 1e-3
MEASUREMENTS = ("theta1", "dtheta1", "theta2", "dtheta2")
TORQUES = ("U1", "U2")
MODELS = ("TcipcPlant", "FtsmcController")

# The binaries come from one Rust source; the DLLs import pow, sin and cos from msvcrt (Wine's),
# the Linux libraries from glibc (x86_64 and aarch64 alike), and those differ in the last bits.
# Measured over the 10 s, the same for the four Windows runs: at most 4.8e-16 rad in the
# angles, 5.9e-13 rad/s in the rates, 3.2e-9 N.m in U (the law's fractional powers
# sig^alpha(e), alpha < 1, amplify last-bit differences as e -> 0); aarch64 Linux: equal bit
# for bit. The angles are held to the issue's
# 1e-12 rad, the rates and U to some 20x and 30x of what was measured. A change of the loop
# itself (e.g. the Jacobi order's one-step delay) moves the angles by 1.8e-3 rad and U by 5 N.m.
ANGLE_TOLERANCE = 1e-12
RATE_TOLERANCE = 1e-11
TORQUE_TOLERANCE = 1e-7

# wineboot creates a prefix: measured 13 s on a busy 2-core machine.
WINEBOOT_TIMEOUT = 300
# one closed loop: 0.6 s natively, longer under Wine and qemu
RUN_TIMEOUT = 600


def _program(name: str, *debian_paths: str) -> str | None:
    if found := shutil.which(name):
        return found
    return next((p for p in debian_paths if os.access(p, os.X_OK)), None)


# Debian's Wine loaders themselves (outside PATH without the wine wrapper, which needs both)
WINE64 = _program("wine64", "/usr/lib/wine/wine64")
WINE32 = _program("wine", "/usr/lib/wine/wine")
WINESERVER = _program("wineserver", "/usr/lib/wine/wineserver64", "/usr/lib/wine/wineserver32")
QEMU_AARCH64 = _program("qemu-aarch64", "/usr/bin/qemu-aarch64-static")
AARCH64_SYSROOT = Path("/usr/aarch64-linux-gnu")
CC = shutil.which("gcc") or shutil.which("cc")
RCODESIGN = _program("rcodesign", str(Path.home() / ".cargo" / "bin" / "rcodesign"))


@dataclass(frozen=True)
class Platform:
    """A platform the master runs on: its folder in each FMI version, compiler and runner."""

    fmi2: str | None
    fmi3: str
    extension: str
    compiler: str
    needs: tuple[tuple[str, str | None], ...]  # (what, path or None when missing)

    def folder(self, fmi: int) -> str | None:
        return self.fmi2 if fmi == 2 else self.fmi3


WIN64 = Platform("win64", "x86_64-windows", "dll", "x86_64-w64-mingw32-gcc",
                 (("wine64 (scripts/install-runners)", WINE64), ("wineserver", WINESERVER)))
WIN32 = Platform("win32", "x86-windows", "dll", "i686-w64-mingw32-gcc",
                 (("32-bit Wine, wine32 (scripts/install-runners)", WINE32),
                  ("wineserver", WINESERVER)))
AARCH64 = Platform(None, "aarch64-linux", "so", "aarch64-linux-gnu-gcc",
                   (("qemu-aarch64, qemu-user (scripts/install-runners)", QEMU_AARCH64),
                    ("the aarch64 C library, libc6-arm64-cross (scripts/setup)",
                     str(AARCH64_SYSROOT) if (AARCH64_SYSROOT / "lib").is_dir() else None)))
RUNS = [(WIN64, 2), (WIN64, 3), (WIN32, 2), (WIN32, 3), (AARCH64, 3)]


def _fmu(fmi: int, model_id: str) -> Path:
    path = DIST / ("fmi3" if fmi == 3 else "") / f"{model_id}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run scripts/package first")
    return path


@dataclass
class Model:
    """What the master needs of one FMU: its token and value references."""

    identifier: str
    token: str
    inputs: str
    outputs: str
    fmu: Path

    @classmethod
    def of(cls, fmu: Path, inputs: tuple[str, ...], outputs: tuple[str, ...]) -> Model:
        md = read_model_description(str(fmu))
        vrs = {v.name: v.valueReference for v in md.modelVariables}
        return cls(md.coSimulation.modelIdentifier, md.guid,
                   ",".join(str(vrs[n]) for n in inputs),
                   ",".join(str(vrs[n]) for n in outputs), fmu)

    def binary(self, folder: str, extension: str, into: Path) -> Path | None:
        member = f"binaries/{folder}/{self.identifier}.{extension}"
        with zipfile.ZipFile(self.fmu) as z:
            if member not in z.namelist():
                return None
            path = into / f"{self.identifier}.{extension}"
            path.write_bytes(z.read(member))
        return path


def _models(fmi: int) -> tuple[Model, Model]:
    return (Model.of(_fmu(fmi, "TcipcPlant"), TORQUES, MEASUREMENTS),
            Model.of(_fmu(fmi, "FtsmcController"), MEASUREMENTS, TORQUES))


@dataclass
class Run:
    trajectory: np.ndarray
    misuse: str  # "# misuse status S: MESSAGE"


def _arguments(fmi: int, plant: Model, ctrl: Model, plant_lib: str, ctrl_lib: str) -> list[str]:
    return [str(fmi), plant_lib, plant.token, ctrl_lib, ctrl.token, repr(STOP), repr(STEP),
            plant.outputs, plant.inputs, ctrl.inputs, ctrl.outputs]


def _parse(stdout: str) -> Run:
    misuse = [line for line in stdout.splitlines() if line.startswith("# misuse")]
    assert len(misuse) == 1, stdout[-2000:]
    rows = np.loadtxt(io.StringIO(stdout), ndmin=2)  # "#" lines are comments
    assert rows.shape == (round(STOP / STEP) + 1, 7), rows.shape
    return Run(rows, misuse[0])


def _compile(compiler: str, source: str, output: Path, *flags: str) -> None:
    r = subprocess.run([compiler, "-O2", "-Wall", "-Wextra", "-Werror", "-o", str(output),
                        str(SOURCES / source), *flags], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, f"{compiler} {source}:\n{r.stderr}"


def _run(command: list[str], **kwargs) -> Run:
    try:
        r = subprocess.run(command, capture_output=True, text=True, timeout=RUN_TIMEOUT, **kwargs)
    except subprocess.TimeoutExpired as e:
        pytest.fail(f"{' '.join(map(str, command[:2]))} did not finish within {e.timeout} s")
    assert r.returncode == 0, f"{' '.join(command[:2])} failed:\n{r.stderr[-4000:]}"
    return _parse(r.stdout)


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> dict[int, Run]:
    """The x86_64 Linux run in each FMI version: what the other platforms must reproduce."""
    if CC is None:
        pytest.skip("no C compiler (gcc or cc) for the x86_64 Linux run of the master")
    folder = tmp_path_factory.mktemp("x86_64-linux")
    exe = folder / "closed_loop"
    _compile(CC, "closed_loop.c", exe, "-ldl", "-lm")
    runs = {}
    for fmi in (2, 3):
        plant, ctrl = _models(fmi)
        into = folder / str(fmi)
        into.mkdir()
        libs = [m.binary("linux64" if fmi == 2 else "x86_64-linux", "so", into)
                for m in (plant, ctrl)]
        assert all(libs), libs
        runs[fmi] = _run([str(exe), *_arguments(fmi, plant, ctrl, str(libs[0]), str(libs[1]))])
    return runs


def test_the_c_master_runs_the_papers_closed_loop_on_x86_64_linux(reference):
    for fmi, run in reference.items():
        t = run.trajectory
        # the plant's default initial state and, measured, settling (|theta1|, |theta2| <
        # 1e-3 rad for good) at 0.881 s, as the project's own master (tests/test_closed_loop.py)
        np.testing.assert_array_equal(t[0, 1:5], [0.3, -0.3, -0.5, 0.5])
        np.testing.assert_array_equal(t[:, 0], np.arange(len(t)) * STEP)
        assert np.abs(t[t[:, 0] >= 1.0][:, [1, 3]]).max() < 1e-3, fmi
        # FMI 3.0 computes exactly what FMI 2.0 does (tests/test_fmi3.py)
        np.testing.assert_array_equal(t, reference[2].trajectory)
        # Terminated forbids fmiXDoStep: fmiXError (3) with the FMU's message
        assert run.misuse.startswith(f"# misuse status 3: fmi{fmi}DoStep: not allowed in state "), \
            run.misuse


@pytest.fixture(scope="module")
def wine_prefix(tmp_path_factory) -> Iterator[dict[str, str]]:
    """One Wine prefix (64-bit, with the 32-bit DLLs where wine32 is installed) for the runs."""
    if WINE64 is None or WINESERVER is None:
        pytest.skip("cannot run Windows DLLs: no wine64 or wineserver (scripts/install-runners)")
    prefix = tmp_path_factory.mktemp("wineprefix")
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    env.update(WINEPREFIX=str(prefix), WINEDEBUG="-all",
               # no Mono or Gecko installer in the new prefix
               WINEDLLOVERRIDES="mscoree,mshtml=")
    try:
        try:
            boot = subprocess.run([WINE64, "wineboot", "--init"], env=env, capture_output=True,
                                  text=True, timeout=WINEBOOT_TIMEOUT)
        except subprocess.TimeoutExpired as e:
            pytest.fail(f"wineboot did not finish within {e.timeout} s")
        assert boot.returncode == 0, f"wineboot failed:\n{boot.stderr}"
        yield env
    finally:
        # every process of this prefix (wineserver, services, winedevice...)
        subprocess.run([WINESERVER, "-k"], env=env, capture_output=True, timeout=60)
        shutil.rmtree(prefix, ignore_errors=True)  # some 700 MB


def _platform_run(platform: Platform, fmi: int, folder: Path, request) -> Run:
    missing = [what for what, have in platform.needs if not have]
    if shutil.which(platform.compiler) is None:
        missing.append(f"{platform.compiler} (scripts/setup)")
    if missing:
        pytest.skip(f"cannot run {platform.folder(fmi)}: no " + ", no ".join(missing))
    plant, ctrl = _models(fmi)
    name = platform.folder(fmi)
    assert name is not None
    libs = [m.binary(name, platform.extension, folder) for m in (plant, ctrl)]
    # scripts/package packs every platform whose toolchain is installed; with the toolchain
    # here, a platform missing from the archives is a failure
    assert all(libs), f"the FMUs carry no binaries/{name} (scripts/package: which toolchain?)"
    paths = [str(p) for p in libs if p is not None]
    if platform.extension == "dll":
        env = request.getfixturevalue("wine_prefix")
        _compile(platform.compiler, "closed_loop.c", folder / "closed_loop.exe")
        # beside the executable: the DLL search order of Windows (and Wine) looks there first
        # --kill-at: ProcessPrng undecorated (not ProcessPrng@8) in the 32-bit DLL too
        _compile(platform.compiler, "bcryptprimitives.c", folder / "bcryptprimitives.dll",
                 "-shared", "-Wl,--kill-at", "-lbcrypt")
        wine = WINE64 if platform is WIN64 else WINE32
        assert wine is not None
        return _run([wine, "closed_loop.exe",
                     *_arguments(fmi, plant, ctrl, Path(paths[0]).name, Path(paths[1]).name)],
                    cwd=folder, env=env)
    exe = folder / "closed_loop"
    _compile(platform.compiler, "closed_loop.c", exe, "-ldl", "-lm")
    assert QEMU_AARCH64 is not None
    return _run([QEMU_AARCH64, "-L", str(AARCH64_SYSROOT), str(exe),
                 *_arguments(fmi, plant, ctrl, *paths)])


@pytest.mark.parametrize("platform, fmi", RUNS, ids=[f"{p.folder(f)}" for p, f in RUNS])
def test_the_platforms_binaries_reproduce_the_x86_64_linux_closed_loop(
        platform, fmi, reference, tmp_path, request):
    run = _platform_run(platform, fmi, tmp_path, request)
    ref = reference[fmi]
    np.testing.assert_array_equal(run.trajectory[:, 0], ref.trajectory[:, 0])
    for columns, tolerance in (([1, 3], ANGLE_TOLERANCE), ([2, 4], RATE_TOLERANCE)):
        np.testing.assert_allclose(run.trajectory[:, columns], ref.trajectory[:, columns],
                                   rtol=0, atol=tolerance)
    np.testing.assert_allclose(run.trajectory[:, 5:7], ref.trajectory[:, 5:7], rtol=0,
                               atol=TORQUE_TOLERANCE)
    assert run.misuse == ref.misuse


def test_the_stand_in_for_bcryptprimitives_is_in_no_fmu():
    for fmi in (2, 3):
        for model_id in MODELS:
            with zipfile.ZipFile(_fmu(fmi, model_id)) as z:
                names = z.namelist()
            assert not [m for m in names if "bcryptprimitives" in m.lower()], names


# --------------------------------------------------------------------------------------------
# Mach-O: inspected only (no macOS here)
# --------------------------------------------------------------------------------------------

MACHO = [(2, "darwin64", "x86_64", "10.13"), (3, "x86_64-darwin", "x86_64", "10.13"),
         (3, "aarch64-darwin", "aarch64", "11.0")]


def _packager() -> Path:
    return Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "fmu-packager"


def _exports(binary: Path) -> list[str]:
    out = subprocess.run([str(_packager()), "exports", str(binary)], capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    return out.stdout.splitlines()


def _zig_available() -> bool:
    return shutil.which("cargo-zigbuild") is not None


@pytest.mark.parametrize("fmi, folder, arch, macos", MACHO, ids=[m[1] for m in MACHO])
@pytest.mark.parametrize("model_id", MODELS)
def test_the_macho_libraries_are_for_their_mac(fmi, folder, arch, macos, model_id, tmp_path):
    fmu = _fmu(fmi, model_id)
    with zipfile.ZipFile(fmu) as z:
        names = z.namelist()
        member = f"binaries/{folder}/{model_id}.dylib"
        if member not in names:
            if _zig_available():
                pytest.fail(f"cargo-zigbuild is installed but {fmu} has no {member}")
            pytest.skip(f"no {member}: no cargo-zigbuild (scripts/setup) to link Mach-O")
        dylib = tmp_path / f"{model_id}.dylib"
        dylib.write_bytes(z.read(member))
        so = tmp_path / f"{model_id}.so"
        so.write_bytes(z.read(f"binaries/{'linux64' if fmi == 2 else 'x86_64-linux'}/{model_id}.so"))
    lines = _exports(dylib)
    platform = f"{'x86_64' if arch == 'x86_64' else 'aarch64'}-darwin"
    assert f"platform: {platform} ({arch}-apple-darwin)" in lines, lines
    # the oldest macOS the issue allows, exactly: scripts/package sets MACOSX_DEPLOYMENT_TARGET
    assert f"minimum macOS: {macos}" in lines, lines
    # not the path the linker wrote it to (the build folder of the machine that packaged it)
    assert f"install name: @rpath/{model_id}.dylib" in lines, lines
    assert lines[-1] == "imports: /usr/lib/libSystem.B.dylib", lines
    # the check can fail: an install name of a build folder is refused
    name = f"@rpath/{model_id}.dylib".encode()
    leaked = tmp_path / f"leaked-{model_id}.dylib"
    leaked.write_bytes(dylib.read_bytes().replace(name, b"/build/" + name[len(b"@rpath/"):]))
    out = subprocess.run([str(_packager()), "exports", str(leaked)], capture_output=True,
                         text=True, timeout=60)
    assert out.returncode != 0 and "has the install name /build/" in out.stderr, out.stderr
    functions = [n for n in lines if n.startswith(("fmi2", "fmi3"))]
    assert functions == [n for n in _exports(so) if n.startswith(("fmi2", "fmi3"))]
    assert len(functions) > 100, functions
    if arch == "aarch64":
        if RCODESIGN is None:
            pytest.skip("no rcodesign (scripts/install-rcodesign) to verify the arm64 signature")
        problems = _rcodesign_problems(dylib)
        # an ad-hoc signature has no CMS signature, the one problem rcodesign then reports;
        # every page digest of the code directory matched
        assert problems == ["no cryptographic signature present"], problems
        info = subprocess.run([RCODESIGN, "print-signature-info", str(dylib)],
                              capture_output=True, text=True, timeout=120)
        assert "flags: CodeSignatureFlags(ADHOC | LINKER_SIGNED)" in info.stdout, info.stdout
        # the verification can fail: one byte changed in the code is a digest mismatch
        changed = bytearray(dylib.read_bytes())
        changed[0x5000] ^= 0xFF
        dylib.write_bytes(bytes(changed))
        assert any(p.startswith("code digest mismatch") for p in _rcodesign_problems(dylib))


def _rcodesign_problems(dylib: Path) -> list[str]:
    """The problems `rcodesign verify` reports (each a line before its closing disclaimer)."""
    assert RCODESIGN is not None
    r = subprocess.run([RCODESIGN, "verify", str(dylib)], capture_output=True, text=True,
                       timeout=120)
    lines = [line for line in (r.stdout + r.stderr).splitlines() if line.strip()]
    return [line for line in lines
            if not line.startswith(("(the verify command is known", "Error: problems reported"))]
