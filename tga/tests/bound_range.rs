//! Issue #19, defect 1: zone bounds must never saturate. A chain of `n` clocks, each reset when
//! the previous one reaches `c`, reaches its last location at time `n·c` by waiting alone; the
//! diagonal guard on the unreachable `dead` edge turns extrapolation off, so the zones carry the
//! full clock values. Every answer must be "satisfied" or a reported range limit, never "not
//! satisfied"; the same for the timed game and for `keen solve` (the library call behind it).

use tga::bound::{MAX_CONSTANT, MAX_DIFFERENCE};
use tga::game::{solve, solve_command, ControlOptions, GameError, Verdict as GameVerdict};
use tga::model::Network;
use tga::query::parse_query;
use tga::reach::{check, ReachError, ReachOptions, SolveRequest, Verdict};
use tga::symbolic::SymbolicError;

/// `clocks` clocks `x1 …`; location `l{k}` is left when `x{k+1} == c`, resetting `x{k+2}`.
/// For reachability (`game` false) the unreachable `dead` edge adds the diagonal guard that turns
/// extrapolation off. As a game (`game` true: no diagonal, which games refuse) the edges are
/// nature's and invariants `x{k+1} <= c` force them, so the controller wins by waiting.
fn chain(clocks: usize, c: i64, game: bool) -> String {
    let decl: Vec<String> = (1..=clocks).map(|k| format!("x{k}")).collect();
    let states: Vec<String> = (0..clocks)
        .map(|k| {
            if game && k + 1 < clocks {
                format!("l{k} {{ x{} <= {c} }}", k + 1)
            } else {
                format!("l{k}")
            }
        })
        .collect();
    let arrow = if game { "-u->" } else { "->" };
    let mut edges: Vec<String> = (0..clocks - 1)
        .map(|k| {
            format!(
                "l{k} {arrow} l{} {{ guard x{} == {c}; assign x{} = 0; }}",
                k + 1,
                k + 1,
                k + 2
            )
        })
        .collect();
    if !game {
        edges.push("dead -> l0 { guard x1 - x2 <= 1; }".to_string());
    }
    format!(
        "clock {};\nprocess P() {{ state {}, dead; init l0;\ntrans {}; }}\nsystem P;\n",
        decl.join(", "),
        states.join(", "),
        edges.join(",\n  ")
    )
}

fn last(clocks: usize) -> String {
    format!("P.l{}", clocks - 1)
}

/// Boxed errors: tga's are large, and these helpers return them whole.
fn reach(xta: &str, query: &str) -> Result<Verdict, Box<ReachError>> {
    let sys = tga::xta::parse(xta, "chain.xta").expect("the chain parses");
    let net = Network::compile(&sys).expect("the chain compiles");
    let q = parse_query(query, "<query>").expect("the query parses");
    check(&net, &q, &ReachOptions::default())
        .map(|o| o.verdict)
        .map_err(Box::new)
}

fn game(xta: &str, query: &str) -> Result<GameVerdict, Box<GameError>> {
    let sys = tga::xta::parse(xta, "chain.xta").expect("the chain parses");
    let net = Network::compile(&sys).expect("the chain compiles");
    let q = parse_query(query, "<query>").expect("the query parses");
    solve(&net, &q, &Default::default())
        .map(|g| g.verdict())
        .map_err(Box::new)
}

/// The issue's reproducer, verbatim: 2^28 per step, six clocks.
const ISSUE_CHAIN: &str = "clock x1, x2, x3, x4, x5, x6;
process P() { state l0, l1, l2, l3, l4, l5, dead; init l0;
trans l0 -> l1 { guard x1 == 268435456; assign x2 = 0; }, l1 -> l2 { guard x2 == 268435456; assign x3 = 0; },
      l2 -> l3 { guard x3 == 268435456; assign x4 = 0; }, l3 -> l4 { guard x4 == 268435456; assign x5 = 0; },
      l4 -> l5 { guard x5 == 268435456; assign x6 = 0; }, dead -> l0 { guard x1 - x2 <= 1; }; }
system P;
";

#[test]
fn issue_chain_is_reachable() {
    assert_eq!(reach(ISSUE_CHAIN, "E<> P.l5").unwrap(), Verdict::Satisfied);
    assert_eq!(
        reach(&chain(6, 1 << 28, false), "E<> P.l5").unwrap(),
        Verdict::Satisfied
    );
    // Its time is exact: x6 is reset on entering l5, when x1 is 5·2^28, not more, not less.
    let total = 5i64 << 28;
    for (cmp, want) in [
        ("==", Verdict::Satisfied),
        ("<", Verdict::NotSatisfied),
        (">", Verdict::NotSatisfied),
    ] {
        let q = format!("E<> P.l5 && x1 - x6 {cmp} {total}");
        assert_eq!(reach(ISSUE_CHAIN, &q).unwrap(), want, "{q}");
    }
}

#[test]
fn issue_chain_through_keen_solve() {
    let dir = std::env::temp_dir().join(format!("tga-bound-range-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model = dir.join("chain.xta");
    std::fs::write(&model, ISSUE_CHAIN).unwrap();
    let req = SolveRequest {
        model: model.clone(),
        query: Some("E<> P.l5".into()),
        ..SolveRequest::default()
    };
    let out = solve_command(&req, &ControlOptions::default()).unwrap();
    assert_eq!(out.exit_code, 0, "{}", out.text);
    assert_eq!(
        out.json["results"][0]["result"], "satisfied",
        "{}",
        out.text
    );
    // Past the range: reported as unknown within limits (exit 3) with the reason.
    std::fs::write(&model, chain(40, 1 << 55, false)).unwrap();
    let req = SolveRequest {
        query: Some(format!("E<> {}", last(40))),
        ..req
    };
    let out = solve_command(&req, &ControlOptions::default()).unwrap();
    assert_eq!(out.exit_code, 3, "{}", out.text);
    let r = &out.json["results"][0];
    assert_eq!(r["result"], "unknown", "{}", out.text);
    let why = r["limit"].as_str().unwrap();
    assert!(
        why.contains("clock difference exceeds the supported range"),
        "{why}"
    );
    // The same for a game whose constant is past the limit.
    std::fs::write(&model, chain(3, MAX_CONSTANT + 1, true)).unwrap();
    let req = SolveRequest {
        query: Some("control: A<> P.l2".into()),
        ..req
    };
    let out = solve_command(&req, &ControlOptions::default()).unwrap();
    assert_eq!(out.exit_code, 3, "{}", out.text);
    let r = &out.json["results"][0];
    assert_eq!(r["result"], "unknown within limits", "{}", out.text);
    assert!(
        r["limit"]
            .as_str()
            .unwrap()
            .contains("outside the supported range"),
        "{}",
        out.text
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn long_chains_are_reachable_or_reported() {
    for (clocks, c) in [(20usize, 1i64 << 40), (12, 1 << 50), (6, MAX_CONSTANT)] {
        let total = (clocks as i64 - 1) * c;
        assert!(
            total < MAX_DIFFERENCE,
            "{clocks} × {c} fits: a verdict is expected"
        );
        let xta = chain(clocks, c, false);
        assert_eq!(
            reach(&xta, &format!("E<> {}", last(clocks))).unwrap(),
            Verdict::Satisfied,
            "{clocks} clocks at {c}"
        );
        // Exact differences, where the query's constant is a model constant.
        let (n, first) = (clocks, (clocks as i64 - 1).min(MAX_CONSTANT / c));
        let q = format!(
            "E<> {} && x{} - x{n} == {}",
            last(n),
            n as i64 - first,
            first * c
        );
        assert_eq!(reach(&xta, &q).unwrap(), Verdict::Satisfied, "{q}");
        let q = format!(
            "E<> {} && x{} - x{n} > {}",
            last(n),
            n as i64 - first,
            first * c
        );
        assert_eq!(reach(&xta, &q).unwrap(), Verdict::NotSatisfied, "{q}");
    }
    // Past the range: an error naming the limit, never "not satisfied".
    for (clocks, c) in [(40usize, 1i64 << 55), (20, MAX_CONSTANT)] {
        match reach(&chain(clocks, c, false), &format!("E<> {}", last(clocks))).map_err(|e| *e) {
            Err(ReachError::Symbolic(SymbolicError::Overflow(e))) => {
                let msg = e.to_string();
                assert!(
                    msg.contains(&format!("supported range ±{MAX_DIFFERENCE}")),
                    "{msg}"
                );
            }
            other => panic!("{clocks} clocks at {c}: {other:?}"),
        }
    }
}

#[test]
fn constants_beyond_the_limit_are_refused() {
    let xta = chain(3, MAX_CONSTANT + 1, false);
    match reach(&xta, "E<> P.l2").map_err(|e| *e) {
        Err(ReachError::Symbolic(SymbolicError::Constant(e))) => {
            assert_eq!(e.0, MAX_CONSTANT + 1)
        }
        other => panic!("{other:?}"),
    }
    match game(&chain(3, MAX_CONSTANT + 1, true), "control: A<> P.l2").map_err(|e| *e) {
        Err(GameError::Constant(e)) => assert_eq!(e.0, MAX_CONSTANT + 1),
        other => panic!("{other:?}"),
    }
}

#[test]
fn games_on_big_constants() {
    // The invariants force every step: the controller wins by doing nothing. The game
    // extrapolates (no diagonal guard is read on the way), so its zones stay small.
    for (clocks, c) in [(6usize, 1i64 << 28), (20, 1 << 40), (6, MAX_CONSTANT)] {
        let xta = chain(clocks, c, true);
        assert_eq!(
            game(&xta, &format!("control: A<> {}", last(clocks))).unwrap(),
            GameVerdict::Winning,
            "{clocks} clocks at {c}"
        );
    }
}
