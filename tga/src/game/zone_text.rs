//! Exact membership of rational points in zones, and delay windows.

use crate::bound::Bound;
use crate::dbm::Dbm;

/// True when `b` admits the difference `num / den` (`den > 0`), in exact `i128` arithmetic.
pub(crate) fn admits(b: Bound, num: i128, den: i128) -> bool {
    match b.constant() {
        None => true,
        Some(c) => {
            let rhs = i128::from(c) * den;
            if b.is_strict() {
                num < rhs
            } else {
                num <= rhs
            }
        }
    }
}

/// Whether the point `clocks / den` (`clocks[0] = 0`) is in the zone.
pub(crate) fn contains(z: &Dbm, clocks: &[i128], den: i128) -> bool {
    let n = z.dim();
    !z.is_empty()
        && (0..n).all(|i| (0..n).all(|j| i == j || admits(z.get(i, j), clocks[i] - clocks[j], den)))
}

/// The delays `d` (in units of `1/den`) with `clocks + d` in the zone, as
/// `(lower, lower_strict, upper, upper_strict)` with `None` for no upper limit; `None` overall
/// when no delay works.
pub(crate) fn delay_window(
    z: &Dbm,
    clocks: &[i128],
    den: i128,
) -> Option<(i128, bool, Option<i128>, bool)> {
    let n = z.dim();
    if z.is_empty() {
        return None;
    }
    // Differences of two clocks are invariant under delay.
    for i in 1..n {
        for j in 1..n {
            if i != j && !admits(z.get(i, j), clocks[i] - clocks[j], den) {
                return None;
            }
        }
    }
    let (mut lo, mut lo_strict, mut hi, mut hi_strict) = (0i128, false, None::<i128>, false);
    for (i, &x_i) in clocks.iter().enumerate().take(n).skip(1) {
        // x_i + d ≤ c  ⇒  d ≤ c·den − x_i.
        if let Some(c) = z.get(i, 0).constant() {
            let h = i128::from(c) * den - x_i;
            let strict = z.get(i, 0).is_strict();
            if hi.is_none_or(|cur| h < cur || (h == cur && strict)) {
                hi = Some(h);
                hi_strict = strict;
            }
        }
        // −(x_i + d) ≤ c  ⇒  d ≥ −c·den − x_i.
        if let Some(c) = z.get(0, i).constant() {
            let l = -i128::from(c) * den - x_i;
            let strict = z.get(0, i).is_strict();
            if l > lo || (l == lo && strict) {
                lo = l;
                lo_strict = strict;
            }
        }
    }
    if let Some(h) = hi {
        if h < lo || (h == lo && (lo_strict || hi_strict)) {
            return None;
        }
    }
    Some((lo, lo_strict, hi, hi_strict))
}

/// `n / d` as `3`, `3/2`.
pub(crate) fn frac(n: i128, d: i128) -> String {
    if n % d == 0 {
        format!("{}", n / d)
    } else {
        format!("{n}/{d}")
    }
}
