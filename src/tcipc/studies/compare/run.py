"""The comparison's runs on Dask: a batch of run specs on a worker's FMU instances (either
engine), the specs submitted in batches, and the three parts put together into rows."""

from __future__ import annotations

import json
import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from distributed import Client, Future
    from typing_extensions import Unpack  # typing has it from Python 3.11 on

from tcipc.dask.client import batches, gather, ship_code, shipped
from tcipc.dask.workers import PLUGIN, FmuCachePlugin, worker_cache, worker_native_cache
from tcipc.fmi import FMIError, Slave
from tcipc.fmi.cache import source_key
from tcipc.fmi.description import start_values
from tcipc.sim.master import ClosedLoop, run_scenario
from tcipc.sim.metrics import RunMetrics, failed_run, run_metrics
from tcipc.sim.scenario import PAPER_X0, Result, Scenario
from tcipc.studies.compare.aggregate import (
    CompareRun,
    Comparison,
    FixedTimeRow,
    PartStats,
    aggregate,
    equal_torque,
    fixed_time_summary,
    pareto_front,
)
from tcipc.studies.compare.design import (
    FALLEN,
    LAWS,
    THETA_BOX,
    Grid,
    Setting,
    Spec,
    SpecExtras,
    candidate_params,
    gain_settings,
    paper_setting,
    random_states,
)


def run_until_fallen(plant: Slave, controller: Slave, sc: Scenario, fallen: float | None) -> Result:
    """One run, ended as failed once an angle error exceeds ``fallen`` rad (checked every
    0.25 s): a pendulum that far over is not caught again within the torque limits studied,
    and the plant's own divergence check would take far longer to stop the run."""
    if fallen is None:
        return run_scenario(plant, controller, sc)
    t_wall = time.perf_counter()
    loop = ClosedLoop(plant, controller, sc)
    loop.initialize()
    cols = [loop.columns.index(n) for n in ("e1", "e2")]
    chunk = max(1, round(0.25 / sc.step))
    while loop.ok and loop.n < loop.N:
        loop.advance(loop.n + chunk)
        worst = float(np.max(np.abs(loop.data[max(0, loop.n - chunk):loop.n + 1, cols])))
        if loop.ok and worst > fallen:
            loop.ok = False
            loop.message = f"fallen: an angle error beyond {fallen:g} rad by t = {loop.data[loop.n, 0]:.6g} s"
    loop.finish()
    return loop.result(wall_time=time.perf_counter() - t_wall)


def run_batch(specs: Sequence[Spec], plant_fmu: bytes, controller_fmu: bytes,
              engine: str = "native") -> list[CompareRun]:
    """Runs each spec (``params``, ``x0``, ``stop``, ``step``) on this worker's FMU instances (a
    Dask task), on the ``native`` or the ``fmpy`` engine (the same rows); returns the spec with
    the run's metrics."""
    cache: Any = worker_native_cache() if engine == "native" else worker_cache()
    key = source_key(plant_fmu, controller_fmu)
    out: list[CompareRun] = []
    for spec in specs:
        pair = cache.get(plant_fmu, controller_fmu, key)
        sc = Scenario(stop=spec["stop"], step=spec["step"], law=None, beta=None, x0=tuple(spec["x0"]),
                      controller_params=dict(spec["params"]))
        t_wall = time.perf_counter()
        try:
            m: RunMetrics = (pair.metrics(sc, 0.5 * spec["stop"], fallen=spec.get("fallen")) if engine == "native"
                 else run_metrics(run_until_fallen(pair[0], pair[1], sc, spec.get("fallen")), tail=0.5 * spec["stop"]))
        except FMIError as exc:
            cache.drop(plant_fmu, controller_fmu, key)
            m = failed_run(str(exc).replace("\n", " ")[:300])
        out.append({**spec, **m, "wall_s": time.perf_counter() - t_wall})
    return out


def run_specs(specs: list[Spec], client: Client, plant_bytes: bytes, ctrl_bytes: bytes,
              fmus: list[Future[bytes]], label: str,
              progress: bool, ship: bool, engine: str = "native") -> list[CompareRun]:
    """The specs on the Dask client, in batches; results in the order of ``specs``."""
    threads = max(1, sum(client.nthreads().values()))
    indexed: list[Spec] = [{**s, "index": i} for i, s in enumerate(specs)]
    # the longest runs first, so that the last batches are short ones
    indexed.sort(key=lambda s: -s["stop"] / s["step"])
    size = max(1, math.ceil(len(indexed) / (6 * threads)))
    task = shipped(run_batch) if ship else run_batch
    futures = [client.submit(task, b, fmus[0], fmus[1], engine, pure=False) for b in batches(indexed, size)]
    got = gather(futures, len(specs), progress, desc=label)
    got.sort(key=lambda r: r.get("index", -1))
    if [r.get("index") for r in got] != list(range(len(specs))):
        raise RuntimeError(f"expected {len(specs)} runs but got {len(got)}")
    return got


def run_comparison(grid: Grid, *, client: Client, plant: Path, controller: Path, progress: bool = False,
                   ship: bool = False, engine: str = "native") -> Comparison:
    """Parts 1-3 on the client, on the ``native`` or the ``fmpy`` engine (``ship`` needs
    ``fmpy``: the native engine comes with the installed package); returns the rows, the
    fronts and the timings."""
    if ship and engine == "native":
        raise ValueError("--ship-code sends the Python code only: it runs with --engine fmpy")
    defaults = start_values(controller)
    settings = gain_settings(grid, defaults)
    for law in LAWS:
        if not any(s.paper and s.law == law for s in settings):
            settings.append(paper_setting(law))
    rnd = random_states(grid.n_random)
    state_sets: dict[str, list[tuple[float, float, float, float]]] = {"paper": [PAPER_X0], "random": rnd}

    if ship:
        ship_code()
    client.register_plugin(FmuCachePlugin(), name=PLUGIN)
    plant_bytes, ctrl_bytes = Path(plant).read_bytes(), Path(controller).read_bytes()
    key = source_key(plant_bytes, ctrl_bytes)[:16]
    fmus = [client.submit(bytes, data, key=f"tcipc-fmu-{name}-{key}")
            for name, data in (("plant", plant_bytes), ("controller", ctrl_bytes))]

    def spec(part: int, setting: Setting, u_max: float, states: str, i: int, x0: Sequence[float], stop: float,
             step: float, **extra: Unpack[SpecExtras]) -> Spec:
        params = dict(setting.params)
        if u_max:
            params["U_max"] = float(u_max)
        return {"part": part, "setting": setting.key(), "u_max": u_max, "states": states, "i": i,
                "x0": list(x0), "params": params, "stop": stop, "step": step, **extra}

    # part 1 and part 3 together (they are independent), then part 2 from part 1's rows
    specs1 = [spec(1, s, 0.0, name, i, x0, grid.stop, grid.step, fallen=FALLEN)
              for s in settings for name, xs in state_sets.items() for i, x0 in enumerate(xs)]
    candidates: list[tuple[str, float, float, dict[str, Any]]] = [("paper FTSMC", defaults["beta12"], 1.0, {})]
    for b2, bf in grid.candidates:
        candidates.append((f"beta_i2={b2:g}, B x{bf:g}, both extensions", b2, bf, candidate_params(b2, bf, defaults)))
    cand_settings = {name: Setting("FTSMC", name, p) for name, _, _, p in candidates}
    specs3 = [spec(3, cand_settings[name], 0.0, "scale", j, tuple(s * v for v in PAPER_X0), grid.ft_stop,
                   grid.ft_step, candidate=name, beta_i2=b2, beta_i1=b2 / (2 - b2), B_factor=bf, scale=s)
              for name, b2, bf, _ in candidates for j, s in enumerate(grid.scales)]
    t0 = time.perf_counter()
    runs13 = run_specs(specs1 + specs3, client, plant_bytes, ctrl_bytes, fmus, "parts 1 and 3", progress, ship, engine)
    t1 = time.perf_counter()
    runs1, runs3 = runs13[:len(specs1)], runs13[len(specs1):]

    by_setting = {s.key(): s for s in settings}
    rows = []
    for s in settings:
        for name in state_sets:
            rs = [r for r in runs1 if r["setting"] == s.key() and r["states"] == name]
            rows.append(aggregate(rs, s, 0.0, name, "paper gains" if s.paper else ""))
    fronts = {name: {law: pareto_front([r for r in rows if r["law"] == law and r["states"] == name
                                        and r["u_max"] == 0.0]) for law in LAWS} for name in state_sets}

    # part 2: per limit and law, the best setting within it (random states) and the paper's gains
    chosen: list[tuple[Setting, float, str]] = []
    for u in grid.u_max:
        for law in LAWS:
            best, best_worst = None, math.inf
            for r in fronts["random"][law]:
                peak, worst = r["peak_abs_U"], r["settle_1e-3_worst"]
                assert peak is not None and worst is not None  # a front's rows have both
                if peak <= u and (best is None or worst < best_worst):
                    best, best_worst = r, worst
            if best is not None:
                chosen.append((by_setting[best["params"]], u, f"best within U_max={u:g}"))
            paper = next(s for s in settings if s.paper and s.law == law)
            if best is None or by_setting[best["params"]] is not paper:
                chosen.append((paper, u, "paper gains"))
    specs2 = [spec(2, s, u, "random", i, x0, grid.stop, grid.step, selection=sel, fallen=FALLEN)
              for s, u, sel in chosen for i, x0 in enumerate(rnd)]
    t2 = time.perf_counter()
    runs2 = run_specs(specs2, client, plant_bytes, ctrl_bytes, fmus, "part 2", progress, ship, engine) if specs2 else []
    t3 = time.perf_counter()
    for s, u, sel in chosen:
        rs = [r for r in runs2 if r["setting"] == s.key() and r["u_max"] == u and r["selection"] == sel]
        rows.append(aggregate(rs, s, u, "random", sel))

    ft_rows: list[FixedTimeRow] = [
               {"candidate": r["candidate"], "beta_i2": r["beta_i2"], "beta_i1": r["beta_i1"],
                "B_factor": r["B_factor"], "params": json.dumps(r["params"], sort_keys=True), "scale": r["scale"],
                "theta1_0": r["x0"][0], "dtheta1_0": r["x0"][1], "theta2_0": r["x0"][2], "dtheta2_0": r["x0"][3],
                "ok": r["ok"], "settle_1e-3": r["settle_1e-3"], "settle_1e-2": r["settle_1e-2"],
                "peak_abs_U": r["peak_abs_U"], "steps": r["steps"], "stop": r["stop"], "step": r["step"],
                "message": r["message"]} for r in runs3]

    def part_stats(runs: list[CompareRun]) -> PartStats:
        return {"runs": len(runs), "steps": int(sum(r["steps"] for r in runs)),
                "worker_s": float(sum(r["wall_s"] for r in runs))}

    return {"rows": rows, "fronts": fronts, "runs1": runs1,
            "gravity_torque": defaults["m"] * defaults["g"] * defaults["l"] * THETA_BOX,
            "zeta": defaults["zeta"], "kappa": defaults["kappa"], "runs2": runs2, "ft_rows": ft_rows,
            "ft_summary": fixed_time_summary(ft_rows), "states": state_sets,
            "equal_torque": {name: equal_torque(fronts[name]) for name in state_sets},
            "equal_torque_median": {name: equal_torque({law: pareto_front(
                [r for r in rows if r["law"] == law and r["states"] == name and r["u_max"] == 0.0],
                y="settle_1e-3_median") for law in LAWS}, y="settle_1e-3_median") for name in state_sets},
            "timing": {"parts 1+3 wall_s": t1 - t0, "part 2 wall_s": t3 - t2,
                       "part 1": part_stats(runs1), "part 2": part_stats(runs2), "part 3": part_stats(runs3),
                       "threads": max(1, sum(client.nthreads().values()))}}


