//! The times of a plan: the [`Bound`]s and [`Interval`]s of [`domain_lang::time`], written in
//! the plan's own spellings.
//!
//! A plan holds the very time type of the front end (`-inf`, a finite `i64`, `+inf`; explicit
//! infinities, checked arithmetic), so bounds go from the DDL file to the plan file without a
//! conversion. Only the spellings differ, and both are published formats, so each stays where
//! it is: domain-lang writes `{"lb": 3, "ub": "+INF"}` and `[3, +INF]` as DDL does, while the
//! plan JSON (`planner/PLAN_FORMAT.md`) writes an interval as the pair `[3, "+inf"]` and the
//! plan's text (timeline view, validator and executive messages) as `[3, +inf]`.
//! [`PlanBound`] and [`PlanInterval`] carry the plan spellings (`Display`, serde) and
//! [`interval_json`] is the field adapter: `#[serde(with = "planner::time::interval_json")]`.
//!
//! Finite values in a plan are any `i64`, as they always were: the search derives intervals
//! from distances between time points, which may exceed [`MAX_FINITE`] (the front end's limit
//! on literals) up to twice that, and such a plan must read back as it was written. The only
//! arithmetic the planner does on bounds is negation ([`Bound::checked_neg`]), which is defined
//! on every `i64` but `i64::MIN`.
//!
//! ```
//! use planner::time::{Bound, Interval, PlanInterval};
//!
//! let w = Interval::new(Bound::Finite(-3), Bound::PosInf);
//! assert_eq!(PlanInterval(w).to_string(), "[-3, +inf]");
//! assert_eq!(w.to_string(), "[-3, +INF]"); // domain-lang's spelling
//! assert_eq!(serde_json::to_string(&PlanInterval(w)).unwrap(), r#"[-3,"+inf"]"#);
//! ```

use std::fmt;

use serde::de::{self, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

pub use domain_lang::time::{Bound, Interval, MAX_FINITE};

/// A [`Bound`] in the plan's spelling: an integer, `-inf` or `+inf` (JSON: a number, or the
/// strings `"-inf"` / `"+inf"`; `"inf"` is read as `+inf`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanBound(pub Bound);

/// An [`Interval`] in the plan's spelling: `[lo, hi]` in text, the pair `[lo, hi]` of
/// [`PlanBound`]s in JSON.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanInterval(pub Interval);

impl fmt::Display for PlanBound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Bound::NegInf => f.write_str("-inf"),
            Bound::Finite(v) => write!(f, "{v}"),
            Bound::PosInf => f.write_str("+inf"),
        }
    }
}

impl fmt::Display for PlanInterval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}, {}]", PlanBound(self.0.lb), PlanBound(self.0.ub))
    }
}

impl Serialize for PlanBound {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.0 {
            Bound::Finite(v) => s.serialize_i64(v),
            Bound::NegInf => s.serialize_str("-inf"),
            Bound::PosInf => s.serialize_str("+inf"),
        }
    }
}

impl<'de> Deserialize<'de> for PlanBound {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = PlanBound;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an integer, \"-inf\" or \"+inf\"")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<PlanBound, E> {
                Ok(PlanBound(Bound::Finite(v)))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<PlanBound, E> {
                i64::try_from(v)
                    .map(|v| PlanBound(Bound::Finite(v)))
                    .map_err(|_| E::custom(format!("time {v} does not fit in 64 signed bits")))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<PlanBound, E> {
                match v {
                    "-inf" => Ok(PlanBound(Bound::NegInf)),
                    "+inf" | "inf" => Ok(PlanBound(Bound::PosInf)),
                    _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
                }
            }
        }
        d.deserialize_any(V)
    }
}

impl Serialize for PlanInterval {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        (PlanBound(self.0.lb), PlanBound(self.0.ub)).serialize(s)
    }
}

impl<'de> Deserialize<'de> for PlanInterval {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (lb, ub) = <(PlanBound, PlanBound)>::deserialize(d)?;
        Ok(PlanInterval(Interval::new(lb.0, ub.0)))
    }
}

/// Serde adapter for an [`Interval`] field of a plan type: writes and reads [`PlanInterval`]'s
/// pair `[lo, hi]` instead of domain-lang's `{lb, ub}`.
pub mod interval_json {
    use super::{Interval, PlanInterval};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Writes `i` as `[lo, hi]`.
    pub fn serialize<S: Serializer>(i: &Interval, s: S) -> Result<S::Ok, S::Error> {
        PlanInterval(*i).serialize(s)
    }

    /// Reads `[lo, hi]`.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Interval, D::Error> {
        PlanInterval::deserialize(d).map(|p| p.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn plan_spellings() {
        let i = Interval::new(Bound::Finite(-3), Bound::PosInf);
        assert_eq!(PlanInterval(i).to_string(), "[-3, +inf]");
        assert_eq!(PlanBound(Bound::NegInf).to_string(), "-inf");
        let s = serde_json::to_string(&PlanInterval(i)).unwrap();
        assert_eq!(s, r#"[-3,"+inf"]"#);
        assert_eq!(serde_json::from_str::<PlanInterval>(&s).unwrap().0, i);
        assert_eq!(
            serde_json::from_str::<PlanInterval>(r#"["-inf","inf"]"#)
                .unwrap()
                .0,
            Interval::ANY
        );
    }

    #[test]
    fn plan_json_rejects_other_spellings() {
        for bad in [
            r#"[1,"forever"]"#,
            r#"[1,"+INF"]"#,
            r#"{"lb":0,"ub":0}"#,
            "[0]",
            "[0,0,0]",
            "[1.5,2]",
            "[18446744073709551615,0]",
        ] {
            assert!(
                serde_json::from_str::<PlanInterval>(bad).is_err(),
                "{bad} was accepted"
            );
        }
    }

    #[test]
    fn plan_json_keeps_every_i64() {
        // Plan values are not limited to MAX_FINITE (see the module documentation).
        let i = Interval::new(Bound::Finite(i64::MIN), Bound::Finite(i64::MAX));
        let s = serde_json::to_string(&PlanInterval(i)).unwrap();
        assert_eq!(s, "[-9223372036854775808,9223372036854775807]");
        assert_eq!(serde_json::from_str::<PlanInterval>(&s).unwrap().0, i);
    }

    #[test]
    fn field_adapter() {
        #[derive(Serialize, Deserialize, PartialEq, Debug)]
        struct Link {
            #[serde(with = "interval_json")]
            bounds: Interval,
        }
        let l = Link {
            bounds: Interval::new(Bound::ZERO, Bound::PosInf),
        };
        let s = serde_json::to_string(&l).unwrap();
        assert_eq!(s, r#"{"bounds":[0,"+inf"]}"#);
        assert_eq!(serde_json::from_str::<Link>(&s).unwrap(), l);
    }

    fn bound() -> impl Strategy<Value = Bound> {
        prop_oneof![
            Just(Bound::NegInf),
            Just(Bound::PosInf),
            any::<i64>().prop_map(Bound::Finite),
            (-3i64..=3).prop_map(Bound::Finite),
        ]
    }

    proptest! {
        #[test]
        fn json_round_trips_and_text_matches_domain_lang_but_for_case(a in bound(), b in bound()) {
            let i = Interval::new(a, b);
            let s = serde_json::to_string(&PlanInterval(i)).unwrap();
            prop_assert_eq!(serde_json::from_str::<PlanInterval>(&s).unwrap().0, i);
            prop_assert_eq!(PlanInterval(i).to_string(), i.to_string().replace("INF", "inf"));
        }

        /// What the validator relies on: `lb <= x <= ub` as extended integers, and the
        /// negation used to turn a lower bound into the reverse edge's weight.
        #[test]
        fn order_and_negation_of_every_i64(a in bound(), b in bound(), v in any::<i64>()) {
            let wide = |x: Bound| match x {
                Bound::NegInf => i128::MIN,
                Bound::Finite(v) => i128::from(v),
                Bound::PosInf => i128::MAX,
            };
            prop_assert_eq!(a <= b, wide(a) <= wide(b));
            prop_assert_eq!(
                Interval::new(a, b).contains(Bound::Finite(v)),
                wide(a) <= i128::from(v) && i128::from(v) <= wide(b)
            );
            match a.checked_neg() {
                Some(n) => {
                    prop_assert_eq!(n.checked_neg(), Some(a));
                    if let (Bound::Finite(x), Bound::Finite(y)) = (a, n) {
                        prop_assert_eq!(i128::from(y), -i128::from(x));
                    }
                }
                None => prop_assert_eq!(a, Bound::Finite(i64::MIN)),
            }
        }
    }
}
