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
//! | E0408 | a synchronization rule's relations contradict each other or its tokens' durations |
//! | E0409 | the problem's windows, durations and relations contradict each other |
//! | E0410 | a cycle of zero-duration values with no way out (a timeline entering it can never advance) |
//! | E0411 | a fact's or goal's duration window excludes every duration of its value |
//! | E0412 | a fact's (or observation's) start or end window lies outside `[origin, horizon]` |
//! | W0401 | a value cannot be reached on a timeline from the timeline's facts |
//! | W0402 | (no problem) a value has no predecessor: it can only start a timeline |
//! | W0403 | a value has no successor: a token of it must last until the horizon |
//! | W0404 | a value's minimum duration exceeds the horizon |
//! | W0405 | an uncontrollable value without upper duration bound |
//! | W0407 | a synchronization target that no relation constrains |
//! | W0410 | a cycle of zero-duration values (a timeline may loop in it without time passing) |
//! | W0412 | a goal's start or end window lies outside `[origin, horizon]` (no plan reaches it) |
//! | W0414 | a resource component type (accepted, but not supported by the planner) |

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
    v.resources();
    v.durations();
    v.successors(problem.is_none());
    v.zero_cycles();
    v.synchronizations();
    if let Some(p) = problem {
        v.reachability(p);
        v.windows(p);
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
    fn resources(&mut self) {
        for t in &self.dom.component_types {
            if t.kind.is_resource() {
                self.out.domain.push(
                    Diagnostic::warning(
                        "W0414",
                        format!(
                            "resource component type `{}` is not supported by the planner",
                            t.name
                        ),
                        t.span,
                    )
                    .with_label("accepted and modelled, but planning with it is rejected"),
                );
            }
        }
    }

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
                    .with_label("a token of this value must last until the horizon"),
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
            let mut g = Stn::new(2 * (rule.targets.len() + 1));
            g.add(0, 1, self.dom.values[sync.value].duration);
            for (i, t) in rule.targets.iter().enumerate() {
                g.add(
                    2 * (i + 1),
                    2 * (i + 1) + 1,
                    self.dom.values[t.value].duration,
                );
            }
            for c in &rule.temporal {
                g.add(
                    point(c.from.token, c.from.point),
                    point(c.to.token, c.to.point),
                    c.bounds,
                );
            }
            if !g.consistent() {
                let trigger = &self.dom.values[sync.value].name;
                self.out.domain.push(
                    Diagnostic::error(
                        "E0408",
                        format!("the relations of this rule for `{trigger}` contradict each other"),
                        rule.span,
                    )
                    .with_label("no times satisfy these relations and the tokens' duration bounds")
                    .with_note(
                        "checked on the rule's own tokens, whichever tokens they unify with",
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

/// A simple temporal network, for consistency only: Bellman–Ford from a virtual source over
/// exact `i128` weights (no overflow whatever the path length), `O(points · constraints)`.
struct Stn {
    n: usize,
    /// `(x, y, w)`: `y − x ≤ w`. Infinite weights are left out (they never constrain).
    edges: Vec<(usize, usize, i128)>,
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
        if let Bound::Finite(u) = b.ub {
            self.edges.push((x, y, i128::from(u)));
        }
        if let Bound::Finite(l) = b.lb {
            self.edges.push((y, x, -i128::from(l)));
        }
        if b.is_empty() {
            // Only reachable with +INF lower or -INF upper bounds, which lowering rejects;
            // an empty interval is a contradiction on its own.
            self.edges.push((x, x, -1));
        }
    }

    fn consistent(self) -> bool {
        // Distances from a virtual source joined to every point by weight 0.
        let mut dist = vec![0i128; self.n];
        for _ in 0..=self.n {
            let mut changed = false;
            for &(x, y, w) in &self.edges {
                if dist[x] + w < dist[y] {
                    dist[y] = dist[x] + w;
                    changed = true;
                }
            }
            if !changed {
                return true;
            }
        }
        false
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
