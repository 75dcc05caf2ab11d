//! Why a plan is not dynamically controllable, in the domain's terms (issue 14 §4).
//!
//! The native checker's conflict is a semi-reducible negative cycle over the plan's time
//! points and links ([`planner::temporal::Conflict`]); the game's is a counter-strategy over
//! automaton locations ([`tga::game::CounterStrategy`]). Both are mapped back to the plan:
//! a time point is the start or end of a token (timeline, value, label), a link is what made
//! it (a token's duration, nature's duration, a synchronization's relation, a fact's or
//! goal's window, the horizon), and times are in the domain's units (the game's ticks divided
//! by its scale).
//!
//! An explanation is data ([`NativeExplanation`], [`GameExplanation`]; serde gives their
//! JSON); [`NativeExplanation::to_text`] and [`GameExplanation::to_text`] render them.

use std::fmt::Write as _;

use domain_lang::model::Domain;
use planner::plan::{Endpoint, Plan, TimePointId, TokenId, TokenRole};
use planner::temporal::{Conflict, EdgeCase, LinkRef, Semantics};
use serde::Serialize;
use tga::game::{CounterNode, CounterStrategy};

use crate::encode::{EncodeError, GameNet};

/// A token as the domain names it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct TokenName {
    /// Plan token id.
    pub id: u32,
    /// `Component.timeline`.
    pub timeline: String,
    /// `Value(args)`.
    pub value: String,
    /// The problem's label (facts and goals).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// Fact, goal, planned or observation.
    pub role: TokenRole,
}

impl TokenName {
    fn of(plan: &Plan, id: TokenId) -> Option<TokenName> {
        let (tl, _) = plan.locate(id)?;
        let t = plan.token(id)?;
        Some(TokenName {
            id: id.0,
            timeline: plan.timelines[tl].qualified_name(),
            value: t.display_value(),
            label: t.label.clone(),
            role: t.role,
        })
    }
}

impl std::fmt::Display for TokenName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} #{} on {}", self.value, self.id, self.timeline)?;
        if let Some(l) = &self.label {
            write!(f, " ({l})")?;
        }
        Ok(())
    }
}

/// A time point of the plan: the origin, or one end of a token (the first token whose start
/// or end it is; a shared boundary is both the end of one token and the start of the next).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct PointName {
    /// Plan time point id.
    pub point: u32,
    /// The token, `None` for the origin (or a point no token names).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub token: Option<TokenName>,
    /// Which end of it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub endpoint: Option<Endpoint>,
}

impl PointName {
    /// Names plan point `p`: the end of the token nature ends there, else preferably a
    /// token's start (the value it begins), else an end.
    pub fn of(plan: &Plan, p: TimePointId) -> PointName {
        let tokens = || plan.timelines.iter().flat_map(|tl| &tl.tokens);
        let end = || tokens().find(|t| t.end == p).map(|t| (t.id, Endpoint::End));
        let start = || {
            tokens()
                .find(|t| t.start == p)
                .map(|t| (t.id, Endpoint::Start))
        };
        let contingent = plan
            .network
            .time_points
            .get(p.index())
            .is_some_and(|tp| tp.contingent);
        let found = if contingent {
            end().or_else(start)
        } else {
            start().or_else(end)
        };
        match found {
            Some((id, e)) if p != TimePointId::ORIGIN => PointName {
                point: p.0,
                token: TokenName::of(plan, id),
                endpoint: Some(e),
            },
            _ => PointName {
                point: p.0,
                token: None,
                endpoint: None,
            },
        }
    }
}

impl std::fmt::Display for PointName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (&self.token, self.endpoint) {
            (Some(t), Some(Endpoint::Start)) => write!(f, "the start of {t}"),
            (Some(t), Some(Endpoint::End)) => write!(f, "the end of {t}"),
            _ if self.point == 0 => f.write_str("the origin"),
            _ => write!(f, "time point {}", self.point),
        }
    }
}

/// What made a link of the plan's network.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Cause {
    /// A token's duration bounds, which the controller keeps.
    Duration {
        /// The token.
        token: TokenName,
    },
    /// Nature's duration of a token (its contingent link).
    NatureDuration {
        /// The token.
        token: TokenName,
    },
    /// Nature's end of an observation, from the origin.
    Observation {
        /// The observation.
        token: TokenName,
    },
    /// A relation of a synchronization rule or of the problem.
    Relation {
        /// The plan's reason (`synchronization Component.timeline.Value`, …).
        reason: String,
    },
    /// A fact's or goal's `AT` window.
    Window {
        /// The fact or goal.
        token: TokenName,
    },
    /// The horizon: nothing the plan commits to ends after it.
    Horizon,
    /// A link of the plan's network that no relation, duration or window names.
    Link,
}

impl std::fmt::Display for Cause {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Cause::Duration { token } => write!(f, "the duration of {token}"),
            Cause::NatureDuration { token } => write!(f, "nature's duration of {token}"),
            Cause::Observation { token } => write!(f, "the observation {token}"),
            Cause::Relation { reason } => f.write_str(reason),
            Cause::Window { token } => write!(f, "the window of {token}"),
            Cause::Horizon => f.write_str("the horizon"),
            Cause::Link => f.write_str("a link of the plan"),
        }
    }
}

/// One edge of the conflict: `to − from ≤ weight`, read as `case`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ConflictStep {
    /// Tail.
    pub from: PointName,
    /// Head.
    pub to: PointName,
    /// Weight, in the domain's units.
    pub weight: i64,
    /// Ordinary, or nature's duration at its minimum (lower case) or maximum (upper case).
    pub case: EdgeCase,
    /// The link's origin.
    pub cause: Cause,
}

/// The native checker's conflict in the domain's terms: constraints that cannot all hold
/// whatever the controller does (their sum around the cycle is negative).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct NativeExplanation {
    /// The semantics of the check.
    pub semantics: Semantics,
    /// The cycle's value (negative).
    pub value: i64,
    /// The cycle's edges in order.
    pub steps: Vec<ConflictStep>,
}

/// What made requirement `k` of the plan's network.
fn requirement_cause(plan: &Plan, k: usize) -> Cause {
    let Some(r) = plan.network.requirements.get(k) else {
        return Cause::Link;
    };
    let tokens = || plan.timelines.iter().flat_map(|tl| &tl.tokens);
    if let Some(t) = tokens().find(|t| t.start == r.from && t.end == r.to) {
        if let Some(token) = TokenName::of(plan, t.id) {
            return Cause::Duration { token };
        }
    }
    let relation = plan.relations.iter().find(|rel| {
        plan.point_of(rel.from, rel.from_point) == Some(r.from)
            && plan.point_of(rel.to, rel.to_point) == Some(r.to)
            && rel.bounds == r.bounds
    });
    if let Some(rel) = relation {
        if !rel.reason.is_empty() {
            return Cause::Relation {
                reason: rel.reason.clone(),
            };
        }
    }
    if r.from == TimePointId::ORIGIN {
        let labelled = tokens().find(|t| {
            t.label.is_some()
                && matches!(t.role, TokenRole::Fact | TokenRole::Goal)
                && (t.start == r.to || t.end == r.to)
        });
        if let Some(token) = labelled.and_then(|t| TokenName::of(plan, t.id)) {
            return Cause::Window { token };
        }
        if r.bounds.ub.as_finite() == Some(plan.horizon - plan.origin) {
            return Cause::Horizon;
        }
    }
    Cause::Link
}

/// What made contingent link `k` of the plan's network.
fn contingent_cause(plan: &Plan, k: usize) -> Cause {
    let Some(c) = plan.network.contingents.get(k) else {
        return Cause::Link;
    };
    let tokens = || plan.timelines.iter().flat_map(|tl| &tl.tokens);
    match tokens().find(|t| t.end == c.contingent) {
        Some(t) => match TokenName::of(plan, t.id) {
            Some(token) if t.start == c.activation => Cause::NatureDuration { token },
            Some(token) => Cause::Observation { token },
            None => Cause::Link,
        },
        None => Cause::Link,
    }
}

impl NativeExplanation {
    /// The conflict `c` of `plan`'s network ([`Plan::to_stnu`]: point `i` is plan point `i`,
    /// link `k` the plan's link `k`) in the domain's terms.
    pub fn new(plan: &Plan, c: &Conflict, semantics: Semantics) -> NativeExplanation {
        let steps = c
            .edges
            .iter()
            .map(|e| ConflictStep {
                from: PointName::of(plan, TimePointId(e.from.0)),
                to: PointName::of(plan, TimePointId(e.to.0)),
                weight: e.weight,
                case: e.case,
                cause: match e.link {
                    LinkRef::Requirement(k) => requirement_cause(plan, k),
                    LinkRef::Contingent(k) => contingent_cause(plan, k),
                },
            })
            .collect();
        NativeExplanation {
            semantics,
            value: i64::try_from(c.value).unwrap_or(i64::MIN),
            steps,
        }
    }

    /// The text rendering: one line per constraint, in the cycle's order.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "why not DC ({} semantics): these constraints cannot all hold, whatever the controller does (around the cycle they sum to {}):\n",
            self.semantics, self.value
        );
        for st in &self.steps {
            let bound = match (st.case, st.weight) {
                (EdgeCase::LowerCase, _) => format!(
                    "nature may make {} come as early as {} after {}",
                    st.to, st.weight, st.from
                ),
                (EdgeCase::UpperCase, w) => format!(
                    "nature may make {} come as late as {} after {}",
                    st.from, -w, st.to
                ),
                (EdgeCase::Ordinary, w) if w >= 0 => {
                    format!("{} at most {w} after {}", st.to, st.from)
                }
                (EdgeCase::Ordinary, w) => {
                    format!("{} at least {} before {}", st.to, -w, st.from)
                }
            };
            let _ = writeln!(s, "  {bound}  [{}]", st.cause);
        }
        s
    }
}

/// One move of the game's line of play, in the domain's terms.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GameMove {
    /// `controller` or `nature`.
    pub by: &'static str,
    /// The time of the move, in the domain's units (the game's clock over its scale).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at: Option<f64>,
    /// The plan points the move executes.
    pub points: Vec<PointName>,
    /// The game's own words for the move.
    pub game: String,
}

/// One line of play of the game's counter-strategy: the controller's first alternative
/// wherever it has one, else nature's spoiling move, and why the play is lost.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GameExplanation {
    /// The semantics of the game.
    pub semantics: Semantics,
    /// The moves, in order.
    pub moves: Vec<GameMove>,
    /// Where the line ends: the game's reason the play is lost, or the depth limit.
    pub outcome: String,
}

/// The game clock `t` of a counter-strategy state text (`… t=7/2 …`), in ticks.
fn clock_t(state: &str) -> Option<f64> {
    let v = state
        .split_whitespace()
        .find_map(|w| w.strip_prefix("t="))?;
    match v.split_once('/') {
        Some((n, d)) => Some(n.parse::<f64>().ok()? / d.parse::<f64>().ok()?),
        None => v.parse().ok(),
    }
}

impl GameExplanation {
    /// The line of play of `counter` on the game of `plan` (encoded as [`crate::vv::game_dc`]
    /// encodes it, for the lanes' point order and the scale).
    pub fn new(
        plan: &Plan,
        domain: &Domain,
        semantics: Semantics,
        counter: &CounterStrategy,
    ) -> Result<GameExplanation, EncodeError> {
        let g = GameNet::from_plan(plan, domain, semantics)?;
        // `L_<lane>.<location>`: the edge leaving location `i` executes point `i` of the lane.
        let executed = |mv: &str| -> Vec<PointName> {
            let mut out = Vec::new();
            for part in mv.split(", ") {
                let Some((src, _)) = part.split_once(" -> ") else {
                    continue;
                };
                let Some((proc, loc)) = src.trim().split_once('.') else {
                    continue;
                };
                let Some(lane) = proc
                    .strip_prefix("L_")
                    .and_then(|n| g.lanes.iter().find(|l| l.name == n))
                else {
                    continue;
                };
                if let Some(i) = lane.locations.iter().position(|l| l == loc) {
                    if let Some(&p) = lane.points.get(i) {
                        out.push(PointName::of(plan, TimePointId(p as u32)));
                    }
                }
            }
            out
        };
        let at = |node: &CounterNode| clock_t(&node.state).map(|t| t / g.scale as f64);
        let mut moves = Vec::new();
        let mut node = &counter.root;
        let outcome = loop {
            // The controller's alternatives come before nature's spoiling instant: following
            // them shows what it tries and how each attempt is spoiled in turn.
            if let Some((mv, next)) = node.controller.first() {
                let taken = mv.split_once(" and takes ").map_or("", |(_, m)| m);
                moves.push(GameMove {
                    by: "controller",
                    at: at(next),
                    points: executed(taken),
                    game: mv.clone(),
                });
                node = next;
            } else if let Some(next) = &node.spoiled {
                let mv = node
                    .environment
                    .split_once("then take ")
                    .map_or("", |(_, m)| m);
                moves.push(GameMove {
                    by: "nature",
                    at: at(next),
                    points: executed(mv),
                    game: node.environment.clone(),
                });
                node = next;
            } else {
                break node.environment.clone();
            }
        };
        Ok(GameExplanation {
            semantics,
            moves,
            outcome,
        })
    }

    /// The text rendering: one line per move.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "how nature wins ({} semantics), one line of play:\n",
            self.semantics
        );
        for m in &self.moves {
            let when = m.at.map_or(String::new(), |t| format!("at {} ", round3(t)));
            if m.points.is_empty() {
                // A move of no plan point (a monitor firing): the game's own words.
                let _ = writeln!(s, "  {when}{}: {}", m.by, m.game);
                continue;
            }
            let what: Vec<String> = m.points.iter().map(ToString::to_string).collect();
            let _ = writeln!(s, "  {when}{} executes {}", m.by, what.join(", "));
        }
        let _ = writeln!(s, "  then: {}", self.outcome);
        s
    }
}

/// `t` with at most three decimals.
fn round3(t: f64) -> String {
    let r = (t * 1000.0).round() / 1000.0;
    format!("{r}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clock_t_reads_integers_and_fractions() {
        assert_eq!(clock_t("(P.a) i=1 t=7/2 x=1"), Some(3.5));
        assert_eq!(clock_t("(P.a) t=12"), Some(12.0));
        assert_eq!(clock_t("(P.a) x=1"), None);
    }
}
