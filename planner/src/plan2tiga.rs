//! The plan text format of the plan2tiga tool: import ([`parse`]) and export ([`export`]).
//!
//! ```text
//! horizon = 350
//! plan {
//!   timelines {
//!     pm {
//!       token 1 { earth [10,20] [10,20] }              # end window, duration
//!       token 8 uncontrollable { comm(3) [260,300] [30,50] }
//!     }
//!   }
//!   relations { pm 5 end_before_start [0,50] pm 8   pm 1 starts_before [0,0] 0 }
//! }
//! observation { timelines { gv { token 1 { visible [60,100] [60,100] } } } }
//! ```
//!
//! Meaning, as in plan2tiga's own `.xta` output: a timeline starts at the origin, each token
//! starts where the previous one ends, in the order of the file; the first interval is the
//! token's **end** window (absolute), the second its **duration**. Tokens are `controllable`
//! unless tagged `uncontrollable`. Every token of the `observation` section is uncontrollable
//! and nature's: its end is a contingent time point with a contingent link from the origin over
//! its end window (DESIGN §4); its duration is kept in the token but is not a link. Token
//! numbers are labels local to the file, and may be omitted (`token { … }`, the first
//! examples): the token is then numbered by its place on its timeline, from 1. References are
//! `timeline number`, and `0` in place of `timeline number` is the origin (a pseudo token whose
//! start and end are both time 0). `#` starts a comment; `infty`, `inf`, `INF`, `+INF` are +∞.
//! Keywords and relation names are case-insensitive (PLATINUm writes `MEETS`, `DURING`).
//!
//! A **gap entry** `unallocated N { [e1,e2] [d1,d2] }` (PLATINUm's `UnallocatedTokenDescription`;
//! also `token N unallocated { … }` without a value) is a stretch of the timeline whose value is
//! left open: a controllable token of value [`GAP_VALUE`], its duration `[0, +∞]` when omitted
//! (plan2tiga puts no clock bound on it). The tag `unallocated` on a token with a value changes
//! nothing. The plan follows PLATINUm's coverage rule (`complete_timelines: false`): a
//! timeline's last token need not end at the horizon.
//!
//! Relations `A rel bounds B` (s, e: start, end; omitted bounds are `[0, +∞]`):
//!
//! | relation | constraints |
//! |---|---|
//! | `start_before_start [l,u]`, `starts_before [l,u]` | `B.s − A.s ∈ [l,u]` |
//! | `start_before_end [l,u]` | `B.e − A.s ∈ [l,u]` |
//! | `end_before_start [l,u]`, `before [l,u]` | `B.s − A.e ∈ [l,u]` |
//! | `end_before_end [l,u]` | `B.e − A.e ∈ [l,u]` |
//! | `after [l,u]` | `A.s − B.e ∈ [l,u]` |
//! | `meets` / `met_by` (or `[0,0]`) | `B.s − A.e = 0 / A.s − B.e = 0` |
//! | `starts_at` | `B.s − A.s = 0` |
//! | `during [a,b] [c,d]` | `A.s − B.s ∈ [a,b], B.e − A.e ∈ [c,d]` |
//! | `contains [a,b] [c,d]` | `B.s − A.s ∈ [a,b], A.e − B.e ∈ [c,d]` |
//! | `starts_during [a,b] [c,d]` | `A.s − B.s ∈ [a,b], B.e − A.s ∈ [c,d]` |
//! | `ends_during [a,b] [c,d]` | `A.e − B.s ∈ [a,b], B.e − A.e ∈ [c,d]` |
//! | `equals` (or `[0,0] [0,0]`) | `B.s − A.s = 0, B.e − A.e = 0` |
//!
//! The export writes every relation as one of the four primitive `x_before_y` forms, and
//! numbers tokens by their global [`TokenId`].

use std::collections::HashMap;
use std::fmt::Write as _;

use thiserror::Error;

use crate::plan::{
    plan2tiga_bound, ContingentLink, Controllability, Endpoint, ParamValue, Plan, Relation,
    RequirementLink, TimePoint, TimePointId, Timeline, Token, TokenId, TokenRef, TokenRole,
};
use crate::time::{Bound, Interval};

/// The value of a token read from a gap entry (`unallocated N { end [duration] }`): PLATINUm
/// leaves the value of that stretch of the timeline unallocated; no domain declares it, so the
/// validator reports such a token as a value the domain does not have.
pub const GAP_VALUE: &str = "unallocated";

/// An error in a plan2tiga text, with its 1-based line and column.
#[derive(Debug, Error, PartialEq, Eq)]
#[error("{line}:{col}: {message}")]
pub struct ParseError {
    /// Line (1-based).
    pub line: usize,
    /// Column (1-based, in characters).
    pub col: usize,
    /// What was wrong and what was expected.
    pub message: String,
}

/// A plan that cannot be written in plan2tiga text.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum ExportError {
    /// plan2tiga has no syntax for an open parameter.
    #[error("token {token} ({value}) has an unbound parameter {param}; plan2tiga needs bound parameters")]
    OpenParameter {
        /// Token id.
        token: u32,
        /// Its value.
        value: String,
        /// The open parameter.
        param: String,
    },
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    Number(String),
    Punct(char),
    Eof,
}

struct Lexer {
    toks: Vec<(Tok, usize, usize)>,
    pos: usize,
}

fn lex(text: &str) -> Result<Lexer, ParseError> {
    let chars: Vec<char> = text.chars().collect();
    let (mut i, mut line, mut col) = (0usize, 1usize, 1usize);
    let mut toks = Vec::new();
    while i < chars.len() {
        let c = chars[i];
        let (l0, c0) = (line, col);
        let advance = |i: &mut usize, line: &mut usize, col: &mut usize| {
            if chars[*i] == '\n' {
                *line += 1;
                *col = 1;
            } else {
                *col += 1;
            }
            *i += 1;
        };
        if c.is_whitespace() {
            advance(&mut i, &mut line, &mut col);
        } else if c == '#' {
            while i < chars.len() && chars[i] != '\n' {
                advance(&mut i, &mut line, &mut col);
            }
        } else if "{}()[],=".contains(c) {
            toks.push((Tok::Punct(c), l0, c0));
            advance(&mut i, &mut line, &mut col);
        } else if c.is_ascii_digit()
            || ((c == '-' || c == '+')
                && i + 1 < chars.len()
                && (chars[i + 1].is_ascii_alphanumeric()))
        {
            let mut s = String::new();
            s.push(c);
            advance(&mut i, &mut line, &mut col);
            let word = |ch: char| ch.is_ascii_alphanumeric() || ch == '_' || ch == '.';
            while i < chars.len() && word(chars[i]) {
                s.push(chars[i]);
                advance(&mut i, &mut line, &mut col);
            }
            let body = s.trim_start_matches(['-', '+']);
            if body.chars().next().is_some_and(|ch| ch.is_ascii_digit()) {
                toks.push((Tok::Number(s), l0, c0));
            } else {
                toks.push((Tok::Ident(s), l0, c0));
            }
        } else if c.is_alphabetic() || c == '_' {
            let mut s = String::new();
            while i < chars.len()
                && (chars[i].is_alphanumeric() || chars[i] == '_' || chars[i] == '-')
            {
                s.push(chars[i]);
                advance(&mut i, &mut line, &mut col);
            }
            toks.push((Tok::Ident(s), l0, c0));
        } else {
            return Err(ParseError {
                line: l0,
                col: c0,
                message: format!("unexpected character {c:?}"),
            });
        }
    }
    toks.push((Tok::Eof, line, col));
    Ok(Lexer { toks, pos: 0 })
}

impl Lexer {
    fn peek(&self) -> &Tok {
        &self.toks[self.pos].0
    }
    fn err<T>(&self, msg: impl Into<String>) -> Result<T, ParseError> {
        let (t, line, col) = &self.toks[self.pos];
        let found = match t {
            Tok::Ident(s) | Tok::Number(s) => format!("`{s}`"),
            Tok::Punct(c) => format!("`{c}`"),
            Tok::Eof => "end of file".into(),
        };
        Err(ParseError {
            line: *line,
            col: *col,
            message: format!("expected {}, found {found}", msg.into()),
        })
    }
    fn next(&mut self) -> Tok {
        let t = self.toks[self.pos].0.clone();
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
        t
    }
    fn punct(&mut self, c: char) -> Result<(), ParseError> {
        if *self.peek() == Tok::Punct(c) {
            self.next();
            Ok(())
        } else {
            self.err(format!("`{c}`"))
        }
    }
    fn is_punct(&self, c: char) -> bool {
        *self.peek() == Tok::Punct(c)
    }
    fn keyword(&mut self, k: &str) -> Result<(), ParseError> {
        match self.peek() {
            Tok::Ident(s) if s.eq_ignore_ascii_case(k) => {
                self.next();
                Ok(())
            }
            _ => self.err(format!("`{k}`")),
        }
    }
    fn is_keyword(&self, k: &str) -> bool {
        matches!(self.peek(), Tok::Ident(s) if s.eq_ignore_ascii_case(k))
    }
    fn ident(&mut self, what: &str) -> Result<String, ParseError> {
        match self.peek().clone() {
            Tok::Ident(s) => {
                self.next();
                Ok(s)
            }
            _ => self.err(what),
        }
    }
    fn integer(&mut self, what: &str) -> Result<i64, ParseError> {
        match self.peek().clone() {
            Tok::Number(s) => match s.parse::<i64>() {
                Ok(v) => {
                    self.next();
                    Ok(v)
                }
                Err(_) => self.err(format!("{what} (an integer that fits in 64 bits)")),
            },
            _ => self.err(what),
        }
    }
    fn bound(&mut self) -> Result<Bound, ParseError> {
        match self.peek().clone() {
            Tok::Ident(s) if is_infinity(&s) => {
                self.next();
                Ok(if s.starts_with('-') {
                    Bound::NegInf
                } else {
                    Bound::PosInf
                })
            }
            Tok::Number(_) => Ok(Bound::Finite(self.integer("a bound")?)),
            _ => self.err("a bound (an integer or `infty`)"),
        }
    }
    fn interval(&mut self) -> Result<Interval, ParseError> {
        self.punct('[')?;
        let lo = self.bound()?;
        self.punct(',')?;
        let hi = self.bound()?;
        self.punct(']')?;
        Ok(Interval::new(lo, hi))
    }
}

fn is_infinity(s: &str) -> bool {
    let b = s.trim_start_matches(['+', '-']).to_ascii_lowercase();
    b == "infty" || b == "inf"
}

struct RawToken {
    number: i64,
    line: usize,
    col: usize,
    uncontrollable: bool,
    value: String,
    args: Vec<String>,
    end: Interval,
    duration: Interval,
}

struct RawTimeline {
    name: String,
    tokens: Vec<RawToken>,
}

struct RawRef {
    target: Option<(String, i64)>,
    line: usize,
    col: usize,
}

struct RawRelation {
    from: RawRef,
    name: String,
    bounds: Vec<Interval>,
    to: RawRef,
    line: usize,
    col: usize,
}

fn timelines(lx: &mut Lexer, rels: &mut Vec<RawRelation>) -> Result<Vec<RawTimeline>, ParseError> {
    lx.punct('{')?;
    let mut tls = Vec::new();
    while lx.is_keyword("timelines") || lx.is_keyword("relations") {
        if lx.is_keyword("timelines") {
            lx.next();
            lx.punct('{')?;
            while !lx.is_punct('}') {
                let name = lx.ident("a timeline name or `}`")?;
                lx.punct('{')?;
                let mut tokens = Vec::new();
                while !lx.is_punct('}') {
                    let (line, col) = (lx.toks[lx.pos].1, lx.toks[lx.pos].2);
                    // `unallocated N { … }` is PLATINUm's gap entry (UnallocatedTokenDescription).
                    let mut gap = lx.is_keyword("unallocated");
                    if !gap && !lx.is_keyword("token") {
                        return lx.err("`token`, `unallocated` or `}`");
                    }
                    lx.next();
                    // The first examples number tokens by their place on the timeline.
                    let number = if matches!(lx.peek(), Tok::Number(_)) {
                        lx.integer("a token number")?
                    } else {
                        tokens.len() as i64 + 1
                    };
                    let mut uncontrollable = false;
                    while let Tok::Ident(flag) = lx.peek().clone() {
                        match flag.as_str() {
                            "uncontrollable" => uncontrollable = true,
                            "controllable" => {}
                            "unallocated" => gap = true,
                            _ => {
                                return lx
                                    .err("`uncontrollable`, `controllable`, `unallocated` or `{`")
                            }
                        }
                        lx.next();
                    }
                    lx.punct('{')?;
                    let value = if gap && lx.is_punct('[') {
                        None
                    } else {
                        Some(lx.ident("a value name")?)
                    };
                    let mut args = Vec::new();
                    if value.is_some() && lx.is_punct('(') {
                        lx.next();
                        while !lx.is_punct(')') {
                            match lx.next() {
                                Tok::Ident(s) | Tok::Number(s) => args.push(s),
                                _ => {
                                    lx.pos -= 1;
                                    return lx.err("a parameter value");
                                }
                            }
                            if lx.is_punct(',') {
                                lx.next();
                            } else if !lx.is_punct(')') {
                                return lx.err("`,` or `)`");
                            }
                        }
                        lx.next();
                    }
                    let end = lx.interval()?;
                    // plan2tiga bounds a gap's duration only when one is given (the `.xta`
                    // of `sample-plan` has no clock bound for `unallocated 6 { [230,250] }`).
                    let duration = if value.is_none() && !lx.is_punct('[') {
                        Interval::NON_NEGATIVE
                    } else {
                        lx.interval()?
                    };
                    lx.punct('}')?;
                    let value = value.unwrap_or_else(|| GAP_VALUE.to_string());
                    tokens.push(RawToken {
                        number,
                        line,
                        col,
                        uncontrollable,
                        value,
                        args,
                        end,
                        duration,
                    });
                }
                lx.next();
                tls.push(RawTimeline { name, tokens });
            }
            lx.next();
        } else {
            lx.next();
            lx.punct('{')?;
            while !lx.is_punct('}') {
                let (line, col) = (lx.toks[lx.pos].1, lx.toks[lx.pos].2);
                let from = token_ref(lx)?;
                let name = lx.ident("a relation name")?;
                let mut bounds = Vec::new();
                while lx.is_punct('[') {
                    bounds.push(lx.interval()?);
                }
                let to = token_ref(lx)?;
                rels.push(RawRelation {
                    from,
                    name,
                    bounds,
                    to,
                    line,
                    col,
                });
            }
            lx.next();
        }
    }
    lx.punct('}')?;
    Ok(tls)
}

fn token_ref(lx: &mut Lexer) -> Result<RawRef, ParseError> {
    let (line, col) = (lx.toks[lx.pos].1, lx.toks[lx.pos].2);
    match lx.peek().clone() {
        Tok::Number(s) if s == "0" => {
            lx.next();
            Ok(RawRef {
                target: None,
                line,
                col,
            })
        }
        Tok::Ident(_) => {
            let tl = lx.ident("a timeline name")?;
            let n = lx.integer("a token number")?;
            Ok(RawRef {
                target: Some((tl, n)),
                line,
                col,
            })
        }
        _ => lx.err("`timeline number` or `0` (the origin)"),
    }
}

/// PLATINUm's first exporter (2016) listed a timeline's tokens sorted by their earliest start,
/// which is not their sequence when windows are wide, and wrote the sequence as `MEETS`
/// relations between the tokens of the timeline (later versions leave those out and list the
/// tokens in sequence). When a timeline's meets chain its tokens (each token meets at most one
/// and is met by at most one, no cycle), the chains give the order, each chain placed where
/// its first token is listed; otherwise the file's order stands and contradicting meets make
/// the network inconsistent, which the validator reports.
fn order_by_meets(tl: &mut RawTimeline, rels: &[RawRelation]) {
    let n = tl.tokens.len();
    let pos: HashMap<i64, usize> = tl
        .tokens
        .iter()
        .enumerate()
        .map(|(i, t)| (t.number, i))
        .collect();
    let on_tl = |r: &RawRef| match &r.target {
        Some((name, k)) if *name == tl.name => pos.get(k).copied(),
        _ => None,
    };
    let (mut next, mut prev) = (vec![None; n], vec![None; n]);
    for r in rels {
        let norm = r.name.to_ascii_lowercase();
        let (Some(x), Some(y)) = (on_tl(&r.from), on_tl(&r.to)) else {
            continue;
        };
        let (a, b) = match norm.as_str() {
            "meets" => (x, y),
            "met_by" => (y, x),
            _ => continue,
        };
        let clash = |slot: Option<usize>, v: usize| slot.is_some_and(|s| s != v);
        if a == b || clash(next[a], b) || clash(prev[b], a) {
            return;
        }
        next[a] = Some(b);
        prev[b] = Some(a);
    }
    let mut order = Vec::with_capacity(n);
    for head in (0..n).filter(|&i| prev[i].is_none()) {
        let mut at = Some(head);
        while let Some(i) = at {
            order.push(i);
            at = next[i];
        }
    }
    if order.len() != n {
        return; // a cycle of meets: no sequence to read
    }
    let mut slots: Vec<Option<RawToken>> = tl.tokens.drain(..).map(Some).collect();
    tl.tokens = order.into_iter().filter_map(|i| slots[i].take()).collect();
}

/// The primitive constraints of a named relation: `(from point, to point, bounds)` meaning
/// `to_token.to_point − from_token.from_point ∈ bounds`, where `false` marks A→B and `true` B→A.
type Prim = (bool, Endpoint, Endpoint, Interval);

fn relation_semantics(name: &str, bounds: &[Interval]) -> Result<Vec<Prim>, String> {
    use Endpoint::{End as E, Start as S};
    let norm = name.to_ascii_lowercase().replace('-', "_");
    let dflt = Interval::NON_NEGATIVE;
    let one = |b: &[Interval]| -> Result<Interval, String> {
        match b {
            [] => Ok(dflt),
            [i] => Ok(*i),
            _ => Err(format!(
                "relation `{name}` takes at most one interval, got {}",
                b.len()
            )),
        }
    };
    let two = |b: &[Interval]| -> Result<(Interval, Interval), String> {
        match b {
            [] => Ok((dflt, dflt)),
            [i, j] => Ok((*i, *j)),
            _ => Err(format!(
                "relation `{name}` takes zero or two intervals, got {}",
                b.len()
            )),
        }
    };
    // PLATINUm writes `MEETS [0, 0]` (the bounds of its temporal relation, which for meets,
    // met-by and equals are fixed at 0): a written `[0, 0]` says nothing more, any other
    // interval would contradict the relation's name.
    let zero = |b: &[Interval], most: usize| -> Result<(), String> {
        if b.len() > most {
            return Err(format!(
                "relation `{name}` takes at most {most} interval{}, got {}",
                if most == 1 { "" } else { "s" },
                b.len()
            ));
        }
        match b.iter().find(|i| **i != Interval::ZERO) {
            None => Ok(()),
            Some(i) => Err(format!(
                "relation `{name}` fixes its distance at [0, 0], got [{}, {}] (a distance in an \
                 interval is `before`, `start_before_start`, …)",
                plan2tiga_bound(i.lb),
                plan2tiga_bound(i.ub)
            )),
        }
    };
    // (reversed, point of A, point of B, bounds): not reversed means B.p − A.q.
    Ok(match norm.as_str() {
        "start_before_start" | "starts_before" => vec![(false, S, S, one(bounds)?)],
        "start_before_end" => vec![(false, S, E, one(bounds)?)],
        "end_before_start" | "before" => vec![(false, E, S, one(bounds)?)],
        "end_before_end" => vec![(false, E, E, one(bounds)?)],
        "after" => vec![(true, S, E, one(bounds)?)],
        "meets" => {
            zero(bounds, 1)?;
            vec![(false, E, S, Interval::ZERO)]
        }
        "met_by" => {
            zero(bounds, 1)?;
            vec![(true, S, E, Interval::ZERO)]
        }
        "starts_at" => {
            zero(bounds, 1)?;
            vec![(false, S, S, Interval::ZERO)]
        }
        "during" => {
            let (a, b) = two(bounds)?;
            vec![(true, S, S, a), (false, E, E, b)]
        }
        "contains" => {
            let (a, b) = two(bounds)?;
            vec![(false, S, S, a), (true, E, E, b)]
        }
        // As PLATINUm's protocol writes them (StartsDuring/EndsDuringRelationProtocolDescriptor):
        // `A starts_during [a,b] [c,d] B` is `B start_before_start [a,b] A` and
        // `A start_before_end [c,d] B`; `A ends_during [a,b] [c,d] B` is
        // `B start_before_end [a,b] A` and `A end_before_end [c,d] B`.
        "starts_during" => {
            let (a, b) = two(bounds)?;
            vec![(true, S, S, a), (false, S, E, b)]
        }
        "ends_during" => {
            let (a, b) = two(bounds)?;
            vec![(true, E, S, a), (false, E, E, b)]
        }
        "equals" => {
            zero(bounds, 2)?;
            vec![(false, S, S, Interval::ZERO), (false, E, E, Interval::ZERO)]
        }
        _ => {
            return Err(format!(
                "unknown relation `{name}` (known: start_before_start, starts_before, start_before_end, \
                 end_before_start, before, end_before_end, after, meets, met_by, starts_at, during, contains, \
                 starts_during, ends_during, equals)"
            ))
        }
    })
}

/// Parse a plan2tiga plan text into a [`Plan`] (see the module documentation for its meaning).
pub fn parse(text: &str) -> Result<Plan, ParseError> {
    let mut lx = lex(text)?;
    let mut horizon = None;
    if lx.is_keyword("horizon") {
        lx.next();
        lx.punct('=')?;
        horizon = Some(lx.integer("the horizon")?);
    }
    let mut rels = Vec::new();
    lx.keyword("plan")?;
    let mut planned = timelines(&mut lx, &mut rels)?;
    let mut observed = Vec::new();
    if lx.is_keyword("observation") {
        lx.next();
        observed = timelines(&mut lx, &mut rels)?;
    }
    if *lx.peek() != Tok::Eof {
        return lx.err("`observation` or end of file");
    }
    for tl in &mut planned {
        order_by_meets(tl, &rels);
    }
    let horizon = horizon.unwrap_or_else(|| {
        planned
            .iter()
            .chain(&observed)
            .flat_map(|t| &t.tokens)
            .filter_map(|t| t.end.ub.as_finite().or(t.end.lb.as_finite()))
            .max()
            .unwrap_or(0)
    });
    let mut plan = Plan::new(0, horizon);
    // PLATINUm writes these plans, under its rule: a timeline's tail is open (the last token
    // need not end at the horizon).
    plan.complete_timelines = false;
    let mut index: HashMap<(String, i64), TokenId> = HashMap::new();
    let mut next_id = 0u32;
    for (external, raw) in planned
        .into_iter()
        .map(|t| (false, t))
        .chain(observed.into_iter().map(|t| (true, t)))
    {
        let start = add_point(&mut plan, format!("{}.start", raw.name), false);
        plan.network.requirements.push(RequirementLink {
            from: TimePointId::ORIGIN,
            to: start,
            bounds: Interval::ZERO,
        });
        let mut prev_end = start;
        let mut prev_window = Interval::ZERO;
        let mut tokens = Vec::new();
        for rt in raw.tokens {
            let id = TokenId(next_id);
            next_id += 1;
            if index.insert((raw.name.clone(), rt.number), id).is_some() {
                return Err(ParseError {
                    line: rt.line,
                    col: rt.col,
                    message: format!(
                        "token {} is defined twice on timeline `{}`",
                        rt.number, raw.name
                    ),
                });
            }
            let uncontrollable = external || rt.uncontrollable;
            let end = add_point(
                &mut plan,
                format!("{}#{}.end", raw.name, rt.number),
                uncontrollable,
            );
            if external {
                plan.network.contingents.push(ContingentLink {
                    activation: TimePointId::ORIGIN,
                    contingent: end,
                    bounds: rt.end,
                });
            } else {
                plan.network.requirements.push(RequirementLink {
                    from: TimePointId::ORIGIN,
                    to: end,
                    bounds: rt.end,
                });
                if uncontrollable {
                    plan.network.contingents.push(ContingentLink {
                        activation: prev_end,
                        contingent: end,
                        bounds: rt.duration,
                    });
                } else {
                    plan.network.requirements.push(RequirementLink {
                        from: prev_end,
                        to: end,
                        bounds: rt.duration,
                    });
                }
            }
            tokens.push(Token {
                id,
                value: rt.value,
                parameters: rt
                    .args
                    .into_iter()
                    .map(|a| {
                        a.parse::<i64>()
                            .map(ParamValue::Int)
                            .unwrap_or(ParamValue::Sym(a))
                    })
                    .collect(),
                controllability: if uncontrollable {
                    Controllability::Uncontrollable
                } else {
                    Controllability::Controllable
                },
                role: if external {
                    TokenRole::Observation
                } else {
                    TokenRole::Planned
                },
                label: Some(rt.number.to_string()),
                start: prev_end,
                end,
                start_window: prev_window,
                end_window: rt.end,
                duration: rt.duration,
            });
            prev_end = end;
            prev_window = rt.end;
        }
        plan.timelines.push(Timeline {
            component: raw.name.clone(),
            name: raw.name,
            external,
            resource: None,
            tokens,
        });
    }
    for r in rels {
        let resolve = |x: &RawRef| -> Result<TokenRef, ParseError> {
            match &x.target {
                None => Ok(TokenRef::Origin),
                Some(key) => index
                    .get(key)
                    .map(|&id| TokenRef::Token(id))
                    .ok_or_else(|| ParseError {
                        line: x.line,
                        col: x.col,
                        message: format!("no token {} on timeline `{}`", key.1, key.0),
                    }),
            }
        };
        let (a, b) = (resolve(&r.from)?, resolve(&r.to)?);
        let prims = relation_semantics(&r.name, &r.bounds).map_err(|m| ParseError {
            line: r.line,
            col: r.col,
            message: m,
        })?;
        for (reversed, pa, pb, bounds) in prims {
            let (from, from_point, to, to_point) = if reversed {
                (b, pb, a, pa)
            } else {
                (a, pa, b, pb)
            };
            let rel = Relation {
                from,
                from_point,
                to,
                to_point,
                bounds,
                reason: format!("plan2tiga {}", r.name),
            };
            let (Some(x), Some(y)) = (
                plan.point_of(rel.from, rel.from_point),
                plan.point_of(rel.to, rel.to_point),
            ) else {
                unreachable!("relation operands were resolved above");
            };
            plan.network.requirements.push(RequirementLink {
                from: x,
                to: y,
                bounds,
            });
            plan.relations.push(rel);
        }
    }
    Ok(plan)
}

/// Give the names of a plan read from plan2tiga text the domain's meaning, where the text
/// leaves it implicit, as PLATINUm writes them:
/// - a timeline is named by its component (`SolutionPlan.generatePlanDescriptor` writes
///   the component's timeline name, which is the component's, one timeline per component), or
///   `component_timeline` (what [`export`] writes for a component with several timelines);
/// - a value's parameters are appended to its name with `-` (`TokenProtocolDescriptor.export`:
///   `Deliver-Room1-Patient2`), when the whole name is not a value of the component.
///
/// - the text does not say which tokens are the problem's facts (keen's JSON does, by role):
///   each `<fact>` of the problem is the first token of its timeline, in order, with its value
///   and a start window that meets the fact's, not yet taken by another fact. The validator
///   still checks that token against the fact (value, parameters, windows), so a wrong choice
///   can only be refused, never make a plan valid that breaks the problem.
///
/// A name that matches nothing, or more than one thing, is left as it is: the validator then
/// reports it.
pub fn bind_names(
    plan: &mut Plan,
    domain: &domain_lang::model::Domain,
    problem: &domain_lang::model::Problem,
) {
    for tl in &mut plan.timelines {
        let mut found = domain.timelines.iter_enumerated().filter(|(_, t)| {
            let comp = &domain.components[t.component];
            (comp.name == tl.component && comp.timelines.len() == 1)
                || format!("{}_{}", comp.name, t.name) == tl.component
        });
        let (Some((id, t)), None) = (found.next(), found.next()) else {
            continue;
        };
        tl.component = domain.components[t.component].name.clone();
        tl.name = t.name.clone();
        let ty = &domain.component_types[domain.timeline_type(id)];
        let values: Vec<_> = ty.values.iter().map(|&v| &domain.values[v]).collect();
        for tok in &mut tl.tokens {
            if !tok.parameters.is_empty() || values.iter().any(|v| v.name == tok.value) {
                continue;
            }
            let whole = tok.value.clone();
            let mut parts = whole.split('-');
            let head = parts.next().unwrap_or_default();
            let args: Vec<&str> = parts.collect();
            if args.is_empty() || args.iter().any(|a| a.is_empty()) {
                continue;
            }
            if values
                .iter()
                .any(|v| v.name == head && v.params.len() == args.len())
            {
                tok.value = head.to_string();
                tok.parameters = args
                    .iter()
                    .map(|a| {
                        a.parse::<i64>()
                            .map(ParamValue::Int)
                            .unwrap_or_else(|_| ParamValue::Sym(a.to_string()))
                    })
                    .collect();
            }
        }
    }
    for pt in problem
        .tokens
        .iter()
        .filter(|pt| pt.kind == domain_lang::model::TokenKind::Fact)
    {
        let dt = &domain.timelines[pt.timeline];
        let (comp, value) = (
            &domain.components[dt.component].name,
            &domain.values[pt.value].name,
        );
        let Some(tl) = plan
            .timelines
            .iter_mut()
            .find(|t| !t.external && &t.component == comp && t.name == dt.name)
        else {
            continue;
        };
        // A plan2tiga plan's origin is time 0, as the problem's windows are absolute.
        let start = pt.window.start;
        if let Some(tok) = tl.tokens.iter_mut().find(|t| {
            t.role == TokenRole::Planned
                && &t.value == value
                && !t.start_window.intersect(&start).is_empty()
        }) {
            tok.role = TokenRole::Fact;
            tok.label = Some(pt.label.clone());
        }
    }
}

fn add_point(plan: &mut Plan, name: String, contingent: bool) -> TimePointId {
    plan.network
        .time_points
        .push(TimePoint { name, contingent });
    TimePointId((plan.network.time_points.len() - 1) as u32)
}

/// The names plan2tiga sees: the component name when it has one timeline in the plan, else
/// `component_timeline`.
fn export_names(plan: &Plan) -> Vec<String> {
    let mut count: HashMap<&str, usize> = HashMap::new();
    for t in &plan.timelines {
        *count.entry(t.component.as_str()).or_default() += 1;
    }
    plan.timelines
        .iter()
        .map(|t| {
            if count[t.component.as_str()] == 1 {
                t.component.clone()
            } else {
                format!("{}_{}", t.component, t.name)
            }
        })
        .collect()
}

/// Write a plan as plan2tiga text. Planned timelines go to `plan`, external ones to
/// `observation`; token numbers are global token ids; relations become primitive forms.
pub fn export(plan: &Plan) -> Result<String, ExportError> {
    let names = export_names(plan);
    let mut owner = HashMap::new();
    for (ti, tl) in plan.timelines.iter().enumerate() {
        for t in &tl.tokens {
            owner.insert(t.id, ti);
        }
    }
    let mut out = String::new();
    let _ = writeln!(out, "horizon = {}\n", plan.horizon);
    for section in [false, true] {
        if section && !plan.timelines.iter().any(|t| t.external) {
            break;
        }
        let _ = writeln!(
            out,
            "{} {{\n  timelines {{",
            if section { "observation" } else { "plan" }
        );
        for (ti, tl) in plan
            .timelines
            .iter()
            .enumerate()
            .filter(|(_, t)| t.external == section)
        {
            let _ = writeln!(out, "    {} {{", names[ti]);
            for t in &tl.tokens {
                let mut v = t.value.clone();
                if !t.parameters.is_empty() {
                    let mut args = Vec::new();
                    for p in &t.parameters {
                        match p {
                            ParamValue::Int(i) => args.push(i.to_string()),
                            ParamValue::Sym(s) => args.push(s.clone()),
                            open => {
                                return Err(ExportError::OpenParameter {
                                    token: t.id.0,
                                    value: t.value.clone(),
                                    param: open.to_string(),
                                })
                            }
                        }
                    }
                    v = format!("{v}({})", args.join(","));
                }
                let tag = if !section && t.controllability == Controllability::Uncontrollable {
                    " uncontrollable"
                } else {
                    ""
                };
                let _ = writeln!(
                    out,
                    "      token {}{tag} {{ {v} [{},{}] [{},{}] }}",
                    t.id.0,
                    plan2tiga_bound(t.end_window.lb),
                    plan2tiga_bound(t.end_window.ub),
                    plan2tiga_bound(t.duration.lb),
                    plan2tiga_bound(t.duration.ub)
                );
            }
            let _ = writeln!(out, "    }}");
        }
        let _ = writeln!(out, "  }}");
        if !section && !plan.relations.is_empty() {
            let _ = writeln!(out, "  relations {{");
            for r in &plan.relations {
                // The origin is only written as a target: flip `origin → X` into `X → origin`.
                let (from, fp, to, tp, b) =
                    if r.from == TokenRef::Origin && r.to != TokenRef::Origin {
                        match r.bounds.checked_neg() {
                            Some(nb) => (r.to, r.to_point, r.from, r.from_point, nb),
                            None => (r.from, r.from_point, r.to, r.to_point, r.bounds),
                        }
                    } else {
                        (r.from, r.from_point, r.to, r.to_point, r.bounds)
                    };
                let name_of = |x: TokenRef| match x {
                    TokenRef::Origin => "0".to_string(),
                    TokenRef::Token(id) => format!("{} {}", names[owner[&id]], id.0),
                };
                let rel = match (fp, tp) {
                    (Endpoint::Start, Endpoint::Start) => "start_before_start",
                    (Endpoint::Start, Endpoint::End) => "start_before_end",
                    (Endpoint::End, Endpoint::Start) => "end_before_start",
                    (Endpoint::End, Endpoint::End) => "end_before_end",
                };
                let _ = writeln!(
                    out,
                    "    {} {rel} [{},{}] {}",
                    name_of(from),
                    plan2tiga_bound(b.lb),
                    plan2tiga_bound(b.ub),
                    name_of(to)
                );
            }
            let _ = writeln!(out, "  }}");
        }
        let _ = writeln!(out, "}}\n");
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "horizon = 100\nplan { timelines { pm { token 1 { earth [10,20] [10,20] }\n token 2 uncontrollable { comm(3.0,pippo) [40,50] [20,40] } } }\n relations { pm 1 before [0,infty] pm 2  pm 1 starts_before [0,0] 0 } }\nobservation { timelines { gv { token 1 { vis [10,40] [10,40] } } } }";

    #[test]
    fn parses_tokens_windows_and_links() {
        let p = parse(SMALL).unwrap();
        p.check_well_formed().unwrap();
        assert_eq!(p.horizon, 100);
        assert_eq!(p.timelines.len(), 2);
        let comm = &p.timelines[0].tokens[1];
        assert_eq!(
            comm.parameters,
            vec![
                ParamValue::Sym("3.0".into()),
                ParamValue::Sym("pippo".into())
            ]
        );
        assert_eq!(comm.controllability, Controllability::Uncontrollable);
        assert_eq!(comm.start_window, Interval::finite(10, 20));
        assert_eq!(comm.end_window, Interval::finite(40, 50));
        let vis = &p.timelines[1].tokens[0];
        assert!(p.timelines[1].external && vis.role == TokenRole::Observation);
        assert!(p.network.contingents.iter().any(|c| c.contingent == vis.end
            && c.activation == TimePointId::ORIGIN
            && c.bounds == Interval::finite(10, 40)));
        assert!(p
            .network
            .contingents
            .iter()
            .any(|c| c.contingent == comm.end
                && c.activation == comm.start
                && c.bounds == Interval::finite(20, 40)));
        // `before` and `starts_before … 0` become primitive relations and requirement links.
        assert_eq!(p.relations.len(), 2);
        assert_eq!(p.relations[1].to, TokenRef::Origin);
    }

    #[test]
    fn errors_carry_positions() {
        let e =
            parse("horizon = 10\nplan { timelines { pm { token 1 { a [0,1] } } } }").unwrap_err();
        assert_eq!((e.line, e.col), (2, 43));
        assert!(e.message.contains("expected `[`"), "{e}");
        let e = parse("plan { timelines { pm { token 1 { a [0,1] [0,1] } } }\n relations { pm 1 wobbles [0,1] pm 1 } }").unwrap_err();
        assert!(
            e.message.contains("unknown relation `wobbles`") && e.line == 2,
            "{e}"
        );
        let e = parse("plan { timelines { } relations { pm 3 before pm 1 } }").unwrap_err();
        assert!(e.message.contains("no token 3 on timeline `pm`"), "{e}");
        let e = parse(
            "plan { timelines { pm { token 1 { a [0,1] [0,1] }\n token 1 { a [0,1] [0,1] } } } }",
        )
        .unwrap_err();
        assert_eq!(e.line, 2, "{e}");
        assert!(parse(
            "plan { timelines { pm { token 1 { a [0,99999999999999999999] [0,1] } } } }"
        )
        .is_err());
        assert!(parse("plan { timelines { } } trailing").is_err());
        assert!(parse("plan { timelines { pm { token 1 ! } } }").is_err());
    }

    #[test]
    fn export_then_import_is_stable() {
        let p = parse(SMALL).unwrap();
        let once = export(&p).unwrap();
        let again = export(&parse(&once).unwrap()).unwrap();
        assert_eq!(once, again);
        let q = parse(&once).unwrap();
        assert_eq!(q.network.contingents, p.network.contingents);
        assert_eq!(q.network.requirements.len(), p.network.requirements.len());
    }

    #[test]
    fn open_parameters_cannot_be_exported() {
        let mut p = crate::plan::tests::sample();
        assert!(matches!(
            export(&p),
            Err(ExportError::OpenParameter { token: 1, .. })
        ));
        p.timelines[0].tokens[1].parameters.clear();
        let text = export(&p).unwrap();
        assert!(
            text.contains("token 0 uncontrollable { Go(3,loc1) [10,20] [10,20] }"),
            "{text}"
        );
        assert!(text.contains("A 0 start_before_start [0,0] 0"), "{text}");
    }
}
