//! The search's depth is bounded by memory, not by the thread's stack (issue 14): 450
//! independent goals, each on its own timeline, used to overflow the stack (one recursion
//! per search node) and abort the process.

use planner::search::{plan, Options, Outcome};
use planner::validate::validate;

/// `n` components, each with one goal `Busy` (lasting 10) on its own timeline.
fn many_goals(n: usize) -> (String, String) {
    let mut d = String::from(
        "DOMAIN MANY { TEMPORAL_MODULE tm = [0, 1000], 100;\n\
         COMP_TYPE SingletonStateVariable TaskType (Idle(), Busy()) {\n\
         VALUE Idle() [1, +INF] MEETS { Busy(); }  VALUE Busy() [10, 10] MEETS { Idle(); } }\n",
    );
    let mut p = String::from("PROBLEM MANYP (DOMAIN MANY) {\n");
    for i in 0..n {
        d += &format!("COMPONENT C{i} {{FLEXIBLE t(primitive)}} : TaskType;\n");
        p += &format!("g{i} <goal> C{i}.t.Busy() AT [0, +INF] [1, +INF] [10, 10];\n");
    }
    d += "}\n";
    p += "}\n";
    (d, p)
}

/// Runs on the test harness's thread, with its default stack (2 MiB unless RUST_MIN_STACK).
#[test]
fn four_hundred_fifty_independent_goals_plan_without_overflowing_the_stack() {
    let (d, p) = many_goals(450);
    let (domain, problem) = domain_lang::lower::load(&d, Some(&p)).expect("the files load");
    let problem = problem.expect("a problem");
    let opts = Options {
        time_limit: None,
        ..Options::default()
    };
    match plan(&domain, &problem, &opts) {
        Ok(Outcome::Found { plan, dc, stats }) => {
            assert!(dc);
            assert_eq!(plan.timelines.len(), 450);
            assert!(stats.nodes >= 450 * 4, "{stats:?}");
            let r = validate(&domain, &problem, &plan);
            assert!(r.is_valid(), "{r}");
        }
        other => panic!("expected a plan, got {other:?}"),
    }
}
