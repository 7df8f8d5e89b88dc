//! The solved spline as a piecewise curve.

use super::span::{advance, nodes, Dims, SpanParams, MAX_AUG};
use crate::{Energy, PlaneCurve, PlaneState, N_DERIV};

/// One span in dimensional form: start `s`, its parameters (scaled) and the marched states.
#[derive(Clone, Debug)]
pub(crate) struct Piece {
    pub s0: f64,
    pub params: SpanParams,
    pub states: Vec<[f64; MAX_AUG]>,
}

/// A spline through pins, piecewise over its spans, parametrised by arc length.
///
/// [`PlaneCurve::eval`] at a pin gives the state of the span that starts there (right-sided),
/// except at the end of an open curve (left-sided); so at a corner or a pin with a prescribed
/// tangent the angle and curvature derivatives are those just after the pin.
#[derive(Clone, Debug)]
pub struct SplineCurve {
    pub(crate) dims: Dims,
    pub(crate) pieces: Vec<Piece>,
    /// Length scale and origin of the scaled problem; stiffness.
    pub(crate) scale: f64,
    pub(crate) origin: [f64; 2],
    pub(crate) stiffness: f64,
    pub(crate) energy: Energy,
    pub(crate) length: f64,
}

impl SplineCurve {
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        dims: Dims,
        spans: Vec<SpanParams>,
        starts: &[[f64; 2]],
        steps: usize,
        scale: f64,
        origin: [f64; 2],
        stiffness: f64,
        energy: Energy,
    ) -> SplineCurve {
        let mut s0 = 0.0;
        let pieces = spans
            .into_iter()
            .zip(starts)
            .map(|(p, r0)| {
                let piece = Piece {
                    s0,
                    params: p,
                    states: nodes(dims, &p, *r0, steps),
                };
                s0 += p.l * scale;
                piece
            })
            .collect();
        SplineCurve {
            dims,
            pieces,
            scale,
            origin,
            stiffness,
            energy,
            length: s0,
        }
    }

    /// The arc length where each span starts (the pins' `s`, without the end of an open curve).
    pub fn span_starts(&self) -> Vec<f64> {
        self.pieces.iter().map(|p| p.s0).collect()
    }
}

impl PlaneCurve for SplineCurve {
    fn length(&self) -> f64 {
        self.length
    }

    fn eval(&self, s: f64) -> PlaneState {
        let s = s.clamp(0.0, self.length);
        let j = self.pieces.partition_point(|p| p.s0 <= s).saturating_sub(1);
        let piece = &self.pieces[j];
        let l = piece.params.l * self.scale;
        let sigma = ((s - piece.s0) / l).clamp(0.0, 1.0);
        let k = piece.states.len() - 1;
        let i = ((sigma * k as f64).floor() as usize).min(k);
        let y = advance(
            self.dims,
            &piece.params,
            &piece.states[i],
            sigma - i as f64 / k as f64,
        );
        let d = self.dims.d;
        let mut der = [0.0; 2 * crate::MAX_ORDER + 2];
        for (q, v) in der.iter_mut().enumerate().take(d) {
            *v = y[2 + q] / self.scale.powi(q as i32);
        }
        let mut curvature = [0.0; N_DERIV];
        let top = (d - 1).min(N_DERIV);
        curvature[..top].copy_from_slice(&der[1..top + 1]);
        // lambda^(2n+2) from the equilibrium (the first derivative that jumps at a pin)
        if d - 1 < N_DERIV {
            let (sn, cs) = y[2].sin_cos();
            let f = piece.params.f;
            curvature[d - 1] = crate::energy::sign(self.dims.n) * (f[0] * sn - f[1] * cs)
                / self.scale.powi(d as i32);
        }
        PlaneState {
            s,
            point: [
                self.origin[0] + self.scale * y[0],
                self.origin[1] + self.scale * y[1],
            ],
            angle: der[0],
            curvature,
            moment: self.stiffness * self.energy.moment(&der[..d]),
        }
    }
}
