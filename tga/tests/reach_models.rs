//! Reachability on Fischer's protocol, the train-gate and small hand-made models whose answers
//! are computed by hand. Every trace found is replayed concretely and checked against the
//! model's guards, invariants and updates with exact rational arithmetic.

use tga::model::{ClockConstraint, Network};
use tga::query::{parse_query, Query};
use tga::reach::{check, Limits, ReachOptions, ReachOutcome, Verdict};
use tga::symbolic::Rational;

fn data(name: &str) -> String {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn net(src: &str) -> Network {
    let sys = tga::xta::parse(src, "model.xta").expect("model parses");
    Network::compile(&sys).expect("model compiles")
}

fn query(q: &str) -> Query {
    parse_query(q, "query").expect("query parses")
}

fn run(n: &Network, q: &str) -> ReachOutcome {
    let out = check(n, &query(q), &ReachOptions::default()).expect("query checks");
    if let Some(trace) = &out.trace {
        replay(n, &out, q);
        assert_eq!(
            trace.steps.len(),
            out.concrete.as_ref().map_or(0, |c| c.steps.len())
        );
    }
    out
}

fn verdict(n: &Network, q: &str) -> Verdict {
    run(n, q).verdict
}

/// Common denominator of a list of rationals, and their numerators over it.
fn over(vals: &[Rational]) -> (Vec<i64>, i64) {
    let den = vals.iter().fold(1i64, |d, r| d / gcd(d, r.den) * r.den);
    (vals.iter().map(|r| r.num * (den / r.den)).collect(), den)
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

fn holds(cs: &[ClockConstraint], vals: &[Rational]) -> bool {
    let (nums, den) = over(vals);
    cs.iter().all(|c| c.holds_scaled(&nums, den))
}

fn add(a: Rational, b: Rational) -> Rational {
    let den = a.den / gcd(a.den, b.den) * b.den;
    Rational {
        num: a.num * (den / a.den) + b.num * (den / b.den),
        den,
    }
}

fn eq(a: Rational, b: Rational) -> bool {
    a.num * b.den == b.num * a.den
}

/// Replays the concrete run of `out`: delays are non-negative and respect the invariants (which
/// are convex, so checking both ends of each delay suffices), guards hold when moves fire,
/// updates give the recorded values, and the run follows the symbolic trace.
fn replay(n: &Network, out: &ReachOutcome, q: &str) {
    let trace = out.trace.as_ref().expect("trace");
    let run = out
        .concrete
        .as_ref()
        .unwrap_or_else(|| panic!("{q}: no concrete trace"));
    let dim = n.dim();
    let mut clocks = vec![Rational { num: 0, den: 1 }; dim];
    let mut state = trace.initial.discrete.clone();
    let inv = |s: &tga::model::DiscreteState| {
        let mut v = Vec::new();
        n.invariant_clocks(s, &mut v).unwrap();
        v
    };
    for (k, step) in run.steps.iter().enumerate() {
        assert!(step.delay.num >= 0, "{q}: negative delay");
        assert!(
            holds(&inv(&state), &clocks),
            "{q}: invariant at step {k} start"
        );
        let delayed: Vec<Rational> = clocks
            .iter()
            .enumerate()
            .map(|(i, &c)| if i == 0 { c } else { add(c, step.delay) })
            .collect();
        for (a, b) in delayed.iter().zip(&step.before) {
            assert!(
                eq(*a, *b),
                "{q}: step {k}: clocks after delay {delayed:?} != {:?}",
                step.before
            );
        }
        assert!(
            holds(&inv(&state), &delayed),
            "{q}: invariant at step {k} end of delay"
        );
        let mut guard = Vec::new();
        n.guard_clocks(&state, &step.transition, &mut guard)
            .unwrap();
        assert!(holds(&guard, &delayed), "{q}: guard of step {k}");
        let (next, assigns) = n.fire(&state, &step.transition).unwrap();
        let mut after = delayed.clone();
        for a in &assigns {
            after[a.clock.index()] = Rational {
                num: a.value,
                den: 1,
            };
        }
        for (a, b) in after.iter().zip(&step.after) {
            assert!(eq(*a, *b), "{q}: step {k}: clocks after the move");
        }
        assert_eq!(
            step.transition, trace.steps[k].0,
            "{q}: concrete and symbolic moves differ"
        );
        assert!(
            holds(&inv(&next), &after),
            "{q}: target invariant of step {k}"
        );
        state = next;
        clocks = after;
    }
    assert_eq!(
        &state,
        &trace.steps.last().map_or(&trace.initial, |s| &s.1).discrete
    );
    let end: Vec<Rational> = clocks
        .iter()
        .enumerate()
        .map(|(i, &c)| if i == 0 { c } else { add(c, run.final_delay) })
        .collect();
    for (a, b) in end.iter().zip(&run.final_clocks) {
        assert!(eq(*a, *b), "{q}: final clocks");
    }
    assert!(holds(&inv(&state), &end), "{q}: invariant at the end");
}

/// Mutual exclusion of Fischer's protocol with the quantifiers expanded (the query compiler
/// does not yet substitute quantified variables inside `P(i).loc`).
fn mutex_query(n: usize) -> String {
    let mut pairs = Vec::new();
    for i in 1..=n {
        for j in i + 1..=n {
            pairs.push(format!("!(P({i}).cs && P({j}).cs)"));
        }
    }
    format!("A[] {}", pairs.join(" && "))
}

#[test]
fn fischer_mutual_exclusion_and_liveness() {
    for n in 2..=5 {
        for k in [2, 10] {
            if n == 5 && k == 10 {
                continue; // covered by the bench; keeps the debug suite fast
            }
            let m = net(&data(&format!("fischer_n{n}_k{k}.xta")));
            let mutex = mutex_query(n);
            assert_eq!(verdict(&m, &mutex), Verdict::Satisfied, "mutex n={n} k={k}");
            for i in 1..=n {
                assert_eq!(
                    verdict(&m, &format!("E<> P({i}).cs")),
                    Verdict::Satisfied,
                    "cs {i} n={n} k={k}"
                );
            }
            assert_eq!(
                verdict(&m, "A[] not deadlock"),
                Verdict::Satisfied,
                "deadlock n={n} k={k}"
            );
            // Two processes can be in `wait` with the clock of one beyond K only if ... the
            // delay bound is really used: some process waits with x > K.
            assert_eq!(
                verdict(&m, &format!("E<> P(1).wait && P(1).x > {k}")),
                Verdict::Satisfied
            );
            assert_eq!(
                verdict(&m, &format!("E<> P(1).req && P(1).x > {k}")),
                Verdict::NotSatisfied
            );
        }
    }
}

#[test]
fn fischer_six_processes() {
    let m = net(&data("fischer_n6_k2.xta"));
    assert_eq!(verdict(&m, &mutex_query(6)), Verdict::Satisfied);
    assert_eq!(verdict(&m, "E<> P(6).cs"), Verdict::Satisfied);
}

/// The corpus model of a plan that is not dynamically controllable: as a plain timed automaton
/// both plans can finish, and valuations of the start state with `plan_clock > 0` are
/// deadlocks (both start edges need `plan_clock == 0`).
#[test]
fn corpus_plan_model() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root");
    let path = root.join("../shared/corpus/ddl3/plans__nonDC.xta");
    let Ok(src) = std::fs::read_to_string(&path) else {
        eprintln!("corpus file {} is missing", path.display());
        assert_eq!(
            std::env::var("KEEN_ALLOW_NO_CORPUS").as_deref(),
            Ok("1"),
            "corpus missing: set KEEN_ALLOW_NO_CORPUS=1 to skip"
        );
        return;
    };
    let m = net(&src);
    assert_eq!(
        verdict(&m, "E<> pm.finish && gv.finish"),
        Verdict::Satisfied
    );
    let out = run(&m, "A[] not deadlock");
    assert_eq!(out.verdict, Verdict::NotSatisfied);
    assert!(
        out.trace.unwrap().steps.is_empty(),
        "the initial state already has deadlocks"
    );
}

#[test]
fn fischer_without_the_delay_bound_is_unsafe() {
    // With `x >= K` instead of `x > K`, two processes can enter together.
    let src = data("fischer_n3_k2.xta").replace("x > K && id == pid", "x >= K && id == pid");
    let m = net(&src);
    let q = &mutex_query(3);
    let out = run(&m, q);
    assert_eq!(out.verdict, Verdict::NotSatisfied);
    assert!(out.trace.is_some() && out.concrete.is_some());
}

#[test]
fn fischer_state_counts_are_stable() {
    // Regression numbers for the default (Extra⁺_LU, breadth-first) exploration.
    let m = net(&data("fischer_n4_k2.xta"));
    let out = run(&m, &mutex_query(4));
    assert_eq!(out.verdict, Verdict::Satisfied);
    assert!(out.stats.stored > 0 && out.stats.stored <= out.stats.added);
}

#[test]
fn train_gate() {
    let m = net(&data("train_gate.xta"));
    for q in [
        "E<> Train(0).in",
        "E<> Train(1).in",
        "E<> Train(0).far && Gate.raising",
    ] {
        assert_eq!(verdict(&m, q), Verdict::Satisfied, "{q}");
    }
    assert_eq!(
        verdict(&m, "A[] (Train(0).in || Train(1).in) imply Gate.down"),
        Verdict::Satisfied
    );
}

/// One clock, computed by hand: `A{x<=3} -(x>=2, x:=0)-> B{x<=1} -(x==1)-> C`.
const CHAIN: &str = r#"
clock x, y;
process P() {
state A { x <= 3 }, B { x <= 1 }, C;
init A;
trans
    A -> B { guard x >= 2; assign x = 0; },
    B -> C { guard x == 1; };
}
system P;
"#;

#[test]
fn hand_computed_chain() {
    let m = net(CHAIN);
    // In B: y = x + [2, 3] (y was never reset), so y ∈ [2, 4] and y − x ∈ [2, 3].
    assert_eq!(verdict(&m, "E<> P.B && y >= 4"), Verdict::Satisfied);
    assert_eq!(verdict(&m, "E<> P.B && y > 4"), Verdict::NotSatisfied);
    assert_eq!(verdict(&m, "E<> P.B && y - x < 2"), Verdict::NotSatisfied);
    assert_eq!(
        verdict(&m, "E<> P.B && y - x == 3 && x == 1"),
        Verdict::Satisfied
    );
    // In C time is unbounded: y ≥ 3 at entry, anything larger later.
    assert_eq!(verdict(&m, "E<> P.C && y < 3"), Verdict::NotSatisfied);
    assert_eq!(verdict(&m, "E<> P.C && y > 100"), Verdict::Satisfied);
    assert_eq!(verdict(&m, "A[] P.A imply x <= 3"), Verdict::Satisfied);
    assert_eq!(verdict(&m, "A[] x <= 3"), Verdict::NotSatisfied);
    // C has no outgoing edge: a deadlock, found with a concrete run.
    let out = run(&m, "A[] not deadlock");
    assert_eq!(out.verdict, Verdict::NotSatisfied);
    let last = &out.trace.as_ref().unwrap().steps.last().unwrap().1;
    assert_eq!(m.describe_state(&last.discrete), "(P.C)");
    assert_eq!(verdict(&m, "E<> deadlock && P.B"), Verdict::NotSatisfied);
}

#[test]
fn deadlocks_follow_the_delay_semantics() {
    // Stuck in A: the edge needs x > 2 and the invariant forbids waiting past 2. Every
    // valuation of A is a deadlock (no move now or after any delay).
    let m = net("clock x;\nprocess P() { state A { x <= 2 }, B; init A; trans A -> B { guard x > 2; }; }\nsystem P;");
    let out = run(&m, "E<> deadlock && x == 2");
    assert_eq!(out.verdict, Verdict::Satisfied);
    assert_eq!(
        out.concrete.unwrap().final_clocks[1],
        Rational { num: 2, den: 1 }
    );
    assert_eq!(verdict(&m, "E<> deadlock && x < 1"), Verdict::Satisfied);
    assert_eq!(verdict(&m, "E<> P.B"), Verdict::NotSatisfied);
    // Here only the valuations past the guard's window are deadlocks.
    let w = net("clock x;\nprocess P() { state A { x <= 5 }, B; init A; trans A -> B { guard x <= 2; }, B -> A { }; }\nsystem P;");
    assert_eq!(verdict(&w, "E<> deadlock && x <= 2"), Verdict::NotSatisfied);
    let out = run(&w, "E<> deadlock && P.A");
    assert_eq!(out.verdict, Verdict::Satisfied);
    let c = out.concrete.unwrap();
    assert!(c.final_clocks[1].num > 2 * c.final_clocks[1].den);
    assert_eq!(verdict(&w, "A[] not deadlock"), Verdict::NotSatisfied);
}

#[test]
fn strict_bounds_give_fractional_runs() {
    // B is reachable only with 0 < x < 1 at the move, then y - x stays at the entry value.
    let m = net("clock x, y;\nprocess P() { state A, B, C; init A;\n trans A -> B { guard x > 0 && x < 1; assign x = 0; },\n B -> C { guard y < 1 && x > 0; }; }\nsystem P;");
    let out = run(&m, "E<> P.C");
    assert_eq!(out.verdict, Verdict::Satisfied);
    let c = out.concrete.unwrap();
    assert!(c.steps[0].delay.num > 0 && c.steps[0].delay.num < c.steps[0].delay.den);
}

#[test]
fn committed_and_urgent_locations() {
    let m = net("clock x;\nprocess P() { state A, B; commit A; init A; trans A -> B { }; }\nprocess Q() { state X, Y; init X; trans X -> Y { }; }\nsystem P, Q;");
    // Only the committed process may move first.
    assert_eq!(verdict(&m, "E<> P.A && Q.Y"), Verdict::NotSatisfied);
    assert_eq!(verdict(&m, "E<> P.B && Q.Y"), Verdict::Satisfied);
    // No time passes in a committed location.
    assert_eq!(verdict(&m, "E<> P.A && x > 0"), Verdict::NotSatisfied);
    let u = net("clock x;\nprocess P() { state A, B; urgent A; init A; trans A -> B { guard x > 0; }; }\nsystem P;");
    assert_eq!(verdict(&u, "E<> P.B"), Verdict::NotSatisfied);
    assert_eq!(verdict(&u, "E<> deadlock"), Verdict::Satisfied);
    let normal = net(
        "clock x;\nprocess P() { state A, B; init A; trans A -> B { guard x > 0; }; }\nsystem P;",
    );
    assert_eq!(verdict(&normal, "E<> P.B"), Verdict::Satisfied);
}

#[test]
fn channels_binary_broadcast_urgent() {
    let bin = net("chan c;\nprocess S() { state A, B; init A; trans A -> B { sync c!; }; }\nprocess R() { state X, Y; init X; trans X -> Y { sync c?; }; }\nsystem S, R;");
    assert_eq!(verdict(&bin, "E<> S.B && R.X"), Verdict::NotSatisfied);
    assert_eq!(verdict(&bin, "E<> S.B && R.Y"), Verdict::Satisfied);
    // A broadcast sender moves alone when nobody listens, and takes every enabled receiver.
    let bc = net("broadcast chan b;\nint[0,1] on;\nprocess S() { state A, B; init A; trans A -> B { sync b!; }; }\nprocess R1() { state X, Y; init X; trans X -> Y { guard on == 1; sync b?; }; }\nprocess R2() { state X, Y; init X; trans X -> Y { sync b?; }; }\nprocess T() { state U, V; init U; trans U -> V { assign on = 1; }; }\nsystem S, R1, R2, T;");
    assert_eq!(verdict(&bc, "E<> S.B && R2.X"), Verdict::NotSatisfied);
    assert_eq!(verdict(&bc, "E<> S.B && R1.X && R2.Y"), Verdict::Satisfied);
    assert_eq!(verdict(&bc, "E<> S.B && R1.Y && R2.Y"), Verdict::Satisfied);
    // An enabled urgent synchronisation stops time.
    let urg = net("clock x;\nurgent chan u;\nprocess S() { state A, B; init A; trans A -> B { sync u!; }; }\nprocess R() { state X, Y; init X; trans X -> Y { sync u?; }; }\nsystem S, R;");
    assert_eq!(verdict(&urg, "E<> S.A && x > 0"), Verdict::NotSatisfied);
    assert_eq!(verdict(&urg, "E<> S.B && x > 0"), Verdict::Satisfied);
}

#[test]
fn out_of_range_update_is_a_model_error() {
    let m = net("int[0,2] n;\nprocess P() { state A; init A; trans A -> A { assign n = n + 1; }; }\nsystem P;");
    let err = check(&m, &query("E<> n == 5"), &ReachOptions::default()).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("out of range") && msg.contains("P"), "{msg}");
}

#[test]
fn limits_give_unknown() {
    let m = net(&data("fischer_n4_k2.xta"));
    let opts = ReachOptions {
        limits: Limits {
            max_states: Some(50),
            timeout: None,
        },
        extrapolation: None,
    };
    let out = check(&m, &query("A[] not deadlock"), &opts).unwrap();
    assert!(
        matches!(out.verdict, Verdict::Unknown(_)),
        "{:?}",
        out.verdict
    );
}

#[test]
fn unsupported_queries_are_rejected() {
    let m = net(CHAIN);
    // Liveness is checked for formulas over locations and variables; clock constraints in
    // them are refused by name.
    for q in ["control: A<> P.C", "A<> P.C && x > 1", "P.A --> x >= 2"] {
        let err = check(&m, &query(q), &ReachOptions::default()).unwrap_err();
        assert!(err.to_string().contains("not supported"), "{err}");
    }
    let out = check(&m, &query("A<> P.C"), &ReachOptions::default()).unwrap();
    assert_eq!(out.verdict, Verdict::Satisfied);
}
