//! Fig. 4: Euler spirals bent by forces along one line of action.
//!
//! A force `F = (Fx, 0)` whose line of action is `y = y_line` makes the moment
//! `M = Fx (y - y_line)` (docs/mathematics.md §4 with `M0 = Fx (y0 - y_line)`), and the DES
//! equilibrium is `beta kappa'' + Fx (y - y_line) = 0` (paper eq. 30). All curves start as in
//! Fig. 3, at the top of the circle with its curvature and `kappa' = 0`, heading right, have the
//! same length, and differ only in `Fx` (tension positive). Each is marched by
//! [`lath::plane::march::march`](fn@lath::plane::march::march).

use lath::{AnyPlaneCurve, Error};

use super::{circle, figure, line, march_des, markers, points, view, PALETTE};
use crate::plot::{Color, Figure};

/// Parameters of Fig. 4 (`beta = 1`).
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Circle radius `R`.
    pub radius: f64,
    /// Length of every curve.
    pub length: f64,
    /// Height of the line of action.
    pub line: f64,
    /// The forces `Fx` (tension positive).
    pub forces: Vec<f64>,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            radius: 1.0,
            length: 2.0 * std::f64::consts::PI,
            line: -1.5,
            forces: vec![-0.2, -0.1, -0.05, 0.05, 0.1, 0.2],
        }
    }
}

/// One marched curve.
#[derive(Clone, Debug)]
pub struct Curve {
    /// The force `Fx`.
    pub force: f64,
    /// The marched curve.
    pub curve: AnyPlaneCurve,
}

/// The data of Fig. 4.
#[derive(Clone, Debug)]
pub struct Fig4 {
    /// The parameters.
    pub params: Params,
    /// The curves.
    pub curves: Vec<Curve>,
    /// The circle.
    pub circle: Vec<[f64; 2]>,
}

/// Computes Fig. 4.
pub fn compute(params: &Params) -> Result<Fig4, Error> {
    let r = params.radius;
    let mut curves = Vec::new();
    for &f in &params.forces {
        let moment = f * (r - params.line);
        let curve = march_des(
            params.length,
            [0.0, r],
            0.0,
            [-1.0 / r, 0.0],
            [f, 0.0],
            moment,
        )?;
        curves.push(Curve { force: f, curve });
    }
    Ok(Fig4 {
        params: params.clone(),
        curves,
        circle: circle([0.0, 0.0], r, 181),
    })
}

impl Fig4 {
    /// The caption.
    pub fn caption(&self) -> Vec<String> {
        let p = &self.params;
        let list = p
            .forces
            .iter()
            .map(|m| format!("{m}"))
            .collect::<Vec<_>>()
            .join(", ");
        vec![
            format!(
                "DES curves (beta = 1) of length {:.4} from the top of the circle R = {} with its \
                 curvature and kappa' = 0, heading right, marched by lath::plane::march under a force \
                 along the line of action y = {} (drawn).",
                p.length, p.radius, p.line
            ),
            format!("Fx = {list} (tension positive)."),
        ]
    }

    /// Each curve as `n` points.
    pub fn polylines(&self, n: usize) -> Vec<Vec<[f64; 2]>> {
        self.curves.iter().map(|c| points(&c.curve, n)).collect()
    }
}

impl Fig4 {
    /// The figure: the curves, the circle and the line of action.
    pub fn figure(&self) -> Figure {
        let mut p = view("forces along one line of action");
        let curves = self.polylines(601);
        let (lo, hi) = curves
            .iter()
            .flatten()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                (a.min(q[0]), b.max(q[0]))
            });
        let y = self.params.line;
        p.lines.push(line(
            vec![[lo, y], [hi, y]],
            Color::GREY,
            1.0,
            true,
            Some("line of action".into()),
        ));
        p.lines
            .push(line(self.circle.clone(), Color::GREY, 1.0, false, None));
        for (i, (c, pts)) in self.curves.iter().zip(curves).enumerate() {
            p.lines.push(line(
                pts,
                PALETTE[i % PALETTE.len()],
                1.5,
                false,
                Some(format!("Fx = {}", c.force)),
            ));
        }
        p.markers.push(markers(
            vec![[0.0, self.params.radius]],
            Color::BLACK,
            3.0,
            Some("start"),
        ));
        p.legend = true;
        figure(
            "Fig. 4. Deformed Euler spirals of the same length with different forces along one \
             line of action",
            self.caption(),
            vec![p],
            1,
            (900, 700),
        )
    }
}
