//! `planner::validate` on resource timelines: every bound over every schedule of the network,
//! exactly (the module documentation of the validator's `resource` part has the argument).
//! The plans are built by hand over an inline domain; the last test compares the validator
//! with a brute force over every integer schedule of random small plans.

mod common;

use planner::plan::{
    ContingentLink, Controllability, ParamValue, Plan, RequirementLink, Resource, TimePoint,
    TimePointId, Timeline, Token, TokenId, TokenRole,
};
use planner::time::{Bound, Interval};
use planner::validate::{validate, Report, ResourceBound, ResourceViolation, ViolationKind};
use proptest::prelude::*;

const DOMAIN: &str = r#"DOMAIN R {
    TEMPORAL_MODULE temporal_module = [0, 100], 100;
    COMP_TYPE RenewableResource ArmType (10)
    COMP_TYPE ConsumableResource BatteryType (5, 35)
    COMP_TYPE ConsumableResource TankType (0, 20, 5)
    COMP_TYPE SingletonStateVariable ModeType (Idle(), Busy()) {
        VALUE Idle() [1, +INF]
        MEETS { Busy(); }
        VALUE Busy() [5, 10]
        MEETS { Idle(); }
    }
    COMPONENT Arm {FLEXIBLE use(functional)} : ArmType;
    COMPONENT Battery {FLEXIBLE level(functional)} : BatteryType;
    COMPONENT Tank {FLEXIBLE level(functional)} : TankType;
    COMPONENT Mode {FLEXIBLE mode(trex_external)} : ModeType;
}"#;

const PROBLEM: &str = "PROBLEM P (DOMAIN R) { }";

/// The plan timelines, in the domain's order.
const ARM: usize = 0;
const BATTERY: usize = 1;
const TANK: usize = 2;
const MODE: usize = 3;

/// A plan under construction: the four timelines, empty, and the origin.
struct Build {
    plan: Plan,
}

/// A token's two points.
#[derive(Clone, Copy)]
struct Span {
    start: TimePointId,
    end: TimePointId,
}

impl Build {
    fn new() -> Build {
        let mut plan = Plan::new(0, 100);
        plan.complete_timelines = false;
        let tl = |component: &str, name: &str, resource| Timeline {
            component: component.into(),
            name: name.into(),
            external: false,
            resource,
            tokens: Vec::new(),
        };
        plan.timelines = vec![
            tl("Arm", "use", Some(Resource::Renewable { capacity: 10 })),
            tl(
                "Battery",
                "level",
                Some(Resource::Consumable {
                    min: 5,
                    max: 35,
                    initial: 35,
                }),
            ),
            tl(
                "Tank",
                "level",
                Some(Resource::Consumable {
                    min: 0,
                    max: 20,
                    initial: 5,
                }),
            ),
            tl("Mode", "mode", None),
        ];
        Build { plan }
    }

    fn point(&mut self, name: String, contingent: bool) -> TimePointId {
        let tps = &mut self.plan.network.time_points;
        tps.push(TimePoint { name, contingent });
        TimePointId(tps.len() as u32 - 1)
    }

    /// `to − from ∈ [lo, hi]`.
    fn link(&mut self, from: TimePointId, to: TimePointId, lo: i64, hi: Bound) {
        self.plan.network.requirements.push(RequirementLink {
            from,
            to,
            bounds: Interval::new(Bound::Finite(lo), hi),
        });
    }

    fn token(
        &mut self,
        tl: usize,
        value: &str,
        parameters: Vec<ParamValue>,
        controllability: Controllability,
        label: &str,
        span: Span,
    ) {
        self.plan.timelines[tl].tokens.push(Token {
            id: TokenId(0),
            value: value.into(),
            parameters,
            controllability,
            role: TokenRole::Planned,
            label: Some(label.into()),
            start: span.start,
            end: span.end,
            start_window: Interval::ZERO,
            end_window: Interval::ZERO,
            duration: Interval::ZERO,
        });
    }

    /// A resource activity starting in `start` and lasting `duration`, inside the horizon.
    fn activity(
        &mut self,
        tl: usize,
        value: &str,
        amount: ParamValue,
        label: &str,
        start: (i64, i64),
        duration: (i64, i64),
    ) -> Span {
        let s = self.point(format!("{label}.start"), false);
        let e = self.point(format!("{label}.end"), false);
        self.link(TimePointId::ORIGIN, s, start.0, Bound::Finite(start.1));
        self.link(s, e, duration.0, Bound::Finite(duration.1));
        self.link(TimePointId::ORIGIN, e, 0, Bound::Finite(100));
        let span = Span { start: s, end: e };
        self.token(
            tl,
            value,
            vec![amount],
            Controllability::Controllable,
            label,
            span,
        );
        span
    }

    fn act(
        &mut self,
        tl: usize,
        value: &str,
        amount: i64,
        label: &str,
        start: (i64, i64),
        duration: (i64, i64),
    ) -> Span {
        self.activity(tl, value, ParamValue::Int(amount), label, start, duration)
    }

    /// `Mode.mode.Busy` from `start`, ended by nature 5 to 10 later.
    fn busy(&mut self, start: i64) -> Span {
        let s = self.point("busy.start".into(), false);
        let e = self.point("busy.end".into(), true);
        self.link(TimePointId::ORIGIN, s, start, Bound::Finite(start));
        self.plan.network.contingents.push(ContingentLink {
            activation: s,
            contingent: e,
            bounds: Interval::finite(5, 10),
        });
        let span = Span { start: s, end: e };
        self.token(
            MODE,
            "Busy",
            Vec::new(),
            Controllability::Uncontrollable,
            "busy",
            span,
        );
        span
    }

    /// The plan, its token ids in timeline order and its windows the network's.
    fn done(mut self) -> Plan {
        let tokens = self
            .plan
            .timelines
            .iter_mut()
            .flat_map(|t| t.tokens.iter_mut());
        for (id, t) in tokens.enumerate() {
            t.id = TokenId(id as u32);
        }
        self.plan
            .refresh_windows()
            .expect("the test plan is consistent");
        self.plan
    }
}

fn check(plan: &Plan) -> Report {
    let (d, p) = common::load_text(DOMAIN, PROBLEM);
    let r = validate(&d, &p, plan);
    eprintln!("{r}");
    r
}

/// The plan's only violation, a resource bound broken.
fn the_resource_violation(r: &Report) -> &ResourceViolation {
    let kinds: Vec<ViolationKind> = r.violations.iter().map(|v| v.kind).collect();
    assert_eq!(kinds, vec![ViolationKind::Resource], "{r}");
    r.violations[0].resource.as_deref().expect("resource data")
}

fn labels(v: &ResourceViolation) -> Vec<&str> {
    let mut l: Vec<&str> = v
        .activities
        .iter()
        .filter_map(|a| a.label.as_deref())
        .collect();
    l.sort_unstable();
    l
}

#[test]
fn two_requirements_that_may_overlap_beyond_the_capacity_are_rejected_naming_both() {
    let mut b = Build::new();
    b.act(ARM, "REQUIREMENT", 6, "a", (0, 10), (5, 5));
    b.act(ARM, "REQUIREMENT", 5, "b", (0, 10), (5, 5));
    let r = check(&b.done());
    let v = the_resource_violation(&r);
    assert_eq!(v.timeline, "Arm.use");
    assert_eq!(
        (v.bound, v.limit, v.level),
        (ResourceBound::Capacity, 10, 11)
    );
    assert_eq!(labels(v), ["a", "b"]);
    // Both may start at 0 and end by 15: they overlap somewhere in [0, 15).
    assert_eq!((v.from.0, v.until.0), (Bound::Finite(0), Bound::Finite(15)));
    // The same data in both renderings.
    let text = r.to_string();
    assert!(text.contains("REQUIREMENT(6) #0 a") && text.contains("REQUIREMENT(5) #1 b"));
    assert!(text.contains("[0, 15)"), "{text}");
    let json = serde_json::to_value(&r).unwrap();
    let res = &json["violations"][0]["resource"];
    assert_eq!(res["bound"], "capacity");
    assert_eq!(res["level"], 11);
    assert_eq!(res["activities"][1]["amount"], 5);
    assert_eq!(json["violations"][0]["kind"], "resource");
}

#[test]
fn the_same_requirements_ordered_by_a_precedence_are_accepted() {
    for (lo, hi) in [
        (0, Bound::PosInf),
        (0, Bound::Finite(0)),
        (3, Bound::Finite(7)),
    ] {
        let mut b = Build::new();
        let a = b.act(ARM, "REQUIREMENT", 6, "a", (0, 10), (5, 5));
        let c = b.act(ARM, "REQUIREMENT", 5, "b", (0, 30), (5, 5));
        // `b` starts at or after `a` ends (exactly then: the half-open interval frees a's
        // units for b at that instant).
        b.link(a.end, c.start, lo, hi);
        assert!(check(&b.done()).is_valid());
    }
}

#[test]
fn requirements_that_may_overlap_two_by_two_may_all_overlap_at_once() {
    // In an STN, pairwise possible overlap is overlap of all at once: the strict system
    // `start_i < end_j` has only cycles whose weights are sums of `d(start_i, end_j)`, each
    // positive when the pair may overlap. So three requirements that may meet pairwise
    // exceed the capacity together, even when the windows make every pair meet differently.
    let mut b = Build::new();
    let a = b.act(ARM, "REQUIREMENT", 4, "a", (0, 4), (2, 6));
    b.act(ARM, "REQUIREMENT", 4, "b", (3, 8), (2, 3));
    let c = b.act(ARM, "REQUIREMENT", 4, "c", (6, 9), (1, 4));
    b.link(a.end, c.start, -2, Bound::PosInf);
    let r = check(&b.done());
    let v = the_resource_violation(&r);
    assert_eq!(v.level, 12);
    assert_eq!(labels(v), ["a", "b", "c"]);
}

#[test]
fn a_chain_of_windows_never_holds_all_its_requirements_at_once() {
    // `a` and `b` may overlap, `b` and `c` too, `a` and `c` never: 4 + 5 and 5 + 4 fit in 10,
    // 4 + 5 + 4 would not.
    let chain = |c_start: (i64, i64)| {
        let mut b = Build::new();
        b.act(ARM, "REQUIREMENT", 4, "a", (0, 2), (8, 10));
        b.act(ARM, "REQUIREMENT", 5, "b", (4, 6), (8, 10));
        b.act(ARM, "REQUIREMENT", 4, "c", c_start, (1, 8));
        check(&b.done())
    };
    assert!(chain((12, 14)).is_valid());
    // Let `c` start at 11, before `a` may end (12): all three may hold at once.
    let r = chain((11, 14));
    let v = the_resource_violation(&r);
    assert_eq!((v.level, labels(v)), (13, vec!["a", "b", "c"]));
    assert_eq!(
        (v.from.0, v.until.0),
        (Bound::Finite(11), Bound::Finite(12))
    );
}

#[test]
fn an_open_amount_is_judged_by_its_largest_value() {
    let plan = |hi: i64| {
        let mut b = Build::new();
        let open = ParamValue::Range { lo: 3, hi };
        b.activity(ARM, "REQUIREMENT", open, "a", (0, 10), (5, 5));
        b.act(ARM, "REQUIREMENT", 5, "b", (0, 10), (5, 5));
        b.done()
    };
    assert!(check(&plan(5)).is_valid());
    let r = check(&plan(6));
    assert_eq!(the_resource_violation(&r).level, 11);
}

/// Battery (min 5, max 35, starts at 35): consumptions `c1` of 20 at 10 and `c2` of 15 at 20,
/// and a production `p` of 10, placed by `place(b, [c1, c2, p])`.
fn battery(place: impl FnOnce(&mut Build, [Span; 3])) -> Report {
    let mut b = Build::new();
    let c1 = b.act(BATTERY, "CONSUMPTION", 20, "c1", (10, 10), (1, 5));
    let c2 = b.act(BATTERY, "CONSUMPTION", 15, "c2", (20, 20), (1, 5));
    let p = b.act(BATTERY, "PRODUCTION", 10, "p", (0, 40), (1, 5));
    place(&mut b, [c1, c2, p]);
    check(&b.done())
}

#[test]
fn consumptions_before_any_production_below_the_least_level_are_rejected() {
    let r = battery(|b, [_, c2, p]| b.link(c2.start, p.end, 1, Bound::PosInf));
    let v = the_resource_violation(&r);
    assert_eq!((v.bound, v.limit, v.level), (ResourceBound::Min, 5, 0));
    assert_eq!(labels(v), ["c1", "c2"]);
    assert_eq!(v.from.0, Bound::Finite(20));
}

#[test]
fn a_production_ordered_before_the_consumption_is_accepted() {
    // 35 − 20 = 15, + 10 = 25, − 15 = 10: never below 5 (nor above 35), even when the
    // production comes at the instant of a consumption.
    let r = battery(|b, [c1, c2, p]| {
        b.link(c1.start, p.end, 0, Bound::PosInf);
        b.link(p.end, c2.start, 0, Bound::PosInf);
    });
    assert!(r.is_valid());
    // Producing before the first consumption would overflow: 35 + 10.
    let r = battery(|b, [_, _, p]| b.link(TimePointId::ORIGIN, p.end, 0, Bound::Finite(9)));
    let v = the_resource_violation(&r);
    assert_eq!(
        (v.bound, v.level, labels(v)),
        (ResourceBound::Max, 45, vec!["p"])
    );
}

#[test]
fn a_production_that_may_come_after_the_consumption_is_rejected() {
    // Between the consumptions, or after the second: some schedule reaches 0.
    let r = battery(|b, [_, _, p]| b.link(TimePointId::ORIGIN, p.end, 11, Bound::Finite(40)));
    let v = the_resource_violation(&r);
    assert_eq!((v.bound, v.level), (ResourceBound::Min, 0));
    assert_eq!(labels(v), ["c1", "c2"]);
}

#[test]
fn productions_above_the_greatest_level_are_rejected_unless_a_consumption_comes_between() {
    // Tank (min 0, max 20, starts at 5).
    let tank = |between: bool| {
        let mut b = Build::new();
        let p1 = b.act(TANK, "PRODUCTION", 10, "p1", (0, 10), (1, 5));
        let p2 = b.act(TANK, "PRODUCTION", 10, "p2", (0, 30), (1, 5));
        let c = b.act(TANK, "CONSUMPTION", 5, "c", (0, 30), (1, 5));
        if between {
            b.link(p1.end, c.start, 0, Bound::PosInf);
            b.link(c.start, p2.end, 0, Bound::PosInf);
        }
        check(&b.done())
    };
    // 5 + 10 − 5 + 10 = 20 (and 5 − 5 = 0 when the consumption comes first).
    assert!(tank(true).is_valid());
    let r = tank(false);
    let v = the_resource_violation(&r);
    assert_eq!((v.bound, v.limit, v.level), (ResourceBound::Max, 20, 25));
    assert_eq!(labels(v), ["p1", "p2"]);
}

#[test]
fn a_production_at_the_end_of_an_uncontrollable_token_is_read_as_nature_s_range() {
    // The production ends with `Busy`, which nature ends 5 to 10 after 10: in [15, 20].
    let tank = |consume_at: i64| {
        let mut b = Build::new();
        let busy = b.busy(10);
        let p = b.act(TANK, "PRODUCTION", 5, "p", (0, 20), (1, 20));
        b.link(busy.end, p.end, 0, Bound::Finite(0));
        b.act(
            TANK,
            "CONSUMPTION",
            8,
            "c",
            (consume_at, consume_at),
            (1, 5),
        );
        check(&b.done())
    };
    // At 18 nature may not have produced yet: 5 − 8.
    let r = tank(18);
    let v = the_resource_violation(&r);
    assert_eq!(
        (v.bound, v.level, labels(v)),
        (ResourceBound::Min, -3, vec!["c"])
    );
    assert_eq!(
        (v.from.0, v.until.0),
        (Bound::Finite(18), Bound::Finite(20))
    );
    // At 20 the production has come, at the latest at the same instant: 5 + 5 − 8.
    assert!(tank(20).is_valid());
}

#[test]
fn a_wrong_activity_on_a_resource_timeline_is_rejected() {
    let kinds = |f: &dyn Fn(&mut Build)| {
        let mut b = Build::new();
        f(&mut b);
        let r = check(&b.done());
        r.violations.iter().map(|v| v.kind).collect::<Vec<_>>()
    };
    // A consumption on a renewable, a requirement on a consumable.
    for (tl, value) in [(ARM, "CONSUMPTION"), (TANK, "REQUIREMENT")] {
        let ks = kinds(&|b| {
            b.act(tl, value, 1, "x", (0, 10), (1, 5));
        });
        assert!(
            !ks.is_empty() && ks.iter().all(|&k| k == ViolationKind::Value),
            "{ks:?}"
        );
    }
    // An amount above the capacity, a negative one, none, a state variable's value.
    for amount in [
        ParamValue::Int(11),
        ParamValue::Int(-1),
        ParamValue::Range { lo: 2, hi: 12 },
        ParamValue::Sym("x".into()),
    ] {
        let ks = kinds(&|b| {
            b.activity(ARM, "REQUIREMENT", amount.clone(), "x", (0, 10), (1, 5));
        });
        assert!(ks.contains(&ViolationKind::Value), "{ks:?}");
    }
    let ks = kinds(&|b| {
        b.act(ARM, "Busy", 1, "x", (0, 10), (1, 5));
    });
    assert!(ks.contains(&ViolationKind::Value), "{ks:?}");
    // A requirement shorter than the value's least duration (1).
    let ks = kinds(&|b| {
        b.act(ARM, "REQUIREMENT", 1, "x", (0, 10), (0, 5));
    });
    assert_eq!(ks, vec![ViolationKind::Duration]);
    // An activity that may end after the horizon.
    let ks = kinds(&|b| {
        let s = b.point("late.start".into(), false);
        let e = b.point("late.end".into(), false);
        b.link(TimePointId::ORIGIN, s, 90, Bound::Finite(95));
        b.link(s, e, 1, Bound::Finite(20));
        let span = Span { start: s, end: e };
        b.token(
            ARM,
            "REQUIREMENT",
            vec![ParamValue::Int(1)],
            Controllability::Controllable,
            "late",
            span,
        );
    });
    assert_eq!(ks, vec![ViolationKind::Horizon]);
}

#[test]
fn the_resource_of_a_timeline_is_the_domain_s() {
    let mut wrong = Build::new();
    wrong.plan.timelines[ARM].resource = Some(Resource::Renewable { capacity: 12 });
    wrong.plan.timelines[BATTERY].resource = Some(Resource::Consumable {
        min: 5,
        max: 35,
        initial: 5,
    });
    wrong.plan.timelines[TANK].resource = None;
    wrong.plan.timelines[MODE].resource = Some(Resource::Renewable { capacity: 1 });
    let r = check(&wrong.done());
    let ks: Vec<ViolationKind> = r.violations.iter().map(|v| v.kind).collect();
    assert_eq!(ks, vec![ViolationKind::Timeline; 4], "{r}");
    // No resource timeline at all: no activity, nothing to check.
    let mut none = Build::new();
    none.plan.timelines.drain(..MODE);
    assert!(check(&none.done()).is_valid());
}

/// One random activity: its timeline's kind, amount, start window and duration bounds.
#[derive(Clone, Debug)]
struct RandomActivity {
    production: bool,
    amount: i64,
    start: (i64, i64),
    duration: (i64, i64),
}

fn random_activity() -> impl Strategy<Value = RandomActivity> {
    (any::<bool>(), 0i64..=7, 0i64..6, 0i64..3, 1i64..3, 0i64..2).prop_map(
        |(production, amount, s, ws, d, wd)| RandomActivity {
            production,
            amount,
            start: (s, s + ws),
            duration: (d, d + wd),
        },
    )
}

/// A random link `to − from ∈ [lo, lo + w]` between two activity points (by index: activity
/// `i / 2`, its start when `i` is even).
fn random_link() -> impl Strategy<Value = (usize, usize, i64, i64)> {
    (0usize..10, 0usize..10, -4i64..4, 0i64..5)
}

/// Every integer schedule of the activities and links, each as the points' times.
fn schedules(acts: &[RandomActivity], links: &[(usize, usize, i64, i64)]) -> Vec<Vec<i64>> {
    let mut all = vec![Vec::new()];
    for a in acts {
        let mut next = Vec::new();
        for times in &all {
            for s in a.start.0..=a.start.1 {
                for d in a.duration.0..=a.duration.1 {
                    let mut t: Vec<i64> = times.clone();
                    t.extend([s, s + d]);
                    next.push(t);
                }
            }
        }
        all = next;
    }
    all.retain(|t| {
        links
            .iter()
            .all(|&(x, y, lo, w)| (lo..=lo + w).contains(&(t[y] - t[x])))
    });
    all
}

/// Whether some schedule breaks the bound at some instant: the level after every event of
/// every instant (integer times suffice: events happen at integer times only).
fn brute_violates(renewable: bool, acts: &[RandomActivity], scheds: &[Vec<i64>]) -> bool {
    scheds.iter().any(|t| {
        let last = t.iter().copied().max().unwrap_or(0);
        (0..=last).any(|now| {
            let mut level = if renewable { 0 } else { 5 };
            for (i, a) in acts.iter().enumerate() {
                let (s, e) = (t[2 * i], t[2 * i + 1]);
                if renewable {
                    if s <= now && now < e {
                        level += a.amount;
                    }
                } else if a.production && e <= now {
                    level += a.amount;
                } else if !a.production && s <= now {
                    level -= a.amount;
                }
            }
            if renewable {
                level > 10
            } else {
                !(0..=20).contains(&level)
            }
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// The validator rejects a random small plan exactly when some integer schedule of its
    /// network breaks a bound. Integer schedules are enough: the data are integers, and a cut
    /// of the network (the events up to an instant) is consistent in dense time exactly when
    /// it is with integers (`d(x, y) > 0` is `d(x, y) ≥ 1`), so both see the same levels.
    #[test]
    fn the_validator_rejects_exactly_what_some_schedule_breaks(
        renewable in any::<bool>(),
        acts in prop::collection::vec(random_activity(), 2..=5),
        links in prop::collection::vec(random_link(), 0..=2),
    ) {
        let n = 2 * acts.len();
        let links: Vec<_> = links.into_iter().map(|(x, y, lo, w)| (x % n, y % n, lo, w)).collect();
        let scheds = schedules(&acts, &links);
        prop_assume!(!scheds.is_empty());
        let mut b = Build::new();
        let mut points = Vec::new();
        for (i, a) in acts.iter().enumerate() {
            let (tl, value) = match (renewable, a.production) {
                (true, _) => (ARM, "REQUIREMENT"),
                (false, true) => (TANK, "PRODUCTION"),
                (false, false) => (TANK, "CONSUMPTION"),
            };
            let s = b.act(tl, value, a.amount, &format!("x{i}"), a.start, a.duration);
            points.extend([s.start, s.end]);
        }
        for &(x, y, lo, w) in &links {
            b.link(points[x], points[y], lo, Bound::Finite(lo + w));
        }
        let r = check(&b.done());
        let kinds: Vec<ViolationKind> = r.violations.iter().map(|v| v.kind).collect();
        prop_assert!(kinds.iter().all(|&k| k == ViolationKind::Resource), "{}", r);
        prop_assert_eq!(!r.is_valid(), brute_violates(renewable, &acts, &scheds), "{}", r);
    }
}
