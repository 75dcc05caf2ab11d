//! The simulator: a controller against nature, every run checked against the plan's own
//! network (not the dispatcher's form).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use planner::temporal::play::{play, Executor, Move};
use planner::temporal::{NatureStrategy, Semantics, Simulation, TimePointId};

use super::{Controller, Executive, Step};

/// How nature picks when contingent ends happen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Nature {
    /// Uniform (in ticks) within the bounds.
    Random,
    /// Always at the minimum duration.
    Earliest,
    /// Always at the maximum duration.
    Latest,
    /// A search for a losing run: run 0 ends every contingent duration one tick after each
    /// controller commitment when allowed (else at its maximum), run 1 all at the maximum,
    /// run 2 all at the minimum, later runs a seeded mix of the three, per contingent link.
    Adversarial,
}

/// One simulated execution.
#[derive(Clone, Debug, Serialize)]
pub struct RunOutcome {
    /// Index of the run.
    pub run: usize,
    /// Real tick of every plan time point.
    pub schedule: Vec<Option<i64>>,
    /// Plan duration, plan units: when the last token of every planned timeline has started
    /// (each holds until the horizon), from the origin.
    pub duration: f64,
    /// What went wrong; empty on success.
    pub violations: Vec<String>,
}

/// Summary of a batch of runs.
#[derive(Clone, Debug, Serialize)]
pub struct SimulationReport {
    /// The controller's semantics (when it may react to an observation).
    pub semantics: Semantics,
    /// Nature mode.
    pub nature: Nature,
    /// Number of runs.
    pub runs: usize,
    /// Seed.
    pub seed: u64,
    /// Runs with at least one violation.
    pub violations: usize,
    /// Mean plan duration, plan units.
    pub mean: f64,
    /// Standard deviation (population) of the plan duration.
    pub sd: f64,
    /// Least plan duration.
    pub min: f64,
    /// Greatest plan duration.
    pub max: f64,
    /// The first run that broke the plan, if any.
    pub first_failure: Option<RunOutcome>,
}

/// Plays the controller `runs` times against `nature`; deterministic for a seed.
pub fn simulate(c: &Controller, nature: Nature, runs: usize, seed: u64) -> SimulationReport {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut durations = Vec::with_capacity(runs);
    let mut violations = 0;
    let mut first_failure = None;
    for run in 0..runs {
        let outcome = run_once(c, nature, run, &mut rng);
        durations.push(outcome.duration);
        if !outcome.violations.is_empty() {
            violations += 1;
            if first_failure.is_none() {
                first_failure = Some(outcome);
            }
        }
    }
    let n = durations.len().max(1) as f64;
    let mean = durations.iter().sum::<f64>() / n;
    let sd = (durations
        .iter()
        .map(|d| (d - mean) * (d - mean))
        .sum::<f64>()
        / n)
        .sqrt();
    let min = durations.iter().copied().fold(f64::INFINITY, f64::min);
    let max = durations.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    SimulationReport {
        semantics: c.semantics(),
        nature,
        runs,
        seed,
        violations,
        mean,
        sd,
        min: if runs == 0 { 0.0 } else { min },
        max: if runs == 0 { 0.0 } else { max },
        first_failure,
    }
}

/// One run.
pub fn run_once(c: &Controller, nature: Nature, run: usize, rng: &mut impl Rng) -> RunOutcome {
    let n = c.len();
    let choices: Vec<NatureStrategy> = (0..n)
        .map(|_| match (nature, run) {
            (Nature::Random, _) => NatureStrategy::Uniform,
            (Nature::Earliest, _) => NatureStrategy::Earliest,
            (Nature::Latest, _) => NatureStrategy::Latest,
            (Nature::Adversarial, 0) => NatureStrategy::Reactive,
            (Nature::Adversarial, 1) => NatureStrategy::Latest,
            (Nature::Adversarial, 2) => NatureStrategy::Earliest,
            (Nature::Adversarial, _) => [
                NatureStrategy::Earliest,
                NatureStrategy::Latest,
                NatureStrategy::Reactive,
            ][rng.gen_range(0..3)],
        })
        .collect();
    let mut exec = Played {
        c,
        exec: Executive::new(c),
    };
    let Simulation {
        schedule,
        mut violations,
    } = play(
        &mut exec,
        &c.nature,
        |p| choices[p.index()],
        4 * (n + 2) * (n + 2),
        rng,
    );
    if violations.is_empty() {
        violations = c.violations_of(&schedule);
    }
    // The last token of a timeline holds until the horizon: the plan is over when the last
    // token of every planned timeline has started.
    let last = c
        .plan()
        .timelines
        .iter()
        .filter(|t| !t.external)
        .filter_map(|t| t.tokens.last())
        .filter_map(|t| schedule.get(t.start.index()).copied().flatten())
        .max()
        .unwrap_or(0);
    RunOutcome {
        run,
        schedule,
        duration: last as f64 / c.ticks_per_unit() as f64,
        violations,
    }
}

/// The executive as the planner's tick loop drives it.
struct Played<'a> {
    c: &'a Controller,
    exec: Executive<'a>,
}

impl Executor for Played<'_> {
    fn observe(&mut self, p: TimePointId, tick: i64) -> Result<(), String> {
        self.exec
            .observe_tick(p, tick)
            .map_err(|r| format!("executive rejected nature: {r}"))
    }

    fn decide(&mut self, now: i64) -> Result<Move, String> {
        match self.exec.step(now) {
            Ok(Step::Act { .. }) => Ok(Move::Acted),
            Ok(Step::Wait { until }) => Ok(Move::Wait(until)),
            Ok(Step::Done) => Ok(Move::Done),
            Err(r) => Err(r.to_string()),
        }
    }

    fn schedule(&self) -> &[Option<i64>] {
        self.exec.schedule()
    }

    fn observation_delay(&self, p: TimePointId) -> i64 {
        self.c.observation_delay(p)
    }

    fn points(&self) -> usize {
        self.c.len()
    }
}

impl SimulationReport {
    /// The text report.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{} runs, {} semantics, nature {:?}, seed {}: plan duration {:.3} ± {:.3} (min {:.3}, max {:.3}); violations: {}\n",
            self.runs, self.semantics, self.nature, self.seed, self.mean, self.sd, self.min, self.max, self.violations
        );
        if let Some(f) = &self.first_failure {
            s.push_str(&format!("first failing run: #{}\n", f.run));
            for v in &f.violations {
                s.push_str(&format!("  {v}\n"));
            }
        }
        s
    }
}
