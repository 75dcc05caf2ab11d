//! The plan route's game against the reduction it implements (issue #19, defects 2 and 3):
//! every monitor fires on the move that completes the plan, and the lane automata impose
//! nothing the ε-reaction rewriting of the network does not (specification:
//! `planner::temporal::Semantics`).

use std::collections::BTreeMap;

use domain_lang::model::{Domain, Problem};
use keen::encode::{EncodeOptions, GameNet};
use keen::vv::{validate_plan, Semantics};
use planner::plan::Plan;
use planner::search::{plan, Options, Outcome};
use planner::time::Interval;
use tga::game::{SolveOptions, Verdict};

fn opts() -> SolveOptions {
    SolveOptions {
        max_states: 200_000,
        timeout: None,
    }
}

/// Lowers `ddl` / `pdl` and plans (a DC plan); `None` when there is no plan.
fn planned(ddl: &str, pdl: &str) -> Option<(Domain, Problem, Plan)> {
    let (domain, problem) = domain_lang::lower::load(ddl, Some(pdl)).expect("the text lowers");
    let problem = problem.expect("a problem");
    // Only dynamically controllable plans: the tests mutate a plan the game must win.
    match plan(&domain, &problem, &Options::default()).expect("planning runs") {
        Outcome::Found { plan, .. } => Some((domain, problem, *plan)),
        _ => None,
    }
}

/// One timeline `c` of component `C` whose values are `values` (DDL `VALUE` blocks), over
/// `[0, horizon]`, with the problem's `tokens` (lines of the problem block).
fn one_timeline(values: &str, names: &str, horizon: i64, tokens: &str) -> (String, String) {
    let ddl = format!(
        "DOMAIN D {{\n TEMPORAL_MODULE temporal_module = [0, {horizon}], {horizon};\n \
         COMP_TYPE SingletonStateVariable T ({names}) {{\n{values}\n }}\n \
         COMPONENT C {{FLEXIBLE c(primitive)}} : T;\n}}\n"
    );
    let pdl = format!("PROBLEM P (DOMAIN D) {{\n{tokens}\n}}\n");
    (ddl, pdl)
}

/// The requirement link that is the duration of token `k` of timeline 0.
fn duration_link(plan: &mut Plan, k: usize) -> &mut planner::plan::RequirementLink {
    let t = plan.timelines[0].tokens[k].clone();
    plan.network
        .requirements
        .iter_mut()
        .find(|r| r.from == t.start && r.to == t.end)
        .expect("a duration link")
}

fn game(plan: &Plan, domain: &Domain, sem: Semantics) -> Verdict {
    validate_plan(plan, domain, sem, false, &opts())
        .expect("the plan encodes")
        .game
}

const AB: &str = "VALUE A() [1, +INF] MEETS { B(); }\n VALUE B() [2, 3] MEETS { A(); }";

/// Defect 2: the last token breaks its value's duration. The StateVar sets `bad` on the very
/// move that completes the plan; the game must not count that play as won.
#[test]
fn a_broken_duration_on_the_final_move_loses() {
    let (ddl, pdl) = one_timeline(
        AB,
        "A(), B()",
        10,
        "f0 <fact> C.c.A() AT [0, 0] [1, +INF] [1, +INF];\n g0 <goal> C.c.B() AT [0, +INF] [1, +INF] [1, +INF];",
    );
    let (domain, problem, mut p) = planned(&ddl, &pdl).expect("a plan");
    assert_eq!(p.timelines[0].tokens.last().unwrap().value, "B");
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        assert_eq!(
            game(&p, &domain, sem),
            Verdict::Winning,
            "the valid plan, {sem:?}"
        );
    }
    let last = p.timelines[0].tokens.len() - 1;
    duration_link(&mut p, last).bounds = Interval::finite(5, 5);
    assert!(!planner::validate::validate(&domain, &problem, &p).is_valid());
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        assert_eq!(game(&p, &domain, sem), Verdict::Losing, "{sem:?}");
    }
}

/// The same on an uncontrollable last token: nature's duration (the contingent link) outside
/// the value's, on the final move.
#[test]
fn a_broken_contingent_duration_on_the_final_move_loses() {
    // `B MEETS B`: the timeline may end in `B`, and the planner's plan does.
    let values = "VALUE A() [1, +INF] MEETS { B(); }\n VALUE <u> B() [2, 3] MEETS { B(); }";
    let (ddl, pdl) = one_timeline(
        values,
        "A(), B()",
        // Room after the goal: nothing committed may end after the horizon, and an
        // uncontrollable goal cannot be made to end exactly at it; a planned `B` covers it.
        20,
        "f0 <fact> C.c.A() AT [0, 0] [1, +INF] [1, +INF];\n g0 <goal> C.c.B() AT [0, +INF] [10, +INF] [1, +INF];",
    );
    let (domain, problem, mut p) = planned(&ddl, &pdl).expect("a plan");
    let end = p.timelines[0].tokens.last().unwrap().end;
    assert_eq!(game(&p, &domain, Semantics::Standard), Verdict::Winning);
    let link = p
        .network
        .contingents
        .iter_mut()
        .find(|c| c.contingent == end)
        .expect("the last token is uncontrollable");
    link.bounds = Interval::finite(2, 6);
    assert!(!planner::validate::validate(&domain, &problem, &p).is_valid());
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        assert_eq!(game(&p, &domain, sem), Verdict::Losing, "{sem:?}");
    }
}

/// Watches and checks fire on the final move too: a contingent last point that nature can put
/// too late (a watch) or too early (a bad copy of nature's edge) makes the game lose.
#[test]
fn watches_and_checks_fire_on_the_final_move() {
    use planner::temporal::Stnu;
    for (lo, hi, verdict) in [
        (0, 4, Verdict::Losing),
        (2, 9, Verdict::Losing),
        (1, 5, Verdict::Winning),
    ] {
        let mut net = Stnu::new();
        let a = net.add_time_point("A").unwrap();
        let c = net.add_time_point("C").unwrap();
        net.add_contingent(a, c, 1, 5).unwrap();
        net.add_requirement(a, c, Some(lo), Some(hi)).unwrap();
        for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
            for v in [EncodeOptions::plain(), EncodeOptions::default()] {
                let model = GameNet::from_stnu(&net, sem)
                    .unwrap()
                    .to_model_with(&v)
                    .unwrap();
                assert_eq!(
                    keen::vv::solve_model(&model, &opts()).unwrap(),
                    verdict,
                    "C − A ∈ [{lo}, {hi}] {sem:?} {v:?}\n{}",
                    model.xta
                );
            }
        }
    }
}

/// Defect 3, the reproducer: `U` rigid (`[5, 5]`, a fact at 0), then `Z` of duration
/// `[0, +INF]` pinned to end at 5. `Z` ends at the instant `U` does, which the controller knows
/// in advance: DC in the standard semantics.
#[test]
fn a_rigid_contingent_then_a_zero_duration_is_controllable() {
    let values = "VALUE <u> U() [5, 5] MEETS { Z(); }\n VALUE Z() [0, +INF] MEETS { W(); }\n \
                  VALUE W() [1, +INF] MEETS { U(); }";
    let (ddl, pdl) = one_timeline(
        values,
        "U(), Z(), W()",
        20,
        "f0 <fact> C.c.U() AT [0, 0] [5, 5] [5, 5];\n g0 <goal> C.c.Z() AT [5, 5] [5, 5] [0, 0];",
    );
    let (domain, _, p) = planned(&ddl, &pdl).expect("a plan");
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        let r = validate_plan(&p, &domain, sem, false, &opts()).unwrap();
        assert_eq!(
            (r.native, r.game),
            (Some(true), Verdict::Winning),
            "{sem:?}"
        );
    }
}

/// Defect 3, the second shape: `U ∈ [3, 5]` uncontrollable from 0, then `Z` of duration
/// `[0, +INF]` that must end by 5. Standard DC: end `Z` when `U`'s end is observed, if by 5,
/// else at 5 (where `U` surely ends). The lane may not make `Z`'s end wait for the observation.
#[test]
fn an_uncertain_contingent_then_a_zero_duration_is_controllable() {
    let values = "VALUE <u> U() [3, 5] MEETS { Z(); }\n VALUE Z() [0, +INF] MEETS { W(); }\n \
                  VALUE W() [1, +INF] MEETS { U(); }";
    let (ddl, pdl) = one_timeline(
        values,
        "U(), Z(), W()",
        20,
        "f0 <fact> C.c.U() AT [0, 0] [3, 5] [3, 5];\n g0 <goal> C.c.Z() AT [3, 5] [0, 5] [0, +INF];",
    );
    let (domain, _, p) = planned(&ddl, &pdl).expect("a plan");
    let r = validate_plan(&p, &domain, Semantics::Standard, false, &opts()).unwrap();
    assert_eq!((r.native, r.game), (Some(true), Verdict::Winning));
    // The timeline is split before `Z`'s end (its own lane, its StateVar carrying `Z`); with
    // the instantaneous reaction it is not (nothing is observed late).
    let lanes = |sem| GameNet::from_plan(&p, &domain, sem).unwrap().lanes;
    let split = lanes(Semantics::Standard);
    assert_eq!(split.len(), 2);
    assert!(split[1].statevar.as_ref().is_some_and(|sv| sv.carried));
    assert_eq!(lanes(Semantics::InstantaneousReaction).len(), 1);
    // With the instantaneous reaction it is DC as well (end `Z` at the observation).
    let r = validate_plan(
        &p,
        &domain,
        Semantics::InstantaneousReaction,
        false,
        &opts(),
    )
    .unwrap();
    assert_eq!((r.native, r.game), (Some(true), Verdict::Winning));
}

/// A random small domain and problem as DDL text: `timelines` components of one type whose
/// values form a cycle (plus a shortcut), each value controllable (`[lo, +INF]` or
/// `[lo, hi]`, `lo` possibly 0) or uncontrollable (`[lo, hi]`, rigid when `lo = hi`, `lo`
/// possibly 0); a fact per timeline at 0 (its duration sometimes pinned), one or two goals
/// with small windows, and sometimes a synchronisation across timelines.
fn random_problem(rng: &mut impl rand::Rng) -> (String, String) {
    let values = rng.gen_range(2..=4);
    let timelines = rng.gen_range(1..=2);
    let horizon = rng.gen_range(8..=14);
    let mut body = String::new();
    let mut durations = Vec::new();
    for v in 0..values {
        let lo = rng.gen_range(0..=3);
        let (u, hi) = match rng.gen_range(0..4) {
            0 => (false, None),
            1 => (false, Some(lo + rng.gen_range(0..=3))),
            _ => (true, Some(lo + rng.gen_range(0..=2))),
        };
        let mut next = vec![(v + 1) % values];
        if values > 2 && rng.gen_bool(0.3) {
            next.push((v + 2) % values);
        }
        let meets: String = next.iter().map(|n| format!("V{n}(); ")).collect();
        let hi_s = hi.map_or("+INF".to_string(), |h: i64| h.to_string());
        body.push_str(&format!(
            " VALUE {}V{v}() [{lo}, {hi_s}] MEETS {{ {meets}}}\n",
            if u { "<u> " } else { "" }
        ));
        durations.push((lo, hi, u));
    }
    let names: Vec<String> = (0..values).map(|v| format!("V{v}()")).collect();
    let mut ddl = format!(
        "DOMAIN D {{\n TEMPORAL_MODULE temporal_module = [0, {horizon}], {horizon};\n \
         COMP_TYPE SingletonStateVariable T ({}) {{\n{body} }}\n",
        names.join(", ")
    );
    for t in 0..timelines {
        ddl.push_str(&format!(
            " COMPONENT C{t} {{FLEXIBLE c{t}(primitive)}} : T;\n"
        ));
    }
    // Sometimes an observed timeline: two observations covering the horizon, the first
    // ending in a window (the second's duration may then be 0 when the window reaches it).
    let observed = rng.gen_bool(0.4);
    let cut = (rng.gen_range(1..=horizon / 2), rng.gen_range(0..=3));
    if observed {
        let lo = rng.gen_range(0..=1);
        ddl.push_str(&format!(
            " COMP_TYPE SingletonStateVariable TExt (O0(), O1()) {{\n              VALUE O0() [{lo}, +INF] MEETS {{ O1(); }}\n VALUE O1() [0, +INF] MEETS {{ O0(); }}\n }}\n              COMPONENT Ext {{FLEXIBLE e(uncontrollable)}} : TExt;\n"
        ));
        if rng.gen_bool(0.5) {
            let a = rng.gen_range(0..values);
            ddl.push_str(&format!(
                " SYNCHRONIZE C0.c0 {{ VALUE V{a}() {{ cd0 <?> Ext.e.O1(); DURING [0, +INF] [0, +INF] cd0; }} }}\n"
            ));
        }
    }
    if timelines == 2 && rng.gen_bool(0.4) {
        let (a, b) = (rng.gen_range(0..values), rng.gen_range(0..values));
        let rel = [
            "DURING [0, +INF] [0, +INF]",
            "BEFORE [0, +INF]",
            "STARTS_DURING [0, +INF] [0, +INF]",
        ][rng.gen_range(0..3)];
        ddl.push_str(&format!(
            " SYNCHRONIZE C0.c0 {{ VALUE V{a}() {{ cd0 C1.c1.V{b}(); {rel} cd0; }} }}\n"
        ));
    }
    ddl.push_str("}\n");
    let mut pdl = String::from("PROBLEM P (DOMAIN D) {\n");
    for t in 0..timelines {
        let v = rng.gen_range(0..values);
        let (lo, hi, _) = durations[v];
        let dur = match hi {
            Some(h) if rng.gen_bool(0.5) => {
                let d = rng.gen_range(lo..=h);
                format!("[{d}, {d}] [{d}, {d}]")
            }
            Some(h) => format!("[{lo}, {h}] [{lo}, {h}]"),
            None => format!("[{}, +INF] [{}, +INF]", lo, lo),
        };
        pdl.push_str(&format!(" f{t} <fact> C{t}.c{t}.V{v}() AT [0, 0] {dur};\n"));
    }
    if observed {
        // The first may last to the horizon: the second then lasts 0, ending at the instant
        // the first does, before the first's observation.
        let b = if cut.1 == 3 { horizon } else { cut.0 + cut.1 };
        let a = cut.0;
        pdl.push_str(&format!(
            " o0 <fact> Ext.e.O0() AT [0, 0] [{a}, {b}] [{a}, {b}];\n              o1 <fact> Ext.e.O1() AT [{a}, {b}] [{horizon}, {horizon}] [{}, {}];\n",
            horizon - b,
            horizon - a
        ));
    }
    for g in 0..rng.gen_range(1..=2) {
        let t = rng.gen_range(0..timelines);
        let v = rng.gen_range(0..values);
        let s = rng.gen_range(0..=horizon / 2);
        let e = s + rng.gen_range(0..=4);
        let end = if rng.gen_bool(0.5) {
            format!("[{e}, {}]", e + rng.gen_range(0..=2))
        } else {
            "[0, +INF]".into()
        };
        pdl.push_str(&format!(
            " g{g} <goal> C{t}.c{t}.V{v}() AT [{s}, {}] {end} [0, +INF];\n",
            s + rng.gen_range(0..=3)
        ));
    }
    pdl.push_str("}\n");
    (ddl, pdl)
}

/// A generated case: its DDL and PDL text, the domain, the planner's plan and its STNU.
type Case = (String, String, Domain, Plan, planner::temporal::Stnu);

/// The plans of `count` generated problems ([`random_problem`]) that lower and plan within a
/// node limit, with a bounded STNU.
fn generated_plans(seed: u64, count: usize) -> Vec<Case> {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    for _ in 0..count {
        let (ddl, pdl) = random_problem(&mut rng);
        let Ok((domain, Some(problem))) = domain_lang::lower::load(&ddl, Some(&pdl)) else {
            continue;
        };
        let o = Options {
            allow_non_dc: true,
            node_limit: Some(20_000),
            ..Options::default()
        };
        let Ok(Outcome::Found { plan: p, .. }) = plan(&domain, &problem, &o) else {
            continue;
        };
        let Some(stnu) = p.to_stnu().unwrap() else {
            continue;
        };
        out.push((ddl, pdl, domain, *p, stnu));
    }
    out
}

/// Plan-shaped cases with contingent links (rigid ones too), shared timelines and
/// zero-duration values, planned from generated domains: in both semantics the native
/// verdict, the plain encoding and every reduction of it agree (the plan-route counterpart of
/// `tests/vv_stnu.rs::every_reduction_keeps_the_verdict`).
#[test]
fn generated_plans_agree_in_every_encoding() {
    let cases = generated_plans(19, 1500);
    let (mut plans, mut games, mut split, mut dc) = (0, 0, 0, [0usize; 2]);
    let mut observed = 0;
    let mut failures = Vec::new();
    for (case, (ddl, pdl, domain, p, stnu)) in cases.iter().enumerate() {
        plans += 1;
        observed += usize::from(p.timelines.iter().any(|t| t.external));
        let zero_lower = stnu
            .contingents()
            .iter()
            .any(|c| c.lower == 0 && c.upper > 0);
        for (s, sem) in [Semantics::Standard, Semantics::InstantaneousReaction]
            .into_iter()
            .enumerate()
        {
            if zero_lower && sem == Semantics::InstantaneousReaction {
                continue;
            }
            let native = keen::vv::native_dc(stnu, sem).unwrap();
            dc[s] += usize::from(native);
            let g = GameNet::from_plan(p, domain, sem).unwrap();
            if g.lanes.len() > p.timelines.len() {
                split += 1;
            }
            for v in EncodeOptions::variants() {
                let model = g.to_model_with(&v).unwrap();
                let verdict = keen::vv::solve_model(&model, &opts()).unwrap();
                games += 1;
                let want = if native {
                    Verdict::Winning
                } else {
                    Verdict::Losing
                };
                if verdict != want {
                    failures.push(format!(
                        "#{case} {sem:?} {v:?}: native {native}, game {verdict:?}\n{ddl}{pdl}"
                    ));
                }
            }
        }
    }
    eprintln!(
        "{plans} plans ({observed} with observations), {games} games, {split} with split lanes, DC std {} / IR {}",
        dc[0], dc[1]
    );
    assert!(
        failures.is_empty(),
        "{} disagreements:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(
        plans >= 150 && games >= 1000,
        "{plans} plans, {games} games"
    );
    assert!(split >= 5, "{split} split cases");
    assert!(observed >= 50, "{observed} plans with observations");
    assert!(dc[0] > 10 && dc[0] < plans, "standard DC count {}", dc[0]);
}

/// Tightest bound `to − from ≤ w` per ordered pair, points renamed by `map` (parallel bounds
/// say what the tightest says; a bound of a point on itself says nothing or is a conflict).
fn tightest(
    bounds: impl IntoIterator<Item = (usize, usize, i64)>,
    map: &dyn Fn(usize) -> usize,
) -> BTreeMap<(usize, usize), i64> {
    let mut m = BTreeMap::new();
    for (a, b, w) in bounds {
        let (a, b) = (map(a), map(b));
        if a == b && w >= 0 {
            continue;
        }
        let e = m.entry((a, b)).or_insert(w);
        *e = (*e).min(w);
    }
    m
}

/// All-pairs shortest paths of `to − from ≤ w` bounds over `n` points (`None`: unbounded),
/// or `None` for a negative cycle.
fn distances(
    n: usize,
    bounds: impl Iterator<Item = (usize, usize, i64)>,
) -> Option<Vec<Option<i64>>> {
    let mut d = vec![None; n * n];
    for i in 0..n {
        d[i * n + i] = Some(0);
    }
    for (a, b, w) in bounds {
        let e = &mut d[a * n + b];
        *e = Some(e.map_or(w, |x: i64| x.min(w)));
    }
    for k in 0..n {
        for i in 0..n {
            for j in 0..n {
                if let (Some(x), Some(y)) = (d[i * n + k], d[k * n + j]) {
                    let e = &mut d[i * n + j];
                    *e = Some(e.map_or(x + y, |z: i64| z.min(x + y)));
                }
            }
        }
    }
    (0..n).all(|i| d[i * n + i] == Some(0)).then_some(d)
}

/// Ordinary bounds `(from, to, w)` and contingent links `(activation, contingent, lo, hi)`.
type Parts = (Vec<(usize, usize, i64)>, Vec<(usize, usize, i64, i64)>);

/// The game's network as the specification's parts: ordinary bounds (requirements and rigid
/// links, both halves) and non-rigid contingent links.
fn game_parts(g: &GameNet) -> Parts {
    let mut bounds = Vec::new();
    let mut halves = |a: usize, b: usize, lo: Option<i64>, hi: Option<i64>| {
        bounds.extend(hi.map(|u| (a, b, u)));
        bounds.extend(lo.map(|l| (b, a, -l)));
    };
    for r in &g.reqs {
        halves(r.from, r.to, r.lo, r.hi);
    }
    let mut links = Vec::new();
    for c in &g.ctgs {
        if c.lo == c.hi {
            halves(c.activation, c.contingent, Some(c.lo), Some(c.hi));
        } else {
            links.push((c.activation, c.contingent, c.lo, c.hi));
        }
    }
    links.sort();
    (bounds, links)
}

fn spec_parts(spec: &planner::temporal::Rewritten) -> Parts {
    let bounds = spec
        .bounds
        .iter()
        .map(|&(a, b, w)| (a.index(), b.index(), w))
        .collect();
    let mut links: Vec<_> = spec
        .contingents
        .iter()
        .map(|&(a, c, lo, hi)| (a.index(), c.index(), lo, hi))
        .collect();
    links.sort();
    (bounds, links)
}

/// Both routes against the one specification (`planner::temporal::Semantics`,
/// executable as `planner::temporal::rewrite`): the game's network after its semantics'
/// rewriting is the specified constraint set, for STNUs (one lane per point) and for the
/// generated plans (first token starts merged into the origin, split lanes' order
/// requirements implied by the plan's own duration links). The native side is checked
/// against the same function in `planner::temporal::check`'s tests.
#[test]
fn the_game_network_is_the_specified_rewriting() {
    use planner::temporal::random::small_stnu;
    use planner::temporal::rewrite;
    use rand::SeedableRng;
    let id = |p: usize| p;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut compared = 0;
    for i in 0..1000 {
        let net = small_stnu(&mut rng, i);
        for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
            let spec = rewrite(&net, sem).unwrap();
            let g = GameNet::from_stnu(&net, sem).unwrap();
            assert_eq!(g.scale, spec.ticks_per_unit, "#{i} {sem:?}");
            let ((gb, gl), (sb, sl)) = (game_parts(&g), spec_parts(&spec));
            assert_eq!(tightest(gb, &id), tightest(sb, &id), "#{i} {sem:?}");
            assert_eq!(gl, sl, "#{i} {sem:?}");
            compared += 1;
        }
    }
    for (case, (ddl, pdl, domain, p, stnu)) in generated_plans(29, 600).iter().enumerate() {
        for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
            let spec = rewrite(stnu, sem).unwrap();
            let g = GameNet::from_plan(p, domain, sem).unwrap();
            // A point in no lane (other than the origin) was merged into the origin.
            let mut merged = vec![true; g.names.len()];
            for &q in g.lanes.iter().flat_map(|l| &l.points) {
                merged[q] = false;
            }
            let map = |q: usize| if merged[q] { 0 } else { q };
            let ((gb, gl), (sb, sl)) = (game_parts(&g), spec_parts(&spec));
            let mut sl: Vec<_> = sl
                .into_iter()
                .map(|(a, c, lo, hi)| (map(a), c, lo, hi))
                .collect();
            sl.sort();
            let what = format!("#{case} {sem:?}\n{ddl}{pdl}");
            assert_eq!(g.scale, spec.ticks_per_unit, "{what}");
            // Same constraints, except what a split lane states (the timeline's order and the
            // token's domain duration): the plan's network must imply that, so the game's
            // distances are the specification's.
            let (gt, st) = (tightest(gb, &map), tightest(sb, &map));
            let split = g.lanes.len() > p.timelines.len();
            if !split {
                assert_eq!(gt, st, "{what}");
            }
            let n = g.names.len();
            let with_links = |t: &BTreeMap<(usize, usize), i64>| {
                let links = gl
                    .iter()
                    .flat_map(|&(a, c, lo, hi)| [(a, c, hi), (c, a, -lo)]);
                distances(n, t.iter().map(|(&(a, b), &w)| (a, b, w)).chain(links))
            };
            assert_eq!(with_links(&gt), with_links(&st), "{what}");
            assert_eq!(gl, sl, "{what}");
            compared += 1;
        }
    }
    assert!(compared > 2200, "{compared} networks compared");
}
