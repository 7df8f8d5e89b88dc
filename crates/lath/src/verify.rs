//! The after-solve check: every condition the problem states, measured on the curve a solver
//! is about to return, by the curve's own evaluation (not by the discrete system that produced
//! it), so that no curve that misses its conditions is reported as converged.
//!
//! Each miss is made dimensionless with the length `L` and the stiffness `beta` of an order-`n`
//! energy (positions `/ L`, `kappa^(j)` `* L^(j+1)`, forces `* L^(2n+2) / beta`, moments
//! `* L^(2n+1) / beta`). Positions, angles and tangents are taken as they are (the tolerance is
//! a position accuracy relative to the length); a curvature derivative, moment or force
//! relative to its size on the curve, `|got - want| / (1 + max_s |q(s)|)`, as the solvers weigh
//! the rows of their equations (under high tension the curvature of a boundary layer is large,
//! and so is the rounding of any value near it). A curve passes when every miss is at most the
//! limit the solver gives (from its tolerance). A tangent is compared as a vector, so a
//! reversed tangent misses by 2.
//!
//! Also checked: the curve is finite at [`SAMPLES`] points uniform in arc length. A curve that
//! passes has its report's error estimate raised to its worst miss, if below.

use crate::problem::N_DERIV;
use crate::space::{DVec3, SpaceCurve, SpaceEnd, SpaceProblem};
use crate::{End, Energy, Error, PlaneCurve, PlaneProblem, Report};

/// How many uniform samples are checked to be finite.
pub(crate) const SAMPLES: usize = 65;

/// The limit on the relative miss of a solve to `tolerance`: the tolerance itself, but not
/// below what the evaluation of a curve in double precision can promise.
pub(crate) fn limit(tolerance: f64) -> f64 {
    (10.0 * tolerance).max(1e-11)
}

/// The worst relative miss found so far and the key it belongs to.
#[derive(Clone, Debug, Default)]
struct Worst {
    miss: f64,
    key: String,
    detail: String,
}

impl Worst {
    fn see(&mut self, key: impl FnOnce() -> String, miss: f64, detail: impl FnOnce() -> String) {
        // NaN counts as the worst miss, and the first one stays
        if !self.miss.is_nan() && (miss.is_nan() || miss > self.miss) {
            self.miss = miss;
            self.key = key();
            self.detail = detail();
        }
    }

    /// Within `limit`: `report`'s error estimate raised to the worst miss; else the numerical
    /// error naming it.
    fn judge(self, limit: f64, report: &mut Report) -> Result<(), Error> {
        if self.miss <= limit {
            report.error_estimate = report.error_estimate.max(self.miss);
            return Ok(());
        }
        Err(Error::numerical(
            format!(
                "the solver's curve misses {} ({}; miss {:.1e}, allowed {limit:.0e}): \
                 refused",
                self.key, self.detail, self.miss
            ),
            report.iterations,
            report.residual,
        ))
    }
}

/// `|got - want| / (1 + max(size, |want|))` of scaled values.
fn rel(got: f64, want: f64, size: f64) -> f64 {
    (got - want).abs() / (1.0 + size.max(want.abs()))
}

/// The same for vectors.
fn rel3(got: DVec3, want: DVec3, size: f64) -> f64 {
    (got - want).length() / (1.0 + size.max(want.length()))
}

/// The largest sizes along the curve: `max_s |kappa^(j)|` for each `j` (plane) or
/// `max_s |k^(j)|` (space), and `max_s |M|`, from the samples.
struct Sizes {
    derivative: [f64; N_DERIV],
    moment: f64,
}

impl Sizes {
    fn plane(samples: &[crate::PlaneState]) -> Sizes {
        let mut out = Sizes {
            derivative: [0.0; N_DERIV],
            moment: 0.0,
        };
        for st in samples {
            for (d, v) in out.derivative.iter_mut().zip(st.curvature) {
                *d = d.max(v.abs());
            }
            out.moment = out.moment.max(st.moment.abs());
        }
        out
    }

    fn space(samples: &[crate::space::SpaceState]) -> Sizes {
        let mut out = Sizes {
            derivative: [0.0; N_DERIV],
            moment: 0.0,
        };
        for st in samples {
            for (d, v) in out.derivative.iter_mut().zip(st.natural) {
                *d = d.max(v[0].hypot(v[1]));
            }
            out.moment = out.moment.max(st.moment.length());
        }
        out
    }
}

/// Load scales of an order-`n` energy: `(L^(2n+2) / beta, L^(2n+1) / beta)`.
fn load_scales(energy: Energy, l: f64, beta: f64) -> (f64, f64) {
    let n = energy.order() as i32;
    (l.powi(2 * n + 2) / beta, l.powi(2 * n + 1) / beta)
}

/// Checks a plane boundary value problem's curve and its constant internal force `force`.
pub(crate) fn plane(
    problem: &PlaneProblem,
    curve: &impl PlaneCurve,
    force: [f64; 2],
    limit: f64,
    report: &mut Report,
) -> Result<(), Error> {
    let (l, beta) = (problem.length, problem.stiffness);
    let (fs, ms) = load_scales(problem.energy, l, beta);
    let mut worst = Worst::default();
    let samples = curve.samples(SAMPLES);
    finite_plane(&samples, &mut worst);
    let size = Sizes::plane(&samples);
    let ends = [
        ("start", &problem.start, curve.eval(0.0), -1.0),
        ("end", &problem.end, curve.eval(curve.length()), 1.0),
    ];
    for (name, e, at, side) in ends {
        let e: &End = e;
        match (e.point, e.force) {
            (Some(p), _) => {
                worst.see(
                    || format!("{name}.point"),
                    (at.point[0] - p[0]).hypot(at.point[1] - p[1]) / l,
                    || format!("it passes {:?}, not {p:?}", at.point),
                );
            }
            (None, f) => {
                let f = f.unwrap_or([0.0; 2]);
                let want = [side * f[0], side * f[1]];
                let miss = (force[0] - want[0]).hypot(force[1] - want[1]) * fs;
                worst.see(
                    || format!("{name}.force"),
                    miss / (1.0 + want[0].hypot(want[1]) * fs),
                    || format!("the internal force is {force:?}, not {want:?}"),
                );
            }
        }
        if let Some(a) = e.angle {
            worst.see(
                || format!("{name}.angle"),
                (at.angle - a).abs(),
                || format!("its angle is {}, not {a}", at.angle),
            );
        }
        if let Some(m) = e.moment {
            worst.see(
                || format!("{name}.moment"),
                rel(at.moment * ms, side * m * ms, size.moment * ms),
                || format!("the internal moment is {}, not {}", at.moment, side * m),
            );
        }
        for (j, v) in e.curvature.iter().enumerate().take(N_DERIV) {
            let Some(v) = *v else { continue };
            let scale = l.powi(j as i32 + 1);
            worst.see(
                || crate::problem::curvature_key(name, j),
                rel(
                    at.curvature[j] * scale,
                    v * scale,
                    size.derivative[j] * scale,
                ),
                || format!("it has {}, not {v}", at.curvature[j]),
            );
        }
    }
    worst.judge(limit, report)
}

/// Checks a spatial boundary value problem's curve and its constant internal force `force`:
/// the geometric conditions to `limit`, the applied loads (the force where a point is free,
/// the moment where a tangent is free) to `load_limit`.
pub(crate) fn space(
    problem: &SpaceProblem,
    curve: &impl SpaceCurve,
    force: DVec3,
    [limit, load_limit]: [f64; 2],
    report: &mut Report,
) -> Result<(), Error> {
    let (l, beta) = (problem.length, problem.stiffness);
    let (fs, ms) = load_scales(problem.energy, l, beta);
    let mut worst = Worst::default();
    let samples = curve.samples(SAMPLES);
    finite_space(&samples, &mut worst);
    let size = Sizes::space(&samples);
    let ends = [
        ("start", &problem.start, curve.eval(0.0), -1.0),
        ("end", &problem.end, curve.eval(curve.length()), 1.0),
    ];
    for (name, e, at, side) in ends {
        let e: &SpaceEnd = e;
        match e.point {
            Some(p) => worst.see(
                || format!("{name}.point"),
                (at.point - p).length() / l,
                || format!("it passes {}, not {p}", at.point),
            ),
            None => {
                let want = e.force.unwrap_or(DVec3::ZERO) * side;
                worst.see(
                    || format!("{name}.force"),
                    rel3(force * fs, want * fs, 0.0) * (limit / load_limit),
                    || format!("the internal force is {force}, not {want}"),
                );
            }
        }
        if let Some(t) = e.tangent {
            let t = t.normalize();
            worst.see(
                || format!("{name}.tangent"),
                (at.tangent - t).length(),
                || format!("its tangent is {}, not {t}", at.tangent),
            );
        }
        if let Some(m) = e.moment {
            // the part perpendicular to the tangent: the part along it is the torque's
            let perp = |v: DVec3| v - at.tangent * v.dot(at.tangent);
            let (got, want) = (perp(at.moment), perp(m * side));
            worst.see(
                || format!("{name}.moment"),
                rel3(got * ms, want * ms, size.moment * ms) * (limit / load_limit),
                || format!("the internal moment is {got} across the tangent, not {want}"),
            );
        }
        if let Some(k) = e.curvature {
            worst.see(
                || format!("{name}.curvature"),
                rel3(at.curvature_vector() * l, k * l, size.derivative[0] * l),
                || format!("its curvature vector is {}, not {k}", at.curvature_vector()),
            );
        }
        if let Some(x) = e.curvature_rate {
            let got = at.curvature_rate_vector();
            worst.see(
                || format!("{name}.curvature_rate"),
                rel3(got * (l * l), x * (l * l), size.derivative[1] * (l * l)),
                || format!("its curvature rate vector is {got}, not {x}"),
            );
        }
    }
    worst.judge(limit, report)
}

/// Checks that a plane spline passes through each pin at its arc length `pin_s` (relative to
/// the pins' mean chord).
pub(crate) fn plane_pins(
    pins: &[[f64; 2]],
    pin_s: &[f64],
    curve: &impl PlaneCurve,
    limit: f64,
    report: &mut Report,
) -> Result<(), Error> {
    let mut worst = Worst::default();
    finite_plane(&curve.samples(SAMPLES), &mut worst);
    let distance = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let at = |s: f64| curve.eval(s).point;
    pins_at(pins, pin_s, at, distance, &mut worst, |p| format!("{p:?}"));
    worst.judge(limit, report)
}

/// Checks that a spatial spline passes through each pin at its arc length `pin_s` (relative
/// to the pins' mean chord).
pub(crate) fn space_pins(
    pins: &[DVec3],
    pin_s: &[f64],
    curve: &impl SpaceCurve,
    limit: f64,
    report: &mut Report,
) -> Result<(), Error> {
    let mut worst = Worst::default();
    finite_space(&curve.samples(SAMPLES), &mut worst);
    let at = |s: f64| curve.eval(s).point;
    pins_at(pins, pin_s, at, DVec3::distance, &mut worst, |p| {
        format!("{p}")
    });
    worst.judge(limit, report)
}

/// The miss of each pin by the curve's point `at(s)` at its arc length, relative to the pins'
/// mean chord (at least the smallest positive number).
fn pins_at<P: Copy>(
    pins: &[P],
    pin_s: &[f64],
    at: impl Fn(f64) -> P,
    distance: impl Fn(P, P) -> f64,
    worst: &mut Worst,
    show: impl Fn(P) -> String,
) {
    let total: f64 = pins.windows(2).map(|w| distance(w[0], w[1])).sum();
    let chord = (total / pins.len().saturating_sub(1).max(1) as f64).max(f64::MIN_POSITIVE);
    for (i, (&p, &s)) in pins.iter().zip(pin_s).enumerate() {
        let got = at(s);
        worst.see(
            || format!("pins[{i}]"),
            distance(got, p) / chord,
            || format!("it passes {} at s = {s}, not {}", show(got), show(p)),
        );
    }
}

/// Marks the curve not finite at the first sample `s` where `finite(s)` fails.
fn finite_at<T>(
    samples: &[T],
    arc: impl Fn(&T) -> f64,
    finite: impl Fn(&T) -> bool,
    worst: &mut Worst,
) {
    if let Some(st) = samples.iter().find(|st| !finite(st)) {
        worst.see(
            || "the curve".into(),
            f64::NAN,
            || format!("it is not finite at s = {}", arc(st)),
        );
    }
}

fn finite_plane(samples: &[crate::PlaneState], worst: &mut Worst) {
    let finite = |st: &crate::PlaneState| {
        st.point.iter().all(|v| v.is_finite())
            && st.angle.is_finite()
            && st.moment.is_finite()
            && st.curvature.iter().all(|v| v.is_finite())
    };
    finite_at(samples, |st| st.s, finite, worst);
}

fn finite_space(samples: &[crate::space::SpaceState], worst: &mut Worst) {
    let finite = |st: &crate::space::SpaceState| {
        st.point.is_finite()
            && st.tangent.is_finite()
            && st.moment.is_finite()
            && st.natural.iter().flatten().all(|v| v.is_finite())
    };
    finite_at(samples, |st| st.s, finite, worst);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::SpaceState;
    use crate::PlaneState;

    /// The straight segment along +x of length 1, or its NaN copy.
    struct Line {
        nan: bool,
    }

    impl PlaneCurve for Line {
        fn length(&self) -> f64 {
            1.0
        }
        fn eval(&self, s: f64) -> PlaneState {
            let x = if self.nan && s > 0.5 { f64::NAN } else { s };
            PlaneState {
                s,
                point: [x, 0.0],
                angle: 0.0,
                curvature: [0.0; N_DERIV],
                moment: 0.0,
            }
        }
    }

    impl SpaceCurve for Line {
        fn length(&self) -> f64 {
            1.0
        }
        fn eval(&self, s: f64) -> SpaceState {
            SpaceState {
                s,
                point: DVec3::new(s, 0.0, 0.0),
                tangent: DVec3::X,
                frame: [DVec3::Y, DVec3::Z],
                natural: [[0.0; 2]; N_DERIV],
                moment: DVec3::ZERO,
            }
        }
    }

    fn report() -> Report {
        Report {
            converged: true,
            iterations: 3,
            residual: 1e-15,
            error_estimate: 1e-15,
            nodes: 8,
            notes: Vec::new(),
        }
    }

    fn refused_key(r: Result<(), Error>) -> String {
        match r {
            Err(Error::Numerical { reason, .. }) => reason,
            other => panic!("not refused: {other:?}"),
        }
    }

    #[test]
    fn a_plane_curve_is_measured_against_every_stated_condition() {
        let clamped = |x: f64, angle: f64| End {
            point: Some([x, 0.0]),
            angle: Some(angle),
            ..End::default()
        };
        let mut p = PlaneProblem {
            start: clamped(0.0, 0.0),
            end: clamped(1.0, 0.0),
            ..PlaneProblem::default()
        };
        let line = Line { nan: false };
        let mut r = report();
        plane(&p, &line, [0.0; 2], 1e-9, &mut r).unwrap();
        assert_eq!(r.error_estimate, 1e-15);
        p.end.point = Some([1.0, 1e-6]);
        let why = refused_key(plane(&p, &line, [0.0; 2], 1e-9, &mut report()));
        assert!(why.contains("misses end.point"), "{why}");
        p.end.point = Some([1.0, 0.0]);
        p.end.curvature[1] = Some(0.5);
        let why = refused_key(plane(&p, &line, [0.0; 2], 1e-9, &mut report()));
        assert!(why.contains("misses end.curvature_rate"), "{why}");
        // a free end's force is the applied one (default 0)
        p.end = End::default();
        let why = refused_key(plane(&p, &line, [1e-3, 0.0], 1e-9, &mut report()));
        assert!(why.contains("misses end.force"), "{why}");
        let nan = Line { nan: true };
        let why = refused_key(plane(&p, &nan, [0.0; 2], 1e-9, &mut report()));
        assert!(
            why.contains("misses the curve") && why.contains("not finite"),
            "{why}"
        );
    }

    #[test]
    fn a_reversed_tangent_is_refused() {
        let clamped = |x: f64, t: DVec3| SpaceEnd {
            point: Some(DVec3::new(x, 0.0, 0.0)),
            tangent: Some(t),
            ..SpaceEnd::default()
        };
        let mut p = SpaceProblem {
            length: 1.0,
            stiffness: 1.0,
            energy: Energy::DES,
            start: clamped(0.0, DVec3::X),
            end: clamped(1.0, DVec3::X),
            torque: 0.0,
        };
        let line = Line { nan: false };
        let limits = [1e-9; 2];
        assert_eq!(space(&p, &line, DVec3::ZERO, limits, &mut report()), Ok(()));
        p.end.tangent = Some(-DVec3::X);
        let why = refused_key(space(&p, &line, DVec3::ZERO, limits, &mut report()));
        assert!(
            why.contains("misses end.tangent") && why.contains("miss 2.0e0"),
            "{why}"
        );
    }

    #[test]
    fn a_spline_passes_its_pins_at_their_arc_lengths() {
        let line = Line { nan: false };
        let pins = [[0.0, 0.0], [0.5, 0.0], [1.0, 0.0]];
        assert_eq!(
            plane_pins(&pins, &[0.0, 0.5, 1.0], &line, 1e-9, &mut report()),
            Ok(())
        );
        let why = refused_key(plane_pins(
            &pins,
            &[0.0, 0.4, 1.0],
            &line,
            1e-9,
            &mut report(),
        ));
        assert!(why.contains("misses pins[1]"), "{why}");
        let pins3 = [DVec3::ZERO, DVec3::new(0.5, 1e-3, 0.0)];
        let why = refused_key(space_pins(&pins3, &[0.0, 0.5], &line, 1e-9, &mut report()));
        assert!(why.contains("misses pins[1]"), "{why}");
    }
}
