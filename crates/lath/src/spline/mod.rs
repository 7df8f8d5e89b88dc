//! Splines through pins: plane curves that pass through given points in order and are
//! stationary for the strain energy (plus `tension * length`) under those conditions.
//!
//! Each pin is a frictionless sliding ring: its reaction is a point force perpendicular to the
//! tangent, so between pins each span is an equilibrium with its own constant force `F_j`
//! (SPEC §1, §3), and at a smooth pin the moment `M = (-1)^n beta kappa^(2n)` and all of
//! `lambda, ..., lambda^(2n+1)` are continuous (DES: `kappa, kappa', kappa''` continuous,
//! `kappa'''` jumps). The conserved `H = beta (kappa'^2/2 - kappa kappa'') + F.T` (DES; order
//! `n`: `beta (sum_{k=1}^{n+1} (-1)^(n+1-k) lambda^(2n+2-k) lambda^(k) - (lambda^(n+1))^2/2) + F.T`)
//! is the negative derivative of a span's minimum energy with respect to its length, so a
//! free length gives `H = tension` on every span, a given length one common unknown `H` with
//! `sum L_j = length`. Free open ends take the natural conditions `lambda^(n+1..2n+1) = 0`
//! (DES: `kappa' = kappa'' = 0`, SPEC §4); a prescribed tangent replaces the moment condition,
//! a prescribed curvature `lambda^(2n) = 0`. A corner has the conditions of two free ends.
//!
//! Numerics: multiple shooting. Every span is marched from its start derivatives with force
//! `F_j` over length `L_j` by a fixed number of 8th order Dormand-Prince steps, its
//! sensitivities alongside; the block bidiagonal (cyclic when closed) system of the `2n + 5`
//! span parameters is solved by damped Newton with a zero-skipping LU. The step count doubles
//! until two step counts agree to the tolerance. The start: the circle through each pin and
//! its neighbours gives the tangents and curvatures, the arcs the lengths, `F = 0`.
//! The solve refuses (no curve) when Newton fails or a span turns by more than `pi` or grows
//! longer than [`Params::max_stretch`] times its chord (without tension a DES spline can drift
//! towards ever longer loops): add `tension` or fix `length`.

mod curve;
mod guess;
pub(crate) mod linear;
mod problem;
mod span;
mod system;

pub use curve::SplineCurve;
pub use problem::SplineProblem;

use crate::norms::max_abs;
use crate::{Energy, Error, Report};
use span::{march, Dims, SpanParams};
use system::{interior, open_end, Cond, System};

/// Parameters of [`solve`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Target accuracy of positions relative to the mean chord (default `1e-10`).
    pub tolerance: f64,
    /// Integration steps per span to start with (default 4).
    pub min_steps: usize,
    /// Most integration steps per span (default 256).
    pub max_steps: usize,
    /// Most Newton iterations per solve (default 60).
    pub max_iterations: usize,
    /// Refuse a span longer than this many times its chord (default 4).
    pub max_stretch: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            tolerance: 1e-10,
            min_steps: 4,
            max_steps: 256,
            max_iterations: 60,
            max_stretch: 4.0,
        }
    }
}

/// A solved spline.
#[derive(Clone, Debug)]
pub struct SplineSolution {
    /// The curve.
    pub curve: SplineCurve,
    /// Arc length at each pin (closed: pin 0 at 0; the curve ends back at pin 0 at `length`).
    pub pin_s: Vec<f64>,
    /// The constant internal force of each span (span `j` from pin `j` to pin `j + 1`).
    pub forces: Vec<[f64; 2]>,
    /// The conserved `H` (common to all spans).
    pub hamiltonian: f64,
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

impl SplineSolution {
    /// The spline as a plane [`crate::Solution`] (force: that of the first span), for code
    /// written for plane curves.
    pub fn as_plane_solution(&self) -> crate::Solution<SplineCurve> {
        crate::Solution {
            curve: self.curve.clone(),
            energy_kind: self.energy_kind,
            stiffness: self.stiffness,
            force: self.forces[0],
            energy: self.energy,
            report: self.report.clone(),
        }
    }
}

fn fail(reason: String, iterations: usize, residual: f64) -> Error {
    Error::Numerical {
        reason,
        iterations,
        residual,
    }
}

const SUGGEST: &str = "without tension a spline can drift towards ever longer loops: \
                       add `tension` (> 0) or give `length`";

/// Damped Newton from `z`; returns the iterations used and the final residual, or `None`.
fn newton(
    sys: &System,
    z: &mut Vec<f64>,
    params: &Params,
    it: &mut usize,
    best: &mut f64,
) -> Option<f64> {
    let nu = sys.unknowns();
    let p = sys.dims.params();
    let l_of = |z: &[f64], j: usize| z[j * p + sys.dims.d + 2];
    let mut jac = Vec::new();
    let mut r = sys.eval(z, Some(&mut jac));
    let target = 1e-3 * params.tolerance;
    let mut norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
    for _ in 0..params.max_iterations {
        let res = max_abs(&r);
        *best = best.min(res);
        if res <= target {
            return Some(res);
        }
        *it += 1;
        let mut dz: Vec<f64> = r.iter().map(|v| -v).collect();
        if !linear::solve(&mut jac, &mut dz, nu) {
            return None;
        }
        let mut t = 1.0;
        loop {
            let trial: Vec<f64> = z.iter().zip(&dz).map(|(a, b)| a + t * b).collect();
            let ok_len = (0..sys.spans()).all(|j| l_of(&trial, j) > 0.0);
            if ok_len {
                let rt = sys.eval(&trial, None);
                let nt = rt.iter().map(|v| v * v).sum::<f64>().sqrt();
                if nt.is_finite() && (nt < norm || t < 1e-3) {
                    *z = trial;
                    break;
                }
            }
            t *= 0.5;
            if t < 1e-4 {
                return None;
            }
        }
        r = sys.eval(z, Some(&mut jac));
        norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !norm.is_finite() {
            return None;
        }
        // a span that runs away: stop early
        if (0..sys.spans()).any(|j| {
            let a = sys.pins[j];
            let b = sys.pins[(j + 1) % sys.pins.len()];
            l_of(z, j) > 4.0 * params.max_stretch * (a[0] - b[0]).hypot(a[1] - b[1])
        }) {
            return None;
        }
    }
    let res = max_abs(&r);
    *best = best.min(res);
    (res <= target).then_some(res)
}

/// Solves a spline problem ([`SplineProblem`]): the curve through the pins in order that is
/// stationary for the energy plus `tension * length`, the pins sliding (module docs).
///
/// Returns [`Error::Input`] for a bad problem and [`Error::Numerical`] (with a suggestion)
/// when no such curve was found near the natural start; never a curve that misses the pins.
#[allow(clippy::needless_range_loop)]
pub fn solve(problem: &SplineProblem, params: &Params) -> Result<SplineSolution, Error> {
    let kinds = problem.check()?;
    if !(params.tolerance > 0.0 && params.tolerance < 1.0) {
        return Err(Error::input(
            "tolerance",
            format!("must lie in (0, 1), got {}", params.tolerance),
        ));
    }
    let n = problem.energy.order();
    let dims = Dims::new(n);
    let d = dims.d;
    let np = problem.pins.len();
    let closed = problem.closed;
    let m = problem.spans();
    let beta = problem.stiffness;
    // scale: mean chord, origin: the first pin
    let origin = problem.pins[0];
    let chords: Vec<f64> = (0..m)
        .map(|j| {
            let (a, b) = (problem.pins[j], problem.pins[(j + 1) % np]);
            (a[0] - b[0]).hypot(a[1] - b[1])
        })
        .collect();
    let ell = chords.iter().sum::<f64>() / m as f64;
    let pins: Vec<[f64; 2]> = problem
        .pins
        .iter()
        .map(|p| [(p[0] - origin[0]) / ell, (p[1] - origin[1]) / ell])
        .collect();
    let scaled_chords: Vec<f64> = chords.iter().map(|c| c / ell).collect();
    // curvatures scale by ell
    let mut kinds = kinds;
    for k in kinds.iter_mut() {
        k.curvature = k.curvature.map(|c| c * ell);
    }

    // initial guess
    let sides = guess::sides(&pins, closed, &kinds);
    let p = dims.params();
    let mut z = vec![0.0; m * p];
    let mut lam_s = 0.0;
    let mut lam_ends = Vec::with_capacity(m);
    let mut lam_starts = Vec::with_capacity(m);
    for j in 0..m {
        let (a, b) = (pins[j], pins[(j + 1) % np]);
        let phi = (b[1] - a[1]).atan2(b[0] - a[0]);
        let [(ts, ks), (te, ke)] = sides[j];
        let als = guess::wrap(ts - phi);
        let ale = guess::wrap(te - phi);
        if j == 0 {
            lam_s = phi + als;
        } else {
            let prev_te = sides[j - 1][1].0;
            lam_s += guess::wrap(ts - prev_te);
        }
        let delta = ale - als;
        let l = if delta.abs() < 1e-8 {
            scaled_chords[j]
        } else {
            scaled_chords[j] * (0.5 * delta) / (0.5 * delta).sin()
        };
        let o = j * p;
        z[o] = lam_s;
        if d > 1 {
            z[o + 1] = ks;
        }
        if d > 2 {
            z[o + 2] = (ke - ks) / l;
        }
        z[o + d + 2] = l;
        lam_starts.push(lam_s);
        lam_s += delta;
        lam_ends.push(lam_s);
    }
    let winding = if closed {
        let back = lam_ends[m - 1] + guess::wrap(sides[0][0].0 - sides[m - 1][1].0);
        ((back - lam_starts[0]) / (2.0 * std::f64::consts::PI)).round()
    } else {
        0.0
    };
    // conditions per pin; prescribed angles to the branch of the guess
    let tau = 2.0 * std::f64::consts::PI;
    let near = |a: f64, r: f64| a + tau * ((r - a) / tau).round();
    let conds: Vec<Vec<Cond>> = (0..np)
        .map(|i| {
            let mut k = kinds[i];
            let reference = if !closed && i + 1 == np {
                lam_ends[m - 1]
            } else {
                lam_starts[i]
            };
            k.angle = k.angle.map(|a| near(a, reference));
            if !closed && i == 0 {
                open_end(&k, n, true)
            } else if !closed && i + 1 == np {
                open_end(&k, n, false)
            } else {
                interior(&k, n)
            }
        })
        .collect();
    let mut length = problem.length.map(|l| l / ell);
    let h_scale = ell.powi(2 * n as i32 + 2) / beta;
    let h = if length.is_some() {
        None
    } else {
        Some(problem.tension * h_scale)
    };
    if let Some(l) = length {
        // stretch the guess to the given length, H starts at 0
        let tot: f64 = (0..m).map(|j| z[j * p + d + 2]).sum();
        for j in 0..m {
            z[j * p + d + 2] *= l / tot;
        }
        z.push(0.0);
        length = Some(l);
    }
    let free_side = |i: usize| {
        kinds[i].corner
            || (!closed
                && (i == 0 || i + 1 == np)
                && kinds[i].angle.is_none()
                && kinds[i].curvature.is_none())
    };
    let straight_for = |h: Option<f64>| -> Vec<bool> {
        (0..m)
            .map(|j| n == 1 && h == Some(0.0) && free_side(j) && free_side((j + 1) % np))
            .collect()
    };
    let straight = straight_for(h);
    let mut sys = System {
        straight,
        dims,
        pins,
        closed,
        conds,
        winding,
        h,
        length,
        steps: params.min_steps.max(1),
    };
    let mut iterations = 0;
    let mut best = f64::INFINITY;
    let mut residual;
    let mut est;
    if let Some(target) = sys.length {
        // continuation in the length from the free-length spline, where that one exists
        let mut free = sys.clone();
        free.length = None;
        free.h = Some(0.0);
        free.straight = straight_for(free.h);
        let mut z0 = z[..z.len() - 1].to_vec();
        if newton(&free, &mut z0, params, &mut iterations, &mut best).is_some() {
            let l0: f64 = (0..m).map(|j| z0[j * p + d + 2]).sum();
            z0.push(0.0);
            let mut ok = true;
            let parts = 8;
            for k in 1..=parts {
                sys.length = Some(l0 + (target - l0) * k as f64 / parts as f64);
                if newton(&sys, &mut z0, params, &mut iterations, &mut best).is_none() {
                    ok = false;
                    break;
                }
            }
            if ok {
                z = z0;
            }
            sys.length = Some(target);
        }
    }
    loop {
        residual = match newton(&sys, &mut z, params, &mut iterations, &mut best) {
            Some(r) => r,
            None => {
                return Err(fail(
                    format!(
                        "no spline through the pins was found near the natural start; {SUGGEST}"
                    ),
                    iterations,
                    best,
                ))
            }
        };
        // error estimate: the same spans with twice the steps
        est = 0.0f64;
        for j in 0..m {
            let sp = sys.span(&z, j);
            let a = march(dims, &sp, sys.pins[j], sys.steps, false);
            let b = march(dims, &sp, sys.pins[j], 2 * sys.steps, false);
            for c in 0..2 + d {
                let sc = if c >= 2 { sp.l.powi(c as i32 - 2) } else { 1.0 };
                est = est.max((a[c] - b[c]).abs() * sc);
            }
        }
        if est <= 0.1 * params.tolerance {
            break;
        }
        if 2 * sys.steps > params.max_steps {
            return Err(fail(
                format!(
                    "the spans need more than {} integration steps for tolerance {:e} (estimated error {est:.1e})",
                    params.max_steps, params.tolerance
                ),
                iterations,
                est,
            ));
        }
        sys.steps *= 2;
    }
    // refuse loops and runaway spans
    for j in 0..m {
        let sp = sys.span(&z, j);
        let end = march(dims, &sp, sys.pins[j], sys.steps, false);
        let turn = end[2] - sp.lam[0];
        if turn.abs() > std::f64::consts::PI {
            return Err(fail(
                format!(
                    "span {j} turns by {:.3} rad (more than pi): the spline loops; {SUGGEST}",
                    turn
                ),
                iterations,
                residual,
            ));
        }
        if sp.l > params.max_stretch * scaled_chords[j] {
            return Err(fail(
                format!(
                    "span {j} is {:.2} times its chord (more than {}): the spline runs into long loops; {SUGGEST}",
                    sp.l / scaled_chords[j],
                    params.max_stretch
                ),
                iterations,
                residual,
            ));
        }
    }
    let spans: Vec<SpanParams> = (0..m).map(|j| sys.span(&z, j)).collect();
    let fscale = beta / ell.powi(2 * n as i32 + 2);
    let forces = spans
        .iter()
        .map(|s| [s.f[0] * fscale, s.f[1] * fscale])
        .collect();
    let hv = match sys.h {
        Some(h) => h,
        None => z[z.len() - 1],
    } / h_scale;
    let energy: f64 = spans
        .iter()
        .enumerate()
        .map(|(j, s)| march(dims, s, sys.pins[j], sys.steps, false)[dims.energy()])
        .sum::<f64>()
        * beta
        / ell.powi(2 * n as i32 + 1);
    let curve = SplineCurve::new(
        dims,
        spans,
        &sys.pins[..m],
        sys.steps,
        ell,
        origin,
        beta,
        problem.energy,
    );
    let mut pin_s = curve.span_starts();
    let total = crate::PlaneCurve::length(&curve);
    if !closed {
        pin_s.push(total);
    }
    let mut notes = Vec::new();
    if sys.straight.iter().any(|&b| b) {
        notes.push(
            "spans between two free sides (corners, free ends) are straight: without tension \
             every arc through their pins has zero energy"
                .to_string(),
        );
    }
    if closed {
        notes.push(format!(
            "the tangent turns by {} x 2 pi around the curve",
            winding
        ));
    }
    Ok(SplineSolution {
        curve,
        pin_s,
        forces,
        hamiltonian: hv,
        energy_kind: problem.energy,
        stiffness: beta,
        energy,
        length: total,
        report: Report {
            converged: true,
            iterations,
            residual,
            error_estimate: est,
            nodes: sys.steps,
            notes,
        },
    })
}
