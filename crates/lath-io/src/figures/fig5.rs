//! Fig. 5: deformed Euler spirals under one compressive force along one line.
//!
//! Every curve passes through the same point, the centre of the small circle drawn, at a height
//! `h` above the line of action `y = 0` of the force `F = (Fx, 0)`, `Fx < 0`, where it has
//! `kappa = kappa' = 0`; the curves differ in their direction `theta` there (all heading right,
//! so that `F . T < 0`: compression) and are marched both ways from it by
//! [`lath::plane::march::march`](fn@lath::plane::march::march), the backward half as the reversed curve (angle
//! `theta + pi`, force `-F`, moment `-M`). The moment
//! is `M = Fx y` (zero on the line), so `kappa'' = -Fx h / beta` at the point.

use lath::Error;

use super::{circle, figure, line, markers, spread, view, TwoWay};
use crate::plot::{Color, Figure, Panel};

/// Parameters of Fig. 5 (`beta = 1`).
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// The force `Fx` (negative: compression).
    pub force: f64,
    /// Height `h` of the common point above the line of action.
    pub height: f64,
    /// Arc length marched each way from the point.
    pub half_length: f64,
    /// Directions at the point: `count` values uniform on `[-spread, spread]` (radians).
    pub spread: f64,
    /// Number of curves.
    pub count: usize,
    /// Radius of the small circle drawn around the point.
    pub circle: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            force: -1.0,
            height: 1.0,
            half_length: 4.0,
            spread: 1.2,
            count: 7,
            circle: 0.25,
        }
    }
}

/// A star of curves through one point with `kappa = kappa' = 0` there.
#[derive(Clone, Debug)]
pub struct Star {
    /// The common point.
    pub point: [f64; 2],
    /// The force `(Fx, 0)`; its line of action is `y = line`.
    pub force: f64,
    /// Height of the line of action.
    pub line: f64,
    /// `(theta, curve)` for each direction.
    pub curves: Vec<(f64, TwoWay)>,
}

impl Star {
    /// Marches the curves through `point` in the directions `angles`, `kappa = kappa' = 0`
    /// there, force `(fx, 0)` along `y = line`: `back` and `ahead` arc length each way.
    pub fn march(
        point: [f64; 2],
        fx: f64,
        line: f64,
        angles: &[f64],
        back: f64,
        ahead: f64,
    ) -> Result<Star, Error> {
        let moment = fx * (point[1] - line);
        let curves = angles
            .iter()
            .map(|&t| {
                TwoWay::march(point, t, [0.0, 0.0], [fx, 0.0], moment, back, ahead).map(|c| (t, c))
            })
            .collect::<Result<_, _>>()?;
        Ok(Star {
            point,
            force: fx,
            line,
            curves,
        })
    }
}

impl Star {
    /// Draws the star into `p`: the line of action across the curves' extent (widened to
    /// include `also`), the curves in `color`, the common point.
    pub fn draw(&self, p: &mut Panel, color: Color, n: usize, also: &[[f64; 2]]) {
        let curves: Vec<Vec<[f64; 2]>> = self.curves.iter().map(|(_, c)| c.polyline(n)).collect();
        let (lo, hi) = curves
            .iter()
            .flatten()
            .chain(also)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                (a.min(q[0]), b.max(q[0]))
            });
        p.lines.push(line(
            vec![[lo, self.line], [hi, self.line]],
            Color::GREY,
            1.0,
            true,
            Some("line of action".into()),
        ));
        for (i, c) in curves.into_iter().enumerate() {
            let label = (i == 0).then(|| "marched both ways".to_string());
            p.lines.push(line(c, color, 1.5, false, label));
        }
        p.markers
            .push(markers(vec![self.point], Color::BLACK, 2.5, None));
    }
}

/// The data of Fig. 5.
#[derive(Clone, Debug)]
pub struct Fig5 {
    /// The parameters.
    pub params: Params,
    /// The curves.
    pub star: Star,
    /// The small circle.
    pub circle: Vec<[f64; 2]>,
}

/// Computes Fig. 5.
pub fn compute(params: &Params) -> Result<Fig5, Error> {
    if params.force >= 0.0 {
        return Err(Error::input(
            "force",
            "Fig. 5 takes a compressive force, Fx < 0",
        ));
    }
    let angles: Vec<f64> = spread(-params.spread, params.spread, params.count.max(2)).collect();
    let point = [0.0, params.height];
    let star = Star::march(
        point,
        params.force,
        0.0,
        &angles,
        params.half_length,
        params.half_length,
    )?;
    Ok(Fig5 {
        params: params.clone(),
        star,
        circle: circle(point, params.circle, 91),
    })
}

impl Fig5 {
    /// The caption.
    pub fn caption(&self) -> Vec<String> {
        let p = &self.params;
        vec![
            format!(
                "DES curves (beta = 1) under the force Fx = {} along y = 0 (drawn), all through \
                 the point (0, {}) (small circle) with kappa = kappa' = 0 there, marched both \
                 ways by lath::plane::march, {} each way.",
                p.force, p.height, p.half_length
            ),
            format!(
                "Directions at the point: {} values from {:.2} to {:.2} rad (all in compression, \
                 F . T < 0).",
                p.count, -p.spread, p.spread
            ),
        ]
    }
}

impl Fig5 {
    /// The figure.
    pub fn figure(&self) -> Figure {
        let mut p = view("compression");
        self.star.draw(&mut p, Color::BLACK, 301, &[]);
        p.lines
            .push(line(self.circle.clone(), Color::RED, 1.0, false, None));
        p.legend = true;
        figure(
            "Fig. 5. Deformed Euler spirals with the same compressive force along one line of \
             action",
            self.caption(),
            vec![p],
            1,
            (900, 600),
        )
    }
}
