"""The paper's experiment, reproduced from the two FMUs (``tcipc-experiment``, ``scripts/experiment``).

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

import multiprocessing as mp
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from .cache import PROCESS, PYTHON_MODELS
from .fmu import FMIError
from .master import PAPER_X0, Scenario, run_scenario
from .metrics import compute_metrics, fixed_time_reaching_bound, settle_time
from .plots import log_axes, save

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
# workers: each process instantiates the two FMUs once (tcipc.cache) and resets them between runs
# ------------------------------------------------------------------------------------------
_SOURCES: tuple[str, str] = (PYTHON_MODELS, PYTHON_MODELS)
_ENGINE = "native"


def _init_worker(plant: str, controller: str, engine: str = "native"):
    global _SOURCES, _ENGINE
    _SOURCES = (plant, controller)
    # the pure-Python reference models run on the fmpy master's code only
    _ENGINE = "fmpy" if plant == PYTHON_MODELS else engine


def _run(task: dict[str, Any]) -> dict[str, Any]:
    sc: Scenario = task["scenario"]
    from . import native

    cache = native.PROCESS if _ENGINE == "native" else PROCESS
    pair = cache.get(*_SOURCES)
    out: dict[str, Any] = {"key": task["key"], "meta": task.get("meta", {})}
    try:
        res = pair.run(sc) if _ENGINE == "native" else run_scenario(pair[0], pair[1], sc)
    except FMIError as exc:  # reported as a failed run, not a crash
        cache.drop(*_SOURCES)  # after an FMI error the instances may be unusable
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


def run_all(tasks: list[dict[str, Any]], jobs: int, plant: str, controller: str, label: str,
            engine: str = "native") -> dict[str, Any]:
    from tqdm import tqdm

    t0 = time.perf_counter()
    results: dict[str, Any] = {}
    show = sys.stderr.isatty()
    if jobs <= 1:
        _init_worker(plant, controller, engine)
        it = map(_run, tasks)
        for r in tqdm(it, total=len(tasks), desc=label, disable=not show):
            results[r["key"]] = r
    else:
        ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
        with ctx.Pool(jobs, initializer=_init_worker, initargs=(plant, controller, engine)) as pool:
            for r in tqdm(pool.imap_unordered(_run, tasks), total=len(tasks), desc=label, disable=not show):
                results[r["key"]] = r
    print(f"{label}: {len(tasks)} runs in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return results


# ------------------------------------------------------------------------------------------
# the scenarios
# ------------------------------------------------------------------------------------------

def paper_tasks(steps: tuple[float, ...], results: Path | None = None) -> list[dict[str, Any]]:
    """The paper's scenario at each step; with ``results``, each run's CSV goes there."""
    tasks = []
    for h in steps:
        for law in ("FTSMC", "CSMC"):
            for beta in ("consistent", "printed"):
                key = f"{law}/{beta}/h={h:g}"
                sc = Scenario(stop=10.0, step=h, law=law, beta=beta, x0=PAPER_X0)
                every = max(1, int(round(1e-3 / h)))  # plots and CSV at 1 ms resolution
                task = {"key": key, "scenario": sc, "keep": True, "keep_every": every,
                        "meta": {"law": law, "beta": beta, "step": h}}
                if results is not None:
                    task.update(csv=str(results / f"paper_{law}_{beta}_h{h:g}.csv"), csv_every=every)
                tasks.append(task)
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
    files.append(save(fig, outdir / "fig2_control_inputs.png"))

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
    files.append(save(fig, outdir / "fig3_states.png"))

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
        files.append(save(fig, outdir / fname))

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
    files.append(save(fig, outdir / "ftsmc_vs_csmc_log_error.png"))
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
    log_axes(a1, "initial error |x(0)| (2-norm of [e1, de1, e2, de2])", "time to reach and stay within 1e-3 rad [s]")
    a1.set_ylim(0, 11)
    a1.legend()
    log_axes(a2, "initial error |x(0)|", "peak |U| over the run [N m]", log_y=True)
    fig.suptitle(f"Fixed-time study (h = {STUDY_STEP:g} s): settling time and peak torque")
    files.append(save(fig, outdir / "study_settling_time.png"))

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
    log_axes(ax, "initial error |x(0)|", "reaching time [s]")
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
    files.append(save(fig, outdir / "study_reaching_time.png"))
    return files
