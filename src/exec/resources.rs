//! The resource bounds of one execution: the levels a schedule gives every resource of the
//! plan, checked after all the events of each tick (the semantics of
//! [`planner::plan::Resource`], independently of the game's encoding of it).

use planner::plan::{ActivityKind, Plan, Resource};

use super::units;

/// The resource bounds `schedule` (ticks, `k` per plan unit) breaks, one line each.
///
/// An amount still open (`[lo, hi]`) is checked at both ends: every activity changes its
/// level one way only (a requirement holds, a consumption takes, a production gives), so the
/// highest level at an instant is the one with every amount at its raising end, the lowest
/// the one with every amount at its lowering end.
pub(crate) fn violations(plan: &Plan, schedule: &[Option<i64>], k: i64) -> Vec<String> {
    let mut out = Vec::new();
    for tl in &plan.timelines {
        let Some(res) = tl.resource else { continue };
        let (min, max, initial) = match res {
            Resource::Renewable { capacity } => (0, capacity, 0),
            Resource::Consumable { min, max, initial } => (min, max, initial),
        };
        // `(tick, change at the raising end, change at the lowering end)`.
        let mut events: Vec<(i64, i128, i128)> = Vec::new();
        for tok in &tl.tokens {
            let (Some(kind), Some((lo, hi))) = (ActivityKind::of_value(&tok.value), tok.amount())
            else {
                out.push(format!(
                    "{}: token {} ({}) is not a resource activity with an amount",
                    tl.qualified_name(),
                    tok.id.0,
                    tok.display_value()
                ));
                continue;
            };
            let (lo, hi) = (i128::from(lo), i128::from(hi));
            let at = |p: planner::plan::TimePointId| schedule.get(p.index()).copied().flatten();
            let mut push = |tick: Option<i64>, raise: i128, lower: i128| {
                if let Some(t) = tick {
                    events.push((t, raise, lower));
                }
            };
            match kind {
                ActivityKind::Requirement => {
                    push(at(tok.start), hi, lo);
                    push(at(tok.end), -hi, -lo);
                }
                ActivityKind::Consumption => push(at(tok.start), -lo, -hi),
                ActivityKind::Production => push(at(tok.end), hi, lo),
            }
        }
        // The initial level is the level of the origin's instant when nothing happens there.
        events.push((0, 0, 0));
        events.sort_by_key(|e| e.0);
        let (mut high, mut low) = (i128::from(initial), i128::from(initial));
        let mut i = 0;
        while i < events.len() {
            let tick = events[i].0;
            while i < events.len() && events[i].0 == tick {
                high += events[i].1;
                low += events[i].2;
                i += 1;
            }
            if high > i128::from(max) {
                out.push(format!(
                    "resource {} at {}: level {high} above its maximum {max}",
                    tl.qualified_name(),
                    units(tick, k)
                ));
            }
            if low < i128::from(min) {
                out.push(format!(
                    "resource {} at {}: level {low} below its minimum {min}",
                    tl.qualified_name(),
                    units(tick, k)
                ));
            }
        }
    }
    out
}
