"""The FMI 3.0 FMUs (dist/fmi3/, scripts/package): fmpy validates and simulates both, and the
closed loop through fmpy's FMU3Slave equals the FMI 2.0 one bit for bit, as do the mixed
loops (an FMI 3.0 controller on an FMI 2.0 plant, and the reverse); tcipc's messages about
FMI 3.0 FMUs name FMI 3.0's functions and statuses."""

import numpy as np
import pytest
from conftest import DIST
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

FMI3 = {"plant": DIST / "fmi3" / "TcipcPlant.fmu", "controller": DIST / "fmi3" / "FtsmcController.fmu"}
FMI2 = {"plant": DIST / "TcipcPlant.fmu", "controller": DIST / "FtsmcController.fmu"}


@pytest.mark.parametrize("which", ["plant", "controller"])
def test_fmpy_validates_and_simulates_fmi3(which):
    path = FMI3[which]
    assert validate_fmu(str(path)) == []
    md = read_model_description(path)
    assert md.fmiVersion == "3.0" and md.coSimulation is not None
    # The plant offers Model Exchange beside Co-Simulation (tests/test_model_exchange.py).
    assert (md.modelExchange is not None) == (which == "plant")
    result = simulate_fmu(path, stop_time=0.2)
    assert len(result) > 1 and np.all(np.isfinite(result[result.dtype.names[1]]))


def _slave(path, version):
    md = read_model_description(path)
    cls = FMU3Slave if version == 3 else FMU2Slave
    s = cls(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier)
    s.instantiate()
    if version == 2:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
    else:
        s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    get, put = (s.getReal, s.setReal) if version == 2 else (s.getFloat64, s.setFloat64)
    return s, vr, get, put


def _loop(plant_version, controller_version, steps=1000, h=1e-4):
    paths = {2: FMI2, 3: FMI3}
    p, pvr, pget, pset = _slave(paths[plant_version]["plant"], plant_version)
    c, cvr, cget, cset = _slave(paths[controller_version]["controller"], controller_version)
    measured = ["theta1", "dtheta1", "theta2", "dtheta2"]
    rows = []
    for k in range(steps):
        t = k * h
        y = pget([pvr[n] for n in measured])
        cset([cvr[n] for n in measured], y)
        c.doStep(t, h)
        u = cget([cvr["U1"], cvr["U2"]])
        pset([pvr["U1"], pvr["U2"]], u)
        p.doStep(t, h)
        rows.append(list(y) + list(u))
    for s in (p, c):
        s.terminate()
        s.freeInstance()
    return np.array(rows)


def test_fmi3_closed_loop_equals_fmi2_bit_for_bit():
    reference = _loop(2, 2)
    assert np.any(reference != 0.0)
    for versions in [(3, 3), (2, 3), (3, 2)]:
        assert np.array_equal(_loop(*versions), reference), versions


def test_paper_scenario_through_the_master_is_the_same_in_every_version_mix():
    """The paper's scenario (tcipc.sim.master, both laws, 10 s at h = 1e-3) with FMI 3.0 FMUs
    (FMU3Slave) and in both mixes equals the FMI 2.0 run bit for bit."""
    from tcipc.fmi import Slave
    from tcipc.sim.master import run_scenario
    from tcipc.sim.scenario import Scenario

    for law in ("FTSMC", "CSMC"):
        scenario = Scenario(stop=10.0, step=1e-3, law=law, beta="consistent")
        runs = {}
        for versions in [(2, 2), (3, 3), (2, 3), (3, 2)]:
            paths = [{2: FMI2, 3: FMI3}[v] for v in versions]
            plant = Slave(paths[0]["plant"], "plant")
            ctrl = Slave(paths[1]["controller"], "controller")
            try:
                res = run_scenario(plant, ctrl, scenario)
            finally:
                plant.close()
                ctrl.close()
            assert res.ok, (versions, res.message)
            runs[versions] = res
        reference = runs[2, 2]
        assert reference.n_done == 10_000 and np.all(np.isfinite(reference.data))
        for versions, res in runs.items():
            assert res.columns == reference.columns, versions
            assert np.array_equal(res.data, reference.data), (law, versions)
            assert res.parameters == reference.parameters, (law, versions)



def test_messages_about_fmi3_fmus_name_fmi3_functions_and_statuses():
    """A refused parameter and a diverging plant (the scenario of tests/test_cosim.py) through
    tcipc's wrappers of the FMI 3.0 FMUs: fmi3 names throughout, no FMI 2.0 name."""
    from tcipc.fmi import FMIError, Slave
    from tcipc.sim.master import run_scenario
    from tcipc.sim.scenario import Scenario

    plant, ctrl = Slave(FMI3["plant"], "plant"), Slave(FMI3["controller"], "controller")
    try:
        with pytest.raises(FMIError) as refused:
            ctrl.set_real(["alpha11"], [2.0])
        assert str(refused.value).startswith("controller: fmi3SetFloat64 returned fmi3Error")
        assert "fmi2" not in str(refused.value)
        ctrl.reset()
        sc = Scenario(stop=10.0, step=1e-2, law="CSMC", x0=(3.0, 50.0, -3.0, -50.0),
                      controller_params={"U_max": 1.0})
        res = run_scenario(plant, ctrl, sc)
        assert not res.ok
        assert res.message.startswith("plant: fmi3DoStep at t=")
        assert "returned fmi3Discard" in res.message and "fmi2" not in res.message
    finally:
        plant.close()
        ctrl.close()
