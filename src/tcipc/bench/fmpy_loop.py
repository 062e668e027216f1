"""The paper's closed loop through fmpy's FMU2Slave, against the same loop over a do-nothing FMU.

Runs the loop of ``tools/bench/src/closed_loop.rs`` (docs/model.md scenario, 10 s at h = 1e-4: 100,000
communication steps, Gauss-Seidel order, six calls per step)::

    plant.doStep(t_n, h); y = plant.getReal(theta1, dtheta1, theta2, dtheta2)
    controller.setReal(theta1, dtheta1, theta2, dtheta2 <- y); controller.doStep(t_n, h)
    U = controller.getReal(U1, U2); plant.setReal(U1, U2 <- U)

with fmpy's public ``FMU2Slave`` methods (``doStep``, ``getReal``, ``setReal``: each builds its
ctypes arrays and checks the status, as any fmpy user's loop does), over

* the two FMUs of the project (``TcipcPlant``, ``FtsmcController``), and
* two instances of ``NullFmu`` (``tools/bench/null-fmu``: built with the same FMI layer, its step does
  nothing) called with exactly the same argument shapes (set 2 / get 4 on the "plant", set 4 /
  get 2 on the "controller"): the fmpy floor, i.e. what fmpy, ctypes and the layer's guard cost.

The two loops alternate round by round (in one process), so that the ratio holds on a loaded
machine. Prints medians, spreads and the per-round ratios; ``--json`` writes them.

    tcipc-bench-fmpy --plant dist/TcipcPlant.fmu \
        --controller dist/FtsmcController.fmu --null target/bench/dist/NullFmu.fmu \
        [--steps 100000] [--rounds 3] [--json target/bench/fmpy.json]
"""

from __future__ import annotations

import argparse
import gc
import json
import statistics
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

H = 1e-4
MEASUREMENTS = ["theta1", "dtheta1", "theta2", "dtheta2"]


class Fmu:
    """An extracted FMU and its value references by name."""

    def __init__(self, path: str) -> None:
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}

    def slave(self, name: str) -> FMU2Slave:
        s = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                      modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        s.instantiate(visible=False, loggingOn=False)
        return s


class Loop:
    """One closed loop's two instances and the value references of its six calls."""

    def __init__(self, plant: Fmu, controller: Fmu, null: bool, steps: int) -> None:
        if null:
            pv, cv = plant.vr, controller.vr
            self.meas_p = [pv[f"y{i}"] for i in range(4)]
            self.meas_c = [cv[f"u{i}"] for i in range(4)]
            self.u_c = [cv["y0"], cv["y1"]]
            self.u_p = [pv["u0"], pv["u1"]]
        else:
            self.meas_p = [plant.vr[n] for n in MEASUREMENTS]
            self.meas_c = [controller.vr[n] for n in MEASUREMENTS]
            self.u_c = [controller.vr["U1"], controller.vr["U2"]]
            self.u_p = [plant.vr["U1"], plant.vr["U2"]]
        self.plant = plant.slave("plant")
        self.controller = controller.slave("controller")
        for s in (self.plant, self.controller):
            s.setupExperiment(startTime=0.0, stopTime=steps * H)
            s.enterInitializationMode()
        y = self.plant.getReal(self.meas_p)
        self.controller.setReal(self.meas_c, y)
        u = self.controller.getReal(self.u_c)
        self.plant.setReal(self.u_p, u)
        self.plant.exitInitializationMode()
        self.controller.exitInitializationMode()

    def run(self, steps: int) -> tuple[float, list[float]]:
        p, c = self.plant, self.controller
        p_step, p_get, p_set = p.doStep, p.getReal, p.setReal
        c_step, c_get, c_set = c.doStep, c.getReal, c.setReal
        meas_p, meas_c, u_c, u_p = self.meas_p, self.meas_c, self.u_c, self.u_p
        h = H
        y: list[float] = []
        gc.disable()
        try:
            start = time.perf_counter()
            for n in range(steps):
                t = n * h
                p_step(t, h)
                y = p_get(meas_p)
                c_set(meas_c, y)
                c_step(t, h)
                u = c_get(u_c)
                p_set(u_p, u)
            elapsed = time.perf_counter() - start
        finally:
            gc.enable()
        return elapsed, y

    def close(self) -> None:
        for s in (self.plant, self.controller):
            s.terminate()
            s.freeInstance()


def spread(xs: list[float]) -> dict[str, Any]:
    return {"median": statistics.median(xs), "min": min(xs), "max": max(xs), "values": xs}


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--plant", required=True)
    ap.add_argument("--controller", required=True)
    ap.add_argument("--null", required=True, help="NullFmu.fmu (tools/bench/null-fmu)")
    ap.add_argument("--steps", type=int, default=100_000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)

    plant, controller, null = Fmu(args.plant), Fmu(args.controller), Fmu(args.null)
    ways = {"ours": (plant, controller, False), "null": (null, null, True)}
    times: dict[str, list[float]] = {"ours": [], "null": []}
    final = None
    # One short warm-up of each (imports, first calls), not counted.
    for name, (a, b, is_null) in ways.items():
        loop = Loop(a, b, is_null, args.steps)
        loop.run(min(1000, args.steps))
        loop.close()
    for r in range(args.rounds):
        order = ["ours", "null"] if r % 2 == 0 else ["null", "ours"]
        for name in order:
            a, b, is_null = ways[name]
            loop = Loop(a, b, is_null, args.steps)
            t, y = loop.run(args.steps)
            loop.close()
            times[name].append(t)
            if name == "ours":
                final = y
    ratios = [o / n for o, n in zip(times["ours"], times["null"])]
    result = {
        "steps": args.steps,
        "h": H,
        "rounds": args.rounds,
        "fmpy": __import__("fmpy").__version__,
        "python": sys.version.split()[0],
        "final_state": final,
        "ours_s": spread(times["ours"]),
        "null_s": spread(times["null"]),
        "ratio_ours_over_null": spread(ratios),
        "ours_steps_per_s": args.steps / statistics.median(times["ours"]),
        "null_steps_per_s": args.steps / statistics.median(times["null"]),
    }
    print(f"fmpy {result['fmpy']} FMU2Slave closed loop, {args.steps} steps at h = {H}, "
          f"{args.rounds} rounds (alternating), final state {final}")
    print(f"{'loop':<28} {'median s':>10} {'min s':>10} {'max s':>10} {'steps/s':>10} {'us/step':>9}")
    for name, label in (("ours", "TcipcPlant + FtsmcController"), ("null", "NullFmu x 2 (floor)")):
        s = result[f"{name}_s"]
        print(f"{label:<28} {s['median']:>10.3f} {s['min']:>10.3f} {s['max']:>10.3f} "
              f"{args.steps / s['median']:>10.0f} {s['median'] / args.steps * 1e6:>9.2f}")
    q = result["ratio_ours_over_null"]
    print(f"ratio ours / null: median {q['median']:.3f} (min {q['min']:.3f}, max {q['max']:.3f})")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(result, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
