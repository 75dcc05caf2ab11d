//! Name resolution and type checking: the AST of [`crate::ast`] lowered to the typed
//! [`crate::model`].
//!
//! Lowering never stops at the first problem: every error of a file is reported in one run,
//! each with a span, what was expected, and "did you mean" for unknown names. A model is
//! returned only when there is no error.
//!
//! Lowering rules worth knowing:
//! - A `MEETS` block lists successors and constraints. Each successor is one [`Transition`];
//!   a constraint is attached to every transition whose scope (the value's parameters and
//!   that successor's) holds all its variables, so a constraint over the value's own
//!   parameters applies to every transition. A variable shared by the value and a successor
//!   (or by two tokens of a rule) becomes an equality constraint.
//! - `VALUE V` blocks for the same trigger, in one or several `SYNCHRONIZE` blocks of the same
//!   timeline, are the alternative rules of one [`Synchronization`].
//! - Inline bindings `V(?x = 3)` are constraints in domains and bindings
//!   ([`ProblemVar::binding`]) in problems, as is a separate `?x = literal;` in a problem.
//! - Resource types get implicit values: `REQUIREMENT(amount)` (renewable; amount in
//!   `[0, capacity]`), `PRODUCTION(amount)` / `CONSUMPTION(amount)` (consumable; amount in
//!   `[0, max − min]`), duration `[1, +INF]`.
//! - A value declared without `VALUE` block has duration `[1, +INF]` and no successor
//!   (warning W0203); a problem token without `AT` has windows `[origin, horizon]` for start
//!   and end and `[0, +INF]` for its duration.
//!
//! Codes (stable; never reused for another meaning):
//!
//! | code | meaning |
//! |---|---|
//! | E0200 | no `TEMPORAL_MODULE` |
//! | E0201 | more than one `TEMPORAL_MODULE` |
//! | E0202 | number too large (beyond ±10^15) |
//! | E0203 | empty interval: lower bound above upper bound |
//! | E0204 | invalid duration bounds (negative or infinite minimum) |
//! | E0205 | invalid temporal module (infinite or reversed horizon) |
//! | E0206 | duplicate definition |
//! | E0207 | unknown parameter type |
//! | E0208 | parameters on a `SimpleGroundStateVariable` value |
//! | E0209 | unknown value |
//! | E0210 | wrong number of parameters |
//! | E0211 | binding in a `VALUE` head |
//! | E0212 | contradictory flags (`<u, c>`, `<!, ?>`, `<fact, goal>`) |
//! | E0213 | unknown component type |
//! | E0214 | unknown parameter variable |
//! | E0215 | constraint relates parameters of different successors |
//! | E0216 | type mismatch in a parameter constraint |
//! | E0217 | numeric value outside its parameter type |
//! | E0218 | symbol not in the enumeration type |
//! | E0219 | unknown component |
//! | E0220 | unknown timeline |
//! | E0221 | unknown token label |
//! | E0222 | wrong number of relation bounds |
//! | E0223 | `AT` window inside a synchronization |
//! | E0224 | invalid resource arguments |
//! | E0225 | unsupported constraint form (`INF`, a coefficient on a symbol, …) |
//! | E0226 | constraint without variables that never holds |
//! | E0227 | the problem names another domain |
//! | E0228 | problem token flagged neither `<fact>` nor `<goal>` |
//! | E0229 | problem variable used with two incompatible types |
//! | E0230 | conflicting bindings of a problem variable |
//! | E0231 | relation in a problem without a left label |
//! | E0232 | the input holds no `DOMAIN` / no `PROBLEM` block |
//! | E0233 | a constraint on one numeric variable that no value of its type satisfies (`?amount >= 11` on a capacity of 10) |
//! | W0201 | `<c>` on a value named with a leading `_`: the flag wins |
//! | W0202 | unknown flag, ignored |
//! | W0203 | value declared without a `VALUE` block |
//! | W0204 | constraint without variables that always holds |
//! | W0205 | a second `PROBLEM` / a `DOMAIN` block in the problem input, ignored |
//! | W0206 | a parameter variable repeated in a `VALUE` head, or within one `MEETS` successor over two types, ignored (PLATINUm does): the name stays the first parameter's |
//! | W0207 | unknown timeline tag, ignored |
//! | W0208 | `trex_external` on a timeline whose type a planned timeline shares: its activities are uncontrollable on both |
//! | W0209 | contradictory timeline tags: the one leaving more to nature wins |
//! | W0210 | a timeline tag on a resource, ignored (PLATINUm reads none: a resource is planned, its activities controllable) |

// A `Diagnostic` is large, but errors are the cold path and are pushed as they are.
#![allow(clippy::result_large_err)]

use smallvec::SmallVec;

use crate::fxhash::{FxHashMap as HashMap, FxHashSet as HashSet};
use std::fmt;

use crate::ast::{self, Atom, Literal, NumberValue, Statement};
use crate::diagnostic::{Diagnostic, Span};
use crate::model::*;
use crate::relation::{Operand, RelationKind};
use crate::time::{Bound, Interval, MAX_FINITE};

/// Diagnostics of one run, per input text.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Diagnostics {
    /// About the domain text (and a problem embedded in it).
    pub domain: Vec<Diagnostic>,
    /// About the problem text.
    pub problem: Vec<Diagnostic>,
}

impl Diagnostics {
    /// Number of errors over both inputs.
    pub fn error_count(&self) -> usize {
        self.domain
            .iter()
            .chain(&self.problem)
            .filter(|d| d.is_error())
            .count()
    }

    /// Number of warnings over both inputs.
    pub fn warning_count(&self) -> usize {
        self.domain
            .iter()
            .chain(&self.problem)
            .filter(|d| !d.is_error())
            .count()
    }

    /// Whether some diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.error_count() > 0
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} error(s), {} warning(s)",
            self.error_count(),
            self.warning_count()
        )?;
        if let Some(d) = self
            .domain
            .iter()
            .chain(&self.problem)
            .find(|d| d.is_error())
        {
            write!(
                f,
                "; first: {}[{}]: {}",
                d.severity.as_str(),
                d.code,
                d.message
            )?;
        }
        Ok(())
    }
}

impl std::error::Error for Diagnostics {}

/// The outcome of parsing, lowering and validating a domain and an optional problem.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The domain, when it has no error.
    pub domain: Option<Domain>,
    /// The problem, when it and the domain have no error.
    pub problem: Option<Problem>,
    /// Everything reported, syntax and semantics.
    pub diagnostics: Diagnostics,
}

/// Parse, lower and validate `domain_text` (which may also hold a problem) and the optional
/// `problem_text`. Stops before lowering a text with syntax errors (its semantic errors would
/// mostly be echoes of them) and before validating a model with lowering errors.
pub fn analyze(domain_text: &str, problem_text: Option<&str>) -> Analysis {
    let mut diags = Diagnostics::default();
    let dparse = crate::parser::parse(domain_text);
    let domain_ok = !dparse.diagnostics.iter().any(Diagnostic::is_error);
    diags.domain.extend(dparse.diagnostics);

    let mut domain = None;
    if domain_ok {
        match &dparse.file.domain {
            Some(d) => {
                let (dom, ds) = lower_domain(d);
                diags.domain.extend(ds);
                domain = dom;
            }
            None => diags.domain.push(no_block("DOMAIN", dparse.file.span)),
        }
    }

    // The problem: the separate text if given, else one embedded after the domain.
    let mut problem = None;
    let pparse;
    let (past, pdiags) = match problem_text {
        Some(text) => {
            pparse = crate::parser::parse(text);
            let ok = !pparse.diagnostics.iter().any(Diagnostic::is_error);
            diags.problem.extend(pparse.diagnostics.iter().cloned());
            if let Some(d) = &pparse.file.domain {
                diags.problem.push(
                    Diagnostic::warning(
                        "W0205",
                        "a DOMAIN block in the problem input is ignored",
                        d.kw,
                    )
                    .with_label("the domain comes from the domain input"),
                );
            }
            if ok && pparse.file.problem.is_none() {
                diags.problem.push(no_block("PROBLEM", pparse.file.span));
            }
            if let (Some(p), Some(_)) = (&dparse.file.problem, &pparse.file.problem) {
                diags.domain.push(
                    Diagnostic::warning("W0205", "this PROBLEM block is ignored", p.kw)
                        .with_label("the problem input given separately is used instead"),
                );
            }
            (
                if ok {
                    pparse.file.problem.as_ref()
                } else {
                    None
                },
                &mut diags.problem,
            )
        }
        None => (dparse.file.problem.as_ref(), &mut diags.domain),
    };
    if let (Some(p), Some(d)) = (past, &domain) {
        let (prob, ds) = lower_problem(d, p);
        pdiags.extend(ds);
        problem = prob;
    }

    if let Some(d) = &domain {
        let v = crate::validate::validate(d, problem.as_ref());
        diags.domain.extend(v.domain);
        diags.problem.extend(v.problem);
        if diags.domain.iter().any(Diagnostic::is_error) {
            domain = None;
            problem = None;
        }
        // Problem diagnostics of an embedded problem live in the domain list.
        if diags.problem.iter().any(Diagnostic::is_error) {
            problem = None;
        }
    }
    Analysis {
        domain,
        problem,
        diagnostics: diags,
    }
}

fn no_block(what: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0232",
        format!("no {what} block in this input"),
        Span::empty(span.start),
    )
    .with_label(format!("expected `{what} Name {{ … }}`"))
}

/// Parse, lower and validate; the model when there is no error (warnings are dropped: use
/// [`analyze`] to see them).
pub fn load(
    domain_text: &str,
    problem_text: Option<&str>,
) -> Result<(Domain, Option<Problem>), Diagnostics> {
    let a = analyze(domain_text, problem_text);
    if a.diagnostics.has_errors() {
        return Err(a.diagnostics);
    }
    match a.domain {
        Some(d) => Ok((d, a.problem)),
        None => Err(a.diagnostics),
    }
}

/// Lower a domain. `Some` when there is no error.
pub fn lower_domain(ast: &ast::Domain) -> (Option<Domain>, Vec<Diagnostic>) {
    let mut l = DomainLowerer::new(ast);
    l.run(ast);
    let ok = !l.cx.diags.iter().any(Diagnostic::is_error);
    (ok.then_some(l.dom), l.cx.diags)
}

/// Lower a problem against its (lowered) domain. `Some` when there is no error.
pub fn lower_problem(domain: &Domain, ast: &ast::Problem) -> (Option<Problem>, Vec<Diagnostic>) {
    let mut l = ProblemLowerer::new(domain, ast);
    l.run(ast);
    let ok = !l.cx.diags.iter().any(Diagnostic::is_error);
    (ok.then_some(l.prob), l.cx.diags)
}

// ---------------------------------------------------------------------------------------
// Shared machinery: numbers, ranges, names, constraints.

/// Diagnostics sink shared by both lowerers.
#[derive(Default)]
struct Cx {
    diags: Vec<Diagnostic>,
    /// Names whose definition failed (already reported): references to them are not
    /// reported again, so one mistake gives one error, not a cascade.
    broken: HashSet<String>,
}

impl Cx {
    fn push(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// A timeline's tags, as the field uses them:
    /// - `uncontrollable` (PLATINUm's external state variable) and `external` (the paper's
    ///   "external state variables", the orbit of the RSA domains): an external timeline,
    ///   whose tokens are observations;
    /// - `functional`: a goal-level timeline (planned, controllable);
    /// - `trex_external`: a planned timeline whose bounded activities are uncontrollable
    ///   (`delegated_activities`);
    /// - `primitive`, `trex_internal`, `dispatch_asap`, `trex_internal_dispatch_asap`: planned
    ///   and controllable (T-REX's ownership and dispatch hints; keen's controllers dispatch
    ///   as their strategy says);
    /// - anything else: W0207, ignored.
    ///
    /// Contradictory tags (W0209) resolve to the reading with the most uncertainty: external,
    /// then `trex_external`.
    fn timeline_tags(&mut self, tags: &[ast::Flag]) -> TimelineTags {
        const PLANNED: [&str; 4] = [
            "primitive",
            "trex_internal",
            "dispatch_asap",
            "trex_internal_dispatch_asap",
        ];
        let mut out = TimelineTags {
            external: None,
            functional: false,
            delegated: None,
        };
        let mut planned: Option<&ast::Flag> = None;
        for f in tags {
            match f.text() {
                "uncontrollable" | "external" => {
                    if out.external.is_none() {
                        out.external = Some((f.text().to_string(), f.span()));
                    }
                }
                "functional" => {
                    out.functional = true;
                    planned.get_or_insert(f);
                }
                "trex_external" => {
                    out.delegated.get_or_insert(f.span());
                }
                t if PLANNED.contains(&t) => {
                    if t.starts_with("trex_internal") || planned.is_none() {
                        planned = Some(f);
                    }
                }
                other => self.push(
                    Diagnostic::warning(
                        "W0207",
                        format!("unknown timeline tag `{other}` is ignored"),
                        f.span(),
                    )
                    .with_label("the timeline is planned and controllable")
                    .with_help(
                        "known tags: uncontrollable, external, functional, primitive, \
                         trex_external, trex_internal, dispatch_asap",
                    ),
                ),
            }
        }
        let contradiction = match (&out.external, out.delegated, planned) {
            (Some((e, es)), Some(ds), _) => Some((e.clone(), *es, "trex_external".to_string(), ds)),
            (Some((e, es)), None, Some(p)) if p.text() != "dispatch_asap" => {
                Some((e.clone(), *es, p.text().to_string(), p.span()))
            }
            (None, Some(ds), Some(p)) if p.text().starts_with("trex_internal") => Some((
                "trex_external".to_string(),
                ds,
                p.text().to_string(),
                p.span(),
            )),
            _ => None,
        };
        if let Some((wins, ws, loses, ls)) = contradiction {
            self.push(
                Diagnostic::warning(
                    "W0209",
                    format!("timeline tags `{wins}` and `{loses}` contradict each other"),
                    ls,
                )
                .with_secondary(ws, "this one wins: it leaves more to nature")
                .with_label("ignored"),
            );
        }
        if out.external.is_some() {
            out.delegated = None;
        }
        out
    }

    /// A resource timeline's tags, all ignored: PLATINUm builds a resource from its type
    /// alone (`DDLv3Compiler.addDiscreteResource` / `addReservoirResource` read no tag), so
    /// a resource is never external and its activities are the plan's. A tag that would mean
    /// something on a state variable gets W0210.
    fn resource_timeline_tags(&mut self, tags: &[ast::Flag]) -> TimelineTags {
        const HARMLESS: [&str; 4] = [
            "primitive",
            "trex_internal",
            "dispatch_asap",
            "trex_internal_dispatch_asap",
        ];
        for f in tags.iter().filter(|f| !HARMLESS.contains(&f.text())) {
            self.push(
                Diagnostic::warning(
                    "W0210",
                    format!("timeline tag `{}` on a resource is ignored", f.text()),
                    f.span(),
                )
                .with_label("a resource timeline is planned, its activities controllable")
                .with_note(
                    "PLATINUm builds a resource from its component type alone and reads no \
                     timeline tag",
                ),
            );
        }
        TimelineTags {
            external: None,
            functional: false,
            delegated: None,
        }
    }

    /// Mark the variables of a decision that failed to resolve.
    fn break_args(&mut self, d: &ast::Decision) {
        self.broken
            .extend(d.args.iter().map(|a| a.var.text.to_owned()));
    }

    /// A number as a bound; large literals are reported.
    fn number(&mut self, n: &ast::Number) -> Option<Bound> {
        let v = match n.value() {
            NumberValue::Int(v) => Bound::finite(v),
            NumberValue::PosInf => Some(Bound::PosInf),
            NumberValue::NegInf => Some(Bound::NegInf),
            NumberValue::Overflow => None,
        };
        if v.is_none() {
            self.push(too_large(n.span));
        }
        v
    }

    /// A finite number (`what` names it in the message).
    fn finite(&mut self, n: &ast::Number, what: &str) -> Option<i64> {
        match self.number(n)? {
            Bound::Finite(v) => Some(v),
            _ => {
                self.push(
                    Diagnostic::error("E0205", format!("{what} must be finite"), n.span)
                        .with_label("expected an integer, not INF"),
                );
                None
            }
        }
    }

    /// A non-empty interval.
    fn range(&mut self, r: &ast::Range) -> Option<Interval> {
        let lb = self.number(&r.lo);
        let ub = self.number(&r.hi);
        let i = Interval::new(lb?, ub?);
        if i.is_empty() {
            self.push(
                Diagnostic::error(
                    "E0203",
                    format!("empty interval {i}: the lower bound exceeds the upper bound"),
                    r.span,
                )
                .with_label("expected `[lb, ub]` with lb <= ub"),
            );
            return None;
        }
        Some(i)
    }

    /// Duration bounds: finite non-negative minimum, maximum at least the minimum.
    fn duration(&mut self, r: &ast::Range) -> Option<Interval> {
        let i = self.range(r)?;
        match i.lb {
            Bound::Finite(v) if v >= 0 => Some(i),
            _ => {
                self.push(
                    Diagnostic::error("E0204", format!("invalid duration bounds {i}"), r.lo.span)
                        .with_label("the minimum duration must be a finite number >= 0"),
                );
                None
            }
        }
    }

    /// An unknown-name error with a suggestion among `candidates`.
    fn unknown<'a>(
        &mut self,
        code: &'static str,
        what: &str,
        name: &ast::Ident,
        context: &str,
        candidates: impl IntoIterator<Item = &'a str>,
    ) {
        if self.broken.contains(name.text) {
            return;
        }
        let cands: Vec<&str> = candidates.into_iter().collect();
        let mut d = Diagnostic::error(
            code,
            format!("unknown {what} `{}`{context}", name.text),
            name.span,
        )
        .with_label(format!("not a known {what}"))
        .with_suggestion(name.text, cands.iter().copied());
        if d.help.is_none() && !cands.is_empty() && cands.len() <= 8 {
            let list: Vec<String> = cands.iter().map(|c| format!("`{c}`")).collect();
            d = d.with_note(format!("expected one of {}", list.join(", ")));
        }
        self.push(d);
    }

    fn duplicate(&mut self, what: &str, name: &ast::Ident, first: Span) {
        self.push(
            Diagnostic::error(
                "E0206",
                format!("duplicate {what} `{}`", name.text),
                name.span,
            )
            .with_label("defined again here")
            .with_secondary(first, "first defined here"),
        );
    }

    fn arity(&mut self, value: &str, expected: usize, d: &ast::Decision) {
        if let Some(e) = arity_error(value, expected, d) {
            self.push(e);
        }
    }

    fn relation_bounds(&mut self, r: &ast::RelationStmt) -> Option<Vec<Interval>> {
        let mut out = Vec::with_capacity(r.bounds.len());
        let mut ok = true;
        for b in &r.bounds {
            match self.range(b) {
                Some(i) => out.push(i),
                None => ok = false,
            }
        }
        if let Err(e) = r.kind.constraints(&out) {
            let span = r.bounds.iter().fold(r.kind_span, |s, b| s.to(b.span));
            self.push(
                Diagnostic::error("E0222", e.to_string(), span)
                    .with_label("wrong number of bounds"),
            );
            return None;
        }
        ok.then_some(out)
    }

    /// Lower a parameter constraint whose variables `resolve` maps to slots and types.
    /// Returns `Ok(None)` for a constant constraint that always holds (warned).
    // Out of line: inlined into the loops of `meets` it made them slower (callgrind).
    #[inline(never)]
    fn constraint<P: Copy + Ord>(
        &mut self,
        dom: &Domain,
        c: &ast::ParamConstraint,
        resolve: &mut dyn FnMut(&ast::Var) -> Option<(P, ParamTypeId)>,
        known: &[&str],
    ) -> Result<Option<ParamConstraint<P>>, Diagnostic> {
        let is_enum_var =
            |p: ParamTypeId| matches!(dom.param_types[p].kind, ParamTypeKind::Enumeration { .. });
        let mut any_enum = false;
        let mut vars: SmallVec<[(&ast::Var, P, ParamTypeId); 4]> = SmallVec::new();
        for t in c.lhs.terms.iter().chain(&c.rhs.terms) {
            match &t.atom {
                Atom::Var(v) => {
                    let Some((p, ty)) = resolve(v) else {
                        if self.broken.contains(v.text) {
                            return Ok(None);
                        }
                        return Err(Diagnostic::error(
                            "E0214",
                            format!("unknown parameter variable `{}`", v.text),
                            v.span,
                        )
                        .with_label("not a parameter of any token in scope")
                        .with_suggestion(v.text, known.iter().copied()));
                    };
                    any_enum |= is_enum_var(ty);
                    vars.push((v, p, ty));
                }
                Atom::Name(_) => any_enum = true,
                Atom::Int(_) | Atom::Inf(_) => {}
            }
        }
        if any_enum {
            return enum_constraint(dom, c, &vars).map(Some);
        }
        // Numeric: Σ lhs − Σ rhs op 0, accumulated in i128 (no overflow), checked at the end.
        let mut coefs: SmallVec<[(P, i128); 4]> = SmallVec::new();
        let mut constant: i128 = 0;
        let mut vi = 0;
        for (side, expr) in [(1i128, &c.lhs), (-1i128, &c.rhs)] {
            for t in &expr.terms {
                let sign = match t.sign {
                    Some(ast::SignTok {
                        sign: ast::Sign::Minus,
                        ..
                    }) => -1i128,
                    _ => 1,
                };
                let coef = match t.coefficient {
                    None => 1i128,
                    Some(ast::IntLit { value: Some(v), .. })
                        if (v as i128) <= MAX_FINITE as i128 =>
                    {
                        v as i128
                    }
                    Some(lit) => return Err(too_large(lit.span)),
                };
                let k = side * sign * coef;
                match &t.atom {
                    Atom::Var(_) => {
                        let p = vars[vi].1;
                        vi += 1;
                        match coefs.iter_mut().find(|(q, _)| *q == p) {
                            Some((_, c)) => *c += k,
                            None => coefs.push((p, k)),
                        }
                    }
                    Atom::Int(ast::IntLit { value: Some(v), .. })
                        if (*v as i128) <= MAX_FINITE as i128 =>
                    {
                        constant += k * *v as i128;
                    }
                    Atom::Int(lit) => return Err(too_large(lit.span)),
                    Atom::Inf(s) => {
                        return Err(Diagnostic::error(
                            "E0225",
                            "INF is not allowed in a parameter constraint",
                            *s,
                        )
                        .with_label("expected a variable or an integer"))
                    }
                    Atom::Name(_) => {
                        unreachable!("names make the constraint an enumeration constraint")
                    }
                }
                if constant.abs() > MAX_FINITE as i128 * MAX_FINITE as i128 {
                    return Err(too_large(t.span));
                }
            }
        }
        coefs.retain(|&mut (_, k)| k != 0);
        coefs.sort_by_key(|a| a.0);
        let rhs = -constant;
        let fits = |v: i128| v.abs() <= MAX_FINITE as i128;
        if !fits(rhs) || coefs.iter().any(|&(_, k)| !fits(k)) {
            return Err(too_large(c.span));
        }
        if coefs.is_empty() {
            return if c.op.holds(0, rhs) {
                self.push(
                    Diagnostic::warning(
                        "W0204",
                        "this constraint has no variables and always holds",
                        c.span,
                    )
                    .with_label("has no effect"),
                );
                Ok(None)
            } else {
                Err(Diagnostic::error(
                    "E0226",
                    "this constraint has no variables and never holds",
                    c.span,
                )
                .with_label("always false"))
            };
        }
        // A constraint on one variable that no value of its type satisfies (`x = c` with c
        // outside the type, `?amount >= 11` on a capacity of 10) is a typo or a modelling
        // error: whatever holds it can never be in a plan.
        if let [(p, k)] = coefs.as_slice() {
            let ty = vars
                .iter()
                .find(|x| x.1 == *p)
                .map(|x| x.2)
                .expect("var of a term");
            if let ParamTypeKind::Numeric { range } = dom.param_types[ty].kind {
                if c.op == ast::CmpOp::Eq && k.abs() == 1 {
                    let v = (rhs * k) as i64;
                    if !range.contains(Bound::Finite(v)) {
                        return Err(out_of_range(dom, ty, v, c.span));
                    }
                } else if !satisfiable_in(range, *k, c.op, rhs) {
                    return Err(unsatisfiable_in_type(dom, ty, c.span));
                }
            }
        }
        Ok(Some(ParamConstraint::Linear {
            terms: coefs.into_iter().map(|(p, k)| (k as i64, p)).collect(),
            op: c.op,
            rhs: rhs as i64,
        }))
    }
}

/// E0210 when `d` gives other than `expected` parameters to `value`.
fn arity_error(value: &str, expected: usize, d: &ast::Decision) -> Option<Diagnostic> {
    (d.args.len() != expected).then(|| {
        Diagnostic::error(
            "E0210",
            format!(
                "value `{value}` takes {expected} parameter(s) but {} were given",
                d.args.len()
            ),
            d.parens,
        )
        .with_label(format!("expected {expected} parameter(s)"))
    })
}

fn too_large(span: Span) -> Diagnostic {
    Diagnostic::error("E0202", "number too large", span).with_label(format!(
        "expected a magnitude of at most {MAX_FINITE} (or INF)"
    ))
}

/// Whether some integer `x` in `range` has `k·x op rhs` (`k ≠ 0`).
fn satisfiable_in(range: Interval, k: i128, op: ast::CmpOp, rhs: i128) -> bool {
    use ast::CmpOp::*;
    let lo = match range.lb {
        Bound::Finite(v) => Some(v as i128),
        _ => None,
    };
    let hi = match range.ub {
        Bound::Finite(v) => Some(v as i128),
        _ => None,
    };
    // Dividing by a negative coefficient turns the comparison around.
    let (k, rhs, op) = if k < 0 {
        let flipped = match op {
            Lt => Gt,
            Le => Ge,
            Gt => Lt,
            Ge => Le,
            o => o,
        };
        (-k, -rhs, flipped)
    } else {
        (k, rhs, op)
    };
    let floor = rhs.div_euclid(k);
    let ceil = -(-rhs).div_euclid(k);
    let at_most = |m: i128| lo.is_none_or(|l| l <= m);
    let at_least = |m: i128| hi.is_none_or(|h| h >= m);
    match op {
        Le => at_most(floor),
        Lt => at_most(ceil - 1),
        Ge => at_least(ceil),
        Gt => at_least(floor + 1),
        Eq => rhs % k == 0 && at_most(floor) && at_least(floor),
        Ne => !(lo.is_some() && lo == hi && lo.map(|l| l * k) == Some(rhs)),
    }
}

/// The resource type whose activities' amount has parameter type `ty`.
fn resource_of_amount(dom: &Domain, ty: ParamTypeId) -> Option<&ComponentType> {
    dom.component_types.iter().find(|t| {
        t.kind.is_resource()
            && t.values
                .first()
                .is_some_and(|&v| dom.values[v].params.first() == Some(&ty))
    })
}

/// What bounds a resource amount, for the help of E0217 and E0233.
fn amount_help(t: &ComponentType) -> Option<String> {
    match t.kind {
        ComponentKind::RenewableResource { capacity } => Some(format!(
            "`{}` is a renewable resource of capacity {capacity}: a `REQUIREMENT` holds \
             0 to {capacity} units",
            t.name
        )),
        ComponentKind::ConsumableResource { min, max, .. } => Some(format!(
            "`{}` is a consumable resource of levels [{min}, {max}]: one `PRODUCTION` or \
             `CONSUMPTION` moves 0 to {} units (max − min)",
            t.name,
            max - min
        )),
        ComponentKind::SingletonStateVariable | ComponentKind::SimpleGroundStateVariable => None,
    }
}

/// E0217: `v` is not a value of `ty`.
fn out_of_range(dom: &Domain, ty: ParamTypeId, v: i64, span: Span) -> Diagnostic {
    let t = &dom.param_types[ty];
    let range = match t.kind {
        ParamTypeKind::Numeric { range } => range,
        ParamTypeKind::Enumeration { .. } => unreachable!("numeric types only"),
    };
    let resource = resource_of_amount(dom, ty);
    let what = match (resource, v < 0) {
        (Some(_), true) => format!("negative amount {v}"),
        (Some(r), false) if matches!(r.kind, ComponentKind::RenewableResource { .. }) => {
            format!("amount {v} exceeds the capacity")
        }
        (Some(_), false) => format!("amount {v} exceeds max − min"),
        (None, _) => format!("value {v} is outside parameter type `{}` {range}", t.name),
    };
    let mut d = Diagnostic::error(
        "E0217",
        match resource {
            Some(r) => format!("{what} of resource `{}`: amounts are in {range}", r.name),
            None => what,
        },
        span,
    )
    .with_label(format!("expected a value in {range}"));
    if let Some(help) = resource.and_then(amount_help) {
        d = d.with_help(help);
    }
    d
}

/// E0233: a constraint on one variable that no value of its type `ty` satisfies.
fn unsatisfiable_in_type(dom: &Domain, ty: ParamTypeId, span: Span) -> Diagnostic {
    let t = &dom.param_types[ty];
    let range = match t.kind {
        ParamTypeKind::Numeric { range } => range,
        ParamTypeKind::Enumeration { .. } => unreachable!("numeric types only"),
    };
    let resource = resource_of_amount(dom, ty);
    let mut d = Diagnostic::error(
        "E0233",
        match resource {
            Some(r) => format!(
                "no amount of resource `{}` satisfies this constraint (amounts are in {range})",
                r.name
            ),
            None => format!(
                "no value of parameter type `{}` {range} satisfies this constraint",
                t.name
            ),
        },
        span,
    )
    .with_label("never holds");
    if let Some(help) = resource.and_then(amount_help) {
        d = d.with_help(help);
    }
    d
}

/// A single unsigned, uncoefficiented atom, if the expression is one.
fn plain_atom<'a>(e: &'a ast::Expr) -> Option<&'a Atom<'a>> {
    match e.terms.as_slice() {
        [t] if t.sign.is_none() && t.coefficient.is_none() => Some(&t.atom),
        _ => None,
    }
}

// Out of line, like `Cx::constraint`: the cold half of it.
#[inline(never)]
fn enum_constraint<P: Copy>(
    dom: &Domain,
    c: &ast::ParamConstraint,
    vars: &[(&ast::Var, P, ParamTypeId)],
) -> Result<ParamConstraint<P>, Diagnostic> {
    let shape = || {
        Diagnostic::error("E0225", "unsupported enumeration constraint", c.span)
            .with_label("expected `?x = ?y`, `?x != ?y`, `?x = symbol` or `?x != symbol`")
    };
    let equal = match c.op {
        ast::CmpOp::Eq => true,
        ast::CmpOp::Ne => false,
        _ => {
            return Err(Diagnostic::error(
                "E0225",
                format!(
                    "`{}` does not apply to enumeration parameters",
                    c.op.as_str()
                ),
                c.op_span,
            )
            .with_label("expected `=` or `!=`"))
        }
    };
    let (Some(l), Some(r)) = (plain_atom(&c.lhs), plain_atom(&c.rhs)) else {
        return Err(shape());
    };
    let find = |v: &ast::Var| {
        vars.iter()
            .find(|x| x.0.span == v.span)
            .map(|x| (x.1, x.2))
            .expect("resolved var")
    };
    let (var, other) = match (l, r) {
        (Atom::Var(v), o) | (o, Atom::Var(v)) => (v, o),
        _ => return Err(shape()),
    };
    let (p, ty) = find(var);
    let tyd = &dom.param_types[ty];
    let ParamTypeKind::Enumeration { symbols } = &tyd.kind else {
        return Err(Diagnostic::error(
            "E0216",
            format!("`{}` is numeric but is compared with a symbol", var.text),
            var.span,
        )
        .with_label(format!("of numeric type `{}`", tyd.name)));
    };
    let rhs = match other {
        Atom::Var(v2) => {
            let (q, ty2) = find(v2);
            if ty2 != ty {
                return Err(Diagnostic::error(
                    "E0216",
                    format!(
                        "`{}` of type `{}` is compared with `{}` of type `{}`",
                        var.text, tyd.name, v2.text, dom.param_types[ty2].name
                    ),
                    c.span,
                )
                .with_label("expected parameters of the same type"));
            }
            EnumOperand::Var(q)
        }
        Atom::Name(n) => EnumOperand::Symbol(symbol_of(dom, ty, symbols, n)?),
        _ => {
            return Err(Diagnostic::error(
                "E0216",
                format!(
                    "`{}` has enumeration type `{}` but is compared with a number",
                    var.text, tyd.name
                ),
                other.span(),
            )
            .with_label("expected a symbol or a variable"))
        }
    };
    Ok(ParamConstraint::Enum { lhs: p, equal, rhs })
}

fn symbol_of(
    dom: &Domain,
    ty: ParamTypeId,
    symbols: &[SymbolId],
    n: &ast::Ident,
) -> Result<SymbolId, Diagnostic> {
    if let Some(&s) = symbols.iter().find(|&&s| dom.symbols[s].name == n.text) {
        return Ok(s);
    }
    let names: Vec<&str> = symbols
        .iter()
        .map(|&s| dom.symbols[s].name.as_str())
        .collect();
    let mut d = Diagnostic::error(
        "E0218",
        format!(
            "`{}` is not a symbol of enumeration type `{}`",
            n.text, dom.param_types[ty].name
        ),
        n.span,
    )
    .with_label("unknown symbol")
    .with_suggestion(n.text, names.iter().copied());
    if d.help.is_none() && names.len() <= 8 {
        d = d.with_note(format!("the symbols are {}", names.join(", ")));
    }
    Err(d)
}

/// The value of a literal for a parameter of type `ty`.
fn literal_value(dom: &Domain, ty: ParamTypeId, lit: &Literal) -> Result<ParamValue, Diagnostic> {
    let tyd = &dom.param_types[ty];
    match (&tyd.kind, lit) {
        (ParamTypeKind::Numeric { range }, Literal::Number(n)) => match n.value() {
            NumberValue::Int(v) if Bound::finite(v).is_some() => {
                if range.contains(Bound::Finite(v)) {
                    Ok(ParamValue::Number(v))
                } else {
                    Err(out_of_range(dom, ty, v, n.span))
                }
            }
            NumberValue::PosInf | NumberValue::NegInf => {
                Err(
                    Diagnostic::error("E0225", "a parameter cannot be INF", n.span)
                        .with_label("expected an integer"),
                )
            }
            _ => Err(too_large(n.span)),
        },
        (ParamTypeKind::Enumeration { symbols }, Literal::Name(i)) => {
            symbol_of(dom, ty, symbols, i).map(ParamValue::Symbol)
        }
        (ParamTypeKind::Numeric { .. }, Literal::Name(i)) => Err(Diagnostic::error(
            "E0216",
            format!(
                "symbol `{}` given for a parameter of numeric type `{}`",
                i.text, tyd.name
            ),
            i.span,
        )
        .with_label("expected an integer")),
        (ParamTypeKind::Enumeration { .. }, Literal::Number(n)) => Err(Diagnostic::error(
            "E0216",
            format!(
                "number given for a parameter of enumeration type `{}`",
                tyd.name
            ),
            n.span,
        )
        .with_label("expected a symbol")),
    }
}

/// The constraint `p = value`.
fn binding_constraint<P>(p: P, v: ParamValue) -> ParamConstraint<P> {
    match v {
        ParamValue::Number(n) => ParamConstraint::Linear {
            terms: smallvec::smallvec![(1, p)],
            op: ast::CmpOp::Eq,
            rhs: n,
        },
        ParamValue::Symbol(s) => ParamConstraint::Enum {
            lhs: p,
            equal: true,
            rhs: EnumOperand::Symbol(s),
        },
    }
}

/// The constraint `p = q` between two parameters of type `ty`.
fn equality<P: Ord + Copy>(dom: &Domain, ty: ParamTypeId, p: P, q: P) -> ParamConstraint<P> {
    match dom.param_types[ty].kind {
        ParamTypeKind::Numeric { .. } => {
            let mut terms: SmallVec<[(i64, P); 2]> = smallvec::smallvec![(1, p), (-1, q)];
            terms.sort_by_key(|a| a.1);
            ParamConstraint::Linear {
                terms,
                op: ast::CmpOp::Eq,
                rhs: 0,
            }
        }
        ParamTypeKind::Enumeration { .. } => ParamConstraint::Enum {
            lhs: p,
            equal: true,
            rhs: EnumOperand::Var(q),
        },
    }
}

/// Whether two parameter types may be unified by a shared variable: the same type, or two
/// numeric types (both integers).
fn compatible(dom: &Domain, a: ParamTypeId, b: ParamTypeId) -> bool {
    a == b
        || matches!(
            (&dom.param_types[a].kind, &dom.param_types[b].kind),
            (ParamTypeKind::Numeric { .. }, ParamTypeKind::Numeric { .. })
        )
}

fn token_mode<'t>(
    cx: &mut Cx,
    flags: impl Iterator<Item = ast::Flag<'t>>,
    allowed: &[&str],
) -> (TargetMode, Vec<ast::Flag<'t>>) {
    let (mut bang, mut question) = (None, None);
    let mut rest = Vec::new();
    for f in flags {
        match f {
            ast::Flag::Bang(s) => bang = Some(s),
            ast::Flag::Question(s) => question = Some(s),
            ast::Flag::Name(ref i) if allowed.contains(&i.text) => rest.push(f),
            ast::Flag::Name(i) => cx.push(
                Diagnostic::warning(
                    "W0202",
                    format!("unknown flag `{}` is ignored", i.text),
                    i.span,
                )
                .with_label(format!(
                    "expected one of {}",
                    flag_list(&["!", "?"], allowed)
                )),
            ),
        }
    }
    let mode = match (bang, question) {
        (Some(b), Some(q)) => {
            cx.push(
                Diagnostic::error(
                    "E0212",
                    "a token cannot be both new `<!>` and unified `<?>`",
                    b,
                )
                .with_secondary(q, "contradicts this"),
            );
            TargetMode::Either
        }
        (Some(_), None) => TargetMode::New,
        (None, Some(_)) => TargetMode::Unify,
        (None, None) => TargetMode::Either,
    };
    (mode, rest)
}

fn flag_list(a: &[&str], b: &[&str]) -> String {
    a.iter()
        .chain(b)
        .map(|f| format!("`{f}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn all_flags<'a, 't>(t: &'a ast::TokenDecl<'t>) -> impl Iterator<Item = ast::Flag<'t>> + 'a {
    t.flags
        .iter()
        .chain(t.value.flags.as_deref())
        .flat_map(|l| l.flags.iter().cloned())
}

/// What a timeline's tags say (see [`Cx::timeline_tags`]).
struct TimelineTags {
    external: Option<(String, Span)>,
    functional: bool,
    delegated: Option<Span>,
}

/// Relation constraints between two operands mapped to tokens.
fn temporal<T: Copy>(
    kind: RelationKind,
    bounds: &[Interval],
    a: T,
    b: T,
) -> Vec<TemporalConstraint<T>> {
    let tok = |o: Operand| if o == Operand::A { a } else { b };
    kind.constraints(bounds)
        .expect("bounds checked by relation_bounds")
        .into_iter()
        .map(|c| TemporalConstraint {
            from: Endpoint {
                token: tok(c.from.0),
                point: c.from.1,
            },
            to: Endpoint {
                token: tok(c.to.0),
                point: c.to.1,
            },
            bounds: c.bounds,
        })
        .collect()
}

/// Find `Component.timeline` in `dom`, reporting unknown names.
fn resolve_timeline(
    cx: &mut Cx,
    dom: &Domain,
    comp: &ast::Ident,
    tl: &ast::Ident,
) -> Option<TimelineId> {
    let Some(c) = dom.component_by_name(comp.text) else {
        cx.unknown(
            "E0219",
            "component",
            comp,
            "",
            dom.components.iter().map(|c| c.name.as_str()),
        );
        return None;
    };
    let c = &dom.components[c];
    match c
        .timelines
        .iter()
        .find(|&&t| dom.timelines[t].name == tl.text)
    {
        Some(&t) => Some(t),
        None => {
            cx.unknown(
                "E0220",
                "timeline",
                tl,
                &format!(" in component `{}`", c.name),
                c.timelines.iter().map(|&t| dom.timelines[t].name.as_str()),
            );
            None
        }
    }
}

/// Find the value named by `d` among the values a token on `tl` may take, checking arity.
fn resolve_value(cx: &mut Cx, dom: &Domain, tl: TimelineId, d: &ast::Decision) -> Option<ValueId> {
    let tyid = dom.timeline_type(tl);
    let ty = &dom.component_types[tyid];
    match dom.value_by_name(tyid, d.name.text) {
        Some(v) => {
            let Some(mut e) = arity_error(&dom.values[v].name, dom.values[v].params.len(), d)
            else {
                return Some(v);
            };
            if ty.kind.is_resource() {
                e = e.with_help(format!(
                    "a resource activity has one parameter, its amount: `{}(?amount)`",
                    d.name.text
                ));
            }
            cx.push(e);
            None
        }
        None if ty.kind.is_resource() => {
            cx.push(wrong_resource_activity(dom, tyid, tl, d));
            None
        }
        None => {
            cx.unknown(
                "E0209",
                "value",
                &d.name,
                &format!(
                    " for timeline `{}` of type `{}`",
                    dom.timeline_name(tl),
                    ty.name
                ),
                ty.values.iter().map(|&v| dom.values[v].name.as_str()),
            );
            None
        }
    }
}

/// E0209 for a resource timeline: which activities its kind has, and the one meant (a
/// renewable's units come back, so what a consumable calls a use is `CONSUMPTION`; a
/// `PRODUCTION` or `CONSUMPTION` on a renewable is its `REQUIREMENT`).
fn wrong_resource_activity(
    dom: &Domain,
    ty: ComponentTypeId,
    tl: TimelineId,
    d: &ast::Decision,
) -> Diagnostic {
    let t = &dom.component_types[ty];
    let (kind, meant) = match t.kind {
        ComponentKind::RenewableResource { capacity } => (
            format!("renewable resource (capacity {capacity})"),
            "REQUIREMENT",
        ),
        ComponentKind::ConsumableResource { min, max, .. } => {
            let meant = match d.resource_kind() {
                Some(ast::ResourceDecisionKind::Production) => "PRODUCTION",
                _ => "CONSUMPTION",
            };
            (
                format!("consumable resource (levels [{min}, {max}])"),
                meant,
            )
        }
        ComponentKind::SingletonStateVariable | ComponentKind::SimpleGroundStateVariable => {
            unreachable!("called for resource types only")
        }
    };
    let names: Vec<String> = t
        .values
        .iter()
        .map(|&v| format!("`{}`", dom.values[v].name))
        .collect();
    let why = match (t.kind, d.resource_kind()) {
        (
            ComponentKind::ConsumableResource { .. },
            Some(ast::ResourceDecisionKind::Requirement),
        ) => {
            "; a requirement gives its units back when it ends, a consumable's are used up: \
             `CONSUMPTION` takes them at its start, `PRODUCTION` adds them at its end"
        }
        (ComponentKind::RenewableResource { .. }, Some(_)) => {
            "; a renewable resource's units are held while a `REQUIREMENT` lasts and given back \
             when it ends"
        }
        _ => "",
    };
    Diagnostic::error(
        "E0209",
        format!(
            "unknown value `{}` for timeline `{}`: type `{}` is a {kind}",
            d.name.text,
            dom.timeline_name(tl),
            t.name
        ),
        d.name.span,
    )
    .with_label(format!("not an activity of a {kind}"))
    .with_help(format!("did you mean `{meant}`?"))
    .with_note(format!("its activities are {}{why}", names.join(", ")))
}

// ---------------------------------------------------------------------------------------
// Domains.

struct DomainLowerer {
    cx: Cx,
    dom: Domain,
    param_type_names: HashMap<String, ParamTypeId>,
}

impl DomainLowerer {
    fn new(ast: &ast::Domain) -> DomainLowerer {
        let tm = TemporalModule {
            name: String::new(),
            origin: 0,
            horizon: 0,
            resolution: 0,
            span: ast.name.span,
        };
        DomainLowerer {
            cx: Cx::default(),
            dom: Domain::new(ast.name.text.to_owned(), tm, ast.name.span),
            param_type_names: HashMap::default(),
        }
    }

    fn run(&mut self, ast: &ast::Domain) {
        self.temporal_module(ast);
        let items = || ast.items.iter();
        // The tree gives the sizes of the big model vectors: one allocation each, no regrowth.
        let (mut types, mut values, mut components, mut timelines) = (0, 0, 0, 0);
        for it in items() {
            match it {
                ast::DomainItem::CompType(t) => {
                    types += 1;
                    values += match &t.def {
                        ast::CompTypeDef::StateVariable(sv) => sv.signatures.len(),
                        ast::CompTypeDef::Resource(_) => 2,
                    };
                }
                ast::DomainItem::Component(c) => {
                    components += 1;
                    timelines += c.timelines.len();
                }
                _ => {}
            }
        }
        self.dom.component_types.reserve(types);
        self.dom.values.reserve(values);
        self.dom.components.reserve(components);
        self.dom.timelines.reserve(timelines);
        for it in items() {
            if let ast::DomainItem::ParType(p) = it {
                self.param_type(p);
            }
        }
        // Values first (so MEETS blocks can name values declared later in the header).
        let mut types = Vec::with_capacity(types);
        for it in items() {
            if let ast::DomainItem::CompType(t) = it {
                types.push((t, self.component_type(t)));
            }
        }
        for (t, id) in types {
            if let (Some(id), ast::CompTypeDef::StateVariable(sv)) = (id, &t.def) {
                self.value_blocks(id, sv);
            }
        }
        for it in items() {
            if let ast::DomainItem::Component(c) = it {
                self.component(c);
            }
        }
        self.delegated_activities();
        for it in items() {
            if let ast::DomainItem::Synchronize(s) = it {
                self.synchronize(s);
            }
        }
    }

    /// The bounded activities of `trex_external` timelines are nature's (GOAC: the functional
    /// layer reports when `GoingTo`, `MovingTo`, `TakingPicture`, `Communicating` end; the
    /// paper gives these, and only these, a tolerance on their end). Controllability belongs to
    /// a value of a type, so a type that a `trex_external` timeline shares with a planned one
    /// makes the activity uncontrollable on both: the conservative reading, since a plan that
    /// is dynamically controllable with more of nature's choices is so with fewer.
    fn delegated_activities(&mut self) {
        for tl in self.dom.timelines.ids() {
            let Some(span) = self.dom.timelines[tl].delegated else {
                continue;
            };
            let ty = self.dom.timeline_type(tl);
            let others: Vec<TimelineId> = self
                .dom
                .timelines
                .ids()
                .filter(|&o| {
                    let t = &self.dom.timelines[o];
                    t.delegated.is_none() && !t.external && self.dom.timeline_type(o) == ty
                })
                .collect();
            let mut changed = Vec::new();
            for &v in &self.dom.component_types[ty].values {
                let val = &mut self.dom.values[v];
                if val.controllability_source == ControllabilitySource::Default
                    && val.duration.ub != crate::time::Bound::PosInf
                {
                    val.controllability = Controllability::Uncontrollable;
                    val.controllability_source = ControllabilitySource::Tag {
                        tag: "trex_external".to_string(),
                        timeline: tl,
                        span,
                    };
                    changed.push(val.name.clone());
                }
            }
            if let (Some(&other), false) = (others.first(), changed.is_empty()) {
                let names = changed
                    .iter()
                    .map(|n| format!("`{n}`"))
                    .collect::<Vec<_>>()
                    .join(", ");
                self.cx.push(
                    Diagnostic::warning(
                        "W0208",
                        format!(
                            "`trex_external` makes {names} uncontrollable on every timeline of type `{}`",
                            self.dom.component_types[ty].name
                        ),
                        span,
                    )
                    .with_secondary(
                        self.dom.timelines[other].span,
                        "a planned timeline of the same type: uncontrollable here too",
                    )
                    .with_help("give the delegated timeline a type of its own to keep the others controllable"),
                );
            }
        }
    }

    fn temporal_module(&mut self, ast: &ast::Domain) {
        let tms: Vec<&ast::TemporalModule> = ast
            .items
            .iter()
            .filter_map(|i| match i {
                ast::DomainItem::TemporalModule(t) => Some(t),
                _ => None,
            })
            .collect();
        let Some(tm) = tms.first() else {
            self.cx.push(
                Diagnostic::error(
                    "E0200",
                    format!("domain `{}` has no TEMPORAL_MODULE", ast.name.text),
                    ast.name.span,
                )
                .with_label(
                    "expected `TEMPORAL_MODULE name = [origin, horizon], points;` in this domain",
                ),
            );
            return;
        };
        for extra in &tms[1..] {
            self.cx.push(
                Diagnostic::error("E0201", "more than one TEMPORAL_MODULE", extra.kw)
                    .with_label("second temporal module")
                    .with_secondary(tm.kw, "first one here"),
            );
        }
        let origin = self.cx.finite(&tm.range.lo, "the origin");
        let horizon = self.cx.finite(&tm.range.hi, "the horizon");
        let resolution = self.cx.finite(&tm.points, "the resolution");
        if let (Some(o), Some(h)) = (origin, horizon) {
            if o > h {
                self.cx.push(
                    Diagnostic::error(
                        "E0205",
                        format!("the origin {o} is after the horizon {h}"),
                        tm.range.span,
                    )
                    .with_label("expected `[origin, horizon]` with origin <= horizon"),
                );
            }
        }
        if let Some(r) = resolution.filter(|&r| r < 0) {
            self.cx.push(
                Diagnostic::error("E0205", format!("negative resolution {r}"), tm.points.span)
                    .with_label("expected a number >= 0"),
            );
        }
        self.dom.temporal_module = TemporalModule {
            name: tm.name.text.to_owned(),
            origin: origin.unwrap_or(0),
            horizon: horizon.unwrap_or(0),
            resolution: resolution.unwrap_or(0),
            span: tm.span,
        };
    }

    fn param_type(&mut self, p: &ast::ParType) {
        if let Some(&first) = self.param_type_names.get(p.name.text) {
            let s = self.dom.param_types[first].span;
            self.cx.duplicate("parameter type", &p.name, s);
            return;
        }
        let id = ParamTypeId::from_index(self.dom.param_types.len());
        let kind = match &p.def {
            ast::ParTypeDef::Numeric { range, .. } => ParamTypeKind::Numeric {
                range: self.cx.range(range).unwrap_or(Interval::ANY),
            },
            ast::ParTypeDef::Enumeration { values, .. } => {
                let mut symbols: Vec<SymbolId> = Vec::new();
                let mut spans: HashMap<&str, Span> = HashMap::default();
                for v in values {
                    if let Some(&first) = spans.get(v.text) {
                        self.cx.duplicate("symbol", v, first);
                        continue;
                    }
                    spans.insert(v.text, v.span);
                    let ordinal = symbols.len() as u32;
                    symbols.push(self.dom.symbols.push(Symbol {
                        name: v.text.to_owned(),
                        ty: id,
                        ordinal,
                    }));
                }
                ParamTypeKind::Enumeration { symbols }
            }
        };
        self.dom.param_types.push(ParamType {
            name: p.name.text.to_owned(),
            kind,
            span: p.name.span,
        });
        self.param_type_names.insert(p.name.text.to_owned(), id);
    }

    fn lookup_param_type(&mut self, name: &ast::Ident) -> Option<ParamTypeId> {
        let found = self.param_type_names.get(name.text).copied();
        if found.is_none() {
            let mut names: Vec<&str> = self.param_type_names.keys().map(String::as_str).collect();
            names.sort_unstable();
            self.cx.unknown("E0207", "parameter type", name, "", names);
        }
        found
    }

    fn component_type(&mut self, t: &ast::CompType) -> Option<ComponentTypeId> {
        if let Some(first) = self.dom.component_type_by_name(t.name.text) {
            let s = self.dom.component_types[first].span;
            self.cx.duplicate("component type", &t.name, s);
            return None;
        }
        let id = ComponentTypeId::from_index(self.dom.component_types.len());
        let (kind, values) = match &t.def {
            ast::CompTypeDef::StateVariable(sv) => {
                let kind = match sv.kind {
                    ast::StateVariableKind::Singleton => ComponentKind::SingletonStateVariable,
                    ast::StateVariableKind::SimpleGround => {
                        ComponentKind::SimpleGroundStateVariable
                    }
                };
                let n = sv.signatures.len();
                let mut values = Vec::with_capacity(n);
                let mut seen: HashMap<&str, Span> =
                    HashMap::with_capacity_and_hasher(n, Default::default());
                for sig in &sv.signatures {
                    if let Some(&s) = seen.get(sig.name.text) {
                        self.cx.duplicate("value", &sig.name, s);
                        continue;
                    }
                    if kind == ComponentKind::SimpleGroundStateVariable
                        && !sig.param_types.is_empty()
                    {
                        self.cx.push(
                            Diagnostic::error(
                                "E0208",
                                format!(
                                    "value `{}` of a SimpleGroundStateVariable has parameters",
                                    sig.name.text
                                ),
                                sig.span,
                            )
                            .with_label("expected `Name()`")
                            .with_help("use SingletonStateVariable for values with parameters"),
                        );
                    }
                    let params: Vec<ParamTypeId> = sig
                        .param_types
                        .iter()
                        .filter_map(|p| self.lookup_param_type(p))
                        .collect();
                    if params.len() != sig.param_types.len() {
                        self.cx.broken.insert(sig.name.text.to_owned());
                        continue;
                    }
                    seen.insert(sig.name.text, sig.span);
                    let (controllability, controllability_source) =
                        if sig.name.text.starts_with('_') {
                            (
                                Controllability::Uncontrollable,
                                ControllabilitySource::Prefix,
                            )
                        } else {
                            (
                                Controllability::Controllable,
                                ControllabilitySource::Default,
                            )
                        };
                    values.push(self.dom.values.push(Value {
                        name: sig.name.text.to_owned(),
                        component_type: id,
                        params,
                        controllability,
                        controllability_source,
                        duration: DEFAULT_DURATION,
                        transitions: Vec::new(),
                        defined: false,
                        span: sig.span,
                        definition_span: None,
                    }));
                }
                (kind, values)
            }
            ast::CompTypeDef::Resource(r) => {
                let Some(lowered) = self.resource(id, t, r) else {
                    // Reported; its components are not reported again as of an unknown type.
                    self.cx.broken.insert(t.name.text.to_owned());
                    return None;
                };
                lowered
            }
        };
        self.dom.push_component_type(ComponentType {
            name: t.name.text.to_owned(),
            kind,
            values,
            span: t.name.span,
        });
        Some(id)
    }

    /// A resource type: its arguments and its implicit activity values.
    fn resource(
        &mut self,
        id: ComponentTypeId,
        t: &ast::CompType,
        r: &ast::ResourceType,
    ) -> Option<(ComponentKind, Vec<ValueId>)> {
        let args: Vec<Option<i64>> = r
            .args
            .iter()
            .map(|n| self.cx.finite(n, "a resource argument"))
            .collect();
        let args: Vec<i64> = args.into_iter().collect::<Option<_>>()?;
        let bad = |cx: &mut Cx, msg: String| {
            cx.push(
                Diagnostic::error("E0224", msg, r.parens).with_label("invalid resource arguments"),
            );
        };
        let (kind, amount, names): (ComponentKind, i64, &[&str]) = match (r.kind, args.as_slice()) {
            (ast::ResourceKind::Renewable, &[capacity]) if capacity >= 0 => (
                ComponentKind::RenewableResource { capacity },
                capacity,
                &["REQUIREMENT"],
            ),
            (ast::ResourceKind::Renewable, &[c]) => {
                self.cx.push(
                    Diagnostic::error("E0224", format!("negative capacity {c}"), r.parens)
                        .with_label("invalid resource arguments")
                        .with_help(
                            "a capacity is the number of units the resource holds, 0 or more \
                             (PLATINUm's grammar reads a positive number here)",
                        ),
                );
                return None;
            }
            (ast::ResourceKind::Consumable, &[min, max])
            | (ast::ResourceKind::Consumable, &[min, max, _])
                if min <= max =>
            {
                let initial = args.get(2).copied();
                if let Some(i) = initial.filter(|i| !(min..=max).contains(i)) {
                    bad(
                        &mut self.cx,
                        format!("initial level {i} is outside [{min}, {max}]"),
                    );
                    return None;
                }
                let amount = max.checked_sub(min).filter(|&a| a <= MAX_FINITE);
                let Some(amount) = amount else {
                    self.cx.push(too_large(r.parens));
                    return None;
                };
                (
                    ComponentKind::ConsumableResource { min, max, initial },
                    amount,
                    &["PRODUCTION", "CONSUMPTION"],
                )
            }
            (ast::ResourceKind::Consumable, &[min, max, ..]) => {
                bad(
                    &mut self.cx,
                    format!("minimum level {min} exceeds maximum level {max}"),
                );
                return None;
            }
            (k, a) => {
                let expected = if k == ast::ResourceKind::Renewable {
                    "1 (capacity)"
                } else {
                    "2 or 3 (min, max[, initial])"
                };
                bad(
                    &mut self.cx,
                    format!("{} argument(s) given, expected {expected}", a.len()),
                );
                return None;
            }
        };
        let ty = self.dom.param_types.push(ParamType {
            name: format!("{}.amount", t.name.text),
            kind: ParamTypeKind::Numeric {
                range: Interval::finite(0, amount),
            },
            span: r.parens,
        });
        let values = names
            .iter()
            .map(|&n| {
                self.dom.values.push(Value {
                    name: n.to_string(),
                    component_type: id,
                    params: vec![ty],
                    controllability: Controllability::Controllable,
                    controllability_source: ControllabilitySource::Default,
                    duration: DEFAULT_DURATION,
                    transitions: Vec::new(),
                    defined: true,
                    span: t.name.span,
                    definition_span: None,
                })
            })
            .collect();
        Some((kind, values))
    }

    fn value_blocks(&mut self, ty: ComponentTypeId, sv: &ast::StateVariableType) {
        for decl in &sv.values {
            let values = &self.dom.component_types[ty].values;
            let Some(v) = self.dom.value_by_name(ty, decl.head.name.text) else {
                let names: Vec<String> = values
                    .iter()
                    .map(|&v| self.dom.values[v].name.clone())
                    .collect();
                let tname = self.dom.component_types[ty].name.clone();
                self.cx.unknown(
                    "E0209",
                    "value",
                    &decl.head.name,
                    &format!(" in component type `{tname}`"),
                    names.iter().map(String::as_str),
                );
                continue;
            };
            if let Some(first) = self.dom.values[v].definition_span {
                self.cx.duplicate("VALUE block for", &decl.head.name, first);
                continue;
            }
            self.value_block(v, decl);
        }
        for &v in &self.dom.component_types[ty].values {
            let val = &self.dom.values[v];
            if !val.defined {
                self.cx.push(
                    Diagnostic::warning(
                        "W0203",
                        format!("value `{}` has no VALUE block", val.name),
                        val.span,
                    )
                    .with_label(format!(
                        "assumed duration {DEFAULT_DURATION} and no successors"
                    )),
                );
            }
        }
    }

    fn value_block(&mut self, v: ValueId, decl: &ast::ValueDecl) {
        let head = &decl.head;
        let arity = self.dom.values[v].params.len();
        self.cx.arity(head.name.text, arity, head);
        // Controllability: `<u>` / `<c>` flags, else the leading `_` convention.
        let (mut u, mut c) = (None, None);
        for f in head.flags.iter().flat_map(|l| &l.flags) {
            match f.text() {
                "u" => u = Some(f.span()),
                "c" => c = Some(f.span()),
                other => self.cx.push(
                    Diagnostic::warning(
                        "W0202",
                        format!("unknown flag `{other}` is ignored"),
                        f.span(),
                    )
                    .with_label("expected `u` (uncontrollable) or `c` (controllable)"),
                ),
            }
        }
        let underscore = head.name.text.starts_with('_');
        let controllability = match (u, c) {
            (Some(us), Some(cs)) => {
                self.cx.push(
                    Diagnostic::error(
                        "E0212",
                        "a value cannot be both uncontrollable `<u>` and controllable `<c>`",
                        us,
                    )
                    .with_secondary(cs, "contradicts this"),
                );
                None
            }
            (Some(us), None) => Some((Controllability::Uncontrollable, us)),
            (None, Some(cs)) => {
                if underscore {
                    self.cx.push(
                        Diagnostic::warning(
                            "W0201",
                            format!(
                                "`<c>` makes `{}` controllable despite its leading `_`",
                                head.name.text
                            ),
                            cs,
                        )
                        .with_label("explicit flag wins"),
                    );
                }
                Some((Controllability::Controllable, cs))
            }
            (None, None) => None,
        };
        let duration = self.cx.duration(&decl.duration);
        // Head variables. With the wrong arity (already reported) the variables cannot be
        // typed, so they are marked broken rather than resolved, which keeps later
        // constraints on them from cascading into further errors or indexing past the
        // value's parameters.
        let mut head_vars: SmallVec<[Slot; 4]> = SmallVec::new();
        if head.args.len() != arity {
            self.cx.break_args(head);
        }
        for (i, a) in head.args.iter().enumerate().take(arity) {
            if let Some(b) = &a.binding {
                self.cx.push(
                    Diagnostic::error("E0211", "a VALUE head cannot bind its parameters", b.span())
                        .with_label("expected a bare variable `?name`")
                        .with_help(
                            "constrain the parameter in a synchronization or in the problem",
                        ),
                );
            }
            let slot = Slot::new(&a.var, i);
            if let Some(first) = find_slot(&head_vars, slot.name) {
                // PLATINUm's compiler ignores the repetition (the authors' `sir` domain has
                // `_DoStimulationAction(?s, ?e, ?s, ?r, ?t)`): the name stays the first
                // parameter's, this one is left unnamed.
                self.cx.push(
                    Diagnostic::warning(
                        "W0206",
                        format!("repeated parameter variable `{}`, ignored", a.var.text),
                        a.var.span,
                    )
                    .with_secondary(first.var.span, "the name stays this parameter's")
                    .with_help("this parameter is unnamed: rename it to constrain it"),
                );
                continue;
            }
            head_vars.push(slot);
        }
        let transitions = decl
            .meets
            .as_ref()
            .map(|m| self.meets(v, &head_vars, m))
            .unwrap_or_default();
        let val = &mut self.dom.values[v];
        if let Some((c, marker)) = controllability {
            val.controllability = c;
            val.controllability_source = ControllabilitySource::Marker(marker);
        }
        if let Some(d) = duration {
            val.duration = d;
        }
        val.transitions = transitions;
        val.defined = true;
        val.definition_span = Some(head.span);
    }

    fn meets(&mut self, v: ValueId, head_vars: &[Slot], m: &ast::MeetsBlock) -> Vec<Transition> {
        // The hot loop of lowering: the model is only read here (its borrow is apart from the
        // diagnostics'), and the scratch lists are inline for the usual sizes.
        let (dom, cx) = (&self.dom, &mut self.cx);
        let ty = dom.values[v].component_type;
        let from_params = &dom.values[v].params[..];
        let successors = m
            .elements
            .iter()
            .filter(|e| matches!(e, ast::MeetsElement::Successor(_)))
            .count();
        // The transitions, and beside each the variables its successor introduces.
        let mut transitions: Vec<Transition> = Vec::with_capacity(successors);
        let mut succ_vars: SmallVec<[SmallVec<[Slot; 4]>; 4]> = SmallVec::new();
        for el in &m.elements {
            let ast::MeetsElement::Successor(d) = el else {
                continue;
            };
            let Some(to) = dom.value_by_name(ty, d.name.text) else {
                let names = dom.component_types[ty]
                    .values
                    .iter()
                    .map(|&w| dom.values[w].name.as_str());
                let tname = &dom.component_types[ty].name;
                cx.unknown(
                    "E0209",
                    "value",
                    &d.name,
                    &format!(": successors must be values of `{tname}`"),
                    names,
                );
                cx.break_args(d);
                continue;
            };
            let to_params = &dom.values[to].params[..];
            cx.arity(d.name.text, to_params.len(), d);
            if d.args.len() != to_params.len() {
                cx.break_args(d);
                continue;
            }
            let mut t = Transition {
                to,
                constraints: Vec::new(),
                span: d.span,
            };
            let mut vars: SmallVec<[Slot; 4]> = SmallVec::new();
            for (j, a) in d.args.iter().enumerate() {
                let slot = Slot::new(&a.var, j);
                let p = TransitionParam::To(j as u32);
                let ty_j = to_params[j];
                if let Some(b) = &a.binding {
                    match literal_value(dom, ty_j, b) {
                        Ok(val) => t.constraints.push(binding_constraint(p, val)),
                        Err(e) => cx.push(e),
                    }
                }
                // A head variable or an earlier argument of the same successor: equality.
                let head = find_slot(head_vars, slot.name).map(|h| {
                    (
                        TransitionParam::From(h.index),
                        from_params[h.index as usize],
                    )
                });
                let sibling = find_slot(&vars, slot.name);
                let earlier = head.or_else(|| {
                    sibling.map(|e| (TransitionParam::To(e.index), to_params[e.index as usize]))
                });
                match (earlier, sibling) {
                    (Some((q, ty_q)), _) if compatible(dom, ty_q, ty_j) => {
                        t.constraints.push(equality(dom, ty_j, q, p));
                    }
                    // A name repeated within one successor over two types cannot mean an
                    // equality; PLATINUm relates a successor's parameters only by written
                    // constraints, so it loads the authors' `sir` domain
                    // (`_DoStimulationAction(?s, ?e, ?s, ?r, ?t)`): read as in a head.
                    (Some(_), Some(first)) if head.is_none() => cx.push(
                        Diagnostic::warning(
                            "W0206",
                            format!("repeated parameter variable `{}`, ignored", a.var.text),
                            a.var.span,
                        )
                        .with_secondary(first.var.span, "the name stays this parameter's")
                        .with_note(format!(
                            "the two parameters are of types `{}` and `{}`: they cannot be equal",
                            dom.param_types[to_params[first.index as usize]].name,
                            dom.param_types[ty_j].name
                        ))
                        .with_help("this parameter is unnamed: rename it to constrain it"),
                    ),
                    (Some((_, ty_q)), _) => cx.push(var_type_clash(dom, &a.var, ty_q, ty_j)),
                    (None, _) => vars.push(slot),
                }
            }
            transitions.push(t);
            succ_vars.push(vars);
        }
        // Constraints: attached to every transition whose scope (head ∪ successor) covers them.
        for el in &m.elements {
            let ast::MeetsElement::Constraint(c) = el else {
                continue;
            };
            let mut attached = false;
            let mut first_error = None;
            let cvars: SmallVec<[&str; 4]> = constraint_vars(c).iter().map(|v| v.text).collect();
            for (t, vars) in transitions.iter_mut().zip(&succ_vars) {
                let known = |name: &str| {
                    find_slot(head_vars, name).is_some() || find_slot(vars, name).is_some()
                };
                if !cvars.iter().all(|v| known(v)) {
                    continue;
                }
                let to_params = &dom.values[t.to].params;
                let mut resolve = |var: &ast::Var| {
                    let name = var.text;
                    if let Some(h) = find_slot(head_vars, name) {
                        return Some((
                            TransitionParam::From(h.index),
                            from_params[h.index as usize],
                        ));
                    }
                    find_slot(vars, name)
                        .map(|e| (TransitionParam::To(e.index), to_params[e.index as usize]))
                };
                match cx.constraint(dom, c, &mut resolve, &[]) {
                    Ok(k) => {
                        t.constraints.extend(k);
                        attached = true;
                    }
                    Err(e) => {
                        first_error.get_or_insert(e);
                    }
                }
            }
            if let Some(e) = first_error {
                cx.push(e);
            } else if !attached {
                let succs: SmallVec<[&[Slot]; 4]> = succ_vars.iter().map(|v| &v[..]).collect();
                unattached_constraint(cx, c, head_vars, &succs);
            }
        }
        transitions
    }

    fn component(&mut self, c: &ast::Component) {
        if let Some(first) = self.dom.component_by_name(c.name.text) {
            let s = self.dom.components[first].span;
            self.cx.duplicate("component", &c.name, s);
            return;
        }
        let Some(ty) = self.dom.component_type_by_name(c.type_name.text) else {
            let names: Vec<String> = self
                .dom
                .component_types
                .iter()
                .map(|t| t.name.clone())
                .collect();
            self.cx.unknown(
                "E0213",
                "component type",
                &c.type_name,
                "",
                names.iter().map(String::as_str),
            );
            self.cx.broken.insert(c.name.text.to_owned());
            return;
        };
        let id = ComponentId::from_index(self.dom.components.len());
        let mut timelines = Vec::new();
        for t in &c.timelines {
            if let Some(&first) = timelines
                .iter()
                .find(|&&x: &&TimelineId| self.dom.timelines[x].name == t.name.text)
            {
                let s = self.dom.timelines[first].span;
                self.cx.duplicate("timeline", &t.name, s);
                continue;
            }
            let tags = if self.dom.component_types[ty].kind.is_resource() {
                self.cx.resource_timeline_tags(&t.tags)
            } else {
                self.cx.timeline_tags(&t.tags)
            };
            timelines.push(self.dom.timelines.push(Timeline {
                name: t.name.text.to_owned(),
                component: id,
                kind: t.kind.keyword().to_string(),
                external: tags.external.is_some(),
                external_tag: tags.external,
                functional: tags.functional,
                delegated: tags.delegated,
                tags: t.tags.iter().map(|f| f.text().to_string()).collect(),
                span: t.name.span,
            }));
        }
        self.dom.push_component(Component {
            name: c.name.text.to_owned(),
            ty,
            timelines,
            span: c.name.span,
        });
    }

    fn synchronize(&mut self, s: &ast::Synchronize) {
        let Some(tl) = resolve_timeline(&mut self.cx, &self.dom, &s.component, &s.timeline) else {
            return;
        };
        for rule in &s.rules {
            self.sync_rule(tl, rule);
        }
    }

    fn sync_rule(&mut self, tl: TimelineId, rule: &ast::SyncRule) {
        let Some(trigger) = resolve_value(&mut self.cx, &self.dom, tl, &rule.trigger) else {
            return;
        };
        if let Some(f) = rule.trigger.flags.as_ref() {
            self.cx.push(
                Diagnostic::warning(
                    "W0202",
                    "flags on a synchronization trigger are ignored",
                    f.span,
                )
                .with_label("controllability is declared in the component type"),
            );
        }
        let mut scope = SyncScope::default();
        let mut params = Vec::new();
        let tparams = self.dom.values[trigger].params.clone();
        let trigger_args = self.token_args(
            &mut scope,
            &mut params,
            TokenRef::Trigger,
            &rule.trigger,
            &tparams,
        );

        // Targets.
        let mut targets: Vec<SyncTarget> = Vec::new();
        let mut labels: HashMap<&str, (u32, Span)> = HashMap::default();
        for st in &rule.statements {
            let Statement::Token(t) = st else { continue };
            if let Some(&(_, first)) = labels.get(t.label.text) {
                self.cx.duplicate("label", &t.label, first);
                continue;
            }
            if let Some(at) = &t.at {
                self.cx.push(
                    Diagnostic::error(
                        "E0223",
                        "AT windows are not allowed in a synchronization",
                        at.kw,
                    )
                    .with_label("only problem tokens have AT windows")
                    .with_help("relate the target to the trigger with a temporal relation instead"),
                );
            }
            let (mode, _) = token_mode(&mut self.cx, all_flags(t), &[]);
            let resolved = resolve_timeline(&mut self.cx, &self.dom, &t.component, &t.timeline)
                .and_then(|ttl| {
                    Some((ttl, resolve_value(&mut self.cx, &self.dom, ttl, &t.value)?))
                });
            let Some((ttl, value)) = resolved else {
                self.cx.broken.insert(t.label.text.to_owned());
                self.cx.break_args(&t.value);
                continue;
            };
            let idx = targets.len() as u32;
            labels.insert(t.label.text, (idx, t.label.span));
            let vparams = self.dom.values[value].params.clone();
            let args = self.token_args(
                &mut scope,
                &mut params,
                TokenRef::Target(idx),
                &t.value,
                &vparams,
            );
            targets.push(SyncTarget {
                label: t.label.text.to_owned(),
                timeline: ttl,
                value,
                mode,
                args,
                span: t.span,
            });
        }

        // Relations and constraints.
        let mut relations = Vec::new();
        let mut temporal_cs = Vec::new();
        let label_names = || targets.iter().map(|t| t.label.as_str());
        for st in &rule.statements {
            match st {
                Statement::Relation(r) => {
                    let find = |cx: &mut Cx, l: &ast::Ident| match labels.get(l.text) {
                        Some(&(i, _)) => Some(TokenRef::Target(i)),
                        None => {
                            cx.unknown(
                                "E0221",
                                "label",
                                l,
                                " in this synchronization",
                                label_names(),
                            );
                            None
                        }
                    };
                    let from = match &r.from {
                        Some(l) => find(&mut self.cx, l),
                        None => Some(TokenRef::Trigger),
                    };
                    let to = find(&mut self.cx, &r.to);
                    let bounds = self.cx.relation_bounds(r);
                    if let (Some(from), Some(to), Some(bounds)) = (from, to, bounds) {
                        temporal_cs.extend(temporal(r.kind, &bounds, from, to));
                        relations.push(Relation {
                            kind: r.kind,
                            from,
                            to,
                            bounds,
                            span: r.span,
                        });
                    }
                }
                Statement::Constraint(c) => {
                    let names = scope.names();
                    let mut resolve = |v: &ast::Var| scope.get(v);
                    match self.cx.constraint(&self.dom, c, &mut resolve, &names) {
                        Ok(k) => params.extend(k),
                        Err(e) => self.cx.push(e),
                    }
                }
                Statement::Token(_) => {}
            }
        }
        let sync = self.dom.index_synchronization(tl, trigger);
        let id = self.dom.sync_rules.push(SyncRule {
            sync,
            trigger_args,
            targets,
            relations,
            temporal: temporal_cs,
            params,
            span: rule.trigger.span,
        });
        self.dom.synchronizations[sync].rules.push(id);
    }

    /// Bind the arguments of a token of a rule into `scope`, adding inline bindings and the
    /// equalities implied by a variable shared between tokens to `params`.
    fn token_args(
        &mut self,
        scope: &mut SyncScope,
        params: &mut Vec<ParamConstraint<SyncParam>>,
        token: TokenRef,
        d: &ast::Decision,
        types: &[ParamTypeId],
    ) -> Vec<String> {
        let mut names = Vec::new();
        for (i, a) in d.args.iter().enumerate() {
            let p = SyncParam {
                token,
                index: i as u32,
            };
            let ty = types[i];
            if let Some(b) = &a.binding {
                match literal_value(&self.dom, ty, b) {
                    Ok(v) => params.push(binding_constraint(p, v)),
                    Err(e) => self.cx.push(e),
                }
            }
            match scope.get(&a.var) {
                Some((q, ty_q)) => {
                    if compatible(&self.dom, ty_q, ty) {
                        params.push(equality(&self.dom, ty, q, p));
                    } else {
                        self.cx.push(var_type_clash(&self.dom, &a.var, ty_q, ty));
                    }
                }
                None => scope.vars.push((a.var.text.to_owned(), p, ty)),
            }
            names.push(a.var.text.to_owned());
        }
        names
    }
}

/// Duration of a value without `VALUE` block and of resource activities.
const DEFAULT_DURATION: Interval = Interval {
    lb: Bound::Finite(1),
    ub: Bound::PosInf,
};

/// Variables of a synchronization rule: name → first occurrence.
#[derive(Default)]
struct SyncScope {
    vars: Vec<(String, SyncParam, ParamTypeId)>,
}

impl SyncScope {
    fn get(&self, v: &ast::Var) -> Option<(SyncParam, ParamTypeId)> {
        self.vars
            .iter()
            .find(|x| same(&x.0, v.text))
            .map(|x| (x.1, x.2))
    }
    fn names(&self) -> Vec<&str> {
        self.vars.iter().map(|x| x.0.as_str()).collect()
    }
}

fn var_type_clash(dom: &Domain, v: &ast::Var, a: ParamTypeId, b: ParamTypeId) -> Diagnostic {
    Diagnostic::error(
        "E0216",
        format!(
            "`{}` is used for parameters of types `{}` and `{}`",
            v.text, dom.param_types[a].name, dom.param_types[b].name
        ),
        v.span,
    )
    .with_label(format!(
        "expected a parameter of type `{}`",
        dom.param_types[a].name
    ))
}

/// A parameter variable of a `VALUE` head or of a successor, with its parameter index.
/// The name is kept as a plain `&str` because it is compared many times.
#[derive(Clone, Copy)]
struct Slot<'a> {
    var: &'a ast::Var<'a>,
    name: &'a str,
    index: u32,
}

impl<'a> Slot<'a> {
    fn new(var: &'a ast::Var, index: usize) -> Self {
        Slot {
            var,
            name: var.text,
            index: index as u32,
        }
    }
}

fn find_slot<'s, 'a>(slots: &'s [Slot<'a>], name: &str) -> Option<&'s Slot<'a>> {
    slots.iter().find(|s| same(s.name, name))
}

/// Whether two names are equal. Names of variables are a few bytes long: a comparison in
/// line beats a call to `memcmp`, and lowering compares names in its inner loops.
#[inline]
fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x == y)
}

/// Report a `MEETS` constraint that no transition took: an unknown variable, no successor,
/// or variables of different successors.
fn unattached_constraint(cx: &mut Cx, c: &ast::ParamConstraint, head: &[Slot], succs: &[&[Slot]]) {
    let known = |name: &str| {
        find_slot(head, name).is_some() || succs.iter().any(|s| find_slot(s, name).is_some())
    };
    let all: Vec<&str> = head
        .iter()
        .chain(succs.iter().flat_map(|s| s.iter()))
        .map(|x| x.name)
        .collect();
    let vars = constraint_vars(c);
    if vars.iter().any(|v| cx.broken.contains(v.text)) {
        return;
    }
    if let Some(v) = vars.iter().find(|v| !known(v.text)) {
        cx.push(
            Diagnostic::error(
                "E0214",
                format!("unknown parameter variable `{}`", v.text),
                v.span,
            )
            .with_label("not a parameter of this value or of one of its successors")
            .with_suggestion(v.text, all),
        );
    } else if succs.is_empty() {
        cx.push(
            Diagnostic::error(
                "E0215",
                "parameter constraint in a MEETS block without successors",
                c.span,
            )
            .with_label("constrains no transition"),
        );
    } else {
        cx.push(
                Diagnostic::error("E0215", "this constraint relates parameters of different successors", c.span)
                    .with_label("no single transition has all these parameters")
                    .with_note("each successor is a separate transition; a constraint may mention the value's parameters and those of one successor"),
            );
    }
}

fn constraint_vars<'a>(c: &'a ast::ParamConstraint) -> SmallVec<[&'a ast::Var<'a>; 4]> {
    c.lhs
        .terms
        .iter()
        .chain(&c.rhs.terms)
        .filter_map(|t| match &t.atom {
            Atom::Var(v) => Some(v),
            _ => None,
        })
        .collect()
}

// ---------------------------------------------------------------------------------------
// Problems.

struct ProblemLowerer<'d> {
    cx: Cx,
    dom: &'d Domain,
    prob: Problem,
    var_names: HashMap<String, ProblemVarId>,
}

impl<'d> ProblemLowerer<'d> {
    fn new(dom: &'d Domain, ast: &ast::Problem) -> ProblemLowerer<'d> {
        let tm = &dom.temporal_module;
        ProblemLowerer {
            cx: Cx::default(),
            dom,
            prob: Problem {
                name: ast.name.text.to_owned(),
                domain: ast.domain.text.to_owned(),
                origin: tm.origin,
                horizon: tm.horizon,
                tokens: IdVec::new(),
                vars: IdVec::new(),
                constraints: Vec::new(),
                relations: Vec::new(),
                temporal: Vec::new(),
                span: ast.name.span,
            },
            var_names: HashMap::default(),
        }
    }

    fn run(&mut self, ast: &ast::Problem) {
        if ast.domain.text != self.dom.name {
            self.cx.push(
                Diagnostic::error(
                    "E0227",
                    format!(
                        "problem `{}` is for domain `{}`, but the domain is `{}`",
                        ast.name.text, ast.domain.text, self.dom.name
                    ),
                    ast.domain.span,
                )
                .with_label(format!("expected `{}`", self.dom.name)),
            );
            return;
        }
        let mut labels: HashMap<&str, (ProblemTokenId, Span)> = HashMap::default();
        for st in &ast.statements {
            let Statement::Token(t) = st else { continue };
            if let Some(&(_, first)) = labels.get(t.label.text) {
                self.cx.duplicate("label", &t.label, first);
                continue;
            }
            if let Some(id) = self.token(t) {
                labels.insert(t.label.text, (id, t.label.span));
            }
        }
        for st in &ast.statements {
            match st {
                Statement::Constraint(c) => self.constraint(c),
                Statement::Relation(r) => {
                    let names: Vec<&str> = labels.keys().copied().collect();
                    let find = |cx: &mut Cx, l: &ast::Ident| match labels.get(l.text) {
                        Some(&(i, _)) => Some(i),
                        None => {
                            let mut names = names.clone();
                            names.sort_unstable();
                            cx.unknown("E0221", "label", l, " in this problem", names);
                            None
                        }
                    };
                    let from = match &r.from {
                        Some(l) => find(&mut self.cx, l),
                        None => {
                            self.cx.push(
                                Diagnostic::error(
                                    "E0231",
                                    "a relation in a problem needs a left label",
                                    r.kind_span,
                                )
                                .with_label("expected `label` before the relation keyword"),
                            );
                            None
                        }
                    };
                    let to = find(&mut self.cx, &r.to);
                    let bounds = self.cx.relation_bounds(r);
                    if let (Some(from), Some(to), Some(bounds)) = (from, to, bounds) {
                        self.prob
                            .temporal
                            .extend(temporal(r.kind, &bounds, from, to));
                        self.prob.relations.push(Relation {
                            kind: r.kind,
                            from,
                            to,
                            bounds,
                            span: r.span,
                        });
                    }
                }
                Statement::Token(_) => {}
            }
        }
    }

    fn token(&mut self, t: &ast::TokenDecl) -> Option<ProblemTokenId> {
        let (mode, roles) = token_mode(&mut self.cx, all_flags(t), &["fact", "goal"]);
        let fact = roles
            .iter()
            .find(|f| f.text() == "fact")
            .map(ast::Flag::span);
        let goal = roles
            .iter()
            .find(|f| f.text() == "goal")
            .map(ast::Flag::span);
        let role = match (fact, goal) {
            (Some(f), Some(g)) => {
                self.cx.push(
                    Diagnostic::error("E0212", "a token cannot be both a fact and a goal", g)
                        .with_secondary(f, "contradicts this"),
                );
                None
            }
            (Some(_), None) => Some(TokenKind::Fact),
            (None, Some(_)) => Some(TokenKind::Goal),
            (None, None) => {
                self.cx.push(
                    Diagnostic::error(
                        "E0228",
                        format!("token `{}` is neither a fact nor a goal", t.label.text),
                        t.label.span,
                    )
                    .with_label("expected `<fact>` or `<goal>` after the label"),
                );
                None
            }
        };
        let tl = resolve_timeline(&mut self.cx, self.dom, &t.component, &t.timeline);
        let value = tl.and_then(|tl| resolve_value(&mut self.cx, self.dom, tl, &t.value));
        let window = self.window(t);
        let (Some(role), Some(tl), Some(value), Some(window)) = (role, tl, value, window) else {
            self.cx.broken.insert(t.label.text.to_owned());
            self.cx.break_args(&t.value);
            return None;
        };
        let kind = if self.dom.timelines[tl].external {
            TokenKind::Observation
        } else {
            role
        };
        let mut args = Vec::new();
        for (i, a) in t.value.args.iter().enumerate() {
            let ty = self.dom.values[value].params[i];
            let var = self.var(&a.var, ty)?;
            if let Some(b) = &a.binding {
                match literal_value(self.dom, ty, b) {
                    Ok(v) => self.bind(var, v, b.span()),
                    Err(e) => self.cx.push(e),
                }
            }
            args.push(var);
        }
        Some(self.prob.tokens.push(ProblemToken {
            label: t.label.text.to_owned(),
            kind,
            timeline: tl,
            value,
            args,
            mode,
            window,
            span: t.span,
        }))
    }

    fn window(&mut self, t: &ast::TokenDecl) -> Option<Window> {
        let span = Interval::finite(self.prob.origin, self.prob.horizon);
        let Some(at) = &t.at else {
            return Some(Window {
                start: span,
                end: span,
                duration: Interval::NON_NEGATIVE,
            });
        };
        let rs: Vec<Option<Interval>> = at.ranges.iter().map(|r| self.cx.range(r)).collect();
        match rs.as_slice() {
            [Some(s), Some(e), Some(d)] => Some(Window {
                start: *s,
                end: *e,
                duration: *d,
            }),
            _ => None,
        }
    }

    /// The variable named `v`, created with type `ty` at its first occurrence.
    fn var(&mut self, v: &ast::Var, ty: ParamTypeId) -> Option<ProblemVarId> {
        if let Some(&id) = self.var_names.get(v.text) {
            let have = self.prob.vars[id].ty;
            if !compatible(self.dom, have, ty) {
                self.cx.push(
                    Diagnostic::error(
                        "E0229",
                        format!(
                            "`{}` is used for parameters of types `{}` and `{}`",
                            v.text, self.dom.param_types[have].name, self.dom.param_types[ty].name
                        ),
                        v.span,
                    )
                    .with_label(format!(
                        "expected a parameter of type `{}`",
                        self.dom.param_types[have].name
                    ))
                    .with_secondary(self.prob.vars[id].span, "first used here"),
                );
                return None;
            }
            return Some(id);
        }
        let id = self.prob.vars.push(ProblemVar {
            name: v.name().to_string(),
            ty,
            binding: None,
            span: v.span,
        });
        self.var_names.insert(v.text.to_owned(), id);
        Some(id)
    }

    fn bind(&mut self, var: ProblemVarId, v: ParamValue, span: Span) {
        let x = &mut self.prob.vars[var];
        match x.binding {
            Some(old) if old != v => {
                let shown = |p: ParamValue| match p {
                    ParamValue::Number(n) => n.to_string(),
                    ParamValue::Symbol(s) => self.dom.symbols[s].name.clone(),
                };
                let d = Diagnostic::error(
                    "E0230",
                    format!(
                        "`?{}` is bound to {} and to {}",
                        x.name,
                        shown(old),
                        shown(v)
                    ),
                    span,
                )
                .with_label("second binding")
                .with_secondary(x.span, "variable first used here");
                self.cx.push(d);
            }
            _ => x.binding = Some(v),
        }
    }

    fn constraint(&mut self, c: &ast::ParamConstraint) {
        // `?x = literal` (a signed number too: `?x = -5`) is a binding, exactly like the
        // inline form `V(?x = -5)`, so readers of `ProblemVar::binding` see every one.
        let signed_literal = match c.rhs.terms.as_slice() {
            [t] if t.coefficient.is_none() => Some((t.sign, t.span, &t.atom)),
            _ => None,
        };
        if let (ast::CmpOp::Eq, Some(Atom::Var(v)), Some((sign, span, rhs))) =
            (c.op, plain_atom(&c.lhs), signed_literal)
        {
            let lit = match rhs {
                Atom::Name(i) if sign.is_none() => Some(Literal::Name(i.clone())),
                Atom::Int(n) => Some(Literal::Number(ast::Number {
                    span,
                    sign,
                    magnitude: ast::Magnitude::Int(*n),
                })),
                _ => None,
            };
            if let (Some(lit), Some(&var)) = (lit, self.var_names.get(v.text)) {
                match literal_value(self.dom, self.prob.vars[var].ty, &lit) {
                    Ok(val) => self.bind(var, val, c.span),
                    Err(e) => self.cx.push(e),
                }
                return;
            }
        }
        let (names, vars) = (&self.var_names, &self.prob.vars);
        let mut known: Vec<&str> = names.keys().map(String::as_str).collect();
        known.sort_unstable();
        let mut resolve = |v: &ast::Var| names.get(v.text).map(|&id| (id, vars[id].ty));
        match self.cx.constraint(self.dom, c, &mut resolve, &known) {
            Ok(k) => self.prob.constraints.extend(k),
            Err(e) => self.cx.push(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::satisfiable_in;
    use crate::ast::CmpOp::*;
    use crate::time::{Bound, Interval};

    #[test]
    fn satisfiable_in_agrees_with_enumeration() {
        let ranges = [
            Interval::finite(0, 10),
            Interval::finite(-3, 3),
            Interval::finite(5, 5),
            Interval::new(Bound::NegInf, Bound::Finite(2)),
        ];
        for range in ranges {
            for k in [-3i128, -2, -1, 1, 2, 3] {
                for rhs in -40i128..=40 {
                    for op in [Eq, Ne, Lt, Le, Gt, Ge] {
                        let (lo, hi) = match (range.lb, range.ub) {
                            (Bound::Finite(l), Bound::Finite(h)) => (l as i128, h as i128),
                            // |k·x| > 40 ≥ |rhs| below -100: every comparison answers there
                            // as it does at -100.
                            (_, Bound::Finite(h)) => (-100, h as i128),
                            _ => unreachable!(),
                        };
                        let expected = (lo..=hi).any(|x| match op {
                            Eq => k * x == rhs,
                            Ne => k * x != rhs,
                            Lt => k * x < rhs,
                            Le => k * x <= rhs,
                            Gt => k * x > rhs,
                            Ge => k * x >= rhs,
                        });
                        assert_eq!(
                            satisfiable_in(range, k, op, rhs),
                            expected,
                            "{k}·x {} {rhs} in {range}",
                            op.as_str()
                        );
                    }
                }
            }
        }
    }
}
