//! Property tests of DBMs and federations against brute force on rational grid points.
//!
//! Points are stored as numerators over `DEN = 12`, so half (6), quarter (3) and sixth (2)
//! grids are all exact. Why the oracles are exact, not just plausible:
//! - zones here have integer constants; along a delay ray from a half-integer point, membership
//!   of a zone changes only at half-integer delays, so sampling delays on the quarter grid visits
//!   every point and every open interval between change points: `up`, `down` and `Pred_t`
//!   oracles are exact on half-integer base points. The same holds along one clock axis for
//!   `free` and `assign`. Beyond the largest constant of every zone involved, membership along a
//!   ray is constant, so a finite delay range suffices.
//! - a non-empty zone with integer constants over `k` clocks contains a point on the
//!   `1/(k+1)` grid (a whole region lies in it); for zones with every clock bounded by 6, the
//!   quarter grid on `[0, 6]` therefore decides emptiness exactly for `k ≤ 3`, and inclusion too
//!   (the difference of two such zones is a union of such zones).

use proptest::prelude::*;
use tga::bound::Bound;
use tga::dbm::Dbm;
use tga::federation::Federation;

const DEN: i64 = 12;

/// `(i, j, c, strict)`: `x_i − x_j ≺ c`.
type Constraint = (usize, usize, i64, bool);

fn cases() -> u32 {
    if cfg!(debug_assertions) {
        120
    } else {
        1000
    }
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: cases(),
        ..ProptestConfig::default()
    }
}

fn bound(c: i64, strict: bool) -> Bound {
    Bound::new(c, strict).unwrap()
}

fn sat(cs: &[Constraint], p: &[i64]) -> bool {
    p.iter().all(|&v| v >= 0)
        && cs.iter().all(|&(i, j, c, s)| {
            let d = p[i] - p[j];
            if s {
                d < c * DEN
            } else {
                d <= c * DEN
            }
        })
}

fn build(dim: usize, cs: &[Constraint]) -> Dbm {
    let mut d = Dbm::universe(dim);
    for &(i, j, c, s) in cs {
        d.constrain(i, j, bound(c, s));
    }
    d
}

/// Constraint lists over `dim`; when `bounded`, every clock also gets `x ≤ c` with `c ≤ 6`.
fn constraints(dim: usize, bounded: bool) -> impl Strategy<Value = Vec<Constraint>> {
    let one = (0..dim, 0..dim, -6i64..=6, any::<bool>());
    let extra = prop::collection::vec(0i64..=6, dim - 1);
    (prop::collection::vec(one, 0..6), extra).prop_map(move |(mut cs, ups)| {
        if bounded {
            for (k, u) in ups.into_iter().enumerate() {
                cs.push((k + 1, 0, u, false));
            }
        }
        cs
    })
}

/// All points with coordinates `0, step, 2·step, …, max` (numerators over `DEN`).
fn grid(dim: usize, step: i64, max: i64) -> Vec<Vec<i64>> {
    let mut pts = vec![vec![0i64]];
    for _ in 1..dim {
        let mut next = Vec::new();
        for p in &pts {
            let mut v = 0;
            while v <= max {
                let mut q = p.clone();
                q.push(v);
                next.push(q);
                v += step;
            }
        }
        pts = next;
    }
    pts
}

/// The half grid up to 7 (2 clocks) or 6 (3 clocks), for membership checks.
fn half_grid(dim: usize) -> Vec<Vec<i64>> {
    let max = if dim <= 3 { 7 } else { 6 };
    grid(dim, DEN / 2, max * DEN)
}

/// The quarter grid on `[0, 6]`, exact for emptiness of bounded zones.
fn quarter_grid(dim: usize) -> Vec<Vec<i64>> {
    grid(dim, DEN / 4, 6 * DEN)
}

fn max_constant(zones: &[&Dbm]) -> i64 {
    zones
        .iter()
        .flat_map(|z| z.entries().iter().filter_map(|b| b.constant()))
        .map(i64::abs)
        .max()
        .unwrap_or(0)
}

fn shifted(p: &[i64], d: i64) -> Vec<i64> {
    p.iter()
        .enumerate()
        .map(|(i, &v)| if i == 0 { 0 } else { v + d })
        .collect()
}

/// Delay samples (quarter grid) up to beyond every constant of the zones.
fn delays(limit_const: i64) -> impl Iterator<Item = i64> {
    (0..=(limit_const + 2) * DEN).step_by((DEN / 4) as usize)
}

/// Values of one clock axis (quarter grid) up to beyond every constant and coordinate.
fn axis(limit: i64) -> impl Iterator<Item = i64> {
    (0..=limit).step_by((DEN / 4) as usize)
}

fn dim_and<T: std::fmt::Debug, S: Strategy<Value = T>>(
    f: impl Fn(usize) -> S,
) -> impl Strategy<Value = (usize, T)> {
    (2usize..=4).prop_flat_map(move |dim| (Just(dim), f(dim)))
}

fn fed(dim: usize, zones: &[Vec<Constraint>]) -> Federation {
    let mut f = Federation::empty(dim);
    for cs in zones {
        f.add(build(dim, cs));
    }
    f
}

fn feds(dim: usize, bounded: bool) -> impl Strategy<Value = Vec<Vec<Constraint>>> {
    prop::collection::vec(constraints(dim, bounded), 0..4)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn closure_matches_constraints((dim, cs) in dim_and(|d| constraints(d, false))) {
        let z = build(dim, &cs);
        for p in half_grid(dim) {
            prop_assert_eq!(z.contains_scaled(&p, DEN), sat(&cs, &p), "point {:?}", p);
        }
        // Canonical: closing again changes nothing; a batch build agrees with incremental.
        if !z.is_empty() {
            let mut again = z.clone();
            prop_assert!(again.close());
            prop_assert_eq!(&again, &z);
            let mut entries = Dbm::universe(dim).entries().to_vec();
            for &(i, j, c, s) in &cs {
                let b = bound(c, s);
                if b < entries[i * dim + j] { entries[i * dim + j] = b; }
            }
            prop_assert_eq!(&Dbm::from_entries(dim, &entries), &z);
        }
    }

    #[test]
    fn emptiness_is_exact((dim, cs) in dim_and(|d| constraints(d, true))) {
        let z = build(dim, &cs);
        let witness = quarter_grid(dim).into_iter().any(|p| sat(&cs, &p));
        prop_assert_eq!(z.is_empty(), !witness);
    }

    #[test]
    fn intersection_and_inclusion((dim, (a, b)) in dim_and(|d| (constraints(d, true), constraints(d, true)))) {
        let za = build(dim, &a);
        let zb = build(dim, &b);
        let mut zi = za.clone();
        let nonempty = zi.intersect(&zb);
        let mut all_in = true;
        let mut any_common = false;
        for p in quarter_grid(dim) {
            let (ia, ib) = (sat(&a, &p), sat(&b, &p));
            prop_assert_eq!(zi.contains_scaled(&p, DEN), ia && ib);
            all_in &= !ia || ib;
            any_common |= ia && ib;
        }
        prop_assert_eq!(nonempty, any_common);
        prop_assert_eq!(za.intersects(&zb), any_common);
        prop_assert_eq!(za.is_subset_of(&zb), all_in);
    }

    #[test]
    fn up_and_down((dim, cs) in dim_and(|d| constraints(d, false))) {
        let z = build(dim, &cs);
        let mut up = z.clone();
        up.up();
        let mut down = z.clone();
        down.down();
        let c = max_constant(&[&z]);
        for p in half_grid(dim) {
            let min = p[1..].iter().copied().min().unwrap_or(0);
            let in_up = (0..=min).step_by((DEN / 4) as usize).any(|d| z.contains_scaled(&shifted(&p, -d), DEN));
            let in_down = delays(c).any(|d| z.contains_scaled(&shifted(&p, d), DEN));
            prop_assert_eq!(up.contains_scaled(&p, DEN), in_up, "up at {:?}", p);
            prop_assert_eq!(down.contains_scaled(&p, DEN), in_down, "down at {:?}", p);
        }
    }

    #[test]
    fn assign_and_free((dim, cs, x, v) in dim_and(|d| constraints(d, false)).prop_flat_map(|(d, cs)| (Just(d), Just(cs), 1..d, 0i64..=4))) {
        let z = build(dim, &cs);
        let mut freed = z.clone();
        freed.free(x);
        let mut assigned = z.clone();
        assigned.assign(x, v).unwrap();
        let c = max_constant(&[&z]);
        for p in half_grid(dim) {
            let exists = axis((c + 9) * DEN).any(|w| {
                let mut q = p.clone();
                q[x] = w;
                z.contains_scaled(&q, DEN)
            });
            prop_assert_eq!(freed.contains_scaled(&p, DEN), exists, "free at {:?}", p);
            prop_assert_eq!(assigned.contains_scaled(&p, DEN), exists && p[x] == v * DEN, "assign at {:?}", p);
        }
    }

    #[test]
    fn extrapolation_is_sound_and_covering(
        (dim, cs, lu) in dim_and(|d| constraints(d, false)).prop_flat_map(|(d, cs)| {
            (Just(d), Just(cs), prop::collection::vec((-1i64..=4, -1i64..=4), d))
        })
    ) {
        let z = build(dim, &cs);
        let lower: Vec<i64> = lu.iter().map(|&(l, _)| l).collect();
        let upper: Vec<i64> = lu.iter().map(|&(_, u)| u).collect();
        let max: Vec<i64> = lu.iter().map(|&(l, u)| l.max(u)).collect();
        let mut em = z.clone();
        em.extrapolate_max_bounds(&max);
        let mut elu = z.clone();
        elu.extrapolate_lu(&lower, &upper);
        let mut elu_m = z.clone();
        elu_m.extrapolate_lu(&max, &max);
        prop_assert!(z.is_subset_of(&em));
        prop_assert!(z.is_subset_of(&elu));
        // Extra_M ⊆ Extra⁺_M (= Extra⁺_LU with L = U = M): the LU+ operator is coarser.
        prop_assert!(em.is_subset_of(&elu_m));
        // Both are fixpoints-stable: extrapolating twice gives the same zone.
        let mut twice = elu.clone();
        twice.extrapolate_lu(&lower, &upper);
        prop_assert_eq!(&twice, &elu);
        // Soundness: every point of Extra⁺_LU(Z) is LU-simulated by a point of Z
        // (Behrmann et al. 2006: Extra⁺_LU(Z) ⊆ a_≼LU(Z)). Checked with two clocks, where the
        // witness polyhedron (half-integer constants) has a point on the sixth grid.
        if dim == 3 {
            let c = max_constant(&[&z]);
            let witnesses: Vec<Vec<i64>> = grid(dim, DEN / 6, (c + 10) * DEN)
                .into_iter()
                .filter(|w| z.contains_scaled(w, DEN))
                .collect();
            let simulated = |v: &[i64], w: &[i64], lo: &[i64], up: &[i64]| {
                (1..dim).all(|x| {
                    let (lx, ux) = (lo[x] * DEN, up[x] * DEN);
                    let l_ok = lo[x] < 0 || lx < w[x];
                    let u_ok = up[x] < 0 || ux < v[x];
                    w[x] == v[x] || (l_ok && w[x] < v[x]) || (u_ok && v[x] < w[x])
                })
            };
            for v in half_grid(dim) {
                if elu.contains_scaled(&v, DEN) {
                    prop_assert!(
                        witnesses.iter().any(|w| simulated(&v, w, &lower, &upper)),
                        "{:?} in Extra+LU({}) = {} has no LU witness", v, z, elu
                    );
                }
                if em.contains_scaled(&v, DEN) {
                    prop_assert!(
                        witnesses.iter().any(|w| simulated(&v, w, &max, &max)),
                        "{:?} in Extra_M({}) = {} has no M witness", v, z, em
                    );
                }
            }
        }
    }

    #[test]
    fn dbm_subtraction((dim, (a, b)) in dim_and(|d| (constraints(d, false), constraints(d, false)))) {
        let za = build(dim, &a);
        let zb = build(dim, &b);
        let pieces = za.subtract(&zb);
        for z in &pieces {
            prop_assert!(!z.is_empty());
            let mut c = z.clone();
            c.close();
            prop_assert_eq!(&c, z);
        }
        for p in half_grid(dim) {
            let n = pieces.iter().filter(|z| z.contains_scaled(&p, DEN)).count();
            let expect = sat(&a, &p) && !sat(&b, &p);
            prop_assert_eq!(n, usize::from(expect), "point {:?}", p);
        }
    }

    #[test]
    fn federation_set_operations((dim, (fa, fb)) in dim_and(|d| (feds(d, true), feds(d, true)))) {
        let a = fed(dim, &fa);
        let b = fed(dim, &fb);
        let mut u = a.clone();
        u.union_with(&b);
        let i = a.intersect(&b);
        let s = a.subtract(&b);
        let mut reduced = u.clone();
        reduced.reduce();
        let in_f = |zs: &[Vec<Constraint>], p: &[i64]| zs.iter().any(|cs| sat(cs, p));
        let mut a_in_b = true;
        let mut a_nonempty = false;
        for p in quarter_grid(dim) {
            let (ia, ib) = (in_f(&fa, &p), in_f(&fb, &p));
            prop_assert_eq!(a.contains_scaled(&p, DEN), ia);
            prop_assert_eq!(u.contains_scaled(&p, DEN), ia || ib);
            prop_assert_eq!(reduced.contains_scaled(&p, DEN), ia || ib);
            prop_assert_eq!(i.contains_scaled(&p, DEN), ia && ib);
            prop_assert_eq!(s.contains_scaled(&p, DEN), ia && !ib);
            a_in_b &= !ia || ib;
            a_nonempty |= ia;
        }
        prop_assert_eq!(a.is_subset_of(&b), a_in_b);
        prop_assert_eq!(a.is_empty(), !a_nonempty);
        prop_assert!(reduced.len() <= u.len());
        prop_assert!(reduced.set_eq(&u));
        let mut merged = u.clone();
        merged.merge();
        prop_assert!(merged.len() <= u.len());
        prop_assert!(merged.set_eq(&u));
        if let Some((first, rest)) = a.zones().split_first() {
            let hull = rest.iter().fold(first.clone(), |h, z| h.hull(z));
            let mut closed = hull.clone();
            closed.close();
            prop_assert_eq!(&closed, &hull);
            for z in a.zones() {
                prop_assert!(z.is_subset_of(&hull));
            }
        }
        // No zone of a reduced federation is covered by the others.
        for k in 0..reduced.len() {
            let mut others = Federation::empty(dim);
            for (m, z) in reduced.zones().iter().enumerate() {
                if m != k { others.add(z.clone()); }
            }
            prop_assert!(!Federation::from_dbm(reduced.zones()[k].clone()).is_subset_of(&others));
        }
    }

    #[test]
    fn federation_timed_predecessors((dim, (fg, fb)) in dim_and(|d| (feds(d, false), feds(d, false)))) {
        let g = fed(dim, &fg);
        let b = fed(dim, &fb);
        let pred = Federation::pred_t(&g, &b);
        let down = g.down();
        let up = g.up();
        let refs: Vec<&Dbm> = g.zones().iter().chain(b.zones()).collect();
        let c = max_constant(&refs);
        for p in half_grid(dim) {
            // Statuses along the ray p + d, d on the quarter grid (exact, see the module doc).
            let mut safe = true;
            let mut in_pred = false;
            let mut in_down = false;
            for d in delays(c) {
                let q = shifted(&p, d);
                if b.contains_scaled(&q, DEN) { safe = false; }
                if g.contains_scaled(&q, DEN) {
                    in_down = true;
                    if safe { in_pred = true; }
                }
            }
            prop_assert_eq!(pred.contains_scaled(&p, DEN), in_pred, "Pred_t at {:?}", p);
            prop_assert_eq!(down.contains_scaled(&p, DEN), in_down, "down at {:?}", p);
            let min = p[1..].iter().copied().min().unwrap_or(0);
            let in_up = (0..=min).step_by((DEN / 4) as usize).any(|d| g.contains_scaled(&shifted(&p, -d), DEN));
            prop_assert_eq!(up.contains_scaled(&p, DEN), in_up, "up at {:?}", p);
        }
    }

    #[test]
    fn federation_edge_predecessor(
        (dim, ft, guard, ups) in dim_and(|d| (feds(d, false), constraints(d, false))).prop_flat_map(|(d, (ft, g))| {
            (Just(d), Just(ft), Just(g), prop::collection::vec((1..d, 0i64..=3), 0..3))
        })
    ) {
        let target = fed(dim, &ft);
        let gz = build(dim, &guard);
        let pre = target.pre_edge(&gz, &ups).unwrap();
        for p in half_grid(dim) {
            let mut q = p.clone();
            for &(x, v) in &ups { q[x] = v * DEN; }
            let expect = sat(&guard, &p) && ft.iter().any(|cs| sat(cs, &q));
            prop_assert_eq!(pre.contains_scaled(&p, DEN), expect, "pre at {:?}", p);
        }
    }
}

/// Pred_t on a case computed by hand: one clock, good `x ∈ [4, 5]`, bad `x ∈ [2, 3]`: only the
/// valuations past the bad interval can wait into the good one, and those in the good one.
#[test]
fn pred_t_by_hand() {
    let zone = |lo: i64, hi: i64| {
        let mut z = Dbm::universe(2);
        z.constrain(1, 0, bound(hi, false));
        z.constrain(0, 1, bound(-lo, false));
        z
    };
    let g = Federation::from_dbm(zone(4, 5));
    let b = Federation::from_dbm(zone(2, 3));
    let p = Federation::pred_t(&g, &b);
    let expect = {
        let mut z = Dbm::universe(2);
        z.constrain(1, 0, bound(5, false));
        z.constrain(0, 1, bound(-3, true)); // x > 3
        Federation::from_dbm(z)
    };
    assert!(p.set_eq(&expect), "got {p:?}");
    // Two bad pieces around a gap: from x < 2 the gap (3, 4) cannot be reached safely.
    let g = Federation::from_dbm(zone(6, 7));
    let mut b = Federation::from_dbm(zone(1, 2));
    b.add(zone(4, 5));
    let p = Federation::pred_t(&g, &b);
    let mut expect = Dbm::universe(2);
    expect.constrain(1, 0, bound(7, false));
    expect.constrain(0, 1, bound(-5, true));
    assert!(p.set_eq(&Federation::from_dbm(expect)), "got {p:?}");
}

proptest! {
    #![proptest_config(config())]

    /// The minimal constraint set rebuilds the zone, and no constraint of it can be dropped.
    #[test]
    fn minimal_constraints_are_equivalent_and_minimal((dim, cs) in dim_and(|d| constraints(d, false))) {
        let z = build(dim, &cs);
        let min = z.minimal_constraints();
        let rebuild = |skip: Option<usize>| {
            let mut d = Dbm::universe(dim);
            for (k, &(i, j, b)) in min.iter().enumerate() {
                if Some(k) != skip {
                    d.constrain(i, j, b);
                }
            }
            d
        };
        if z.is_empty() {
            prop_assert!(rebuild(None).is_empty());
            return Ok(());
        }
        prop_assert_eq!(&rebuild(None), &z);
        for k in 0..min.len() {
            prop_assert_ne!(&rebuild(Some(k)), &z, "constraint {:?} of {:?} is redundant", min[k], min);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Boundary values (issue #19): constants near every limit of `tga::bound`, checked against an
// exact closure over `i128` and against the small-constant oracles above through the two maps
// that commute with every zone operation: scaling (`v ↦ K·v`) and delay by `T` (`v ↦ v + T`).
// ---------------------------------------------------------------------------------------------

use tga::bound::{ConstantOutOfRange, MAX_CONSTANT, MAX_DIFFERENCE};

/// `x_i − x_j ≺ c` with a constant of any size (built with `Bound::difference`).
type BigConstraint = (usize, usize, i64, bool);

/// The raw code of a bound in `i128` (same encoding as `Bound`, infinity `i128::MAX`), so that
/// no sum of the reference closure can overflow.
fn ref_code(c: i128, strict: bool) -> i128 {
    2 * c + i128::from(!strict)
}

fn ref_add(a: i128, b: i128) -> i128 {
    if a == i128::MAX || b == i128::MAX {
        i128::MAX
    } else {
        a + b - ((a | b) & 1)
    }
}

/// The canonical entries of `∧ cs ∧ x ≥ 0` by Floyd–Warshall over `i128`, or `None` when empty.
fn ref_close(dim: usize, cs: &[BigConstraint]) -> Option<Vec<i128>> {
    let mut m = vec![i128::MAX; dim * dim];
    for k in 0..dim {
        m[k * dim + k] = ref_code(0, false);
        m[k] = ref_code(0, false);
    }
    for &(i, j, c, s) in cs {
        let b = ref_code(i128::from(c), s);
        if i != j && b < m[i * dim + j] {
            m[i * dim + j] = b;
        }
        if i == j && b < ref_code(0, false) {
            return None;
        }
    }
    for k in 0..dim {
        for i in 0..dim {
            for j in 0..dim {
                let s = ref_add(m[i * dim + k], m[k * dim + j]);
                if s < m[i * dim + j] {
                    m[i * dim + j] = s;
                }
            }
        }
    }
    (0..dim)
        .all(|i| m[i * dim + i] >= ref_code(0, false))
        .then_some(m)
}

/// Every finite entry's constant within `±MAX_DIFFERENCE`: codes from `(−MAX_DIFFERENCE, <)`
/// to `(MAX_DIFFERENCE, ≤)`. (The codes are not symmetric: `(−MAX_DIFFERENCE − 1, ≤)` has the
/// same absolute code as `(MAX_DIFFERENCE, ≤)` and is out of range.)
fn ref_in_range(m: &[i128]) -> bool {
    let lo = ref_code(-i128::from(MAX_DIFFERENCE), true);
    let hi = ref_code(i128::from(MAX_DIFFERENCE), false);
    m.iter().all(|&r| r == i128::MAX || (lo..=hi).contains(&r))
}

fn entries_i128(z: &Dbm) -> Vec<i128> {
    z.entries()
        .iter()
        .map(|b| {
            if b.is_inf() {
                i128::MAX
            } else {
                i128::from(b.raw())
            }
        })
        .collect()
}

fn big_bound(c: i64, strict: bool) -> Bound {
    Bound::difference(c, strict).expect("drawn in the zone range")
}

fn build_big(dim: usize, cs: &[BigConstraint]) -> Dbm {
    let mut d = Dbm::universe(dim);
    for &(i, j, c, s) in cs {
        d.constrain(i, j, big_bound(c, s));
    }
    d
}

/// Constants at and around every limit, and small ones to mix with them.
fn near_limit() -> impl Strategy<Value = i64> {
    let m = MAX_CONSTANT;
    let d = MAX_DIFFERENCE;
    prop_oneof![
        -6i64..=6,
        prop_oneof![
            Just(m),
            Just(m - 1),
            Just(-m),
            Just(-m + 1),
            (m - 8..=m),
            (-m..=-m + 8)
        ],
        prop_oneof![
            Just(d),
            Just(d - 1),
            Just(-d),
            Just(-d + 1),
            (d - 8..=d),
            (-d..=-d + 8)
        ],
        prop_oneof![
            Just(d / 2),
            Just(d / 2 + 1),
            Just(-d / 2),
            Just(d / 3),
            Just(-d / 3 - 1)
        ],
    ]
}

fn big_constraints(dim: usize) -> impl Strategy<Value = Vec<BigConstraint>> {
    prop::collection::vec((0..dim, 0..dim, near_limit(), any::<bool>()), 0..10)
}

/// A chain `x_1 ≥ c_0`, `x_{k+1} − x_k ≥ c_k` (or `≤`): lower bounds are sums of many
/// near-limit constants.
fn chain_constraints() -> impl Strategy<Value = (usize, Vec<BigConstraint>)> {
    (2usize..=9).prop_flat_map(|dim| {
        let step = prop_oneof![
            Just(MAX_CONSTANT),
            (MAX_CONSTANT - 2..=MAX_CONSTANT),
            Just(MAX_DIFFERENCE / 4),
            Just(MAX_DIFFERENCE / 8 + 1),
        ];
        (
            Just(dim),
            prop::collection::vec((step, any::<bool>(), any::<bool>()), dim - 1),
        )
            .prop_map(|(dim, steps)| {
                let cs = steps
                    .into_iter()
                    .enumerate()
                    .map(|(k, (c, strict, lower))| {
                        // x_{k+1} − x_k ≥ c is x_k − x_{k+1} ≤ −c (k = 0: the reference clock).
                        if lower {
                            (k, k + 1, -c, strict)
                        } else {
                            (k + 1, k, c, strict)
                        }
                    })
                    .collect();
                (dim, cs)
            })
    })
}

/// What every zone built from `cs` must satisfy, against the exact closure: it is empty only
/// when the reference is; it is overflowed when the reference leaves the range; and when it is
/// neither, its entries are the reference's. (Overflow may also be reported for a zone whose
/// final entries fit, when an intermediate closure did not: that is conservative.)
fn check_against_reference(dim: usize, cs: &[BigConstraint], z: &Dbm) -> Result<(), TestCaseError> {
    let reference = ref_close(dim, cs);
    if z.is_empty() {
        prop_assert!(
            reference.is_none(),
            "a non-empty zone was found empty: {:?}",
            cs
        );
        return Ok(());
    }
    match reference {
        None => prop_assert!(
            z.overflowed(),
            "an empty zone is neither empty nor overflowed"
        ),
        Some(r) if !ref_in_range(&r) => {
            prop_assert!(z.overflowed(), "out-of-range entries were stored: {:?}", cs)
        }
        Some(r) => {
            if !z.overflowed() {
                prop_assert_eq!(entries_i128(z), r, "constraints {:?}", cs);
            }
        }
    }
    Ok(())
}

/// Equal zones: both empty (whose entries are not a normal form), or the same entries.
fn same(a: &Dbm, b: &Dbm) -> bool {
    (a.is_empty() && b.is_empty()) || a == b
}

fn scale_constraints(cs: &[Constraint], k: i64) -> Vec<Constraint> {
    cs.iter().map(|&(i, j, c, s)| (i, j, c * k, s)).collect()
}

fn scaled_fed(f: &Federation, k: i64) -> Federation {
    let mut out = Federation::empty(f.dim());
    for z in f.zones() {
        out.add(z.scaled(k).expect("in range"));
    }
    out
}

/// Scale factors that put the small oracles' constants (|c| ≤ 6, and sums of a few) at the
/// model limit and beyond.
fn big_scale() -> impl Strategy<Value = i64> {
    prop_oneof![
        Just(MAX_CONSTANT / 6),
        Just(MAX_CONSTANT / 6 - 1),
        Just((1i64 << 40) + 1),
        Just(MAX_CONSTANT / 8),
    ]
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn near_limit_closure_matches_reference((dim, cs) in dim_and(big_constraints)) {
        let z = build_big(dim, &cs);
        check_against_reference(dim, &cs, &z)?;
        // The batch build (full closure) obeys the same contract.
        let mut entries = Dbm::universe(dim).entries().to_vec();
        for &(i, j, c, s) in &cs {
            let b = big_bound(c, s);
            if b < entries[i * dim + j] { entries[i * dim + j] = b; }
        }
        check_against_reference(dim, &cs, &Dbm::from_entries(dim, &entries))?;
        // Without overflow, operations on such zones match the reference of their constraints.
        let reference = ref_close(dim, &cs);
        if let (false, Some(_)) = (z.overflowed(), &reference) {
            let mut up = z.clone();
            up.up();
            let up_cs: Vec<BigConstraint> = (0..dim).flat_map(|i| (0..dim).map(move |j| (i, j)))
                .filter(|&(i, j)| i != j && j != 0 && !z.get(i, j).is_inf())
                .map(|(i, j)| (i, j, z.get(i, j).constant().unwrap(), z.get(i, j).is_strict()))
                .collect();
            check_against_reference(dim, &up_cs, &up)?;
            // Intersection with itself shifted by one constraint at the limit.
            let mut w = z.clone();
            let extra = (dim - 1, 0, MAX_DIFFERENCE, false);
            w.constrain(extra.0, extra.1, big_bound(extra.2, extra.3));
            let mut both = cs.clone();
            both.push(extra);
            check_against_reference(dim, &both, &w)?;
        }
    }

    #[test]
    fn sums_of_many_near_limit_constraints((dim, cs) in chain_constraints()) {
        let z = build_big(dim, &cs);
        check_against_reference(dim, &cs, &z)?;
        // A chain of lower bounds only grows: no intermediate exceeds the result, so overflow
        // is reported exactly when the result leaves the range.
        let reference = ref_close(dim, &cs).expect("a chain of lower bounds is satisfiable");
        prop_assert_eq!(z.overflowed(), !ref_in_range(&reference));
        // Overflow is sticky: nothing brings the zone back.
        if z.overflowed() {
            let mut w = z.clone();
            w.up();
            w.down();
            w.reset(1);
            prop_assert!(w.constrain(1, 0, Bound::le(0).unwrap()));
            prop_assert!(w.overflowed() && !w.is_empty());
        }
    }

    #[test]
    fn scaling_to_the_limit_commutes(
        (dim, (a, b), k) in dim_and(|d| (constraints(d, false), constraints(d, false))).prop_flat_map(|(d, ab)| (Just(d), Just(ab), big_scale()))
    ) {
        let (za, zb) = (build(dim, &a), build(dim, &b));
        let (ka, kb) = (build(dim, &scale_constraints(&a, k)), build(dim, &scale_constraints(&b, k)));
        prop_assert!(!ka.overflowed() && !kb.overflowed());
        prop_assert!(same(&ka, &za.scaled(k).unwrap()));
        let mut i1 = za.clone();
        i1.intersect(&zb);
        let mut i2 = ka.clone();
        i2.intersect(&kb);
        prop_assert!(same(&i2, &i1.scaled(k).unwrap()));
        prop_assert_eq!(ka.intersects(&kb), za.intersects(&zb));
        prop_assert_eq!(ka.is_subset_of(&kb), za.is_subset_of(&zb));
        for (op, f) in [("up", Dbm::up as fn(&mut Dbm)), ("down", Dbm::down), ("free", |z: &mut Dbm| z.free(1))] {
            let (mut s, mut l) = (za.clone(), ka.clone());
            f(&mut s);
            f(&mut l);
            prop_assert!(same(&l, &s.scaled(k).unwrap()), "{}", op);
        }
        let (mut s, mut l) = (za.clone(), ka.clone());
        s.assign(1, 3).unwrap();
        l.assign(1, 3 * k).unwrap();
        prop_assert!(same(&l, &s.scaled(k).unwrap()));
        let lu: Vec<i64> = (0..dim as i64).map(|x| x % 4 - 1).collect();
        let lu_k: Vec<i64> = lu.iter().map(|&v| if v < 0 { v } else { v * k }).collect();
        let (mut s, mut l) = (za.clone(), ka.clone());
        s.extrapolate_lu(&lu, &lu);
        l.extrapolate_lu(&lu_k, &lu_k);
        prop_assert!(same(&l, &s.scaled(k).unwrap()));
        // Subtraction and Pred_t: the same sets, point by point on the scaled grid.
        let diff = Federation::from_dbm(ka.clone()).subtract_dbm(&kb);
        prop_assert!(diff.set_eq(&scaled_fed(&Federation::from_dbm(za.clone()).subtract_dbm(&zb), k)));
        let pred = Federation::pred_t(&Federation::from_dbm(ka.clone()), &Federation::from_dbm(kb.clone()));
        let small = Federation::pred_t(&Federation::from_dbm(za.clone()), &Federation::from_dbm(zb.clone()));
        prop_assert!(!pred.overflowed());
        prop_assert!(pred.set_eq(&scaled_fed(&small, k)));
        for p in half_grid(dim) {
            let big: Vec<i64> = p.iter().map(|&v| v * k).collect();
            prop_assert_eq!(ka.contains_scaled(&big, DEN), sat(&a, &p), "point {:?}", p);
            prop_assert_eq!(diff.contains_scaled(&big, DEN), sat(&a, &p) && !sat(&b, &p), "point {:?}", p);
            prop_assert_eq!(pred.contains_scaled(&big, DEN), small.contains_scaled(&p, DEN), "point {:?}", p);
        }
    }

    #[test]
    fn delaying_to_the_limit_commutes(
        (dim, (a, b), t) in dim_and(|d| (constraints(d, true), constraints(d, true))).prop_flat_map(|(d, ab)| {
            (Just(d), Just(ab), prop_oneof![
                Just(MAX_CONSTANT), Just(MAX_DIFFERENCE / 2), Just(MAX_DIFFERENCE - 6),
                (MAX_DIFFERENCE - 13..=MAX_DIFFERENCE),
            ])
        })
    ) {
        // Z + T: every bound against the reference clock moves by T, and x ≥ T for every
        // clock (the images of x ≥ 0).
        let shift = |cs: &[Constraint]| -> Vec<BigConstraint> {
            let mut out: Vec<BigConstraint> = cs.iter().map(|&(i, j, c, s)| match (i, j) {
                (_, 0) if i != 0 => (i, 0, c + t, s),
                (0, _) if j != 0 => (0, j, c - t, s),
                _ => (i, j, c, s),
            }).collect();
            out.extend((1..dim).map(|x| (0, x, -t, false)));
            out
        };
        let (sa, sb) = (shift(&a), shift(&b));
        // Constants past the range cannot be written; the cases keep those that can.
        prop_assume!(sa.iter().chain(&sb).all(|&(_, _, c, _)| c.abs() <= MAX_DIFFERENCE));
        let (ta, tb) = (build_big(dim, &sa), build_big(dim, &sb));
        check_against_reference(dim, &sa, &ta)?;
        check_against_reference(dim, &sb, &tb)?;
        prop_assume!(!ta.overflowed() && !tb.overflowed());
        let mut meet = ta.clone();
        let nonempty = meet.intersect(&tb);
        let pieces = ta.subtract(&tb);
        let mut up = ta.clone();
        up.up();
        // Points on the quarter grid (DEN 4 keeps T·DEN within i64), moved by T.
        const Q: i64 = 4;
        let moved = |p: &[i64]| -> Vec<i64> {
            p.iter().enumerate().map(|(i, &v)| if i == 0 { 0 } else { v + t * Q }).collect()
        };
        let mut any_common = false;
        let mut all_in = true;
        for p in grid(dim, 1, 6 * Q) {
            let small: Vec<i64> = p.iter().map(|&v| v * (DEN / Q)).collect();
            let (ia, ib) = (sat(&a, &small), sat(&b, &small));
            let q = moved(&p);
            prop_assert_eq!(ta.contains_scaled(&q, Q), ia, "point {:?}", p);
            if !meet.overflowed() {
                prop_assert_eq!(meet.contains_scaled(&q, Q), ia && ib, "point {:?}", p);
            }
            if pieces.iter().all(|z| !z.overflowed()) {
                let n = pieces.iter().filter(|z| z.contains_scaled(&q, Q)).count();
                prop_assert_eq!(n, usize::from(ia && !ib), "point {:?}", p);
            }
            if !up.overflowed() {
                prop_assert!(!ia || up.contains_scaled(&q, Q));
            }
            any_common |= ia && ib;
            all_in &= !ia || ib;
        }
        if !meet.overflowed() {
            prop_assert_eq!(nonempty, any_common);
        }
        prop_assert_eq!(ta.intersects(&tb) && !meet.overflowed(), any_common && !meet.overflowed());
        prop_assert_eq!(ta.is_subset_of(&tb), all_in);
    }
}

#[test]
fn constructors_refuse_extremes() {
    for c in [
        i64::MIN,
        i64::MIN + 1,
        -MAX_CONSTANT - 1,
        MAX_CONSTANT + 1,
        i64::MAX - 1,
        i64::MAX,
    ] {
        assert_eq!(Bound::new(c, false), Err(ConstantOutOfRange(c)));
        assert_eq!(Bound::lt(c), Err(ConstantOutOfRange(c)));
        let mut z = Dbm::universe(3);
        assert_eq!(z.assign(1, c), Err(ConstantOutOfRange(c)));
        assert_eq!(z, Dbm::universe(3), "a refused assignment changes nothing");
        assert!(Federation::universe(3).pre_assign(&[(2, c)]).is_err());
    }
    for c in [i64::MIN, -MAX_DIFFERENCE - 1, MAX_DIFFERENCE + 1, i64::MAX] {
        assert_eq!(Bound::difference(c, true), None);
    }
    for raw in [i64::MIN, i64::MIN + 1, i64::MAX - 1, -(1 << 62), 1 << 62] {
        assert_eq!(Bound::from_raw(raw), None, "{raw}");
    }
    assert_eq!(Dbm::universe(2).assign(1, -1), Err(ConstantOutOfRange(-1)));
    // Scaling past the range is refused, not wrapped.
    let mut z = Dbm::universe(2);
    z.constrain(1, 0, Bound::le(MAX_CONSTANT).unwrap());
    assert!(z.scaled(1 << 4).is_some());
    assert!(z.scaled(1 << 5).is_none());
    assert!(z.scaled(i64::MAX).is_none());
    // A sum made by a caller outside the range puts the zone into the overflow state.
    let top = Bound::difference(MAX_DIFFERENCE, false).unwrap();
    let mut w = Dbm::universe(3);
    assert!(w.constrain(1, 0, top.add(top)));
    assert!(w.overflowed() && !w.is_empty());
    let mut entries = Dbm::universe(2).entries().to_vec();
    entries[2] = top.add(Bound::le(1).unwrap());
    assert!(Dbm::from_entries(2, &entries).overflowed());
}

/// An overflowed zone is never lost: every operation keeps it or gives an overflowed result,
/// and every federation holding it says so.
#[test]
fn overflow_is_absorbing() {
    let top = Bound::difference(MAX_DIFFERENCE, false).unwrap();
    let mut bad = Dbm::universe(3);
    bad.constrain(1, 0, top);
    assert!(!bad.overflowed());
    bad.constrain(2, 1, top); // x2 ≤ 2·MAX_DIFFERENCE
    assert!(bad.overflowed() && !bad.is_empty());
    let mut normal = Dbm::universe(3);
    normal.constrain(1, 0, Bound::le(5).unwrap());
    let empty = {
        let mut e = Dbm::universe(3);
        e.constrain(1, 0, Bound::lt(0).unwrap());
        e
    };
    assert!(empty.is_empty());
    type Op = fn(&mut Dbm);
    let unary: [(&str, Op); 7] = [
        ("close", |z| {
            z.close();
        }),
        ("up", Dbm::up),
        ("down", Dbm::down),
        ("free", |z| z.free(1)),
        ("reset", |z| z.reset(2)),
        ("extrapolate", |z| z.extrapolate_lu(&[0, 3, 3], &[0, 3, 3])),
        ("constrain", |z| {
            z.constrain(1, 2, Bound::le(0).unwrap());
        }),
    ];
    for (name, f) in unary {
        let mut z = bad.clone();
        f(&mut z);
        assert!(z.overflowed(), "{name}");
    }
    for other in [&normal, &bad] {
        let mut z = other.clone();
        assert!(z.intersect(&bad) && z.overflowed());
        let mut z = bad.clone();
        assert!(z.intersect(other) && z.overflowed());
        assert!(bad.intersects(other) && other.intersects(&bad));
        assert!(!bad.is_subset_of(other) && !other.is_subset_of(&bad));
        assert!(bad.hull(other).overflowed() && other.hull(&bad).overflowed());
        assert!(bad.subtract(other).iter().all(Dbm::overflowed));
        assert!(!other.subtract(&bad).is_empty());
        assert!(other.subtract(&bad).iter().all(Dbm::overflowed));
    }
    // The empty set is exact whatever the other operand.
    let mut z = empty.clone();
    assert!(!z.intersect(&bad) && z.is_empty());
    assert!(empty.subtract(&bad).is_empty());
    assert_eq!(bad.subtract(&empty), vec![bad.clone()]);
    assert_eq!(bad.integer_point(), None);
    assert_eq!(bad.scaled(2), None);
    assert_eq!(bad.to_string(), "overflow");
    let fb = Federation::from_dbm(bad.clone());
    let fnormal = Federation::from_dbm(normal.clone());
    assert!(fb.overflowed() && !fb.is_empty());
    let mut u = fnormal.clone();
    u.union_with(&fb);
    assert!(u.overflowed());
    u.reduce();
    u.merge();
    assert!(u.overflowed());
    assert!(fnormal.intersect(&fb).overflowed());
    assert!(fnormal.subtract(&fb).overflowed());
    assert!(fb.subtract(&fnormal).overflowed());
    assert!(!fnormal.contains_dbm(&bad) && !fb.contains_dbm(&normal));
    assert!(!fb.is_subset_of(&fnormal) && !fnormal.is_subset_of(&fb));
    assert!(Federation::pred_t(&fb, &fnormal).overflowed());
    assert!(Federation::pred_t(&fnormal, &fb).overflowed());
    assert!(fb.down().overflowed() && fb.up().overflowed());
    assert!(fb.pre_edge(&normal, &[(1, 0)]).unwrap().overflowed());
}
