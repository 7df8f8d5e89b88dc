//! Axis ranges and tick labels.

/// A closed interval of data values; empty until a value is included.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Range {
    pub lo: f64,
    pub hi: f64,
}

impl Range {
    pub fn empty() -> Range {
        Range {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }

    pub fn include(&mut self, v: f64) {
        self.lo = self.lo.min(v);
        self.hi = self.hi.max(v);
    }

    fn is_empty(&self) -> bool {
        self.lo > self.hi
    }

    /// `hi - lo`, 0 if empty.
    pub fn span(&self) -> f64 {
        if self.is_empty() {
            0.0
        } else {
            self.hi - self.lo
        }
    }

    /// The range with a margin of 5% of `basis` on each side. An empty range is `[0, 1]`; a
    /// range narrower than `1e-9` of its magnitude is widened by 5% of its magnitude (or by
    /// 1 about 0).
    pub fn widened(&self, basis: f64) -> Range {
        if self.is_empty() {
            return Range { lo: 0.0, hi: 1.0 };
        }
        let mag = self.lo.abs().max(self.hi.abs());
        if self.span() <= 1e-9 * mag || mag == 0.0 {
            let pad = if mag > 0.0 { 0.05 * mag } else { 1.0 };
            return Range {
                lo: self.lo - pad,
                hi: self.hi + pad,
            };
        }
        let pad = 0.05 * basis.max(self.span());
        Range {
            lo: self.lo - pad,
            hi: self.hi + pad,
        }
    }

    /// Whether axes over this range can be drawn and labelled: finite ends, a span of at
    /// least `1e-12` of the magnitude and within `[1e-250, 1e250]`.
    pub fn drawable(&self) -> bool {
        let span = self.hi - self.lo;
        let mag = self.lo.abs().max(self.hi.abs());
        self.lo.is_finite()
            && self.hi.is_finite()
            && span.is_finite()
            && span >= 1e-12 * mag
            && (1e-250..=1e250).contains(&span)
    }

    /// The range widened about its middle to `span` (never narrowed).
    pub fn with_span(&self, span: f64) -> Range {
        if span <= self.span() {
            return *self;
        }
        let mid = 0.5 * (self.lo + self.hi);
        Range {
            lo: mid - 0.5 * span,
            hi: mid + 0.5 * span,
        }
    }
}

/// Tick labels for an axis over `range`: decimals enough to tell ticks about an eighth of the
/// range apart, trailing zeros dropped; scientific notation for magnitudes from `1e5` up or
/// below `1e-3`; a true minus sign.
pub(crate) fn tick_formatter(range: Range) -> impl Fn(&f64) -> String {
    let span = range.span().max(f64::MIN_POSITIVE);
    let mag = range.lo.abs().max(range.hi.abs());
    let step = span / 8.0;
    let scientific = mag >= 1e5 || (mag > 0.0 && mag < 1e-3);
    move |v: &f64| {
        let v = *v;
        let text = if v == 0.0 || v.abs() < 1e-6 * step {
            "0".to_string()
        } else if scientific {
            let digits = (mag / step).log10().ceil().clamp(0.0, 6.0) as usize;
            let s = format!("{v:.digits$e}");
            // Trim the mantissa's trailing zeros: 1.50e-4 -> 1.5e-4.
            match s.split_once('e') {
                Some((m, e)) if m.contains('.') => {
                    format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
                }
                _ => s,
            }
        } else {
            let decimals = (-(step.log10())).ceil().max(0.0) as usize + 1;
            let s = format!("{v:.*}", decimals.min(10));
            if s.contains('.') {
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                s
            }
        };
        if text == "-0" {
            "0".to_string()
        } else {
            text.replace('-', "\u{2212}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short_and_distinct() {
        let f = tick_formatter(Range { lo: 0.0, hi: 1.0 });
        assert_eq!(f(&0.30000000000000004), "0.3");
        assert_eq!(f(&0.25), "0.25");
        assert_eq!(f(&1.0), "1");
        assert_eq!(f(&-0.5), "\u{2212}0.5");
        assert_eq!(f(&-1e-17), "0");
        let f = tick_formatter(Range {
            lo: 0.0,
            hi: 6000.0,
        });
        assert_eq!(f(&2500.0), "2500");
        let f = tick_formatter(Range { lo: 0.0, hi: 2e5 });
        assert_eq!(f(&1.5e5), "1.5e5");
        let f = tick_formatter(Range {
            lo: -2e-4,
            hi: 2e-4,
        });
        assert_eq!(f(&-1e-4), "\u{2212}1e\u{2212}4");
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        let mut r = Range::empty();
        assert_eq!(r.widened(0.0), Range { lo: 0.0, hi: 1.0 });
        r.include(2.0);
        let w = r.widened(0.0);
        assert!(w.lo < 2.0 && w.hi > 2.0);
        let mut z = Range::empty();
        z.include(0.0);
        assert_eq!(z.widened(0.0), Range { lo: -1.0, hi: 1.0 });
        let wide = Range { lo: 0.0, hi: 1.0 }.with_span(3.0);
        assert_eq!(wide, Range { lo: -1.0, hi: 2.0 });
    }
}
