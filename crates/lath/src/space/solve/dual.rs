//! First-order dual numbers over the local variables of one collocation node or one end: the
//! natural curvature derivatives `k^(j)`, the quaternion and the force.

use std::ops::{Add, Mul, Neg, Sub};

/// Index of `k^(j)_a` (`a = 0, 1`) among the local variables, `j <= 2 MAX_ORDER + 1`.
pub(super) fn kv(j: usize, a: usize) -> usize {
    2 * j + a
}
/// First local quaternion variable.
pub(super) const QV: usize = 2 * (2 * crate::MAX_ORDER + 2);
/// First local force variable.
pub(super) const FV: usize = QV + 4;
/// Number of local variables.
pub(super) const NL: usize = FV + 3;

/// A value with its gradient in the local variables.
#[derive(Clone, Copy, Debug)]
pub(super) struct D {
    pub v: f64,
    pub g: [f64; NL],
}

impl D {
    pub fn c(v: f64) -> D {
        D { v, g: [0.0; NL] }
    }
    pub fn var(v: f64, i: usize) -> D {
        let mut d = D::c(v);
        d.g[i] = 1.0;
        d
    }
}

impl Add for D {
    type Output = D;
    fn add(mut self, o: D) -> D {
        self.v += o.v;
        for (a, b) in self.g.iter_mut().zip(&o.g) {
            *a += b;
        }
        self
    }
}

impl Sub for D {
    type Output = D;
    fn sub(mut self, o: D) -> D {
        self.v -= o.v;
        for (a, b) in self.g.iter_mut().zip(&o.g) {
            *a -= b;
        }
        self
    }
}

impl Neg for D {
    type Output = D;
    fn neg(mut self) -> D {
        self.v = -self.v;
        for a in self.g.iter_mut() {
            *a = -*a;
        }
        self
    }
}

impl Mul for D {
    type Output = D;
    fn mul(self, o: D) -> D {
        let mut g = [0.0; NL];
        for (i, gi) in g.iter_mut().enumerate() {
            *gi = self.g[i] * o.v + self.v * o.g[i];
        }
        D { v: self.v * o.v, g }
    }
}

impl Mul<f64> for D {
    type Output = D;
    fn mul(mut self, s: f64) -> D {
        self.v *= s;
        for a in self.g.iter_mut() {
            *a *= s;
        }
        self
    }
}

/// A vector of duals.
pub(super) type V = [D; 3];

pub(super) fn dot(a: &V, b: &V) -> D {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a . b` with `b` constant.
pub(super) fn dotc(a: &V, b: crate::space::DVec3) -> D {
    a[0] * b.x + a[1] * b.y + a[2] * b.z
}
