"""The controller on a plant FMU built by another tool: ``tests/other_plant.py``, eq. (1) of
the oracle as a PythonFMU slave with other names and no initial-state parameters, run through
``scripts/cosim --map`` and compared with this project's plant; ``--x0`` and the sweep on it
are clear errors."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tcipc.fmi import Slave
from tcipc.sim.master import run_scenario
from tcipc.sim.scenario import PAPER_X0, Scenario

ROOT = Path(__file__).resolve().parents[1]
COSIM = str(ROOT / "scripts" / "cosim")
MAPS = {"theta1": "phi1", "dtheta1": "omega1_", "theta2": "phi2", "dtheta2": "omega2_",
        "U1": "tau1", "U2": "tau2"}
MAP_ARGS = [a for k, v in MAPS.items() for a in ("--map", f"plant.{k}={v}")]
STOP = "2"


@pytest.fixture(scope="module")
def other_plant(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("other-plant")
    exe = shutil.which("pythonfmu", path=str(Path(sys.executable).parent))
    assert exe, f"pythonfmu is not installed next to {sys.executable} (scripts/setup)"
    proc = subprocess.run([exe, "build", "-f", str(ROOT / "tests" / "other_plant.py"), "-d", str(out)],
                          capture_output=True, text=True, timeout=120, cwd=out)
    assert proc.returncode == 0, proc.stderr
    return out / "OtherPlant.fmu"


def _cosim(tmp_path: Path, name: str, *args: str) -> tuple[np.ndarray, dict]:
    csv, js = tmp_path / f"{name}.csv", tmp_path / f"{name}.json"
    proc = subprocess.run([COSIM, "--stop", STOP, "--quiet", "--out", str(csv), "--metrics", str(js), *args],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return np.genfromtxt(csv, delimiter=",", names=True), json.loads(js.read_text())


def test_cosim_runs_the_controller_on_the_other_plant(other_plant, tmp_path):
    """Without --x0 each plant starts from its own initial state (both the paper's). The two
    integrators (RK4 at 1e-4 s against Dormand-Prince at rtol 1e-10) agree far below the CSV's
    12 digits: measured 1e-12 rad, 1e-11 rad/s, 2e-8 N m of 189 N m. The tolerances are those
    of tests/test_cosim.py's independent closed loop (1e-9, relative for the controller's
    outputs); the settling time may differ by one step."""
    other, m_other = _cosim(tmp_path, "other", "--plant", str(other_plant), *MAP_ARGS)
    own, m_own = _cosim(tmp_path, "own")
    assert m_other["ok"] and m_own["ok"]
    assert [other[n][0] for n in MAPS if not n.startswith("U")] == list(PAPER_X0)
    assert m_own["settle_1e-3"] == pytest.approx(0.881, abs=1e-3)  # README, the paper scenario
    assert abs(m_other["settle_1e-3"] - m_own["settle_1e-3"]) <= 1e-3
    assert np.array_equal(other["time"], own["time"])
    for name in ("theta1", "dtheta1", "theta2", "dtheta2"):
        assert np.max(np.abs(other[name] - own[name])) < 1e-9, name
    for name in ("U1", "U2", "S1", "S2", "e1", "e2", "de1", "de2"):
        scale = max(1.0, float(np.max(np.abs(own[name]))))
        assert np.max(np.abs(other[name] - own[name])) < 1e-9 * scale, name


def test_x0_on_a_plant_without_initial_state_parameters_is_a_clear_error(other_plant):
    proc = subprocess.run([COSIM, "--plant", str(other_plant), *MAP_ARGS, "--stop", "0.01", "--quiet",
                           "--x0", "0.1", "0", "0.1", "0"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    err = proc.stderr
    assert "no initial-state parameter theta1_0, dtheta1_0, theta2_0, dtheta2_0" in err, err
    assert "--map plant.theta1_0=NAME" in err and "no --x0" in err, err
    assert "phi1" in err  # what the FMU has


def test_sweep_refuses_a_plant_without_its_parameters(other_plant, tmp_path):
    """The sweep sets the initial state, m, M, l, k and d1, d2 by name: it says so before it
    starts a cluster."""
    proc = subprocess.run([str(ROOT / "scripts" / "sweep"), "--plant", str(other_plant), "--samples", "1",
                           "--out", str(tmp_path / "sweep.csv"), "--quiet"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert "the FMU has no theta1_0, dtheta1_0, theta2_0, dtheta2_0, m, M, l, k, d1, d2" in proc.stderr
    assert not (tmp_path / "sweep.csv").exists()


def test_no_x0_keeps_the_paper_scenario_on_this_plant(plant_fmu, controller_fmu):
    """x0 = None (scripts/cosim without --x0) gives this plant's start values, the paper's
    x0: the same numbers, bit for bit, as setting them."""
    with Slave(plant_fmu, "plant") as plant, Slave(controller_fmu, "controller") as ctrl:
        set_x0 = run_scenario(plant, ctrl, Scenario(stop=2.0, x0=PAPER_X0)).data.copy()
        own_x0 = run_scenario(plant, ctrl, Scenario(stop=2.0, x0=None)).data
    assert np.all(np.isfinite(set_x0))
    assert np.array_equal(own_x0, set_x0)
