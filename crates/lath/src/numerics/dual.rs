//! Forward-mode automatic differentiation: the [`Scalar`] arithmetic shared by plain values and
//! dual numbers, the first-order [`Dual`] (value and gradient) and the second-order [`Dual2`]
//! (value, gradient and Hessian), with 3-vectors of them.
//!
//! A first-order dual `a + sum_i a_i eps_i` (`eps_i eps_j = 0`) carries the gradient of `a`
//! with respect to `G` independent variables:
//!
//! ```text
//! (a, a') + (b, b') = (a + b, a' + b'),   (a, a') (b, b') = (a b, a' b + a b'),
//! (a, a') k = (a k, a' k)
//! ```
//!
//! `G = 0` is a plain value: the residual-only evaluations of the solvers run the same code as
//! their Jacobians without any gradient arithmetic. A second-order dual adds the Hessian,
//! `(a b)'' = a b'' + b a'' + a' b'^T + b' a'^T` and, for `f(a)`,
//! `f(a)'' = f'(a) a'' + f''(a) a' a'^T`.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic the solvers' local equations need, implemented by `f64`, [`Dual`] and
/// [`Dual2`].
pub(crate) trait Scalar:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// A constant.
    fn c(v: f64) -> Self;
    /// Times a constant, `self k`.
    fn s(self, k: f64) -> Self;
}

impl Scalar for f64 {
    #[inline]
    fn c(v: f64) -> f64 {
        v
    }
    #[inline]
    fn s(self, k: f64) -> f64 {
        self * k
    }
}

/// A value `v` with its gradient `g` in `G` variables (`G = 0`: a plain value).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Dual<const G: usize> {
    pub v: f64,
    pub g: [f64; G],
}

impl<const G: usize> Dual<G> {
    /// The variable `i` with value `v` (a constant when `i >= G`, so that `G = 0` carries no
    /// gradient).
    #[inline]
    pub fn var(v: f64, i: usize) -> Self {
        let mut d = Self::c(v);
        if let Some(gi) = d.g.get_mut(i) {
            *gi = 1.0;
        }
        d
    }

    /// Reciprocal: `(1 / a)' = -a' / a^2`.
    #[inline]
    pub fn recip(self) -> Self {
        let r = 1.0 / self.v;
        Dual {
            v: r,
            g: self.g.map(|gi| -gi * r * r),
        }
    }
}

impl<const G: usize> Scalar for Dual<G> {
    #[inline]
    fn c(v: f64) -> Self {
        Dual { v, g: [0.0; G] }
    }
    #[inline]
    fn s(self, k: f64) -> Self {
        self * k
    }
}

impl<const G: usize> Add for Dual<G> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self.v += o.v;
        for (a, b) in self.g.iter_mut().zip(&o.g) {
            *a += b;
        }
        self
    }
}

impl<const G: usize> Sub for Dual<G> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        self.v -= o.v;
        for (a, b) in self.g.iter_mut().zip(&o.g) {
            *a -= b;
        }
        self
    }
}

impl<const G: usize> Neg for Dual<G> {
    type Output = Self;
    #[inline]
    fn neg(mut self) -> Self {
        self.v = -self.v;
        for a in self.g.iter_mut() {
            *a = -*a;
        }
        self
    }
}

impl<const G: usize> Mul for Dual<G> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut g = [0.0; G];
        for (i, gi) in g.iter_mut().enumerate() {
            *gi = self.g[i] * o.v + self.v * o.g[i];
        }
        Dual { v: self.v * o.v, g }
    }
}

impl<const G: usize> Mul<f64> for Dual<G> {
    type Output = Self;
    #[inline]
    fn mul(mut self, k: f64) -> Self {
        self.v *= k;
        for a in self.g.iter_mut() {
            *a *= k;
        }
        self
    }
}

/// A value `v`, its gradient `g` and its Hessian `h` in `N` variables (hyper-dual numbers).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Dual2<const N: usize> {
    pub v: f64,
    pub g: [f64; N],
    pub h: [[f64; N]; N],
}

impl<const N: usize> Dual2<N> {
    /// The variable `i` with value `v`.
    #[inline]
    pub fn var(v: f64, i: usize) -> Self {
        let mut d = Self::c(v);
        d.g[i] = 1.0;
        d
    }

    /// `f(self)` given `f`, `f'` and `f''` at `self.v`.
    #[inline]
    fn chain(self, f: f64, df: f64, ddf: f64) -> Self {
        let mut r = Self::c(f);
        for i in 0..N {
            r.g[i] = df * self.g[i];
            for j in 0..N {
                r.h[i][j] = df * self.h[i][j] + ddf * self.g[i] * self.g[j];
            }
        }
        r
    }

    /// Square root: `f' = 1 / (2 sqrt v)`, `f'' = -1 / (4 v sqrt v)`.
    pub fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, 0.5 / s, -0.25 / (s * self.v))
    }

    /// Reciprocal: `f' = -1 / v^2`, `f'' = 2 / v^3`.
    pub fn recip(self) -> Self {
        let r = 1.0 / self.v;
        self.chain(r, -r * r, 2.0 * r * r * r)
    }
}

impl<const N: usize> Scalar for Dual2<N> {
    #[inline]
    fn c(v: f64) -> Self {
        Dual2 {
            v,
            g: [0.0; N],
            h: [[0.0; N]; N],
        }
    }
    #[inline]
    fn s(self, k: f64) -> Self {
        self * k
    }
}

impl<const N: usize> Add for Dual2<N> {
    type Output = Self;
    #[inline]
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

impl<const N: usize> Neg for Dual2<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self * -1.0
    }
}

impl<const N: usize> Sub for Dual2<N> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}

impl<const N: usize> Mul<f64> for Dual2<N> {
    type Output = Self;
    #[inline]
    fn mul(mut self, k: f64) -> Self {
        self.v *= k;
        for i in 0..N {
            self.g[i] *= k;
            for j in 0..N {
                self.h[i][j] *= k;
            }
        }
        self
    }
}

impl<const N: usize> Mul for Dual2<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut r = Self::c(self.v * o.v);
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

impl<const N: usize> Div for Dual2<N> {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, o: Self) -> Self {
        self * o.recip()
    }
}

/// A 3-vector of scalars.
pub(crate) type V3<S> = [S; 3];

/// `a . b`.
#[inline]
pub(crate) fn dot<S: Scalar>(a: &V3<S>, b: &V3<S>) -> S {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a . b` with `b` constant.
#[inline]
pub(crate) fn dotc<S: Scalar>(a: &V3<S>, b: crate::space::DVec3) -> S {
    a[0].s(b.x) + a[1].s(b.y) + a[2].s(b.z)
}

/// `a x b`.
#[inline]
pub(crate) fn cross<S: Scalar>(a: &V3<S>, b: &V3<S>) -> V3<S> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `s a`.
#[inline]
pub(crate) fn scale<S: Scalar>(s: S, a: &V3<S>) -> V3<S> {
    [s * a[0], s * a[1], s * a[2]]
}

/// `a + b`.
#[inline]
pub(crate) fn add<S: Scalar>(a: &V3<S>, b: &V3<S>) -> V3<S> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// A constant vector.
#[inline]
pub(crate) fn constant<S: Scalar>(v: crate::space::DVec3) -> V3<S> {
    [S::c(v.x), S::c(v.y), S::c(v.z)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_a_quotient() {
        // f(x, y) = sqrt(x) / y at (4, 2): f = 1, fx = 1/8, fy = -1/2,
        // fxx = -1/64, fxy = -1/16, fyy = 1/2.
        let x = Dual2::<2>::var(4.0, 0);
        let y = Dual2::<2>::var(2.0, 1);
        let f = x.sqrt() / y;
        let want = [1.0, 0.125, -0.5, -1.0 / 64.0, -0.0625, 0.5];
        let got = [f.v, f.g[0], f.g[1], f.h[0][0], f.h[0][1], f.h[1][1]];
        for (a, b) in got.iter().zip(want) {
            assert!((a - b).abs() < 1e-15, "{got:?}");
        }
        assert_eq!(f.h[0][1], f.h[1][0]);
    }

    #[test]
    fn first_order_products_and_plain_values() {
        // f(x, y) = x y - 3 x at (2, 5): f = 4, fx = y - 3 = 2, fy = x = 2.
        let (x, y) = (Dual::<2>::var(2.0, 0), Dual::<2>::var(5.0, 1));
        let f = x * y - x.s(3.0);
        assert_eq!((f.v, f.g), (4.0, [2.0, 2.0]));
        // without gradients: the same value
        let p = Dual::<0>::var(2.0, 0) * Dual::<0>::var(5.0, 1) - Dual::<0>::var(2.0, 0) * 3.0;
        assert_eq!(p.v, 4.0);
        let v = [x, y, -x];
        assert_eq!(dotc(&v, crate::space::DVec3::new(1.0, 2.0, 3.0)).v, 6.0);
        assert_eq!(dot(&v, &cross(&v, &v)).v, 0.0);
    }
}
