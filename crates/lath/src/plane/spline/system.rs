//! The span system: residuals of the pin conditions and their Jacobian.
//!
//! Unknowns, span by span: `(lambda^(0..d-1)(start), fx, fy, L)` (scaled, `beta = 1`), then the
//! common `H` when the length is given. Rows: the start conditions of an open curve, then for
//! each span its end position (2), `H = h` (1) and the conditions of the pin at its end (`d`
//! between two spans, `n + 1` at an open end); with a given length, `sum L = length` last.

use super::problem::PinKind;
use super::span::{hamiltonian, sin_cos, Dims, SpanParams};
use crate::numerics::linear::Matrix;
use std::f64::consts::PI;

/// One scalar condition at a pin between the end values `left` of one span and the start
/// values `right` of the next.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Cond {
    /// `right_k - left_k = 0`.
    Cont(usize),
    /// `left_k = v`.
    Left(usize, f64),
    /// `right_k = v`.
    Right(usize, f64),
}

/// The conditions at a pin between two spans (`d` of them).
pub(crate) fn interior(kind: &PinKind, n: usize) -> Vec<Cond> {
    let top = 2 * n + 1;
    let mut out = Vec::new();
    if kind.corner {
        for k in n + 1..=top {
            out.push(Cond::Left(k, 0.0));
            out.push(Cond::Right(k, 0.0));
        }
        return out;
    }
    // a prescribed tangent releases the moment (lambda^(2n+1)), a prescribed curvature its
    // conjugate lambda^(2n)
    let mut skip = Vec::new();
    if let Some(a) = kind.angle {
        out.push(Cond::Left(0, a));
        out.push(Cond::Right(0, a));
        skip.extend([0, top]);
    }
    if let Some(c) = kind.curvature {
        out.push(Cond::Left(1, c));
        out.push(Cond::Right(1, c));
        skip.extend([1, 2 * n]);
    }
    for k in 0..=top {
        if !skip.contains(&k) {
            out.push(Cond::Cont(k));
        }
    }
    out
}

/// The `n + 1` conditions at an open end, as `Left` (`right == false`) or `Right`.
pub(crate) fn open_end(kind: &PinKind, n: usize, right: bool) -> Vec<Cond> {
    let top = 2 * n + 1;
    let mk = |k, v| {
        if right {
            Cond::Right(k, v)
        } else {
            Cond::Left(k, v)
        }
    };
    (n + 1..=top)
        .map(|k| {
            if k == top {
                if let Some(a) = kind.angle {
                    return mk(0, a);
                }
            }
            if k == 2 * n && n >= 1 {
                if let Some(c) = kind.curvature {
                    return mk(1, c);
                }
            }
            mk(k, 0.0)
        })
        .collect()
}

/// The assembled problem in scaled form.
#[derive(Clone, Debug)]
pub(crate) struct System {
    pub dims: Dims,
    /// Pins, scaled.
    pub pins: Vec<[f64; 2]>,
    pub closed: bool,
    /// Conditions per pin (open curve: pin 0 only `Right`, the last only `Left`).
    pub conds: Vec<Vec<Cond>>,
    /// Turns of the tangent around a closed curve.
    pub winding: f64,
    /// `H` on every span (scaled tension), or `None` when the length is given (then `H` is an
    /// unknown and `sum L = length`).
    pub h: Option<f64>,
    /// The scaled total length, when given.
    pub length: Option<f64>,
    /// Spans between two free sides (open ends or corners) without tension: their `H = 0` holds
    /// along the whole family of zero-energy arcs through their two pins, so `kappa(start) = 0`
    /// (the straight line, the limit of vanishing tension) replaces it.
    pub straight: Vec<bool>,
}

impl System {
    pub fn spans(&self) -> usize {
        super::problem::span_count(self.pins.len(), self.closed)
    }
    pub fn unknowns(&self) -> usize {
        self.spans() * self.dims.params() + usize::from(self.length.is_some())
    }
    pub fn span(&self, z: &[f64], j: usize) -> SpanParams {
        let p = self.dims.params();
        let d = self.dims.d;
        let o = j * p;
        let mut lam = [0.0; 2 * crate::MAX_ORDER + 2];
        lam[..d].copy_from_slice(&z[o..o + d]);
        SpanParams {
            lam,
            f: [z[o + d], z[o + d + 1]],
            l: z[o + d + 2],
        }
    }

    /// Residuals into `r`, and with `jac` the Jacobian, from the spans' end values `ends`
    /// (with their sensitivities to the span parameters, in the layout of
    /// [`super::span::linearise`], when `jac` is asked for).
    pub fn eval<E: AsRef<[f64]>>(
        &self,
        z: &[f64],
        ends: &[E],
        jac: Option<&mut Matrix>,
        r: &mut Vec<f64>,
    ) {
        match jac {
            Some(jm) => self.eval_into::<true, E>(z, ends, jm, r),
            None => self.eval_into::<false, E>(z, ends, &mut Matrix::default(), r),
        }
    }

    /// [`System::eval`], writing the Jacobian to `jm` when `JAC` (else `jm` is not touched):
    /// the residual-only evaluations of the line search compile without the Jacobian's code.
    #[allow(clippy::needless_range_loop)]
    fn eval_into<const JAC: bool, E: AsRef<[f64]>>(
        &self,
        z: &[f64],
        ends: &[E],
        jm: &mut Matrix,
        r: &mut Vec<f64>,
    ) {
        let dims = self.dims;
        let p = dims.params();
        let m = self.spans();
        let nu = self.unknowns();
        let np = self.pins.len();
        if JAC {
            jm.reset(nu);
        }
        r.clear();
        if !self.closed {
            for &c in &self.conds[0] {
                self.put::<JAC>(z, ends[0].as_ref(), jm, r, c, 0, 0, 0.0);
            }
        }
        // sin and cos of the spans' start angles, four spans at a time
        let (mut sn4, mut cs4) = ([0.0; 4], [0.0; 4]);
        let ns = dims.state();
        for j in 0..m {
            if j % 4 == 0 {
                let lanes = (m - j).min(4);
                let angles: [f64; 4] = std::array::from_fn(|q| z[(j + q.min(lanes - 1)) * p]);
                sin_cos(&angles, &mut sn4, &mut cs4);
            }
            let start = (sn4[j % 4], cs4[j % 4]);
            let pin = self.pins[(j + 1) % np];
            let end = ends[j].as_ref();
            // the end position
            for c in 0..2 {
                if JAC {
                    for (q, v) in jm.segment(r.len(), j * p, p).iter_mut().enumerate() {
                        *v = end[ns * (q + 1) + c];
                    }
                }
                r.push(end[c] - pin[c]);
            }
            // H (or the straight span's kappa(start) = 0)
            if self.straight[j] {
                if JAC {
                    jm[(r.len(), j * p + 1)] = 1.0;
                }
                r.push(z[j * p + 1]);
            } else {
                let (hv, g) = hamiltonian(dims, &self.span(z, j), start);
                let target = match self.h {
                    Some(h) => h,
                    None => z[nu - 1],
                };
                if JAC {
                    jm.segment(r.len(), j * p, dims.d + 2)
                        .copy_from_slice(&g[..dims.d + 2]);
                    if self.h.is_none() {
                        jm[(r.len(), nu - 1)] = -1.0;
                    }
                }
                r.push(hv - target);
            }
            let i = (j + 1) % np;
            let (b, shift) = if self.closed || i + 1 < np {
                let shift = if self.closed && i == 0 {
                    2.0 * PI * self.winding
                } else {
                    0.0
                };
                ((j + 1) % m, shift)
            } else {
                (j, 0.0)
            };
            for &c in &self.conds[i] {
                self.put::<JAC>(z, end, jm, r, c, j, b, shift);
            }
        }
        if let Some(l) = self.length {
            if JAC {
                for j in 0..m {
                    jm[(r.len(), j * p + dims.d + 2)] = 1.0;
                }
            }
            r.push((0..m).map(|j| z[j * p + dims.d + 2]).sum::<f64>() - l);
        }
        debug_assert_eq!(r.len(), nu);
    }

    /// The row of condition `c` at a pin between the end values `end` of span `a` and the
    /// start values of span `b` (`shift`: what the angle gains around a closed curve), with
    /// its Jacobian row when `JAC`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn put<const JAC: bool>(
        &self,
        z: &[f64],
        end: &[f64],
        jm: &mut Matrix,
        r: &mut Vec<f64>,
        c: Cond,
        a: usize,
        b: usize,
        shift: f64,
    ) {
        let (d, p, ns) = (self.dims.d, self.dims.params(), self.dims.state());
        let row = r.len();
        match c {
            Cond::Cont(k) => {
                let off = if k == 0 { shift } else { 0.0 };
                r.push(z[b * p + k] - (end[2 + k] - off));
                if JAC {
                    for (q, v) in jm.segment(row, a * p, p).iter_mut().enumerate() {
                        *v -= end[ns * (q + 1) + 2 + k];
                    }
                    jm[(row, b * p + k)] += 1.0;
                }
            }
            Cond::Left(k, _) if k == 2 && self.straight[a] => {
                // with the line fixed, kappa'(L) = 0 repeats kappa''(L) = 0: the axial
                // force F.T = 0 (the H of the free-length line) instead
                let o = a * p;
                let (sn, cs) = z[o].sin_cos();
                r.push(z[o + d] * cs + z[o + d + 1] * sn);
                if JAC {
                    jm[(row, o)] += -z[o + d] * sn + z[o + d + 1] * cs;
                    jm[(row, o + d)] += cs;
                    jm[(row, o + d + 1)] += sn;
                }
            }
            Cond::Left(k, v) => {
                let off = if k == 0 { shift } else { 0.0 };
                r.push(end[2 + k] - off - v);
                if JAC {
                    for (q, v) in jm.segment(row, a * p, p).iter_mut().enumerate() {
                        *v += end[ns * (q + 1) + 2 + k];
                    }
                }
            }
            Cond::Right(k, v) => {
                r.push(z[b * p + k] - v);
                if JAC {
                    jm[(row, b * p + k)] += 1.0;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plane::spline::problem::PinKind;
    use crate::plane::spline::shoot::march;

    #[test]
    fn jacobian_matches_finite_differences() {
        let free = PinKind {
            corner: false,
            angle: None,
            curvature: None,
        };
        let corner = PinKind {
            corner: true,
            ..free
        };
        let n = 1;
        let dims = Dims::new(n);
        for (closed, length) in [(false, None), (false, Some(4.0)), (true, None)] {
            let pins = vec![[0.0, 0.0], [1.0, 0.4], [2.0, 0.3], [2.5, -0.6]];
            let np = pins.len();
            let conds: Vec<Vec<Cond>> = (0..np)
                .map(|i| {
                    if !closed && i == 0 {
                        open_end(&free, n, true)
                    } else if !closed && i + 1 == np {
                        open_end(&free, n, false)
                    } else if i == 2 {
                        interior(&corner, n)
                    } else {
                        interior(&free, n)
                    }
                })
                .collect();
            let sys = System {
                dims,
                pins,
                closed,
                conds,
                winding: 1.0,
                h: if length.is_some() { None } else { Some(0.3) },
                length,
                straight: vec![false; np],
            };
            let nu = sys.unknowns();
            let z: Vec<f64> = (0..nu)
                .map(|i| {
                    if i % 7 == 6 {
                        1.1 + 0.1 * (i as f64).sin()
                    } else {
                        0.3 * (1.7 * i as f64).cos()
                    }
                })
                .collect();
            let ends = |z: &[f64], sens: bool| -> Vec<[f64; crate::plane::spline::span::MAX_AUG]> {
                (0..sys.spans())
                    .map(|j| march(dims, &sys.span(z, j), sys.pins[j], 6, sens))
                    .collect()
            };
            let mut jac = Matrix::default();
            let res = |z: &[f64], jac: Option<&mut Matrix>| {
                let mut r = Vec::new();
                sys.eval(z, &ends(z, jac.is_some()), jac, &mut r);
                r
            };
            let r = res(&z, Some(&mut jac));
            assert_eq!(r.len(), nu);
            for c in 0..nu {
                let h = 1e-6;
                let mut zp = z.clone();
                zp[c] += h;
                let mut zm = z.clone();
                zm[c] -= h;
                let (rp, rm) = (res(&zp, None), res(&zm, None));
                for row in 0..nu {
                    let fd = (rp[row] - rm[row]) / (2.0 * h);
                    let an = jac[(row, c)];
                    assert!(
                        (fd - an).abs() < 1e-6 * (1.0 + an.abs()),
                        "closed {closed} length {length:?}: ({row}, {c}) fd {fd} vs {an}"
                    );
                }
            }
        }
    }
}
