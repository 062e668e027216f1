"""Shared fixtures of the fmpy-driven tests: the packaged FMUs and SSPs in dist/ and dist/fmi3/
(scripts/package; $TCIPC_DIST names another folder), and slaves of the two FMUs."""

import os
from pathlib import Path

import pytest

from tcipc.fmi import Slave

ROOT = Path(__file__).resolve().parents[1]
DIST = Path(os.environ.get("TCIPC_DIST", ROOT / "dist"))


def _packaged(name: str) -> Path:
    path = DIST / name
    if not path.is_file():
        pytest.fail(f"{path} is missing: run scripts/package first")
    return path


@pytest.fixture(scope="session")
def plant_fmu() -> Path:
    return _packaged("TcipcPlant.fmu")


@pytest.fixture(scope="session")
def controller_fmu() -> Path:
    return _packaged("FtsmcController.fmu")


@pytest.fixture(scope="session")
def ssp() -> Path:
    return _packaged("TcipcClosedLoop.ssp")


@pytest.fixture(scope="session")
def ssp_fmi3() -> Path:
    """The same system over the FMI 3.0 FMUs, beside them in dist/fmi3/."""
    return _packaged("fmi3/TcipcClosedLoop.ssp")


@pytest.fixture(scope="module")
def slaves(plant_fmu, controller_fmu):
    """A plant and a controller slave, shared by the tests of a module."""
    plant = Slave(plant_fmu, "plant")
    ctrl = Slave(controller_fmu, "controller")
    yield plant, ctrl
    plant.close()
    ctrl.close()
