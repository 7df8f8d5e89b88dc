//! The plane boundary value solver (in progress).

use crate::{Error, PlaneCurve, PlaneProblem, PlaneState, Solution};

/// Parameters of [`solve`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Target position accuracy relative to the length (default `1e-10`).
    pub tolerance: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params { tolerance: 1e-10 }
    }
}

/// A curve given by Chebyshev series of its tangent angle and position.
#[derive(Clone, Debug)]
pub struct ChebCurve {
    length: f64,
}

impl PlaneCurve for ChebCurve {
    fn length(&self) -> f64 {
        self.length
    }
    fn eval(&self, s: f64) -> PlaneState {
        let _ = s;
        unimplemented!()
    }
}

/// Solves a plane boundary value problem.
pub fn solve(problem: &PlaneProblem, params: &Params) -> Result<Solution<ChebCurve>, Error> {
    let _ = (problem.resolve()?, params);
    Err(Error::Numerical {
        reason: "not implemented".into(),
        iterations: 0,
        residual: f64::NAN,
    })
}
