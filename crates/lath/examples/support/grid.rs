//! Seeded random grids of problems for the trust survey (`examples/trust_grid.rs`) and its
//! slice in the test suite (`tests/trust_grid.rs`), included with
//! `#[path = "../examples/support/grid.rs"] mod grid;`.
//!
//! Each case is solved alone through `lath::solve` and judged here, independently of the
//! solvers' own checks: *converged* when the returned curve meets the conditions stated (from
//! its samples: end data at the ends, every pin within reach of the sampled curve), *wrong*
//! when a curve was returned that does not, *refused* when the solver returned an error. A
//! bad-input error on a case generated well posed counts as refused too (and is listed).

use std::time::{Duration, Instant};

use lath::plane::spline::SplineProblem;
use lath::space::{DVec3, SpaceCurve, SpaceEnd, SpaceProblem};
use lath::{End, Energy, Error, Method, Params, PlaneCurve, PlaneProblem, Problem, N_DERIV};

/// A small seeded generator (64-bit LCG).
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in `[a, b)`.
    pub fn uniform(&mut self, a: f64, b: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        a + (b - a) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// An integer in `lo..=hi`.
    pub fn int(&mut self, lo: usize, hi: usize) -> usize {
        (lo + (self.uniform(0.0, (hi - lo + 1) as f64) as usize)).min(hi)
    }

    /// A unit vector, uniform on the sphere.
    pub fn direction(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            );
            let n = v.length();
            if n > 0.1 && n <= 1.0 {
                return v / n;
            }
        }
    }
}

/// The four families of the survey.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Plane clamped: chord 0.05-0.99 L, end angles to +-3, curvatures to +-10.
    Plane,
    /// Spatial clamped (point, tangent, curvature vector up to 3), spectral.
    Space,
    /// The same spatial problems by the finite elements (degree 3, 32 elements).
    Fem,
    /// Plane pin sets: 3 to 30 points in the unit square, open and closed; random, near
    /// duplicate, collinear and cocircular.
    Pins,
}

impl Family {
    /// Its name in the table.
    pub fn name(self) -> &'static str {
        match self {
            Family::Plane => "plane clamped",
            Family::Space => "space clamped",
            Family::Fem => "space clamped, fem",
            Family::Pins => "plane pins",
        }
    }
}

/// The case `index` of `family` (seeded by both).
pub fn case(family: Family, index: u64) -> (Problem, Params) {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ (index.wrapping_mul(2654435761) + family as u64));
    for _ in 0..4 {
        rng.uniform(0.0, 1.0);
    }
    let params = Params::default();
    match family {
        Family::Plane => (Problem::Plane(plane_case(&mut rng)), params),
        Family::Space => (Problem::Space(space_case(&mut rng)), params),
        Family::Fem => (
            Problem::Space(space_case(&mut rng)),
            params.with_method(Method::Fem),
        ),
        Family::Pins => (Problem::Spline(pins_case(&mut rng)), params),
    }
}

fn plane_case(rng: &mut Rng) -> PlaneProblem {
    let end = |rng: &mut Rng, point: [f64; 2]| {
        let mut curvature = [None; N_DERIV];
        curvature[0] = Some(rng.uniform(-10.0, 10.0));
        End {
            point: Some(point),
            angle: Some(rng.uniform(-3.0, 3.0)),
            curvature,
            ..End::default()
        }
    };
    let chord = rng.uniform(0.05, 0.99);
    let phi = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
    let start = end(rng, [0.0, 0.0]);
    let end = end(rng, [chord * phi.cos(), chord * phi.sin()]);
    PlaneProblem {
        start,
        end,
        ..PlaneProblem::default()
    }
}

fn space_case(rng: &mut Rng) -> SpaceProblem {
    let end = |rng: &mut Rng, point: DVec3| {
        let t = rng.direction();
        let k = t.cross(rng.direction()).normalize() * rng.uniform(0.0, 3.0);
        SpaceEnd {
            point: Some(point),
            tangent: Some(t),
            curvature: Some(k),
            ..SpaceEnd::default()
        }
    };
    let start = end(rng, DVec3::ZERO);
    let r = rng.direction() * rng.uniform(0.1, 0.9);
    SpaceProblem {
        length: 1.0,
        stiffness: 1.0,
        energy: Energy::DES,
        start,
        end: end(rng, r),
        torque: 0.0,
    }
}

fn pins_case(rng: &mut Rng) -> SplineProblem {
    let n = rng.int(3, 30);
    let closed = rng.uniform(0.0, 1.0) < 0.4;
    let kind = rng.int(0, 3);
    let mut pins: Vec<[f64; 2]> = match kind {
        // collinear, in order along a random line
        1 => {
            let (a, b) = (
                [rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0)],
                rng.uniform(0.0, 6.3),
            );
            let mut t: Vec<f64> = (0..n).map(|_| rng.uniform(-0.5, 0.5)).collect();
            t.sort_by(f64::total_cmp);
            t.iter()
                .map(|t| [a[0] + t * b.cos(), a[1] + t * b.sin()])
                .collect()
        }
        // cocircular, in angular order
        2 => {
            let (c, r) = (
                [rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7)],
                rng.uniform(0.05, 0.3),
            );
            let mut t: Vec<f64> = (0..n)
                .map(|_| rng.uniform(0.0, std::f64::consts::TAU))
                .collect();
            t.sort_by(f64::total_cmp);
            t.iter()
                .map(|t| [c[0] + r * t.cos(), c[1] + r * t.sin()])
                .collect()
        }
        // random in the unit square
        _ => (0..n)
            .map(|_| [rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0)])
            .collect(),
    };
    // near-duplicates: a pin moved within 1e-6 of the one before
    if kind == 3 && n > 3 {
        let i = rng.int(1, n - 1);
        let p = pins[i - 1];
        pins[i] = [
            p[0] + rng.uniform(-1e-6, 1e-6),
            p[1] + rng.uniform(-1e-6, 1e-6),
        ];
    }
    SplineProblem {
        pins,
        closed,
        ..SplineProblem::default()
    }
}

/// How a case came out.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// A curve that meets its conditions.
    Converged,
    /// A refusal (the error's message).
    Refused(String),
    /// A curve that misses its conditions (by how much, and where).
    Wrong(String),
}

/// The largest miss of a returned curve, from its samples and ends, or where it is.
pub fn judge(problem: &Problem, sol: &lath::Solution) -> Result<(), String> {
    let tol = 1e-8;
    match (problem, &sol.curve) {
        (Problem::Plane(p), lath::Curve::Plane(c)) => {
            for (name, e, s) in [("start", &p.start, 0.0), ("end", &p.end, c.length())] {
                let st = c.eval(s);
                let q = e.point.unwrap();
                let dp = (st.point[0] - q[0]).hypot(st.point[1] - q[1]);
                let da = (st.angle - e.angle.unwrap()).abs();
                let k = e.curvature[0].unwrap();
                let dk = (st.curvature[0] - k).abs() / (1.0 + k.abs());
                if !(dp < tol && da < tol && dk < tol) {
                    return Err(format!(
                        "{name}: point {dp:.1e}, angle {da:.1e}, curvature {dk:.1e}"
                    ));
                }
            }
            finite(
                c.samples(257)
                    .iter()
                    .map(|st| st.point[0] + st.point[1] + st.angle),
            )
        }
        (Problem::Space(p), lath::Curve::Space(c)) => {
            for (name, e, s) in [("start", &p.start, 0.0), ("end", &p.end, c.length())] {
                let st = c.eval(s);
                let dp = st.point.distance(e.point.unwrap());
                let dt = st.tangent.distance(e.tangent.unwrap());
                let dk = st.curvature_vector().distance(e.curvature.unwrap()) / 4.0;
                // the finite elements' curvature is their discretisation's
                let ktol = if sol.method == Method::Fem { 1e-3 } else { tol };
                if !(dp < tol && dt < tol && dk < ktol) {
                    return Err(format!(
                        "{name}: point {dp:.1e}, tangent {dt:.1e}, curvature {dk:.1e}"
                    ));
                }
            }
            finite(
                c.samples(257)
                    .iter()
                    .map(|st| st.point.x + st.point.y + st.point.z),
            )
        }
        (Problem::Spline(p), lath::Curve::Plane(c)) => {
            let samples = c.samples(64 * p.pins.len() + 1);
            let chord = p.pins.windows(2).map(|w| dist(w[0], w[1])).sum::<f64>()
                / (p.pins.len() - 1) as f64;
            for (i, pin) in p.pins.iter().enumerate() {
                // the nearest sample, then the nearest point by a few Newton steps along s
                let near = samples
                    .iter()
                    .min_by(|a, b| dist(a.point, *pin).total_cmp(&dist(b.point, *pin)))
                    .unwrap();
                let mut s = near.s;
                for _ in 0..8 {
                    let st = c.eval(s);
                    let t = st.tangent();
                    let d = [st.point[0] - pin[0], st.point[1] - pin[1]];
                    s -= d[0] * t[0] + d[1] * t[1];
                }
                let miss = dist(c.eval(s).point, *pin) / chord.max(1e-300);
                if miss.is_nan() || miss >= tol {
                    return Err(format!("pin {i} missed by {miss:.1e} chords"));
                }
            }
            finite(
                samples
                    .iter()
                    .map(|st| st.point[0] + st.point[1] + st.angle),
            )
        }
        _ => Err("a curve of the wrong dimension".into()),
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn finite(mut values: impl Iterator<Item = f64>) -> Result<(), String> {
    if values.all(f64::is_finite) {
        Ok(())
    } else {
        Err("not finite at a sample".into())
    }
}

/// One case solved alone: its verdict and the time the solve took.
pub fn run(family: Family, index: u64) -> (Verdict, Duration) {
    let (problem, params) = case(family, index);
    let t0 = Instant::now();
    let result = lath::solve(&problem, &params);
    let time = t0.elapsed();
    let verdict = match result {
        Ok(sol) => match judge(&problem, &sol) {
            Ok(()) => Verdict::Converged,
            Err(why) => Verdict::Wrong(why),
        },
        Err(e @ (Error::Numerical { .. } | Error::Input { .. })) => Verdict::Refused(e.to_string()),
        Err(e) => Verdict::Refused(e.to_string()),
    };
    (verdict, time)
}

/// The counts and time quantiles of a family's cases.
#[derive(Debug, Default)]
pub struct Tally {
    /// Converged cases.
    pub converged: usize,
    /// Refused cases (index, message).
    pub refused: Vec<(u64, String)>,
    /// Wrong cases (index, where).
    pub wrong: Vec<(u64, String)>,
    /// Solve times.
    pub times: Vec<Duration>,
}

impl Tally {
    /// Runs cases `indices` of `family`.
    pub fn of(family: Family, indices: impl Iterator<Item = u64>) -> Tally {
        let mut t = Tally::default();
        for i in indices {
            let (v, time) = run(family, i);
            t.times.push(time);
            match v {
                Verdict::Converged => t.converged += 1,
                Verdict::Refused(m) => t.refused.push((i, m)),
                Verdict::Wrong(m) => t.wrong.push((i, m)),
            }
        }
        t.times.sort();
        t
    }

    /// The `q`-quantile of the times (nearest rank).
    pub fn quantile(&self, q: f64) -> Duration {
        if self.times.is_empty() {
            return Duration::ZERO;
        }
        let i = ((q * self.times.len() as f64).ceil() as usize).clamp(1, self.times.len()) - 1;
        self.times[i]
    }
}
