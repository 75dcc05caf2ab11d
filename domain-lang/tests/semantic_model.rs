//! What lowering produces: constraint normal forms, implied equalities, alternatives,
//! relations as time-point constraints, controllability, problem roles and windows.

use domain_lang::lower::{analyze, load};
use domain_lang::model::*;
use domain_lang::relation::Point;
use domain_lang::time::{Bound, Interval, MAX_FINITE};

const DOMAIN: &str = "DOMAIN M {
    TEMPORAL_MODULE tm = [0, 200], 200;
    PAR_TYPE NumericParameterType n = [-100, 100];
    PAR_TYPE EnumerationParameterType loc = { a, b, c };
    COMP_TYPE SingletonStateVariable T (Idle(), Go(loc), At(loc), Lin(n), Wait(), _Slow(), Fast()) {
        VALUE Idle() [1, +INF] MEETS { Go(?l); Lin(?k); Wait(); _Slow(); Fast(); }
        VALUE Go(?l) [2, 8] MEETS { At(?l); }
        VALUE At(?l) [1, +INF] MEETS { Go(?m); Idle(); ?m != ?l; }
        VALUE Lin(?x) [1, 3] MEETS { Lin(?y); Idle(); ?x = 2 * ?y + 3; }
        VALUE <u> Wait() [1, 4] MEETS { Idle(); }
        VALUE _Slow() [5, 9] MEETS { Idle(); }
        VALUE <c> Fast() [1, 1] MEETS { Idle(); }
    }
    COMP_TYPE SingletonStateVariable W (Vis(), Hid()) {
        VALUE Vis() [1, +INF] MEETS { Hid(); }
        VALUE Hid() [1, +INF] MEETS { Vis(); }
    }
    COMP_TYPE RenewableResource Power (10)
    COMPONENT R { FLEXIBLE r(functional) } : T;
    COMPONENT Win { FLEXIBLE w(uncontrollable) } : W;
    COMPONENT P { FLEXIBLE p(primitive) } : Power;
    SYNCHRONIZE R.r {
        VALUE Go(?l) {
            cd0 <?> Win.w.Vis();
            cd1 <!> R.r.At(?l);
            DURING [1, 2] [3, 4] cd0;
            cd1 AFTER cd0;
        }
        VALUE Go(?l) {
            cd0 P.p.REQUIREMENT(?q = 4);
            EQUALS cd0;
        }
    }
    SYNCHRONIZE R.r {
        VALUE Go(?l) {
            cd0 R.r.Lin(?z);
            ?z <= -5;
            CONTAINS-END [0, 10] [-INF, +INF] cd0;
        }
    }
}";

fn domain() -> Domain {
    let a = analyze(DOMAIN, None);
    let errors: Vec<_> = a
        .diagnostics
        .domain
        .iter()
        .filter(|d| d.is_error())
        .collect();
    assert!(errors.is_empty(), "{errors:#?}");
    a.domain.unwrap()
}

fn value<'d>(d: &'d Domain, name: &str) -> (ValueId, &'d Value) {
    d.values
        .iter_enumerated()
        .find(|(_, v)| v.name == name)
        .unwrap_or_else(|| panic!("{name}"))
}

#[test]
fn linear_constraints_are_normalized() {
    let d = domain();
    let (lin, v) = value(&d, "Lin");
    let t = v.transitions.iter().find(|t| t.to == lin).unwrap();
    // ?x = 2*?y + 3  ⇒  x − 2·y = 3 with x the predecessor's, y the successor's parameter.
    assert_eq!(
        t.constraints,
        vec![ParamConstraint::Linear {
            terms: vec![(1, TransitionParam::From(0)), (-2, TransitionParam::To(0))].into(),
            op: CmpOp::Eq,
            rhs: 3,
        }]
    );
    // The constraint mentions ?y, which the Idle successor does not have.
    let idle = v
        .transitions
        .iter()
        .find(|t| d.values[t.to].name == "Idle")
        .unwrap();
    assert!(idle.constraints.is_empty());
}

#[test]
fn shared_variables_imply_equalities_and_enum_constraints_stay_symbolic() {
    let d = domain();
    let (_, go) = value(&d, "Go");
    assert_eq!(
        go.transitions[0].constraints,
        vec![ParamConstraint::Enum {
            lhs: TransitionParam::From(0),
            equal: true,
            rhs: EnumOperand::Var(TransitionParam::To(0)),
        }]
    );
    let (_, at) = value(&d, "At");
    let to_go = &at.transitions[0];
    assert_eq!(
        to_go.constraints,
        vec![ParamConstraint::Enum {
            lhs: TransitionParam::To(0),
            equal: false,
            rhs: EnumOperand::Var(TransitionParam::From(0)),
        }]
    );
    assert!(at.transitions[1].constraints.is_empty(), "Idle has no ?m");
}

#[test]
fn controllability_flags_and_underscore() {
    let d = domain();
    let c = |n: &str| value(&d, n).1.controllability;
    assert_eq!(c("Wait"), Controllability::Uncontrollable);
    assert_eq!(c("_Slow"), Controllability::Uncontrollable);
    assert_eq!(c("Fast"), Controllability::Controllable);
    assert_eq!(c("Idle"), Controllability::Controllable);
    assert_eq!(
        value(&d, "Idle").1.duration,
        Interval::new(Bound::Finite(1), Bound::PosInf)
    );
}

#[test]
fn alternatives_are_merged_per_trigger() {
    let d = domain();
    let r = d
        .timelines
        .iter_enumerated()
        .find(|(_, t)| t.name == "r")
        .unwrap()
        .0;
    let (go, _) = value(&d, "Go");
    let sync = d.synchronization(r, go).expect("Go has rules");
    assert_eq!(d.synchronizations.len(), 1);
    assert_eq!(
        d.synchronizations[sync].rules.len(),
        3,
        "two blocks in one SYNCHRONIZE, one in another"
    );
    let rule = &d.sync_rules[d.synchronizations[sync].rules[0]];
    assert_eq!(rule.targets[0].mode, TargetMode::Unify);
    assert_eq!(rule.targets[1].mode, TargetMode::New);
    assert!(d.timelines[rule.targets[0].timeline].external);
    // ?l in trigger and cd1: one equality.
    assert_eq!(
        rule.params,
        vec![ParamConstraint::Enum {
            lhs: SyncParam {
                token: TokenRef::Trigger,
                index: 0
            },
            equal: true,
            rhs: EnumOperand::Var(SyncParam {
                token: TokenRef::Target(1),
                index: 0
            }),
        }]
    );
}

#[test]
fn relations_become_time_point_constraints() {
    let d = domain();
    let rule = &d.sync_rules[SyncRuleId(0)];
    let ep = |token, point| Endpoint { token, point };
    let (trig, cd0, cd1) = (TokenRef::Trigger, TokenRef::Target(0), TokenRef::Target(1));
    assert_eq!(
        rule.temporal,
        vec![
            // DURING [1,2] [3,4] cd0 (trigger during cd0): trigger.s − cd0.s ∈ [1,2], cd0.e − trigger.e ∈ [3,4].
            TemporalConstraint {
                from: ep(cd0, Point::Start),
                to: ep(trig, Point::Start),
                bounds: Interval::finite(1, 2)
            },
            TemporalConstraint {
                from: ep(trig, Point::End),
                to: ep(cd0, Point::End),
                bounds: Interval::finite(3, 4)
            },
            // cd1 AFTER cd0 (default [0, +INF]): cd1.s − cd0.e ≥ 0.
            TemporalConstraint {
                from: ep(cd0, Point::End),
                to: ep(cd1, Point::Start),
                bounds: Interval::NON_NEGATIVE
            },
        ]
    );
    assert_eq!(
        rule.relations[0].from,
        TokenRef::Trigger,
        "no left label: the trigger"
    );
    let third = &d.sync_rules[SyncRuleId(2)];
    assert_eq!(
        third.temporal[1].bounds,
        Interval::new(Bound::NegInf, Bound::PosInf)
    );
    assert_eq!(
        third.params,
        vec![ParamConstraint::Linear {
            terms: vec![(
                1,
                SyncParam {
                    token: cd0,
                    index: 0
                }
            )]
            .into(),
            op: CmpOp::Le,
            rhs: -5
        }]
    );
}

#[test]
fn resources_are_modelled() {
    let d = domain();
    let power = d
        .component_types
        .iter()
        .find(|t| t.name == "Power")
        .unwrap();
    assert_eq!(
        power.kind,
        ComponentKind::RenewableResource { capacity: 10 }
    );
    let req = &d.values[power.values[0]];
    assert_eq!(req.name, "REQUIREMENT");
    assert_eq!(
        d.param_types[req.params[0]].kind,
        ParamTypeKind::Numeric {
            range: Interval::finite(0, 10)
        }
    );
    let rule = &d.sync_rules[SyncRuleId(1)];
    assert_eq!(
        rule.params,
        vec![ParamConstraint::Linear {
            terms: vec![(
                1,
                SyncParam {
                    token: TokenRef::Target(0),
                    index: 0
                }
            )]
            .into(),
            op: CmpOp::Eq,
            rhs: 4
        }]
    );
    assert!(d.uses_resources());
}

#[test]
fn problem_roles_windows_and_bindings() {
    let problem = "PROBLEM Q (DOMAIN M) {
        f0 <fact> R.r.At(?here = a) AT [0, 0] [1, +INF] [1, +INF];
        o0 <fact> Win.w.Vis() AT [0, 0] [50, 60] [50, 60];
        g0 <goal, !> R.r.At(?there);
        g1 <goal> R.r.Lin(?k) AT [10, 20] [0, +INF] [0, +INF];
        ?there = c;
        ?k != 7;
        g0 BEFORE [5, +INF] g1;
    }";
    let (d, p) = load(DOMAIN, Some(problem)).unwrap_or_else(|e| panic!("{e}"));
    let p = p.unwrap();
    let kinds: Vec<TokenKind> = p.tokens.iter().map(|t| t.kind).collect();
    assert_eq!(
        kinds,
        [
            TokenKind::Fact,
            TokenKind::Observation,
            TokenKind::Goal,
            TokenKind::Goal
        ]
    );
    let g0 = &p.tokens[ProblemTokenId(2)];
    assert_eq!(g0.mode, TargetMode::New);
    assert_eq!(
        g0.window.start,
        Interval::finite(0, 200),
        "no AT: the whole horizon"
    );
    assert_eq!(g0.window.duration, Interval::NON_NEGATIVE);
    let sym = |n: &str| {
        d.symbols
            .iter_enumerated()
            .find(|(_, s)| s.name == n)
            .unwrap()
            .0
    };
    let var = |n: &str| p.vars.iter().find(|v| v.name == n).unwrap();
    assert_eq!(var("here").binding, Some(ParamValue::Symbol(sym("a"))));
    assert_eq!(var("there").binding, Some(ParamValue::Symbol(sym("c"))));
    assert_eq!(var("k").binding, None);
    assert_eq!(
        p.constraints.len(),
        1,
        "?k != 7 is a constraint, not a binding"
    );
    assert_eq!(p.temporal.len(), 1);
    assert_eq!(
        p.temporal[0].bounds,
        Interval::new(Bound::Finite(5), Bound::PosInf)
    );
    assert_eq!((p.origin, p.horizon), (0, 200));
    assert!(p.invariant_violations(&d).is_empty());
}

#[test]
fn numbers_beyond_max_finite_are_rejected() {
    let big = DOMAIN.replace("[2, 8]", &format!("[2, {}]", MAX_FINITE + 1));
    let e = load(&big, None).unwrap_err();
    assert_eq!(e.domain[0].code, "E0202");
    let ok = DOMAIN.replace("[2, 8]", &format!("[2, {MAX_FINITE}]"));
    assert!(load(&ok, None).is_ok());
}

#[test]
fn every_error_of_a_file_is_reported_in_one_run() {
    let bad = DOMAIN
        .replace("MEETS { At(?l); }", "MEETS { Att(?l); }")
        .replace(": W;", ": WW;")
        .replace("[1, 3]", "[3, 1]");
    let e = load(&bad, None).unwrap_err();
    let codes: Vec<&str> = e
        .domain
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.code)
        .collect();
    assert!(
        codes.contains(&"E0209") && codes.contains(&"E0213") && codes.contains(&"E0203"),
        "{codes:?}"
    );
}

#[test]
fn model_serializes_with_explicit_infinities() {
    let d = domain();
    let j = serde_json::to_value(&d).unwrap();
    assert_eq!(j["name"], "M");
    let idle = j["values"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["name"] == "Idle")
        .unwrap();
    assert_eq!(idle["duration"]["ub"], "+INF");
    assert_eq!(idle["controllability"], "Controllable");
    assert!(d.invariant_violations().is_empty());
}

#[test]
fn separate_signed_bindings_are_bindings_like_inline_ones() {
    let problem = "PROBLEM Q (DOMAIN M) {
        f0 <fact> R.r.At(?here = a) AT [0, 0] [1, +INF] [1, +INF];
        g0 <goal> R.r.Lin(?k);
        g1 <goal> R.r.Lin(?m);
        g2 <goal> R.r.Lin(?i = -4);
        ?k = -5;
        ?m = +3;
    }";
    let (_, p) = load(DOMAIN, Some(problem)).unwrap_or_else(|e| panic!("{e}"));
    let p = p.unwrap();
    let var = |n: &str| p.vars.iter().find(|v| v.name == n).unwrap();
    assert_eq!(var("k").binding, Some(ParamValue::Number(-5)));
    assert_eq!(var("m").binding, Some(ParamValue::Number(3)));
    assert_eq!(var("i").binding, Some(ParamValue::Number(-4)));
    assert!(p.constraints.is_empty(), "{:?}", p.constraints);
}
