//! Every domain and problem under `problems/` goes through the library front end (parse,
//! lower, validate: `domain_lang::lower::analyze`) with zero errors and zero warnings, and the
//! lowered rover models say what the generator meant.

use std::path::{Path, PathBuf};

use domain_lang::diagnostic::{render_text, SourceFile};
use domain_lang::lower::analyze;
use domain_lang::model::{
    CmpOp, Controllability, Domain, ParamConstraint, ParamValue, Problem, SyncParam, SyncRule,
    TargetMode, TokenKind, TokenRef,
};
use domain_lang::relation::RelationKind;
use domain_lang::time::{Bound, Interval};
use keen::rover::{generate, RoverParams};

fn problems_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("problems")
}

fn files_with_extension(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = entry.expect("readable directory entry").path();
        if path.is_dir() {
            files_with_extension(&path, ext, out);
        } else if path.extension().is_some_and(|e| e == ext) {
            out.push(path);
        }
    }
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The name a domain file declares, or a problem file refers to.
fn domain_name(text: &str) -> Option<String> {
    let file = domain_lang::parser::parse(text).file;
    file.domain
        .map(|d| d.name.text.to_string())
        .or_else(|| file.problem.map(|p| p.domain.text.to_string()))
}

/// Analyzes and returns the models, or the rendered diagnostics when there is any error or
/// warning.
fn load_clean(
    ddl: &Path,
    dtext: &str,
    pdl: Option<(&Path, &str)>,
) -> Result<(Domain, Option<Problem>), String> {
    let a = analyze(dtext, pdl.map(|(_, t)| t));
    let count = a.diagnostics.error_count() + a.diagnostics.warning_count();
    if count > 0 {
        let mut shown = render_text(
            &a.diagnostics.domain,
            &SourceFile::new(ddl.display().to_string(), dtext),
        );
        if let Some((p, t)) = pdl {
            shown += &render_text(
                &a.diagnostics.problem,
                &SourceFile::new(p.display().to_string(), t),
            );
        }
        return Err(format!(
            "{} / {:?}: {}\n{shown}",
            ddl.display(),
            pdl.map(|p| p.0),
            a.diagnostics
        ));
    }
    Ok((a.domain.expect("a domain without errors"), a.problem))
}

#[test]
fn every_file_under_problems_loads_without_diagnostics() {
    let mut ddls = Vec::new();
    let mut pdls = Vec::new();
    files_with_extension(&problems_dir(), "ddl", &mut ddls);
    files_with_extension(&problems_dir(), "pdl", &mut pdls);
    ddls.sort();
    pdls.sort();
    // 60 rover domains and the satellite domain; 60 rover problems and 3 satellite ones;
    // the 4 bundled instances of the rover family's resource variant (tests/rover_gen.rs);
    // the arms domain of problems/resources and its 3 problems (tests/cli_resources.rs).
    assert_eq!((ddls.len(), pdls.len()), (66, 70));

    let mut failures = Vec::new();
    for ddl in &ddls {
        let text = read(ddl);
        match load_clean(ddl, &text, None) {
            Ok((_, problem)) => assert!(problem.is_none(), "{}: unexpected problem", ddl.display()),
            Err(e) => failures.push(e),
        }
    }
    for pdl in &pdls {
        let ptext = read(pdl);
        let wanted = domain_name(&ptext);
        let dir = pdl.parent().expect("file in a folder");
        let ddl = ddls
            .iter()
            .find(|d| d.parent() == Some(dir) && domain_name(&read(d)) == wanted)
            .unwrap_or_else(|| panic!("{}: no domain {wanted:?} beside it", pdl.display()));
        let dtext = read(ddl);
        match load_clean(ddl, &dtext, Some((pdl, &ptext))) {
            Ok((_, Some(_))) => {}
            Ok((_, None)) => failures.push(format!("{}: no problem lowered", pdl.display())),
            Err(e) => failures.push(e),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_combined_stdout_form_of_an_instance_loads_too() {
    let inst = generate(RoverParams {
        pictures: 3,
        windows: 2,
        flex: 10,
    })
    .unwrap();
    let text = inst.combined_text();
    let (_, problem) = load_clean(Path::new("<stdout>"), &text, None).unwrap();
    assert!(problem.is_some(), "the embedded problem is lowered");
}

fn finite(i: Interval) -> (i64, i64) {
    match (i.lb, i.ub) {
        (Bound::Finite(l), Bound::Finite(u)) => (l, u),
        other => panic!("expected a finite interval, got {other:?}"),
    }
}

fn number(problem: &Problem, token: &domain_lang::model::ProblemToken, arg: usize) -> i64 {
    match problem.vars[token.args[arg]].binding {
        Some(ParamValue::Number(n)) => n,
        ref other => panic!("{}: argument {arg} bound to {other:?}", token.label),
    }
}

#[test]
fn lowered_rover_models_match_the_generator() {
    for params in RoverParams::family() {
        let inst = generate(params).unwrap();
        let dir = problems_dir().join("rover").join(&inst.name);
        let (ddl, pdl) = (dir.join(inst.domain_file), dir.join(inst.problem_file));
        let (domain, problem) =
            load_clean(&ddl, &inst.domain_text, Some((&pdl, &inst.problem_text))).unwrap();
        let problem = problem.expect("problem lowered");
        let name = &inst.name;

        assert_eq!(
            domain.temporal_module.horizon,
            i64::from(inst.horizon),
            "{name}"
        );
        let external: Vec<_> = domain
            .timelines
            .iter()
            .filter(|t| t.external)
            .map(|t| t.name.as_str())
            .collect();
        assert_eq!(external, ["visibility"], "{name}");

        let mut uncontrollable: Vec<_> = domain
            .values
            .iter()
            .filter(|v| v.controllability == Controllability::Uncontrollable)
            .map(|v| {
                assert_eq!(
                    finite(v.duration),
                    (10, 10 + i64::from(params.flex)),
                    "{name} {}",
                    v.name
                );
                v.name.as_str()
            })
            .collect();
        uncontrollable.sort_unstable();
        assert_eq!(
            uncontrollable,
            ["Communicating", "GoingTo", "MovingTo", "TakingPicture"]
        );
        // C1 on GoingTo, C2+C3 on TakingPicture, C4+C5 on Communicating.
        let mut rules: Vec<_> = domain
            .synchronizations
            .iter()
            .map(|s| {
                let targets: usize = s
                    .rules
                    .iter()
                    .map(|&r| domain.sync_rules[r].targets.len())
                    .sum();
                (domain.values[s.value].name.as_str(), targets)
            })
            .collect();
        rules.sort_unstable();
        assert_eq!(
            rules,
            [("Communicating", 2), ("GoingTo", 1), ("TakingPicture", 3)],
            "{name}"
        );

        let observations: Vec<_> = problem
            .tokens_of(TokenKind::Observation)
            .map(|(_, t)| t)
            .collect();
        assert_eq!(observations.len(), 2 * inst.windows.len(), "{name}");
        for (pair, w) in observations.chunks(2).zip(&inst.windows) {
            let (gap, visible) = (pair[0], pair[1]);
            assert_eq!(domain.values[gap.value].name, "NotVisible");
            assert_eq!(domain.values[visible.value].name, "Visible");
            let s = |i: Interval| finite(i);
            assert_eq!(
                s(gap.window.start),
                (i64::from(w.gap_start), i64::from(w.gap_start))
            );
            assert_eq!(s(gap.window.end), (i64::from(w.start), i64::from(w.start)));
            assert_eq!(
                s(visible.window.start),
                (i64::from(w.start), i64::from(w.start))
            );
            assert_eq!(s(visible.window.end), (i64::from(w.end), i64::from(w.end)));
        }

        let facts = problem.tokens_of(TokenKind::Fact).count();
        assert_eq!(facts, 4, "{name}: At, PointingAt, CamIdle, ComIdle");
        let goals: Vec<_> = problem.tokens_of(TokenKind::Goal).map(|(_, t)| t).collect();
        assert_eq!(goals.len(), 2 * inst.pictures.len(), "{name}");
        for (pair, pic) in goals.chunks(2).zip(&inst.pictures) {
            let (take, send) = (pair[0], pair[1]);
            assert_eq!(domain.values[take.value].name, "TakingPicture");
            assert_eq!(domain.values[send.value].name, "Communicating");
            let got: Vec<i64> = (0..5).map(|i| number(&problem, take, i)).collect();
            let want = [
                pic.file as i64,
                pic.x.into(),
                pic.y.into(),
                pic.pan.into(),
                pic.tilt.into(),
            ];
            assert_eq!(got, want, "{name}");
            assert_eq!(number(&problem, send, 0), i64::from(pic.file), "{name}");
        }
        assert_eq!(
            problem.relations.len(),
            inst.pictures.len(),
            "{name}: pic BEFORE com"
        );
    }
}

#[test]
fn satellite_problems_have_their_observations_and_goals() {
    let dir = problems_dir().join("satellite");
    let ddl = dir.join("satellite.ddl");
    let dtext = read(&ddl);
    for (file, targets, observations) in [
        ("one-target.pdl", 1, 3),
        ("two-targets.pdl", 2, 5),
        ("three-targets-uncertain-window.pdl", 3, 3),
    ] {
        let pdl = dir.join(file);
        let ptext = read(&pdl);
        let (domain, problem) = load_clean(&ddl, &dtext, Some((&pdl, &ptext))).unwrap();
        let problem = problem.expect("problem lowered");
        assert_eq!(
            problem.tokens_of(TokenKind::Goal).count(),
            2 * targets,
            "{file}"
        );
        assert_eq!(
            problem.tokens_of(TokenKind::Observation).count(),
            observations,
            "{file}"
        );
        assert_eq!(problem.tokens_of(TokenKind::Fact).count(), 3, "{file}");
        let uncontrollable = domain
            .values
            .iter()
            .filter(|v| v.controllability == Controllability::Uncontrollable)
            .count();
        assert_eq!(
            uncontrollable, 5,
            "SlewingTo, Science, SlewingToEarth, WarmingUp, Dumping"
        );
    }
}

/// Whether `rule` has the linear constraint `p − q = 0` (in either orientation).
fn equates(rule: &SyncRule, p: SyncParam, q: SyncParam) -> bool {
    rule.params.iter().any(|c| match c {
        ParamConstraint::Linear {
            terms,
            op: CmpOp::Eq,
            rhs: 0,
        } => {
            let mut t = terms.to_vec();
            t.sort_unstable();
            let (mut a, mut b) = (vec![(1, p), (-1, q)], vec![(-1, p), (1, q)]);
            a.sort_unstable();
            b.sort_unstable();
            t == a || t == b
        }
        _ => false,
    })
}

/// Whether `rule` has the linear constraint `p = 0`.
fn is_zero(rule: &SyncRule, p: SyncParam) -> bool {
    rule.params.iter().any(|c| {
        matches!(c, ParamConstraint::Linear { terms, op: CmpOp::Eq, rhs: 0 }
            if terms.len() == 1 && terms[0].1 == p)
    })
}

#[test]
fn rover_rules_encode_c1_to_c5_as_documented() {
    let inst = generate(RoverParams {
        pictures: 2,
        windows: 2,
        flex: 10,
    })
    .unwrap();
    let (domain, _) = load_clean(Path::new("rover.ddl"), &inst.domain_text, None).unwrap();
    let trigger = |index| SyncParam {
        token: TokenRef::Trigger,
        index,
    };
    let target = |t, index| SyncParam {
        token: TokenRef::Target(t),
        index,
    };
    let rule_of = |value: &str| -> &SyncRule {
        let sync = domain
            .synchronizations
            .iter()
            .find(|s| domain.values[s.value].name == value)
            .unwrap_or_else(|| panic!("no synchronization on {value}"));
        assert_eq!(sync.rules.len(), 1, "{value}: one rule, no alternatives");
        &domain.sync_rules[sync.rules[0]]
    };
    // (target value, mode, relation from the trigger to it) of each rule.
    let shape = |rule: &SyncRule| -> Vec<(String, TargetMode, RelationKind)> {
        rule.targets
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let rel = rule
                    .relations
                    .iter()
                    .find(|r| r.from == TokenRef::Trigger && r.to == TokenRef::Target(i as u32))
                    .unwrap_or_else(|| panic!("no relation to {}", t.label));
                (domain.values[t.value].name.clone(), t.mode, rel.kind)
            })
            .collect()
    };
    let s = |v: &str| v.to_string();
    use RelationKind::{Before, During};
    use TargetMode::{Either, Unify};

    // C1: GoingTo DURING PointingAt(0, 0).
    let c1 = rule_of("GoingTo");
    assert_eq!(shape(c1), [(s("PointingAt"), Either, During)]);
    assert!(is_zero(c1, target(0, 0)) && is_zero(c1, target(0, 1)));

    // C2: TakingPicture(f, x, y, pan, tilt) DURING At(x, y) and DURING PointingAt(pan, tilt);
    // C3: TakingPicture(f, …) BEFORE Communicating(f).
    let c23 = rule_of("TakingPicture");
    assert_eq!(
        shape(c23),
        [
            (s("At"), Either, During),
            (s("PointingAt"), Either, During),
            (s("Communicating"), Either, Before)
        ]
    );
    for (trig, tgt) in [
        (1, target(0, 0)),
        (2, target(0, 1)),
        (3, target(1, 0)),
        (4, target(1, 1)),
        (0, target(2, 0)),
    ] {
        assert!(
            equates(c23, trigger(trig), tgt),
            "parameter {trig} of TakingPicture"
        );
    }

    // C4: Communicating DURING At(any); C5: Communicating DURING an observed Visible.
    let c45 = rule_of("Communicating");
    assert_eq!(
        shape(c45),
        [(s("At"), Either, During), (s("Visible"), Unify, During)]
    );

    // DURING [0, +INF] [0, +INF] and BEFORE [0, +INF]: every bound as written.
    for rule in [c1, c23, c45] {
        for r in &rule.relations {
            let want = if r.kind == Before { 1 } else { 2 };
            assert_eq!(
                r.bounds,
                vec![Interval::new(Bound::ZERO, Bound::PosInf); want]
            );
        }
    }
    assert_eq!(domain.synchronizations.len(), 3);
}
