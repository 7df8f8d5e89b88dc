//! Fig. 3: Euler spirals bent by a constant moment.
//!
//! With no force, `M = M0` is constant and the DES equilibrium `beta kappa'' + M = 0` (paper
//! eq. 30) makes the curvature a parabola in arc length, `kappa = kappa0 + kappa0' s -
//! M0 s^2 / (2 beta)`. Every curve starts at the top `(0, R)` of a circle of radius `R` with the
//! circle's curvature and `kappa' = 0`, heading left (`kappa0 = 1/R`) or right
//! (`kappa0 = -1/R`), and all have the same length; they follow the circle, then peel away as
//! the moment changes their curvature. Each is marched by [`lath::plane::march::march`](fn@lath::plane::march::march).

use lath::{AnyPlaneCurve, Error};

use super::{circle, figure, line, march_des, markers, points, view, PALETTE};
use crate::plot::{Color, Figure};

/// Parameters of Fig. 3 (`beta = 1`).
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Circle radius `R`.
    pub radius: f64,
    /// Length of every curve.
    pub length: f64,
    /// Moments `M0` of the curves heading left.
    pub left: Vec<f64>,
    /// Moments `M0` of the curves heading right.
    pub right: Vec<f64>,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            radius: 1.0,
            length: 2.0 * std::f64::consts::PI,
            left: vec![0.01, 0.04, 0.16],
            right: vec![-0.02, -0.08, -0.32],
        }
    }
}

/// One marched curve.
#[derive(Clone, Debug)]
pub struct Curve {
    /// Heading left at the start.
    pub left: bool,
    /// The constant moment `M0`.
    pub moment: f64,
    /// The marched curve.
    pub curve: AnyPlaneCurve,
}

/// The data of Fig. 3.
#[derive(Clone, Debug)]
pub struct Fig3 {
    /// The parameters.
    pub params: Params,
    /// The curves, left ones first.
    pub curves: Vec<Curve>,
    /// The circle.
    pub circle: Vec<[f64; 2]>,
}

/// Computes Fig. 3.
pub fn compute(params: &Params) -> Result<Fig3, Error> {
    let r = params.radius;
    let mut curves = Vec::new();
    for (left, moments) in [(true, &params.left), (false, &params.right)] {
        for &m in moments {
            let (angle, kappa) = if left {
                (std::f64::consts::PI, 1.0 / r)
            } else {
                (0.0, -1.0 / r)
            };
            let curve = march_des(params.length, [0.0, r], angle, [kappa, 0.0], [0.0, 0.0], m)?;
            curves.push(Curve {
                left,
                moment: m,
                curve,
            });
        }
    }
    Ok(Fig3 {
        params: params.clone(),
        curves,
        circle: circle([0.0, 0.0], r, 181),
    })
}

impl Fig3 {
    /// The caption.
    pub fn caption(&self) -> Vec<String> {
        let p = &self.params;
        let list = |v: &[f64]| {
            v.iter()
                .map(|m| format!("{m}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        vec![
            format!(
                "DES curves (beta = 1) of length {:.4} from the top of the circle R = {} with \
                 its curvature and kappa' = 0, marched by lath::plane::march under a constant moment \
                 (no force): kappa is a parabola in s.",
                p.length, p.radius
            ),
            format!(
                "Heading left: M0 = {}; heading right: M0 = {}.",
                list(&p.left),
                list(&p.right)
            ),
        ]
    }

    /// Each curve as `n` points.
    pub fn polylines(&self, n: usize) -> Vec<Vec<[f64; 2]>> {
        self.curves.iter().map(|c| points(&c.curve, n)).collect()
    }
}

impl Fig3 {
    /// The figure: the curves and the circle.
    pub fn figure(&self) -> Figure {
        let mut p = view("constant moment");
        p.lines.push(line(
            self.circle.clone(),
            Color::GREY,
            1.0,
            true,
            Some(format!("circle R = {}", self.params.radius)),
        ));
        for (i, (c, pts)) in self.curves.iter().zip(self.polylines(601)).enumerate() {
            let side = if c.left { "left" } else { "right" };
            p.lines.push(line(
                pts,
                PALETTE[i % PALETTE.len()],
                1.5,
                false,
                Some(format!("M0 = {} ({side})", c.moment)),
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
            "Fig. 3. Deformed Euler spirals with different values of constant applied moment",
            self.caption(),
            vec![p],
            1,
            (900, 700),
        )
    }
}
