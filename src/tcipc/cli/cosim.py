"""``tcipc-cosim``: one closed-loop run of a plant FMU and a controller FMU, on either engine."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from tcipc.fmi.log import FMIError
from tcipc.fmi.model_exchange import IntegratedPlant
from tcipc.fmi.slave import Slave
from tcipc.paths import DEFAULT_CONTROLLER, DEFAULT_PLANT
from tcipc.sim.master import run_scenario
from tcipc.sim.metrics import compute_metrics, to_json
from tcipc.sim.native import ENGINES, NativePair
from tcipc.sim.scenario import BETA_SETS, EXCHANGE_ORDERS, PAPER_X0, Reference, Scenario


def _parse_assignments(items: Sequence[str], what: str) -> dict[str, dict[str, str]]:
    out: dict[str, dict[str, str]] = {"plant": {}, "controller": {}}
    for item in items or []:
        lhs, sep, rhs = item.partition("=")
        fmu, dot, name = lhs.partition(".")
        if not sep or not dot or fmu not in out or not name:
            raise SystemExit(f"{what} expects plant.NAME=VALUE or controller.NAME=VALUE but was {item!r}")
        out[fmu][name.strip()] = rhs.strip()
    return out


def cosim_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="tcipc-cosim",
        description="Run a controller FMU and a plant FMU in closed loop (FMI 2.0 co-simulation, "
                    "docs/model.md 'Co-simulation semantics').")
    ap.add_argument("--plant", default=str(DEFAULT_PLANT), help="plant FMU (default: %(default)s)")
    ap.add_argument("--controller", default=str(DEFAULT_CONTROLLER), help="controller FMU (default: %(default)s)")
    ap.add_argument("--start", type=float, default=0.0, help="start time [s] (default 0)")
    ap.add_argument("--stop", type=float, default=10.0, help="stop time [s] (default 10)")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step h [s] (default 1e-3)")
    ap.add_argument("--law", choices=("FTSMC", "CSMC"), default="FTSMC")
    ap.add_argument("--beta", choices=tuple(BETA_SETS), default="consistent",
                    help="consistent: beta11=beta21=21/19, beta12=beta22=21/20 (the controller's "
                         "defaults); printed: the paper's print (swapped)")
    ap.add_argument("--x0", type=float, nargs=4, metavar=("THETA1", "DTHETA1", "THETA2", "DTHETA2"),
                    default=None,
                    help="initial plant state, set on the plant's parameters theta1_0, dtheta1_0, "
                         "theta2_0, dtheta2_0 (--map plant.theta1_0=NAME for other names); default: "
                         "the plant's own (for TcipcPlant the paper's, {})".format(" ".join(map(str, PAPER_X0))))
    ap.add_argument("--ref", choices=("zero", "sine"), default="zero",
                    help="references: zero, or yr_i = A_i sin(w_i t) with analytic derivatives")
    ap.add_argument("--ref-amp", type=float, nargs=2, default=[0.1, 0.1], metavar=("A1", "A2"),
                    help="sine amplitudes [rad] (default 0.1 0.1)")
    ap.add_argument("--ref-freq", type=float, nargs=2, default=[1.0, 1.0], metavar=("W1", "W2"),
                    help="sine angular frequencies [rad/s] (default 1 1)")
    ap.add_argument("--set", action="append", default=[], metavar="FMU.NAME=VALUE",
                    help="parameter override by name, e.g. plant.m=12, controller.law=CSMC, "
                         "controller.integral_start=on_manifold (repeatable; applied last)")
    ap.add_argument("--map", action="append", default=[], metavar="FMU.CANONICAL=ACTUAL",
                    help="variable-name mapping, e.g. plant.theta1=phi1 (repeatable)")
    ap.add_argument("--order", choices=tuple(EXCHANGE_ORDERS), default="gauss-seidel")
    ap.add_argument("--engine", choices=ENGINES, default="native",
                    help="native: the Rust master on rust-fmi (tcipc._native); fmpy: the Python master "
                         "on fmpy (the same rows to the bit; --plant-interface me always runs on it)")
    ap.add_argument("--plant-interface", choices=("cs", "me"), default="cs",
                    help="cs: the plant FMU steps itself (co-simulation); me: the master integrates it "
                         "through its Model Exchange interface with scipy's solve_ivp (default cs)")
    ap.add_argument("--plant-solver", default="DOP853",
                    help="solve_ivp method for --plant-interface me; BDF, Radau and LSODA use the "
                         "FMU's Jacobian (default DOP853)")
    ap.add_argument("--plant-rtol", type=float, default=1e-10, help="solve_ivp rtol for --plant-interface me")
    ap.add_argument("--plant-atol", type=float, default=1e-12, help="solve_ivp atol for --plant-interface me")
    ap.add_argument("--tolerance", type=float, default=None, help="tolerance passed to the plant's fmi2SetupExperiment")
    ap.add_argument("--out", default=None, help="trajectory CSV (e.g. results/run.csv)")
    ap.add_argument("--out-every", type=int, default=1, help="write every k-th row to the CSV")
    ap.add_argument("--metrics", default=None, help="metrics JSON (e.g. results/run.json)")
    ap.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    ap.add_argument("--fmi-logging", action="store_true", help="instantiate the FMUs with loggingOn=true")
    return ap


def scenario_from_args(args: argparse.Namespace, sets: dict[str, dict[str, str]]) -> Scenario:
    return Scenario(
        start=args.start, stop=args.stop, step=args.step, law=args.law, beta=args.beta,
        x0=None if args.x0 is None else tuple(args.x0),
        reference=Reference(args.ref, tuple(args.ref_amp), tuple(args.ref_freq)),
        plant_params=sets["plant"], controller_params=sets["controller"], order=args.order,
        tolerance=args.tolerance)


def main(argv: Sequence[str] | None = None) -> int:
    """``tcipc-cosim``: one closed-loop run."""
    args = cosim_parser().parse_args(argv)
    sets = _parse_assignments(args.set, "--set")
    maps = _parse_assignments(args.map, "--map")
    try:
        sc = scenario_from_args(args, sets)
        sc.n_steps()
    except ValueError as exc:
        print(f"cosim: {exc}", file=sys.stderr)
        return 2
    progress = not args.quiet and sys.stderr.isatty() and sc.n_steps() >= 20000
    try:
        if args.engine == "native" and args.plant_interface == "cs":
            with NativePair(args.plant, args.controller, maps["plant"], maps["controller"],
                            args.fmi_logging) as pair:
                res = pair.run(sc)
        elif args.plant_interface == "me":
            plant_fmu: Slave = IntegratedPlant(args.plant, "plant", maps["plant"], args.fmi_logging,
                                        method=args.plant_solver, rtol=args.plant_rtol, atol=args.plant_atol)
        else:
            plant_fmu = Slave(args.plant, "plant", maps["plant"], args.fmi_logging)
        if args.engine == "fmpy" or args.plant_interface == "me":
            with plant_fmu as plant, \
                    Slave(args.controller, "controller", maps["controller"], args.fmi_logging) as ctrl:
                res = run_scenario(plant, ctrl, sc, progress=progress)
    except FMIError as exc:
        print(f"cosim: FMI error: {exc}", file=sys.stderr)
        return 1
    except (KeyError, ValueError, FileNotFoundError) as exc:
        print(f"cosim: {exc.args[0] if exc.args else exc}", file=sys.stderr)
        return 2
    metrics = compute_metrics(res)
    if args.out:
        res.write_csv(args.out, args.out_every)
    if args.metrics:
        Path(args.metrics).parent.mkdir(parents=True, exist_ok=True)
        Path(args.metrics).write_text(to_json(metrics) + "\n")
    if not args.quiet:
        p1, p2 = metrics["pendulum1"], metrics["pendulum2"]
        status = "ok" if res.ok else f"FAILED: {res.message}"
        print(f"{sc.law or '-'} beta={sc.beta} h={sc.step:g} {sc.order} plant {args.plant_interface}: "
              f"{res.n_done} steps in "
              f"{res.wall_time:.2f} s, {status}")
        def g(x: float | None, unit: str = "s") -> str:
            return "never" if x is None else f"{x:.6g} {unit}"

        for i, p in ((1, p1), (2, p2)):
            print(f"  pendulum {i}: |e|<1e-2 after {g(p['settle_1e-2'])}, <1e-3 after {g(p['settle_1e-3'])}, "
                  f"|S|<1e-3 first at {g(p['first_S_below_1e-3'])}, peak |U| {g(p['peak_abs_U'], 'N m')}, "
                  f"final e {g(p['final_e'], 'rad')}")
        if metrics["T_reach_bound"] is not None:
            print(f"  reaching bound T_reach = {metrics['T_reach_bound']:.6g} s (V0 = {metrics['V0']:.6g})")
    return 0 if res.ok else 3


