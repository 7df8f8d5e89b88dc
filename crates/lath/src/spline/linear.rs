//! A dense LU with partial pivoting that skips the zeros of a banded (or cyclically banded)
//! matrix: each row remembers its last nonzero column, so an elimination step touches only
//! the pivot row's extent. For the span system (block bidiagonal, `7` unknowns a span for
//! DES) the work is `O(m b^2)` plus `O(m b)` per wrap row, not `O(m^3)`.

/// Solves `a x = b` in place (`a` row-major `n x n`, overwritten; `b` becomes `x`).
/// Returns `false` if a pivot vanishes (the matrix is singular to working precision).
pub(crate) fn solve(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    let mut last: Vec<usize> = (0..n)
        .map(|r| (0..n).rev().find(|&c| a[r * n + c] != 0.0).unwrap_or(0))
        .collect();
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for r in k + 1..n {
            let v = a[r * n + k].abs();
            if v > best {
                best = v;
                p = r;
            }
        }
        if best <= 1e-300 || best <= scale * 1e-15 {
            return false;
        }
        if p != k {
            let hi = last[p].max(last[k]);
            for c in k..=hi {
                a.swap(k * n + c, p * n + c);
            }
            b.swap(k, p);
            last.swap(k, p);
        }
        let piv = a[k * n + k];
        let lk = last[k];
        for r in k + 1..n {
            let v = a[r * n + k];
            if v == 0.0 {
                continue;
            }
            let l = v / piv;
            a[r * n + k] = 0.0;
            let (top, bottom) = a.split_at_mut(r * n);
            let prow = &top[k * n..k * n + n];
            let row = &mut bottom[..n];
            for c in k + 1..=lk {
                row[c] -= l * prow[c];
            }
            if lk > last[r] {
                last[r] = lk;
            }
            b[r] -= l * b[k];
        }
    }
    for k in (0..n).rev() {
        let mut s = b[k];
        for c in k + 1..=last[k].max(k) {
            s -= a[k * n + c] * b[c];
        }
        b[k] = s / a[k * n + k];
    }
    true
}

#[cfg(test)]
mod tests {
    #[test]
    fn solves_a_cyclic_band() {
        let n = 9;
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            a[i * n + i] = 0.1 + i as f64 * 0.01;
            a[i * n + (i + 1) % n] = 2.0;
            a[i * n + (i + 2) % n] = -1.0;
        }
        let x: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|c| a[i * n + c] * x[c]).sum())
            .collect();
        let mut lu = a.clone();
        assert!(super::solve(&mut lu, &mut b, n));
        for i in 0..n {
            assert!((b[i] - x[i]).abs() < 1e-12, "{i}: {} {}", b[i], x[i]);
        }
    }
}
