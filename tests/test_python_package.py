"""The package tcipc as installed: its console commands run, requirements.txt pins every
dependency pyproject.toml declares, and no script or test edits the import path."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import tomllib

ROOT = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())


def _name(requirement: str) -> str:
    return re.split(r"[<>=!~\[; ]", requirement, maxsplit=1)[0].lower()


def test_requirements_pin_every_dependency():
    pins = {}
    for line in (ROOT / "requirements.txt").read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            name, sep, version = line.partition("==")
            assert sep and version, f"requirements.txt: {line!r} is not pinned"
            pins[name.lower()] = version
    wanted = PROJECT["project"]["dependencies"] + PROJECT["project"]["optional-dependencies"]["test"] \
        + PROJECT["build-system"]["requires"]
    assert sorted({_name(r) for r in wanted} - set(pins)) == []


@pytest.mark.parametrize("command", sorted(PROJECT["project"]["scripts"]))
def test_console_command_runs(command):
    exe = shutil.which(command, path=str(Path(sys.executable).parent))
    assert exe, f"{command} is not installed next to {sys.executable} (scripts/setup)"
    out = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and "usage:" in out.stdout, out.stderr


def test_no_import_path_edits():
    edit = re.compile(r"sys\.path\.(insert|append|extend)|sys\.path\s*[+]?=")
    files = [*ROOT.glob("scripts/*"), *ROOT.glob("tests/*.py"), *ROOT.glob("src/tcipc/**/*.py")]
    assert files
    offenders = [str(f.relative_to(ROOT)) for f in files
                 if f.is_file() and edit.search(f.read_text(errors="replace"))]
    assert offenders == []


def test_every_module_is_short_and_the_package_typed():
    modules = sorted((ROOT / "src" / "tcipc").rglob("*.py"))
    assert len(modules) > 40
    long = {str(m.relative_to(ROOT)): n for m in modules if (n := len(m.read_text().splitlines())) > 400}
    assert long == {}
    assert (ROOT / "src" / "tcipc" / "py.typed").is_file()
