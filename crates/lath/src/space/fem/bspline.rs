//! Uniform clamped B-splines on `[0, 1]` and Gauss-Legendre quadrature.
//!
//! The knot vector of degree `p` with `E` spans is `0` repeated `p + 1` times, the interior
//! knots `i / E` (`0 < i < E`) and `1` repeated `p + 1` times: `E + p` basis functions, the
//! curve interpolates its first and last control points, and on span `e` (`e / E <= u <=
//! (e + 1) / E`) only the basis functions `e ..= e + p` are non-zero.

/// A uniform clamped B-spline basis.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Basis {
    /// Degree `p`.
    pub degree: usize,
    /// Number of spans `E`.
    pub elements: usize,
    knots: Vec<f64>,
}

impl Basis {
    /// The basis of degree `degree` with `elements` uniform spans.
    pub fn new(degree: usize, elements: usize) -> Self {
        let mut knots = vec![0.0; degree + 1];
        knots.extend((1..elements).map(|i| i as f64 / elements as f64));
        knots.extend(std::iter::repeat_n(1.0, degree + 1));
        Basis {
            degree,
            elements,
            knots,
        }
    }

    /// Number of basis functions, `E + p`.
    pub fn count(&self) -> usize {
        self.elements + self.degree
    }

    /// The span containing `u` (the last span for `u = 1`).
    pub fn span(&self, u: f64) -> usize {
        ((u.clamp(0.0, 1.0) * self.elements as f64).floor() as usize).min(self.elements - 1)
    }

    /// `ders[k][j]`: the `k`-th derivative (`k <= n`) at `u` of basis function `e + j`
    /// (`j <= p`), `e` the span (The NURBS Book, algorithm A2.3). Derivatives above the degree
    /// are zero.
    pub fn ders(&self, e: usize, u: f64, n: usize) -> Vec<Vec<f64>> {
        let p = self.degree;
        let i = e + p;
        let kn = &self.knots;
        let mut ndu = vec![vec![0.0; p + 1]; p + 1];
        let mut left = vec![0.0; p + 1];
        let mut right = vec![0.0; p + 1];
        ndu[0][0] = 1.0;
        for j in 1..=p {
            left[j] = u - kn[i + 1 - j];
            right[j] = kn[i + j] - u;
            let mut saved = 0.0;
            for r in 0..j {
                ndu[j][r] = right[r + 1] + left[j - r];
                let temp = ndu[r][j - 1] / ndu[j][r];
                ndu[r][j] = saved + right[r + 1] * temp;
                saved = left[j - r] * temp;
            }
            ndu[j][j] = saved;
        }
        let mut ders = vec![vec![0.0; p + 1]; n + 1];
        for j in 0..=p {
            ders[0][j] = ndu[j][p];
        }
        let nd = n.min(p);
        let (p_i, nd_i) = (p as isize, nd as isize);
        let mut a = [vec![0.0; p + 1], vec![0.0; p + 1]];
        for r in 0..=p_i {
            let (mut s1, mut s2) = (0usize, 1usize);
            a[0][0] = 1.0;
            for k in 1..=nd_i {
                let mut d = 0.0;
                let rk = r - k;
                let pk = p_i - k;
                if r >= k {
                    a[s2][0] = a[s1][0] / ndu[(pk + 1) as usize][rk as usize];
                    d = a[s2][0] * ndu[rk as usize][pk as usize];
                }
                let j1 = if rk >= -1 { 1 } else { -rk };
                let j2 = if r - 1 <= pk { k - 1 } else { p_i - r };
                for j in j1..=j2 {
                    a[s2][j as usize] = (a[s1][j as usize] - a[s1][(j - 1) as usize])
                        / ndu[(pk + 1) as usize][(rk + j) as usize];
                    d += a[s2][j as usize] * ndu[(rk + j) as usize][pk as usize];
                }
                if r <= pk {
                    a[s2][k as usize] =
                        -a[s1][(k - 1) as usize] / ndu[(pk + 1) as usize][r as usize];
                    d += a[s2][k as usize] * ndu[r as usize][pk as usize];
                }
                ders[k as usize][r as usize] = d;
                std::mem::swap(&mut s1, &mut s2);
            }
        }
        let mut f = p as f64;
        for (k, row) in ders.iter_mut().enumerate().take(nd + 1).skip(1) {
            for v in row.iter_mut() {
                *v *= f;
            }
            f *= (p - k) as f64;
        }
        ders
    }
}

/// Gauss-Legendre nodes and weights on `[0, 1]` (`n` points, exact for degree `2n - 1`).
pub(crate) fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        // Newton on P_n from the Chebyshev-like first guess.
        let mut t = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, t);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * t * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 { 1.0 } else { p1 };
            let pm = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (t * pn - pm) / (t * t - 1.0);
            let dt = pn / dp;
            t -= dt;
            if dt.abs() < 1e-16 {
                break;
            }
        }
        x[n - 1 - i] = 0.5 * (1.0 + t);
        w[n - 1 - i] = 1.0 / ((1.0 - t * t) * dp * dp);
    }
    (x, w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partition_of_unity_and_derivatives() {
        for p in 3..=5 {
            let b = Basis::new(p, 7);
            for &u in &[0.0, 0.03, 0.5, 0.77, 1.0] {
                let e = b.span(u);
                let d = b.ders(e, u, 4);
                let s: f64 = d[0].iter().sum();
                assert!((s - 1.0).abs() < 1e-14);
                for row in &d[1..] {
                    assert!(row.iter().sum::<f64>().abs() < 1e-9, "{row:?}");
                }
                // finite-difference check of the first derivative
                let hh = 1e-6;
                let (a, c) = (
                    (u - hh).max(e as f64 / 7.0),
                    (u + hh).min((e + 1) as f64 / 7.0),
                );
                let (da, dc) = (b.ders(e, a, 0), b.ders(e, c, 0));
                for j in 0..=p {
                    let fd = (dc[0][j] - da[0][j]) / (c - a);
                    let mid = 0.5 * (d[1][j] + b.ders(e, 0.5 * (a + c), 1)[1][j]);
                    assert!((fd - mid).abs() < 1e-3 * (1.0 + fd.abs()), "p {p} u {u}");
                }
            }
        }
    }

    #[test]
    fn gauss_exactness() {
        let (x, w) = gauss_legendre(5);
        let i: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(9)).sum();
        assert!((i - 0.1).abs() < 1e-15);
    }
}
