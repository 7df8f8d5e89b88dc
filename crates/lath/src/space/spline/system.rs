//! The span system: residuals of the pin conditions and their Jacobian.
//!
//! Unknowns, span by span: `(omega, k^(0..2n)(start), F, L)` ([`super::span`], scaled,
//! `beta = 1`), then the holonomy angle `phi` of a closed curve whose pin 0 is smooth, then the
//! common `H` when the length is given. Rows: for an open curve the conditions at pin 0 (its
//! natural or prescribed end conditions and the gauge `omega_0 . T_0 = 0`; a closed curve with
//! smooth pin 0 has the gauge alone), then for each span its end position (3), `H = h` (1) and
//! the conditions of the pin at its end; with a given length, `sum L = length` last.
//!
//! Conditions at a pin between the end of span `a` and the start of span `b` (the end frame
//! and curvature of `a` turned about `T` by `phi` at pin 0 of a closed curve):
//! - smooth: the frame continuous (3: `(T_a x T_b + M1_a x M1_b + M2_a x M2_b) / 2 = 0`) and
//!   `k^(j)`, `j <= 2n`, continuous (`4n + 2`); a prescribed tangent `t` replaces the frame
//!   and `k^(2n)` (the moment) by `T_a = t`, `T_b = t` and the twist `(M1_a x M1_b).t = 0`;
//!   a prescribed curvature vector `c` replaces `k^(0)` and `k^(2n-1)` by `K_a = K_b = c`;
//! - a corner: two free ends (`k^(n..2n) = 0` on both sides) and the gauge of `b`'s frame;
//! - open end: `k^(j) = 0`, `j = n..2n` (DES: `k' = k'' = 0`, docs/mathematics.md §5), a prescribed
//!   tangent in place of `k^(2n) = 0`, a prescribed curvature vector in place of `k^(2n-1) = 0`.

use super::problem::PinKind;
use super::span::{march, march_sens, start, Dims, SpanParams, KS, MAX_NS, MAX_P};
use crate::numerics::dual::{constant, cross, dot, Dual, Scalar, V3};
use crate::numerics::linear::Matrix;
use crate::space::DVec3;

/// Local variables of one condition: two spans, `phi`, `H`.
const CG: usize = 2 * MAX_P + 2;
type L = Dual<CG>;

/// The assembled problem in scaled form.
#[derive(Clone, Debug)]
pub(crate) struct System {
    pub dims: Dims,
    /// Pins, scaled.
    pub pins: Vec<DVec3>,
    pub closed: bool,
    /// What holds each pin (curvatures scaled).
    pub kinds: Vec<PinKind>,
    /// `H` on every span (scaled tension), or `None` when the length is given.
    pub h: Option<f64>,
    /// The scaled total length, when given.
    pub length: Option<f64>,
    /// Integration steps per span.
    pub steps: usize,
}

/// The unknowns with the spans' reference frames.
#[derive(Clone, Debug)]
pub(crate) struct Iterate {
    pub z: Vec<f64>,
    pub frames: Vec<[DVec3; 3]>,
}

fn sub3(a: &V3<L>, b: &V3<L>) -> V3<L> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Two unit vectors perpendicular to `t`.
pub(crate) fn perp(t: DVec3) -> [DVec3; 2] {
    let e1 = t.any_orthonormal_vector();
    [e1, t.cross(e1)]
}

/// One side of a pin: frame and curvature derivatives as local duals.
struct Side {
    t: V3<L>,
    m1: V3<L>,
    m2: V3<L>,
    k: Vec<[L; 2]>,
}

impl Side {
    fn from(y: &[L; MAX_NS], nk: usize) -> Side {
        let g = |i: usize| [y[i], y[i + 1], y[i + 2]];
        Side {
            t: g(3),
            m1: g(6),
            m2: g(9),
            k: (0..nk)
                .map(|j| [y[KS + 2 * j], y[KS + 2 * j + 1]])
                .collect(),
        }
    }
    /// The frame turned about `T` by the angle with cosine `c` and sine `s`.
    fn turned(self, c: L, s: L) -> Side {
        let mut m1 = self.m1;
        let mut m2 = self.m2;
        for i in 0..3 {
            m1[i] = c * self.m1[i] + s * self.m2[i];
            m2[i] = c * self.m2[i] - s * self.m1[i];
        }
        let k = self
            .k
            .iter()
            .map(|k| [c * k[0] + s * k[1], c * k[1] - s * k[0]])
            .collect();
        Side { m1, m2, k, ..self }
    }
    fn curvature_rows(&self, cv: DVec3, out: &mut Vec<L>) {
        let c = constant::<L>(cv);
        out.push(self.k[0][0] - dot(&c, &self.m1));
        out.push(self.k[0][1] - dot(&c, &self.m2));
    }
    fn tangent_rows(&self, t: DVec3, out: &mut Vec<L>) {
        let d = sub3(&self.t, &constant::<L>(t));
        for e in perp(t) {
            out.push(dot(&d, &constant::<L>(e)));
        }
    }
    /// Free or prescribed end conditions (`n + 1` pairs).
    fn end_rows(&self, kind: &PinKind, n: usize, out: &mut Vec<L>) {
        for j in n..=2 * n {
            match (kind.tangent, kind.curvature) {
                (Some(t), _) if j == 2 * n => self.tangent_rows(t, out),
                (_, Some(c)) if n >= 1 && j == 2 * n - 1 => self.curvature_rows(c, out),
                _ => out.extend(self.k[j]),
            }
        }
    }
}

impl System {
    pub fn spans(&self) -> usize {
        crate::plane::spline::problem::span_count(self.pins.len(), self.closed)
    }
    /// Whether the holonomy angle is an unknown.
    pub fn holonomy(&self) -> bool {
        self.closed && !self.kinds[0].corner
    }
    pub fn unknowns(&self) -> usize {
        self.spans() * self.dims.params()
            + usize::from(self.holonomy())
            + usize::from(self.length.is_some())
    }
    pub fn span(&self, it: &Iterate, j: usize) -> SpanParams {
        let dims = self.dims;
        let o = j * dims.params();
        let z = &it.z;
        let mut k = [[0.0; 2]; 2 * crate::MAX_ORDER + 1];
        for (i, kj) in k.iter_mut().enumerate().take(dims.nk()) {
            *kj = [z[o + dims.pk(i, 0)], z[o + dims.pk(i, 1)]];
        }
        let pf = o + dims.pf();
        SpanParams {
            frame: it.frames[j],
            omega: DVec3::new(z[o], z[o + 1], z[o + 2]),
            k,
            f: DVec3::new(z[pf], z[pf + 1], z[pf + 2]),
            l: z[o + dims.pl()],
        }
    }
    /// The holonomy angle (0 without one).
    pub fn phi(&self, it: &Iterate) -> f64 {
        if self.holonomy() {
            it.z[self.spans() * self.dims.params()]
        } else {
            0.0
        }
    }

    /// Folds every span's rotation into its reference frame.
    pub fn fold(&self, it: &mut Iterate) {
        let p = self.dims.params();
        for j in 0..self.spans() {
            let sp = self.span(it, j).folded();
            it.frames[j] = sp.frame;
            it.z[j * p..j * p + 3].fill(0.0);
        }
    }

    /// Residuals, and with `jac` the Jacobian (exact where every `omega = 0`).
    #[allow(clippy::needless_range_loop)]
    pub fn eval(&self, it: &Iterate, mut jac: Option<&mut Matrix>) -> Vec<f64> {
        let dims = self.dims;
        let (n, p, nk) = (dims.n, dims.params(), dims.nk());
        let m = self.spans();
        let np = self.pins.len();
        let nu = self.unknowns();
        let phi_col = self.holonomy().then_some(m * p);
        let h_col = self.length.map(|_| nu - 1);
        if let Some(j) = jac.as_deref_mut() {
            j.reset(nu);
        }
        let spans: Vec<SpanParams> = (0..m).map(|j| self.span(it, j)).collect();
        // end states as local duals in slots 0..p
        let ends: Vec<[L; MAX_NS]> = spans
            .iter()
            .enumerate()
            .map(|(j, sp)| {
                let mut y = [L::c(0.0); MAX_NS];
                if jac.is_some() {
                    let (v, g) = march_sens(dims, sp, self.pins[j], self.steps);
                    for c in 0..dims.state() {
                        y[c] = L::c(v[c]);
                        y[c].g[..p].copy_from_slice(&g[c][..p]);
                    }
                } else {
                    let v = march(dims, sp, self.pins[j], self.steps);
                    for c in 0..dims.state() {
                        y[c] = L::c(v[c]);
                    }
                }
                y
            })
            .collect();
        // start states as local duals in slots p..2p
        let starts: Vec<([L; MAX_NS], V3<L>)> = spans
            .iter()
            .enumerate()
            .map(|(j, sp)| {
                let (y, f, _) = start::<L>(dims, sp, self.pins[j], |v, i| L::var(v, p + i));
                (y, f)
            })
            .collect();
        let mut r = Vec::with_capacity(nu);
        // emits rows whose slots 0..p belong to span a, p..2p to span b
        let mut emit = |rows: &[L], a: Option<usize>, b: Option<usize>| {
            for d in rows {
                let row = r.len();
                r.push(d.v);
                if let Some(jm) = jac.as_deref_mut() {
                    let mut add = |slot: usize, col: usize| {
                        if d.g[slot] != 0.0 {
                            jm[(row, col)] += d.g[slot];
                        }
                    };
                    for q in 0..p {
                        if let Some(a) = a {
                            add(q, a * p + q);
                        }
                        if let Some(b) = b {
                            add(p + q, b * p + q);
                        }
                    }
                    if let Some(c) = phi_col {
                        add(2 * p, c);
                    }
                    if let Some(c) = h_col {
                        add(2 * p + 1, c);
                    }
                }
            }
        };
        let gauge = |b: usize| -> L {
            let t = spans[b].frame[0];
            let w = [L::var(0.0, p), L::var(0.0, p + 1), L::var(0.0, p + 2)];
            let wv = [spans[b].omega.x, spans[b].omega.y, spans[b].omega.z];
            let mut g = dot(&w, &constant::<L>(t));
            g.v = DVec3::from(wv).dot(t);
            g
        };
        let mut rows = Vec::new();
        if !self.closed {
            let side = Side::from(&starts[0].0, nk);
            side.end_rows(&self.kinds[0], n, &mut rows);
            rows.push(gauge(0));
            emit(&rows, None, Some(0));
        } else if self.holonomy() {
            emit(&[gauge(0)], None, Some(0));
        }
        for j in 0..m {
            rows.clear();
            // end position
            for c in 0..3 {
                rows.push(ends[j][c] - L::c(self.pins[(j + 1) % np][c]));
            }
            // H, from the start values of span j (slots p..2p)
            let (y, f) = &starts[j];
            let side = Side::from(y, nk);
            let dk = |a: &[L; 2], b: &[L; 2]| a[0] * b[0] + a[1] * b[1];
            let mut hv = dot(f, &side.t);
            for i in 0..=n {
                let t = dk(&side.k[i], &side.k[2 * n - i]);
                hv = if (n - i) % 2 == 0 { hv + t } else { hv - t };
            }
            hv = hv - dk(&side.k[n], &side.k[n]).s(0.5);
            let target = match self.h {
                Some(h) => L::c(h),
                None => L::var(it.z[nu - 1], 2 * p + 1),
            };
            emit(&rows, Some(j), None);
            emit(&[hv - target], None, Some(j));
            rows.clear();
            // the pin at the end of span j
            let i = (j + 1) % np;
            let kind = &self.kinds[i];
            let left = Side::from(&ends[j], nk);
            if !self.closed && i + 1 == np {
                left.end_rows(kind, n, &mut rows);
                emit(&rows, Some(j), None);
                continue;
            }
            let b = (j + 1) % m;
            let right = Side::from(&starts[b].0, nk);
            if kind.corner {
                left.end_rows(kind, n, &mut rows);
                right.end_rows(kind, n, &mut rows);
                rows.push(gauge(b));
                emit(&rows, Some(j), Some(b));
                continue;
            }
            let left = if self.closed && i == 0 && self.holonomy() {
                let ph = it.z[m * p];
                let mut c = L::c(ph.cos());
                c.g[2 * p] = -ph.sin();
                let mut s = L::c(ph.sin());
                s.g[2 * p] = ph.cos();
                left.turned(c, s)
            } else {
                left
            };
            let mut skip = Vec::new();
            if let Some(t) = kind.tangent {
                left.tangent_rows(t, &mut rows);
                right.tangent_rows(t, &mut rows);
                rows.push(dot(&cross(&left.m1, &right.m1), &constant::<L>(t)));
                skip.push(2 * n);
            } else {
                let a = cross(&left.t, &right.t);
                let b1 = cross(&left.m1, &right.m1);
                let b2 = cross(&left.m2, &right.m2);
                for c in 0..3 {
                    rows.push((a[c] + b1[c] + b2[c]).s(0.5));
                }
            }
            if let Some(cv) = kind.curvature {
                left.curvature_rows(cv, &mut rows);
                right.curvature_rows(cv, &mut rows);
                skip.extend([0, 2 * n - 1]);
            }
            for q in 0..nk {
                if !skip.contains(&q) {
                    rows.push(right.k[q][0] - left.k[q][0]);
                    rows.push(right.k[q][1] - left.k[q][1]);
                }
            }
            emit(&rows, Some(j), Some(b));
        }
        if let Some(l) = self.length {
            let row = r.len();
            r.push((0..m).map(|j| spans[j].l).sum::<f64>() - l);
            if let Some(jm) = jac {
                for j in 0..m {
                    jm[(row, j * p + dims.pl())] = 1.0;
                }
            }
        }
        debug_assert_eq!(r.len(), nu);
        r
    }
}
