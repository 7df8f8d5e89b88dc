//! Fig. 7: the 3D deformed Euler spiral under a torque, by the paper's finite elements.
//!
//! The paper's set-up (docs/mathematics.md §7): length `L`, ends fixed at `(-a, 0, 0)` and
//! `(a, 0, 0)`, the tangents free, `kappa = 0` and `kappa' = 0` at both ends (the curvature
//! vector `K` and `X = T'' - (T''.T) T` prescribed zero; the end moments that make `kappa' = 0` are
//! reactions), and a constant torque `mu` about the tangent, modelled as the distributed load
//! `mu T x T''` (paper eq. 28). Solved by [`lath::space::fem::solve`] (B-splines, Newton on the KKT
//! system, continuation in the torque where Newton does not converge directly). The torque
//! lifts the plane arch out of its plane: the curve is symmetric in plan (`x -> -x`) and
//! antisymmetric in elevation. The curvature vectors `K = T'` are drawn along the curve.

use super::{figure, line, segments, space_curve, view};
use crate::plot::{Color, Figure, Panel};
use lath::space::{DVec3, SpaceCurve, SpaceEnd, SpaceProblem};
use lath::{AnySpaceCurve, Energy, Error, Method, Problem, Solution};

/// Parameters of Figs. 7 and 8 (`beta = 1`).
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Length `L`.
    pub length: f64,
    /// The ends are at `x = -+half_chord`.
    pub half_chord: f64,
    /// The torque `mu`.
    pub torque: f64,
    /// B-spline degree (3 is the paper's cubic element).
    pub degree: usize,
    /// Number of elements (spans).
    pub elements: usize,
    /// Curvature vectors drawn.
    pub vectors: usize,
    /// Drawn length of a curvature vector per unit curvature.
    pub vector_scale: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            length: 2.0,
            half_chord: 0.6,
            torque: 30.0,
            degree: 5,
            elements: 24,
            vectors: 41,
            vector_scale: 0.04,
        }
    }
}

/// The problem of Figs. 7 and 8 for `energy`.
pub fn problem(p: &Params, energy: Energy) -> SpaceProblem {
    let end = |x: f64| SpaceEnd {
        point: Some(DVec3::new(x, 0.0, 0.0)),
        curvature: Some(DVec3::ZERO),
        curvature_rate: Some(DVec3::ZERO),
        ..Default::default()
    };
    SpaceProblem {
        length: p.length,
        stiffness: 1.0,
        energy,
        start: end(-p.half_chord),
        end: end(p.half_chord),
        torque: p.torque,
    }
}

/// Solves the problem of Figs. 7 and 8 for `energy` by the finite elements.
pub fn solve(p: &Params, energy: Energy) -> Result<Solution, Error> {
    let params = lath::Params::default()
        .with_method(Method::Fem)
        .with_degree(p.degree)
        .with_elements(p.elements);
    super::solve(Problem::Space(problem(p, energy)), &params)
}

/// The data of Fig. 7.
#[derive(Clone, Debug)]
pub struct Fig7 {
    /// The parameters.
    pub params: Params,
    /// The finite element solution (DES; a spatial curve: [`Fig7::curve`]).
    pub solution: Solution,
    /// `max |x(s) + x(L-s)|, |y(s) - y(L-s)|` relative to `max |y|` (plan symmetry).
    pub plan_symmetry: f64,
    /// `max |z(s) + z(L-s)|` relative to `max |z|` (elevation antisymmetry).
    pub elevation_antisymmetry: f64,
    /// The largest curvature.
    pub kappa_max: f64,
}

/// Computes Fig. 7.
pub fn compute(params: &Params) -> Result<Fig7, Error> {
    let solution = solve(params, Energy::DES)?;
    Ok(from_solution(params, solution))
}

/// Fig. 7 from its solution.
///
/// # Panics
///
/// If `solution` is not a spatial curve (that of [`solve`] is).
pub fn from_solution(params: &Params, solution: Solution) -> Fig7 {
    let st = space_curve(&solution).samples(401);
    let n = st.len();
    let (mut plan, mut elev, mut ymax, mut zmax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for i in 0..n {
        let (p, q) = (st[i].point, st[n - 1 - i].point);
        plan = plan.max((p.x + q.x).abs()).max((p.y - q.y).abs());
        elev = elev.max((p.z + q.z).abs());
        ymax = ymax.max(p.y.abs());
        zmax = zmax.max(p.z.abs());
    }
    let kappa_max = st.iter().map(|s| s.curvature()).fold(0.0, f64::max);
    Fig7 {
        params: params.clone(),
        plan_symmetry: plan / ymax,
        elevation_antisymmetry: elev / zmax,
        kappa_max,
        solution,
    }
}

impl Fig7 {
    /// The solved curve.
    ///
    /// # Panics
    ///
    /// If [`Fig7::solution`] is not a spatial curve (that of [`compute`] is).
    pub fn curve(&self) -> &AnySpaceCurve {
        space_curve(&self.solution)
    }

    /// The curve, `n` points `(x, y, z)`.
    pub fn points(&self, n: usize) -> Vec<DVec3> {
        self.curve().samples(n).iter().map(|s| s.point).collect()
    }

    /// The curvature vectors: `(r, r + scale K)` at `vectors` points uniform in arc length.
    pub fn vectors(&self) -> Vec<[DVec3; 2]> {
        self.curve()
            .samples(self.params.vectors.max(2))
            .iter()
            .map(|s| {
                [
                    s.point,
                    s.point + s.curvature_vector() * self.params.vector_scale,
                ]
            })
            .collect()
    }

    /// The caption.
    pub fn caption(&self) -> Vec<String> {
        let p = &self.params;
        let s = &self.solution;
        let f = s.force;
        let how = if s.report.notes.is_empty() {
            String::new()
        } else {
            format!(" ({})", s.report.notes.join("; "))
        };
        vec![
            format!(
                "DES curve (beta = 1), L = {}, ends at x = -+{} fixed, tangents free, kappa = \
                 kappa' = 0 at the ends, torque mu = {}; lath::space::fem, degree {} B-splines, {} \
                 elements, {} Newton iterations, residual {:.1e}{how}.",
                p.length,
                p.half_chord,
                p.torque,
                p.degree,
                p.elements,
                s.report.iterations,
                s.report.residual
            ),
            format!(
                "Curvature vectors K drawn at {} points, {} per unit curvature; k_max = {:.4}. \
                 Plan symmetry to {:.1e}, elevation antisymmetry to {:.1e} (relative); force \
                 ({:.3}, {:.3}, {:.3}), energy {:.4}, stretch error {:.1e}.",
                p.vectors,
                p.vector_scale,
                self.kappa_max,
                self.plan_symmetry,
                self.elevation_antisymmetry,
                f.x,
                f.y,
                f.z,
                s.energy,
                s.max_stretch_error.unwrap_or(f64::NAN)
            ),
        ]
    }
}

impl Fig7 {
    /// The figure: plan (top) and elevation (bottom) with the curvature vectors.
    pub fn figure(&self) -> Figure {
        let pts = self.points(401);
        let vecs = self.vectors();
        let panel = |title: &str, vertical: &str, pick: fn(DVec3) -> [f64; 2]| -> Panel {
            let mut p = view(title);
            p.y_label = vertical.into();
            p.lines.push(line(
                pts.iter().map(|&q| pick(q)).collect(),
                Color::BLACK,
                2.0,
                false,
                Some("curve".into()),
            ));
            p.segments.push(segments(
                vecs.iter().map(|v| [pick(v[0]), pick(v[1])]).collect(),
                Color::RED,
                1.0,
                Some("curvature vectors"),
            ));
            p.legend = true;
            p
        };
        figure(
            "Fig. 7. Deformed Euler spiral in three dimensions, curvature vectors, plan and \
             elevation",
            self.caption(),
            vec![
                panel("plan", "y", |q| [q.x, q.y]),
                panel("elevation", "z", |q| [q.x, q.z]),
            ],
            1,
            (800, 420),
        )
    }
}
