//! Unit quaternions for the natural frame: the rotation taking the body basis `e1, e2, e3` to
//! `T, M1, M2`, its derivatives, and the kinematics `q' = q (x) (0, omega) / 2` with the body
//! angular velocity `omega = (0, -k2, k1)` (so that `T' = k1 M1 + k2 M2`, `M1' = -k1 T`,
//! `M2' = -k2 T`).

use crate::space::DVec3;

/// A quaternion `(w, x, y, z)`.
pub(super) type Quat = [f64; 4];

/// The frame `[T, M1, M2] = [R e1, R e2, R e3]` of `q` (exact rotation columns times `|q|^2`).
pub(super) fn frame(q: &Quat) -> [DVec3; 3] {
    let [w, x, y, z] = *q;
    [
        DVec3::new(
            w * w + x * x - y * y - z * z,
            2.0 * (x * y + w * z),
            2.0 * (x * z - w * y),
        ),
        DVec3::new(
            2.0 * (x * y - w * z),
            w * w - x * x + y * y - z * z,
            2.0 * (y * z + w * x),
        ),
        DVec3::new(
            2.0 * (x * z + w * y),
            2.0 * (y * z - w * x),
            w * w - x * x - y * y + z * z,
        ),
    ]
}

/// `d[v][c]`: the derivative of frame vector `v` (`T, M1, M2`) with respect to component `c`.
pub(super) fn frame_grad(q: &Quat) -> [[DVec3; 4]; 3] {
    let [w, x, y, z] = q.map(|v| 2.0 * v);
    [
        [
            DVec3::new(w, z, -y),
            DVec3::new(x, y, z),
            DVec3::new(-y, x, -w),
            DVec3::new(-z, w, x),
        ],
        [
            DVec3::new(-z, w, x),
            DVec3::new(y, -x, w),
            DVec3::new(x, y, z),
            DVec3::new(-w, -z, y),
        ],
        [
            DVec3::new(y, -x, w),
            DVec3::new(z, -w, -x),
            DVec3::new(w, z, -y),
            DVec3::new(x, y, z),
        ],
    ]
}

/// `g = q (x) (0, omega) / 2` with `omega = (0, -k2, k1)`.
pub(super) fn rate(q: &Quat, k: [f64; 2]) -> Quat {
    let [w, x, y, z] = *q;
    let [k1, k2] = k;
    [
        0.5 * (y * k2 - z * k1),
        0.5 * (y * k1 + z * k2),
        0.5 * (-x * k1 - w * k2),
        0.5 * (w * k1 - x * k2),
    ]
}

/// `dg/dq` (row `g` component, column `q` component).
pub(super) fn rate_dq(k: [f64; 2]) -> [[f64; 4]; 4] {
    let [a, b] = [0.5 * k[0], 0.5 * k[1]];
    [
        [0.0, 0.0, b, -a],
        [0.0, 0.0, a, b],
        [-b, -a, 0.0, 0.0],
        [a, -b, 0.0, 0.0],
    ]
}

/// `[dg/dk1, dg/dk2]`.
pub(super) fn rate_dk(q: &Quat) -> [Quat; 2] {
    let [w, x, y, z] = q.map(|v| 0.5 * v);
    [[-z, y, -x, w], [y, z, -w, -x]]
}

/// The unit quaternion of the orthonormal right-handed frame `[T, M1, M2]` (Shepperd), with
/// the sign closest to `near`.
pub(super) fn from_frame(f: &[DVec3; 3], near: Option<&Quat>) -> Quat {
    // rotation matrix columns are the frame vectors: m[r][c] = f[c][r]
    let m = |r: usize, c: usize| f[c][r];
    let tr = m(0, 0) + m(1, 1) + m(2, 2);
    let q = if tr >= m(0, 0).max(m(1, 1)).max(m(2, 2)) {
        let s = (1.0 + tr).max(0.0).sqrt() * 2.0;
        [
            0.25 * s,
            (m(2, 1) - m(1, 2)) / s,
            (m(0, 2) - m(2, 0)) / s,
            (m(1, 0) - m(0, 1)) / s,
        ]
    } else if m(0, 0) >= m(1, 1) && m(0, 0) >= m(2, 2) {
        let s = (1.0 + m(0, 0) - m(1, 1) - m(2, 2)).max(0.0).sqrt() * 2.0;
        [
            (m(2, 1) - m(1, 2)) / s,
            0.25 * s,
            (m(0, 1) + m(1, 0)) / s,
            (m(0, 2) + m(2, 0)) / s,
        ]
    } else if m(1, 1) >= m(2, 2) {
        let s = (1.0 + m(1, 1) - m(0, 0) - m(2, 2)).max(0.0).sqrt() * 2.0;
        [
            (m(0, 2) - m(2, 0)) / s,
            (m(0, 1) + m(1, 0)) / s,
            0.25 * s,
            (m(1, 2) + m(2, 1)) / s,
        ]
    } else {
        let s = (1.0 + m(2, 2) - m(0, 0) - m(1, 1)).max(0.0).sqrt() * 2.0;
        [
            (m(1, 0) - m(0, 1)) / s,
            (m(0, 2) + m(2, 0)) / s,
            (m(1, 2) + m(2, 1)) / s,
            0.25 * s,
        ]
    };
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut q = q.map(|v| v / n);
    if let Some(p) = near {
        if q.iter().zip(p).map(|(a, b)| a * b).sum::<f64>() < 0.0 {
            q = q.map(|v| -v);
        }
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_round_trip_and_gradients() {
        let q0 = [0.3, -0.5, 0.7, 0.2];
        let n = q0.iter().map(|v: &f64| v * v).sum::<f64>().sqrt();
        let q = q0.map(|v| v / n);
        let f = frame(&q);
        assert!((f[0].cross(f[1]) - f[2]).length() < 1e-14);
        let p = from_frame(&f, Some(&q));
        for (a, b) in p.iter().zip(&q) {
            assert!((a - b).abs() < 1e-14);
        }
        let g = frame_grad(&q0);
        for c in 0..4 {
            let h = 1e-6;
            let (mut qp, mut qm) = (q0, q0);
            qp[c] += h;
            qm[c] -= h;
            for v in 0..3 {
                let fd = (frame(&qp)[v] - frame(&qm)[v]) / (2.0 * h);
                assert!((fd - g[v][c]).length() < 1e-8);
            }
        }
        // kinematics: d/ds of the frame under g equals the natural frame equations
        let k = [0.7, -1.3];
        let g = rate(&q, k);
        let h = 1e-6;
        let qp: Quat = std::array::from_fn(|i| q[i] + h * g[i]);
        let qm: Quat = std::array::from_fn(|i| q[i] - h * g[i]);
        let d: Vec<DVec3> = (0..3)
            .map(|v| (frame(&qp)[v] - frame(&qm)[v]) / (2.0 * h))
            .collect();
        assert!((d[0] - (f[1] * k[0] + f[2] * k[1])).length() < 1e-8);
        assert!((d[1] + f[0] * k[0]).length() < 1e-8);
        assert!((d[2] + f[0] * k[1]).length() < 1e-8);
    }
}
