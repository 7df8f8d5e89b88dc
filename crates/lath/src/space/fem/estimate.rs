//! The a-posteriori position error estimate of a finite element solution (Richardson).
//!
//! With `E` spans of degree `p` the position error behaves like `C h^q`, `h = 1/E`, with the
//! observed order `q = 2 (p - 2)` ([`position_order`]: 2 cubic, 4 quartic, 6 quintic; measured
//! on R1 by `examples/fem_convergence.rs`). A second solve on `E' = E/2` spans (rounded down;
//! `E' = 2` for `E = 1`) started from the solution gives the difference
//! `d = max_s |r_E(s) - r_E'(s)| / L` over arc-length samples, and the estimate of the error of
//! `r_E` is `d / |(E/E')^q - 1|`. It assumes both solves are in the asymptotic range and above
//! the round-off floor (near `1e-13` for quintic elements); outside it the estimate can be off
//! by more (see the tests in `tests/fem.rs` for the measured ratio to the true error).

use super::{solve_raw, FemSolution, Params};
use crate::space::SpaceProblem;

/// Samples of the position difference: at least this many, and at least 4 per span.
const MIN_SAMPLES: usize = 101;

/// The observed order `q` of the position error in the span width for B-spline degree `p`:
/// `2 (p - 2)`.
pub fn position_order(degree: usize) -> i32 {
    2 * (degree as i32 - 2)
}

/// `sol` with `report.error_estimate` filled in (if `params.error_estimate`) and a note saying
/// how; NaN with a note if the second solve fails.
pub(super) fn with_estimate(
    problem: &SpaceProblem,
    params: &Params,
    mut sol: FemSolution,
) -> FemSolution {
    if !params.error_estimate {
        return sol;
    }
    let e = params.elements;
    let other = if e >= 2 { e / 2 } else { 2 };
    let second = Params {
        elements: other,
        ..*params
    };
    let fine = &sol.curve;
    match solve_raw(problem, &second, &|u| fine.point_at(u)) {
        Ok(s2) => {
            let l = problem.length;
            let n = MIN_SAMPLES.max(4 * e.max(other) + 1);
            let d = (0..n)
                .map(|i| {
                    let s = l * i as f64 / (n - 1) as f64;
                    let a = fine.point_at(fine.parameter(s));
                    let b = s2.curve.point_at(s2.curve.parameter(s));
                    a.distance(b)
                })
                .fold(0.0, f64::max)
                / l;
            let q = position_order(params.degree);
            let ratio = e as f64 / other as f64;
            let est = d / (ratio.powi(q) - 1.0).abs();
            sol.report.error_estimate = est;
            sol.report.notes.push(format!(
                "error estimate {est:.1e}: Richardson with a second solve on {other} spans \
                 ({} Newton iterations), position difference {d:.1e} L, assumed order {q}",
                s2.report.iterations
            ));
        }
        Err(err) => {
            sol.report.error_estimate = f64::NAN;
            sol.report.notes.push(format!(
                "no error estimate: the second solve on {other} spans failed ({err})"
            ));
        }
    }
    sol
}
