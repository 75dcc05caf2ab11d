//! The search with resources against brute force (`planner::search`'s *Resources*): on random
//! small problems whose only choices are when activities happen (one `Work` goal per arm, each
//! arm's rule puts one activity on a shared resource), a plan exists iff some integer schedule
//! of the goals' windows respects the resource, and every plan found passes the independent
//! validator. (Why the search is complete on this family: given a schedule σ that respects the
//! resource, every flaw has a resolver that σ satisfies — a pair of a critical set that σ does
//! not overlap, a production σ puts before the consumption, a consumption σ puts after — so
//! the search never loses σ.)

mod common;

use common::load_text;
use planner::search::{plan, Options, Outcome};
use planner::validate::validate;
use proptest::prelude::*;

const HORIZON: i64 = 20;

#[derive(Clone, Debug)]
struct Arm {
    /// Earliest start and the width of the start window.
    earliest: i64,
    width: i64,
    duration: i64,
    /// The activity's amount: requirement (renewable), consumption if negative, production if
    /// positive (consumable).
    amount: i64,
}

#[derive(Clone, Debug)]
struct Case {
    renewable: bool,
    /// Capacity (renewable) or `(min, max, initial)`.
    capacity: i64,
    levels: (i64, i64, i64),
    arms: Vec<Arm>,
}

fn arm(renewable: bool) -> impl Strategy<Value = Arm> {
    let amount = if renewable {
        (1i64..=6).boxed()
    } else {
        prop_oneof![(-6i64..=-1), (1i64..=6)].boxed()
    };
    (0i64..=8, 0i64..=5, 1i64..=5, amount).prop_map(|(earliest, width, duration, amount)| Arm {
        earliest,
        width,
        duration,
        amount,
    })
}

fn case() -> impl Strategy<Value = Case> {
    any::<bool>().prop_flat_map(|renewable| {
        (
            Just(renewable),
            4i64..=10,
            (0i64..=3, 6i64..=12, 0i64..=12),
            prop::collection::vec(arm(renewable), 2..=4),
        )
            .prop_map(|(renewable, capacity, (min, max, initial), mut arms)| {
                // Amounts the front end accepts: at most the capacity (or max - min).
                let most = if renewable { capacity } else { max - min };
                for a in &mut arms {
                    a.amount = a.amount.clamp(-most, most);
                }
                Case {
                    renewable,
                    capacity,
                    levels: (min, max, initial.clamp(min, max)),
                    arms,
                }
            })
    })
}

fn texts(c: &Case) -> (String, String) {
    let resource = if c.renewable {
        format!("COMP_TYPE RenewableResource R ({})", c.capacity)
    } else {
        let (min, max, initial) = c.levels;
        format!("COMP_TYPE ConsumableResource R ({min}, {max}, {initial})")
    };
    let mut d = format!(
        "DOMAIN P {{\n  TEMPORAL_MODULE tm = [0, {HORIZON}], 100;\n  {resource}\n  \
         COMPONENT Res {{FLEXIBLE r(primitive)}} : R;\n"
    );
    let mut p = String::from("PROBLEM Q (DOMAIN P) {\n");
    for (i, a) in c.arms.iter().enumerate() {
        let (value, amount) = match (c.renewable, a.amount > 0) {
            (true, _) => ("REQUIREMENT", a.amount),
            (false, true) => ("PRODUCTION", a.amount),
            (false, false) => ("CONSUMPTION", -a.amount),
        };
        d += &format!(
            "  COMP_TYPE SingletonStateVariable Arm{i}T (Idle(), Work()) {{\n    \
             VALUE Idle() [1, +INF] MEETS {{ Work(); }}\n    \
             VALUE Work() [{dur}, {dur}] MEETS {{ Idle(); }} }}\n  \
             COMPONENT Arm{i} {{FLEXIBLE arm(primitive)}} : Arm{i}T;\n  \
             SYNCHRONIZE Arm{i}.arm {{ VALUE Work() {{ x <!> Res.r.{value}(?a); EQUALS x; ?a = {amount}; }} }}\n",
            dur = a.duration
        );
        p += &format!(
            "  g{i} <goal> Arm{i}.arm.Work() AT [{}, {}] [0, {HORIZON}] [{dur}, {dur}];\n",
            a.earliest,
            a.earliest + a.width,
            dur = a.duration
        );
    }
    d += "}\n";
    p += "}\n";
    (d, p)
}

/// Whether some integer choice of the goals' starts keeps the resource in its bounds (the
/// semantics of `planner::plan::Resource`, written out on its own).
fn brute_force(c: &Case) -> bool {
    let mut starts = vec![0i64; c.arms.len()];
    fn go(c: &Case, k: usize, starts: &mut Vec<i64>) -> bool {
        if k == c.arms.len() {
            return safe(c, starts);
        }
        let a = &c.arms[k];
        for s in a.earliest..=a.earliest + a.width {
            if s + a.duration > HORIZON {
                break;
            }
            starts[k] = s;
            if go(c, k + 1, starts) {
                return true;
            }
        }
        false
    }
    go(c, 0, &mut starts)
}

fn safe(c: &Case, starts: &[i64]) -> bool {
    (0..=HORIZON).all(|t| {
        if c.renewable {
            let held: i64 = c
                .arms
                .iter()
                .zip(starts)
                .filter(|(a, &s)| s <= t && t < s + a.duration)
                .map(|(a, _)| a.amount)
                .sum();
            held <= c.capacity
        } else {
            let (min, max, initial) = c.levels;
            let level = initial
                + c.arms
                    .iter()
                    .zip(starts)
                    .map(|(a, &s)| match a.amount > 0 {
                        true if s + a.duration <= t => a.amount,
                        false if s <= t => a.amount,
                        _ => 0,
                    })
                    .sum::<i64>();
            (min..=max).contains(&level)
        }
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn plans_exactly_when_a_schedule_exists(c in case()) {
        let (ddl, pdl) = texts(&c);
        let (d, p) = load_text(&ddl, &pdl);
        let out = plan(&d, &p, &Options::default()).expect("plans");
        let exists = brute_force(&c);
        match out {
            Outcome::Found { plan, .. } => {
                prop_assert!(exists, "a plan where no schedule exists:\n{ddl}\n{pdl}");
                let report = validate(&d, &p, &plan);
                prop_assert!(report.is_valid(), "{report}\n{ddl}\n{pdl}");
            }
            Outcome::Exhausted { .. } => {
                prop_assert!(!exists, "no plan, but a schedule exists:\n{ddl}\n{pdl}");
            }
            Outcome::Limit { .. } => prop_assert!(false, "limit on a tiny problem:\n{ddl}\n{pdl}"),
        }
    }
}
