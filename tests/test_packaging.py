"""The packaged FMUs (scripts/package): fmpy validates and simulates them, their contents are
as expected, the committed model descriptions follow the FMI 2.0 schema and are the ones
packaged, and packaging again gives byte-identical archives."""

import subprocess
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from conftest import DIST, ROOT
from fmpy.validation import validate_fmu
from lxml import etree

SCHEMA = Path(fmpy.__file__).parent / "schema" / "fmi2" / "fmi2ModelDescription.xsd"
MODELS = {"TcipcPlant": "plant", "FtsmcController": "controller"}


def _packaged(request, model_id: str) -> Path:
    """dist/<model_id>.fmu through conftest's fixtures (which say how to build it)."""
    return request.getfixturevalue(f"{MODELS[model_id]}_fmu")


@pytest.fixture(params=sorted(MODELS))
def fmu(request) -> Path:
    return _packaged(request, request.param)


def test_validate_fmu_finds_no_problem(fmu):
    assert validate_fmu(str(fmu)) == []


# Open loop the plant's pendulums fall: the plant ends its default experiment with a discard at
# the divergence bound (plant/README.md) and fmi2Terminated, and fmpy stops at the last
# successful time.
@pytest.mark.parametrize("model_id", ["TcipcPlant", "FtsmcController"])
def test_simulates_its_default_experiment(request, model_id):
    fmu = _packaged(request, model_id)
    md = fmpy.read_model_description(str(fmu))
    start = float(md.defaultExperiment.startTime)
    stop = float(md.defaultExperiment.stopTime)
    result = fmpy.simulate_fmu(str(fmu), fmi_type="CoSimulation")
    assert result["time"][0] == pytest.approx(start)
    if model_id == "TcipcPlant":
        assert start < result["time"][-1] < stop
    else:
        assert result["time"][-1] == pytest.approx(stop)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert outputs
    for name in outputs:
        assert np.all(np.isfinite(result[name])), name


def test_contents(fmu):
    model_id = fmu.stem
    expected = [
        "modelDescription.xml",
        f"binaries/linux64/{model_id}.so",
        "documentation/index.html",
    ]
    if (ROOT / MODELS[model_id] / "README.md").is_file():
        expected.append("documentation/README.md")
    with zipfile.ZipFile(fmu) as z:
        # the cross-built binaries where their toolchains are installed (tests/test_platforms.py),
        # after the Linux one, in this order
        cross = [f"binaries/win64/{model_id}.dll", f"binaries/win32/{model_id}.dll",
                 f"binaries/darwin64/{model_id}.dylib"]
        expected[2:2] = [b for b in cross if b in z.namelist()]
        assert z.namelist() == expected
        for info in z.infolist():
            assert info.date_time == (1980, 1, 1, 0, 0, 0), info.filename
            assert info.compress_type == zipfile.ZIP_DEFLATED, info.filename
        packaged = z.read("modelDescription.xml")
        html = z.read("documentation/index.html").decode()
    committed = (ROOT / "modelDescription" / f"{model_id}.xml").read_bytes()
    assert packaged == committed, "run `cargo run -p fmu-packager -- write`, then scripts/package"
    md = fmpy.read_model_description(str(fmu))
    assert md.guid in html
    for v in md.modelVariables:
        assert f'<tr id="{v.name}">' in html, v.name


@pytest.mark.parametrize("model_id", sorted(MODELS))
def test_committed_model_description_follows_the_fmi2_schema(model_id):
    schema = etree.XMLSchema(etree.parse(str(SCHEMA)))
    doc = etree.parse(str(ROOT / "modelDescription" / f"{model_id}.xml"))
    assert schema.validate(doc), str(schema.error_log)


def test_packaging_twice_gives_byte_identical_archives(tmp_path):
    # Reuses the release build of scripts/package: cargo only checks it is up to date.
    for out in ("a", "b"):
        subprocess.run(
            [str(ROOT / "scripts" / "package"), "--out", str(tmp_path / out)],
            check=True,
            capture_output=True,
        )
    for model_id in MODELS:
        a = (tmp_path / "a" / f"{model_id}.fmu").read_bytes()
        b = (tmp_path / "b" / f"{model_id}.fmu").read_bytes()
        assert a == b, model_id
        dist = DIST / f"{model_id}.fmu"
        if dist.is_file():
            assert dist.read_bytes() == a, f"{dist} is stale: run scripts/package"
