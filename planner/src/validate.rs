//! The independent plan validator: checks a [`Plan`] against its [`Domain`] and [`Problem`].
//!
//! It shares no code with the search: it reads the plan's own network, computes its all-pairs
//! distances with its own Floyd–Warshall, and checks every rule against them.
//!
//! Semantics. The plan's network `N` (requirement links, and contingent links read as the
//! intervals nature stays in) defines the set of schedules the plan admits. A temporal
//! constraint `Y − X ∈ [l, u]` is **entailed** when every schedule of `N` satisfies it, that
//! is `d(X, Y) ≤ u` and `d(Y, X) ≤ −l` in `N`'s distance graph. Whatever a (dynamic) executor
//! of the plan does, its schedule is one of `N`'s, so entailed constraints hold at execution.
//! The validator requires, for a valid plan:
//! - **horizon**: the plan's origin and horizon are the problem's; `N` is consistent;
//! - **timelines**: one plan timeline per domain timeline (by `Component.timeline`), with the
//!   same external flag (a resource's may be absent: no activity); consecutive tokens of a
//!   state variable share their time point (or are entailed equal);
//!   coverage follows the plan's `complete_timelines` (absent: `true`, the rule old plan files
//!   were made under). With `false` (PLATINUm's rule, the planner's default), a planned
//!   timeline's head and tail are open: its first start need not be at the origin nor its last
//!   end at the horizon, a timeline may have no token at all, and every token lies inside
//!   `[origin, horizon]` in every schedule (first start and every end entailed there). With
//!   `true`, planned timelines cover `[origin, horizon]` (first start entailed at the origin,
//!   last end entailed at or after the horizon: the horizon never cuts a token short, whatever
//!   nature does); every token ends inside `[origin, horizon]` in every schedule, except the
//!   last one when it is `planned` (the filler that covers the horizon), which must start
//!   inside it (PLATINUm keeps every token inside; keen lets the covering filler run on so
//!   that nature is never cut short);
//! - **values**: each token's value belongs to its timeline's type, with one parameter per
//!   declared parameter, each inside its type, and the value's controllability (external
//!   timelines: uncontrollable);
//! - **durations**: controllable tokens: `end − start` entailed within the value's bounds;
//!   uncontrollable tokens of planned timelines: a contingent link `start → end` whose bounds are
//!   the value's duration bounds (for facts, intersected with the fact's duration window `D`:
//!   the problem states what nature does), or, for a fact, a link from the origin over exactly
//!   its end window with `D` entailed from its start (nature's promise of a window narrower
//!   than the duration); the stored `start_window`, `end_window` and `duration`
//!   are exactly the ones `N` implies;
//! - **external timelines** (nature's): the first token starts at the origin, every token ends
//!   at a contingent point; a *filler* (an observation without a label: nature's behaviour in a
//!   gap, which the problem does not declare) is linked from its start over exactly its value's
//!   bounded duration, except the one right before a declared observation, linked from the
//!   origin over exactly that observation's declared start window with every point of the
//!   window within the filler value's duration of every start nature may give the filler;
//! - **successions**: each next value is an allowed successor (`MEETS`) and the transition's
//!   parameter constraints hold;
//! - **resources** (`resource`, whose documentation has the argument): a timeline is a
//!   resource exactly when its component is, with the domain's bounds; its tokens are
//!   activities of that resource's kind with amounts in range, inside the horizon, and no
//!   sequence (no succession, shared point or coverage rule); every bound holds in every
//!   schedule of `N` at every instant, decided exactly as the heaviest cut of the activities'
//!   events (a maximum-weight closure), the violation naming the activities, the amounts, the
//!   level and the instants of a schedule that breaks it;
//! - **synchronizations**: for each token of a planned timeline whose value triggers a
//!   synchronization, except facts (given, not planned: PLATINUm expands goals only), *some*
//!   rule and *some* assignment of its targets to distinct other tokens, never fillers
//!   (right timeline and value) make every temporal constraint of the rule entailed and every
//!   parameter constraint true. Fixing one assignment for all schedules is stronger than asking
//!   each schedule for its own witnesses; it is what a planner that posts the rule's constraints
//!   produces. `<!>`/`<?>` describe how the planner obtained a target and are not checked;
//! - **problem**: facts, goals and observations are matched to distinct plan tokens (facts to
//!   `fact` tokens, and no other token may be a `fact`; same
//!   timeline and value, parameters equal to the bindings and to each other where a variable is
//!   shared, problem parameter constraints true, AT windows entailed, problem relations entailed);
//!   observations are nature's promise, stated exactly: with `[p, q]` the range nature's links
//!   give an observation's start (`[0, 0]` at the origin), `W` its end window and `D` its
//!   value's duration within its duration window, its end is a contingent point linked either
//!   from the origin over exactly `W` with every duration from every start inside `D`, or from
//!   its start over exactly `D` with every end inside `W`, and `[p, q]` lies in its start
//!   window (the rule of `planner::search`'s *Observations*, checked here on its own).
//!
//! Parameter constraints are evaluated on bound parameters; a constraint over an open parameter
//! (a range or set in the plan) counts as satisfied only when every value of the open domains
//! satisfies it (checked by enumeration when the domains are small, else reported).

use std::collections::HashMap;
use std::fmt;

use domain_lang::model::{
    self as m, CmpOp, Domain, EnumOperand, Id, ParamConstraint, ParamTypeKind, Problem,
    ProblemTokenId, SyncParam, TimelineId, TransitionParam, ValueId,
};
use domain_lang::relation::Point;
use serde::Serialize;

use crate::plan::{Controllability, Plan, TimePointId, Token, TokenId, TokenRole};
use crate::time::{Bound, Interval, PlanInterval};

mod resource;

pub use resource::{ActivityRef, ResourceBound, ResourceViolation};

/// What a violation is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ViolationKind {
    /// The plan file is structurally broken.
    Malformed,
    /// Origin or horizon differ from the problem's.
    Horizon,
    /// The network has no schedule.
    Inconsistent,
    /// A timeline is missing, unknown, duplicated, or does not cover the horizon.
    Timeline,
    /// A value, parameter or controllability is wrong.
    Value,
    /// A duration is not the value's.
    Duration,
    /// A stored window is not what the network implies.
    Window,
    /// Two consecutive tokens are not an allowed succession.
    Succession,
    /// A synchronization rule is not satisfied.
    Synchronization,
    /// A fact, goal or observation of the problem is not in the plan.
    Problem,
    /// A resource bound (capacity, least or greatest level) is broken in some schedule of the
    /// network: the violation's `resource` names the activities and the instants.
    Resource,
    /// The envelope of a resource may break a bound, but no schedule that breaks it could be
    /// confirmed. Rejected all the same: the validator accepts only what it proves.
    ResourceNotProven,
}

fn role_name(r: TokenRole) -> &'static str {
    match r {
        TokenRole::Fact => "fact",
        TokenRole::Goal => "goal",
        TokenRole::Planned => "planned token",
        TokenRole::Observation => "observation",
    }
}

/// One precise violation.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Violation {
    /// Its kind.
    pub kind: ViolationKind,
    /// The token concerned, when there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub token: Option<TokenId>,
    /// The rule concerned (`Comp.tl.Value` of a synchronization, a transition, a problem label).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rule: Option<String>,
    /// What is wrong, with the times involved.
    pub message: String,
    /// For [`ViolationKind::Resource`]: the bound, the level reached, the activities and the
    /// instants, as data (the message is its text rendering).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resource: Option<Box<ResourceViolation>>,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.kind)?;
        if let Some(t) = self.token {
            write!(f, " token #{}", t.0)?;
        }
        if let Some(r) = &self.rule {
            write!(f, " [{r}]")?;
        }
        write!(f, ": {}", self.message)
    }
}

/// The verdict: valid when there is no violation.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Report {
    /// Every violation found.
    pub violations: Vec<Violation>,
}

impl Report {
    /// Whether the plan is valid.
    pub fn is_valid(&self) -> bool {
        self.violations.is_empty()
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_valid() {
            return writeln!(f, "plan is valid");
        }
        writeln!(
            f,
            "plan is NOT valid: {} violation(s)",
            self.violations.len()
        )?;
        for v in &self.violations {
            writeln!(f, "  {v}")?;
        }
        Ok(())
    }
}

/// All-pairs distances of the plan's network; `None` = +∞.
struct Distances {
    n: usize,
    d: Vec<Option<i64>>,
}

impl Distances {
    fn of(plan: &Plan) -> Result<Distances, String> {
        let n = plan.network.time_points.len();
        let mut d = vec![None; n * n];
        for i in 0..n {
            d[i * n + i] = Some(0);
        }
        let mut tighten = |x: TimePointId, y: TimePointId, w: Bound| {
            if let Bound::Finite(w) = w {
                let c = &mut d[x.index() * n + y.index()];
                if c.is_none_or(|c| w < c) {
                    *c = Some(w);
                }
            }
        };
        let mut add = |x: TimePointId, y: TimePointId, b: Interval| {
            tighten(x, y, b.ub);
            if let Some(neg) = b.lb.checked_neg() {
                tighten(y, x, neg);
            }
        };
        for l in &plan.network.requirements {
            add(l.from, l.to, l.bounds);
        }
        for l in &plan.network.contingents {
            add(l.activation, l.contingent, l.bounds);
        }
        for k in 0..n {
            for i in 0..n {
                let Some(ik) = d[i * n + k] else { continue };
                for j in 0..n {
                    let Some(kj) = d[k * n + j] else { continue };
                    let s = ik.checked_add(kj).ok_or("distance overflow")?;
                    let c = &mut d[i * n + j];
                    if c.is_none_or(|c| s < c) {
                        *c = Some(s);
                    }
                }
            }
        }
        for i in 0..n {
            if d[i * n + i].is_some_and(|v| v < 0) {
                return Err(format!(
                    "time point {i} ({}) lies on a negative cycle",
                    plan.network.time_points[i].name
                ));
            }
        }
        Ok(Distances { n, d })
    }

    fn get(&self, x: TimePointId, y: TimePointId) -> Option<i64> {
        self.d[x.index() * self.n + y.index()]
    }

    /// The implied interval of `y − x`.
    fn implied(&self, x: TimePointId, y: TimePointId) -> Interval {
        Interval {
            lb: self.get(y, x).map_or(Bound::NegInf, |v| Bound::Finite(-v)),
            ub: self.get(x, y).map_or(Bound::PosInf, Bound::Finite),
        }
    }

    /// Whether `y − x ∈ bounds` holds in every schedule.
    fn entails(&self, x: TimePointId, y: TimePointId, bounds: Interval) -> bool {
        bounds.includes(&self.implied(x, y))
    }
}

/// A plan parameter read against its declared type: a concrete value, or the set of values
/// an open parameter still allows (when small enough to enumerate).
#[derive(Clone, Debug, PartialEq, Eq)]
enum Arg {
    Known(m::ParamValue),
    Open(Vec<m::ParamValue>),
    TooOpen,
}

const ENUMERATION_LIMIT: usize = 4096;

struct Checker<'a> {
    domain: &'a Domain,
    problem: &'a Problem,
    plan: &'a Plan,
    dist: Distances,
    /// Domain timeline of each plan timeline.
    tl_of: Vec<Option<TimelineId>>,
    /// Per token: domain value (if it resolves) and typed arguments.
    val_of: Vec<Option<ValueId>>,
    args_of: Vec<Vec<Arg>>,
    /// Per token: its plan timeline index.
    owner: Vec<usize>,
    out: Vec<Violation>,
}

/// Validate `plan` against `domain` and `problem` (see the module documentation).
pub fn validate(domain: &Domain, problem: &Problem, plan: &Plan) -> Report {
    let mut out = Vec::new();
    let v = |kind, token: Option<TokenId>, rule: Option<String>, message: String| Violation {
        resource: None,
        kind,
        token,
        rule,
        message,
    };
    if let Err(e) = plan.check_well_formed() {
        out.push(v(ViolationKind::Malformed, None, None, e.to_string()));
        return Report { violations: out };
    }
    if plan.origin != problem.origin || plan.horizon != problem.horizon {
        out.push(v(
            ViolationKind::Horizon,
            None,
            None,
            format!(
                "plan covers [{}, {}] but the problem's horizon is [{}, {}]",
                plan.origin, plan.horizon, problem.origin, problem.horizon
            ),
        ));
    }
    let dist = match Distances::of(plan) {
        Ok(d) => d,
        Err(e) => {
            out.push(v(
                ViolationKind::Inconsistent,
                None,
                None,
                format!("the network has no schedule: {e}"),
            ));
            return Report { violations: out };
        }
    };
    let mut c = Checker {
        domain,
        problem,
        plan,
        dist,
        tl_of: Vec::new(),
        val_of: Vec::new(),
        args_of: Vec::new(),
        owner: Vec::new(),
        out,
    };
    c.timelines();
    c.tokens();
    c.resources();
    c.successions();
    c.external_timelines();
    c.synchronizations();
    c.problem_tokens();
    Report { violations: c.out }
}

impl Checker<'_> {
    fn push(
        &mut self,
        kind: ViolationKind,
        token: Option<TokenId>,
        rule: Option<String>,
        message: String,
    ) {
        self.out.push(Violation {
            resource: None,
            kind,
            token,
            rule,
            message,
        });
    }

    fn tok(&self, id: usize) -> &Token {
        let (ti, k) = self
            .plan
            .locate(TokenId(id as u32))
            .expect("dense token ids");
        &self.plan.timelines[ti].tokens[k]
    }

    fn tp_time(&self, x: TimePointId) -> Interval {
        self.dist.implied(TimePointId::ORIGIN, x)
    }

    fn timelines(&mut self) {
        let d = self.domain;
        let mut seen: HashMap<TimelineId, usize> = HashMap::new();
        for (ti, tl) in self.plan.timelines.iter().enumerate() {
            let found = d
                .timelines
                .iter_enumerated()
                .find(|(_, t)| t.name == tl.name && d.components[t.component].name == tl.component);
            let Some((id, dt)) = found else {
                self.push(
                    ViolationKind::Timeline,
                    None,
                    None,
                    format!("timeline {} is not in the domain", tl.qualified_name()),
                );
                self.tl_of.push(None);
                continue;
            };
            if let Some(prev) = seen.insert(id, ti) {
                self.push(
                    ViolationKind::Timeline,
                    None,
                    None,
                    format!(
                        "timeline {} appears twice (#{prev} and #{ti})",
                        tl.qualified_name()
                    ),
                );
            }
            if dt.external != tl.external {
                self.push(
                    ViolationKind::Timeline,
                    None,
                    None,
                    format!(
                        "timeline {} is {}external in the domain",
                        tl.qualified_name(),
                        if dt.external { "" } else { "not " }
                    ),
                );
            }
            self.tl_of.push(Some(id));
        }
        for (id, t) in d.timelines.iter_enumerated() {
            if !seen.contains_key(&id) && !d.component_types[d.timeline_type(id)].kind.is_resource()
            {
                let _ = t;
                self.push(
                    ViolationKind::Timeline,
                    None,
                    None,
                    format!("the plan has no timeline {}", d.timeline_name(id)),
                );
            }
        }
        // Coverage of planned timelines.
        let origin = TimePointId::ORIGIN;
        let h = self.plan.horizon - self.plan.origin;
        // Under the open rule (`complete_timelines: false`) a planned timeline's head and tail
        // are unknown: no token, no obligation, only the horizon bounds the tokens there are.
        let complete = self.plan.complete_timelines;
        let plan = self.plan;
        for tl in plan.timelines.iter().filter(|t| !t.external) {
            if tl.resource.is_some() {
                // Activities overlap and leave gaps: no coverage rule, only the horizon.
                self.activities_inside_horizon(tl);
                continue;
            }
            let (Some(first), Some(last)) = (tl.tokens.first(), tl.tokens.last()) else {
                if !complete {
                    continue;
                }
                self.out.push(Violation {
                    resource: None,
                    kind: ViolationKind::Timeline,
                    token: None,
                    rule: None,
                    message: format!(
                        "timeline {} has no token but must cover [{}, {}]",
                        tl.qualified_name(),
                        self.plan.origin,
                        self.plan.horizon
                    ),
                });
                continue;
            };
            let s = self.dist.implied(origin, first.start);
            if !complete && !Interval::finite(0, h).includes(&s) {
                self.out.push(Violation {
                    resource: None,
                    kind: ViolationKind::Horizon,
                    token: Some(first.id),
                    rule: None,
                    message: format!(
                        "first token of {} starts in {} (relative to the origin), not surely \
                         inside the horizon [0, {h}]",
                        tl.qualified_name(),
                        PlanInterval(s)
                    ),
                });
            }
            if complete && s != Interval::ZERO {
                self.out.push(Violation {
                    resource: None,
                    kind: ViolationKind::Timeline,
                    token: Some(first.id),
                    rule: None,
                    message: format!(
                        "first token of {} starts in {} (relative to the origin), not exactly at 0",
                        tl.qualified_name(),
                        PlanInterval(s)
                    ),
                });
            }
            let e = self.dist.implied(origin, last.end);
            if complete && e.lb < Bound::Finite(h) {
                self.out.push(Violation {
 resource: None,
                    kind: ViolationKind::Timeline,
                    token: Some(last.id),
                    rule: None,
                    message: format!("last token of {} ends in {} (relative to the origin), not surely at or after the horizon {h}", tl.qualified_name(), PlanInterval(e)),
                });
            }
            // Nothing the plan commits to ends after the horizon; only the last token, when the
            // planner added it, may run past it: it is the filler that covers the horizon.
            let inside = Interval::finite(0, h);
            let n = tl.tokens.len();
            for (k, t) in tl.tokens.iter().enumerate() {
                let covering = complete && k + 1 == n && t.role == TokenRole::Planned;
                let (what, x) = if covering {
                    ("starts", t.start)
                } else {
                    ("ends", t.end)
                };
                let w = self.dist.implied(origin, x);
                if !inside.includes(&w) {
                    self.out.push(Violation {
                        resource: None,
                        kind: ViolationKind::Horizon,
                        token: Some(t.id),
                        rule: t.label.clone(),
                        message: format!(
                            "{} {} #{} on {} {what} in {} (relative to the origin), not surely \
                             inside the horizon [0, {h}]",
                            role_name(t.role),
                            t.value,
                            t.id.0,
                            tl.qualified_name(),
                            PlanInterval(w)
                        ),
                    });
                }
            }
        }
        // A resource's activities are no sequence: nothing links consecutive ones.
        for (ti, tl) in self.plan.timelines.iter().enumerate() {
            if tl.resource.is_some() {
                continue;
            }
            for pair in tl.tokens.windows(2) {
                if pair[0].end != pair[1].start
                    && self.dist.implied(pair[0].end, pair[1].start) != Interval::ZERO
                {
                    self.out.push(Violation {
                        resource: None,
                        kind: ViolationKind::Timeline,
                        token: Some(pair[1].id),
                        rule: None,
                        message: format!(
                            "token #{} on {} does not start when #{} ends (gap {})",
                            pair[1].id.0,
                            self.plan.timelines[ti].qualified_name(),
                            pair[0].id.0,
                            PlanInterval(self.dist.implied(pair[0].end, pair[1].start))
                        ),
                    });
                }
            }
        }
    }

    fn typed_arg(&self, ty: m::ParamTypeId, p: &crate::plan::ParamValue) -> Result<Arg, String> {
        use crate::plan::ParamValue as P;
        let pt = &self.domain.param_types[ty];
        match (&pt.kind, p) {
            (ParamTypeKind::Numeric { range }, P::Int(v)) => {
                if range.contains(Bound::Finite(*v)) {
                    Ok(Arg::Known(m::ParamValue::Number(*v)))
                } else {
                    Err(format!(
                        "{v} is outside {} = {}",
                        pt.name,
                        PlanInterval(*range)
                    ))
                }
            }
            (ParamTypeKind::Numeric { range }, P::Range { lo, hi }) => {
                if lo > hi
                    || !range.includes(&Interval::new(Bound::Finite(*lo), Bound::Finite(*hi)))
                {
                    return Err(format!(
                        "{lo}..{hi} is not inside {} = {}",
                        pt.name,
                        PlanInterval(*range)
                    ));
                }
                let n = hi.checked_sub(*lo).and_then(|d| usize::try_from(d).ok());
                Ok(match n {
                    Some(n) if n < ENUMERATION_LIMIT => {
                        Arg::Open((*lo..=*hi).map(m::ParamValue::Number).collect())
                    }
                    _ => Arg::TooOpen,
                })
            }
            (ParamTypeKind::Enumeration { symbols }, P::Sym(s)) => symbols
                .iter()
                .find(|&&id| self.domain.symbols[id].name == *s)
                .map(|&id| Arg::Known(m::ParamValue::Symbol(id)))
                .ok_or_else(|| format!("{s} is not a symbol of {}", pt.name)),
            (ParamTypeKind::Enumeration { symbols }, P::OneOf { one_of }) => {
                let mut vs = Vec::new();
                for s in one_of {
                    match symbols
                        .iter()
                        .find(|&&id| self.domain.symbols[id].name == *s)
                    {
                        Some(&id) => vs.push(m::ParamValue::Symbol(id)),
                        None => return Err(format!("{s} is not a symbol of {}", pt.name)),
                    }
                }
                Ok(Arg::Open(vs))
            }
            (_, p) => Err(format!("{p} does not have type {}", pt.name)),
        }
    }

    fn tokens(&mut self) {
        let d = self.domain;
        for (ti, tl) in self.plan.timelines.iter().enumerate() {
            for t in &tl.tokens {
                self.owner.push(ti);
                let Some(dtl) = self.tl_of[ti] else {
                    self.val_of.push(None);
                    self.args_of.push(Vec::new());
                    continue;
                };
                let vid = d
                    .timeline_values(dtl)
                    .iter()
                    .copied()
                    .find(|&v| d.values[v].name == t.value);
                let Some(vid) = vid else {
                    self.val_of.push(None);
                    self.args_of.push(Vec::new());
                    self.out.push(Violation {
                        resource: None,
                        kind: ViolationKind::Value,
                        token: Some(t.id),
                        rule: None,
                        message: format!("{} is not a value of {}", t.value, tl.qualified_name()),
                    });
                    continue;
                };
                let val = &d.values[vid];
                let mut args = Vec::new();
                if val.params.len() != t.parameters.len() {
                    self.out.push(Violation {
                        resource: None,
                        kind: ViolationKind::Value,
                        token: Some(t.id),
                        rule: None,
                        message: format!(
                            "{} takes {} parameter(s), the token has {}",
                            val.name,
                            val.params.len(),
                            t.parameters.len()
                        ),
                    });
                } else {
                    for (i, (&ty, p)) in val.params.iter().zip(&t.parameters).enumerate() {
                        match self.typed_arg(ty, p) {
                            Ok(a) => args.push(a),
                            Err(e) => {
                                args.push(Arg::TooOpen);
                                self.out.push(Violation {
                                    resource: None,
                                    kind: ViolationKind::Value,
                                    token: Some(t.id),
                                    rule: None,
                                    message: format!("parameter {i} of {}: {e}", t.display_value()),
                                });
                            }
                        }
                    }
                }
                self.val_of.push(Some(vid));
                self.args_of.push(args);
                let want =
                    if tl.external || val.controllability == m::Controllability::Uncontrollable {
                        Controllability::Uncontrollable
                    } else {
                        Controllability::Controllable
                    };
                if t.controllability != want {
                    self.out.push(Violation {
                        resource: None,
                        kind: ViolationKind::Value,
                        token: Some(t.id),
                        rule: None,
                        message: format!(
                            "{} must be {:?}, the plan says {:?}",
                            t.display_value(),
                            want,
                            t.controllability
                        ),
                    });
                }
                // Stored windows must be the implied ones.
                let (sw, ew, du) = (
                    self.tp_time(t.start),
                    self.tp_time(t.end),
                    self.dist.implied(t.start, t.end),
                );
                for (what, stored, implied) in [
                    ("start window", t.start_window, sw),
                    ("end window", t.end_window, ew),
                    ("duration", t.duration, du),
                ] {
                    if stored != implied {
                        self.out.push(Violation {
                            resource: None,
                            kind: ViolationKind::Window,
                            token: Some(t.id),
                            rule: None,
                            message: format!(
                                "stored {what} {} but the network implies {}",
                                PlanInterval(stored),
                                PlanInterval(implied)
                            ),
                        });
                    }
                }
                if tl.external {
                    continue; // nature's: checked against the problem's observation windows
                }
                let contingent = self
                    .plan
                    .network
                    .contingents
                    .iter()
                    .find(|c| c.contingent == t.end);
                match t.controllability {
                    Controllability::Controllable => {
                        if !self.dist.entails(t.start, t.end, val.duration) {
                            self.out.push(Violation {
                                resource: None,
                                kind: ViolationKind::Duration,
                                token: Some(t.id),
                                rule: Some(val.name.clone()),
                                message: format!(
                                    "duration can be anywhere in {} but {} requires {}",
                                    PlanInterval(du),
                                    val.name,
                                    PlanInterval(val.duration)
                                ),
                            });
                        }
                        // A resource activity is an effect at the points its rule gives it:
                        // made by an uncontrollable token (`EQUALS` a `Charge`), it ends when
                        // nature ends that token, at the same point.
                        if contingent.is_some() && tl.resource.is_none() {
                            self.out.push(Violation {
                                resource: None,
                                kind: ViolationKind::Duration,
                                token: Some(t.id),
                                rule: None,
                                message: "a controllable token ends at a contingent time point"
                                    .into(),
                            });
                        }
                    }
                    Controllability::Uncontrollable => {
                        let fact_window = (t.role == TokenRole::Fact)
                            .then(|| {
                                self.problem
                                    .tokens
                                    .iter()
                                    .find(|p| {
                                        Some(&p.label) == t.label.as_ref()
                                            && p.timeline == dtl
                                            && p.value == vid
                                    })
                                    .map(|p| p.window.duration)
                            })
                            .flatten();
                        let expected =
                            fact_window.map_or(val.duration, |w| val.duration.intersect(&w));
                        // A fact's end window narrower than its duration is nature's promise:
                        // the link may run from the origin over exactly that window, the
                        // duration then entailed between the start and every end.
                        let end_window = (t.role == TokenRole::Fact)
                            .then(|| {
                                self.problem.tokens.iter().find(|p| {
                                    Some(&p.label) == t.label.as_ref()
                                        && p.timeline == dtl
                                        && p.value == vid
                                })
                            })
                            .flatten()
                            .map(|p| {
                                let sh = |b: Bound| match b {
                                    Bound::Finite(v) => Bound::Finite(v - self.plan.origin),
                                    other => other,
                                };
                                Interval {
                                    lb: sh(p.window.end.lb),
                                    ub: sh(p.window.end.ub),
                                }
                            });
                        let from_origin = |c: &crate::plan::ContingentLink| {
                            c.activation == TimePointId::ORIGIN
                                && Some(c.bounds) == end_window
                                && self.dist.entails(t.start, t.end, expected)
                        };
                        match contingent {
                            Some(c) if c.activation == t.start && c.bounds == expected => {}
                            Some(c) if from_origin(c) => {}
                            Some(c) => self.out.push(Violation {
 resource: None,
                                kind: ViolationKind::Duration,
                                token: Some(t.id),
                                rule: Some(val.name.clone()),
                                message: format!(
                                    "contingent link t{}→t{} {} should run from the token's start over {}",
                                    c.activation.0,
                                    c.contingent.0,
                                    PlanInterval(c.bounds),
                                    PlanInterval(expected)
                                ),
                            }),
                            None => self.out.push(Violation {
 resource: None,
                                kind: ViolationKind::Duration,
                                token: Some(t.id),
                                rule: Some(val.name.clone()),
                                message: format!("uncontrollable {} has no contingent link from its start to its end", val.name),
                            }),
                        }
                    }
                }
            }
        }
    }

    fn successions(&mut self) {
        let d = self.domain;
        for tl in self.plan.timelines.iter().filter(|t| t.resource.is_none()) {
            for pair in tl.tokens.windows(2) {
                let (a, b) = (pair[0].id.0 as usize, pair[1].id.0 as usize);
                let (Some(va), Some(vb)) = (self.val_of[a], self.val_of[b]) else {
                    continue;
                };
                let rule = format!("{} MEETS {}", d.values[va].name, d.values[vb].name);
                let Some(tr) = d.values[va].transitions.iter().find(|t| t.to == vb) else {
                    let allowed: Vec<&str> = d.values[va]
                        .transitions
                        .iter()
                        .map(|t| d.values[t.to].name.as_str())
                        .collect();
                    self.out.push(Violation {
                        resource: None,
                        kind: ViolationKind::Succession,
                        token: Some(pair[1].id),
                        rule: Some(rule),
                        message: format!(
                            "{} cannot follow {} on {} (allowed: {})",
                            pair[1].display_value(),
                            pair[0].display_value(),
                            tl.qualified_name(),
                            if allowed.is_empty() {
                                "none".to_string()
                            } else {
                                allowed.join(", ")
                            }
                        ),
                    });
                    continue;
                };
                for c in &tr.constraints {
                    let get = |p: TransitionParam| match p {
                        TransitionParam::From(i) => self.args_of[a].get(i as usize).cloned(),
                        TransitionParam::To(i) => self.args_of[b].get(i as usize).cloned(),
                    };
                    if let Err(msg) = holds(self.domain, c, &get) {
                        self.out.push(Violation {
                            resource: None,
                            kind: ViolationKind::Succession,
                            token: Some(pair[1].id),
                            rule: Some(rule.clone()),
                            message: format!(
                                "{} then {}: {msg}",
                                pair[0].display_value(),
                                pair[1].display_value()
                            ),
                        });
                    }
                }
            }
        }
    }

    fn endpoint(&self, token: usize, p: Point) -> TimePointId {
        let t = self.tok(token);
        match p {
            Point::Start => t.start,
            Point::End => t.end,
        }
    }

    fn synchronizations(&mut self) {
        let d = self.domain;
        let ntok = self.val_of.len();
        for id in 0..ntok {
            let Some(v) = self.val_of[id] else { continue };
            // Facts are given, not planned: the problem matching checks that a `fact` token
            // is one of the problem's facts.
            if self.tok(id).role == TokenRole::Fact {
                continue;
            }
            let ti = self.owner[id];
            let (Some(dtl), false) = (self.tl_of[ti], self.plan.timelines[ti].external) else {
                continue;
            };
            let Some(sync) = d.synchronization(dtl, v) else {
                continue;
            };
            let rule_name = format!("{}.{}", d.timeline_name(dtl), d.values[v].name);
            let mut reasons = Vec::new();
            let mut ok = false;
            for (ri, &rid) in d.synchronizations[sync].rules.iter().enumerate() {
                let rule = &d.sync_rules[rid];
                let cands: Vec<Vec<usize>> = rule
                    .targets
                    .iter()
                    .map(|tg| {
                        (0..ntok)
                            .filter(|&j| {
                                j != id
                                    && self.val_of[j] == Some(tg.value)
                                    && self.tl_of[self.owner[j]] == Some(tg.timeline)
                                    && !is_filler(self.tok(j))
                            })
                            .collect()
                    })
                    .collect();
                let mut assign = Vec::with_capacity(rule.targets.len());
                let mut why = String::new();
                if self.assign_targets(id, rule, &cands, &mut assign, &mut why) {
                    ok = true;
                    break;
                }
                reasons.push(format!("rule {ri}: {why}"));
            }
            if !ok {
                let t = self.tok(id);
                self.out.push(Violation {
                    resource: None,
                    kind: ViolationKind::Synchronization,
                    token: Some(TokenId(id as u32)),
                    rule: Some(rule_name),
                    message: format!(
                        "{} (start {}, end {}) satisfies no rule: {}",
                        t.display_value(),
                        PlanInterval(t.start_window),
                        PlanInterval(t.end_window),
                        reasons.join("; ")
                    ),
                });
            }
        }
    }

    /// Backtracking over target assignments; `why` keeps the deepest failure for the message.
    fn assign_targets(
        &self,
        trigger: usize,
        rule: &m::SyncRule,
        cands: &[Vec<usize>],
        assign: &mut Vec<usize>,
        why: &mut String,
    ) -> bool {
        let k = assign.len();
        if k == rule.targets.len() {
            // Every parameter constraint, now that all its tokens are known (pruning below
            // only saw those touching the newest target).
            for pc in &rule.params {
                let get = |p: SyncParam| {
                    let t = match p.token {
                        m::TokenRef::Trigger => trigger,
                        m::TokenRef::Target(i) => assign[i as usize],
                    };
                    self.args_of[t].get(p.index as usize).cloned()
                };
                if let Err(msg) = holds(self.domain, pc, &get) {
                    *why = msg;
                    return false;
                }
            }
            return true;
        }
        let tg = &rule.targets[k];
        if cands[k].is_empty() {
            *why = format!(
                "no token {}.{} for target {}",
                self.domain.timeline_name(tg.timeline),
                self.domain.values[tg.value].name,
                tg.label
            );
            return false;
        }
        let resolve = |r: m::TokenRef, assign: &[usize], extra: usize| -> Option<usize> {
            match r {
                m::TokenRef::Trigger => Some(trigger),
                m::TokenRef::Target(i) if (i as usize) < assign.len() => Some(assign[i as usize]),
                m::TokenRef::Target(i) if i as usize == assign.len() => Some(extra),
                m::TokenRef::Target(_) => None,
            }
        };
        for &c in &cands[k] {
            if assign.contains(&c) {
                continue;
            }
            let mut good = true;
            for tc in &rule.temporal {
                let (Some(x), Some(y)) = (
                    resolve(tc.from.token, assign, c),
                    resolve(tc.to.token, assign, c),
                ) else {
                    continue;
                };
                if !(x == c || y == c) {
                    continue; // checked when the later of its tokens was assigned
                }
                let (px, py) = (
                    self.endpoint(x, tc.from.point),
                    self.endpoint(y, tc.to.point),
                );
                if !self.dist.entails(px, py, tc.bounds) {
                    *why = format!(
                        "with {} = #{c}, {:?}({:?}) → {:?}({:?}) ∈ {} is not entailed (implied {})",
                        tg.label,
                        tc.from.point,
                        tc.from.token,
                        tc.to.point,
                        tc.to.token,
                        PlanInterval(tc.bounds),
                        PlanInterval(self.dist.implied(px, py))
                    );
                    good = false;
                    break;
                }
            }
            if good {
                for pc in &rule.params {
                    let vars = pc.vars();
                    let all_known = vars.iter().all(|p| resolve(p.token, assign, c).is_some());
                    let touches = vars
                        .iter()
                        .any(|p| p.token == m::TokenRef::Target(k as u32));
                    if !all_known || !touches {
                        continue;
                    }
                    let get = |p: SyncParam| {
                        resolve(p.token, assign, c)
                            .and_then(|t| self.args_of[t].get(p.index as usize).cloned())
                    };
                    if let Err(msg) = holds(self.domain, pc, &get) {
                        *why = format!("with {} = #{c}: {msg}", tg.label);
                        good = false;
                        break;
                    }
                }
            }
            if good {
                assign.push(c);
                if self.assign_targets(trigger, rule, cands, assign, why) {
                    return true;
                }
                assign.pop();
            }
        }
        false
    }

    fn problem_tokens(&mut self) {
        let ntok = self.val_of.len();
        let ptoks: Vec<ProblemTokenId> = self.problem.tokens.ids().collect();
        let cands: Vec<Vec<usize>> = ptoks
            .iter()
            .map(|&pid| {
                let pt = &self.problem.tokens[pid];
                let mut c: Vec<usize> = (0..ntok)
                    .filter(|&j| {
                        self.val_of[j] == Some(pt.value)
                            && self.tl_of[self.owner[j]] == Some(pt.timeline)
                    })
                    .collect();
                // Try the token carrying the problem's label first: cheap, and usually right.
                c.sort_by_key(|&j| self.tok(j).label.as_deref() != Some(pt.label.as_str()));
                c
            })
            .collect();
        let mut vars: Vec<Option<m::ParamValue>> =
            self.problem.vars.iter().map(|v| v.binding).collect();
        // A `fact` token is exempt from synchronizations, so it must be one of the problem's
        // facts: the matching is injective and facts match `fact` tokens only, so equal counts
        // mean every `fact` token is matched.
        let facts = self
            .problem
            .tokens
            .iter()
            .filter(|pt| pt.kind == m::TokenKind::Fact)
            .count();
        let fact_tokens: Vec<usize> = (0..ntok)
            .filter(|&j| self.tok(j).role == TokenRole::Fact)
            .collect();
        if fact_tokens.len() > facts {
            let shown: Vec<String> = fact_tokens
                .iter()
                .map(|&j| format!("#{j} {}", self.tok(j).display_value()))
                .collect();
            self.out.push(Violation {
                resource: None,
                kind: ViolationKind::Problem,
                token: None,
                rule: None,
                message: format!(
                    "{} tokens are marked as facts ({}), but the problem has {facts}: facts are \
                     given, every other token must satisfy its synchronizations",
                    fact_tokens.len(),
                    shown.join(", ")
                ),
            });
        }
        let mut assign = Vec::new();
        let mut deepest = (0usize, String::new());
        if !self.assign_problem(&ptoks, &cands, &mut assign, &mut vars, &mut deepest) {
            let pid = ptoks[deepest.0.min(ptoks.len() - 1)];
            let pt = &self.problem.tokens[pid];
            self.out.push(Violation {
 resource: None,
                kind: ViolationKind::Problem,
                token: None,
                rule: Some(pt.label.clone()),
                message: format!(
                    "no plan token matches {:?} {} {}.{} AT {} {} {} (together with the problem's earlier tokens): {}",
                    pt.kind,
                    pt.label,
                    self.domain.timeline_name(pt.timeline),
                    self.domain.values[pt.value].name,
                    PlanInterval(pt.window.start),
                    PlanInterval(pt.window.end),
                    PlanInterval(pt.window.duration),
                    deepest.1
                ),
            });
        }
    }

    /// The contingent link that ends at `x`, if any.
    fn link_to(&self, x: TimePointId) -> Option<&crate::plan::ContingentLink> {
        self.plan
            .network
            .contingents
            .iter()
            .find(|l| l.contingent == x)
    }

    /// A problem window (absolute time) as a distance from the origin time point (the network
    /// is relative to the plan origin).
    fn relative_to_origin(&self, i: Interval) -> Interval {
        let sh = |b: Bound| match b {
            Bound::Finite(v) => Bound::Finite(v - self.plan.origin),
            other => other,
        };
        Interval {
            lb: sh(i.lb),
            ub: sh(i.ub),
        }
    }

    fn assign_problem(
        &self,
        ptoks: &[ProblemTokenId],
        cands: &[Vec<usize>],
        assign: &mut Vec<usize>,
        vars: &mut Vec<Option<m::ParamValue>>,
        deepest: &mut (usize, String),
    ) -> bool {
        let k = assign.len();
        if k == ptoks.len() {
            return true;
        }
        let pt = &self.problem.tokens[ptoks[k]];
        if cands[k].is_empty() {
            note(
                deepest,
                k,
                "the plan has no token of that value on that timeline".into(),
            );
            return false;
        }
        for &c in &cands[k] {
            if assign.contains(&c) {
                continue;
            }
            let t = self.tok(c);
            let o = TimePointId::ORIGIN;
            let observation = pt.kind == m::TokenKind::Observation;
            let windows_ok = if observation {
                self.states_observation(
                    t,
                    self.relative_to_origin(pt.window.start),
                    self.relative_to_origin(pt.window.end),
                    self.domain.values[pt.value]
                        .duration
                        .intersect(&pt.window.duration),
                )
            } else {
                self.dist
                    .entails(o, t.start, self.relative_to_origin(pt.window.start))
                    && self
                        .dist
                        .entails(o, t.end, self.relative_to_origin(pt.window.end))
                    && self.dist.entails(t.start, t.end, pt.window.duration)
            };
            if !windows_ok {
                note(
                    deepest,
                    k,
                    format!(
                        "#{c} has start {} end {} duration {}{}",
                        PlanInterval(t.start_window),
                        PlanInterval(t.end_window),
                        PlanInterval(t.duration),
                        if observation {
                            " (an observation's end must be a contingent point whose one link, \
                             from the origin over its end window or from its start over its \
                             duration, implies the other)"
                        } else {
                            ""
                        }
                    ),
                );
                continue;
            }
            let role_ok = match pt.kind {
                m::TokenKind::Observation => t.role == TokenRole::Observation,
                m::TokenKind::Fact => t.role == TokenRole::Fact,
                m::TokenKind::Goal => !matches!(t.role, TokenRole::Observation | TokenRole::Fact),
            };
            if !role_ok {
                note(deepest, k, format!("#{c} has role {:?}", t.role));
                continue;
            }
            // Parameters: bind the problem's variables.
            let saved = vars.clone();
            let mut good = true;
            for (i, &var) in pt.args.iter().enumerate() {
                match self.args_of[c].get(i) {
                    Some(Arg::Known(v)) => match vars[var.index()] {
                        Some(b) if b != *v => {
                            note(
                                deepest,
                                k,
                                format!(
                                    "#{c} parameter {i} is {} but ?{} = {}",
                                    show(self.domain, *v),
                                    self.problem.vars[var].name,
                                    show(self.domain, b)
                                ),
                            );
                            good = false;
                        }
                        Some(_) => {}
                        None => vars[var.index()] = Some(*v),
                    },
                    Some(_) if vars[var.index()].is_some() => {
                        note(
                            deepest,
                            k,
                            format!(
                                "#{c} parameter {i} is open but ?{} is bound",
                                self.problem.vars[var].name
                            ),
                        );
                        good = false;
                    }
                    _ => {}
                }
                if !good {
                    break;
                }
            }
            if good {
                for pc in &self.problem.constraints {
                    if pc.vars().iter().all(|v| vars[v.index()].is_some()) {
                        let get = |v: m::ProblemVarId| vars[v.index()].map(Arg::Known);
                        if let Err(msg) = holds(self.domain, pc, &get) {
                            note(deepest, k, format!("#{c}: problem constraint {msg}"));
                            good = false;
                            break;
                        }
                    }
                }
            }
            if good {
                for tc in &self.problem.temporal {
                    let pos = |p: ProblemTokenId| ptoks.iter().position(|&q| q == p);
                    let (Some(a), Some(b)) = (pos(tc.from.token), pos(tc.to.token)) else {
                        continue;
                    };
                    if a.max(b) != k {
                        continue;
                    }
                    let ta = if a == k { c } else { assign[a] };
                    let tb = if b == k { c } else { assign[b] };
                    let (x, y) = (
                        self.endpoint(ta, tc.from.point),
                        self.endpoint(tb, tc.to.point),
                    );
                    if !self.dist.entails(x, y, tc.bounds) {
                        note(
                            deepest,
                            k,
                            format!(
                                "#{c}: problem relation not entailed (implied {})",
                                PlanInterval(self.dist.implied(x, y))
                            ),
                        );
                        good = false;
                        break;
                    }
                }
            }
            if good {
                assign.push(c);
                if self.assign_problem(ptoks, cands, assign, vars, deepest) {
                    return true;
                }
                assign.pop();
            }
            *vars = saved;
        }
        false
    }
}

impl Checker<'_> {
    /// External timelines are nature's: they start at the origin, every token's end is a
    /// contingent point, and each filler (an undeclared observation in a gap) is stated
    /// exactly: the one before a declared observation from the origin over that observation's
    /// declared start window, with every start of the filler at least its value's least and
    /// at most its value's most duration before every point of the window; any other from its
    /// start over its value's duration, bounded. Declared observations are checked with the
    /// problem's tokens (`states_observation`).
    fn external_timelines(&mut self) {
        let d = self.domain;
        let origin = TimePointId::ORIGIN;
        let mut found = Vec::new();
        for (ti, tl) in self.plan.timelines.iter().enumerate() {
            let (true, Some(dtl)) = (tl.external, self.tl_of[ti]) else {
                continue;
            };
            // Rules may rely on labelled observations: each must be one the problem declares
            // (the matching is injective, so counts suffice).
            let declared = self
                .problem
                .tokens
                .iter()
                .filter(|pt| pt.kind == m::TokenKind::Observation && pt.timeline == dtl)
                .count();
            let labelled = tl.tokens.iter().filter(|t| !is_filler(t)).count();
            if labelled > declared {
                found.push((
                    tl.tokens[0].id,
                    format!(
                        "external timeline {} has {labelled} labelled tokens but the problem \
                         declares {declared} observations on it: nature's other tokens are \
                         fillers (no label), which no rule may rely on",
                        tl.qualified_name()
                    ),
                ));
            }
            for (k, t) in tl.tokens.iter().enumerate() {
                if t.role != TokenRole::Observation {
                    found.push((
                        t.id,
                        format!(
                            "{} on external timeline {} has role {:?}: nature's tokens are \
                             observations",
                            t.display_value(),
                            tl.qualified_name(),
                            t.role
                        ),
                    ));
                }
                let is_contingent = |x: TimePointId| {
                    self.plan
                        .network
                        .contingents
                        .iter()
                        .any(|l| l.contingent == x)
                };
                if k == 0 && (is_contingent(t.start) || self.tp_time(t.start) != Interval::ZERO) {
                    found.push((
                        t.id,
                        format!(
                            "the first token of external timeline {} starts in {}, not at the origin",
                            tl.qualified_name(),
                            PlanInterval(self.tp_time(t.start))
                        ),
                    ));
                }
                let Some(link) = self.link_to(t.end) else {
                    found.push((
                        t.id,
                        format!(
                            "{} on external timeline {} ends at a point that is not contingent: \
                             nature's tokens end when nature says",
                            t.display_value(),
                            tl.qualified_name()
                        ),
                    ));
                    continue;
                };
                if !is_filler(t) {
                    // Starting at the origin states a start window of exactly the origin; a
                    // wider one promises starts a filler would come before.
                    let declared_start = self
                        .problem
                        .tokens
                        .iter()
                        .find(|pt| {
                            pt.kind == m::TokenKind::Observation
                                && pt.timeline == dtl
                                && Some(&pt.label) == t.label.as_ref()
                        })
                        .map(|pt| self.relative_to_origin(pt.window.start));
                    if let (0, Some(w)) = (k, declared_start) {
                        if w != Interval::ZERO {
                            found.push((
                                t.id,
                                format!(
                                    "observation {} starts its external timeline {} at the \
                                     origin, but the problem declares its start in {}: nature \
                                     may start it later",
                                    t.display_value(),
                                    tl.qualified_name(),
                                    PlanInterval(w)
                                ),
                            ));
                        }
                    }
                    continue;
                }
                let Some(vid) = self.val_of[t.id.0 as usize] else {
                    continue;
                };
                let dur = d.values[vid].duration;
                let next_declared = tl.tokens.get(k + 1).and_then(|n| {
                    self.problem.tokens.iter().find(|pt| {
                        pt.kind == m::TokenKind::Observation
                            && pt.timeline == dtl
                            && Some(&pt.label) == n.label.as_ref()
                    })
                });
                let ok = match next_declared {
                    Some(pt) => {
                        let w = self.relative_to_origin(pt.window.start);
                        let from = self.nature_range(t.start);
                        link.activation == origin
                            && link.bounds == w
                            && sum_le(from.ub, dur.lb, w.lb)
                            && sum_ge(from.lb, dur.ub, w.ub)
                    }
                    None => link.activation == t.start && link.bounds == dur && dur.ub.is_finite(),
                };
                if !ok {
                    found.push((
                        t.id,
                        format!(
                            "nature's filler {} on {} has the link t{}→t{} {}; it must run {}",
                            t.display_value(),
                            tl.qualified_name(),
                            link.activation.0,
                            link.contingent.0,
                            PlanInterval(link.bounds),
                            match next_declared {
                                Some(pt) => format!(
                                    "from the origin over `{}`'s declared start window {}, \
                                     every point of it within {} of every start of the filler",
                                    pt.label,
                                    PlanInterval(self.relative_to_origin(pt.window.start)),
                                    PlanInterval(dur)
                                ),
                                None => format!(
                                    "from its start over its value's bounded duration {}",
                                    PlanInterval(dur)
                                ),
                            }
                        ),
                    ));
                }
            }
        }
        for (id, message) in found {
            self.push(ViolationKind::Duration, Some(id), None, message);
        }
    }

    /// Nature's range of `x` relative to the origin, from the contingent links alone (what
    /// nature may do there, whatever the controller's constraints): a contingent point lies
    /// its link's bounds after its activation; any other point in the window the network
    /// implies.
    fn nature_range(&self, x: TimePointId) -> Interval {
        let links = &self.plan.network.contingents;
        let mut at = x;
        let (mut lb, mut ub) = (Bound::ZERO, Bound::ZERO);
        // A chain of links visits each contingent point once; a longer walk is a cycle, which
        // the well-formedness check rejects before.
        for _ in 0..=links.len() {
            let Some(l) = links.iter().find(|l| l.contingent == at) else {
                let w = self.tp_time(at);
                return Interval {
                    lb: lb.checked_add(w.lb).unwrap_or(Bound::NegInf),
                    ub: ub.checked_add(w.ub).unwrap_or(Bound::PosInf),
                };
            };
            lb = lb.checked_add(l.bounds.lb).unwrap_or(Bound::NegInf);
            ub = ub.checked_add(l.bounds.ub).unwrap_or(Bound::PosInf);
            at = l.activation;
        }
        Interval::ANY
    }

    /// Whether the network states observation `t` exactly as the problem's nature promises
    /// it: it starts (where the previous observation ends) inside its `start` window, and its
    /// end is a contingent point with one link, either from the origin over its `end` window
    /// with every duration from every start inside `duration`, or from its start over
    /// `duration` with every end inside `end`. A link that narrows nature is a false promise;
    /// one that widens it lets nature break the domain.
    fn states_observation(
        &self,
        t: &Token,
        start: Interval,
        end: Interval,
        duration: Interval,
    ) -> bool {
        let Some(link) = self.link_to(t.end) else {
            return false;
        };
        let from = self.nature_range(t.start);
        let sum = |x: Bound, y: Bound| x.checked_add(y);
        let ends = (sum(from.lb, duration.lb), sum(from.ub, duration.ub));
        let (Some(earliest), Some(latest)) = ends else {
            return false;
        };
        let latest_start_plus_least = sum(from.ub, duration.lb);
        let earliest_start_plus_most = sum(from.lb, duration.ub);
        let stated = if link.activation == TimePointId::ORIGIN {
            link.bounds == end
                && latest_start_plus_least.is_some_and(|v| v <= end.lb)
                && earliest_start_plus_most.is_some_and(|v| v >= end.ub)
        } else {
            link.activation == t.start
                && link.bounds == duration
                && earliest >= end.lb
                && latest <= end.ub
        };
        stated && start.includes(&from)
    }
}

/// One of nature's fillers in a gap of an external timeline: an observation the problem does
/// not declare. Nature promises nothing of its value, so no rule may rely on it.
fn is_filler(t: &Token) -> bool {
    t.role == TokenRole::Observation && t.label.is_none()
}

/// `x + y <= z`, false when the sum is undefined or beyond the finite range.
fn sum_le(x: Bound, y: Bound, z: Bound) -> bool {
    x.checked_add(y).is_some_and(|s| s <= z)
}

/// `x + y >= z`, likewise.
fn sum_ge(x: Bound, y: Bound, z: Bound) -> bool {
    x.checked_add(y).is_some_and(|s| s >= z)
}

fn note(deepest: &mut (usize, String), k: usize, why: String) {
    if k >= deepest.0 {
        *deepest = (k, why);
    }
}

fn show(d: &Domain, v: m::ParamValue) -> String {
    match v {
        m::ParamValue::Number(n) => n.to_string(),
        m::ParamValue::Symbol(s) => d.symbols[s].name.clone(),
    }
}

/// Whether a parameter constraint holds for every value of the open arguments involved.
fn holds<P: Copy + PartialEq + fmt::Debug>(
    d: &Domain,
    c: &ParamConstraint<P>,
    get: &dyn Fn(P) -> Option<Arg>,
) -> Result<(), String> {
    let vars = c.vars();
    let mut choices: Vec<Vec<m::ParamValue>> = Vec::new();
    for &v in &vars {
        match get(v) {
            Some(Arg::Known(x)) => choices.push(vec![x]),
            Some(Arg::Open(xs)) => choices.push(xs),
            Some(Arg::TooOpen) => {
                return Err(format!("{v:?} is too open to check {}", describe(d, c)))
            }
            None => return Err(format!("{v:?} does not exist for {}", describe(d, c))),
        }
    }
    let total: usize = choices
        .iter()
        .map(Vec::len)
        .try_fold(1usize, |a, b| a.checked_mul(b))
        .unwrap_or(usize::MAX);
    if total > ENUMERATION_LIMIT {
        return Err(format!(
            "too many open parameter combinations to check {}",
            describe(d, c)
        ));
    }
    let mut idx = vec![0usize; choices.len()];
    loop {
        let val = |p: P| -> m::ParamValue {
            let i = vars
                .iter()
                .position(|&q| q == p)
                .expect("var of constraint");
            choices[i][idx[i]]
        };
        if !eval(c, &val) {
            let shown: Vec<String> = vars
                .iter()
                .map(|&v| format!("{v:?}={}", show(d, val(v))))
                .collect();
            return Err(format!("{} fails for {}", describe(d, c), shown.join(", ")));
        }
        // Next combination.
        let mut i = 0;
        loop {
            if i == idx.len() {
                return Ok(());
            }
            idx[i] += 1;
            if idx[i] < choices[i].len() {
                break;
            }
            idx[i] = 0;
            i += 1;
        }
    }
}

fn eval<P: Copy>(c: &ParamConstraint<P>, val: &dyn Fn(P) -> m::ParamValue) -> bool {
    match c {
        ParamConstraint::Linear { terms, op, rhs } => {
            let mut sum: i128 = 0;
            for &(k, p) in terms {
                let m::ParamValue::Number(x) = val(p) else {
                    return false;
                };
                sum += k as i128 * x as i128;
            }
            op.holds(sum, *rhs as i128)
        }
        ParamConstraint::Enum { lhs, equal, rhs } => {
            let l = val(*lhs);
            let r = match rhs {
                EnumOperand::Symbol(s) => m::ParamValue::Symbol(*s),
                EnumOperand::Var(p) => val(*p),
            };
            (l == r) == *equal
        }
    }
}

fn describe<P: fmt::Debug>(d: &Domain, c: &ParamConstraint<P>) -> String {
    match c {
        ParamConstraint::Linear { terms, op, rhs } => {
            let ts: Vec<String> = terms.iter().map(|(k, p)| format!("{k}·{p:?}")).collect();
            let o = match op {
                CmpOp::Eq => "=",
                CmpOp::Ne => "!=",
                CmpOp::Lt => "<",
                CmpOp::Le => "<=",
                CmpOp::Gt => ">",
                CmpOp::Ge => ">=",
            };
            format!("{} {o} {rhs}", ts.join(" + "))
        }
        ParamConstraint::Enum { lhs, equal, rhs } => {
            let r = match rhs {
                EnumOperand::Symbol(s) => d.symbols[*s].name.clone(),
                EnumOperand::Var(p) => format!("{p:?}"),
            };
            format!("{lhs:?} {} {r}", if *equal { "=" } else { "!=" })
        }
    }
}
