//! Second-order forward automatic differentiation: a value with its gradient and Hessian
//! with respect to `N` independent variables (hyper-dual numbers).
//!
//! The finite element assembly evaluates the energy density, the torque load and the end
//! conditions as functions of the local derivatives `r, r', r'', r'''` at a point; carrying the
//! exact first and second derivatives gives the exact Newton (KKT) matrix.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A value `v`, its gradient `g` and its Hessian `h` with respect to `N` variables.
#[derive(Clone, Copy, Debug)]
pub(crate) struct D2<const N: usize> {
    pub v: f64,
    pub g: [f64; N],
    pub h: [[f64; N]; N],
}

impl<const N: usize> D2<N> {
    /// A constant.
    pub fn constant(v: f64) -> Self {
        D2 {
            v,
            g: [0.0; N],
            h: [[0.0; N]; N],
        }
    }

    /// The `i`-th independent variable with value `v`.
    pub fn var(v: f64, i: usize) -> Self {
        let mut d = Self::constant(v);
        d.g[i] = 1.0;
        d
    }

    /// `f(self)` given `f`, `f'` and `f''` at `self.v`.
    fn chain(self, f: f64, df: f64, ddf: f64) -> Self {
        let mut r = Self::constant(f);
        for i in 0..N {
            r.g[i] = df * self.g[i];
            for j in 0..N {
                r.h[i][j] = df * self.h[i][j] + ddf * self.g[i] * self.g[j];
            }
        }
        r
    }

    /// Square root.
    pub fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, 0.5 / s, -0.25 / (s * self.v))
    }

    /// Reciprocal.
    pub fn recip(self) -> Self {
        let r = 1.0 / self.v;
        self.chain(r, -r * r, 2.0 * r * r * r)
    }
}

impl<const N: usize> Add for D2<N> {
    type Output = Self;
    fn add(mut self, o: Self) -> Self {
        self.v += o.v;
        for i in 0..N {
            self.g[i] += o.g[i];
            for j in 0..N {
                self.h[i][j] += o.h[i][j];
            }
        }
        self
    }
}

impl<const N: usize> Neg for D2<N> {
    type Output = Self;
    fn neg(self) -> Self {
        self * -1.0
    }
}

impl<const N: usize> Sub for D2<N> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}

impl<const N: usize> Mul<f64> for D2<N> {
    type Output = Self;
    fn mul(mut self, c: f64) -> Self {
        self.v *= c;
        for i in 0..N {
            self.g[i] *= c;
            for j in 0..N {
                self.h[i][j] *= c;
            }
        }
        self
    }
}

impl<const N: usize> Mul for D2<N> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let mut r = Self::constant(self.v * o.v);
        for i in 0..N {
            r.g[i] = self.v * o.g[i] + o.v * self.g[i];
            for j in 0..N {
                r.h[i][j] = self.v * o.h[i][j]
                    + o.v * self.h[i][j]
                    + self.g[i] * o.g[j]
                    + o.g[i] * self.g[j];
            }
        }
        r
    }
}

impl<const N: usize> Div for D2<N> {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, o: Self) -> Self {
        self * o.recip()
    }
}

/// A 3-vector of hyper-dual numbers.
pub(crate) type V3<const N: usize> = [D2<N>; 3];

/// `a . b`.
pub(crate) fn dot<const N: usize>(a: &V3<N>, b: &V3<N>) -> D2<N> {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a x b`.
pub(crate) fn cross<const N: usize>(a: &V3<N>, b: &V3<N>) -> V3<N> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `s a`.
pub(crate) fn scale<const N: usize>(s: D2<N>, a: &V3<N>) -> V3<N> {
    [s * a[0], s * a[1], s * a[2]]
}

/// `a + b`.
pub(crate) fn add<const N: usize>(a: &V3<N>, b: &V3<N>) -> V3<N> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_a_quotient() {
        // f(x, y) = sqrt(x) / y at (4, 2): f = 1, fx = 1/8, fy = -1/2,
        // fxx = -1/64, fxy = -1/16, fyy = 1/2.
        let x = D2::<2>::var(4.0, 0);
        let y = D2::<2>::var(2.0, 1);
        let f = x.sqrt() / y;
        let want = [1.0, 0.125, -0.5, -1.0 / 64.0, -0.0625, 0.5];
        let got = [f.v, f.g[0], f.g[1], f.h[0][0], f.h[0][1], f.h[1][1]];
        for (a, b) in got.iter().zip(want) {
            assert!((a - b).abs() < 1e-15, "{got:?}");
        }
        assert_eq!(f.h[0][1], f.h[1][0]);
    }
}
