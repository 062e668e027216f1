"""The wheel of ``scripts/wheel`` as a user installs it: in a fresh virtual environment, outside
the checkout, with no cargo on the PATH, ``pip install dist/<wheel>`` (its dependencies at the
pins of requirements.txt), then ``tcipc-experiment --results DIR`` runs the paper's experiment
on the four FMUs inside the package, on the native engine the wheel brings."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def the_wheel() -> Path:
    wheels = sorted((ROOT / "dist").glob("tcipc-*.whl"))
    assert len(wheels) == 1, f"expected one wheel in dist/ (scripts/wheel) but found {wheels}"
    return wheels[0]


def test_the_wheel_holds_the_extension_and_the_four_fmus():
    names = set(zipfile.ZipFile(the_wheel()).namelist())
    assert any(n.startswith("tcipc/_native.") and n.endswith((".so", ".pyd")) for n in names), names
    # the package by role, typed (PEP 561)
    assert {"tcipc/py.typed", "tcipc/cli/cosim.py", "tcipc/studies/compare/run.py", "tcipc/fmi/slave.py"} <= names
    for fmu in ("TcipcPlant.fmu", "FtsmcController.fmu"):
        assert f"tcipc/fmus/{fmu}" in names and f"tcipc/fmus/fmi3/{fmu}" in names
        assert zipfile.ZipFile(the_wheel()).read(f"tcipc/fmus/{fmu}") == (ROOT / "dist" / fmu).read_bytes()


def test_the_installed_wheel_runs_the_experiment_without_cargo(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=300)
    bin_dir = venv / "bin"
    path = os.pathsep.join([str(bin_dir), "/usr/bin", "/bin"])
    assert shutil.which("cargo", path=path) is None and shutil.which("rustc", path=path) is None
    env = {"PATH": path, "HOME": os.environ.get("HOME", str(tmp_path)), "PYTHONSAFEPATH": "1",
           "MPLBACKEND": "Agg"}
    subprocess.run([str(bin_dir / "python"), "-m", "pip", "install", "--disable-pip-version-check", "-q",
                    "--constraint", str(ROOT / "requirements.txt"), str(the_wheel())],
                   check=True, cwd=tmp_path, env=env, timeout=900)
    where = subprocess.run([str(bin_dir / "python"), "-c", "import tcipc, tcipc._native; print(tcipc.__file__)"],
                           check=True, cwd=tmp_path, env=env, capture_output=True, text=True).stdout
    assert Path(where.strip()).is_relative_to(venv), where
    results = tmp_path / "results"
    run = subprocess.run([str(bin_dir / "tcipc-experiment"), "--results", str(results)],
                         cwd=tmp_path, env=env, capture_output=True, text=True, timeout=1200)
    assert run.returncode == 0, run.stdout + run.stderr
    metrics = json.loads((results / "metrics.json").read_text())
    paper = metrics["paper_scenario"]
    assert paper and all(m["ok"] for m in paper.values()), paper
    assert (results / "REPORT.md").is_file() and (results / "comparison.csv").is_file()
    assert not (tmp_path / "docs").exists()  # outside a checkout nothing is copied into docs/
    # the packaged FMI 3.0 FMUs run too
    dist = Path(subprocess.run([str(bin_dir / "python"), "-c", "from tcipc.paths import DIST; print(DIST)"],
                               check=True, cwd=tmp_path, env=env, capture_output=True, text=True).stdout.strip())
    assert dist.is_relative_to(venv), dist
    fmi3 = subprocess.run([str(bin_dir / "tcipc-cosim"), "--plant", str(dist / "fmi3" / "TcipcPlant.fmu"),
                           "--controller", str(dist / "fmi3" / "FtsmcController.fmu"), "--stop", "1"],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert fmi3.returncode == 0 and "ok" in fmi3.stdout, fmi3.stdout + fmi3.stderr
