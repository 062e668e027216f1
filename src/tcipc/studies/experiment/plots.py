"""The experiment's figures: the paper's figures 2-5, FTSMC against CSMC on a log scale, and
the fixed-time study's settling and reaching times against the initial error."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from tcipc.plots import log_axes, save
from tcipc.studies.experiment.design import STUDY_STEP, VARIANTS, ZETA2

if TYPE_CHECKING:
    from tcipc.studies.experiment.run import RunRecord

COLORS = {"CSMC": "tab:red", "FTSMC": "tab:blue", "FTSMC+fixed-time reaching": "tab:green",
          "FTSMC+start on manifold": "tab:purple"}
MARKERS = {"CSMC": "s", "FTSMC": "o", "FTSMC+fixed-time reaching": "^", "FTSMC+start on manifold": "D"}

# ------------------------------------------------------------------------------------------
# plots
# ------------------------------------------------------------------------------------------

def _col(r: RunRecord, name: str) -> np.ndarray:
    return r["data"][:, r["columns"].index(name)]


def plot_paper(paper: dict[str, RunRecord], h: float, outdir: Path) -> list[Path]:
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


def plot_study(study: dict[str, RunRecord], outdir: Path, ft_bound: float | None) -> list[Path]:
    """``ft_bound``: the V0-free reaching bound at the controller's ``zeta``, ``kappa``."""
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
    fx = ft_bound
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
