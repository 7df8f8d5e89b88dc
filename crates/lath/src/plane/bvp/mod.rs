//! The plane boundary value solver: Chebyshev spectral collocation in integral form.
//!
//! Lengths are scaled by `L` (`s = L sigma`), moments by `beta / L^(2n+1)` and forces by
//! `beta / L^(2n+2)`. Differentiating the equilibrium `M' = Fx sin(lambda) - Fy cos(lambda)`
//! (from `M(s) = M(0) - (r(s) - r(0)) x F`) with `M = (-1)^n beta lambda^(2n+1)` removes the
//! position from the field equation:
//!
//! ```text
//! (-1)^n Lambda^(2n+2) = fx sin(Lambda) - fy cos(Lambda)          (order n)
//! -Lambda'''' + 6 Lambda'^2 Lambda'' = fx sin(Lambda) - fy cos(Lambda)   (DES-alt)
//! ```
//!
//! The unknown is the highest derivative `u = Lambda^(m)`, `m = 2n + 2`, at `N`
//! Chebyshev-Lobatto nodes; `Lambda` and its lower derivatives are spectral integrals of `u`
//! plus `m` Taylor constants `c_k = Lambda^(k)(0)` (so `M(0)` is among them), and the end
//! position is the Clenshaw-Curtis quadrature of `(cos, sin) Lambda`. With the force `(fx, fy)`
//! and the start point, the `N + m + 4` unknowns meet `N` collocation equations and the
//! `n + 3` conditions at each end, solved by damped Newton with a dense LU. Integrating rather
//! than differentiating keeps the linear systems well conditioned (a fourth
//! derivative collocation matrix applied to the angle stalls near 1e-8).
//!
//! Globalisation: a direct Newton solve from the force-free curve that meets the angle and
//! curvature conditions; if that fails, continuation from it to the actual end conditions; if
//! the result is not a minimum of the energy (or nothing converged, as at the straight
//! bifurcation point of a pushed column), restarts along the unstable or softest modes of the
//! second variation, keeping the converged stable curve of least potential energy. The node
//! count is raised until the Chebyshev tail of the angle is below the tolerance.

mod arclength;
mod curve;
mod newton;
mod search;
mod system;
mod variation;

pub use curve::ChebCurve;

use crate::numerics::counter::Counter;
use crate::numerics::grid::Grid;
use crate::numerics::norms::max_abs;
use crate::plane::PlaneSolution;
use crate::{Error, PlaneProblem, Report, SolveParams};
use newton::{newton, scaled_residual};
use search::{attempt, regrid, tail_estimate};
use system::{scale_conditions, System};
use variation::strain_energy;

params! {
    /// Parameters of [`solve`].
    ///
    /// Built from [`Params::default`] with the `with_*` setters (the struct is
    /// `#[non_exhaustive]`: fields may be added without breaking callers); each field's doc gives
    /// its default.
    ///
    /// ```
    /// use lath::plane::bvp::Params;
    ///
    /// let params = Params::default().with_tolerance(1e-12).with_max_nodes(200);
    /// assert_eq!(params.tolerance, 1e-12);
    /// assert_eq!(params.max_nodes, 200);
    /// assert_eq!(params.min_nodes, 24); // the default
    /// ```
    pub struct Params {
        /// The accuracy and effort ([`SolveParams`], read and written through `Params`):
        /// - `tolerance`: target position accuracy relative to the length (default `1e-10`);
        /// - `min_nodes`: collocation nodes to start with (default 24);
        /// - `max_nodes`: most collocation nodes to use (default 400);
        /// - `max_iterations`: most Newton iterations per Newton solve (default 40).
        solve: SolveParams = SolveParams::new(1e-10, 24, 400, 40) => with_solve;
    }
}

solve_params!(Params);

/// Solves a plane boundary value problem ([`PlaneProblem`]) to `params.tolerance`.
///
/// Returns the curve of least potential energy among the stable equilibria found near the
/// natural start (see the module docs), or [`Error::Numerical`] when no equilibrium meeting the
/// conditions was found; never a curve that misses its conditions.
///
/// R1 of docs/mathematics.md §9: the Euler spiral `lambda = 0.1 + 0.5 s + 1.5 s^2` clamped to
/// its own end data is free of force and moment, with energy `beta/2 * 3^2 * L = 4.5`.
///
/// ```
/// # fn main() -> Result<(), lath::Error> {
/// use lath::{End, PlaneCurve, PlaneProblem, N_DERIV};
/// let clamp = |point: [f64; 2], angle: f64, kappa: f64| {
///     let mut curvature = [None; N_DERIV];
///     curvature[0] = Some(kappa);
///     End { point: Some(point), angle: Some(angle), curvature, ..End::default() }
/// };
/// let problem = PlaneProblem {
///     start: clamp([0.0, 0.0], 0.1, 0.5),
///     end: clamp([0.5639404407930605, 0.6183675279793057], 2.1, 3.5),
///     ..PlaneProblem::default() // DES, L = beta = 1
/// };
/// let sol = lath::plane::bvp::solve(&problem, &lath::plane::bvp::Params::default())?;
/// assert!((sol.energy - 4.5).abs() < 1e-10);
/// assert!(sol.force[0].abs() < 1e-10 && sol.force[1].abs() < 1e-10);
/// assert!(sol.moment0().abs() < 1e-10);
/// assert!((sol.curve.eval(0.5).angle - (0.1 + 0.25 + 0.375)).abs() < 1e-10);
/// # Ok(())
/// # }
/// ```
pub fn solve(problem: &PlaneProblem, params: &Params) -> Result<PlaneSolution<ChebCurve>, Error> {
    let resolved = problem.resolve()?;
    crate::problem::check_tolerance(params.tolerance)?;
    let energy = problem.energy;
    let order = energy.order();
    let m = 2 * order + 2;
    let target = scale_conditions(problem, &resolved);
    let mut notes = resolved.notes.clone();
    let fail = |reason: String, it: usize, res: f64| Error::Numerical {
        reason,
        iterations: it,
        residual: res,
    };
    let n0 = params.min_nodes.clamp(8, params.max_nodes.max(8));
    let mut count = Counter::default();
    let max_it = params.max_iterations;
    let no_equilibrium = |count: &Counter| {
        fail(
            "no equilibrium meets the end conditions (Newton, continuation, arclength \
             continuation and restarts along the buckling modes all failed)"
                .into(),
            count.iterations,
            count.best_residual,
        )
    };
    // the search on grids of growing size until it succeeds (boundary layers need more nodes)
    let mut n = n0;
    let (mut g, mut z) = loop {
        let g = Grid::get(n, m);
        if let Some((g, z, found)) =
            attempt(&g, energy, &target, max_it, params.max_nodes, &mut count)
        {
            notes.extend(found);
            break (g, z);
        }
        // Continuation grows its own grid where the path needs it; a whole new search on a
        // finer grid helps only where the start grid misses the shape altogether.
        if n >= params.max_nodes || n >= 4 * n0 {
            return Err(no_equilibrium(&count));
        }
        n = (2 * n).min(params.max_nodes);
    };

    // refine the grid until the Chebyshev tail meets the tolerance
    let sys = System {
        grid: &g,
        energy,
        conds: target.clone(),
    };
    let mut residual = scaled_residual(&sys, &z);
    let mut est = tail_estimate(&g, &z);
    while est > 0.1 * params.tolerance {
        let nn = ((g.n as f64 * 1.5).ceil() as usize).min(params.max_nodes);
        if nn <= g.n {
            return Err(fail(
                format!(
                    "the curve needs more than {} collocation nodes for tolerance {:e} (estimated error {:.1e})",
                    params.max_nodes, params.tolerance, est
                ),
                count.iterations,
                est,
            ));
        }
        let g2 = Grid::get(nn, m);
        let s2 = System {
            grid: &g2,
            energy,
            conds: target.clone(),
        };
        // from the coarse curve, else (an unresolved coarse curve) the whole search again
        let found = count
            .take(newton(&s2, regrid(&g, &g2, &z), max_it))
            .map(|z| (g2.clone(), z))
            .or_else(|| {
                attempt(&g2, energy, &target, max_it, params.max_nodes, &mut count)
                    .map(|(g, z, _)| (g, z))
            });
        let Some((g2, z2)) = found else {
            return Err(no_equilibrium(&count));
        };
        let s2 = System {
            grid: &g2,
            energy,
            conds: target.clone(),
        };
        residual = scaled_residual(&s2, &z2);
        est = tail_estimate(&g2, &z2);
        z = z2;
        g = g2;
    }
    let sys = System {
        grid: &g,
        energy,
        conds: target.clone(),
    };
    let curve = ChebCurve::new(problem, &g, &z);
    let l = problem.length;
    let beta = problem.stiffness;
    let fscale = beta / l.powi(m as i32);
    let lay = sys.layout();
    let force = [z[lay.fx()] * fscale, z[lay.fy()] * fscale];
    let mut report = Report::converged(count.iterations, residual, est, g.n, notes);
    let limit = crate::verify::limit(params.tolerance);
    crate::verify::plane(problem, &curve, force, limit, &mut report)?;
    Ok(PlaneSolution {
        energy_kind: energy,
        stiffness: beta,
        force,
        energy: strain_energy(&g, energy, &z) * beta / l.powi(2 * order as i32 + 1),
        report,
        curve,
    })
}
