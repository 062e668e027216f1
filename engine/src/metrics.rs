//! The study metrics of a run, taken on the data array in Rust so that a study that wants only
//! its metrics row gets no trajectory: the arithmetic of `tcipc.sim.metrics.run_metrics` (numpy's
//! `max`, which propagates NaN, and `nanmax`, which ignores it), so that both give the same
//! values to the bit (`tests/test_engines.py` keeps the Python functions as the oracle).

/// The tolerances of the settling times, in rad.
pub const SETTLE_TOLERANCES: [f64; 2] = [1e-2, 1e-3];

/// Where the metrics' inputs live in a row of the data array (the time is column 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MetricColumns {
    /// The angle errors `e1, e2`.
    pub e: [usize; 2],
    /// The controls `U1, U2`.
    pub u: [usize; 2],
}

/// The metrics of rows `0..=n_done`, in the sense of `tcipc.sim.metrics.run_metrics`.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyMetrics {
    /// Per tolerance of [`SETTLE_TOLERANCES`]: the time after which `max(|e1|, |e2|)` stays
    /// below it up to the end; None if the run did not complete or never settled.
    pub settle: [Option<f64>; 2],
    /// The largest `|U1|, |U2|`, NaN values ignored (NaN if every value is NaN).
    pub peak_abs_u: f64,
    /// The largest `max(|e1|, |e2|)` over the rows with `t >= t_end - tail - 1e-12`; None if
    /// the run did not complete or it is not finite.
    pub ultimate_bound: Option<f64>,
}

/// numpy's `maximum`: NaN if either is NaN.
#[inline]
fn max_nan(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// The metrics of rows `0..=n_done` of `data` (`ncol` values a row), of a run that completed
/// or not.
pub fn study_metrics(
    data: &[f64],
    ncol: usize,
    n_done: usize,
    completed: bool,
    cols: MetricColumns,
    tail: f64,
) -> StudyMetrics {
    let rows = data.chunks_exact(ncol).take(n_done + 1);
    let err = |row: &[f64]| max_nan(row[cols.e[0]].abs(), row[cols.e[1]].abs());
    let t_end = data[n_done * ncol];
    let window_start = t_end - tail - 1e-12;
    // the last row not below each tolerance
    let mut last_bad: [Option<usize>; 2] = [None; 2];
    let mut peak = f64::NAN;
    let mut bound = f64::NEG_INFINITY;
    for (r, row) in rows.enumerate() {
        let e = err(row);
        for (bad, tol) in last_bad.iter_mut().zip(SETTLE_TOLERANCES) {
            // a NaN is not below
            if e.is_nan() || e >= tol {
                *bad = Some(r);
            }
        }
        for &c in &cols.u {
            let u = row[c].abs();
            // NaN ignored: nanmax
            if peak.is_nan() || u > peak {
                peak = u;
            }
        }
        if row[0] >= window_start {
            bound = max_nan(bound, e);
        }
    }
    let settle = last_bad.map(|bad| match bad {
        _ if !completed => None,
        Some(b) if b == n_done => None,
        Some(b) => Some(data[(b + 1) * ncol]),
        None => Some(data[0]),
    });
    StudyMetrics {
        settle,
        peak_abs_u: peak,
        ultimate_bound: (completed && bound.is_finite()).then_some(bound),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows of (t, e1, e2, U1, U2).
    fn data(rows: &[[f64; 5]]) -> Vec<f64> {
        rows.iter().flatten().copied().collect()
    }

    const COLS: MetricColumns = MetricColumns {
        e: [1, 2],
        u: [3, 4],
    };

    #[test]
    fn settling_peak_and_bound() {
        let d = data(&[
            [0.0, 0.5, -0.1, 3.0, -7.0],
            [0.5, 0.005, 0.0, 1.0, 2.0],
            [1.0, -0.0005, 0.002, f64::NAN, 1.0],
            [1.5, 0.0001, -0.0002, 0.5, 0.5],
        ]);
        let m = study_metrics(&d, 5, 3, true, COLS, 0.5);
        assert_eq!(m.settle, [Some(0.5), Some(1.5)]);
        assert_eq!(m.peak_abs_u, 7.0);
        // the rows from t = 1.0 on
        assert_eq!(m.ultimate_bound, Some(0.002));
    }

    #[test]
    fn not_settled_at_the_end_and_not_completed() {
        let d = data(&[[0.0, 0.0, 0.0, 1.0, 1.0], [0.1, 0.5, 0.0, 2.0, 1.0]]);
        let m = study_metrics(&d, 5, 1, true, COLS, 1.0);
        assert_eq!(m.settle, [None, None]);
        assert_eq!(m.ultimate_bound, Some(0.5));
        let m = study_metrics(&d, 5, 0, false, COLS, 1.0);
        assert_eq!(m.settle, [None, None]);
        assert_eq!(m.peak_abs_u, 1.0);
        assert_eq!(m.ultimate_bound, None);
    }

    #[test]
    fn nan_propagates_into_the_bound_and_is_ignored_by_the_peak() {
        let d = data(&[[0.0, f64::NAN, 0.0, f64::NAN, f64::NAN]]);
        let m = study_metrics(&d, 5, 0, true, COLS, 1.0);
        assert_eq!(m.settle, [None, None]);
        assert!(m.peak_abs_u.is_nan());
        assert_eq!(m.ultimate_bound, None);
    }
}
