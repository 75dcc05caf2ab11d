//! Controllability from the field's component tags, value prefixes and markers (issue 14): what
//! each tag makes of a timeline and its values, and the reason recorded for each
//! ([`ControllabilitySource`], `Timeline::external_tag`, `Timeline::delegated`).

use domain_lang::diagnostic::{Diagnostic, Severity};
use domain_lang::lower::analyze;
use domain_lang::model::*;

/// A domain whose one component `C` has timeline `t` tagged `tags`; its type `T` has an
/// unbounded state `Idle`, a bounded activity `Busy`, a `_`-prefixed `_Slew` and a
/// `<c>`-marked bounded `Fixed`.
fn domain(tags: &str) -> String {
    format!(
        "DOMAIN D {{ TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable T (Idle(), Busy(), _Slew(), Fixed()) {{
    VALUE Idle() [1, +INF] MEETS {{ Busy(); _Slew(); Fixed(); }}
    VALUE Busy() [5, 10] MEETS {{ Idle(); }}
    VALUE _Slew() [2, 3] MEETS {{ Idle(); }}
    VALUE <c> Fixed() [4, 6] MEETS {{ Idle(); }} }}
  COMPONENT C {{FLEXIBLE t({tags})}} : T; }}
"
    )
}

fn lowered(text: &str) -> (Domain, Vec<Diagnostic>) {
    let a = analyze(text, None);
    let ds = a.diagnostics.domain;
    let errors: Vec<_> = ds
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .collect();
    assert!(errors.is_empty(), "{errors:#?}");
    (a.domain.expect("a domain without errors"), ds)
}

fn value<'d>(d: &'d Domain, name: &str) -> &'d Value {
    d.values.iter().find(|v| v.name == name).unwrap()
}

fn codes(ds: &[Diagnostic]) -> Vec<&'static str> {
    ds.iter().map(|d| d.code).collect()
}

/// `(controllability, source)` of each of `Idle`, `Busy`, `_Slew`, `Fixed`.
fn table(d: &Domain) -> Vec<(Controllability, ControllabilitySource)> {
    ["Idle", "Busy", "_Slew", "Fixed"]
        .iter()
        .map(|n| {
            let v = value(d, n);
            (v.controllability, v.controllability_source.clone())
        })
        .collect()
}

fn marker(d: &Domain) -> ControllabilitySource {
    value(d, "Fixed").controllability_source.clone()
}

#[test]
fn planned_tags_leave_prefix_and_markers_alone() {
    use Controllability::*;
    for tags in [
        "primitive",
        "functional",
        "trex_internal",
        "dispatch_asap",
        "trex_internal, dispatch_asap",
        "trex_internal_dispatch_asap",
    ] {
        let (d, ds) = lowered(&domain(tags));
        assert!(ds.is_empty(), "{tags}: {ds:#?}");
        let tl = &d.timelines[TimelineId::from_index(0)];
        assert!(!tl.external && tl.external_tag.is_none(), "{tags}");
        assert!(tl.delegated.is_none(), "{tags}");
        assert_eq!(tl.functional, tags == "functional");
        assert!(matches!(marker(&d), ControllabilitySource::Marker(_)));
        assert_eq!(
            table(&d),
            vec![
                (Controllable, ControllabilitySource::Default),
                (Controllable, ControllabilitySource::Default),
                (Uncontrollable, ControllabilitySource::Prefix),
                (Controllable, marker(&d)),
            ],
            "{tags}"
        );
    }
}

#[test]
fn uncontrollable_and_external_make_an_external_timeline() {
    for tag in ["uncontrollable", "external"] {
        let text = domain(tag);
        let (d, ds) = lowered(&text);
        assert!(ds.is_empty(), "{tag}: {ds:#?}");
        let tl = &d.timelines[TimelineId::from_index(0)];
        assert!(tl.external, "{tag}");
        let (name, span) = tl.external_tag.clone().unwrap();
        assert_eq!(name, tag);
        assert_eq!(span.text(&text), tag);
        // The values keep their own controllability: every token of the timeline is an
        // observation, whose times are nature's anyway.
        assert_eq!(
            value(&d, "Busy").controllability,
            Controllability::Controllable
        );
    }
}

#[test]
fn trex_external_makes_bounded_activities_uncontrollable() {
    use Controllability::*;
    let text = domain("trex_external");
    let (d, ds) = lowered(&text);
    assert!(ds.is_empty(), "{ds:#?}");
    let tl = TimelineId::from_index(0);
    assert!(!d.timelines[tl].external, "planned, not external");
    let span = d.timelines[tl].delegated.unwrap();
    assert_eq!(span.text(&text), "trex_external");
    let tag = ControllabilitySource::Tag {
        tag: "trex_external".into(),
        timeline: tl,
        span,
    };
    assert_eq!(
        table(&d),
        vec![
            // A state without upper bound: the controller ends it by commanding the next.
            (Controllable, ControllabilitySource::Default),
            (Uncontrollable, tag.clone()),
            (Uncontrollable, ControllabilitySource::Prefix),
            // The explicit marker wins over the tag.
            (Controllable, marker(&d)),
        ]
    );
    assert_eq!(
        tag.describe(&d, Uncontrollable),
        "tag `trex_external` on C.t"
    );
}

#[test]
fn the_u_marker_is_recorded_with_its_span() {
    let text = domain("primitive").replace("VALUE Busy()", "VALUE <u> Busy()");
    let (d, _) = lowered(&text);
    let v = value(&d, "Busy");
    assert_eq!(v.controllability, Controllability::Uncontrollable);
    let ControllabilitySource::Marker(s) = v.controllability_source else {
        panic!("{:?}", v.controllability_source)
    };
    assert_eq!(s.text(&text), "u");
    assert_eq!(
        v.controllability_source.describe(&d, v.controllability),
        "marker `<u>`"
    );
}

#[test]
fn the_authors_goac_tags_give_the_papers_uncontrollable_activities() {
    // The shape of GOAC-Domain-PM3-controll{N}_{F}flex.ddl: four trex_external timelines, the
    // mission timeline trex_internal/dispatch_asap, the visibility windows uncontrollable.
    let text = "DOMAIN G { TEMPORAL_MODULE tm = [0, 150], 150;
  COMP_TYPE SingletonStateVariable BaseT (At(), GoingTo()) {
    VALUE At() [1, +INF] MEETS { GoingTo(); }  VALUE GoingTo() [10, 20] MEETS { At(); } }
  COMP_TYPE SingletonStateVariable CamT (CamIdle(), TakingPicture()) {
    VALUE CamIdle() [1, +INF] MEETS { TakingPicture(); }
    VALUE TakingPicture() [10, 20] MEETS { CamIdle(); } }
  COMP_TYPE SingletonStateVariable MissionT (Idle(), Picture()) {
    VALUE Idle() [1, +INF] MEETS { Picture(); }  VALUE Picture() [1, +INF] MEETS { Idle(); } }
  COMP_TYPE SingletonStateVariable VisT (None(), Visible()) {
    VALUE None() [1, +INF] MEETS { Visible(); }  VALUE Visible() [1, +INF] MEETS { None(); } }
  COMPONENT RobotBase {FLEXIBLE robot_base(trex_external)} : BaseT;
  COMPONENT Camera {FLEXIBLE camera(trex_external)} : CamT;
  COMPONENT MissionTimeline {FLEXIBLE mission_timeline(trex_internal,dispatch_asap)} : MissionT;
  COMPONENT CommunicationVW {FLEXIBLE communication_windows(uncontrollable)} : VisT; }";
    let (d, ds) = lowered(text);
    assert!(ds.is_empty(), "{ds:#?}");
    let unc: Vec<&str> = d
        .values
        .iter()
        .filter(|v| v.controllability == Controllability::Uncontrollable)
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(unc, ["GoingTo", "TakingPicture"]);
    let ext: Vec<String> = d
        .timelines
        .ids()
        .filter(|&t| d.timelines[t].external)
        .map(|t| d.timeline_name(t))
        .collect();
    assert_eq!(ext, ["CommunicationVW.communication_windows"]);
}

#[test]
fn a_type_shared_with_a_planned_timeline_is_uncontrollable_on_both_with_a_warning() {
    let text = domain("trex_external").replace(
        "COMPONENT C {FLEXIBLE t(trex_external)} : T;",
        "COMPONENT C {FLEXIBLE t(trex_external)} : T; COMPONENT E {FLEXIBLE e(primitive)} : T;",
    );
    let (d, ds) = lowered(&text);
    assert_eq!(codes(&ds), ["W0208"], "{ds:#?}");
    assert!(ds[0].message.contains("`Busy`"), "{}", ds[0].message);
    assert_eq!(ds[0].secondary.len(), 1);
    assert_eq!(
        value(&d, "Busy").controllability,
        Controllability::Uncontrollable
    );
}

#[test]
fn unknown_and_contradictory_tags_are_warnings() {
    let (d, ds) = lowered(&domain("primtive"));
    assert_eq!(codes(&ds), ["W0207"]);
    assert!(!d.timelines[TimelineId::from_index(0)].external);

    // The reading that leaves more to nature wins.
    let (d, ds) = lowered(&domain("trex_internal, trex_external"));
    assert_eq!(codes(&ds), ["W0209"], "{ds:#?}");
    assert!(d.timelines[TimelineId::from_index(0)].delegated.is_some());
    assert_eq!(
        value(&d, "Busy").controllability,
        Controllability::Uncontrollable
    );

    let (d, ds) = lowered(&domain("functional, uncontrollable"));
    assert_eq!(codes(&ds), ["W0209"], "{ds:#?}");
    let tl = &d.timelines[TimelineId::from_index(0)];
    assert!(tl.external && tl.delegated.is_none());

    let (d, ds) = lowered(&domain("external, trex_external"));
    assert_eq!(codes(&ds), ["W0209"], "{ds:#?}");
    let tl = &d.timelines[TimelineId::from_index(0)];
    assert!(tl.external && tl.delegated.is_none());
    assert_eq!(
        value(&d, "Busy").controllability,
        Controllability::Controllable
    );
}
