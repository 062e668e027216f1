"""Shared fixtures of the fmpy-driven tests: the packaged FMUs and SSPs in dist/ and dist/fmi3/
(scripts/package; $TCIPC_DIST names another folder), and slaves of the two FMUs."""

import os
from pathlib import Path
from typing import Any

import pytest

from tcipc.fmi import Slave

ROOT = Path(__file__).resolve().parents[1]
DIST = Path(os.environ.get("TCIPC_DIST", ROOT / "dist"))


def _packaged(name: str) -> Any:
    """A session fixture: the path of `name` in dist/, which scripts/package writes."""

    def packaged() -> Path:
        path = DIST / name
        if not path.is_file():
            pytest.fail(f"{path} is missing: run scripts/package first")
        return path

    return pytest.fixture(scope="session")(packaged)


plant_fmu = _packaged("TcipcPlant.fmu")
controller_fmu = _packaged("FtsmcController.fmu")
ssp = _packaged("TcipcClosedLoop.ssp")
# The same system over the FMI 3.0 FMUs, beside them in dist/fmi3/.
ssp_fmi3 = _packaged("fmi3/TcipcClosedLoop.ssp")


@pytest.fixture(scope="module")
def slaves(plant_fmu, controller_fmu):
    """A plant and a controller slave, shared by the tests of a module."""
    plant = Slave(plant_fmu, "plant")
    ctrl = Slave(controller_fmu, "controller")
    yield plant, ctrl
    plant.close()
    ctrl.close()
