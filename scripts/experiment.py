#!/usr/bin/env python3
"""The paper's experiment, reproduced from the two FMUs (run it with ``scripts/experiment``).

1. The paper's scenario (docs/model.md values, t = 0..10 s) at h = 1e-3 and 1e-4, for FTSMC and
   CSMC and both beta sets (``consistent``: the controller's default, ``printed``: the paper's
   print). Figures 2-5 of the paper and FTSMC against CSMC on one log-scale error plot.
2. The fixed-time study at h = 1e-3 (consistent betas): the paper's initial state scaled by
   0.1, 0.3, 1, 3, 10, 30 and 20 random initial states, each with CSMC, the paper's FTSMC,
   FTSMC + fixed-time reaching (``zeta2 = ZETA2``, ``kappa2 = 1.5``) and FTSMC started on the
   manifold (``integral_start = on_manifold``). Settling time to 1e-3 rad and peak |U| against
   the initial error, and the reaching time of S against the bounds of docs/model.md.
3. ``results/metrics.json`` and ``results/REPORT.md`` generated from the numbers; the PNGs are
   copied to ``docs/``.

Random initial states (seed ``SEED``): a direction drawn uniformly in [-1, 1]^4 (normalised),
scaled to a 2-norm of ``|x0_paper| * 10^u`` with ``u`` uniform in [-1, 1.5], so that the
random states span the same range of initial errors as the scales (0.1x .. ~30x).

Choice of ``zeta2 = 10`` (fixed-time reaching): docs/model.md's V0-free bound is
``1/(zeta 2^rho (1-rho)) + 1/(2 zeta2 (rho2-1))`` = 2.07 s + 0.20 s with the paper's
``zeta = 5, kappa = 0.9`` and ``kappa2 = 1.5``. ``zeta2 = 10`` makes its own share small
(0.2 s) without making the sampled loop stiff: at the largest initial S of the study
(|S(0)| = |de(0)| ~ 15 rad/s at 30x) the slope of ``zeta2 sig^1.5(S)`` is
``1.5 zeta2 |S|^0.5 ~ 58 1/s``, i.e. 0.06 per step at h = 1e-3, far below the stability
limit of the explicit sampled update (~2).
"""

from __future__ import annotations

import argparse
import math
import multiprocessing as mp
import os
import shutil
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import cosim  # noqa: E402
from cosim import (  # noqa: E402
    PAPER_X0, FMIError, Reference, Scenario, Slave, compute_metrics, fixed_time_reaching_bound,
    reaching_bound, run_scenario, settle_time, to_json,
)

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
DOCS = ROOT / "docs"
SEED = 20240611
ZETA2 = 10.0
KAPPA2 = 1.5
SCALES = (0.1, 0.3, 1.0, 3.0, 10.0, 30.0)
N_RANDOM = 20
STUDY_STEP = 1e-3
TOLS = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)

VARIANTS: dict[str, dict[str, Any]] = {
    "CSMC": {"law": "CSMC", "controller_params": {}},
    "FTSMC": {"law": "FTSMC", "controller_params": {}},
    "FTSMC+fixed-time reaching": {"law": "FTSMC", "controller_params": {"zeta2": ZETA2, "kappa2": KAPPA2}},
    "FTSMC+start on manifold": {"law": "FTSMC", "controller_params": {"integral_start": "on_manifold"}},
}
COLORS = {"CSMC": "tab:red", "FTSMC": "tab:blue", "FTSMC+fixed-time reaching": "tab:green",
          "FTSMC+start on manifold": "tab:purple"}
MARKERS = {"CSMC": "s", "FTSMC": "o", "FTSMC+fixed-time reaching": "^", "FTSMC+start on manifold": "D"}

# ------------------------------------------------------------------------------------------
# workers: each process instantiates the two FMUs once and resets them between runs
# ------------------------------------------------------------------------------------------
_SLAVES: tuple[Slave, Slave] | None = None
_PATHS: tuple[str, str] | None = None


def _init_worker(plant_path: str, controller_path: str):
    global _PATHS
    _PATHS = (plant_path, controller_path)


def _slaves() -> tuple[Slave, Slave]:
    global _SLAVES
    if _SLAVES is None:
        assert _PATHS is not None
        if _PATHS[0] == "python":  # --reference-models: the pure-Python models of docs/model.md
            import reference_model as rm

            _SLAVES = (rm.PyPlant(substeps=4), rm.PyController())
        else:
            _SLAVES = (Slave(_PATHS[0], "plant"), Slave(_PATHS[1], "controller"))
    return _SLAVES


def _reopen():
    """After an FMI error the instances may be unusable: start afresh."""
    global _SLAVES
    if _SLAVES is not None:
        for s in _SLAVES:
            s.close()
    _SLAVES = None


def _run(task: dict[str, Any]) -> dict[str, Any]:
    sc: Scenario = task["scenario"]
    plant, ctrl = _slaves()
    out: dict[str, Any] = {"key": task["key"], "meta": task.get("meta", {})}
    try:
        res = run_scenario(plant, ctrl, sc)
    except FMIError as exc:  # reported as a failed run, not a crash
        _reopen()
        out["metrics"] = {"ok": False, "message": str(exc), "settle_1e-2": None, "settle_1e-3": None,
                          "reach_S_1e-3": None, "peak_abs_U": None, "T_reach_bound": None,
                          "T_reach_bound_V0": None, "T_reach_bound_fixed": None}
        return out
    m = compute_metrics(res)
    t = res.time
    m["settle_by_tol"] = {f"{tol:g}": (settle_time(t, np.maximum(np.abs(res["e1"]), np.abs(res["e2"])), tol)
                                       if res.ok else None) for tol in TOLS}
    m["floor_last_2s"] = (float(np.nanmax(np.maximum(np.abs(res["e1"]), np.abs(res["e2"]))[t >= t[-1] - 2.0]))
                          if res.ok else None)
    out["metrics"] = m
    if task.get("csv"):
        every = task.get("csv_every", 1)
        res.write_csv(task["csv"], every)
    if task.get("keep"):
        every = task.get("keep_every", 1)
        out["columns"] = res.columns
        out["data"] = res.data[::every].copy()
    return out


def run_all(tasks: list[dict[str, Any]], jobs: int, plant: str, controller: str, label: str) -> dict[str, Any]:
    from tqdm import tqdm

    t0 = time.perf_counter()
    results: dict[str, Any] = {}
    show = sys.stderr.isatty()
    if jobs <= 1:
        _init_worker(plant, controller)
        it = map(_run, tasks)
        for r in tqdm(it, total=len(tasks), desc=label, disable=not show):
            results[r["key"]] = r
    else:
        ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
        with ctx.Pool(jobs, initializer=_init_worker, initargs=(plant, controller)) as pool:
            for r in tqdm(pool.imap_unordered(_run, tasks), total=len(tasks), desc=label, disable=not show):
                results[r["key"]] = r
    print(f"{label}: {len(tasks)} runs in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return results


# ------------------------------------------------------------------------------------------
# the scenarios
# ------------------------------------------------------------------------------------------

def paper_tasks(steps: tuple[float, ...]) -> list[dict[str, Any]]:
    tasks = []
    for h in steps:
        for law in ("FTSMC", "CSMC"):
            for beta in ("consistent", "printed"):
                key = f"{law}/{beta}/h={h:g}"
                sc = Scenario(stop=10.0, step=h, law=law, beta=beta, x0=PAPER_X0)
                every = max(1, int(round(1e-3 / h)))  # plots and CSV at 1 ms resolution
                tasks.append({"key": key, "scenario": sc, "keep": True, "keep_every": every,
                              "csv": str(RESULTS / f"paper_{law}_{beta}_h{h:g}.csv"), "csv_every": every,
                              "meta": {"law": law, "beta": beta, "step": h}})
    return tasks


def initial_states() -> list[tuple[str, np.ndarray]]:
    x0 = np.array(PAPER_X0)
    states = [(f"scale {s:g}", s * x0) for s in SCALES]
    rng = np.random.default_rng(SEED)
    norm0 = float(np.linalg.norm(x0))
    for k in range(N_RANDOM):
        d = rng.uniform(-1.0, 1.0, 4)
        d /= np.linalg.norm(d)
        mag = norm0 * 10.0 ** rng.uniform(-1.0, 1.5)
        states.append((f"random {k}", d * mag))
    return states


EXTRA_SCALES = (30.0, 100.0, 300.0, 1000.0)
EXTRA_STEPS = (1e-3, 1e-4)
EXTRA_VARIANTS = ("CSMC", "FTSMC", "FTSMC+start on manifold")


def extra_tasks() -> list[dict[str, Any]]:
    """Beyond the study's range: does the growth of the settling time stop somewhere? Larger
    scales (physically meaningless angles; the plant's gravity term is linear as printed) at
    both steps."""
    tasks = []
    for s in EXTRA_SCALES:
        for h in EXTRA_STEPS:
            for variant in EXTRA_VARIANTS:
                spec = VARIANTS[variant]
                sc = Scenario(stop=10.0, step=h, law=spec["law"], beta="consistent",
                              x0=tuple(float(v) for v in s * np.array(PAPER_X0)),
                              controller_params=dict(spec["controller_params"]))
                tasks.append({"key": f"{variant}|x{s:g}|h={h:g}", "scenario": sc,
                              "meta": {"variant": variant, "scale": s, "step": h}})
    return tasks


def study_tasks() -> list[dict[str, Any]]:
    tasks = []
    for name, x in initial_states():
        for variant, spec in VARIANTS.items():
            sc = Scenario(stop=10.0, step=STUDY_STEP, law=spec["law"], beta="consistent",
                          x0=tuple(float(v) for v in x), controller_params=dict(spec["controller_params"]))
            tasks.append({"key": f"{variant}|{name}", "scenario": sc,
                          "meta": {"variant": variant, "init": name, "x0": [float(v) for v in x],
                                   "initial_error": float(np.linalg.norm(x))}})
    return tasks


# ------------------------------------------------------------------------------------------
# plots
# ------------------------------------------------------------------------------------------

def _col(r, name):
    return r["data"][:, r["columns"].index(name)]


def plot_paper(paper: dict[str, Any], h: float, outdir: Path) -> list[Path]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []
    ft = paper[f"FTSMC/consistent/h={h:g}"]
    ftp = paper[f"FTSMC/printed/h={h:g}"]
    cs = paper[f"CSMC/consistent/h={h:g}"]
    t = _col(ft, "time")

    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for ax, u in zip(axes, ("U1", "U2")):
        ax.plot(t, _col(ft, u), label="FTSMC, consistent betas")
        ax.plot(t, _col(ftp, u), "--", label="FTSMC, printed betas")
        ax.set_ylabel(f"{u} [N m]")
        ax.grid(True, alpha=0.3)
    axes[0].legend()
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"Fig. 2: control inputs (h = {h:g} s)")
    files.append(_save(fig, outdir / "fig2_control_inputs.png"))

    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    for ax, (x, unit) in zip(axes.flat, (("theta1", "rad"), ("dtheta1", "rad/s"), ("theta2", "rad"), ("dtheta2", "rad/s"))):
        ax.plot(t, _col(ft, x), label="FTSMC, consistent")
        ax.plot(t, _col(ftp, x), "--", label="FTSMC, printed")
        ax.set_ylabel(f"{x} [{unit}]")
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend()
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"Fig. 3: states under FTSMC (h = {h:g} s)")
    files.append(_save(fig, outdir / "fig3_states.png"))

    for r, name, fname in ((ft, "FTSMC", "fig4_ftsmc_errors.png"), (cs, "CSMC", "fig5_csmc_errors.png")):
        fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        axes[0].plot(t, _col(r, "e1"), label="e1")
        axes[0].plot(t, _col(r, "e2"), label="e2")
        axes[0].set_ylabel("angle error [rad]")
        axes[1].plot(t, _col(r, "de1"), label="de1")
        axes[1].plot(t, _col(r, "de2"), label="de2")
        axes[1].set_ylabel("rate error [rad/s]")
        for ax in axes:
            ax.legend()
            ax.grid(True, alpha=0.3)
        axes[-1].set_xlabel("t [s]")
        fig.suptitle(f"Fig. {4 if name == 'FTSMC' else 5}: tracking errors with {name} (h = {h:g} s)")
        files.append(_save(fig, outdir / fname))

    fig, ax = plt.subplots(figsize=(8, 5))
    for r, label, style in ((ft, "FTSMC consistent", "-"), (ftp, "FTSMC printed", ":"), (cs, "CSMC", "--")):
        for e, color in (("e1", None), ("e2", None)):
            ax.semilogy(t, np.abs(_col(r, e)), style, label=f"|{e}| {label}")
    for tol in (1e-2, 1e-3):
        ax.axhline(tol, color="gray", lw=0.8)
    ax.set_ylim(1e-14, 2)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|e| [rad]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(ncol=3, fontsize=8)
    ax.set_title(f"FTSMC against CSMC, paper scenario (h = {h:g} s)")
    files.append(_save(fig, outdir / "ftsmc_vs_csmc_log_error.png"))
    return files


def plot_study(study: dict[str, Any], outdir: Path) -> list[Path]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 5))
    top = 10.5
    for variant in VARIANTS:
        rows = [r for r in study.values() if r["meta"]["variant"] == variant]
        x = np.array([r["meta"]["initial_error"] for r in rows])
        ts = [r["metrics"]["settle_1e-3"] for r in rows]
        ok = np.array([v is not None for v in ts])
        y = np.array([v if v is not None else np.nan for v in ts])
        pu = np.array([r["metrics"]["peak_abs_U"] if r["metrics"].get("peak_abs_U") is not None else np.nan for r in rows])
        a1.scatter(x[ok], y[ok], marker=MARKERS[variant], color=COLORS[variant], label=variant, alpha=0.8)
        if (~ok).any():
            a1.scatter(x[~ok], np.full((~ok).sum(), top), marker="x", color=COLORS[variant])
        a2.scatter(x[ok], pu[ok], marker=MARKERS[variant], color=COLORS[variant], label=variant, alpha=0.8)
        if (~ok).any():
            a2.scatter(x[~ok], pu[~ok], marker="x", color=COLORS[variant])
    a1.axhline(top, color="gray", lw=0.5)
    a1.text(0.02, top - 0.4, "x: failed or not settled by t = 10 s", fontsize=8, transform=a1.get_yaxis_transform())
    a1.set_xscale("log")
    a1.set_xlabel("initial error |x(0)| (2-norm of [e1, de1, e2, de2])")
    a1.set_ylabel("time to reach and stay within 1e-3 rad [s]")
    a1.set_ylim(0, 11)
    a1.grid(True, which="both", alpha=0.3)
    a1.legend()
    a2.set_xscale("log")
    a2.set_yscale("log")
    a2.set_xlabel("initial error |x(0)|")
    a2.set_ylabel("peak |U| over the run [N m]")
    a2.grid(True, which="both", alpha=0.3)
    fig.suptitle(f"Fixed-time study (h = {STUDY_STEP:g} s): settling time and peak torque")
    files.append(_save(fig, outdir / "study_settling_time.png"))

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 5))
    fx = fixed_time_reaching_bound(5.0, 0.9, ZETA2, KAPPA2)
    lim = 0.0
    for variant in VARIANTS:
        rows = [r for r in study.values() if r["meta"]["variant"] == variant]
        x = np.array([r["meta"]["initial_error"] for r in rows])
        y = np.array([r["metrics"]["reach_S_1e-3"] if r["metrics"].get("reach_S_1e-3") is not None else np.nan for r in rows])
        ax.scatter(x, y, marker=MARKERS[variant], color=COLORS[variant], label=f"{variant}: first |S|<1e-3")
        b = np.array([r["metrics"]["T_reach_bound_V0"] if r["metrics"].get("T_reach_bound_V0") is not None else np.nan for r in rows])
        if variant == "FTSMC":
            ax.scatter(x, b, marker="_", s=200, color=COLORS[variant],
                       label="its bound ln(1+aV0^(1-rho)/b)/(a(1-rho))")
        bb = np.array([r["metrics"]["T_reach_bound"] if r["metrics"].get("T_reach_bound") is not None else np.nan for r in rows])
        okb = np.isfinite(bb) & np.isfinite(y) & (bb > 0)
        if okb.any():
            bx.scatter(bb[okb], y[okb], marker=MARKERS[variant], color=COLORS[variant], label=variant)
            lim = max(lim, float(np.nanmax(bb[okb])))
    ax.axhline(fx, color=COLORS["FTSMC+fixed-time reaching"], ls="--",
               label=f"V0-free bound, zeta2={ZETA2:g}: {fx:.2f} s")
    ax.set_xscale("log")
    ax.set_xlabel("initial error |x(0)|")
    ax.set_ylabel("reaching time [s]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("first |S| < 1e-3 against the initial error (S(0) = de(0): V0 depends on the rates only)")
    ax.title.set_fontsize(9)
    bx.plot([0, lim * 1.05], [0, lim * 1.05], "k-", lw=0.8, label="measured = bound")
    bx.set_xlabel("docs/model.md bound T_reach [s] (min of the V0 and the V0-free bound)")
    bx.set_ylabel("measured first |S| < 1e-3 [s]")
    bx.grid(True, alpha=0.3)
    bx.legend(fontsize=8)
    bx.set_title("every point below the diagonal: the bound holds")
    bx.title.set_fontsize(9)
    fig.suptitle("Reaching time of S against the bounds of docs/model.md")
    files.append(_save(fig, outdir / "study_reaching_time.png"))
    return files


def _save(fig, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return path


# ------------------------------------------------------------------------------------------
# tables and report
# ------------------------------------------------------------------------------------------

def study_table(study: dict[str, Any]) -> list[dict[str, Any]]:
    rows = []
    for r in study.values():
        m = r["metrics"]
        rows.append({
            "variant": r["meta"]["variant"], "init": r["meta"]["init"], "x0": r["meta"]["x0"],
            "initial_error": r["meta"]["initial_error"], "ok": m.get("ok"),
            "message": m.get("message") or "",
            "settle_1e-2": m.get("settle_1e-2"), "settle_1e-3": m.get("settle_1e-3"),
            "reach_S_1e-3": m.get("reach_S_1e-3"), "peak_abs_U": m.get("peak_abs_U"),
            "T_reach_bound": m.get("T_reach_bound"), "T_reach_bound_V0": m.get("T_reach_bound_V0"),
            "T_reach_bound_fixed": m.get("T_reach_bound_fixed"), "V0": m.get("V0"),
        })
    order = {v: i for i, v in enumerate(VARIANTS)}
    rows.sort(key=lambda r: (order[r["variant"]], r["init"].startswith("random"), r["initial_error"]))
    return rows


def _fmt(x, nd=3):
    if x is None:
        return "—"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        if x != 0 and (abs(x) >= 1e4 or abs(x) < 1e-3):
            return f"{x:.{nd}e}"
        return f"{x:.{nd}f}"
    return str(x)


def growth(rows: list[dict[str, Any]], key: str = "settle_1e-3") -> dict[str, Any]:
    """Least-squares slope of a time against log10(initial error), in s per decade, over the
    runs that settled; and the range of the times."""
    pts = [(math.log10(r["initial_error"]), r[key]) for r in rows if r[key] is not None]
    failed = sum(1 for r in rows if r[key] is None)
    if len(pts) < 2:
        return {"slope_s_per_decade": None, "min": None, "max": None, "n": len(pts), "not_settled": failed}
    x, y = np.array(pts).T
    slope = float(np.polyfit(x, y, 1)[0])
    return {"slope_s_per_decade": slope, "min": float(y.min()), "max": float(y.max()), "n": len(pts),
            "not_settled": failed}


def write_report(paper: dict[str, Any], table: list[dict[str, Any]], summary: dict[str, Any], h_main: float,
                 runtime: float, path: Path, extra: dict[str, Any] | None = None):
    P = {t["key"]: paper[t["key"]]["metrics"] for t in paper_tasks(tuple(sorted(
        {v["meta"]["step"] for v in paper.values()}, reverse=True)))}
    L = []
    w = L.append
    w("# Results: the paper's experiment reproduced from the two FMUs\n")
    w("Generated by `scripts/experiment` (this file, `results/metrics.json`, the plots in `results/` "
      "and their copies in `docs/`). Every number below comes from the runs; nothing is tuned to "
      f"the paper's claims. Total run time {runtime:.0f} s.\n")
    w("## Paper scenario (x0 = [0.3, -0.3, -0.5, 0.5], zero references, t = 0..10 s)\n")
    w("Settling time = the time after which |e1| and |e2| stay below the tolerance until t = 10 s "
      "(max over both pendulums). Reaching time = first time |S_i| < 1e-3 (max over i). "
      "T_reach = the bound of docs/model.md from V0 = (S1(0)^2+S2(0)^2)/2.\n")
    w("| law | betas | h [s] | settle 1e-2 [s] | settle 1e-3 [s] | settle 1e-6 [s] | first abs S<1e-3 [s] | T_reach bound [s] | peak abs U1 [N m] | peak abs U2 [N m] | max abs e over last 2 s [rad] |")
    w("|---|---|---|---|---|---|---|---|---|---|---|")
    for k, m in P.items():
        law, beta, hs = k.split("/")
        w(f"| {law} | {beta} | {hs[2:]} | {_fmt(m['settle_1e-2'])} | {_fmt(m['settle_1e-3'])} | "
          f"{_fmt(m['settle_by_tol'].get('1e-06'))} | {_fmt(m['reach_S_1e-3'])} | {_fmt(m['T_reach_bound'])} | "
          f"{_fmt(m['pendulum1']['peak_abs_U'])} | {_fmt(m['pendulum2']['peak_abs_U'])} | {_fmt(m['floor_last_2s'])} |")
    w("")
    ft = P[f"FTSMC/consistent/h={h_main:g}"]
    cs = P[f"CSMC/consistent/h={h_main:g}"]
    w(f"Time to reach and stay below each tolerance (h = {h_main:g} s, consistent betas):\n")
    w("| tolerance [rad] | " + " | ".join(f"{t:g}" for t in TOLS) + " |")
    w("|---|" + "---|" * len(TOLS))
    for name, m in (("FTSMC", ft), ("CSMC", cs)):
        w(f"| {name} | " + " | ".join(_fmt(m["settle_by_tol"].get(f"{t:g}")) for t in TOLS) + " |")
    w("")

    # --- answers
    w("## Answers\n")
    tf = ft["settle_by_tol"]
    tc = cs["settle_by_tol"]

    def spacing(d):
        vals = [d.get(f"{t:g}") for t in TOLS]
        vals = [v for v in vals if v is not None]
        return [b - a for a, b in zip(vals, vals[1:])]

    sf, sc_ = spacing(tf), spacing(tc)
    shrinking = bool(sf) and len(sf) > 1 and sf[-1] < sf[0]
    w("**Does FTSMC converge in finite time?** "
      + ("Yes, as far as a sampled loop can show it. " if shrinking else "Not by these numbers. ")
      + (f"Its error falls through the decades 1e-2 .. 1e-8 with gaps of "
         f"{', '.join(f'{d:.3f}' for d in sf)} s per decade, against {', '.join(f'{d:.3f}' for d in sc_)} s for CSMC "
         f"(an exponential with rate lambda = 3 needs ln(10)/3 = 0.768 s per decade). "
         if sf else "Its error does not reach the tolerances; ")
      + f"The largest |e| over the last 2 s is {_fmt(ft['floor_last_2s'])} rad for FTSMC and "
        f"{_fmt(cs['floor_last_2s'])} rad for CSMC. "
      + ("Shrinking gaps per decade are the signature of finite-time convergence (in the sampled "
         "loop it ends at the floor the sampling leaves)." if shrinking else
         "The gaps do not shrink: the numbers do not show finite-time convergence.") + "\n")
    faster = (ft["settle_1e-3"] is not None and (cs["settle_1e-3"] is None or ft["settle_1e-3"] < cs["settle_1e-3"]))
    w(f"**Faster than CSMC?** {'Yes' if faster else 'No'}: to 1e-3 rad FTSMC settles after "
      f"{_fmt(ft['settle_1e-3'])} s, CSMC after {_fmt(cs['settle_1e-3'])} s (to 1e-2: "
      f"{_fmt(ft['settle_1e-2'])} s against {_fmt(cs['settle_1e-2'])} s).\n")
    w(f"**At what cost in peak torque?** Peak |U1|, |U2|: FTSMC {_fmt(ft['pendulum1']['peak_abs_U'])}, "
      f"{_fmt(ft['pendulum2']['peak_abs_U'])} N m; CSMC {_fmt(cs['pendulum1']['peak_abs_U'])}, "
      f"{_fmt(cs['pendulum2']['peak_abs_U'])} N m (ratio "
      f"{ft['peak_abs_U'] / cs['peak_abs_U']:.2f}). Over the study, peak |U| against initial error is in "
      "`study_settling_time.png` (right) and in the table below.\n")

    w("**Does the settling time grow with the initial error?** Least-squares slope of the 1e-3 rad "
      "settling time against log10 of the initial error over the 26 initial states "
      "(6 scales + 20 random), and its range:\n")
    w("| variant | slope [s/decade] | scales only [s/decade] | min [s] | max [s] | not settled / failed | max peak abs U [N m] | max first abs S<1e-3 [s] |")
    w("|---|---|---|---|---|---|---|---|")
    for v, s in summary.items():
        w(f"| {v} | {_fmt(s['all']['slope_s_per_decade'])} | {_fmt(s['scales']['slope_s_per_decade'])} | "
          f"{_fmt(s['all']['min'])} | {_fmt(s['all']['max'])} | {s['all']['not_settled']} | "
          f"{_fmt(s['max_peak_U'])} | {_fmt(s['max_reach'])} |")
    w("")
    w("Settling time to 1e-3 rad [s] over the scales of the paper's initial state:\n")
    w("| variant | " + " | ".join(f"x{s:g}" for s in SCALES) + " |")
    w("|---|" + "---|" * len(SCALES))
    for v in VARIANTS:
        vals = []
        for s in SCALES:
            r = next(r for r in table if r["variant"] == v and r["init"] == f"scale {s:g}")
            vals.append(_fmt(r["settle_1e-3"]) if r["ok"] else "failed")
        w(f"| {v} | " + " | ".join(vals) + " |")
    w("")
    w("Peak |U| [N m] over the scales:\n")
    w("| variant | " + " | ".join(f"x{s:g}" for s in SCALES) + " |")
    w("|---|" + "---|" * len(SCALES))
    for v in VARIANTS:
        vals = []
        for s in SCALES:
            r = next(r for r in table if r["variant"] == v and r["init"] == f"scale {s:g}")
            vals.append(_fmt(r["peak_abs_U"]))
        w(f"| {v} | " + " | ".join(vals) + " |")
    ratios = []
    for sc_ in SCALES:
        a = next(r for r in table if r["variant"] == "FTSMC" and r["init"] == f"scale {sc_:g}")["peak_abs_U"]
        b = next(r for r in table if r["variant"] == "CSMC" and r["init"] == f"scale {sc_:g}")["peak_abs_U"]
        ratios.append(_fmt(a / b, 2) if a and b else "—")
    w("| ratio FTSMC / CSMC | " + " | ".join(ratios) + " |")
    w("")
    w(f"Reaching (first |S| < 1e-3) against the bounds [s] over the scales (bound: V0 form for FTSMC; "
      f"with zeta2 = {ZETA2:g} the min of it and the V0-free bound):\n")
    w("| variant | " + " | ".join(f"x{s:g}" for s in SCALES) + " |")
    w("|---|" + "---|" * len(SCALES))
    for v in VARIANTS:
        vals = []
        for s in SCALES:
            r = next(r for r in table if r["variant"] == v and r["init"] == f"scale {s:g}")
            vals.append(f"{_fmt(r['reach_S_1e-3'])} / {_fmt(r['T_reach_bound'])}")
        w(f"| {v} | " + " | ".join(vals) + " |")
    w("")
    viol = [r for r in table if r["reach_S_1e-3"] is not None and r["T_reach_bound"] is not None
            and r["reach_S_1e-3"] > r["T_reach_bound"] + 1e-12]
    w(f"Runs whose S needed longer than the bound to reach |S| < 1e-3: {len(viol)}"
      + (": " + ", ".join(f"{r['variant']} {r['init']}" for r in viol) if viol else " (the bound holds in every run).") + "\n")
    failed = [r for r in table if not r["ok"]]
    if failed:
        w("Failed runs (reported, not hidden):\n")
        for r in failed:
            w(f"- {r['variant']}, {r['init']} (initial error {r['initial_error']:.3g}): {r['message'][:300]}")
        w("")
    man = summary.get("FTSMC+start on manifold", {}).get("all", {})
    fx = summary.get("FTSMC+fixed-time reaching", {})
    if man.get("slope_s_per_decade") is not None:
        w(f"Reaching against settling: with the start on the manifold there is no reaching phase at all "
          f"(S(0) = 0), yet its settling time still changes by {man['slope_s_per_decade']:+.3f} s per decade "
          f"of initial error; the fixed-time reaching extension caps the reaching time (at most "
          f"{_fmt(fx.get('max_reach'))} s, V0-free bound {_fmt(fixed_time_reaching_bound(5.0, 0.9, ZETA2, KAPPA2))} s) "
          f"but its settling time changes by {_fmt(fx.get('all', {}).get('slope_s_per_decade'))} s per decade. "
          "Whatever part of the growth remains comes from the sliding phase (eq. 8), not from reaching.\n")
    # verdicts
    thr = 0.05
    w(f"**Verdicts** (a variant's settling time is called growing when its slope over all initial "
      f"states exceeds {thr} s per decade of initial error):\n")
    for v, s in summary.items():
        sl = s["all"]["slope_s_per_decade"]
        if sl is None:
            w(f"- {v}: too few settled runs to judge.")
            continue
        grows = sl > thr
        w(f"- {v}: settling time {'grows' if grows else 'does not grow'} with the initial error "
          f"({sl:+.3f} s/decade, {s['all']['min']:.3f} .. {s['all']['max']:.3f} s"
          + (f", {s['all']['not_settled']} runs not settled or failed" if s['all']['not_settled'] else "") + ").")
    w("")
    indep = [v for v, s in summary.items() if s["all"]["slope_s_per_decade"] is not None
             and s["all"]["slope_s_per_decade"] <= thr and s["all"]["not_settled"] == 0]
    diffs = {}
    for v in ("FTSMC+fixed-time reaching", "FTSMC+start on manifold"):
        d = []
        for r in table:
            if r["variant"] != v or r["settle_1e-3"] is None:
                continue
            base = next(b for b in table if b["variant"] == "FTSMC" and b["init"] == r["init"])
            if base["settle_1e-3"] is not None:
                d.append(r["settle_1e-3"] - base["settle_1e-3"])
        diffs[v] = (min(d), max(d)) if d else None
    w("**Which extension makes the settling time independent of the initial state?** "
      + (", ".join(indep) + " (by the criterion above)." if indep else "None by the criterion above.")
      + " Against the paper's FTSMC, over the 26 initial states, the settling time changes by "
      + "; ".join(f"{v}: {d[0]:+.3f} .. {d[1]:+.3f} s" for v, d in diffs.items() if d) + "."
      + " The reaching bound with V0 grows with V0; the V0-free bound of the fixed-time reaching "
        "extension and the absence of a reaching phase with the start on the manifold remove that "
        "growth from the theory; the table shows what the runs do.\n")
    if extra:
        w("## Beyond the study's range\n")
        w("Does the growth stop at some initial error, as a fixed-time bound on the sliding phase would "
          "eventually force? Settling time to 1e-3 rad / first |S| < 1e-3 / docs/model.md reaching bound [s], "
          "larger scales of the paper's x0 (angles far beyond any physical meaning):\n")
        w("| variant | h [s] | " + " | ".join(f"x{s:g}" for s in EXTRA_SCALES) + " |")
        w("|---|---|" + "---|" * len(EXTRA_SCALES))
        for v in EXTRA_VARIANTS:
            for h in EXTRA_STEPS:
                cells = []
                for s in EXTRA_SCALES:
                    m = extra[f"{v}|x{s:g}|h={h:g}"]["metrics"]
                    if not m.get("ok"):
                        cells.append("failed")
                    else:
                        cells.append(f"{_fmt(m['settle_1e-3'])} / {_fmt(m['reach_S_1e-3'])} / {_fmt(m['T_reach_bound'])}")
                w(f"| {v} | {h:g} | " + " | ".join(cells) + " |")
        w("")
        ex_viol = [(k, r["metrics"]) for k, r in extra.items() if r["metrics"].get("reach_S_1e-3") is not None
                   and r["metrics"].get("T_reach_bound") is not None
                   and r["metrics"]["reach_S_1e-3"] > r["metrics"]["T_reach_bound"]]
        w("Reaching slower than the bound here: " + (", ".join(
            f"{k} ({m['reach_S_1e-3']:.3f} s > {m['T_reach_bound']:.3f} s)" for k, m in ex_viol)
            if ex_viol else "none") + ". The bound is for the continuous-time law; the sampled loop "
            "holds U over each step, which matters when the torques are huge.\n")
    w("## Commands\n")
    w("- Everything: `scripts/experiment` (setup, packaging, every run, the plots, this report).")
    w("- One run of the paper scenario: `scripts/cosim --law FTSMC --beta consistent --step 1e-3 --stop 10 "
      "--out results/run.csv --metrics results/run.json` (`--law CSMC`, `--beta printed`, "
      "`--set controller.zeta2=10`, `--set controller.integral_start=on_manifold`, "
      "`--x0 9 -9 -15 15` for the other rows).")
    w("")
    w("## Settings\n")
    w(f"- Study: h = {STUDY_STEP:g} s, consistent betas, t = 0..10 s; scales {', '.join(f'{s:g}' for s in SCALES)} "
      f"of the paper's x0 and {N_RANDOM} random initial states (seed {SEED}: uniform direction in "
      "[-1,1]^4, 2-norm |x0_paper| 10^u, u uniform in [-1, 1.5]).")
    w(f"- Fixed-time reaching: zeta2 = {ZETA2:g}, kappa2 = {KAPPA2:g} (why: see scripts/experiment.py).")
    w("- Start on the manifold: controller parameter integral_start = on_manifold (I_i(0) = -e_i2(0)).")
    w("- Master: scripts/cosim.py, Gauss-Seidel order (plant steps first, controller gets the new "
      "measurement), docs/model.md 'Co-simulation semantics'.")
    path.write_text("\n".join(L) + "\n")


# ------------------------------------------------------------------------------------------

def main(argv=None) -> int:
    global RESULTS
    ap = argparse.ArgumentParser(prog="scripts/experiment", description=__doc__.split("\n")[0])
    ap.add_argument("--plant", default=str(cosim.DEFAULT_PLANT))
    ap.add_argument("--controller", default=str(cosim.DEFAULT_CONTROLLER))
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--steps", type=float, nargs="+", default=[1e-3, 1e-4],
                    help="communication steps of the paper scenario (default 1e-3 1e-4)")
    ap.add_argument("--no-study", action="store_true", help="skip the fixed-time study")
    ap.add_argument("--no-docs", action="store_true", help="do not copy the PNGs into docs/")
    ap.add_argument("--reference-models", action="store_true",
                    help="run the pure-Python models of scripts/reference_model.py instead of the FMUs "
                         "(a check of the master and of the pipeline; slow)")
    ap.add_argument("--results", default=str(RESULTS), help="output directory (default: %(default)s)")
    args = ap.parse_args(argv)
    if args.reference_models:
        args.plant = args.controller = "python"
    RESULTS = Path(args.results)

    t_start = time.perf_counter()
    RESULTS.mkdir(parents=True, exist_ok=True)
    steps = tuple(args.steps)
    paper = run_all(paper_tasks(steps), args.jobs, args.plant, args.controller, "paper scenario")
    h_plot = min(steps)
    files = plot_paper(paper, h_plot, RESULTS)
    study = {}
    table: list[dict[str, Any]] = []
    summary: dict[str, Any] = {}
    if not args.no_study:
        study = run_all(study_tasks(), args.jobs, args.plant, args.controller, "fixed-time study")
        files += plot_study(study, RESULTS)
        table = study_table(study)
        for v in VARIANTS:
            rows = [r for r in table if r["variant"] == v]
            scale_rows = [r for r in rows if r["init"].startswith("scale")]
            peaks = [r["peak_abs_U"] for r in rows if r["peak_abs_U"] is not None]
            reach = [r["reach_S_1e-3"] for r in rows if r["reach_S_1e-3"] is not None]
            summary[v] = {"all": growth(rows), "scales": growth(scale_rows),
                          "max_peak_U": max(peaks) if peaks else None, "max_reach": max(reach) if reach else None}
        extra = run_all(extra_tasks(), args.jobs, args.plant, args.controller, "beyond the study")
    else:
        extra = {}
    runtime = time.perf_counter() - t_start
    metrics = {
        "paper_scenario": {k: v["metrics"] for k, v in paper.items()},
        "study": {"step": STUDY_STEP, "seed": SEED, "zeta2": ZETA2, "kappa2": KAPPA2,
                  "scales": list(SCALES), "table": table, "summary": summary,
                  "fixed_time_reaching_bound": fixed_time_reaching_bound(5.0, 0.9, ZETA2, KAPPA2)},
        "beyond_the_study": [{**r["meta"], **{k: r["metrics"].get(k) for k in
                              ("ok", "message", "settle_1e-3", "reach_S_1e-3", "T_reach_bound", "peak_abs_U")}}
                             for r in extra.values()],
        "runtime_s": runtime,
    }
    (RESULTS / "metrics.json").write_text(to_json(metrics) + "\n")
    if not args.no_study:
        write_report(paper, table, summary, h_plot, runtime, RESULTS / "REPORT.md", extra)
    if not args.no_docs:
        DOCS.mkdir(exist_ok=True)
        for f in files:
            shutil.copy2(f, DOCS / f.name)
    print(f"experiment: done in {runtime:.0f} s; results in {RESULTS}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
