//! Static validation of a lowered domain and problem (DESIGN §6): what is well-formed but
//! cannot work, or probably is not what the author meant.
//!
//! Every check is sound for errors: an error means no plan can exist (or the planner cannot
//! accept the input); anything that merely looks suspicious is a warning.
//!
//! | code | check |
//! |---|---|
//! | E0402 | a goal's value cannot be reached on its timeline from the timeline's facts |
//! | E0406 | a synchronization target flagged `<!>` on an external timeline (the planner never adds tokens there) |
//! | E0409 | the problem's windows, durations and relations contradict each other |
//! | E0410 | a cycle of zero-duration values with no way out (a timeline entering it can never advance) |
//! | E0411 | a fact's or goal's duration window excludes every duration of its value |
//! | E0412 | a fact's (or observation's) start or end window lies outside `[origin, horizon]` |
//! | E0413 | two observations of an external timeline overlap whatever times their windows take |
//! | E0415 | a gap before or between observations of an external timeline that no path of transitions can fill (successions and minimal/maximal durations; parameters aside) |
//! | W0401 | a value cannot be reached on a timeline from the timeline's facts |
//! | W0402 | (no problem) a value has no predecessor: it can only start a timeline |
//! | W0403 | a value has no successor: a token of it can only be the last of its timeline |
//! | W0404 | a value's minimum duration exceeds the horizon |
//! | W0405 | an uncontrollable value without upper duration bound |
//! | W0407 | a synchronization target that no relation constrains |
//! | W0408 | a synchronization rule's relations contradict each other or its tokens' durations (was E0408): the planner never applies it, so only a token that needs it has no plan; PLATINUm loads such domains and plans their other problems |
//! | W0410 | a cycle of zero-duration values (a timeline may loop in it without time passing) |
//! | W0412 | a goal's start or end window lies outside `[origin, horizon]` (no plan reaches it) |
//! | W0415 | an observation that nothing can follow ends before the horizon (nothing is stated after the last observation, so the plan cannot rely on that time anyway) |
//! | W0414 | (retired: resources are planned; it said they were not) |

use crate::diagnostic::{Diagnostic, Span};
use crate::lower::Diagnostics;
use crate::model::*;
use crate::relation::Point;
use crate::time::{Bound, Interval};

/// Validate `domain` and, if given, `problem` (lowered against it).
pub fn validate(domain: &Domain, problem: Option<&Problem>) -> Diagnostics {
    let mut v = Validator {
        dom: domain,
        out: Diagnostics::default(),
    };
    v.durations();
    v.successors(problem.is_none());
    v.zero_cycles();
    v.synchronizations();
    if let Some(p) = problem {
        v.reachability(p);
        v.windows(p);
        v.observation_layouts(p);
    }
    v.out
}

struct Validator<'d> {
    dom: &'d Domain,
    out: Diagnostics,
}

fn value_span(v: &Value) -> Span {
    v.definition_span.unwrap_or(v.span)
}

/// Values of state-variable types (resource activities have no transitions to check).
fn state_values(dom: &Domain) -> impl Iterator<Item = (ValueId, &Value)> + '_ {
    dom.values
        .iter_enumerated()
        .filter(move |(_, v)| !dom.component_types[v.component_type].kind.is_resource())
}

impl Validator<'_> {
    fn durations(&mut self) {
        let length = self
            .dom
            .temporal_module
            .horizon
            .saturating_sub(self.dom.temporal_module.origin);
        for (_, v) in state_values(self.dom) {
            if v.duration.lb > Bound::Finite(length) {
                self.out.domain.push(
                    Diagnostic::warning(
                        "W0404",
                        format!(
                            "value `{}` lasts at least {}, longer than the horizon",
                            v.name, v.duration.lb
                        ),
                        value_span(v),
                    )
                    .with_label(format!("the horizon is {length} long")),
                );
            }
            if v.controllability == Controllability::Uncontrollable
                && v.duration.ub == Bound::PosInf
            {
                self.out.domain.push(
                    Diagnostic::warning(
                        "W0405",
                        format!(
                            "uncontrollable value `{}` has no upper duration bound",
                            v.name
                        ),
                        value_span(v),
                    )
                    .with_label("nature may never end it")
                    .with_help("give a finite maximum duration, e.g. `[10, 30]`"),
                );
            }
        }
    }

    fn successors(&mut self, no_problem: bool) {
        let mut has_pred = vec![false; self.dom.values.len()];
        for (id, v) in state_values(self.dom) {
            for t in &v.transitions {
                if t.to != id {
                    has_pred[t.to.index()] = true;
                }
            }
        }
        let mut out = Vec::new();
        for (id, v) in state_values(self.dom) {
            if v.defined && v.transitions.is_empty() {
                out.push(
                    Diagnostic::warning(
                        "W0403",
                        format!("value `{}` has no successor", v.name),
                        value_span(v),
                    )
                    .with_label("a token of this value can only be the last of its timeline"),
                );
            }
            let siblings = self.dom.component_types[v.component_type].values.len();
            if no_problem && siblings > 1 && !has_pred[id.index()] {
                out.push(
                    Diagnostic::warning(
                        "W0402",
                        format!("no value has `{}` as successor", v.name),
                        value_span(v),
                    )
                    .with_label("it can only be the first value of a timeline"),
                );
            }
        }
        self.out.domain.extend(out);
    }

    /// Strongly connected sets of values whose maximum duration is 0.
    fn zero_cycles(&mut self) {
        let zero = |v: ValueId| self.dom.values[v].duration.ub == Bound::ZERO;
        let n = self.dom.values.len();
        let succ = |v: usize| -> Vec<usize> {
            self.dom.values.as_slice()[v]
                .transitions
                .iter()
                .map(|t| t.to.index())
                .filter(|&w| zero(ValueId(w as u32)))
                .collect()
        };
        for comp in tarjan(n, |v| zero(ValueId(v as u32)), succ) {
            let cyclic = comp.len() > 1 || {
                let v = &self.dom.values.as_slice()[comp[0]];
                v.transitions.iter().any(|t| t.to.index() == comp[0])
            };
            if !cyclic {
                continue;
            }
            let names: Vec<String> = comp
                .iter()
                .map(|&v| format!("`{}`", self.dom.values.as_slice()[v].name))
                .collect();
            let what = if names.len() == 1 {
                format!("value {} leads to itself with zero duration", names[0])
            } else {
                format!("values {} form a cycle of zero duration", names.join(", "))
            };
            let exits = comp.iter().any(|&v| {
                self.dom.values.as_slice()[v]
                    .transitions
                    .iter()
                    .any(|t| !comp.contains(&t.to.index()))
            });
            let first = &self.dom.values.as_slice()[comp[0]];
            let d = if exits {
                Diagnostic::warning("W0410", what, value_span(first))
                    .with_label("a timeline may loop here without time passing")
            } else {
                Diagnostic::error("E0410", format!("{what} and no way out"), value_span(first))
                    .with_label("a timeline entering this cycle can never reach the horizon")
            };
            self.out.domain.push(d);
        }
    }

    fn synchronizations(&mut self) {
        for rule in &self.dom.sync_rules {
            let sync = &self.dom.synchronizations[rule.sync];
            for (i, t) in rule.targets.iter().enumerate() {
                if self.dom.timelines[t.timeline].external && t.mode == TargetMode::New {
                    self.out.domain.push(
                        Diagnostic::error(
                            "E0406",
                            format!(
                                "target `{}` must be a new token on external timeline `{}`",
                                t.label,
                                self.dom.timeline_name(t.timeline)
                            ),
                            t.span,
                        )
                        .with_label("the planner never adds tokens to an external timeline")
                        .with_help("use `<?>`: the target must unify with an observation"),
                    );
                }
                let related = rule.relations.iter().any(|r| {
                    r.from == TokenRef::Target(i as u32) || r.to == TokenRef::Target(i as u32)
                });
                if !related {
                    self.out.domain.push(
                        Diagnostic::warning(
                            "W0407",
                            format!("target `{}` is not related to any token", t.label),
                            t.span,
                        )
                        .with_label("it may be placed anywhere on its timeline")
                        .with_help(format!(
                            "relate it, e.g. `DURING [0, +INF] [0, +INF] {};`",
                            t.label
                        )),
                    );
                }
            }
            // Points: 2k = start, 2k+1 = end of token k (0 = trigger, i+1 = target i).
            let point = |t: TokenRef, p: Point| {
                let k = match t {
                    TokenRef::Trigger => 0,
                    TokenRef::Target(i) => i as usize + 1,
                };
                2 * k + usize::from(p == Point::End)
            };
            // Edge origins: token k's duration is `Why::Duration(k)`, relation r's constraints
            // `Why::Relation(r)`, so a contradiction can name what contradicts.
            let mut g = Stn::new(2 * (rule.targets.len() + 1));
            g.add_because(0, 1, self.dom.values[sync.value].duration, Why::Duration(0));
            for (i, t) in rule.targets.iter().enumerate() {
                g.add_because(
                    2 * (i + 1),
                    2 * (i + 1) + 1,
                    self.dom.values[t.value].duration,
                    Why::Duration(i + 1),
                );
            }
            // `rule.temporal` is the relations' constraints in order, relation by relation.
            let mut cs = rule.temporal.iter();
            for (r, rel) in rule.relations.iter().enumerate() {
                let n = rel.kind.constraints(&rel.bounds).map_or(0, |v| v.len());
                for c in cs.by_ref().take(n) {
                    g.add_because(
                        point(c.from.token, c.from.point),
                        point(c.to.token, c.to.point),
                        c.bounds,
                        Why::Relation(r),
                    );
                }
            }
            if let Some(cycle) = g.negative_cycle() {
                let trigger = &self.dom.values[sync.value].name;
                let mut d = Diagnostic::warning(
                    "W0408",
                    format!("the relations of this rule for `{trigger}` contradict each other"),
                    rule.span,
                )
                .with_label("no times satisfy these relations and the tokens' duration bounds");
                let mut durations = Vec::new();
                for why in cycle {
                    match why {
                        Why::Relation(r) => {
                            d = d.with_secondary(rule.relations[r].span, "in the contradiction");
                        }
                        Why::Duration(k) => {
                            let (label, value) = match k {
                                0 => (format!("`{trigger}`"), sync.value),
                                _ => (
                                    format!("`{}`", rule.targets[k - 1].label),
                                    rule.targets[k - 1].value,
                                ),
                            };
                            durations
                                .push(format!("{label} lasts {}", self.dom.values[value].duration));
                        }
                        Why::Given => {}
                    }
                }
                if !durations.is_empty() {
                    d = d.with_note(format!("with the durations: {}", durations.join(", ")));
                }
                self.out.domain.push(
                    d.with_note(
                        "checked on the rule's own tokens, whichever tokens they unify with",
                    )
                    .with_note(
                        "the planner never applies this rule: a token that needs it has no plan; \
                         PLATINUm loads such domains too and plans their other problems",
                    ),
                );
            }
        }
    }

    fn reachability(&mut self, p: &Problem) {
        let dom = self.dom;
        let origin = Bound::Finite(p.origin);
        for (tid, tl) in dom.timelines.iter_enumerated() {
            if tl.external
                || dom.component_types[dom.timeline_type(tid)]
                    .kind
                    .is_resource()
            {
                continue;
            }
            let facts: Vec<&ProblemToken> = p
                .tokens
                .iter()
                .filter(|t| t.timeline == tid && t.kind == TokenKind::Fact)
                .collect();
            // Without a fact that may start at the origin, any value may open the timeline.
            if !facts.iter().any(|f| f.window.start.contains(origin)) {
                continue;
            }
            let mut reached = vec![false; dom.values.len()];
            let mut stack: Vec<ValueId> = facts.iter().map(|f| f.value).collect();
            while let Some(v) = stack.pop() {
                if std::mem::replace(&mut reached[v.index()], true) {
                    continue;
                }
                stack.extend(
                    dom.values[v]
                        .transitions
                        .iter()
                        .map(|t| t.to)
                        .filter(|w| !reached[w.index()]),
                );
            }
            for goal in p
                .tokens
                .iter()
                .filter(|t| t.timeline == tid && t.kind == TokenKind::Goal)
            {
                if !reached[goal.value.index()] {
                    self.out.problem.push(
                        Diagnostic::error(
                            "E0402",
                            format!("goal `{}` can never be reached", goal.label),
                            goal.span,
                        )
                        .with_label(format!(
                            "no path of transitions leads to `{}` from the facts on `{}`",
                            dom.values[goal.value].name,
                            dom.timeline_name(tid)
                        )),
                    );
                }
            }
            for &v in dom.timeline_values(tid) {
                if !reached[v.index()] {
                    let val = &dom.values[v];
                    self.out.domain.push(
                        Diagnostic::warning(
                            "W0401",
                            format!(
                                "value `{}` cannot be reached on timeline `{}`",
                                val.name,
                                dom.timeline_name(tid)
                            ),
                            value_span(val),
                        )
                        .with_label("no path of transitions leads here from the timeline's facts"),
                    );
                }
            }
        }
    }

    fn windows(&mut self, p: &Problem) {
        let dom = self.dom;
        let span = Interval::finite(p.origin, p.horizon);
        // Point 0 is the time origin 0; token k has points 2k+1 (start) and 2k+2 (end).
        let mut g = Stn::new(1 + 2 * p.tokens.len());
        let point =
            |t: ProblemTokenId, pt: Point| 1 + 2 * t.index() + usize::from(pt == Point::End);
        let mut reported = false;
        for (id, t) in p.tokens.iter_enumerated() {
            let value = &dom.values[t.value];
            if t.window.duration.intersect(&value.duration).is_empty() {
                reported = true;
                self.out.problem.push(
                    Diagnostic::error(
                        "E0411",
                        format!(
                            "`{}` has duration window {} but `{}` lasts {}",
                            t.label, t.window.duration, value.name, value.duration
                        ),
                        t.span,
                    )
                    .with_label("no duration satisfies both"),
                );
            }
            let outside = |w: &Interval| w.intersect(&span).is_empty();
            if outside(&t.window.start) || outside(&t.window.end) {
                // Facts are given, not planned: one outside the horizon is a malformed problem
                // (PLATINUm rejects it); a goal there is merely unreachable.
                let d = if t.kind == TokenKind::Goal {
                    Diagnostic::warning(
                        "W0412",
                        format!("goal `{}` lies outside the horizon {span}", t.label),
                        t.span,
                    )
                } else {
                    Diagnostic::error(
                        "E0412",
                        format!("fact `{}` lies outside the horizon {span}", t.label),
                        t.span,
                    )
                };
                self.out
                    .problem
                    .push(d.with_label(format!("start {} end {}", t.window.start, t.window.end)));
            }
            let (s, e) = (point(id, Point::Start), point(id, Point::End));
            g.add(0, s, t.window.start);
            g.add(0, e, t.window.end);
            g.add(s, e, t.window.duration);
            g.add(s, e, value.duration);
        }
        for c in &p.temporal {
            g.add(
                point(c.from.token, c.from.point),
                point(c.to.token, c.to.point),
                c.bounds,
            );
        }
        // After an E0411 the network is inconsistent for the reason already given.
        if !reported && !g.consistent() {
            self.out.problem.push(
                Diagnostic::error(
                    "E0409",
                    format!(
                        "the windows and relations of problem `{}` contradict each other",
                        p.name
                    ),
                    p.span,
                )
                .with_label("no times satisfy every AT window, duration and relation"),
            );
        }
    }
}

/// Times as exact integers with the infinities far beyond every sum of finite bounds.
const FAR: i128 = i128::MAX / 8;

fn lo(b: Bound) -> i128 {
    match b {
        Bound::Finite(v) => i128::from(v),
        Bound::NegInf => -FAR,
        Bound::PosInf => FAR,
    }
}

fn show(t: i128) -> String {
    match t {
        t if t >= FAR / 2 => "+INF".to_string(),
        t if t <= -FAR / 2 => "-INF".to_string(),
        t => t.to_string(),
    }
}

/// An observation's windows tightened by its duration: the times it can really take.
#[derive(Clone, Copy)]
struct Placed {
    token: ProblemTokenId,
    start: (i128, i128),
    end: (i128, i128),
}

impl Placed {
    fn new(dom: &Domain, id: ProblemTokenId, t: &ProblemToken) -> Placed {
        let d = t.window.duration.intersect(&dom.values[t.value].duration);
        let (dl, du) = (lo(d.lb), lo(d.ub));
        let (mut s, mut e) = (
            (lo(t.window.start.lb), lo(t.window.start.ub)),
            (lo(t.window.end.lb), lo(t.window.end.ub)),
        );
        // Two rounds of the triangle origin–start–end: exact for one token's three points.
        for _ in 0..2 {
            e = (e.0.max(s.0 + dl), e.1.min(s.1.saturating_add(du)));
            s = (s.0.max(e.0.saturating_sub(du)), s.1.min(e.1 - dl));
        }
        Placed {
            token: id,
            start: s,
            end: e,
        }
    }

    /// Whether `self` can end before `other` starts.
    fn may_precede(&self, other: &Placed) -> bool {
        self.end.0 <= other.start.1
    }
}

/// What a constraint of an [`Stn`] stands for, so that a contradiction can be explained.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Why {
    /// Nothing to name.
    Given,
    /// The duration bounds of a rule's token (0: the trigger, k: target k − 1).
    Duration(usize),
    /// The rule's relation of this index.
    Relation(usize),
}

impl Validator<'_> {
    /// The observations of each external timeline, as nature lays them out: overlapping
    /// observations (E0413), gaps from the origin or between observations that no path of
    /// transitions can fill (E0415), and a last observation nothing can follow before the
    /// horizon (W0415: the planner states nothing after the last observation). Only what
    /// is certain is reported: an order the windows leave open is not checked, nor are
    /// parameters, so an error means that no layout exists.
    fn observation_layouts(&mut self, p: &Problem) {
        let dom = self.dom;
        for tl in dom.timelines.ids() {
            if !dom.timelines[tl].external
                || dom.component_types[dom.timeline_type(tl)]
                    .kind
                    .is_resource()
            {
                continue;
            }
            let mut obs: Vec<Placed> = p
                .tokens
                .iter_enumerated()
                .filter(|(_, t)| t.timeline == tl && t.kind == TokenKind::Observation)
                .map(|(id, t)| Placed::new(dom, id, t))
                .filter(|o| o.start.0 <= o.start.1 && o.end.0 <= o.end.1)
                .collect();
            if obs.is_empty() {
                continue;
            }
            obs.sort_by_key(|o| (o.start.0, o.end.0, o.token));
            let mut overlapping = vec![false; obs.len()];
            for i in 0..obs.len() {
                for j in i + 1..obs.len() {
                    let (a, b) = (&obs[i], &obs[j]);
                    if !a.may_precede(b) && !b.may_precede(a) {
                        overlapping[i] = true;
                        overlapping[j] = true;
                        self.overlap(tl, p, a, b);
                    }
                }
            }
            if overlapping.iter().any(|&o| o) {
                continue;
            }
            // Certain neighbours: `a` before `b`, never the other way, nothing between.
            let certainly_first =
                |o: &Placed| obs.iter().all(|c| c.token == o.token || !c.may_precede(o));
            let certainly_last =
                |o: &Placed| obs.iter().all(|c| c.token == o.token || !o.may_precede(c));
            let first = &obs[0];
            if certainly_first(first) && first.start.0 > i128::from(p.origin) {
                self.opening(tl, p, first);
            }
            let last = &obs[obs.len() - 1];
            if certainly_last(last) && last.end.1 < i128::from(p.horizon) {
                self.closing(tl, p, last);
            }
            for w in obs.windows(2) {
                let (a, b) = (&w[0], &w[1]);
                let between = obs.iter().any(|c| {
                    c.token != a.token && c.token != b.token && a.may_precede(c) && c.may_precede(b)
                });
                if a.may_precede(b) && !b.may_precede(a) && !between {
                    self.gap(tl, p, a, b);
                }
            }
        }
    }

    fn overlap(&mut self, tl: TimelineId, p: &Problem, a: &Placed, b: &Placed) {
        let (ta, tb) = (&p.tokens[a.token], &p.tokens[b.token]);
        self.out.problem.push(
            Diagnostic::error(
                "E0413",
                format!(
                    "observations `{}` and `{}` of `{}` overlap",
                    ta.label,
                    tb.label,
                    self.dom.timeline_name(tl)
                ),
                tb.span,
            )
            .with_label(format!(
                "starts by {} at the latest, ends at {} at the earliest",
                show(b.start.1),
                show(b.end.0)
            ))
            .with_secondary(
                ta.span,
                format!(
                    "starts by {} at the latest, ends at {} at the earliest",
                    show(a.start.1),
                    show(a.end.0)
                ),
            )
            .with_note("an external timeline holds one value at a time: neither can end before the other starts"),
        );
    }

    fn opening(&mut self, tl: TimelineId, p: &Problem, first: &Placed) {
        let t = &p.tokens[first.token];
        let has_pred = self.dom.timeline_values(tl).iter().any(|&v| {
            self.dom.values[v]
                .transitions
                .iter()
                .any(|x| x.to == t.value)
        });
        if !has_pred {
            self.out.problem.push(
                Diagnostic::error(
                    "E0415",
                    format!(
                        "nothing can precede observation `{}`, which starts after the origin {}",
                        t.label, p.origin
                    ),
                    t.span,
                )
                .with_label(format!(
                    "starts at {} at the earliest; no value of `{}` has `{}` as successor",
                    show(first.start.0),
                    self.dom.timeline_name(tl),
                    self.dom.values[t.value].name
                )),
            );
        }
    }

    fn closing(&mut self, tl: TimelineId, p: &Problem, last: &Placed) {
        let t = &p.tokens[last.token];
        if self.dom.values[t.value].transitions.is_empty() {
            self.out.problem.push(
                Diagnostic::warning(
                    "W0415",
                    format!(
                        "nothing can follow observation `{}`, which ends before the horizon {}",
                        t.label, p.horizon
                    ),
                    t.span,
                )
                .with_label(format!(
                    "ends by {} at the latest; `{}` has no successor on `{}`",
                    show(last.end.1),
                    self.dom.values[t.value].name,
                    self.dom.timeline_name(tl)
                ))
                .with_note("nature's timeline after its last observation is unknown: no plan may rely on it"),
            );
        }
    }

    /// The gap from `a`'s end to `b`'s start, filled by `a`'s value meeting `b`'s at once or
    /// through filler values.
    fn gap(&mut self, tl: TimelineId, p: &Problem, a: &Placed, b: &Placed) {
        let dom = self.dom;
        let (ta, tb) = (&p.tokens[a.token], &p.tokens[b.token]);
        let (g_lo, g_hi) = ((b.start.0 - a.end.1).max(0), b.start.1 - a.end.0);
        let from = &dom.values[ta.value];
        let direct = from.transitions.iter().any(|x| x.to == tb.value);
        if direct && g_lo == 0 {
            return;
        }
        let fill = fillers(dom, tl, ta.value, tb.value);
        let why = match fill {
            Some(f) if f.min <= g_hi && f.max >= g_lo => return,
            Some(f) if f.min > g_hi => format!(
                "the shortest filling ({}) lasts at least {}, but the gap is at most {}",
                f.shortest
                    .iter()
                    .map(|&v| format!("`{}`", dom.values[v].name))
                    .collect::<Vec<_>>()
                    .join(", "),
                show(f.min),
                show(g_hi)
            ),
            Some(f) => format!(
                "the values that can fill it last at most {} together, but the gap is at least {}",
                show(f.max),
                show(g_lo)
            ),
            None if direct => format!(
                "`{}` can only meet `{}` at once, but the gap is at least {}",
                from.name,
                dom.values[tb.value].name,
                show(g_lo)
            ),
            None => format!(
                "no path of transitions leads from `{}` to `{}`",
                from.name, dom.values[tb.value].name
            ),
        };
        self.out.problem.push(
            Diagnostic::error(
                "E0415",
                format!(
                    "nature cannot fill the gap between observations `{}` and `{}` of `{}`",
                    ta.label,
                    tb.label,
                    dom.timeline_name(tl)
                ),
                tb.span,
            )
            .with_label(why)
            .with_secondary(
                ta.span,
                format!(
                    "ends in [{}, {}]",
                    show(a.end.0),
                    show(a.end.1)
                ),
            )
            .with_note(format!(
                "the gap lasts between {} and {}; the fillers are nature's, along `{}`'s transitions",
                show(g_lo),
                show(g_hi),
                dom.timeline_name(tl)
            )),
        );
    }
}

/// What the values strictly between `from` and `to` can last, over the paths
/// `from → v1 → … → vk → to` with k ≥ 1 of a timeline's transitions.
struct Fillers {
    /// The least sum of minimal durations.
    min: i128,
    /// A path achieving it.
    shortest: Vec<ValueId>,
    /// The greatest sum of maximal durations (`FAR` when unbounded: a cycle, or a value
    /// without upper bound, on some path).
    max: i128,
}

fn fillers(dom: &Domain, tl: TimelineId, from: ValueId, to: ValueId) -> Option<Fillers> {
    let vals = dom.timeline_values(tl);
    let pos = |v: ValueId| vals.iter().position(|&w| w == v);
    let n = vals.len();
    let succ: Vec<Vec<usize>> = vals
        .iter()
        .map(|&v| {
            dom.values[v]
                .transitions
                .iter()
                .filter_map(|x| pos(x.to))
                .collect()
        })
        .collect();
    let (src, dst) = (pos(from)?, pos(to)?);
    // Forward from `from`'s successors, backward from `to`'s predecessors.
    let mut fwd = vec![false; n];
    let mut stack: Vec<usize> = succ[src].clone();
    while let Some(v) = stack.pop() {
        if !std::mem::replace(&mut fwd[v], true) {
            stack.extend(&succ[v]);
        }
    }
    let mut bwd = vec![false; n];
    let mut stack: Vec<usize> = (0..n).filter(|&v| succ[v].contains(&dst)).collect();
    while let Some(v) = stack.pop() {
        if !std::mem::replace(&mut bwd[v], true) {
            stack.extend((0..n).filter(|&u| succ[u].contains(&v)));
        }
    }
    let mid: Vec<bool> = (0..n).map(|v| fwd[v] && bwd[v]).collect();
    if !mid.iter().any(|&m| m) {
        return None;
    }
    let dur = |v: usize| dom.values[vals[v]].duration;
    // Least sum of minimal durations: Dijkstra over the middle values.
    let mut dist = vec![FAR; n];
    let mut prev = vec![usize::MAX; n];
    let mut done = vec![false; n];
    for &v in &succ[src] {
        if mid[v] {
            dist[v] = dist[v].min(lo(dur(v).lb));
        }
    }
    while let Some(u) = (0..n)
        .filter(|&v| mid[v] && !done[v] && dist[v] < FAR)
        .min_by_key(|&v| dist[v])
    {
        done[u] = true;
        for &w in &succ[u] {
            let d = dist[u] + lo(dur(w).lb);
            if mid[w] && d < dist[w] {
                dist[w] = d;
                prev[w] = u;
            }
        }
    }
    let end = (0..n)
        .filter(|&v| mid[v] && succ[v].contains(&dst))
        .min_by_key(|&v| dist[v])?;
    let mut shortest = vec![vals[end]];
    let mut v = end;
    while prev[v] != usize::MAX && shortest.len() <= n {
        v = prev[v];
        shortest.push(vals[v]);
    }
    shortest.reverse();
    // Greatest sum of maximal durations: unbounded with a cycle or an unbounded value among
    // the middle values, else the longest path of the acyclic middle.
    let max = if (0..n).any(|v| mid[v] && dur(v).ub == Bound::PosInf) {
        FAR
    } else {
        longest(&succ, &mid, src, dst, |v| lo(dur(v).ub))
    };
    Some(Fillers {
        min: dist[end],
        shortest,
        max,
    })
}

/// The longest path from `src`'s successors to `dst`'s predecessors through `mid` (node
/// weights), `FAR` when `mid` holds a cycle.
fn longest(
    succ: &[Vec<usize>],
    mid: &[bool],
    src: usize,
    dst: usize,
    weight: impl Fn(usize) -> i128,
) -> i128 {
    let n = succ.len();
    // Kahn's order of the middle subgraph; a leftover node lies on a cycle.
    let mut indeg = vec![0usize; n];
    for u in (0..n).filter(|&u| mid[u]) {
        for &w in succ[u].iter().filter(|&&w| mid[w]) {
            indeg[w] += 1;
        }
    }
    let mut order: Vec<usize> = (0..n).filter(|&v| mid[v] && indeg[v] == 0).collect();
    let mut i = 0;
    while i < order.len() {
        let u = order[i];
        i += 1;
        for &w in succ[u].iter().filter(|&&w| mid[w]) {
            indeg[w] -= 1;
            if indeg[w] == 0 {
                order.push(w);
            }
        }
    }
    if order.len() < mid.iter().filter(|&&m| m).count() {
        return FAR;
    }
    let mut best = vec![-FAR; n];
    for &v in &succ[src] {
        if mid[v] {
            best[v] = weight(v);
        }
    }
    for &u in &order {
        if best[u] == -FAR {
            continue;
        }
        for &w in succ[u].iter().filter(|&&w| mid[w]) {
            best[w] = best[w].max(best[u] + weight(w));
        }
    }
    (0..n)
        .filter(|&v| mid[v] && succ[v].contains(&dst))
        .map(|v| best[v])
        .max()
        .unwrap_or(-FAR)
}

/// A simple temporal network, for consistency only: Bellman–Ford from a virtual source over
/// exact `i128` weights (no overflow whatever the path length), `O(points · constraints)`.
struct Stn {
    n: usize,
    /// `(x, y, w, why)`: `y − x ≤ w`. Infinite weights are left out (they never constrain).
    edges: Vec<(usize, usize, i128, Why)>,
}

impl Stn {
    fn new(n: usize) -> Stn {
        Stn {
            n,
            edges: Vec::new(),
        }
    }

    /// `y − x ∈ bounds`: `y − x ≤ ub` and `x − y ≤ −lb`.
    fn add(&mut self, x: usize, y: usize, b: Interval) {
        self.add_because(x, y, b, Why::Given);
    }

    fn add_because(&mut self, x: usize, y: usize, b: Interval, why: Why) {
        if let Bound::Finite(u) = b.ub {
            self.edges.push((x, y, i128::from(u), why));
        }
        if let Bound::Finite(l) = b.lb {
            self.edges.push((y, x, -i128::from(l), why));
        }
        if b.is_empty() {
            // Only reachable with +INF lower or -INF upper bounds, which lowering rejects;
            // an empty interval is a contradiction on its own.
            self.edges.push((x, x, -1, why));
        }
    }

    fn consistent(self) -> bool {
        self.negative_cycle().is_none()
    }

    /// `None` when consistent; else what the constraints of one negative cycle stand for
    /// (sorted, without repetition).
    fn negative_cycle(&self) -> Option<Vec<Why>> {
        // Distances from a virtual source joined to every point by weight 0; `pred` is the
        // edge that last lowered each point.
        let mut dist = vec![0i128; self.n];
        let mut pred = vec![usize::MAX; self.n];
        let mut last = None;
        for _ in 0..=self.n {
            last = None;
            for (e, &(x, y, w, _)) in self.edges.iter().enumerate() {
                if dist[x] + w < dist[y] {
                    dist[y] = dist[x] + w;
                    pred[y] = e;
                    last = Some(y);
                }
            }
            last?;
        }
        // Lowered in the last pass: `n` steps back along `pred` land on the cycle.
        let mut v = last?;
        for _ in 0..self.n {
            match pred[v] {
                usize::MAX => return Some(Vec::new()),
                e => v = self.edges[e].0,
            }
        }
        let (start, mut why) = (v, Vec::new());
        loop {
            let e = pred[v];
            if e == usize::MAX {
                break;
            }
            why.push(self.edges[e].3);
            v = self.edges[e].0;
            if v == start || why.len() > self.n {
                break;
            }
        }
        why.sort_unstable();
        why.dedup();
        Some(why)
    }
}

/// Strongly connected components (Tarjan, iterative) of the subgraph induced by `keep`.
fn tarjan(
    n: usize,
    keep: impl Fn(usize) -> bool,
    succ: impl Fn(usize) -> Vec<usize>,
) -> Vec<Vec<usize>> {
    const UNSEEN: usize = usize::MAX;
    let mut index = vec![UNSEEN; n];
    let mut low = vec![0; n];
    let mut on_stack = vec![false; n];
    let mut stack = Vec::new();
    let mut comps = Vec::new();
    let mut next = 0;
    for root in (0..n).filter(|&v| keep(v)) {
        if index[root] != UNSEEN {
            continue;
        }
        let mut work: Vec<(usize, Vec<usize>, usize)> = vec![(root, succ(root), 0)];
        index[root] = next;
        low[root] = next;
        next += 1;
        stack.push(root);
        on_stack[root] = true;
        while let Some((v, ws, i)) = work.last_mut() {
            let v = *v;
            if let Some(&w) = ws.get(*i) {
                *i += 1;
                if index[w] == UNSEEN {
                    index[w] = next;
                    low[w] = next;
                    next += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    work.push((w, succ(w), 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            work.pop();
            if let Some((u, _, _)) = work.last() {
                low[*u] = low[*u].min(low[v]);
            }
            if low[v] == index[v] {
                let mut comp = Vec::new();
                while let Some(w) = stack.pop() {
                    on_stack[w] = false;
                    comp.push(w);
                    if w == v {
                        break;
                    }
                }
                comp.sort_unstable();
                comps.push(comp);
            }
        }
    }
    comps.sort();
    comps
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stn_detects_negative_cycles() {
        let mut g = Stn::new(2);
        g.add(0, 1, Interval::finite(5, 10));
        assert!(g.consistent());
        let mut g = Stn::new(3);
        g.add(0, 1, Interval::finite(5, 10));
        g.add(1, 2, Interval::finite(5, 10));
        g.add(0, 2, Interval::finite(0, 9));
        assert!(!g.consistent());
        let mut g = Stn::new(2);
        g.add(0, 1, Interval::new(Bound::Finite(3), Bound::PosInf));
        g.add(1, 0, Interval::new(Bound::NegInf, Bound::PosInf));
        assert!(g.consistent());
        // Long chains of extreme weights: exact, no overflow.
        let m = crate::time::MAX_FINITE;
        let mut g = Stn::new(101);
        for i in 0..100 {
            g.add(i, i + 1, Interval::finite(m, m));
        }
        g.add(
            0,
            100,
            Interval::new(Bound::Finite(-m), Bound::Finite(100 * m - 1)),
        );
        assert!(!g.consistent());
        let mut g = Stn::new(101);
        for i in 0..100 {
            g.add(i, i + 1, Interval::finite(m, m));
        }
        g.add(
            0,
            100,
            Interval::new(Bound::Finite(100 * m / 2), Bound::PosInf),
        );
        assert!(g.consistent());
    }

    /// Floyd–Warshall over i128 as an independent oracle.
    fn fw_consistent(n: usize, cs: &[(usize, usize, i64, Option<i64>)]) -> bool {
        const INF: i128 = i128::MAX / 4;
        let mut d = vec![vec![INF; n]; n];
        for (i, row) in d.iter_mut().enumerate() {
            row[i] = 0;
        }
        for &(x, y, l, u) in cs {
            if let Some(u) = u {
                d[x][y] = d[x][y].min(u as i128);
            }
            d[y][x] = d[y][x].min(-(l as i128));
        }
        for k in 0..n {
            for i in 0..n {
                for j in 0..n {
                    if d[i][k] < INF && d[k][j] < INF && d[i][k] + d[k][j] < d[i][j] {
                        d[i][j] = d[i][k] + d[k][j];
                    }
                }
            }
        }
        (0..n).all(|i| d[i][i] >= 0)
    }

    proptest::proptest! {
        #[test]
        fn bellman_ford_agrees_with_floyd_warshall(
            n in 1usize..6,
            cs in proptest::collection::vec((0usize..6, 0usize..6, -10i64..10, proptest::option::of(0i64..15)), 0..12),
        ) {
            let cs: Vec<_> = cs.into_iter()
                .map(|(x, y, l, u)| (x % n, y % n, l, u.map(|u| l + u)))
                .collect();
            let mut g = Stn::new(n);
            for &(x, y, l, u) in &cs {
                g.add(x, y, Interval::new(Bound::Finite(l), u.map_or(Bound::PosInf, Bound::Finite)));
            }
            proptest::prop_assert_eq!(g.consistent(), fw_consistent(n, &cs));
        }
    }

    #[test]
    fn tarjan_finds_cycles_in_kept_subgraph() {
        // 0 -> 1 -> 2 -> 0, 2 -> 3, 3 -> 3; node 4 not kept.
        let edges = [vec![1], vec![2], vec![0, 3], vec![3, 4], vec![0]];
        let comps = tarjan(
            5,
            |v| v != 4,
            |v| edges[v].iter().copied().filter(|&w| w != 4).collect(),
        );
        assert_eq!(comps, vec![vec![0, 1, 2], vec![3]]);
    }
}
