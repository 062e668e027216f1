"""Closed loop of the two FMUs (tcipc.sim.master): the paper's scenario, the reaching bound of
docs/model.md, the behaviour over initial-state scales, sine tracking, and the Jacobi order.

The bounds asserted here were measured with ``scripts/experiment`` / ``scripts/cosim`` (the
commands are in each comment) and agree with the independent Python closed loop of
``tcipc.sim.reference_model``; they pin what is true of the FMUs, not what the paper claims.
"""

from __future__ import annotations

import numpy as np
import pytest

from tcipc.sim import scenario as master
from tcipc.sim.master import run_scenario
from tcipc.sim.metrics import compute_metrics, fixed_time_reaching_bound, reaching_bound, settle_time
from tcipc.sim.scenario import Reference, Scenario

H = 1e-3
PAPER_X0 = np.array(master.PAPER_X0)
SCALES = (0.1, 0.3, 1.0, 3.0, 10.0, 30.0)
VARIANTS = {
    "CSMC": dict(law="CSMC"),
    "FTSMC": dict(law="FTSMC"),
    "FTSMC+fixed-time reaching": dict(law="FTSMC", controller_params={"zeta2": 10.0, "kappa2": 1.5}),
    "FTSMC+start on manifold": dict(law="FTSMC", controller_params={"integral_start": "on_manifold"}),
}


@pytest.fixture(scope="module")
def paper(slaves):
    """The paper's scenario (10 s, h = 1e-3) with both laws, consistent betas."""
    plant, ctrl = slaves
    out = {}
    for law in ("FTSMC", "CSMC"):
        res = run_scenario(plant, ctrl, Scenario(stop=10.0, step=H, law=law, beta="consistent"))
        assert res.ok, res.message
        out[law] = (res, compute_metrics(res))
    return out


@pytest.fixture(scope="module")
def study(slaves):
    """Each variant over the initial-state scales (10 s, h = 1e-3): metrics by (variant, scale)."""
    plant, ctrl = slaves
    out = {}
    for name, spec in VARIANTS.items():
        for s in SCALES:
            sc = Scenario(stop=10.0, step=H, x0=tuple(s * PAPER_X0), **spec)
            res = run_scenario(plant, ctrl, sc)
            out[name, s] = compute_metrics(res)
    return out


# Measured: `scripts/cosim --law FTSMC --step 1e-3 --stop 10` settles (|e1|, |e2| < 1e-3 for
# good) at 0.881 s (pendulum 2; pendulum 1 earlier), the same as the independent Python closed
# loop (0.881 s) and at h = 1e-4 (0.882 s). The bound 1.0 s leaves ~13 % for integrator
# tolerances and platforms; anything later would be a real change of the closed loop.
FTSMC_SETTLE_1E3 = 1.0
# Measured 0.681 s for 1e-2.
FTSMC_SETTLE_1E2 = 0.8


def test_ftsmc_paper_scenario_settles_within_the_measured_bound(paper):
    res, m = paper["FTSMC"]
    assert m["settle_1e-3"] is not None and m["settle_1e-3"] <= FTSMC_SETTLE_1E3, m["settle_1e-3"]
    assert m["settle_1e-2"] is not None and m["settle_1e-2"] <= FTSMC_SETTLE_1E2, m["settle_1e-2"]
    # and it keeps converging: at t = 10 s the errors are far below the tolerance
    assert abs(m["pendulum1"]["final_e"]) < 1e-8 and abs(m["pendulum2"]["final_e"]) < 1e-8
    assert m["pendulum1"]["max_abs_e_second_half"] < 1e-6


def test_csmc_is_slower(paper):
    """CSMC (lambda = 3) needs ln(|e|/tol)/lambda after reaching: measured 2.14 s to 1e-3 and
    1.37 s to 1e-2, against 0.88 s and 0.68 s for FTSMC."""
    _, ft = paper["FTSMC"]
    _, cs = paper["CSMC"]
    assert cs["settle_1e-3"] is not None
    assert cs["settle_1e-3"] > 1.5 * ft["settle_1e-3"]
    assert cs["settle_1e-2"] > 1.5 * ft["settle_1e-2"]


def test_ftsmc_error_decays_faster_than_exponential(paper):
    """Finite-time signature: the time FTSMC needs per decade of error shrinks (CSMC's stays
    ~ln(10)/lambda = 0.77 s)."""
    res, _ = paper["FTSMC"]
    e = np.maximum(np.abs(res["e1"]), np.abs(res["e2"]))
    t = [settle_time(res.time, e, tol) for tol in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6)]
    assert all(v is not None for v in t)
    gaps = np.diff(t)
    assert gaps[-1] < gaps[0]
    assert gaps[-1] < 0.5 * np.log(10) / 3


def test_sliding_variable_reaches_zero_within_the_theoretical_bound(paper):
    """|S_i| < 1e-3 first happens no later than T_reach of docs/model.md (from V0 = (S1(0)^2+S2(0)^2)/2,
    here V0 = 0.17, T_reach = 1.735 s; measured: 0.818 s)."""
    _, m = paper["FTSMC"]
    assert m["V0"] == pytest.approx(0.5 * (0.3 ** 2 + 0.5 ** 2))
    assert m["T_reach_bound"] == pytest.approx(reaching_bound(0.17, 5.0, 0.9))
    assert m["reach_S_1e-3"] is not None
    assert m["reach_S_1e-3"] <= m["T_reach_bound"]


def test_reaching_bound_holds_over_the_initial_state_scales(study):
    """The V0 bound (FTSMC, both extensions) and the V0-free bound (fixed-time reaching) hold at
    every scale; with the start on the manifold S starts at 0."""
    fixed = fixed_time_reaching_bound(5.0, 0.9, 10.0, 1.5)
    for s in SCALES:
        for name in ("FTSMC", "FTSMC+fixed-time reaching", "FTSMC+start on manifold"):
            m = study[name, s]
            assert m["ok"], (name, s, m["message"])
            assert m["reach_S_1e-3"] <= m["T_reach_bound_V0"], (name, s)
        assert study["FTSMC+fixed-time reaching", s]["reach_S_1e-3"] <= fixed
        assert study["FTSMC+start on manifold", s]["reach_S_1e-3"] == 0.0
        assert study["FTSMC+start on manifold", s]["T_reach_bound"] == 0.0


def test_the_v0_bound_grows_and_the_fixed_time_bound_does_not(study):
    b = [study["FTSMC", s]["T_reach_bound_V0"] for s in SCALES]
    assert np.all(np.diff(b) > 0)
    f = {study["FTSMC+fixed-time reaching", s]["T_reach_bound_fixed"] for s in SCALES}
    assert len(f) == 1


# Measured (scripts/experiment, results/REPORT.md; same numbers from the Python closed loop),
# settling time to 1e-3 rad [s] at the scales 0.1, 0.3, 1, 3, 10, 30 of the paper's x0:
#   CSMC                       1.311 1.690 2.136 2.618 3.324 4.182
#   FTSMC                      0.469 0.694 0.881 1.165 1.469 1.716
#   FTSMC+fixed-time reaching  0.470 0.697 0.889 1.182 1.502 1.753
#   FTSMC+start on manifold    0.471 0.700 0.887 1.177 1.494 1.739
# Every variant's settling time grows with the initial error: the paper's claim that the
# convergence time does not depend on the initial state is not what its law does. FTSMC grows
# more slowly than CSMC and stays below 2 s up to 30x; neither extension removes the growth
# (the sliding phase itself takes longer from a larger error).

def _settle(study, name):
    return np.array([study[name, s]["settle_1e-3"] for s in SCALES], dtype=float)


def test_settling_time_over_the_scales(study):
    cs = _settle(study, "CSMC")
    assert np.all(np.isfinite(cs)) and np.all(np.diff(cs) > 0)  # CSMC: grows at every scale
    growth_cs = cs[-1] - cs[0]
    for name in ("FTSMC", "FTSMC+fixed-time reaching", "FTSMC+start on manifold"):
        ft = _settle(study, name)
        assert np.all(np.isfinite(ft)), name
        assert np.all(ft < cs), name  # faster than CSMC at every scale
        assert np.all(np.diff(ft) > 0), name  # but it grows with the initial error too
        assert ft[-1] - ft[0] > 0.8, name  # measured 1.25..1.28 s from 0.1x to 30x
        assert ft[-1] - ft[0] < growth_cs, name  # less growth than CSMC (2.87 s)
        assert ft.max() < 2.0, name  # measured at most 1.75 s


def test_extensions_do_not_change_the_settling_much(study):
    """Measured: the two extensions settle within 0.05 s of the paper's FTSMC at every scale."""
    ft = _settle(study, "FTSMC")
    for name in ("FTSMC+fixed-time reaching", "FTSMC+start on manifold"):
        assert np.max(np.abs(_settle(study, name) - ft)) < 0.1, name


def test_peak_torque_grows_with_the_initial_error(study):
    for name in VARIANTS:
        u = np.array([study[name, s]["peak_abs_U"] for s in SCALES])
        assert np.all(np.diff(u) > 0), name
    # FTSMC pays for its speed with torque: more than CSMC at every scale
    for s in SCALES:
        assert study["FTSMC", s]["peak_abs_U"] > study["CSMC", s]["peak_abs_U"]


def test_sine_reference_tracking_converges(slaves):
    """yr_i = 0.1 sin(t) with analytic derivatives: measured settling to 1e-3 at 0.885 s (FTSMC)
    and 2.149 s (CSMC); the error over the last 5 s stays below 1e-6 (FTSMC: 5e-10)."""
    plant, ctrl = slaves
    for law, bound in (("FTSMC", 1.0), ("CSMC", 2.5)):
        res = run_scenario(plant, ctrl, Scenario(stop=10.0, step=H, law=law,
                                                 reference=Reference("sine", (0.1, 0.1), (1.0, 1.0))))
        m = compute_metrics(res)
        assert res.ok, res.message
        assert m["settle_1e-3"] is not None and m["settle_1e-3"] <= bound, (law, m["settle_1e-3"])
        assert m["pendulum1"]["max_abs_e_second_half"] < 1e-5
        assert m["pendulum2"]["max_abs_e_second_half"] < 1e-5
        # it is tracking, not stabilising: theta follows the sine
        late = res.time > 5
        assert np.max(np.abs(res["theta1"][late])) > 0.09


def test_jacobi_order_converges_and_differs_by_the_one_step_delay(slaves):
    """Jacobi order: the controller sees the measurement one step late. It still converges; the
    difference from Gauss-Seidel is first order in h (measured with the FMUs: max |dtheta| 2.770e-3
    at h=1e-3 and 1.378e-3 at h=5e-4, ratio 2.01; the Python closed loop gives the same numbers).
    Jacobi settles to 1e-3 at 0.877 s (Gauss-Seidel 0.881 s)."""
    plant, ctrl = slaves
    diffs = []
    for h in (1e-3, 5e-4):
        gs = run_scenario(plant, ctrl, Scenario(stop=2.0, step=h, order="gauss-seidel"))
        ja = run_scenario(plant, ctrl, Scenario(stop=2.0, step=h, order="jacobi"))
        assert gs.ok and ja.ok
        mj = compute_metrics(ja)
        assert mj["settle_1e-3"] is not None and mj["settle_1e-3"] < FTSMC_SETTLE_1E3
        diffs.append(max(np.max(np.abs(ja[n] - gs[n])) for n in ("theta1", "theta2")))
        # the same U at t0 (same initialization), different afterwards
        assert ja["U1"][0] == gs["U1"][0]
    assert 1e-4 < diffs[0] < 1e-2
    assert diffs[0] / diffs[1] == pytest.approx(2.0, rel=0.15)


def test_printed_betas_also_converge(slaves):
    plant, ctrl = slaves
    res = run_scenario(plant, ctrl, Scenario(stop=10.0, step=H, law="FTSMC", beta="printed"))
    m = compute_metrics(res)
    assert res.ok and m["settle_1e-3"] is not None and m["settle_1e-3"] < 1.5
