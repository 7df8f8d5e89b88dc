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
    let m = if closed { np } else { np - 1 };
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
    (0..m)
        .map(|j| {
            let a = j as isize;
            let b = a + 1;
            let start = if smooth(j) {
                circle(at(a - 1), at(a), at(b), 1)
            } else if exists(a + 2) {
                circle(at(a), at(b), at(a + 2), 0)
            } else {
                chord(a, b)
            };
            let bi = (j + 1) % np;
            let end = if smooth(bi) {
                circle(at(a), at(b), at(b + 1), 1)
            } else if exists(a - 1) {
                circle(at(a - 1), at(a), at(b), 2)
            } else {
                chord(a, b)
            };
            [fix(j, start), fix(bi, end)]
        })
        .collect()
}

/// Smoother start values of `kappa'` and `kappa''` (order >= 1) in the span parameters `z`
/// (`p` a span, `lambda, kappa, kappa', kappa''` first, lengths last): at each smooth pin
/// `kappa'` is the slope of the parabola through the curvatures of it and its neighbours (zero
/// at a free side, where DES has `kappa' = 0`), and `kappa''` at a span start is that of the
/// cubic with these end values and slopes. Each span's force starts along its start tangent,
/// so that `H = kappa kappa'' - kappa'^2 / 2 + F.T` starts at zero.
pub(crate) fn smooth_curvature(
    z: &mut [f64],
    sides: &[[(f64, f64); 2]],
    p: usize,
    closed: bool,
    free: impl Fn(usize) -> bool,
) {
    let m = sides.len();
    let np = if closed { m } else { m + 1 };
    let lens: Vec<f64> = (0..m).map(|j| z[j * p + p - 1]).collect();
    let len = |j: usize| lens[j];
    let slope = |j: usize| (sides[j][1].1 - sides[j][0].1) / len(j);
    // kappa' at pin i
    let rate: Vec<f64> = (0..np)
        .map(|i| {
            if free(i) {
                return 0.0;
            }
            let (a, b) = ((i + m - 1) % m, i % m);
            let (la, lb) = (len(a), len(b));
            (lb * slope(a) + la * slope(b)) / (la + lb)
        })
        .collect();
    let d = p - 3;
    for j in 0..m {
        let o = j * p;
        let l = len(j);
        let (ks, ke) = (sides[j][0].1, sides[j][1].1);
        let (m0, m1) = (rate[j], rate[(j + 1) % np]);
        let k2 = (6.0 * (ke - ks) / l - 4.0 * m0 - 2.0 * m1) / l;
        z[o + 2] = m0;
        z[o + 3] = k2;
        let axial = z[o + 1] * k2 - 0.5 * m0 * m0;
        let (sn, cs) = z[o].sin_cos();
        z[o + d] = axial * cs;
        z[o + d + 1] = axial * sn;
    }
}

/// The start of a solve: span parameters `z`, the tangent angle at each span's start and end
/// (on one continuous branch), and the turns of the tangent around a closed curve.
pub(crate) struct Start {
    pub z: Vec<f64>,
    pub lam_starts: Vec<f64>,
    pub lam_ends: Vec<f64>,
    pub winding: f64,
}

/// The start for the scaled `pins`: tangents and curvatures from [`sides`], each span the arc
/// those tangents imply, then [`smooth_curvature`] (order >= 1).
pub(crate) fn start(pins: &[[f64; 2]], closed: bool, kinds: &[PinKind], dims: Dims) -> Start {
    let np = pins.len();
    let m = if closed { np } else { np - 1 };
    let (d, p) = (dims.d, dims.params());
    let sides = sides(pins, closed, kinds);
    let mut z = vec![0.0; m * p];
    let mut lam_s = 0.0;
    let mut lam_ends = Vec::with_capacity(m);
    let mut lam_starts = Vec::with_capacity(m);
    for j in 0..m {
        let (a, b) = (pins[j], pins[(j + 1) % np]);
        let phi = (b[1] - a[1]).atan2(b[0] - a[0]);
        let chord = (b[0] - a[0]).hypot(b[1] - a[1]);
        let [(ts, ks), (te, ke)] = sides[j];
        let als = wrap(ts - phi);
        let ale = wrap(te - phi);
        if j == 0 {
            lam_s = phi + als;
        } else {
            lam_s += wrap(ts - sides[j - 1][1].0);
        }
        let delta = ale - als;
        let l = if delta.abs() < 1e-8 {
            chord
        } else {
            chord * (0.5 * delta) / (0.5 * delta).sin()
        };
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
    if d >= 4 {
        smooth_curvature(&mut z, &sides, p, closed, |i| {
            kinds[i].corner || (!closed && (i == 0 || i + 1 == np))
        });
    }
    let winding = if closed {
        let back = lam_ends[m - 1] + wrap(sides[0][0].0 - sides[m - 1][1].0);
        ((back - lam_starts[0]) / (2.0 * PI)).round()
    } else {
        0.0
    };
    Start {
        z,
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
    let m = if closed { np } else { np - 1 };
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
