"""The packaged FtsmcController FMU against docs/model.md, through fmpy's FMU2Slave.

The reference below is written from docs/model.md's formulas and its co-simulation semantics
("Controller: FTSMC", "Baseline: conventional SMC", "Extensions", "Co-simulation semantics"),
independently of the Rust code. Outputs are read only in Initialization Mode (after setting the
inputs there) and after a doStep, never after a set without a step in between.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from tcipc.fmi import log_callbacks

REL = 1e-12

MEASUREMENTS = ["theta1", "dtheta1", "theta2", "dtheta2"]
REFERENCES = ["yr1", "dyr1", "ddyr1", "yr2", "dyr2", "ddyr2"]
INPUTS = MEASUREMENTS + REFERENCES
OUTPUTS = ["U1", "U2", "S1", "S2", "e1", "e2", "de1", "de2"]

FTSMC, CSMC = 1, 2
ZERO, ON_MANIFOLD = 1, 2

DEFAULTS = {
    "B11": 32.0, "B12": 5.0, "B21": 32.0, "B22": 5.0,
    "C11": 32.0, "C12": 5.0, "C21": 32.0, "C22": 5.0,
    "alpha11": 7 / 13, "alpha12": 0.7, "alpha21": 7 / 13, "alpha22": 0.7,
    "beta11": 21 / 19, "beta12": 21 / 20, "beta21": 21 / 19, "beta22": 21 / 20,
    "zeta": 5.0, "kappa": 0.9, "lambda": 3.0, "phi": 0.01,
    "zeta2": 0.0, "kappa2": 1.5, "U_max": 0.0,
    "g": 9.8, "M": 10.0, "m": 10.0, "l": 1.0, "k": 1.0,
    "omega": 5.0, "omega1": 2.0, "omega2": 2.0, "F": 1.0,
}
PRINTED_BETAS = {"beta11": 21 / 20, "beta12": 21 / 19, "beta21": 21 / 20, "beta22": 21 / 19}


# --- The reference, from docs/model.md ---------------------------------------------------------


def sig(x: float, a: float) -> float:
    """sig^a(x) = |x|^a sgn(x), sig^a(0) = 0."""
    return 0.0 if x == 0.0 else math.copysign(abs(x) ** a, x)


def sat(x: float) -> float:
    return x if abs(x) <= 1.0 else math.copysign(1.0, x)


class Reference:
    """The sampled controller of docs/model.md; each method returns (outputs, magnitude), the
    magnitude being the sum of the absolute terms of each output, for the tolerance."""

    def __init__(self, p: dict, law: int, start: int):
        self.p, self.law, self.start = p, law, start
        self.I = [0.0, 0.0]
        self.phi_prev = [0.0, 0.0]

    def xi(self, x: dict, t: float) -> list[tuple[float, float]]:
        p = self.p
        c = 1 - p["M"] / (p["m"] + p["M"])
        l, m = p["l"], p["m"]
        xi = math.sin(p["omega"] * t)
        xt1 = math.sin(p["omega1"] * t)
        xt2 = math.sin(p["omega2"] * t) + p["F"]
        th1, th2, w1, w2 = x["theta1"], x["theta2"], x["dtheta1"], x["dtheta2"]
        spring = p["k"] * (xi - c * l) / (c * m * l**2)
        # docs/model.md correction 1: Xi_2 is eq. (1)'s second line.
        terms1 = [p["g"] / (c * l) * th1, -(m / p["M"]) * w1**2 * math.sin(th1),
                  spring * (-xi * th1 + xi * th2 - xt1 + xt2)]
        terms2 = [p["g"] / (c * l) * th2, -(m / p["M"]) * w2**2 * math.sin(th2),
                  spring * (-xi * th2 + xi * th1 - xt2 + xt1)]
        return [(sum(t_), sum(map(abs, t_))) for t_ in (terms1, terms2)]

    def errors(self, x: dict):
        e = [x["theta1"] - x["yr1"], x["theta2"] - x["yr2"]]
        de = [x["dtheta1"] - x["dyr1"], x["dtheta2"] - x["dyr2"]]
        return e, de

    def phi(self, x: dict) -> list[float]:
        p = self.p
        e, de = self.errors(x)
        out = []
        for i, n in enumerate("12"):
            # Correction 3: pendulum 2 uses its own gains.
            out.append(
                p[f"C{n}1"] * sig(e[i], p[f"alpha{n}1"])
                + p[f"C{n}2"] * sig(de[i], p[f"alpha{n}2"])
                + p[f"B{n}1"] * sig(e[i], p[f"beta{n}1"])
                + p[f"B{n}2"] * sig(de[i], p[f"beta{n}2"])
            )
        return out

    def control(self, x: dict, t: float, phi: list[float]):
        p = self.p
        c = 1 - p["M"] / (p["m"] + p["M"])
        K = 1 / (c * p["m"] * p["l"] ** 2)
        e, de = self.errors(x)
        ddyr = [x["ddyr1"], x["ddyr2"]]
        xis = self.xi(x, t)
        out = {"e1": e[0], "e2": e[1], "de1": de[0], "de2": de[1]}
        scale = {k: abs(v) for k, v in out.items()}
        for i, n in enumerate("12"):
            if self.law == FTSMC:
                S = de[i] + self.I[i]
                terms = [xis[i][0], -ddyr[i], S, p["zeta"] * sig(S, p["kappa"]),
                         p["zeta2"] * sig(S, p["kappa2"]), phi[i]]
                s_scale = abs(de[i]) + abs(self.I[i])
            else:
                S = de[i] + p["lambda"] * e[i]
                terms = [xis[i][0], -ddyr[i], p["lambda"] * de[i], S,
                         p["zeta"] * sat(S / p["phi"])]
                s_scale = abs(de[i]) + abs(p["lambda"] * e[i])
            U = -(1 / K) * sum(terms)
            if p["U_max"] > 0:
                U = min(max(U, -p["U_max"]), p["U_max"])
            out[f"U{n}"], out[f"S{n}"] = U, S
            scale[f"U{n}"] = (1 / K) * (sum(map(abs, terms)) + xis[i][1])
            scale[f"S{n}"] = s_scale
        return out, scale

    def initialize(self, x: dict, t0: float):
        if self.law == FTSMC:
            _, de = self.errors(x)
            self.I = [-v for v in de] if self.start == ON_MANIFOLD else [0.0, 0.0]
            self.phi_prev = self.phi(x)
        return self.control(x, t0, self.phi_prev)

    def step(self, x: dict, t: float, h: float):
        """The inputs x are the sample at t + h."""
        phi = [0.0, 0.0]
        if self.law == FTSMC:
            phi = self.phi(x)
            self.I = [self.I[i] + h * (self.phi_prev[i] + phi[i]) / 2 for i in range(2)]
            self.phi_prev = phi
        return self.control(x, t + h, phi)


# --- Driving the FMU ------------------------------------------------------------------------

LOG: list[tuple[int, str]] = []
# The master's logger keeps each module's messages apart (fmpy's own proxy has one global target).
CALLBACKS = log_callbacks(lambda status, category, message: LOG.append((status, message)))


@dataclass
class Unpacked:
    md: object
    unzipdir: str
    vr: dict = field(default_factory=dict)


@pytest.fixture(scope="module")
def unpacked(controller_fmu: Path, tmp_path_factory) -> Unpacked:
    md = read_model_description(controller_fmu)
    unzipdir = extract(controller_fmu, unzipdir=tmp_path_factory.mktemp("FtsmcController"))
    return Unpacked(md, unzipdir, {v.name: v.valueReference for v in md.modelVariables})


class Slave:
    """An FMU2Slave instance with named access."""

    def __init__(self, u: Unpacked):
        self.vr = u.vr
        self.fmu = FMU2Slave(
            guid=u.md.guid,
            unzipDirectory=u.unzipdir,
            modelIdentifier=u.md.coSimulation.modelIdentifier,
            instanceName="controller",
        )
        self.fmu.instantiate(callbacks=CALLBACKS, loggingOn=True)

    def set(self, values: dict):
        reals = {k: v for k, v in values.items() if k not in ("law", "integral_start")}
        if reals:
            self.fmu.setReal([self.vr[k] for k in reals], list(reals.values()))
        ints = {k: v for k, v in values.items() if k in ("law", "integral_start")}
        if ints:
            self.fmu.setInteger([self.vr[k] for k in ints], list(ints.values()))

    def get(self, names=OUTPUTS) -> dict:
        return dict(zip(names, self.fmu.getReal([self.vr[n] for n in names])))

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def assert_outputs(got: dict, ref: tuple[dict, dict], where: str):
    want, scale = ref
    for name in ("U1", "U2", "S1", "S2", "e1", "e2", "de1", "de2"):
        tol = REL * max(abs(want[name]), scale[name], 1e-300)
        assert abs(got[name] - want[name]) <= tol, (
            f"{where}: {name} = {got[name]!r}, expected {want[name]!r} (tolerance {tol:.3g})"
        )


# --- The dozen sequences --------------------------------------------------------------------


def smooth(t: float, a: float, w: float, phase: float) -> tuple[float, float, float]:
    return a * math.sin(w * t + phase), a * w * math.cos(w * t + phase), -a * w * w * math.sin(
        w * t + phase
    )


def paper_like(t: float) -> dict:
    """A decaying trajectory from the paper's initial state, references zero."""
    d = math.exp(-2 * t)
    return {"theta1": 0.3 * d, "dtheta1": -0.3 * d + 0.1 * t, "theta2": -0.5 * d,
            "dtheta2": 0.5 * d - 0.2 * t}


def tracking(t: float) -> dict:
    """Sinusoidal references with their derivatives; measurements lag them."""
    y1, dy1, ddy1 = smooth(t, 0.2, 1.5, 0.0)
    y2, dy2, ddy2 = smooth(t, -0.1, 2.5, 0.4)
    return {"yr1": y1, "dyr1": dy1, "ddyr1": ddy1, "yr2": y2, "dyr2": dy2, "ddyr2": ddy2,
            "theta1": y1 + 0.05 * math.cos(3 * t), "dtheta1": dy1 - 0.15 * math.sin(3 * t),
            "theta2": y2 - 0.02 * math.exp(-t), "dtheta2": dy2 + 0.02 * math.exp(-t)}


def on_reference(t: float) -> dict:
    """Measurements exactly on the references: every error is 0 (sig at 0)."""
    y1, dy1, ddy1 = smooth(t, 0.1, 1.0, 0.0)
    return {"yr1": y1, "dyr1": dy1, "ddyr1": ddy1, "theta1": y1, "dtheta1": dy1,
            "theta2": 0.0, "dtheta2": 0.0}


def noisy(t: float) -> dict:
    """A deterministic rough sequence: signs change between samples."""
    n = round(t * 1000)
    return {"theta1": 0.4 * math.sin(7.1 * n), "dtheta1": -2.0 * math.cos(3.3 * n),
            "theta2": 0.25 * math.sin(1.7 * n + 1), "dtheta2": 1.5 * math.sin(5.9 * n),
            "yr2": 0.05, "ddyr1": 0.3 * math.cos(n)}


def small(t: float) -> dict:
    """Small errors: CSMC inside its boundary layer."""
    return {"theta1": 1e-3 * math.cos(4 * t), "dtheta1": -4e-3 * math.sin(4 * t),
            "theta2": -5e-4 * math.cos(2 * t), "dtheta2": 1e-3 * math.sin(2 * t)}


PLANT = {"g": 9.81, "M": 5.0, "m": 2.0, "l": 0.5, "k": 3.0, "omega": 4.0, "omega1": 1.0,
         "omega2": 3.0, "F": 0.5}
GAINS = {"B11": 20.0, "B12": 4.0, "B21": 25.0, "B22": 6.0, "C11": 18.0, "C12": 3.0,
         "C21": 22.0, "C22": 7.0, "alpha11": 0.6, "alpha12": 0.75, "alpha21": 0.5,
         "alpha22": 0.8, "beta11": 1.2, "beta12": 1.1, "beta21": 1.3, "beta22": 1.05,
         "zeta": 3.0, "kappa": 0.7}

# (name, law, integral_start, parameters, sequence, t0, step sizes)
CASES = [
    ("ftsmc-paper", FTSMC, ZERO, {}, paper_like, 0.0, [1e-3] * 20),
    ("ftsmc-printed-betas", FTSMC, ZERO, PRINTED_BETAS, paper_like, 0.0, [1e-3] * 20),
    ("ftsmc-zeta2", FTSMC, ZERO, {"zeta2": 2.0, "kappa2": 1.5}, paper_like, 0.0, [1e-2] * 15),
    ("ftsmc-on-manifold", FTSMC, ON_MANIFOLD, {}, paper_like, 0.0, [1e-2] * 15),
    ("ftsmc-both-extensions-printed", FTSMC, ON_MANIFOLD,
     {**PRINTED_BETAS, "zeta2": 0.5, "kappa2": 2.0}, tracking, 0.0, [5e-3] * 20),
    ("ftsmc-tracking", FTSMC, ZERO, {}, tracking, 0.25, [2e-3] * 20),
    ("ftsmc-on-reference", FTSMC, ZERO, {}, on_reference, 0.0, [1e-2] * 10),
    ("ftsmc-noisy-variable-steps", FTSMC, ZERO, {"zeta2": 1.0}, noisy, 1.5,
     [1e-3, 2e-3, 5e-4, 1e-3, 3e-3, 1e-3, 1e-4, 1e-3, 2e-3, 1e-3]),
    ("ftsmc-other-plant-and-gains", FTSMC, ZERO, {**PLANT, **GAINS}, tracking, 0.0, [1e-3] * 15),
    ("ftsmc-saturated", FTSMC, ZERO, {"U_max": 40.0}, noisy, 0.0, [1e-3] * 15),
    ("csmc-paper", CSMC, ZERO, {}, paper_like, 0.0, [1e-3] * 20),
    ("csmc-tracking-printed", CSMC, ZERO, PRINTED_BETAS, tracking, 0.5, [2e-3] * 15),
    ("csmc-boundary-layer", CSMC, ON_MANIFOLD, {"lambda": 2.0, "phi": 0.05}, small, 0.0,
     [1e-2] * 15),
    ("csmc-noisy-other-plant", CSMC, ZERO, {**PLANT, "U_max": 5.0}, noisy, 0.0, [1e-3] * 15),
]


def sample(seq, t: float) -> dict:
    x = dict.fromkeys(INPUTS, 0.0)
    x.update(seq(t))
    return x


def start(u: Unpacked, law: int, start_: int, params: dict, x0: dict, t0: float):
    """An initialized slave and the outputs read in Initialization Mode."""
    s = Slave(u)
    s.fmu.setupExperiment(startTime=t0)
    s.fmu.enterInitializationMode()
    s.set({"law": law, "integral_start": start_, **params})
    s.set(x0)
    got = s.get()  # allowed: Initialization Mode, after a set
    s.fmu.exitInitializationMode()
    return s, got


def test_validate_fmu(controller_fmu):
    assert validate_fmu(str(controller_fmu)) == []


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_outputs_follow_model_md(unpacked, case):
    name, law, start_, params, seq, t0, steps = case
    ref = Reference({**DEFAULTS, **params}, law, start_)
    x = sample(seq, t0)
    s, got = start(unpacked, law, start_, params, x, t0)
    try:
        assert_outputs(got, ref.initialize(x, t0), f"{name} at t0")
        t = t0
        for n, h in enumerate(steps):
            x = sample(seq, t + h)
            s.set({k: x[k] for k in INPUTS})
            s.fmu.doStep(t, h)
            assert_outputs(s.get(), ref.step(x, t, h), f"{name} step {n}")
            t += h
    finally:
        s.close()


def test_tunable_gain_change_takes_effect(unpacked):
    h, t0 = 1e-3, 0.0
    x = sample(paper_like, t0)
    s, _ = start(unpacked, FTSMC, ZERO, {}, x, t0)
    ref = Reference(dict(DEFAULTS), FTSMC, ZERO)
    ref.initialize(x, t0)
    try:
        for n in range(10):
            t = t0 + n * h
            if n == 5:
                change = {"C11": 20.0, "beta21": 1.2, "zeta": 7.0, "kappa2": 1.8, "zeta2": 0.5}
                s.set(change)
                ref.p.update(change)
            x = sample(paper_like, t + h)
            s.set(x)
            s.fmu.doStep(t, h)
            got = s.get()
            assert_outputs(got, ref.step(x, t, h), f"step {n}")
        # And it differs from the unchanged law.
        unchanged = Reference(dict(DEFAULTS), FTSMC, ZERO)
        unchanged.initialize(sample(paper_like, t0), t0)
        for n in range(10):
            t = t0 + n * h
            last, _ = unchanged.step(sample(paper_like, t + h), t, h)
        assert abs(got["U1"] - last["U1"]) > 1e-3 * abs(last["U1"])
    finally:
        s.close()


def test_fmu_state_save_restore_and_serialize(unpacked):
    h = 1e-3
    s, _ = start(unpacked, FTSMC, ON_MANIFOLD, {"zeta2": 1.0}, sample(tracking, 0.0), 0.0)
    try:
        for n in range(5):
            s.set(sample(tracking, (n + 1) * h))
            s.fmu.doStep(n * h, h)
        state = s.fmu.getFMUstate()
        serialized = s.fmu.serializeFMUstate(state)

        def run():
            out = []
            for n in range(5, 12):
                s.set(sample(tracking, (n + 1) * h))
                s.fmu.doStep(n * h, h)
                out.append(s.get())
            return out

        first = run()
        s.fmu.setFMUstate(state)
        assert run() == first
        restored = s.fmu.deSerializeFMUstate(serialized)
        s.fmu.setFMUstate(restored)
        assert run() == first
        s.fmu.freeFMUstate(state)
        s.fmu.freeFMUstate(restored)
    finally:
        s.close()


def test_reset_restarts_the_integral(unpacked):
    h = 1e-2
    x0 = sample(paper_like, 0.0)
    s, first = start(unpacked, FTSMC, ZERO, {}, x0, 0.0)
    try:
        for n in range(5):
            s.set(sample(paper_like, (n + 1) * h))
            s.fmu.doStep(n * h, h)
        s.fmu.reset()
        s.fmu.setupExperiment(startTime=0.0)
        s.fmu.enterInitializationMode()
        s.set(x0)
        assert s.get() == first
        s.fmu.exitInitializationMode()
    finally:
        s.close()


# Values on the closed boundary of an open range pass FMI's inclusive min/max, so only the
# model's validation can refuse them; its message is checked exactly.
BOUNDARY = [
    ("alpha11", 1.0, "alpha11 = 1 is outside (0, 1)"),
    ("alpha12", 0.0, "alpha12 = 0 is outside (0, 1)"),
    ("alpha21", 1.0, "alpha21 = 1 is outside (0, 1)"),
    ("alpha22", 0.0, "alpha22 = 0 is outside (0, 1)"),
    ("beta11", 1.0, "beta11 = 1 is outside (1, inf)"),
    ("beta12", 1.0, "beta12 = 1 is outside (1, inf)"),
    ("beta21", 1.0, "beta21 = 1 is outside (1, inf)"),
    ("beta22", 1.0, "beta22 = 1 is outside (1, inf)"),
    ("kappa", 0.0, "kappa = 0 is outside (0, 1)"),
    ("kappa", 1.0, "kappa = 1 is outside (0, 1)"),
    ("kappa2", 1.0, "kappa2 = 1 is outside (1, inf)"),
    ("B11", 0.0, "B11 = 0 is outside (0, inf)"),
    ("B22", 0.0, "B22 = 0 is outside (0, inf)"),
    ("C12", 0.0, "C12 = 0 is outside (0, inf)"),
    ("C21", 0.0, "C21 = 0 is outside (0, inf)"),
    ("zeta", 0.0, "zeta = 0 is outside (0, inf)"),
    ("lambda", 0.0, "lambda = 0 is outside (0, inf)"),
    ("phi", 0.0, "phi = 0 is outside (0, inf)"),
    ("m", 0.0, "m = 0 is outside (0, inf)"),
    ("M", 0.0, "M = 0 is outside (0, inf)"),
    ("l", 0.0, "l = 0 is outside (0, inf)"),
]
# Beyond the declared min/max: the layer may refuse them already at set; either way the
# message must name the parameter.
OUTSIDE = [
    ("alpha11", 1.2), ("alpha22", -0.5), ("beta12", 0.9), ("kappa", 1.5), ("kappa2", 0.5),
    ("B12", -1.0), ("C22", -5.0), ("zeta", -1.0), ("zeta2", -0.1), ("U_max", -1.0),
    ("m", -1.0), ("l", -1.0), ("law", 3), ("integral_start", 0),
]


def refused(u: Unpacked, name: str, value) -> list[str]:
    """Sets one bad parameter and enters/leaves Initialization Mode; returns the error log."""
    LOG.clear()
    s = Slave(u)
    try:
        with pytest.raises(FMICallException):
            s.fmu.setupExperiment(startTime=0.0)
            s.fmu.enterInitializationMode()
            s.set({name: value})
            s.fmu.exitInitializationMode()
    finally:
        s.fmu.freeInstance()
    return [m for status, m in LOG if status >= 3]


@pytest.mark.parametrize("name,value,message", BOUNDARY, ids=[f"{n}={v}" for n, v, _ in BOUNDARY])
def test_validation_refuses_open_range_boundaries(unpacked, name, value, message):
    errors = refused(unpacked, name, value)
    assert any(message in m for m in errors), errors


@pytest.mark.parametrize("name,value", OUTSIDE, ids=[f"{n}={v}" for n, v in OUTSIDE])
def test_validation_refuses_values_outside_min_max(unpacked, name, value):
    errors = refused(unpacked, name, value)
    assert any(name in m for m in errors), errors


def test_validation_after_tunable_change_refuses_the_step(unpacked):
    s, _ = start(unpacked, FTSMC, ZERO, {}, sample(paper_like, 0.0), 0.0)
    try:
        s.fmu.doStep(0.0, 1e-3)
        LOG.clear()
        s.set({"alpha12": 1.0})
        with pytest.raises(FMICallException):
            s.fmu.doStep(1e-3, 1e-3)
        assert any("alpha12 = 1 is outside (0, 1)" in m for st, m in LOG if st >= 3), LOG
    finally:
        s.fmu.freeInstance()


def test_non_finite_law_refuses_the_step(unpacked):
    x0 = sample(paper_like, 0.0)
    s, first = start(unpacked, FTSMC, ZERO, {}, x0, 0.0)
    try:
        assert s.get() == first  # after exit, before any step: still U(t0)
        LOG.clear()
        # Finite inputs whose powers overflow: the sample must not enter the integral.
        s.set({**x0, "theta1": 1e300})
        with pytest.raises(FMICallException):
            s.fmu.doStep(0.0, 1e-3)
        assert any("not finite" in m for st, m in LOG if st >= 3), LOG
    finally:
        s.fmu.freeInstance()
