"""The crates and what may depend on what (docs/architecture.md), checked on the workspace.

Every crate has one role; a crate that has none fails the test, so that a new crate is placed
deliberately. The rules:

- the layer (``fmu`` and its attribute macro ``fmu-macros``) and the dynamics crate depend on no
  other crate of the workspace;
- the test host depends on the layer only;
- a model depends on the layer and the dynamics crate only (never on another model, the host or
  a tool), and uses of the layer only its model interface (what ``fmu/src/lib.rs`` re-exports
  at its root, and the ``variables!`` macro);
- an FMU crate depends on the layer and its one model;
- ``unsafe`` is forbidden in every crate but the layer, the test host and the FMU crates (whose
  only code is ``fmu::export_fmu!``): each of their crate roots carries
  ``#![forbid(unsafe_code)]`` (or its manifest forbids it for every target in ``[lints.rust]``).
"""

import json
import re
import subprocess
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: The layer and its one attribute macro (the exports, from the functions' signatures).
LAYER = {"fmu", "fmu-macros"}
HOST = {"fmu-host"}
DYNAMICS = {"tcipc-dynamics"}
MODELS = {"tcipc-plant", "ftsmc-controller"}
#: Each FMU crate and the one model it exports.
FMUS = {"tcipc-plant-fmu": "tcipc-plant", "ftsmc-controller-fmu": "ftsmc-controller"}
TOOLS = {"fmu-packager", "bench", "null-fmu", "reliability"}
#: The native master (on rust-fmi) and its Python extension module.
ENGINE = {"tcipc-engine", "tcipc-native"}


@pytest.fixture(scope="module")
def packages() -> dict:
    out = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps", "--offline"],
        cwd=ROOT, check=True, capture_output=True, text=True,
    ).stdout
    return {p["name"]: p for p in json.loads(out)["packages"]}


def workspace_deps(package: dict, names, kinds=(None, "build")) -> set:
    """The workspace crates among ``package``'s dependencies of the given kinds (None: normal)."""
    return {d["name"] for d in package["dependencies"] if d["kind"] in kinds and d["name"] in names}


def test_every_crate_has_a_role(packages):
    roles = LAYER | HOST | DYNAMICS | MODELS | set(FMUS) | TOOLS | ENGINE
    assert set(packages) - roles == set(), "a crate without a role: add it to this test"


def test_the_native_master_imports_fmus_through_rust_fmi_only(packages):
    """No workspace crate below it: it loads FMUs as any third-party master does."""
    assert workspace_deps(packages["tcipc-engine"], packages) == set()
    assert {d["name"] for d in packages["tcipc-engine"]["dependencies"]} >= {"fmi"}
    assert workspace_deps(packages["tcipc-native"], packages) == {"tcipc-engine"}


def test_the_layer_and_the_dynamics_depend_on_no_crate_of_the_workspace(packages):
    for name in LAYER | DYNAMICS:
        if name in packages:
            assert workspace_deps(packages[name], packages) <= LAYER - {name}, name


def test_the_host_depends_on_the_layer_only(packages):
    for name in HOST & set(packages):
        assert workspace_deps(packages[name], packages) <= LAYER


def test_a_model_depends_on_the_layer_and_the_dynamics_only(packages):
    for name in MODELS:
        deps = workspace_deps(packages[name], packages, kinds=(None, "build", "dev"))
        assert deps <= LAYER | DYNAMICS, f"{name} depends on {deps - LAYER - DYNAMICS}"


def test_an_fmu_crate_exports_one_model(packages):
    for name, model in FMUS.items():
        assert workspace_deps(packages[name], packages) == {"fmu", model}, name
        # a build script may set link arguments (the Mach-O install name); the code is the cdylib
        (target,) = [t for t in packages[name]["targets"] if t["kind"] != ["custom-build"]]
        assert target["crate_types"] == ["cdylib"], name
        code = [line for line in Path(target["src_path"]).read_text().splitlines()
                if line.strip() and not line.lstrip().startswith("//")]
        assert code == [f"fmu::export_fmu!({model.replace('-', '_')}::{code_model(model)});"]


def code_model(model: str) -> str:
    return {"tcipc-plant": "Plant", "ftsmc-controller": "Controller"}[model]


def test_models_are_plain_libraries(packages):
    for name in MODELS | DYNAMICS:
        if name in packages:
            targets = packages[name]["targets"]
            assert not [t for t in targets if "bin" in t["kind"]], name
            (lib,) = [t for t in targets if "lib" in t["kind"]]
            assert lib["crate_types"] == ["lib"], name


def model_interface() -> set:
    """What the layer re-exports at its root for models: ``pub use model::{...}`` and
    ``pub use var::{...}``, and the ``variables!`` macro."""
    lib = (ROOT / "fmu/src/lib.rs").read_text()
    names = {"variables"}
    for module, items in re.findall(r"pub use (model|var)::\{([^}]*)\}", lib):
        names |= {i.strip() for i in items.split(",") if i.strip()}
    for module, item in re.findall(r"pub use (model|var)::(\w+);", lib):
        names.add(item)
    assert {"Model", "Values", "Variable"} <= names
    return names


def layer_uses(source: str) -> set:
    """The names a source file takes from the layer: ``fmu::a::b`` paths (their first segment)
    and the items of ``use fmu::{...}``."""
    used = set()
    for group in re.findall(r"\bfmu::\{([^}]*)\}", source):
        used |= {re.split(r"\W", item.strip())[0] for item in group.split(",") if item.strip()}
    used |= set(re.findall(r"\bfmu::(\w+)", source))
    return used


def test_models_use_only_the_model_interface_of_the_layer(packages):
    allowed = model_interface()
    for name in MODELS:
        src = Path(packages[name]["manifest_path"]).parent / "src"
        for file in sorted(src.rglob("*.rs")):
            extra = layer_uses(file.read_text()) - allowed
            assert not extra, f"{file.relative_to(ROOT)} uses fmu::{sorted(extra)}"


def test_layer_uses_sees_paths_and_groups():
    assert layer_uses("use fmu::{Model, Values as V};\nlet x = fmu::fmi2::fmi2DoStep;") \
        == {"Model", "Values", "fmi2"}


def forbids_unsafe_code_in_every_target(package: dict) -> bool:
    """Whether the manifest's ``[lints.rust]`` forbids ``unsafe_code`` for all its targets."""
    manifest = tomllib.loads(Path(package["manifest_path"]).read_text())
    return manifest.get("lints", {}).get("rust", {}).get("unsafe_code") == "forbid"


def test_unsafe_code_is_forbidden_outside_the_layer_the_host_and_the_fmu_crates(packages):
    for name, package in packages.items():
        if name in LAYER | HOST | set(FMUS) or forbids_unsafe_code_in_every_target(package):
            continue
        for target in package["targets"]:
            text = Path(target["src_path"]).read_text()
            assert "#![forbid(unsafe_code)]" in text, f"{name}: {target['src_path']}"
