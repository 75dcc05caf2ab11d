//! One row of the sweep: the measures of the paper's Figures 4–8 for one instance.

use planner::temporal::Semantics;
use serde::Serialize;
use tga::game::Verdict;

use crate::encode::ModelSize;
use crate::rover::{RoverParams, Variant};

/// How an instance ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// A plan was found and its controller built and simulated.
    Controller,
    /// The planner exhausted its search space: no dynamically controllable plan exists
    /// (the paper's N/A cells).
    NoDcPlan,
    /// A limit (time, states, nodes, or the sweep's per-instance timeout) stopped a stage
    /// before an answer.
    Limit,
    /// The pipeline failed or panicked.
    Error,
}

impl Status {
    /// The key written to `results.csv`.
    pub fn key(self) -> &'static str {
        match self {
            Status::Controller => "controller",
            Status::NoDcPlan => "no_dc_plan",
            Status::Limit => "limit",
            Status::Error => "error",
        }
    }

    /// The words of the reports.
    pub fn label(self) -> &'static str {
        match self {
            Status::Controller => "controller synthesized",
            Status::NoDcPlan => "no DC plan (proved)",
            Status::Limit => "limit reached",
            Status::Error => "error",
        }
    }

    /// Every status, in report order.
    pub const ALL: [Status; 4] = [
        Status::Controller,
        Status::NoDcPlan,
        Status::Limit,
        Status::Error,
    ];
}

/// Mean and (population) standard deviation of the simulated plan durations, seconds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MeanSd {
    /// Mean.
    pub mean: f64,
    /// Standard deviation.
    pub sd: f64,
}

/// One instance of the sweep. Every field but the `*_s` timings is deterministic for a seed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepRow {
    /// Instance name `p{N}-w{K}-f{F}` (resource variant: `res-p{N}-w{K}-f{F}`).
    pub name: String,
    /// The member of the rover family.
    pub variant: Variant,
    /// Pictures N.
    pub pictures: u32,
    /// Visibility windows K.
    pub windows: u32,
    /// End tolerance F, seconds.
    pub flex: u32,
    /// Planning horizon, seconds.
    pub horizon: u32,
    /// The DC semantics of every stage (the sweep's).
    pub semantics: Semantics,
    /// How the instance ended.
    pub status: Status,
    /// Why, when the status is not [`Status::Controller`], and which stages hit limits.
    pub detail: String,
    /// Tokens of the plan (all timelines, observations included).
    pub plan_tokens: Option<usize>,
    /// Search nodes the planner visited, whatever its outcome.
    pub plan_nodes: Option<u64>,
    /// `Recharging` tokens of the plan (the resource variant's; 0 in a plain plan).
    pub recharges: Option<usize>,
    /// Size of the generated timed game (Fig. 4).
    pub model: Option<ModelSize>,
    /// The game's verdict on dynamic controllability (Unknown: a limit was reached).
    pub game_verdict: Option<Verdict>,
    /// Symbolic states the game explored.
    pub game_states: Option<usize>,
    /// Native DC verdict of the plan's STNU.
    pub native_dc: Option<bool>,
    /// Model generation (encoding) time (Fig. 4).
    pub generation_s: Option<f64>,
    /// Planning time (Fig. 5).
    pub planning_s: Option<f64>,
    /// Native (STNU) DC check time (Fig. 6).
    pub native_dc_s: Option<f64>,
    /// Game DC check time (Fig. 6).
    pub game_dc_s: Option<f64>,
    /// Strategy (controller) synthesis time (Fig. 7): for the game route, the game solve that
    /// yields the strategy plus building the controller from it; for the STNU dispatcher,
    /// building the dispatchable form.
    pub strategy_s: Option<f64>,
    /// Time-optimal strategy synthesis time (Fig. 7).
    pub strategy_optimal_s: Option<f64>,
    /// Simulated plan duration of the plain controller (Fig. 8a).
    pub execution: Option<MeanSd>,
    /// Simulated plan duration of the time-optimal controller (Fig. 8b).
    pub execution_optimal: Option<MeanSd>,
    /// The time-optimal worst-case makespan, seconds (the pipeline's
    /// `OptimalRecord::worst_case`): the time-optimal controller's runs never exceed it.
    pub optimal_goal_bound: Option<f64>,
    /// Simulated runs that broke the plan (plain and optimal together).
    pub violations: Option<usize>,
    /// Wall time of the whole instance.
    pub total_s: f64,
}

impl SweepRow {
    /// A row with only the instance's identity, status and detail filled in (standard
    /// semantics until the sweep sets its own).
    pub fn empty(variant: Variant, params: RoverParams, status: Status, detail: String) -> Self {
        SweepRow {
            name: variant.instance_name(&params),
            variant,
            pictures: params.pictures,
            windows: params.windows,
            flex: params.flex,
            horizon: params.horizon(),
            semantics: Semantics::Standard,
            status,
            detail,
            plan_tokens: None,
            plan_nodes: None,
            recharges: None,
            model: None,
            game_verdict: None,
            game_states: None,
            native_dc: None,
            generation_s: None,
            planning_s: None,
            native_dc_s: None,
            game_dc_s: None,
            strategy_s: None,
            strategy_optimal_s: None,
            execution: None,
            execution_optimal: None,
            optimal_goal_bound: None,
            violations: None,
            total_s: 0.0,
        }
    }

    /// The instance's parameters.
    pub fn params(&self) -> RoverParams {
        RoverParams {
            pictures: self.pictures,
            windows: self.windows,
            flex: self.flex,
        }
    }

    /// The stage times that were measured, with their names (for "where the time goes").
    pub fn stage_times(&self) -> Vec<(&'static str, f64)> {
        [
            ("generation", self.generation_s),
            ("planning", self.planning_s),
            ("native DC", self.native_dc_s),
            ("game DC", self.game_dc_s),
            ("strategy", self.strategy_s),
            ("optimal strategy", self.strategy_optimal_s),
        ]
        .into_iter()
        .filter_map(|(n, t)| t.map(|t| (n, t)))
        .collect()
    }

    /// The same row with every timing zeroed: what must be identical between two sweeps
    /// with the same seed.
    pub fn without_timings(&self) -> SweepRow {
        let z = |t: Option<f64>| t.map(|_| 0.0);
        SweepRow {
            generation_s: z(self.generation_s),
            planning_s: z(self.planning_s),
            native_dc_s: z(self.native_dc_s),
            game_dc_s: z(self.game_dc_s),
            strategy_s: z(self.strategy_s),
            strategy_optimal_s: z(self.strategy_optimal_s),
            total_s: 0.0,
            ..self.clone()
        }
    }
}
