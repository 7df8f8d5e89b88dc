//! The solved spatial spline as a piecewise curve.

use super::span::{advance, axial_moment, nodes, top_rate, Dims, SpanParams, KS, MAX_NS};
use crate::energy::sign;
use crate::space::{DVec3, SpaceCurve, SpaceState};
use crate::N_DERIV;

/// One span: start `s`, its parameters (scaled) and the marched states.
#[derive(Clone, Debug)]
pub(crate) struct Piece {
    pub s0: f64,
    pub params: SpanParams,
    pub states: Vec<[f64; MAX_NS]>,
}

/// A spatial spline through pins, piecewise over its spans, parametrised by arc length.
///
/// [`SpaceCurve::eval`] at a pin gives the state of the span that starts there (right-sided),
/// except at the end of an open curve (left-sided). The natural frame is continuous at smooth
/// pins; it turns by the holonomy angle around a closed curve and may jump at corners.
#[derive(Clone, Debug)]
pub struct SpaceSplineCurve {
    pub(crate) dims: Dims,
    pub(crate) pieces: Vec<Piece>,
    pub(crate) scale: f64,
    pub(crate) origin: DVec3,
    pub(crate) stiffness: f64,
    pub(crate) length: f64,
}

impl SpaceSplineCurve {
    pub(crate) fn new(
        dims: Dims,
        spans: &[SpanParams],
        starts: &[DVec3],
        steps: usize,
        scale: f64,
        origin: DVec3,
        stiffness: f64,
    ) -> SpaceSplineCurve {
        let mut s0 = 0.0;
        let pieces = spans
            .iter()
            .zip(starts)
            .map(|(p, r0)| {
                let piece = Piece {
                    s0,
                    params: *p,
                    states: nodes(dims, p, *r0, steps),
                };
                s0 += p.l * scale;
                piece
            })
            .collect();
        SpaceSplineCurve {
            dims,
            pieces,
            scale,
            origin,
            stiffness,
            length: s0,
        }
    }

    /// The arc length where each span starts (the pins' `s`, without the end of an open curve).
    pub fn span_starts(&self) -> Vec<f64> {
        self.pieces.iter().map(|p| p.s0).collect()
    }

    /// The state at `sigma in [0, 1]` of span `j` (scaled).
    pub(crate) fn scaled_state(&self, j: usize, sigma: f64) -> [f64; MAX_NS] {
        let piece = &self.pieces[j];
        let k = piece.states.len() - 1;
        let i = ((sigma * k as f64).floor() as usize).min(k);
        advance(
            self.dims,
            &piece.params,
            &piece.states[i],
            sigma - i as f64 / k as f64,
        )
    }

    fn state(&self, j: usize, sigma: f64, s: f64) -> SpaceState {
        let y = self.scaled_state(j, sigma);
        let n = self.dims.n;
        let ell = self.scale;
        let v = |i: usize| DVec3::new(y[i], y[i + 1], y[i + 2]);
        let t = v(3).normalize();
        let m1 = (v(6) - t * v(6).dot(t)).normalize();
        let m2 = t.cross(m1);
        let mut natural = [[0.0; 2]; N_DERIV];
        for (q, nat) in natural
            .iter_mut()
            .enumerate()
            .take(self.dims.nk().min(N_DERIV))
        {
            let sc = ell.powi(q as i32 + 1);
            *nat = [y[KS + 2 * q] / sc, y[KS + 2 * q + 1] / sc];
        }
        let f = self.pieces[j].params.f;
        if self.dims.nk() < N_DERIV {
            let g = top_rate(n, &y, &[f.x, f.y, f.z]);
            let sc = ell.powi(2 * n as i32 + 2);
            natural[2 * n + 1] = [g[0] / sc, g[1] / sc];
        }
        let sn = sign(n);
        let top = [y[KS + 4 * n], y[KS + 4 * n + 1]];
        let m = t * axial_moment(n, &y) - m1 * (sn * top[1]) + m2 * (sn * top[0]);
        SpaceState {
            s,
            point: self.origin + v(0) * ell,
            tangent: t,
            frame: [m1, m2],
            natural,
            moment: m * (self.stiffness / ell.powi(2 * n as i32 + 1)),
        }
    }

    /// The state just before the end of span `j` (left-sided at its end pin).
    pub fn end_of_span(&self, j: usize) -> SpaceState {
        let p = &self.pieces[j];
        self.state(j, 1.0, p.s0 + p.params.l * self.scale)
    }
}

impl SpaceCurve for SpaceSplineCurve {
    fn length(&self) -> f64 {
        self.length
    }

    fn eval(&self, s: f64) -> SpaceState {
        let s = s.clamp(0.0, self.length);
        let j = self.pieces.partition_point(|p| p.s0 <= s).saturating_sub(1);
        let piece = &self.pieces[j];
        let l = piece.params.l * self.scale;
        let sigma = ((s - piece.s0) / l).clamp(0.0, 1.0);
        self.state(j, sigma, s)
    }
}
