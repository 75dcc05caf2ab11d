//! DBM bounds: a constant and a strictness packed in one `i64`, with an explicit infinity.
//!
//! The encoding is the standard one (Bengtsson & Yi; UPPAAL's UDBM): `(c, ≤)` is stored as
//! `2c + 1`, `(c, <)` as `2c`, and `(∞, <)` as `i64::MAX`. Comparing raw values compares bounds
//! in the usual order `(c, <) < (c, ≤) < (c+1, <)`, and addition is `a + b − ((a | b) & 1)`.
//!
//! # Two ranges, and why no sum wraps
//!
//! - [`MAX_CONSTANT`] (2^56 ≈ 7.2·10^16) bounds the constants a model may write (guards,
//!   invariants, assignments, queries): [`Bound::new`] refuses any other with
//!   [`ConstantOutOfRange`]. It leaves room for plans with horizons of 10^15 (the most the
//!   DDL accepts) scaled by the game encoding's ticks per unit (up to 71: chains of up to 35
//!   contingent links).
//! - [`MAX_DIFFERENCE`] (2^60 ≈ 1.15·10^18) bounds every finite entry of a zone. A zone's
//!   entries are sums of constants (shortest paths), so they may outgrow `MAX_CONSTANT`; but in
//!   a canonical zone every finite entry lies between a lower-bound entry and an upper-bound
//!   one (`d_0j ≤ d_ij ≤ d_i0`), so it takes clock *values* past 2^60 to overflow: sixteen
//!   maximal delays in a row without extrapolation (with diagonal constraints, say), while
//!   extrapolated zones keep clock values near the largest constant compared.
//!
//! A finite raw code `r` of an in-range bound has `|r| ≤ 2^61 + 1`, so a sum of two, or even
//! three, in-range codes has magnitude at most `3·(2^61 + 1) < 2^63 − 1 = i64::MAX`: it can
//! neither wrap nor reach the infinity code, and comparisons of such sums (emptiness tests,
//! `satisfies`, the intersection shortcut, minimal constraints) are exact. What can leave the
//! range is a sum that is *stored*: the closures of [`crate::dbm::Dbm`] check each value they
//! store ([`Bound::in_range`]) and put the zone into its overflow state when one is out of
//! range, which the symbolic semantics and the game solver report as an error ("clock
//! difference exceeds the supported range"), never as a verdict. Nothing saturates: a
//! saturated bound silently adds or removes valuations.
//!
//! `i64` codes make a zone twice the size of `i32` codes (UDBM's), the price of constants that
//! fit the plans' horizons. On `benches/dbm.rs` and `benches/reach.rs` (closure, intersection,
//! subtraction at 5, 9 and 17 clocks, `Pred_t`, Fischer 4 to 6) the change from `i32` with a
//! saturating add to `i64` with checked stores is within the measurement noise: medians of
//! three alternated runs differ by −27 % to +14 % with no consistent sign (shared 2-core
//! machine, load 5). Storing every cell's minimum unconditionally, to check the range after
//! the loop without a branch, was twice as slow: stores stay conditional.

use std::fmt;

/// Largest absolute clock constant a model may use (2^56).
pub const MAX_CONSTANT: i64 = 1 << 56;

/// Largest absolute finite entry of a zone (2^60): see the module docs for the headroom.
pub const MAX_DIFFERENCE: i64 = 1 << 60;

/// The finite raw codes of in-range bounds: `(−MAX_DIFFERENCE, <)` to `(MAX_DIFFERENCE, ≤)`.
const RAW_RANGE: std::ops::RangeInclusive<i64> = -2 * MAX_DIFFERENCE..=2 * MAX_DIFFERENCE + 1;

/// A DBM bound `(c, ≺)` with `≺ ∈ {<, ≤}`, or `(∞, <)`.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Bound(i64);

/// A clock constant outside `[-MAX_CONSTANT, MAX_CONSTANT]`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("clock constant {0} is outside the supported range ±{MAX_CONSTANT}")]
pub struct ConstantOutOfRange(pub i64);

/// A zone whose clock differences left `[-MAX_DIFFERENCE, MAX_DIFFERENCE]`; `at` says where
/// (a state, a move).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("clock difference exceeds the supported range ±{MAX_DIFFERENCE} at {at}")]
pub struct DifferenceOverflow {
    pub at: String,
}

impl Bound {
    /// `(∞, <)`: no constraint.
    pub const INF: Bound = Bound(i64::MAX);
    /// `(0, ≤)`.
    pub const LE_ZERO: Bound = Bound(1);
    /// `(0, <)`.
    pub const LT_ZERO: Bound = Bound(0);

    /// `(c, ≤)` if `strict` is false, `(c, <)` otherwise, for a model constant
    /// (`|c| ≤ MAX_CONSTANT`).
    pub fn new(c: i64, strict: bool) -> Result<Bound, ConstantOutOfRange> {
        if !(-MAX_CONSTANT..=MAX_CONSTANT).contains(&c) {
            return Err(ConstantOutOfRange(c));
        }
        Ok(Bound::code(c, strict))
    }

    /// `(c, ≺)` for a zone entry (`|c| ≤ MAX_DIFFERENCE`), `None` outside that range.
    pub fn difference(c: i64, strict: bool) -> Option<Bound> {
        (-MAX_DIFFERENCE..=MAX_DIFFERENCE)
            .contains(&c)
            .then(|| Bound::code(c, strict))
    }

    /// In range by the callers' checks: `|2c + 1| ≤ 2^61 + 1`.
    #[inline]
    fn code(c: i64, strict: bool) -> Bound {
        Bound(2 * c + i64::from(!strict))
    }

    /// `(c, ≤)`.
    pub fn le(c: i64) -> Result<Bound, ConstantOutOfRange> {
        Bound::new(c, false)
    }

    /// `(c, <)`.
    pub fn lt(c: i64) -> Result<Bound, ConstantOutOfRange> {
        Bound::new(c, true)
    }

    /// The raw code (for hashing and compact storage).
    pub fn raw(self) -> i64 {
        self.0
    }

    /// Rebuilds a bound from [`Bound::raw`]; `None` for a code that is neither `∞` nor in
    /// range.
    pub fn from_raw(raw: i64) -> Option<Bound> {
        let b = Bound(raw);
        (b.is_inf() || b.in_range()).then_some(b)
    }

    /// True for `∞` and for a finite bound with `|c| ≤ MAX_DIFFERENCE`: what a zone may store.
    #[inline]
    pub fn in_range(self) -> bool {
        // `|`, not `||`: no branch in the closures' inner loops.
        RAW_RANGE.contains(&self.0) | self.is_inf()
    }

    /// True for `(∞, <)`.
    #[inline]
    pub fn is_inf(self) -> bool {
        self.0 == i64::MAX
    }

    /// True for `(c, <)` and for `∞`.
    pub fn is_strict(self) -> bool {
        self.0 & 1 == 0
    }

    /// The constant `c`, or `None` for `∞`.
    pub fn constant(self) -> Option<i64> {
        if self.is_inf() {
            None
        } else {
            Some(self.0 >> 1)
        }
    }

    /// `(a, ≺₁) + (b, ≺₂) = (a + b, ≺)` where `≺` is `≤` only if both are; `∞` absorbs.
    /// Exact for up to three in-range operands (module docs); the result may be out of range,
    /// which [`Bound::in_range`] tells before it is stored.
    // Not `std::ops::Add`: the sum may leave the storable range, which the caller must check
    // before storing it, and an operator would hide that.
    #[allow(clippy::should_implement_trait)]
    #[inline]
    pub fn add(self, other: Bound) -> Bound {
        if self.is_inf() || other.is_inf() {
            Bound::INF
        } else {
            Bound(self.0 + other.0 - ((self.0 | other.0) & 1))
        }
    }

    /// The complement of the constraint: `¬(x − y ≺ c)` is `y − x ≺' −c` with the other
    /// strictness. `∞` has no complement (the complement is empty) and is returned unchanged;
    /// callers never complement `∞`.
    #[inline]
    pub fn negate(self) -> Bound {
        debug_assert!(!self.is_inf());
        Bound(1 - self.0)
    }

    /// True when a difference `num / den` satisfies this bound (`den > 0`); exact for every
    /// `i64` operand (the product is taken in `i128`).
    pub fn admits_scaled(self, num: i64, den: i64) -> bool {
        match self.constant() {
            None => true,
            Some(c) => {
                let (num, rhs) = (i128::from(num), i128::from(c) * i128::from(den));
                if self.is_strict() {
                    num < rhs
                } else {
                    num <= rhs
                }
            }
        }
    }
}
impl fmt::Debug for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.constant() {
            None => write!(f, "<inf"),
            Some(c) if self.is_strict() => write!(f, "<{c}"),
            Some(c) => write!(f, "<={c}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_matches_bound_order() {
        let b = |c, s| Bound::new(c, s).unwrap();
        assert!(b(3, true) < b(3, false));
        assert!(b(3, false) < b(4, true));
        assert!(b(-5, false) < b(-4, true));
        assert!(b(MAX_CONSTANT, false) < Bound::INF);
    }

    #[test]
    fn addition_and_negation() {
        let b = |c, s| Bound::new(c, s).unwrap();
        assert_eq!(b(2, false).add(b(3, false)), b(5, false));
        assert_eq!(b(2, true).add(b(3, false)), b(5, true));
        assert_eq!(b(-2, true).add(b(-3, true)), b(-5, true));
        assert_eq!(b(2, true).add(Bound::INF), Bound::INF);
        assert_eq!(b(4, false).negate(), b(-4, true));
        assert_eq!(b(-4, true).negate(), b(4, false));
        let big = b(MAX_CONSTANT, false);
        assert_eq!(big.add(big).constant(), Some(2 * MAX_CONSTANT));
        let small = b(-MAX_CONSTANT, false);
        assert!(small.add(small) < Bound::LT_ZERO);
        assert!(Bound::new(MAX_CONSTANT + 1, false).is_err());
    }

    #[test]
    fn ranges_at_their_limits() {
        for c in [
            i64::MIN,
            i64::MIN + 1,
            -MAX_CONSTANT - 1,
            MAX_CONSTANT + 1,
            i64::MAX,
        ] {
            assert_eq!(Bound::new(c, false), Err(ConstantOutOfRange(c)));
            assert_eq!(Bound::new(c, true), Err(ConstantOutOfRange(c)));
        }
        for c in [-MAX_DIFFERENCE - 1, MAX_DIFFERENCE + 1, i64::MIN, i64::MAX] {
            assert_eq!(Bound::difference(c, false), None);
        }
        for strict in [false, true] {
            for c in [
                -MAX_DIFFERENCE,
                -MAX_CONSTANT,
                0,
                MAX_CONSTANT,
                MAX_DIFFERENCE,
            ] {
                let b = Bound::difference(c, strict).unwrap();
                assert_eq!((b.constant(), b.is_strict()), (Some(c), strict));
                assert!(b.in_range() && !b.is_inf());
                assert_eq!(Bound::from_raw(b.raw()), Some(b));
                // The complement of an in-range bound is in range.
                assert!(b.negate().in_range());
                assert_eq!(b.negate().negate(), b);
            }
        }
        assert_eq!(Bound::from_raw(Bound::INF.raw()), Some(Bound::INF));
        let lo = Bound::difference(-MAX_DIFFERENCE, true).unwrap();
        let hi = Bound::difference(MAX_DIFFERENCE, false).unwrap();
        for raw in [lo.raw() - 1, hi.raw() + 1, i64::MIN, i64::MAX - 1] {
            assert_eq!(Bound::from_raw(raw), None, "{raw}");
        }
        // Three extreme operands neither wrap nor meet the infinity code; the sum is exact and
        // reported out of range.
        let up = hi.add(hi).add(hi);
        assert_eq!(
            (up.constant(), up.is_strict()),
            (Some(3 * MAX_DIFFERENCE), false)
        );
        assert!(!up.is_inf() && !up.in_range());
        let down = lo.add(lo).add(lo);
        assert_eq!(
            (down.constant(), down.is_strict()),
            (Some(-3 * MAX_DIFFERENCE), true)
        );
        assert!(!down.in_range());
        assert_eq!(hi.add(lo), Bound::LT_ZERO);
    }

    #[test]
    fn scaled_admission() {
        let b = Bound::lt(2).unwrap();
        assert!(b.admits_scaled(7, 4));
        assert!(!b.admits_scaled(8, 4));
        assert!(Bound::le(2).unwrap().admits_scaled(8, 4));
        // Products beyond i64 are exact.
        let big = Bound::difference(MAX_DIFFERENCE, true).unwrap();
        assert!(big.admits_scaled(i64::MAX, 1 << 10));
        assert!(!big.admits_scaled(i64::MAX, 1));
        assert!(Bound::le(-1).unwrap().admits_scaled(i64::MIN, i64::MAX));
    }
}
