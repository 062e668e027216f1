"""A TCIPC plant as another author might write it: eq. (1) (the oracle of the package) as a
PythonFMU slave with its own names (``phi1, omega1_, phi2, omega2_`` out, ``tau1, tau2`` in), no
parameters, and the paper's initial state fixed. ``tests/test_foreign_plant.py`` builds it with
``pythonfmu build`` into a temporary directory."""

import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Real

from tcipc.sim.oracle import rhs

#: Longest RK4 substep [s]: ten per 1e-3 s step; halving it changes no digit of the closed
#: loop's CSV (12 significant digits) over the paper's first 2 s.
MAX_SUBSTEP = 1e-4


class OtherPlant(Fmi2Slave):
    author = "another tool's user"
    description = "Two connected inverted pendulums on carts, eq. (1), RK4 inside the step"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.phi1, self.omega1_, self.phi2, self.omega2_ = 0.3, -0.3, -0.5, 0.5
        self.tau1 = self.tau2 = 0.0
        for name in ("phi1", "omega1_", "phi2", "omega2_"):
            self.register_variable(Real(name, causality=Fmi2Causality.output))
        for name in ("tau1", "tau2"):
            self.register_variable(Real(name, causality=Fmi2Causality.input))

    def do_step(self, current_time, step_size):
        n = max(1, math.ceil(step_size / MAX_SUBSTEP - 1e-9))
        h = step_size / n
        u = (self.tau1, self.tau2, 0.0, 0.0)  # held over the step
        x = [self.phi1, self.omega1_, self.phi2, self.omega2_]
        for i in range(n):
            t = current_time + i * h
            k1 = rhs(t, x, u)
            k2 = rhs(t + h / 2, [a + h / 2 * b for a, b in zip(x, k1)], u)
            k3 = rhs(t + h / 2, [a + h / 2 * b for a, b in zip(x, k2)], u)
            k4 = rhs(t + h, [a + h * b for a, b in zip(x, k3)], u)
            x = [a + h / 6 * (b1 + 2 * b2 + 2 * b3 + b4) for a, b1, b2, b3, b4 in zip(x, k1, k2, k3, k4)]
        self.phi1, self.omega1_, self.phi2, self.omega2_ = x
        return True
