"""The sweep's figures: settling-time distributions per law, success against the mismatch,
peak torques."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Literal

import numpy as np

from tcipc.studies.sweep.aggregate import SweepRow
from tcipc.studies.sweep.design import LAWS


def plot(rows: Sequence[SweepRow], out_dir: Path, laws: Sequence[str] = LAWS, mismatch: float = 0.2,
         prefix: str = "sweep") -> list[Path]:
    """Settling-time distributions per law, success rate against the parameter mismatch,
    peak |U| distributions. Returns the files written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    colors = {"FTSMC": "tab:blue", "CSMC": "tab:orange"}
    written = []

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    settle: tuple[tuple[Literal["settle_1e-2", "settle_1e-3"], str], ...] = (
        ("settle_1e-2", "1e-2 rad"), ("settle_1e-3", "1e-3 rad"))
    for ax, (key, label) in zip(axes, settle):
        values = [[x for r in rows if r["law"] == law and (x := r[key]) is not None] for law in laws]
        top = max([max(v) for v in values if v] + [1e-3])
        bins = np.linspace(0.0, top, 40)
        for law, v in zip(laws, values):
            never = sum(1 for r in rows if r["law"] == law and r[key] is None)
            ax.hist(v, bins=bins, alpha=0.6, color=colors.get(law), label=f"{law} ({never} never settled)")
        ax.set_xlabel(f"settling time to {label} (both pendulums) [s]")
        ax.set_ylabel("runs")
        ax.legend()
    fig.suptitle(f"Settling time, {len(rows) // max(1, len(laws))} Monte Carlo samples per law")
    fig.tight_layout()
    written.append(out_dir / f"{prefix}_settling.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    dist_top = max([max(r["A1"], r["A2"]) for r in rows] + [1e-9])
    measure: Callable[[SweepRow], float]
    for ax, measure, top, label in (
            (axes[0], lambda r: r["mismatch"], mismatch, "largest plant-parameter mismatch max|f - 1| of m, M, l, k [%]"),
            (axes[1], lambda r: max(r["A1"], r["A2"]), dist_top, "larger disturbance amplitude max(A1, A2) [rad/s^2]")):
        edges = np.linspace(0.0, top, 6)
        centers = 0.5 * (edges[1:] + edges[:-1])
        scale = 100.0 if ax is axes[0] else 1.0
        for law in laws:
            rate = []
            for lo, hi in itertools.pairwise(edges):
                rs = [r for r in rows if r["law"] == law and lo <= measure(r) <= hi + 1e-12]
                rate.append(sum(r["success"] for r in rs) / len(rs) if rs else np.nan)
            ax.plot(scale * centers, 100 * np.array(rate), "o-", color=colors.get(law), label=law)
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
        ax.legend()
    axes[0].set_ylabel("success rate [%]")
    axes[0].set_ylim(-5, 105)
    fig.suptitle("Success: the run completes and max|e| over the tail window is below the bound")
    fig.tight_layout()
    written.append(out_dir / f"{prefix}_success.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6.5, 4))
    # completed runs only: a diverging run's last |U| says nothing about the law
    peaks = [[r["peak_abs_U"] for r in rows if r["law"] == law and r["ok"] and r["peak_abs_U"] is not None]
             for law in laws]
    flat = [x for v in peaks for x in v if x > 0]
    if flat:
        bins = np.geomspace(min(flat), max(flat) * 1.0001, 40)
        for law, v in zip(laws, peaks):
            failed = sum(1 for r in rows if r["law"] == law and not r["ok"])
            ax.hist(v, bins=bins, alpha=0.6, color=colors.get(law),  # type: ignore[arg-type]  # an array is fine
                    label=f"{law} ({failed} runs failed, not shown)")
        ax.set_xscale("log")
    ax.set_xlabel("peak |U| over a completed run (both pendulums) [N.m]")
    ax.set_ylabel("runs")
    ax.legend()
    fig.tight_layout()
    written.append(out_dir / f"{prefix}_peak_u.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)
    return written
