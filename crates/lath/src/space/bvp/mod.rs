//! The spatial boundary value solver: Chebyshev spectral collocation in integral form in the
//! natural frame, the default 3D method.
//!
//! # Formulation
//!
//! Scaled to `L = beta = 1` (lengths by `L`, forces by `beta / L^(2n+2)`, moments and the torque
//! by `beta / L^(2n+1)`, `n` the energy order). In the natural frame `T, M1, M2`
//! (`T' = k1 M1 + k2 M2`, `M1' = -k1 T`, `M2' = -k2 T`, docs/mathematics.md §3) the moment law
//! ([`mod@crate::space::march`]) is `M.M2 = E1`, `M.M1 = -E2` with the Euler-Lagrange vector
//! `E = (-1)^n beta k^(2n)` (DES-alt `beta (2 |k|^2 k - k'')`), and `M.T = mu - (-1)^n beta W_n`
//! (the conserved `C` is the torque `mu`; DES `M.T = mu + beta (k1 k2' - k2 k1')`). Since
//! `M' = -T x F`, differentiating the perpendicular components removes the position:
//!
//! ```text
//! E1' = -F.M1 - k2 (M.T),    E2' = -F.M2 + k1 (M.T)
//! ```
//!
//! (order `n`: `(-1)^n beta k^(2n+1)` on the left). The unknown is `w = k^(2n+1)` at `N`
//! Chebyshev-Lobatto nodes; `k^(j)`, `j <= 2n`, are spectral integrals of `w` plus Taylor
//! constants `k^(j)(0)`. The frame is a unit quaternion `q` (body angular velocity
//! `omega = (0, -k2, k1)`), also in integral form, `q = q0 + S (q (x) (0, omega) / 2)` with `S`
//! the spectral integration matrix, so nothing is differentiated numerically and `kappa = 0`
//! is an ordinary point (no Frenet frame anywhere). The end point is the Clenshaw-Curtis
//! quadrature of `T`. With the force `F`, the start point and `q0`, the `6N + 4n + 12`
//! unknowns meet `6N` collocation rows, `2n + 5` end conditions at each end (position or
//! force; tangent or perpendicular moment; curvature vector and curvature rate or their
//! conjugates, see `conditions`), `|q0| = 1` and the frame gauge. Newton is damped, rows
//! scaled, the linear systems dense LU (faer).
//!
//! # Gauges
//!
//! - The natural frame's angle about `T(0)` is free: it is fixed by `M2(0) . g = 0` with `g`
//!   the `M1(0)` of the starting curve (the report's notes give `g`).
//! - Both ends free in position: the start is put at the origin (the applied forces must
//!   balance).
//! - Data unchanged by rotations about one axis (both ends on the axis and every prescribed
//!   vector along it or zero, as in the paper's Fig. 7): the rotation is fixed by putting the
//!   curve's midpoint `r(L/2)` in the plane through the axis spanned by the first of
//!   `perpendiculars(axis)` (for an axis along `x`: the `x, y` plane). The system then has one
//!   row more than unknowns and is solved by Gauss-Newton (QR). Data leaving two or three
//!   rotations free are refused ([`Error::Input`]).
//!
//! # Search
//!
//! Data that lie in one plane (points, tangents, curvature vectors and forces in it, moments
//! normal to it): the plane spectral solver ([`crate::plane::bvp::solve()`]) solves the plane problem at
//! torque 0, its curve (embedded, `k2 = 0`) starts Newton, and a nonzero torque is reached by
//! natural continuation. Otherwise: the curve marched from the start data with no force and
//! `k^(2n)(0) = 0` ([`crate::space::march()`], an exact equilibrium with the problem's torque)
//! meets the problem's condition types with its own values; those are blended into the target
//! values (positions, forces, moments, curvature vectors linearly, tangents along great circles)
//! by natural continuation with step halving. For data not in one plane this search runs on a
//! coarse grid
//! ([`Params::search_nodes`], 10 nodes: `6 * 10 + 4n + 12` unknowns, 76 for DES against 160 at
//! 24 nodes); its solution, interpolated to the working grid of
//! [`SolveParams::min_nodes`], starts a simplified (chord) Newton there (one Jacobian and LU, then
//! residual evaluations while the steps contract, else damped Newton). Where that fails, the
//! search is repeated on the working grid. The node count is then raised by half (each new
//! grid again solved by chord Newton from the interpolated curve) until the Chebyshev tail of
//! the quaternion (and of the curvature) is below `tolerance / 10`.
//!
//! Unlike the plane solver there is no stability check, no pseudo-arclength continuation and no
//! restart along the modes of the second variation: the result is the equilibrium the
//! continuation reaches. Where a continuation meets a fold of its path (the step halved below
//! 1/1024), Newton is tried at the target from each curve passed, latest first. Where nothing
//! reaches the data, the last resort is the paper's finite elements ([`crate::space::fem`], quintic,
//! 24 spans, with their own torque continuation): their curve, turned about the symmetry axis
//! into the midpoint gauge where there is one, starts the collocation Newton, which polishes it
//! to the tolerance, on the finite elements' branch. The paper's Fig. 7 set-up
//! (`examples/space-fig7.toml`) is reached by the torque continuation up to a torque of about
//! 96, where the path folds; at 100 it comes from the finite elements (slowly, nearly all of
//! the time going to the failing continuations; the notes say which start was used).
//!
//! Cost (`benches/space.rs`; the measured times are in `bench/RESULTS.md`): a random clamped
//! problem takes about 12 Newton steps, most on the coarse grid. One Newton step on the working
//! grid is a dense in-place LU of the `6N + 4n + 12` unknowns and one Jacobian evaluation, the
//! LU the larger part; the coarse search can reach another equilibrium than a search on the
//! working grid would (on 8 nodes the reversed R6 of the tests does).

// index loops over frame vectors and quaternion components read as the formulas
#![allow(clippy::needless_range_loop)]

mod chord;
mod conditions;
mod curve;
mod newton;
mod plane;
mod quat;
mod start;
mod system;

pub use curve::SpaceChebCurve;

use crate::numerics::counter::Counter;
use crate::numerics::grid::Grid;
use crate::space::{DVec3, SpaceProblem, SpaceSolution};
use crate::{Error, Report, SolveParams};

use curve::{strain_integral, tail_estimate};
pub use newton::Workspace;
use newton::{scaled_residual, Solves};
use start::{regrid, search};
use system::System;

params! {
    /// Parameters of [`solve`].
    ///
    /// Built from [`Params::default`] with the `with_*` setters (the struct is
    /// `#[non_exhaustive]`: fields may be added without breaking callers); each field's doc gives
    /// its default.
    ///
    /// ```
    /// use lath::space::bvp::Params;
    ///
    /// let params = Params::default().with_tolerance(1e-12).with_search_nodes(24);
    /// assert_eq!(params.tolerance, 1e-12);
    /// assert_eq!(params.search_nodes, 24);
    /// assert_eq!(params.max_nodes, 200); // the default
    /// ```
    pub struct Params {
        /// The accuracy and effort ([`SolveParams`], read and written through `Params`):
        /// - `tolerance`: target position accuracy relative to the length (default `1e-10`);
        /// - `min_nodes`: collocation nodes to start with (default 24);
        /// - `max_nodes`: most collocation nodes to use (default 200);
        /// - `max_iterations`: most Newton iterations per Newton solve (default 40).
        solve: SolveParams = SolveParams::new(1e-10, 24, 200, 40) => with_solve;
        /// Collocation nodes of the search (start and continuation) before the working grid of
        /// `min_nodes` for data not in one plane (default 10; a value `>= min_nodes` searches on
        /// the working grid only).
        /// The coarse solution, interpolated, starts Newton on the working grid; where that fails
        /// the search is repeated there.
        search_nodes: usize = 10 => with_search_nodes;
    }
}

solve_params!(Params);

/// Solves a spatial boundary value problem ([`SpaceProblem`]) to `params.tolerance`.
///
/// See the module documentation for the method, the gauges and the search. The report gives
/// the Newton iterations over the whole search, the largest row-scaled residual of the final
/// discrete system, the node count and, as `error_estimate`, the Chebyshev tail.
///
/// # Errors
///
/// [`Error::Input`] for invalid data (non-positive length or stiffness, non-finite values, an
/// applied load where the quantity it pairs with is prescribed, a curvature vector not
/// perpendicular to the prescribed tangent, a non-zero curvature vector with a free tangent,
/// end points at least the length apart, an undetermined orientation, bad parameters);
/// [`Error::Numerical`] when no equilibrium meeting the conditions was found or the curve needs
/// more than `max_nodes` nodes.
///
/// R5 of docs/mathematics.md §9: the helix `kappa = 2`, `tau = 0.7`, `L = 3` clamped to its own
/// end data with no torque is its own solution, with energy `beta/2 kappa^2 tau^2 L = 2.94`
/// and the axial force `F = w beta tau (kappa^2 - tau^2) = 5.206289658672479`.
///
/// ```
/// # fn main() -> Result<(), lath::Error> {
/// use lath::space::{DVec3, SpaceEnd, SpaceProblem};
/// let (kappa, tau, l) = (2.0f64, 0.7, 3.0);
/// let w = kappa.hypot(tau); // r(s) = (R cos ws, R sin ws, h w s), R = kappa/w^2, h = tau/w^2
/// let at = |s: f64| {
///     let (sn, cs) = (w * s).sin_cos();
///     SpaceEnd {
///         point: Some(DVec3::new(kappa * cs, kappa * sn, tau * w * s) / (w * w)),
///         tangent: Some(DVec3::new(-kappa * sn, kappa * cs, tau) / w),
///         curvature: Some(-kappa * DVec3::new(cs, sn, 0.0)),
///         ..SpaceEnd::default()
///     }
/// };
/// let (start, end, energy) = (at(0.0), at(l), lath::Energy::DES);
/// let problem = SpaceProblem { length: l, stiffness: 1.0, energy, start, end, torque: 0.0 };
/// let sol = lath::space::bvp::solve(&problem, &lath::space::bvp::Params::default())?;
/// assert!((sol.energy - 2.94).abs() < 1e-9);
/// assert!((sol.force - 5.206289658672479 * DVec3::Z).length() < 1e-8);
/// # Ok(())
/// # }
/// ```
pub fn solve(
    problem: &SpaceProblem,
    params: &Params,
) -> Result<SpaceSolution<SpaceChebCurve>, Error> {
    solve_with(problem, params, &mut Workspace::new())
}

/// [`solve`] in the buffers of `workspace`, for callers that solve many problems (a thread of
/// `lath batch` lends one through `lath::solve_with`); the result is the same bits as
/// [`solve`]'s.
///
/// # Errors
///
/// As [`solve`].
pub fn solve_with(
    problem: &SpaceProblem,
    params: &Params,
    workspace: &mut Workspace,
) -> Result<SpaceSolution<SpaceChebCurve>, Error> {
    let resolved = conditions::resolve(problem)?;
    crate::problem::check_tolerance(params.tolerance)?;
    let energy = problem.energy;
    let order = energy.order();
    let m = 2 * order + 1;
    let (l, beta) = (problem.length, problem.stiffness);
    let mscale = l.powi(2 * order as i32 + 1) / beta;
    let mu = problem.torque * mscale;
    if !mu.is_finite() {
        return Err(Error::input(
            "torque",
            "overflows when made nondimensional with the length",
        ));
    }
    let max_nodes = params.max_nodes.max(8);
    let n0 = params.min_nodes.clamp(8, max_nodes);
    let max_it = params.max_iterations;
    let mut solves = Solves::new(workspace);
    let system = |nodes: usize| System {
        grid: Grid::get(nodes, m),
        energy,
        n: order,
        m,
        mu,
        conds: resolved.conds.clone(),
        gauge: DVec3::X,
        axis: resolved.axis,
    };
    let fail = |reason: String, count: &Counter, residual: f64| Error::Numerical {
        reason,
        iterations: count.iterations,
        residual,
    };
    let no_equilibrium = |count: &Counter| {
        fail(
            "no equilibrium meets the end conditions (Newton from the plane curve, the marched \
             curve and the finite element curve, with continuation in the torque or the end \
             data, all failed)"
                .into(),
            count,
            count.best_failed,
        )
    };
    let mut notes = resolved.notes.clone();
    let mut nodes = n0;
    let coarse = params.search_nodes.max(8);
    // plane data start from the plane solver's curve on the working grid directly
    let from_coarse = if coarse < n0 && plane::plane_problem(problem).is_none() {
        let base = system(coarse);
        search(
            problem,
            &resolved,
            &base,
            params.tolerance,
            max_it,
            &mut solves,
        )
        .and_then(|(zc, g, found)| {
            let sc = System { gauge: g, ..base };
            let s0 = System {
                gauge: g,
                ..system(n0)
            };
            let z0 = solves.chord(&s0, regrid(&sc, &s0, &zc), max_it)?;
            Some((s0, z0, g, found))
        })
    } else {
        None
    };
    let (mut sys, mut z) = if let Some((s0, z0, g, found)) = from_coarse {
        notes.extend(found);
        notes.push(format!(
            "searched on {coarse} nodes, then interpolated to {n0}"
        ));
        notes.push(gauge_note(g));
        (s0, z0)
    } else {
        loop {
            let base = system(nodes);
            if let Some((z, g, found)) = search(
                problem,
                &resolved,
                &base,
                params.tolerance,
                max_it,
                &mut solves,
            ) {
                notes.extend(found);
                notes.push(gauge_note(g));
                break (System { gauge: g, ..base }, z);
            }
            if nodes >= max_nodes || nodes >= 4 * n0 {
                return Err(no_equilibrium(&solves.count));
            }
            nodes = (2 * nodes).min(max_nodes);
        }
    };
    let mut est = tail_estimate(&sys, &z);
    while est > 0.1 * params.tolerance {
        let nn = ((sys.nodes() as f64 * 1.5).ceil() as usize).min(max_nodes);
        if nn <= sys.nodes() {
            return Err(fail(
                format!(
                    "the curve needs more than {max_nodes} collocation nodes for tolerance {:e} \
                     (estimated error {est:.1e})",
                    params.tolerance
                ),
                &solves.count,
                est,
            ));
        }
        let s2 = System {
            grid: Grid::get(nn, m),
            ..sys.clone()
        };
        let found = solves
            .chord(&s2, regrid(&sys, &s2, &z), max_it)
            .map(|z2| (s2.clone(), z2))
            .or_else(|| {
                let base = system(nn);
                search(
                    problem,
                    &resolved,
                    &base,
                    params.tolerance,
                    max_it,
                    &mut solves,
                )
                .map(|(z, g, _)| (System { gauge: g, ..base }, z))
            });
        let Some((s2, z2)) = found else {
            return Err(no_equilibrium(&solves.count));
        };
        est = tail_estimate(&s2, &z2);
        sys = s2;
        z = z2;
    }
    let residual = scaled_residual(&sys, &z);
    if residual.is_nan() || residual >= 1e-8 {
        return Err(fail(
            format!("the discrete equations are met only to {residual:.1e}"),
            &solves.count,
            residual,
        ));
    }
    let curve = SpaceChebCurve::new(&sys, &z, l, beta);
    let fscale = beta / l.powi(2 * order as i32 + 2);
    let force = sys.force(&z) * fscale;
    let mut report = Report::converged(solves.count.iterations, residual, est, sys.nodes(), notes);
    let limit = crate::verify::limit(params.tolerance);
    crate::verify::space(problem, &curve, force, [limit; 2], &mut report)?;
    Ok(SpaceSolution {
        energy_kind: energy,
        stiffness: beta,
        force,
        torque: problem.torque,
        energy: 0.5 * strain_integral(&sys, &z) * beta / l.powi(2 * order as i32 + 1),
        report,
        curve,
    })
}

/// The report's note on the frame gauge `M2(0) . g = 0`.
fn gauge_note(g: DVec3) -> String {
    format!(
        "gauge: the natural frame's angle about T(0) is fixed by M2(0) . g = 0 with g = {g} \
         (M1(0) is g's part perpendicular to T(0), up to sign)"
    )
}

/// The largest relative difference between the analytic Jacobian and central differences at a
/// pseudo-random state of `problem`'s discrete system on `nodes` nodes.
#[cfg(test)]
fn jacobian_check(problem: &SpaceProblem, nodes: usize, seed: u64) -> Result<f64, Error> {
    let resolved = conditions::resolve(problem)?;
    let order = problem.energy.order();
    let m = 2 * order + 1;
    let sys = System {
        grid: Grid::get(nodes, m),
        energy: problem.energy,
        n: order,
        m,
        mu: problem.torque,
        conds: resolved.conds,
        gauge: DVec3::new(0.3, -0.5, 0.8),
        axis: resolved.axis,
    };
    let mut s = seed;
    let mut rand = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let z: Vec<f64> = (0..sys.len()).map(|_| rand()).collect();
    let mut jac = Vec::new();
    sys.eval(&z, Some(&mut jac));
    let nz = sys.len();
    let mut worst = 0.0f64;
    for j in 0..nz {
        let h = 1e-6;
        let (mut zp, mut zm) = (z.clone(), z.clone());
        zp[j] += h;
        zm[j] -= h;
        let (rp, rm) = (sys.eval(&zp, None), sys.eval(&zm, None));
        for i in 0..sys.rows() {
            let fd = (rp[i] - rm[i]) / (2.0 * h);
            let an = jac[i * nz + j];
            worst = worst.max((fd - an).abs() / (1.0 + an.abs()));
        }
    }
    Ok(worst)
}

#[cfg(test)]
mod tests {
    use crate::space::{DVec3, SpaceEnd, SpaceProblem};
    use crate::Energy;

    /// The end of the R1 Euler spiral clamped in position, tangent and curvature.
    fn end(point: [f64; 2], angle: f64, kappa: f64) -> SpaceEnd {
        let (s, c) = angle.sin_cos();
        SpaceEnd {
            point: Some(DVec3::new(point[0], point[1], 0.0)),
            tangent: Some(DVec3::new(c, s, 0.0)),
            curvature: Some(DVec3::new(-s, c, 0.0) * kappa),
            ..Default::default()
        }
    }

    #[test]
    fn jacobian() {
        // R1, the Euler spiral `lambda = 0.1 + 0.5 s + 1.5 s^2`, in 3D
        let space = SpaceProblem {
            length: 1.0,
            stiffness: 1.0,
            energy: Energy::DES,
            start: end([0.0, 0.0], 0.1, 0.5),
            end: end([0.5639404407930605, 0.6183675279793057], 2.1, 3.5),
            torque: 0.0,
        };
        for e in [
            Energy::ELASTICA,
            Energy::DES,
            Energy::DesAlt,
            Energy::Order(2),
        ] {
            let mut p = space;
            p.energy = e;
            p.torque = 0.7;
            if e == Energy::ELASTICA {
                p.start.curvature = None;
                p.end.curvature = None;
            }
            let w = super::jacobian_check(&p, 10, 3).unwrap();
            println!("{e:?}: {w:e}");
            assert!(w < 1e-6, "{e:?}: {w}");
        }
    }
}
