//! Forward-mode derivatives for the span march and the pin conditions: a scalar trait over
//! `f64` and first-order dual numbers `D<G>` (value and gradient in `G` local variables).

use std::ops::{Add, Mul, Neg, Sub};

/// The arithmetic the span equations need.
pub(crate) trait Scalar:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// A constant.
    fn c(v: f64) -> Self;
    /// Times a constant.
    fn s(self, k: f64) -> Self;
}

impl Scalar for f64 {
    fn c(v: f64) -> f64 {
        v
    }
    fn s(self, k: f64) -> f64 {
        self * k
    }
}

/// A value with its gradient in `G` local variables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct D<const G: usize> {
    pub v: f64,
    pub g: [f64; G],
}

impl<const G: usize> D<G> {
    /// The local variable `i` with value `v`.
    pub fn var(v: f64, i: usize) -> Self {
        let mut d = Self::c(v);
        d.g[i] = 1.0;
        d
    }
}

impl<const G: usize> Scalar for D<G> {
    fn c(v: f64) -> Self {
        D { v, g: [0.0; G] }
    }
    fn s(mut self, k: f64) -> Self {
        self.v *= k;
        for a in self.g.iter_mut() {
            *a *= k;
        }
        self
    }
}

impl<const G: usize> Add for D<G> {
    type Output = Self;
    fn add(mut self, o: Self) -> Self {
        self.v += o.v;
        for (a, b) in self.g.iter_mut().zip(&o.g) {
            *a += b;
        }
        self
    }
}

impl<const G: usize> Sub for D<G> {
    type Output = Self;
    fn sub(mut self, o: Self) -> Self {
        self.v -= o.v;
        for (a, b) in self.g.iter_mut().zip(&o.g) {
            *a -= b;
        }
        self
    }
}

impl<const G: usize> Neg for D<G> {
    type Output = Self;
    fn neg(self) -> Self {
        self.s(-1.0)
    }
}

impl<const G: usize> Mul for D<G> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let mut g = [0.0; G];
        for (i, gi) in g.iter_mut().enumerate() {
            *gi = self.g[i] * o.v + self.v * o.g[i];
        }
        D { v: self.v * o.v, g }
    }
}

/// A 3-vector of scalars.
pub(crate) type V3<S> = [S; 3];

pub(crate) fn dot<S: Scalar>(a: &V3<S>, b: &V3<S>) -> S {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn cross<S: Scalar>(a: &V3<S>, b: &V3<S>) -> V3<S> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
