//! The tick loop shared by every executive played against nature.
//!
//! [`play`] drives an [`Executor`] tick by tick: it delivers nature's occurrences (each
//! contingent point once, when nature picked it), asks the executor what to do, lets nature
//! pick every contingent point whose activation has just happened, and jumps to the next tick
//! at which anything can happen. The planner's [`super::simulate`] plays its [`super::Dispatcher`]
//! this way; other executives (a timed-game strategy, say) implement [`Executor`] to be played
//! by the very same rules, so that their runs compare draw for draw.

use rand::Rng;

use super::{NatureStrategy, Simulation, TimePointId};

/// What an executor says at a tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Move {
    /// It executed something now: ask again at the same tick, after nature has answered.
    Acted,
    /// Nothing to do before this tick unless an observation arrives earlier; `None`: only
    /// observations can make progress.
    Wait(Option<i64>),
    /// Every time point has happened.
    Done,
}

/// An executive as [`play`] drives it, on the integer tick grid of its network.
pub trait Executor {
    /// Records the observation, at tick `tick`, of contingent point `p`; the error says why
    /// the executive refuses it.
    fn observe(&mut self, p: TimePointId, tick: i64) -> Result<(), String>;
    /// Executes what is due at tick `now` (every observation of ticks ≤ `now` delivered), and
    /// says what is next; the error says why the execution failed.
    fn decide(&mut self, now: i64) -> Result<Move, String>;
    /// Execution (controllable points) or observation (contingent points) tick of every point
    /// so far.
    fn schedule(&self) -> &[Option<i64>];
    /// Ticks between a contingent point's occurrence and its observation (0 if controllable).
    fn observation_delay(&self, p: TimePointId) -> i64;
    /// How many leading points of [`Executor::schedule`] a run reports (later ones are the
    /// executive's own bookkeeping, e.g. copies of activation points).
    fn points(&self) -> usize;
}

/// Plays `exec` against nature for at most `rounds` rounds (each executes or observes at
/// least one point, or advances time), and returns the real schedule (occurrence ticks: the
/// observation delay taken off) of the first [`Executor::points`] points, with what went
/// wrong.
///
/// `contingents` lists nature's points `(point, activation, min, max)` (ticks, observation to
/// observation), in the order nature draws them; `nature` says how each one is picked. A
/// failed decision, or observations the executor refused (all those of the tick are still
/// delivered), end the run. Running out of rounds leaves the unfinished points unscheduled.
pub fn play(
    exec: &mut impl Executor,
    contingents: &[(TimePointId, TimePointId, i64, i64)],
    nature: impl Fn(TimePointId) -> NatureStrategy,
    rounds: usize,
    rng: &mut impl Rng,
) -> Simulation {
    // Indexed like `contingents`: nature's pick and the window it was picked in.
    let mut fire: Vec<Option<i64>> = vec![None; contingents.len()];
    let mut window: Vec<Option<(i64, i64)>> = vec![None; contingents.len()];
    let mut violations = Vec::new();
    let mut now = 0i64;
    for _round in 0..rounds {
        for (i, &(p, ..)) in contingents.iter().enumerate() {
            if fire[i] == Some(now) {
                fire[i] = None;
                if let Err(e) = exec.observe(p, now) {
                    violations.push(e);
                }
            }
        }
        if !violations.is_empty() {
            break;
        }
        let decision = match exec.decide(now) {
            Ok(d) => d,
            Err(e) => {
                violations.push(e);
                break;
            }
        };
        let acted = decision == Move::Acted;
        // Nature answers every activation that has just been executed or observed.
        for (i, &(p, a, lo, hi)) in contingents.iter().enumerate() {
            let Some(ta) = exec.schedule()[a.index()] else {
                continue;
            };
            let strategy = nature(p);
            if window[i].is_none() && exec.schedule()[p.index()].is_none() {
                let (lo, hi) = (ta + lo, ta + hi);
                window[i] = Some((lo, hi));
                fire[i] = Some(match strategy {
                    NatureStrategy::Uniform => rng.gen_range(lo..=hi),
                    NatureStrategy::Extremes => {
                        if rng.gen_bool(0.5) {
                            lo
                        } else {
                            hi
                        }
                    }
                    NatureStrategy::Earliest => lo,
                    NatureStrategy::Latest | NatureStrategy::Reactive => hi,
                });
            }
            if strategy == NatureStrategy::Reactive && acted {
                if let (Some((lo, hi)), Some(f)) = (window[i], fire[i]) {
                    if lo <= now + 1 && now < hi && now + 1 < f {
                        fire[i] = Some(now + 1);
                    }
                }
            }
        }
        let next = match decision {
            Move::Done => break,
            // Stay on this tick: nature may answer, then the executor says what is next.
            Move::Acted => continue,
            Move::Wait(t) => t,
        };
        let next_fire = fire.iter().flatten().min().copied();
        now = match (next, next_fire) {
            (Some(a), Some(b)) => a.min(b),
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => {
                violations.push(format!("stuck at tick {now}: nothing can happen"));
                break;
            }
        };
    }
    let schedule = (0..exec.points())
        .map(|p| exec.schedule()[p].map(|t| t - exec.observation_delay(TimePointId(p as u32))))
        .collect();
    Simulation {
        schedule,
        violations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// Point 0 is executed at the first tick it is asked about; point 1 is nature's, in
    /// `[0 + min, 0 + max]` observed `delay` ticks late. Counts the decisions asked for.
    struct Toy {
        time: [Option<i64>; 2],
        delay: i64,
        refuse: bool,
        decisions: usize,
    }

    impl Toy {
        fn new(delay: i64, refuse: bool) -> Self {
            Toy {
                time: [None; 2],
                delay,
                refuse,
                decisions: 0,
            }
        }
    }

    impl Executor for Toy {
        fn observe(&mut self, p: TimePointId, tick: i64) -> Result<(), String> {
            if self.refuse {
                return Err(format!("refused {p} at {tick}"));
            }
            self.time[p.index()] = Some(tick);
            Ok(())
        }
        fn decide(&mut self, now: i64) -> Result<Move, String> {
            self.decisions += 1;
            if self.time[0].is_none() {
                self.time[0] = Some(now);
                return Ok(Move::Acted);
            }
            Ok(if self.time[1].is_some() {
                Move::Done
            } else {
                Move::Wait(None)
            })
        }
        fn schedule(&self) -> &[Option<i64>] {
            &self.time
        }
        fn observation_delay(&self, p: TimePointId) -> i64 {
            if p.0 == 1 {
                self.delay
            } else {
                0
            }
        }
        fn points(&self) -> usize {
            2
        }
    }

    const LINK: [(TimePointId, TimePointId, i64, i64); 1] =
        [(TimePointId(1), TimePointId(0), 1, 6)];

    fn run(
        exec: &mut Toy,
        link: &[(TimePointId, TimePointId, i64, i64)],
        n: NatureStrategy,
    ) -> Simulation {
        play(exec, link, |_| n, 20, &mut ChaCha8Rng::seed_from_u64(3))
    }

    #[test]
    fn nature_picks_within_the_window_and_the_delay_is_taken_off() {
        let at = |n| run(&mut Toy::new(2, false), &LINK, n).schedule;
        assert_eq!(at(NatureStrategy::Earliest), vec![Some(0), Some(-1)]);
        assert_eq!(at(NatureStrategy::Latest), vec![Some(0), Some(4)]);
        // The reactive adversary answers one tick after the commitment, when allowed.
        assert_eq!(at(NatureStrategy::Reactive), vec![Some(0), Some(-1)]);
        let late = [(TimePointId(1), TimePointId(0), 2, 6)];
        let r = run(&mut Toy::new(0, false), &late, NatureStrategy::Reactive);
        assert_eq!(r.schedule, vec![Some(0), Some(6)]);
        for n in [NatureStrategy::Uniform, NatureStrategy::Extremes] {
            let r = run(&mut Toy::new(0, false), &LINK, n);
            assert!(r.violations.is_empty());
            assert!(
                matches!(r.schedule[1], Some(t) if (1..=6).contains(&t)),
                "{r:?}"
            );
        }
    }

    #[test]
    fn a_refused_observation_ends_the_run() {
        let mut toy = Toy::new(0, true);
        let r = run(&mut toy, &LINK, NatureStrategy::Latest);
        assert_eq!(r.violations, vec!["refused t1 at 6".to_string()]);
        assert_eq!(r.schedule, vec![Some(0), None]);
        // Acted at 0, waited at 0; none after the refusal at 6.
        assert_eq!(toy.decisions, 2);
    }

    #[test]
    fn an_executor_that_waits_for_nothing_is_stuck() {
        let r = run(&mut Toy::new(0, false), &[], NatureStrategy::Latest);
        assert_eq!(
            r.violations,
            vec!["stuck at tick 0: nothing can happen".to_string()]
        );
        assert_eq!(r.schedule, vec![Some(0), None]);
    }
}
