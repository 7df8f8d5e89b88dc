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

/// A value with its gradient in the local variables (`G = NL`), or a plain value (`G = 0`:
/// residuals without the Jacobian cost no gradient arithmetic).
#[derive(Clone, Copy, Debug)]
pub(super) struct D<const G: usize = NL> {
    pub v: f64,
    pub g: [f64; G],
}

impl<const G: usize> D<G> {
    pub fn c(v: f64) -> Self {
        D { v, g: [0.0; G] }
    }
    /// The local variable `i` (a constant when gradients are not carried).
    pub fn var(v: f64, i: usize) -> Self {
        let mut d = Self::c(v);
        if let Some(gi) = d.g.get_mut(i) {
            *gi = 1.0;
        }
        d
    }
}

impl<const G: usize> Add for D<G> {
    type Output = D<G>;
    fn add(mut self, o: D<G>) -> D<G> {
        self.v += o.v;
        for (a, b) in self.g.iter_mut().zip(&o.g) {
            *a += b;
        }
        self
    }
}

impl<const G: usize> Sub for D<G> {
    type Output = D<G>;
    fn sub(mut self, o: D<G>) -> D<G> {
        self.v -= o.v;
        for (a, b) in self.g.iter_mut().zip(&o.g) {
            *a -= b;
        }
        self
    }
}

impl<const G: usize> Neg for D<G> {
    type Output = D<G>;
    fn neg(mut self) -> D<G> {
        self.v = -self.v;
        for a in self.g.iter_mut() {
            *a = -*a;
        }
        self
    }
}

impl<const G: usize> Mul for D<G> {
    type Output = D<G>;
    fn mul(self, o: D<G>) -> D<G> {
        let mut g = [0.0; G];
        for (i, gi) in g.iter_mut().enumerate() {
            *gi = self.g[i] * o.v + self.v * o.g[i];
        }
        D { v: self.v * o.v, g }
    }
}

impl<const G: usize> Mul<f64> for D<G> {
    type Output = D<G>;
    fn mul(mut self, s: f64) -> D<G> {
        self.v *= s;
        for a in self.g.iter_mut() {
            *a *= s;
        }
        self
    }
}

/// A vector of duals.
pub(super) type V<const G: usize = NL> = [D<G>; 3];

pub(super) fn dot<const G: usize>(a: &V<G>, b: &V<G>) -> D<G> {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a . b` with `b` constant.
pub(super) fn dotc<const G: usize>(a: &V<G>, b: crate::space::DVec3) -> D<G> {
    a[0] * b.x + a[1] * b.y + a[2] * b.z
}
