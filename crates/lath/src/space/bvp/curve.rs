//! The solved spatial curve: Chebyshev series of the natural curvature derivatives, the frame
//! quaternion and the position, evaluated anywhere by Clenshaw's recurrence.

use super::quat;
use super::system::{moment, At, Local, System};
use crate::numerics::{cheb, grid};
use crate::space::{DVec3, SpaceCurve, SpaceState};
use crate::{Energy, N_DERIV};

/// A spatial curve given by Chebyshev series (in `t = 2 s / L - 1`) of its scaled natural
/// curvature derivatives `k^(j)`, `j <= 2n + 1`, of its frame quaternion and of its position.
///
/// [`SpaceCurve::eval`] clamps `s` to `[0, L]`, normalises the interpolated quaternion for the
/// frame, and gives the moment by the constitutive law
/// `M = (M.T) T + E1 M2 - E2 M1` (`E = (-1)^n beta k^(2n)`, DES-alt
/// `beta (2 |k|^2 k - k'')`; `M.T` from the torque).
#[derive(Clone, Debug)]
pub struct SpaceChebCurve {
    length: f64,
    stiffness: f64,
    energy: Energy,
    /// Scaled torque.
    mu: f64,
    /// Scaled force.
    force: DVec3,
    origin: DVec3,
    /// `k[j][a]`: series of the scaled `k_a^(j)`.
    k: Vec<[Vec<f64>; 2]>,
    /// Series of the quaternion components.
    q: [Vec<f64>; 4],
    /// Series of the scaled position relative to the start.
    p: [Vec<f64>; 3],
}

/// Series of `k_a^(j)`, `j <= m`.
pub(super) fn k_series(sys: &System, z: &[f64]) -> Vec<[Vec<f64>; 2]> {
    let n = sys.nodes();
    let mut out = vec![[Vec::new(), Vec::new()]; sys.m + 1];
    for a in 0..2 {
        let mut s = sys.grid.coeffs(&z[a * n..(a + 1) * n]);
        out[sys.m][a] = s.clone();
        for j in (0..sys.m).rev() {
            s = cheb::integrate_sigma(&s);
            s[0] += z[sys.c(j, a)];
            out[j][a] = s.clone();
        }
    }
    out
}

fn q_series(sys: &System, z: &[f64]) -> [Vec<f64>; 4] {
    let n = sys.nodes();
    std::array::from_fn(|c| {
        let v: Vec<f64> = (0..n).map(|i| z[sys.q(i, c)]).collect();
        sys.grid.coeffs(&v)
    })
}

/// The truncation error estimate: the largest of the last four Chebyshev coefficients of the
/// quaternion (whose error is that of the tangent, hence of the position) and of the
/// curvature relative to `1 + max |k|`.
pub(super) fn tail_estimate(sys: &System, z: &[f64]) -> f64 {
    let n = sys.nodes();
    let tail = |a: &[f64]| grid::tail(a, a.len().saturating_sub(4));
    let q = q_series(sys, z);
    let tq = q.iter().map(|s| tail(&s[..n])).fold(0.0, f64::max);
    let k = k_series(sys, z);
    let kmax = k[0]
        .iter()
        .flat_map(|s| s.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let tk = k[0].iter().map(|s| tail(&s[..n])).fold(0.0, f64::max);
    tq.max(tk / (1.0 + kmax))
}

/// `integral_0^1 density dsigma` (scaled) on a fine Lobatto grid.
pub(super) fn strain_integral(sys: &System, z: &[f64]) -> f64 {
    let k = k_series(sys, z);
    let nf = 2 * sys.nodes() + sys.m + 2;
    let t = cheb::lobatto(nf);
    let w = cheb::clenshaw_curtis(nf);
    let ev = |j: usize, x: f64| [cheb::eval(&k[j][0], x), cheb::eval(&k[j][1], x)];
    let sq = |v: [f64; 2]| v[0] * v[0] + v[1] * v[1];
    t.iter()
        .zip(&w)
        .map(|(&x, &wt)| {
            let d = match sys.energy {
                Energy::Order(n) => sq(ev(n, x)),
                Energy::DesAlt => sq(ev(1, x)) + sq(ev(0, x)).powi(2),
            };
            0.5 * wt * d
        })
        .sum()
}

impl SpaceChebCurve {
    pub(super) fn new(sys: &System, z: &[f64], length: f64, stiffness: f64) -> SpaceChebCurve {
        let n = sys.nodes();
        let tangents: Vec<DVec3> = (0..n)
            .map(|i| quat::frame(&sys.quat(z, At::Node(i)))[0])
            .collect();
        let p = std::array::from_fn(|d| {
            let v: Vec<f64> = tangents.iter().map(|t| t[d]).collect();
            cheb::integrate_sigma(&sys.grid.coeffs(&v))
        });
        SpaceChebCurve {
            length,
            stiffness,
            energy: sys.energy,
            mu: sys.mu,
            force: sys.force(z),
            origin: sys.start_point(z) * length,
            k: k_series(sys, z),
            q: q_series(sys, z),
            p,
        }
    }
}

impl SpaceCurve for SpaceChebCurve {
    fn length(&self) -> f64 {
        self.length
    }

    fn eval(&self, s: f64) -> SpaceState {
        let l = self.length;
        let sigma = if s.is_nan() {
            0.0
        } else {
            (s / l).clamp(0.0, 1.0)
        };
        let t = 2.0 * sigma - 1.0;
        let q: [f64; 4] = std::array::from_fn(|c| cheb::eval(&self.q[c], t));
        let qn = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        let q = q.map(|v| v / qn);
        let [tan, m1, m2] = quat::frame(&q);
        let k: Vec<[f64; 2]> = self
            .k
            .iter()
            .map(|s| [cheb::eval(&s[0], t), cheb::eval(&s[1], t)])
            .collect();
        let mut natural = [[0.0; 2]; N_DERIV];
        for (j, v) in natural.iter_mut().enumerate().take(k.len()) {
            let p = l.powi(j as i32 + 1);
            *v = [k[j][0] / p, k[j][1] / p];
        }
        let loc = Local {
            k,
            q,
            f: self.force,
        };
        let mm = moment(self.energy, self.mu, &loc.dual());
        let ms = self.stiffness / l.powi(2 * self.energy.order() as i32 + 1);
        let point = self.origin
            + DVec3::new(
                cheb::eval(&self.p[0], t),
                cheb::eval(&self.p[1], t),
                cheb::eval(&self.p[2], t),
            ) * l;
        SpaceState {
            s: sigma * l,
            point,
            tangent: tan,
            frame: [m1, m2],
            natural,
            moment: DVec3::new(mm[0].v, mm[1].v, mm[2].v) * ms,
        }
    }
}
