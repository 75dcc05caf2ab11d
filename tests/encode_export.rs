//! The plan encoding on a real planner plan: the exported `.xta`, `.xml` and `.q` load back
//! into `tga`, and the model has the documented automata.

mod support;

use keen::encode::{export, EncodeOptions, ExportFormat, GameNet, Semantics};
use support::{rover_default_plan, RoverPlan};

#[test]
fn rover_plan_exports_and_loads_back() {
    let RoverPlan { plan, domain, .. } = rover_default_plan("p1-w1-f10");
    let dir = std::env::temp_dir().join(format!("keen-encode-export-{}", std::process::id()));
    let xta = export(&plan, &domain, ExportFormat::Xta, Semantics::Standard, &dir).unwrap();
    let text = std::fs::read_to_string(dir.join("model.xta")).unwrap();
    assert_eq!(text.len(), xta.size.bytes);
    let sys = tga::xta::parse(&text, "model.xta").unwrap();
    tga::model::Network::compile(&sys).unwrap();
    let q = std::fs::read_to_string(dir.join("model.q")).unwrap();
    assert_eq!(tga::query::parse(&q, "model.q").unwrap().len(), 1);
    let xml = export(&plan, &domain, ExportFormat::Xml, Semantics::Standard, &dir).unwrap();
    let back = tga::xml::parse(
        &std::fs::read_to_string(dir.join("model.xml")).unwrap(),
        "model.xml",
    )
    .unwrap();
    assert!(xml.size.bytes > 0);
    drop(back);
    // One Plan and one StateVar automaton per timeline, and the Observer.
    for tl in &plan.timelines {
        let lane = format!("{}_{}", tl.component, tl.name);
        assert!(text.contains(&format!("process L_{lane}()")), "{lane}");
        assert!(text.contains(&format!("process SV_{lane}()")), "{lane}");
    }
    assert!(text.contains("process Observer()"));
    // Sound towards nature: no invariants at all (deadlines are committed locations).
    for line in text.lines().filter(|l| l.starts_with("state ")) {
        assert!(!line.contains('{'), "an invariant: {line}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn model_size_is_flexibility_independent() {
    // The paper: "the temporal flexibility does not affect the dimension of the generated models".
    let sizes: Vec<_> = ["p1-w2-f0", "p1-w2-f10"]
        .iter()
        .map(|n| {
            let RoverPlan { plan, domain, .. } = rover_default_plan(n);
            let m = GameNet::from_plan(&plan, &domain, Semantics::InstantaneousReaction)
                .unwrap()
                .to_model()
                .unwrap();
            (m.size.locations, m.size.clocks)
        })
        .collect();
    assert_eq!(sizes[0], sizes[1]);
}

#[test]
fn reductions_shrink_the_rover_model() {
    let RoverPlan { plan, domain, .. } = rover_default_plan("p1-w1-f10");
    let g = GameNet::from_plan(&plan, &domain, Semantics::Standard).unwrap();
    let plain = g.to_model_with(&EncodeOptions::plain()).unwrap();
    let reduced = g.to_model().unwrap();
    // The plain encoding: an own clock for every activation read by a watch; the reduced one
    // only `t` and the five lane clocks.
    assert!(
        plain.size.clocks > reduced.size.clocks,
        "{:?} {:?}",
        plain.size,
        reduced.size
    );
    assert_eq!(reduced.size.clocks, 6);
    let watches = |m: &keen::encode::Model| m.xta.matches("OK -u-> Error { guard ex_").count();
    assert!(watches(&reduced) < watches(&plain));
    for m in [&plain, &reduced] {
        let sys = tga::xta::parse(&m.xta, "model.xta").unwrap();
        tga::model::Network::compile(&sys).unwrap();
    }
}

/// `keen export --semantics`: each semantics writes its own game (the standard one observes
/// nature's ends a tick late; instantaneous reaction needs no such delay), and each loads back.
#[test]
fn each_semantics_exports_its_own_game() {
    let RoverPlan { plan, domain, .. } = rover_default_plan("p1-w1-f10");
    let texts: Vec<String> = [Semantics::Standard, Semantics::InstantaneousReaction]
        .into_iter()
        .map(|s| {
            let dir = std::env::temp_dir().join(format!(
                "keen-encode-export-{}-{}",
                s.name(),
                std::process::id()
            ));
            export(&plan, &domain, ExportFormat::Xta, s, &dir).unwrap();
            let text = std::fs::read_to_string(dir.join("model.xta")).unwrap();
            let sys = tga::xta::parse(&text, "model.xta").unwrap();
            tga::model::Network::compile(&sys).unwrap();
            std::fs::remove_dir_all(&dir).ok();
            text
        })
        .collect();
    assert_ne!(texts[0], texts[1]);
}
