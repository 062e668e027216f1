"""Default places of the FMUs, results and docs: the source checkout the package runs from
(an editable install, ``scripts/setup``: its dist/, results/ and docs/), else the FMUs inside
the installed package (the wheel of ``scripts/wheel``) and results/ in the current directory,
with no docs/ to copy plots into."""

from __future__ import annotations

from pathlib import Path


def _checkout() -> Path | None:
    root = Path(__file__).resolve().parents[2]
    return root if (root / "pyproject.toml").is_file() and (root / "src" / "tcipc").is_dir() else None


CHECKOUT = _checkout()
ROOT = CHECKOUT or Path()
#: The FMI 2.0 FMUs (their FMI 3.0 twins in ``fmi3/`` beside them).
DIST = ROOT / "dist" if CHECKOUT is not None else Path(__file__).resolve().parent / "fmus"
DEFAULT_PLANT = DIST / "TcipcPlant.fmu"
DEFAULT_CONTROLLER = DIST / "FtsmcController.fmu"
RESULTS = ROOT / "results"
#: Where the plots are copied for the README, in a checkout only.
DOCS: Path | None = ROOT / "docs" if CHECKOUT is not None else None
