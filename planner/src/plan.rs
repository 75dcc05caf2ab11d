//! The flexible timeline plan (DESIGN §3): timelines of tokens over a temporal network.
//!
//! A [`Plan`] is self-contained: names and values are strings, so a plan file can be read,
//! printed and exported without its domain. Its JSON schema is documented in
//! `planner/PLAN_FORMAT.md`; [`Plan::to_json`] / [`Plan::from_json`] round-trip exactly.
//!
//! Invariants checked by [`Plan::check_well_formed`] (and by [`Plan::from_json`]):
//! token ids are `0..n` in timeline order, every time point id exists, time point 0 is the
//! origin, every contingent link ends in a distinct time point marked `contingent`.

use std::fmt;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::time::{Bound, Interval, PlanInterval};

/// Identifier of the `plan` JSON format, stored in [`Plan::format`].
pub const PLAN_FORMAT: &str = "keen-plan/1";

/// Index of a time point in [`Network::time_points`]; 0 is the origin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct TimePointId(pub u32);

impl TimePointId {
    /// The plan's origin (time `Plan::origin`).
    pub const ORIGIN: TimePointId = TimePointId(0);

    /// The index into [`Network::time_points`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Global token index: tokens are numbered `0..n` across timelines in timeline order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct TokenId(pub u32);

/// Who decides when a token ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Controllability {
    /// The executive ends the token (its duration is a requirement link).
    Controllable,
    /// Nature ends the token (its duration is a contingent link).
    Uncontrollable,
}

/// Why a token is in the plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TokenRole {
    /// A `<fact>` of the problem on a planned timeline.
    Fact,
    /// A `<goal>` of the problem.
    Goal,
    /// Added by the planner (expansion of a synchronization, or gap completion).
    Planned,
    /// A token of an external timeline: nature's, from the problem (or a plan2tiga observation).
    Observation,
}

/// The value of one parameter of a token.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// A bound integer.
    Int(i64),
    /// A bound symbol (an enumeration literal, or a plan2tiga argument kept verbatim).
    Sym(String),
    /// An integer left open in `[lo, hi]`.
    Range {
        /// Least value.
        lo: i64,
        /// Greatest value.
        hi: i64,
    },
    /// A symbol left open among these.
    OneOf {
        /// The candidate symbols.
        one_of: Vec<String>,
    },
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamValue::Int(v) => write!(f, "{v}"),
            ParamValue::Sym(s) => f.write_str(s),
            ParamValue::Range { lo, hi } => write!(f, "{lo}..{hi}"),
            ParamValue::OneOf { one_of } => write!(f, "{{{}}}", one_of.join("|")),
        }
    }
}

/// One token: a value held by a timeline between two time points.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Token {
    /// Global index (see [`TokenId`]).
    pub id: TokenId,
    /// The value's name, e.g. `GoingTo`.
    pub value: String,
    /// Parameter values, positional.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub parameters: Vec<ParamValue>,
    /// Who ends the token.
    pub controllability: Controllability,
    /// Why the token is there.
    pub role: TokenRole,
    /// The problem's label for facts and goals (`g0`, `pos0`, …).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// Start time point.
    pub start: TimePointId,
    /// End time point (the next token's start on the same timeline).
    pub end: TimePointId,
    /// Start window `[earliest, latest]` (absolute times) after propagation.
    #[serde(with = "crate::time::interval_json")]
    pub start_window: Interval,
    /// End window `[earliest, latest]` after propagation.
    #[serde(with = "crate::time::interval_json")]
    pub end_window: Interval,
    /// Duration bounds `[min, max]`.
    #[serde(with = "crate::time::interval_json")]
    pub duration: Interval,
}

impl Token {
    /// `Value(p1, p2)` or `Value` when it has no parameters.
    pub fn display_value(&self) -> String {
        if self.parameters.is_empty() {
            self.value.clone()
        } else {
            let ps: Vec<String> = self.parameters.iter().map(ToString::to_string).collect();
            format!("{}({})", self.value, ps.join(", "))
        }
    }
}

/// A timeline: the sequence of tokens of one component's timeline.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Timeline {
    /// Component name, e.g. `RobotBase`.
    pub component: String,
    /// Timeline name inside the component, e.g. `robot_base`.
    pub name: String,
    /// External (observed, nature's) timeline.
    pub external: bool,
    /// A resource's timeline: its tokens are activities on the resource (see [`Resource`]),
    /// which may overlap, not a sequence. Absent for a state variable's timeline.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resource: Option<Resource>,
    /// Tokens in temporal order; on a state variable's timeline consecutive tokens share a
    /// time point. On a resource's timeline, in the order of their start windows.
    pub tokens: Vec<Token>,
}

/// What a resource's timeline holds, and the bounds its activities must respect.
///
/// **Semantics** (one specification; the search, the validator and the game encoding each
/// implement it independently). A resource's tokens are *activities* with one amount, their
/// first parameter (`REQUIREMENT(a)`, `CONSUMPTION(a)`, `PRODUCTION(a)`), as PLATINUm reads
/// them (`RequirementResourceEvent`: the token's interval; `ConsumptionResourceEvent`: its
/// start; `ProductionResourceEvent`: its end):
/// - a renewable resource's `REQUIREMENT(a)` holds `a` units over its token's half-open
///   interval `[start, end)`: an activity ending at `t` frees its units for one starting at
///   `t`. At every instant the units held sum to at most `capacity`;
/// - a consumable resource's level starts at `initial`; `CONSUMPTION(a)` takes `a` at its
///   token's start, `PRODUCTION(a)` adds `a` at its token's end. Events at the same instant
///   apply together: the level *after* every event of an instant lies in `[min, max]`.
///
/// A plan is *resource-safe* when this holds for every schedule its network allows
/// (contingent links read as the ranges nature stays in), so for every execution whatever
/// nature does. The game decides the weaker property that matters under uncertainty (a
/// controller that, observing nature, keeps within the bounds), so resource-safe and DC
/// implies DC with resources, not the converse.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Resource {
    /// `RenewableResource T (capacity)`: `REQUIREMENT` activities.
    Renewable {
        /// Most units held at once.
        capacity: i64,
    },
    /// `ConsumableResource T (min, max[, initial])`: `CONSUMPTION` and `PRODUCTION`
    /// activities.
    Consumable {
        /// Least level.
        min: i64,
        /// Greatest level.
        max: i64,
        /// Level at the origin (PLATINUm's two-number form: `max`).
        initial: i64,
    },
}

/// What one resource activity does to its resource (by the value's name, as DDL.3 spells it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ActivityKind {
    /// `REQUIREMENT(a)`: holds `a` units over `[start, end)`.
    Requirement,
    /// `CONSUMPTION(a)`: takes `a` at its start.
    Consumption,
    /// `PRODUCTION(a)`: adds `a` at its end.
    Production,
}

impl ActivityKind {
    /// The kind a resource token's value names, if any.
    pub fn of_value(value: &str) -> Option<ActivityKind> {
        match value {
            "REQUIREMENT" => Some(ActivityKind::Requirement),
            "CONSUMPTION" => Some(ActivityKind::Consumption),
            "PRODUCTION" => Some(ActivityKind::Production),
            _ => None,
        }
    }
}

impl Token {
    /// A resource activity's amount, `[lo, hi]` (equal once bound): its first parameter.
    /// `None` when the token has no integer first parameter.
    pub fn amount(&self) -> Option<(i64, i64)> {
        match self.parameters.first()? {
            ParamValue::Int(v) => Some((*v, *v)),
            ParamValue::Range { lo, hi } => Some((*lo, *hi)),
            _ => None,
        }
    }
}

impl Timeline {
    /// `Component.timeline`.
    pub fn qualified_name(&self) -> String {
        format!("{}.{}", self.component, self.name)
    }
}

/// A time point of the network.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimePoint {
    /// Readable name, e.g. `RobotBase.robot_base#3.end`.
    pub name: String,
    /// Nature fixes it: the end of exactly one contingent link.
    pub contingent: bool,
}

/// Requirement link `to − from ∈ bounds`, which the executive must satisfy.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RequirementLink {
    /// Source point.
    pub from: TimePointId,
    /// Target point.
    pub to: TimePointId,
    /// Bounds on `to − from`.
    #[serde(with = "crate::time::interval_json")]
    pub bounds: Interval,
}

/// Contingent link `(activation, bounds, contingent)`: nature picks `contingent − activation` in `bounds`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContingentLink {
    /// The point that starts the link.
    pub activation: TimePointId,
    /// The point nature fixes.
    pub contingent: TimePointId,
    /// Bounds on `contingent − activation` (finite for a well-formed STNU).
    #[serde(with = "crate::time::interval_json")]
    pub bounds: Interval,
}

/// The plan's temporal network: an STNU over absolute-free time points (0 is the origin).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Network {
    /// Time points; index 0 is the origin.
    pub time_points: Vec<TimePoint>,
    /// Requirement links.
    pub requirements: Vec<RequirementLink>,
    /// Contingent links.
    pub contingents: Vec<ContingentLink>,
}

/// One end of a token.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Endpoint {
    /// The token's start.
    Start,
    /// The token's end.
    End,
}

/// What a relation refers to: a token, or the origin (plan2tiga's `0`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TokenRef {
    /// A token of the plan.
    Token(TokenId),
    /// The origin: both its start and its end are time point 0.
    Origin,
}

/// A token-level relation `to.to_point − from.from_point ∈ bounds`, with its provenance.
///
/// Relations explain the network (each one is also a requirement link) and are what the
/// plan2tiga export prints; the validator does not trust them.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Relation {
    /// First token.
    pub from: TokenRef,
    /// Which point of `from`.
    pub from_point: Endpoint,
    /// Second token.
    pub to: TokenRef,
    /// Which point of `to`.
    pub to_point: Endpoint,
    /// Bounds on `to.to_point − from.from_point`.
    #[serde(with = "crate::time::interval_json")]
    pub bounds: Interval,
    /// Where it comes from (a synchronization rule, a problem relation, an import).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub reason: String,
}

/// A flexible plan.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// Always [`PLAN_FORMAT`].
    pub format: String,
    /// Domain name, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain: Option<String>,
    /// Problem name, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub problem: Option<String>,
    /// Absolute time of time point 0.
    pub origin: i64,
    /// End of the planning horizon (absolute).
    pub horizon: i64,
    /// Planned timelines first, then external ones, each in domain order.
    pub timelines: Vec<Timeline>,
    /// Token-level relations (see [`Relation`]).
    #[serde(default)]
    pub relations: Vec<Relation>,
    /// Which coverage rule the plan follows (`planner::search`'s *Timeline coverage*): `true`,
    /// every planned timeline runs from the origin to the horizon (keen's former rule, and
    /// what a plan file without the field means: plans written before the field were made
    /// that way); `false`, a timeline's head and tail stay open (PLATINUm's rule, the
    /// planner's default).
    #[serde(default = "complete_by_default", skip_serializing_if = "is_true")]
    pub complete_timelines: bool,
    /// The temporal network.
    pub network: Network,
}

fn complete_by_default() -> bool {
    true
}

fn is_true(b: &bool) -> bool {
    *b
}

/// A plan that breaks a structural invariant (see [`Plan::check_well_formed`]).
#[derive(Debug, Error, PartialEq, Eq)]
pub enum PlanError {
    /// Malformed JSON or wrong field types.
    #[error("plan JSON: {0}")]
    Json(String),
    /// A structural invariant does not hold.
    #[error("malformed plan: {0}")]
    Malformed(String),
}

impl Plan {
    /// An empty plan over `[origin, horizon]` with only the origin time point.
    pub fn new(origin: i64, horizon: i64) -> Self {
        Plan {
            format: PLAN_FORMAT.to_string(),
            domain: None,
            problem: None,
            origin,
            horizon,
            timelines: Vec::new(),
            relations: Vec::new(),
            complete_timelines: true,
            network: Network {
                time_points: vec![TimePoint {
                    name: "origin".into(),
                    contingent: false,
                }],
                requirements: Vec::new(),
                contingents: Vec::new(),
            },
        }
    }

    /// All tokens in id order.
    pub fn tokens(&self) -> impl Iterator<Item = &Token> {
        self.timelines.iter().flat_map(|t| t.tokens.iter())
    }

    /// The token with this id (ids are dense, see [`TokenId`]).
    pub fn token(&self, id: TokenId) -> Option<&Token> {
        self.tokens().nth(id.0 as usize)
    }

    /// The timeline holding token `id`, and the token's position on it.
    pub fn locate(&self, id: TokenId) -> Option<(usize, usize)> {
        let mut base = 0usize;
        for (ti, tl) in self.timelines.iter().enumerate() {
            let i = id.0 as usize;
            if i < base + tl.tokens.len() {
                return Some((ti, i - base));
            }
            base += tl.tokens.len();
        }
        None
    }

    /// The time point of one end of a relation operand.
    pub fn point_of(&self, r: TokenRef, p: Endpoint) -> Option<TimePointId> {
        match r {
            TokenRef::Origin => Some(TimePointId::ORIGIN),
            TokenRef::Token(id) => {
                let t = self.token(id)?;
                Some(match p {
                    Endpoint::Start => t.start,
                    Endpoint::End => t.end,
                })
            }
        }
    }

    /// Serialize to pretty JSON.
    pub fn to_json(&self) -> String {
        // Serializing plain data with string keys cannot fail.
        serde_json::to_string_pretty(self).expect("plan serializes")
    }

    /// Parse JSON and check the structural invariants.
    pub fn from_json(text: &str) -> Result<Plan, PlanError> {
        let plan: Plan = serde_json::from_str(text).map_err(|e| PlanError::Json(e.to_string()))?;
        plan.check_well_formed()?;
        Ok(plan)
    }

    /// Check the invariants listed in the module documentation.
    pub fn check_well_formed(&self) -> Result<(), PlanError> {
        let bad = |m: String| Err(PlanError::Malformed(m));
        if self.format != PLAN_FORMAT {
            return bad(format!(
                "format is {:?}, expected {PLAN_FORMAT:?}",
                self.format
            ));
        }
        let n = self.network.time_points.len();
        if n == 0 {
            return bad("the network has no origin time point".into());
        }
        let tp_ok = |p: TimePointId| p.index() < n;
        for (i, tok) in self.tokens().enumerate() {
            if tok.id.0 as usize != i {
                return bad(format!("token at position {i} has id {}", tok.id.0));
            }
            if !tp_ok(tok.start) || !tp_ok(tok.end) {
                return bad(format!("token {i} refers to a time point outside 0..{n}"));
            }
        }
        for l in &self.network.requirements {
            if !tp_ok(l.from) || !tp_ok(l.to) {
                return bad(format!(
                    "requirement link {}→{} outside 0..{n}",
                    l.from.0, l.to.0
                ));
            }
        }
        let mut ends = vec![false; n];
        for l in &self.network.contingents {
            if !tp_ok(l.activation) || !tp_ok(l.contingent) {
                return bad(format!(
                    "contingent link {}→{} outside 0..{n}",
                    l.activation.0, l.contingent.0
                ));
            }
            if std::mem::replace(&mut ends[l.contingent.index()], true) {
                return bad(format!(
                    "time point {} ends two contingent links",
                    l.contingent.0
                ));
            }
        }
        for (i, tp) in self.network.time_points.iter().enumerate() {
            if tp.contingent != ends[i] {
                return bad(format!(
                    "time point {i} ({}) is marked contingent={} but {} the end of a contingent link",
                    tp.name,
                    tp.contingent,
                    if ends[i] { "is" } else { "is not" }
                ));
            }
        }
        let ntok = self.tokens().count();
        for r in &self.relations {
            for x in [r.from, r.to] {
                if let TokenRef::Token(id) = x {
                    if id.0 as usize >= ntok {
                        return bad(format!("relation refers to token {} of {ntok}", id.0));
                    }
                }
            }
        }
        Ok(())
    }

    /// The network as a [`crate::temporal::Stnu`] (time point `i` is `TimePointId(i)`, named
    /// `t<i>`), or `None` when a contingent link has an infinite bound (nature could wait
    /// forever: such a plan is not dynamically controllable in the STNU sense).
    pub fn to_stnu(&self) -> Result<Option<crate::temporal::Stnu>, String> {
        use crate::temporal::{Stnu, TimePointId as T};
        let mut net = Stnu::new();
        for i in 0..self.network.time_points.len() {
            net.add_time_point(format!("t{i}"))
                .map_err(|e| e.to_string())?;
        }
        for l in &self.network.requirements {
            net.add_requirement(
                T(l.from.0),
                T(l.to.0),
                l.bounds.lb.as_finite(),
                l.bounds.ub.as_finite(),
            )
            .map_err(|e| e.to_string())?;
        }
        for l in &self.network.contingents {
            let (Some(lo), Some(hi)) = (l.bounds.lb.as_finite(), l.bounds.ub.as_finite()) else {
                return Ok(None);
            };
            net.add_contingent(T(l.activation.0), T(l.contingent.0), lo, hi)
                .map_err(|e| e.to_string())?;
        }
        Ok(Some(net))
    }

    /// Sets every token's `start_window`, `end_window` and `duration` to what the network
    /// implies (contingent links read as the intervals nature stays in): the stored windows
    /// are derived data, and whoever edits the network recomputes them here. `Err` when the
    /// network has no schedule (the stored windows are then left as they were) or a link
    /// names an unknown time point.
    pub fn refresh_windows(&mut self) -> Result<(), String> {
        use crate::temporal::{Stn, TimePointId as T};
        let mut stn = Stn::new();
        for i in 0..self.network.time_points.len() {
            stn.add_time_point(format!("{i}"));
        }
        let bounds = self
            .network
            .requirements
            .iter()
            .map(|l| (l.from, l.to, l.bounds))
            .chain(
                self.network
                    .contingents
                    .iter()
                    .map(|l| (l.activation, l.contingent, l.bounds)),
            );
        for (x, y, b) in bounds {
            let (x, y) = (T(x.0), T(y.0));
            let edges = [
                (x, y, b.ub.as_finite()),
                (y, x, b.lb.as_finite().map(|l| -l)),
            ];
            for (a, c, w) in edges {
                let Some(w) = w else { continue };
                stn.add_constraint(a, c, w)
                    .map_err(|e| e.to_string())?
                    .map_err(|_| "the network has no schedule".to_string())?;
            }
        }
        let m = stn.minimal_network().map_err(|e| e.to_string())?;
        let implied = |x: TimePointId, y: TimePointId| Interval {
            lb: m[y.index()][x.index()].map_or(Bound::NegInf, |v| Bound::Finite(-v)),
            ub: m[x.index()][y.index()].map_or(Bound::PosInf, Bound::Finite),
        };
        // Windows are absolute times; the network is relative to the origin.
        let origin = self.origin;
        let abs = |i: Interval| {
            let sh = |t: Bound| match t {
                Bound::Finite(v) => Bound::Finite(v + origin),
                other => other,
            };
            Interval {
                lb: sh(i.lb),
                ub: sh(i.ub),
            }
        };
        let n = self.network.time_points.len();
        for tl in &mut self.timelines {
            for t in &mut tl.tokens {
                if t.start.index() >= n || t.end.index() >= n {
                    return Err(format!("token {} names an unknown time point", t.id.0));
                }
                t.start_window = abs(implied(TimePointId::ORIGIN, t.start));
                t.end_window = abs(implied(TimePointId::ORIGIN, t.end));
                t.duration = implied(t.start, t.end);
            }
        }
        Ok(())
    }

    /// The readable timeline view: one line per token.
    pub fn timeline_view(&self) -> String {
        self.to_string()
    }
}

/// The timeline view: a header, then per timeline one line per token with value, start window,
/// end window, duration bounds, controllability and role.
impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "plan {} / {}  horizon [{}, {}]  ({} tokens, {} time points, {} requirement + {} contingent links)",
            self.domain.as_deref().unwrap_or("-"),
            self.problem.as_deref().unwrap_or("-"),
            self.origin,
            self.horizon,
            self.tokens().count(),
            self.network.time_points.len(),
            self.network.requirements.len(),
            self.network.contingents.len()
        )?;
        for tl in &self.timelines {
            writeln!(
                f,
                "{}{}",
                tl.qualified_name(),
                if tl.external { "  (external)" } else { "" }
            )?;
            let width = tl
                .tokens
                .iter()
                .map(|t| t.display_value().len())
                .max()
                .unwrap_or(0);
            for t in &tl.tokens {
                let role = match t.role {
                    TokenRole::Fact => "fact",
                    TokenRole::Goal => "goal",
                    TokenRole::Planned => "planned",
                    TokenRole::Observation => "observation",
                };
                let ctl = match t.controllability {
                    Controllability::Controllable => "controllable",
                    Controllability::Uncontrollable => "uncontrollable",
                };
                let label = t
                    .label
                    .as_deref()
                    .map(|l| format!(" {l}"))
                    .unwrap_or_default();
                writeln!(
                    f,
                    "  #{:<3} {:<width$}  start {:<14} end {:<14} dur {:<14} {ctl:<14} {role}{label}",
                    t.id.0,
                    t.display_value(),
                    PlanInterval(t.start_window).to_string(),
                    PlanInterval(t.end_window).to_string(),
                    PlanInterval(t.duration).to_string(),
                )?;
            }
        }
        Ok(())
    }
}

/// A time window text helper used by exporters: `[lo,hi]` with `infty` for +∞.
pub(crate) fn plan2tiga_bound(t: Bound) -> String {
    match t {
        Bound::Finite(v) => v.to_string(),
        Bound::PosInf => "infty".into(),
        Bound::NegInf => "-infty".into(),
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A small two-timeline plan used by several unit tests.
    pub(crate) fn sample() -> Plan {
        let mut p = Plan::new(0, 100);
        p.domain = Some("D".into());
        p.problem = Some("P".into());
        let tp = |p: &mut Plan, name: &str, c: bool| {
            p.network.time_points.push(TimePoint {
                name: name.into(),
                contingent: c,
            });
            TimePointId(p.network.time_points.len() as u32 - 1)
        };
        let s0 = tp(&mut p, "A.a#0.start", false);
        let e0 = tp(&mut p, "A.a#0.end", true);
        let e1 = tp(&mut p, "A.a#1.end", false);
        p.network.requirements.push(RequirementLink {
            from: TimePointId::ORIGIN,
            to: s0,
            bounds: Interval::ZERO,
        });
        p.network.contingents.push(ContingentLink {
            activation: s0,
            contingent: e0,
            bounds: Interval::finite(10, 20),
        });
        p.network.requirements.push(RequirementLink {
            from: e0,
            to: e1,
            bounds: Interval::new(Bound::Finite(1), Bound::PosInf),
        });
        p.network.requirements.push(RequirementLink {
            from: TimePointId::ORIGIN,
            to: e1,
            bounds: Interval::finite(100, 100),
        });
        p.timelines.push(Timeline {
            component: "A".into(),
            name: "a".into(),
            external: false,
            resource: None,
            tokens: vec![
                Token {
                    id: TokenId(0),
                    value: "Go".into(),
                    parameters: vec![ParamValue::Int(3), ParamValue::Sym("loc1".into())],
                    controllability: Controllability::Uncontrollable,
                    role: TokenRole::Planned,
                    label: None,
                    start: s0,
                    end: e0,
                    start_window: Interval::ZERO,
                    end_window: Interval::finite(10, 20),
                    duration: Interval::finite(10, 20),
                },
                Token {
                    id: TokenId(1),
                    value: "At".into(),
                    parameters: vec![
                        ParamValue::Range { lo: 0, hi: 4 },
                        ParamValue::OneOf {
                            one_of: vec!["x".into(), "y".into()],
                        },
                    ],
                    controllability: Controllability::Controllable,
                    role: TokenRole::Goal,
                    label: Some("g0".into()),
                    start: e0,
                    end: e1,
                    start_window: Interval::finite(10, 20),
                    end_window: Interval::finite(100, 100),
                    duration: Interval::new(Bound::Finite(1), Bound::PosInf),
                },
            ],
        });
        p.relations.push(Relation {
            from: TokenRef::Token(TokenId(0)),
            from_point: Endpoint::Start,
            to: TokenRef::Origin,
            to_point: Endpoint::Start,
            bounds: Interval::ZERO,
            reason: "test".into(),
        });
        p
    }

    #[test]
    fn json_round_trip() {
        let p = sample();
        p.check_well_formed().unwrap();
        let j = p.to_json();
        let back = Plan::from_json(&j).unwrap();
        assert_eq!(back, p);
        assert_eq!(back.to_json(), j);
    }

    #[test]
    fn malformed_plans_are_rejected() {
        let mut p = sample();
        p.network.time_points[2].contingent = false;
        assert!(
            matches!(p.check_well_formed(), Err(PlanError::Malformed(m)) if m.contains("time point 2"))
        );
        let mut p = sample();
        p.timelines[0].tokens[1].id = TokenId(7);
        assert!(p.check_well_formed().is_err());
        let mut p = sample();
        p.network.requirements[0].to = TimePointId(99);
        assert!(p.check_well_formed().is_err());
        assert!(matches!(
            Plan::from_json("{\"format\":1}"),
            Err(PlanError::Json(_))
        ));
    }

    #[test]
    fn timeline_view_has_one_line_per_token() {
        let v = sample().timeline_view();
        let lines: Vec<&str> = v.lines().collect();
        assert_eq!(lines.len(), 1 + 1 + 2, "{v}");
        assert!(
            lines[2].contains("Go(3, loc1)")
                && lines[2].contains("uncontrollable")
                && lines[2].contains("[10, 20]")
        );
        assert!(
            lines[3].contains("At(0..4, {x|y})")
                && lines[3].contains("[1, +inf]")
                && lines[3].contains("goal g0")
        );
    }
}
