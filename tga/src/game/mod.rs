//! Timed games: on-the-fly solving, winning strategies, counter-strategies, time-optimal
//! strategies, for networks of timed game automata with UPPAAL-TIGA's semantics.
//!
//! # Semantics (UPPAAL-TIGA)
//!
//! A concrete state is a discrete state (locations, integers) with a clock valuation. Every
//! edge is controllable (the controller's) or uncontrollable (the environment's). The rules,
//! each pinned by a test of `tests/game_semantics.rs` (test name in brackets):
//!
//! 1. **Controller moves.** At any moment the controller either waits or takes an enabled
//!    controllable move [`controller_can_wait_then_move`].
//! 2. **Environment moves.** The environment may take an enabled uncontrollable move at any
//!    moment, including while the controller waits [`environment_preempts_a_wait`].
//! 3. **Precedence at the same instant.** If the controller and the environment can both move
//!    at the same instant, the environment may go first: a state where the controller would
//!    win by moving now is losing if an uncontrollable move enabled at that very instant leads
//!    to a losing state [`environment_wins_ties`]. (This is why [`Federation::pred_t`] excludes
//!    the end point of a delay from the bad set.)
//! 4. **Synchronisations.** A synchronisation is controllable only if every edge in it is
//!    [`mixed_synchronisation_is_uncontrollable`] ([`crate::model::Network::is_controllable`]).
//! 5. **Forced moves.** When time cannot pass (an invariant's upper bound is reached, or an
//!    urgent / committed location or urgent channel forbids delay) and no controllable move is
//!    enabled, an enabled uncontrollable move is forced: the state is winning if every enabled
//!    uncontrollable move leads to a winning state and at least one is enabled
//!    [`forced_move_at_invariant_bound`]. With neither move possible the play is stuck, which
//!    is losing for reachability [`timelock_is_losing`]. When a controllable move *is* enabled
//!    there, the controller must take one (the environment may still go first): it cannot
//!    block time itself to make the environment move [`controller_cannot_block_time`].
//! 6. **Reachability.** `control: A<> ψ` is won by plays that reach a state satisfying `ψ`;
//!    `control: A[ φ U ψ ]` additionally requires `φ` in every state before `ψ`, delays
//!    included [`until_requires_phi_on_the_way`]. The environment may always just wait, so the
//!    controller can never rely on an uncontrollable move happening [`environment_may_wait`].
//! 7. **Strict invariants** (`x < c`) have no last instant, so rule 5 is ill-defined for them:
//!    games with a strict upper-bound invariant are rejected with
//!    [`GameError::StrictInvariant`] [`strict_invariant_rejected`].
//! 8. **Safety.** `control: A[] φ` is won by plays that stay in `φ` forever (a stuck play stays
//!    in `φ`). As in reachability the controller commits to a delay and a move, and the
//!    environment may answer at any instant up to and including it: the controller keeps `φ`
//!    from a valuation that can reach a controllable move out of the losing states without
//!    meeting, on the way or at that instant, `¬φ` or an uncontrollable move into the losing
//!    states, or that can wait forever without meeting them [`safety_game`]. The losing states
//!    are the least fixpoint, grown on the fly like `Win`, so "losing" is decided early.
//!
//! # Algorithm
//!
//! [`solve`] is the symbolic on-the-fly algorithm of Cassez, David, Fleury, Larsen and Lime
//! (CONCUR 2005): symbolic states `(q, Z)` (`Z` delay-closed within the invariant, extrapolated)
//! are explored forward breadth-first; winning is a property of concrete states, so the winning
//! federation `Win[q]` is kept per *discrete* state and shared by its symbolic states. It only
//! grows: a symbolic state is re-evaluated whenever the value of a discrete state it moves into
//! grows (or that of its own, through a delay):
//!
//! `Win[q] ∪= Pred_t(Win[q] ∪ ψ ∪ cPred ∪ Forced, (uPred ∪ ¬φ) − ψ) ∩ Z`
//!
//! where `cPred` are the valuations of `Z` with a controllable move into the target's `Win`,
//! `uPred` those with an uncontrollable move out of it (the move's image minus `Win`), and
//! `Forced` rule 5. The moves are those of the valuations of `Z` themselves, so `Win[q]` holds
//! only winning valuations whatever `Z` is: an unexplored successor has only its goal valuations
//! winning, the result is sound at every moment, and the solver stops as soon as the initial
//! valuation wins. At the fixpoint the explored zones, closed under moves and delays, contain
//! every reachable valuation and `Win` is exact on them. This freedom in `Z` is what
//! [`Exploration`] uses: by default one zone per discrete state, the convex hull of all zones
//! reached there ([`Cover::Hull`]), with `Extra⁺_LU` extrapolation, so that the interleavings of
//! concurrent resets do not multiply the states. Zones inside the goal or the avoid set keep
//! their initial value and are not explored further.
//!
//! # Numeric range
//!
//! Constants beyond [`crate::bound::MAX_CONSTANT`] are refused ([`GameError::Constant`]), and a
//! zone that outgrows the DBM's range stops the solve with [`GameError::Overflow`] rather than
//! deciding on a wrong zone ([`GameError::is_range_limit`] tells both apart from the other
//! errors; `keen solve` prints them as unknown within limits, exit 3). The explored zones are
//! extrapolated, so their entries stay within a few times the model's largest constant:
//! overflow needs constants near the limit.
//!
//! ```
//! use tga::game::{solve, SolveOptions, Verdict};
//! let src = "clock x; process P() { state a { x <= 2 }, goal, bad; init a;
//!            trans a -> goal { guard x >= 1; }, a -u-> bad { guard x > 1; }; } system P;";
//! let net = tga::model::Network::compile(&tga::xta::parse(src, "m.xta").unwrap()).unwrap();
//! let q = tga::query::parse_query("control: A<> P.goal", "q").unwrap();
//! let game = solve(&net, &q, &SolveOptions::default()).unwrap();
//! assert_eq!(game.verdict(), Verdict::Winning); // move at exactly x = 1
//! let strategy = game.strategy().unwrap();
//! assert!(strategy.to_text().contains("take transition P.a -> P.goal"));
//! ```
//!
//! [`Federation::pred_t`]: crate::federation::Federation::pred_t
//! [`controller_can_wait_then_move`]: #semantics-uppaal-tiga
//! [`environment_preempts_a_wait`]: #semantics-uppaal-tiga
//! [`environment_wins_ties`]: #semantics-uppaal-tiga
//! [`mixed_synchronisation_is_uncontrollable`]: #semantics-uppaal-tiga
//! [`forced_move_at_invariant_bound`]: #semantics-uppaal-tiga
//! [`timelock_is_losing`]: #semantics-uppaal-tiga
//! [`controller_cannot_block_time`]: #semantics-uppaal-tiga
//! [`until_requires_phi_on_the_way`]: #semantics-uppaal-tiga
//! [`environment_may_wait`]: #semantics-uppaal-tiga
//! [`strict_invariant_rejected`]: #semantics-uppaal-tiga
//! [`safety_game`]: #semantics-uppaal-tiga

mod arena;
mod cli;
mod counter;
mod optimal;
mod sim;
mod solver;
mod strategy;
mod zone_text;

pub use cli::{solve_command, ControlOptions};
pub use counter::{play_counter, CounterNode, CounterStrategy};
pub use optimal::{solve_time_optimal, OptimalResult, TimeBound};
pub use sim::{
    check_all_plays, play, EnvOption, Environment, PlayOutcome, RandomEnvironment,
    ScriptedEnvironment, ScriptedMove,
};
pub use solver::{
    solve, solve_with, Cover, Exploration, Extrapolation, Game, GameStats, SolveOptions, Verdict,
};
pub use strategy::{Decision, Strategy, StrategyJson};

use crate::model::{EvalError, ModelError};

/// Why a game could not be solved.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GameError {
    #[error("{0}")]
    Model(#[from] ModelError),
    #[error("{0}")]
    Eval(#[from] EvalError),
    #[error("location {process}.{location} has the strict invariant `{constraint}`: games need non-strict upper bounds (`<=`), which have a last instant at which a move is forced")]
    StrictInvariant {
        process: String,
        location: String,
        constraint: String,
    },
    #[error("not a control query: `{0}` (expected `control: A<> φ`, `control: A[ φ U ψ ]` or `control: A[] φ`)")]
    NotAControlQuery(String),
    #[error("unsupported in games: {0}")]
    Unsupported(String),
    #[error("clock constant out of range: {0}")]
    Constant(#[from] crate::bound::ConstantOutOfRange),
    /// A zone outgrew the DBM's range: the game is unknown, never decided on a wrong zone.
    #[error("{0}")]
    Overflow(#[from] crate::bound::DifferenceOverflow),
}

impl GameError {
    /// True for the errors of the supported numeric range (a constant or a clock difference
    /// too large): the model is valid, the answer is unknown within this tool's limits.
    pub fn is_range_limit(&self) -> bool {
        matches!(self, GameError::Constant(_) | GameError::Overflow(_))
    }
}

/// `Err` naming `at` when `overflowed`.
pub(crate) fn in_range(overflowed: bool, at: impl FnOnce() -> String) -> Result<(), GameError> {
    if overflowed {
        Err(crate::bound::DifferenceOverflow { at: at() }.into())
    } else {
        Ok(())
    }
}
