//! The DDL.3 / PDL front end of keen.
//!
//! Text → [`parser::parse`] (recovering; a lossless [`ast`] with byte spans, never fails) →
//! [`lower`] (name resolution, type checking) → the typed [`model`] → [`validate`] (static
//! domain checks). Every problem found is a [`diagnostic::Diagnostic`] with a stable code and
//! a span, rendered as text (`file:line:col`, source line, underline, help) or JSON.
//!
//! The model in a few lines. A [`model::Domain`] holds parameter types (numeric ranges,
//! enumerations), component types owning their values (parameter types, duration bounds,
//! controllability with its reason, successor transitions with linear parameter constraints),
//! components owning timelines (external when tagged `uncontrollable` or `external`; a
//! `trex_external` tag makes their bounded activities uncontrollable: see
//! [`model::ControllabilitySource`]), and synchronizations: for a
//! trigger (timeline, value), alternative rules whose targets are tied to the trigger by
//! time-point constraints `Y − X ∈ [l, u]` (the meaning of every relation keyword is in
//! [`relation`]). A [`model::Problem`] holds facts, goals and observations with their `AT`
//! windows, parameter variables with bindings, and relations between its tokens. Everything
//! is indexed by dense typed ids; times are [`time::Bound`]s with explicit infinities.
//!
//! ```
//! use domain_lang::model::{Controllability, TokenKind};
//!
//! let domain = "DOMAIN Sat {
//!     TEMPORAL_MODULE tm = [0, 100], 100;
//!     COMP_TYPE SingletonStateVariable Pointing (Earth(), _Slew()) {
//!         VALUE Earth() [1, +INF] MEETS { _Slew(); }
//!         VALUE _Slew() [3, 5] MEETS { Earth(); }
//!     }
//!     COMPONENT Att { FLEXIBLE pm(functional) } : Pointing;
//! }";
//! let problem = "PROBLEM P (DOMAIN Sat) {
//!     f0 <fact> Att.pm.Earth() AT [0, 0] [1, +INF] [1, +INF];
//!     g0 <goal> Att.pm._Slew() AT [10, 50] [0, +INF] [0, +INF];
//! }";
//! let (d, p) = domain_lang::lower::load(domain, Some(problem)).expect("valid");
//! let slew = d.values.iter().find(|v| v.name == "_Slew").unwrap();
//! assert_eq!(slew.controllability, Controllability::Uncontrollable);
//! assert_eq!(slew.duration.to_string(), "[3, 5]");
//! let p = p.unwrap();
//! assert_eq!(p.tokens_of(TokenKind::Goal).count(), 1);
//!
//! // Errors come with a location and a suggestion.
//! let bad = domain.replace("MEETS { Earth(); }", "MEETS { Erth(); }");
//! let errors = domain_lang::lower::load(&bad, None).unwrap_err();
//! assert_eq!(errors.domain[0].code, "E0209");
//! assert_eq!(errors.domain[0].help.as_deref(), Some("did you mean `Earth`?"));
//! ```
pub mod ast;
pub mod codes;
pub mod diagnostic;
mod fxhash;
pub mod lexer;
pub mod lower;
pub mod model;
pub mod parser;
pub mod relation;
pub mod source;
pub mod time;
pub mod validate;
