//! Hand-built plans of resource activities: a builder (point by point, as the planner's
//! output would hold them) and a proptest strategy of small random resource plans, for the
//! game's resource encoding (`tests/encode_resources.rs`) and the differential tests against
//! the brute-force oracle (`tests/differential_plans.rs`).

// Each test crate uses only some of the helpers.
#![allow(dead_code)]

use planner::plan::{
    ContingentLink, Controllability, ParamValue, Plan, RequirementLink, Resource, TimePoint,
    TimePointId, Timeline, Token, TokenId, TokenRole,
};
use planner::time::{Bound, Interval};
use proptest::prelude::*;

/// `[lo, hi]`, `None` = +∞.
pub fn iv(lo: i64, hi: Option<i64>) -> Interval {
    Interval::new(Bound::Finite(lo), hi.map_or(Bound::PosInf, Bound::Finite))
}

/// Builds a plan of resource activities, point by point (horizon 100).
pub struct Build {
    plan: Plan,
}

impl Build {
    /// One resource timeline `<name>.use` per entry, in order.
    pub fn new(resources: &[(&str, Resource)]) -> Build {
        let mut plan = Plan::new(0, 100);
        for (name, r) in resources {
            plan.timelines.push(Timeline {
                component: (*name).into(),
                name: "use".into(),
                external: false,
                resource: Some(*r),
                tokens: Vec::new(),
            });
        }
        Build { plan }
    }

    /// A new point.
    pub fn point(&mut self, name: &str, contingent: bool) -> TimePointId {
        let net = &mut self.plan.network;
        net.time_points.push(TimePoint {
            name: name.into(),
            contingent,
        });
        TimePointId(net.time_points.len() as u32 - 1)
    }

    /// `to − from ∈ [lo, hi]`.
    pub fn req(&mut self, from: TimePointId, to: TimePointId, lo: i64, hi: Option<i64>) {
        self.plan.network.requirements.push(RequirementLink {
            from,
            to,
            bounds: iv(lo, hi),
        });
    }

    /// An activity `value(amount)` on timeline `tl`, starting at `at ∈ [lo, hi]` from the
    /// origin and lasting `dur` (nature's duration when `nature`); its start and end points.
    /// Activities are added timeline by timeline (token ids are dense in timeline order).
    pub fn activity(
        &mut self,
        tl: usize,
        value: &str,
        amount: i64,
        at: (i64, Option<i64>),
        dur: (i64, i64),
        nature: bool,
    ) -> (TimePointId, TimePointId) {
        assert!(
            self.plan.timelines[tl + 1..]
                .iter()
                .all(|t| t.tokens.is_empty()),
            "activities are added timeline by timeline"
        );
        let id = self.plan.tokens().count() as u32;
        let start = self.point(&format!("{value}{id}.start"), false);
        let end = self.point(&format!("{value}{id}.end"), nature);
        self.req(TimePointId::ORIGIN, start, at.0, at.1);
        if nature {
            self.plan.network.contingents.push(ContingentLink {
                activation: start,
                contingent: end,
                bounds: iv(dur.0, Some(dur.1)),
            });
        } else {
            self.req(start, end, dur.0, Some(dur.1));
        }
        self.plan.timelines[tl].tokens.push(Token {
            id: TokenId(id),
            value: value.into(),
            parameters: vec![ParamValue::Int(amount)],
            controllability: if nature {
                Controllability::Uncontrollable
            } else {
                Controllability::Controllable
            },
            role: TokenRole::Planned,
            label: None,
            start,
            end,
            start_window: iv(at.0, at.1.or(Some(100))),
            end_window: iv(0, Some(100)),
            duration: iv(dur.0, Some(dur.1)),
        });
        (start, end)
    }

    /// The plan (checked well-formed).
    pub fn done(self) -> Plan {
        self.plan.check_well_formed().expect("a well-formed plan");
        self.plan
    }
}

/// One random activity.
#[derive(Clone, Debug)]
pub struct Act {
    /// A consumable's production (else a consumption); ignored on a renewable.
    pub produce: bool,
    /// Amount, 1 to 3.
    pub amount: i64,
    /// Start window from the origin, `[lo, lo + width]`.
    pub at: (i64, i64),
    /// Duration `[lo, lo + width]`, `lo ≥ 1`.
    pub dur: (i64, i64),
    /// Nature ends it.
    pub nature: bool,
}

/// A random resource plan: one resource and its activities, some ordered.
#[derive(Clone, Debug)]
pub struct Case {
    /// A renewable of this capacity, else a consumable.
    pub capacity: Option<i64>,
    /// The consumable's `(initial, max)`, min 0.
    pub levels: (i64, i64),
    /// The activities.
    pub acts: Vec<Act>,
    /// `(i, j, meets)`: activity `j` starts at or after activity `i` ends (exactly then when
    /// `meets`: the planner's `MEETS`, a `[0, 0]` link the encoding may merge).
    pub before: Vec<(usize, usize, bool)>,
}

impl Case {
    /// The plan.
    pub fn plan(&self) -> Plan {
        let res = match self.capacity {
            Some(capacity) => Resource::Renewable { capacity },
            None => Resource::Consumable {
                min: 0,
                max: self.levels.1,
                initial: self.levels.0,
            },
        };
        let mut b = Build::new(&[("Res", res)]);
        let mut points = Vec::new();
        for a in &self.acts {
            let value = match (self.capacity, a.produce) {
                (Some(_), _) => "REQUIREMENT",
                (None, true) => "PRODUCTION",
                (None, false) => "CONSUMPTION",
            };
            points.push(b.activity(
                0,
                value,
                a.amount,
                (a.at.0, Some(a.at.0 + a.at.1)),
                (a.dur.0, a.dur.0 + a.dur.1),
                a.nature,
            ));
        }
        for &(i, j, meets) in &self.before {
            let (i, j) = (i % points.len(), j % points.len());
            if i != j {
                b.req(points[i].1, points[j].0, 0, meets.then_some(0));
            }
        }
        b.done()
    }
}

/// Small cases: 1 to 3 activities, bounds up to 6, at most 2 of nature's.
pub fn case() -> impl Strategy<Value = Case> {
    let act = (
        any::<bool>(),
        1i64..=3,
        (0i64..=3, 0i64..=3),
        (1i64..=2, 0i64..=3),
        prop::bool::weighted(0.5),
    )
        .prop_map(|(produce, amount, at, dur, nature)| Act {
            produce,
            amount,
            at,
            dur,
            nature,
        });
    (
        prop_oneof![Just(None), (1i64..=3).prop_map(Some)],
        (0i64..=4, 0i64..=4),
        prop::collection::vec(act, 1..=3),
        prop::collection::vec((0usize..3, 0usize..3, any::<bool>()), 0..=2),
    )
        .prop_map(|(capacity, (initial, room), acts, before)| Case {
            capacity,
            levels: (initial, initial + room),
            acts,
            before,
        })
}
