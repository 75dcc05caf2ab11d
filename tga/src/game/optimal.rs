//! Time-optimal reachability: the least time bound within which the controller can force the
//! goal against every environment, with a strategy achieving it.
//!
//! A global clock `#t` (never reset, not part of the model) is added, and the game
//! `A[ φ U (ψ ∧ #t ≺ b) ]` is solved for bounds `b`. Winning is monotone in `b`, so an
//! exponential search for a winning bound followed by a binary search over the bounds
//! `(c, <) < (c, ≤) < (c + 1, <)` finds the least one. With integer constants the worst-case
//! time of a winning strategy is either attained at an integer (`≤ c`) or approached from
//! below without being attained (`< c`); both are represented exactly.

use super::arena::{Arena, Objective};
use super::solver::{Exploration, Game, Mode, SolveOptions, Verdict};
use super::GameError;
use crate::bound::{Bound, ConstantOutOfRange};
use crate::dbm::Dbm;
use crate::model::Network;
use crate::query::{ControlObjective, Formula, Query};

/// A time bound `< value` or `≤ value`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct TimeBound {
    pub value: i64,
    pub strict: bool,
}

impl std::fmt::Display for TimeBound {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}{}",
            if self.strict { "< " } else { "<= " },
            self.value
        )
    }
}

/// Result of [`solve_time_optimal`].
pub struct OptimalResult<'n> {
    /// Verdict of the untimed game (and `Unknown` if the search hit a limit).
    pub verdict: Verdict,
    /// The least worst-case time bound, when winning.
    pub optimal: Option<TimeBound>,
    /// The game solved at the optimal bound (its strategy achieves it; the extra clock `#t` is
    /// the time elapsed since the start), or the untimed game when not winning.
    pub game: Game<'n>,
    /// Number of games solved by the search.
    pub games_solved: usize,
}

/// Largest bound tried by the exponential search.
const MAX_BOUND: i64 = 1 << 24;

fn objective(net: &Network, q: &Query) -> Result<(Objective, Option<i64>), GameError> {
    let Query::Control {
        objective,
        time_optimal,
    } = q
    else {
        return Err(GameError::NotAControlQuery(q.to_string()));
    };
    let f = |e| Formula::compile(net, e).map_err(GameError::from);
    let obj = match objective {
        ControlObjective::Reach(g) => Objective {
            keep: f(&crate::expr::Expr::Bool(true))?,
            goal: Some(f(g)?),
        },
        ControlObjective::Until(p, g) => Objective {
            keep: f(p)?,
            goal: Some(f(g)?),
        },
        _ => {
            return Err(GameError::Unsupported(
                "time-optimal strategies need a reachability objective (`A<>` or `A[ U ]`)".into(),
            ))
        }
    };
    // `control_t*(u, g)`: `u` bounds the time we look for.
    let cap = match time_optimal.as_deref() {
        Some([u, _]) => Some(
            crate::model::compile::Compiler::for_queries(net)
                .constant(u)
                .map_err(|_| {
                    GameError::Unsupported(format!("time bound `{u}` is not a constant"))
                })?,
        ),
        _ => None,
    };
    Ok((obj, cap))
}

fn solve_bounded<'n>(
    net: &'n Network,
    q: &Query,
    b: Option<Bound>,
    opts: &SolveOptions,
) -> Result<Game<'n>, GameError> {
    let (obj, _) = objective(net, q)?;
    let dim = net.dim() + 1;
    let (extra, max) = match b {
        Some(b) => {
            let mut z = Dbm::universe(dim);
            z.constrain(dim - 1, 0, b);
            (Some(z), b.constant().unwrap_or(0))
        }
        None => (None, -1),
    };
    let arena = Arena::new(net, obj, 1, max, extra, Exploration::default())?;
    Game::run(arena, Mode::Reach, opts)
}

/// Solves `q` (a reachability `control:` or `control_t*` query) for the least worst-case time.
pub fn solve_time_optimal<'n>(
    net: &'n Network,
    q: &Query,
    opts: &SolveOptions,
) -> Result<OptimalResult<'n>, GameError> {
    let (_, cap) = objective(net, q)?;
    let mut solved = 1;
    let untimed = solve_bounded(net, q, None, opts)?;
    if untimed.verdict() != Verdict::Winning {
        return Ok(OptimalResult {
            verdict: untimed.verdict(),
            optimal: None,
            game: untimed,
            games_solved: solved,
        });
    }
    let cap = cap.unwrap_or(MAX_BOUND).min(MAX_BOUND);
    // Exponential search for a winning `≤ hi`.
    let mut hi = 1i64;
    let mut best = loop {
        let g = solve_bounded(net, q, Some(Bound::le(hi)?), opts)?;
        solved += 1;
        match g.verdict() {
            Verdict::Winning => break g,
            Verdict::Unknown => {
                return Ok(OptimalResult {
                    verdict: Verdict::Unknown,
                    optimal: None,
                    game: g,
                    games_solved: solved,
                })
            }
            Verdict::Losing if hi >= cap => {
                return Ok(OptimalResult {
                    verdict: Verdict::Unknown,
                    optimal: None,
                    game: g,
                    games_solved: solved,
                })
            }
            Verdict::Losing => hi = (hi * 2).min(cap),
        }
    };
    // Binary search over raw bound codes in (lo, hi]: `lo` loses, `hi` wins.
    let mut lo_raw = Bound::le(hi / 2)?.raw();
    if hi == 1 {
        lo_raw = Bound::lt(0)?.raw();
    }
    let mut hi_raw = Bound::le(hi)?.raw();
    while hi_raw - lo_raw > 1 {
        let mid = lo_raw + (hi_raw - lo_raw) / 2;
        // Between two valid codes: in range.
        let mid_bound = Bound::from_raw(mid).ok_or(ConstantOutOfRange(mid >> 1))?;
        let g = solve_bounded(net, q, Some(mid_bound), opts)?;
        solved += 1;
        match g.verdict() {
            Verdict::Winning => {
                hi_raw = mid;
                best = g;
            }
            Verdict::Losing => lo_raw = mid,
            Verdict::Unknown => {
                return Ok(OptimalResult {
                    verdict: Verdict::Unknown,
                    optimal: None,
                    game: g,
                    games_solved: solved,
                })
            }
        }
    }
    let b = Bound::from_raw(hi_raw).ok_or(ConstantOutOfRange(hi_raw >> 1))?;
    let optimal = TimeBound {
        value: b.constant().unwrap_or(0),
        strict: b.is_strict(),
    };
    Ok(OptimalResult {
        verdict: Verdict::Winning,
        optimal: Some(optimal),
        game: best,
        games_solved: solved,
    })
}
