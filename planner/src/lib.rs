//! `planner`: temporal networks and a timeline planner for DDL.3 domains.
//!
//! Model. A [`plan::Plan`] is a set of timelines, one per component timeline of the domain,
//! each a sequence of tokens (a value with parameters, held between a start and an end time
//! point) inside `[origin, horizon]` (a timeline's head and tail stay open unless
//! [`search::Options::complete_timelines`] asks to cover the horizon); the time points form an STNU whose contingent links
//! are the durations of uncontrollable values and the ends of observations. [`search::plan`]
//! builds such a plan by flaw resolution over the typed `Domain`/`Problem` of `domain_lang`,
//! keeping only dynamically controllable ones (checked with [`temporal`]);
//! [`validate::validate`] checks any plan against its domain and problem independently of the
//! search. Plans read and write JSON ([`plan::Plan::to_json`], `PLAN_FORMAT.md`) and the
//! plan2tiga text format ([`plan2tiga`]).
//!
//! ```
//! use planner::search::{plan, Options, Outcome};
//!
//! let ddl = "DOMAIN Lamp { TEMPORAL_MODULE t = [0, 20], 20;
//!   COMP_TYPE SingletonStateVariable LampType (Off(), On()) {
//!     VALUE Off() [1, +INF] MEETS { On(); }
//!     VALUE <u> On() [2, 5] MEETS { Off(); } }
//!   COMPONENT Lamp { FLEXIBLE light(primitive) } : LampType; }";
//! let pdl = "PROBLEM P (DOMAIN Lamp) {
//!   f0 <fact> Lamp.light.Off() AT [0, 0] [1, +INF] [1, +INF];
//!   g0 <goal> Lamp.light.On() AT [0, +INF] [0, +INF] [0, +INF]; }";
//! let (domain, problem) = domain_lang::lower::load(ddl, Some(pdl)).unwrap();
//! let problem = problem.unwrap();
//! let Outcome::Found { plan, dc, .. } = plan(&domain, &problem, &Options::default()).unwrap() else {
//!     panic!("the lamp can be switched on")
//! };
//! assert!(dc && planner::validate::validate(&domain, &problem, &plan).is_valid());
//! // Off, then On (nature ends it within [2, 5]); after it the timeline's tail stays open.
//! let values: Vec<&str> = plan.timelines[0].tokens.iter().map(|t| t.value.as_str()).collect();
//! assert_eq!(values, ["Off", "On"]);
//! ```

pub mod plan;
pub mod plan2tiga;
pub mod search;
pub mod temporal;
pub mod time;
pub mod validate;
