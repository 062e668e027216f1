//! The plant's equations: docs/model.md eq. (1), its prescribed signals and its analytic Jacobian.
//!
//! States `x = [theta1, dtheta1, theta2, dtheta2]` (rad, rad/s); inputs
//! `u = [U1, U2, d1, d2]` (N.m, N.m, rad/s2, rad/s2).

use serde::{Deserialize, Serialize};

/// The physical parameters of docs/model.md, section "Plant".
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
    /// Spring constant `k` of the coupling.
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
    /// The paper's values (docs/model.md): `g=9.8, M=10, m=10, l=1, k=1, omega=5, omega1=omega2=2, F=1`.
    pub const PAPER: Self = Self {
        g: 9.8,
        big_m: 10.0,
        m: 10.0,
        l: 1.0,
        k: 1.0,
        omega: 5.0,
        omega1: 2.0,
        omega2: 2.0,
        f: 1.0,
    };

    /// `c = 1 - M/(m + M)` (docs/model.md, eq. 1).
    #[must_use]
    pub fn c(&self) -> f64 {
        1.0 - self.big_m / (self.m + self.big_m)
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
        let cml2 = c * p.m * p.l * p.l;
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
    pub fn drive(&self, u: &[f64; 4]) -> [f64; 2] {
        [u[0] * self.input_gain + u[2], u[1] * self.input_gain + u[3]]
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
pub fn rhs(co: &Coefficients, t: f64, x: &[f64; 4], u: &[f64; 4]) -> [f64; 4] {
    rhs_forced(co, &co.forcing_at(t), x, &co.drive(u))
}

/// [`rhs`] with the time-dependent coupling `forcing` and the input drive `w` precomputed:
/// the integrator's inner loop. The coupling term appears with opposite signs in the two lines
/// of eq. (1): `+q` for pendulum 1, `-q` for pendulum 2.
#[must_use]
#[inline(always)]
pub fn rhs_forced(co: &Coefficients, forcing: &Forcing, x: &[f64; 4], w: &[f64; 2]) -> [f64; 4] {
    let [th1, dth1, th2, dth2] = *x;
    let q = forcing.a * (th2 - th1) + forcing.b;
    [
        dth1,
        co.gravity * th1 - co.centripetal * dth1 * dth1 * th1.sin() + q + w[0],
        dth2,
        co.gravity * th2 - co.centripetal * dth2 * dth2 * th2.sin() - q + w[1],
    ]
}

/// The analytic Jacobian of [`rhs`] at `(t, x)`: `(df/dx, df/du)`, row `i` the derivative of
/// the `i`-th component of `f`, for `x = [theta1, dtheta1, theta2, dtheta2]` and
/// `u = [U1, U2, d1, d2]`. With `kk = k (xi - c l)/(c m l^2)`:
///
/// ```text
/// d ddtheta1/d theta1  = g/(c l) - (m/M) dtheta1^2 cos(theta1) - kk xi
/// d ddtheta1/d dtheta1 = -2 (m/M) dtheta1 sin(theta1)
/// d ddtheta1/d theta2  = kk xi
/// (and symmetrically for ddtheta2);  d ddtheta_i/d U_i = 1/(c m l^2),  d ddtheta_i/d d_i = 1
/// ```
#[must_use]
pub fn jacobian(co: &Coefficients, xi: f64, x: &[f64; 4]) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
    let [th1, dth1, th2, dth2] = *x;
    let a = co.coupling * (xi - co.cl) * xi;
    let (s1, c1) = th1.sin_cos();
    let (s2, c2) = th2.sin_cos();
    let mu = co.centripetal;
    let dx = [
        [0.0, 1.0, 0.0, 0.0],
        [
            co.gravity - mu * dth1 * dth1 * c1 - a,
            -2.0 * mu * dth1 * s1,
            a,
            0.0,
        ],
        [0.0, 0.0, 0.0, 1.0],
        [
            a,
            0.0,
            co.gravity - mu * dth2 * dth2 * c2 - a,
            -2.0 * mu * dth2 * s2,
        ],
    ];
    let g = co.input_gain;
    let du = [[0.0; 4], [g, 0.0, 1.0, 0.0], [0.0; 4], [0.0, g, 0.0, 1.0]];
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
        let x = [0.3, -0.3, -0.5, 0.5];
        let u = [2.0, -1.0, 0.1, -0.2];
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
        p.big_m = 30.0;
        assert!(close(p.c(), 0.25, 1e-15));
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let mut p = Params::PAPER;
        p.omega2 = 3.0; // exercise the unequal-frequency branch too
        let co = Coefficients::new(&p);
        let t = 0.7;
        let xi = co.signals(t).xi;
        let x = [0.4, -1.3, -0.6, 2.1];
        let u = [3.0, -2.0, 0.5, 0.25];
        let (dx, du) = jacobian(&co, xi, &x);
        let h = 1e-6;
        for j in 0..4 {
            let (mut xp, mut xm) = (x, x);
            xp[j] += h;
            xm[j] -= h;
            let (fp, fm) = (rhs(&co, t, &xp, &u), rhs(&co, t, &xm, &u));
            let (mut up, mut um) = (u, u);
            up[j] += h;
            um[j] -= h;
            let (gp, gm) = (rhs(&co, t, &x, &up), rhs(&co, t, &x, &um));
            for i in 0..4 {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!(
                    close(dx[i][j], fd, 1e-8),
                    "df{i}/dx{j}: {} vs {fd}",
                    dx[i][j]
                );
                let gd = (gp[i] - gm[i]) / (2.0 * h);
                assert!(
                    close(du[i][j], gd, 1e-8),
                    "df{i}/du{j}: {} vs {gd}",
                    du[i][j]
                );
            }
        }
    }
}
