//! Times, bounds with explicit infinities, and intervals.
//!
//! Every number of the language that can be infinite (duration bounds, relation bounds, AT
//! windows, numeric parameter ranges) is a [`Bound`]: `-INF`, a finite `i64`, or `+INF`.
//! Finite values are limited to `±`[`MAX_FINITE`] so that sums of a few of them can never
//! overflow an `i64`; the front end turns larger literals into a diagnostic. Arithmetic on
//! bounds is checked: `+INF + -INF` is `None`, never a silent wrap or a made-up value.

use std::fmt;

use serde::{Serialize, Serializer};

/// Largest magnitude of a finite time or parameter value (10^15: about 31 million years in
/// seconds, exactly representable as an `f64`, far from `i64` overflow when a few are added).
pub const MAX_FINITE: i64 = 1_000_000_000_000_000;

/// A time or numeric bound: `-INF`, a finite value in `[-MAX_FINITE, MAX_FINITE]`, or `+INF`.
///
/// The derived order is the order of the extended integers: `NegInf < Finite(_) < PosInf`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Bound {
    /// Minus infinity.
    NegInf,
    /// A finite value: `|v| <= MAX_FINITE` for every value the front end builds. Values derived
    /// later (a plan's distance between two times can reach `2 * MAX_FINITE`) may lie beyond;
    /// each operation says how it treats them.
    Finite(i64),
    /// Plus infinity.
    PosInf,
}

impl Bound {
    /// Zero.
    pub const ZERO: Bound = Bound::Finite(0);

    /// A finite bound, or `None` when `v` is outside `[-MAX_FINITE, MAX_FINITE]`.
    pub fn finite(v: i64) -> Option<Bound> {
        (-MAX_FINITE..=MAX_FINITE)
            .contains(&v)
            .then_some(Bound::Finite(v))
    }

    /// The finite value, if any.
    pub fn as_finite(self) -> Option<i64> {
        match self {
            Bound::Finite(v) => Some(v),
            _ => None,
        }
    }

    /// Whether the bound is a finite value.
    pub fn is_finite(self) -> bool {
        matches!(self, Bound::Finite(_))
    }

    /// `self + other`; `None` for `+INF + -INF` and for finite sums beyond `MAX_FINITE`.
    pub fn checked_add(self, other: Bound) -> Option<Bound> {
        match (self, other) {
            (Bound::Finite(a), Bound::Finite(b)) => a.checked_add(b).and_then(Bound::finite),
            (Bound::PosInf, Bound::NegInf) | (Bound::NegInf, Bound::PosInf) => None,
            (Bound::PosInf, _) | (_, Bound::PosInf) => Some(Bound::PosInf),
            (Bound::NegInf, _) | (_, Bound::NegInf) => Some(Bound::NegInf),
        }
    }

    /// `-self`; `None` only for `Finite(i64::MIN)`, which has no negation. Negation maps
    /// `[-MAX_FINITE, MAX_FINITE]` onto itself, so unlike [`Bound::checked_add`] it needs no
    /// range check, and it negates any other finite `i64` exactly.
    pub fn checked_neg(self) -> Option<Bound> {
        match self {
            Bound::NegInf => Some(Bound::PosInf),
            Bound::Finite(v) => v.checked_neg().map(Bound::Finite),
            Bound::PosInf => Some(Bound::NegInf),
        }
    }
}

impl std::ops::Neg for Bound {
    type Output = Bound;
    fn neg(self) -> Bound {
        match self {
            Bound::NegInf => Bound::PosInf,
            Bound::Finite(v) => Bound::Finite(-v),
            Bound::PosInf => Bound::NegInf,
        }
    }
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Bound::NegInf => f.write_str("-INF"),
            Bound::Finite(v) => write!(f, "{v}"),
            Bound::PosInf => f.write_str("+INF"),
        }
    }
}

/// JSON form: a number when finite, the strings `"+INF"` / `"-INF"` otherwise.
impl Serialize for Bound {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Bound::Finite(v) => s.serialize_i64(*v),
            Bound::PosInf => s.serialize_str("+INF"),
            Bound::NegInf => s.serialize_str("-INF"),
        }
    }
}

/// A closed interval `[lb, ub]` of the extended integers; empty when `lb > ub`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Interval {
    /// Lower bound.
    pub lb: Bound,
    /// Upper bound.
    pub ub: Bound,
}

impl Interval {
    /// `[0, 0]`.
    pub const ZERO: Interval = Interval {
        lb: Bound::ZERO,
        ub: Bound::ZERO,
    };
    /// `[0, +INF]`: the default of every omitted relation bound.
    pub const NON_NEGATIVE: Interval = Interval {
        lb: Bound::ZERO,
        ub: Bound::PosInf,
    };
    /// `[-INF, +INF]`.
    pub const ANY: Interval = Interval {
        lb: Bound::NegInf,
        ub: Bound::PosInf,
    };

    /// `[lb, ub]`.
    pub fn new(lb: Bound, ub: Bound) -> Interval {
        Interval { lb, ub }
    }

    /// `[lb, ub]` of finite values; panics only on values beyond `MAX_FINITE`, so meant for
    /// constants in code and tests.
    pub fn finite(lb: i64, ub: i64) -> Interval {
        let b = |v| Bound::finite(v).expect("constant within MAX_FINITE");
        Interval {
            lb: b(lb),
            ub: b(ub),
        }
    }

    /// Whether no value satisfies `lb <= x <= ub`.
    pub fn is_empty(&self) -> bool {
        self.lb > self.ub
    }

    /// Whether `v` lies in the interval.
    pub fn contains(&self, v: Bound) -> bool {
        self.lb <= v && v <= self.ub
    }

    /// Whether every value of `other` lies in `self`.
    pub fn includes(&self, other: &Interval) -> bool {
        other.is_empty() || (self.lb <= other.lb && other.ub <= self.ub)
    }

    /// The intersection of both intervals (possibly empty).
    pub fn intersect(&self, other: &Interval) -> Interval {
        Interval {
            lb: self.lb.max(other.lb),
            ub: self.ub.min(other.ub),
        }
    }

    /// `[-ub, -lb]`: the interval of `x - y` when `self` is the interval of `y - x`; `None`
    /// when a bound is `Finite(i64::MIN)` (see [`Bound::checked_neg`]).
    pub fn checked_neg(&self) -> Option<Interval> {
        Some(Interval {
            lb: self.ub.checked_neg()?,
            ub: self.lb.checked_neg()?,
        })
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}, {}]", self.lb, self.ub)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn order_of_extended_integers() {
        assert!(Bound::NegInf < Bound::Finite(-MAX_FINITE));
        assert!(Bound::Finite(MAX_FINITE) < Bound::PosInf);
        assert!(Bound::Finite(-3) < Bound::Finite(2));
    }

    #[test]
    fn finite_rejects_out_of_range() {
        assert_eq!(Bound::finite(MAX_FINITE), Some(Bound::Finite(MAX_FINITE)));
        assert_eq!(Bound::finite(MAX_FINITE + 1), None);
        assert_eq!(Bound::finite(i64::MIN), None);
    }

    #[test]
    fn infinite_sums() {
        assert_eq!(Bound::PosInf.checked_add(Bound::NegInf), None);
        assert_eq!(
            Bound::PosInf.checked_add(Bound::Finite(-5)),
            Some(Bound::PosInf)
        );
        assert_eq!(
            Bound::NegInf.checked_add(Bound::Finite(5)),
            Some(Bound::NegInf)
        );
        assert_eq!(
            Bound::Finite(MAX_FINITE).checked_add(Bound::Finite(1)),
            None,
            "finite overflow past MAX_FINITE is reported, not clamped"
        );
    }

    #[test]
    fn negation_of_intervals() {
        assert_eq!(
            Interval::new(Bound::Finite(5), Bound::PosInf).checked_neg(),
            Some(Interval::new(Bound::NegInf, Bound::Finite(-5)))
        );
        assert_eq!(Interval::ANY.checked_neg(), Some(Interval::ANY));
        assert_eq!(Bound::Finite(i64::MIN).checked_neg(), None);
        assert_eq!(
            Interval::new(Bound::Finite(i64::MIN), Bound::ZERO).checked_neg(),
            None
        );
    }

    #[test]
    fn json_form() {
        let i = Interval::new(Bound::Finite(3), Bound::PosInf);
        assert_eq!(
            serde_json::to_string(&i).unwrap(),
            r#"{"lb":3,"ub":"+INF"}"#
        );
        assert_eq!(i.to_string(), "[3, +INF]");
    }

    fn bound() -> impl Strategy<Value = Bound> {
        prop_oneof![
            Just(Bound::NegInf),
            Just(Bound::PosInf),
            (-MAX_FINITE..=MAX_FINITE).prop_map(Bound::Finite),
        ]
    }

    proptest! {
        #[test]
        fn add_agrees_with_i128(a in bound(), b in bound()) {
            let wide = |x: Bound| match x {
                Bound::Finite(v) => Some(v as i128),
                _ => None,
            };
            match (wide(a), wide(b), a.checked_add(b)) {
                (Some(x), Some(y), r) => {
                    let s = x + y;
                    if s.abs() <= MAX_FINITE as i128 {
                        prop_assert_eq!(r, Some(Bound::Finite(s as i64)));
                    } else {
                        prop_assert_eq!(r, None);
                    }
                }
                (_, _, r) => {
                    let opposite = (a == Bound::PosInf && b == Bound::NegInf)
                        || (a == Bound::NegInf && b == Bound::PosInf);
                    prop_assert_eq!(r.is_none(), opposite);
                }
            }
        }

        #[test]
        fn neg_is_involution_and_reverses_order(a in bound(), b in bound()) {
            prop_assert_eq!(-(-a), a);
            prop_assert_eq!(a <= b, -b <= -a);
            prop_assert_eq!(a.checked_neg(), Some(-a));
        }

        #[test]
        fn checked_neg_of_any_i64(v in any::<i64>(), w in any::<i64>()) {
            let (a, b) = (Bound::Finite(v), Bound::Finite(w));
            prop_assert_eq!(a.checked_neg(), v.checked_neg().map(Bound::Finite));
            let i = Interval::new(a, b);
            match (v.checked_neg(), w.checked_neg()) {
                (Some(nv), Some(nw)) => prop_assert_eq!(
                    i.checked_neg(),
                    Some(Interval::new(Bound::Finite(nw), Bound::Finite(nv)))
                ),
                _ => prop_assert_eq!(i.checked_neg(), None),
            }
        }
    }
}
