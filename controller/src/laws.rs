//! The control laws of `docs/model.md` as pure functions, with the paper's equation numbers.
//!
//! Notation: pendulum `i` has angle error `e_i1 = theta_i - yr_i` and rate error
//! `e_i2 = dtheta_i - dyr_i`. Nothing here knows about FMI; the model in
//! [`crate::controller`] reads its inputs and parameters and calls these. `Xi_i` and
//! `K_i = 1/(c m l^2)` (eq. 2) are the plant's, from [`tcipc_dynamics`] with the controller's
//! nominal parameters.

/// `sig^a(x) = |x|^a sgn(x)`, with `sig^a(0) = 0` (notation of eq. 7).
///
/// The explicit zero branch matters for `a <= 0` only (`0^a` would be 1 or infinite); for the
/// exponents the design allows (`a > 0`) it gives the same as the formula.
#[must_use]
#[inline]
pub fn sig(x: f64, a: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x.abs().powf(a).copysign(x)
    }
}

/// `sat(x) = x` for `|x| <= 1`, else `sgn(x)` (the boundary layer of the CSMC baseline).
#[must_use]
#[inline]
pub fn sat(x: f64) -> f64 {
    if x.abs() <= 1.0 {
        x
    } else {
        x.signum()
    }
}

/// The gains of one pendulum's fixed-time integral sliding manifold (eq. 7).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    pub c1: f64,
    pub c2: f64,
    pub b1: f64,
    pub b2: f64,
    pub alpha1: f64,
    pub alpha2: f64,
    pub beta1: f64,
    pub beta2: f64,
}

impl Surface {
    /// The integrand of eq. (7) for pendulum `i`, the right-hand side of eq. (8) negated:
    /// `Phi_i = C_i1 sig^{a_i1}(e_i1) + C_i2 sig^{a_i2}(e_i2) + B_i1 sig^{b_i1}(e_i1)
    ///        + B_i2 sig^{b_i2}(e_i2)`.
    /// Each pendulum uses its own gains (docs/model.md correction 3).
    #[must_use]
    #[inline]
    pub fn phi(&self, e1: f64, e2: f64) -> f64 {
        self.c1 * sig(e1, self.alpha1)
            + self.c2 * sig(e2, self.alpha2)
            + self.b1 * sig(e1, self.beta1)
            + self.b2 * sig(e2, self.beta2)
    }
}

/// The reaching law's gains of eq. (9), with the fixed-time extension of docs/model.md.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reaching {
    pub zeta: f64,
    pub kappa: f64,
    /// 0 turns the extension off (the paper's law).
    pub zeta2: f64,
    pub kappa2: f64,
}

impl Reaching {
    /// `S + zeta sig^kappa(S) + zeta2 sig^kappa2(S)`: the closed loop gets
    /// `dS/dt = -(this)` (eq. 13 with the extension term).
    #[must_use]
    #[inline]
    pub fn term(&self, s: f64) -> f64 {
        // Skipping the extension when off keeps the paper's law free of one powf per step.
        let extension = if self.zeta2 == 0.0 {
            0.0
        } else {
            self.zeta2 * sig(s, self.kappa2)
        };
        s + self.zeta * sig(s, self.kappa) + extension
    }
}

/// The sliding variable of eq. (7): `S_i = e_i2 + I_i`, `I_i` the integral of `Phi_i`.
#[must_use]
#[inline]
pub fn ftsmc_surface(e2: f64, integral: f64) -> f64 {
    e2 + integral
}

/// The FTSMC law, eq. (9) with corrections 2-3 and the fixed-time reaching extension:
/// `U_i = -(1/K_i) (Xi_i - ddyr_i + S_i + zeta sig^kappa(S_i) + zeta2 sig^kappa2(S_i) + Phi_i)`.
/// `ddyr_i` is the reference acceleration (correction 2: the paper prints `d^2 y_i/dt^2`).
#[must_use]
#[inline]
pub fn ftsmc_control(
    inv_gain: f64,
    xi: f64,
    ddyr: f64,
    s: f64,
    phi: f64,
    reaching: &Reaching,
) -> f64 {
    -inv_gain * (xi - ddyr + reaching.term(s) + phi)
}

/// The CSMC sliding variable: `s_i = e_i2 + lambda e_i1`.
#[must_use]
#[inline]
pub fn csmc_surface(e1: f64, e2: f64, lambda: f64) -> f64 {
    e2 + lambda * e1
}

/// The CSMC baseline law of docs/model.md (the paper's Fig. 5 comparison, not given there):
/// `U_i = -(1/K_i) (Xi_i - ddyr_i + lambda e_i2 + s_i + zeta sat(s_i/phi))`.
#[must_use]
#[inline]
#[allow(clippy::too_many_arguments)] // the law's own symbols; a struct would only rename them
pub fn csmc_control(
    inv_gain: f64,
    xi: f64,
    ddyr: f64,
    e2: f64,
    s: f64,
    lambda: f64,
    zeta: f64,
    phi: f64,
) -> f64 {
    -inv_gain * (xi - ddyr + lambda * e2 + s + zeta * sat(s / phi))
}

/// One trapezoid step of `dI/dt = Phi` (co-simulation semantics of docs/model.md):
/// `I + h (Phi_prev + Phi_new) / 2`.
#[must_use]
#[inline]
pub fn trapezoid(integral: f64, h: f64, phi_prev: f64, phi_new: f64) -> f64 {
    integral + h * (phi_prev + phi_new) / 2.0
}

/// The optional actuator limit: `U` clamped to `[-u_max, u_max]`; `u_max = 0` means none.
#[must_use]
#[inline]
pub fn saturate(u: f64, u_max: f64) -> f64 {
    if u_max > 0.0 {
        u.clamp(-u_max, u_max)
    } else {
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SURFACE: Surface = Surface {
        c1: 32.0,
        c2: 5.0,
        b1: 32.0,
        b2: 5.0,
        alpha1: 7.0 / 13.0,
        alpha2: 0.7,
        beta1: 21.0 / 19.0,
        beta2: 21.0 / 20.0,
    };

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-13 * a.abs().max(b.abs()).max(1.0)
    }

    #[test]
    fn sig_is_odd_and_zero_at_zero() {
        assert_eq!(sig(0.0, 0.7), 0.0);
        assert_eq!(sig(-0.0, 0.7), 0.0);
        // At zero even for exponents where 0^a is not 0.
        assert_eq!(sig(0.0, 0.0), 0.0);
        assert_eq!(sig(0.0, -1.0), 0.0);
        assert_eq!(sig(4.0, 0.5), 2.0);
        assert_eq!(sig(-4.0, 0.5), -2.0);
        assert_eq!(sig(-8.0, 1.0 / 3.0), -2.0);
        assert_eq!(sig(-3.0, 1.0), -3.0);
        assert_eq!(sig(-3.0, 2.0), -9.0);
        for x in [1e-9, 0.3, 1.0, 7.5] {
            assert_eq!(sig(-x, 0.7), -sig(x, 0.7));
        }
    }

    #[test]
    fn sat_is_identity_inside_and_sign_outside() {
        assert_eq!(sat(0.0), 0.0);
        assert_eq!(sat(0.5), 0.5);
        assert_eq!(sat(-0.5), -0.5);
        // The boundary belongs to the linear part.
        assert_eq!(sat(1.0), 1.0);
        assert_eq!(sat(-1.0), -1.0);
        assert_eq!(sat(1.0 + f64::EPSILON), 1.0);
        assert_eq!(sat(-1.0 - f64::EPSILON), -1.0);
        assert_eq!(sat(250.0), 1.0);
        assert_eq!(sat(-250.0), -1.0);
    }

    #[test]
    fn saturate_limits_only_when_asked() {
        assert_eq!(saturate(-123.0, 0.0), -123.0);
        assert_eq!(saturate(123.0, 50.0), 50.0);
        assert_eq!(saturate(-123.0, 50.0), -50.0);
        assert_eq!(saturate(50.0, 50.0), 50.0);
        assert_eq!(saturate(12.0, 50.0), 12.0);
    }

    #[test]
    fn phi_by_hand() {
        let s = Surface {
            c1: 2.0,
            c2: 3.0,
            b1: 5.0,
            b2: 7.0,
            alpha1: 0.5,
            alpha2: 0.5,
            beta1: 2.0,
            beta2: 3.0,
        };
        // 2 sqrt(4) + 3 (-sqrt(9)) + 5 * 16 + 7 * (-27)
        assert_eq!(s.phi(4.0, -9.0), 4.0 - 9.0 + 80.0 - 5103.0);
        assert_eq!(s.phi(0.0, 0.0), 0.0);
        assert_eq!(SURFACE.phi(-0.3, 0.2), -SURFACE.phi(0.3, -0.2));
    }

    #[test]
    fn ftsmc_by_hand() {
        let r = Reaching {
            zeta: 5.0,
            kappa: 0.5,
            zeta2: 0.0,
            kappa2: 1.5,
        };
        // S = 4: term = 4 + 5 * 2 = 14; U = -5 (1 - 2 + 14 + 3) = -80.
        assert_eq!(ftsmc_control(5.0, 1.0, 2.0, 4.0, 3.0, &r), -80.0);
        let r2 = Reaching { zeta2: 2.0, ..r };
        // + 2 * 4^1.5 = 16: U = -5 * 32.
        assert_eq!(ftsmc_control(5.0, 1.0, 2.0, 4.0, 3.0, &r2), -160.0);
        // S < 0: term = -4 - 10 - 16.
        assert_eq!(ftsmc_control(1.0, 0.0, 0.0, -4.0, 0.0, &r2), 30.0);
        assert_eq!(ftsmc_surface(0.25, -0.5), -0.25);
    }

    #[test]
    fn ftsmc_of_the_paper_at_t0() {
        // The paper's initial state, I(0) = 0 so S = e12 = -0.3.
        // Xi_1 at t = 0 (xi = 0, xt2 - xt1 = F = 1; see tcipc_dynamics' tests).
        let xi1 = 19.6 * 0.3 - 0.09 * 0.3f64.sin() - 0.1;
        let phi = 32.0 * 0.3f64.powf(7.0 / 13.0) - 5.0 * 0.3f64.powf(0.7)
            + 32.0 * 0.3f64.powf(21.0 / 19.0)
            - 5.0 * 0.3f64.powf(21.0 / 20.0);
        assert!(close(SURFACE.phi(0.3, -0.3), phi));
        let r = Reaching {
            zeta: 5.0,
            kappa: 0.9,
            zeta2: 0.0,
            kappa2: 1.5,
        };
        let u = -5.0 * (xi1 - 0.3 - 5.0 * 0.3f64.powf(0.9) + phi);
        assert!(close(ftsmc_control(5.0, xi1, 0.0, -0.3, phi, &r), u));
    }

    #[test]
    fn csmc_by_hand() {
        // s = 0.5 + 3 * 1 = 3.5, far outside the boundary layer: sat = 1.
        let s = csmc_surface(1.0, 0.5, 3.0);
        assert_eq!(s, 3.5);
        // U = -5 (2 - 1 + 1.5 + 3.5 + 5) = -55.
        assert_eq!(csmc_control(5.0, 2.0, 1.0, 0.5, s, 3.0, 5.0, 0.01), -55.0);
        // Inside the layer: s = 0.005, sat = 0.5.
        assert_eq!(
            csmc_control(1.0, 0.0, 0.0, 0.005, 0.005, 3.0, 5.0, 0.01),
            -(0.015 + 0.005 + 2.5)
        );
        // Negative side.
        assert_eq!(
            csmc_control(1.0, 0.0, 0.0, -1.0, -1.0, 0.0, 5.0, 0.01),
            -(-1.0 - 5.0)
        );
    }

    #[test]
    fn trapezoid_is_exact_for_linear_integrands() {
        // Integral of Phi(t) = 2 + 3t over [0, 1] in 10 steps: 2 + 1.5.
        let h = 0.1;
        let mut integral = 0.0;
        let mut prev = 2.0;
        for n in 1..=10 {
            let new = 2.0 + 3.0 * (f64::from(n) * h);
            integral = trapezoid(integral, h, prev, new);
            prev = new;
        }
        assert!(close(integral, 3.5));
        assert_eq!(trapezoid(1.0, 0.5, 2.0, 4.0), 2.5);
    }
}
