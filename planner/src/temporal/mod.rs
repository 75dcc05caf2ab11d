//! Temporal networks: STN, STNU, dynamic controllability (DC), dispatchable form and
//! real-time dispatch.
//!
//! Model. A time point is a [`TimePointId`] into the network's vectors. A constraint
//! `Y − X ≤ w` is an edge `X --w--> Y` of the distance graph. An [`Stn`] propagates such
//! edges incrementally with an undo trail, for backtracking search. An [`Stnu`] adds
//! *contingent links* `(A, [l, u], C)`: once `A` has been executed, nature executes `C`
//! somewhere in `[A + l, A + u]`. DC is checked in the *standard* semantics: the controller
//! reacts to an observation only strictly after it (never at the same instant).
//!
//! Both checkers ([`Algorithm::Morris`], Morris 2014, and [`Algorithm::Rul`], the RUL⁻
//! algorithm of Cairo, Hunsberger and Rizzi 2018) are written for the instantaneous-reaction
//! labelled distance graph. The standard semantics is obtained exactly by the ε-reaction
//! reduction described in [`Semantics`]: every weight is scaled to *ticks*, and each contingent
//! point is observed a few ticks after it occurs.
//!
//! ```
//! use planner::temporal::{check, Algorithm, Stnu};
//!
//! let mut net = Stnu::new();
//! let a = net.add_time_point("A").unwrap();
//! let c = net.add_time_point("C").unwrap();
//! let x = net.add_time_point("X").unwrap();
//! net.add_contingent(a, c, 1, 10).unwrap();
//! // X must happen within [0, 2] after C: wait for C, then react.
//! net.add_requirement(c, x, Some(0), Some(2)).unwrap();
//! assert!(check(&net, Algorithm::Rul).unwrap().is_dc());
//! // X exactly at C is impossible without instantaneous reaction.
//! net.add_requirement(c, x, Some(0), Some(0)).unwrap();
//! let verdict = check(&net, Algorithm::Morris).unwrap();
//! assert!(!verdict.is_dc());
//! assert!(verdict.conflict().unwrap().value < 0);
//! ```

mod check;
mod dispatch;
mod graph;
mod graphml;
mod morris;
pub mod play;
pub mod random;
mod rul;
mod stn;
mod stnu;
mod text;

pub use check::{
    check, check_with, dispatchable, dispatchable_with, is_dc, rewrite, Algorithm, Conflict,
    ConflictEdge, EdgeCase, Rewritten, Semantics, Verdict,
};
pub use dispatch::{
    simulate, Decision, DispatchError, Dispatchable, Dispatcher, NatureStrategy, Simulation,
    WaitConstraint,
};
pub use graphml::{read_graphml, write_graphml};
pub use stn::{NegativeCycle, Stn};
pub use stnu::{ContingentLink, LinkRef, Requirement, Stnu};
pub use text::{read_text, write_text};

use std::fmt;

/// A time point: an index into the vectors of its network.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
pub struct TimePointId(pub u32);

impl TimePointId {
    /// The index of this time point in its network's vectors.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl fmt::Display for TimePointId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "t{}", self.0)
    }
}

/// Largest network [`Dispatchable`] accepts (its all-pairs distances take n² words).
pub const MAX_DISPATCH_POINTS: usize = 4096;

/// A position in a parsed text: 1-based line and column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Position {
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// Everything that can go wrong when building, reading or checking a temporal network.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TemporalError {
    /// Adding or scaling weights left the i64 range.
    #[error("arithmetic overflow combining weights {0} and {1}")]
    Overflow(i64, i64),
    /// A time point id that does not belong to the network.
    #[error("unknown time point {0}")]
    UnknownTimePoint(TimePointId),
    /// Two time points with the same name.
    #[error("duplicate time point name `{0}`")]
    DuplicateName(String),
    /// A link whose lower bound exceeds its upper bound.
    #[error("link {link}: lower bound {lower} is greater than upper bound {upper}")]
    EmptyInterval {
        /// The link, as `X -> Y`.
        link: String,
        /// Its lower bound.
        lower: i64,
        /// Its upper bound.
        upper: i64,
    },
    /// A contingent link with a negative lower bound.
    #[error("contingent link {link}: lower bound {lower} is negative (durations start at 0)")]
    NegativeContingentLower {
        /// The link, as `A -> C`.
        link: String,
        /// Its lower bound.
        lower: i64,
    },
    /// A contingent link from a point to itself.
    #[error("contingent link {0}: activation and contingent point are the same")]
    SelfContingent(String),
    /// A time point ends two contingent links.
    #[error(
        "time point `{0}` is the contingent point of two contingent links (nature cannot pick it twice)"
    )]
    DoubleContingent(String),
    /// A cycle of contingent links (each contingent point activating the next).
    #[error("contingent links form a cycle through `{0}`")]
    ContingentCycle(String),
    /// The dispatcher keeps all-pairs distances (quadratic memory, cubic preparation).
    #[error("{0} time points are too many for the dispatcher (at most {MAX_DISPATCH_POINTS})")]
    TooLargeToDispatch(usize),
    /// Malformed input file.
    #[error("{file}:{position}: {message}")]
    Parse {
        /// Name of the input.
        file: String,
        /// Where.
        position: Position,
        /// What.
        message: String,
    },
}

/// The origin's name: the CSTNU Tool's zero node `Z`.
pub const ORIGIN: &str = "Z";

/// The CSTNU Tool's convention on the origin (its `STNU.initAndCheck` adds the edges): every
/// time point is at or after [`ORIGIN`]. Both readers apply it, so a network reads the same
/// from either format and as the tool reads it.
///
/// Adds the requirement `Z → X ∈ [0, +inf]` for every point `X ≠ Z` that no requirement
/// already keeps at or after `Z`. Contingent points get none: each follows its activation
/// point, which is kept there itself. A network without `Z` is left alone: the tool adds a
/// fresh `Z` before every point, which constrains nothing (any execution can start its
/// clock at its first event). Returns how many requirements were added.
pub fn after_origin(net: &mut Stnu) -> usize {
    let Some(z) = net.time_point(ORIGIN) else {
        return 0;
    };
    let mut held = vec![false; net.len()];
    held[z.index()] = true;
    for r in net.requirements() {
        if r.from == z && r.lower.is_some_and(|l| l >= 0) {
            held[r.to.index()] = true;
        }
        if r.to == z && r.upper.is_some_and(|u| u <= 0) {
            held[r.from.index()] = true;
        }
    }
    let mut added = 0;
    for x in net.time_points().collect::<Vec<_>>() {
        if held[x.index()] || net.contingent_link_of(x).is_some() {
            continue;
        }
        net.add_requirement(z, x, Some(0), None)
            .expect("both points belong to the network");
        added += 1;
    }
    added
}

/// Checked addition of weights.
pub(crate) fn add(a: i64, b: i64) -> Result<i64, TemporalError> {
    a.checked_add(b).ok_or(TemporalError::Overflow(a, b))
}
