//! Resource flaws and their resolvers (module docs of [`crate::search`], *Resources*): pure
//! functions over a resource's activities and the distances of the plan's network with
//! nature's durations read as ranges, so that what they find holds for *every* schedule the
//! network allows. The search posts what they choose.
//!
//! The detection is sufficient, not exact (the validator's is exact): a resource with no flaw
//! here is safe in every schedule, and a flaw may be one that no schedule realises.
//! - A renewable resource has a flaw when a set of requirements *may pairwise overlap* (no
//!   schedule-independent order between any two) and their amounts exceed the capacity. In one
//!   schedule the activities that hold units at an instant overlap pairwise, so they form such
//!   a set: no such set, no over-allocation. The flaw is a *minimal critical set* (Laborie and
//!   Ghallab's MCS: no proper subset exceeds the capacity), resolved by ordering one pair of
//!   it (ESTA's precedence posting), largest slack first.
//! - A consumable resource's lowest level at a consumption `c` is at least
//!   `initial + Σ lo(p) − Σ hi(q)` over the productions `p` that end at or before `c` in every
//!   schedule and the consumptions `q` that may start at or before it (`c` among them): in a
//!   schedule that puts `c` at `t`, the productions before `t` include the first set and the
//!   consumptions before `t` are among the second. The level falls only at consumptions, so
//!   no such bound below the minimum, no underflow. Symmetrically for the highest level at a
//!   production (`initial + Σ hi(p′) − Σ lo(q)` over the productions that may end at or
//!   before it and the consumptions that start at or before it in every schedule) against the
//!   maximum. Events of one instant apply together, so "at or before" includes the instant.
//!   Resolvers, in this order: narrow an open amount (an amount left open is the search's
//!   to choose), move a production before `c` (a consumption before the production) or a
//!   consumption strictly after `c` (a production strictly after the overflowing one), or add
//!   a new production before `c` (a consumption before the production) with at least the
//!   missing amount, when the domain says what makes one (see [`Addable`]): it is justified
//!   like any planned token, so a `PRODUCTION` triggers its synchronizations (the `Recharge`
//!   that makes it).
//!
//! Amounts not yet bound count at their worst end (the largest for what takes, the smallest
//! for what gives); the leaf grounds each within its bounds, so the plan stays safe.

use domain_lang::ast::CmpOp;

use crate::plan::ActivityKind;
use crate::search::params::VarId;

/// One activity of a resource, as the flaw detection sees it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Activity {
    /// The search's token index.
    pub tok: u32,
    pub kind: ActivityKind,
    /// Its amount's variable and current bounds.
    pub var: VarId,
    pub lo: i64,
    pub hi: i64,
    /// Its start and end points (search STN indices).
    pub start: u32,
    pub end: u32,
}

impl Activity {
    /// The points the detection asks distances between: a requirement's start and end, a
    /// consumable's event.
    pub fn points(&self) -> Vec<u32> {
        match self.kind {
            ActivityKind::Requirement => vec![self.start, self.end],
            _ => vec![self.event()],
        }
    }

    /// The instant a consumable's activity acts: a consumption's start, a production's end.
    fn event(&self) -> u32 {
        match self.kind {
            ActivityKind::Production => self.end,
            _ => self.start,
        }
    }
}

/// The bounds a resource's activities must respect (renewable: `0..=capacity`).
#[derive(Clone, Copy, Debug)]
pub(super) struct Levels {
    pub min: i64,
    pub max: i64,
    pub initial: i64,
    pub renewable: bool,
}

/// One way to resolve a resource flaw.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Fix {
    /// `point(b) − point(a) ≥ gap`, `point` the activity's start or end (`true`: end).
    Order {
        a: u32,
        a_end: bool,
        b: u32,
        b_end: bool,
        gap: i64,
    },
    /// `var op value` on an open amount.
    Amount { var: VarId, op: CmpOp, value: i64 },
    /// A new activity of `kind` whose event is at or before `before`'s event (token `before`,
    /// at its end when `before_end`), with amount at least `least`.
    Add {
        kind: ActivityKind,
        before: u32,
        before_end: bool,
        least: i64,
    },
}

/// Which activities the search may still add to a resource: only those the domain says what
/// makes (a synchronization on the value: a `PRODUCTION` made by a `Recharge`), since an
/// activity with no cause would be energy from nowhere, and within the search space's bound.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Addable {
    pub production: bool,
    pub consumption: bool,
}

/// `d(x, y)`: the greatest `y − x` the network allows, `None` for unbounded.
pub(super) trait Distances {
    fn d(&self, x: u32, y: u32) -> Option<i64>;
}

/// `x ≤ y` in every schedule.
fn always_le<D: Distances>(dist: &D, x: u32, y: u32) -> bool {
    dist.d(y, x).is_some_and(|v| v <= 0)
}

/// `y − x ≥ gap` is consistent with the network.
fn can_order<D: Distances>(dist: &D, x: u32, y: u32, gap: i64) -> bool {
    dist.d(x, y).is_none_or(|v| v >= gap)
}

/// The search's limit on the work of finding a critical set (a clique search).
#[derive(Debug)]
pub(super) struct TooHard;

/// The flaw with the fewest resolvers among the resource's activities, as its resolvers, most
/// promising first, and its size (the excess or deficit); `Ok(None)` when the resource is
/// safe in every schedule. Among flaws with as many resolvers, the smallest: on a sequence of
/// activities it is the first dip of the level, whose resolvers (a production right before
/// it) leave the later ones to be seen with that production counted.
pub(super) fn flaw<D: Distances>(
    levels: Levels,
    acts: &[Activity],
    dist: &D,
    may_add: Addable,
    work: &mut u64,
) -> Result<Option<(Vec<Fix>, i64)>, TooHard> {
    let mut flaws: Vec<(Vec<Fix>, i64)> = Vec::new();
    if levels.renewable {
        if let Some(set) = critical_set(levels.max, acts, dist, work)? {
            let excess = set.iter().map(|&i| acts[i].hi).sum::<i64>() - levels.max;
            flaws.push((order_pairs(&set, acts, dist, levels.max), excess));
        }
    } else {
        for (i, a) in acts.iter().enumerate() {
            if a.kind != ActivityKind::Requirement {
                flaws.extend(level_flaw(levels, acts, i, dist, may_add));
            }
        }
    }
    // Fail first; then the smallest; ties keep the first found (deterministic).
    Ok(flaws
        .into_iter()
        .min_by_key(|(fixes, size)| (fixes.len(), *size)))
}

/// A minimal set of requirements that may pairwise overlap and together exceed `capacity`.
fn critical_set<D: Distances>(
    capacity: i64,
    acts: &[Activity],
    dist: &D,
    work: &mut u64,
) -> Result<Option<Vec<usize>>, TooHard> {
    let n = acts.len();
    let overlap = |i: usize, j: usize| {
        let (a, b) = (&acts[i], &acts[j]);
        !always_le(dist, a.end, b.start) && !always_le(dist, b.end, a.start)
    };
    let adj: Vec<Vec<bool>> = (0..n)
        .map(|i| (0..n).map(|j| i != j && overlap(i, j)).collect())
        .collect();
    // Largest amounts first: a critical set shows up early.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| (std::cmp::Reverse(acts[i].hi), i));
    let mut clique: Vec<usize> = Vec::new();
    let found = extend(capacity, acts, &adj, &order, &mut clique, 0, work)?;
    Ok(found.then(|| minimise(capacity, acts, clique)))
}

/// Depth-first clique search: extend `clique` (amounts summing to `sum`) with candidates
/// adjacent to all of it until the sum exceeds `capacity`.
fn extend(
    capacity: i64,
    acts: &[Activity],
    adj: &[Vec<bool>],
    cands: &[usize],
    clique: &mut Vec<usize>,
    sum: i64,
    work: &mut u64,
) -> Result<bool, TooHard> {
    if sum > capacity {
        return Ok(true);
    }
    // The candidates cannot reach the capacity: prune.
    if sum + cands.iter().map(|&i| acts[i].hi).sum::<i64>() <= capacity {
        return Ok(false);
    }
    for (k, &i) in cands.iter().enumerate() {
        *work = work.checked_sub(1).ok_or(TooHard)?;
        let next: Vec<usize> = cands[k + 1..]
            .iter()
            .copied()
            .filter(|&j| adj[i][j])
            .collect();
        clique.push(i);
        if extend(capacity, acts, adj, &next, clique, sum + acts[i].hi, work)? {
            return Ok(true);
        }
        clique.pop();
    }
    Ok(false)
}

/// Drop members (smallest amounts first) while the rest still exceeds the capacity.
fn minimise(capacity: i64, acts: &[Activity], mut set: Vec<usize>) -> Vec<usize> {
    set.sort_by_key(|&i| (acts[i].hi, i));
    let mut k = 0;
    while k < set.len() {
        let sum: i64 = set.iter().map(|&i| acts[i].hi).sum();
        if sum - acts[set[k]].hi > capacity {
            set.remove(k);
        } else {
            k += 1;
        }
    }
    set.sort_unstable();
    set
}

/// ESTA's resolvers of a critical set: one precedence per ordered pair that the network
/// allows, largest slack first; then narrowing an open amount by the excess.
fn order_pairs<D: Distances>(
    set: &[usize],
    acts: &[Activity],
    dist: &D,
    capacity: i64,
) -> Vec<Fix> {
    let mut ranked: Vec<(i64, Fix)> = Vec::new();
    for &i in set {
        for &j in set {
            let (a, b) = (&acts[i], &acts[j]);
            if i == j || !can_order(dist, a.end, b.start, 0) {
                continue;
            }
            let slack = dist.d(a.end, b.start).unwrap_or(i64::MAX);
            ranked.push((
                slack,
                Fix::Order {
                    a: a.tok,
                    a_end: true,
                    b: b.tok,
                    b_end: false,
                    gap: 0,
                },
            ));
        }
    }
    ranked.sort_by_key(|(slack, _)| std::cmp::Reverse(*slack));
    let mut fixes: Vec<Fix> = ranked.into_iter().map(|(_, f)| f).collect();
    let excess = set.iter().map(|&i| acts[i].hi).sum::<i64>() - capacity;
    fixes.extend(set.iter().filter_map(|&i| lower(&acts[i], excess)));
    fixes
}

/// Lower an open amount's greatest value by `by`, or as far as it goes (a flaw that remains is
/// found again, and another activity narrowed).
fn lower(a: &Activity, by: i64) -> Option<Fix> {
    (a.lo < a.hi).then(|| Fix::Amount {
        var: a.var,
        op: CmpOp::Le,
        value: (a.hi - by).max(a.lo),
    })
}

/// Raise an open amount's least value by `by`, or as far as it goes.
fn raise(a: &Activity, by: i64) -> Option<Fix> {
    (a.lo < a.hi).then(|| Fix::Amount {
        var: a.var,
        op: CmpOp::Ge,
        value: (a.lo + by).min(a.hi),
    })
}

/// The resolvers of consumable activity `i` when the level at its event may leave the bounds:
/// below the minimum at a consumption, above the maximum at a production. The activities of
/// `i`'s kind *push* the level that way, the others *pull* it back: the worst level counts the
/// pushing ones that may come at or before `i`'s event (`i` too: events of one instant apply
/// together) at their largest amount, and the pulling ones that come at or before it in every
/// schedule at their smallest. Resolvers, in this order: narrow an open amount of a counted
/// activity; move a pulling activity at or before the event, or a pushing one strictly after
/// it; add a pulling activity before it.
fn level_flaw<D: Distances>(
    levels: Levels,
    acts: &[Activity],
    i: usize,
    dist: &D,
    may_add: Addable,
) -> Option<(Vec<Fix>, i64)> {
    let flawed = &acts[i];
    let push = flawed.kind;
    let at = flawed.event();
    let may_before = |a: &Activity| dist.d(a.event(), at).is_none_or(|v| v >= 0);
    let counted = |a: &Activity| {
        if a.kind == push {
            may_before(a)
        } else {
            always_le(dist, a.event(), at)
        }
    };
    let mut level = levels.initial;
    for a in acts.iter().filter(|a| counted(a)) {
        let worst = if a.kind == push { a.hi } else { a.lo };
        match a.kind {
            ActivityKind::Production => level += worst,
            _ => level -= worst,
        }
    }
    let size = match push {
        ActivityKind::Consumption => levels.min - level,
        _ => level - levels.max,
    };
    if size <= 0 {
        return None;
    }
    let end = |a: &Activity| a.kind == ActivityKind::Production;
    let mut fixes: Vec<Fix> = acts
        .iter()
        .filter(|a| counted(a))
        .filter_map(|a| {
            if a.kind == push {
                lower(a, size)
            } else {
                raise(a, size)
            }
        })
        .collect();
    for a in acts {
        let e = a.event();
        if a.kind != push && !always_le(dist, e, at) && can_order(dist, e, at, 0) {
            fixes.push(order(a.tok, end(a), flawed.tok, end(flawed), 0));
        } else if a.kind == push
            && a.tok != flawed.tok
            && may_before(a)
            && can_order(dist, at, e, 1)
        {
            fixes.push(order(flawed.tok, end(flawed), a.tok, end(a), 1));
        }
    }
    // One activity may not cover it all: the flaw is found again, and another added.
    let (pull, addable) = match push {
        ActivityKind::Consumption => (ActivityKind::Production, may_add.production),
        _ => (ActivityKind::Consumption, may_add.consumption),
    };
    if addable && levels.max > levels.min {
        fixes.push(Fix::Add {
            kind: pull,
            before: flawed.tok,
            before_end: end(flawed),
            least: size.min(levels.max - levels.min),
        });
    }
    Some((fixes, size))
}

fn order(a: u32, a_end: bool, b: u32, b_end: bool, gap: i64) -> Fix {
    Fix::Order {
        a,
        a_end,
        b,
        b_end,
        gap,
    }
}
