//! Differential test: the game route (keen::encode's STNU → TGA encoding solved by tga::game)
//! against the native DC checker (planner::temporal), in both semantics, on seeded random STNUs.

use keen::vv::{compare_stnu, Semantics};
use planner::temporal::random::{plan_stnu, random_stnu};
use planner::temporal::{is_dc, Algorithm, Stnu};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tga::game::{SolveOptions, Verdict};

fn opts() -> SolveOptions {
    SolveOptions {
        max_states: 200_000,
        timeout: None,
    }
}

fn text(net: &Stnu) -> String {
    planner::temporal::write_text(net)
}

/// Runs `count` networks from `make` in both semantics; returns (games compared, networks
/// skipped in the instantaneous semantics, standard-DC count, instantaneous-DC count).
///
/// The native checker rejects contingent lower bounds 0 with instantaneous reaction, so those
/// networks are compared in the standard semantics only (and counted).
fn sweep(
    seed: u64,
    count: usize,
    make: impl Fn(&mut ChaCha8Rng) -> Stnu,
) -> (usize, usize, [usize; 2]) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut games, mut skipped, mut dc) = (0, 0, [0, 0]);
    let mut failures = Vec::new();
    for i in 0..count {
        let net = make(&mut rng);
        let zero_lower = net.contingents().iter().any(|c| c.lower == 0);
        for (s, sem) in [Semantics::Standard, Semantics::InstantaneousReaction]
            .into_iter()
            .enumerate()
        {
            if zero_lower && sem == Semantics::InstantaneousReaction {
                skipped += 1;
                continue;
            }
            // The two native algorithms agree first (else the oracle itself is in doubt).
            let morris = is_dc(&net, Algorithm::Morris, sem).unwrap();
            let r = compare_stnu(&net, sem, &opts()).unwrap();
            assert_eq!(
                morris,
                r.native,
                "Morris and RUL disagree on #{i}:\n{}",
                text(&net)
            );
            games += 1;
            dc[s] += usize::from(r.native);
            if !r.agree() {
                failures.push(format!(
                    "#{i} {sem:?}: native {} game {:?}\n{}",
                    r.native,
                    r.game,
                    text(&net)
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} disagreements:\n{}",
        failures.len(),
        failures.join("\n")
    );
    (games, skipped, dc)
}

#[test]
fn random_stnus_agree_in_both_semantics() {
    let (games, skipped, dc) = sweep(7, 3000, |rng| {
        let n = rng.gen_range(2..=5);
        let k = rng.gen_range(0..=2);
        let m = rng.gen_range(1..=5);
        random_stnu(rng, n, k, m, 6)
    });
    eprintln!("random STNUs: {games} games compared, {skipped} skipped (IR, lower bound 0), DC std {} / IR {}", dc[0], dc[1]);
    assert!(games >= 5000, "{games} games");
    // Both verdicts occur, else the sweep proves little.
    assert!(dc[0] > 300 && dc[0] < 2700, "standard DC count {}", dc[0]);
}

#[test]
fn plan_shaped_stnus_agree_in_both_semantics() {
    let (games, _, _) = sweep(11, 150, |rng| {
        let n = rng.gen_range(5..=7);
        plan_stnu(rng, n, 1)
    });
    assert!(games >= 250, "{games} games");
}

/// A network on which the two semantics differ: `X` must happen exactly when `C` does.
/// Instantaneous reaction observes `C` and executes `X` at that instant; the standard
/// semantics cannot react at the same instant.
#[test]
fn semantics_differ_on_reaction_at_the_same_instant() {
    let mut net = Stnu::new();
    let a = net.add_time_point("A").unwrap();
    let c = net.add_time_point("C").unwrap();
    let x = net.add_time_point("X").unwrap();
    net.add_contingent(a, c, 1, 10).unwrap();
    net.add_requirement(c, x, Some(0), Some(0)).unwrap();
    let std = compare_stnu(&net, Semantics::Standard, &opts()).unwrap();
    let ir = compare_stnu(&net, Semantics::InstantaneousReaction, &opts()).unwrap();
    assert_eq!((std.native, std.game), (false, Verdict::Losing));
    assert_eq!((ir.native, ir.game), (true, Verdict::Winning));
    // With a reaction window `X − C ∈ [0, 1]` both semantics say DC, by both routes.
    let mut net2 = Stnu::new();
    let a = net2.add_time_point("A").unwrap();
    let c = net2.add_time_point("C").unwrap();
    let x = net2.add_time_point("X").unwrap();
    net2.add_contingent(a, c, 1, 10).unwrap();
    net2.add_requirement(c, x, Some(0), Some(1)).unwrap();
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        let r = compare_stnu(&net2, sem, &opts()).unwrap();
        assert_eq!((r.native, r.game), (true, Verdict::Winning), "{sem:?}");
    }
}

/// Each reduction of the encoding alone, and all of them, give the plain encoding's verdict,
/// which is the native one (random and plan-shaped STNUs, both semantics).
#[test]
fn every_reduction_keeps_the_verdict() {
    use keen::encode::{EncodeOptions, GameNet};
    let variants = EncodeOptions::variants();
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let mut games = 0;
    for i in 0..400 {
        let net = if i % 2 == 0 {
            let n = rng.gen_range(2..=5);
            let k = rng.gen_range(0..=2);
            let m = rng.gen_range(1..=5);
            random_stnu(&mut rng, n, k, m, 6)
        } else {
            let n = rng.gen_range(4..=6);
            plan_stnu(&mut rng, n, 1)
        };
        let zero_lower = net.contingents().iter().any(|c| c.lower == 0);
        for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
            if zero_lower && sem == Semantics::InstantaneousReaction {
                continue;
            }
            let native = is_dc(&net, Algorithm::Rul, sem).unwrap();
            for v in &variants {
                let model = GameNet::from_stnu(&net, sem)
                    .unwrap()
                    .to_model_with(v)
                    .unwrap();
                let verdict = keen::vv::solve_model(&model, &opts()).unwrap();
                games += 1;
                assert_eq!(
                    verdict,
                    if native {
                        Verdict::Winning
                    } else {
                        Verdict::Losing
                    },
                    "#{i} {sem:?} {v:?}:\n{}\n{}",
                    text(&net),
                    model.xta
                );
            }
        }
    }
    assert!(games >= 3000, "{games} games");
}
