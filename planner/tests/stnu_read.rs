//! Reading `.stnu` files never changes a verdict (issue 16): every malformed or unusual file
//! found so far is refused with `file:line:column`, or read as the network the CSTNU Tool
//! would check.

use planner::temporal::{
    check_with, read_graphml, read_text, write_graphml, write_text, Algorithm, Semantics, Stnu,
    TemporalError,
};

/// The keys of the CSTNU Tool's files, then `body` inside the graph.
fn graphml(body: &str) -> String {
    format!(
        concat!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n",
            "<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns/graphml\">\n",
            "<key id=\"NetworkType\" for=\"graph\"><default>CSTNU</default></key>\n",
            "<key id=\"Type\" for=\"edge\"><default>requirement</default></key>\n",
            "<key id=\"Value\" for=\"edge\"><default></default></key>\n",
            "<key id=\"LabeledValue\" for=\"edge\"><default></default></key>\n",
            "<graph edgedefault=\"directed\">\n",
            "<data key=\"NetworkType\">STNU</data>\n",
            "{}",
            "</graph>\n</graphml>\n"
        ),
        body
    )
}

fn node(id: &str) -> String {
    format!("<node id=\"{id}\"/>\n")
}

fn edge(s: &str, t: &str, kind: &str, key: &str, value: &str) -> String {
    format!(
        "<edge source=\"{s}\" target=\"{t}\"><data key=\"Type\">{kind}</data><data key=\"{key}\">{value}</data></edge>\n"
    )
}

/// A contingent link `(a, [l, u], c)` as the two labelled edges.
fn link(a: &str, c: &str, l: i64, u: i64) -> String {
    edge(a, c, "contingent", "LabeledValue", &format!("LC({c}):{l}"))
        + &edge(
            c,
            a,
            "contingent",
            "LabeledValue",
            &format!("UC({c}):{}", -u),
        )
}

fn dc(net: &Stnu, semantics: Semantics) -> bool {
    let morris = check_with(net, Algorithm::Morris, semantics)
        .unwrap()
        .is_dc();
    let rul = check_with(net, Algorithm::Rul, semantics).unwrap().is_dc();
    assert_eq!(morris, rul, "the checkers disagree");
    morris
}

/// The error's `line:column` and message.
fn error(file: &str) -> (String, String) {
    match read_graphml("f.stnu", file) {
        Err(TemporalError::Parse {
            position, message, ..
        }) => (position.to_string(), message),
        Err(e) => panic!("not a parse error: {e}"),
        Ok(net) => panic!("read as a network of {} points:\n{file}", net.len()),
    }
}

/// A network that is not DC in either semantics: X must come 3 after C, which may come at 10,
/// and X is due by 5.
fn not_dc() -> String {
    graphml(
        &(node("Z")
            + &node("A")
            + &node("C")
            + &node("X")
            + &link("A", "C", 1, 10)
            + &edge("C", "X", "requirement", "Value", "3")
            + &edge("X", "C", "requirement", "Value", "-3")
            + &edge("A", "X", "requirement", "Value", "5")),
    )
}

#[test]
fn the_not_dc_fixture_reads_as_not_dc() {
    let net = read_graphml("f.stnu", &not_dc()).unwrap();
    assert_eq!(net.len(), 4);
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        assert!(!dc(&net, sem), "{sem}");
    }
}

#[test]
fn every_truncation_is_refused() {
    // Cut anywhere, the header included ("0 time points, DC" before): never a network.
    let file = not_dc();
    let end = file.trim_end().len();
    for cut in 0..end {
        if !file.is_char_boundary(cut) {
            continue;
        }
        let r = read_graphml("cut.stnu", &file[..cut]);
        assert!(r.is_err(), "cut at byte {cut} read:\n{}", &file[..cut]);
    }
    let (at, message) = error(&file[..file.find("<node id=\"C\"").unwrap()]);
    assert!(
        message.contains("unexpected end of file: <graph> opened at 7:1 is not closed"),
        "{at} {message}"
    );
}

#[test]
fn an_element_after_the_root_is_refused() {
    let file = not_dc() + "<edge source=\"X\" target=\"A\">";
    let (at, message) = error(&file);
    assert_eq!(at, "20:1", "{message}");
    assert!(
        message.contains("after the end of the root element"),
        "{message}"
    );
    let file = not_dc() + "trailing text";
    assert!(error(&file).1.contains("text outside the root element"));
}

#[test]
fn an_empty_file_is_refused_in_both_formats() {
    for empty in ["", "\n  \n"] {
        let (at, message) = error(empty);
        assert!(message.contains("empty file"), "{at} {message}");
        let e = read_text("empty.txt", empty).unwrap_err().to_string();
        assert!(e.contains("no time point"), "{e}");
    }
    let e = read_text("c.txt", "# only a comment\n")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("c.txt:1:1: "), "{e}");
}

#[test]
fn a_value_in_cdata_is_read() {
    // The deadline of X is what makes the network not DC: dropping it said DC.
    let file = not_dc().replace(
        "<data key=\"Value\">5</data>",
        "<data key=\"Value\"><![CDATA[5]]></data>",
    );
    assert!(file.contains("CDATA"));
    let net = read_graphml("f.stnu", &file).unwrap();
    assert!(!dc(&net, Semantics::InstantaneousReaction));
    // Text and CDATA together are one value.
    let file = not_dc().replace(
        "<data key=\"Value\">5</data>",
        "<data key=\"Value\">-<![CDATA[5]]></data>",
    );
    let net = read_graphml("f.stnu", &file).unwrap();
    assert!(net.requirements().iter().any(|r| r.upper == Some(-5)));
}

#[test]
fn two_links_ending_at_one_point_are_refused() {
    let file = graphml(
        &(node("A1") + &node("A2") + &node("C") + &link("A1", "C", 1, 5) + &link("A2", "C", 2, 6)),
    );
    let (at, message) = error(&file);
    assert_eq!(at, "14:1", "{message}");
    assert!(
        message.contains("`C` is the contingent point of two"),
        "{message}"
    );
}

#[test]
fn weights_outside_the_tools_range_are_refused() {
    for (value, why) in [
        ("UC(C):-9223372036854775808", "out of range"),
        ("UC(C):-2147483648", "'no value'"),
        ("UC(C):-2147483647", "infinities"),
        ("UC(C):-99999999999", "out of range"),
    ] {
        let file = graphml(
            &(node("A")
                + &node("C")
                + &edge("A", "C", "contingent", "LabeledValue", "LC(C):1")
                + &edge("C", "A", "contingent", "LabeledValue", value)),
        );
        let (at, message) = error(&file);
        assert_eq!(at, "12:63", "{value}: {message}");
        assert!(message.contains(why), "{value}: {message}");
    }
    let file = graphml(
        &(node("A") + &node("B") + &edge("A", "B", "requirement", "Value", "-9223372036854775808")),
    );
    assert!(error(&file).1.contains("out of range"));
}

#[test]
fn structure_the_tool_refuses_is_refused() {
    let two = |body: &str| graphml(&(node("A") + &node("B") + body));
    let cases: Vec<(String, &str)> = vec![
        (
            two(&(edge("A", "B", "requirement", "Value", "3")
                + &edge("A", "B", "requirement", "Value", "4"))),
            "a second edge from `A` to `B`",
        ),
        (
            two(&edge("A", "B", "contingent", "LabeledValue", "LC(B):1")),
            "its companion edge B -> A is missing",
        ),
        (
            two(&(edge("A", "B", "contingent", "LabeledValue", "LC(B):1")
                + &edge("B", "A", "requirement", "Value", "-4"))),
            "its companion edge B -> A is not contingent",
        ),
        (
            two(&edge("A", "B", "frob", "Value", "3")),
            "unknown edge Type `frob`",
        ),
        (
            two(&edge("A", "Q", "requirement", "Value", "3")),
            "unknown node `Q`",
        ),
        (
            two(&edge("A", "B", "requirement", "LabeledValue", "UC(B):-3")),
            "a wait",
        ),
        (
            two(&(edge("A", "B", "contingent", "Value", "5")
                + &edge("B", "A", "contingent", "Value", "0"))),
            "one must be positive",
        ),
        (
            two(&(edge("A", "B", "contingent", "Value", "5")
                + &edge("B", "A", "contingent", "Value", "-5"))),
            "need l < u",
        ),
        (
            two(&(edge("A", "B", "contingent", "LabeledValue", "LC(A):1")
                + &edge("B", "A", "contingent", "LabeledValue", "UC(A):-5"))),
            "names `A`, but its edge enters `B`",
        ),
        (
            two("<data key=\"Weight\">3</data>\n"),
            "undeclared key `Weight`",
        ),
        (
            graphml(&(node("A") + &node("A"))),
            "node `A` declared twice",
        ),
        (
            two(&edge("A", "B", "requirement", "Value", "3"))
                .replace("edgedefault=\"directed\"", "edgedefault=\"undirected\""),
            "undirected edge",
        ),
        (
            format!(
                "<!DOCTYPE graphml [<!ENTITY v \"5\">]>\n{}",
                graphml(&node("A"))
            ),
            "DOCTYPE",
        ),
        (
            graphml(&node("A"))
                .replace("<graph ", "<graph><graph ")
                .replace("</graph>", "</graph></graph>"),
            "unexpected <graph> in <graph>",
        ),
    ];
    for (file, want) in cases {
        let (_, message) = error(&file);
        assert!(message.contains(want), "{message}\nwanted {want}\n{file}");
    }
    // The NetworkType of the file, not the key's default, says what the network is.
    let cstn = graphml(&node("A")).replace(">STNU<", ">CSTN<");
    assert!(error(&cstn).1.contains("NetworkType `CSTN`"));
}

#[test]
fn every_point_is_at_or_after_z() {
    // X may run before Z unless Z is the origin; with Z first, X ≥ Z and X ≤ C − 3 leave no
    // time before C ∈ [Z+1, Z+10] is known: not DC, as the CSTNU Tool decides.
    let body = node("Z")
        + &node("C")
        + &node("X")
        + &link("Z", "C", 1, 10)
        + &edge("C", "X", "requirement", "Value", "-3");
    let net = read_graphml("z.stnu", &graphml(&body)).unwrap();
    assert!(!dc(&net, Semantics::InstantaneousReaction));
    // The same network without an origin named Z: X runs early, DC.
    let body = body.replace("\"Z\"", "\"S\"");
    let net = read_graphml("s.stnu", &graphml(&body)).unwrap();
    assert!(dc(&net, Semantics::InstantaneousReaction));
    // The text format has the same origin.
    let net = read_text("z.txt", "ctg Z C [1, 10]\nreq X C [3, +inf]\n").unwrap();
    assert!(!dc(&net, Semantics::InstantaneousReaction));
    assert!(!dc(&net, Semantics::Standard));
    let net = read_text("s.txt", "ctg S C [1, 10]\nreq X C [3, +inf]\n").unwrap();
    assert!(dc(&net, Semantics::InstantaneousReaction));
}

#[test]
fn both_writers_round_trip() {
    let text = "ctg Z C [1, 10]\nreq Z A [2, 5]\nreq A B [0, 4]\nreq A B [1, 6]\nreq B Z [-9, 3]\nctg A D [0, 3]\nreq D X [-inf, 2]\n";
    let net = read_text("r.txt", text).unwrap();
    let again = read_text("again.txt", &write_text(&net)).unwrap();
    assert_eq!(write_text(&again), write_text(&net), "text round trip");
    let g = read_graphml("r.stnu", &write_graphml(&net, "r")).unwrap();
    assert_eq!(g.len(), net.len());
    assert_eq!(g.contingents(), net.contingents());
    let gg = read_graphml("rr.stnu", &write_graphml(&g, "rr")).unwrap();
    assert_eq!(write_text(&gg), write_text(&g), "GraphML round trip");
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        assert_eq!(dc(&g, sem), dc(&net, sem), "{sem}");
    }
}

/// `net` with its first point renamed `Z`, and optionally with the CSTNU Tool's origin edges
/// written out (`X − Z ≥ 0` for every other point, contingent ones included, as
/// `STNU.initAndCheck` adds them).
fn with_origin(net: &Stnu, explicit: bool) -> Stnu {
    let mut out = Stnu::new();
    for x in net.time_points() {
        let name = if x.index() == 0 { "Z" } else { net.name(x) };
        out.add_time_point(name).unwrap();
    }
    for r in net.requirements() {
        out.add_requirement(r.from, r.to, r.lower, r.upper).unwrap();
    }
    for c in net.contingents() {
        out.add_contingent(c.activation, c.contingent, c.lower, c.upper)
            .unwrap();
    }
    if explicit {
        let z = out.time_point("Z").unwrap();
        for x in out.time_points().skip(1).collect::<Vec<_>>() {
            out.add_requirement(z, x, Some(0), None).unwrap();
        }
    }
    out
}

/// 400 random small networks whose first point is `Z`, written as GraphML and read back:
/// keen's verdict is the verdict of the network with the tool's origin edges, in both
/// semantics. Without the convention (the network as drawn) some disagree, so the test can
/// fail.
#[test]
fn random_networks_read_with_the_tools_origin() {
    use planner::temporal::random::random_stnu;
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(400);
    let (mut agree, mut without, mut unwritable) = ([0; 2], [0; 2], 0);
    let mut i = 0;
    while i < 400 {
        let (n, k, m) = (
            rng.gen_range(2..=6),
            rng.gen_range(0..=3),
            rng.gen_range(1..=6),
        );
        let drawn = with_origin(&random_stnu(&mut rng, n, k, m, 6), false);
        let tool = with_origin(&drawn, true);
        let read = match read_graphml("random.stnu", &write_graphml(&drawn, "random")) {
            Ok(read) => read,
            Err(e) => {
                // A requirement narrowing a link on its own pair: the tool's format has no
                // place for it (`write_graphml`), and it makes the network not DC.
                assert!(e.to_string().contains("a second edge"), "{e}");
                for sem in [Semantics::InstantaneousReaction, Semantics::Standard] {
                    assert!(!dc(&drawn, sem));
                }
                unwritable += 1;
                continue;
            }
        };
        i += 1;
        for (j, sem) in [Semantics::InstantaneousReaction, Semantics::Standard]
            .into_iter()
            .enumerate()
        {
            let want = dc(&tool, sem);
            agree[j] += usize::from(dc(&read, sem) == want);
            without[j] += usize::from(dc(&drawn, sem) == want);
            assert_eq!(dc(&read, sem), want, "#{i} {sem}\n{}", write_text(&drawn));
        }
    }
    eprintln!(
        "agree with Z first: {} / 400 instantaneous, {} / 400 standard; \
         without the convention: {} / 400, {} / 400 ({unwritable} drawn networks not writable)",
        agree[0], agree[1], without[0], without[1]
    );
    assert_eq!(agree, [400, 400]);
    assert!(without[0] < 400 && without[1] < 400);
}
