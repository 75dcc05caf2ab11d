//! Formats: `.xta` and `.xml` round trips on every test model, printer/parser agreement on
//! random expressions, and syntax errors with file:line:col.

use proptest::prelude::*;
use std::path::{Path, PathBuf};
use tga::expr::{AssignOp, BinOp, Expr, UnOp};
use tga::model::{Network, System};
use tga::{query, xml, xta};

fn data_files(ext: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/data exists")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    v.sort();
    assert!(!v.is_empty(), "no .{ext} files in {}", dir.display());
    v
}

fn load(p: &Path) -> System {
    let src = std::fs::read_to_string(p).expect("readable");
    xta::parse(&src, &p.display().to_string()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn xta_print_parse_is_identity_on_all_models() {
    for p in data_files("xta") {
        let sys = load(&p);
        let text = xta::print(&sys);
        let again = xta::parse(&text, "printed.xta")
            .unwrap_or_else(|e| panic!("{}: {e}\n{text}", p.display()));
        assert_eq!(again, sys, "{}", p.display());
        assert_eq!(
            xta::print(&again),
            text,
            "printing is a fixpoint: {}",
            p.display()
        );
        let n1 = Network::compile(&sys).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let n2 = Network::compile(&again).expect("compiles again");
        assert_eq!(n1, n2, "{}", p.display());
    }
}

#[test]
fn xml_round_trip_on_all_models_with_their_queries() {
    for p in data_files("xta") {
        let sys = load(&p);
        let qpath = p.with_extension("q");
        let queries = match std::fs::read_to_string(&qpath) {
            Ok(q) => {
                query::parse(&q, &qpath.display().to_string()).unwrap_or_else(|e| panic!("{e}"))
            }
            Err(_) => Vec::new(),
        };
        let text = xml::print(&sys, &queries);
        let back = xml::parse(&text, "printed.xml")
            .unwrap_or_else(|e| panic!("{}: {e}\n{text}", p.display()));
        assert_eq!(back.system, sys, "{}", p.display());
        let qs: Vec<_> = back
            .queries
            .iter()
            .map(|q| (&q.query, &q.comment))
            .collect();
        let orig: Vec<_> = queries.iter().map(|q| (&q.query, &q.comment)).collect();
        assert_eq!(qs, orig, "{}", p.display());
        assert_eq!(
            xml::print(&back.system, &back.queries),
            text,
            "{}",
            p.display()
        );
        // xml → xta → xml
        let via_xta = xta::parse(&xta::print(&back.system), "x.xta").expect("parses");
        assert_eq!(via_xta, sys);
    }
}

#[test]
fn xml_uses_uppaal_element_order_and_controllable_attribute() {
    let sys = load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/game_sync.xta"));
    let text = xml::print(&sys, &[]);
    let order: Vec<usize> = [
        "<declaration>",
        "<template>",
        "<name>",
        "<location ",
        "<init ",
        "<transition",
        "<system>",
    ]
    .iter()
    .map(|t| text.find(t).unwrap_or_else(|| panic!("{t} missing")))
    .collect();
    assert!(order.windows(2).all(|w| w[0] < w[1]), "{order:?}");
    assert!(text.contains("<transition controllable=\"false\">"));
    assert!(text.contains("<committed/>"));
    assert!(text.contains("<urgent/>"));
    assert!(text.contains("<label kind=\"synchronisation\">go!</label>"));
    assert!(text.contains("&lt;"), "comparison operators are escaped");
    // Within a transition: source, target, then labels in select/guard/sync/assignment order.
    let t = &text[text.find("<transition").unwrap()..];
    let t = &t[..t.find("</transition>").unwrap()];
    let pos: Vec<usize> = [
        "<source",
        "<target",
        "kind=\"guard\"",
        "kind=\"synchronisation\"",
        "kind=\"assignment\"",
    ]
    .iter()
    .map(|k| t.find(k).unwrap_or_else(|| panic!("{k} missing in {t}")))
    .collect();
    assert!(pos.windows(2).all(|w| w[0] < w[1]), "{t}");
}

#[test]
fn reads_handwritten_uppaal_xml() {
    let src = r#"<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE nta PUBLIC '-//Uppaal Team//DTD Flat System 1.1//EN' 'http://www.it.uu.se/research/group/darts/uppaal/flat-1_2.dtd'>
<nta>
  <declaration>// Place global declarations here.
clock x; chan c;</declaration>
  <template>
    <name x="5" y="5">A</name>
    <parameter>const int k</parameter>
    <declaration>int[0,k] n;</declaration>
    <location id="id0" x="0" y="0"><name x="-10" y="-30">start</name><label kind="invariant" x="0" y="10">x &lt;= 5</label></location>
    <location id="id1" x="100" y="0"><committed/></location>
    <init ref="id0"/>
    <transition controllable="false"><source ref="id0"/><target ref="id1"/>
      <label kind="guard" x="10" y="10">x &gt;= 1 &amp;&amp; n &lt; k</label>
      <label kind="synchronisation">c!</label>
      <label kind="assignment">n++, x = 0</label>
      <nail x="50" y="50"/>
    </transition>
  </template>
  <template><name>B</name><location id="b"><name>w</name></location><init ref="b"/>
    <transition><source ref="b"/><target ref="b"/><label kind="synchronisation">c?</label></transition></template>
  <system>A1 = A(2);
system A1, B;</system>
  <queries><query><formula>E&lt;&gt; A1.id1</formula><comment>reach</comment></query></queries>
</nta>"#;
    let m = xml::parse(src, "hand.xml").unwrap_or_else(|e| panic!("{e}"));
    let a = &m.system.templates[0];
    assert_eq!(
        a.locations[1].name, "id1",
        "unnamed locations are named by their id"
    );
    assert!(!a.edges[0].controllable);
    assert_eq!(a.edges[0].updates.len(), 2);
    assert_eq!(m.queries.len(), 1);
    assert_eq!(m.queries[0].comment.as_deref(), Some("reach"));
    let n = Network::compile(&m.system).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(n.processes.len(), 2);
    let mut ts = Vec::new();
    n.transitions(&n.initial_state(), &mut ts).unwrap();
    assert_eq!(n.describe(&ts[0]), "A1.start -> A1.id1, B.w -> B.w");
    assert!(!n.is_controllable(&ts[0]));
}

#[test]
fn syntax_errors_carry_file_line_column() {
    for (src, line, col, expected) in [
        ("clock x\nint y;", 2, 1, "`;`"),
        (
            "process P() {\n  state a;\n  init a;\n  trans a -> b { guard x > ; };\n}\nsystem P;",
            4,
            28,
            "an expression",
        ),
        ("process P() { state a; }\nsystem P;", 1, 24, "`init`"),
        ("int f() { return 1 }", 1, 20, "`;`"),
        ("int x;", 1, 7, "`system`"),
        ("system P Q;", 1, 10, "`,`"),
        ("int x = 99999999999999999999;", 1, 9, "64 bits"),
        (
            "process P() { state a { x <= 1 ; init a; } system P;",
            1,
            32,
            "`}`",
        ),
        ("clock x; @", 1, 10, "a token"),
    ] {
        let e = xta::parse(src, "bad.xta").expect_err(src);
        assert_eq!(
            (e.file.as_str(), e.line, e.col),
            ("bad.xta", line, col),
            "{src}: {e}"
        );
        assert!(e.expected.contains(expected), "{src}: {e}");
        assert!(
            e.to_string()
                .starts_with(&format!("bad.xta:{line}:{col}: expected ")),
            "{e}"
        );
    }
}

#[test]
fn xml_errors_carry_file_line_column() {
    let e = xml::parse("<nta>\n<system>system P</system>\n</nta>", "b.xml").unwrap_err();
    assert_eq!((e.line, e.col), (2, 17), "{e}");
    let e = xml::parse("<nta>\n  <template><name>P</name><init ref=\"zz\"/></template><system>system P;</system></nta>", "b.xml").unwrap_err();
    assert_eq!(e.line, 2, "{e}");
    assert!(e.found.contains("zz"), "{e}");
    let e = xml::parse("<nta><declaration>int x;</declaration>", "b.xml").unwrap_err();
    assert!(e.expected.contains("</nta>"), "{e}");
    let e = xml::parse("<nta><template><name>P</name><location id=\"a\"/><init ref=\"a\"/><transition controllable=\"maybe\"><source ref=\"a\"/><target ref=\"a\"/></transition></template><system>system P;</system></nta>", "b.xml").unwrap_err();
    assert!(e.found.contains("maybe"), "{e}");
}

fn arb_expr() -> impl Strategy<Value = Expr> {
    let leaf = prop_oneof![
        (0i64..50).prop_map(Expr::Int),
        any::<bool>().prop_map(Expr::Bool),
        prop::sample::select(vec!["a", "b", "x", "id"]).prop_map(Expr::ident),
    ];
    leaf.prop_recursive(5, 40, 3, |inner| {
        let ops = vec![
            BinOp::Mul,
            BinOp::Div,
            BinOp::Mod,
            BinOp::Add,
            BinOp::Sub,
            BinOp::Shl,
            BinOp::Shr,
            BinOp::Lt,
            BinOp::Le,
            BinOp::Ge,
            BinOp::Gt,
            BinOp::Eq,
            BinOp::Ne,
            BinOp::BitAnd,
            BinOp::BitXor,
            BinOp::BitOr,
            BinOp::And,
            BinOp::Or,
            BinOp::Imply,
        ];
        prop_oneof![
            (
                prop::sample::select(vec![UnOp::Neg, UnOp::Not, UnOp::Plus]),
                inner.clone()
            )
                .prop_map(|(op, e)| Expr::Unary(op, Box::new(e))),
            (prop::sample::select(ops), inner.clone(), inner.clone())
                .prop_map(|(op, l, r)| Expr::bin(op, l, r)),
            (inner.clone(), inner.clone(), inner.clone()).prop_map(|(c, a, b)| Expr::Cond(
                Box::new(c),
                Box::new(a),
                Box::new(b)
            )),
            inner
                .clone()
                .prop_map(|i| Expr::Index(Box::new(Expr::ident("arr")), Box::new(i))),
            (
                prop::sample::select(vec![AssignOp::Set, AssignOp::Add, AssignOp::Shl]),
                inner.clone()
            )
                .prop_map(|(op, r)| Expr::Assign(
                    op,
                    Box::new(Expr::ident("v")),
                    Box::new(r)
                )),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn printed_expressions_parse_back_to_the_same_tree(e in arb_expr()) {
        let text = e.to_string();
        let back = xta::parse_expr(&text, "e").map_err(|err| TestCaseError::fail(format!("{text}: {err}")))?;
        prop_assert_eq!(back, e, "{}", text);
    }
}

#[test]
fn hostile_inputs_are_rejected_without_overflowing_the_stack() {
    let chain = |n: usize| {
        format!(
            "int a; process P() {{ state l {{ {} }}; init l; }} system P;",
            vec!["a"; n].join(" + ")
        )
    };
    assert!(xta::parse(&chain(250), "ok.xta").is_ok());
    let nested = format!(
        "int a; process P() {{ state l {{ {}a{} }}; init l; }} system P;",
        "(".repeat(25),
        ")".repeat(25)
    );
    assert!(xta::parse(&nested, "ok.xta").is_ok());
    let e = xta::parse(&chain(100_000), "deep.xta").unwrap_err();
    assert!(e.expected.contains("less deeply nested"), "{e}");
    let parens = format!(
        "int a; process P() {{ state l {{ {}a{} }}; init l; }} system P;",
        "(".repeat(50_000),
        ")".repeat(50_000)
    );
    assert!(xta::parse(&parens, "deep.xta").is_err());
    let incs = format!(
        "int a; process P() {{ state l; init l; trans l -> l {{ assign a{}; }}; }} system P;",
        "++".repeat(50_000)
    );
    assert!(xta::parse(&incs, "deep.xta").is_err());
    let inits = format!("int a[1] = {}0{};", "{".repeat(50_000), "}".repeat(50_000));
    assert!(xta::parse(&inits, "deep.xta").is_err());
    let q = format!("E<> {}", vec!["!"; 100_000].join("") + "a");
    assert!(query::parse_query(&q, "deep.q").is_err());
    let x = format!(
        "<nta>{}</nta>",
        "<a>".repeat(10_000) + &"</a>".repeat(10_000)
    );
    assert!(xml::parse(&x, "deep.xml").is_err());
}

#[test]
fn nested_quantifiers_have_an_expansion_budget() {
    let src = "int a; process P() { state l; init l; trans l -> l { guard forall (i : int[0,999]) forall (j : int[0,999]) i != j || a == 0; }; } system P;";
    let e = Network::compile(&xta::parse(src, "q.xta").unwrap()).unwrap_err();
    assert!(e.to_string().contains("too many instances"), "{e}");
    // A large single quantifier is expanded as a balanced tree: evaluation does not recurse deeply.
    let src = "int a; process P() { state l; init l; trans l -> l { guard exists (i : int[0,50000]) i == a + 7; }; } system P;";
    let n = Network::compile(&xta::parse(src, "q.xta").unwrap()).unwrap();
    let mut ts = Vec::new();
    n.transitions(&n.initial_state(), &mut ts).unwrap();
    assert_eq!(ts.len(), 1);
}
