"""Shared fixtures of the fmpy-driven tests: the packaged FMUs in dist/ (scripts/package)."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DIST = ROOT / "dist"


def _fmu(name: str) -> Path:
    path = DIST / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run scripts/package first")
    return path


@pytest.fixture(scope="session")
def plant_fmu() -> Path:
    return _fmu("TcipcPlant")


@pytest.fixture(scope="session")
def controller_fmu() -> Path:
    return _fmu("FtsmcController")
