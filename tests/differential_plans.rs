//! Differential tests of the DC verdicts on plan-shaped inputs (issue #19): the native
//! checkers (`planner::temporal`, Morris and RUL⁻), the timed game (`keen::vv`), and a third,
//! independent oracle, the brute-force discretised game of `tests/support/brute.rs`; and, for
//! whole plans, the planner, the validator and the controllers' simulated executions.
//!
//! Inputs come from [`plangen::Spec`], a proptest value (so a disagreement shrinks to a
//! minimal case, printed with its network or DDL text): contingent links, shared timelines,
//! rigid links, zero-duration values, observations and synchronisations.
//!
//! Environment, for a scheduled long run: `KEEN_DIFF_CASES` sets the number of cases of each
//! sweep (default: what `cargo test --release` runs in about half a minute on two cores),
//! `KEEN_DIFF_SEED` the generator's seed, `KEEN_DIFF_SURVEY=1` runs every case and reports
//! the disagreements by kind instead of stopping at the first and shrinking it, and
//! `KEEN_DIFF_ONLY=<text>` shrinks only disagreements whose message contains the text:
//!
//! ```text
//! KEEN_DIFF_SURVEY=1 KEEN_DIFF_CASES=1000000 KEEN_DIFF_SEED=$(date +%s) \
//!     cargo test --release -p keen --test differential_plans -- --nocapture
//! ```

#[path = "support/brute.rs"]
mod brute;
#[path = "support/plangen.rs"]
mod plangen;
#[path = "support/resgen.rs"]
mod resgen;

use std::cell::RefCell;
use std::time::Instant;

use brute::{BruteError, Cont, Net, Req};
use domain_lang::diagnostic::Severity;
use keen::exec::{simulate, Controller, Nature};
use keen::vv::{compare_stnu, validate_plan, Semantics};
use planner::search::{plan, Options, Outcome};
use planner::temporal::{self, is_dc, Algorithm, NatureStrategy, Stnu, TimePointId};
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestError, TestRng, TestRunner};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use tga::game::{SolveOptions, Verdict};

/// States the oracle may explore per network before giving up (counted, never a verdict).
const BRUTE_BUDGET: usize = 300_000;

fn game_opts() -> SolveOptions {
    SolveOptions {
        max_states: 200_000,
        timeout: None,
    }
}

/// The number of cases of a sweep: `KEEN_DIFF_CASES` when set, else `default` (a tenth of it
/// in an unoptimised build, so that a plain `cargo test` stays short too).
fn cases(default: u32) -> u32 {
    match std::env::var("KEEN_DIFF_CASES") {
        Ok(v) => v
            .parse()
            .unwrap_or_else(|_| panic!("KEEN_DIFF_CASES={v} is not a count")),
        Err(_) if cfg!(debug_assertions) => default / 10,
        Err(_) => default,
    }
}

fn brute_sem(s: Semantics) -> brute::Semantics {
    match s {
        Semantics::Standard => brute::Semantics::Standard,
        Semantics::InstantaneousReaction => brute::Semantics::InstantaneousReaction,
    }
}

/// The oracle's view of an STNU: only its links, by index.
fn net_of_stnu(s: &Stnu) -> Net {
    Net {
        points: s.len(),
        requirements: s
            .requirements()
            .iter()
            .map(|r| Req {
                from: r.from.index(),
                to: r.to.index(),
                lower: r.lower,
                upper: r.upper,
            })
            .collect(),
        contingents: s
            .contingents()
            .iter()
            .map(|c| Cont {
                activation: c.activation.index(),
                contingent: c.contingent.index(),
                lower: c.lower,
                upper: c.upper,
            })
            .collect(),
        levels: Vec::new(),
    }
}

fn stnu_of_net(net: &Net, names: &[String]) -> Stnu {
    let mut s = Stnu::new();
    let ids: Vec<TimePointId> = names
        .iter()
        .map(|n| s.add_time_point(n.clone()).expect("distinct names"))
        .collect();
    for r in &net.requirements {
        s.add_requirement(ids[r.from], ids[r.to], r.lower, r.upper)
            .expect("well-formed requirement");
    }
    for c in &net.contingents {
        s.add_contingent(ids[c.activation], ids[c.contingent], c.lower, c.upper)
            .expect("well-formed contingent link");
    }
    s
}

/// What a sweep saw.
#[derive(Debug, Default)]
struct Tally {
    cases: usize,
    /// Verdicts compared, per semantics [standard, instantaneous].
    compared: [usize; 2],
    dc: [usize; 2],
    brute: [usize; 2],
    brute_over_budget: usize,
    game_unknown: usize,
    ir_skipped_zero_lower: usize,
    with_contingent: usize,
    plans: usize,
    no_plan: usize,
    simulations: usize,
    /// Plans with a twin (`plangen::Tok::twin`).
    twins: usize,
    /// DC plans whose game nature would win if it owned the StateVars' duration checks
    /// ([`nature_owns_duration_checks`]): the fourbythree shape.
    statevar_shape: usize,
}

/// The semantics in which `stnu` is compared, with their index in [`Tally`]'s pairs: both,
/// except that the native checker (and the oracle) refuse lower bounds 0 with instantaneous
/// reaction (counted).
fn semantics_for(stnu: &Stnu, tally: &mut Tally) -> Vec<(usize, Semantics)> {
    tally.with_contingent += usize::from(!stnu.contingents().is_empty());
    let zero_lower = stnu.contingents().iter().any(|c| c.lower == 0);
    if zero_lower {
        tally.ir_skipped_zero_lower += 1;
        vec![(0, Semantics::Standard)]
    } else {
        vec![
            (0, Semantics::Standard),
            (1, Semantics::InstantaneousReaction),
        ]
    }
}

/// The native verdict on `stnu` in `sem` (Morris and RUL⁻, which must agree), checked
/// against the game's (`game` computes it) and the brute-force oracle's; `Err` describes a
/// disagreement. An undecided game or an oracle over its budget is counted, not judged.
fn verdicts(
    stnu: &Stnu,
    (i, sem): (usize, Semantics),
    tally: &mut Tally,
    game: impl FnOnce() -> Result<Verdict, String>,
) -> Result<bool, String> {
    let morris = is_dc(stnu, Algorithm::Morris, sem).map_err(|e| e.to_string())?;
    let rul = is_dc(stnu, Algorithm::Rul, sem).map_err(|e| e.to_string())?;
    if morris != rul {
        return Err(format!("{sem:?}: Morris says {morris}, RUL⁻ {rul}"));
    }
    tally.compared[i] += 1;
    tally.dc[i] += usize::from(rul);
    let game = game()?;
    let brute = brute::decide(&net_of_stnu(stnu), brute_sem(sem), BRUTE_BUDGET);
    match brute {
        Ok(_) => tally.brute[i] += 1,
        Err(BruteError::Budget(_) | BruteError::TooLarge(_)) => tally.brute_over_budget += 1,
        Err(ref e) => return Err(format!("brute force refused the network: {e:?}")),
    }
    let game_disagrees = match game {
        Verdict::Winning => !rul,
        Verdict::Losing => rul,
        Verdict::Unknown => {
            tally.game_unknown += 1;
            false
        }
    };
    if game_disagrees || brute.as_ref().is_ok_and(|&b| b != rul) {
        return Err(format!(
            "{sem:?}: native DC {rul}, game {game:?}, brute force {brute:?}"
        ));
    }
    Ok(rul)
}

/// Every route's verdict on `stnu` in both semantics; `Err` describes a disagreement. When
/// DC in the standard semantics, the dispatcher also runs against four natures.
fn judge_stnu(stnu: &Stnu, tally: &mut Tally, seed: u64) -> Result<(), String> {
    for sem in semantics_for(stnu, tally) {
        let game = || {
            compare_stnu(stnu, sem.1, &game_opts())
                .map(|a| a.game)
                .map_err(|e| e.to_string())
        };
        if verdicts(stnu, sem, tally, game)? && sem.1 == Semantics::Standard {
            run_dispatcher(stnu, seed)?;
            tally.simulations += 4;
        }
    }
    Ok(())
}

fn run_dispatcher(stnu: &Stnu, seed: u64) -> Result<(), String> {
    let form = match temporal::dispatchable(stnu).map_err(|e| e.to_string())? {
        Ok(f) => f,
        Err(c) => return Err(format!("DC, yet dispatchable() finds a conflict {c:?}")),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for nature in [
        NatureStrategy::Uniform,
        NatureStrategy::Extremes,
        NatureStrategy::Earliest,
        NatureStrategy::Reactive,
    ] {
        let run = temporal::simulate(stnu, &form, nature, &mut rng);
        if !run.violations.is_empty() {
            return Err(format!(
                "DC, yet the dispatcher breaks the network against {nature:?}: {:?} (schedule {:?})",
                run.violations, run.schedule
            ));
        }
    }
    Ok(())
}

/// The specs' generator: ChaCha, seeded by `KEEN_DIFF_SEED` (a number; a scheduled run
/// passes a new one each time) or proptest's fixed deterministic seed.
fn rng() -> TestRng {
    match std::env::var("KEEN_DIFF_SEED") {
        Ok(v) => {
            let seed: u64 = v
                .parse()
                .unwrap_or_else(|_| panic!("KEEN_DIFF_SEED={v} is not a number"));
            let mut bytes = [0u8; 32];
            bytes[..8].copy_from_slice(&seed.to_le_bytes());
            TestRng::from_seed(RngAlgorithm::ChaCha, &bytes)
        }
        Err(_) => TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    }
}

/// Runs `check` on `count` specs (deterministic ChaCha runner, shrinking on failure) and
/// fails with the minimal failing spec.
fn sweep(
    name: &str,
    count: u32,
    check: impl Fn(&plangen::Spec, &mut Tally, u64) -> Result<(), String>,
) -> Tally {
    let t0 = Instant::now();
    let tally = RefCell::new(Tally::default());
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases: count,
            failure_persistence: None,
            max_shrink_iters: 2000,
            ..Config::default()
        },
        rng(),
    );
    if std::env::var("KEEN_DIFF_SURVEY").as_deref() == Ok("1") {
        return survey(name, count, runner, check, t0);
    }
    // `KEEN_DIFF_ONLY=<text>`: only disagreements whose message contains it fail, so that
    // shrinking minimises one kind while another is still open.
    let only = std::env::var("KEEN_DIFF_ONLY").ok();
    let result = runner.run(&plangen::spec(), |spec| {
        let mut t = tally.borrow_mut();
        t.cases += 1;
        let seed = t.cases as u64;
        match check(&spec, &mut t, seed) {
            Err(why) if !matches!(&only, Some(o) if !why.contains(o.as_str())) => {
                Err(TestCaseError::fail(why))
            }
            _ => Ok(()),
        }
    });
    let tally = tally.into_inner();
    eprintln!("{name}: {tally:?} in {:.1} s", t0.elapsed().as_secs_f64());
    if let Err(e) = result {
        match e {
            TestError::Fail(why, spec) => {
                let (net, names) = spec.net();
                let (d, p) = spec.ddl();
                panic!(
                    "{name}: disagreement (shrunk): {why}\n{spec:?}\n--- STNU ---\n{}--- DDL ---\n{d}{p}",
                    temporal::write_text(&stnu_of_net(&net, &names))
                );
            }
            TestError::Abort(why) => panic!("{name}: aborted: {why}"),
        }
    }
    tally
}

/// `KEEN_DIFF_SURVEY=1`: every case runs (no stop at the first disagreement, no shrinking);
/// disagreements are counted by their first line, the first of each kind printed in full,
/// and the sweep fails at the end if there was any. For long runs.
fn survey(
    name: &str,
    count: u32,
    mut runner: TestRunner,
    check: impl Fn(&plangen::Spec, &mut Tally, u64) -> Result<(), String>,
    t0: Instant,
) -> Tally {
    use proptest::strategy::{Strategy, ValueTree};
    let strategy = plangen::spec();
    let mut tally = Tally::default();
    let mut kinds: std::collections::BTreeMap<String, usize> = Default::default();
    for _ in 0..count {
        let spec = strategy
            .new_tree(&mut runner)
            .expect("the spec strategy never rejects")
            .current();
        tally.cases += 1;
        let seed = tally.cases as u64;
        if let Err(why) = check(&spec, &mut tally, seed) {
            // The kind: the first line up to its details (runs, schedules, plans).
            let first = why.lines().next().unwrap_or_default();
            let kind = first[..first.find(['(', '{']).unwrap_or(first.len())].to_string();
            let seen = kinds.entry(kind).or_default();
            if *seen == 0 {
                let (d, p) = spec.ddl();
                eprintln!("{name}: disagreement: {why}\n{spec:?}\n{d}{p}");
            }
            *seen += 1;
        }
    }
    eprintln!(
        "{name}: {tally:?} in {:.1} s; disagreements by kind: {kinds:#?}",
        t0.elapsed().as_secs_f64()
    );
    assert!(
        kinds.is_empty(),
        "{name}: {} kinds of disagreement",
        kinds.len()
    );
    tally
}

/// Plan-shaped STNUs straight from the spec: native (both algorithms) = game = brute force,
/// both semantics; the dispatcher of every DC one runs clean.
#[test]
fn plan_shaped_stnus_agree_with_the_brute_force_oracle() {
    let tally = sweep("plan-shaped STNUs", cases(1500), |spec, tally, seed| {
        let (net, names) = spec.net();
        judge_stnu(&stnu_of_net(&net, &names), tally, seed)
    });
    // The sweep proves something only if it met both verdicts, uncertainty, and decided
    // most networks by the oracle too.
    assert!(tally.with_contingent * 10 >= tally.cases * 8, "{tally:?}");
    assert!(tally.dc[0] * 10 >= tally.compared[0], "{tally:?}");
    assert!(tally.dc[0] * 10 <= tally.compared[0] * 9, "{tally:?}");
    assert!(tally.brute[0] * 10 >= tally.compared[0] * 8, "{tally:?}");
}

/// `to − from ∈ [lower, upper]`.
fn req(from: usize, to: usize, lower: Option<i64>, upper: Option<i64>) -> Req {
    Req {
        from,
        to,
        lower,
        upper,
    }
}

fn cont(activation: usize, contingent: usize, lower: i64, upper: i64) -> Cont {
    Cont {
        activation,
        contingent,
        lower,
        upper,
    }
}

fn brute_both(net: &Net) -> (Result<bool, BruteError>, Result<bool, BruteError>) {
    (
        brute::decide(net, brute::Semantics::Standard, BRUTE_BUDGET),
        brute::decide(net, brute::Semantics::InstantaneousReaction, BRUTE_BUDGET),
    )
}

/// Hand-solved cases, each with the reason of its verdict. Points: 0 = A (activation),
/// 1 = C (contingent), 2 = X (controllable), 3 = B, 4 = D.
#[test]
fn brute_hand_solved_cases() {
    let net = |requirements: Vec<Req>, contingents: Vec<Cont>, points: usize| Net {
        points,
        requirements,
        contingents,
        levels: Vec::new(),
    };
    // X exactly at C: only an instantaneous reaction can do it
    // (tests/vv_stnu.rs::semantics_differ_on_reaction_at_the_same_instant).
    let same_instant = net(
        vec![req(1, 2, Some(0), Some(0))],
        vec![cont(0, 1, 1, 10)],
        3,
    );
    assert_eq!(brute_both(&same_instant), (Ok(false), Ok(true)));
    // X within [0, 1] after C: wait for C, react (one tick later is within the window).
    let window = net(
        vec![req(1, 2, Some(0), Some(1))],
        vec![cont(0, 1, 1, 10)],
        3,
    );
    assert_eq!(brute_both(&window), (Ok(true), Ok(true)));
    // X at most 3 before C and not after it: an instantaneous controller waits for C; a
    // standard one must guess C within 3 of a 9-wide window.
    let guess = net(
        vec![req(2, 1, Some(0), Some(3))],
        vec![cont(0, 1, 2, 10)],
        3,
    );
    assert_eq!(brute_both(&guess), (Ok(false), Ok(true)));
    // The same with a window as narrow as the slack: X at A + 7 covers every C in [7, 10].
    let narrow = net(
        vec![req(2, 1, Some(0), Some(3)), req(0, 2, Some(0), None)],
        vec![cont(0, 1, 7, 10)],
        3,
    );
    assert_eq!(brute_both(&narrow), (Ok(true), Ok(true)));
    // X fixed at A + 5 and before C, but C may end at A + 1: nobody can.
    let early = net(
        vec![req(0, 2, Some(5), Some(5)), req(2, 1, Some(0), None)],
        vec![cont(0, 1, 1, 10)],
        3,
    );
    assert_eq!(brute_both(&early), (Ok(false), Ok(false)));
    // A rigid link is a requirement: X exactly at C is possible in both semantics (the
    // controller knows when C happens), the shape of defect 3 (`<u> U() [5, 5]`).
    let rigid = net(vec![req(1, 2, Some(0), Some(0))], vec![cont(0, 1, 5, 5)], 3);
    assert_eq!(brute_both(&rigid), (Ok(true), Ok(true)));
    // Defect 3 of issue #19 as a network: Z = 0, U ends at C = Z + 5 (rigid), the zero-long
    // Z() token ends at X ∈ [C, C] with X at 5 from the origin, W() after it.
    let defect3 = net(
        vec![
            req(1, 2, Some(0), None),
            req(0, 2, Some(5), Some(5)),
            req(2, 3, Some(1), None),
            req(0, 3, Some(0), Some(20)),
        ],
        vec![cont(0, 1, 5, 5)],
        4,
    );
    assert_eq!(brute_both(&defect3), (Ok(true), Ok(true)));
    // A zero-long uncertain duration: C may end at A itself; react one tick later.
    let zero = net(vec![req(1, 2, Some(0), Some(1))], vec![cont(0, 1, 0, 3)], 3);
    assert_eq!(
        brute::decide(&zero, brute::Semantics::Standard, BRUTE_BUDGET),
        Ok(true)
    );
    let zero_exact = net(vec![req(1, 2, Some(0), Some(0))], vec![cont(0, 1, 0, 3)], 3);
    assert_eq!(
        brute::decide(&zero_exact, brute::Semantics::Standard, BRUTE_BUDGET),
        Ok(false)
    );
    assert!(matches!(
        brute::decide(&zero, brute::Semantics::InstantaneousReaction, BRUTE_BUDGET),
        Err(BruteError::Malformed(_))
    ));
    // A chain: C ends within [1, 2] of A, D within [0, 1] of C; X must be 1 to 2 after D.
    // Reacting to D (one tick late, or at once) meets it.
    let chain = net(
        vec![req(4, 2, Some(1), Some(2))],
        vec![cont(0, 1, 1, 2), cont(1, 4, 1, 1)],
        5,
    );
    assert_eq!(brute_both(&chain), (Ok(true), Ok(true)));
    // Two uncertain ends that X must both follow within 1: the later one is unknown until it
    // happens and the earlier one may be 3 before it: X cannot be within 1 of both.
    let two = net(
        vec![req(1, 2, Some(0), Some(1)), req(3, 2, Some(0), Some(1))],
        vec![cont(0, 1, 1, 4), cont(0, 3, 1, 4)],
        4,
    );
    assert_eq!(brute_both(&two), (Ok(false), Ok(false)));
    // A wait: X within [2, 7] after A and within [0, 1] after C ∈ A + [1, 6]. Wait for C,
    // then execute X at max(A + 2, C + the reaction delay), at most A + 7.
    let wait = net(
        vec![req(1, 2, Some(0), Some(1)), req(0, 2, Some(2), Some(7))],
        vec![cont(0, 1, 1, 6)],
        3,
    );
    assert_eq!(brute_both(&wait), (Ok(true), Ok(true)));
}

/// The oracle's grid: its verdict at `2K + 1` ticks per unit is the verdict at a finer grid,
/// and the native checker's, on random small STNUs (any shape, negative bounds; both
/// semantics).
#[test]
fn brute_grid_is_stable_and_agrees_with_native() {
    use planner::temporal::random::random_stnu;
    use rand::Rng;
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    let (mut compared, mut dc, mut unit_grid_wrong) = (0, 0, 0);
    for i in 0..cases(300) {
        let n = rng.gen_range(3..=5);
        let k = rng.gen_range(1..=2);
        let m = rng.gen_range(1..=4);
        let stnu = random_stnu(&mut rng, n, k, m, 4);
        let net = net_of_stnu(&stnu);
        let zero_lower = net.contingents.iter().any(|c| c.lower == 0);
        let grid = brute::ticks_per_unit(&net);
        for sem in [
            brute::Semantics::Standard,
            brute::Semantics::InstantaneousReaction,
        ] {
            if zero_lower && sem == brute::Semantics::InstantaneousReaction {
                continue;
            }
            let coarse = brute::decide_at(&net, sem, grid, BRUTE_BUDGET);
            let fine = brute::decide_at(&net, sem, 2 * grid + 1, BRUTE_BUDGET);
            if let (Ok(c), Ok(f)) = (&coarse, &fine) {
                let native_sem = match sem {
                    brute::Semantics::Standard => Semantics::Standard,
                    brute::Semantics::InstantaneousReaction => Semantics::InstantaneousReaction,
                };
                let native = is_dc(&stnu, Algorithm::Rul, native_sem).expect("a valid STNU");
                assert!(
                    *c == *f && *c == native,
                    "#{i} {sem:?}: {c} at {grid} ticks per unit, {f} at {}, native {native}\n{}",
                    2 * grid + 1,
                    temporal::write_text(&stnu)
                );
                compared += 1;
                dc += usize::from(*c);
                // How often one tick per unit would have been wrong: the grid is the argued one
                // (module docs of brute.rs), this measures whether coarser ones would do too.
                if grid > 1 && brute::decide_at(&net, sem, 1, BRUTE_BUDGET) == Ok(!native) {
                    unit_grid_wrong += 1;
                }
            }
        }
    }
    eprintln!(
        "grid stability: {compared} verdicts compared, {dc} DC, {unit_grid_wrong} wrong at one tick per unit"
    );
    assert!(compared as u32 >= cases(300), "{compared}");
}

/// Planner options of the generated problems: the first consistent plan, DC or not (so that
/// both verdicts are compared), within a node count (deterministic).
fn plan_opts() -> Options {
    Options {
        node_limit: Some(3000),
        time_limit: None,
        allow_non_dc: true,
        ..Options::default()
    }
}

/// A generated domain and problem through the whole chain: planner → validator (accepts) →
/// native DC (both algorithms, both semantics; the planner's own verdict too) → game DC on
/// the plan's encoding (both semantics) → brute force on the plan's network → when DC, the
/// dispatcher and the game's strategy controller played against random and adversarial
/// natures, without a violation.
fn judge_plan(spec: &plangen::Spec, tally: &mut Tally, seed: u64) -> Result<(), String> {
    let (d, p) = spec.ddl();
    let plans = tally.plans;
    judge_ddl(&d, &p, tally, seed)?;
    let twin = spec.lanes.iter().flatten().any(|t| t.twin);
    tally.twins += usize::from(twin && tally.plans > plans);
    Ok(())
}

/// The game's model as keen encoded the StateVars before 8f76eeb: every edge that breaks a
/// value's duration bounds is nature's (`-u->`), also when it leaves a controllable value. In
/// a timed game a synchronisation is nature's when any of its edges is, so nature could then
/// execute a controllable point through such an edge, at a duration the plan's network
/// forbids but the domain's check sees (the value declared looser than the network bounds
/// the token), and win by `bad`. This is the fourbythree disagreement (native DC, game
/// losing); the sweep counts the generated plans that have its shape.
fn nature_owns_duration_checks(xta: &str) -> String {
    let mut statevar = false;
    let mut out = String::with_capacity(xta.len() + 64);
    for line in xta.lines() {
        if line.starts_with("process ") {
            statevar = line.starts_with("process SV_");
        }
        if statevar && line.contains("guard") && line.contains("assign bad = 1") {
            out.push_str(&line.replacen(" -> ", " -u-> ", 1));
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

/// The standard-semantics game of `plan` under [`nature_owns_duration_checks`].
fn old_statevar_game(
    plan: &planner::plan::Plan,
    domain: &domain_lang::model::Domain,
) -> Result<Verdict, String> {
    let mut model = keen::encode::GameNet::from_plan(plan, domain, Semantics::Standard)
        .and_then(|g| g.to_model())
        .map_err(|e| e.to_string())?;
    model.xta = nature_owns_duration_checks(&model.xta);
    keen::vv::solve_model(&model, &game_opts()).map_err(|e| e.to_string())
}

/// [`judge_plan`] on a domain and problem text.
fn judge_ddl(d: &str, p: &str, tally: &mut Tally, seed: u64) -> Result<(), String> {
    let (domain, problem) = match domain_lang::lower::load(d, Some(p)) {
        Ok(loaded) => loaded,
        // Windows that contradict each other: lowering proves there is no plan.
        Err(e)
            if e.domain.iter().all(|d| d.severity != Severity::Error)
                && e.problem
                    .iter()
                    .all(|d| d.code == "E0409" || d.severity != Severity::Error) =>
        {
            tally.no_plan += 1;
            return Ok(());
        }
        Err(e) => return Err(format!("the generated DDL does not load: {e:?}")),
    };
    let problem = problem.ok_or("the generated problem is missing")?;
    // Both coverage rules, alternately: open heads and tails (the default) and timelines
    // completed to the horizon must be judged alike by every decider.
    let opts = Options {
        complete_timelines: seed % 2 == 1,
        ..plan_opts()
    };
    let (plan, planner_dc) = match plan(&domain, &problem, &opts) {
        Ok(Outcome::Found { plan, dc, .. }) => (*plan, dc),
        Ok(_) => {
            tally.no_plan += 1;
            return Ok(());
        }
        Err(e) => return Err(format!("planning error: {e}")),
    };
    tally.plans += 1;
    let report = planner::validate::validate(&domain, &problem, &plan);
    if !report.is_valid() {
        return Err(format!(
            "the validator rejects the planner's plan: {:?}\n{}",
            report.violations,
            plan.to_json()
        ));
    }
    let Some(stnu) = plan.to_stnu()? else {
        return Err("the plan's network has an unbounded contingent link".into());
    };
    let show = |why: String| format!("{why}\n--- plan ---\n{}", plan.to_json());
    for sem in semantics_for(&stnu, tally) {
        let mut verdict = Verdict::Unknown;
        let game = || {
            verdict = validate_plan(&plan, &domain, sem.1, false, &game_opts())
                .map_err(|e| format!("{:?}: the game route fails: {e}", sem.1))?
                .game;
            Ok(verdict)
        };
        let rul = verdicts(&stnu, sem, tally, game).map_err(show)?;
        if sem.1 == Semantics::Standard && planner_dc != rul {
            return Err(show(format!(
                "the planner says DC {planner_dc}, RUL⁻ {rul}"
            )));
        }
        if rul && sem.1 == Semantics::Standard && verdict == Verdict::Winning {
            tally.statevar_shape +=
                usize::from(old_statevar_game(&plan, &domain).map_err(show)? == Verdict::Losing);
        }
        if rul && sem.1 == Semantics::Standard {
            let mut controllers = vec![Controller::from_plan(plan.clone())
                .map_err(|e| show(format!("DC, yet no dispatcher: {e}")))?];
            if verdict == Verdict::Winning {
                controllers.push(
                    Controller::from_strategy(plan.clone(), &domain, &game_opts())
                        .map_err(|e| show(format!("winning, yet no strategy: {e}")))?,
                );
            }
            for c in &controllers {
                for nature in [Nature::Random, Nature::Adversarial] {
                    let r = simulate(c, nature, 8, seed);
                    tally.simulations += r.runs;
                    if r.violations > 0 {
                        return Err(show(format!(
                            "DC, yet the {:?} controller breaks the plan against {nature:?}: {:?}",
                            c.kind(),
                            r.first_failure
                        )));
                    }
                }
            }
        }
    }
    Ok(())
}

/// Generated domains and problems through planner, validator, both DC routes, the brute
/// force oracle and the controllers.
#[test]
fn generated_plans_agree_on_every_route() {
    let tally = sweep("generated plans", cases(2000), judge_plan);
    // Coverage, not correctness: most specs have a plan (47 % since the horizon bounds every
    // committed token, 54bfc08; 60 % before), and most plans an uncertain duration.
    assert!(tally.plans * 3 >= tally.cases, "{tally:?}");
    assert!(tally.with_contingent * 2 >= tally.plans, "{tally:?}");
    // The fourbythree shape is drawn, and often enough to be a sweep of its own.
    assert!(tally.twins * 10 >= tally.plans, "{tally:?}");
    assert!(tally.statevar_shape * 200 >= tally.plans, "{tally:?}");
}

/// The fourbythree disagreement (issue 14 §4; PLATINUm's
/// `domains/fourbythree/beta/fourbythree.ddl`, its plan before 54bfc08), reduced to three
/// timelines: `Work` is declared `[1, +INF]` but lasts exactly 6 through the `On` it starts
/// and ends with (`Unscrew` and `Operating` there), and starts after nature's `Move` ends.
/// Native DC and the brute-force oracle say DC; the game said losing because nature owned
/// the StateVar's duration-violation edges: once `Move` ended late, `Work` started after
/// the earliest time its end may have, and nature ended it at once (the lane clock below
/// `Work`'s domain minimum), setting `bad`. Fixed by 8f76eeb (a StateVar edge has the
/// controllability of the value it leaves); the plan's own lane guard does not bound the
/// lane clock there (its constant, 18 ticks, exceeds the lane's others: `print::imply`).
#[test]
fn fourbythree_controllable_value_timed_by_a_synchronisation() {
    let domain = "DOMAIN SVC { TEMPORAL_MODULE tm = [0, 30], 30;
  COMP_TYPE SingletonStateVariable AT (Rest(), Move(), Done()) {
    VALUE Rest() [1, +INF] MEETS { Move(); }
    VALUE <u> Move() [1, 10] MEETS { Done(); }
    VALUE Done() [1, +INF] MEETS { Rest(); } }
  COMP_TYPE SingletonStateVariable BT (Idle(), Work()) {
    VALUE Idle() [1, +INF] MEETS { Work(); }
    VALUE Work() [1, +INF] MEETS { Idle(); } }
  COMP_TYPE SingletonStateVariable CT (Off(), On()) {
    VALUE Off() [1, +INF] MEETS { On(); }
    VALUE On() [6, 6] MEETS { Off(); } }
  COMPONENT A {FLEXIBLE a(primitive)} : AT;
  COMPONENT B {FLEXIBLE b(primitive)} : BT;
  COMPONENT C {FLEXIBLE c(primitive)} : CT;
  SYNCHRONIZE B.b { VALUE Work() { cd A.a.Done(); c2 C.c.On();
    START-START [-30, 0] cd; START-START [0, 0] c2; END-END [0, 0] c2; } } }
";
    let problem = "PROBLEM SVCP (DOMAIN SVC) {
  f0 <fact> A.a.Rest() AT [0, 0] [1, +INF] [1, +INF];
  f1 <fact> B.b.Idle() AT [0, 0] [1, +INF] [1, +INF];
  f2 <fact> C.c.Off() AT [0, 0] [1, +INF] [1, +INF];
  g <goal> B.b.Work() AT [0, +INF] [0, 25] [0, +INF]; }
";
    let mut tally = Tally::default();
    judge_ddl(domain, problem, &mut tally, 1).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (tally.plans, tally.dc[0], tally.brute[0]),
        (1, 1, 1),
        "{tally:?}"
    );
    assert_eq!(
        tally.statevar_shape, 1,
        "the old StateVars lose it: {tally:?}"
    );
}

/// Defect 3 of issue #19, the issue's reproducer: a rigid uncontrollable `U() [5, 5]` meets a
/// zero-long `Z()` that must end at 5. The controller knows when `U` ends (it is rigid), so
/// the plan is DC (native, brute force); the game lost it because its lane waited for the
/// ε-delayed observation of `U`'s end before ending `Z`.
#[test]
fn defect3_rigid_uncontrollable_then_zero_duration() {
    let domain = "DOMAIN D3 {
	TEMPORAL_MODULE temporal_module = [0, 20], 20;
	COMP_TYPE SingletonStateVariable T (U(), Z(), W())
	{
		VALUE <u> U() [5, 5]
		MEETS { Z(); }
		VALUE Z() [0, +INF]
		MEETS { W(); }
		VALUE W() [1, +INF]
		MEETS { U(); }
	}
	COMPONENT C {FLEXIBLE t(primitive)} : T;
}
";
    let problem = "PROBLEM D3_P (DOMAIN D3)
{
	f <fact> C.t.U() AT [0, 0] [5, 5] [5, 5];
	g <goal> C.t.Z() AT [5, 5] [5, 5] [0, 0];
}
";
    let mut tally = Tally::default();
    judge_ddl(domain, problem, &mut tally, 1).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((tally.plans, tally.dc[0]), (1, 1), "{tally:?}");
}

/// Defect 3 as the plan generator found it (shrunk): a zero-long controllable token, then a
/// zero-long rigid uncontrollable one (`<u> V1() [0, 0]`), horizon 4.
#[test]
fn defect3_generated_zero_long_rigid_uncontrollable() {
    let spec = plangen::Spec {
        horizon: 4,
        lanes: vec![vec![
            plangen::Tok {
                lower: 0,
                width: Some(0),
                uncontrollable: false,
                twin: false,
            },
            plangen::Tok {
                lower: 0,
                width: Some(0),
                uncontrollable: true,
                twin: false,
            },
        ]],
        observations: vec![],
        syncs: vec![],
        goals: vec![],
    };
    let mut tally = Tally::default();
    judge_plan(&spec, &mut tally, 1).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((tally.plans, tally.dc[0]), (1, 1), "{tally:?}");
}

/// The generated domain of the observation cases below: a trivial planned timeline and an
/// external one of two or three observations.
fn observation_domain(values: usize) -> String {
    let names: Vec<String> = (0..values).map(|k| format!("O{k}()")).collect();
    let chain: String = (0..values)
        .map(|k| {
            format!(
                "\t\tVALUE O{k}() [0, +INF]\n\t\tMEETS {{ O{}(); }}\n",
                (k + 1) % values
            )
        })
        .collect();
    format!(
        "DOMAIN GEN {{
	TEMPORAL_MODULE temporal_module = [0, 4], 4;
	COMP_TYPE SingletonStateVariable T0 (V0(), Rest())
	{{
		VALUE V0() [0, 0]
		MEETS {{ Rest(); }}
		VALUE Rest() [0, +INF]
		MEETS {{ V0(); }}
	}}
	COMP_TYPE SingletonStateVariable TExt ({})
	{{
{chain}	}}
	COMPONENT L0 {{FLEXIBLE l(primitive)}} : T0;
	COMPONENT Ext {{FLEXIBLE e(uncontrollable)}} : TExt;
}}
",
        names.join(", ")
    )
}

/// Defect 4 of issue #19 as the plan generator found it (shrunk): three observations, the
/// second lasting exactly 1. The plan's network dropped the observations' durations, so the
/// simulator's nature (which plays the plan's network) ended `O1` before `O0`, which the game
/// (which keeps them) deems impossible: the strategy controller had no move. Fixed by 3c28341
/// (the network states every observation exactly); its last observation may last 0, so it
/// also needs the fix of the next case (10ab241).
#[test]
fn defect4_generated_observation_durations() {
    let problem = "PROBLEM GEN_P (DOMAIN GEN)
{
	f0 <fact> L0.l.V0() AT [0, 0] [0, +INF] [0, +INF];
	o0 <fact> Ext.e.O0() AT [0, 0] [1, 3] [1, 3];
	o1 <fact> Ext.e.O1() AT [1, 3] [2, 4] [1, 1];
	o2 <fact> Ext.e.O2() AT [2, 4] [4, 4] [0, 2];
}
";
    let mut tally = Tally::default();
    judge_ddl(&observation_domain(3), problem, &mut tally, 1).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((tally.plans, tally.dc[0]), (1, 1), "{tally:?}");
}

/// Defect 3 of issue #19, the case its first fix (8f76eeb) left open, as the generator found
/// it after that fix (shrunk; fixed by 10ab241): an observation that may last 0. `O0` ends
/// within [1, 4], `O1` at 4: when nature ends `O0` at 4, `O1` ends at the same instant.
/// Nothing of the plan depends on either (native and brute force: DC), yet the game was lost:
/// its external lane let `O1` end only after `O0`'s ε-delayed observation, so nature could
/// not play a duration the plan allows.
#[test]
fn defect3_observation_may_last_zero() {
    let problem = |o0_latest: i64| {
        format!(
            "PROBLEM GEN_P (DOMAIN GEN)
{{
	f0 <fact> L0.l.V0() AT [0, 0] [0, +INF] [0, +INF];
	o0 <fact> Ext.e.O0() AT [0, 0] [1, {o0_latest}] [1, {o0_latest}];
	o1 <fact> Ext.e.O1() AT [1, {o0_latest}] [4, 4] [{}, 3];
}}
",
            4 - o0_latest
        )
    };
    // `O1` lasting at least 1: every route agrees; lasting possibly 0: the defect.
    for latest in [3, 4] {
        let mut tally = Tally::default();
        judge_ddl(&observation_domain(2), &problem(latest), &mut tally, 1)
            .unwrap_or_else(|e| panic!("O0 ending by {latest}: {e}"));
        assert_eq!((tally.plans, tally.dc[0]), (1, 1), "{tally:?}");
    }
}

/// The oracle's levels of a plan's resource timelines, read from the definition in
/// `planner::plan::Resource` (the points are the plan's, as in `Plan::to_stnu`).
fn levels_of(plan: &planner::plan::Plan) -> Vec<brute::Level> {
    use planner::plan::{ActivityKind, Resource};
    plan.timelines
        .iter()
        .filter_map(|tl| {
            let (min, max, initial) = match tl.resource? {
                Resource::Renewable { capacity } => (0, capacity, 0),
                Resource::Consumable { min, max, initial } => (min, max, initial),
            };
            let mut changes = Vec::new();
            for t in &tl.tokens {
                let (a, _) = t.amount().expect("a bound amount");
                let (s, e) = (t.start.index(), t.end.index());
                match ActivityKind::of_value(&t.value).expect("an activity") {
                    ActivityKind::Requirement => changes.extend([(s, a), (e, -a)]),
                    ActivityKind::Consumption => changes.push((s, -a)),
                    ActivityKind::Production => changes.push((e, a)),
                }
            }
            Some(brute::Level {
                min,
                max,
                initial,
                changes,
            })
        })
        .collect()
}

/// Random resource plans (`resgen::case`): the game's verdict (DC with resources) is the
/// brute-force oracle's, in both semantics; a game is never won where the native check of
/// the temporal network fails; a winning game's strategy keeps the levels on every simulated
/// run.
#[test]
fn resource_plans_agree_with_the_brute_force_oracle() {
    let t0 = Instant::now();
    let domain = domain_lang::lower::load(
        "DOMAIN R { TEMPORAL_MODULE temporal_module = [0, 100], 100; }",
        None,
    )
    .expect("an empty domain")
    .0;
    let count = cases(300);
    let tally = RefCell::new((0usize, 0usize, 0usize, 0usize, 0usize));
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases: count,
            failure_persistence: None,
            max_shrink_iters: 500,
            ..Config::default()
        },
        rng(),
    );
    let result = runner.run(&resgen::case(), |case| {
        let plan = case.plan();
        let stnu = plan.to_stnu().expect("an STNU").expect("bounded links");
        let mut net = net_of_stnu(&stnu);
        net.levels = levels_of(&plan);
        let mut t = tally.borrow_mut();
        t.0 += 1;
        let merges = keen::encode::GameNet::from_plan(&plan, &domain, Semantics::Standard)
            .map_err(|e| TestCaseError::fail(format!("encoding: {e}")))?
            .merged
            .len();
        t.4 += usize::from(merges > 0);
        for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
            let brute = match brute::decide(&net, brute_sem(sem), BRUTE_BUDGET) {
                Ok(v) => v,
                Err(BruteError::Budget(_) | BruteError::TooLarge(_)) => {
                    t.1 += 1;
                    continue;
                }
                Err(e) => return Err(TestCaseError::fail(format!("oracle: {e:?}"))),
            };
            let g = keen::vv::game_dc(&plan, &domain, sem, &game_opts(), 0)
                .map_err(|e| TestCaseError::fail(format!("game: {e}")))?;
            let game = match g.game {
                Verdict::Winning => true,
                Verdict::Losing => false,
                Verdict::Unknown => {
                    t.1 += 1;
                    continue;
                }
            };
            if game != brute {
                return Err(TestCaseError::fail(format!(
                    "{sem}: game {game}, brute force {brute}"
                )));
            }
            let native = is_dc(&stnu, Algorithm::Rul, sem).expect("native check");
            if game && !native {
                return Err(TestCaseError::fail(format!(
                    "{sem}: game won, native check of the network fails"
                )));
            }
            t.2 += usize::from(game);
            t.3 += usize::from(native && !game);
            if game {
                let c = Controller::strategy(plan.clone(), &domain, sem, &game_opts())
                    .map_err(|e| TestCaseError::fail(format!("{sem}: controller: {e}")))?;
                for nature in [Nature::Adversarial, Nature::Random] {
                    let r = simulate(&c, nature, 8, 5);
                    if r.violations > 0 {
                        return Err(TestCaseError::fail(format!(
                            "{sem}: the strategy broke the plan: {:?}",
                            r.first_failure
                        )));
                    }
                }
            }
        }
        Ok(())
    });
    let (n, skipped, won, resources_decide, merged) = tally.into_inner();
    eprintln!(
        "resource plans: {n} cases ({merged} with merged points), {skipped} verdicts skipped \
         (limits), {won} won, {resources_decide} lost only by the resources, in {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        match e {
            TestError::Fail(why, case) => {
                panic!(
                    "resource plans: disagreement (shrunk): {why}\n{case:?}\n{}",
                    case.plan().to_json()
                )
            }
            TestError::Abort(why) => panic!("resource plans: aborted: {why}"),
        }
    }
    // Coverage: both outcomes occur, the resources decide some of the lost games, and some
    // activities' points are merged (a `[0, 0]` precedence).
    assert!(
        won * 5 >= n && resources_decide * 10 >= n && merged * 20 >= n,
        "{n} {won} {resources_decide} {merged}"
    );
}
