//! Fig. 6: deformed Euler spirals under one tensile force, and the symmetric red curve.
//!
//! # The red curve, by a solve
//!
//! A curve symmetric about a vertical line with a point `P1` where `kappa = kappa' = 0` has a
//! mirror point `P2` with the same property. The part between them is posed as a plane boundary
//! value problem ([`lath::plane::bvp::solve`](fn@lath::plane::bvp::solve)) with mirror-symmetric data: `P1 = (-c/2, 0)`,
//! `P2 = (c/2, 0)`, length `L`, angles `theta` at `P1` and `2 pi k - theta` at `P2` (the mirror
//! image, `k` full turns), `kappa = 0` at both; the force and moment are unknowns of the solve,
//! and by the symmetry of the data the force comes out horizontal. The angle `theta` is then
//! found by the secant method so that `kappa'(P1) = 0` (and so, by symmetry,
//! `kappa'(P2) = 0`), to `|kappa'| L^2 < 1e-10`. Under tension the linearised equation
//! `w'''' + (P/beta) w = 0` has no solution with `w'' = w''' = 0` at two points, so the tensile
//! symmetric curve is a large one: with `k = 1` it makes a loop between `P1` and `P2`.
//!
//! # The family
//!
//! As in Fig. 5 ([`super::fig5`]), with the red curve's force (tension) and line of action: all
//! curves pass through `P1` (small circle) with `kappa = kappa' = 0`, in directions
//! `theta + delta`, marched both ways by [`lath::plane::march::march`](fn@lath::plane::march::march); `delta = 0` is the
//! red curve, whose march is compared with the solve. Beyond `P1` and `P2` the red curve continues by marching.

use lath::{
    AnyPlaneCurve, End, Energy, Error, PlaneCurve, PlaneProblem, Problem, Solution, N_DERIV,
};

use super::fig5::Star;
use super::{
    circle, figure, line, march_des, markers, numerical, plane_curve, plane_force, points,
};
use super::{solve, view};
use crate::plot::{Color, Figure};

/// Parameters of Fig. 6 (`beta = 1`).
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Length `L` of the red curve between its two `kappa = kappa' = 0` points.
    pub length: f64,
    /// Chord `c / L` between them.
    pub chord: f64,
    /// Full turns `k` of the tangent between them.
    pub turns: i32,
    /// Two starting values of the secant iteration for `theta`.
    pub theta_guess: [f64; 2],
    /// Arc length of the red curve and the family beyond `P1` and `P2`.
    pub arm: f64,
    /// The family's directions `theta + delta`.
    pub deltas: Vec<f64>,
    /// Radius of the small circle around `P1`.
    pub circle: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            length: 1.0,
            chord: 0.5,
            turns: 1,
            theta_guess: [-0.2, -0.1],
            arm: 0.25,
            deltas: vec![-0.1, -0.06, -0.03, 0.03, 0.06, 0.1],
            circle: 0.03,
        }
    }
}

/// The symmetric red curve.
#[derive(Clone, Debug)]
pub struct Red {
    /// The solved part between `P1` and `P2` (a plane curve: [`Red::curve`]).
    pub solution: Solution,
    /// The angle `theta` at `P1`.
    pub theta: f64,
    /// Secant iterations.
    pub iterations: usize,
    /// `kappa` and `kappa'` at `P1` and `P2`: `[[kappa, kappa'] at P1, at P2]`.
    pub ends: [[f64; 2]; 2],
    /// The largest distance between `r(s)` and the mirror image of `r(L - s)`, relative to `L`.
    pub asymmetry: f64,
    /// The largest distance between the solved curve and the curve marched from `P1` with its
    /// data, relative to `L`.
    pub march_agreement: f64,
    /// The part before `P1` (marched backwards from `P1`).
    pub before: AnyPlaneCurve,
    /// The part after `P2` (marched from `P2`).
    pub after: AnyPlaneCurve,
}

impl Red {
    /// The solved curve between `P1` and `P2`.
    ///
    /// # Panics
    ///
    /// If [`Red::solution`] is not a plane curve (that of [`red`] is).
    pub fn curve(&self) -> &AnyPlaneCurve {
        plane_curve(&self.solution)
    }

    /// The two points with `kappa = kappa' = 0`.
    pub fn zeros(&self) -> [[f64; 2]; 2] {
        let c = self.curve();
        [c.eval(0.0).point, c.eval(c.length()).point]
    }

    /// The whole red curve, from the end of the part before `P1` to the end of the part after
    /// `P2`, with `n` points on each part.
    pub fn polyline(&self, n: usize) -> Vec<[f64; 2]> {
        let mut out = points(&self.before, n);
        out.reverse();
        out.pop();
        out.extend(points(self.curve(), 4 * n));
        out.pop();
        out.extend(points(&self.after, n));
        out
    }
}

/// The data of Fig. 6.
#[derive(Clone, Debug)]
pub struct Fig6 {
    /// The parameters.
    pub params: Params,
    /// The red curve.
    pub red: Red,
    /// The family through `P1`.
    pub star: Star,
    /// The small circle around `P1`.
    pub circle: Vec<[f64; 2]>,
}

/// The clamped symmetric problem between `P1` and `P2` for the angle `theta`.
fn problem(p: &Params, theta: f64) -> PlaneProblem {
    let mut kappa = [None; N_DERIV];
    kappa[0] = Some(0.0);
    let half = 0.5 * p.chord * p.length;
    PlaneProblem {
        length: p.length,
        stiffness: 1.0,
        energy: Energy::DES,
        start: End {
            point: Some([-half, 0.0]),
            angle: Some(theta),
            curvature: kappa,
            ..Default::default()
        },
        end: End {
            point: Some([half, 0.0]),
            angle: Some(std::f64::consts::TAU * p.turns as f64 - theta),
            curvature: kappa,
            ..Default::default()
        },
    }
}

/// Solves for the red curve: the secant method on `theta` for `kappa'(P1) = 0`.
pub fn red(p: &Params) -> Result<Red, Error> {
    let params = lath::Params::default().with_tolerance(1e-12);
    let l = p.length;
    let solve = |theta: f64| -> Result<(f64, Solution), Error> {
        let sol = solve(Problem::Plane(problem(p, theta)), &params)?;
        let g = plane_curve(&sol).eval(0.0).curvature[1] * l * l;
        Ok((g, sol))
    };
    let [mut t0, mut t1] = p.theta_guess;
    let (mut g0, _) = solve(t0)?;
    let (mut g1, mut sol) = solve(t1)?;
    let mut iterations = 0;
    while g1.abs() > 1e-10 {
        iterations += 1;
        if iterations > 30 || g1 == g0 {
            return Err(numerical(
                "Fig. 6: the secant iteration for the symmetric curve did not converge",
                iterations,
                g1.abs(),
            ));
        }
        let t2 = t1 - g1 * (t1 - t0) / (g1 - g0);
        (t0, g0) = (t1, g1);
        t1 = t2;
        (g1, sol) = solve(t1)?;
    }
    let c = plane_curve(&sol);
    let (a, b) = (c.eval(0.0), c.eval(l));
    let ends = [
        [a.curvature[0], a.curvature[1]],
        [b.curvature[0], b.curvature[1]],
    ];
    let asymmetry = c
        .samples(201)
        .iter()
        .map(|st| {
            let q = c.eval(l - st.s).point;
            (st.point[0] + q[0]).hypot(st.point[1] - q[1])
        })
        .fold(0.0, f64::max)
        / l;
    let f = plane_force(sol.force);
    let marched = march_des(l, a.point, a.angle, [0.0, 0.0], f, a.moment)?;
    let march_agreement = c
        .samples(201)
        .iter()
        .map(|st| {
            let q = marched.eval(st.s).point;
            (st.point[0] - q[0]).hypot(st.point[1] - q[1])
        })
        .fold(0.0, f64::max)
        / l;
    let before = march_des(
        p.arm,
        a.point,
        a.angle + std::f64::consts::PI,
        [0.0, 0.0],
        [-f[0], -f[1]],
        -a.moment,
    )?;
    let after = march_des(
        p.arm,
        b.point,
        b.angle,
        [b.curvature[0], b.curvature[1]],
        f,
        b.moment,
    )?;
    Ok(Red {
        theta: t1,
        iterations,
        ends,
        asymmetry,
        march_agreement,
        before,
        after,
        solution: sol,
    })
}

/// Computes Fig. 6.
pub fn compute(params: &Params) -> Result<Fig6, Error> {
    let red = red(params)?;
    let f = plane_force(red.solution.force);
    if f[0] <= 0.0 {
        return Err(numerical(
            "Fig. 6: the symmetric curve found is not in tension",
            red.iterations,
            f[0],
        ));
    }
    let start = red.curve().eval(0.0);
    // M = Fx (y - line): the line of action
    let line = start.point[1] - start.moment / f[0];
    let angles: Vec<f64> = params.deltas.iter().map(|d| red.theta + d).collect();
    let star = Star::march(
        start.point,
        f[0],
        line,
        &angles,
        params.arm,
        params.length + params.arm,
    )?;
    Ok(Fig6 {
        params: params.clone(),
        circle: circle(start.point, params.circle * params.length, 61),
        red,
        star,
    })
}

impl Fig6 {
    /// The caption.
    pub fn caption(&self) -> Vec<String> {
        let p = &self.params;
        let r = &self.red;
        let f = plane_force(r.solution.force);
        let deltas = p
            .deltas
            .iter()
            .map(|d| format!("{d:+}"))
            .collect::<Vec<_>>()
            .join(", ");
        vec![
            format!(
                "Red: the symmetric curve, solved (lath::plane::bvp) between its two points with \
                 kappa = kappa' = 0 (dots) at chord {} L, L = {}, {} turn(s), kappa = 0 there; \
                 the angle theta = {:.10} at P1 found by {} secant steps for kappa' = 0.",
                p.chord, p.length, p.turns, r.theta, r.iterations
            ),
            format!(
                "Its tension P = Fx = {:.6} (P L^4/beta = {:.1}, Fy = {:.1e}); |kappa|, |kappa'| L \
                 at the dots <= {:.1e}; asymmetry {:.1e} L; march from P1 agrees to {:.1e} L.",
                f[0],
                f[0] * p.length.powi(4),
                f[1],
                r.ends
                    .iter()
                    .flatten()
                    .zip([1.0, p.length, 1.0, p.length])
                    .map(|(v, s)| (v * s).abs())
                    .fold(0.0, f64::max),
                r.asymmetry,
                r.march_agreement
            ),
            format!(
                "Grey: the same force along the same line y = {:.6} (drawn), through P1 (small \
                 circle) with kappa = kappa' = 0 in the directions theta {deltas}, marched both \
                 ways by lath::plane::march.",
                self.star.line
            ),
        ]
    }
}

impl Fig6 {
    /// The figure: the family with the red curve, and the red curve alone with its axis of
    /// symmetry and its two points with `kappa = kappa' = 0`.
    pub fn figure(&self) -> Figure {
        let red = self.red.polyline(201);
        let zeros = self.red.zeros().to_vec();
        let mut family = view("tension: the family through P1");
        self.star.draw(&mut family, Color::GREY, 301, &red);
        family
            .lines
            .push(line(self.circle.clone(), Color::BLACK, 1.0, false, None));
        family.lines.push(line(
            red.clone(),
            Color::RED,
            2.0,
            false,
            Some("symmetric (solved)".into()),
        ));
        family.legend = true;
        let mut alone = view("the symmetric curve");
        let (lo, hi) = red
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                (a.min(q[1]), b.max(q[1]))
            });
        alone.lines.push(line(
            vec![[0.0, lo], [0.0, hi]],
            Color::GREY,
            1.0,
            true,
            Some("axis of symmetry".into()),
        ));
        alone.lines.push(line(red, Color::RED, 2.0, false, None));
        alone.markers.push(markers(
            zeros,
            Color::BLACK,
            4.0,
            Some("kappa = kappa' = 0"),
        ));
        alone.legend = true;
        figure(
            "Fig. 6. Deformed Euler spirals with the same tensile force along one line of action",
            self.caption(),
            vec![family, alone],
            2,
            (560, 560),
        )
    }
}
