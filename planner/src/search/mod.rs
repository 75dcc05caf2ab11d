//! The timeline planner: a plan database refined by flaw resolution with backtracking.
//!
//! **Plan database.** Tokens (value, parameter variables, start and end time points) sit on
//! the sequences of their timelines; parameters live in a finite-domain store
//! ([`params::Params`]); time points in an incremental STN ([`crate::temporal::Stn`]) with an
//! undo trail. Uncontrollable durations (and observations' ends) enter that STN as nature's
//! *latest* choice `[u, u]` (`[l, +∞]` when unbounded): a dynamically controllable plan must
//! in particular work in that scenario, and each refinement only adds constraints, so an
//! inconsistency prunes every plan below the node (the network stays pseudo-controllable for
//! that scenario). The plan's own network records the real links, with contingent links.
//! With [`Options::allow_non_dc`] any consistent plan will do, and one may need nature to be
//! quicker than its latest choice: the search STN then states nature's durations as their
//! ranges `[l, u]` (consistency of the plan's network, contingent links read as requirements).
//!
//! **Observations** (the tokens of external timelines) are nature's, never the controller's
//! obligations: the plan's network must let nature do exactly what the problem and the domain
//! promise, no less (a narrower link would make a DC verdict false) and no more (an
//! observation ending before it starts, or breaking a duration the domain states, is not a
//! scenario the plan must survive, and the game's StateVar monitors would count it as a
//! violation while the native check would not: the two routes would judge different natures).
//! The promise of observation `k` of an external timeline (in the order of their start, then
//! end, windows) is: its start `s_k` in its declared start window `S_k`, its end `e_k` in its
//! end window `W_k = [a, b]`, and `e_k − s_k` in `D_k = [l, u]`, the value's duration bounds
//! within the problem's duration window. The timeline starts at the origin, and each token
//! starts where the one before ends. With `[p, q]` the range the links before give the
//! previous boundary (the previous observation's end, or `[0, 0]` at the origin):
//! - observation `k` *meets* the one before when its start window holds all of `[p, q]` and
//!   the domain allows the succession, and starts at the origin when its start window is
//!   exactly the origin (one that holds the origin and later times is an error: nature may
//!   start it there or after values of its own, which no single link states); PLATINUm reads consecutive
//!   observations as contiguous (its `ObservationBehaviorCheckingResolver` rejects a gap
//!   between two of them as an incomplete behaviour);
//! - else the gap is nature's: *fillers* along a path of the timeline's transitions (shortest
//!   first, interior values distinct, at most [`Options::max_gap_path`] unless no path is
//!   that short, then the shortest). Every filler but the
//!   last ends by a link from its start over its value's duration (which must be bounded); the
//!   last one, whose end is `s_k`, by a link from the origin over exactly `S_k`, which requires
//!   its duration implied (every point of `S_k` at least its value's least and at most its
//!   most duration after every start nature may give it). The first path so stated is taken;
//!   none is an error. Fillers are observations too (role `observation`, no label): nature's,
//!   contingent, never the controller's choice, and since nature promised only `S_k`, not
//!   which values lead there, no synchronization unifies with a filler;
//! - `[p, q]` reaching into or past `S_k` (overlapping observations, or a first start window
//!   that holds the origin and later times) is an error naming the observation.
//!
//! An STNU gives each contingent point one activation, so `e_k` gets one link, chosen with
//! `[p, q]` now nature's range of `s_k`:
//! - from the origin over `W_k` when the duration is implied: `q + l ≤ a` and `p + u ≥ b`
//!   (every end of the window is at least `l`, at most `u` after every possible start, so no
//!   observation ends before it starts or breaks `D_k`);
//! - else from its start over `D_k` when the window is implied: `p + l ≥ a` and `q + u ≤ b`;
//! - else both bind (nature's end would be `max`/`min` of the two), no single link states it,
//!   and planning stops with [`PlanningError::ObservationLayout`] naming the observation.
//!
//! Nothing is stated after the last observation: no rule may rely on it, and a filler there
//! would need an unbounded link. An external timeline without observations has no token:
//! nature's, unconstrained, relied on by nothing (PLATINUm raises a `MissingObservation` flaw
//! there; keen plans such a problem, and a rule that needs that timeline finds no token to
//! unify with, so it has no plan), and the game has no lane for it. Declared windows are never
//! narrowed. The validator checks the same rules on the plan's links independently.
//!
//! **Facts** are given, not planned: PLATINUm's `PlanDataBaseComponent.doSetupProblem`
//! activates every fact as it stands and marks only goals for expansion
//! (`setMandatoryExpansion`), so no synchronization applies to a fact (rules may still unify
//! their targets with facts). A fact on an uncontrollable value of a planned timeline is
//! nature's promise, as PLATINUm builds it (`TemporalFacade.createTemporalInterval`: start and
//! end windows from the origin, the duration as a contingent constraint): the controller starts
//! it, and nature ends it in its end window `W` and within `D` (the value's duration within the
//! fact's) after its start. One exact link: from its start over `D` when `W` is at least as
//! wide as `D` (the end window stays a requirement: the controller starts it where `s + D ⊆
//! W`), else from the origin over `W` with `D` a requirement from its start (the controller
//! starts it where every end of `W` lies within `D`): of the two, the one whose admissible
//! starts are not empty (`_Visible() AT [40, 58] [90, 95] [35, 50]`: from the origin over
//! `[90, 95]`, started in `[45, 55]`).
//!
//! **Timeline coverage.** By default a planned timeline's *head* (before its first token) and
//! *tail* (after its last) stay open, as in PLATINUm, whose gap flaws are only ever found
//! between two adjacent tokens of a component (`TimelineBehaviorPlanningResolver.doFindFlaws`
//! pairs `list[i]`, `list[i + 1]` of the active decisions, from the first `StateVariableGapResolver`
//! of 2016 to today; `GapType` has no origin or horizon case). An open head or tail is a time
//! the plan says nothing about: the timeline's value there is unknown, no token, link or
//! filler stands for it, no rule can rely on it, and neither the controller nor nature has an
//! obligation there (the network has no point in it; the game's lane waits in `init` before
//! the first start and is `done` after the last end). The first start and the last end are
//! bounded only by their tokens' own windows and by the horizon (one link each from the
//! origin over `[0, H]`); a planned timeline with no token at all stays empty, as in PLATINUm.
//! With [`Options::complete_timelines`] the search fills the head and tail too (keen's former
//! rule, see *Flaws and resolvers*, 3.); the plan records which rule it follows
//! ([`Plan::complete_timelines`]) for the validator and the game.
//!
//! **Horizon.** Nothing the plan commits to leaves `[origin, horizon]`: every fact, goal,
//! expanded target and filler ends inside it. With [`Options::complete_timelines`], only the
//! last token of a planned timeline, when the search adds it to cover the horizon, may run on
//! past it (so that nature's durations are never cut short), and it starts inside it; when a
//! committed token ends a timeline, it ends exactly at the horizon. The search STN bounds each
//! committed end as soon as the token exists (so the search prunes); the plan states the bound
//! once per timeline (the covering filler's start, the committed last end, or, for an open
//! tail, the last end inside the horizon), which implies the others along the timeline. PLATINUm
//! keeps every token inside; a fact outside the horizon is [`PlanningError::FactOutsideHorizon`].
//!
//! **Resources.** A resource's timeline holds *activities* (`REQUIREMENT`, `CONSUMPTION`,
//! `PRODUCTION` tokens with their amount; semantics in [`crate::plan::Resource`]), not a
//! sequence: an activity is placed by joining the timeline's set, inside the horizon, and is
//! justified like any token (a `PRODUCTION` may trigger the synchronization that makes it).
//! When the agenda is empty, before gap completion (fail first), the search looks for a
//! *resource flaw* on the network with nature's durations as ranges (a second incremental
//! STN, kept on the same undo trail, so that the flaw holds for every schedule the plan's
//! network allows, not only the pruning scenario): a set of requirements that may all overlap
//! beyond the capacity, or a consumption (production) whose level may leave the bounds
//! (`resource` module: the detection, its soundness argument and its resolvers). The flaw
//! with the fewest resolvers is resolved: a precedence (recorded as a relation whose reason
//! names the resource), a narrower open amount, or a new production (consumption) before the
//! event, with at least the missing amount. A plan is returned only when no resource flaw is
//! left, so every plan is *resource-safe*: its bounds hold in every schedule, whatever nature
//! does; with the leaf's DC check, a DC plan is DC with its resources (the game, which lets
//! the controller react to nature, may accept more). Activities the search adds are bounded:
//! at most as many on a resource as the rules and the problem put there.
//!
//! **Flaws and resolvers**, in the order they are picked:
//! 1. *placement* of an unscheduled token (a fact, goal, or expanded target): one branch per
//!    open gap of its timeline, left to right (earliest first; right to left for the tokens
//!    that serve an activity added for a resource flaw, see *Resources*). Placing also posts the least
//!    time the successor graph needs to go from the previous value to this one and on to the
//!    next (zero for an allowed succession). Facts are placed first, then goals top-down in
//!    the synchronization hierarchy (a goal whose rules pull in other timelines' tokens before
//!    those tokens' own goals); an expanded target is placed right after its rule is applied,
//!    unless the rule puts it after the trigger's end (a future obligation: it waits at the
//!    back of the agenda), so that side choices come after the choices that fail;
//! 2. *justification* of a goal or a planned token whose value triggers a synchronization
//!    (facts and observations are given, see *Facts*): one branch per
//!    alternative rule; then each target in order: unify with a compatible token (same
//!    timeline and value; earliest first) unless `<!>`, or expand a new token unless `<?>`.
//!    The rule's temporal and parameter constraints are posted as soon as their tokens are
//!    known, so failures show early (fail first);
//! 0. (before all others, fail first) a gap between two placed tokens that has exactly one
//!    completion, whose fillers trigger synchronizations (the rover's `At → GoingTo → At`), is
//!    completed at once, so that the fillers' synchronizations constrain the search early.
//!    Tokens are never inserted inside a completed gap, so this narrows the search space (see
//!    below);
//! 3. *gap completion*, timelines in domain order, left to right: join two consecutive tokens
//!    directly when the succession is allowed, else through a path of the successor graph
//!    (shortest first, interior values distinct, at most [`Options::max_gap_path`] fillers, or
//!    the shortest paths when none is that short), with the transitions' parameter constraints. With [`Options::complete_timelines`], the
//!    first token is also tied to the origin and the last one made to end at or after the
//!    horizon the same way (a timeline covers the whole horizon, and nature is never cut short
//!    by it), and an empty timeline gets a path of its own; by default the head and tail are
//!    left open instead (*Timeline coverage*). Fillers are justified like any token,
//!    at once (their synchronizations tie timelines together: fail first).
//! 4. at a leaf, parameters left open are grounded (smallest values first), the plan is built,
//!    and (unless [`Options::allow_non_dc`]) checked for dynamic controllability; a non-DC
//!    candidate is a failure and the search backtracks.
//!
//! The search space is finite (fillers are bounded, every token takes time or is bounded by the
//! horizon's consistency), so exhausting it proves that no plan exists *in this space*. Outside
//! it are plans that need: gap fillers repeating a value, or longer than
//! [`Options::max_gap_path`] when a path that short exists (else longer than the shortest); a filler that triggers a synchronization when the gap has another
//! completion; a token inserted inside an already completed gap; resource activities beyond
//! the bound of *Resources*, and plans whose resources are safe only in the schedules a
//! controller picks, not in all of them (pairwise-overlapping requirements that no schedule
//! makes overlap at once count as a flaw). Search is deterministic: seed 0 keeps the heuristic order, any other seed
//! shuffles the order of equally ranked branches with a ChaCha generator. A run that spends
//! [`Options::restart_nodes`] without an answer starts again with the next seed of a fixed
//! sequence and twice the budget (restarts against heavy-tailed run times); an exhausted run
//! has explored the whole space whatever its seed, so exhaustion is still a proof.

mod nature;
pub mod params;
mod resource;

use std::collections::VecDeque;
use std::rc::Rc;
use std::time::{Duration, Instant};

use domain_lang::model::{
    ComponentKind, Controllability as MCtl, Domain, Id, ParamConstraint, ParamValue as MParam,
    Problem, ProblemTokenId, SyncParam, SyncRuleId, TargetMode, TimelineId, TokenKind,
    TransitionParam, ValueId,
};
use domain_lang::relation::Point;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use thiserror::Error;

use crate::plan::{
    ActivityKind, ContingentLink, Controllability, Endpoint, ParamValue, Plan, Relation,
    RequirementLink, Resource, TimePoint, TimePointId, Timeline, Token, TokenId, TokenRef,
    TokenRole,
};
use crate::temporal::{self, Stn};
use crate::time::{Bound, Interval};
use nature::{Item, Link};
use params::{Params, VarId};

/// Search settings.
#[derive(Clone, Debug)]
pub struct Options {
    /// 0: heuristic order; otherwise ties are broken by a ChaCha generator with this seed.
    pub seed: u64,
    /// Wall-clock limit.
    pub time_limit: Option<Duration>,
    /// Limit on search nodes.
    pub node_limit: Option<u64>,
    /// Return the first consistent plan even when it is not dynamically controllable.
    pub allow_non_dc: bool,
    /// Most filler tokens in one gap, unless no path is that short: then the shortest paths.
    pub max_gap_path: usize,
    /// The DC semantics of the candidate check at the leaves: a plan that is DC only when the
    /// controller may react at the instant of an observation is a plan under
    /// [`temporal::Semantics::InstantaneousReaction`] (UPPAAL-TIGA's reading), not under the
    /// default [`temporal::Semantics::Standard`].
    pub semantics: temporal::Semantics,
    /// Fill every planned timeline from the origin to the horizon (keen's former rule, module
    /// docs, *Timeline coverage*); by default a timeline's head and tail stay open, as in
    /// PLATINUm. Recorded in the plan ([`Plan::complete_timelines`]).
    pub complete_timelines: bool,
    /// Restarts: the node budget of the first run; when a run spends its budget without an
    /// answer, the search starts again with the next seed of a fixed sequence and twice the
    /// budget, within the overall limits (`None`: one run). Tie-breaking mistakes near the
    /// root cost the depth-first search exponentially many nodes (heavy-tailed run times: one
    /// corpus problem needs 263 nodes with one seed and more than 100,000 with others); the
    /// geometric budgets bound the waste by a constant factor. An exhausted run explored the
    /// whole space, so it still proves that no plan exists; the answer depends only on the
    /// input and the seed.
    pub restart_nodes: Option<u64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            seed: 0,
            time_limit: Some(Duration::from_secs(60)),
            node_limit: None,
            allow_non_dc: false,
            max_gap_path: 4,
            semantics: temporal::Semantics::Standard,
            complete_timelines: false,
            restart_nodes: Some(RESTART_NODES),
        }
    }
}

/// The work limit of one resource flaw detection (steps of its critical-set search): far above
/// what real domains need; reaching it stops the search as a limit, never as an answer.
const RESOURCE_WORK: u64 = 1_000_000;

/// The first run's node budget by default ([`Options::restart_nodes`]): well above what the
/// rover family and most corpus problems need, so restarts only serve the hard ones.
pub const RESTART_NODES: u64 = 20_000;

/// Search statistics.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Stats {
    /// Search nodes visited.
    pub nodes: u64,
    /// Branches that failed (inconsistency, wipe-out, or a failed subtree).
    pub backtracks: u64,
    /// Candidate plans checked for dynamic controllability.
    pub dc_checks: u64,
    /// Candidates that were not dynamically controllable.
    pub dc_failures: u64,
    /// Resource flaws resolved (choice points on a resource's activities).
    #[serde(skip_serializing_if = "is_zero")]
    pub resource_flaws: u64,
    /// Wall-clock time in microseconds.
    pub micros: u64,
}

fn is_zero(n: &u64) -> bool {
    *n == 0
}

/// The result of planning.
#[derive(Clone, Debug)]
pub enum Outcome {
    /// A plan; `dc` says whether it is dynamically controllable (always true unless
    /// [`Options::allow_non_dc`]).
    Found {
        /// The plan.
        plan: Box<Plan>,
        /// Whether it is dynamically controllable.
        dc: bool,
        /// Statistics.
        stats: Stats,
    },
    /// The search space was exhausted: no (DC) plan exists in it.
    Exhausted {
        /// Statistics.
        stats: Stats,
        /// Whether some consistent but non-DC candidate was met.
        non_dc_candidate: bool,
    },
    /// A time or node limit stopped the search.
    Limit {
        /// Which limit.
        which: &'static str,
        /// Statistics.
        stats: Stats,
    },
}

/// Inputs the planner cannot handle.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum PlanningError {
    /// The temporal library rejected a network (a bug or an overflow).
    #[error("temporal network: {0}")]
    Temporal(String),
    /// A problem variable bound to a value outside its type (the front end reports these; a
    /// problem built otherwise can still carry one).
    #[error(
        "problem variable ?{var} is bound to {value}, which is not a value of its type `{ty}`"
    )]
    Binding {
        /// The variable's name, without `?`.
        var: String,
        /// The value, as written.
        value: String,
        /// The variable's type.
        ty: String,
    },
    /// Observations of an external timeline that no contingent link per observation can state
    /// exactly (see the module documentation, *Observations*).
    #[error("observation `{label}`{}: {why}", after.as_ref().map(|a| format!(" (after `{a}`)")).unwrap_or_default())]
    ObservationLayout {
        /// The observation's label.
        label: String,
        /// The observation before it on its timeline, if any.
        after: Option<String>,
        /// Why its window and duration cannot be stated.
        why: String,
    },
    /// A fact (or observation) of the problem whose start or end window has no point inside
    /// `[origin, horizon]`: facts are given, so such a problem is malformed (PLATINUm rejects it
    /// too), not an answer about plans.
    #[error("fact `{label}` lies outside the horizon [{origin}, {horizon}]: it starts in {start} and ends in {end}")]
    FactOutsideHorizon {
        /// The fact's label.
        label: String,
        /// Its start window, as written.
        start: String,
        /// Its end window, as written.
        end: String,
        /// The problem's origin.
        origin: i64,
        /// The problem's horizon.
        horizon: i64,
    },
    /// A broken invariant of the planner itself (a bug).
    #[error("internal error: {0}")]
    Internal(String),
}

/// A token's parameter variables (inline: states are cloned at every branch).
type Args = smallvec::SmallVec<[VarId; 6]>;

#[derive(Clone, Debug)]
struct Tok {
    tl: TimelineId,
    value: ValueId,
    args: Args,
    start: u32,
    end: u32,
    role: TokenRole,
    label: Option<Rc<str>>,
    placed: bool,
    /// Serves an activity added for a resource flaw (it, or a token its rules made): placed
    /// latest first, since a production feeds the consumption after it best when it comes
    /// as late as it can (the level is lowest there), and likewise a consumption that takes
    /// an excess.
    late: bool,
}

#[derive(Clone, Debug)]
enum Flaw {
    Place(u32),
    Justify(u32),
    /// Targets `assigned.len()..` of a rule being applied; `created` are the new tokens so far.
    Target {
        trigger: u32,
        rule: SyncRuleId,
        assigned: Vec<u32>,
        created: Vec<u32>,
    },
}

#[derive(Clone, Debug)]
struct RelRec {
    a: u32,
    pa: Point,
    b: u32,
    pb: Point,
    bounds: Interval,
    /// Shared: states are cloned at every branch.
    reason: Rc<str>,
}

#[derive(Clone, Debug)]
struct State {
    toks: Vec<Tok>,
    /// Per domain timeline: token indices in order (copy on write, like `joined`).
    seq: Vec<Rc<Vec<u32>>>,
    /// Per timeline: `joined[k]` when `seq[k]` ends exactly where `seq[k + 1]` starts.
    joined: Vec<Rc<Vec<bool>>>,
    start_closed: Vec<bool>,
    end_closed: Vec<bool>,
    params: Params,
    /// Union-find parent of STN points that are the same plan time point.
    uf: Vec<u32>,
    agenda: VecDeque<Flaw>,
    n_points: u32,
    /// Per timeline: the activities the search added to resolve resource flaws (empty when
    /// the domain has no resource).
    added: Vec<u32>,
    /// No resource flaw at the last check, and no activity since: constraints only remove
    /// schedules and amounts only narrow, so the resources stay safe without a new check.
    resources_safe: bool,
}

enum Stop {
    Limit(&'static str),
    Error(PlanningError),
}

struct Search<'a> {
    d: &'a Domain,
    p: &'a Problem,
    opts: &'a Options,
    stn: Stn,
    stats: Stats,
    started: Instant,
    rng: Option<ChaCha8Rng>,
    non_dc_candidate: bool,
    /// The plan network's requirement links, contingent links, and token relations along the
    /// current branch: append-only logs, cut back when a branch returns (an undo trail).
    links: Vec<(u32, u32, Interval)>,
    contingents: Vec<(u32, u32, Interval)>,
    rels: Vec<RelRec>,
    /// Whether the gap between two values is forced (see `forced_gap`).
    forced_pairs: std::collections::HashMap<(ValueId, ValueId), bool>,
    /// `gapmin[a][b]`: least scenario time from the end of value a to the start of value b
    /// through fillers (0 when b may follow a); `None` when b is unreachable from a.
    gapmin: Vec<Vec<Option<i64>>>,
    /// Relation reasons, built once: per synchronization rule, and for problem relations.
    rule_reasons: Vec<Rc<str>>,
    problem_reason: Rc<str>,
    /// Per domain timeline: its resource's bounds, and the reason of the precedences its
    /// flaws post (`None`: a state variable's timeline).
    levels: Vec<Option<(resource::Levels, Rc<str>)>>,
    /// The plan's network with nature's durations as ranges (every schedule it allows), for
    /// the resource flaws; `None` when the search STN states them so already
    /// ([`Options::allow_non_dc`]) or the domain has no resource.
    rstn: Option<Stn>,
}

const ORIGIN: u32 = 0;

/// Plan `problem` in `domain` (see the module documentation).
pub fn plan(domain: &Domain, problem: &Problem, opts: &Options) -> Result<Outcome, PlanningError> {
    let Some(first) = opts.restart_nodes else {
        return plan_once(domain, problem, opts);
    };
    let started = Instant::now();
    let mut total = Stats::default();
    let mut budget = first.max(1);
    for run in 0u64.. {
        let nodes_left = opts.node_limit.map(|n| n.saturating_sub(total.nodes));
        let run_opts = Options {
            seed: restart_seed(opts.seed, run),
            node_limit: Some(nodes_left.map_or(budget, |n| n.min(budget))),
            time_limit: opts.time_limit.map(|t| t.saturating_sub(started.elapsed())),
            restart_nodes: None,
            ..opts.clone()
        };
        let mut out = plan_once(domain, problem, &run_opts)?;
        let stats = out.stats_mut();
        total.nodes += stats.nodes;
        total.backtracks += stats.backtracks;
        total.dc_checks += stats.dc_checks;
        total.dc_failures += stats.dc_failures;
        let spent_budget = matches!(
            out,
            Outcome::Limit {
                which: "node limit",
                ..
            }
        ) && nodes_left.is_none_or(|n| n > budget);
        if !spent_budget {
            total.micros = started.elapsed().as_micros() as u64;
            *out.stats_mut() = total;
            return Ok(out);
        }
        budget = budget.saturating_mul(2);
    }
    unreachable!("the restart loop returns")
}

/// The seed of restart `run`: the user's first, then a fixed sequence of other non-zero seeds.
fn restart_seed(seed: u64, run: u64) -> u64 {
    if run == 0 {
        return seed;
    }
    match seed ^ run.wrapping_mul(0x9E37_79B9_7F4A_7C15) {
        0 => 1,
        s => s,
    }
}

impl Outcome {
    fn stats_mut(&mut self) -> &mut Stats {
        match self {
            Outcome::Found { stats, .. }
            | Outcome::Exhausted { stats, .. }
            | Outcome::Limit { stats, .. } => stats,
        }
    }
}

/// One depth-first run with `opts.seed` (no restarts).
fn plan_once(domain: &Domain, problem: &Problem, opts: &Options) -> Result<Outcome, PlanningError> {
    let levels: Vec<Option<(resource::Levels, Rc<str>)>> = domain
        .timelines
        .iter_enumerated()
        .map(|(tl, _)| {
            let kind = domain.component_types[domain.timeline_type(tl)].kind;
            let (min, max, initial) = kind.resource_levels()?;
            let levels = resource::Levels {
                min,
                max,
                initial,
                renewable: matches!(kind, ComponentKind::RenewableResource { .. }),
            };
            let reason = Rc::from(format!("resource {}", domain.timeline_name(tl)));
            Some((levels, reason))
        })
        .collect();
    let has_resources = levels.iter().any(Option::is_some);
    let started = Instant::now();
    let mut s = Search {
        d: domain,
        p: problem,
        opts,
        stn: Stn::new(),
        stats: Stats::default(),
        started,
        rng: (opts.seed != 0).then(|| ChaCha8Rng::seed_from_u64(opts.seed)),
        non_dc_candidate: false,
        links: Vec::new(),
        contingents: Vec::new(),
        rels: Vec::new(),
        forced_pairs: std::collections::HashMap::new(),
        gapmin: gap_table(domain, opts.allow_non_dc),
        rule_reasons: domain
            .sync_rules
            .iter()
            .map(|r| {
                let sync = &domain.synchronizations[r.sync];
                Rc::from(format!(
                    "synchronization {}.{}",
                    domain.timeline_name(sync.timeline),
                    domain.values[sync.value].name
                ))
            })
            .collect(),
        problem_reason: Rc::from("problem relation"),
        rstn: (has_resources && !opts.allow_non_dc).then(Stn::new),
        levels,
    };
    let result = match s.root() {
        Ok(None) => Ok(None),
        Ok(Some(st)) => s.dfs(st),
        Err(e) => Err(e),
    };
    s.stats.micros = started.elapsed().as_micros() as u64;
    match result {
        Ok(Some((plan, dc))) => Ok(Outcome::Found {
            plan: Box::new(plan),
            dc,
            stats: s.stats,
        }),
        Ok(None) => Ok(Outcome::Exhausted {
            stats: s.stats,
            non_dc_candidate: s.non_dc_candidate,
        }),
        Err(Stop::Limit(which)) => Ok(Outcome::Limit {
            which,
            stats: s.stats,
        }),
        Err(Stop::Error(e)) => Err(e),
    }
}

/// Least time needed between the end of `a` and the start of `b` in the pruning scenario
/// ([`scenario`]): shortest path over interior values weighted by their scenario minimum.
fn gap_table(d: &Domain, ranges: bool) -> Vec<Vec<Option<i64>>> {
    let n = d.values.len();
    let w: Vec<i64> = d
        .values
        .iter()
        .map(|v| scenario(v, ranges).lb.as_finite().unwrap_or(0).max(0))
        .collect();
    let mut g = vec![vec![None; n]; n];
    for (a, va) in d.values.iter_enumerated() {
        // Dijkstra-free relaxation (graphs are tiny): Bellman-Ford on non-negative weights.
        let mut dist: Vec<Option<i64>> = vec![None; n];
        for t in &va.transitions {
            dist[t.to.index()] = Some(0);
        }
        for _ in 0..n {
            let mut changed = false;
            for (v, vv) in d.values.iter_enumerated() {
                let Some(dv) = dist[v.index()] else { continue };
                for t in &vv.transitions {
                    let cand = dv.saturating_add(w[v.index()]);
                    if dist[t.to.index()].is_none_or(|x| cand < x) {
                        dist[t.to.index()] = Some(cand);
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        g[a.index()] = dist;
    }
    g
}

/// The duration a value takes in the pruning scenario: nature's latest choice for
/// uncontrollable values (unless `ranges`: [`Options::allow_non_dc`]), the declared bounds
/// otherwise.
fn scenario(v: &domain_lang::model::Value, ranges: bool) -> Interval {
    match v.controllability {
        MCtl::Uncontrollable if !ranges => latest(v.duration),
        _ => v.duration,
    }
}

/// `y − x ∈ b` in `stn`; false on inconsistency.
fn post_to(stn: &mut Stn, x: u32, y: u32, b: Interval) -> Result<bool, Stop> {
    let (tx, ty) = (temporal::TimePointId(x), temporal::TimePointId(y));
    let edges = [
        (tx, ty, b.ub.as_finite()),
        (ty, tx, b.lb.as_finite().map(|l| -l)),
    ];
    for (from, to, w) in edges {
        let Some(w) = w else { continue };
        match stn.add_constraint(from, to, w) {
            Ok(Ok(())) => {}
            Ok(Err(_)) => return Ok(false),
            Err(e) => return Err(Stop::Error(PlanningError::Temporal(e.to_string()))),
        }
    }
    Ok(true)
}

/// The range network's distances among the activities' points that the flaw detection asks
/// about, computed at once per detection.
struct RangeDistances {
    /// Per search point: its index among the points, when it is one.
    index: Vec<Option<u32>>,
    rows: Vec<Vec<Option<i64>>>,
}

impl RangeDistances {
    fn new(stn: &Stn, points: &[u32]) -> Result<Self, Stop> {
        let mut index = vec![None; stn.len()];
        let mut tps = Vec::new();
        for &p in points {
            if index[p as usize].is_none() {
                index[p as usize] = Some(tps.len() as u32);
                tps.push(temporal::TimePointId(p));
            }
        }
        let rows = stn
            .distances_between(&tps, &tps)
            .map_err(|e| Stop::Error(PlanningError::Temporal(e.to_string())))?;
        Ok(RangeDistances { index, rows })
    }
}

impl resource::Distances for RangeDistances {
    /// Only asked between the points given (the rows computed).
    fn d(&self, x: u32, y: u32) -> Option<i64> {
        let i = self.index.get(x as usize).copied().flatten()?;
        let j = self.index.get(y as usize).copied().flatten()?;
        self.rows[i as usize][j as usize]
    }
}

/// Nature's latest choice in `b`: `[u, u]`, or `b` itself when unbounded.
fn latest(b: Interval) -> Interval {
    match b.ub {
        Bound::Finite(u) => Interval {
            lb: Bound::Finite(u),
            ub: Bound::Finite(u),
        },
        _ => b,
    }
}

/// A parameter value as the problem writes it.
fn show_param(d: &Domain, v: MParam) -> String {
    match v {
        MParam::Number(n) => n.to_string(),
        MParam::Symbol(s) => d
            .symbols
            .get(s)
            .map_or_else(|| format!("symbol #{}", s.index()), |sy| sy.name.clone()),
    }
}

/// Per timeline, its depth in the synchronization hierarchy: 0 for timelines no rule targets,
/// else one more than the deepest timeline whose values' rules target it (cycles are cut:
/// a depth never exceeds the number of timelines).
fn sync_ranks(d: &Domain) -> Vec<usize> {
    let n = d.timelines.len();
    let mut rank = vec![0usize; n];
    for _ in 0..n {
        let mut changed = false;
        for r in d.sync_rules.iter() {
            let from = d.synchronizations[r.sync].timeline.index();
            for t in &r.targets {
                let to = t.timeline.index();
                if to != from && rank[to] < rank[from] + 1 && rank[from] + 1 < n {
                    rank[to] = rank[from] + 1;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    rank
}

fn find(uf: &[u32], mut x: u32) -> u32 {
    while uf[x as usize] != x {
        x = uf[x as usize];
    }
    x
}

impl Search<'_> {
    fn check_limits(&self) -> Result<(), Stop> {
        if let Some(n) = self.opts.node_limit {
            if self.stats.nodes >= n {
                return Err(Stop::Limit("node limit"));
            }
        }
        if let Some(t) = self.opts.time_limit {
            if self.stats.nodes.is_multiple_of(64) && self.started.elapsed() >= t {
                return Err(Stop::Limit("time limit"));
            }
        }
        Ok(())
    }

    fn new_point(&mut self, st: &mut State) -> u32 {
        let id = st.n_points;
        st.n_points += 1;
        if id as usize >= self.stn.len() {
            self.stn.add_time_point(format!("p{id}"));
            if let Some(r) = &mut self.rstn {
                r.add_time_point(format!("p{id}"));
            }
        }
        st.uf.push(id);
        id
    }

    /// Nature's duration `b` as the search STN states it: its latest choice (module docs), or
    /// the range itself with [`Options::allow_non_dc`].
    fn nature(&self, b: Interval) -> Interval {
        if self.opts.allow_non_dc {
            b
        } else {
            latest(b)
        }
    }

    /// `y − x ∈ b` in the search STN (and the range network); false on inconsistency.
    fn stn_post(&mut self, x: u32, y: u32, b: Interval) -> Result<bool, Stop> {
        self.post_nature(x, y, b, b)
    }

    /// One of nature's durations: `y − x ∈ scenario` in the search STN (its pruning
    /// scenario), `range` in the range network (every schedule).
    fn post_nature(
        &mut self,
        x: u32,
        y: u32,
        range: Interval,
        scenario: Interval,
    ) -> Result<bool, Stop> {
        if !post_to(&mut self.stn, x, y, scenario)? {
            return Ok(false);
        }
        match &mut self.rstn {
            Some(r) => post_to(r, x, y, range),
            None => Ok(true),
        }
    }

    /// A requirement link of the plan (also posted to the STN).
    fn require(&mut self, x: u32, y: u32, b: Interval) -> Result<bool, Stop> {
        self.links.push((x, y, b));
        self.stn_post(x, y, b)
    }

    /// A committed token (a fact, a goal, an expanded target) ends inside the horizon: only
    /// the filler the search adds to cover the horizon may run past it (module docs,
    /// *Horizon*). Search STN only: the plan states it once per timeline (see `fill`).
    fn within_horizon(&mut self, end: u32) -> Result<bool, Stop> {
        let h = self.p.horizon - self.p.origin;
        self.stn_post(ORIGIN, end, Interval::finite(0, h))
    }

    fn new_token(
        &mut self,
        st: &mut State,
        tl: TimelineId,
        value: ValueId,
        args: Option<Args>,
        role: TokenRole,
        start: Option<u32>,
    ) -> Result<Option<u32>, Stop> {
        let d = self.d;
        let v = &d.values[value];
        let args = match args {
            Some(a) => a,
            None => v
                .params
                .iter()
                .map(|&ty| st.params.new_var(d, ty))
                .collect(),
        };
        let start = match start {
            Some(s) => s,
            None => self.new_point(st),
        };
        let end = self.new_point(st);
        let idx = st.toks.len() as u32;
        st.toks.push(Tok {
            tl,
            value,
            args,
            start,
            end,
            role,
            label: None,
            placed: false,
            late: false,
        });
        let horizon = Interval {
            lb: Bound::Finite(0),
            ub: Bound::Finite(self.p.horizon - self.p.origin),
        };
        // Starts inside the horizon (search STN only: the plan gets this through its
        // timelines). Ends are bounded by the caller: only the filler that covers the horizon
        // may end after it (see `within_horizon`).
        if !self.stn_post(ORIGIN, start, horizon)?
            || !self.stn_post(ORIGIN, end, Interval::NON_NEGATIVE)?
        {
            return Ok(None);
        }
        let external = d.timelines[tl].external;
        // Nature's tokens of the problem are linked by the caller (module docs,
        // *Observations*, *Facts*).
        if role == TokenRole::Observation
            || (role == TokenRole::Fact && v.controllability == MCtl::Uncontrollable)
        {
            return Ok(Some(idx));
        }
        if v.controllability == MCtl::Uncontrollable || external {
            self.contingents.push((start, end, v.duration));
            if !self.post_nature(start, end, v.duration, scenario(v, self.opts.allow_non_dc))? {
                return Ok(None);
            }
        } else if !self.require(start, end, v.duration)? {
            return Ok(None);
        }
        Ok(Some(idx))
    }

    /// The root state: the problem's variables, constraints, tokens and relations. `Ok(None)`
    /// when the problem's own constraints contradict each other (no plan exists); errors are
    /// inputs the planner cannot handle, or a failure of the temporal library.
    fn root(&mut self) -> Result<Option<State>, Stop> {
        let d = self.d;
        let p = self.p;
        let ntl = d.timelines.len();
        let mut st = State {
            toks: Vec::new(),
            seq: vec![Rc::default(); ntl],
            joined: vec![Rc::default(); ntl],
            start_closed: vec![false; ntl],
            end_closed: vec![false; ntl],
            params: Params::default(),
            uf: Vec::new(),
            agenda: VecDeque::new(),
            n_points: 0,
            added: if self.rstn.is_some() || self.levels.iter().any(Option::is_some) {
                vec![0; ntl]
            } else {
                Vec::new()
            },
            resources_safe: false,
        };
        let o = self.new_point(&mut st);
        debug_assert_eq!(o, ORIGIN);
        // Problem variables first, so that VarId(i) is ProblemVarId(i). Nothing is posted yet,
        // so a binding fails only when it lies outside its type: a malformed problem (the
        // front end reports it), not an answer about plans.
        for v in p.vars.iter() {
            let id = st.params.new_var(d, v.ty);
            if let Some(b) = v.binding {
                if st.params.assign(id, b).is_err() {
                    return Err(Stop::Error(PlanningError::Binding {
                        var: v.name.clone(),
                        value: show_param(d, b),
                        ty: d.param_types[v.ty].name.clone(),
                    }));
                }
            }
        }
        // Contradictory problem constraints are a true "no plan".
        for c in &p.constraints {
            let c = map_constraint(c, |v| VarId(v.0));
            if st.params.post(c).is_err() {
                return Ok(None);
            }
        }
        let shift = |i: Interval| -> Interval {
            let sh = |b: Bound| match b {
                Bound::Finite(v) => Bound::Finite(v - p.origin),
                other => other,
            };
            Interval {
                lb: sh(i.lb),
                ub: sh(i.ub),
            }
        };
        let span = Interval::finite(p.origin, p.horizon);
        if let Some(pt) = p.tokens.iter().find(|pt| {
            pt.kind != TokenKind::Goal
                && (pt.window.start.intersect(&span).is_empty()
                    || pt.window.end.intersect(&span).is_empty())
        }) {
            return Err(Stop::Error(PlanningError::FactOutsideHorizon {
                label: pt.label.clone(),
                start: pt.window.start.to_string(),
                end: pt.window.end.to_string(),
                origin: p.origin,
                horizon: p.horizon,
            }));
        }
        let mut obs: Vec<Vec<(usize, ProblemTokenId)>> = vec![Vec::new(); ntl];
        let mut obs_link: Vec<usize> = vec![usize::MAX; p.tokens.len()];
        let mut places: Vec<u32> = Vec::new();
        for (pid, pt) in p.tokens.iter_enumerated() {
            let args: Args = pt.args.iter().map(|a| VarId(a.0)).collect();
            let role = match pt.kind {
                TokenKind::Fact => TokenRole::Fact,
                TokenKind::Goal => TokenRole::Goal,
                TokenKind::Observation => TokenRole::Observation,
            };
            let role = if d.timelines[pt.timeline].external {
                TokenRole::Observation
            } else {
                role
            };
            let Some(idx) =
                self.new_token(&mut st, pt.timeline, pt.value, Some(args), role, None)?
            else {
                return Ok(None);
            };
            st.toks[idx as usize].label = Some(Rc::from(pt.label.as_str()));
            if role == TokenRole::Observation {
                // Its link is known once its timeline's observations are ordered (below); the
                // slot keeps the plan's links in token order.
                let e = st.toks[idx as usize].end;
                obs_link[idx as usize] = self.contingents.len();
                self.contingents.push((ORIGIN, e, Interval::ANY));
                obs[pt.timeline.index()].push((idx as usize, pid));
                continue;
            }
            let (s, e) = (st.toks[idx as usize].start, st.toks[idx as usize].end);
            let v = &d.values[pt.value];
            if !self.within_horizon(e)? {
                return Ok(None);
            }
            if !self.require(ORIGIN, s, shift(pt.window.start))?
                || !self.require(ORIGIN, e, shift(pt.window.end))?
            {
                return Ok(None);
            }
            if v.controllability == MCtl::Uncontrollable && role == TokenRole::Fact {
                // Nature's promise (module docs, *Facts*): one exact link, the other bound a
                // requirement on the start the controller places.
                let duration = v.duration.intersect(&pt.window.duration);
                let Some(link) = nature::fact_link(shift(pt.window.end), duration) else {
                    return Ok(None);
                };
                let ok = match link {
                    Link::FromStart(b) => {
                        self.contingents.push((s, e, b));
                        self.post_nature(s, e, b, self.nature(b))?
                    }
                    Link::FromOrigin(b) => {
                        self.contingents.push((ORIGIN, e, b));
                        self.post_nature(ORIGIN, e, b, self.nature(b))?
                            && self.require(s, e, duration)?
                    }
                };
                if !ok {
                    return Ok(None);
                }
            } else if !pt.window.duration.includes(&v.duration)
                && !self.require(s, e, pt.window.duration)?
            {
                return Ok(None);
            }
            places.push(idx);
        }
        // Facts first (their windows pin them), then goals top-down in the synchronization
        // hierarchy: the tokens that pull in the most of the plan are placed first, so that
        // their consequences fail early and side choices (lower timelines) come last.
        let rank = sync_ranks(d);
        places.sort_by_key(|&i| {
            let t = &st.toks[i as usize];
            (t.role != TokenRole::Fact, rank[t.tl.index()])
        });
        st.agenda.extend(places.into_iter().map(Flaw::Place));
        for (tl, list) in obs.iter().enumerate() {
            if list.is_empty() {
                continue;
            }
            if !self.lay_out(&mut st, TimelineId::from_index(tl), list, &obs_link, &shift)? {
                return Ok(None);
            }
        }
        for t in &p.temporal {
            let (a, b) = (t.from.token.0, t.to.token.0);
            let x = point_of(&st.toks[a as usize], t.from.point);
            let y = point_of(&st.toks[b as usize], t.to.point);
            self.rels.push(RelRec {
                a,
                pa: t.from.point,
                b,
                pb: t.to.point,
                bounds: t.bounds,
                reason: Rc::clone(&self.problem_reason),
            });
            if !self.require(x, y, t.bounds)? {
                return Ok(None);
            }
        }
        // External timelines with no observation are left empty; they are nature's. A
        // resource's activities are no sequence: no gap, head or tail.
        for (tl, t) in d.timelines.iter_enumerated() {
            if t.external || self.levels[tl.index()].is_some() {
                st.start_closed[tl.index()] = true;
                st.end_closed[tl.index()] = true;
            }
        }
        Ok(Some(st))
    }

    /// The tokens of external timeline `tl`: its declared observations `list` (token, problem
    /// token) with nature's fillers in the gaps, chained from the origin, each end linked by
    /// [`nature::layout`]'s rule; `obs_link[token]` is the slot of its contingent link.
    fn lay_out(
        &mut self,
        st: &mut State,
        tl: TimelineId,
        list: &[(usize, ProblemTokenId)],
        obs_link: &[usize],
        shift: &dyn Fn(Interval) -> Interval,
    ) -> Result<bool, Stop> {
        let p = self.p;
        let declared: Vec<(usize, &domain_lang::model::ProblemToken)> =
            list.iter().map(|&(i, pid)| (i, &p.tokens[pid])).collect();
        let items = nature::layout(self.d, tl, &declared, shift, |from, to| {
            self.paths(tl, from, Some(to))
        })
        .map_err(|(label, after, why)| {
            Stop::Error(PlanningError::ObservationLayout { label, after, why })
        })?;
        let Some(items) = items else {
            return Ok(false);
        };
        let mut seq: Vec<u32> = Vec::with_capacity(items.len());
        let mut prev_end: Option<u32> = None;
        for item in items {
            let (i, link) = match item {
                Item::Observation { index, link } => (index as u32, link),
                Item::Filler { value, link } => {
                    let Some(f) =
                        self.new_token(st, tl, value, None, TokenRole::Observation, prev_end)?
                    else {
                        return Ok(false);
                    };
                    self.contingents
                        .push((ORIGIN, st.toks[f as usize].end, Interval::ANY));
                    (f, link)
                }
            };
            let (s, e) = (st.toks[i as usize].start, st.toks[i as usize].end);
            match prev_end {
                // A filler was created at the previous end already.
                Some(a) if a == s => {}
                Some(a) => {
                    st.uf[s as usize] = a;
                    if !self.stn_post(a, s, Interval::ZERO)? {
                        return Ok(false);
                    }
                }
                None => {
                    if !self.require(ORIGIN, s, Interval::ZERO)? {
                        return Ok(false);
                    }
                }
            }
            // A declared observation's link keeps its slot (the plan's links in token order);
            // a filler's is the last one pushed.
            let slot = obs_link
                .get(i as usize)
                .copied()
                .filter(|&x| x != usize::MAX)
                .unwrap_or(self.contingents.len() - 1);
            let from = match link {
                Link::FromOrigin(_) => ORIGIN,
                Link::FromStart(_) => s,
            };
            self.contingents[slot] = (from, e, link.bounds());
            if !self.post_nature(from, e, link.bounds(), self.nature(link.bounds()))? {
                return Ok(false);
            }
            st.toks[i as usize].placed = true;
            seq.push(i);
            prev_end = Some(e);
        }
        let tl = tl.index();
        st.joined[tl] = Rc::new(vec![true; seq.len().saturating_sub(1)]);
        st.seq[tl] = Rc::new(seq);
        st.start_closed[tl] = true;
        st.end_closed[tl] = true;
        Ok(true)
    }

    fn order<T>(&mut self, v: &mut [T]) {
        if let Some(rng) = &mut self.rng {
            v.shuffle(rng);
        }
    }

    /// Depth-first search over the choice points, iterative: an explicit stack of choice
    /// points over the undo trail (STN levels and the plan logs), so that the depth of the
    /// search is bounded by memory, not by the thread's stack. Each frame keeps its node's
    /// state for the alternatives still to try, and gives it to its last one (no copy).
    fn dfs(&mut self, st: State) -> Result<Option<(Plan, bool)>, Stop> {
        let mut stack: Vec<Frame> = Vec::new();
        let mut current = Some(st);
        loop {
            if let Some(st) = current.take() {
                self.stats.nodes += 1;
                self.check_limits()?;
                match self.expand(st)? {
                    Expand::Next(st) => {
                        current = Some(st);
                        continue;
                    }
                    Expand::Found(plan, dc) => return Ok(Some((plan, dc))),
                    Expand::Fail => {}
                    Expand::Choose(st, mut alts) => {
                        alts.reverse();
                        stack.push(Frame {
                            st: Some(st),
                            alts,
                            trail: None,
                        });
                    }
                }
            }
            // Back to the newest choice point: undo its last alternative, try the next one.
            loop {
                let Some(top) = stack.last_mut() else {
                    return Ok(None);
                };
                if let Some((links, contingents, rels)) = top.trail.take() {
                    self.stn.pop();
                    if let Some(r) = &mut self.rstn {
                        r.pop();
                    }
                    self.links.truncate(links);
                    self.contingents.truncate(contingents);
                    self.rels.truncate(rels);
                    self.stats.backtracks += 1;
                }
                let Some(alt) = top.alts.pop() else {
                    stack.pop();
                    continue;
                };
                let mut next = if top.alts.is_empty() {
                    top.st.take().ok_or_else(|| {
                        Stop::Error(PlanningError::Internal(
                            "a choice point without its state".into(),
                        ))
                    })?
                } else {
                    top.st.clone().ok_or_else(|| {
                        Stop::Error(PlanningError::Internal(
                            "a choice point without its state".into(),
                        ))
                    })?
                };
                self.stn.push();
                if let Some(r) = &mut self.rstn {
                    r.push();
                }
                top.trail = Some((self.links.len(), self.contingents.len(), self.rels.len()));
                if self.apply(&mut next, alt)? {
                    current = Some(next);
                    break;
                }
            }
        }
    }

    /// One node: the flaw it resolves and its resolvers (module docs, *Flaws and resolvers*).
    fn expand(&mut self, mut st: State) -> Result<Expand, Stop> {
        // Fail first: a gap that can be completed in one way only, by fillers that trigger
        // synchronizations, is closed before anything else, so that those synchronizations
        // constrain the rest early.
        if let Some(gap) = self.forced_gap(&st) {
            return Ok(self.complete_gap(st, gap));
        }
        if let Some(flaw) = st.agenda.pop_front() {
            return match flaw {
                Flaw::Place(t) => self.place(st, t),
                Flaw::Justify(t) => Ok(self.justify(st, t)),
                Flaw::Target {
                    trigger,
                    rule,
                    assigned,
                    created,
                } => self.target(st, trigger, rule, assigned, created),
            };
        }
        if let Some(fixes) = self.resource_flaw(&mut st)? {
            let alts = fixes.into_iter().map(Alt::Resource).collect();
            return Ok(Expand::Choose(st, alts));
        }
        if let Some(gap) = self.first_gap(&st) {
            return Ok(self.complete_gap(st, gap));
        }
        Ok(match self.leaf(st)? {
            Some((plan, dc)) => Expand::Found(plan, dc),
            None => Expand::Fail,
        })
    }

    /// Apply one resolver to (a copy of) its node's state; false when it fails at once.
    fn apply(&mut self, st: &mut State, alt: Alt) -> Result<bool, Stop> {
        match alt {
            Alt::Place { t, k } => self.place_at(st, t, k),
            Alt::Rule { t, rule } => {
                // Constraints on the trigger alone.
                if !self.post_rule(st, t, rule, &[], None)? {
                    return Ok(false);
                }
                st.agenda.push_front(Flaw::Target {
                    trigger: t,
                    rule,
                    assigned: Vec::new(),
                    created: Vec::new(),
                });
                Ok(true)
            }
            Alt::Target {
                trigger,
                rule,
                assigned,
                created,
                with,
            } => self.assign_target(st, trigger, rule, assigned, created, with),
            Alt::Fill { tl, gap, path } => self.fill(st, tl, gap, &path),
            Alt::Open { tl, gap } => self.leave_open(st, tl, gap),
            Alt::Resource(fix) => self.resolve(st, fix),
        }
    }

    fn gap_lb(&self, a: ValueId, b: ValueId) -> Option<i64> {
        self.gapmin[a.index()][b.index()]
    }

    fn place(&mut self, st: State, t: u32) -> Result<Expand, Stop> {
        let tok = &st.toks[t as usize];
        if tok.placed {
            return Ok(Expand::Next(st));
        }
        let tl = tok.tl.index();
        if self.levels[tl].is_some() {
            return self.place_activity(st, t);
        }
        let n = st.seq[tl].len();
        let mut positions: Vec<usize> = (0..=n)
            .filter(|&k| {
                let left_open = if k == 0 { !st.start_closed[tl] } else { true };
                let right_open = if k == n { !st.end_closed[tl] } else { true };
                let inner_open = k == 0 || k == n || !st.joined[tl][k - 1];
                left_open && right_open && inner_open
            })
            .collect();
        if tok.late {
            positions.reverse();
        }
        self.order(&mut positions);
        let alts = positions.into_iter().map(|k| Alt::Place { t, k }).collect();
        Ok(Expand::Choose(st, alts))
    }

    /// A resource's activity joins its timeline's set (no position: activities may overlap),
    /// inside the horizon (the plan states it, having no sequence to bound it), and is
    /// justified next.
    fn place_activity(&mut self, mut st: State, t: u32) -> Result<Expand, Stop> {
        let tok = &st.toks[t as usize];
        let (tl, start, end) = (tok.tl.index(), tok.start, tok.end);
        let h = Interval::finite(0, self.p.horizon - self.p.origin);
        if !self.require(ORIGIN, start, h)? || !self.require(ORIGIN, end, h)? {
            return Ok(Expand::Fail);
        }
        Rc::make_mut(&mut st.seq[tl]).push(t);
        st.toks[t as usize].placed = true;
        st.resources_safe = false;
        st.agenda.push_front(Flaw::Justify(t));
        Ok(Expand::Next(st))
    }

    /// The resource flaw with the fewest resolvers (module docs, *Resources*), over every
    /// resource timeline; `None` when every resource is safe in every schedule.
    fn resource_flaw(&mut self, st: &mut State) -> Result<Option<Vec<resource::Fix>>, Stop> {
        if st.resources_safe || !self.levels.iter().any(Option::is_some) {
            return Ok(None);
        }
        let mut work = RESOURCE_WORK;
        let mut best: Option<(Vec<resource::Fix>, i64)> = None;
        let mut all: Vec<(usize, Vec<resource::Activity>)> = Vec::new();
        for (tl, lv) in self.levels.iter().enumerate() {
            if lv.is_none() {
                continue;
            }
            let acts: Vec<resource::Activity> = st.seq[tl]
                .iter()
                .filter_map(|&t| {
                    let tok = &st.toks[t as usize];
                    let kind = ActivityKind::of_value(&self.d.values[tok.value].name)?;
                    let var = *tok.args.first()?;
                    let params::Dom::Int { lo, hi } = *st.params.dom(var) else {
                        return None;
                    };
                    Some(resource::Activity {
                        tok: t,
                        kind,
                        var,
                        lo: i64::try_from(lo).ok()?,
                        hi: i64::try_from(hi).ok()?,
                        start: tok.start,
                        end: tok.end,
                    })
                })
                .collect();
            all.push((tl, acts));
        }
        let points: Vec<u32> = all
            .iter()
            .flat_map(|(_, acts)| acts.iter().flat_map(resource::Activity::points))
            .collect();
        let dist = RangeDistances::new(self.rstn.as_ref().unwrap_or(&self.stn), &points)?;
        for (tl, acts) in all {
            let Some((levels, _)) = &self.levels[tl] else {
                continue;
            };
            // The search space's bound: no more added activities than the rules and the
            // problem put there.
            let added = st.added[tl] as usize;
            let bound = added < acts.len().saturating_sub(added);
            let caused = |name: &str| {
                let tlid = TimelineId::from_index(tl);
                self.d.timeline_values(tlid).iter().any(|&v| {
                    self.d.values[v].name == name && self.d.synchronization(tlid, v).is_some()
                })
            };
            let may_add = resource::Addable {
                production: bound && caused("PRODUCTION"),
                consumption: bound && caused("CONSUMPTION"),
            };
            let found = resource::flaw(*levels, &acts, &dist, may_add, &mut work)
                .map_err(|_| Stop::Limit("resource flaw detection work limit"))?;
            if let Some(f) = found {
                if best
                    .as_ref()
                    .is_none_or(|b| (f.0.len(), f.1) < (b.0.len(), b.1))
                {
                    best = Some(f);
                }
            }
        }
        let mut best = best.map(|(fixes, _)| fixes);
        match &mut best {
            Some(b) => {
                self.stats.resource_flaws += 1;
                self.order(b);
            }
            None => st.resources_safe = true,
        }
        Ok(best)
    }

    /// A resource activity's point that a rule makes equal to another token's (`EQUALS`,
    /// `MEETS` and the like) *is* that point in the plan: an activity made by a token happens
    /// when the token's point happens, and if that point is nature's (the end of an
    /// uncontrollable `Charge`), so is the activity's; two distinct points tied by `[0, 0]`
    /// would have the controller execute one at the instant nature executes the other, which
    /// no controller can under the standard semantics. Not when both are nature's (an STNU
    /// point ends one contingent link).
    fn merge_activity_point(&self, st: &mut State, a: u32, b: u32, x: u32, y: u32) {
        let activity = |t: u32| self.levels[st.toks[t as usize].tl.index()].is_some();
        if !activity(a) && !activity(b) {
            return;
        }
        let (rx, ry) = (find(&st.uf, x), find(&st.uf, y));
        let contingent = |r: u32| self.contingents.iter().any(|c| find(&st.uf, c.1) == r);
        if rx != ry && !(contingent(rx) && contingent(ry)) {
            st.uf[rx as usize] = ry;
        }
    }

    /// Apply one resolver of a resource flaw.
    fn resolve(&mut self, st: &mut State, fix: resource::Fix) -> Result<bool, Stop> {
        let point = |end: bool| if end { Point::End } else { Point::Start };
        match fix {
            resource::Fix::Order {
                a,
                a_end,
                b,
                b_end,
                gap,
            } => {
                let (pa, pb) = (point(a_end), point(b_end));
                let bounds = Interval {
                    lb: Bound::Finite(gap),
                    ub: Bound::PosInf,
                };
                let tl = st.toks[a as usize].tl.index();
                self.rels.push(RelRec {
                    a,
                    pa,
                    b,
                    pb,
                    bounds,
                    reason: Rc::clone(&self.levels[tl].as_ref().expect("a resource").1),
                });
                let (x, y) = (
                    point_of(&st.toks[a as usize], pa),
                    point_of(&st.toks[b as usize], pb),
                );
                self.require(x, y, bounds)
            }
            resource::Fix::Amount { var, op, value } => Ok(st
                .params
                .post(ParamConstraint::Linear {
                    terms: smallvec::smallvec![(1, var)],
                    op,
                    rhs: value,
                })
                .is_ok()),
            resource::Fix::Add {
                kind,
                before,
                before_end,
                least,
            } => {
                let tl = st.toks[before as usize].tl;
                let name = match kind {
                    ActivityKind::Production => "PRODUCTION",
                    ActivityKind::Consumption => "CONSUMPTION",
                    ActivityKind::Requirement => "REQUIREMENT",
                };
                let Some(&value) = self
                    .d
                    .timeline_values(tl)
                    .iter()
                    .find(|&&v| self.d.values[v].name == name)
                else {
                    return Ok(false);
                };
                let Some(c) = self.new_token(st, tl, value, None, TokenRole::Planned, None)? else {
                    return Ok(false);
                };
                if !self.within_horizon(st.toks[c as usize].end)? {
                    return Ok(false);
                }
                st.added[tl.index()] += 1;
                st.toks[c as usize].late = true;
                let var = st.toks[c as usize].args[0];
                if st
                    .params
                    .post(ParamConstraint::Linear {
                        terms: smallvec::smallvec![(1, var)],
                        op: domain_lang::ast::CmpOp::Ge,
                        rhs: least,
                    })
                    .is_err()
                {
                    return Ok(false);
                }
                st.agenda.push_front(Flaw::Place(c));
                // Its event at or before the one it serves.
                let c_end = kind == ActivityKind::Production;
                self.resolve(
                    st,
                    resource::Fix::Order {
                        a: c,
                        a_end: c_end,
                        b: before,
                        b_end: before_end,
                        gap: 0,
                    },
                )
            }
        }
    }

    /// Place token `t` at position `k` of its timeline.
    fn place_at(&mut self, st: &mut State, t: u32, k: usize) -> Result<bool, Stop> {
        let (tl, value) = (st.toks[t as usize].tl.index(), st.toks[t as usize].value);
        let (start, end) = (st.toks[t as usize].start, st.toks[t as usize].end);
        let prev = (k > 0).then(|| st.seq[tl][k - 1]);
        let next = (k < st.seq[tl].len()).then(|| st.seq[tl][k]);
        if let Some(a) = prev {
            let a = &st.toks[a as usize];
            let Some(g) = self.gap_lb(a.value, value) else {
                return Ok(false);
            };
            if !self.stn_post(
                a.end,
                start,
                Interval {
                    lb: Bound::Finite(g),
                    ub: Bound::PosInf,
                },
            )? {
                return Ok(false);
            }
        }
        if let Some(b) = next {
            let b = &st.toks[b as usize];
            let Some(g) = self.gap_lb(value, b.value) else {
                return Ok(false);
            };
            if !self.stn_post(
                end,
                b.start,
                Interval {
                    lb: Bound::Finite(g),
                    ub: Bound::PosInf,
                },
            )? {
                return Ok(false);
            }
        }
        Rc::make_mut(&mut st.seq[tl]).insert(k, t);
        if !st.seq[tl].is_empty() && st.seq[tl].len() > 1 {
            let at = k.min(st.joined[tl].len());
            Rc::make_mut(&mut st.joined[tl]).insert(at, false);
        }
        st.toks[t as usize].placed = true;
        st.agenda.push_front(Flaw::Justify(t));
        Ok(true)
    }

    fn justify(&mut self, st: State, t: u32) -> Expand {
        let tok = &st.toks[t as usize];
        // Facts are given, not planned (module docs, *Facts*): only goals and the tokens the
        // search adds are justified.
        if matches!(tok.role, TokenRole::Observation | TokenRole::Fact) {
            return Expand::Next(st);
        }
        let Some(sync) = self.d.synchronization(tok.tl, tok.value) else {
            return Expand::Next(st);
        };
        let mut rules = self.d.synchronizations[sync].rules.clone();
        self.order(&mut rules);
        let alts = rules
            .into_iter()
            .map(|rule| Alt::Rule { t, rule })
            .collect();
        Expand::Choose(st, alts)
    }

    /// Post the rule's constraints that involve only the trigger and `assigned` and that
    /// mention the newest target (or, when `newest` is None, only the trigger).
    fn post_rule(
        &mut self,
        st: &mut State,
        trigger: u32,
        rule: SyncRuleId,
        assigned: &[u32],
        newest: Option<u32>,
    ) -> Result<bool, Stop> {
        let d = self.d;
        let r = &d.sync_rules[rule];
        let tok_of = |x: domain_lang::model::TokenRef| -> Option<u32> {
            match x {
                domain_lang::model::TokenRef::Trigger => Some(trigger),
                domain_lang::model::TokenRef::Target(i) => assigned.get(i as usize).copied(),
            }
        };
        let concerns = |refs: &[domain_lang::model::TokenRef]| -> bool {
            match newest {
                None => refs
                    .iter()
                    .all(|&x| x == domain_lang::model::TokenRef::Trigger),
                Some(k) => {
                    refs.contains(&domain_lang::model::TokenRef::Target(k))
                        && refs.iter().all(|&x| tok_of(x).is_some())
                }
            }
        };
        for c in &r.temporal {
            if !concerns(&[c.from.token, c.to.token]) {
                continue;
            }
            let (a, b) = (
                tok_of(c.from.token).expect("known"),
                tok_of(c.to.token).expect("known"),
            );
            let x = point_of(&st.toks[a as usize], c.from.point);
            let y = point_of(&st.toks[b as usize], c.to.point);
            self.rels.push(RelRec {
                a,
                pa: c.from.point,
                b,
                pb: c.to.point,
                bounds: c.bounds,
                reason: Rc::clone(&self.rule_reasons[rule.index()]),
            });
            if !self.require(x, y, c.bounds)? {
                return Ok(false);
            }
            if c.bounds == Interval::ZERO {
                self.merge_activity_point(st, a, b, x, y);
            }
        }
        for mapped in self.rule_params(st, trigger, rule, assigned, newest) {
            if st.params.post(mapped).is_err() {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The rule's parameter constraints over the trigger and `assigned` that mention the
    /// newest target (or, when `newest` is None, only the trigger), on the tokens' variables.
    fn rule_params(
        &self,
        st: &State,
        trigger: u32,
        rule: SyncRuleId,
        assigned: &[u32],
        newest: Option<u32>,
    ) -> Vec<ParamConstraint<VarId>> {
        use domain_lang::model::TokenRef as R;
        let tok_of = |x: R| -> Option<u32> {
            match x {
                R::Trigger => Some(trigger),
                R::Target(i) => assigned.get(i as usize).copied(),
            }
        };
        let mut out = Vec::new();
        for c in &self.d.sync_rules[rule].params {
            let vars = c.vars();
            let concerns = match newest {
                None => vars.iter().all(|p| p.token == R::Trigger),
                Some(k) => {
                    vars.iter().any(|p| p.token == R::Target(k))
                        && vars.iter().all(|p| tok_of(p.token).is_some())
                }
            };
            if concerns {
                out.push(map_constraint(c, |p: SyncParam| {
                    st.toks[tok_of(p.token).expect("known") as usize].args[p.index as usize]
                }));
            }
        }
        out
    }

    fn target(
        &mut self,
        mut st: State,
        trigger: u32,
        rule: SyncRuleId,
        assigned: Vec<u32>,
        created: Vec<u32>,
    ) -> Result<Expand, Stop> {
        let d = self.d;
        let r = &d.sync_rules[rule];
        let k = assigned.len();
        if k == r.targets.len() {
            // Schedule the new targets that overlap the trigger right away: their placement
            // constraints prune early. Those the rule puts after the trigger's end (its future
            // obligations) wait at the back of the agenda: earliest first.
            let later: Vec<bool> = (0..created.len())
                .map(|i| {
                    let k = assigned
                        .iter()
                        .position(|&a| a == created[i])
                        .expect("assigned");
                    self.after_trigger(rule, k as u32)
                })
                .collect();
            let late = st.toks[trigger as usize].late;
            for &c in &created {
                st.toks[c as usize].late = late;
            }
            for (i, &c) in created.iter().enumerate().rev() {
                if !later[i] {
                    st.agenda.push_front(Flaw::Place(c));
                }
            }
            for (i, &c) in created.iter().enumerate() {
                if later[i] {
                    st.agenda.push_back(Flaw::Place(c));
                }
            }
            return Ok(Expand::Next(st));
        }
        let tg = r.targets[k].clone();
        let mut cands: Vec<u32> = Vec::new();
        if tg.mode != TargetMode::New {
            cands = (0..st.toks.len() as u32)
                .filter(|&j| {
                    let tok = &st.toks[j as usize];
                    // Nature's fillers promise nothing of their values (module docs,
                    // *Observations*): no rule relies on them.
                    let filler = tok.role == TokenRole::Observation && tok.label.is_none();
                    j != trigger
                        && !assigned.contains(&j)
                        && tok.tl == tg.timeline
                        && tok.value == tg.value
                        && !filler
                })
                .filter(|&j| {
                    // Skip the candidates whose parameters surely clash (no branch to clone).
                    let mut now = assigned.clone();
                    now.push(j);
                    !self
                        .rule_params(&st, trigger, rule, &now, Some(k as u32))
                        .iter()
                        .any(|c| st.params.refutes(c))
                })
                .collect();
            // Earliest first (one shortest-path pass: only when there is something to order).
            if cands.len() > 1 {
                let earliest = self
                    .stn
                    .earliest(temporal::TimePointId(ORIGIN))
                    .map_err(|e| Stop::Error(PlanningError::Temporal(e.to_string())))?;
                cands.sort_by_key(|&j| {
                    earliest[st.toks[j as usize].start as usize].unwrap_or(i64::MIN)
                });
            }
            self.order(&mut cands);
        }
        let mut options: Vec<Option<u32>> = cands.into_iter().map(Some).collect();
        if tg.mode != TargetMode::Unify && !d.timelines[tg.timeline].external {
            options.push(None);
        }
        let alts = options
            .into_iter()
            .map(|with| Alt::Target {
                trigger,
                rule,
                assigned: assigned.clone(),
                created: created.clone(),
                with,
            })
            .collect();
        Ok(Expand::Choose(st, alts))
    }

    /// The rule's next target is `with` (a new token when `None`).
    fn assign_target(
        &mut self,
        st: &mut State,
        trigger: u32,
        rule: SyncRuleId,
        mut assigned: Vec<u32>,
        mut created: Vec<u32>,
        with: Option<u32>,
    ) -> Result<bool, Stop> {
        let k = assigned.len();
        let tg = &self.d.sync_rules[rule].targets[k];
        let c = match with {
            Some(c) => c,
            None => {
                let Some(c) =
                    self.new_token(st, tg.timeline, tg.value, None, TokenRole::Planned, None)?
                else {
                    return Ok(false);
                };
                if !self.within_horizon(st.toks[c as usize].end)? {
                    return Ok(false);
                }
                created.push(c);
                c
            }
        };
        assigned.push(c);
        if !self.post_rule(st, trigger, rule, &assigned, Some(k as u32))? {
            return Ok(false);
        }
        st.agenda.push_front(Flaw::Target {
            trigger,
            rule,
            assigned,
            created,
        });
        Ok(true)
    }

    /// Whether the rule makes its target `k` start at or after the trigger's end.
    fn after_trigger(&self, rule: SyncRuleId, k: u32) -> bool {
        use domain_lang::model::TokenRef as R;
        self.d.sync_rules[rule].temporal.iter().any(|c| {
            c.from.token == R::Trigger
                && c.from.point == Point::End
                && c.to.token == R::Target(k)
                && c.to.point == Point::Start
                && c.bounds.lb >= Bound::ZERO
        })
    }

    /// An inner gap between two placed tokens whose completion is unique in the value graph
    /// and whose fillers trigger synchronizations.
    fn forced_gap(&mut self, st: &State) -> Option<(usize, Gap)> {
        for tl in 0..st.seq.len() {
            let tlid = TimelineId::from_index(tl);
            if self.d.timelines[tlid].external || self.levels[tl].is_some() {
                continue;
            }
            for k in 0..st.joined[tl].len() {
                if st.joined[tl][k] {
                    continue;
                }
                let (a, b) = (
                    st.toks[st.seq[tl][k] as usize].value,
                    st.toks[st.seq[tl][k + 1] as usize].value,
                );
                if self.forced(tlid, a, b) {
                    return Some((tl, Gap::Inner(k)));
                }
            }
        }
        None
    }

    fn forced(&mut self, tl: TimelineId, a: ValueId, b: ValueId) -> bool {
        if let Some(&f) = self.forced_pairs.get(&(a, b)) {
            return f;
        }
        let paths = self.paths(tl, Some(a), Some(b));
        let f = paths.len() == 1
            && paths[0]
                .iter()
                .any(|&v| self.d.synchronization(tl, v).is_some());
        self.forced_pairs.insert((a, b), f);
        f
    }

    fn first_gap(&self, st: &State) -> Option<(usize, Gap)> {
        for tl in 0..st.seq.len() {
            if self.d.timelines[TimelineId::from_index(tl)].external || self.levels[tl].is_some() {
                continue;
            }
            // Open heads and tails (module docs, *Timeline coverage*): an empty timeline
            // stays empty; the first and last tokens are only bounded by the horizon.
            if st.seq[tl].is_empty() {
                if self.opts.complete_timelines {
                    return Some((tl, Gap::Empty));
                }
                continue;
            }
            if !st.start_closed[tl] {
                return Some((tl, Gap::Origin));
            }
            if let Some(k) = st.joined[tl].iter().position(|j| !j) {
                return Some((tl, Gap::Inner(k)));
            }
            if !st.end_closed[tl] {
                return Some((tl, Gap::Horizon));
            }
        }
        None
    }

    /// Interior value paths (shortest first, distinct interior values) of length
    /// 0..=[`Options::max_gap_path`] from `from` to `to` (`None`: any value at that end); when
    /// there is none that short, the shortest ones there are (PLATINUm's gap completion of
    /// 2016-17, `StateVariable.getPaths`, took every acyclic path whatever its length, and its
    /// assembly domains need eleven fillers between `Set` and `CoverPlacement`; longer paths
    /// than the shortest would multiply the branches of every gap without such a need).
    fn paths(
        &self,
        tl: TimelineId,
        from: Option<ValueId>,
        to: Option<ValueId>,
    ) -> Vec<Vec<ValueId>> {
        let d = self.d;
        let values = d.timeline_values(tl);
        let succ = |v: ValueId| {
            d.values[v]
                .transitions
                .iter()
                .map(|t| t.to)
                .collect::<Vec<_>>()
        };
        let allowed = |a: Option<ValueId>, b: ValueId| a.is_none_or(|a| succ(a).contains(&b));
        let mut out = Vec::new();
        let mut frontier: Vec<Vec<ValueId>> = vec![Vec::new()];
        for len in 0..=values.len() {
            if (len > self.opts.max_gap_path && !out.is_empty()) || frontier.is_empty() {
                break;
            }
            for path in &frontier {
                let last = path.last().copied().or(from);
                let ends_ok = match to {
                    Some(b) => {
                        if path.is_empty() && from.is_none() {
                            true
                        } else {
                            last.is_none_or(|l| allowed(Some(l), b))
                        }
                    }
                    None => !path.is_empty() || from.is_some(),
                };
                if ends_ok && (len > 0 || from.is_some() || to.is_some()) {
                    out.push(path.clone());
                }
            }
            let mut next = Vec::new();
            for path in &frontier {
                let last = path.last().copied().or(from);
                for &v in values {
                    if path.contains(&v) || !allowed(last, v) {
                        continue;
                    }
                    let mut p = path.clone();
                    p.push(v);
                    next.push(p);
                }
            }
            frontier = next;
        }
        out
    }

    fn complete_gap(&mut self, st: State, (tl, gap): (usize, Gap)) -> Expand {
        if !self.opts.complete_timelines && matches!(gap, Gap::Origin | Gap::Horizon) {
            return Expand::Choose(st, vec![Alt::Open { tl, gap }]);
        }
        let tlid = TimelineId::from_index(tl);
        let (from, to) = match gap {
            Gap::Empty => (None, None),
            Gap::Origin => (None, Some(st.toks[st.seq[tl][0] as usize].value)),
            Gap::Inner(k) => (
                Some(st.toks[st.seq[tl][k] as usize].value),
                Some(st.toks[st.seq[tl][k + 1] as usize].value),
            ),
            Gap::Horizon => (
                Some(st.toks[*st.seq[tl].last().expect("non-empty") as usize].value),
                None,
            ),
        };
        let mut paths = self.paths(tlid, from, to);
        // Fillers are plain values: a filler that triggers a synchronization would pull in a
        // whole subplan nobody asked for; such paths are kept only when they are the only way.
        if paths.len() > 1 {
            let d = self.d;
            paths.retain(|p| p.iter().all(|&v| d.synchronization(tlid, v).is_none()));
        }
        if matches!(gap, Gap::Horizon | Gap::Empty) {
            // A timeline should not end on nature's choice: it must surely reach the horizon.
            let d = self.d;
            let last_unc = |p: &Vec<ValueId>| {
                p.last()
                    .copied()
                    .or(from)
                    .is_some_and(|v| d.values[v].controllability == MCtl::Uncontrollable)
            };
            paths.sort_by_key(|p| (last_unc(p), p.len()));
        }
        self.order(&mut paths);
        let alts = paths
            .into_iter()
            .map(|path| Alt::Fill { tl, gap, path })
            .collect();
        Expand::Choose(st, alts)
    }

    /// Close the head (`Gap::Origin`) or tail (`Gap::Horizon`) of timeline `tl` without a
    /// filler: its first start (last end) is stated inside the horizon, which implies the
    /// bound for every other token of the timeline (module docs, *Timeline coverage*).
    fn leave_open(&mut self, st: &mut State, tl: usize, gap: Gap) -> Result<bool, Stop> {
        let h = self.p.horizon - self.p.origin;
        let point = match gap {
            Gap::Origin => st.toks[st.seq[tl][0] as usize].start,
            Gap::Horizon => match st.seq[tl].last() {
                Some(&t) => st.toks[t as usize].end,
                None => return Ok(true),
            },
            Gap::Empty | Gap::Inner(_) => {
                return Err(Stop::Error(PlanningError::Internal(
                    "only a timeline's head or tail stays open".into(),
                )))
            }
        };
        if !self.require(ORIGIN, point, Interval::finite(0, h))? {
            return Ok(false);
        }
        match gap {
            Gap::Origin => st.start_closed[tl] = true,
            _ => st.end_closed[tl] = true,
        }
        Ok(true)
    }

    /// Insert `path` fillers into the gap and join everything.
    fn fill(
        &mut self,
        st: &mut State,
        tl: usize,
        gap: Gap,
        path: &[ValueId],
    ) -> Result<bool, Stop> {
        let tlid = TimelineId::from_index(tl);
        let h = self.p.horizon - self.p.origin;
        let left: Option<u32> = match gap {
            Gap::Inner(k) => Some(st.seq[tl][k]),
            Gap::Horizon => st.seq[tl].last().copied(),
            _ => None,
        };
        let right: Option<u32> = match gap {
            Gap::Inner(k) => Some(st.seq[tl][k + 1]),
            Gap::Origin => Some(st.seq[tl][0]),
            _ => None,
        };
        // Chain: left, fillers…, right.
        let mut chain: Vec<u32> = Vec::new();
        let mut prev_end = left.map(|a| st.toks[a as usize].end);
        for &v in path {
            let start = prev_end;
            let Some(f) = self.new_token(st, tlid, v, None, TokenRole::Planned, start)? else {
                return Ok(false);
            };
            st.toks[f as usize].placed = true;
            if start.is_none()
                && !self.require(ORIGIN, st.toks[f as usize].start, Interval::ZERO)?
            {
                return Ok(false);
            }
            prev_end = Some(st.toks[f as usize].end);
            chain.push(f);
        }
        // Fillers' synchronizations right away (fail first): they tie timelines together.
        for &f in chain.iter().rev() {
            st.agenda.push_front(Flaw::Justify(f));
        }
        // Transition constraints along left → fillers → right.
        let mut seqs: Vec<u32> = Vec::new();
        seqs.extend(left);
        seqs.extend(chain.iter().copied());
        seqs.extend(right);
        for w in seqs.windows(2) {
            if !self.transition(st, w[0], w[1]) {
                return Ok(false);
            }
        }
        // Join the last of (left, fillers) with right, or with the origin/horizon.
        match right {
            Some(b) => {
                let bs = st.toks[b as usize].start;
                match prev_end {
                    Some(e) => {
                        st.uf[bs as usize] = find(&st.uf, e);
                        if !self.stn_post(e, bs, Interval::ZERO)? {
                            return Ok(false);
                        }
                    }
                    None => {
                        if !self.require(ORIGIN, bs, Interval::ZERO)? {
                            return Ok(false);
                        }
                    }
                }
            }
            None => {
                let e = prev_end.expect("a horizon or empty gap has a token");
                // The plan states the horizon once per timeline: the covering filler starts
                // inside it (every earlier token then ends inside it too), or, without a
                // filler, the committed last token ends exactly at it.
                let last_ends = match chain.last() {
                    Some(&f) => {
                        if !self.require(
                            ORIGIN,
                            st.toks[f as usize].start,
                            Interval::finite(0, h),
                        )? {
                            return Ok(false);
                        }
                        Interval {
                            lb: Bound::Finite(h),
                            ub: Bound::PosInf,
                        }
                    }
                    None => Interval::finite(h, h),
                };
                if !self.require(ORIGIN, e, last_ends)? {
                    return Ok(false);
                }
            }
        }
        // Update the sequence.
        match gap {
            Gap::Empty => {
                st.joined[tl] = Rc::new(vec![true; chain.len().saturating_sub(1)]);
                st.seq[tl] = Rc::new(chain.clone());
                st.start_closed[tl] = true;
                st.end_closed[tl] = true;
            }
            Gap::Origin => {
                let n = chain.len();
                for (i, f) in chain.iter().enumerate() {
                    Rc::make_mut(&mut st.seq[tl]).insert(i, *f);
                }
                for _ in 0..n {
                    Rc::make_mut(&mut st.joined[tl]).insert(0, true);
                }
                st.start_closed[tl] = true;
            }
            Gap::Inner(k) => {
                Rc::make_mut(&mut st.joined[tl])[k] = true;
                for (i, f) in chain.iter().enumerate() {
                    Rc::make_mut(&mut st.seq[tl]).insert(k + 1 + i, *f);
                    Rc::make_mut(&mut st.joined[tl]).insert(k + 1 + i, true);
                }
            }
            Gap::Horizon => {
                for f in &chain {
                    Rc::make_mut(&mut st.seq[tl]).push(*f);
                    Rc::make_mut(&mut st.joined[tl]).push(true);
                }
                st.end_closed[tl] = true;
            }
        }
        Ok(true)
    }

    /// Post the parameter constraints of the transition `a → b` (which must be allowed).
    fn transition(&mut self, st: &mut State, a: u32, b: u32) -> bool {
        let d = self.d;
        let (va, vb) = (st.toks[a as usize].value, st.toks[b as usize].value);
        let Some(tr) = d.values[va].transitions.iter().find(|t| t.to == vb) else {
            return false;
        };
        let (aa, ba) = (
            st.toks[a as usize].args.clone(),
            st.toks[b as usize].args.clone(),
        );
        for c in &tr.constraints {
            let mapped = map_constraint(c, |p: TransitionParam| match p {
                TransitionParam::From(i) => aa[i as usize],
                TransitionParam::To(i) => ba[i as usize],
            });
            if st.params.post(mapped).is_err() {
                return false;
            }
        }
        true
    }

    fn leaf(&mut self, st: State) -> Result<Option<(Plan, bool)>, Stop> {
        let mut budget = 10_000usize;
        let Some(ground) = st.params.ground(&mut budget) else {
            return Ok(None);
        };
        let plan = self.extract(&st, &ground)?;
        self.stats.dc_checks += 1;
        let stnu = plan
            .to_stnu()
            .map_err(|e| Stop::Error(PlanningError::Temporal(e)))?;
        let dc = match stnu {
            // The verdict alone: the conflict (Morris's bookkeeping) would be thrown away.
            Some(net) => temporal::is_dc(&net, temporal::Algorithm::Rul, self.opts.semantics)
                .map_err(|e| Stop::Error(PlanningError::Temporal(e.to_string())))?,
            None => false,
        };
        if dc || self.opts.allow_non_dc {
            return Ok(Some((plan, dc)));
        }
        self.stats.dc_failures += 1;
        self.non_dc_candidate = true;
        Ok(None)
    }

    fn extract(&self, st: &State, ground: &Params) -> Result<Plan, Stop> {
        let d = self.d;
        let mut plan = Plan::new(self.p.origin, self.p.horizon);
        plan.domain = Some(d.name.clone());
        plan.problem = Some(self.p.name.clone());
        plan.complete_timelines = self.opts.complete_timelines;
        // Representatives → plan time points, origin first, then in token order.
        let mut map: Vec<Option<u32>> = vec![None; st.n_points as usize];
        map[ORIGIN as usize] = Some(0);
        let mut order: Vec<usize> = (0..d.timelines.len())
            .filter(|&t| !d.timelines[TimelineId::from_index(t)].external)
            .collect();
        order.extend(
            (0..d.timelines.len()).filter(|&t| d.timelines[TimelineId::from_index(t)].external),
        );
        // A resource's activities in the order of their earliest starts (then as made).
        let mut seqs: Vec<Rc<Vec<u32>>> = st.seq.clone();
        if self.levels.iter().any(Option::is_some) {
            let earliest = self
                .stn
                .earliest(temporal::TimePointId(ORIGIN))
                .map_err(|e| Stop::Error(PlanningError::Temporal(e.to_string())))?;
            for (tl, lv) in self.levels.iter().enumerate() {
                if lv.is_some() {
                    Rc::make_mut(&mut seqs[tl]).sort_by_key(|&t| {
                        (
                            earliest[st.toks[t as usize].start as usize].unwrap_or(i64::MIN),
                            t,
                        )
                    });
                }
            }
        }
        let mut tok_id: Vec<Option<u32>> = vec![None; st.toks.len()];
        let mut next_tok = 0u32;
        for &tl in &order {
            for &t in seqs[tl].iter() {
                tok_id[t as usize] = Some(next_tok);
                next_tok += 1;
            }
        }
        let contingent_ends: Vec<u32> =
            self.contingents.iter().map(|c| find(&st.uf, c.1)).collect();
        let mut point = |p: u32, name: String, plan: &mut Plan| -> TimePointId {
            let r = find(&st.uf, p);
            if let Some(i) = map[r as usize] {
                return TimePointId(i);
            }
            let i = plan.network.time_points.len() as u32;
            plan.network.time_points.push(TimePoint {
                name,
                contingent: contingent_ends.contains(&r),
            });
            map[r as usize] = Some(i);
            TimePointId(i)
        };
        for &tl in &order {
            let tlid = TimelineId::from_index(tl);
            let name = d.timeline_name(tlid);
            for (k, &t) in seqs[tl].iter().enumerate() {
                let tok = &st.toks[t as usize];
                point(tok.start, format!("{name}#{k}.start"), &mut plan);
                point(tok.end, format!("{name}#{k}.end"), &mut plan);
            }
        }
        let tp = |p: u32| {
            TimePointId(map[find(&st.uf, p) as usize].expect("every used point is mapped"))
        };
        for &(x, y, b) in &self.links {
            let (x, y) = (tp(x), tp(y));
            if x == y && b.contains(Bound::ZERO) {
                continue;
            }
            let link = RequirementLink {
                from: x,
                to: y,
                bounds: b,
            };
            if !plan.network.requirements.contains(&link) {
                plan.network.requirements.push(link);
            }
        }
        for &(a, c, b) in &self.contingents {
            plan.network.contingents.push(ContingentLink {
                activation: tp(a),
                contingent: tp(c),
                bounds: b,
            });
        }
        for &tl in &order {
            let tlid = TimelineId::from_index(tl);
            let dt = &d.timelines[tlid];
            let mut tokens = Vec::new();
            for &t in seqs[tl].iter() {
                let tok = &st.toks[t as usize];
                let v = &d.values[tok.value];
                let (s, e) = (tp(tok.start), tp(tok.end));
                let parameters = tok
                    .args
                    .iter()
                    .map(|&a| match ground.dom(a).value() {
                        Some(MParam::Number(n)) => ParamValue::Int(n),
                        Some(MParam::Symbol(sy)) => ParamValue::Sym(d.symbols[sy].name.clone()),
                        None => unreachable!("grounded"),
                    })
                    .collect();
                tokens.push(Token {
                    id: TokenId(tok_id[t as usize].expect("sequenced")),
                    value: v.name.clone(),
                    parameters,
                    controllability: if dt.external || v.controllability == MCtl::Uncontrollable {
                        Controllability::Uncontrollable
                    } else {
                        Controllability::Controllable
                    },
                    role: tok.role,
                    label: tok.label.as_deref().map(str::to_owned),
                    start: s,
                    end: e,
                    // Set from the finished network below.
                    start_window: Interval::ANY,
                    end_window: Interval::ANY,
                    duration: Interval::ANY,
                });
            }
            plan.timelines.push(Timeline {
                component: d.components[dt.component].name.clone(),
                name: dt.name.clone(),
                external: dt.external,
                resource: self.levels[tl].as_ref().map(|(lv, _)| {
                    if lv.renewable {
                        Resource::Renewable { capacity: lv.max }
                    } else {
                        Resource::Consumable {
                            min: lv.min,
                            max: lv.max,
                            initial: lv.initial,
                        }
                    }
                }),
                tokens,
            });
        }
        for r in &self.rels {
            let (Some(a), Some(b)) = (tok_id[r.a as usize], tok_id[r.b as usize]) else {
                continue;
            };
            let ep = |p: Point| match p {
                Point::Start => Endpoint::Start,
                Point::End => Endpoint::End,
            };
            plan.relations.push(Relation {
                from: TokenRef::Token(TokenId(a)),
                from_point: ep(r.pa),
                to: TokenRef::Token(TokenId(b)),
                to_point: ep(r.pb),
                bounds: r.bounds,
                reason: r.reason.to_string(),
            });
        }
        plan.refresh_windows()
            .map_err(|e| Stop::Error(PlanningError::Temporal(format!("extracted network: {e}"))))?;
        Ok(plan)
    }
}

/// What a node leads to.
enum Expand {
    /// The flaw needed no choice: go on with the state.
    Next(State),
    /// Resolvers to try in order, each on a copy of the state.
    Choose(State, Vec<Alt>),
    /// A plan.
    Found(Plan, bool),
    /// A dead end.
    Fail,
}

/// One resolver of a choice point.
enum Alt {
    /// Place token `t` at position `k` of its timeline.
    Place { t: u32, k: usize },
    /// Apply synchronization rule `rule` to token `t`.
    Rule { t: u32, rule: SyncRuleId },
    /// The next target of a rule being applied: an existing token, or a new one (`None`).
    Target {
        trigger: u32,
        rule: SyncRuleId,
        assigned: Vec<u32>,
        created: Vec<u32>,
        with: Option<u32>,
    },
    /// Complete a gap with these filler values.
    Fill {
        tl: usize,
        gap: Gap,
        path: Vec<ValueId>,
    },
    /// Leave a timeline's head or tail open (the default rule).
    Open { tl: usize, gap: Gap },
    /// Resolve a resource flaw.
    Resource(resource::Fix),
}

/// A choice point on the search stack.
struct Frame {
    /// Its node's state, for the alternatives left (taken by the last one).
    st: Option<State>,
    /// The alternatives left, the next one last.
    alts: Vec<Alt>,
    /// The plan logs' lengths before the alternative being tried (its STN level is open).
    trail: Option<(usize, usize, usize)>,
}

#[derive(Clone, Copy, Debug)]
enum Gap {
    Empty,
    Origin,
    Inner(usize),
    Horizon,
}

fn point_of(t: &Tok, p: Point) -> u32 {
    match p {
        Point::Start => t.start,
        Point::End => t.end,
    }
}

fn map_constraint<P: Copy, Q>(c: &ParamConstraint<P>, f: impl Fn(P) -> Q) -> ParamConstraint<Q> {
    use domain_lang::model::EnumOperand;
    match c {
        ParamConstraint::Linear { terms, op, rhs } => ParamConstraint::Linear {
            terms: terms.iter().map(|&(k, p)| (k, f(p))).collect(),
            op: *op,
            rhs: *rhs,
        },
        ParamConstraint::Enum { lhs, equal, rhs } => ParamConstraint::Enum {
            lhs: f(*lhs),
            equal: *equal,
            rhs: match rhs {
                EnumOperand::Symbol(s) => EnumOperand::Symbol(*s),
                EnumOperand::Var(p) => EnumOperand::Var(f(*p)),
            },
        },
    }
}
