//! The curve trait shared by every solver.

use crate::problem::N_DERIV;

/// The state of a plane curve at arc length `s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneState {
    /// Arc length.
    pub s: f64,
    /// Position `r(s)`.
    pub point: [f64; 2],
    /// Tangent angle `lambda(s)`, radians anticlockwise from +x (continuous, not wrapped).
    pub angle: f64,
    /// `curvature[j] = d^j kappa / ds^j` for `j <= 2n` (order `n`); later entries are 0.
    pub curvature: [f64; N_DERIV],
    /// The internal moment `M(s)` (sign convention: docs/mathematics.md §1).
    pub moment: f64,
}

impl PlaneState {
    /// Unit tangent `(cos lambda, sin lambda)`.
    pub fn tangent(&self) -> [f64; 2] {
        [self.angle.cos(), self.angle.sin()]
    }
}

/// A plane curve parametrised by arc length on `[0, length]`.
pub trait PlaneCurve {
    /// The arc length `L`.
    fn length(&self) -> f64;
    /// The state at arc length `s`, `0 <= s <= L` (clamped to that range).
    fn eval(&self, s: f64) -> PlaneState;

    /// `n` states uniform in arc length, both ends included (`n >= 2`; `n == 1` gives the start).
    fn samples(&self, n: usize) -> Vec<PlaneState> {
        sample_positions(self.length(), n)
            .map(|s| self.eval(s))
            .collect()
    }
}

/// `n` arc lengths uniform on `[0, l]`, both ends included (`n == 1`: the start only).
pub(crate) fn sample_positions(l: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| {
        if n == 1 {
            0.0
        } else {
            l * i as f64 / (n - 1) as f64
        }
    })
}
