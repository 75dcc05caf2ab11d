//! Resources as PLATINUm's grammar and compiler read them: the three type forms, their
//! implicit activities, amounts constrained in rules and problems, resource facts and goals,
//! and the diagnostics for misuse (each located, with the help that names the fix).

mod syntax_support;

use domain_lang::diagnostic::{Diagnostic, Severity};
use domain_lang::lower::{analyze, load};
use domain_lang::model::*;
use domain_lang::time::Interval;
use syntax_support::corpus_dir;

/// A rover whose `Work` needs power and battery; `RULE` is replaced by a rule's extra body.
const DOMAIN: &str = "DOMAIN R {
    TEMPORAL_MODULE tm = [0, 100], 100;
    PAR_TYPE NumericParameterType n = [0, 50];
    COMP_TYPE RenewableResource PowerT (10)
    COMP_TYPE ConsumableResource BatteryT (5, 35)
    COMP_TYPE ConsumableResource TankT (0, 30, 12)
    COMP_TYPE SingletonStateVariable RoverT (Idle(), Work(), Charge(n)) {
        VALUE Idle() [1, +INF] MEETS { Work(); Charge(?k); }
        VALUE Work() [2, 5] MEETS { Idle(); }
        VALUE Charge(?k) [1, 5] MEETS { Idle(); }
    }
    COMPONENT Power { FLEXIBLE p(primitive) } : PowerT;
    COMPONENT Battery { ESTA_LIGHT_MAX_CONSUMPTION level(TAG) } : BatteryT;
    COMPONENT Tank { FLEXIBLE fuel(primitive) } : TankT;
    COMPONENT Rover { FLEXIBLE r(functional) } : RoverT;
    SYNCHRONIZE Rover.r {
        VALUE Work() {
            cd0 Power.p.REQUIREMENT(?w = 4);
            cd1 Battery.level.CONSUMPTION(?e);
            EQUALS cd0;
            DURING [0, +INF] [0, +INF] cd1;
            ?e = 3;
            RULE
        }
    }
    SYNCHRONIZE Battery.level {
        VALUE PRODUCTION(?q) {
            cd0 Rover.r.Charge(?k);
            EQUALS cd0;
            ?q = ?k;
        }
    }
}";

fn domain(rule: &str) -> String {
    DOMAIN.replace("RULE", rule).replace("TAG", "primitive")
}

/// The diagnostics of `ddl` (and `pdl`) with the given code, with the text each points at.
fn with_code<'a>(ddl: &'a str, pdl: Option<&'a str>, code: &str) -> Vec<(Diagnostic, String)> {
    let a = analyze(ddl, pdl);
    let mut out: Vec<(Diagnostic, String)> = a
        .diagnostics
        .domain
        .iter()
        .map(|d| (d.clone(), d.primary.span.text(ddl).to_string()))
        .collect();
    if let Some(p) = pdl {
        out.extend(
            a.diagnostics
                .problem
                .iter()
                .map(|d| (d.clone(), d.primary.span.text(p).to_string())),
        );
    }
    let all: Vec<String> = out.iter().map(|(d, _)| format!("{d:?}")).collect();
    let found: Vec<_> = out.into_iter().filter(|(d, _)| d.code == code).collect();
    assert!(!found.is_empty(), "no {code} in {all:#?}");
    found
}

/// The one error of `ddl`: its code, the text it points at, and its help.
fn only_error(ddl: &str, pdl: Option<&str>) -> (String, String, String) {
    let a = analyze(ddl, pdl);
    let errors: Vec<&Diagnostic> = a
        .diagnostics
        .domain
        .iter()
        .chain(&a.diagnostics.problem)
        .filter(|d| d.is_error())
        .collect();
    assert_eq!(errors.len(), 1, "{errors:#?}");
    let d = errors[0];
    let text = if a.diagnostics.problem.iter().any(|x| x.is_error()) {
        pdl.unwrap()
    } else {
        ddl
    };
    (
        d.code.to_string(),
        d.primary.span.text(text).to_string(),
        d.help.clone().unwrap_or_default(),
    )
}

#[test]
fn the_three_type_forms_lower_with_platinum_levels() {
    let (d, _) = load(&domain(""), None).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d.invariant_violations(), Vec::<String>::new());
    let ty = |n: &str| d.component_types.iter().find(|t| t.name == n).unwrap();
    assert_eq!(ty("PowerT").kind.resource_levels(), Some((0, 10, 10)));
    assert_eq!(ty("BatteryT").kind.resource_levels(), Some((5, 35, 35)));
    assert_eq!(ty("TankT").kind.resource_levels(), Some((0, 30, 12)));
    assert_eq!(ty("RoverT").kind.resource_levels(), None);
    for (t, names, amount) in [
        ("PowerT", &["REQUIREMENT"][..], 10),
        ("BatteryT", &["PRODUCTION", "CONSUMPTION"][..], 30),
        ("TankT", &["PRODUCTION", "CONSUMPTION"][..], 30),
    ] {
        let values: Vec<&Value> = ty(t).values.iter().map(|&v| &d.values[v]).collect();
        assert_eq!(
            values.iter().map(|v| v.name.as_str()).collect::<Vec<_>>(),
            names
        );
        for v in values {
            assert_eq!(v.controllability, Controllability::Controllable);
            assert_eq!(v.duration.to_string(), "[1, +INF]");
            assert_eq!(v.params.len(), 1);
            assert_eq!(
                d.param_types[v.params[0]].kind,
                ParamTypeKind::Numeric {
                    range: Interval::finite(0, amount)
                },
                "{t}.{}",
                v.name
            );
        }
    }
    // A resource activity triggers a rule as any value does.
    let production = d.value_by_name(d.component_type_by_name("BatteryT").unwrap(), "PRODUCTION");
    assert!(d
        .synchronizations
        .iter()
        .any(|s| Some(s.value) == production));
}

#[test]
fn satisfiable_amount_constraints_are_accepted() {
    for c in [
        "?w <= 12;",
        "?w >= 10;",
        "?w != 5;",
        "?e < 31;",
        "2 * ?e <= 60;",
    ] {
        let a = analyze(&domain(c), None);
        assert!(!a.diagnostics.has_errors(), "{c}: {:#?}", a.diagnostics);
    }
}

#[test]
fn an_amount_fixed_above_the_capacity_is_e0217_naming_the_capacity() {
    let (code, at, help) = only_error(&domain("?w = 12;"), None);
    assert_eq!((code.as_str(), at.as_str()), ("E0217", "?w = 12"));
    assert!(help.contains("capacity 10"), "{help}");
    // The inline form, as the GECKO domains write amounts.
    let ddl = domain("").replace("REQUIREMENT(?w = 4)", "REQUIREMENT(?w = 11)");
    let (code, at, _) = only_error(&ddl, None);
    assert_eq!((code.as_str(), at.as_str()), ("E0217", "11"));
}

#[test]
fn an_amount_above_max_minus_min_of_a_consumable_is_e0217() {
    let ddl = domain("").replace("?e = 3;", "?e = 31;");
    let (code, at, help) = only_error(&ddl, None);
    assert_eq!((code.as_str(), at.as_str()), ("E0217", "?e = 31"));
    assert!(help.contains("0 to 30 units"), "{help}");
}

#[test]
fn a_negative_amount_is_e0217() {
    let found = with_code(&domain("?w = -1;"), None, "E0217");
    assert!(
        found[0].0.message.starts_with("negative amount -1"),
        "{found:?}"
    );
}

#[test]
fn a_range_no_amount_satisfies_is_e0233() {
    for (c, at) in [
        ("?w >= 11;", "?w >= 11"),
        ("?w < 0;", "?w < 0"),
        ("2 * ?w > 20;", "2 * ?w > 20"),
    ] {
        let (code, got, help) = only_error(&domain(c), None);
        assert_eq!((code.as_str(), got.as_str()), ("E0233", at), "{c}");
        assert!(help.contains("capacity 10"), "{help}");
    }
    // Any numeric parameter: `Charge(?k)` takes `n` = [0, 50].
    let ddl = domain("").replace("?q = ?k;", "?q = ?k; ?k > 50;");
    let (code, _, _) = only_error(&ddl, None);
    assert_eq!(code, "E0233");
}

#[test]
fn a_requirement_on_a_consumable_suggests_consumption() {
    let ddl = domain("cd2 Battery.level.REQUIREMENT(?x); DURING [0, +INF] [0, +INF] cd2;");
    let (code, at, help) = only_error(&ddl, None);
    assert_eq!((code.as_str(), at.as_str()), ("E0209", "REQUIREMENT"));
    assert_eq!(help, "did you mean `CONSUMPTION`?");
}

#[test]
fn a_consumption_or_production_on_a_renewable_suggests_requirement() {
    for v in ["CONSUMPTION", "PRODUCTION"] {
        let ddl = domain(&format!(
            "cd2 Power.p.{v}(?x); DURING [0, +INF] [0, +INF] cd2;"
        ));
        let (code, at, help) = only_error(&ddl, None);
        assert_eq!((code.as_str(), at.as_str()), ("E0209", v));
        assert_eq!(help, "did you mean `REQUIREMENT`?");
    }
}

#[test]
fn a_resource_activity_takes_exactly_its_amount() {
    for args in ["", "?x, ?y"] {
        let ddl = domain(&format!(
            "cd2 Tank.fuel.PRODUCTION({args}); DURING [0, +INF] [0, +INF] cd2;"
        ));
        let (code, _, help) = only_error(&ddl, None);
        assert_eq!(code, "E0210", "{args}");
        assert!(help.contains("`PRODUCTION(?amount)`"), "{help}");
    }
}

#[test]
fn a_negative_capacity_is_one_error() {
    let ddl = domain("").replace("PowerT (10)", "PowerT (-3)");
    let a = analyze(&ddl, None);
    let errors: Vec<&str> = a
        .diagnostics
        .domain
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.code)
        .collect();
    // Not again as an unknown type where `Power` uses it, nor where the rule names `Power`.
    assert_eq!(errors, ["E0224"], "{:#?}", a.diagnostics);
}

#[test]
fn timeline_tags_on_a_resource_are_ignored_with_w0210() {
    for tag in ["uncontrollable", "external", "trex_external", "functional"] {
        let ddl = DOMAIN.replace("RULE", "").replace("TAG", tag);
        let found = with_code(&ddl, None, "W0210");
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].0.severity, Severity::Warning);
        assert_eq!(found[0].1, tag);
        let (d, _) = load(&ddl, None).unwrap_or_else(|e| panic!("{e}"));
        let level = d.timelines.iter().find(|t| t.name == "level").unwrap();
        assert!(
            !level.external && level.delegated.is_none() && !level.functional,
            "{tag}"
        );
        assert!(level.external_tag.is_none());
    }
    let a = analyze(
        &DOMAIN.replace("RULE", "").replace("TAG", "trex_internal"),
        None,
    );
    assert!(a.diagnostics.domain.is_empty(), "{:#?}", a.diagnostics);
}

#[test]
fn a_valid_resource_domain_has_no_diagnostic() {
    let a = analyze(&domain(""), None);
    assert!(a.diagnostics.domain.is_empty(), "{:#?}", a.diagnostics);
}

const PROBLEM: &str = "PROBLEM P (DOMAIN R) {
    f0 <fact> Rover.r.Idle() AT [0, 0] [1, +INF] [1, +INF];
    f1 <fact> Power.p.REQUIREMENT(?held) AT [0, 0] [10, 10] [10, 10];
    g0 <goal> Battery.level.PRODUCTION(?charge) AT [0, 50] [1, 100] [1, +INF];
    g1 <goal> Tank.fuel.CONSUMPTION(?burn = 7);
    ?held = 4;
    ?charge = 30;
}";

/// PLATINUm's problem setup takes a fact or goal on any component
/// (`PlanDataBaseComponent.doSetupProblem`); keen lowers one on a resource as an activity of
/// its timeline, amount bound as written.
#[test]
fn resource_facts_and_goals_lower_as_activities() {
    let (d, p) = load(&domain(""), Some(PROBLEM)).unwrap_or_else(|e| panic!("{e}"));
    let p = p.unwrap();
    let on = |tl: &str| {
        p.tokens
            .iter()
            .find(|t| d.timelines[t.timeline].name == tl)
            .unwrap_or_else(|| panic!("{tl}"))
    };
    let f1 = on("p");
    assert_eq!(f1.kind, TokenKind::Fact);
    assert_eq!(d.values[f1.value].name, "REQUIREMENT");
    let g0 = on("level");
    assert_eq!(g0.kind, TokenKind::Goal);
    assert_eq!(d.values[g0.value].name, "PRODUCTION");
    assert_eq!(d.values[on("fuel").value].name, "CONSUMPTION");
    let bound = |name: &str| {
        p.vars
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{name}"))
            .binding
    };
    assert_eq!(bound("held"), Some(ParamValue::Number(4)));
    assert_eq!(bound("charge"), Some(ParamValue::Number(30)));
    assert_eq!(bound("burn"), Some(ParamValue::Number(7)));
    assert_eq!(p.tokens_of(TokenKind::Observation).count(), 0);
}

#[test]
fn a_problem_amount_outside_the_resource_is_located_in_the_problem() {
    let pdl = PROBLEM.replace("?charge = 30;", "?charge = 31;");
    let (code, at, help) = only_error(&domain(""), Some(&pdl));
    assert_eq!((code.as_str(), at.as_str()), ("E0217", "31"));
    assert!(help.contains("0 to 30 units"), "{help}");
    let pdl = PROBLEM.replace("?charge = 30;", "?charge > 30;");
    let (code, at, _) = only_error(&domain(""), Some(&pdl));
    assert_eq!((code.as_str(), at.as_str()), ("E0233", "?charge > 30"));
}

/// The corpus's resource example: both resources lower with PLATINUm's levels, the
/// `PRODUCTION` trigger holds its rule, and nothing is reported about resources.
#[test]
fn ddl3_test_loads_with_its_resources() {
    let Some(dir) = corpus_dir() else { return };
    let read = |n: &str| std::fs::read_to_string(dir.join(n)).unwrap();
    let (ddl, pdl) = (read("ddl3__test.ddl"), read("ddl3__test.pdl"));
    let a = analyze(&ddl, Some(&pdl));
    let codes: Vec<&str> = a
        .diagnostics
        .domain
        .iter()
        .chain(&a.diagnostics.problem)
        .map(|d| d.code)
        .collect();
    // The one warning: `cd1 Battery.level.CONSUMPTION(?cons)` is related to no token.
    assert_eq!(codes, ["W0407"], "{:#?}", a.diagnostics);
    let d = a.domain.unwrap();
    let levels = |tl: &str| {
        let t = d
            .timelines
            .ids()
            .find(|&t| d.timelines[t].name == tl)
            .unwrap();
        assert!(!d.timelines[t].external, "{tl}");
        d.component_types[d.timeline_type(t)].kind.resource_levels()
    };
    assert_eq!(levels("profile"), Some((0, 10, 10)));
    assert_eq!(levels("level"), Some((5, 35, 35)));
    let battery = d.component_type_by_name("BatteryType").unwrap();
    let production = d.value_by_name(battery, "PRODUCTION").unwrap();
    assert!(d.synchronizations.iter().any(|s| s.value == production));
}
