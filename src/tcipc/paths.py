"""Default places of the FMUs, results and docs: the source checkout the package runs from
(an editable install, ``scripts/setup``), else the current directory."""

from __future__ import annotations

from pathlib import Path


def _checkout() -> Path | None:
    root = Path(__file__).resolve().parents[2]
    return root if (root / "pyproject.toml").is_file() and (root / "src" / "tcipc").is_dir() else None


ROOT = _checkout() or Path()
DIST = ROOT / "dist"
DEFAULT_PLANT = DIST / "TcipcPlant.fmu"
DEFAULT_CONTROLLER = DIST / "FtsmcController.fmu"
RESULTS = ROOT / "results"
DOCS = ROOT / "docs"
