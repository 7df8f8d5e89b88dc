//! The solved B-spline curve, reparametrised by arc length.

use super::bspline::{gauss_legendre, Basis};
use super::ends::perpendiculars;
use crate::space::{DVec3, SpaceCurve, SpaceState};
use crate::Energy;

/// Frame stations per span for the transported natural frame.
const SUB: usize = 8;

/// A B-spline curve `r(u)`, `u in [0, 1]`, from [`solve`](super::solve), evaluated by arc
/// length.
///
/// [`SpaceCurve::eval`] at `s` finds the parameter `u` with `s_true(u) = s * S / L`, where
/// `s_true(u) = integral_0^u |r'| du` (8-point Gauss-Legendre per span, Newton for the inverse)
/// and `S = s_true(1)` the discrete curve's length (equal to `L` up to the stretch error), so
/// `eval(L)` is the end. The state's quantities come from the exact derivatives of `r(u)`
/// converted to arc length (Taylor-jet arithmetic in `u`); `K` and `X` are exact for the discrete
/// curve, `X'` (in `natural[2]` and the moment) needs `r''''` and is only meaningful for
/// degrees 4 and 5 (for degree 3 it is the within-span value, missing the jumps at the knots).
///
/// The natural frame: `M1(0) = z x T(0)` normalised (`x x T(0)` when `T(0)` is nearly along
/// `z`), so a curve in the `xy` plane has `M1` the left normal, `M2 = z` and `k1` its signed
/// curvature; it is transported by `M1' = -(M1 . T') T`, integrated by RK4 in `u` between
/// stations 8 per span apart and re-orthogonalised. `natural[j]` is filled for `j <= 2`
/// (`k`, `k'`, `k''`), later entries are 0. The moment is the constitutive one, paper eq. 26
/// plus the torque: `M = beta (K x X - T x X') + mu T` (DES; DES-alt adds
/// `2 beta kappa^2 T x K`; the elastica has `beta T x K + mu T`).
#[derive(Clone, Debug, PartialEq)]
pub struct FemCurve {
    basis: Basis,
    ctrl: Vec<DVec3>,
    length: f64,
    stiffness: f64,
    energy: Energy,
    torque: f64,
    arc: Vec<f64>,
    stations: Vec<DVec3>,
}

type Jet = [f64; 4];

fn jmul(a: &Jet, b: &Jet) -> Jet {
    let mut c = [0.0; 4];
    for i in 0..4 {
        for j in 0..4 - i {
            c[i + j] += a[i] * b[j];
        }
    }
    c
}

fn jrsqrt(a: &Jet) -> Jet {
    // g = a^(-1/2): g0 = a0^(-1/2), and g' = -(1/2) g a'/a gives the recurrence
    // a0 k g_k = -sum_{j=1..k} a_j g_{k-j} ((k - j) + j/2)
    let mut g = [0.0; 4];
    g[0] = 1.0 / a[0].sqrt();
    for k in 1..4 {
        let mut s = 0.0;
        for j in 1..=k {
            s += a[j] * g[k - j] * ((k - j) as f64 + 0.5 * j as f64);
        }
        g[k] = -s / (a[0] * k as f64);
    }
    g
}

fn jder(a: &Jet) -> Jet {
    [a[1], 2.0 * a[2], 3.0 * a[3], 0.0]
}

type VJet = [Jet; 3];

fn vdot(a: &VJet, b: &VJet) -> Jet {
    let mut s = [0.0; 4];
    for d in 0..3 {
        let p = jmul(&a[d], &b[d]);
        for k in 0..4 {
            s[k] += p[k];
        }
    }
    s
}

fn val(a: &VJet) -> DVec3 {
    DVec3::new(a[0][0], a[1][0], a[2][0])
}

/// `T`, `T_s`, `T_ss`, `T_sss` at a point from `d[k] = d^k r/du^k`, `k = 1..=4`.
fn tangent_derivs(d: &[DVec3; 5]) -> [DVec3; 4] {
    let mut a: VJet = [[0.0; 4]; 3];
    let mut fact = 1.0;
    for j in 0..4 {
        if j > 0 {
            fact *= j as f64;
        }
        for c in 0..3 {
            a[c][j] = d[j + 1][c] / fact;
        }
    }
    let w = jrsqrt(&vdot(&a, &a));
    let mut out = [DVec3::ZERO; 4];
    let mut t: VJet = [jmul(&w, &a[0]), jmul(&w, &a[1]), jmul(&w, &a[2])];
    for o in out.iter_mut() {
        *o = val(&t);
        t = [
            jmul(&w, &jder(&t[0])),
            jmul(&w, &jder(&t[1])),
            jmul(&w, &jder(&t[2])),
        ];
    }
    out
}

impl FemCurve {
    pub(crate) fn new(
        basis: Basis,
        ctrl: Vec<DVec3>,
        length: f64,
        stiffness: f64,
        energy: Energy,
        torque: f64,
    ) -> Self {
        let mut c = FemCurve {
            basis,
            ctrl,
            length,
            stiffness,
            energy,
            torque,
            arc: Vec::new(),
            stations: Vec::new(),
        };
        let ne = c.basis.elements;
        let mut arc = vec![0.0];
        for e in 0..ne {
            let (u0, u1) = (e as f64 / ne as f64, (e + 1) as f64 / ne as f64);
            arc.push(arc[e] + c.arc_between(u0, u1));
        }
        c.arc = arc;
        // natural frame stations
        let t0 = c.derivatives(0.0)[1].normalize();
        let a = if t0.z.abs() < 0.9 { DVec3::Z } else { DVec3::X };
        let mut m = a.cross(t0).normalize();
        if !m.is_finite() {
            m = perpendiculars(t0)[0];
        }
        let nst = ne * SUB;
        let mut st = Vec::with_capacity(nst + 1);
        st.push(m);
        for i in 0..nst {
            let (u0, u1) = (i as f64 / nst as f64, (i + 1) as f64 / nst as f64);
            m = c.transport(m, u0, u1);
            st.push(m);
        }
        c.stations = st;
        c
    }

    /// `dM1/du = -(M1 . T_u) T`.
    fn frame_rate(&self, m: DVec3, u: f64) -> DVec3 {
        let d = self.derivatives(u);
        let (a, b) = (d[1], d[2]);
        let v = a.length();
        let t = a / v;
        let tu = b / v - a * (a.dot(b) / (v * v * v));
        -t * m.dot(tu)
    }

    /// One RK4 step of the frame transport from `u0` to `u1`, re-orthonormalised.
    fn transport(&self, m: DVec3, u0: f64, u1: f64) -> DVec3 {
        let h = u1 - u0;
        let k1 = self.frame_rate(m, u0);
        let k2 = self.frame_rate(m + k1 * (0.5 * h), u0 + 0.5 * h);
        let k3 = self.frame_rate(m + k2 * (0.5 * h), u0 + 0.5 * h);
        let k4 = self.frame_rate(m + k3 * h, u1);
        let m = m + (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (h / 6.0);
        let t = self.derivatives(u1)[1].normalize();
        (m - t * m.dot(t)).normalize()
    }

    fn arc_between(&self, u0: f64, u1: f64) -> f64 {
        let (x, w) = gauss_legendre(8);
        x.iter()
            .zip(&w)
            .map(|(x, w)| w * self.derivatives(u0 + (u1 - u0) * x)[1].length())
            .sum::<f64>()
            * (u1 - u0)
    }

    /// The B-spline degree.
    pub fn degree(&self) -> usize {
        self.basis.degree
    }

    /// The number of spans (elements).
    pub fn elements(&self) -> usize {
        self.basis.elements
    }

    /// The control points (`elements + degree` of them).
    pub fn control_points(&self) -> &[DVec3] {
        &self.ctrl
    }

    /// `d^k r/du^k` at the parameter `u` (clamped to `[0, 1]`), `k = 0..=4`.
    pub fn derivatives(&self, u: f64) -> [DVec3; 5] {
        let u = u.clamp(0.0, 1.0);
        let e = self.basis.span(u);
        let ders = self.basis.ders(e, u, 4);
        let mut d = [DVec3::ZERO; 5];
        for (k, dk) in d.iter_mut().enumerate() {
            for (j, b) in ders[k].iter().enumerate() {
                *dk += self.ctrl[e + j] * *b;
            }
        }
        d
    }

    /// The position at the parameter `u`.
    pub fn point_at(&self, u: f64) -> DVec3 {
        self.derivatives(u)[0]
    }

    /// The discrete curve's own arc length `S = integral_0^1 |r'| du`.
    pub fn arc_length(&self) -> f64 {
        self.arc[self.arc.len() - 1]
    }

    /// The parameter `u` at arc length `s` (scaled so that `s = L` is the end, see the type
    /// docs).
    pub fn parameter(&self, s: f64) -> f64 {
        let ne = self.basis.elements;
        let target = (s / self.length).clamp(0.0, 1.0) * self.arc_length();
        let e = match self.arc.binary_search_by(|a| a.total_cmp(&target)) {
            Ok(i) => return i as f64 / ne as f64,
            Err(i) => i.clamp(1, ne) - 1,
        };
        let (u0, h) = (e as f64 / ne as f64, 1.0 / ne as f64);
        let (a0, a1) = (self.arc[e], self.arc[e + 1]);
        let mut u = u0 + h * (target - a0) / (a1 - a0);
        for _ in 0..8 {
            let g = a0 + self.arc_between(u0, u) - target;
            let du = g / self.derivatives(u)[1].length();
            u = (u - du).clamp(u0, u0 + h);
            if du.abs() < 1e-15 {
                break;
            }
        }
        u
    }

    /// The state at the parameter `u` (`s` from the arc length).
    pub fn state_at(&self, u: f64) -> SpaceState {
        let u = u.clamp(0.0, 1.0);
        let ne = self.basis.elements;
        let e = self.basis.span(u);
        let s = (self.arc[e] + self.arc_between(e as f64 / ne as f64, u)) * self.length
            / self.arc_length();
        let d = self.derivatives(u);
        let [t, k, tss, tsss] = tangent_derivs(&d);
        let x = tss + t * k.length_squared();
        let xs = tsss + t * (2.0 * k.dot(tss)) + k * k.length_squared();
        let nst = self.stations.len() - 1;
        let i = ((u * nst as f64).floor() as usize).min(nst - 1);
        let ui = i as f64 / nst as f64;
        let m1 = if u > ui {
            self.transport(self.stations[i], ui, u)
        } else {
            self.stations[i]
        };
        let m2 = t.cross(m1);
        let mut natural = [[0.0; 2]; crate::N_DERIV];
        natural[0] = [k.dot(m1), k.dot(m2)];
        natural[1] = [x.dot(m1), x.dot(m2)];
        natural[2] = [xs.dot(m1), xs.dot(m2)];
        let beta = self.stiffness;
        let moment = match self.energy {
            Energy::Order(0) => t.cross(k) * beta,
            Energy::DesAlt => {
                (k.cross(x) - t.cross(xs) + t.cross(k) * (2.0 * k.length_squared())) * beta
            }
            _ => (k.cross(x) - t.cross(xs)) * beta,
        } + t * self.torque;
        SpaceState {
            s,
            point: d[0],
            tangent: t,
            frame: [m1, m2],
            natural,
            moment,
        }
    }
}

impl SpaceCurve for FemCurve {
    fn length(&self) -> f64 {
        self.length
    }

    fn eval(&self, s: f64) -> SpaceState {
        let mut st = self.state_at(self.parameter(s));
        st.s = s.clamp(0.0, self.length);
        st
    }
}
