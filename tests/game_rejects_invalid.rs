//! The game must never win on a plan the validator rejects (issue 19). Valid plans (bundled
//! rover instances, the tiny arm, the observation layouts of `planner/tests/data`, small
//! generated arms) are mutated (`planner/tests/common/mutate.rs`: durations outside their
//! bounds, the last token's especially, swapped and replaced values, shifted and removed
//! requirements, widened and narrowed contingent links, changed parameters, broken fact and
//! goal windows); whenever the independent validator rejects the result, the plan's timed game
//! (standard semantics) must not be winning. Refusing to encode the plan is fine. Proptest
//! shrinks a counterexample to its smallest mutation. A mutated plan the validator accepts is
//! valid, and there both DC routes must agree.
//!
//! The observation layouts of defect 4 (the network must carry every duration the domain
//! states) are also run end to end through `keen plan`: both DC routes agree on them.

#[path = "../planner/tests/common/mutate.rs"]
mod mutate;
mod support;

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

use domain_lang::model::{Domain, Problem};
use keen::encode::{GameNet, Semantics};
use mutate::Mutation;
use planner::plan::Plan;
use planner::search::{plan, Options, Outcome};
use planner::temporal::{self, Algorithm};
use planner::validate::{validate, Report, ViolationKind};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestError, TestRng, TestRunner};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tga::game::{SolveOptions, Verdict};

/// A valid plan to mutate.
struct Base {
    name: String,
    domain: Domain,
    problem: Problem,
    plan: Plan,
}

fn observations_dir() -> PathBuf {
    support::root().join("planner/tests/data/observations")
}

fn load(name: &str, ddl: &str, pdl: &str) -> Option<Base> {
    let (domain, problem) =
        domain_lang::lower::load(ddl, Some(pdl)).unwrap_or_else(|e| panic!("{name}: {e:?}"));
    let problem = problem.expect("a problem");
    match plan(&domain, &problem, &Options::default()) {
        Ok(Outcome::Found { plan, dc: true, .. }) => {
            let r = validate(&domain, &problem, &plan);
            assert!(r.is_valid(), "{name}: the planner's plan is invalid:\n{r}");
            Some(Base {
                name: name.into(),
                domain,
                problem,
                plan: *plan,
            })
        }
        _ => None,
    }
}

/// An arm that moves (uncontrollable or not) then rests, with drawn durations and horizon.
fn generated_arm(rng: &mut ChaCha8Rng, i: usize) -> (String, String) {
    let l = rng.gen_range(1..=8);
    let u = l + rng.gen_range(0..=6);
    let rest = rng.gen_range(1..=5);
    let horizon = rng.gen_range(20..=60);
    let tag = if rng.gen_bool(0.7) { "<u> " } else { "" };
    let rest_max = if rng.gen_bool(0.5) {
        "+INF".to_string()
    } else {
        (rest + rng.gen_range(0..=10)).to_string()
    };
    let ddl = format!(
        "DOMAIN GEN{i} {{
  TEMPORAL_MODULE tm = [0, {horizon}], {horizon};
  COMP_TYPE SingletonStateVariable ArmType (Idle(), Moving(), Done()) {{
    VALUE Idle() [1, +INF] MEETS {{ Moving(); }}
    VALUE {tag}Moving() [{l}, {u}] MEETS {{ Done(); }}
    VALUE Done() [{rest}, {rest_max}] MEETS {{ Idle(); }} }}
  COMPONENT Arm {{FLEXIBLE arm(primitive)}} : ArmType; }}"
    );
    let pdl = format!(
        "PROBLEM GEN{i}_P (DOMAIN GEN{i}) {{
  a0 <fact> Arm.arm.Idle() AT [0, 0] [1, +INF] [1, +INF];
  g <goal> Arm.arm.Done() AT [0, +INF] [1, +INF] [1, +INF]; }}"
    );
    (ddl, pdl)
}

fn bases() -> &'static [Base] {
    static BASES: OnceLock<Vec<Base>> = OnceLock::new();
    BASES.get_or_init(|| {
        let mut out = Vec::new();
        for name in ["p1-w1-f0", "p1-w1-f10", "p1-w1-f20"] {
            let (d, p) = support::rover_files(name);
            let read = |f: PathBuf| std::fs::read_to_string(f).unwrap();
            out.extend(load(name, &read(d), &read(p)));
        }
        out.extend(load("tiny", support::TINY_DOMAIN, support::TINY_PROBLEM));
        let dir = observations_dir();
        for (ddl, pdl) in [
            ("fixed.ddl", "narrow-duration.pdl"),
            ("free.ddl", "narrow-duration.pdl"),
            ("fixed.ddl", "wide-window.pdl"),
            // Nature's filler before the first observation (issue 14).
            ("free.ddl", "off-origin.pdl"),
        ] {
            let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
            out.extend(load(&format!("{ddl}+{pdl}"), &read(ddl), &read(pdl)));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(19);
        for i in 0..6 {
            let (ddl, pdl) = generated_arm(&mut rng, i);
            out.extend(load(&format!("gen{i}"), &ddl, &pdl));
        }
        let generated = out.iter().filter(|b| b.name.starts_with("gen")).count();
        assert!(
            out.len() >= 10 && generated >= 3,
            "only {} base plans ({generated} generated)",
            out.len()
        );
        out
    })
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let idx = || 0usize..64;
    let by = || 1i64..=20;
    let delta = || -20i64..=20;
    prop_oneof![
        (idx(), any::<bool>(), by()).prop_map(|(tok, last, by)| Mutation::DurationOutside {
            tok,
            last,
            by
        }),
        (idx(), idx()).prop_map(|(tl, k)| Mutation::SwapValues { tl, k }),
        (idx(), idx()).prop_map(|(tok, with)| Mutation::ReplaceValue { tok, with }),
        (idx(), delta(), delta()).prop_map(|(link, lb, ub)| Mutation::ShiftRequirement {
            link,
            lb,
            ub
        }),
        idx().prop_map(|link| Mutation::RemoveRequirement { link }),
        (idx(), delta(), delta()).prop_map(|(link, lb, ub)| Mutation::ContingentBounds {
            link,
            lb,
            ub
        }),
        (idx(), idx(), by()).prop_map(|(tok, param, by)| Mutation::Parameter { tok, param, by }),
        (idx(), any::<bool>(), by()).prop_map(|(tok, end, by)| Mutation::WindowBroken {
            tok,
            end,
            by
        }),
    ]
}

/// What happened to the mutated plans of one class.
#[derive(Clone, Copy, Debug, Default)]
struct Counts {
    cases: usize,
    not_applicable: usize,
    accepted: usize,
    rejected: usize,
    /// Rejected plans that break the domain's timeline rules (the game must not win those).
    monitored: usize,
    losing: usize,
    refused: usize,
    unknown: usize,
    /// Rejected plans that break only what the game does not read, and that it wins.
    won_unmonitored: usize,
    /// Counterexamples (survey mode): monitored plans the game wins.
    won_monitored: usize,
    /// Counterexamples (survey mode): valid plans on which the routes disagree.
    disagreements: usize,
}

impl Counts {
    fn add(&mut self, o: &Counts) {
        self.cases += o.cases;
        self.not_applicable += o.not_applicable;
        self.accepted += o.accepted;
        self.rejected += o.rejected;
        self.monitored += o.monitored;
        self.losing += o.losing;
        self.refused += o.refused;
        self.unknown += o.unknown;
        self.won_unmonitored += o.won_unmonitored;
        self.won_monitored += o.won_monitored;
        self.disagreements += o.disagreements;
    }

    fn row(&self, class: &str) -> String {
        format!(
            "{class:<38} {:>5} {:>5} {:>8} {:>8} {:>9} {:>6} {:>7} {:>7} {:>9} {:>7} {:>7}",
            self.cases,
            self.not_applicable,
            self.accepted,
            self.rejected,
            self.monitored,
            self.losing,
            self.refused,
            self.unknown,
            self.won_unmonitored,
            self.won_monitored,
            self.disagreements
        )
    }
}

/// The game's answer on a plan: its verdict, or why it was not encoded.
fn game(plan: &Plan, domain: &Domain) -> Result<Verdict, String> {
    let net = GameNet::from_plan(plan, domain, Semantics::Standard).map_err(|e| e.to_string())?;
    let model = net.to_model().map_err(|e| e.to_string())?;
    let opts = SolveOptions {
        max_states: 20_000,
        timeout: None,
    };
    keen::vv::solve_model(&model, &opts).map_err(|e| e.to_string())
}

/// A counterexample: `Err` (proptest then shrinks it), or with `KEEN_MUTATION_SURVEY=1`
/// counted (the first ones printed) so that one run measures every class.
fn survey(count: &mut usize, why: String) -> Result<(), String> {
    if std::env::var("KEEN_MUTATION_SURVEY").as_deref() != Ok("1") {
        return Err(why);
    }
    *count += 1;
    if *count <= 2 {
        eprintln!("counterexample: {why}");
    }
    Ok(())
}

/// Whether the mutated plan breaks a rule of the domain's timelines that the game's StateVar
/// monitors check: a duration outside its value's bounds that the controller must take or
/// nature may take, or a value sequence outside the `MEETS` graph.
/// The game reads neither the problem (facts, goals, observations), nor synchronizations,
/// nor parameters, and it takes nature's ranges from the plan's links and the coverage of the
/// horizon from the plan's requirements; mutations that break only those are caught by the
/// validator alone (the pipeline runs it before the game), and are counted apart.
fn breaks_timeline_rules(m: &Mutation, domain: &Domain, plan: &Plan, report: &Report) -> bool {
    match *m {
        Mutation::DurationOutside { .. } => true,
        Mutation::SwapValues { .. } | Mutation::ReplaceValue { .. } => report
            .violations
            .iter()
            .any(|v| v.kind == ViolationKind::Succession),
        Mutation::ContingentBounds { link, .. } => {
            let c = &plan.network.contingents[link % plan.network.contingents.len()];
            plan.timelines.iter().enumerate().any(|(ti, tl)| {
                tl.tokens.iter().any(|t| {
                    t.start == c.activation
                        && t.end == c.contingent
                        && mutate::value_of(domain, plan, ti, &t.value)
                            .is_some_and(|v| !domain.values[v].duration.includes(&c.bounds))
                })
            })
        }
        _ => false,
    }
}

/// One case: `Err` (with the story) when the validator rejects a plan that breaks the
/// domain's timeline rules and the game wins it, or when the validator accepts it and the
/// two DC routes disagree.
fn case(
    base: &Base,
    m: &Mutation,
    counts: &Mutex<BTreeMap<&'static str, Counts>>,
) -> Result<(), String> {
    let mut plan = base.plan.clone();
    let applied = m.apply(&base.domain, &mut plan);
    // The stored windows follow the network (an inconsistent one keeps the old ones: the
    // validator reports the inconsistency first).
    let _ = plan.refresh_windows();
    let mut all = counts.lock().unwrap();
    let c = all.entry(m.class()).or_default();
    c.cases += 1;
    let Some(what) = applied else {
        c.not_applicable += 1;
        return Ok(());
    };
    let report = validate(&base.domain, &base.problem, &plan);
    if report.is_valid() {
        // A mutation the validator accepts leaves a valid plan: both DC routes must agree.
        c.accepted += 1;
        let native = match plan.to_stnu() {
            Ok(Some(net)) => temporal::is_dc(&net, Algorithm::Rul, Semantics::Standard).ok(),
            Ok(None) => Some(false),
            Err(_) => None,
        };
        return match (native, game(&plan, &base.domain)) {
            (Some(n), Ok(g @ (Verdict::Winning | Verdict::Losing)))
                if n != (g == Verdict::Winning) =>
            {
                let why = format!(
                    "{}: {what}: a valid plan, native DC {n}, game {g:?}",
                    base.name
                );
                survey(&mut c.disagreements, why)
            }
            _ => Ok(()),
        };
    }
    c.rejected += 1;
    let monitored = breaks_timeline_rules(m, &base.domain, &plan, &report);
    c.monitored += usize::from(monitored);
    match game(&plan, &base.domain) {
        Ok(Verdict::Winning) if monitored => {
            let why = format!(
                "{}: {what}: the validator rejects the plan but the game is winning:\n{report}",
                base.name
            );
            survey(&mut c.won_monitored, why)
        }
        Ok(Verdict::Winning) => {
            c.won_unmonitored += 1;
            Ok(())
        }
        Ok(Verdict::Losing) => {
            c.losing += 1;
            Ok(())
        }
        Ok(Verdict::Unknown) => {
            c.unknown += 1;
            Ok(())
        }
        Err(_) => {
            c.refused += 1;
            Ok(())
        }
    }
}

fn print_counts(counts: &BTreeMap<&'static str, Counts>) {
    eprintln!(
        "{:<38} {:>5} {:>5} {:>8} {:>8} {:>9} {:>6} {:>7} {:>7} {:>9} {:>7} {:>7}",
        "class",
        "cases",
        "n/a",
        "accepted",
        "rejected",
        "monitored",
        "losing",
        "refused",
        "unknown",
        "won (unm)",
        "WON",
        "DISAGR"
    );
    let mut total = Counts::default();
    for (class, c) in counts {
        eprintln!("{}", c.row(class));
        total.add(c);
    }
    eprintln!("{}", total.row("total"));
}

/// Cases per run: 3,000 in optimised builds (about 20 s on one core), 300 unoptimised;
/// `KEEN_MUTATION_CASES` overrides.
fn cases() -> u32 {
    if let Some(n) = std::env::var("KEEN_MUTATION_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        return n;
    }
    if cfg!(debug_assertions) {
        300
    } else {
        3000
    }
}

#[test]
fn the_game_never_wins_on_a_plan_the_validator_rejects() {
    let bases = bases();
    let counts = Mutex::new(BTreeMap::new());
    let config = Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[19; 32]));
    let strategy = (0..bases.len(), mutation());
    let result = runner.run(&strategy, |(b, m)| {
        case(&bases[b], &m, &counts).map_err(TestCaseError::fail)
    });
    let counts = counts.into_inner().unwrap();
    print_counts(&counts);
    match result {
        Ok(()) => {}
        Err(TestError::Fail(why, (b, m))) => panic!(
            "smallest counterexample: base {} with {m:?}:\n{why}",
            bases[b].name
        ),
        Err(e) => panic!("{e}"),
    }
    let mut total = Counts::default();
    counts.values().for_each(|c| total.add(c));
    assert_eq!(
        (total.won_monitored, total.disagreements),
        (0, 0),
        "counterexamples (survey mode): monitored plans won, valid plans with disagreeing routes"
    );
    assert!(
        total.rejected * 2 >= total.cases && total.monitored * 4 >= total.cases,
        "{} of {} mutated plans invalid, {} breaking the timelines' rules: the mutations are \
         too weak",
        total.rejected,
        total.cases,
        total.monitored
    );
}

/// `keen plan` on the observation layouts of defect 4: before the fix the network dropped
/// the observations' durations, the native check said DC and the game, which executes a
/// timeline's boundaries in order, said losing ("dc game BUG … DISAGREES", exit 1).
#[test]
fn both_dc_routes_read_the_observations_durations() {
    let dir = observations_dir();
    for (ddl, pdl) in [
        ("fixed.ddl", "narrow-duration.pdl"),
        ("free.ddl", "narrow-duration.pdl"),
        ("fixed.ddl", "wide-window.pdl"),
        // Nature's filler before the first observation (issue 14).
        ("free.ddl", "off-origin.pdl"),
    ] {
        let (d, p) = (dir.join(ddl), dir.join(pdl));
        let out = support::keen(&[
            "plan",
            "--domain",
            d.to_str().unwrap(),
            "--problem",
            p.to_str().unwrap(),
            "--only",
            "dc",
        ]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(0), "{ddl} {pdl}:\n{text}");
        assert!(
            text.contains("agrees with the native check"),
            "{ddl} {pdl}:\n{text}"
        );
    }
    // Overlapping windows: no single link states nature's end; the planner says so (exit 2)
    // instead of a plan whose observation may end before it starts.
    let out = support::keen(&[
        "plan",
        "--domain",
        dir.join("free.ddl").to_str().unwrap(),
        "--problem",
        dir.join("overlap.pdl").to_str().unwrap(),
    ]);
    let all = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(out.status.code(), Some(2), "{all}");
    assert!(
        all.contains("observation `n2` (after `v1`)") && !all.contains("BUG"),
        "{all}"
    );
}

/// The search root's errors are errors (exit 2 with their message), its contradictions are
/// "no plan" with the right reason (exit 1), never "search exhausted … worst-case pruning".
#[test]
fn root_failures_are_reported_as_what_they_are() {
    let (d, p) = support::rover_files("p1-w1-f10");
    let pdl = std::fs::read_to_string(&p)
        .unwrap()
        .replace("?y0 = 0;", "?y0 = 0;\n\t?x0 != ?y0;");
    let tmp = std::env::temp_dir().join(format!("keen-root-{}.pdl", std::process::id()));
    std::fs::write(&tmp, pdl).unwrap();
    let out = support::keen(&[
        "plan",
        "--domain",
        d.to_str().unwrap(),
        "--problem",
        tmp.to_str().unwrap(),
    ]);
    let _ = std::fs::remove_file(&tmp);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(
        text.contains("contradict each other") && !text.contains("pruning"),
        "{text}"
    );
    let dir = observations_dir();
    let out = support::keen(&[
        "plan",
        "--domain",
        dir.join("free.ddl").to_str().unwrap(),
        "--problem",
        dir.join("overlap.pdl").to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(2), "{text}");
    assert!(
        text.contains("observation `n2` (after `v1`)") && text.contains("[10, 20]"),
        "{text}"
    );
}
