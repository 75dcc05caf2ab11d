//! The public DC-checking entry points and their results.
//!
//! The standard semantics is decided by the ε-reaction reduction documented on
//! [`Semantics`].

use serde::{Deserialize, Serialize};

use super::dispatch::Dispatchable;
use super::graph::{EdgeId, Kind, Net, Why};
use super::{add, morris, rul, LinkRef, Stnu, TemporalError, TimePointId};

/// When the controller may react to an observation.
///
/// # The ε-reaction reduction (the specification both DC routes implement)
///
/// Morris 2014 and RUL⁻ are stated on the labelled distance graph whose rules let the
/// controller act at the very instant it observes a contingent point (their lower-case rule
/// fires on paths of negative length only); the timed game of `keen::encode` lets the
/// controller move right after nature in the same instant. Both therefore decide
/// [`Semantics::InstantaneousReaction`] directly, and [`Semantics::Standard`] (reaction
/// strictly after the observation) on a rewritten network. This is the one definition of that
/// rewriting; [`rewrite`] is its executable form, and both routes are tested against it (the
/// native distance graph here, the game's network in `keen`'s `tests/encode_semantics.rs`).
///
/// Given an STNU with integer bounds:
/// 1. **Rigid links.** A contingent link `(A, [l, l], C)` is the requirement `C − A ∈ [l, l]`:
///    `C` is known as soon as `A` is, so observing it tells nothing. (The game lets nature
///    execute `C` at its one instant; that is the same constraint set.)
/// 2. **Delays.** `depth(X)` is the number of non-rigid links on the chain of contingent links
///    ending at `X` (its link, its activation's link, …), `D` the largest depth. In the
///    standard semantics `X` is observed `δ(X) = depth(X)` *ticks* late, with `T = 2D + 1`
///    ticks per unit; with instantaneous reaction `δ = 0` and `T = 1`.
/// 3. **Rewriting.** Each point `X` becomes `X'`, the tick at which `X` is observed
///    (`X' = T·X + δ(X)`). Each bound `Y − X ≤ w` (either half of a requirement or of a
///    rigid link) becomes `Y' − X' ≤ wT + δ(Y) − δ(X)`; each non-rigid link `(A, [l, u], C)`
///    becomes the contingent link `(A', [lT + s, uT + s], C')`, `s = δ(C) − δ(A)` (standard: `s = 1`,
///    every rewritten lower bound is positive; with instantaneous reaction `s = 0`, and a
///    lower bound 0 stays 0: see *Lower bounds 0* below).
/// 4. The STNU is DC in the standard semantics iff the rewritten one is DC with
///    instantaneous reaction.
///
/// *Lower bounds 0.* With instantaneous reaction a link `(A, [0, u], C)` lets nature end it at
/// the instant `A` is executed; within one instant the moves interleave as in the game (the
/// controller executes `A`, nature executes `C`, the controller reacts), so the controller may
/// still react to `C` at that instant. Morris 2014 and RUL⁻ are both stated for `0 < l`.
/// Morris's rules need no change for `l = 0`: the lower-case rule (`A --c:l--> C --w--> X`,
/// `w < 0`, gives `A --l+w--> X`: `X` precedes `C` by `|w|`, and `C` may come `l` after `A`)
/// holds (`X` precedes `A` by `|w|`), and a wait is read off a whole extension path that
/// starts with the upper-case edge, on which the link's own lower-case edge is unusable. RUL⁻
/// does not hold there: its UPPER⁻ keeps of each wait only the ordinary `V ≥ A + min(u − v,
/// l)`, which for `l = 0` forgets that `A` itself (or a point due by `A`'s instant) cannot
/// wait for `C` (`ctg A C [0, 11]`, `req A C [-5, 5]`: RUL⁻ would say DC; nature picks 11).
/// So such networks are decided by Morris's algorithm whichever algorithm is asked, and the
/// [`Verdict`] names it. The verdicts are checked against the timed game on random networks
/// with lower bounds 0 (`keen`'s `tests/cli_dc.rs`) and the dispatcher against adversarial
/// natures (`planner/tests/stnu_zero_lower.rs`).
///
/// *Proof sketch.* (a) Standard DC is ε-DC for some ε > 0 (decisions at `t` use only what
/// happened by `t − ε`), and ε-DC implies ε'-DC for all ε' < ε (Hunsberger; Cimatti,
/// Hunsberger, Micheli, Posenato, Roveri 2016). An instantaneous controller of the network
/// where each `C` is seen `δ(C)·ε ≥ ε` late (step 3 with ε for a tick) uses only information
/// at least ε old, so it is a standard controller; conversely a `Dε`-reaction controller
/// works when every delay is at most `Dε` (it can ignore an observation until then), so a
/// standard-DC network is DC after the rewriting for all small ε. Rigid points are
/// predicted, not observed: step 1 loses nothing. (b) One ε suffices: every rewritten bound
/// is `a + c·ε` with integer `a` and `c = δ(Y) − δ(X)` telescoping along paths, so the
/// checkers compare path lengths `a + c·ε` with `|c| ≤ D`, and differences of two with
/// `|c| ≤ 2D`. All such comparisons have the same outcome for every ε < 1/(2D); scaling by
/// `T = 2D + 1` ticks per unit and taking ε = 1 tick is one of them, in integers.
///
/// *What the game's lanes may add.* A lane (one automaton per timeline) executes the
/// timeline's boundaries `P, Q, …` in order, so it imposes `Q' ≥ P'`. The timeline order is
/// `Q ≥ P`, i.e. `Q' − P' ≥ δ(Q) − δ(P)`. When `δ(Q) ≥ δ(P)` the lane adds nothing the
/// order does not; when `δ(Q) < δ(P)` (a controllable `Q` after a contingent `P`: `Q` may
/// run before `P` is observed, e.g. after a zero-duration token) the lane must not force
/// `Q' ≥ P'` unless the rewritten network does, so the encoding splits the lane there and
/// states the order (the token's domain duration) as a requirement. A lane must not restrict
/// nature either: a token's contingent end is activated by its lane predecessor, so the
/// lane order is the link's own; a contingent point activated elsewhere (an observation's
/// end, from the origin) that the rewritten network lets run before its lane predecessor is
/// split off the same way, in both semantics.
///
/// *Spelling.* Reports, files and the command line name a semantics by [`Semantics::name`]
/// (`standard`, `instantaneous`), which is also its serde form.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Semantics {
    /// Only strictly after it (Morris, Muscettola, Vidal; Hunsberger 2009): the default.
    #[default]
    #[serde(rename = "standard")]
    Standard,
    /// At the same instant (the rules of the published algorithms read literally; the
    /// CSTNU Tool's verdicts; UPPAAL-TIGA's games, the setting of the plan2tiga paper).
    #[serde(rename = "instantaneous")]
    InstantaneousReaction,
}

impl Semantics {
    /// The one spelling of the semantics (its serde form).
    pub fn name(self) -> &'static str {
        match self {
            Semantics::Standard => "standard",
            Semantics::InstantaneousReaction => "instantaneous",
        }
    }
}

impl std::fmt::Display for Semantics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The network of rule 3 of the [`Semantics`] specification: bounds in ticks.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rewritten {
    /// Ticks per input unit (`T`).
    pub ticks_per_unit: i64,
    /// Observation delay `δ` of every point, in ticks.
    pub delay: Vec<i64>,
    /// Ordinary bounds `to' − from' ≤ w`: both halves of every requirement and rigid link.
    pub bounds: Vec<(TimePointId, TimePointId, i64)>,
    /// Non-rigid contingent links `(A', [lo, hi], C')`.
    pub contingents: Vec<(TimePointId, TimePointId, i64, i64)>,
}

/// The ε-reaction rewriting of `stnu` in `semantics`, literally as the [`Semantics`] docs
/// state it: the reference the checkers' distance graph and the game encoding are tested
/// against (neither calls it).
pub fn rewrite(stnu: &Stnu, semantics: Semantics) -> Result<Rewritten, TemporalError> {
    let n = stnu.len();
    let links = stnu.contingents();
    let mut depth = vec![0i64; n];
    for (x, slot) in depth.iter_mut().enumerate() {
        let (mut z, mut steps) = (x, 0);
        while let Some(i) = stnu.contingent_link_of(TimePointId(z as u32)) {
            *slot += i64::from(links[i].lower < links[i].upper);
            z = links[i].activation.index();
            steps += 1;
            if steps > n {
                return Err(TemporalError::ContingentCycle(
                    stnu.name(TimePointId(x as u32)).to_string(),
                ));
            }
        }
    }
    let delay = match semantics {
        Semantics::Standard => depth,
        Semantics::InstantaneousReaction => vec![0; n],
    };
    let t = 2 * delay.iter().copied().max().unwrap_or(0) + 1;
    let tick = |w: i64, from: TimePointId, to: TimePointId| -> Result<i64, TemporalError> {
        let shift = delay[to.index()] - delay[from.index()];
        add(
            w.checked_mul(t).ok_or(TemporalError::Overflow(w, t))?,
            shift,
        )
    };
    let mut bounds = Vec::new();
    let mut halves = |from: TimePointId, to: TimePointId, lo: Option<i64>, hi: Option<i64>| {
        if let Some(u) = hi {
            bounds.push((from, to, tick(u, from, to)?));
        }
        if let Some(l) = lo {
            let w = l.checked_neg().ok_or(TemporalError::Overflow(l, -1))?;
            bounds.push((to, from, tick(w, to, from)?));
        }
        Ok::<(), TemporalError>(())
    };
    for r in stnu.requirements() {
        halves(r.from, r.to, r.lower, r.upper)?;
    }
    let mut contingents = Vec::new();
    for l in links {
        let (a, c) = (l.activation, l.contingent);
        if l.lower == l.upper {
            halves(a, c, Some(l.lower), Some(l.upper))?;
        } else {
            contingents.push((a, c, tick(l.lower, a, c)?, tick(l.upper, a, c)?));
        }
    }
    Ok(Rewritten {
        ticks_per_unit: t,
        delay,
        bounds,
        contingents,
    })
}

/// A DC-checking algorithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Algorithm {
    /// Morris 2014, O(n³).
    Morris,
    /// RUL⁻ (Cairo, Hunsberger, Rizzi 2018), O(mn + k²n + kn log n).
    Rul,
}

impl Algorithm {
    /// The algorithm that decides `stnu` in `semantics` when `self` is asked: RUL⁻ only where
    /// its rules hold, i.e. where every contingent lower bound of the reduced graph is
    /// positive; Morris's algorithm for a non-rigid link of lower bound 0 with instantaneous
    /// reaction (see *Lower bounds 0* on [`Semantics`]).
    pub fn deciding(self, stnu: &Stnu, semantics: Semantics) -> Algorithm {
        let zero = semantics == Semantics::InstantaneousReaction
            && stnu
                .contingents()
                .iter()
                .any(|c| c.lower == 0 && c.lower < c.upper);
        if zero {
            Algorithm::Morris
        } else {
            self
        }
    }
}

/// How an edge of a conflict uses its link.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EdgeCase {
    /// An ordinary constraint `to − from ≤ weight`.
    Ordinary,
    /// The lower-case edge of a contingent link: the duration at its minimum.
    LowerCase,
    /// The upper-case edge of a contingent link: the duration at its maximum.
    UpperCase,
}

/// One original edge of a conflict cycle: `to − from ≤ weight` read with `case`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ConflictEdge {
    /// Tail.
    pub from: TimePointId,
    /// Head.
    pub to: TimePointId,
    /// Weight in the input's units.
    pub weight: i64,
    /// The original link this edge is half of.
    pub link: LinkRef,
    /// Ordinary, lower-case or upper-case.
    pub case: EdgeCase,
}

/// A semi-reducible negative cycle, as original links: why the network is not DC.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Conflict {
    /// The cycle's edges in order; an edge may repeat.
    pub edges: Vec<ConflictEdge>,
    /// Sum of the weights (negative; i128 so that no sum of i64 weights overflows).
    pub value: i128,
}

impl Conflict {
    /// The distinct original links involved, sorted.
    pub fn links(&self) -> Vec<LinkRef> {
        let mut links: Vec<LinkRef> = self.edges.iter().map(|e| e.link).collect();
        links.sort();
        links.dedup();
        links
    }
}

/// The result of a DC check.
#[derive(Clone, Debug, Serialize)]
pub struct Verdict {
    /// Which algorithm decided.
    pub algorithm: Algorithm,
    /// Whether the network is dynamically controllable.
    pub dynamically_controllable: bool,
    /// When not DC: the conflict (computed by Morris's path bookkeeping for both algorithms).
    pub conflict: Option<Conflict>,
    /// Number of edges the algorithm derived.
    pub derived_edges: usize,
}

impl Verdict {
    /// Whether the network is DC.
    pub fn is_dc(&self) -> bool {
        self.dynamically_controllable
    }

    /// The conflict, when not DC.
    pub fn conflict(&self) -> Option<&Conflict> {
        self.conflict.as_ref()
    }
}

/// Checks dynamic controllability (standard semantics) with the given algorithm.
pub fn check(stnu: &Stnu, algorithm: Algorithm) -> Result<Verdict, TemporalError> {
    check_with(stnu, algorithm, Semantics::Standard)
}

/// Checks dynamic controllability in the given semantics.
pub fn check_with(
    stnu: &Stnu,
    algorithm: Algorithm,
    semantics: Semantics,
) -> Result<Verdict, TemporalError> {
    let algorithm = algorithm.deciding(stnu, semantics);
    let mut net = Net::build(stnu, semantics)?;
    let original = net.edges.len();
    let (dc, conflict) = match algorithm {
        Algorithm::Morris => match morris::morris(&mut net)? {
            None => (true, None),
            Some(cycle) => (false, Some(expand(&net, &cycle))),
        },
        Algorithm::Rul => {
            if rul::rul(&mut net)? {
                (true, None)
            } else {
                let mut explain = Net::build(stnu, semantics)?;
                let conflict = morris::morris(&mut explain)?.map(|c| expand(&explain, &c));
                (false, conflict)
            }
        }
    };
    Ok(Verdict {
        algorithm,
        dynamically_controllable: dc,
        conflict,
        derived_edges: net.edges.len() - original,
    })
}

/// Only the verdict: no conflict is computed when the network is not DC (RUL⁻ keeps no path
/// bookkeeping; [`check_with`] then runs Morris's algorithm for the explanation).
pub fn is_dc(
    stnu: &Stnu,
    algorithm: Algorithm,
    semantics: Semantics,
) -> Result<bool, TemporalError> {
    let mut net = Net::build(stnu, semantics)?;
    match algorithm.deciding(stnu, semantics) {
        Algorithm::Morris => Ok(morris::morris(&mut net)?.is_none()),
        Algorithm::Rul => rul::rul(&mut net),
    }
}

/// The dispatchable form of a DC network (Morris's algorithm with every extension path made
/// explicit), or the conflict when the network is not DC.
pub fn dispatchable(stnu: &Stnu) -> Result<Result<Dispatchable, Conflict>, TemporalError> {
    dispatchable_with(stnu, Semantics::Standard)
}

/// [`dispatchable`] in the given semantics.
pub fn dispatchable_with(
    stnu: &Stnu,
    semantics: Semantics,
) -> Result<Result<Dispatchable, Conflict>, TemporalError> {
    let mut net = Net::build(stnu, semantics)?;
    if let Some(cycle) = morris::morris(&mut net)? {
        return Ok(Err(expand(&net, &cycle)));
    }
    morris::materialize(&mut net)?;
    Ok(Ok(Dispatchable::from_net(stnu, &net, semantics)?))
}

/// Expands derived edges down to original ones.
fn expand(net: &Net, cycle: &[EdgeId]) -> Conflict {
    let mut edges = Vec::new();
    let mut todo: Vec<EdgeId> = cycle.iter().rev().copied().collect();
    while let Some(e) = todo.pop() {
        let edge = &net.edges[e as usize];
        match &edge.why {
            Why::Original(link, w) => edges.push(ConflictEdge {
                from: net.origin_of[edge.from as usize],
                to: net.origin_of[edge.to as usize],
                weight: *w,
                link: *link,
                case: match edge.kind {
                    Kind::Lower(_) => EdgeCase::LowerCase,
                    Kind::Upper(_) => EdgeCase::UpperCase,
                    Kind::Ordinary | Kind::Wait(_) => EdgeCase::Ordinary,
                },
            }),
            Why::Split => {}
            Why::Derived(path) => todo.extend(path.iter().rev()),
            Why::Rul => unreachable!("conflicts are computed on Morris networks"),
        }
    }
    let value = edges.iter().map(|e| i128::from(e.weight)).sum();
    Conflict { edges, value }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::*;
    use crate::temporal::random::small_stnu;
    use rand::SeedableRng;

    /// Tightest bound per ordered pair (parallel bounds say what the tightest says).
    fn tightest(
        bounds: impl IntoIterator<Item = (TimePointId, TimePointId, i64)>,
    ) -> BTreeMap<(TimePointId, TimePointId), i64> {
        let mut m = BTreeMap::new();
        for (a, b, w) in bounds {
            if a == b && w >= 0 {
                continue;
            }
            let e = m.entry((a, b)).or_insert(w);
            *e = (*e).min(w);
        }
        m
    }

    /// The checkers' distance graph, before any derivation, is the specification's network:
    /// same ticks, delays, ordinary bounds (split activation copies folded back) and
    /// contingent links.
    #[test]
    fn the_distance_graph_is_the_specified_rewriting() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(19);
        let mut rigid = 0;
        for i in 0..2000 {
            let net = small_stnu(&mut rng, i);
            rigid += net
                .contingents()
                .iter()
                .filter(|c| c.lower == c.upper)
                .count();
            for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
                let (Ok(g), Ok(spec)) = (Net::build(&net, sem), rewrite(&net, sem)) else {
                    continue;
                };
                assert_eq!(g.ticks_per_unit, spec.ticks_per_unit, "#{i} {sem:?}");
                assert_eq!(&g.delay[..net.len()], &spec.delay[..], "#{i} {sem:?}");
                let ordinary = g
                    .edges
                    .iter()
                    .filter(|e| matches!(e.kind, Kind::Ordinary) && !matches!(e.why, Why::Split))
                    .map(|e| {
                        (
                            g.origin_of[e.from as usize],
                            g.origin_of[e.to as usize],
                            e.w,
                        )
                    });
                assert_eq!(
                    tightest(ordinary),
                    tightest(spec.bounds.clone()),
                    "#{i} {sem:?}"
                );
                let mut links: Vec<_> = g
                    .links
                    .iter()
                    .map(|l| {
                        (
                            g.origin_of[l.a as usize],
                            g.origin_of[l.c as usize],
                            l.x,
                            l.y,
                        )
                    })
                    .collect();
                let mut want = spec.contingents.clone();
                links.sort();
                want.sort();
                assert_eq!(links, want, "#{i} {sem:?}");
            }
        }
        assert!(rigid > 0, "no rigid link drawn");
    }
}
