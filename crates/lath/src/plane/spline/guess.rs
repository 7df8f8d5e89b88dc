//! The initial guess: tangents and curvatures from the circle through each pin and its
//! neighbours, span lengths from the arcs those tangents imply, no force.

use super::problem::PinKind;
use super::span::Dims;
use std::f64::consts::PI;

/// `v` reduced to `(-pi, pi]`.
pub(crate) fn wrap(v: f64) -> f64 {
    let t = 2.0 * PI;
    v - t * ((v + PI) / t).ceil() + t
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// The tangent angle and signed curvature at point `which` (0, 1, 2) of the circle through
/// `a, b, c` traversed in that order (the line through `a` and `c` if they are collinear).
pub(crate) fn circle(a: [f64; 2], b: [f64; 2], c: [f64; 2], which: usize) -> (f64, f64) {
    let u = sub(b, a);
    let v = sub(c, b);
    let cr = u[0] * v[1] - u[1] * v[0];
    let size = (u[0].hypot(u[1])) * (v[0].hypot(v[1]));
    if cr.abs() <= 1e-12 * size {
        let w = sub(c, a);
        return (w[1].atan2(w[0]), 0.0);
    }
    let sq = |p: [f64; 2]| p[0] * p[0] + p[1] * p[1];
    // centre relative to a (better rounding)
    let (bx, by, cx, cy) = (u[0], u[1], c[0] - a[0], c[1] - a[1]);
    let d = 2.0 * (bx * cy - by * cx);
    let ux = (cy * sq([bx, by]) - by * sq([cx, cy])) / d;
    let uy = (bx * sq([cx, cy]) - cx * sq([bx, by])) / d;
    let p = match which {
        0 => [0.0, 0.0],
        1 => [bx, by],
        _ => [cx, cy],
    };
    let r = [p[0] - ux, p[1] - uy];
    let sg = cr.signum();
    let t = [-sg * r[1], sg * r[0]];
    (t[1].atan2(t[0]), sg / r[0].hypot(r[1]))
}

/// Tangent angle and curvature guessed at each side of each span: `(start, end)` per span.
pub(crate) fn sides(pins: &[[f64; 2]], closed: bool, kinds: &[PinKind]) -> Vec<[(f64, f64); 2]> {
    let np = pins.len();
    let m = super::problem::span_count(np, closed);
    let at = |i: isize| pins[i.rem_euclid(np as isize) as usize];
    let exists = |i: isize| closed || (i >= 0 && i < np as isize);
    let smooth = |i: usize| !kinds[i].corner && (closed || (i > 0 && i + 1 < np));
    let chord = |i: isize, j: isize| {
        let w = sub(at(j), at(i));
        (w[1].atan2(w[0]), 0.0)
    };
    let fix = |i: usize, g: (f64, f64)| {
        (
            kinds[i].angle.map_or(g.0, |a| a),
            kinds[i].curvature.unwrap_or(g.1),
        )
    };
    // the circle through each smooth pin and its neighbours, once (both its spans use it)
    let at_pin: Vec<Option<(f64, f64)>> = (0..np)
        .map(|i| {
            let i = i as isize;
            smooth(i as usize).then(|| circle(at(i - 1), at(i), at(i + 1), 1))
        })
        .collect();
    (0..m)
        .map(|j| {
            let a = j as isize;
            let b = a + 1;
            let start = if let Some(c) = at_pin[j] {
                c
            } else if exists(a + 2) {
                circle(at(a), at(b), at(a + 2), 0)
            } else {
                chord(a, b)
            };
            let bi = (j + 1) % np;
            let end = if let Some(c) = at_pin[bi] {
                c
            } else if exists(a - 1) {
                circle(at(a - 1), at(a), at(b), 2)
            } else {
                chord(a, b)
            };
            [fix(j, start), fix(bi, end)]
        })
        .collect()
}

/// The derivatives `(kappa'(0), kappa''(0), kappa'(c), kappa''(c))` of the quintic `y(x)` on
/// `[0, c]` with `y(0) = y(c) = 0`, `y'(0) = a`, `y''(0) = k0`, `y'(c) = b`, `y''(c) = k1`
/// (`v = [a, k0, b, k1]`), taken as the curvature's: a span in its chord's frame, linearised
/// in the angle from the chord (DES with a constant `kappa''' = F.N`).
fn quintic_ends(c: f64, v: [f64; 4]) -> [f64; 4] {
    let [a, k0, b, k1] = v;
    let (y1, y2) = (c * a, c * c * k0);
    // Y(t) = y(c t) = y1 t + y2 t^2 / 2 + c3 t^3 + c4 t^4 + c5 t^5 with Y(1) = 0,
    // Y'(1) = c b, Y''(1) = c^2 k1 (the inverse of [[1, 1, 1], [3, 4, 5], [6, 12, 20]])
    let (r0, r1, r2) = (-y1 - 0.5 * y2, c * b - y1 - y2, c * c * k1 - y2);
    let c3 = 10.0 * r0 - 4.0 * r1 + 0.5 * r2;
    let c4 = -15.0 * r0 + 7.0 * r1 - r2;
    let c5 = 6.0 * r0 - 3.0 * r1 + 0.5 * r2;
    let (i3, i4) = (1.0 / (c * c * c), 1.0 / (c * c * c * c));
    [
        6.0 * c3 * i3,
        24.0 * c4 * i4,
        (6.0 * c3 + 24.0 * c4 + 60.0 * c5) * i3,
        (24.0 * c4 + 120.0 * c5) * i4,
    ]
}

/// The length of the circular arc over a chord of length `chord` whose tangent makes the
/// angles `als`, `ale` with the chord at its ends.
fn arc(chord: f64, als: f64, ale: f64) -> f64 {
    let delta = ale - als;
    if delta.abs() < 1e-8 {
        chord
    } else {
        chord * (0.5 * delta) / (0.5 * delta).sin()
    }
}

/// The matrix and factors of [`global_sides`], kept for a solve's starts (a continuation's
/// replay the first one's factorisation program, [`crate::numerics::linear::Lu`]) and their
/// buffers for the next solve.
#[derive(Default)]
pub(crate) struct Fit {
    mat: crate::numerics::linear::Matrix,
    lu: crate::numerics::linear::Lu,
}

impl Fit {
    /// Forgets the recorded pivots (at the start of a solve).
    pub(crate) fn forget(&mut self) {
        self.lu.forget();
    }
}

/// Passes of [`global_sides`], each over the arc lengths of the last one's tangents (one:
/// two gave the same Newton steps on the glyph and 3 fewer in 1167 on the random set of
/// `bench/spline_random.py`, for more than they save).
const FIT_PASSES: usize = 1;

/// DES: the tangents and curvatures at the smooth pins (no corner, end, prescribed angle or
/// curvature; the others keep those of `sides`) from the linearised spline: each span the
/// quintic of [`quintic_ends`] in its chord's frame over the arc length its tangents imply,
/// `kappa'` and `kappa''` continuous at the smooth pins (two linear equations a pin, banded,
/// cyclic when closed). On the glyph the circles through three pins miss the solution's
/// tangents by up to 0.6 rad, this fit by 0.06.
fn global_sides(
    chords: &[(f64, f64)],
    closed: bool,
    kinds: &[PinKind],
    sides: &mut [[(f64, f64); 2]],
    fit: &mut Fit,
) {
    let np = kinds.len();
    let smooth = |i: usize| {
        let k = &kinds[i];
        !k.corner && k.angle.is_none() && k.curvature.is_none() && (closed || (i > 0 && i + 1 < np))
    };
    // the unknowns (change of the tangent angle, of the curvature) of each smooth pin
    let mut slot = vec![usize::MAX; np];
    let mut nu = 0;
    for (i, s) in slot.iter_mut().enumerate() {
        if smooth(i) {
            *s = nu;
            nu += 2;
        }
    }
    if nu == 0 {
        return;
    }
    let Fit { mat, lu } = fit;
    let mut rhs = vec![0.0; nu];
    for _ in 0..FIT_PASSES {
        mat.reset(nu);
        rhs.fill(0.0);
        for (j, side) in sides.iter().enumerate() {
            let (phi, chord) = chords[j];
            let [(ts, ks), (te, ke)] = *side;
            let base = [wrap(ts - phi), ks, wrap(te - phi), ke];
            let c = arc(chord, base[0], base[2]);
            let e0 = quintic_ends(c, base);
            // the map is linear: its columns, the end values of the unit changes
            let unit: [[f64; 4]; 4] = std::array::from_fn(|q| {
                let mut e = [0.0; 4];
                e[q] = 1.0;
                quintic_ends(c, e)
            });
            // the equations (jump of kappa', kappa'': left span's end minus right span's
            // start) at its start pin (as the right span) and its end pin (as the left one)
            let (pa, pb) = (j, (j + 1) % np);
            for (pin, first, sign) in [(pa, 0, -1.0), (pb, 2, 1.0)] {
                if slot[pin] == usize::MAX {
                    continue;
                }
                for r in 0..2 {
                    let row = slot[pin] + r;
                    rhs[row] -= sign * e0[first + r];
                    for (q, end) in [(0, pa), (2, pb)] {
                        if slot[end] == usize::MAX {
                            continue;
                        }
                        for (u, v) in mat.segment(row, slot[end], 2).iter_mut().enumerate() {
                            *v += sign * unit[q + u][first + r];
                        }
                    }
                }
            }
        }
        if !lu.refactor(mat) {
            return;
        }
        lu.solve(&mut rhs);
        for (j, side) in sides.iter_mut().enumerate() {
            for (s, pin) in side.iter_mut().zip([j, (j + 1) % np]) {
                if slot[pin] != usize::MAX {
                    // the fit is linear in the changes
                    *s = (s.0 + rhs[slot[pin]], s.1 + rhs[slot[pin] + 1]);
                }
            }
        }
    }
}

/// Sweeps of the Gauss-Seidel solve for the slopes in [`smooth_curvature`] (the system is
/// diagonally dominant: between cubics each sweep at least halves the error; the start needs
/// no more than a few digits).
const SWEEPS: usize = 20;

/// The curvature of a span in `x = s / L in [0, 1]` as a polynomial `sum_k c[k] x^k` with the
/// guessed end values and slopes, and `kappa'' = 0` at a free side (DES: the natural
/// conditions `kappa' = kappa'' = 0`): a cubic, a quartic with one free side, a quintic with
/// two. Kept as the three parts of `c = base + m0 dm0 + m1 dm1`, linear in the slopes
/// `m0 = kappa'(0)`, `m1 = kappa'(L)`.
#[derive(Clone, Copy, Debug)]
struct Profile {
    base: [f64; 6],
    dm0: [f64; 6],
    dm1: [f64; 6],
    len: f64,
}

/// The inverse of the end-condition matrix of a [`Profile`] (rows: value, slope and, at a
/// free side, second derivative at `x = 0`, then the same at `x = 1`; columns: the
/// coefficients), for `free = [x = 0 free, x = 1 free]`: `inverse[i][r]` is coefficient
/// `i`'s factor on condition `r` (zero past the conditions of the case). It depends on the
/// free sides only (the span's length scales the right-hand sides), so the four are built once.
fn inverse(free: [bool; 2]) -> &'static [[f64; 6]; 6] {
    static INVERSES: std::sync::OnceLock<[[[f64; 6]; 6]; 4]> = std::sync::OnceLock::new();
    let all = INVERSES.get_or_init(|| {
        std::array::from_fn(|c| {
            let free = [c & 1 == 1, c & 2 == 2];
            let rows: [([f64; 6], bool); 6] = [
                ([1.0, 0.0, 0.0, 0.0, 0.0, 0.0], true),
                ([0.0, 1.0, 0.0, 0.0, 0.0, 0.0], true),
                ([0.0, 0.0, 2.0, 0.0, 0.0, 0.0], free[0]),
                ([1.0; 6], true),
                ([0.0, 1.0, 2.0, 3.0, 4.0, 5.0], true),
                ([0.0, 0.0, 2.0, 6.0, 12.0, 20.0], free[1]),
            ];
            let k = rows.iter().filter(|r| r.1).count();
            let mut a = [0.0; 36];
            let mut b = [[0.0; 6]; 6];
            for (i, (row, _)) in rows.iter().filter(|r| r.1).enumerate() {
                a[i * k..(i + 1) * k].copy_from_slice(&row[..k]);
                b[i][i] = 1.0;
            }
            // a X = I: X = a^(-1), its row i the factors of coefficient i on the conditions
            let independent = crate::numerics::dense::dense_solve(&mut a[..k * k], k, &mut b[..k]);
            assert!(
                independent,
                "the end conditions of a profile are independent"
            );
            b
        })
    });
    &all[usize::from(free[0]) + 2 * usize::from(free[1])]
}

impl Profile {
    fn new(ks: f64, ke: f64, len: f64, free: [bool; 2]) -> Profile {
        // the conditions' rows: value and slope at x = 0 (a second derivative after them at a
        // free side), then value and slope at x = 1; the right-hand sides of the three parts
        // are ks and ke (base), len at the slope of x = 0 (dm0) and at that of x = 1 (dm1)
        let inv = inverse(free);
        let v1 = 2 + usize::from(free[0]);
        Profile {
            base: std::array::from_fn(|i| inv[i][0] * ks + inv[i][v1] * ke),
            dm0: std::array::from_fn(|i| inv[i][1] * len),
            dm1: std::array::from_fn(|i| inv[i][v1 + 1] * len),
            len,
        }
    }

    fn coeffs(&self, m0: f64, m1: f64) -> [f64; 6] {
        std::array::from_fn(|i| self.base[i] + m0 * self.dm0[i] + m1 * self.dm1[i])
    }

    /// `kappa^(q)` (arc length derivative) at `x` as the three parts `(base, d/dm0, d/dm1)`.
    fn kappa(&self, q: usize, x: f64) -> [f64; 3] {
        let at = |c: &[f64; 6]| {
            let mut v = 0.0;
            for k in (q..6).rev() {
                let f: f64 = (k + 1 - q..=k).map(|j| j as f64).product();
                v = v * x + c[k] * f;
            }
            v / self.len.powi(q as i32)
        };
        [at(&self.base), at(&self.dm0), at(&self.dm1)]
    }
}

/// Smoother start values of `kappa'` and `kappa''` (order >= 1) in the span parameters `z`
/// (`p` a span, `lambda, kappa, kappa', kappa''` first, lengths last), and each span's
/// `kappa'''` as a polynomial in `sigma = s / L` (coefficients, lowest first) for the start's
/// collocation values. The curvature is piecewise polynomial in arc length through the guessed
/// pin curvatures with `kappa' = kappa'' = 0` at free sides ([`Profile`]), its slopes at the
/// smooth pins such that `kappa''` is continuous there (a spline; Gauss-Seidel from the slopes
/// of the parabolas through neighbouring curvatures). Each span's force starts along its start
/// tangent with `F.T = kappa kappa'' - kappa'^2 / 2`, so that `H` starts at zero.
pub(crate) fn smooth_curvature(
    z: &mut [f64],
    sides: &[[(f64, f64); 2]],
    p: usize,
    closed: bool,
    free: impl Fn(usize) -> bool,
) -> Vec<[f64; 3]> {
    let m = sides.len();
    let np = if closed { m } else { m + 1 };
    let len = |j: usize| z[j * p + p - 1];
    let profiles: Vec<Profile> = (0..m)
        .map(|j| {
            let sides_free = [free(j), free((j + 1) % np)];
            Profile::new(sides[j][0].1, sides[j][1].1, len(j), sides_free)
        })
        .collect();
    let slope = |j: usize| (sides[j][1].1 - sides[j][0].1) / len(j);
    let mut rate: Vec<f64> = (0..np)
        .map(|i| {
            if free(i) {
                return 0.0;
            }
            let (a, b) = ((i + m - 1) % m, i % m);
            let (la, lb) = (len(a), len(b));
            (lb * slope(a) + la * slope(b)) / (la + lb)
        })
        .collect();
    // kappa'' at each span's start and end, linear in its slopes
    let second: Vec<[[f64; 3]; 2]> = profiles
        .iter()
        .map(|p| [p.kappa(2, 0.0), p.kappa(2, 1.0)])
        .collect();
    for _ in 0..SWEEPS {
        for i in 0..np {
            if free(i) {
                continue;
            }
            // the jump of kappa'' at pin i, end of span a minus start of span b, is zero
            let (a, b) = ((i + m - 1) % m, i % m);
            let (prev, next) = (rate[(i + np - 1) % np], rate[(i + 1) % np]);
            let ([ea, pa, qa], [sb, pb, qb]) = (second[a][1], second[b][0]);
            let slope = qa - pb;
            if slope != 0.0 {
                rate[i] = -(ea + pa * prev - sb - qb * next) / slope;
            }
        }
    }
    let d = p - 3;
    (0..m)
        .map(|j| {
            let o = j * p;
            let prof = &profiles[j];
            let (m0, m1) = (rate[j], rate[(j + 1) % np]);
            let [k2, k2m0, k2m1] = second[j][0];
            let k2 = k2 + m0 * k2m0 + m1 * k2m1;
            let c = prof.coeffs(m0, m1);
            let l3 = prof.len.powi(3);
            // kappa''' = (6 c3 + 24 c4 x + 60 c5 x^2) / L^3
            let k3 = [6.0 * c[3] / l3, 24.0 * c[4] / l3, 60.0 * c[5] / l3];
            z[o + 2] = m0;
            z[o + 3] = k2;
            let axial = z[o + 1] * k2 - 0.5 * m0 * m0;
            let (sn, cs) = z[o].sin_cos();
            z[o + d] = axial * cs;
            z[o + d + 1] = axial * sn;
            k3
        })
        .collect()
}

/// The start of a solve: span parameters `z`, the tangent angle at each span's start and end
/// (on one continuous branch), the turns of the tangent around a closed curve, and (DES) each
/// span's `kappa''' = lambda''''` as a polynomial in `sigma`, for its collocation values.
pub(crate) struct Start {
    pub z: Vec<f64>,
    pub w: Option<Vec<[f64; 3]>>,
    pub lam_starts: Vec<f64>,
    pub lam_ends: Vec<f64>,
    pub winding: f64,
}

/// The start for the scaled `pins`: tangents and curvatures from [`sides`], each span the arc
/// those tangents imply, then [`smooth_curvature`] (order >= 1).
pub(crate) fn start(
    pins: &[[f64; 2]],
    closed: bool,
    kinds: &[PinKind],
    straight: &[bool],
    dims: Dims,
    fit: &mut Fit,
) -> Start {
    let np = pins.len();
    let m = super::problem::span_count(np, closed);
    let (d, p) = (dims.d, dims.params());
    // each span's chord: its angle and length
    let chords: Vec<(f64, f64)> = (0..m)
        .map(|j| {
            let (a, b) = (pins[j], pins[(j + 1) % np]);
            (
                (b[1] - a[1]).atan2(b[0] - a[0]),
                (b[0] - a[0]).hypot(b[1] - a[1]),
            )
        })
        .collect();
    let mut sides = sides(pins, closed, kinds);
    // a span that is straight at the solution starts straight
    for (j, side) in sides.iter_mut().enumerate().filter(|(j, _)| straight[*j]) {
        let phi = chords[j].0;
        *side = [(phi, 0.0), (phi, 0.0)];
    }
    if dims.d == 4 {
        global_sides(&chords, closed, kinds, &mut sides, fit);
    }
    let mut z = vec![0.0; m * p];
    let mut lam_s = 0.0;
    let mut lam_ends = Vec::with_capacity(m);
    let mut lam_starts = Vec::with_capacity(m);
    for j in 0..m {
        let (phi, chord) = chords[j];
        let [(ts, ks), (te, ke)] = sides[j];
        let als = wrap(ts - phi);
        let ale = wrap(te - phi);
        if j == 0 {
            lam_s = phi + als;
        } else {
            lam_s += wrap(ts - sides[j - 1][1].0);
        }
        let delta = ale - als;
        let l = arc(chord, als, ale);
        let o = j * p;
        z[o] = lam_s;
        if d > 1 {
            z[o + 1] = ks;
        }
        if d > 2 {
            z[o + 2] = (ke - ks) / l;
        }
        z[o + d + 2] = l;
        lam_starts.push(lam_s);
        lam_s += delta;
        lam_ends.push(lam_s);
    }
    let free = |i: usize| kinds[i].corner || (!closed && (i == 0 || i + 1 == np));
    let w = if d >= 4 {
        let k3 = smooth_curvature(&mut z, &sides, p, closed, free);
        // DES: lambda'''' = kappa''' = F.N, the normal force from the start's kappa'''
        (d == 4).then(|| {
            for (j, k) in k3.iter().enumerate() {
                let o = j * p;
                let (sn, cs) = z[o].sin_cos();
                z[o + d] -= k[0] * sn;
                z[o + d + 1] += k[0] * cs;
            }
            k3
        })
    } else {
        None
    };
    let winding = if closed {
        let back = lam_ends[m - 1] + wrap(sides[0][0].0 - sides[m - 1][1].0);
        ((back - lam_starts[0]) / (2.0 * PI)).round()
    } else {
        0.0
    };
    Start {
        z,
        w,
        lam_starts,
        lam_ends,
        winding,
    }
}

/// Pins with a trivial spline, in the same order and spacing as `pins`: along the chord from the
/// first to the last pin (open; the line), or on a circle about their centroid turning
/// `winding` times (closed; the circle), at the polygon's arc-length fractions. The start of
/// the homotopy `base + t (pins - base)`, `t` from 0 to 1.
pub(crate) fn trivial_pins(pins: &[[f64; 2]], closed: bool, winding: f64) -> Vec<[f64; 2]> {
    let np = pins.len();
    let m = super::problem::span_count(np, closed);
    let mut at = vec![0.0];
    for j in 0..m {
        let (a, b) = (pins[j], pins[(j + 1) % np]);
        at.push(at[j] + (b[0] - a[0]).hypot(b[1] - a[1]));
    }
    let total = at[m];
    if closed {
        let c = pins
            .iter()
            .fold([0.0, 0.0], |s, q| [s[0] + q[0], s[1] + q[1]]);
        let c = [c[0] / np as f64, c[1] / np as f64];
        let r = total / (2.0 * PI * winding.abs().max(1.0));
        let a0 = (pins[0][1] - c[1]).atan2(pins[0][0] - c[0]);
        let turn = if winding < 0.0 { -1.0 } else { 1.0 };
        (0..np)
            .map(|i| {
                let a = a0 + turn * 2.0 * PI * at[i] / total;
                [c[0] + r * a.cos(), c[1] + r * a.sin()]
            })
            .collect()
    } else {
        let (a, b) = (pins[0], pins[np - 1]);
        (0..np)
            .map(|i| {
                let f = at[i] / total;
                [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
            })
            .collect()
    }
}
