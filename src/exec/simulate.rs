//! The simulator: a controller against nature, every run checked against the plan's own
//! network (not the dispatcher's form).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use planner::temporal::TimePointId;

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

#[derive(Clone, Copy, PartialEq, Eq)]
enum Choice {
    Uniform,
    Min,
    Max,
    Reactive,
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
    let choices: Vec<Choice> = (0..n)
        .map(|_| match (nature, run) {
            (Nature::Random, _) => Choice::Uniform,
            (Nature::Earliest, _) => Choice::Min,
            (Nature::Latest, _) => Choice::Max,
            (Nature::Adversarial, 0) => Choice::Reactive,
            (Nature::Adversarial, 1) => Choice::Max,
            (Nature::Adversarial, 2) => Choice::Min,
            (Nature::Adversarial, _) => {
                [Choice::Min, Choice::Max, Choice::Reactive][rng.gen_range(0..3)]
            }
        })
        .collect();
    let mut exec = Executive::new(c);
    let mut fire: Vec<Option<i64>> = vec![None; n];
    let mut window: Vec<Option<(i64, i64)>> = vec![None; n];
    let mut violations = Vec::new();
    let mut now = 0i64;
    // Each iteration executes or observes at least one point, or advances time.
    for _ in 0..4 * (n + 2) * (n + 2) {
        for &(p, ..) in &c.nature {
            let f = &mut fire[p.index()];
            if *f == Some(now) {
                *f = None;
                if let Err(r) = exec.observe_tick(p, now) {
                    violations.push(format!("executive rejected nature: {r}"));
                }
            }
        }
        if !violations.is_empty() {
            break;
        }
        let step = match exec.step(now) {
            Ok(s) => s,
            Err(r) => {
                violations.push(r.to_string());
                break;
            }
        };
        let acted = matches!(step, Step::Act { .. });
        for &(p, a, lo, hi) in &c.nature {
            let p = p.index();
            let Some(ta) = exec.schedule()[a.index()] else {
                continue;
            };
            if window[p].is_none() && exec.schedule()[p].is_none() {
                let (lo, hi) = (ta + lo, ta + hi);
                window[p] = Some((lo, hi));
                fire[p] = Some(match choices[p] {
                    Choice::Uniform => rng.gen_range(lo..=hi),
                    Choice::Min => lo,
                    Choice::Max | Choice::Reactive => hi,
                });
            }
            if acted && choices[p] == Choice::Reactive {
                if let (Some((lo, hi)), Some(f)) = (window[p], fire[p]) {
                    if lo <= now + 1 && now < hi && now + 1 < f {
                        fire[p] = Some(now + 1);
                    }
                }
            }
        }
        let next = match step {
            Step::Done => break,
            Step::Act { .. } => continue,
            Step::Wait { until } => until,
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
    let schedule: Vec<Option<i64>> = (0..c.len())
        .map(|p| exec.schedule()[p].map(|t| t - c.observation_delay(TimePointId(p as u32))))
        .collect();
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

impl SimulationReport {
    /// The text report.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{} runs, nature {:?}, seed {}: plan duration {:.3} ± {:.3} (min {:.3}, max {:.3}); violations: {}\n",
            self.runs, self.nature, self.seed, self.mean, self.sd, self.min, self.max, self.violations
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
