//! keen: a timeline-based planner with verification and validation built in.
//!
//! # From a domain file to a controller, in one page
//!
//! **1. Describe the system.** A DDL.3 *domain* declares timelines (a rover's base, its
//! camera, the orbiter's visibility), the values each takes with their duration bounds, which
//! value may follow which (`MEETS`), and synchronizations ("communicate only while the orbiter
//! is visible"). Durations marked uncontrollable are chosen by nature within their bounds. A
//! PDL *problem* gives the initial facts and the goals. Bundled examples:
//! `problems/rover/p2-w2-f10/rover.ddl` and `rover.pdl` (`keen gen rover` writes more).
//!
//! **2. Run the pipeline.** [`pipeline::Pipeline::run`] does everything `keen plan` does:
//! - *parse* and *check* ([`domain_lang`]): every error with `file:line:col`;
//! - *plan* ([`planner::search`]): a **flexible plan**, tokens with time windows, whose
//!   temporal network (an STNU: contingent links for nature's durations) is dynamically
//!   controllable, i.e. some strategy meets every constraint whatever nature does;
//! - *verify* ([`planner::validate`]): an independent validator re-checks the plan;
//! - *DC, twice*: the native STNU check ([`planner::temporal`], RUL⁻) and the plan encoded as
//!   a timed game ([`encode`], paper §5) solved by [`tga::game`]. The two must agree
//!   ([`vv`]); the game may stay undecided within its limits, then the native verdict decides;
//! - *controller* ([`exec::Controller`]): today the STNU dispatcher over the plan's
//!   dispatchable form, written as `controller.json`;
//! - *simulate* ([`exec::simulate`]): seeded runs against nature (random, latest,
//!   adversarial), each checked against the plan: expected and worst-case durations.
//!
//! ```
//! use domain_lang::source::SourceFile;
//! use keen::pipeline::{Pipeline, PipelineOptions};
//! use keen::rover::{generate, RoverParams};
//!
//! // The files of `problems/rover/p1-w1-f10`, generated in memory.
//! let inst = generate(RoverParams { pictures: 1, windows: 1, flex: 10 }).unwrap();
//! let opts = PipelineOptions { max_states: 500, ..PipelineOptions::default() };
//! let report = Pipeline::new(opts).run_sources(
//!     &SourceFile::new("rover.ddl", inst.domain_text),
//!     &SourceFile::new("rover.pdl", inst.problem_text),
//! );
//! assert_eq!(report.exit_code(), keen::exit::OK);
//! assert!(report.native_dc.as_ref().unwrap().dynamically_controllable);
//! assert_eq!(report.simulation.as_ref().unwrap().violations, 0);
//! print!("{}", keen::pipeline::render_text(&report)); // or render_markdown, or serde JSON
//! ```
//!
//! **3. Execute.** Load `controller.json` ([`exec::Controller::from_json`]) into an
//! [`exec::Executive`]: feed it observations (a token ended at `t`), ask it what to do now
//! (start this token, or wait until `t`); an observation the plan does not allow is rejected
//! with the rule it breaks. `keen execute` speaks the same as JSON lines
//! (`src/exec/PROTOCOL.md`). `examples/pipeline.rs` runs all of this from files.
//!
//! The crates: [`domain_lang`] (language), [`planner`] (plans, temporal networks, search,
//! validator), [`tga`] (timed game automata: UPPAAL models, reachability, games); this crate
//! ties them together (`ARCHITECTURE.md`).

pub use domain_lang;
pub use planner;
pub use tga;

pub mod check;
pub mod dc;
pub mod encode;
pub mod exec;
pub mod explain;
pub mod pipeline;
pub mod plan_cmd;
pub mod reachability;
pub mod rover;
pub mod sweep;
pub mod vv;

/// Exit codes shared by every subcommand of the `keen` binary (DESIGN §8).
pub mod exit {
    /// Success, or a positive verdict.
    pub const OK: u8 = 0;
    /// A negative verdict: no plan, not controllable, property not satisfied.
    pub const NEGATIVE: u8 = 1;
    /// Usage or input error.
    pub const INPUT: u8 = 2;
    /// A limit (time, states, nodes) was reached before an answer.
    pub const LIMIT: u8 = 3;
}
