//! The solved curve: Chebyshev series of the angle, its derivatives and the position.

use super::system::Layout;
use super::variation::series;
use crate::numerics::cheb;
use crate::numerics::grid::Grid;
use crate::{Energy, PlaneCurve, PlaneProblem, PlaneState};

/// A curve given by Chebyshev series of its tangent angle (and derivatives) and position.
#[derive(Clone, Debug)]
pub struct ChebCurve {
    length: f64,
    stiffness: f64,
    energy: Energy,
    origin: [f64; 2],
    /// `lam[k]`: series of `Lambda^(k)` (scaled) in `t = 2 s/L - 1`, `k <= 2n + 1`.
    lam: Vec<Vec<f64>>,
    /// Series of the scaled position relative to the start.
    x: Vec<f64>,
    y: Vec<f64>,
}

impl ChebCurve {
    pub(super) fn new(problem: &PlaneProblem, grid: &Grid, z: &[f64]) -> ChebCurve {
        let lay = Layout {
            n: grid.n,
            m: grid.m,
        };
        let mut lam = series(grid, z);
        lam.truncate(grid.m);
        let nodes = grid.values(&lam[0]);
        let c: Vec<f64> = nodes.iter().map(|l| l.cos()).collect();
        let s: Vec<f64> = nodes.iter().map(|l| l.sin()).collect();
        let l = problem.length;
        ChebCurve {
            length: l,
            stiffness: problem.stiffness,
            energy: problem.energy,
            origin: [z[lay.x0()] * l, z[lay.y0()] * l],
            lam,
            x: cheb::integrate_sigma(&grid.coeffs(&c)),
            y: cheb::integrate_sigma(&grid.coeffs(&s)),
        }
    }
}

impl PlaneCurve for ChebCurve {
    fn length(&self) -> f64 {
        self.length
    }

    fn eval(&self, s: f64) -> PlaneState {
        let l = self.length;
        let sigma = (s / l).clamp(0.0, 1.0);
        let t = 2.0 * sigma - 1.0;
        let d: Vec<f64> = self.lam.iter().map(|a| cheb::eval(a, t)).collect();
        let mut curvature = [0.0; crate::N_DERIV];
        for (j, c) in curvature.iter_mut().enumerate() {
            if j + 1 < d.len() {
                *c = d[j + 1] / l.powi(j as i32 + 1);
            }
        }
        let order = self.energy.order() as i32;
        PlaneState {
            s: sigma * l,
            point: [
                self.origin[0] + l * cheb::eval(&self.x, t),
                self.origin[1] + l * cheb::eval(&self.y, t),
            ],
            angle: d[0],
            curvature,
            moment: self.energy.moment(&d) * self.stiffness / l.powi(2 * order + 1),
        }
    }
}
