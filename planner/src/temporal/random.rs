//! Seeded generators of STNUs, for property tests and benchmarks.

use rand::Rng;

use super::{Stnu, TimePointId};

/// A random STNU: `n` points, `k` contingent links (disjoint contingent points, activation
/// points anywhere, possibly shared), `m` random requirements with bounds in `[-w, w]`.
pub fn random_stnu(rng: &mut impl Rng, n: usize, k: usize, m: usize, w: i64) -> Stnu {
    let mut net = Stnu::new();
    let points: Vec<TimePointId> = (0..n)
        .map(|i| net.add_time_point(format!("p{i}")).expect("fresh name"))
        .collect();
    let k = k.min(n / 2);
    // The last k points are contingent; activations are earlier points (no cycles).
    for j in 0..k {
        let c = n - k + j;
        let a = rng.gen_range(0..c);
        let lo = rng.gen_range(0..=w.max(1));
        let hi = lo + rng.gen_range(0..=w.max(1));
        net.add_contingent(points[a], points[c], lo, hi)
            .expect("well-formed link");
    }
    for _ in 0..m {
        let a = rng.gen_range(0..n);
        let mut b = rng.gen_range(0..n);
        if b == a {
            b = (a + 1) % n;
        }
        let lo = rng.gen_range(-w..=w);
        let hi = lo + rng.gen_range(0..=2 * w);
        let lower = rng.gen_bool(0.8).then_some(lo);
        let upper = rng.gen_bool(0.8).then_some(hi);
        net.add_requirement(points[a], points[b], lower, upper)
            .expect("well-formed link");
    }
    net
}

/// A small STNU of either kind, alternating with `i`: [`random_stnu`] (2–6 points, up to 3
/// contingent links, 1–6 requirements with bounds in `[-6, 6]`) for even `i`, a one-lane
/// [`plan_stnu`] of 4–7 points for odd `i`. The specification tests of the ε-reaction
/// reduction draw from it on both routes.
pub fn small_stnu(rng: &mut impl Rng, i: usize) -> Stnu {
    if i.is_multiple_of(2) {
        let (n, k, m) = (
            rng.gen_range(2..=6),
            rng.gen_range(0..=3),
            rng.gen_range(1..=6),
        );
        random_stnu(rng, n, k, m, 6)
    } else {
        let n = rng.gen_range(4..=7);
        plan_stnu(rng, n, 1)
    }
}

/// A plan-shaped STNU with about `n` points: an origin `Z`, `lanes` timelines of activities
/// (start and end points), one activity in five with an uncontrollable duration (so about
/// `n / 10` contingent links), activities in a lane in sequence with flexible gaps, some
/// synchronisations between lanes, and a horizon.
pub fn plan_stnu(rng: &mut impl Rng, n: usize, lanes: usize) -> Stnu {
    let mut net = Stnu::new();
    let z = net.add_time_point("Z").expect("fresh name");
    let activities = (n.saturating_sub(1) / 2).max(1);
    let per_lane = activities.div_ceil(lanes.max(1));
    let mut ends: Vec<Vec<(TimePointId, TimePointId)>> = vec![Vec::new(); lanes.max(1)];
    let mut count = 0;
    for (lane, acts) in ends.iter_mut().enumerate() {
        let mut prev = z;
        for i in 0..per_lane {
            if count == activities {
                break;
            }
            count += 1;
            let s = net
                .add_time_point(format!("s{lane}_{i}"))
                .expect("fresh name");
            let e = net
                .add_time_point(format!("e{lane}_{i}"))
                .expect("fresh name");
            let lo = rng.gen_range(1..=10);
            let hi = lo + rng.gen_range(0..=10);
            if count % 5 == 0 {
                net.add_contingent(s, e, lo, hi).expect("well-formed link");
            } else {
                net.add_requirement(s, e, Some(lo), Some(hi))
                    .expect("well-formed link");
            }
            let gap = rng.gen_range(0..=5);
            net.add_requirement(prev, s, Some(0), Some(gap + 20))
                .expect("well-formed link");
            prev = e;
            acts.push((s, e));
        }
        net.add_requirement(z, prev, Some(0), Some(60 * per_lane as i64))
            .expect("well-formed link");
    }
    // Synchronisations: an activity of one lane starts after an activity of an earlier lane
    // ends (earlier lanes only, so that the precedences stay acyclic).
    let syncs = activities / 4;
    for _ in 0..syncs {
        let l1 = rng.gen_range(0..ends.len());
        let l2 = rng.gen_range(0..ends.len());
        if l1 >= l2 || ends[l1].is_empty() || ends[l2].is_empty() {
            continue;
        }
        let i = rng.gen_range(0..ends[l1].len());
        let j = (i + rng.gen_range(0..3)).min(ends[l2].len() - 1);
        let (_, e1) = ends[l1][i];
        let (s2, _) = ends[l2][j];
        net.add_requirement(e1, s2, Some(0), None)
            .expect("well-formed link");
    }
    net
}

/// `net` with each contingent link's bounds replaced by `bounds(link)` (its points and
/// requirements as they are): random networks with lower bounds 0, say, from the generators
/// above.
pub fn with_contingent_bounds(
    net: &Stnu,
    mut bounds: impl FnMut(&super::ContingentLink) -> (i64, i64),
) -> Result<Stnu, super::TemporalError> {
    let mut out = Stnu::new();
    for x in net.time_points() {
        out.add_time_point(net.name(x))?;
    }
    for r in net.requirements() {
        out.add_requirement(r.from, r.to, r.lower, r.upper)?;
    }
    for c in net.contingents() {
        let (lower, upper) = bounds(c);
        out.add_contingent(c.activation, c.contingent, lower, upper)?;
    }
    Ok(out)
}
