//! The bundled resource problems (`problems/resources/`, issue 15) through `keen plan`: the
//! free problem needs a precedence on the power bus and a production that the planner adds
//! (no rule asks for it: the battery's level does), made by an uncontrollable charge whose end
//! is the production's; both DC routes agree and every simulated run keeps the bounds. The
//! two infeasible variants are proved so.

mod support;

use support::keen_text;

const DOMAIN: &str = "problems/resources/arms.ddl";

fn plan(problem: &str, extra: &[&str]) -> (i32, String, String) {
    let problem = format!("problems/resources/{problem}");
    let mut args = vec!["plan", "--domain", DOMAIN, "--problem", &problem];
    args.extend_from_slice(extra);
    keen_text(&args)
}

#[test]
fn the_free_problem_orders_the_power_and_adds_a_charge() {
    for semantics in ["standard", "instantaneous"] {
        let (code, out, err) = plan("arms.pdl", &["--semantics", semantics]);
        assert_eq!(code, 0, "{semantics}\n{out}\n{err}");
        for line in [
            "verify     ok",
            "with its resources (resource-safe in every schedule)",
            "agrees with the native check",
            "0 violation(s)",
        ] {
            assert!(out.contains(line), "{semantics}: `{line}` missing\n{out}");
        }
        // One production on the battery, of 5, made by one charge.
        assert_eq!(out.matches("PRODUCTION(5)").count(), 1, "{out}");
        assert_eq!(out.matches(" _Charge ").count(), 1, "{out}");
        assert_eq!(out.matches("REQUIREMENT(6)").count(), 2, "{out}");
    }
}

#[test]
fn the_plan_json_names_the_resources_and_their_precedences() {
    let (code, out, err) = plan("arms.pdl", &["--only", "verify", "--format", "json"]);
    assert_eq!(code, 0, "{out}\n{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON document");
    let plan = &v["plan"]["plan"];
    let timelines = plan["timelines"].as_array().expect("timelines");
    let resource = |name: &str| {
        timelines
            .iter()
            .find(|t| t["component"] == name)
            .map(|t| t["resource"].clone())
    };
    assert_eq!(
        resource("Power"),
        Some(serde_json::json!({"kind": "renewable", "capacity": 10}))
    );
    assert_eq!(
        resource("Battery"),
        Some(serde_json::json!({"kind": "consumable", "min": 0, "max": 10, "initial": 5}))
    );
    let reasons: Vec<&str> = plan["relations"]
        .as_array()
        .expect("relations")
        .iter()
        .filter_map(|r| r["reason"].as_str())
        .collect();
    assert!(reasons.contains(&"resource Power.bus"), "{reasons:?}");
    assert!(reasons.contains(&"resource Battery.level"), "{reasons:?}");
}

#[test]
fn the_infeasible_variants_have_no_plan() {
    for problem in ["arms-overlap.pdl", "arms-dark.pdl"] {
        let (code, out, err) = plan(problem, &[]);
        assert_eq!(code, 1, "{problem}\n{out}\n{err}");
        assert!(out.contains("search space exhausted"), "{problem}\n{out}");
    }
}
