//! [`Rows`]: the storage of [`super::linear::Lu`]'s factors, row by row. Row `r` holds the
//! columns from `lo_r` (its first column rounded down to a multiple of 4, less 8: the solve's
//! fixed widths read up to 7 columns before it) to as far as the
//! elimination has written (its band, grown with the fill, and zeros past it); a row that
//! starts before the border `nb..n` of a cyclic band (or of the `H` column of a given length)
//! holds the border's columns apart, until something reads or writes across from its band
//! into the border (then it is one run up to the border's end). A span system of rows of
//! width `b` so holds `O(n b)` numbers, plus `O(n)` for each row that fills across (the wrap
//! rows), not the `n^2` of a dense buffer. Unwritten entries read as zero.

/// Lengthens `v` to `len` with zeros; its capacity, if it must grow, by a quarter and 8 more
/// (not doubled: a band's row grows a few columns at a time and stays short, and a wrap row
/// that grows across the whole matrix still reallocates only `O(log n)` times).
#[inline(never)]
fn grow(v: &mut Vec<f64>, len: usize) {
    if v.capacity() < len {
        v.reserve_exact(len + 8 + len / 4 - v.len());
    }
    v.resize(len, 0.0);
}

/// The rows of [`super::linear::Lu`] (module docs).
#[derive(Clone, Debug, Default)]
pub(crate) struct Rows {
    /// The border's first column (`n`: none).
    nb: usize,
    /// The column of `near[r][0]`.
    lo: Vec<usize>,
    /// Each row from `lo`: its band (with the border too when not `split`).
    near: Vec<Vec<f64>>,
    /// The border of a `split` row, from column `nb`.
    bord: Vec<Vec<f64>>,
    /// Whether row `r` keeps its border columns apart (in `bord`).
    split: Vec<bool>,
}

impl Rows {
    /// Zero rows, one a first column in `first` (each held from `before` columns ahead of its
    /// multiple of 4 at or before it), with the border from `nb` (the storage kept).
    pub fn reset(&mut self, nb: usize, first: &[usize], before: usize) {
        let n = first.len();
        self.nb = nb;
        self.near.truncate(n);
        self.bord.truncate(n);
        // zeros over the lengths the last factorisation reached (no growth on the next one)
        for v in self.near.iter_mut().chain(self.bord.iter_mut()) {
            v.fill(0.0);
        }
        self.near.resize_with(n, Vec::new);
        self.bord.resize_with(n, Vec::new);
        self.lo.clear();
        self.lo
            .extend(first.iter().map(|&f| (f / 4 * 4).saturating_sub(before)));
        self.split.clear();
        self.split
            .extend(self.lo.iter().map(|&lo| nb < n && lo < nb));
    }

    /// Row `r`'s columns `c0..c0 + len` (`c0` at least the row's `lo`), to read or write; the
    /// storage grows (zeros) to hold them, and a split row whose range runs from its band
    /// into the border becomes one run.
    #[inline(always)]
    pub fn seg(&mut self, r: usize, c0: usize, len: usize) -> &mut [f64] {
        if self.split[r] {
            if c0 >= self.nb {
                let o = c0 - self.nb;
                let v = &mut self.bord[r];
                if v.len() < o + len {
                    grow(v, o + len);
                }
                return &mut v[o..o + len];
            }
            if c0 + len > self.nb {
                self.join(r);
            }
        }
        let o = c0 - self.lo[r];
        let v = &mut self.near[r];
        if v.len() < o + len {
            grow(v, o + len);
        }
        &mut v[o..o + len]
    }

    /// Entry `(r, c)` (zero where nothing was written; `c` at least the row's `lo`).
    #[inline(always)]
    pub fn get(&self, r: usize, c: usize) -> f64 {
        let (v, o) = if self.split[r] && c >= self.nb {
            (&self.bord[r], c - self.nb)
        } else {
            (&self.near[r], c - self.lo[r])
        };
        v.get(o).copied().unwrap_or(0.0)
    }

    /// Makes split row `r` one run: its border after its band.
    fn join(&mut self, r: usize) {
        let o = self.nb - self.lo[r];
        let b = std::mem::take(&mut self.bord[r]);
        let v = &mut self.near[r];
        if v.len() < o + b.len() {
            grow(v, o + b.len());
        }
        v[o..o + b.len()].copy_from_slice(&b);
        self.split[r] = false;
    }

    /// How many numbers the rows hold (for the tests of the storage's size).
    #[cfg(test)]
    pub fn stored(&self) -> usize {
        self.near.iter().chain(&self.bord).map(Vec::len).sum()
    }
}
