//! Resource timelines: their structure, and every resource bound over every schedule of the
//! plan's network, decided exactly.
//!
//! The semantics is the one of [`crate::plan::Resource`]: a renewable's `REQUIREMENT(a)` holds
//! `a` units over its token's half-open interval `[start, end)` and at most `capacity` units
//! are held at once; a consumable's level starts at `initial`, `CONSUMPTION(a)` takes `a` at its
//! token's start, `PRODUCTION(a)` adds `a` at its token's end, and the level after all the
//! events of an instant lies in `[min, max]`; this for every schedule the network allows, its
//! contingent links read as the ranges nature stays in.
//!
//! **Structure.** A resource's timeline holds activities, which may overlap and leave gaps:
//! the state variable's sequence rules (successions, shared points, coverage) do not apply to
//! it. Instead the validator requires that a plan timeline is a resource exactly when its
//! domain component is one, with the bounds the domain declares (`capacity`; `min`, `max` and
//! `initial`, which is `max` in PLATINUm's two-number form:
//! `domain_lang::model::ComponentKind::resource_levels`); that every token's value is an
//! activity of that kind of resource (`REQUIREMENT` on a renewable, `CONSUMPTION` or
//! `PRODUCTION` on a consumable) with an integer amount, or a range of them, inside
//! `[0, capacity]` or `[0, max − min]`; and that every activity starts and ends inside the
//! horizon in every schedule. Values, parameters, durations, controllability and
//! synchronizations are checked as for every token.
//!
//! **Levels are cuts.** Read each activity as events on its time points: for a renewable's
//! usage `+a` at a requirement's start and `−a` at its end; for a consumable's level `−a` at a
//! consumption's start and `+a` at a production's end. In a schedule `σ`, the usage or level
//! after every event of instant `t` is the initial one plus the events of the points
//! `P(σ, t) = {x : σ(x) ≤ t}` (a requirement counts exactly when `start ≤ t < end`). Call a set
//! `S` of event points *closed* when it holds the origin and every point the network puts at
//! or before one of its members: `y ∈ S` whenever `x ∈ S` and `d(x, y) ≤ 0`, with `d` the
//! network's shortest-path distances (so `y − x ≤ 0` in every schedule).
//! - Every `P(σ, t)` with `t` at or after the origin is closed: `σ(y) ≤ σ(x) ≤ t`.
//! - Every closed `S` is some `P(σ, t)`. Add a point `t` and the constraints `x ≤ t` for
//!   `x ∈ S`, `t < y` for the other event points `y`. A cycle through `t` once reads
//!   `t → x ⇝ y → t`: weight `d(x, y)` with one strict edge, so it is harmless exactly when
//!   `d(x, y) > 0`; a cycle through `t` several times is a sum of such, and one avoiding `t` is
//!   the network's. The system is consistent exactly when `S` is closed. The data are integers,
//!   so `d(x, y) > 0` is `d(x, y) ≥ 1`, which is also the consistency of `t ≤ y − 1`: dense and
//!   integer time have the same cuts.
//!
//! So the extreme usage or level over all schedules and all instants is the extreme weight of
//! a closed set: the validator is **exact** (for bound amounts), for both kinds, not merely
//! sufficient. For a renewable this agrees with the "may overlap" reading: requirements that
//! may overlap two by two (`d(start_i, end_j) > 0` for every `i`, `j` of the set, `i = j`
//! included) all overlap in one schedule, since every cycle of the strict system
//! `start_i < end_j` is a sum of segments `end_j → start_i ⇝ end_k`, each weighing at least
//! `d(start_i, end_k) > 0`. The cliques of that relation are exactly the sets of requirements
//! that some schedule holds at one instant (no "chain of windows" of three pairwise
//! overlapping requirements escapes it; `planner/tests/validate_resources.rs` has both cases),
//! and the cut finds the heaviest of them without enumerating cliques. The heaviest closed set
//! is a maximum-weight closure, a minimum cut (Picard 1976; the resource envelope of
//! Muscettola 2002), found here with Dinic's maximum flow over the `k` event points and their
//! `O(k²)` precedence arcs `x → y` for `d(x, y) ≤ 0`: polynomial, with no search and no "not
//! proven" outcome in theory.
//!
//! **Witness.** A cut that breaks a bound is checked on its own before it is reported: its
//! weight is summed again from its points, and its closedness, which is exactly the
//! consistency of the system above, is checked pair by pair. Its instants are that system's
//! window of `t`: from the latest earliest time of a point of `S` (the origin among them) up to,
//! excluded, the earliest latest time of a point outside it (`+inf` when there is none). A
//! flagged envelope whose cut fails these checks (which the argument above rules out, unless
//! the code is wrong) is [`super::ViolationKind::ResourceNotProven`]: rejected all the same.
//!
//! **Open amounts** (`[lo, hi]`, a parameter not yet bound) are read at their worst end for
//! each bound: a requirement at `hi` (both its events), and for the least level a consumption
//! at `hi` and a production at `lo`, for the greatest level the reverse. Exact for bound
//! amounts; for open ones sufficient (two open amounts tied by a parameter constraint are read
//! as independent).
//!
//! **The origin** is in every closed set: levels are watched from the origin on, after the
//! events forced there. An initial level outside `[min, max]` is therefore a violation at the
//! origin unless the events at the origin bring it back (the domain's lowering already refuses
//! such a declaration).
//!
//! The distances are the validator's own (`Distances`), never the search's.

use std::collections::HashMap;
use std::fmt;

use domain_lang::model::ComponentKind;
use serde::Serialize;

use super::{Checker, Violation, ViolationKind};
use crate::plan::{ActivityKind, Resource, TimePointId, Timeline, Token, TokenId};
use crate::time::{Bound, Interval, PlanBound, PlanInterval};

/// Which bound of a resource a violation breaks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ResourceBound {
    /// A renewable's capacity: the units its requirements hold at once.
    Capacity,
    /// A consumable's least level.
    Min,
    /// A consumable's greatest level.
    Max,
}

/// One activity counted in a resource violation.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ActivityRef {
    /// The activity's token.
    pub token: TokenId,
    /// Its value (`REQUIREMENT`, `CONSUMPTION`, `PRODUCTION`).
    pub value: String,
    /// The amount counted: the token's amount, the worst end of an open one.
    pub amount: i64,
    /// The problem's label, when it has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
}

/// A resource bound broken in some schedule of the network: the witness of a
/// [`ViolationKind::Resource`].
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ResourceViolation {
    /// The resource's timeline, `Component.timeline`.
    pub timeline: String,
    /// The bound broken.
    pub bound: ResourceBound,
    /// Its value: the capacity, the least or the greatest level.
    pub limit: i64,
    /// The units held (renewable) or the level (consumable) reached.
    pub level: i64,
    /// The activities that make up `level` (for a renewable, those holding units then; for a
    /// consumable, the events applied by then that move the level). Empty: the initial level.
    pub activities: Vec<ActivityRef>,
    /// The first instant (absolute) of the witness schedules' window where the bound is broken.
    pub from: PlanBound,
    /// The end of that window, excluded: the earliest instant an activity left out may come.
    pub until: PlanBound,
}

impl fmt::Display for ResourceViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.bound {
            ResourceBound::Capacity => format!(
                "{} units held at once, above the capacity {}",
                self.level, self.limit
            ),
            ResourceBound::Min => {
                format!("level {} below the least level {}", self.level, self.limit)
            }
            ResourceBound::Max => format!(
                "level {} above the greatest level {}",
                self.level, self.limit
            ),
        };
        write!(
            f,
            "{}: {what} at an instant in [{}, {}) of some schedule",
            self.timeline, self.from, self.until
        )?;
        if self.activities.is_empty() {
            return write!(f, " (the initial level)");
        }
        let shown: Vec<String> = self
            .activities
            .iter()
            .map(|a| {
                let label = a
                    .label
                    .as_deref()
                    .map(|l| format!(" {l}"))
                    .unwrap_or_default();
                format!("{}({}) #{}{label}", a.value, a.amount, a.token.0)
            })
            .collect();
        write!(f, ", by {}", shown.join(", "))
    }
}

/// One well-formed activity of a resource timeline.
struct Act<'p> {
    token: &'p Token,
    kind: ActivityKind,
    lo: i64,
    hi: i64,
}

/// What one pass over a resource watches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Watch {
    /// A renewable's usage, against its capacity.
    Usage,
    /// How far a consumable's level falls, against its least level.
    Drop,
    /// How far it rises, against its greatest level.
    Gain,
}

impl Watch {
    /// The amount counted for `a` and its events `(point, weight)`: the weight of a point is
    /// what this pass maximises.
    fn events(self, a: &Act) -> (i64, Vec<(TimePointId, i128)>) {
        let (t, lo, hi) = (a.token, i128::from(a.lo), i128::from(a.hi));
        match (self, a.kind) {
            (Watch::Usage, ActivityKind::Requirement) => (a.hi, vec![(t.start, hi), (t.end, -hi)]),
            (Watch::Drop, ActivityKind::Consumption) => (a.hi, vec![(t.start, hi)]),
            (Watch::Drop, ActivityKind::Production) => (a.lo, vec![(t.end, -lo)]),
            (Watch::Gain, ActivityKind::Production) => (a.hi, vec![(t.end, hi)]),
            (Watch::Gain, ActivityKind::Consumption) => (a.lo, vec![(t.start, -lo)]),
            _ => (0, Vec::new()),
        }
    }

    fn bound(self) -> ResourceBound {
        match self {
            Watch::Usage => ResourceBound::Capacity,
            Watch::Drop => ResourceBound::Min,
            Watch::Gain => ResourceBound::Max,
        }
    }

    /// The usage or level reached when the heaviest closed set weighs `w`.
    fn level(self, initial: i128, w: i128) -> i128 {
        match self {
            Watch::Usage => w,
            Watch::Drop => initial - w,
            Watch::Gain => initial + w,
        }
    }

    fn breaks(self, level: i128, limit: i128) -> bool {
        match self {
            Watch::Usage | Watch::Gain => level > limit,
            Watch::Drop => level < limit,
        }
    }
}

/// The resource a domain component declares, with PLATINUm's defaults resolved.
fn declared(kind: ComponentKind) -> Option<Resource> {
    let (min, max, initial) = kind.resource_levels()?;
    Some(match kind {
        ComponentKind::RenewableResource { capacity } => Resource::Renewable { capacity },
        _ => Resource::Consumable { min, max, initial },
    })
}

fn describe(r: Option<Resource>) -> String {
    match r {
        None => "a state variable".into(),
        Some(Resource::Renewable { capacity }) => format!("a renewable resource ({capacity})"),
        Some(Resource::Consumable { min, max, initial }) => {
            format!("a consumable resource (min {min}, max {max}, initial {initial})")
        }
    }
}

fn saturate(v: i128) -> i64 {
    i64::try_from(v).unwrap_or(if v < 0 { i64::MIN } else { i64::MAX })
}

impl Checker<'_> {
    /// Every resource timeline: its declaration, its activities, its bounds.
    pub(super) fn resources(&mut self) {
        let plan = self.plan;
        for (ti, tl) in plan.timelines.iter().enumerate() {
            let Some(dtl) = self.tl_of[ti] else { continue };
            let kind = self.domain.component_types[self.domain.timeline_type(dtl)].kind;
            let want = declared(kind);
            let res = match (tl.resource, want) {
                (None, None) => continue,
                (Some(r), Some(w)) if r == w => r,
                (got, _) => {
                    self.push(
                        ViolationKind::Timeline,
                        None,
                        Some(tl.qualified_name()),
                        format!(
                            "the plan reads timeline {} as {}, the domain declares {}",
                            tl.qualified_name(),
                            describe(got),
                            describe(want)
                        ),
                    );
                    continue;
                }
            };
            let acts = self.activities(tl, res);
            match res {
                Resource::Renewable { capacity } => {
                    self.watch(tl, &acts, Watch::Usage, 0, capacity);
                }
                Resource::Consumable { min, max, initial } => {
                    self.watch(tl, &acts, Watch::Drop, initial, min);
                    self.watch(tl, &acts, Watch::Gain, initial, max);
                }
            }
        }
    }

    /// The activities of a resource timeline whose kind and amount fit the resource; the others
    /// are reported (and left out of the bounds, the plan being rejected already).
    fn activities<'p>(&mut self, tl: &'p Timeline, res: Resource) -> Vec<Act<'p>> {
        let (allowed, limit, what): (&[ActivityKind], i64, &str) = match res {
            Resource::Renewable { capacity } => (
                &[ActivityKind::Requirement],
                capacity,
                "a renewable resource's activities are REQUIREMENT",
            ),
            Resource::Consumable { min, max, .. } => (
                &[ActivityKind::Consumption, ActivityKind::Production],
                max.saturating_sub(min),
                "a consumable resource's activities are CONSUMPTION and PRODUCTION",
            ),
        };
        let mut acts = Vec::new();
        for t in &tl.tokens {
            let kind = ActivityKind::of_value(&t.value).filter(|k| allowed.contains(k));
            let Some(kind) = kind else {
                self.push(
                    ViolationKind::Value,
                    Some(t.id),
                    Some(tl.qualified_name()),
                    format!(
                        "{} on {} is not an activity of that resource: {what}",
                        t.display_value(),
                        tl.qualified_name()
                    ),
                );
                continue;
            };
            match t.amount() {
                Some((lo, hi)) if 0 <= lo && lo <= hi && hi <= limit => {
                    acts.push(Act {
                        token: t,
                        kind,
                        lo,
                        hi,
                    });
                }
                _ => self.push(
                    ViolationKind::Value,
                    Some(t.id),
                    Some(tl.qualified_name()),
                    format!(
                        "{} on {}: the amount must be an integer (or a range of them) in \
                         [0, {limit}]",
                        t.display_value(),
                        tl.qualified_name()
                    ),
                ),
            }
        }
        acts
    }

    /// Every activity of a resource timeline starts and ends inside the horizon in every
    /// schedule (a resource has no coverage rule: its activities are not a sequence).
    pub(super) fn activities_inside_horizon(&mut self, tl: &Timeline) {
        let h = self.plan.horizon - self.plan.origin;
        let inside = Interval::finite(0, h);
        for t in &tl.tokens {
            for (what, x) in [("starts", t.start), ("ends", t.end)] {
                let w = self.tp_time(x);
                if !inside.includes(&w) {
                    self.push(
                        ViolationKind::Horizon,
                        Some(t.id),
                        t.label.clone(),
                        format!(
                            "activity {} #{} on {} {what} in {} (relative to the origin), not \
                             surely inside the horizon [0, {h}]",
                            t.display_value(),
                            t.id.0,
                            tl.qualified_name(),
                            PlanInterval(w)
                        ),
                    );
                }
            }
        }
    }

    /// One bound of one resource over every schedule: the heaviest closed set of event points
    /// (module documentation), checked on its own and reported when it breaks the bound.
    fn watch(&mut self, tl: &Timeline, acts: &[Act], watch: Watch, initial: i64, limit: i64) {
        let origin = TimePointId::ORIGIN;
        let mut index: HashMap<TimePointId, usize> = HashMap::from([(origin, 0)]);
        let mut points = vec![origin];
        let mut weight = vec![0i128];
        let mut counted = Vec::with_capacity(acts.len());
        for a in acts {
            let (amount, events) = watch.events(a);
            let mut at = Vec::with_capacity(events.len());
            for (p, w) in events {
                let i = *index.entry(p).or_insert_with(|| {
                    points.push(p);
                    weight.push(0);
                    points.len() - 1
                });
                weight[i] += w;
                at.push((i, w));
            }
            counted.push((amount, at));
        }
        // `forced(i, j)`: point j is at or before point i in every schedule.
        let dist = &self.dist;
        let forced =
            |i: usize, j: usize| i != j && dist.get(points[i], points[j]).is_some_and(|d| d <= 0);
        let (best, in_s) = heaviest_closed(&weight, &forced);
        let (initial, limit_wide) = (i128::from(initial), i128::from(limit));
        if !watch.breaks(watch.level(initial, best), limit_wide) {
            return;
        }
        let confirmed = confirm(&weight, &in_s, best, &forced).and_then(|summed| {
            let level = watch.level(initial, summed);
            if watch.breaks(level, limit_wide) {
                Ok(level)
            } else {
                Err(format!("its cut reaches {level} only"))
            }
        });
        let level = match confirmed {
            Ok(level) => level,
            Err(why) => {
                self.push(
                    ViolationKind::ResourceNotProven,
                    None,
                    Some(tl.qualified_name()),
                    format!(
                        "{}: the envelope may break its {:?} bound {limit}, but no schedule that \
                         breaks it could be confirmed ({why}); rejected: the validator accepts \
                         only what it proves",
                        tl.qualified_name(),
                        watch.bound()
                    ),
                );
                return;
            }
        };
        // The window of the cut's instant `t`: after every point of the cut, before the others.
        let shift = |v: i64| Bound::Finite(v.saturating_add(self.plan.origin));
        let from = (0..points.len())
            .filter(|&i| in_s[i])
            .map(|i| {
                dist.get(points[i], origin)
                    .map_or(Bound::NegInf, |d| shift(-d))
            })
            .max()
            .unwrap_or(Bound::NegInf);
        let until = (0..points.len())
            .filter(|&j| !in_s[j])
            .map(|j| dist.get(origin, points[j]).map_or(Bound::PosInf, shift))
            .min()
            .unwrap_or(Bound::PosInf);
        let activities = acts
            .iter()
            .zip(&counted)
            .filter(|(_, (_, at))| {
                at.iter()
                    .filter(|&&(i, _)| in_s[i])
                    .map(|&(_, w)| w)
                    .sum::<i128>()
                    != 0
            })
            .map(|(a, &(amount, _))| ActivityRef {
                token: a.token.id,
                value: a.token.value.clone(),
                amount,
                label: a.token.label.clone(),
            })
            .collect();
        let found = ResourceViolation {
            timeline: tl.qualified_name(),
            bound: watch.bound(),
            limit,
            level: saturate(level),
            activities,
            from: PlanBound(from),
            until: PlanBound(until),
        };
        self.out.push(Violation {
            kind: ViolationKind::Resource,
            token: None,
            rule: Some(found.timeline.clone()),
            message: found.to_string(),
            resource: Some(Box::new(found)),
        });
    }
}

/// A cut checked on its own: it holds node 0, is closed under `forced` (exactly the
/// consistency of the network with the cut's instant posted, module documentation) and weighs
/// `expected`. Its weight, or why it is no witness (naming the time points by node index).
fn confirm(
    weight: &[i128],
    in_s: &[bool],
    expected: i128,
    forced: &dyn Fn(usize, usize) -> bool,
) -> Result<i128, String> {
    let k = weight.len();
    if !in_s.first().copied().unwrap_or(false) {
        return Err("its cut leaves out the origin".into());
    }
    let inside = || (0..k).filter(|&i| in_s[i]);
    if let Some((i, j)) =
        inside().find_map(|i| (0..k).find(|&j| !in_s[j] && forced(i, j)).map(|j| (i, j)))
    {
        return Err(format!(
            "its cut is not closed: event point {j}, left out, is at or before event point              {i}, counted, in every schedule"
        ));
    }
    let summed: i128 = inside().map(|i| weight[i]).sum();
    if summed != expected {
        return Err(format!("its cut weighs {summed}, the flow said {expected}"));
    }
    Ok(summed)
}

/// The heaviest set of nodes that holds node 0 and, with every node `i`, each `j` with
/// `forced(i, j)`: its weight and its membership. A maximum-weight closure is a minimum cut
/// (Picard 1976): the source feeds every positive node, every negative node feeds the sink,
/// `forced` arcs are unbreakable; the nodes the source still reaches after a maximum flow are
/// the smallest heaviest closed set, of weight (sum of the positive weights) − (the flow).
fn heaviest_closed(weight: &[i128], forced: &dyn Fn(usize, usize) -> bool) -> (i128, Vec<bool>) {
    let k = weight.len();
    let (source, sink) = (k, k + 1);
    // Above every finite cut: the cut around the sink alone costs at most this minus one.
    let unbreakable = 1 + weight.iter().map(|w| w.abs()).sum::<i128>();
    let mut g = Flow::new(k + 2);
    g.arc(source, 0, unbreakable);
    for (i, &w) in weight.iter().enumerate() {
        if w > 0 {
            g.arc(source, i, w);
        } else if w < 0 {
            g.arc(i, sink, -w);
        }
        for j in 0..k {
            if forced(i, j) {
                g.arc(i, j, unbreakable);
            }
        }
    }
    let flow = g.max_flow(source, sink);
    let positive: i128 = weight.iter().filter(|&&w| w > 0).sum();
    let mut reach = g.reachable(source);
    reach.truncate(k);
    (positive - flow, reach)
}

/// A flow network for Dinic's algorithm; arc `e` and its residual twin are `e` and `e ^ 1`.
struct Flow {
    out: Vec<Vec<usize>>,
    to: Vec<usize>,
    cap: Vec<i128>,
}

impl Flow {
    fn new(n: usize) -> Flow {
        Flow {
            out: vec![Vec::new(); n],
            to: Vec::new(),
            cap: Vec::new(),
        }
    }

    fn arc(&mut self, u: usize, v: usize, c: i128) {
        self.out[u].push(self.to.len());
        self.to.push(v);
        self.cap.push(c);
        self.out[v].push(self.to.len());
        self.to.push(u);
        self.cap.push(0);
    }

    /// Breadth-first distances from `s` over arcs with residual capacity.
    fn levels(&self, s: usize) -> Vec<Option<usize>> {
        let mut level = vec![None; self.out.len()];
        level[s] = Some(0);
        let mut queue = std::collections::VecDeque::from([s]);
        while let Some(u) = queue.pop_front() {
            let next = level[u].map(|l| l + 1);
            for &e in &self.out[u] {
                let v = self.to[e];
                if self.cap[e] > 0 && level[v].is_none() {
                    level[v] = next;
                    queue.push_back(v);
                }
            }
        }
        level
    }

    fn reachable(&self, s: usize) -> Vec<bool> {
        self.levels(s).iter().map(Option::is_some).collect()
    }

    fn max_flow(&mut self, s: usize, t: usize) -> i128 {
        let mut total = 0;
        loop {
            let level = self.levels(s);
            if level[t].is_none() {
                return total;
            }
            let mut next = vec![0usize; self.out.len()];
            loop {
                let pushed = self.augment(s, t, i128::MAX, &level, &mut next);
                if pushed == 0 {
                    break;
                }
                total += pushed;
            }
        }
    }

    /// One augmenting path along increasing levels (a blocking flow is many of them);
    /// `next[u]` skips the arcs of `u` already saturated or leading nowhere.
    fn augment(
        &mut self,
        u: usize,
        t: usize,
        limit: i128,
        level: &[Option<usize>],
        next: &mut [usize],
    ) -> i128 {
        if u == t {
            return limit;
        }
        while next[u] < self.out[u].len() {
            let e = self.out[u][next[u]];
            let v = self.to[e];
            let deeper = matches!((level[u], level[v]), (Some(a), Some(b)) if b == a + 1);
            if self.cap[e] > 0 && deeper {
                let pushed = self.augment(v, t, limit.min(self.cap[e]), level, next);
                if pushed > 0 {
                    self.cap[e] -= pushed;
                    self.cap[e ^ 1] += pushed;
                    return pushed;
                }
            }
            next[u] += 1;
        }
        0
    }
}

#[cfg(test)]
mod tests {
    use super::{confirm, heaviest_closed};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Brute force over every subset holding node 0 and closed under `forced`.
    fn brute(weight: &[i128], forced: &dyn Fn(usize, usize) -> bool) -> i128 {
        let k = weight.len();
        (0u32..1 << k)
            .filter(|m| m & 1 == 1)
            .filter(|m| {
                (0..k).all(|i| m >> i & 1 == 0 || (0..k).all(|j| !forced(i, j) || m >> j & 1 == 1))
            })
            .map(|m| (0..k).filter(|&i| m >> i & 1 == 1).map(|i| weight[i]).sum())
            .max()
            .expect("{0} is closed when nothing is forced before the origin")
    }

    #[test]
    fn the_closure_is_the_heaviest_closed_set() {
        let mut rng = ChaCha8Rng::seed_from_u64(15);
        for _ in 0..300 {
            let k = rng.gen_range(2..9usize);
            let weight: Vec<i128> = (0..k)
                .map(|i| if i == 0 { 0 } else { rng.gen_range(-5..=5) })
                .collect();
            let arcs: Vec<bool> = (0..k * k)
                .map(|a| a / k != a % k && a % k != 0 && rng.gen_bool(0.25))
                .collect();
            let forced = |i: usize, j: usize| arcs[i * k + j];
            let (w, s) = heaviest_closed(&weight, &forced);
            assert_eq!(w, brute(&weight, &forced), "{weight:?} {arcs:?}");
            assert!(s[0]);
            let summed: i128 = (0..k).filter(|&i| s[i]).map(|i| weight[i]).sum();
            assert_eq!(summed, w);
            for i in (0..k).filter(|&i| s[i]) {
                assert!((0..k).all(|j| !forced(i, j) || s[j]));
            }
        }
    }

    #[test]
    fn a_cut_that_is_not_closed_or_misweighed_is_no_witness() {
        // Node 2 is at or before node 1 in every schedule.
        let forced = |i: usize, j: usize| (i, j) == (1, 2);
        let weight = [0, 5, -2];
        assert_eq!(confirm(&weight, &[true, true, true], 3, &forced), Ok(3));
        assert_eq!(confirm(&weight, &[true, false, false], 0, &forced), Ok(0));
        let open = confirm(&weight, &[true, true, false], 5, &forced).unwrap_err();
        assert!(open.contains("not closed"), "{open}");
        let heavier = confirm(&weight, &[true, true, true], 5, &forced).unwrap_err();
        assert!(heavier.contains("weighs 3"), "{heavier}");
        let no_origin = confirm(&weight, &[false, true, true], 3, &forced).unwrap_err();
        assert!(no_origin.contains("origin"), "{no_origin}");
    }
}
