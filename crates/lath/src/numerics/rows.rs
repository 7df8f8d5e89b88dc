//! [`Matrix`]: the square matrix of the spline solvers' span systems, stored by rows as at
//! most two runs of columns each (the band, and a far run: the wrap of a closed curve, the
//! `H` column of a given length), so that an `n x n` system of rows of width `b` holds
//! `O(n b)` numbers, not `n^2` (plus `O(n)` for the few rows that reach across).

#[cfg(any(test, feature = "bench-internals"))]
use std::borrow::Cow;

/// Two runs of a row closer than this many columns are one run (the zeros between them
/// stored): a row's entries a span apart (the `sum L = length` row) make one run, not many.
const JOIN: usize = 32;

/// Columns `c0..c0 + v.len()` of a row.
#[derive(Clone, Debug, Default)]
struct Run {
    c0: usize,
    v: Vec<f64>,
}

impl Run {
    fn end(&self) -> usize {
        self.c0 + self.v.len()
    }

    /// Whether columns `c0..end` lie within [`JOIN`] columns of the run.
    fn near(&self, c0: usize, end: usize) -> bool {
        c0 <= self.end() + JOIN && end + JOIN >= self.c0
    }

    /// Grows the run (zeros) to hold columns `c0..end`.
    fn cover(&mut self, c0: usize, end: usize) {
        if self.v.is_empty() {
            self.c0 = c0;
            self.v.resize(end - c0, 0.0);
            return;
        }
        if c0 < self.c0 {
            let grow = self.c0 - c0;
            self.v.splice(0..0, std::iter::repeat_n(0.0, grow));
            self.c0 = c0;
        }
        if end > self.end() {
            let len = end - self.c0;
            self.v.resize(len, 0.0);
        }
    }
}

/// One row: the run `a` left of the run `b` (with more than [`JOIN`] columns between them),
/// either empty.
#[derive(Clone, Debug, Default)]
struct Row {
    a: Run,
    b: Run,
}

impl Row {
    /// The run that holds columns `c0..end`, grown to hold them (the runs kept apart and in
    /// order).
    fn place(&mut self, c0: usize, end: usize) -> &mut Run {
        if self.a.v.is_empty() || self.a.near(c0, end) {
            self.a.cover(c0, end);
        } else if self.b.v.is_empty() || self.b.near(c0, end) {
            self.b.cover(c0, end);
        } else if c0 < self.a.c0 {
            self.a.cover(c0, end);
        } else {
            self.b.cover(c0, end);
        }
        if !self.b.v.is_empty() && self.b.c0 < self.a.c0 {
            std::mem::swap(&mut self.a, &mut self.b);
        }
        if !self.b.v.is_empty() && self.a.near(self.b.c0, self.b.end()) {
            let b = std::mem::take(&mut self.b);
            self.a.cover(b.c0, b.end());
            let o = b.c0 - self.a.c0;
            self.a.v[o..o + b.v.len()].copy_from_slice(&b.v);
            // keep the storage for the next reset
            self.b = Run { c0: 0, v: b.v };
            self.b.v.clear();
        }
        if self.a.c0 <= c0 && end <= self.a.end() {
            &mut self.a
        } else {
            &mut self.b
        }
    }

    fn get(&self, c: usize) -> f64 {
        for run in [&self.a, &self.b] {
            if run.c0 <= c && c < run.end() {
                return run.v[c - run.c0];
            }
        }
        0.0
    }
}

/// A square matrix stored by rows, each as at most two runs of columns (the band and a far
/// run; see the module docs), that remembers each row's first and last written column.
/// Entries outside the runs are zero.
#[derive(Clone, Debug, Default)]
pub struct Matrix {
    n: usize,
    rows: Vec<Row>,
    pub(crate) first: Vec<usize>,
    pub(crate) last: Vec<usize>,
}

/// The zero that [`Matrix`] indexing returns outside a row's runs.
static ZERO: f64 = 0.0;

impl Matrix {
    /// The zero `n x n` matrix (reusing the storage).
    pub fn reset(&mut self, n: usize) {
        self.n = n;
        self.rows.truncate(n);
        for row in &mut self.rows {
            row.a.v.clear();
            row.b.v.clear();
        }
        self.rows.resize_with(n, Row::default);
        self.first.clear();
        self.first.resize(n, usize::MAX);
        self.last.clear();
        self.last.resize(n, 0);
    }

    /// Row `r`'s entries in columns `c0..c0 + len`, to write (the band grows to hold them).
    pub fn segment(&mut self, r: usize, c0: usize, len: usize) -> &mut [f64] {
        self.first[r] = self.first[r].min(c0);
        self.last[r] = self.last[r].max(c0 + len - 1);
        let run = self.rows[r].place(c0, c0 + len);
        let o = c0 - run.c0;
        &mut run.v[o..o + len]
    }

    /// The size `n`.
    pub fn size(&self) -> usize {
        self.n
    }

    /// Row `r`'s runs, left to right: `(first column, entries)`, one or two (none if nothing
    /// was written).
    pub(crate) fn runs(&self, r: usize) -> impl Iterator<Item = (usize, &[f64])> {
        let row = &self.rows[r];
        [&row.a, &row.b]
            .into_iter()
            .filter(|run| !run.v.is_empty())
            .map(|run| (run.c0, &run.v[..]))
    }

    /// Row `r` from its first written column: `(first, entries)` (empty if none was written;
    /// a copy with the zeros between two runs, borrowed if the row is one run; for the tests
    /// and benches).
    #[cfg(any(test, feature = "bench-internals"))]
    pub fn row(&self, r: usize) -> (usize, Cow<'_, [f64]>) {
        let row = &self.rows[r];
        if row.a.v.is_empty() {
            return (r, Cow::Borrowed(&[]));
        }
        if row.b.v.is_empty() {
            return (row.a.c0, Cow::Borrowed(&row.a.v));
        }
        let mut v = row.a.v.clone();
        v.resize(row.b.c0 - row.a.c0, 0.0);
        v.extend_from_slice(&row.b.v);
        (row.a.c0, Cow::Owned(v))
    }

    /// Entry `(r, c)` (zero outside the runs).
    pub fn get(&self, r: usize, c: usize) -> f64 {
        self.rows[r].get(c)
    }

    /// The last column of row `r` before `c` that holds a nonzero, if one does (`> f`: `f`
    /// if none after it).
    pub(crate) fn last_nonzero_before(&self, r: usize, c: usize, f: usize) -> usize {
        let row = &self.rows[r];
        for run in [&row.b, &row.a] {
            if run.v.is_empty() || run.c0 >= c {
                continue;
            }
            let top = c.min(run.end());
            for q in (run.c0.max(f + 1)..top).rev() {
                if run.v[q - run.c0] != 0.0 {
                    return q;
                }
            }
        }
        f
    }

    /// Whether row `r` holds only zeros (of either sign) in columns `c0..c1`.
    pub(crate) fn zero_between(&self, r: usize, c0: usize, c1: usize) -> bool {
        let row = &self.rows[r];
        [&row.a, &row.b].into_iter().all(|run| {
            let (a, b) = (c0.max(run.c0), c1.min(run.end()));
            a >= b
                || run.v[a - run.c0..b - run.c0]
                    .iter()
                    .fold(0u64, |m, v| m | v.to_bits() << 1)
                    == 0
        })
    }

    /// How many numbers the matrix stores (for the tests of its size).
    #[cfg(test)]
    pub(crate) fn stored(&self) -> usize {
        self.rows.iter().map(|r| r.a.v.len() + r.b.v.len()).sum()
    }
}

impl std::ops::Index<(usize, usize)> for Matrix {
    type Output = f64;
    fn index(&self, (r, c): (usize, usize)) -> &f64 {
        let row = &self.rows[r];
        for run in [&row.a, &row.b] {
            if run.c0 <= c && c < run.end() {
                return &run.v[c - run.c0];
            }
        }
        &ZERO
    }
}

impl std::ops::IndexMut<(usize, usize)> for Matrix {
    fn index_mut(&mut self, (r, c): (usize, usize)) -> &mut f64 {
        &mut self.segment(r, c, 1)[0]
    }
}

#[cfg(test)]
mod tests {
    use super::Matrix;

    #[test]
    fn runs_join_and_stay_apart() {
        let mut a = Matrix::default();
        a.reset(1000);
        a.segment(0, 990, 5).fill(1.0);
        a[(0, 3)] = 2.0;
        a[(0, 10)] += 3.0;
        assert_eq!(a.runs(0).count(), 2);
        assert_eq!(
            (a[(0, 3)], a[(0, 10)], a[(0, 992)], a[(0, 500)]),
            (2.0, 3.0, 1.0, 0.0)
        );
        // a run filling the gap joins the two, the entries kept
        a.segment(0, 40, 940).fill(0.0);
        assert_eq!(a.runs(0).count(), 1);
        assert_eq!((a[(0, 3)], a[(0, 10)], a[(0, 992)]), (2.0, 3.0, 1.0));
        assert_eq!((a.first[0], a.last[0]), (3, 994));
        let (f, row) = a.row(0);
        assert_eq!((f, row.len(), row[7]), (3, 992, 3.0));
        assert_eq!(a.last_nonzero_before(0, 990, 3), 10);
        assert!(a.zero_between(0, 11, 990) && !a.zero_between(0, 10, 990));
        // a reset matrix is zero with the storage kept
        a.reset(1000);
        assert_eq!((a[(0, 3)], a.stored()), (0.0, 0));
    }
}
