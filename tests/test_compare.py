"""tcipc.studies.compare (scripts/compare): the Pareto-front extraction and the fronts at equal torque on
hand-made tables; a tiny grid end to end through the command line, with a row of its
comparison.csv reproduced by scripts/cosim from the row's params."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tcipc.studies.compare import aggregate as compare
from tcipc.studies.compare import design as compare_design
from tcipc.studies.compare import report as compare_report

ROOT = Path(__file__).resolve().parents[1]
COMPARE = str(Path(sys.executable).parent / "tcipc-compare")
COSIM = str(ROOT / "scripts" / "cosim")


def row(peak, worst, name=""):
    return {"setting": name, "peak_abs_U": peak, "settle_1e-3_worst": worst}


def test_pareto_front_keeps_the_settings_no_other_beats_in_both():
    table = [row(10.0, 5.0, "a"), row(20.0, 3.0, "b"), row(15.0, 6.0, "dominated by a"),
             row(30.0, 3.0, "as fast as b, more torque"), row(40.0, 1.0, "c"), row(5.0, None, "never settled"),
             row(None, 0.5, "no peak"), row(50.0, 2.0, "dominated by c"), row(20.0, 4.0, "dominated by b")]
    front = compare.pareto_front(table)
    assert [r["setting"] for r in front] == ["a", "b", "c"]
    assert compare.pareto_front([]) == []
    # the front by median settling
    med = [{"peak_abs_U": 1.0, "settle_1e-3_median": 2.0}, {"peak_abs_U": 2.0, "settle_1e-3_median": 1.0}]
    assert len(compare.pareto_front(med, y="settle_1e-3_median")) == 2
    assert compare.best_within(front, 25.0) == 3.0
    assert compare.best_within(front, 9.0) is None


def test_fronts_at_equal_torque_over_the_common_range():
    fronts = {"FTSMC": [row(10.0, 2.0), row(100.0, 1.0)], "CSMC": [row(20.0, 4.0), row(200.0, 1.5)]}
    eq = compare.equal_torque(fronts, n=5)
    assert (eq["lo"], eq["hi"]) == (20.0, 100.0)
    # FTSMC's 2.0 s against CSMC's 4.0 s at every torque below 100, 1.0 against 4.0 at 100
    assert eq["ftsmc_faster"] == 5 and eq["csmc_faster"] == 0
    assert eq["ratio_min"] == 2.0 and eq["ratio_max"] == 4.0
    assert compare.equal_torque({"FTSMC": [row(1.0, 1.0)], "CSMC": [row(5.0, 1.0)]}) is None  # no overlap
    # on another column: the median fronts
    med = {law: [{**r, "settle_1e-3_median": r["settle_1e-3_worst"] / 2} for r in f] for law, f in fronts.items()}
    assert compare.equal_torque(med, n=5, y="settle_1e-3_median")["diff_max"] == 1.5


def test_settling_statistics_count_a_state_that_never_settles():
    assert compare._settle_stats([1.0, 2.0, 3.0]) == (3, 3.0, 2.0)
    n, worst, med = compare._settle_stats([1.0, None, 3.0])
    assert (n, worst, med) == (2, None, 3.0)  # the unsettled state is later than any
    assert compare._settle_stats([None, None, 1.0])[2] is None


def test_the_report_section_replaces_its_previous_version(tmp_path):
    path = tmp_path / "REPORT.md"
    path.write_text("# Results\n\nbefore\n")
    for text in ("one", "two"):
        compare_report.write_section(path, f"{compare_report.BEGIN}\n{text}\n{compare_report.END}\n")
    body = path.read_text()
    assert body.count(compare_report.BEGIN) == 1 and "two" in body and "one" not in body and "before" in body


@pytest.fixture(scope="module")
def tiny(tmp_path_factory, plant_fmu, controller_fmu):
    out = tmp_path_factory.mktemp("compare")
    done = subprocess.run([COMPARE, "--grid", "tiny", "--workers", "2", "--results", str(out), "--no-docs",
                           "--plant", str(plant_fmu), "--controller", str(controller_fmu)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return out


def test_a_tiny_grid_end_to_end(tiny):
    grid = compare_design.GRIDS["tiny"]
    rows = compare.read_comparison(tiny / "comparison.csv")
    settings = len(grid.ftsmc_factors) * len(grid.ftsmc_zetas) + len(grid.csmc_lambdas) * len(grid.csmc_zetas)
    part1 = [r for r in rows if r["u_max"] == 0.0]
    assert len(part1) == 2 * settings  # every setting on both state sets
    assert {r["states"] for r in part1} == {"paper", "random"}
    assert all(r["n_states"] == (1 if r["states"] == "paper" else grid.n_random) for r in rows)
    for r in rows:
        p = json.loads(r["params"])
        assert (p.get("law", "FTSMC")) == r["law"]
        assert p.get("U_max", 0.0) == r["u_max"]
    # the paper's gains, clamped, stay within the limit
    for r in rows:
        if r["u_max"] > 0 and r["selection"] == "paper gains":
            assert r["peak_abs_U"] <= r["u_max"] * (1 + 1e-12)
    ft = compare.read_fixed_time(tiny / "fixed_time.csv")
    assert len(ft) == (1 + len(grid.candidates)) * len(grid.scales)
    report = (tiny / "REPORT.md").read_text()
    assert compare_report.BEGIN in report and "scripts/compare --grid tiny" in report
    assert {p.name for p in tiny.glob("*.png")} == {"comparison_pareto.png", "comparison_saturation.png",
                                                  "fixed_time.png"}


def test_a_row_is_reproduced_by_cosim_from_its_params(tiny, tmp_path, plant_fmu, controller_fmu):
    rows = compare.read_comparison(tiny / "comparison.csv")
    r = next(r for r in rows if r["states"] == "paper" and r["law"] == "FTSMC" and json.loads(r["params"])
             and r["settle_1e-3_worst"] is not None)
    sets = [a for k, v in json.loads(r["params"]).items() for a in ("--set", f"controller.{k}={v}")]
    out = tmp_path / "run.json"
    done = subprocess.run([COSIM, "--quiet", "--plant", str(plant_fmu), "--controller", str(controller_fmu),
                           "--stop", repr(r["stop"]), "--step", repr(r["step"]), "--metrics", str(out), *sets],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    m = json.loads(out.read_text())
    assert m["settle_1e-3"] == r["settle_1e-3_worst"]
    assert m["settle_1e-2"] == r["settle_1e-2_worst"]
    assert m["peak_abs_U"] == r["peak_abs_U"]
