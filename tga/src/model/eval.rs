//! Compiled integer expressions and their checked evaluation.

use super::network::{LocationId, ProcessId, VarId};
use crate::expr::{BinOp, UnOp};
use std::fmt;
use std::sync::Arc;

/// A resolved integer expression (booleans are 0/1). Evaluated against the integer variables
/// and the locations of a discrete state, in `i64` with every operation checked.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum CExpr {
    Const(i64),
    Var(VarId),
    /// Element of a variable array: `base + flat(idx)`, each index checked against its dimension.
    Elem {
        base: VarId,
        dims: Arc<[u32]>,
        idx: Box<[CExpr]>,
        name: Arc<str>,
    },
    /// Element of a constant array.
    Table {
        values: Arc<[i64]>,
        dims: Arc<[u32]>,
        idx: Box<[CExpr]>,
        name: Arc<str>,
    },
    /// 1 when the process is in the location (queries).
    AtLoc(ProcessId, LocationId),
    Unary(UnOp, Box<CExpr>),
    Binary(BinOp, Box<CExpr>, Box<CExpr>),
    Cond(Box<CExpr>, Box<CExpr>, Box<CExpr>),
}

/// What went wrong while evaluating.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum EvalErrorKind {
    #[error("division by zero")]
    DivisionByZero,
    #[error("integer overflow")]
    Overflow,
    #[error("index {index} out of bounds for {array} (size {size})")]
    IndexOutOfBounds {
        array: String,
        index: i64,
        size: u32,
    },
    #[error("value {value} out of range [{lo}, {hi}] for {var}")]
    OutOfRange {
        var: String,
        value: i64,
        lo: i64,
        hi: i64,
    },
    #[error("clock {clock} assigned negative value {value}")]
    NegativeClock { clock: String, value: i64 },
    #[error("shift amount {0} out of range")]
    BadShift(i64),
}

/// Where an evaluation happened, for error messages.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Site {
    Edge {
        process: String,
        source: String,
        target: String,
    },
    Invariant {
        process: String,
        location: String,
    },
    Query,
    Other(String),
}

impl fmt::Display for Site {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Site::Edge {
                process,
                source,
                target,
            } => {
                write!(f, "edge {process}: {source} -> {target}")
            }
            Site::Invariant { process, location } => {
                write!(f, "invariant of {process}.{location}")
            }
            Site::Query => write!(f, "query"),
            Site::Other(s) => write!(f, "{s}"),
        }
    }
}

/// An evaluation error with the model element it occurred in.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{kind} (in {site})")]
pub struct EvalError {
    pub kind: EvalErrorKind,
    pub site: Site,
}

pub(crate) type EvalResult<T> = Result<T, EvalErrorKind>;

fn flat_index(
    dims: &[u32],
    idx: &[CExpr],
    vars: &[i32],
    locs: &[LocationId],
    name: &str,
) -> EvalResult<usize> {
    let mut flat: usize = 0;
    for (d, e) in dims.iter().zip(idx.iter()) {
        let i = e.eval(vars, locs)?;
        if i < 0 || i >= i64::from(*d) {
            return Err(EvalErrorKind::IndexOutOfBounds {
                array: name.to_string(),
                index: i,
                size: *d,
            });
        }
        flat = flat * (*d as usize) + i as usize;
    }
    Ok(flat)
}

impl CExpr {
    /// Evaluates against integer variables `vars` and process locations `locs`.
    pub fn eval(&self, vars: &[i32], locs: &[LocationId]) -> EvalResult<i64> {
        // Recursive arms only: the others are out of line, which keeps the frame small (deep
        // expressions recurse once per level, and debug builds give each arm its own slots).
        match self {
            CExpr::Const(v) => Ok(*v),
            CExpr::Var(v) => Ok(i64::from(vars[v.index()])),
            CExpr::Binary(op, l, r) => {
                let a = l.eval(vars, locs)?;
                // Short-circuit so `i < N && a[i] > 0` does not index out of bounds.
                match op {
                    BinOp::And if a == 0 => Ok(0),
                    BinOp::Or if a != 0 => Ok(1),
                    BinOp::Imply if a == 0 => Ok(1),
                    BinOp::And | BinOp::Or | BinOp::Imply => {
                        Ok(i64::from(r.eval(vars, locs)? != 0))
                    }
                    _ => binop(*op, a, r.eval(vars, locs)?),
                }
            }
            CExpr::Unary(op, e) => unop(*op, e.eval(vars, locs)?),
            CExpr::Cond(c, a, b) => {
                if c.eval(vars, locs)? != 0 {
                    a.eval(vars, locs)
                } else {
                    b.eval(vars, locs)
                }
            }
            _ => self.eval_leaf(vars, locs),
        }
    }

    #[inline(never)]
    fn eval_leaf(&self, vars: &[i32], locs: &[LocationId]) -> EvalResult<i64> {
        Ok(match self {
            CExpr::Elem {
                base,
                dims,
                idx,
                name,
            } => {
                let k = flat_index(dims, idx, vars, locs, name)?;
                i64::from(vars[base.index() + k])
            }
            CExpr::Table {
                values,
                dims,
                idx,
                name,
            } => values[flat_index(dims, idx, vars, locs, name)?],
            CExpr::AtLoc(p, l) => i64::from(locs[p.index()] == *l),
            _ => self.eval(vars, locs)?,
        })
    }

    /// The value if the expression does not depend on the state.
    pub fn as_const(&self) -> Option<i64> {
        match self {
            CExpr::Const(v) => Some(*v),
            _ => None,
        }
    }

    /// Replaces state-independent subexpressions by their values. Subexpressions whose
    /// evaluation fails are left in place, so the error surfaces with its site at run time.
    pub(crate) fn fold(self) -> CExpr {
        let folded = match self {
            CExpr::Unary(op, e) => CExpr::Unary(op, Box::new(e.fold())),
            CExpr::Binary(op, l, r) => {
                let l = l.fold();
                let r = r.fold();
                CExpr::Binary(op, Box::new(l), Box::new(r))
            }
            CExpr::Cond(c, a, b) => {
                let c = c.fold();
                let a = a.fold();
                let b = b.fold();
                CExpr::Cond(Box::new(c), Box::new(a), Box::new(b))
            }
            other => other.fold_indices(),
        };
        folded.into_const_if_independent()
    }

    #[inline(never)]
    fn fold_indices(self) -> CExpr {
        match self {
            CExpr::Elem {
                base,
                dims,
                idx,
                name,
            } => CExpr::Elem {
                base,
                dims,
                idx: idx.into_vec().into_iter().map(CExpr::fold).collect(),
                name,
            },
            CExpr::Table {
                values,
                dims,
                idx,
                name,
            } => CExpr::Table {
                values,
                dims,
                idx: idx.into_vec().into_iter().map(CExpr::fold).collect(),
                name,
            },
            e => e,
        }
    }

    #[inline(never)]
    fn into_const_if_independent(self) -> CExpr {
        if self.is_state_independent() {
            if let Ok(v) = self.eval(&[], &[]) {
                return CExpr::Const(v);
            }
        }
        self
    }

    fn is_state_independent(&self) -> bool {
        match self {
            CExpr::Const(_) => true,
            CExpr::Var(_) | CExpr::Elem { .. } | CExpr::AtLoc(..) => false,
            CExpr::Table { idx, .. } => idx.iter().all(|e| e.as_const().is_some()),
            CExpr::Unary(_, e) => e.as_const().is_some(),
            CExpr::Binary(_, l, r) => l.as_const().is_some() && r.as_const().is_some(),
            CExpr::Cond(c, a, b) => {
                c.as_const().is_some() && a.as_const().is_some() && b.as_const().is_some()
            }
        }
    }

    /// An interval containing every value the expression can take when each variable `v` ranges
    /// over `ranges[v]`; `None` if no finite bound is known (e.g. after division by a range
    /// containing 0).
    pub fn interval(&self, ranges: &[(i64, i64)]) -> Option<(i64, i64)> {
        match self {
            CExpr::Const(v) => Some((*v, *v)),
            CExpr::Var(v) => Some(ranges[v.0 as usize]),
            CExpr::Elem { base, dims, .. } => {
                let n: usize = dims.iter().map(|d| *d as usize).product();
                let b = base.0 as usize;
                let slice = ranges.get(b..b + n)?;
                let lo = slice.iter().map(|r| r.0).min()?;
                let hi = slice.iter().map(|r| r.1).max()?;
                Some((lo, hi))
            }
            CExpr::Table { values, .. } => Some((*values.iter().min()?, *values.iter().max()?)),
            CExpr::AtLoc(..) => Some((0, 1)),
            CExpr::Unary(UnOp::Neg, e) => {
                let (lo, hi) = e.interval(ranges)?;
                Some((hi.checked_neg()?, lo.checked_neg()?))
            }
            CExpr::Unary(UnOp::Plus, e) => e.interval(ranges),
            CExpr::Unary(UnOp::Not, _) => Some((0, 1)),
            CExpr::Binary(op, l, r) => {
                if matches!(
                    op,
                    BinOp::Lt
                        | BinOp::Le
                        | BinOp::Gt
                        | BinOp::Ge
                        | BinOp::Eq
                        | BinOp::Ne
                        | BinOp::And
                        | BinOp::Or
                        | BinOp::Imply
                ) {
                    return Some((0, 1));
                }
                let (a, b) = l.interval(ranges)?;
                let (c, d) = r.interval(ranges)?;
                match op {
                    BinOp::Add => Some((a.checked_add(c)?, b.checked_add(d)?)),
                    BinOp::Sub => Some((a.checked_sub(d)?, b.checked_sub(c)?)),
                    BinOp::Mul => {
                        let ps = [
                            a.checked_mul(c)?,
                            a.checked_mul(d)?,
                            b.checked_mul(c)?,
                            b.checked_mul(d)?,
                        ];
                        Some((*ps.iter().min()?, *ps.iter().max()?))
                    }
                    BinOp::Div if c > 0 || d < 0 => {
                        let ps = [
                            a.checked_div(c)?,
                            a.checked_div(d)?,
                            b.checked_div(c)?,
                            b.checked_div(d)?,
                        ];
                        Some((*ps.iter().min()?, *ps.iter().max()?))
                    }
                    BinOp::Mod if c > 0 || d < 0 => {
                        let m = c.checked_abs()?.max(d.checked_abs()?) - 1;
                        Some((if a < 0 { -m } else { 0 }, if b > 0 { m } else { 0 }))
                    }
                    _ => None,
                }
            }
            CExpr::Cond(_, x, y) => {
                let (a, b) = x.interval(ranges)?;
                let (c, d) = y.interval(ranges)?;
                Some((a.min(c), b.max(d)))
            }
        }
    }
}

fn unop(op: UnOp, v: i64) -> EvalResult<i64> {
    Ok(match op {
        UnOp::Neg => v.checked_neg().ok_or(EvalErrorKind::Overflow)?,
        UnOp::Not => i64::from(v == 0),
        UnOp::Plus => v,
    })
}

pub(crate) fn binop(op: BinOp, a: i64, b: i64) -> EvalResult<i64> {
    use EvalErrorKind::*;
    Ok(match op {
        BinOp::Add => a.checked_add(b).ok_or(Overflow)?,
        BinOp::Sub => a.checked_sub(b).ok_or(Overflow)?,
        BinOp::Mul => a.checked_mul(b).ok_or(Overflow)?,
        BinOp::Div => {
            if b == 0 {
                return Err(DivisionByZero);
            }
            a.checked_div(b).ok_or(Overflow)?
        }
        BinOp::Mod => {
            if b == 0 {
                return Err(DivisionByZero);
            }
            a.checked_rem(b).ok_or(Overflow)?
        }
        BinOp::Shl => {
            if !(0..63).contains(&b) {
                return Err(BadShift(b));
            }
            let r = a.checked_shl(b as u32).ok_or(Overflow)?;
            if (r >> b) != a {
                return Err(Overflow);
            }
            r
        }
        BinOp::Shr => {
            if !(0..64).contains(&b) {
                return Err(BadShift(b));
            }
            a >> b
        }
        BinOp::Lt => i64::from(a < b),
        BinOp::Le => i64::from(a <= b),
        BinOp::Ge => i64::from(a >= b),
        BinOp::Gt => i64::from(a > b),
        BinOp::Eq => i64::from(a == b),
        BinOp::Ne => i64::from(a != b),
        BinOp::BitAnd => a & b,
        BinOp::BitXor => a ^ b,
        BinOp::BitOr => a | b,
        BinOp::And => i64::from(a != 0 && b != 0),
        BinOp::Or => i64::from(a != 0 || b != 0),
        BinOp::Imply => i64::from(a == 0 || b != 0),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checked_arithmetic_reports_errors() {
        let e = CExpr::Binary(
            BinOp::Div,
            Box::new(CExpr::Const(1)),
            Box::new(CExpr::Var(VarId(0))),
        );
        assert_eq!(e.eval(&[0], &[]), Err(EvalErrorKind::DivisionByZero));
        assert_eq!(e.eval(&[1], &[]), Ok(1));
        let e = CExpr::Binary(
            BinOp::Mul,
            Box::new(CExpr::Const(i64::MAX)),
            Box::new(CExpr::Const(2)),
        );
        assert_eq!(e.eval(&[], &[]), Err(EvalErrorKind::Overflow));
        assert_eq!(binop(BinOp::Shl, 1, 64), Err(EvalErrorKind::BadShift(64)));
        assert_eq!(
            binop(BinOp::Mod, i64::MIN, -1),
            Err(EvalErrorKind::Overflow)
        );
    }

    #[test]
    fn folding_keeps_failing_subexpressions() {
        let e = CExpr::Binary(
            BinOp::Div,
            Box::new(CExpr::Const(1)),
            Box::new(CExpr::Const(0)),
        )
        .fold();
        assert!(matches!(e, CExpr::Binary(..)));
        let e = CExpr::Binary(
            BinOp::Add,
            Box::new(CExpr::Const(1)),
            Box::new(CExpr::Const(2)),
        )
        .fold();
        assert_eq!(e, CExpr::Const(3));
    }

    #[test]
    fn interval_bounds_values() {
        let e = CExpr::Binary(
            BinOp::Sub,
            Box::new(CExpr::Var(VarId(0))),
            Box::new(CExpr::Const(3)),
        );
        assert_eq!(e.interval(&[(0, 10)]), Some((-3, 7)));
    }
}
