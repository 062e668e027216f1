"""The plant's work-precision on the paper scenario: error against a scipy DOP853 reference
(rtol 1e-13) and RHS evaluations per communication step, for the plant's tolerances 1e-4 ..
1e-12 and for fixed-step classical RK4; writes the plot (docs/work_precision.png) and a JSON.

The runs come from ``tools/bench/src/bin/work_precision.rs`` (the paper's closed loop with the
project's controller; only the plant's integration differs). The reference is the same closed
loop with the controller FMU itself (loaded with fmpy, so the control law is bit for bit the
one of the runs) and the plant of docs/model.md eq. (1) (:mod:`tcipc.sim.oracle`), integrated by
scipy's DOP853 (Hairer's Fortran code, ``scipy.integrate.ode``) at rtol 1e-13, atol 1e-15 over
each communication step with the control held. The error of a run is

    max over the sampled communication points n and components i of
    |x_i(t_n) - x_ref_i(t_n)| / max_n |x_ref_i(t_n)|

(relative to each state's largest magnitude: the states converge to 0, so a pointwise relative
error would be meaningless after convergence). In the sliding phase the sampled sliding-mode
loop amplifies differences of rounding size to about 1e-10 (two RK4 runs with 4 and 8 substeps,
both exact to rounding, differ by that much), so this global error has a floor that says
nothing about the integrator. Hence also the local error: for every sampled communication step,
the run's own state and control at t_n integrated over the step by DOP853 (rtol 1e-13) and
compared with the run's state at t_{n+1}, with the same scaling; its maximum over the steps is
the integrator's error per communication step, free of the loop's sensitivity.

    tcipc-work-precision --controller target/bench/dist/FtsmcController.fmu \
        [--dir target/bench/work_precision] [--plot docs/work_precision.png] [--json FILE]
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from scipy.integrate import ode

from tcipc.sim import oracle
from tcipc.sim.scenario import MEASUREMENTS, PAPER_X0

X0 = list(PAPER_X0)
BAR_RTOL = 1e-8


def rhs(t: float, x: Sequence[float], u1: float, u2: float) -> list[float]:
    """Eq. (1) (:mod:`tcipc.sim.oracle`), paper values, inputs U held, d = 0."""
    return oracle.rhs(t, x, (u1, u2, 0.0, 0.0))


def reference(controller_fmu: str, h: float, steps: int, every: int) -> np.ndarray:
    md = read_model_description(controller_fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    ctrl = FMU2Slave(guid=md.guid, unzipDirectory=extract(controller_fmu),
                     modelIdentifier=md.coSimulation.modelIdentifier, instanceName="controller")
    ctrl.instantiate(loggingOn=False)
    ctrl.setupExperiment(startTime=0.0, stopTime=steps * h)
    ctrl.enterInitializationMode()
    meas = [vr[n] for n in MEASUREMENTS]
    uvr = [vr["U1"], vr["U2"]]
    x = list(X0)
    ctrl.setReal(meas, x)
    u = ctrl.getReal(uvr)
    ctrl.exitInitializationMode()
    r = ode(rhs).set_integrator("dop853", rtol=1e-13, atol=1e-15, nsteps=1_000_000)
    out = [list(x)]
    for n in range(steps):
        t0 = n * h
        r.set_initial_value(x, t0).set_f_params(u[0], u[1])
        x = list(r.integrate((n + 1) * h))
        if not r.successful():
            raise RuntimeError(f"DOP853 failed at t = {t0}")
        ctrl.setReal(meas, x)
        ctrl.doStep(t0, h)
        u = ctrl.getReal(uvr)
        if (n + 1) % every == 0:
            out.append(list(x))
    ctrl.terminate()
    ctrl.freeInstance()
    return np.array(out)


def local_errors(path: Path, h: float, scale: np.ndarray) -> float:
    """Max over the sampled steps of the one-step error against DOP853 from the run's own state."""
    a = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    r = ode(rhs).set_integrator("dop853", rtol=1e-13, atol=1e-15, nsteps=1_000_000)
    worst = 0.0
    for row in a:
        t, x, u, y = row[0], row[1:5], row[5:7], row[7:11]
        r.set_initial_value(x, t).set_f_params(u[0], u[1])
        y_ref = r.integrate(t + h)
        worst = max(worst, float(np.max(np.abs(y - y_ref) / scale)))
    return worst


def load_states(path: Path) -> tuple[np.ndarray, np.ndarray]:
    a = np.loadtxt(path, delimiter=",", skiprows=1)
    return a[:, 0], a[:, 1:]


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--controller", required=True, help="FtsmcController.fmu")
    ap.add_argument("--dir", type=Path, default=Path("target/bench/work_precision"))
    ap.add_argument("--plot", type=Path, default=Path("docs/work_precision.png"))
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)

    results: dict[str, list[dict[str, Any]]] = {}
    for hdir in sorted(args.dir.glob("h*")):
        with open(hdir / "runs.csv", newline="") as f:
            runs = list(csv.DictReader(f))
        t, _ = load_states(hdir / f"states_{runs[0]['run']}.csv")
        h = float(hdir.name[1:])
        every = round((t[1] - t[0]) / h)
        steps = round(t[-1] / h)
        ref_path = hdir / "reference.npy"
        fmu_mtime = Path(args.controller).stat().st_mtime
        if ref_path.exists() and ref_path.stat().st_mtime > fmu_mtime:
            ref = np.load(ref_path)
        else:
            start = time.perf_counter()
            ref = reference(args.controller, h, steps, every)
            np.save(ref_path, ref)
            print(f"h={h:g}: DOP853 reference ({steps} steps) in {time.perf_counter() - start:.1f} s")
        scale = np.max(np.abs(ref), axis=0)
        rows: list[dict[str, Any]] = []
        for r in runs:
            _, x = load_states(hdir / f"states_{r['run']}.csv")
            err = float(np.max(np.abs(x - ref) / scale))
            local = local_errors(hdir / f"steps_{r['run']}.csv", h, scale)
            rows.append({"run": r["run"], "method": r["method"],
                         "rtol": float(r["rtol"]) if r["rtol"] else None,
                         "substeps": int(r["substeps"]) if r["substeps"] else None,
                         "evals_per_step": float(r["evals_per_step"]), "error": err,
                         "local_error": local, "ns_per_step": float(r["ns_per_step"])})
        results[f"{h:g}"] = rows

    # the bar: rtol 1e-8 on the paper scenario (h = 1e-4), no more evaluations than RK4 needs
    paper = results.get("0.0001", [])
    verdict: dict[str, Any] = {}
    plant8 = next((r for r in paper if r["method"] == "plant" and r["rtol"] == BAR_RTOL), None)
    if plant8:
        # the cheapest RK4 whose errors (global and local) are no larger than the plant's,
        # or, if none is, no larger than the bar
        def rk4_need(target_global: float, target_local: float) -> Any:
            ok = [r for r in paper if r["method"] == "rk4" and r["error"] <= target_global
                  and r["local_error"] <= target_local]
            return min((r["evals_per_step"] for r in ok), default=None)
        need_same = rk4_need(plant8["error"], plant8["local_error"])
        need_bar = rk4_need(BAR_RTOL, BAR_RTOL)
        verdict = {"plant_rtol": BAR_RTOL, "plant_error": plant8["error"],
                   "plant_local_error": plant8["local_error"],
                   "plant_evals_per_step": plant8["evals_per_step"],
                   "meets_rtol": plant8["error"] <= BAR_RTOL and plant8["local_error"] <= BAR_RTOL,
                   "rk4_evals_for_same_error": need_same,
                   "rk4_evals_for_bar": need_bar,
                   "no_more_than_rk4": need_bar is not None
                   and plant8["evals_per_step"] <= need_bar}

    for h_label, rows in results.items():
        print(f"h = {h_label}")
        print(f"  {'run':<18} {'RHS/step':>10} {'global err':>11} {'local err':>10}")
        for r in rows:
            print(f"  {r['run']:<18} {r['evals_per_step']:>10.5f} {r['error']:>11.2e} "
                  f"{r['local_error']:>10.2e}")
    if verdict:
        print("bar (h = 1e-4, rtol 1e-8):", json.dumps(verdict))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, len(results), figsize=(6.2 * len(results), 8.4), squeeze=False)
    for col, (h_label, rows) in enumerate(results.items()):
        for row, (key, what) in enumerate((("error", "global error over the 10 s"),
                                           ("local_error", "local error per communication step"))):
            ax = axes[row][col]
            for method, style, label in (("plant", "o-", "plant FMU (adaptive RK4(3)/DOPRI5)"),
                                         ("rk4", "s--", "fixed-step RK4, m substeps")):
                pts = [r for r in rows if r["method"] == method]
                xs = [max(r[key], 1e-17) for r in pts]
                ax.plot(xs, [r["evals_per_step"] for r in pts], style, label=label)
                # one label per group of runs that land on the same point
                groups: list[list[tuple[dict[str, Any], float]]] = []
                for r, xpos in zip(pts, xs):
                    if groups and abs(math.log(xpos / groups[-1][0][1])) < 0.05 and \
                            r["evals_per_step"] == groups[-1][0][0]["evals_per_step"]:
                        groups[-1].append((r, xpos))
                    else:
                        groups.append([(r, xpos)])
                for g in groups:
                    r, xpos = g[0]
                    if method == "plant":
                        first, last = g[0][0]["rtol"], g[-1][0]["rtol"]
                        text = f"rtol {first:.0e}" + (f"..{last:.0e}" if len(g) > 1 else "")
                    else:
                        text = f"m={r['substeps']}"
                    ax.annotate(text, (xpos, r["evals_per_step"]), fontsize=7,
                                textcoords="offset points",
                                xytext=(3, 5 if method == "plant" else -11))
            ax.axvline(BAR_RTOL, color="gray", lw=0.8, ls=":")
            ax.set_xscale("log")
            ax.set_yscale("log", base=2)
            ax.set_xlabel(f"{what} (vs DOP853 rtol 1e-13, relative to state magnitude)", fontsize=8)
            ax.set_ylabel("RHS evaluations per communication step")
            ax.set_title(f"paper closed loop, h = {h_label} s" + (" (paper scenario)" if h_label == "0.0001" else "")
                         + f": {what}", fontsize=9)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    args.plot.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.plot, dpi=110)
    print(f"wrote {args.plot}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"results": results, "bar": verdict}, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
