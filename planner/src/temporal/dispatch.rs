//! Real-time execution over the dispatchable form (RTED/RTE*-style) and a simulator with
//! random and adversarial nature.
//!
//! Times are integer *ticks* ([`Dispatchable::ticks_per_unit`] per unit of the input), the
//! grid on which the ε-reaction reduction is exact (see [`super::Semantics`]). A contingent
//! point is *observed* [`Dispatchable::observation_delay`] ticks after it occurs; the
//! dispatcher reacts to an observation at the tick it arrives. In the standard semantics the
//! delay is at least one tick, hence the reaction strictly after the event itself; with
//! instantaneous reaction the delay is 0 and one tick is one unit, so the dispatcher acts at
//! the very instant of the observation (after it: [`super::play::play`] delivers a tick's
//! observations before asking for its decisions). The form records its semantics
//! ([`Dispatchable::semantics`]), so that an executive never runs it under the other one.
//!
//! At each tick the dispatcher executes, as early as possible, every controllable point that
//! is *enabled* (every point it must follow has been executed or observed), inside its
//! window (propagated from executed points through the all-pairs distances of the
//! dispatchable form) and past its waits (`X ≥ A + w` unless `C` has been observed).

use rand::Rng;
use serde::Serialize;

use super::graph::{Kind, Net};
use super::play::{play, Executor, Move};
use super::{add, Semantics, Stnu, TemporalError, TimePointId};

const INF: i64 = i64::MAX;

/// A wait `node ≥ activation + delay` unless `contingent` has been observed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct WaitConstraint {
    /// The waiting (controllable) point.
    pub node: TimePointId,
    /// The contingent point whose observation ends the wait.
    pub contingent: TimePointId,
    /// The activation point of the contingent link.
    pub activation: TimePointId,
    /// How long after the activation the wait expires, in ticks.
    pub delay: i64,
}

#[derive(Clone, Debug, Serialize)]
struct NodeInfo {
    name: String,
    original: TimePointId,
    /// `(activation, min, max)` in ticks, for contingent points.
    contingent: Option<(TimePointId, i64, i64)>,
    observation_delay: i64,
}

/// The dispatchable form of a DC network: ordinary constraints and waits in ticks.
///
/// Its time points are those of the [`Stnu`] (same ids) followed by copies of shared
/// activation points, rigidly tied to their original.
#[derive(Clone, Debug, Serialize)]
pub struct Dispatchable {
    semantics: Semantics,
    ticks_per_unit: i64,
    nodes: Vec<NodeInfo>,
    /// Ordinary constraints `to − from ≤ w`, ticks.
    edges: Vec<(TimePointId, TimePointId, i64)>,
    waits: Vec<WaitConstraint>,
    #[serde(skip)]
    dist: Vec<i64>,
    #[serde(skip)]
    must_follow: Vec<Vec<u32>>,
    #[serde(skip)]
    waits_of: Vec<Vec<usize>>,
}

impl Dispatchable {
    /// The form of `net`, which is `stnu`'s graph built in `semantics`.
    pub(crate) fn from_net(
        stnu: &Stnu,
        net: &Net,
        semantics: Semantics,
    ) -> Result<Self, TemporalError> {
        let nodes = (0..net.len())
            .map(|v| {
                let original = net.origin_of[v];
                let name = if v < stnu.len() {
                    stnu.name(original).to_string()
                } else {
                    format!("{}#{}", stnu.name(original), v)
                };
                let contingent = net.link_of[v].map(|l| {
                    let l = net.links[l as usize];
                    (TimePointId(l.a), l.x, l.y)
                });
                NodeInfo {
                    name,
                    original,
                    contingent,
                    observation_delay: net.delay[v],
                }
            })
            .collect();
        let mut edges: Vec<_> = net
            .ord
            .values()
            .map(|&e| {
                let e = &net.edges[e as usize];
                (TimePointId(e.from), TimePointId(e.to), e.w)
            })
            .collect();
        edges.sort();
        let waits = net
            .edges
            .iter()
            .filter_map(|e| match e.kind {
                Kind::Wait(l) => Some(WaitConstraint {
                    node: TimePointId(e.from),
                    contingent: TimePointId(net.links[l as usize].c),
                    activation: TimePointId(e.to),
                    delay: -e.w,
                }),
                _ => None,
            })
            .collect();
        let mut form = Dispatchable {
            semantics,
            ticks_per_unit: net.ticks_per_unit,
            nodes,
            edges,
            waits,
            dist: Vec::new(),
            must_follow: Vec::new(),
            waits_of: Vec::new(),
        };
        form.prepare()?;
        Ok(form)
    }

    /// The original constraints only, without any DC reasoning: what a naive executive
    /// would dispatch. Useful to show how a network that is not DC fails.
    pub fn without_check(stnu: &Stnu, semantics: Semantics) -> Result<Self, TemporalError> {
        Self::from_net(stnu, &Net::build(stnu, semantics)?, semantics)
    }

    /// All-pairs distances (Floyd–Warshall), enablement and wait indexes.
    fn prepare(&mut self) -> Result<(), TemporalError> {
        let n = self.nodes.len();
        if n > super::MAX_DISPATCH_POINTS {
            return Err(TemporalError::TooLargeToDispatch(n));
        }
        let mut d = vec![INF; n * n];
        for v in 0..n {
            d[v * n + v] = 0;
        }
        for &(a, b, w) in &self.edges {
            let slot = &mut d[a.index() * n + b.index()];
            *slot = (*slot).min(w);
        }
        for k in 0..n {
            for i in 0..n {
                let dik = d[i * n + k];
                if dik == INF {
                    continue;
                }
                for j in 0..n {
                    let dkj = d[k * n + j];
                    if dkj != INF {
                        let cand = add(dik, dkj)?;
                        if cand < d[i * n + j] {
                            d[i * n + j] = cand;
                        }
                    }
                }
            }
        }
        self.must_follow = (0..n)
            .map(|x| {
                (0..n)
                    .filter(|&y| {
                        let dxy = d[x * n + y];
                        y != x
                            && (dxy < 0
                                || (dxy == 0
                                    && (self.nodes[y].contingent.is_some() || d[y * n + x] > 0)))
                    })
                    .map(|y| y as u32)
                    .collect()
            })
            .collect();
        self.waits_of = vec![Vec::new(); n];
        for (i, w) in self.waits.iter().enumerate() {
            self.waits_of[w.node.index()].push(i);
        }
        self.dist = d;
        Ok(())
    }

    /// The semantics it was built in: when the dispatcher may react to an observation.
    pub fn semantics(&self) -> Semantics {
        self.semantics
    }

    /// Ticks per unit of the input.
    pub fn ticks_per_unit(&self) -> i64 {
        self.ticks_per_unit
    }

    /// Number of time points (original ones and activation copies).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether there are no time points.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Ticks between a contingent point's occurrence and its observation (0 if controllable).
    pub fn observation_delay(&self, x: TimePointId) -> i64 {
        self.nodes[x.index()].observation_delay
    }

    /// `(activation, min, max)` in ticks (observation to observation) if `x` is contingent.
    pub fn contingent(&self, x: TimePointId) -> Option<(TimePointId, i64, i64)> {
        self.nodes[x.index()].contingent
    }

    /// Name of a time point.
    pub fn name(&self, x: TimePointId) -> &str {
        &self.nodes[x.index()].name
    }

    /// The ordinary constraints `to − from ≤ w` (ticks).
    pub fn edges(&self) -> &[(TimePointId, TimePointId, i64)] {
        &self.edges
    }

    /// The waits.
    pub fn waits(&self) -> &[WaitConstraint] {
        &self.waits
    }

    /// Whether the ordinary constraints are consistent (no negative cycle).
    pub fn is_consistent(&self) -> bool {
        let n = self.nodes.len();
        (0..n).all(|v| self.dist[v * n + v] >= 0)
    }

    fn d(&self, x: usize, y: usize) -> i64 {
        self.dist[x * self.nodes.len() + y]
    }
}

/// What the dispatcher says at a tick.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Decision {
    /// Execute these controllable points now.
    Execute(Vec<TimePointId>),
    /// Nothing to do before this tick, unless an observation arrives earlier; `None`: only
    /// observations can make progress.
    WaitUntil(Option<i64>),
    /// Every time point has been executed or observed.
    Done,
}

/// Why dispatching failed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DispatchError {
    /// A controllable point could not be executed before its deadline.
    #[error("deadline of `{name}` (tick {deadline}) passed at tick {now}")]
    Deadline {
        /// The point.
        name: String,
        /// Its latest tick.
        deadline: i64,
        /// The current tick.
        now: i64,
    },
    /// An observation that nature could not have made.
    #[error("bad observation of `{0}`")]
    BadObservation(String),
}

/// The real-time dispatcher over a [`Dispatchable`].
pub struct Dispatcher<'a> {
    form: &'a Dispatchable,
    time: Vec<Option<i64>>,
    lb: Vec<i64>,
    ub: Vec<i64>,
}

impl<'a> Dispatcher<'a> {
    /// A dispatcher with nothing executed yet.
    pub fn new(form: &'a Dispatchable) -> Self {
        let n = form.len();
        Dispatcher {
            form,
            time: vec![None; n],
            lb: vec![i64::MIN; n],
            ub: vec![INF; n],
        }
    }

    /// Execution (or observation) tick of every point so far.
    pub fn schedule(&self) -> &[Option<i64>] {
        &self.time
    }

    fn record(&mut self, y: usize, t: i64) {
        self.time[y] = Some(t);
        for x in 0..self.form.len() {
            let dxy = self.form.d(x, y);
            if dxy != INF {
                self.lb[x] = self.lb[x].max(t.saturating_sub(dxy));
            }
            let dyx = self.form.d(y, x);
            if dyx != INF {
                self.ub[x] = self.ub[x].min(t.saturating_add(dyx));
            }
        }
    }

    /// Records the observation of contingent point `c` at tick `t`.
    pub fn observe(&mut self, c: TimePointId, t: i64) -> Result<(), DispatchError> {
        let bad = || DispatchError::BadObservation(self.form.name(c).to_string());
        let (a, lo, hi) = self.form.contingent(c).ok_or_else(bad)?;
        let ta = self.time[a.index()].ok_or_else(bad)?;
        if self.time[c.index()].is_some() || t < ta.saturating_add(lo) || t > ta.saturating_add(hi)
        {
            return Err(bad());
        }
        self.record(c.index(), t);
        Ok(())
    }

    fn executable(&self, x: usize, now: i64) -> bool {
        self.time[x].is_none()
            && self.form.nodes[x].contingent.is_none()
            && self.lb[x] <= now
            && self.form.must_follow[x]
                .iter()
                .all(|&y| self.time[y as usize].is_some())
            && self.form.waits_of[x].iter().all(|&i| {
                let w = &self.form.waits[i];
                self.time[w.contingent.index()].is_some_and(|tc| tc <= now)
                    || self.time[w.activation.index()]
                        .is_some_and(|ta| now >= ta.saturating_add(w.delay))
            })
    }

    /// Executes everything executable at tick `now` (call after delivering the observations
    /// of ticks ≤ `now`), and says what to do next.
    pub fn decide(&mut self, now: i64) -> Result<Decision, DispatchError> {
        let n = self.form.len();
        for x in 0..n {
            if self.time[x].is_none() && self.form.nodes[x].contingent.is_none() && self.ub[x] < now
            {
                return Err(DispatchError::Deadline {
                    name: self.form.name(TimePointId(x as u32)).to_string(),
                    deadline: self.ub[x],
                    now,
                });
            }
        }
        let mut executed = Vec::new();
        while let Some(x) = (0..n).find(|&x| self.executable(x, now)) {
            self.record(x, now);
            executed.push(TimePointId(x as u32));
        }
        if !executed.is_empty() {
            return Ok(Decision::Execute(executed));
        }
        if self.time.iter().all(Option::is_some) {
            return Ok(Decision::Done);
        }
        Ok(Decision::WaitUntil(self.next_wakeup(now)))
    }

    /// The first tick after `now` at which a controllable point may become executable
    /// without any new observation.
    fn next_wakeup(&self, now: i64) -> Option<i64> {
        let mut best: Option<i64> = None;
        for x in 0..self.form.len() {
            if self.time[x].is_some() || self.form.nodes[x].contingent.is_some() {
                continue;
            }
            let mut t = self.lb[x];
            for &i in &self.form.waits_of[x] {
                let w = &self.form.waits[i];
                if self.time[w.contingent.index()].is_none() {
                    if let Some(ta) = self.time[w.activation.index()] {
                        t = t.max(ta.saturating_add(w.delay));
                    }
                }
            }
            let t = t.max(now + 1);
            best = Some(best.map_or(t, |b: i64| b.min(t)));
        }
        best
    }
}

/// How nature picks contingent durations in [`simulate`] (and [`super::play::play`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NatureStrategy {
    /// Uniform in the interval.
    Uniform,
    /// The minimum or the maximum, each with probability ½.
    Extremes,
    /// Always the minimum.
    Earliest,
    /// Always the maximum.
    Latest,
    /// Right after the controller executed something (one tick later, when allowed),
    /// otherwise the maximum: the adversary that punishes every commitment.
    Reactive,
}

/// Outcome of one simulated execution.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// Real tick of every original time point (contingent points: when they occurred).
    pub schedule: Vec<Option<i64>>,
    /// Violated constraints or dispatch failures; empty on success.
    pub violations: Vec<String>,
}

/// Runs the dispatcher against nature (by the rules of [`super::play::play`]) and checks the
/// original constraints of `stnu` on the resulting schedule.
pub fn simulate(
    stnu: &Stnu,
    form: &Dispatchable,
    nature: NatureStrategy,
    rng: &mut impl Rng,
) -> Simulation {
    let n = form.len();
    let contingents: Vec<_> = (0..n)
        .map(|c| TimePointId(c as u32))
        .filter_map(|c| form.contingent(c).map(|(a, lo, hi)| (c, a, lo, hi)))
        .collect();
    let mut run = Run {
        dispatcher: Dispatcher::new(form),
        points: stnu.len(),
    };
    let mut sim = play(
        &mut run,
        &contingents,
        |_| nature,
        100 * (n + 1) * (n + 1),
        rng,
    );
    if sim.violations.is_empty() {
        sim.violations = violated(stnu, form.ticks_per_unit(), &sim.schedule);
    }
    sim
}

/// The dispatcher as [`play`] drives it, reporting the points of the original network.
struct Run<'a> {
    dispatcher: Dispatcher<'a>,
    points: usize,
}

impl Executor for Run<'_> {
    fn observe(&mut self, c: TimePointId, tick: i64) -> Result<(), String> {
        self.dispatcher.observe(c, tick).map_err(|e| e.to_string())
    }

    fn decide(&mut self, now: i64) -> Result<Move, String> {
        match self.dispatcher.decide(now) {
            Ok(Decision::Execute(_)) => Ok(Move::Acted),
            Ok(Decision::WaitUntil(t)) => Ok(Move::Wait(t)),
            Ok(Decision::Done) => Ok(Move::Done),
            Err(e) => Err(e.to_string()),
        }
    }

    fn schedule(&self) -> &[Option<i64>] {
        self.dispatcher.schedule()
    }

    fn observation_delay(&self, x: TimePointId) -> i64 {
        self.dispatcher.form.observation_delay(x)
    }

    fn points(&self) -> usize {
        self.points
    }
}

/// The original constraints of `stnu` that `schedule` (real ticks) violates.
pub(crate) fn violated(stnu: &Stnu, k: i64, schedule: &[Option<i64>]) -> Vec<String> {
    let mut out = Vec::new();
    for x in stnu.time_points() {
        if schedule[x.index()].is_none() {
            out.push(format!("`{}` was never executed", stnu.name(x)));
        }
    }
    let check = |out: &mut Vec<String>,
                 from: TimePointId,
                 to: TimePointId,
                 lo: Option<i64>,
                 hi: Option<i64>,
                 what: &str| {
        let (Some(a), Some(b)) = (schedule[from.index()], schedule[to.index()]) else {
            return;
        };
        let d = i128::from(b) - i128::from(a);
        let k = i128::from(k);
        if lo.is_some_and(|l| d < k * i128::from(l)) || hi.is_some_and(|u| d > k * i128::from(u)) {
            out.push(format!(
                "{what} {} -> {} [{}, {}] violated: difference {} ticks ({} per unit)",
                stnu.name(from),
                stnu.name(to),
                lo.map_or("-inf".into(), |l| l.to_string()),
                hi.map_or("+inf".into(), |u| u.to_string()),
                d,
                k
            ));
        }
    };
    for r in stnu.requirements() {
        check(&mut out, r.from, r.to, r.lower, r.upper, "requirement");
    }
    for c in stnu.contingents() {
        check(
            &mut out,
            c.activation,
            c.contingent,
            Some(c.lower),
            Some(c.upper),
            "contingent link",
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::temporal::random::{plan_stnu, random_stnu};
    use crate::temporal::{dispatchable_with, is_dc, read_text, Algorithm};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    const NATURES: [NatureStrategy; 5] = [
        NatureStrategy::Uniform,
        NatureStrategy::Extremes,
        NatureStrategy::Earliest,
        NatureStrategy::Latest,
        NatureStrategy::Reactive,
    ];

    /// The instantaneous checker refuses a contingent lower bound 0 (nature could end the
    /// link at its activation, before any reaction is possible).
    fn instantaneous_ok(net: &Stnu) -> bool {
        net.contingents()
            .iter()
            .all(|c| c.lower > 0 || c.lower == c.upper)
    }

    /// Every run of the form's dispatcher against every nature keeps every constraint of
    /// `net` (the simulator's own check, [`violated`]); the number of runs.
    fn never_fails(net: &Stnu, form: &Dispatchable, runs: usize, seed: u64) -> usize {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for nature in NATURES {
            for _ in 0..runs {
                let sim = simulate(net, form, nature, &mut rng);
                assert!(
                    sim.violations.is_empty(),
                    "{:?}, {nature:?}: {:?}\n{}",
                    form.semantics(),
                    sim.violations,
                    crate::temporal::write_text(net)
                );
            }
        }
        runs * NATURES.len()
    }

    #[test]
    fn the_instantaneous_dispatcher_acts_at_the_instant_of_the_observation() {
        // X exactly at C: DC only when the controller may react at the same instant.
        let net = read_text("at C", "ctg A C [1, 10]\nreq C X [0, 0]\n").unwrap();
        assert!(dispatchable_with(&net, Semantics::Standard)
            .unwrap()
            .is_err());
        let form = dispatchable_with(&net, Semantics::InstantaneousReaction)
            .unwrap()
            .unwrap();
        assert_eq!(form.semantics(), Semantics::InstantaneousReaction);
        assert_eq!(
            (
                form.ticks_per_unit(),
                form.observation_delay(TimePointId(1))
            ),
            (1, 0)
        );
        let (a, c, x) = (TimePointId(0), TimePointId(1), TimePointId(2));
        let mut d = Dispatcher::new(&form);
        assert_eq!(d.decide(0), Ok(Decision::Execute(vec![a])));
        // Nothing to do before C is seen: X must not guess.
        assert!(matches!(d.decide(4), Ok(Decision::WaitUntil(_))));
        d.observe(c, 7).unwrap();
        assert_eq!(d.decide(7), Ok(Decision::Execute(vec![x])));
        assert_eq!(d.schedule()[x.index()], Some(7));
        never_fails(&net, &form, 50, 1);
    }

    #[test]
    fn random_instantaneous_dc_networks_never_fail() {
        let mut rng = ChaCha8Rng::seed_from_u64(14);
        let (mut nets, mut only_instantaneous, mut runs) = (0, 0, 0);
        for i in 0..800u64 {
            let n = 3 + (i % 5) as usize;
            let net = if i % 8 == 7 {
                plan_stnu(&mut rng, 9 + (i % 12) as usize, 2)
            } else {
                random_stnu(
                    &mut rng,
                    n,
                    1 + (i % 3) as usize,
                    n / 2 + (i % 3) as usize,
                    6,
                )
            };
            let mut net = net;
            if !instantaneous_ok(&net) {
                continue;
            }
            // Half of them gain a point exactly at a contingent end: a reaction at the very
            // instant of the observation, which only the instantaneous semantics allows.
            if let Some(c) = net
                .contingents()
                .iter()
                .find(|c| c.lower < c.upper)
                .copied()
            {
                if i % 2 == 0 {
                    let x = net.add_time_point("at_c").unwrap();
                    net.add_requirement(c.contingent, x, Some(0), Some(0))
                        .unwrap();
                }
            }
            let Ok(form) = dispatchable_with(&net, Semantics::InstantaneousReaction).unwrap()
            else {
                continue;
            };
            nets += 1;
            only_instantaneous +=
                usize::from(!is_dc(&net, Algorithm::Rul, Semantics::Standard).unwrap());
            runs += never_fails(&net, &form, 8, i);
        }
        eprintln!("{nets} DC networks ({only_instantaneous} only with instantaneous reaction), {runs} runs");
        assert!(
            nets >= 150 && only_instantaneous >= 20,
            "{nets} {only_instantaneous}"
        );
    }
}
