//! Resource levels in the game: which point changes which level by how much, and where the
//! change is applied (module docs of [`super`], *Resources*).

use planner::plan::{ActivityKind, Plan, Resource};

use super::{ident, observation_delays, EncodeError, GameNet, Lane, Req};

/// One resource's level, an UPPAAL `int` of the game.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Level {
    /// Variable name, `lvl_<timeline>`.
    pub var: String,
    /// Least level admitted after the events of an instant (0 for a renewable's units held).
    pub min: i64,
    /// Greatest level admitted after the events of an instant (a renewable's capacity).
    pub max: i64,
    /// Value at the origin (a consumable's initial level, 0 units held; with the events of a
    /// point merged into the origin when they apply there).
    pub initial: i64,
    /// Declared range: the initial level plus any subset of the changes lies in it, so no
    /// interleaving of the moves assigns out of range (UPPAAL aborts there).
    pub range: (i64, i64),
}

/// `level += delta` when `point` executes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Effect {
    /// The game point whose edges apply it.
    pub point: usize,
    /// Index into [`GameNet::levels`].
    pub level: usize,
    /// Change of the level.
    pub delta: i64,
}

/// Merges every point of a resource activity that is tied to a controllable point by
/// `[0, 0]` (the planner states `EQUALS`, `STARTS-DURING [0, 0]` and the like so) into that
/// point, as the origin's pinned first starts are merged into the origin: the controller
/// executes both at one instant anyway, so one edge executing both, carrying the change,
/// removes an automaton, its clock and an interleaving, and no strategy. Only the
/// controller's resource points move, and only onto points that are not nature's (a point
/// equal to nature's must be executed at an instant the controller does not know in
/// advance: merging would give it that knowledge). `alias` maps plan points to game points
/// (the origin's merges already in it) and gets the new ones; merges that would join two
/// points some requirement keeps apart are undone (the network is inconsistent there, which
/// the game reports as a loss, not as an error).
pub(super) fn merge_points(plan: &Plan, alias: &mut [usize]) {
    let n = alias.len();
    let mut movable = vec![false; n];
    for tl in plan.timelines.iter().filter(|t| t.resource.is_some()) {
        for t in &tl.tokens {
            for p in [t.start.index(), t.end.index()] {
                movable[p] = p < n && !plan.network.time_points[p].contingent;
            }
        }
    }
    for tl in plan.timelines.iter().filter(|t| t.resource.is_none()) {
        for t in &tl.tokens {
            for p in [t.start.index(), t.end.index()] {
                if p < n {
                    movable[p] = false;
                }
            }
        }
    }
    movable[0] = false;
    if !movable.iter().any(|&m| m) {
        return;
    }
    let before = alias.to_vec();
    let find = |alias: &[usize], mut p: usize| {
        while alias[p] != p {
            p = alias[p];
        }
        p
    };
    let nature = |p: usize| plan.network.time_points[p].contingent;
    loop {
        let mut changed = false;
        for r in &plan.network.requirements {
            let pinned = r.bounds.lb.as_finite() == Some(0) && r.bounds.ub.as_finite() == Some(0);
            let (a, b) = (find(alias, r.from.index()), find(alias, r.to.index()));
            if !pinned || a == b {
                continue;
            }
            let (x, y) = if movable[b] && !nature(a) {
                (b, a)
            } else if movable[a] && !nature(b) {
                (a, b)
            } else {
                continue;
            };
            alias[x] = y;
            changed = true;
        }
        if !changed {
            break;
        }
    }
    for p in 0..n {
        alias[p] = find(alias, p);
    }
    let apart = plan.network.requirements.iter().any(|r| {
        let (lo, hi) = (r.bounds.lb.as_finite(), r.bounds.ub.as_finite());
        alias[r.from.index()] == alias[r.to.index()]
            && before[r.from.index()] != before[r.to.index()]
            && (lo.is_some_and(|l| l > 0) || hi.is_some_and(|h| h < 0))
    });
    if apart {
        alias.copy_from_slice(&before);
    }
}

/// The resource events of `plan` on game points (`alias`: plan point → game point), before
/// the semantics' rewriting, and the levels they change.
pub(super) fn events(
    plan: &Plan,
    alias: &[usize],
) -> Result<(Vec<Level>, Vec<Effect>), EncodeError> {
    let mut levels = Vec::new();
    let mut effects = Vec::new();
    for tl in &plan.timelines {
        let Some(res) = tl.resource else { continue };
        let (min, max, initial) = match res {
            Resource::Renewable { capacity } => (0, capacity, 0),
            Resource::Consumable { min, max, initial } => (min, max, initial),
        };
        let level = levels.len();
        let (mut lo, mut hi) = (initial, initial);
        for tok in &tl.tokens {
            let what = || format!("{}: token {} {}", tl.qualified_name(), tok.id.0, tok.value);
            let kind = ActivityKind::of_value(&tok.value).ok_or_else(|| {
                EncodeError::Plan(format!("{} is not a resource activity", what()))
            })?;
            let renewable = matches!(res, Resource::Renewable { .. });
            if renewable != (kind == ActivityKind::Requirement) {
                return Err(EncodeError::Plan(format!(
                    "{} is not an activity of a {} resource",
                    what(),
                    if renewable { "renewable" } else { "consumable" }
                )));
            }
            // The game has no move that picks an amount: the plan must have bound it (the
            // search grounds every amount at its leaf).
            let a = match tok.amount() {
                Some((a, b)) if a == b => a,
                _ => return Err(EncodeError::Plan(format!("{} has no bound amount", what()))),
            };
            let neg = a.checked_neg().ok_or(EncodeError::Overflow(a))?;
            let (start, end) = (alias[tok.start.index()], alias[tok.end.index()]);
            let changes: &[(usize, i64)] = match kind {
                ActivityKind::Requirement => &[(start, a), (end, neg)],
                ActivityKind::Consumption => &[(start, neg)],
                ActivityKind::Production => &[(end, a)],
            };
            for &(point, delta) in changes {
                if delta < 0 {
                    lo = lo.checked_add(delta).ok_or(EncodeError::Overflow(delta))?;
                } else {
                    hi = hi.checked_add(delta).ok_or(EncodeError::Overflow(delta))?;
                }
                effects.push(Effect {
                    point,
                    level,
                    delta,
                });
            }
        }
        let range = (lo.min(min), hi.max(max));
        // tga's integers are 32-bit, as UPPAAL's.
        for v in [range.0, range.1] {
            if i32::try_from(v).is_err() {
                return Err(EncodeError::Overflow(v));
            }
        }
        levels.push(Level {
            var: format!("lvl_{}", ident(&format!("{}_{}", tl.component, tl.name))),
            min,
            max,
            initial,
            range,
        });
    }
    Ok((levels, effects))
}

impl GameNet {
    /// Places the resource events on the rewritten network: each point's change applies
    /// `D_r − δ(X)` ticks after its observation (at its real instant plus `D_r`, the largest
    /// delay among the resource's points; module docs, *Resources*): on its own edges when
    /// that is 0 (on the initial level for the origin), else on a controllable *effect point*
    /// tied to it by `[D_r − δ(X), D_r − δ(X)]`, one per source point and delay, in a lane of
    /// its own.
    pub(super) fn place_effects(
        &mut self,
        levels: Vec<Level>,
        events: Vec<Effect>,
    ) -> Result<(), EncodeError> {
        let n = self.names.len();
        let eps = if self.scale == 1 {
            vec![0; n]
        } else {
            let links = self
                .ctgs
                .iter()
                .map(|c| (c.activation, c.contingent, c.lo == c.hi));
            observation_delays(n, links)
                .ok_or_else(|| EncodeError::Plan("contingent links form a cycle".into()))?
        };
        // One shift per resource: only the order of its own events matters to a level, so
        // the deepest of its points sets it.
        let mut shift = vec![0i64; levels.len()];
        for ev in &events {
            shift[ev.level] = shift[ev.level].max(eps[ev.point]);
        }
        self.levels = levels;
        let mut effect_point: std::collections::HashMap<(usize, i64), usize> =
            std::collections::HashMap::new();
        let mut taken: std::collections::HashSet<String> =
            self.lanes.iter().map(|l| l.name.clone()).collect();
        for ev in events {
            let p = ev.point;
            let late = shift[ev.level] - eps[p];
            if late == 0 && Some(p) == self.origin {
                let lv = &mut self.levels[ev.level];
                lv.initial = lv
                    .initial
                    .checked_add(ev.delta)
                    .ok_or(EncodeError::Overflow(ev.delta))?;
                continue;
            }
            let point = if late == 0 {
                p
            } else if let Some(&e) = effect_point.get(&(p, late)) {
                e
            } else {
                let e = self.names.len();
                let mut name = format!("fx{p}_{late}");
                while !taken.insert(name.clone()) || self.names.contains(&name) {
                    name.push('_');
                }
                self.names.push(name.clone());
                self.reqs.push(Req {
                    from: p,
                    to: e,
                    lo: Some(late),
                    hi: Some(late),
                });
                self.lanes.push(Lane {
                    name,
                    points: vec![e],
                    locations: vec!["w0".into(), "goal".into()],
                    statevar: None,
                });
                effect_point.insert((p, late), e);
                e
            };
            self.effects.push(Effect { point, ..ev });
        }
        Ok(())
    }
}
