"""The comparison's figures: speed against effort with the Pareto fronts, the states that
settle under each actuator limit, and the settling time against the scale of part 3."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from tcipc.plots import log_axes, save
from tcipc.studies.compare.design import LAWS, Grid

if TYPE_CHECKING:
    from tcipc.studies.compare.aggregate import Comparison

COLORS = {"FTSMC": "tab:blue", "CSMC": "tab:orange"}


def plot(out: Comparison, grid: Grid, outdir: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outdir.mkdir(parents=True, exist_ok=True)
    files = []
    rows = out["rows"]
    fig, axes = plt.subplots(1, 2, figsize=(13, 5))
    for ax, name in zip(axes, ("paper", "random")):
        for law in LAWS:
            rs = [r for r in rows if r["law"] == law and r["states"] == name and r["u_max"] == 0.0]
            ok = [r for r in rs if r["settle_1e-3_worst"] is not None]
            ax.scatter([r["peak_abs_U"] for r in ok], [r["settle_1e-3_worst"] for r in ok], color=COLORS[law],
                       alpha=0.35, s=25, label=f"{law} settings")
            nos = [r for r in rs if r["settle_1e-3_worst"] is None and r["peak_abs_U"] is not None]
            if nos:
                ax.scatter([r["peak_abs_U"] for r in nos], [grid.stop] * len(nos), color=COLORS[law], marker="x",
                           label=f"{law}: not every state settled by t = {grid.stop:g} s")
            f = out["fronts"][name][law]
            if f:
                ax.step([r["peak_abs_U"] for r in f], [r["settle_1e-3_worst"] for r in f], where="post",
                        color=COLORS[law], lw=2, marker="o", label=f"{law} Pareto front")
            for r in rs:
                if r["selection"] == "paper gains" and r["settle_1e-3_worst"] is not None:
                    ax.scatter([r["peak_abs_U"]], [r["settle_1e-3_worst"]], color=COLORS[law], marker="*", s=220,
                               edgecolor="k", zorder=5, label=f"{law} paper gains")
        eq = out["equal_torque"][name]
        if eq:
            ax.axvspan(eq["lo"], eq["hi"], color="gray", alpha=0.1, label="range both fronts cover")
        log_axes(ax, "peak |U| over the state set [N m]", "worst settling time to 1e-3 rad [s]")
        n = len(out["states"][name])
        ax.set_title(f"{'the paper x0' if name == 'paper' else f'{n} random states'}")
        ax.legend(fontsize=7)
    fig.suptitle(f"Speed against effort (h = {grid.step:g} s, t = 0..{grid.stop:g} s)")
    files.append(save(fig, outdir / "comparison_pareto.png"))

    runs2 = out["runs2"]
    paper_runs = [r for r in runs2 if r["selection"] == "paper gains"]
    limits = list(grid.u_max)
    fig, axes = plt.subplots(len(LAWS), len(limits), figsize=(3.2 * len(limits), 6.4), sharex=True, sharey=True,
                             squeeze=False)
    for i, law in enumerate(LAWS):
        for j, u in enumerate(limits):
            ax = axes[i, j]
            runs = [r for r in paper_runs if r["u_max"] == u and r["params"].get("law", "FTSMC") == law]
            yes = [r for r in runs if r["settle_1e-3"] is not None]
            no = [r for r in runs if r["settle_1e-3"] is None]
            ax.scatter([r["x0"][0] for r in yes], [r["x0"][2] for r in yes], color="tab:green", s=18,
                       label="settles (1e-3 rad)")
            ax.scatter([r["x0"][0] for r in no], [r["x0"][2] for r in no], color="tab:red", marker="x", s=22,
                       label="does not")
            ax.set_title(f"{law} paper gains, U_max={u:g}: {len(yes)}/{len(runs)}", fontsize=9)
            ax.grid(alpha=0.3)
            if i == len(LAWS) - 1:
                ax.set_xlabel("theta1_0 [rad]")
            if j == 0:
                ax.set_ylabel("theta2_0 [rad]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"Under an actuator limit: the random states that settle by t = {grid.stop:g} s")
    files.append(save(fig, outdir / "comparison_saturation.png"))

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 5))
    for s in out["ft_summary"]:
        ft = sorted((r for r in out["ft_rows"] if r["candidate"] == s["candidate"]), key=lambda r: r["scale"])
        x = [r["scale"] for r in ft]
        y = [r["settle_1e-3"] if r["settle_1e-3"] is not None else np.nan for r in ft]
        line, = a1.plot(x, y, "o-", label=s["candidate"])
        bad = [r["scale"] for r in ft if r["settle_1e-3"] is None]
        if bad:
            a1.scatter(bad, [grid.ft_stop] * len(bad), marker="x", color=line.get_color())
        a2.plot(x, [r["peak_abs_U"] if r["ok"] and r["peak_abs_U"] else np.nan for r in ft], "o-",
                color=line.get_color(), label=s["candidate"])
    log_axes(a1, "scale of the paper's x0", "settling time to 1e-3 rad [s] (x: not settled or failed)")
    a1.legend(fontsize=7)
    log_axes(a2, "scale of the paper's x0", "peak |U| [N m] (completed runs)", log_y=True)
    fig.suptitle(f"Fixed time, in fact? (h = {grid.ft_step:g} s, t = 0..{grid.ft_stop:g} s)")
    files.append(save(fig, outdir / "fixed_time.png"))
    return files


