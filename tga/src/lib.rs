//! Timed automata and timed games, UPPAAL style.
//!
//! The model: a *network* of processes, each an instance of a template — locations (with
//! invariants; urgent or committed) and edges (select, guard, synchronisation, updates;
//! controllable or not) — over global and local bounded integers, clocks and channels
//! (binary, broadcast, urgent). [`model::System`] is the model as written; it round-trips
//! through [`xta`] (UPPAAL 4 textual format, UPPAAL 3 accepted) and [`xml`] (UPPAAL `.xml`).
//! [`model::Network::compile`] instantiates it into a [`model::Network`] addressed by typed ids
//! ([`model::ProcessId`], [`model::LocationId`], [`model::EdgeId`], [`model::ClockId`] with
//! clock 0 the reference, [`model::VarId`]), where guards and invariants are split into integer
//! conditions and clock constraints `x_i - x_j ≺ c` ready for DBMs. [`query`] reads `.q` files
//! and compiles state formulas; [`sim`] runs the network concretely.
//!
//! ```
//! use tga::model::Network;
//! use tga::sim::{RandomOptions, Simulator};
//!
//! let sys = tga::xta::parse(
//!     "clock x; int[0,3] n;
//!      process P() {
//!        state idle, busy { x <= 2 };
//!        init idle;
//!        trans idle -> busy { guard n < 3; assign x = 0, n++; },
//!              busy -u-> idle { guard x >= 1; };
//!      }
//!      system P;",
//!     "example.xta",
//! )?;
//! let net = Network::compile(&sys)?;
//!
//! // Discrete moves and their clock constraints, as a symbolic engine consumes them.
//! let s0 = net.initial_state();
//! let mut moves = Vec::new();
//! net.transitions(&s0, &mut moves)?;
//! assert_eq!(net.describe(&moves[0]), "P.idle -> P.busy");
//! let (s1, resets) = net.fire(&s0, &moves[0])?;
//! assert_eq!((s1.vars[0], resets[0].value), (1, 0));
//!
//! // A formula and a random concrete run (time in half units).
//! let q = tga::query::parse_query("E<> P.busy && n == 3", "q")?;
//! assert!(matches!(q, tga::query::Query::Reachable(_)));
//! let sim = Simulator::new(&net, 2)?;
//! let run = sim.run_random(1, 20, &RandomOptions::default())?;
//! assert!(run.steps.iter().all(|s| sim.invariant_holds(&s.state).unwrap()));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
pub mod expr;
pub mod model;
pub mod query;
pub mod sim;
pub mod xml;
pub mod xta;
// Zones and federations (owned by helper "dbm"; please keep these lines when editing lib.rs).
pub mod bound;
pub mod dbm;
pub mod federation;
pub mod liveness;
pub mod reach;
pub mod symbolic;
// Timed games (owned by helper "games").
pub mod game;
