"""dist/TcipcClosedLoop.ssp and dist/fmi3/TcipcClosedLoop.ssp, the same system over the FMI 2.0
and the FMI 3.0 FMUs (scripts/package; tools/packager/src/ssp.rs): SSP 1.0 schema validity,
contents, and fmpy's ``simulate_ssp`` against the project's master (tcipc.sim.master).

fmpy 0.3.32's ``simulate_ssp`` does not run FMI 3.0 components: ``instantiate_fmu`` in
``fmpy/ssp/simulation.py`` makes every component that is not FMI 1.0 an ``FMU2Slave``, which
looks for the FMI 2.0 binary folder ``binaries/linux64`` that an FMI 3.0 FMU does not have. So
the FMI 3.0 archive is checked for what needs no SSP runner (schemas, contents, connections and
parameters against the FMI 3.0 model descriptions), its FMUs are run under our master
(FMU3Slave) against the FMI 2.0 archive's, and the ``simulate_ssp`` comparison of the two
archives is skipped, saying why, while fmpy cannot run it (tests/test_omsimulator.py runs the
FMI 3.0 archive in OMSimulator).

What differs between fmpy 0.3.32's SSP master and ours, measured here (docs/performance.md,
"Monte Carlo sweep on Dask", reports the figures):

* **Order.** fmpy steps every component from the previous exchange (Jacobi). Our master's
  default is Gauss-Seidel, which applies the sampled law without the one-step delay.
* **Start.** fmpy starts every connector at 0 and does no exchange in Initialization Mode:
  the plant's first step runs with ``U = 0`` and the controller's first sample is all zeros.
  Our master exchanges ``y(t0)`` and ``U(t0)`` in Initialization Mode (docs/model.md).
* **Grid.** fmpy sums ``time += h`` and loops while ``time < stop``, so 10 s at 1e-3 takes one
  step more (10001), and each row is labelled with the time at the *start* of its step.

With fmpy's start reproduced (:class:`FmpyStart`), our Jacobi master gives fmpy's trajectory
to rounding; Gauss-Seidel differs by the one-step delay (O(h)).
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from tcipc.fmi import FMI_OK, Slave
from tcipc.sim.master import ClosedLoop
from tcipc.sim.scenario import Scenario
from tcipc.studies.sweep import run as sweep

ROOT = Path(__file__).resolve().parents[1]

DIST = Path(os.environ.get("TCIPC_DIST", ROOT / "dist"))
MEASUREMENTS = ("theta1", "dtheta1", "theta2", "dtheta2")
#: Measured: our Jacobi master with fmpy's start and simulate_ssp differ by < 2e-15 in the
#: states and < 5e-12 N.m in U (|U| up to 190 N.m) over the paper's 10 s at h = 1e-3.
TOL_STATE = 1e-12
TOL_U = 1e-9


@pytest.fixture(scope="module")
def schema_dir() -> Path:
    import fmpy.ssp

    return Path(fmpy.ssp.__file__).parent / "schema"


@pytest.fixture(scope="module")
def parameter_set(ssp):
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(str(ssp))  # validates the .ssd against the SSP 1.0 schema itself
    (binding,) = ssd.system.parameterBindings
    (ps,) = binding.parameterValues
    return ps


class FmpyStart(ClosedLoop):
    """Our master with fmpy's start: no exchange in Initialization Mode, so the plant's first
    step has ``U = 0`` (its start value) and the controller's first sample is its inputs' start
    values (0). Every later step is the master's own loop, unchanged."""

    def initialize(self):
        plant_set, ctrl_set = self.plant.fast_set_real, self.controller.fast_set_real
        self.plant.fast_set_real = self.controller.fast_set_real = lambda *args: FMI_OK
        try:
            super().initialize()
        finally:
            self.plant.fast_set_real, self.controller.fast_set_real = plant_set, ctrl_set
        # what fmpy's connectors hold before its first step
        self.data[0, self.c_meas:self.c_ref] = 0.0
        self.data[0, self.c_ctrl:self.c_ctrl + 2] = 0.0


@pytest.fixture(params=["fmi2", "fmi3"])
def either_ssp(request) -> Path:
    """Each archive in turn; the FMUs it packs are the ones beside it."""
    return request.getfixturevalue({"fmi2": "ssp", "fmi3": "ssp_fmi3"}[request.param])


@contextlib.contextmanager
def archive_slaves(ssp):
    """Slaves of the plant and the controller packed in ``ssp``."""
    import shutil

    with zipfile.ZipFile(ssp) as z:
        tmp = Path(os.environ.get("TMPDIR", "/tmp")) / f"test-ssp-{os.getpid()}-{ssp.parent.name}"
        z.extractall(tmp)
    plant = Slave(tmp / "resources" / "TcipcPlant.fmu", "plant")
    ctrl = Slave(tmp / "resources" / "FtsmcController.fmu", "controller")
    try:
        yield plant, ctrl
    finally:
        plant.close()
        ctrl.close()
        shutil.rmtree(tmp, ignore_errors=True)


@pytest.fixture(scope="module")
def slaves(ssp):
    with archive_slaves(ssp) as pair:
        yield pair


@pytest.fixture(scope="module")
def slaves_fmi3(ssp_fmi3):
    with archive_slaves(ssp_fmi3) as pair:
        yield pair


def run_master(slaves, loop_class, order, stop, step):
    plant, ctrl = slaves
    for s in (plant, ctrl):
        s.messages.clear()
        if s.used:
            s.reset()
        s.used = False
    loop = loop_class(plant, ctrl, Scenario(order=order, stop=stop, step=step))
    loop.initialize()
    loop.advance()
    loop.finish()
    res = loop.result()
    assert res.ok, res.message
    return res


def run_ssp(ssp, parameter_set, stop, step, **kw):
    from fmpy.ssp.simulation import simulate_ssp

    return simulate_ssp(str(ssp), stop_time=stop, step_size=step, parameter_set=parameter_set, **kw)


def column(r, name):
    return r[("plant." if name in MEASUREMENTS else "controller.") + name]


def differences(res, r, names=MEASUREMENTS + ("U1", "U2"), skip=0):
    """max |ours - fmpy's| per variable; fmpy's row k holds the values at t_{k+1}."""
    n = res.n_done
    return {name: float(np.max(np.abs(res[name][1 + skip:n + 1] - column(r, name)[skip:n]))) for name in names}


# --------------------------------------------------------------------------------------------
# The archive and its XML
# --------------------------------------------------------------------------------------------

def test_ssd_and_ssv_follow_the_ssp_1_0_schemas(either_ssp, schema_dir):
    with zipfile.ZipFile(either_ssp) as z:
        ssd = etree.fromstring(z.read("SystemStructure.ssd"))
        ssv = etree.fromstring(z.read("resources/PaperScenario.ssv"))
    for doc, xsd in ((ssd, "SystemStructureDescription.xsd"), (ssv, "SystemStructureParameterValues.xsd")):
        schema = etree.XMLSchema(etree.parse(str(schema_dir / xsd)))
        assert schema.validate(doc), f"{xsd}: {schema.error_log}"
    assert ssd.get("version") == "1.0"


def test_archive_holds_the_packaged_fmus_deterministically(either_ssp):
    with zipfile.ZipFile(either_ssp) as z:
        infos = z.infolist()
        assert [i.filename for i in infos] == [
            "SystemStructure.ssd", "resources/PaperScenario.ssv",
            "resources/TcipcPlant.fmu", "resources/FtsmcController.fmu"]
        assert all(i.date_time == (1980, 1, 1, 0, 0, 0) for i in infos)
        for model_id in ("TcipcPlant", "FtsmcController"):
            packaged = either_ssp.parent / f"{model_id}.fmu"
            assert z.read(f"resources/{model_id}.fmu") == packaged.read_bytes(), model_id


def test_the_fmi3_ssp_is_the_fmi2_system_over_the_fmi3_fmus(ssp, ssp_fmi3):
    from fmpy import read_model_description

    with zipfile.ZipFile(ssp) as z2, zipfile.ZipFile(ssp_fmi3) as z3:
        assert z2.namelist() == z3.namelist()
        assert z2.read("resources/PaperScenario.ssv") == z3.read("resources/PaperScenario.ssv")
        ssd2, ssd3 = (z.read("SystemStructure.ssd").decode() for z in (z2, z3))
    # one writer: the SSDs differ in the description that names the version, nowhere else
    assert "(FMI 2.0 FMUs)" in ssd2 and "(FMI 3.0 FMUs)" in ssd3
    assert ssd2.replace("(FMI 2.0 FMUs)", "(FMI 3.0 FMUs)") == ssd3
    for model_id in ("TcipcPlant", "FtsmcController"):
        assert read_model_description(str(ssp.parent / f"{model_id}.fmu")).fmiVersion == "2.0"
        assert read_model_description(str(ssp_fmi3.parent / f"{model_id}.fmu")).fmiVersion == "3.0"


def test_packaging_twice_gives_the_same_ssps(ssp, ssp_fmi3, tmp_path):
    # reuses the release builds of scripts/package: cargo only checks they are up to date
    for out in ("a", "b"):
        subprocess.run([str(ROOT / "scripts" / "package"), "--out", str(tmp_path / out)],
                       check=True, capture_output=True)
    for name, packaged in (("TcipcClosedLoop.ssp", ssp), ("fmi3/TcipcClosedLoop.ssp", ssp_fmi3)):
        a = (tmp_path / "a" / name).read_bytes()
        assert a == (tmp_path / "b" / name).read_bytes(), name
        if DIST == ROOT / "dist":
            assert a == packaged.read_bytes(), f"{packaged} is stale: run scripts/package"


def _unit(v):
    """A variable's unit: FMI 2.0 writes it on the variable, our FMI 3.0 descriptions on its
    declared type."""
    return v.unit or (v.declaredType.unit if v.declaredType is not None else None)


def test_connections_types_and_units_agree_with_the_fmus(either_ssp):
    from fmpy import read_model_description
    from fmpy.ssp.ssd import read_ssd

    ssp = either_ssp
    ssd = read_ssd(str(ssp))
    system = ssd.system
    between = {(c.startElement, c.startConnector, c.endElement, c.endConnector)
               for c in system.connections if c.startElement is not None}
    expected = {("plant", n, "controller", n) for n in MEASUREMENTS}
    expected |= {("controller", n, "plant", n) for n in ("U1", "U2")}
    assert between == expected
    # the plant's disturbances and the controller's references are inputs of the system
    assert {c.name for c in system.connectors} == {"d1", "d2", "yr1", "dyr1", "ddyr1", "yr2", "dyr2", "ddyr2"}

    # connector kinds and units against the FMUs' own model descriptions
    with zipfile.ZipFile(ssp) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}
    for comp in root.iterfind(".//ssd:Component", ns):
        md = read_model_description(str(ssp.parent / Path(comp.get("source")).name))
        variables = {v.name: v for v in md.modelVariables}
        for conn in comp.iterfind("ssd:Connectors/ssd:Connector", ns):
            v = variables[conn.get("name")]
            assert conn.get("kind") == v.causality, v.name
            real = conn.find("ssc:Real", ns)
            assert real is not None and real.get("unit") == _unit(v), v.name
        inputs = {v.name for v in md.modelVariables if v.causality == "input"}
        declared = {c.get("name") for c in comp.iterfind("ssd:Connectors/ssd:Connector[@kind='input']", ns)}
        assert declared == inputs, comp.get("name")


def test_parameter_set_binds_hierarchical_names_to_existing_parameters(either_ssp, parameter_set):
    from fmpy import read_model_description

    mds = {name: read_model_description(str(either_ssp.parent / f"{mid}.fmu"))
           for name, mid in (("plant", "TcipcPlant"), ("controller", "FtsmcController"))}
    names = [p.name for p in parameter_set.parameters]
    assert "plant.m" in names and "controller.m" in names and "plant.theta1_0" in names
    for p in parameter_set.parameters:
        comp, _, var = p.name.partition(".")
        v = {v.name: v for v in mds[comp].modelVariables}[var]
        assert v.causality == "parameter" and v.type in ("Real", "Float64"), p.name
        assert float(p.value) == float(v.start), p.name  # the declared start: the paper's values


# --------------------------------------------------------------------------------------------
# fmpy's simulate_ssp against our master
# --------------------------------------------------------------------------------------------

def test_simulate_ssp_is_our_jacobi_master_with_fmpys_start(ssp, parameter_set, slaves):
    stop, h = 10.0, 1e-3
    r = run_ssp(ssp, parameter_set, stop, h)
    assert len(r) == 10001  # fmpy's summed time: one step past 10 s
    res = run_master(slaves, FmpyStart, "jacobi", stop, h)
    d = differences(res, r)
    print(f"\nsimulate_ssp vs our Jacobi master with fmpy's start (10 s, h=1e-3): {d}")
    for name in MEASUREMENTS:
        assert d[name] < TOL_STATE, (name, d)
    for name in ("U1", "U2"):
        assert d[name] < TOL_U, (name, d)


def test_the_fmi3_ssps_fmus_run_the_fmi2_ssps_loop_bit_for_bit(ssp, parameter_set, slaves, slaves_fmi3):
    """What simulate_ssp cannot run: the FMI 3.0 archive's FMUs (FMU3Slave) under our Jacobi
    master with fmpy's start give the FMI 2.0 archive's FMUs' run bit for bit (the same model
    code), and so simulate_ssp's run of the FMI 2.0 archive to the rounding of the test above."""
    stop, h = 2.0, 1e-3
    assert all(s.fmi3 for s in slaves_fmi3) and not any(s.fmi3 for s in slaves)
    fmi2 = run_master(slaves, FmpyStart, "jacobi", stop, h)
    fmi3 = run_master(slaves_fmi3, FmpyStart, "jacobi", stop, h)
    assert fmi3.n_done == fmi2.n_done == round(stop / h)
    for name in MEASUREMENTS + ("U1", "U2"):
        assert np.array_equal(fmi3[name][:fmi3.n_done + 1], fmi2[name][:fmi2.n_done + 1]), name
    d = differences(fmi3, run_ssp(ssp, parameter_set, stop, h))
    print(f"\nFMI 3.0 archive's FMUs under our Jacobi master vs simulate_ssp of the FMI 2.0 archive: {d}")
    for name in MEASUREMENTS:
        assert d[name] < TOL_STATE, (name, d)
    for name in ("U1", "U2"):
        assert d[name] < TOL_U, (name, d)


def test_simulate_ssp_of_the_fmi3_ssp_equals_the_fmi2_ssps(ssp, ssp_fmi3, parameter_set):
    """Skipped while fmpy's simulate_ssp cannot run FMI 3.0 components (module docstring): it
    fails looking for the FMI 2.0 binary folder. Where it can, the two archives must give the
    same run bit for bit."""
    stop, h = 1.0, 1e-3
    try:
        r3 = run_ssp(ssp_fmi3, parameter_set, stop, h)
    except Exception as e:  # noqa: BLE001 - fmpy raises a bare Exception
        if os.path.join("binaries", "linux64") in str(e):
            pytest.skip(f"fmpy's simulate_ssp runs FMI 3.0 components as FMI 2.0 ones and fails: {e}")
        raise
    r2 = run_ssp(ssp, parameter_set, stop, h)
    assert r3.dtype == r2.dtype and len(r3) == len(r2)
    for name in r2.dtype.names:
        assert np.array_equal(r3[name], r2[name]), name


def test_gauss_seidel_differs_from_simulate_ssp_by_a_one_step_delay(ssp, parameter_set, slaves):
    stop = 2.0
    gaps = {}
    for h in (1e-3, 5e-4):
        r = run_ssp(ssp, parameter_set, stop, h)
        gs = differences(run_master(slaves, FmpyStart, "gauss-seidel", stop, h), r, MEASUREMENTS)
        jac = differences(run_master(slaves, FmpyStart, "jacobi", stop, h), r, MEASUREMENTS)
        gaps[h] = gs
        print(f"\nh={h:g}: Gauss-Seidel vs simulate_ssp {gs}; Jacobi {jac}")
        for name in MEASUREMENTS:
            assert gs[name] > 1e6 * max(jac[name], 1e-18), (name, gs, jac)
    # a one-step delay is an O(h) perturbation: halving h halves the gap
    for name in MEASUREMENTS:
        ratio = gaps[1e-3][name] / gaps[5e-4][name]
        assert 1.6 < ratio < 2.5, (name, ratio, gaps)


def test_our_master_with_its_own_start_converges_to_simulate_ssp(ssp, parameter_set, slaves):
    """Our master's real start (exchange in Initialization Mode) against fmpy's zero start:
    a transient at the start that the closed loop forgets."""
    stop, h = 10.0, 1e-3
    r = run_ssp(ssp, parameter_set, stop, h)
    res = run_master(slaves, ClosedLoop, "jacobi", stop, h)
    whole = differences(res, r, MEASUREMENTS)
    tail = differences(res, r, MEASUREMENTS, skip=5000)
    print(f"\nour Jacobi master (own start) vs simulate_ssp: whole run {whole}; last 5 s {tail}")
    assert max(whole.values()) > 1e-3  # the start differs: not hidden
    # measured over the last 5 s: 3e-8 rad in the angles, 1.2e-5 rad/s in the rates (the
    # sliding mode's chattering keeps a little of the phase difference)
    for name in ("theta1", "theta2"):
        assert tail[name] < 1e-6, (name, tail)
    for name in ("dtheta1", "dtheta2"):
        assert tail[name] < 1e-4, (name, tail)


def test_system_inputs_carry_a_disturbance(ssp, parameter_set):
    """The SSP's system input d1 reaches the plant: a disturbance changes the run."""
    stop, h = 1.0, 1e-3
    calm = run_ssp(ssp, parameter_set, stop, h)
    pushed = run_ssp(ssp, parameter_set, stop, h, input={"d1": lambda t: 5.0 * np.sin(6.0 * t)})
    assert np.max(np.abs(pushed["plant.d1"] - 5.0 * np.sin(6.0 * pushed["time"]))) < 1e-12
    assert np.max(np.abs(pushed["plant.theta1"] - calm["plant.theta1"])) > 1e-6
    assert np.max(np.abs(pushed["plant.theta2"] - calm["plant.theta2"])) < np.max(
        np.abs(pushed["plant.theta1"] - calm["plant.theta1"]))


def test_sweep_disturbances_match_simulate_ssp_with_system_inputs(ssp, parameter_set, slaves):
    """tcipc.studies.sweep's disturbed master against fmpy driving the SSP's system inputs d1, d2
    with the same sines. fmpy evaluates a system input at t_n but hands it on to the plant with
    the connections after the step, so the plant's step from t_n holds d(t_{n-1}) (0 first):
    the table given to our master is shifted by that step."""

    class Disturbed(FmpyStart, sweep.DisturbedLoop):
        pass

    stop, h = 2.0, 1e-3
    sample = {"A1": 3.0, "w1": 4.0, "p1": 0.5, "A2": 2.0, "w2": 1.5, "p2": 0.0}
    r = run_ssp(ssp, parameter_set, stop, h, input={
        "d1": lambda t: 3.0 * np.sin(4.0 * t + 0.5), "d2": lambda t: 2.0 * np.sin(1.5 * t)})
    plant, ctrl = slaves
    for s in (plant, ctrl):
        if s.used:
            s.reset()
        s.used = False
    sc = Scenario(order="jacobi", stop=stop, step=h)
    table = np.zeros((sc.n_steps() + 1, 2))
    table[1:] = sweep.disturbance_table(sample, sweep.grid(sc))[:-1]
    loop = Disturbed(plant, ctrl, sc, table)
    loop.initialize()
    loop.advance()
    loop.finish()
    d = differences(loop.result(), r)
    print(f"\nsweep's disturbed Jacobi master vs simulate_ssp with inputs d1, d2: {d}")
    for name in MEASUREMENTS:
        assert d[name] < TOL_STATE, (name, d)
    for name in ("U1", "U2"):
        assert d[name] < TOL_U, (name, d)


# --------------------------------------------------------------------------------------------
# Windows binaries (packaging; tools/packager/src/platform.rs)
# --------------------------------------------------------------------------------------------

def _win64_available() -> bool:
    import shutil

    if shutil.which("x86_64-w64-mingw32-gcc") is None or shutil.which("rustup") is None:
        return False
    out = subprocess.run(["rustup", "target", "list", "--installed"], capture_output=True, text=True)
    return "x86_64-pc-windows-gnu" in out.stdout.split()


def _packager() -> Path:
    return Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "fmu-packager"


@pytest.mark.parametrize("model_id", ["TcipcPlant", "FtsmcController"])
def test_fmus_carry_win64_dlls_with_every_fmi_function(model_id, tmp_path):
    if not _win64_available():
        pytest.skip("no x86_64-pc-windows-gnu target or mingw-w64 here: linux64 only")
    from fmpy import read_model_description

    fmu = DIST / f"{model_id}.fmu"
    with zipfile.ZipFile(fmu) as z:
        dll = tmp_path / f"{model_id}.dll"
        dll.write_bytes(z.read(f"binaries/win64/{model_id}.dll"))
    out = subprocess.run([str(_packager()), "exports", str(dll)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    exported = [n for n in lines if n.startswith("fmi2")]
    # the 34 functions of co-simulation and the 10 of Model Exchange alone (every FMU exports
    # both; an instantiation for an interface the model description does not declare is refused)
    assert len(exported) == 44 and "fmi2DoStep" in exported and "fmi2GetDerivatives" in exported
    imports = lines[-1].removeprefix("imports: ").split()
    # the packager's PE reader against binutils' (mingw-w64's objdump)
    objdump = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], capture_output=True, text=True)
    if objdump.returncode == 0:
        names = [l.split("DLL Name:")[1].strip() for l in objdump.stdout.splitlines() if "DLL Name:" in l]
        assert names == imports
        table = objdump.stdout.split("[Ordinal/Name Pointer] Table")[1]
        assert sorted(w for w in table.split() if w.startswith("fmi2")) == exported
    lowered = {i.lower() for i in imports}
    assert not any(i.startswith(("libgcc", "libwinpthread", "libstdc++")) for i in lowered), imports
    assert read_model_description(str(fmu)).coSimulation.modelIdentifier == model_id


def test_packaging_without_the_cross_toolchains_builds_linux_x86_64_only(tmp_path):
    """FMU_CROSS=0 takes the path of a machine without any cross toolchain: it says so, and the
    FMUs carry Linux x86_64 only (reusing the release build: cargo only checks it is up to
    date)."""
    env = dict(os.environ, FMU_CROSS="0")
    out = subprocess.run([str(ROOT / "scripts" / "package"), "--out", str(tmp_path)],
                         capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert "Linux x86_64 binaries only" in out.stderr
    for fmi_dir, linux in (("", "linux64"), ("fmi3", "x86_64-linux")):
        for model_id in ("TcipcPlant", "FtsmcController"):
            with zipfile.ZipFile(tmp_path / fmi_dir / f"{model_id}.fmu") as z:
                binaries = [n for n in z.namelist() if n.startswith("binaries/")]
            assert binaries == [f"binaries/{linux}/{model_id}.so"], binaries
        assert (tmp_path / fmi_dir / "TcipcClosedLoop.ssp").is_file()


def test_packaging_names_each_missing_toolchain_and_packs_the_others(tmp_path):
    """Without i686-w64-mingw32-gcc (a PATH without it), scripts/package says that the
    i686-pc-windows-gnu binaries need it and packs every other platform it has."""
    import shutil

    if not _win64_available() or shutil.which("i686-w64-mingw32-gcc") is None:
        pytest.skip("needs the win64 and win32 toolchains to take one away")
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    # a PATH whose every program is the real one, except the i686 mingw-w64 compiler
    for folder in os.environ["PATH"].split(os.pathsep) + [str(ROOT / ".venv" / "bin")]:
        for program in Path(folder).glob("*") if Path(folder).is_dir() else ():
            link = bin_dir / program.name
            if program.name != "i686-w64-mingw32-gcc" and not link.exists():
                link.symlink_to(program)
    env = dict(os.environ, PATH=str(bin_dir))
    out = subprocess.run([str(ROOT / "scripts" / "package"), "--out", str(tmp_path / "dist")],
                         capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert "no i686-pc-windows-gnu binaries: needs i686-w64-mingw32-gcc" in out.stderr, out.stderr
    with zipfile.ZipFile(tmp_path / "dist" / "TcipcPlant.fmu") as z:
        folders = [n.split("/")[1] for n in z.namelist() if n.startswith("binaries/")]
    assert "win32" not in folders and folders[:2] == ["linux64", "win64"], folders
