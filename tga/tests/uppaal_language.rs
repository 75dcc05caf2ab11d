//! The UPPAAL language as people write it: functions, typedefs, arrays, `select`, broadcast and
//! urgent channels, committed and urgent locations, the liveness queries, and the refusal by
//! name of what keen does not support. UPPAAL's own train-gate demo and UTAP's small test models
//! are read from the UTAP mirror when it is present (skipped with a message otherwise).

use tga::model::Network;
use tga::query::parse_query;
use tga::reach::{check, ReachOptions, SolveRequest, Verdict};

fn net(src: &str) -> Network {
    let sys = tga::xta::parse(src, "m.xta").unwrap_or_else(|e| panic!("{e}"));
    Network::compile(&sys).unwrap_or_else(|e| panic!("{e}"))
}

fn verdict(n: &Network, q: &str) -> Verdict {
    let query = parse_query(q, "q").unwrap_or_else(|e| panic!("{q}: {e}"));
    check(n, &query, &ReachOptions::default())
        .unwrap_or_else(|e| panic!("{q}: {e}"))
        .verdict
}

fn assert_verdicts(n: &Network, cases: &[(&str, bool)]) {
    for (q, sat) in cases {
        let want = if *sat {
            Verdict::Satisfied
        } else {
            Verdict::NotSatisfied
        };
        assert_eq!(verdict(n, q), want, "{q}");
    }
}

const BY_REFERENCE: &str = r#"
int a = 1;
int b = 5;
int[0,10] c;
void swap(int &x, int &y) { int t = x; x = y; y = t; }
int twice(int v) { return 2 * v; }
bool is_five(const int &x) { return x == 5; }
process P() {
state s0, s1, s2;
init s0;
trans s0 -> s1 { assign swap(a, b), c = twice(a); },
      s1 -> s2 { guard is_five(a) && b == 1; };
}
system P;
"#;

#[test]
fn functions_take_parameters_by_value_and_by_reference() {
    let n = net(BY_REFERENCE);
    assert_verdicts(
        &n,
        &[
            ("E<> P.s2", true),
            ("E<> c == 10", true),
            ("E<> P.s1 && a == 1", false),
            ("A[] P.s1 imply (a == 5 && b == 1)", true),
        ],
    );
}

const LOOPS: &str = r#"
int q[4] = {3, 1, 4, 1};
int[-100,100] total;
int[0,100] head_seen;
int sum_of(int &arr[4]) { int s = 0; for (i : int[0,3]) s += arr[i]; return s; }
int count_while(int n) { int k = 0; while (k < n) { k++; if (k == 2) continue; } return k; }
int first_big(int &arr[4], int bound) {
    int i;
    for (i = 0; i < 4; i++) { if (arr[i] > bound) break; }
    return i;
}
int down() { int k = 10; do { k -= 3; } while (k > 0); return k; }
int head(int arr[4]) { arr[0] = 99; return arr[0] + arr[1]; }
void push(int v) { int len = 0; while (len < 4 && q[len] != 0) len++; if (len < 4) q[len] = v; }
process P() {
state s0, s1, s2;
init s0;
trans s0 -> s1 { assign total = sum_of(q) + count_while(3) + first_big(q, 3) + down(), head_seen = head(q); },
      s1 -> s2 { assign q[3] = 0, push(7); };
}
system P;
"#;

#[test]
fn loops_locals_and_array_parameters() {
    let n = net(LOOPS);
    // 9 + 3 + 2 + (-2); `head` changes its copy only.
    assert_verdicts(
        &n,
        &[
            ("E<> P.s1 && total == 12", true),
            ("E<> P.s1 && head_seen == 100 && q[0] == 3", true),
            ("E<> P.s2 && q[3] == 7", true),
            ("E<> P.s1 && total != 12", false),
        ],
    );
}

#[test]
fn updates_with_side_effects_inside_run_in_order() {
    // UPPAAL's train-gate writes `list[len++] = element`.
    let n = net(r#"
const int N = 3;
typedef int[0,N-1] id_t;
id_t list[N];
int[0,N] len;
void enqueue(id_t e) { list[len++] = e; }
process P() {
state s0, s1;
init s0;
trans s0 -> s1 { assign enqueue(2), enqueue(1); };
}
system P;
"#);
    assert_verdicts(
        &n,
        &[
            ("E<> P.s1 && len == 2 && list[0] == 2 && list[1] == 1", true),
            ("E<> P.s1 && len != 2", false),
        ],
    );
}

#[test]
fn out_of_range_writes_in_functions_are_errors_of_the_edge() {
    let n = net(r#"
int[0,3] v;
void set(int x) { v = x; }
process P() { state a, b; init a; trans a -> b { assign set(9); }; }
system P;
"#);
    let q = parse_query("E<> P.b", "q").unwrap();
    let e = check(&n, &q, &ReachOptions::default()).unwrap_err();
    assert!(e.to_string().contains("out of range"), "{e}");
    assert!(e.to_string().contains("P: a -> b"), "{e}");
}

#[test]
fn a_function_that_loops_forever_is_stopped() {
    let n = net(r#"
int loop() { int k = 0; while (true) { k = 1 - k; } return k; }
process P() { state a, b; init a; trans a -> b { guard loop() == 0; }; }
system P;
"#);
    let q = parse_query("E<> P.b", "q").unwrap();
    let e = check(&n, &q, &ReachOptions::default()).unwrap_err();
    assert!(e.to_string().contains("iterations"), "{e}");
}

/// The position (line, column) of the first occurrence of `needle` in `src`.
fn position_of(src: &str, needle: &str) -> (u32, u32) {
    let at = src.find(needle).expect("needle in source");
    let before = &src[..at];
    let line = before.matches('\n').count() as u32 + 1;
    let col = before.rsplit('\n').next().unwrap_or("").chars().count() as u32 + 1;
    (line, col)
}

#[test]
fn side_effects_in_guards_are_refused_with_their_position() {
    let impure = "int x;\nint next() { x++; return x; }\nprocess P() { state a, b; init a;\n  trans a -> b { guard next() > 0; }; }\nsystem P;";
    let pure_ok = impure.replace("guard next() > 0", "assign next()");
    assert!(tga::xta::parse(&pure_ok, "m.xta").is_ok());
    for (src, at) in [
        (impure.to_string(), "next() >"),
        (impure.replace("next() > 0", "x++ > 0"), "++ > 0"),
        (impure.replace("next() > 0", "(x = 1) > 0"), "= 1"),
        (
            "int x; process P() { state a { (x += 1) > 0 }; init a; } system P;".to_string(),
            "+=",
        ),
        (
            "chan c[2]; int i; process P() { state a; init a; trans a -> a { sync c[i++]!; }; } system P;"
                .to_string(),
            "++]",
        ),
    ] {
        let e = tga::xta::parse(&src, "m.xta").expect_err(&src);
        assert_eq!((e.line, e.col), position_of(&src, at), "{src}: {e}");
        assert!(e.to_string().contains("side effects are not allowed"), "{e}");
    }
    // A function whose writes stay in its own frame may be called in a guard.
    let local_only = "int x;\nint f() { int k = x; k++; return k; }\nprocess P() { state a, b; init a; trans a -> b { guard f() == 1; }; }\nsystem P;";
    assert_verdicts(&net(local_only), &[("E<> P.b", true)]);
}

#[test]
fn select_expands_an_edge_per_value() {
    let n = net(r#"
typedef int[0,3] id_t;
int v = -1;
typedef scalar[2] two_t;
int w = -1;
process P() {
state a, b, c;
init a;
trans a -> b { select i : id_t; guard i > 1; assign v = i; },
      b -> c { select s : two_t, t : int[5,6]; assign w = s + t; };
}
system P;
"#);
    assert_eq!(n.process(tga::model::ProcessId(0)).edges.len(), 4 + 4);
    assert_verdicts(
        &n,
        &[
            ("E<> v == 3", true),
            ("E<> v == 2", true),
            ("E<> v == 1", false),
            ("E<> w == 7", true),
            ("E<> w == 8", false),
        ],
    );
}

const STRUCTS: &str = r#"
typedef struct { int[0,9] a; bool b[2]; } pair_t;
pair_t s = { 3, { true, false } };
pair_t arr[2];
const int K = 1;
process P() {
pair_t mine;
state s0, s1;
init s0;
trans s0 -> s1 { guard s.a == 3 && s.b[0]; assign arr[K].a = s.a + 1, arr[0].b[1] = true, mine.a = 7; };
}
system P;
"#;

#[test]
fn structs_are_variables_of_their_fields() {
    let n = net(STRUCTS);
    assert_verdicts(
        &n,
        &[
            ("E<> P.s1 && arr[1].a == 4 && arr[0].b[1]", true),
            ("E<> P.mine.a == 7 && s.b[1] == false", true),
            ("E<> arr[0].a != 0", false),
        ],
    );
    let e = Network::compile(
        &tga::xta::parse(
            "typedef struct { int a; } t; void f(t x) { } system P;",
            "m.xta",
        )
        .unwrap(),
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("structs are supported as variables only"),
        "{e}"
    );
}

const COMMITTED: &str = r#"
int x;
int seen;
process P() { state a, c, b; commit c; init a; trans a -> c { assign x = 1; }, c -> b { assign x = 2; }; }
process Q() { state q0, q1; init q0; trans q0 -> q1 { guard x == 1; assign seen = 1; }; }
system P, Q;
"#;

#[test]
fn a_committed_location_forbids_interleaving() {
    assert_verdicts(
        &net(COMMITTED),
        &[("E<> seen == 1", false), ("E<> P.b", true)],
    );
    let plain = COMMITTED.replace("commit c;", "");
    assert_verdicts(&net(&plain), &[("E<> seen == 1", true)]);
}

#[test]
fn broadcast_sends_to_every_enabled_receiver_and_never_blocks() {
    let n = net(r#"
typedef int[0,2] id_t;
broadcast chan go;
int n;
process S() { state a, b; init a; trans a -> b { sync go!; }; }
process R(const id_t id) { state w, d; init w; trans w -> d { guard id != 1; sync go?; assign n++; }; }
system S, R;
"#);
    assert_verdicts(
        &n,
        &[
            ("E<> S.b && n == 2", true),
            ("E<> S.b && n < 2", false),
            ("E<> n == 3", false),
            ("A[] R(1).w", true),
        ],
    );
}

#[test]
fn urgent_channels_and_urgent_locations_stop_time() {
    let sync = |kind: &str| {
        format!(
            "{kind} chan u; clock x;
             process A() {{ state a, b; init a; trans a -> b {{ sync u!; }}; }}
             process B() {{ state a, b; init a; trans a -> b {{ sync u?; }}; }}
             system A, B;"
        )
    };
    assert_verdicts(
        &net(&sync("urgent")),
        &[("E<> A.a && x > 0", false), ("E<> A.b && x > 0", true)],
    );
    assert_verdicts(&net(&sync("")), &[("E<> A.a && x > 0", true)]);
    let n = net("clock x; meta int tmp; process P() { state a, b; urgent a; init a; trans a -> b { assign tmp = 1; }; } system P;");
    assert_verdicts(
        &n,
        &[
            ("E<> P.a && x > 0", false),
            ("E<> P.b && x > 0 && tmp == 1", true),
        ],
    );
}

#[test]
fn liveness_follows_maximal_paths() {
    // Time may pass forever in `a`: `P.b` is not inevitable until an invariant forces the move.
    let lazy = "clock x; process P() { state a, b; init a; trans a -> b { }; } system P;";
    assert_verdicts(
        &net(lazy),
        &[
            ("A<> P.b", false),
            ("E[] P.a", true),
            ("P.a --> P.b", false),
        ],
    );
    let forced = "clock x; process P() { state a { x <= 2 }, b; init a; trans a -> b { guard x >= 1; }; } system P;";
    assert_verdicts(
        &net(forced),
        &[("A<> P.b", true), ("E[] P.a", false), ("P.a --> P.b", true)],
    );
    // A cycle that avoids `c` forever (found by inclusion in a zone on the stack).
    let cycle = "clock x;
        process P() { state a { x <= 1 }, b { x <= 1 }, c; init a;
        trans a -> b { guard x == 1; assign x = 0; }, b -> a { guard x == 1; assign x = 0; },
              b -> c { guard x == 1; }; }
        system P;";
    assert_verdicts(
        &net(cycle),
        &[
            ("A<> P.c", false),
            ("E[] !P.c", true),
            ("P.b --> P.c", false),
            ("E<> P.c", true),
        ],
    );
    // A deadlock ends a maximal path: `E[] P.a` holds when nothing can leave `a`.
    let stuck = "clock x; process P() { state a { x <= 1 }, b; init a; trans a -> b { guard x > 5; }; } system P;";
    assert_verdicts(
        &net(stuck),
        &[
            ("E[] P.a", true),
            ("A<> P.b", false),
            ("A[] not deadlock", false),
        ],
    );
}

#[test]
fn unsupported_features_are_refused_by_name_and_position() {
    for (src, name, at) in [
        (
            "clock x;\nprocess P() { state a { x' == 2 }; init a; } system P;",
            "clock rates are not supported (hybrid automata)",
            "' ==",
        ),
        ("double d = 1.5;\nsystem P;", "doubles", "double"),
        ("int k = 2.5;", "doubles", "2.5"),
        (
            "hybrid clock h;",
            "hybrid clocks are not supported",
            "hybrid",
        ),
        (
            "import \"libm.so\" { int f(); };",
            "external functions",
            "import",
        ),
        (
            "chan c;\nchan priority c;",
            "channel priorities are not supported",
            "chan priority",
        ),
        (
            "process P() { state a; init a; } process Q() { state a; init a; } system P < Q;",
            "process priorities are not supported",
            "< Q",
        ),
        (
            "dynamic D();",
            "dynamic templates are not supported",
            "dynamic",
        ),
        ("int k = spawn D();", "dynamic templates", "spawn"),
    ] {
        let e = tga::xta::parse(src, "m.xta").expect_err(src);
        assert!(e.to_string().contains(name), "{src}: {e}");
        let (l, c) = position_of(src, at);
        assert!(
            e.to_string().ends_with(&format!(", at {l}:{c}")),
            "{src}: {e}"
        );
        assert_eq!((e.line, e.col), (l, c), "{src}");
    }
    for (q, name) in [
        ("simulate [<=10] { x }", "simulate"),
        ("Pr[<=10](<> P.a)", "Pr"),
        ("E[<=10; 100](max: x)", "E[<="),
        ("sup: x", "sup/inf"),
        ("inf{P.a}: x", "sup/inf"),
        ("sat: Scenario", "LSC"),
    ] {
        let e = parse_query(q, "q.q").expect_err(q);
        assert!(e.to_string().contains(name), "{q}: {e}");
        assert!(e.to_string().contains("not supported"), "{q}: {e}");
        assert!(e.to_string().ends_with("at 1:1"), "{q}: {e}");
    }
}

#[test]
fn xml_error_columns_count_the_file_as_written() {
    let src = "<nta><declaration>clock x;</declaration><template><name>P</name>\n<location id=\"a\"/><init ref=\"a\"/>\n<transition><source ref=\"a\"/><target ref=\"a\"/><label kind=\"guard\">x &gt;= 1 &amp;&amp; x &lt;= &lt;= 1</label></transition></template>\n<system>system P;</system></nta>";
    let e = tga::xml::parse(src, "m.xml").unwrap_err();
    assert_eq!((e.line, e.col), position_of(src, "&lt;= 1"), "{e}");
    // Messages name what the file says, never internal debug text.
    let odd = src.replace("kind=\"guard\"", "kind=\"weight\"");
    let e = tga::xml::parse(&odd, "m.xml").unwrap_err();
    assert!(e.to_string().contains("found kind \"weight\""), "{e}");
}

#[test]
fn exported_xml_has_document_unique_location_ids() {
    let sys = tga::xta::parse(
        "process P() { state a, b; init a; trans a -> b {}; }
         process Q() { state c, d; init d; trans d -> c {}; }
         system P, Q;",
        "m.xta",
    )
    .unwrap();
    let text = tga::xml::print(&sys, &[]);
    let ids: Vec<&str> = text
        .split("<location id=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap())
        .collect();
    assert_eq!(ids.len(), 4);
    let mut unique = ids.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), ids.len(), "{ids:?}");
    assert!(text.contains("<init ref=\"id3\"/>"), "{text}");
    assert_eq!(tga::xml::parse(&text, "m.xml").unwrap().system, sys);
}

#[test]
fn functions_round_trip_through_both_formats() {
    for src in [BY_REFERENCE, LOOPS, COMMITTED, STRUCTS] {
        let sys = tga::xta::parse(src, "m.xta").unwrap();
        let again =
            tga::xta::parse(&tga::xta::print(&sys), "p.xta").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(again, sys);
        let xml = tga::xml::print(&sys, &[]);
        assert_eq!(tga::xml::parse(&xml, "p.xml").unwrap().system, sys);
    }
}

fn scratch(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("tga-uppaal-language-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn an_unreadable_embedded_query_does_not_block_the_users_query() {
    let xml = "<nta><declaration>int v;</declaration><template><name>P</name><location id=\"a\"/><location id=\"b\"/><init ref=\"a\"/><transition><source ref=\"a\"/><target ref=\"b\"/><label kind=\"assignment\">v = 1</label></transition></template><system>system P;</system>\n<queries><query><formula>simulate [&lt;=5] { v }</formula></query><query><formula>E&lt;&gt; P.b</formula></query></queries></nta>";
    let m = tga::xml::parse(xml, "m.xml").unwrap();
    assert_eq!((m.queries.len(), m.query_errors.len()), (1, 1));
    let path = scratch("smc.xml", xml);
    let mut req = SolveRequest {
        model: path.clone(),
        query: Some("E<> v == 1".to_string()),
        ..SolveRequest::default()
    };
    let out = tga::reach::solve(&req).unwrap();
    assert_eq!(out.exit_code, 0, "{}", out.text);
    req.query = None;
    let e = tga::reach::solve(&req).unwrap_err();
    assert!(e.to_string().contains("simulate"), "{e}");
    assert!(e.to_string().contains("at 2:26"), "{e}");
}

/// A file of the UTAP mirror (UPPAAL's parser library), or `None` with a message.
fn utap(path: &str) -> Option<String> {
    let git_dir = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../.mirror/UPPAALModelChecker+utap/repo"
    );
    let out = std::process::Command::new("git")
        .args(["--git-dir", git_dir, "show", &format!("HEAD:{path}")])
        .output()
        .ok()?;
    if !out.status.success() {
        eprintln!("skipped: the UTAP mirror is not at {git_dir}");
        return None;
    }
    String::from_utf8(out.stdout).ok()
}

#[test]
fn uppaal_train_gate_answers_every_query_as_documented() {
    let Some(src) = utap("examples/train-gate.xml") else {
        return;
    };
    let m = tga::xml::parse(&src, "train-gate.xml").unwrap_or_else(|e| panic!("{e}"));
    assert!(m.query_errors.is_empty(), "{:?}", m.query_errors);
    let n = Network::compile(&m.system).unwrap_or_else(|e| panic!("{e}"));
    // UPPAAL's documented answers: every query is satisfied (validation, safety, the six
    // leads-to liveness properties, and deadlock freedom).
    assert_eq!(m.queries.len(), 14);
    for q in &m.queries {
        let out = check(&n, &q.query, &ReachOptions::default())
            .unwrap_or_else(|e| panic!("{}: {e}", q.query));
        assert_eq!(out.verdict, Verdict::Satisfied, "{}", q.query);
    }
    // The same model with a gate that never lets a stopped train go: the leads-to properties
    // and deadlock freedom fail, safety still holds.
    let broken = src.replace("len &gt; 0", "len &gt; 7");
    let m = tga::xml::parse(&broken, "broken.xml").unwrap();
    let n = Network::compile(&m.system).unwrap();
    for q in &m.queries {
        let s = q.query.to_string();
        let want = if s.contains("-->") || s.contains("deadlock") {
            Verdict::NotSatisfied
        } else {
            Verdict::Satisfied
        };
        let out = check(&n, &q.query, &ReachOptions::default()).unwrap();
        assert_eq!(out.verdict, want, "{s}");
    }
}

#[test]
fn utap_test_models_load_or_are_refused_by_name() {
    let cases: &[(&str, Option<&str>)] = &[
        ("function_calls", None),
        ("if_statement", None),
        ("int_invariant", None),
        ("simpleSystem", None),
        ("simpleHandshakeSystem", None),
        ("smc_non-deterministic_input2", None),
        ("channel_priorities", Some("channel priorities")),
        ("clock_rate2", Some("clock rates")),
        ("legal_symbolic_rates", Some("clock rates")),
        ("rate_expression", Some("clock rates")),
        ("double_compare", Some("doubles")),
        ("powers", Some("doubles")),
        ("simpleSMCSystem", Some("doubles")),
        ("dynamic", Some("dynamic templates")),
        ("external_fn", Some("external functions")),
        ("lsc_example", Some("(LSC)")),
        ("rate_expression_hybrid", Some("hybrid clocks")),
        ("update_hybrid_clock", Some("hybrid clocks")),
        ("update_hybrid_and_normal_clock", Some("hybrid clocks")),
    ];
    for (name, refusal) in cases {
        let Some(src) = utap(&format!("test/models/{name}.xml")) else {
            return;
        };
        let r = tga::xml::parse(&src, name)
            .map_err(|e| e.to_string())
            .and_then(|m| {
                Network::compile(&m.system).map_err(|e| e.to_string())?;
                Ok(m)
            });
        match (refusal, r) {
            (None, Ok(_)) => {}
            (Some(want), Err(e)) => {
                assert!(
                    e.contains(want) && e.contains("not supported"),
                    "{name}: {e}"
                )
            }
            (None, Err(e)) => panic!("{name} should load: {e}"),
            (Some(want), Ok(_)) => panic!("{name} should be refused ({want})"),
        }
    }
    // The SMC queries of a model that loads are refused by name, not as syntax errors.
    if let Some(src) = utap("test/models/function_calls.xml") {
        let m = tga::xml::parse(&src, "function_calls.xml").unwrap();
        assert!(!m.query_errors.is_empty());
        for e in &m.query_errors {
            assert!(
                e.to_string().contains("(simulate) are not supported"),
                "{e}"
            );
        }
    }
}
