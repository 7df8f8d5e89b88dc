//! The solved spline as a piecewise curve: each span's collocation polynomial, evaluated
//! exactly (the Chebyshev series of its integrals, [`mod@super::span`]).

use super::span::{Dims, SpanParams};
use crate::numerics::cheb;
use crate::numerics::colloc::SpanGrid;
use crate::{Energy, PlaneCurve, PlaneState, N_DERIV};

/// Powers `0..=d` of a length (`d <= 2 MAX_ORDER + 2`).
type Powers = [f64; 2 * crate::MAX_ORDER + 3];

/// `x.powi(i)` for `i <= d`, computed once for all the evaluations that take them.
fn powers(x: f64, d: usize) -> Powers {
    let mut p = [0.0; 2 * crate::MAX_ORDER + 3];
    for (i, v) in p.iter_mut().enumerate().take(d + 1) {
        *v = x.powi(i as i32);
    }
    p
}

/// One span in dimensional form: start `s`, its parameters and start point (scaled), and where
/// its Chebyshev series (in `t = 2 sigma - 1`) start in the curve's `series`: those of `J^j w`
/// (`j = 1..=d`, lengths `N + j`) and of `integral_0^sigma (cos, sin) lambda` (lengths `N + 1`),
/// one after the other.
#[derive(Clone, Debug)]
pub(crate) struct Piece {
    pub s0: f64,
    pub params: SpanParams,
    /// The scaled start point (the pin).
    pub r0: [f64; 2],
    /// Collocation points `N`.
    n: usize,
    /// The first of its series in the curve's.
    at: usize,
    /// `L^i`.
    l_pow: Powers,
}

/// The length of a piece's series for `N` points and `d` angle derivatives: `d` series of
/// lengths `N + 1 ..= N + d`, then two of length `N + 1`.
fn series_len(n: usize, d: usize) -> usize {
    d * n + d * (d + 1) / 2 + 2 * (n + 1)
}

impl Piece {
    /// The piece of a span from its parameters, collocation values `w` and the tangent
    /// `(cos, sin) lambda` at the grid's points, its series appended to `all`; `coeffs` is
    /// scratch of `3 N` values.
    #[allow(clippy::too_many_arguments)]
    fn new(
        dims: Dims,
        grid: &SpanGrid,
        params: SpanParams,
        w: &[f64],
        cs: &[f64],
        sn: &[f64],
        r0: [f64; 2],
        s0: f64,
        coeffs: &mut [f64],
        all: &mut Vec<f64>,
    ) -> Piece {
        let n = grid.n;
        let d = dims.d;
        let start = all.len();
        all.resize(start + series_len(n, d), 0.0);
        let series = &mut all[start..];
        let (cw, rest) = coeffs[..3 * n].split_at_mut(n);
        let (cc, csn) = rest.split_at_mut(n);
        grid.coeffs([w, cs, sn], [cw, cc, csn]);
        let mut at = 0;
        for j in 1..=d {
            let (done, rest) = series.split_at_mut(at);
            let from = if j == 1 {
                &cw[..]
            } else {
                &done[at - (n + j - 1)..]
            };
            cheb::integrate_into(from, 0.5, &mut rest[..n + j]);
            at += n + j;
        }
        for c in [&cc[..], &csn[..]] {
            cheb::integrate_into(c, 0.5, &mut series[at..at + n + 1]);
            at += n + 1;
        }
        Piece {
            s0,
            params,
            r0,
            n,
            at: start,
            l_pow: powers(params.l, d),
        }
    }

    /// The series of `J^j w` (`1 <= j <= d`), from the curve's `all`.
    fn int<'a>(&self, all: &'a [f64], j: usize) -> &'a [f64] {
        let at = self.at + (j - 1) * self.n + (j - 1) * j / 2;
        &all[at..at + self.n + j]
    }

    /// The series of `integral_0^sigma cos lambda` (`c = 0`) or `sin lambda` (`c = 1`), from
    /// the curve's `all`, for `d` angle derivatives.
    fn pos<'a>(&self, all: &'a [f64], d: usize, c: usize) -> &'a [f64] {
        let len = self.n + 1;
        let at = self.at + series_len(self.n, d) - (2 - c) * len;
        &all[at..at + len]
    }

    /// `lambda^(k)(sigma)` for `k < d` (scaled).
    fn lam(&self, all: &[f64], dims: Dims, k: usize, sigma: f64) -> f64 {
        let d = dims.d;
        self.params.taylor(d, k, sigma).0
            + self.l_pow[d - k] * cheb::eval(self.int(all, d - k), 2.0 * sigma - 1.0)
    }

    /// `lambda^(k)(sigma)` for all `k < d` (scaled).
    fn derivs(&self, all: &[f64], dims: Dims, sigma: f64) -> [f64; 2 * crate::MAX_ORDER + 2] {
        let mut out = [0.0; 2 * crate::MAX_ORDER + 2];
        for (k, v) in out.iter_mut().enumerate().take(dims.d) {
            *v = self.lam(all, dims, k, sigma);
        }
        out
    }

    /// The scaled position at `sigma`.
    fn point(&self, all: &[f64], d: usize, sigma: f64) -> [f64; 2] {
        let t = 2.0 * sigma - 1.0;
        let l = self.params.l;
        [
            self.r0[0] + l * cheb::eval(self.pos(all, d, 0), t),
            self.r0[1] + l * cheb::eval(self.pos(all, d, 1), t),
        ]
    }

    /// `integral (lambda^(n+1))^2 ds / 2` over the span (scaled), exact for the polynomial:
    /// `lambda^(n+1)` as one Chebyshev series (its Taylor part converted) squared and
    /// integrated ([`cheb::square_integral`]).
    fn energy(&self, all: &[f64], dims: Dims) -> f64 {
        let (d, k) = (dims.d, dims.n + 1);
        let l = self.params.l;
        let scale = self.l_pow[d - k];
        let int = self.int(all, d - k);
        let mut stack = [0.0; 96];
        let mut heap = Vec::new();
        let series: &mut [f64] = if int.len() <= stack.len() {
            &mut stack[..int.len()]
        } else {
            heap.resize(int.len(), 0.0);
            &mut heap[..]
        };
        for (a, v) in series.iter_mut().zip(int) {
            *a = scale * v;
        }
        // the Taylor part: d - k <= 2 MAX_ORDER + 1 monomials
        let mut monomials = [0.0; 2 * crate::MAX_ORDER + 2];
        let monomials = &mut monomials[..d - k];
        for (m, c) in monomials.iter_mut().enumerate() {
            *c = self.params.lam[k + m] * self.l_pow[m] * super::span::inv_fact(m);
        }
        let mut taylor = [0.0; 2 * crate::MAX_ORDER + 2];
        let taylor = &mut taylor[..monomials.len().max(1)];
        cheb::from_monomials_in_sigma_into(monomials, taylor);
        for (a, b) in series.iter_mut().zip(taylor.iter()) {
            *a += b;
        }
        // integral over sigma in [0, 1] is half the one over t
        0.25 * cheb::square_integral(series) * l
    }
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
    /// The series of all pieces (each piece's from its `at`).
    series: Vec<f64>,
    /// Length scale and origin of the scaled problem; stiffness.
    pub(crate) scale: f64,
    /// `scale^i`.
    scale_pow: Powers,
    pub(crate) origin: [f64; 2],
    pub(crate) stiffness: f64,
    pub(crate) energy: Energy,
    pub(crate) length: f64,
}

impl SplineCurve {
    /// The curve of the spans `spans` with collocation values `w` (span `j` at
    /// `w[j * N..(j + 1) * N]`) and tangents `(cos, sin) lambda` at the grid's points, starting
    /// at the scaled pins `starts`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        dims: Dims,
        grid: &SpanGrid,
        spans: &[SpanParams],
        w: &[f64],
        tangents: &[(&[f64], &[f64])],
        starts: &[[f64; 2]],
        scale: f64,
        origin: [f64; 2],
        stiffness: f64,
        energy: Energy,
    ) -> SplineCurve {
        let n = grid.n;
        let mut s0 = 0.0;
        let mut coeffs = vec![0.0; 3 * n];
        let mut series = Vec::with_capacity(spans.len() * series_len(n, dims.d));
        let pieces = spans
            .iter()
            .zip(starts)
            .zip(tangents)
            .enumerate()
            .map(|(j, ((p, r0), (cs, sn)))| {
                let w = &w[j * n..(j + 1) * n];
                let piece =
                    Piece::new(dims, grid, *p, w, cs, sn, *r0, s0, &mut coeffs, &mut series);
                s0 += p.l * scale;
                piece
            })
            .collect();
        SplineCurve {
            dims,
            pieces,
            series,
            scale,
            scale_pow: powers(scale, dims.d),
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

    /// The strain energy `integral (lambda^(n+1))^2 ds / 2` of each piece (scaled), summed
    /// in order.
    pub(crate) fn scaled_energy(&self) -> f64 {
        self.pieces
            .iter()
            .map(|piece| piece.energy(&self.series, self.dims))
            .sum()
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
        let y = piece.derivs(&self.series, self.dims, sigma);
        let d = self.dims.d;
        let mut der = [0.0; 2 * crate::MAX_ORDER + 2];
        for (q, v) in der.iter_mut().enumerate().take(d) {
            *v = y[q] / self.scale_pow[q];
        }
        let mut curvature = [0.0; N_DERIV];
        let top = (d - 1).min(N_DERIV);
        curvature[..top].copy_from_slice(&der[1..top + 1]);
        // lambda^(2n+2) from the equilibrium (the first derivative that jumps at a pin)
        if d - 1 < N_DERIV {
            let (sn, cs) = y[0].sin_cos();
            curvature[d - 1] = piece.params.g(self.dims, sn, cs).0 / self.scale_pow[d];
        }
        let p = piece.point(&self.series, d, sigma);
        PlaneState {
            s,
            point: [
                self.origin[0] + self.scale * p[0],
                self.origin[1] + self.scale * p[1],
            ],
            angle: der[0],
            curvature,
            moment: self.stiffness * self.energy.moment(&der[..d]),
        }
    }
}
