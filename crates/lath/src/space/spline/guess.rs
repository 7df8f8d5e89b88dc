//! The fallback start: tangents and curvature vectors from the circle through each pin and its
//! neighbours, frames carried from span to span, no force.

use super::problem::PinKind;
use super::span::{march, Dims, SpanParams};
use super::system::Iterate;
use crate::space::DVec3;

/// Unit tangent and curvature vector at point `which` (0, 1, 2) of the circle through `a, b, c`
/// traversed in that order (the line through `a` and `c` when they are collinear).
fn circle(a: DVec3, b: DVec3, c: DVec3, which: usize) -> (DVec3, DVec3) {
    let (u, v) = (b - a, c - a);
    let w = u.cross(v);
    let size = u.length() * v.length();
    if w.length() <= 1e-12 * size {
        return ((c - a).normalize(), DVec3::ZERO);
    }
    // circumcentre relative to a
    let centre = (w.cross(u) * v.length_squared() + v.cross(w) * u.length_squared())
        / (2.0 * w.length_squared());
    let p = [DVec3::ZERO, u, v][which];
    let r = p - centre;
    let t = w.cross(r).normalize();
    (t, -r / r.length_squared())
}

/// Tangent and curvature vector guessed on each side of each span (`[start, end]`).
fn sides(pins: &[DVec3], closed: bool, kinds: &[PinKind]) -> Vec<[(DVec3, DVec3); 2]> {
    let np = pins.len();
    let m = crate::plane::spline::problem::span_count(np, closed);
    let at = |i: isize| pins[i.rem_euclid(np as isize) as usize];
    let exists = |i: isize| closed || (i >= 0 && i < np as isize);
    let smooth = |i: usize| !kinds[i].corner && (closed || (i > 0 && i + 1 < np));
    let fix = |i: usize, g: (DVec3, DVec3)| {
        (
            kinds[i].tangent.unwrap_or(g.0),
            kinds[i].curvature.unwrap_or(g.1),
        )
    };
    (0..m)
        .map(|j| {
            let a = j as isize;
            let b = a + 1;
            let chord = ((at(b) - at(a)).normalize(), DVec3::ZERO);
            let start = if smooth(j) {
                circle(at(a - 1), at(a), at(b), 1)
            } else if exists(a + 2) {
                circle(at(a), at(b), at(a + 2), 0)
            } else {
                chord
            };
            let bi = (j + 1) % np;
            let end = if smooth(bi) {
                circle(at(a), at(b), at(b + 1), 1)
            } else if exists(a - 1) {
                circle(at(a - 1), at(a), at(b), 2)
            } else {
                chord
            };
            [fix(j, start), fix(bi, end)]
        })
        .collect()
}

/// The frame `f` turned by the smallest rotation that takes its tangent to `t`.
fn align(f: [DVec3; 3], t: DVec3) -> [DVec3; 3] {
    let m1 = f[1] - t * f[1].dot(t);
    let m1 = if m1.length() > 1e-8 {
        m1.normalize()
    } else {
        t.any_orthonormal_vector()
    };
    [t, m1, t.cross(m1)]
}

/// The circle start in the scaled unknowns (`with_phi`, `with_h` as [`super::system::System`]
/// counts them).
pub(crate) fn circles(
    dims: Dims,
    pins: &[DVec3],
    closed: bool,
    kinds: &[PinKind],
    with_phi: bool,
    h: Option<f64>,
) -> Iterate {
    let sides = sides(pins, closed, kinds);
    let np = pins.len();
    let m = sides.len();
    let mut frame = align([DVec3::X, DVec3::Y, DVec3::Z], sides[0][0].0);
    let mut z = Vec::new();
    let mut frames = Vec::with_capacity(m);
    let mut first = frame;
    let mut last_end = frame;
    for (j, [(ts, ks), (te, ke)]) in sides.iter().enumerate() {
        frame = align(frame, *ts);
        if j == 0 {
            first = frame;
        }
        let chord = (pins[(j + 1) % np] - pins[j]).length();
        let delta = ts.angle_between(*te);
        let l = if delta < 1e-8 {
            chord
        } else {
            chord * (0.5 * delta) / (0.5 * delta).sin()
        };
        let mut k = [[0.0; 2]; 2 * crate::MAX_ORDER + 1];
        k[0] = [ks.dot(frame[1]), ks.dot(frame[2])];
        if dims.nk() > 1 {
            k[1] = [(ke - *ks).dot(frame[1]) / l, (ke - *ks).dot(frame[2]) / l];
        }
        let sp = SpanParams {
            frame,
            omega: DVec3::ZERO,
            k,
            f: DVec3::ZERO,
            l,
        };
        frames.push(frame);
        z.extend([0.0; 3]);
        for kq in &k[..dims.nk()] {
            z.extend(kq);
        }
        z.extend([0.0; 3]);
        z.push(l);
        let y = march(dims, &sp, pins[j], 8);
        let v = |i: usize| DVec3::new(y[i], y[i + 1], y[i + 2]);
        last_end = [v(3).normalize(), v(6), v(9)];
        frame = last_end;
    }
    if with_phi {
        let fe = align(last_end, first[0]);
        z.push(first[1].dot(fe[2]).atan2(first[1].dot(fe[1])));
    }
    if h.is_none() {
        z.push(0.0);
    }
    Iterate { z, frames }
}
