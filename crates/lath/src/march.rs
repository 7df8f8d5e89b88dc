//! Marching the equilibrium equations from complete start data (in progress).

use crate::{Error, MarchProblem, PlaneCurve, PlaneState, Solution};

/// Parameters of [`march`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Target accuracy of the state relative to the length (default `1e-10`).
    pub tolerance: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params { tolerance: 1e-10 }
    }
}

/// A marched curve: the integrator's steps with dense output.
#[derive(Clone, Debug)]
pub struct MarchCurve {
    length: f64,
}

impl PlaneCurve for MarchCurve {
    fn length(&self) -> f64 {
        self.length
    }
    fn eval(&self, s: f64) -> PlaneState {
        let _ = s;
        unimplemented!()
    }
}

/// Integrates the equilibrium equations from the start.
pub fn march(problem: &MarchProblem, params: &Params) -> Result<Solution<MarchCurve>, Error> {
    problem.check()?;
    let _ = params;
    Err(Error::Numerical {
        reason: "not implemented".into(),
        iterations: 0,
        residual: f64::NAN,
    })
}
