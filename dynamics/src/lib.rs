//! The equations of motion of the two connected inverted pendulums on carts (TCIPC):
//! docs/model.md, section "Plant (eq. 1)", its prescribed signals, its exact Jacobian and the
//! `Xi_i` of the control laws (eq. 2). The plant integrates [`rhs`]; the controller evaluates
//! [`big_xi_at`] with its own nominal [`Params`].
//!
//! States `x = [theta1, dtheta1, theta2, dtheta2]` (rad, rad/s); inputs
//! `u = [U1, U2, d1, d2]` (N.m, N.m, rad/s2, rad/s2).

#![forbid(unsafe_code)]

pub mod parameters;

use nalgebra::{Matrix4, Vector2, Vector4};
use serde::{Deserialize, Serialize};

/// `[theta1, dtheta1, theta2, dtheta2]`, or its time derivative.
pub type State = Vector4<f64>;
/// `[U1, U2, d1, d2]`.
pub type Input = Vector4<f64>;
/// `d f/d x`, row `i` the derivative of the `i`-th component of `f`.
pub type StateJacobian = Matrix4<f64>;
/// `d f/d u`, row `i` the derivative of the `i`-th component of `f`.
pub type InputJacobian = Matrix4<f64>;

/// The physical parameters of docs/model.md, section "Plant (eq. 1)".
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Gravitational acceleration `g` (m/s2).
    pub g: f64,
    /// Cart mass `M` (kg).
    pub big_m: f64,
    /// Pendulum mass `m` (kg).
    pub m: f64,
    /// Pendulum length `l` (m).
    pub l: f64,
    /// Spring constant `k` of the coupling (N/m).
    pub k: f64,
    /// Frequency `omega` of `xi = sin(omega t)` (rad/s).
    pub omega: f64,
    /// Frequency `omega1` of `xt1 = sin(omega1 t)` (rad/s).
    pub omega1: f64,
    /// Frequency `omega2` of `xt2 = sin(omega2 t) + F` (rad/s).
    pub omega2: f64,
    /// Offset `F` of the second cart (m).
    pub f: f64,
}

impl Params {
    /// The paper's values (docs/model.md): `g=9.8, M=10, m=10, l=1, k=1, omega=5,
    /// omega1=omega2=2, F=1`, the start values of [`parameters::ALL`].
    pub const PAPER: Self = Self::from_array([
        parameters::G.start,
        parameters::BIG_M.start,
        parameters::M.start,
        parameters::L.start,
        parameters::K.start,
        parameters::OMEGA.start,
        parameters::OMEGA1.start,
        parameters::OMEGA2.start,
        parameters::F.start,
    ]);

    /// The parameters in [`parameters::ALL`] order: `[g, M, m, l, k, omega, omega1, omega2, F]`.
    #[must_use]
    pub const fn from_array(p: [f64; 9]) -> Self {
        let [g, big_m, m, l, k, omega, omega1, omega2, f] = p;
        Self {
            g,
            big_m,
            m,
            l,
            k,
            omega,
            omega1,
            omega2,
            f,
        }
    }

    /// `c = 1 - M/(m + M)` (docs/model.md, eq. 1).
    #[must_use]
    #[inline]
    pub fn c(&self) -> f64 {
        1.0 - self.big_m / (self.m + self.big_m)
    }

    /// `c m l^2 = 1/K_i`, the inverse of the gain of `U_i` in eq. (1) (`K_1 = K_2` of eq. 2).
    #[must_use]
    #[inline]
    pub fn inv_gain(&self) -> f64 {
        self.c() * self.m * self.l * self.l
    }
}

/// What eq. (1) needs of the parameters, computed once per initialization so that the right-hand
/// side is a handful of multiply-adds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Coefficients {
    /// `g / (c l)`.
    pub gravity: f64,
    /// `1 / (c m l^2)`: the gain of `U_i`.
    pub input_gain: f64,
    /// `m / M`.
    pub centripetal: f64,
    /// `k / (c m l^2)`.
    pub coupling: f64,
    /// `c l`.
    pub cl: f64,
    pub omega: f64,
    pub omega1: f64,
    pub omega2: f64,
    pub f: f64,
}

impl Coefficients {
    #[must_use]
    pub fn new(p: &Params) -> Self {
        let c = p.c();
        let cml2 = p.inv_gain();
        Self {
            gravity: p.g / (c * p.l),
            input_gain: 1.0 / cml2,
            centripetal: p.m / p.big_m,
            coupling: p.k / cml2,
            cl: c * p.l,
            omega: p.omega,
            omega1: p.omega1,
            omega2: p.omega2,
            f: p.f,
        }
    }

    /// The prescribed signals at `t`: `xi = sin(omega t)`, `xt1 = sin(omega1 t)`,
    /// `xt2 = sin(omega2 t) + F` (docs/model.md, eq. 1).
    #[must_use]
    pub fn signals(&self, t: f64) -> Signals {
        let (xt1, xt2) = self.carts(t);
        Signals {
            xi: (self.omega * t).sin(),
            xt1,
            xt2,
        }
    }

    /// The cart positions `(xt1, xt2)` at `t`.
    #[must_use]
    #[inline]
    pub fn carts(&self, t: f64) -> (f64, f64) {
        let s1 = (self.omega1 * t).sin();
        // Equal cart frequencies (the paper's case) share one sine.
        let s2 = if self.omega2 == self.omega1 {
            s1
        } else {
            (self.omega2 * t).sin()
        };
        (s1, s2 + self.f)
    }

    /// The time-dependent coefficients of the coupling term of eq. (1) at `t`.
    #[must_use]
    #[inline]
    pub fn forcing_at(&self, t: f64) -> Forcing {
        let xi = (self.omega * t).sin();
        // xt2 - xt1 = sin(omega2 t) - sin(omega1 t) + F, which is F when the frequencies are
        // equal (the paper's case): no sine needed.
        let dxt = if self.omega2 == self.omega1 {
            self.f
        } else {
            (self.omega2 * t).sin() + self.f - (self.omega1 * t).sin()
        };
        let kk = self.coupling * (xi - self.cl);
        Forcing {
            xi,
            a: kk * xi,
            b: kk * dxt,
        }
    }

    /// The inputs' contribution `w_i = U_i / (c m l^2) + d_i` to `ddtheta_i`.
    #[must_use]
    #[inline]
    pub fn drive(&self, u: &Input) -> Vector2<f64> {
        Vector2::new(u[0] * self.input_gain + u[2], u[1] * self.input_gain + u[3])
    }
}

/// The prescribed cart signals at one time.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Signals {
    pub xi: f64,
    pub xt1: f64,
    pub xt2: f64,
}

/// The coupling term of eq. (1) at one time, `q = a (theta2 - theta1) + b`, with
/// `a = k (xi - c l) xi / (c m l^2)` and `b = k (xi - c l) (xt2 - xt1) / (c m l^2)`.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Forcing {
    /// `xi` at that time.
    pub xi: f64,
    pub a: f64,
    pub b: f64,
}

/// The right-hand side of docs/model.md eq. (1) at time `t`, state `x` and inputs
/// `u = [U1, U2, d1, d2]`:
///
/// ```text
/// ddtheta1 = g/(c l) theta1 + U1/(c m l^2) - (m/M) dtheta1^2 sin(theta1)
///            + k (xi - c l)/(c m l^2) * (-xi theta1 + xi theta2 - xt1 + xt2) + d1
/// ddtheta2 = g/(c l) theta2 + U2/(c m l^2) - (m/M) dtheta2^2 sin(theta2)
///            + k (xi - c l)/(c m l^2) * (-xi theta2 + xi theta1 - xt2 + xt1) + d2
/// xi = sin(omega t),  xt1 = sin(omega1 t),  xt2 = sin(omega2 t) + F
/// ```
///
/// Returns `[dtheta1, ddtheta1, dtheta2, ddtheta2]`.
#[must_use]
pub fn rhs(co: &Coefficients, t: f64, x: &State, u: &Input) -> State {
    rhs_forced(co, &co.forcing_at(t), x, &co.drive(u))
}

/// [`rhs`] with the time-dependent coupling `forcing` and the input drive `w` precomputed:
/// the integrator's inner loop. `ddtheta_i = Xi_i + w_i` (see [`big_xi`]).
#[must_use]
#[inline(always)]
pub fn rhs_forced(co: &Coefficients, forcing: &Forcing, x: &State, w: &Vector2<f64>) -> State {
    let xi = big_xi(co, forcing, x);
    State::new(x[1], xi[0] + w[0], x[3], xi[1] + w[1])
}

/// `[Xi_1, Xi_2]`: the right-hand side of eq. (1) for `ddtheta_i` without `U_i` and `d_i`,
/// which the control laws cancel (docs/model.md, eq. 2 and correction 1: `Xi_2` is eq. (1)'s
/// second line):
///
/// ```text
/// Xi_1 = g/(c l) theta1 - (m/M) dtheta1^2 sin(theta1) + q
/// Xi_2 = g/(c l) theta2 - (m/M) dtheta2^2 sin(theta2) - q
/// q    = k (xi - c l)/(c m l^2) * (xi (theta2 - theta1) + xt2 - xt1)
/// ```
///
/// The coupling term `q` appears with opposite signs in the two lines of eq. (1).
#[must_use]
#[inline(always)]
pub fn big_xi(co: &Coefficients, forcing: &Forcing, x: &State) -> Vector2<f64> {
    let (th1, dth1, th2, dth2) = (x[0], x[1], x[2], x[3]);
    let q = forcing.a * (th2 - th1) + forcing.b;
    Vector2::new(
        co.gravity * th1 - co.centripetal * dth1 * dth1 * th1.sin() + q,
        co.gravity * th2 - co.centripetal * dth2 * dth2 * th2.sin() - q,
    )
}

/// [`big_xi`] at time `t`.
#[must_use]
#[inline]
pub fn big_xi_at(co: &Coefficients, t: f64, x: &State) -> Vector2<f64> {
    big_xi(co, &co.forcing_at(t), x)
}

/// The exact Jacobian of [`rhs`] at state `x` and `xi = sin(omega t)`: `(df/dx, df/du)`, row
/// `i` the derivative of the `i`-th component of `f`, for `x = [theta1, dtheta1, theta2,
/// dtheta2]` and `u = [U1, U2, d1, d2]`. With `kk = k (xi - c l)/(c m l^2)`:
///
/// ```text
/// d ddtheta1/d theta1  = g/(c l) - (m/M) dtheta1^2 cos(theta1) - kk xi
/// d ddtheta1/d dtheta1 = -2 (m/M) dtheta1 sin(theta1)
/// d ddtheta1/d theta2  = kk xi
/// (and symmetrically for ddtheta2);  d ddtheta_i/d U_i = 1/(c m l^2),  d ddtheta_i/d d_i = 1
/// ```
#[must_use]
pub fn jacobian(co: &Coefficients, xi: f64, x: &State) -> (StateJacobian, InputJacobian) {
    let (th1, dth1, th2, dth2) = (x[0], x[1], x[2], x[3]);
    let a = co.coupling * (xi - co.cl) * xi;
    let (s1, c1) = th1.sin_cos();
    let (s2, c2) = th2.sin_cos();
    let mu = co.centripetal;
    #[rustfmt::skip]
    let dx = StateJacobian::new(
        0.0, 1.0, 0.0, 0.0,
        co.gravity - mu * dth1 * dth1 * c1 - a, -2.0 * mu * dth1 * s1, a, 0.0,
        0.0, 0.0, 0.0, 1.0,
        a, 0.0, co.gravity - mu * dth2 * dth2 * c2 - a, -2.0 * mu * dth2 * s2,
    );
    let g = co.input_gain;
    #[rustfmt::skip]
    let du = InputJacobian::new(
        0.0, 0.0, 0.0, 0.0,
        g, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 0.0,
        0.0, g, 0.0, 1.0,
    );
    (dx, du)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + b.abs())
    }

    /// Eq. (1) by hand at one state, paper parameters: c = 0.5, g/(cl) = 19.6,
    /// 1/(cml^2) = 0.2, m/M = 1, k/(cml^2) = 0.2.
    #[test]
    fn rhs_matches_hand_computed_values() {
        let co = Coefficients::new(&Params::PAPER);
        assert_eq!(co.gravity, 19.6);
        assert_eq!(co.input_gain, 0.2);
        let t = 0.3;
        let x = State::new(0.3, -0.3, -0.5, 0.5);
        let u = Input::new(2.0, -1.0, 0.1, -0.2);
        // xi = sin(1.5), xt1 = sin(0.6), xt2 = sin(0.6) + 1.
        let xi = 1.5f64.sin();
        let kk = 0.2 * (xi - 0.5);
        let coupling = -xi * 0.3 + xi * -0.5 - 0.6f64.sin() + (0.6f64.sin() + 1.0);
        let dd1 = 19.6 * 0.3 + 2.0 * 0.2 - 0.09 * 0.3f64.sin() + kk * coupling + 0.1;
        let coupling2 = -xi * -0.5 + xi * 0.3 - (0.6f64.sin() + 1.0) + 0.6f64.sin();
        let dd2 = 19.6 * -0.5 - 0.2 - 0.25 * (-0.5f64).sin() + kk * coupling2 - 0.2;
        // The same numbers as decimals, computed by hand (sin 1.5 = 0.997495, sin 0.3 =
        // 0.295520, sin 0.5 = 0.479426): dd1 = 5.88 + 0.4 - 0.026597 + 0.099499*0.202004
        // + 0.1 = 6.373502, dd2 = -9.8 - 0.2 + 0.119856 - 0.020099 - 0.2 = -10.100243.
        let f = rhs(&co, t, &x, &u);
        assert_eq!(f[0], -0.3);
        assert_eq!(f[2], 0.5);
        assert!(close(f[1], dd1, 1e-15), "{} vs {}", f[1], dd1);
        assert!(close(f[3], dd2, 1e-15), "{} vs {}", f[3], dd2);
        assert!(close(f[1], 6.373502, 1e-6), "{}", f[1]);
        assert!(close(f[3], -10.100243, 1e-6), "{}", f[3]);
    }

    #[test]
    fn c_follows_the_masses() {
        let mut p = Params::PAPER;
        assert_eq!(p.c(), 0.5);
        assert_eq!(p.inv_gain(), 5.0);
        p.big_m = 30.0;
        assert!(close(p.c(), 0.25, 1e-15));
        assert!(close(p.inv_gain(), 2.5, 1e-15));
        p.m = 90.0;
        assert!(close(p.c(), 0.75, 1e-15));
    }

    #[test]
    fn the_paper_values_are_the_declared_starts() {
        let p = Params::PAPER;
        let fields = [
            p.g, p.big_m, p.m, p.l, p.k, p.omega, p.omega1, p.omega2, p.f,
        ];
        assert_eq!(fields, [9.8, 10.0, 10.0, 1.0, 1.0, 5.0, 2.0, 2.0, 1.0]);
        assert_eq!(fields, parameters::ALL.map(|d| d.start));
    }

    /// `Xi_i` by hand (the controller's `Xi` of eq. 2), in the form of docs/model.md.
    #[test]
    fn big_xi_by_hand() {
        let co = Coefficients::new(&Params::PAPER);
        // At t = 0: xi = 0, xt1 = 0, xt2 = F = 1; coupling = k (0 - 0.5)/5 = -0.1.
        // Xi_1 = 19.6 * 0.3 - (-0.3)^2 sin(0.3) - 0.1 * (0 - 0 - 0 + 1)
        // Xi_2 = 19.6 * (-0.5) - 0.5^2 sin(-0.5) - 0.1 * (0 + 0 - 1 + 0)
        let xi = big_xi_at(&co, 0.0, &State::new(0.3, -0.3, -0.5, 0.5));
        assert!(close(xi[0], 5.88 - 0.09 * 0.3f64.sin() - 0.1, 1e-15));
        assert!(close(xi[1], -9.8 + 0.25 * 0.5f64.sin() + 0.1, 1e-15));
        // At t with sin(omega t) = 1: t = pi/10; xt1 = xt2 - F = sin(pi/5).
        let t = std::f64::consts::PI / 10.0;
        let s = (std::f64::consts::PI / 5.0).sin();
        let coupling = (1.0 - 0.5) / 5.0;
        let xi = big_xi_at(&co, t, &State::new(0.2, 0.0, 0.1, 0.0));
        let x1 = 19.6 * 0.2 + coupling * (-0.2 + 0.1 - s + s + 1.0);
        let x2 = 19.6 * 0.1 + coupling * (-0.1 + 0.2 - s - 1.0 + s);
        assert!(close(xi[0], x1, 1e-15), "{} vs {x1}", xi[0]);
        assert!(close(xi[1], x2, 1e-15), "{} vs {x2}", xi[1]);
    }

    /// `Xi_i` is `ddtheta_i` with `U = d = 0`, also with unequal cart frequencies.
    #[test]
    fn big_xi_is_the_rhs_without_inputs() {
        let mut p = Params::PAPER;
        p.omega2 = 3.0;
        let co = Coefficients::new(&p);
        let x = State::new(0.4, -1.3, -0.6, 2.1);
        for t in [0.0, 0.7, 2.5] {
            let f = rhs(&co, t, &x, &Input::zeros());
            let xi = big_xi_at(&co, t, &x);
            assert_eq!([xi[0], xi[1]], [f[1], f[3]]);
            let u = Input::new(3.0, -2.0, 0.5, 0.25);
            let f = rhs(&co, t, &x, &u);
            assert!(close(f[1], xi[0] + 0.2 * 3.0 + 0.5, 1e-15));
            assert!(close(f[3], xi[1] + 0.2 * -2.0 + 0.25, 1e-15));
        }
    }

    #[test]
    fn signals_and_forcing_agree() {
        let mut p = Params::PAPER;
        for omega2 in [2.0, 3.0] {
            p.omega2 = omega2;
            let co = Coefficients::new(&p);
            let t = 0.7;
            let s = co.signals(t);
            assert_eq!(s.xi, (5.0 * t).sin());
            assert_eq!(s.xt1, (2.0 * t).sin());
            assert_eq!(s.xt2, (omega2 * t).sin() + 1.0);
            let fo = co.forcing_at(t);
            let kk = 0.2 * (s.xi - 0.5);
            assert!(close(fo.a, kk * s.xi, 1e-15));
            assert!(close(fo.b, kk * (s.xt2 - s.xt1), 1e-15));
        }
    }

    /// The Jacobian against central differences of [`rhs`] (step 1e-6: truncation error
    /// ~1e-12 times the third derivatives, rounding ~1e-10), tolerance 1e-8 relative.
    #[test]
    fn jacobian_matches_central_differences() {
        let mut p = Params::PAPER;
        p.omega2 = 3.0; // exercise the unequal-frequency branch too
        let co = Coefficients::new(&p);
        let t = 0.7;
        let xi = co.signals(t).xi;
        let x = State::new(0.4, -1.3, -0.6, 2.1);
        let u = Input::new(3.0, -2.0, 0.5, 0.25);
        let (dx, du) = jacobian(&co, xi, &x);
        let h = 1e-6;
        let e = |j: usize| State::from_fn(|i, _| if i == j { h } else { 0.0 });
        for j in 0..4 {
            let fd = (rhs(&co, t, &(x + e(j)), &u) - rhs(&co, t, &(x - e(j)), &u)) / (2.0 * h);
            let gd = (rhs(&co, t, &x, &(u + e(j))) - rhs(&co, t, &x, &(u - e(j)))) / (2.0 * h);
            for i in 0..4 {
                assert!(
                    close(dx[(i, j)], fd[i], 1e-8),
                    "df{i}/dx{j}: {} vs {}",
                    dx[(i, j)],
                    fd[i]
                );
                assert!(
                    close(du[(i, j)], gd[i], 1e-8),
                    "df{i}/du{j}: {} vs {}",
                    du[(i, j)],
                    gd[i]
                );
            }
        }
        // Not vacuous: the coupling and centripetal entries are nonzero here.
        assert!(dx[(1, 2)].abs() > 1e-3 && dx[(3, 3)].abs() > 1e-3);
    }
}
