//! The paper's finite element method (its Fig. 7): B-spline elements on the curve, in 3D.
//!
//! # Discretisation
//!
//! The unknown is a clamped uniform B-spline `r(u) = sum_i B_i(u) P_i`, `u in [0, 1]`, of degree
//! `p` in `3..=5` (3 is the paper's four-noded cubic element) with `E` spans, so `E + p` control
//! points. The arc length is not the parameter. Everything is scaled to `L = beta = 1`
//! internally (lengths by `L`, forces by `beta / L^(2n+2)`, moments and the torque by
//! `beta / L^(2n+1)`, energies by `beta / L^(2n+1)`, `n` the energy order).
//!
//! **Energy.** `U = beta/2 * integral density ds` with `ds = |r'| du` and the density
//! (DES `|X|^2 = |T''|^2 - (T''.T)^2`, DES-alt `|T''|^2`, elastica `|T'|^2`) from the general
//! formulas for `T = r'/|r'|` and its arc-length derivatives in terms of `r', r'', r'''` (valid
//! for any parametrisation), integrated by `p + 3` Gauss-Legendre points per span. The
//! discrete energy is therefore the exact energy of the discrete curve.
//!
//! **Inextensibility.** `|r'| = 1` (in scaled units, i.e. `s = L u`) is imposed by Lagrange
//! multipliers in mixed (weak) form: the tension-like multiplier field
//! `lambda(u) = sum_j lambda_j psi_j(u)` lives in the degree `p - 1` B-spline space on the same
//! knots (`E + p - 1` unknowns) and the constraints are
//! `c_j = E * integral psi_j (|r'|^2 - 1) du = 0`, evaluated with the same Gauss points (exact:
//! the integrand is a polynomial of degree `3p - 3` per span). This is the Gauss-point
//! multiplier method with the multiplier space chosen to match the one tangential degree of
//! freedom per basis function: collocating `|r'| = 1` at every Gauss point would give about
//! `p + 3` constraints per span against 3 unknowns (locking), a single point per span leaves
//! zero-energy reparametrisation modes. No penalty is involved, so the stretch error is a pure
//! discretisation error; [`FemSolution::max_stretch_error`] reports `max | |r'|/L - 1 |` over
//! 32 points per span.
//!
//! **Torque.** The constant torque `mu` about the tangent (docs/mathematics.md §4) is statically
//! equivalent to the distributed load `p = mu T x T''` per unit arc length (eq. 28; derived: with
//! `M = M_b + mu T`, `M' + T x F = 0` and `(mu T)' = mu T' = T x (-mu T x T')`, the force
//! `F~ = F - mu T x T'` balances the bending moment `M_b` alone and `F~' = -mu T x T''`). Its
//! virtual work `integral p . dr ds` enters the residual (it is not conservative, so the Newton
//! matrix is not symmetric). `F` of the torque picture, the constant internal force, is
//! `F~ + mu T x K`.
//!
//! **End conditions** (see `ends`): position, tangent and curvature vector as constraints with
//! multipliers (the reactions), free quantities with their natural conditions and applied
//! loads ([`SpaceEnd::force`](crate::space::SpaceEnd), `moment`), and the paper's Fig. 7 mix
//! (tangent free, `K = 0` and `X = 0`, the end moment a reaction). At least one end must be
//! placed (the translation is otherwise free); the orientation must be fixed by the conditions
//! (else the Newton matrix is singular and [`Error::Numerical`] results).
//!
//! **Solution.** Newton on the KKT system (exact Jacobian by hyper-dual numbers, dense LU with
//! partial pivoting from faer, rows scaled by their largest entry, step halving on the
//! row-scaled residual norm) from a least-squares fit of an initial guess: by default the cubic
//! Hermite curve through the end points with the given tangents (the chord direction where
//! free), plus a bump `A (1 - cos 2 pi u)/2` (`A sin(pi u)` where both tangents are free) in the
//! direction `perpendicular(chord)` (`y` for a chord along `x`) sized to make the length `L`.
//! Other starts: [`solve_with_guess`].
//!
//! **Accuracy** (measured on the R1 Euler spiral, `examples/fem_convergence.rs`, the orders
//! expected of these elements): cubic elements give position and energy errors `O(h^2)`,
//! `kappa'` only `O(h)` (piecewise constant third derivative), stretch `O(h^3)`; quintic elements
//! give position and energy `O(h^6)` down to a round-off floor near `1e-13` in position (reached
//! near 64 spans), `kappa'` `O(h^3)`, stretch `O(h^5)`. The Newton matrix has a condition number
//! growing like `h^-6`, so the floor rises with the element count.
//!
//! **Error estimate** (`Report::error_estimate`, on by default, [`Params::error_estimate`]):
//! Richardson extrapolation from one more solve on half the spans, started from the solution.
//! With the observed position order `q` ([`position_order`]: 2 cubic, 4 quartic, 6 quintic) and
//! `d = max_s |r_E(s) - r_E/2(s)| / L`, the estimate is `d / (2^q - 1)`. On R1 and the R5 helix
//! it lies within a factor 3 of the true error once both solves are in the asymptotic range
//! (`tests/fem.rs`); it does not see the round-off floor, so below about `1e-12` it may
//! underestimate. Where the observed order differs from `q` the estimate is off by the ratio: on
//! the Fig. 7 set-up (tangents free, `K = X = 0` at the ends) cubic elements converge only at
//! first order in position and the estimate is about 2.5 times too small; quintic ones converge
//! faster than 6 there and it is up to 4.4 times too large (`benches/fem.rs`). Cost: 3-4
//! Newton iterations on a system of half the size plus the arc-length inversion of both curves
//! at the samples (its measured share of the solve's time is in `bench/RESULTS.md`).

mod bspline;
mod curve;
mod ends;
mod estimate;
mod geometry;
mod system;

pub use curve::FemCurve;
pub use estimate::position_order;

use crate::numerics::continuation::{self, Steps};
use crate::space::{DVec3, SpaceProblem};
use crate::{Energy, Error, Report};
use bspline::{gauss_legendre, Basis};
use ends::Scales;
use faer::linalg::solvers::Solve;
use faer::Mat;
use system::{newton, System};

params! {
    /// Parameters of [`solve`].
    ///
    /// Built from [`Params::default`] with the `with_*` setters (the struct is
    /// `#[non_exhaustive]`: fields may be added without breaking callers); each field's doc gives
    /// its default.
    ///
    /// ```
    /// use lath::space::fem::Params;
    ///
    /// let params = Params::default().with_degree(5).with_elements(16).with_error_estimate(false);
    /// assert_eq!((params.degree, params.elements), (5, 16));
    /// assert!(!params.error_estimate);
    /// assert_eq!(params.tolerance, 1e-12); // the default
    /// ```
    pub struct Params {
        /// B-spline degree, 3 (the paper's cubic element), 4 or 5 (default 3).
        degree: usize = 3 => with_degree;
        /// Number of spans (elements), at least 1 (default 32).
        elements: usize = 32 => with_elements;
        /// Newton tolerance on the row-scaled residual (each KKT row divided by its largest
        /// Jacobian entry; default `1e-12`).
        tolerance: f64 = 1e-12 => with_tolerance;
        /// Most Newton iterations (default 50).
        max_iterations: usize = 50 => with_max_iterations;
        /// Whether to compute the a-posteriori position error estimate
        /// ([`Report::error_estimate`], see the module docs): one more solve on half the spans,
        /// started from the solution. When false the estimate is NaN (default `true`).
        error_estimate: bool = true => with_error_estimate;
    }
}

/// A finite element solution.
#[derive(Clone, Debug)]
pub struct FemSolution {
    /// The curve.
    pub curve: FemCurve,
    /// The strain energy `beta/2 * integral density ds` of the discrete curve.
    pub energy: f64,
    /// The constant internal force `F` of the torque picture (docs/mathematics.md §4), from the
    /// multipliers of the position constraint at the end (`F(L)` = the reaction there plus
    /// `mu T x K`), or at the start (`F(0) = -reaction + mu T x K`) if only the start is placed.
    pub force: DVec3,
    /// The worst `| |r'(u)|/L - 1 |` over 32 points per span.
    pub max_stretch_error: f64,
    /// Diagnostics: `nodes` is the number of control points, `error_estimate` the
    /// a-posteriori estimate of the position error relative to `L` (module docs, "Error
    /// estimate"; NaN where [`Params::error_estimate`] is off or the second solve failed).
    pub report: Report,
}

/// Solves `problem` from the default initial guess (see the module docs); where Newton does not
/// converge from it and there is a torque, by continuation in the torque from `mu = 0` (the
/// torque-free curve), each step starting from the previous curve, in 8 equal steps, halving a
/// step that fails (down to `mu / 256`). The notes say when continuation was used. The error
/// estimate (if [`Params::error_estimate`]) is computed once, for the final curve.
///
/// R3 of docs/mathematics.md §9: a strip clamped straight at both ends (`lambda = kappa = 0`)
/// with its ends pushed to `d = 0.9` of its length apart buckles into the arch with
/// `P = 4032.6524074` and mid deflection `0.1854378071` (`beta = L = 1`), here to about
/// `1e-6` with 16 elements of degree 5:
///
/// ```
/// # fn main() -> Result<(), lath::Error> {
/// use lath::space::fem::{solve, Params};
/// use lath::space::{DVec3, SpaceCurve, SpaceEnd, SpaceProblem};
/// let clamp = |x: f64| SpaceEnd {
///     point: Some(DVec3::new(x, 0.0, 0.0)),
///     tangent: Some(DVec3::X),
///     curvature: Some(DVec3::ZERO),
///     ..SpaceEnd::default()
/// };
/// let (start, end, energy) = (clamp(0.0), clamp(0.9), lath::Energy::DES);
/// let problem = SpaceProblem { length: 1.0, stiffness: 1.0, energy, start, end, torque: 0.0 };
/// let sol = solve(&problem, &Params::default().with_degree(5).with_elements(16))?;
/// let mid = sol.curve.eval(0.5).point;
/// assert!((mid.y.abs() - 0.1854378071).abs() < 1e-6 && mid.z.abs() < 1e-12);
/// assert!((-sol.force.x / 4032.6524074 - 1.0).abs() < 1e-3);
/// # Ok(())
/// # }
/// ```
pub fn solve(problem: &SpaceProblem, params: &Params) -> Result<FemSolution, Error> {
    let sol = solve_continued(problem, params)?;
    Ok(estimate::with_estimate(problem, params, sol))
}

/// The torque continuation's steps: 8 equal steps, halving a step that fails down to `1/256`.
const TORQUE_STEPS: Steps = Steps::new(1.0 / 8.0, 1.0, 1.0 / 8.0, 1.0 / 256.0);

fn solve_continued(problem: &SpaceProblem, params: &Params) -> Result<FemSolution, Error> {
    check(problem, params)?;
    let direct = match solve_raw(problem, params, &default_guess(problem)) {
        Err(e @ Error::Numerical { .. }) if problem.torque != 0.0 => e,
        other => return other,
    };
    let mu = problem.torque;
    let at = |t: f64| SpaceProblem {
        torque: t,
        ..*problem
    };
    let Ok(mut sol) = solve_raw(&at(0.0), params, &default_guess(problem)) else {
        return Err(direct);
    };
    // the error of the last failed step; one that is not numerical ends the continuation
    let mut last: Option<Error> = None;
    let steps = continuation::run(&TORQUE_STEPS, 0.0, |_, t| {
        if last
            .as_ref()
            .is_some_and(|e| !matches!(e, Error::Numerical { .. }))
        {
            return false;
        }
        let prev = sol.curve.clone();
        match solve_raw(&at(mu * t), params, &|u| prev.point_at(u)) {
            Ok(s) => {
                sol = s;
                true
            }
            Err(e) => {
                last = Some(e);
                false
            }
        }
    })
    .map_err(|_| last.take().expect("a step failed"))?;
    sol.report.notes.push(format!(
        "continuation in the torque from 0 in {steps} steps (Newton from the default guess did \
         not converge at torque {mu})"
    ));
    Ok(sol)
}

fn check(problem: &SpaceProblem, params: &Params) -> Result<(), Error> {
    crate::space::check::check(problem)?;
    if !matches!(problem.energy, Energy::Order(0 | 1) | Energy::DesAlt) {
        return Err(Error::input(
            "energy",
            "the finite element solver takes the elastica, DES and DES-alt only",
        ));
    }
    if !(3..=5).contains(&params.degree) {
        return Err(Error::input(
            "degree",
            format!("must be 3, 4 or 5, got {}", params.degree),
        ));
    }
    if params.elements < 1 {
        return Err(Error::input("elements", "must be at least 1"));
    }
    crate::problem::check_tolerance(params.tolerance)?;
    if problem.start.point.is_none() && problem.end.point.is_none() {
        return Err(Error::input(
            "start.point",
            "the finite element solver needs at least one end placed",
        ));
    }
    Ok(())
}

/// The default initial guess `r(u)` (see the module docs).
fn default_guess(problem: &SpaceProblem) -> impl Fn(f64) -> DVec3 {
    let l = problem.length;
    let (s, e) = (&problem.start, &problem.end);
    let unit = |t: Option<DVec3>| t.map(|t| t.normalize());
    let (p0, p1, t0, t1, free) = match (s.point, e.point) {
        (Some(p0), Some(p1)) => {
            let d = (p1 - p0).normalize_or(DVec3::X);
            (
                p0,
                p1,
                unit(s.tangent).unwrap_or(d),
                unit(e.tangent).unwrap_or(d),
                s.tangent.is_none() && e.tangent.is_none(),
            )
        }
        (Some(p0), None) => {
            let t = unit(s.tangent).unwrap_or(DVec3::X);
            (p0, p0 + t * l, t, t, false)
        }
        (None, p1) => {
            let p1 = p1.unwrap_or(DVec3::ZERO);
            let t = unit(e.tangent).unwrap_or(DVec3::X);
            (p1 - t * l, p1, t, t, false)
        }
    };
    let c = p0.distance(p1);
    let hermite = move |u: f64, alpha: f64| {
        let (u2, u3) = (u * u, u * u * u);
        p0 * (2.0 * u3 - 3.0 * u2 + 1.0)
            + t0 * (alpha * c * (u3 - 2.0 * u2 + u))
            + p1 * (3.0 * u2 - 2.0 * u3)
            + t1 * (alpha * c * (u3 - u2))
    };
    let n1 = ends::perpendiculars((p1 - p0).normalize_or(DVec3::X))[0];
    let bump = move |u: f64| {
        if free {
            (std::f64::consts::PI * u).sin()
        } else {
            0.5 * (1.0 - (2.0 * std::f64::consts::PI * u).cos())
        }
    };
    let curve_len = |alpha: f64, amp: f64| {
        let m = 256;
        (0..m)
            .map(|i| {
                let (a, b) = (i as f64 / m as f64, (i + 1) as f64 / m as f64);
                (hermite(b, alpha) + n1 * (amp * bump(b)))
                    .distance(hermite(a, alpha) + n1 * (amp * bump(a)))
            })
            .sum::<f64>()
    };
    // bisection for the increasing function `len` on [lo, hi] to reach `l`
    let bisect = |len: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64| {
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if len(mid) < l {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    // first the tangent magnitudes (alpha c), then a bump for what is still missing
    let (mut alpha, mut amp) = (1.0, 0.0);
    if curve_len(1.0, 0.0) < l && curve_len(3.0, 0.0) >= l {
        alpha = bisect(&|a| curve_len(a, 0.0), 1.0, 3.0);
    } else if curve_len(1.0, 0.0) < l {
        amp = bisect(&|a| curve_len(1.0, a), 0.0, l);
    }
    let hermite = move |u: f64| hermite(u, alpha);
    move |u: f64| hermite(u) + n1 * (amp * bump(u))
}

/// Least-squares fit of `guess` (in dimensional units) by the spline basis, scaled by `1/L`.
fn fit(basis: &Basis, guess: &dyn Fn(f64) -> DVec3, l: f64) -> Vec<f64> {
    let n = basis.count();
    let ne = basis.elements;
    let (gx, _) = gauss_legendre(basis.degree + 2);
    let mut ata = vec![0.0; n * n];
    let mut atb = vec![[0.0; 3]; n];
    let mut add = |e: usize, u: f64, wt: f64| {
        let b = &basis.ders(e, u, 0)[0];
        let g = guess(u) / l;
        for (i, bi) in b.iter().enumerate() {
            for (j, bj) in b.iter().enumerate() {
                ata[(e + i) * n + e + j] += wt * bi * bj;
            }
            for d in 0..3 {
                atb[e + i][d] += wt * bi * g[d];
            }
        }
    };
    for e in 0..ne {
        for x in &gx {
            add(e, (e as f64 + x) / ne as f64, 1.0);
        }
    }
    add(0, 0.0, 1e3);
    add(ne - 1, 1.0, 1e3);
    let a = Mat::<f64>::from_fn(n, n, |i, j| ata[i * n + j]);
    let b = Mat::<f64>::from_fn(n, 3, |i, d| atb[i][d]);
    let x = a.partial_piv_lu().solve(&b);
    (0..3 * n).map(|k| x[(k / 3, k % 3)]).collect()
}

/// The largest relative miss of a stated condition (`crate::verify`) the finite element curve
/// may show.
const FEM_CHECK_LIMIT: f64 = 1e-8;

/// Solves `problem` from the initial guess `guess(u)`, a curve (positions in the problem's
/// units) parametrised by `u in [0, 1]`, ideally with `|dr/du|` near `L`; it is fitted to the
/// spline space by least squares. Useful for continuation: pass the previous solution's
/// [`FemCurve::point_at`] (and, in a chain of solves, turn [`Params::error_estimate`] off but
/// for the last). The error estimate's second solve starts from this solution.
pub fn solve_with_guess(
    problem: &SpaceProblem,
    params: &Params,
    guess: &dyn Fn(f64) -> DVec3,
) -> Result<FemSolution, Error> {
    let sol = solve_raw(problem, params, guess)?;
    Ok(estimate::with_estimate(problem, params, sol))
}

/// [`solve_with_guess`] without the error estimate (`error_estimate` NaN).
fn solve_raw(
    problem: &SpaceProblem,
    params: &Params,
    guess: &dyn Fn(f64) -> DVec3,
) -> Result<FemSolution, Error> {
    check(problem, params)?;
    let l = problem.length;
    let beta = problem.stiffness;
    let order = problem.energy.order() as i32;
    let sc = Scales {
        length: l,
        force: beta / l.powi(2 * order + 2),
        moment: beta / l.powi(2 * order + 1),
    };
    let basis = Basis::new(params.degree, params.elements);
    let ctrl = fit(&basis, guess, l);
    if ctrl.iter().any(|v| !v.is_finite()) {
        return Err(Error::input("guess", "the initial guess is not finite"));
    }
    let n = basis.count();
    let pt = |i: usize| DVec3::new(ctrl[3 * i], ctrl[3 * i + 1], ctrl[3 * i + 2]);
    let t_ref = [
        (pt(1) - pt(0)).normalize_or(DVec3::X),
        (pt(n - 1) - pt(n - 2)).normalize_or(DVec3::X),
    ];
    let ends = [
        ends::resolve(&problem.start, "start", 0.0, sc, t_ref[0])?,
        ends::resolve(&problem.end, "end", 1.0, sc, t_ref[1])?,
    ];
    let sys = System::new(
        basis.clone(),
        problem.energy,
        problem.torque / sc.moment,
        ends,
    );
    let mut x = vec![0.0; sys.size()];
    x[..3 * n].copy_from_slice(&ctrl);
    let out = newton(&sys, &mut x, params.tolerance, params.max_iterations);
    if !out.converged {
        return Err(Error::Numerical {
            reason: format!(
                "finite element Newton did not converge (degree {}, {} elements)",
                params.degree, params.elements
            ),
            iterations: out.iterations,
            residual: out.residual,
        });
    }
    let mu = problem.torque / sc.moment;
    let force = if sys.ends[1].placed {
        let o = sys.end_offset(1);
        DVec3::new(x[o], x[o + 1], x[o + 2]) + sys.end_t_cross_k(&x, 1) * mu
    } else {
        let o = sys.end_offset(0);
        -DVec3::new(x[o], x[o + 1], x[o + 2]) + sys.end_t_cross_k(&x, 0) * mu
    } * sc.force;
    let max_stretch_error = sys.stretch_error(&x, 32);
    let pts: Vec<DVec3> = (0..n).map(|i| System::point(&x, i) * l).collect();
    let curve = FemCurve::new(basis, pts, l, beta, problem.energy, problem.torque);
    let report = Report {
        converged: true,
        iterations: out.iterations,
        residual: out.residual,
        error_estimate: f64::NAN,
        nodes: n,
        notes: vec![format!(
            "finite elements: degree {} B-spline, {} spans, {} Gauss points per span",
            params.degree,
            params.elements,
            params.degree + 3
        )],
    };
    // The geometric conditions hold to Newton's tolerance on the scaled rows, but the
    // curvature rate of the paper's Fig. 7 mix is imposed across the control polygon's end
    // direction and derivatives carry the conditioning of the B-spline's: a looser limit than
    // the spectral solvers', far below any wrong curve's miss. Applied loads are natural
    // conditions, met weakly, to the discretisation error that the error estimate measures.
    // (on a copy of the report: the error estimate is the half-span solve's, set later)
    crate::verify::space(
        problem,
        &curve,
        force,
        [FEM_CHECK_LIMIT, f64::INFINITY],
        &mut report.clone(),
    )?;
    Ok(FemSolution {
        curve,
        energy: out.energy * beta / l.powi(2 * order + 1),
        force,
        max_stretch_error,
        report,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::SpaceEnd;

    pub(crate) fn r1_exact(u: f64) -> DVec3 {
        let (x, w) = gauss_legendre(20);
        let mut p = DVec3::ZERO;
        let m = 32;
        for i in 0..m {
            let (a, b) = (u * i as f64 / m as f64, u * (i + 1) as f64 / m as f64);
            for (x, w) in x.iter().zip(&w) {
                let t = a + (b - a) * x;
                let l = 0.1 + 0.5 * t + 1.5 * t * t;
                p += DVec3::new(l.cos(), l.sin(), 0.0) * (w * (b - a));
            }
        }
        p
    }

    pub(crate) fn r1() -> SpaceProblem {
        let lam = |s: f64| 0.1 + 0.5 * s + 1.5 * s * s;
        let kap = |s: f64| 0.5 + 3.0 * s;
        let end = |s: f64| {
            let (sn, cs) = lam(s).sin_cos();
            SpaceEnd {
                point: Some(r1_exact(s)),
                tangent: Some(DVec3::new(cs, sn, 0.0)),
                curvature: Some(DVec3::new(-sn, cs, 0.0) * kap(s)),
                ..Default::default()
            }
        };
        SpaceProblem {
            length: 1.0,
            stiffness: 1.0,
            energy: Energy::DES,
            start: end(0.0),
            end: end(1.0),
            torque: 0.3,
        }
    }

    #[test]
    fn energy_and_jacobian_consistent() {
        jacobian_check(r1());
        let end = |x: f64| SpaceEnd {
            point: Some(DVec3::new(x, 0.0, 0.0)),
            curvature: Some(DVec3::ZERO),
            curvature_rate: Some(DVec3::ZERO),
            ..Default::default()
        };
        let mut pr = r1();
        pr.start = end(0.0);
        pr.end = end(0.5);
        jacobian_check(pr);
        pr.end = SpaceEnd {
            moment: Some(DVec3::new(0.3, -0.2, 0.5)),
            force: Some(DVec3::new(0.1, 0.2, 0.3)),
            ..Default::default()
        };
        jacobian_check(pr);
    }

    fn jacobian_check(pr: SpaceProblem) {
        let basis = Basis::new(3, 8);
        let ctrl = fit(&basis, &r1_exact, 1.0);
        let sc = Scales {
            length: 1.0,
            force: 1.0,
            moment: 1.0,
        };
        let ends = [
            ends::resolve(&pr.start, "start", 0.0, sc, DVec3::X).unwrap(),
            ends::resolve(&pr.end, "end", 1.0, sc, DVec3::X).unwrap(),
        ];
        let sys = System::new(basis, pr.energy, pr.torque, ends);
        let n = sys.size();
        let mut x: Vec<f64> = (0..n).map(|i| 0.01 * ((i * 7 % 5) as f64 - 2.0)).collect();
        x[..ctrl.len()].copy_from_slice(&ctrl);
        let mut jac = vec![0.0; n * n];
        let ev = sys.eval(&x, Some(&mut jac));
        assert!(ev.energy.is_finite());
        let mut worst = 0.0f64;
        for j in 0..n {
            let h = 1e-6;
            let mut xp = x.clone();
            xp[j] += h;
            let mut xm = x.clone();
            xm[j] -= h;
            let (rp, rm) = (sys.eval(&xp, None).r, sys.eval(&xm, None).r);
            for i in 0..n {
                let fd = (rp[i] - rm[i]) / (2.0 * h);
                let d = (fd - jac[i * n + j]).abs() / (1.0 + fd.abs());
                worst = worst.max(d);
            }
        }
        // gradient of the energy against the residual rows (no multipliers, no torque)
        assert!(worst < 1e-5, "jacobian mismatch {worst}");
    }
}
