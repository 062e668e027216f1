"""Plots and the results/REPORT.md section of the robustness study (:mod:`tcipc.studies.robustness`),
from its rows only (:class:`tcipc.studies.robustness.metrics.Row`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from tcipc.plots import log_axes, save
from tcipc.studies.robustness.metrics import Row, finite
from tcipc.table import significant

#: The bars the study reads against: max_e below MAX_E_BAR rad and tv_u1 below TV_BAR N m/s.
MAX_E_BAR = 1e-4
TV_BAR = 100.0
EFFECTS = ("sample_period", "noise", "delay", "mismatch", "disturbance")
SWEPT = {"sample_period": "sample period h [s]", "noise": "noise sigma [rad] (10 sigma on the rates)",
         "delay": "input delay d [samples of 1 ms]"}
UNITS = {"sample_period": "s", "noise": "rad", "delay": "samples"}
COLORS = ("tab:blue", "tab:red", "tab:orange")
SECTION = "## Robustness: sampling, noise, delay, mismatch, disturbance"
BEGIN, END = "<!-- robustness: begin -->", "<!-- robustness: end -->"


def label(r: Row) -> str:
    return r.law if r.lam is None else f"{r.law} lambda={r.lam:g}"


def law_labels(rows: Sequence[Row]) -> list[str]:
    return list(dict.fromkeys(label(r) for r in rows))


def levels(rows: Sequence[Row], effect: str) -> list[str]:
    return list(dict.fromkeys(r.level for r in rows if r.effect == effect))


def cell(rows: Sequence[Row], law: str, effect: str, level: str) -> list[Row]:
    """The runs of one law at one level (the three seeds for noise)."""
    return [r for r in rows if label(r) == law and r.effect == effect and r.level == level]


def worst(runs: Sequence[Row], metric: str) -> float:
    """The largest value over the runs (seeds); inf when any run failed."""
    vals = [getattr(r, metric) for r in runs]
    return max(v if finite(v) else np.inf for v in vals) if vals else np.nan


def meets_bars(runs: Sequence[Row], chattering: bool = True) -> bool:
    """max_e below its bar, and (``chattering``) tv_u1 below its bar, in every run."""
    return worst(runs, "max_e") < MAX_E_BAR and (not chattering or worst(runs, "tv_u1") < TV_BAR)


def largest_within_bars(rows: Sequence[Row], law: str, effect: str, chattering: bool = True) -> str | None:
    """The largest level up to which every level (and seed) meets the bars; None if the first
    does not."""
    best = None
    for level in sorted(levels(rows, effect), key=float):
        if not meets_bars(cell(rows, law, effect, level), chattering):
            break
        best = level
    return best


def lowest(rows: Sequence[Row], effect: str, level: str, metric: str) -> str:
    laws = law_labels(rows)
    vals = [worst(cell(rows, law, effect, level), metric) for law in laws]
    return laws[int(np.argmin(vals))]


# ------------------------------------------------------------------------------------------
# plots
# ------------------------------------------------------------------------------------------

def plot_effects(rows: Sequence[Row], outdir: Path) -> list[Path]:
    """Chattering (tv_u1) and error (max_e) against h, sigma and d, log-log, one line per law
    (noise: the worst of the seeds, the others as dots)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullLocator

    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    for j, effect in enumerate(SWEPT):
        for law, color in zip(law_labels(rows), COLORS):
            lv = sorted(levels(rows, effect), key=float)
            x = np.array([float(v) for v in lv])
            for i, (metric, bar) in enumerate((("tv_u1", TV_BAR), ("max_e", MAX_E_BAR))):
                ax = axes[i, j]
                y = [worst(cell(rows, law, effect, v), metric) for v in lv]
                ax.plot(x, y, "o-", color=color, label=law)
                if effect == "noise":
                    for v in lv:
                        runs = cell(rows, law, effect, v)
                        ax.plot([float(v)] * len(runs), [getattr(r, metric) for r in runs], ".", color=color, alpha=0.5)
                ax.axhline(bar, color="gray", ls="--", lw=0.8)
        for i, ylabel in enumerate(("chattering tv_u1 [N m/s]", "max |theta_i|, 5..10 s [rad]")):
            ax = axes[i, j]
            log_axes(ax, SWEPT[effect], ylabel, log_y=True)
            # no minor ticks on the decades-wide y axes: they would cost seconds of layout, and show little
            ax.yaxis.set_minor_locator(NullLocator())
    axes[0, 1].legend(loc="lower right")
    fig.suptitle("Robustness: the paper scenario, each effect alone at h = 1e-3 s unless h is swept "
                 "(dashed: the bars 100 N m/s and 1e-4 rad)")
    return [save(fig, outdir / "robustness_effects.png")]


def plot_trace(traces: Mapping[str, np.ndarray], h: float, outdir: Path) -> Path:
    """U_1(t) over the trace window for each law at the sample period ``h``, held over each step."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(traces), 1, figsize=(9, 2.4 * len(traces)), sharex=True)
    for ax, (law, tr), color in zip(np.atleast_1d(axes), traces.items(), COLORS):
        ax.step(tr[:, 0], tr[:, 1], where="post", color=color)
        ax.set_ylabel(f"U_1 [N m]\n{law}")
        ax.grid(True, alpha=0.3)
    np.atleast_1d(axes)[-1].set_xlabel("t [s]")
    fig.suptitle(f"Applied U_1 at h = {h:g} s")
    return save(fig, outdir / f"robustness_u1_h{h:g}.png")


# ------------------------------------------------------------------------------------------
# the report's section
# ------------------------------------------------------------------------------------------

def table(rows: Sequence[Row], metrics: Sequence[tuple[str, str]] = (("max_e", "max_e [rad]"),
                                                                      ("tv_u1", "tv_u1 [N m/s]"))) -> list[str]:
    """One line per effect and level, for each law each metric (noise: the worst seed)."""
    laws = law_labels(rows)
    head = ["effect", "level"] + [f"{law} {name}" for law in laws for _, name in metrics]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for effect in EFFECTS:
        for level in levels(rows, effect):
            vals = [significant(worst(cell(rows, law, effect, level), m)) for law in laws for m, _ in metrics]
            out.append(f"| {effect} | {level} | " + " | ".join(vals) + " |")
    return out


def answers(rows: Sequence[Row]) -> list[str]:
    """The study's questions answered from the rows, as Markdown lines."""
    laws = law_labels(rows)
    out = [("Which law keeps its error and its chattering lower (at how many of the effect's levels; "
           "noise: the worst of the three seeds):"), ""]
    for effect in EFFECTS:
        lv = levels(rows, effect)
        parts = []
        for metric, name in (("max_e", "error"), ("tv_u1", "chattering")):
            wins = [lowest(rows, effect, v, metric) for v in lv]
            counts = ", ".join(f"{law} {wins.count(law)}" for law in laws if wins.count(law))
            parts.append(f"lowest {name}: {counts} (of {len(lv)})")
        out.append(f"- **{effect}**: " + "; ".join(parts) + ".")
    out += ["", (f"Up to which level each law keeps max_e < {MAX_E_BAR:g} rad and tv_u1 < {TV_BAR:g} N m/s "
            "(at that level and every smaller one; none: not even at the smallest):"), ""]
    for effect in SWEPT:
        parts = []
        for law in laws:
            both = largest_within_bars(rows, law, effect)
            alone = largest_within_bars(rows, law, effect, chattering=False)
            parts.append(f"{law} {both + ' ' + UNITS[effect] if both else 'none'} "
                         f"(max_e alone: {alone + ' ' + UNITS[effect] if alone else 'none'})")
        out.append(f"- **{effect}**: " + "; ".join(parts) + ".")
    nominal = {law: cell(rows, law, "sample_period", levels(rows, "sample_period")[0]) for law in laws}
    out += ["", "The disturbance d_1 = d_2 = 2 sin 3t + 1 rad/s^2:", ""]
    for law in laws:
        r = cell(rows, law, "disturbance", levels(rows, "disturbance")[0])[0]
        n = nominal[law][0]
        rejects = r.max_e is not None and r.max_e < MAX_E_BAR
        out.append(f"- {law}: {'rejects it' if rejects else 'does not reject it'}: the error left over 5..10 s "
                   f"is rms {significant(r.rms_e)} rad, max {significant(r.max_e)} rad (undisturbed: max {significant(n.max_e)} rad), "
                   f"settled to 1e-3 rad {'at ' + significant(r.settle, 3) + ' s' if r.settle is not None else 'never'}, "
                   f"tv_u1 {significant(r.tv_u1)} N m/s, peak |U| {significant(r.peak_u, 3)} N m.")
    failed = [r for r in rows if r.status != "ok"]
    out += ["", f"Runs that did not end ok: {len(failed)}" + (": " + ", ".join(
        f"{label(r)} {r.effect} {r.level} ({r.status})" for r in failed) if failed else ".")]
    return out


def _at(rows: Sequence[Row], law: str, effect: str, level: str, metric: str) -> str:
    return significant(worst(cell(rows, law, effect, level), metric))


def reading(rows: Sequence[Row], csmc: Mapping[str, float]) -> list[str]:
    """What surprised, and where the paper's claims carry over, with the rows' figures (a
    missing row reads as -); ``csmc``: the CSMC's defaults ``zeta``, ``phi`` and its input
    scale ``cml2`` = c m l^2 (N m per rad/s^2)."""
    zeta, phi = csmc["zeta"], csmc["phi"]
    ft, c3, c12 = (law_labels(rows) + ["-", "-", "-"])[:3]
    dist = "2 sin 3t + 1"

    def at(law: str, effect: str, level: str, metric: str = "tv_u1") -> str:
        return _at(rows, law, effect, level, metric)

    h_ft = largest_within_bars(rows, ft, "sample_period", chattering=False)
    return [
        "What surprised:", "",
        ("- **Sampling and delay make the CSMC chatter, not the FTSMC.** At h = 5 ms tv_u1 is "
        f"{at(c3, 'sample_period', '0.005')} and {at(c12, 'sample_period', '0.005')} N m/s for the CSMCs against "
        f"{at(ft, 'sample_period', '0.005')} for the FTSMC; with a delay of 5 samples {at(c3, 'delay', '5')} and "
        f"{at(c12, 'delay', '5')} against {at(ft, 'delay', '5')}. The CSMC's boundary layer sat(s/phi) is a gain "
        f"zeta/phi = {zeta / phi:g} 1/s (the defaults zeta = {zeta:g}, phi = {phi:g}), more than a loop sampled at "
        f"5 ms or delayed by 5 ms can hold: U_1 becomes a square wave of +-zeta c m l^2 = "
        f"+-{zeta * csmc['cml2']:g} N m at half the sample rate "
        "(robustness_u1_h0.01.png). The FTSMC has no switching element (zeta sig^0.9(S) is continuous) and degrades "
        "smoothly, although fractional powers are often said to make finite-time laws chatter more."),
        (f"- **Noise breaks the chattering bar at once.** At sigma = 1e-5 rad tv_u1 is {at(ft, 'noise', '1e-05')}, "
        f"{at(c3, 'noise', '1e-05')} and {at(c12, 'noise', '1e-05')} N m/s; the FTSMC's is the lowest at every "
        f"sigma, its error is not: max_e {at(ft, 'noise', '0.0001', 'max_e')} rad against "
        f"{at(c12, 'noise', '0.0001', 'max_e')} (CSMC lambda=12) at sigma = 1e-4."),
        (f"- **m and M 20 % off change almost nothing** (FTSMC max_e {at(ft, 'mismatch', 'm,M x0.8', 'max_e')} and "
        f"{at(ft, 'mismatch', 'm,M x1.2', 'max_e')} rad, nominal {at(ft, 'sample_period', '0.001', 'max_e')}): "
        "scaled alike they keep c and m/M, and the coupling term scales with 1/m as the input gain does, so only the "
        "loop gain moves. k x2 hurts: the coupling it leaves uncancelled acts as a disturbance, "
        f"{at(ft, 'mismatch', 'k x2', 'max_e')} rad (FTSMC), {at(c3, 'mismatch', 'k x2', 'max_e')} and "
        f"{at(c12, 'mismatch', 'k x2', 'max_e')} rad (CSMCs)."),
        (f"- **Under the disturbance the CSMC with lambda = 12 leaves the least error** "
        f"({at(c12, 'disturbance', dist, 'max_e')} rad, the FTSMC {at(ft, 'disturbance', dist, 'max_e')}); tv_u1 "
        "there is the torque that cancels d, the same for every law, not chattering."),
        "",
        ("Where the paper's claims carry over: the FTSMC's faster convergence and lower error than the CSMC's hold "
        f"under sampling (max_e < 1e-4 rad up to h = {h_ft} s), input delay and mismatch, with far less chattering "
        "under sampling and delay. Where they do not: convergence to zero becomes a floor set by the effect; under "
        "noise its error is no lower than the CSMC's; and the paper's law, whose proof assumes exact cancellation "
        "and no disturbance, does not reject a matched disturbance (the CSMC does not either: its boundary layer "
        "bounds the error by about phi max|d| / (zeta lambda))."),
    ]


def section(rows: Sequence[Row], seconds: float, csmc: Mapping[str, float]) -> str:
    """The report's section (``csmc``: as for :func:`reading`)."""
    lines = [SECTION, "",
             (f"`tcipc-robustness` (also in `scripts/experiment`): {len(rows)} runs in {seconds:.1f} s; every row "
             "in `results/robustness.csv`, the plots `robustness_effects.png` (chattering and error against h, "
             "sigma and d) and `robustness_u1_h0.01.png`. The paper scenario, each effect alone at h = 1e-3 s "
             "(unless h is swept); the metrics on the samples t_n = n h, the error on 5 <= t_n <= 10 s."), ""]
    lines += answers(rows) + [""] + reading(rows, csmc)
    lines += ["", "max_e and tv_u1 by effect and level (-: no value, the run did not end ok):", ""] + table(rows)
    lines += ["", ("peak |U| after 0.1 s [N m] and settling to 1e-3 rad [s] under mismatch and disturbance "
              "(-: never settled, or the run did not end ok):"), ""]
    lines += table([r for r in rows if r.effect in ("mismatch", "disturbance")],
                   (("peak_u", "peak_u"), ("settle", "settle")))
    return "\n".join(lines) + "\n"


def write_section(path: Path, section: str) -> None:
    """Puts ``section``, between its markers, into the report at ``path``: in place of an
    earlier one, else at the end; the rest of the report stays as it is."""
    text = path.read_text() if path.is_file() else ""
    new = f"{BEGIN}\n{section}{END}\n"
    if BEGIN in text and END in text:
        head, rest = text.split(BEGIN, 1)
        text = head + new + rest.split(END, 1)[1].lstrip("\n")
    else:
        text = (text.rstrip("\n") + "\n\n" if text else "") + new
    path.write_text(text)
