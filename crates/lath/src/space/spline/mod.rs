//! Spatial splines through pins: curves in space that pass through given points in order and
//! are stationary for the strain energy (plus `tension * length`) under those conditions; the
//! spatial part of issue #5, the counterpart of the plane [`crate::plane::spline`].
//!
//! # Mathematics
//!
//! Each pin is a frictionless sliding ring: its reaction is a point force perpendicular to the
//! tangent, so between pins each span is an equilibrium with its own constant force `F_j`
//! (docs/mathematics.md §4, §6). In the natural frame `T, M1, M2` with natural curvature
//! `k = (k1, k2)` (docs/mathematics.md §3) the order-`n` energy is
//! `beta/2 integral |k^(n)|^2 ds`; on a span
//!
//! ```text
//! M.M2 = (-1)^n beta k1^(2n),  M.M1 = -(-1)^n beta k2^(2n),   M' = -T x F,
//! (DES: beta k1'' = -M.M2, beta k2'' = M.M1)
//! ```
//!
//! and the torque vanishes, `C = M.T + (-1)^n beta W_n = mu = 0` (docs/mathematics.md §4: no torque
//! in a pure energy minimisation; DES `M.T = beta (k1 k2' - k2 k1')`). At a smooth pin the frame
//! and `k, ..., k^(2n)` are continuous (the moment is continuous at a point force) and `k^(2n+1)`
//! jumps (DES: `k, k', k''` continuous, `k'''` jumps). `H = beta (sum_j (-1)^(n-j) k^(j).k^(2n-j)
//! - |k^(n)|^2/2) + F.T` is the negative derivative of a span's minimum energy with respect to
//! its length: a free length gives `H = tension` on every span, a given length one common
//! unknown `H` with `sum L_j = length`. Free open ends take the natural conditions
//! `k^(n..2n) = 0` (DES: `k' = k'' = 0`, docs/mathematics.md §5); a prescribed tangent replaces the
//! moment condition `k^(2n) = 0`, a prescribed curvature vector (only together with a tangent) the
//! condition `k^(2n-1) = 0`. A corner has the conditions of two free ends. Around a closed
//! curve the natural frame comes back turned about `T` by the holonomy angle, an unknown.
//!
//! # Numerics
//!
//! Multiple shooting (the plane spline uses collocation instead): each span is marched from its
//! start frame and curvature derivatives with force `F_j` over length `L_j` by a fixed number
//! of 8th order Dormand-Prince steps, its derivatives by forward-mode dual numbers carried
//! through the same steps.
//! The `4n + 9` unknowns a span (DES: 13: frame rotation 3, `k, k', k''` 6, `F` 3, `L` 1)
//! and as many conditions (end position 3, `H` 1, continuity 9) form a block bidiagonal
//! (cyclic when closed) system solved by damped Newton with the sparse LU of the plane spline
//! (`numerics::linear`); the frame rotations are re-based after every step, and the rotation
//! of the frame about `T` at pin 0 and after each corner is fixed (gauge). The step count doubles until two
//! step counts agree to the tolerance.
//!
//! The start: for pins that are not coplanar first the circle through each pin and its
//! neighbours (tangent and curvature vector; frames carried from span to span; `F = 0`),
//! solved at the pins directly ([`Params::circle_start`]). When that fails, or for coplanar
//! data, the plane spline ([`crate::plane::spline::solve`]) of the problem projected on the
//! pins' best-fit plane, lifted into space. Coplanar data (pins, tangents and curvature
//! vectors in one plane to `1e-12` relative) need nothing more: by the mirror symmetry of the
//! plane the plane spline is the spatial one. Otherwise a continuation moves the pins (and the
//! prescribed directions) from their projections to their places in steps that halve when
//! Newton fails. The solve refuses (no curve) when that fails, when a span turns by more than
//! `pi` or grows longer than [`Params::max_stretch`] times its chord (without tension a DES
//! spline can drift towards ever longer loops): add `tension` or fix `length`. DES spans
//! between two free sides (corners, free ends) without tension are straight in the plane
//! solver; in space they are only available for coplanar data.

mod curve;
mod guess;
mod problem;
mod span;
mod start;
mod system;

pub use curve::SpaceSplineCurve;
pub use problem::SpaceSplineProblem;

use crate::numerics::continuation::{self, Steps};
use crate::numerics::linear;
use crate::numerics::newton;
use crate::numerics::norms::max_abs;
use crate::plane::spline::{fail, span_shape, suggest, SPLINE_NEWTON};
use crate::space::DVec3;
use crate::spline_problem::free_side;
use crate::{Energy, Error, Report, SolveParams};
use problem::PinKind;
use span::{march, Dims, SpanParams, KS};
use system::{Iterate, System};

params! {
    /// Parameters of [`solve`].
    ///
    /// Built from [`Params::default`] with the `with_*` setters (the struct is
    /// `#[non_exhaustive]`: fields may be added without breaking callers); each field's doc gives
    /// its default.
    ///
    /// ```
    /// use lath::space::spline::Params;
    ///
    /// let params = Params::default().with_tolerance(1e-12).with_circle_start(false);
    /// assert_eq!(params.tolerance, 1e-12);
    /// assert!(!params.circle_start);
    /// assert_eq!(params.max_nodes, 256); // the default
    /// ```
    pub struct Params {
        /// The accuracy and effort ([`SolveParams`], read and written through `Params`):
        /// - `tolerance`: target accuracy of positions relative to the mean chord (default `1e-10`);
        /// - `min_nodes`: integration steps per span to start with (default 4);
        /// - `max_nodes`: most integration steps per span (default 256);
        /// - `max_iterations`: most Newton iterations per solve (default 60).
        solve: SolveParams = SolveParams::new(1e-10, 4, 256, 60) => with_solve;
        /// Refuse a span longer than this many times its chord (default 4).
        max_stretch: f64 = 4.0 => with_max_stretch;
        /// Smallest continuation step from the projected pins to the pins (default `1/256`).
        min_continuation_step: f64 = 1.0 / 256.0 => with_min_continuation_step;
        /// Try the circle start first for pins that are not coplanar (default `true`); `false`
        /// goes straight to the plane spline and the continuation.
        circle_start: bool = true => with_circle_start;
    }
}

solve_params!(Params);

/// A solved spatial spline.
#[derive(Clone, Debug)]
pub struct SpaceSplineSolution {
    /// The curve.
    pub curve: SpaceSplineCurve,
    /// Arc length at each pin (closed: pin 0 at 0; the curve ends back at pin 0 at `length`).
    pub pin_s: Vec<f64>,
    /// The constant internal force of each span (span `j` from pin `j` to pin `j + 1`).
    pub forces: Vec<DVec3>,
    /// The conserved `H` (common to all spans).
    pub hamiltonian: f64,
    /// The holonomy of a closed curve: the angle (radians) by which the natural frame comes
    /// back turned about the tangent at pin 0 (0 for an open curve).
    pub holonomy: f64,
    /// Energy measure.
    pub energy_kind: Energy,
    /// Bending stiffness `beta`.
    pub stiffness: f64,
    /// The strain energy `beta/2 * integral(density) ds` (without the tension term).
    pub energy: f64,
    /// Total length.
    pub length: f64,
    /// Diagnostics (`nodes`: integration steps per span).
    pub report: Report,
}

/// An iterate of [`Spans`] with its residual.
struct Point {
    it: Iterate,
    r: Vec<f64>,
}

/// The spline's system for [`newton::solve`]: the Jacobian (at folded iterates) and the
/// lengths a span may reach.
struct Spans<'a> {
    sys: &'a System,
    chords: &'a [f64],
    max_stretch: f64,
    tolerance: f64,
    jac: linear::Matrix,
    /// The smallest residual at the start of a step.
    best: f64,
}

impl newton::Problem for Spans<'_> {
    type Matrix = linear::Matrix;
    type Iterate = Point;

    fn unknowns<'a>(&self, x: &'a Point) -> &'a [f64] {
        &x.it.z
    }

    fn residual<'a>(&self, x: &'a Point) -> &'a [f64] {
        &x.r
    }

    /// Folds the rotations into the frames (the Jacobian is exact at zero rotations).
    fn evaluate(&mut self, x: &mut Point, jacobian: bool) {
        if jacobian {
            self.sys.fold(&mut x.it);
        }
        x.r = self.sys.eval(&x.it, jacobian.then_some(&mut self.jac));
        if jacobian {
            self.best = self.best.min(max_abs(&x.r));
        }
    }

    fn linearise(&mut self, x: &Point, b: &mut Vec<f64>) -> Option<&linear::Matrix> {
        b.clear();
        b.extend(x.r.iter().map(|v| -v));
        Some(&self.jac)
    }

    /// Admissible with every length positive.
    fn trial(&mut self, x: &Point, dz: &[f64], t: f64, out: &mut Point) -> bool {
        let (p, pl) = (self.sys.dims.params(), self.sys.dims.pl());
        out.it.z.clear();
        out.it
            .z
            .extend(x.it.z.iter().zip(dz).map(|(a, b)| a + t * b));
        if !(0..self.sys.spans()).all(|j| out.it.z[j * p + pl] > 0.0) {
            return false;
        }
        out.it.frames.clone_from(&x.it.frames);
        out.r = self.sys.eval(&out.it, None);
        true
    }

    /// A span longer than `4 max_stretch` times its chord runs away.
    fn accepted(&mut self, x: &mut Point) -> bool {
        let (p, pl) = (self.sys.dims.params(), self.sys.dims.pl());
        !(0..self.sys.spans()).any(|j| x.it.z[j * p + pl] > 4.0 * self.max_stretch * self.chords[j])
    }

    /// The rounding floor near the target: a tenth of the tolerance.
    fn search_floor(&self, _x: &Point) -> f64 {
        0.1 * self.tolerance
    }
}

/// Damped Newton from `it` to the residual `1e-3 tolerance` ([`newton::solve`]; the line
/// search and stall rules of the plane spline, [`SPLINE_NEWTON`]); returns the final residual,
/// or `None`. `iters` counts the steps, `best` keeps the smallest final residual.
fn newton(
    sys: &System,
    it: &mut Iterate,
    chords: &[f64],
    params: &Params,
    iters: &mut usize,
    best: &mut f64,
) -> Option<f64> {
    let mut problem = Spans {
        sys,
        chords,
        max_stretch: params.max_stretch,
        tolerance: params.tolerance,
        jac: linear::Matrix::default(),
        best: *best,
    };
    let start = Iterate {
        z: Vec::new(),
        frames: Vec::new(),
    };
    let mut x = Point {
        it: std::mem::replace(it, start),
        r: Vec::new(),
    };
    let mut trial = Point {
        it: x.it.clone(),
        r: Vec::new(),
    };
    let rules = newton::Params {
        max_iterations: params.max_iterations,
        target: 1e-3 * params.tolerance,
        step_floor: f64::NEG_INFINITY,
        stall: SPLINE_NEWTON.stall.map(|st| newton::Stall {
            after_solve: false,
            ..st
        }),
        ..SPLINE_NEWTON
    };
    let report = newton::solve(
        &mut problem,
        &mut linear::Lu::default(),
        &mut x,
        &mut trial,
        &mut newton::Buffers::default(),
        &rules,
    );
    *it = x.it;
    *iters += report.iterations;
    *best = problem.best;
    report.converged().then_some(report.residual)
}

/// Solves a spatial spline problem ([`SpaceSplineProblem`]): the curve through the pins in
/// order that is stationary for the energy plus `tension * length`, the pins sliding (module
/// docs).
///
/// Returns [`Error::Input`] for a bad problem and [`Error::Numerical`] (with a suggestion)
/// when no such curve was found near the start; never a curve that misses the pins.
///
/// DES vanishes on circles, so three pins on a circle (here of radius 1.5 in a tilted plane,
/// spanning 2.3 radians) give its arc: curvature `1/1.5`, length `1.5 * 2.3`, energy 0.
///
/// ```
/// # fn main() -> Result<(), lath::Error> {
/// use lath::space::spline::{solve, Params, SpaceSplineProblem};
/// use lath::space::{DVec3, SpaceCurve};
/// let (u, v) = (DVec3::X, DVec3::new(0.0, 1.0, 1.0).normalize());
/// let on = |t: f64| 1.5 * (t.cos() * u + t.sin() * v);
/// let pins = vec![on(-0.4), on(0.5), on(1.9)];
/// let problem = SpaceSplineProblem { pins, ..Default::default() };
/// let sol = solve(&problem, &Params::default())?;
/// assert!((sol.length - 1.5 * 2.3).abs() < 1e-9);
/// assert!((sol.curve.eval(1.0).curvature() - 1.0 / 1.5).abs() < 1e-8);
/// assert!(sol.curve.samples(9).iter().all(|st| (st.point.length() - 1.5).abs() < 1e-9));
/// assert!(sol.energy.abs() < 1e-14);
/// # Ok(())
/// # }
/// ```
pub fn solve(problem: &SpaceSplineProblem, params: &Params) -> Result<SpaceSplineSolution, Error> {
    let kinds = problem.check()?;
    crate::problem::check_tolerance(params.tolerance)?;
    let n = problem.energy.order();
    let dims = Dims { n };
    let np = problem.pins.len();
    let closed = problem.closed;
    let m = problem.spans();
    let beta = problem.stiffness;
    let chords: Vec<f64> = (0..m).map(|j| problem.chord(j)).collect();
    let ell = chords.iter().sum::<f64>() / m as f64;
    let origin = problem.pins[0];
    let scaled = |p: DVec3| (p - origin) / ell;
    let sc_chords: Vec<f64> = chords.iter().map(|c| c / ell).collect();
    let scaled_kinds: Vec<PinKind> = kinds
        .iter()
        .map(|k| PinKind {
            curvature: k.curvature.map(|c| c * ell),
            ..*k
        })
        .collect();

    // the best-fit plane and the plane spline of the projected problem
    let plane = start::Plane::fit(&problem.pins, &kinds, ell);
    let flat = 1e-12 * ell.max(problem.pins.iter().map(|p| p.length()).fold(0.0, f64::max));
    let e3 = plane.e[2];
    let coplanar = problem
        .pins
        .iter()
        .all(|p| (*p - plane.c).dot(e3).abs() <= flat)
        && kinds.iter().all(|k| {
            k.tangent.is_none_or(|t| t.dot(e3).abs() <= 1e-12)
                && k.curvature
                    .is_none_or(|c| c.dot(e3).abs() <= 1e-12 * c.length().max(1.0 / ell))
        });
    let projected: Vec<DVec3> = problem.pins.iter().map(|p| plane.project(*p)).collect();
    let pkinds = start::projected_kinds(&plane, &kinds);
    let base = crate::plane::spline::SplineProblem {
        pins: Vec::new(),
        closed,
        corners: problem.corners.clone(),
        tangents: Vec::new(),
        curvatures: Vec::new(),
        energy: problem.energy,
        stiffness: beta,
        tension: problem.tension,
        length: problem.length,
    };
    let plane_prob = start::plane_problem(&plane, &base, &projected, &pkinds);
    let plane_params = crate::plane::spline::Params::default()
        .with_tolerance(params.tolerance)
        .with_max_iterations(params.max_iterations)
        .with_max_stretch(params.max_stretch);
    let h_scale = ell.powi(2 * n as i32 + 2) / beta;
    let h = problem
        .length
        .is_none()
        .then_some(problem.tension * h_scale);
    let free_side = |i: usize| {
        let held = kinds[i].tangent.is_some() || kinds[i].curvature.is_some();
        free_side(kinds[i].corner, held, closed, i, np)
    };
    let straight =
        (0..m).any(|j| n == 1 && h == Some(0.0) && free_side(j) && free_side((j + 1) % np));
    if straight && !coplanar {
        return Err(Error::input(
            "tension",
            "a DES span between two free sides (corners, free ends) without tension is straight \
             in the plane and degenerate in space (every arc through its pins has zero energy): \
             for pins that are not coplanar add `tension` (> 0) or prescribe the tangents there",
        ));
    }
    let mut iterations = 0;
    let mut best = f64::INFINITY;
    let mut notes = Vec::new();
    // the circle start first (one Newton solve at the pins); the plane spline with a
    // continuation when that fails
    let circled = if coplanar || !params.circle_start {
        None
    } else {
        let sys = System {
            dims,
            pins: problem.pins.iter().map(|p| scaled(*p)).collect(),
            closed,
            kinds: scaled_kinds.clone(),
            h,
            length: problem.length.map(|l| l / ell),
            steps: 4 * params.min_nodes.max(1),
        };
        let mut it = guess::circles(dims, &sys.pins, closed, &sys.kinds, sys.holonomy(), h);
        newton(
            &sys,
            &mut it,
            &sc_chords,
            params,
            &mut iterations,
            &mut best,
        )
        .map(|_| (sys, it))
    };
    if circled.is_some() {
        notes.push("started from the circles through each pin and its neighbours".to_string());
    }
    let started: Result<(System, Iterate), Error> = if let Some(v) = circled {
        Ok(v)
    } else {
        'plane: {
            let plane_sol = match crate::plane::spline::solve(&plane_prob, &plane_params) {
                Ok(s) => s,
                Err(Error::Numerical {
                    reason,
                    iterations,
                    residual,
                }) if !coplanar => {
                    break 'plane Err(fail(
                        format!(
                    "the start, the plane spline of the pins projected on their best-fit plane, \
                     was not found: {reason}"
                ),
                        iterations,
                        residual,
                    ))
                }
                Err(Error::Input { key, reason }) if !coplanar => {
                    // a projection artefact (a prescribed direction along the normal)
                    break 'plane Err(fail(
                        format!(
                            "the start, the plane spline of the pins projected on their best-fit \
                             plane, could not be set up ({key}: {reason})"
                        ),
                        0,
                        f64::NAN,
                    ));
                }
                Err(e) => return Err(e),
            };

            let mut sys = System {
                dims,
                pins: projected.iter().map(|p| scaled(*p)).collect(),
                closed,
                kinds: start::projected_kinds(&plane, &scaled_kinds),
                h,
                length: problem.length.map(|l| l / ell),
                steps: plane_sol.report.nodes.max(params.min_nodes.max(1)),
            };
            let mut it = start::lift(
                &plane,
                &plane_sol,
                dims,
                origin,
                ell,
                beta,
                closed,
                sys.holonomy(),
                sys.length.is_some(),
            );
            iterations += plane_sol.report.iterations;
            notes.push(format!(
            "started from the plane spline of the pins projected on their best-fit plane (normal \
         {:.6}, {:.6}, {:.6})",
            e3.x, e3.y, e3.z
        ));
            // continuation from the projected pins to the pins
            if !coplanar {
                let goal_pins: Vec<DVec3> = problem.pins.iter().map(|p| scaled(*p)).collect();
                let proj_pins = sys.pins.clone();
                let pk = start::projected_kinds(&plane, &scaled_kinds);
                let stage = |t: f64| -> (Vec<DVec3>, Vec<PinKind>) {
                    let pins = proj_pins
                        .iter()
                        .zip(&goal_pins)
                        .map(|(a, b)| *a + (*b - *a) * t)
                        .collect();
                    let ks = pk
                        .iter()
                        .zip(&scaled_kinds)
                        .map(|(a, b)| {
                            let tangent = a
                                .tangent
                                .zip(b.tangent)
                                .map(|(x, y)| (x + (y - x) * t).normalize());
                            let curvature = a.curvature.zip(b.curvature).map(|(x, y)| {
                                let c = x + (y - x) * t;
                                let tt = tangent.unwrap();
                                c - tt * c.dot(tt)
                            });
                            PinKind {
                                corner: a.corner,
                                tangent,
                                curvature,
                            }
                        })
                        .collect();
                    (pins, ks)
                };
                let rule = Steps::new(0.25, 2.0, 0.5, params.min_continuation_step);
                let loose = params
                    .with_tolerance(params.tolerance.max(1e-8))
                    .with_max_iterations(25);
                let run = continuation::run(&rule, 0.0, |_, t1| {
                    let (pins, ks) = stage(t1);
                    let mut trial_sys = sys.clone();
                    trial_sys.pins = pins;
                    trial_sys.kinds = ks;
                    let mut trial = it.clone();
                    let p = if t1 < 1.0 { &loose } else { params };
                    let done = newton(
                        &trial_sys,
                        &mut trial,
                        &sc_chords,
                        p,
                        &mut iterations,
                        &mut best,
                    );
                    if done.is_some() {
                        sys = trial_sys;
                        it = trial;
                    }
                    done.is_some()
                });
                let stages = match run {
                    Ok(stages) => stages,
                    Err(stalled) => {
                        let t = stalled.t;
                        break 'plane Err(fail(
                            format!(
                                "no spatial spline through the pins was found: the continuation \
                                 from the projected pins stopped at {t:.4} of the way; {}",
                                suggest(problem.length.is_some(), problem.tension)
                            ),
                            iterations,
                            best,
                        ));
                    }
                };
                notes.push(format!(
                    "continuation from the projected pins in {stages} stages"
                ));
            }
            Ok((sys, it))
        }
    };
    let (mut sys, mut it) = started?;
    let mut residual;
    let mut est;
    loop {
        residual = if straight {
            // coplanar with straight spans: the plane spline is the answer (its 3D Jacobian is
            // singular along the zero-energy arcs); check it meets the spatial conditions
            let r = max_abs(&sys.eval(&it, None));
            if r > 0.1 * params.tolerance {
                return Err(fail(
                    format!("the lifted plane spline misses the spatial conditions by {r:.1e}"),
                    iterations,
                    r,
                ));
            }
            r
        } else {
            match newton(
                &sys,
                &mut it,
                &sc_chords,
                params,
                &mut iterations,
                &mut best,
            ) {
                Some(r) => r,
                None => {
                    return Err(fail(
                        format!(
                            "no spatial spline through the pins was found near the start; {}",
                            suggest(problem.length.is_some(), problem.tension)
                        ),
                        iterations,
                        best,
                    ))
                }
            }
        };
        est = 0.0f64;
        for j in 0..m {
            let sp = sys.span(&it, j);
            let a = march(dims, &sp, sys.pins[j], sys.steps);
            let b = march(dims, &sp, sys.pins[j], 2 * sys.steps);
            for c in 0..KS + 2 * dims.nk() {
                let sc = if c >= KS {
                    sp.l.powi(((c - KS) / 2) as i32 + 1)
                } else {
                    1.0
                };
                est = est.max((a[c] - b[c]).abs() * sc);
            }
        }
        if est <= 0.1 * params.tolerance {
            break;
        }
        if 2 * sys.steps > params.max_nodes {
            return Err(fail(
                format!(
                    "the spans need more than {} integration steps for tolerance {:e} (estimated error {est:.1e})",
                    params.max_nodes, params.tolerance
                ),
                iterations,
                est,
            ));
        }
        sys.steps *= 2;
    }
    sys.fold(&mut it);
    let spans: Vec<SpanParams> = (0..m).map(|j| sys.span(&it, j)).collect();
    let curve = SpaceSplineCurve::new(dims, &spans, &sys.pins[..m], sys.steps, ell, origin, beta);
    // refuse loops and runaway spans
    for (j, sp) in spans.iter().enumerate() {
        let piece = &curve.pieces[j];
        let mut turn = 0.0;
        for w in piece.states.windows(2) {
            let a = DVec3::new(w[0][3], w[0][4], w[0][5]);
            let b = DVec3::new(w[1][3], w[1][4], w[1][5]);
            turn += a.angle_between(b);
        }
        if let Err(reason) = span_shape(j, turn, sp.l / sc_chords[j], params.max_stretch) {
            let hint = suggest(problem.length.is_some(), problem.tension);
            return Err(fail(format!("{reason}; {hint}"), iterations, residual));
        }
    }
    let fscale = beta / ell.powi(2 * n as i32 + 2);
    let forces = spans.iter().map(|s| s.f * fscale).collect();
    let hv = match sys.h {
        Some(h) => h,
        None => it.z[it.z.len() - 1],
    } / h_scale;
    let energy: f64 = spans
        .iter()
        .enumerate()
        .map(|(j, s)| march(dims, s, sys.pins[j], sys.steps)[dims.energy()])
        .sum::<f64>()
        * beta
        / ell.powi(2 * n as i32 + 1);
    let mut pin_s = curve.span_starts();
    let total = crate::space::SpaceCurve::length(&curve);
    if !closed {
        pin_s.push(total);
    }
    if straight {
        notes.push(
            "spans between two free sides (corners, free ends) are straight: without tension \
             every arc through their pins has zero energy"
                .to_string(),
        );
    }
    let mut report = Report::converged(iterations, residual, est, sys.steps, notes);
    let limit = crate::verify::limit(params.tolerance);
    crate::verify::space_pins(&problem.pins, &pin_s, &curve, limit, &mut report)?;
    Ok(SpaceSplineSolution {
        curve,
        pin_s,
        forces,
        hamiltonian: hv,
        holonomy: sys.phi(&it),
        energy_kind: problem.energy,
        stiffness: beta,
        energy,
        length: total,
        report,
    })
}

#[cfg(test)]
mod tests;
