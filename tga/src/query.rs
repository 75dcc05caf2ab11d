//! Queries (`.q` files) and state formulas.
//!
//! Supported: `E<> φ`, `A[] φ`, `A<> φ`, `E[] φ`, `φ --> ψ`, and the UPPAAL-TIGA control
//! objectives `control: A<> φ`, `control: A[ φ U ψ ]`, `control: A[ φ W ψ ]`,
//! `control: A[] φ`, with the time-optimal prefix `control_t*: …`, `control_t*(g): …`,
//! `control_t*(u, g): …`. A `.q` file holds one query per line; `//` and `/* */` comments are
//! allowed, and the comment just before a query is kept as its description.
//!
//! State formulas ([`Formula`]) are boolean combinations of integer conditions, location tests
//! `P.loc` / `P(1).loc`, clock constraints and `deadlock`, resolved against a [`Network`].
//!
//! ```
//! let qs = tga::query::parse("// goal\ncontrol: A<> pm.finish\nE<> x > 3 && P(1).cs", "q.q").unwrap();
//! assert_eq!(qs.len(), 2);
//! assert_eq!(qs[0].comment.as_deref(), Some("goal"));
//! assert_eq!(qs[1].query.to_string(), "E<> x > 3 && P(1).cs");
//! ```

use crate::expr::{BinOp, Expr, Quantifier, UnOp};
use crate::model::compile::{balanced, substitute, Compiler};
use crate::model::{
    CExpr, ClockAtom, ClockBounds, ClockConstraint, DiscreteState, EvalError, ModelError, Network,
    Site,
};
use crate::xta::lexer::Tok;
use crate::xta::parser::Parser;
use crate::xta::ParseError;
use std::fmt;

/// A control objective of UPPAAL-TIGA.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum ControlObjective {
    /// `A<> φ`: reach φ.
    Reach(Expr),
    /// `A[ φ U ψ ]`: reach ψ, staying in φ until then.
    Until(Expr, Expr),
    /// `A[ φ W ψ ]`: stay in φ until ψ, or forever.
    WeakUntil(Expr, Expr),
    /// `A[] φ`: stay in φ forever.
    Safety(Expr),
}

/// A query.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Query {
    /// `E<> φ`
    Reachable(Expr),
    /// `A[] φ`
    Invariant(Expr),
    /// `A<> φ`
    Inevitable(Expr),
    /// `E[] φ`
    Potentially(Expr),
    /// `φ --> ψ`
    LeadsTo(Expr, Expr),
    /// `control: obj`, or `control_t*(args): obj` when `time_optimal` is `Some(args)` (UPPAAL-TIGA:
    /// with two arguments `(u, g)`, `u` bounds the time and `g` is a time-to-go estimate; with
    /// one argument it is `g`).
    Control {
        objective: ControlObjective,
        time_optimal: Option<Vec<Expr>>,
    },
}

/// A query of a `.q` file with its line and preceding comment.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct QueryItem {
    pub query: Query,
    pub line: u32,
    pub comment: Option<String>,
}

/// Parses a `.q` file: one query per non-empty line.
pub fn parse(src: &str, file: &str) -> Result<Vec<QueryItem>, ParseError> {
    // Blank out comments (keeping line structure) and remember them with their lines.
    let chars: Vec<char> = src.chars().collect();
    let mut cleaned = String::with_capacity(src.len());
    let mut comments: Vec<(u32, u32, String)> = Vec::new();
    let mut line = 1u32;
    let mut k = 0;
    while k < chars.len() {
        let c = chars[k];
        if c == '/' && chars.get(k + 1) == Some(&'/') {
            let start = k + 2;
            while k < chars.len() && chars[k] != '\n' {
                k += 1;
            }
            comments.push((
                line,
                line,
                chars[start..k]
                    .iter()
                    .collect::<String>()
                    .trim()
                    .to_string(),
            ));
            continue;
        }
        if c == '/' && chars.get(k + 1) == Some(&'*') {
            let (l0, col0) = (
                line,
                cleaned.rsplit('\n').next().map_or(0, |l| l.chars().count()) as u32 + 1,
            );
            let start = k + 2;
            k += 2;
            while !(chars.get(k) == Some(&'*') && chars.get(k + 1) == Some(&'/')) {
                if k >= chars.len() {
                    return Err(ParseError::new(
                        file,
                        l0,
                        col0,
                        "end of comment `*/`",
                        "end of input",
                    ));
                }
                if chars[k] == '\n' {
                    line += 1;
                    cleaned.push('\n');
                }
                k += 1;
            }
            let text: String = chars[start..k].iter().collect();
            comments.push((l0, line, text.trim().to_string()));
            k += 2;
            cleaned.push_str("  ");
            continue;
        }
        if c == '\n' {
            line += 1;
        }
        cleaned.push(c);
        k += 1;
    }
    let mut out = Vec::new();
    let mut prev = 0u32;
    for (i, text) in cleaned.split('\n').enumerate() {
        let ln = i as u32 + 1;
        if text.trim().is_empty() {
            continue;
        }
        let query = parse_at(text, file, ln, 1)?;
        let before = comments.iter().rev().find(|(s, e, _)| *s > prev && *e < ln);
        let same = comments.iter().find(|(s, _, _)| *s == ln);
        let comment = before.or(same).map(|c| c.2.clone());
        out.push(QueryItem {
            query,
            line: ln,
            comment,
        });
        prev = ln;
    }
    Ok(out)
}

/// Parses one query.
pub fn parse_query(src: &str, file: &str) -> Result<Query, ParseError> {
    parse_at(src, file, 1, 1)
}

fn parse_at(src: &str, file: &str, line: u32, col: u32) -> Result<Query, ParseError> {
    let mut typedefs = crate::xta::parser::Known::default();
    let mut p = Parser::new(src, file, line, col, &mut typedefs)?;
    let q = p.query()?;
    p.expect_eof()?;
    Ok(q)
}

impl Parser<'_> {
    /// Refusals of the query languages keen does not check.
    fn refuse_unsupported_query(&self) -> Result<(), ParseError> {
        let next = |k: usize| self.peek_at(k);
        let message = match (self.peek(), next(1), next(2)) {
            (Tok::Ident(w), _, _) if w == "simulate" => {
                "simulation queries (simulate) are not supported (statistical model checking)"
            }
            (Tok::Ident(w), Some(Tok::Punct("[" | "(")), _) if w == "Pr" => {
                "probability queries (Pr) are not supported (statistical model checking)"
            }
            (Tok::Ident(w), Some(Tok::Punct("[")), Some(Tok::Punct("<=" | "<" | "#")))
                if w == "E" =>
            {
                "expectation queries (E[<=…]) are not supported (statistical model checking)"
            }
            (Tok::Ident(w), Some(Tok::Punct(":" | "{")), _) if w == "sup" || w == "inf" => {
                "sup/inf queries are not supported"
            }
            (Tok::Ident(w), Some(Tok::Punct(":")), _) if w == "sat" => {
                "scenario queries (sat:) are not supported (LSC)"
            }
            (Tok::Ident(w), _, _)
                if matches!(w.as_str(), "saveStrategy" | "loadStrategy" | "strategy") =>
            {
                "strategy queries (saveStrategy, loadStrategy, strategy) are not supported"
            }
            (Tok::Ident(w), Some(Tok::Punct("[")), _) if w == "minE" || w == "maxE" => {
                "optimisation queries (minE, maxE) are not supported (statistical model checking)"
            }
            _ => return Ok(()),
        };
        Err(self.unsupported(message))
    }

    fn query(&mut self) -> Result<Query, ParseError> {
        self.refuse_unsupported_query()?;
        if self.eat_word("control") {
            self.expect_punct(":")?;
            let objective = self.objective()?;
            return Ok(Query::Control {
                objective,
                time_optimal: None,
            });
        }
        if self.eat_word("control_t") {
            self.expect_punct("*")?;
            let mut args = Vec::new();
            if self.eat_punct("(") {
                loop {
                    if args.len() == 2 {
                        return Err(self.error("`)`: `control_t*` takes at most two arguments"));
                    }
                    args.push(self.assign()?);
                    if self.eat_punct(")") {
                        break;
                    }
                    self.expect_punct(",")?;
                }
            }
            self.expect_punct(":")?;
            let objective = self.objective()?;
            return Ok(Query::Control {
                objective,
                time_optimal: Some(args),
            });
        }
        if self.is_word("E") || self.is_word("A") {
            let exists = self.is_word("E");
            self.bump();
            if self.eat_punct("<") {
                self.expect_punct(">")?;
                let f = self.expr()?;
                return Ok(if exists {
                    Query::Reachable(f)
                } else {
                    Query::Inevitable(f)
                });
            }
            if self.eat_punct("[") {
                self.expect_punct("]")?;
                let f = self.expr()?;
                return Ok(if exists {
                    Query::Potentially(f)
                } else {
                    Query::Invariant(f)
                });
            }
            return Err(self.error("`<>` or `[]`"));
        }
        let f = self.expr()?;
        if self.eat_punct("-->") {
            let g = self.expr()?;
            return Ok(Query::LeadsTo(f, g));
        }
        Err(self.error("`-->`, or a query starting with `E`, `A`, `control:` or `control_t*`"))
    }

    fn objective(&mut self) -> Result<ControlObjective, ParseError> {
        self.expect_word("A")?;
        if self.eat_punct("<") {
            self.expect_punct(">")?;
            return Ok(ControlObjective::Reach(self.expr()?));
        }
        self.expect_punct("[")?;
        if self.eat_punct("]") {
            return Ok(ControlObjective::Safety(self.expr()?));
        }
        let f = self.expr()?;
        let weak = if self.eat_word("U") {
            false
        } else if self.eat_word("W") {
            true
        } else {
            return Err(self.error("`U` or `W`"));
        };
        let g = self.expr()?;
        self.expect_punct("]")?;
        Ok(if weak {
            ControlObjective::WeakUntil(f, g)
        } else {
            ControlObjective::Until(f, g)
        })
    }
}

impl fmt::Display for ControlObjective {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlObjective::Reach(g) => write!(f, "A<> {g}"),
            ControlObjective::Until(a, b) => {
                write!(f, "A[ {} U {} ]", paren_open(a), paren_open(b))
            }
            ControlObjective::WeakUntil(a, b) => {
                write!(f, "A[ {} W {} ]", paren_open(a), paren_open(b))
            }
            ControlObjective::Safety(g) => write!(f, "A[] {g}"),
        }
    }
}

/// An operand of `U` / `W` / `-->`, parenthesised if it could swallow what follows.
fn paren_open(e: &Expr) -> String {
    match e {
        Expr::Quant(..) => format!("({e})"),
        _ => e.to_string(),
    }
}

impl fmt::Display for Query {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Query::Reachable(g) => write!(f, "E<> {g}"),
            Query::Invariant(g) => write!(f, "A[] {g}"),
            Query::Inevitable(g) => write!(f, "A<> {g}"),
            Query::Potentially(g) => write!(f, "E[] {g}"),
            Query::LeadsTo(a, b) => write!(f, "{} --> {b}", paren_open(a)),
            Query::Control {
                objective,
                time_optimal: None,
            } => write!(f, "control: {objective}"),
            Query::Control {
                objective,
                time_optimal: Some(args),
            } => {
                if args.is_empty() {
                    write!(f, "control_t*: {objective}")
                } else {
                    write!(
                        f,
                        "control_t*({}): {objective}",
                        crate::model::comma_list(args)
                    )
                }
            }
        }
    }
}

/// Prints queries as a `.q` file, each comment on the lines before its query (`//`, or `/* */`
/// for a multi-line comment; `*/` inside one is split as `* /`, the only change printing makes).
pub fn print(items: &[QueryItem]) -> String {
    let mut out = String::new();
    for q in items {
        match &q.comment {
            Some(c) if c.contains('\n') => {
                out.push_str(&format!("/* {} */\n", c.replace("*/", "* /")))
            }
            Some(c) => out.push_str(&format!("// {c}\n")),
            None => {}
        }
        out.push_str(&format!("{}\n", q.query));
    }
    out
}

/// A literal of a formula in disjunctive normal form.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Literal {
    Clock(ClockConstraint),
    /// `deadlock` (`true`) or `not deadlock` (`false`).
    Deadlock(bool),
}

#[derive(Clone, Debug, PartialEq, Eq)]
enum Node {
    /// A clock-free condition (integers and locations).
    Int(CExpr),
    Clock(ClockAtom),
    Deadlock,
    Not(Box<Node>),
    And(Vec<Node>),
    Or(Vec<Node>),
}

/// A compiled state formula.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Formula {
    node: Node,
}

/// Upper limit on the clauses of [`Formula::dnf`].
const MAX_DNF: usize = 10_000;

impl Formula {
    /// Resolves `e` against `net`: global names, `P.x`, `P.loc`, `P(1).loc`, `deadlock`.
    pub fn compile(net: &Network, e: &Expr) -> Result<Formula, ModelError> {
        let c = Compiler::for_queries(net);
        let e = qualify(&c, net, e)?;
        Ok(Formula {
            node: node(&c, &e)?,
        })
    }

    /// Whether the formula mentions clocks or `deadlock` (otherwise [`Formula::eval`] decides it).
    pub fn depends_on_clocks(&self) -> bool {
        fn walk(n: &Node) -> bool {
            match n {
                Node::Int(_) => false,
                Node::Clock(_) | Node::Deadlock => true,
                Node::Not(a) => walk(a),
                Node::And(v) | Node::Or(v) => v.iter().any(walk),
            }
        }
        walk(&self.node)
    }

    /// Whether the formula mentions `deadlock`.
    pub fn mentions_deadlock(&self) -> bool {
        fn walk(n: &Node) -> bool {
            match n {
                Node::Deadlock => true,
                Node::Int(_) | Node::Clock(_) => false,
                Node::Not(a) => walk(a),
                Node::And(v) | Node::Or(v) => v.iter().any(walk),
            }
        }
        walk(&self.node)
    }

    /// Evaluates the formula at a concrete state: `clock_holds` decides clock constraints,
    /// `deadlock` says whether the state is a deadlock.
    pub fn eval(
        &self,
        s: &DiscreteState,
        clock_holds: &mut dyn FnMut(&ClockConstraint) -> bool,
        deadlock: bool,
    ) -> Result<bool, EvalError> {
        fn walk(
            n: &Node,
            s: &DiscreteState,
            ch: &mut dyn FnMut(&ClockConstraint) -> bool,
            dl: bool,
        ) -> Result<bool, EvalError> {
            let err = |kind| EvalError {
                kind,
                site: Site::Query,
            };
            Ok(match n {
                Node::Int(e) => e.eval(&s.vars, &s.locs).map_err(err)? != 0,
                Node::Clock(a) => {
                    let bound = a.bound.eval(&s.vars, &s.locs).map_err(err)?;
                    ch(&ClockConstraint {
                        i: a.i,
                        j: a.j,
                        bound,
                        strict: a.strict,
                    })
                }
                Node::Deadlock => dl,
                Node::Not(a) => !walk(a, s, ch, dl)?,
                Node::And(v) => {
                    for x in v {
                        if !walk(x, s, ch, dl)? {
                            return Ok(false);
                        }
                    }
                    true
                }
                Node::Or(v) => {
                    for x in v {
                        if walk(x, s, ch, dl)? {
                            return Ok(true);
                        }
                    }
                    false
                }
            })
        }
        walk(&self.node, s, clock_holds, deadlock)
    }

    /// The formula in discrete state `s` as a disjunction of conjunctions of literals: `[]` is
    /// false, `[[]]` is true. Integer conditions are decided in `s`; negations are pushed into
    /// clock constraints (`¬(x_i - x_j < c)` is `x_j - x_i ≤ -c`).
    pub fn dnf(&self, s: &DiscreteState) -> Result<Vec<Vec<Literal>>, EvalError> {
        fn walk(n: &Node, s: &DiscreteState, neg: bool) -> Result<Vec<Vec<Literal>>, EvalError> {
            let err = |kind| EvalError {
                kind,
                site: Site::Query,
            };
            let truth = |b: bool| if b { vec![vec![]] } else { vec![] };
            Ok(match n {
                Node::Int(e) => truth((e.eval(&s.vars, &s.locs).map_err(err)? != 0) != neg),
                Node::Clock(a) => {
                    let bound = a.bound.eval(&s.vars, &s.locs).map_err(err)?;
                    let c = if neg {
                        let nb = bound
                            .checked_neg()
                            .ok_or(err(crate::model::EvalErrorKind::Overflow))?;
                        ClockConstraint {
                            i: a.j,
                            j: a.i,
                            bound: nb,
                            strict: !a.strict,
                        }
                    } else {
                        ClockConstraint {
                            i: a.i,
                            j: a.j,
                            bound,
                            strict: a.strict,
                        }
                    };
                    vec![vec![Literal::Clock(c)]]
                }
                Node::Deadlock => vec![vec![Literal::Deadlock(!neg)]],
                Node::Not(a) => walk(a, s, !neg)?,
                Node::And(v) | Node::Or(v) => {
                    let conj = matches!(n, Node::And(_)) != neg;
                    if conj {
                        let mut acc: Vec<Vec<Literal>> = vec![vec![]];
                        for x in v {
                            let d = walk(x, s, neg)?;
                            let mut next = Vec::new();
                            for a in &acc {
                                for b in &d {
                                    let mut c = a.clone();
                                    c.extend_from_slice(b);
                                    next.push(c);
                                }
                            }
                            if next.len() > MAX_DNF {
                                return Err(EvalError {
                                    kind: crate::model::EvalErrorKind::Overflow,
                                    site: Site::Other(
                                        "query formula too large in normal form".into(),
                                    ),
                                });
                            }
                            acc = next;
                        }
                        acc
                    } else {
                        let mut acc = Vec::new();
                        for x in v {
                            acc.extend(walk(x, s, neg)?);
                        }
                        acc
                    }
                }
            })
        }
        walk(&self.node, s, false)
    }

    /// Adds the formula's clock constants to `bounds` (extrapolation must keep them exact).
    pub fn add_clock_bounds(&self, net: &Network, bounds: &mut ClockBounds) {
        fn walk(n: &Node, r: &[(i64, i64)], b: &mut ClockBounds) {
            match n {
                Node::Clock(a) => {
                    // Negation swaps the roles of the clocks: count both directions.
                    b.add_atom(a, r);
                    b.add_atom(
                        &ClockAtom {
                            i: a.j,
                            j: a.i,
                            bound: CExpr::Unary(UnOp::Neg, Box::new(a.bound.clone())),
                            strict: !a.strict,
                        },
                        r,
                    );
                }
                Node::Not(x) => walk(x, r, b),
                Node::And(v) | Node::Or(v) => v.iter().for_each(|x| walk(x, r, b)),
                Node::Int(_) | Node::Deadlock => {}
            }
        }
        walk(&self.node, net.var_ranges(), bounds)
    }
}

/// Rewrites `P.x` / `P(1).x` into the qualified names [`Compiler::for_queries`] binds.
fn qualify(c: &Compiler, net: &Network, e: &Expr) -> Result<Expr, ModelError> {
    // The common recursive arms stay in this small frame; formulas may be deep.
    match e {
        Expr::Binary(op, a, b) => {
            let a = qualify(c, net, a)?;
            let b = qualify(c, net, b)?;
            Ok(Expr::bin(*op, a, b))
        }
        Expr::Unary(op, a) => Ok(Expr::Unary(*op, Box::new(qualify(c, net, a)?))),
        _ => qualify_other(c, net, e),
    }
}

#[inline(never)]
fn qualify_other(c: &Compiler, net: &Network, e: &Expr) -> Result<Expr, ModelError> {
    let q = |x: &Expr| qualify(c, net, x).map(Box::new);
    Ok(match e {
        Expr::Dot(..) if c.flat_field(e).is_some() => {
            return qualify(c, net, &c.flat_field(e).expect("checked"));
        }
        Expr::Dot(p, field) => {
            let pname = match &**p {
                Expr::Ident(n) => n.clone(),
                // `P.s.a`: a field of a struct variable of a process.
                Expr::Dot(..) => match qualify(c, net, p)? {
                    Expr::Ident(n) => n,
                    _ => {
                        return Err(ModelError::Invalid {
                            context: "query".into(),
                            message: format!("`{e}`: expected a struct variable before `.`"),
                        })
                    }
                },
                Expr::Call(n, args) => {
                    let vals = args
                        .iter()
                        .map(|a| c.constant(a))
                        .collect::<Result<Vec<_>, _>>()?;
                    format!(
                        "{n}({})",
                        vals.iter()
                            .map(|v| v.to_string())
                            .collect::<Vec<_>>()
                            .join(",")
                    )
                }
                _ => {
                    return Err(ModelError::Invalid {
                        context: "query".into(),
                        message: format!("`{e}`: expected a process name before `.`"),
                    })
                }
            };
            let is_struct = matches!(
                c.lookup(&pname),
                Some(crate::model::compile::Entity::Struct)
            );
            if !is_struct && net.process_by_name(&pname).is_none() {
                return Err(ModelError::Undeclared {
                    context: "query".into(),
                    name: pname,
                });
            }
            Expr::Ident(format!("{pname}.{field}"))
        }
        Expr::Call(n, _) => {
            return Err(ModelError::Invalid {
                context: "query".into(),
                message: format!(
                    "`{e}`: function calls are not supported (process `{n}(…)` needs `.location`)"
                ),
            })
        }
        Expr::Int(_) | Expr::Bool(_) | Expr::Ident(_) | Expr::Deadlock => e.clone(),
        Expr::Index(a, i) => Expr::Index(q(a)?, q(i)?),
        Expr::Unary(op, a) => Expr::Unary(*op, q(a)?),
        Expr::Binary(op, a, b) => Expr::Binary(*op, q(a)?, q(b)?),
        Expr::Cond(a, b, d) => Expr::Cond(q(a)?, q(b)?, q(d)?),
        Expr::Assign(op, a, b) => Expr::Assign(*op, q(a)?, q(b)?),
        Expr::IncDec(k, a) => Expr::IncDec(*k, q(a)?),
        // Expanded here, since process arguments such as `P(i)` must become constants.
        Expr::Quant(k, n, t, b) => {
            let (lo, hi) = c.int_range(t)?;
            let (op, unit) = match k {
                Quantifier::Forall => (BinOp::And, Expr::Bool(true)),
                Quantifier::Exists => (BinOp::Or, Expr::Bool(false)),
                Quantifier::Sum => (BinOp::Add, Expr::Int(0)),
            };
            let mut parts = Vec::new();
            for v in lo..=hi {
                c.spend()?;
                parts.push(qualify(c, net, &substitute(b, n, v))?);
            }
            balanced(parts, unit, &|l, r| Expr::bin(op, l, r))
        }
    })
}

fn node(c: &Compiler, e: &Expr) -> Result<Node, ModelError> {
    let clocky = |x: &Expr| -> Result<bool, ModelError> {
        Ok(matches!(x, Expr::Deadlock) || contains_deadlock(x) || c.mentions_clock(x)?)
    };
    if !clocky(e)? {
        return Ok(Node::Int(c.int_expr(e)?));
    }
    Ok(match e {
        Expr::Deadlock => Node::Deadlock,
        Expr::Unary(UnOp::Not, a) => Node::Not(Box::new(node(c, a)?)),
        Expr::Binary(BinOp::And, a, b) => Node::And(vec![node(c, a)?, node(c, b)?]),
        Expr::Binary(BinOp::Or, a, b) => Node::Or(vec![node(c, a)?, node(c, b)?]),
        Expr::Binary(BinOp::Imply, a, b) => {
            Node::Or(vec![Node::Not(Box::new(node(c, a)?)), node(c, b)?])
        }
        Expr::Quant(q, name, ty, body) => {
            let (lo, hi) = c.int_range(ty)?;
            let parts = (lo..=hi)
                .map(|v| node(c, &substitute(body, name, v)))
                .collect::<Result<Vec<_>, _>>()?;
            match q {
                Quantifier::Forall => Node::And(parts),
                Quantifier::Exists => Node::Or(parts),
                // Sums are expanded by `qualify`, so none is left here.
                Quantifier::Sum => {
                    return Err(ModelError::Invalid {
                        context: "query".into(),
                        message: format!("`sum` over clocks in `{e}`"),
                    })
                }
            }
        }
        _ if contains_deadlock(e) => {
            return Err(ModelError::Invalid {
                context: "query".into(),
                message: format!("`deadlock` must be used as a condition, in `{e}`"),
            })
        }
        _ => {
            let atoms = c.clock_atoms(e)?;
            if atoms.len() == 1 {
                Node::Clock(atoms.into_iter().next().expect("one atom"))
            } else {
                Node::And(atoms.into_iter().map(Node::Clock).collect())
            }
        }
    })
}

fn contains_deadlock(e: &Expr) -> bool {
    match e {
        Expr::Deadlock => true,
        Expr::Int(_) | Expr::Bool(_) | Expr::Ident(_) => false,
        Expr::Index(a, b) | Expr::Binary(_, a, b) | Expr::Assign(_, a, b) => {
            contains_deadlock(a) || contains_deadlock(b)
        }
        Expr::Unary(_, a) | Expr::IncDec(_, a) | Expr::Dot(a, _) | Expr::Quant(_, _, _, a) => {
            contains_deadlock(a)
        }
        Expr::Cond(a, b, c) => contains_deadlock(a) || contains_deadlock(b) || contains_deadlock(c),
        Expr::Call(_, args) => args.iter().any(contains_deadlock),
    }
}

impl ClockConstraint {
    /// Whether `x_i - x_j ≺ bound` holds for clock values `clocks` (same unit as `bound`×`scale`).
    pub fn holds_scaled(&self, clocks: &[i64], scale: i64) -> bool {
        let d = i128::from(clocks[self.i.index()]) - i128::from(clocks[self.j.index()]);
        let b = i128::from(self.bound) * i128::from(scale);
        if self.strict {
            d < b
        } else {
            d <= b
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_queries_parse_and_print() {
        for q in [
            "control: A<> pm.finish",
            "control: A[ !bad U goal ]",
            "control: A[] x <= 3",
            "control_t*(10, 2): A<> done",
            "control_t*: A<> done",
            "E<> P(1).cs && P(2).cs",
            "A[] not deadlock",
            "p --> q",
        ] {
            let parsed = parse_query(q, "q").unwrap();
            let again = parse_query(&parsed.to_string(), "q").unwrap();
            assert_eq!(parsed, again, "{q}");
        }
    }

    #[test]
    fn comments_attach_to_the_next_query() {
        let qs = parse(
            "/* first */\nE<> a\n\n// second\nA[] b // trailing\n",
            "f.q",
        )
        .unwrap();
        assert_eq!(qs.len(), 2);
        assert_eq!(qs[0].comment.as_deref(), Some("first"));
        assert_eq!(qs[1].comment.as_deref(), Some("second"));
        assert_eq!(qs[1].line, 5);
    }

    #[test]
    fn errors_have_positions() {
        let e = parse("E<> a\nE<> (b", "f.q").unwrap_err();
        assert_eq!((e.line, e.col), (2, 7));
    }
}
