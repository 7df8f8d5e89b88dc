//! The start: the best-fit plane of the pins, the plane spline of the projected problem
//! ([`crate::plane::spline`]) lifted into space.

use super::problem::PinKind;
use super::span::{Dims, SpanParams};
use super::system::Iterate;
use crate::plane::spline::{SplineProblem, SplineSolution};
use crate::space::DVec3;
use crate::PlaneCurve;

/// An orthonormal plane basis: centre `c`, in-plane `e1, e2`, normal `e3 = e1 x e2`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Plane {
    pub c: DVec3,
    pub e: [DVec3; 3],
}

/// Eigenvectors of a symmetric 3x3 matrix (cyclic Jacobi), with eigenvalues, ascending.
#[allow(clippy::needless_range_loop)]
fn eigen(mut a: [[f64; 3]; 3]) -> ([f64; 3], [DVec3; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let size = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off <= 1e-300 || off <= 1e-17 * size {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // a <- J^T a J with J the rotation in (p, q)
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let mut idx = [0, 1, 2];
    idx.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let vals = idx.map(|i| a[i][i]);
    let vecs = idx.map(|i| DVec3::new(v[0][i], v[1][i], v[2][i]));
    (vals, vecs)
}

impl Plane {
    /// The least-squares plane of the pins (and of the points one mean chord along each
    /// prescribed tangent and curvature vector), by the principal axes of their scatter.
    #[allow(clippy::needless_range_loop)]
    pub fn fit(pins: &[DVec3], kinds: &[PinKind], ell: f64) -> Plane {
        let mut pts: Vec<DVec3> = pins.to_vec();
        for (p, k) in pins.iter().zip(kinds) {
            if let Some(t) = k.tangent {
                pts.push(*p + t * ell);
            }
            if let Some(c) = k.curvature {
                if c.length() > 0.0 {
                    pts.push(*p + c.normalize() * ell);
                }
            }
        }
        let c = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
        let mut a = [[0.0; 3]; 3];
        for p in &pts {
            let d = (*p - c).to_array();
            for i in 0..3 {
                for j in 0..3 {
                    a[i][j] += d[i] * d[j];
                }
            }
        }
        let (_, v) = eigen(a);
        let e3 = v[0].normalize();
        // e1 along the first chord, projected
        let ch = pins[1] - pins[0];
        let e1 = ch - e3 * ch.dot(e3);
        let e1 = if e1.length() > 1e-9 * ch.length() {
            e1.normalize()
        } else {
            e3.any_orthonormal_vector()
        };
        Plane {
            c,
            e: [e1, e3.cross(e1), e3],
        }
    }
    /// In-plane coordinates of `p`.
    pub fn coords(&self, p: DVec3) -> [f64; 2] {
        let d = p - self.c;
        [d.dot(self.e[0]), d.dot(self.e[1])]
    }
    /// The projection of `p` on the plane.
    pub fn project(&self, p: DVec3) -> DVec3 {
        p - self.e[2] * (p - self.c).dot(self.e[2])
    }
    pub fn lift_dir(&self, uv: [f64; 2]) -> DVec3 {
        self.e[0] * uv[0] + self.e[1] * uv[1]
    }
}

/// The plane problem of the projected pins: tangents by the angle of their projection,
/// curvature vectors by their component along the in-plane normal.
pub(crate) fn plane_problem(
    plane: &Plane,
    base: &SplineProblem,
    pins: &[DVec3],
    kinds: &[PinKind],
) -> SplineProblem {
    let mut prob = SplineProblem {
        pins: pins.iter().map(|p| plane.coords(*p)).collect(),
        tangents: Vec::new(),
        curvatures: Vec::new(),
        ..base.clone()
    };
    for (i, k) in kinds.iter().enumerate() {
        if let Some(t) = k.tangent {
            let [u, v] = plane.coords(plane.c + t);
            prob.tangents.push((i, v.atan2(u)));
            if let Some(c) = k.curvature {
                let tp = plane.lift_dir([u, v]).normalize_or_zero();
                prob.curvatures.push((i, c.dot(plane.e[2].cross(tp))));
            }
        }
    }
    prob
}

/// The projected problem's resolved pins: tangents and curvature vectors in the plane.
pub(crate) fn projected_kinds(plane: &Plane, kinds: &[PinKind]) -> Vec<PinKind> {
    kinds
        .iter()
        .map(|k| {
            let tangent = k
                .tangent
                .map(|t| (t - plane.e[2] * t.dot(plane.e[2])).normalize_or_zero());
            let curvature = k.curvature.map(|c| {
                let tp = tangent.unwrap();
                let nrm = plane.e[2].cross(tp);
                nrm * c.dot(nrm)
            });
            PinKind {
                corner: k.corner,
                tangent,
                curvature,
            }
        })
        .collect()
}

/// The plane spline in the scaled 3D unknowns: frames `T, N, e3`, `k = (kappa^(j), 0)`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn lift(
    plane: &Plane,
    sol: &SplineSolution,
    dims: Dims,
    origin: DVec3,
    ell: f64,
    beta: f64,
    closed: bool,
    with_phi: bool,
    with_h: bool,
) -> Iterate {
    let n = dims.n;
    let m = sol.forces.len();
    let p = dims.params();
    let mut z = Vec::with_capacity(m * p + 2);
    let mut frames = Vec::with_capacity(m);
    let total = sol.length;
    for j in 0..m {
        let s0 = sol.pin_s[j];
        let s1 = if closed && j + 1 == m {
            total
        } else {
            sol.pin_s[j + 1]
        };
        let st = sol.curve.eval(s0);
        let (sn, cs) = st.angle.sin_cos();
        let t = plane.lift_dir([cs, sn]);
        let nn = plane.lift_dir([-sn, cs]);
        frames.push([t, nn, plane.e[2]]);
        let mut k = [[0.0; 2]; 2 * crate::MAX_ORDER + 1];
        for (q, kq) in k.iter_mut().enumerate().take(dims.nk()) {
            kq[0] = st.curvature[q] * ell.powi(q as i32 + 1);
        }
        let f = plane.lift_dir(sol.forces[j]) * (ell.powi(2 * n as i32 + 2) / beta);
        let sp = SpanParams {
            frame: frames[j],
            omega: DVec3::ZERO,
            k,
            f,
            l: (s1 - s0) / ell,
        };
        z.extend([0.0; 3]);
        for q in 0..dims.nk() {
            z.extend(sp.k[q]);
        }
        z.extend(sp.f.to_array());
        z.push(sp.l);
        let _ = origin;
    }
    if with_phi {
        z.push(0.0);
    }
    if with_h {
        z.push(sol.hamiltonian * ell.powi(2 * n as i32 + 2) / beta);
    }
    Iterate { z, frames }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn eigen_of_a_rotated_diagonal() {
        let q = glam::DQuat::from_axis_angle(DVec3::new(1.0, 2.0, -0.5).normalize(), 0.7);
        let d = [3.0, 0.5, 1.5];
        let mut a = [[0.0; 3]; 3];
        let cols = [q * DVec3::X, q * DVec3::Y, q * DVec3::Z];
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] = (0..3)
                    .map(|k| d[k] * cols[k].to_array()[i] * cols[k].to_array()[j])
                    .sum();
            }
        }
        let (vals, vecs) = eigen(a);
        assert!((vals[0] - 0.5).abs() < 1e-14 && (vals[2] - 3.0).abs() < 1e-14);
        assert!(vecs[0].cross(cols[1]).length() < 1e-12);
    }
}
