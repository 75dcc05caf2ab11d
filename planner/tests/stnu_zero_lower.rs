//! Contingent links with lower bound 0 are decided in both semantics (issue 16): with
//! instantaneous reaction nature may end such a link at the instant it starts, and the
//! controller may still react in that instant.

use planner::temporal::random::{random_stnu, with_contingent_bounds};
use planner::temporal::{
    check_with, dispatchable_with, read_text, simulate, Algorithm, NatureStrategy, Semantics, Stnu,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const NATURES: [NatureStrategy; 5] = [
    NatureStrategy::Uniform,
    NatureStrategy::Extremes,
    NatureStrategy::Earliest,
    NatureStrategy::Latest,
    NatureStrategy::Reactive,
];

fn verdict(net: &Stnu, semantics: Semantics) -> bool {
    let morris = check_with(net, Algorithm::Morris, semantics)
        .unwrap()
        .is_dc();
    let rul = check_with(net, Algorithm::Rul, semantics).unwrap().is_dc();
    assert_eq!(
        morris,
        rul,
        "Morris and RUL⁻ disagree in {semantics}:\n{}",
        planner::temporal::write_text(net)
    );
    morris
}

#[test]
fn hand_solved_lower_bounds_0() {
    // (network, DC in the standard semantics, DC with instantaneous reaction)
    let cases = [
        // X exactly at C, which may come at A's instant: only an instant reaction works.
        ("ctg A C [0, 10]\nreq C X [0, 0]\n", false, true),
        // X at least 1 before C, which may come with A: X first, A one later.
        ("ctg A C [0, 10]\nreq X C [1, +inf]\n", true, true),
        // ... but not if X must also follow A.
        (
            "ctg A C [0, 10]\nreq X C [1, +inf]\nreq A X [0, +inf]\n",
            false,
            false,
        ),
        // X no later than C and not before A: X with A.
        (
            "ctg A C [0, 10]\nreq X C [0, +inf]\nreq A X [0, +inf]\n",
            true,
            true,
        ),
        // X within 2 after C, C activating D at once: react to C, then to D.
        (
            "ctg A C [0, 4]\nctg C D [0, 3]\nreq D X [0, 0]\nreq C X [0, 5]\n",
            false,
            true,
        ),
        // Z is the origin: C may come at Z, and X must come before C.
        ("ctg Z C [0, 5]\nreq X C [1, +inf]\n", false, false),
    ];
    for (text, standard, instantaneous) in cases {
        let net = read_text("case", text).unwrap();
        assert_eq!(
            verdict(&net, Semantics::Standard),
            standard,
            "standard:\n{text}"
        );
        assert_eq!(
            verdict(&net, Semantics::InstantaneousReaction),
            instantaneous,
            "instantaneous:\n{text}"
        );
    }
}

#[test]
fn rul_is_not_asked_where_its_rules_fail() {
    // A cannot wait for the C it activates: RUL⁻'s UPPER⁻ with l = 0 would keep only A ≥ A.
    let net = read_text("self", "ctg A C [0, 11]\nreq A C [-5, 5]\n").unwrap();
    for semantics in [Semantics::Standard, Semantics::InstantaneousReaction] {
        let v = check_with(&net, Algorithm::Rul, semantics).unwrap();
        assert!(!v.is_dc(), "{semantics}");
        let expected = match semantics {
            Semantics::Standard => Algorithm::Rul,
            Semantics::InstantaneousReaction => Algorithm::Morris,
        };
        assert_eq!(v.algorithm, expected, "{semantics}");
        assert!(v.conflict().is_some());
    }
}

/// Random small networks whose links mostly start at 0: the checkers agree, and on every
/// DC one the dispatcher keeps every constraint against every nature (nature ending links at
/// their activation's instant included).
#[test]
fn dispatching_lower_bounds_0_never_fails() {
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let (mut dc, mut zero, mut runs) = (0, 0, 0);
    for _ in 0..600 {
        let n = rng.gen_range(3..=7);
        let (k, m) = (rng.gen_range(1..=3), rng.gen_range(1..=6));
        let drawn = random_stnu(&mut rng, n, k, m, 6);
        // The same network with lower bounds 0 on most links.
        let net = with_contingent_bounds(&drawn, |c| {
            let lower = if rng.gen_bool(0.75) { 0 } else { c.lower };
            (lower, c.upper.max(lower))
        })
        .unwrap();
        zero += net
            .contingents()
            .iter()
            .filter(|c| c.lower == 0 && c.upper > 0)
            .count();
        for semantics in [Semantics::Standard, Semantics::InstantaneousReaction] {
            if !verdict(&net, semantics) {
                continue;
            }
            dc += 1;
            let form = dispatchable_with(&net, semantics).unwrap().unwrap();
            for nature in NATURES {
                for _ in 0..20 {
                    let sim = simulate(&net, &form, nature, &mut rng);
                    assert!(
                        sim.violations.is_empty(),
                        "{semantics}, {nature:?}: {:?}\n{}",
                        sim.violations,
                        planner::temporal::write_text(&net)
                    );
                    runs += 1;
                }
            }
        }
    }
    assert!(
        zero > 300 && dc > 100,
        "{zero} links from 0, {dc} DC networks"
    );
    eprintln!("{zero} links with lower bound 0, {dc} DC (network, semantics) pairs, {runs} runs");
}
