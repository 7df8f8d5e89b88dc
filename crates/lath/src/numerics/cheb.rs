//! Chebyshev series on `[-1, 1]`: Lobatto points, values to coefficients, integration,
//! evaluation (Clenshaw) and Clenshaw-Curtis weights.
//!
//! A series is a slice `a` with `f(t) = sum_k a[k] T_k(t)`.

use std::f64::consts::PI;

/// The `n >= 2` Chebyshev-Lobatto points `t_j = -cos(pi j / (n - 1))`, ascending.
pub fn lobatto(n: usize) -> Vec<f64> {
    assert!(n >= 2, "at least two Lobatto points");
    (0..n)
        .map(|j| {
            // sin form is symmetric and exact at the middle
            let x = -(PI * j as f64 / (n - 1) as f64).cos();
            if 2 * j + 1 == n {
                0.0
            } else {
                x
            }
        })
        .collect()
}

/// The `n x n` matrix (row-major, coefficient `k` in row `k`) taking values at the `n`
/// Lobatto points to the coefficients of the interpolating polynomial of degree `n - 1`.
pub fn values_to_coeffs(n: usize) -> Vec<f64> {
    let m = (n - 1) as f64;
    let mut c = vec![0.0; n * n];
    for k in 0..n {
        for j in 0..n {
            // t_j = cos(theta_j) with theta_j = pi (n-1-j)/(n-1), T_k(t_j) = cos(k theta_j);
            // the angle is reduced exactly in integers to keep the transform at round-off.
            let r = (k * (n - 1 - j)) % (2 * (n - 1));
            let mut v = (PI * r as f64 / m).cos() * 2.0 / m;
            if j == 0 || j == n - 1 {
                v *= 0.5;
            }
            if k == 0 || k == n - 1 {
                v *= 0.5;
            }
            c[k * n + j] = v;
        }
    }
    c
}

/// Coefficients of the indefinite integral `g(t) = integral_{-1}^t f`, one longer than `a`.
pub fn integrate(a: &[f64]) -> Vec<f64> {
    let mut b = vec![0.0; a.len() + 1];
    integrate_into(a, 1.0, &mut b);
    b
}

/// The coefficients (in `t = 2 sigma - 1`) of `integral_0^sigma f`, for `sigma in [0, 1]`:
/// half the integral in `t`, which is zero at `t = -1`. One longer than `a`.
pub fn integrate_sigma(a: &[f64]) -> Vec<f64> {
    let mut b = vec![0.0; a.len() + 1];
    integrate_into(a, 0.5, &mut b);
    b
}

/// `scale` times the coefficients of `integral_{-1}^t f` into `b` (`b.len() == a.len() + 1`):
/// `b_k = scale (a_(k-1) - a_(k+1)) / (2k)` (`2 a_0` for `k = 1`, `a_k = 0` past the end) and
/// `b_0` such that `g(-1) = sum_k (-1)^k b_k = 0`.
pub fn integrate_into(a: &[f64], scale: f64, b: &mut [f64]) {
    let n = a.len();
    debug_assert_eq!(b.len(), n + 1);
    let b = &mut b[..n + 1];
    if n > 0 {
        b[1] = scale * (2.0 * a[0] - if n > 2 { a[2] } else { 0.0 }) / 2.0;
    }
    // 2 <= k <= n - 2: both neighbours inside (a loop without branches, vectorised)
    if n > 3 {
        let inner = b[2..n - 1].iter_mut().zip(&a[1..n - 2]).zip(&a[3..]);
        for (i, ((bk, prev), next)) in inner.enumerate() {
            *bk = scale * (prev - next) / (2.0 * (i + 2) as f64);
        }
    }
    for k in (n.saturating_sub(1)).max(2)..=n {
        b[k] = scale * (a[k - 1] - 0.0) / (2.0 * k as f64);
    }
    // the alternating sum in order from -0.0, as `Iterator::sum` adds (odd k negative)
    let mut sum = -0.0;
    let (pairs, rest) = b[1..].as_chunks::<2>();
    for [odd, even] in pairs {
        sum += -odd;
        sum += even;
    }
    if let [odd] = rest {
        sum += -odd;
    }
    b[0] = -sum;
}

/// Coefficients of the derivative `f'(t)`, one shorter than `a` (at least one).
pub fn differentiate(a: &[f64]) -> Vec<f64> {
    let n = a.len();
    if n <= 1 {
        return vec![0.0];
    }
    let mut d = vec![0.0; n + 1];
    for k in (0..n - 1).rev() {
        d[k] = d[k + 2] + 2.0 * (k + 1) as f64 * a[k + 1];
    }
    d[0] *= 0.5;
    d.truncate(n - 1);
    d
}

/// `f(t)` by Clenshaw's recurrence.
pub fn eval(a: &[f64], t: f64) -> f64 {
    let (a0, rest) = a
        .split_first()
        .map_or((0.0, &[][..]), |(a0, rest)| (*a0, rest));
    // b_k = a_k + 2 t b_(k+1) - b_(k+2) from the top, two steps at a time (the roles of
    // `b1` and `b2` swapped in between instead of moved)
    let (mut b1, mut b2) = (0.0, 0.0);
    let (low, pairs) = rest.as_rchunks::<2>();
    for &[lo, hi] in pairs.iter().rev() {
        b2 = hi + 2.0 * t * b1 - b2;
        b1 = lo + 2.0 * t * b2 - b1;
    }
    if let [ak] = low {
        let b0 = ak + 2.0 * t * b1 - b2;
        b2 = b1;
        b1 = b0;
    }
    a0 + t * b1 - b2
}

/// `integral_{-1}^1 f(t)^2 dt` from the coefficients, exactly:
/// `T_j T_k = (T_(j+k) + T_|j-k|) / 2` and `integral T_m = 2 / (1 - m^2)` for even `m`, `0` for
/// odd `m`.
pub fn square_integral(a: &[f64]) -> f64 {
    use wide::f64x2;
    let len = a.len();
    // e[i] = integral T_(2i) for i < len (the odd m integrate to zero)
    let long: Vec<f64>;
    let e: &[f64] = if len <= INT_EVEN.len() {
        &INT_EVEN[..len]
    } else {
        long = (0..len).map(|i| int_t(2 * i)).collect();
        &long
    };
    let mut total = 0.0;
    // The diagonal once, the pairs k < j twice; those with j - k odd (int = 0) are left out:
    // each adds a zero, which changes a sum only in the sign of a zero, and `total` (from
    // +0.0) is never -0.0, so the value is the same bits as with them (for finite
    // coefficients; a non-finite one makes the total non-finite either way). With j = 2p + r
    // and k = 2q + r (q < p): int T_(j+k) + int T_(j-k) = e[p+q+r] + e[p-q]; the rows
    // j = 2p, 2p + 1 side by side in two lanes (each row's sum in order of k; the lane of a
    // row past the end is dropped).
    for p in 0..len.div_ceil(2) {
        let j = 2 * p;
        let diag = |j: usize| {
            if j < len {
                0.5 * a[j] * (e[j] + e[0])
            } else {
                0.0
            }
        };
        let mut row = f64x2::new([diag(j), diag(j + 1)]);
        let (pairs, up, down) = (&a[..j].as_chunks::<2>().0[..p], &e[p..=j], &e[..=p]);
        for (q, ak) in pairs.iter().enumerate() {
            let int = f64x2::new([up[q], up[q + 1]]) + f64x2::splat(down[p - q]);
            row += f64x2::new(*ak) * int;
        }
        let row = row.to_array();
        total += a[j] * row[0];
        if j + 1 < len {
            total += a[j + 1] * row[1];
        }
    }
    total
}

/// `integral_{-1}^1 T_m dt`: `2 / (1 - m^2)` for even `m`, `0` for odd `m`.
const fn int_t(m: usize) -> f64 {
    if m.is_multiple_of(2) {
        2.0 / (1.0 - (m * m) as f64)
    } else {
        0.0
    }
}

/// [`int_t`] of the even `m = 2i < 256` (at `i`), computed once.
const INT_EVEN: [f64; 128] = {
    let mut t = [0.0; 128];
    let mut i = 0;
    while i < t.len() {
        t[i] = int_t(2 * i);
        i += 1;
    }
    t
};

/// The series of `p(sigma) = sum_m c[m] sigma^m` in `t = 2 sigma - 1` (`sigma = (1 + t) / 2`),
/// by Horner's rule with `t T_k = (T_(k+1) + T_|k-1|) / 2`.
pub fn from_monomials_in_sigma(c: &[f64]) -> Vec<f64> {
    let mut s = vec![0.0; c.len().max(1)];
    from_monomials_in_sigma_into(c, &mut s);
    s
}

/// [`from_monomials_in_sigma`] into `s` (`s.len() == c.len().max(1)`), in place.
pub fn from_monomials_in_sigma_into(c: &[f64], s: &mut [f64]) {
    debug_assert_eq!(s.len(), c.len().max(1));
    s.fill(0.0);
    for (deg, &cm) in c.iter().enumerate().rev() {
        // s <- s (1 + t) / 2 + cm, s of degree c.len() - 1 - deg: with t T_k from
        // T_(k-1) (all of T_0, half of the others) and from T_(k+1) (half), added to 0.0 in
        // that order, s_k <- (s_k + t_k) / 2 (the previous s_(k-1) kept, as s_k is replaced)
        let len = c.len() - 1 - deg;
        let mut below = 0.0;
        for k in 0..=len {
            let here = if k < len { s[k] } else { 0.0 };
            let mut t = 0.0;
            if k == 1 {
                t += below;
            } else if k > 1 {
                t += 0.5 * below;
            }
            if k + 1 < len {
                t += 0.5 * s[k + 1];
            }
            s[k] = 0.5 * (here + t);
            below = here;
        }
        s[0] += cm;
    }
}

/// Clenshaw-Curtis weights for the `n` Lobatto points on `[-1, 1]`: `sum w_j f(t_j)` integrates
/// polynomials of degree `< n` exactly.
pub fn clenshaw_curtis(n: usize) -> Vec<f64> {
    let c = values_to_coeffs(n);
    (0..n)
        .map(|j| {
            (0..n)
                .step_by(2)
                .map(|k| c[k * n + j] * 2.0 / (1.0 - (k * k) as f64))
                .sum()
        })
        .collect()
}

/// The largest absolute value among the last `k` coefficients, relative to the largest
/// coefficient (an estimate of the truncation error of the series).
pub fn tail(a: &[f64], k: usize) -> f64 {
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let t = a.iter().rev().take(k).fold(0.0f64, |m, v| m.max(v.abs()));
    if scale > 0.0 {
        t / scale
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The straightforward forms of [`integrate_into`], [`square_integral`],
    /// [`from_monomials_in_sigma`] and [`eval`] (as first written): the faster ones must give
    /// the same bits.
    mod reference {
        pub fn eval(a: &[f64], t: f64) -> f64 {
            let (mut b1, mut b2) = (0.0, 0.0);
            for &ak in a.iter().skip(1).rev() {
                let b0 = ak + 2.0 * t * b1 - b2;
                b2 = b1;
                b1 = b0;
            }
            a.first().copied().unwrap_or(0.0) + t * b1 - b2
        }

        pub fn integrate_into(a: &[f64], scale: f64, b: &mut [f64]) {
            let n = a.len();
            let get = |k: usize| if k < n { a[k] } else { 0.0 };
            for (k, bk) in b.iter_mut().enumerate().skip(1) {
                let prev = if k == 1 { 2.0 * get(0) } else { get(k - 1) };
                *bk = scale * (prev - get(k + 1)) / (2.0 * k as f64);
            }
            b[0] = -b
                .iter()
                .enumerate()
                .skip(1)
                .map(|(k, v)| if k % 2 == 0 { *v } else { -*v })
                .sum::<f64>();
        }

        pub fn square_integral(a: &[f64]) -> f64 {
            let int: Vec<f64> = (0..2 * a.len().max(1))
                .map(|m| {
                    if m.is_multiple_of(2) {
                        2.0 / (1.0 - (m * m) as f64)
                    } else {
                        0.0
                    }
                })
                .collect();
            let mut total = 0.0;
            for (j, aj) in a.iter().enumerate() {
                let mut row = 0.5 * aj * (int[2 * j] + int[0]);
                for (k, ak) in a[..j].iter().enumerate() {
                    row += ak * (int[j + k] + int[j - k]);
                }
                total += aj * row;
            }
            total
        }

        pub fn from_monomials_in_sigma(c: &[f64]) -> Vec<f64> {
            let mut s = vec![0.0; c.len().max(1)];
            for (deg, &cm) in c.iter().enumerate().rev() {
                let len = c.len() - 1 - deg;
                let mut ts = vec![0.0; len + 1];
                for (k, &v) in s[..len].iter().enumerate() {
                    if k == 0 {
                        ts[1] += v;
                    } else {
                        ts[k + 1] += 0.5 * v;
                        ts[k - 1] += 0.5 * v;
                    }
                }
                for (k, t) in ts.iter().enumerate() {
                    s[k] = 0.5 * (if k < len { s[k] } else { 0.0 } + t);
                }
                s[0] += cm;
            }
            s
        }
    }

    proptest::proptest! {
        #[test]
        fn fast_forms_give_the_same_bits(
            a in proptest::collection::vec(-1e3f64..1e3, 0..140),
            zeros in proptest::collection::vec(0usize..3, 140),
            scale in -2.0f64..2.0,
            t in -1.0f64..1.0,
        ) {
            // with signed zeros among the values (their signs must come out the same too)
            let a: Vec<f64> = a
                .iter()
                .zip(&zeros)
                .map(|(v, z)| match z { 0 => 0.0, 1 => -0.0, _ => *v })
                .collect();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let mut fast = vec![7.0; a.len() + 1];
            let mut slow = vec![7.0; a.len() + 1];
            integrate_into(&a, scale, &mut fast);
            reference::integrate_into(&a, scale, &mut slow);
            proptest::prop_assert_eq!(bits(&fast), bits(&slow));
            proptest::prop_assert_eq!(
                square_integral(&a).to_bits(),
                reference::square_integral(&a).to_bits()
            );
            for t in [t, -1.0, 1.0, -0.0] {
                proptest::prop_assert_eq!(eval(&a, t).to_bits(), reference::eval(&a, t).to_bits());
            }
            let c = &a[..a.len().min(40)];
            proptest::prop_assert_eq!(
                bits(&from_monomials_in_sigma(c)),
                bits(&reference::from_monomials_in_sigma(c))
            );
        }
    }

    fn interp(f: impl Fn(f64) -> f64, n: usize) -> Vec<f64> {
        let t = lobatto(n);
        let c = values_to_coeffs(n);
        (0..n)
            .map(|k| (0..n).map(|j| c[k * n + j] * f(t[j])).sum())
            .collect()
    }

    #[test]
    fn interpolation_is_exact_for_polynomials_and_spectral_for_exp() {
        let a = interp(|t| 3.0 * t * t * t - t + 0.5, 6);
        assert!(
            (a[0] - 0.5).abs() < 1e-14 && (a[3] - 0.75).abs() < 1e-14,
            "{a:?}"
        );
        let a = interp(f64::exp, 20);
        for t in [-1.0, -0.3, 0.7, 1.0] {
            assert!(
                (eval(&a, t) - t.exp()).abs() < 1e-14,
                "{t} {}",
                eval(&a, t) - t.exp()
            );
        }
    }

    #[test]
    fn integrate_and_differentiate_are_inverse() {
        let a = interp(|t| (2.0 * t).sin(), 24);
        let b = integrate(&a);
        for t in [-1.0f64, -0.2, 0.5, 1.0] {
            let exact = (1.0 - (2.0 * t).cos()) / 2.0 - (1.0 - 2.0f64.cos()) / 2.0;
            assert!((eval(&b, t) - exact).abs() < 1e-14, "{t}");
        }
        let d = differentiate(&b);
        for t in [-0.9, 0.1, 0.8] {
            assert!((eval(&d, t) - (2.0 * t).sin()).abs() < 1e-13);
        }
    }

    #[test]
    fn squares_integrate_exactly_and_monomials_convert() {
        // f = 1 + 2 T_1 - 0.5 T_3 = 1 + 3.5 t - 2 t^3: integral of f^2 over [-1, 1]
        let a = [1.0, 2.0, 0.0, -0.5];
        let t = lobatto(9);
        let w = clenshaw_curtis(9);
        let q: f64 = t
            .iter()
            .zip(&w)
            .map(|(t, w)| w * eval(&a, *t).powi(2))
            .sum();
        assert!(
            (square_integral(&a) - q).abs() < 1e-14,
            "{}",
            square_integral(&a) - q
        );
        // 0.3 - sigma + 2 sigma^3 at a few points
        let s = from_monomials_in_sigma(&[0.3, -1.0, 0.0, 2.0]);
        for sig in [0.0, 0.25, 0.9, 1.0] {
            let exact = 0.3 - sig + 2.0 * sig * sig * sig;
            assert!((eval(&s, 2.0 * sig - 1.0) - exact).abs() < 1e-15, "{sig}");
        }
    }

    #[test]
    fn clenshaw_curtis_integrates() {
        let t = lobatto(17);
        let w = clenshaw_curtis(17);
        let q: f64 = t.iter().zip(&w).map(|(t, w)| w * t.exp()).sum();
        assert!((q - (1f64.exp() - (-1f64).exp())).abs() < 1e-14);
    }
}
