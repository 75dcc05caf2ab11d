//! Compiled integer expressions and their checked evaluation.

use super::network::{LocationId, ProcessId, VarId, Variable};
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
    /// A local variable (or by-value parameter) of the running function: a slot of its frame.
    Local(u32),
    /// An element of a local array: `base + flat(idx)` in the frame.
    LocalElem {
        base: u32,
        dims: Arc<[u32]>,
        idx: Box<[CExpr]>,
        name: Arc<str>,
    },
    /// A by-reference parameter of the running function (its `k`-th reference).
    Ref(u32),
    /// An element of an array passed by reference.
    RefElem {
        k: u32,
        dims: Arc<[u32]>,
        idx: Box<[CExpr]>,
        name: Arc<str>,
    },
    /// A call of a function of the declarations.
    Call(Arc<CFunction>, Box<[CArg]>),
    /// `target = value`, or `target op= value` when `op` is given; its value is the new one.
    /// `target` is a variable, an element, a local or a reference.
    Assign {
        op: Option<BinOp>,
        target: Box<CExpr>,
        value: Box<CExpr>,
    },
    /// `++x` / `x++` (`delta` 1) and `--x` / `x--` (`delta` -1); `pre` gives the new value.
    IncDec {
        pre: bool,
        delta: i8,
        target: Box<CExpr>,
    },
}

/// An argument of a call, by how its parameter takes it.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum CArg {
    /// A scalar by value.
    Value(CExpr),
    /// A scalar by reference: the expression is an assignable place.
    Ref(CExpr),
    /// A whole array, by reference, or by value (copied into `len` slots of the frame).
    Array { array: ArrayPlace, len: u32 },
}

/// Where an array passed as a whole lives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ArrayPlace {
    Global(VarId),
    /// A local array of the calling function (frame slot).
    Local(u32),
    /// An array the calling function itself received by reference.
    Ref(u32),
}

/// How a function receives one parameter.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum ParamSlot {
    /// Copied into frame slots `slot .. slot + len` (`array`: the parameter is an array).
    Value { slot: u32, len: u32, array: bool },
    /// The `k`-th reference of the frame: a scalar, or the first element of an array of
    /// `array` elements.
    Ref { k: u32, array: Option<u32> },
}

/// A compiled function: its frame layout and body.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct CFunction {
    pub name: String,
    pub params: Vec<ParamSlot>,
    /// The declared range of every frame slot (parameters and locals), checked on writes.
    pub slots: Vec<(i64, i64)>,
    /// The number of references of a frame.
    pub refs: u32,
    /// The range of the return type; `None` for `void`.
    pub ret: Option<(i64, i64)>,
    pub body: Vec<CStmt>,
    /// Whether a call may assign a variable outside the frame.
    pub impure: bool,
}

/// A compiled statement.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum CStmt {
    Expr(CExpr),
    If(CExpr, Vec<CStmt>, Vec<CStmt>),
    /// `while` (`test_first`), `do … while`, and `for` (with `step`); no condition is `true`.
    Loop {
        cond: Option<CExpr>,
        body: Vec<CStmt>,
        step: Vec<CExpr>,
        test_first: bool,
    },
    /// `for (i : T)`: slot `slot` from `lo` to `hi`.
    ForRange {
        slot: u32,
        lo: i64,
        hi: i64,
        body: Vec<CStmt>,
    },
    Return(Option<CExpr>),
    Break,
    Continue,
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
    #[error("negative exponent {0}")]
    NegativeExponent(i64),
    #[error("the loops of one evaluation ran more than {0} iterations")]
    LoopLimit(u64),
    #[error("function `{0}` ended without returning a value")]
    NoReturn(String),
    #[error("a guard, invariant or query assigned a variable")]
    SideEffect,
}

/// Loop iterations allowed in one top-level evaluation (functions may loop forever).
pub const MAX_LOOP_ITERATIONS: u64 = 1_000_000;

/// A place a reference points to: a global variable slot, or a slot of the frame stack.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Place {
    Global(usize),
    Local(usize),
}

impl Place {
    fn offset(self, k: usize) -> Place {
        match self {
            Place::Global(g) => Place::Global(g + k),
            Place::Local(l) => Place::Local(l + k),
        }
    }
}

enum Globals<'a> {
    Read(&'a [i32]),
    Write(&'a mut [i32], &'a [Variable]),
}

/// The state an evaluation reads and (in updates) writes: the global variables, the process
/// locations, and the frames of the running function calls.
pub(crate) struct Env<'a> {
    globals: Globals<'a>,
    locs: &'a [LocationId],
    stack: Vec<i64>,
    ranges: Vec<(i64, i64)>,
    refs: Vec<Place>,
    base: usize,
    ref_base: usize,
    fuel: u64,
}

enum Flow {
    Normal,
    Break,
    Continue,
    Return(Option<i64>),
}

impl<'a> Env<'a> {
    fn new(globals: Globals<'a>, locs: &'a [LocationId]) -> Env<'a> {
        Env {
            globals,
            locs,
            stack: Vec::new(),
            ranges: Vec::new(),
            refs: Vec::new(),
            base: 0,
            ref_base: 0,
            fuel: MAX_LOOP_ITERATIONS,
        }
    }

    fn var(&self, i: usize) -> i64 {
        match &self.globals {
            Globals::Read(v) => i64::from(v[i]),
            Globals::Write(v, _) => i64::from(v[i]),
        }
    }

    fn read(&self, p: Place) -> i64 {
        match p {
            Place::Global(g) => self.var(g),
            Place::Local(l) => self.stack[l],
        }
    }

    fn write(&mut self, p: Place, v: i64) -> EvalResult<()> {
        match p {
            Place::Global(g) => match &mut self.globals {
                Globals::Read(_) => Err(EvalErrorKind::SideEffect),
                Globals::Write(vars, meta) => {
                    let m = &meta[g];
                    if v < m.lo || v > m.hi {
                        return Err(EvalErrorKind::OutOfRange {
                            var: m.name.clone(),
                            value: v,
                            lo: m.lo,
                            hi: m.hi,
                        });
                    }
                    vars[g] = v as i32;
                    Ok(())
                }
            },
            Place::Local(l) => {
                let (lo, hi) = self.ranges[l];
                if v < lo || v > hi {
                    return Err(EvalErrorKind::OutOfRange {
                        var: "a local variable".to_string(),
                        value: v,
                        lo,
                        hi,
                    });
                }
                self.stack[l] = v;
                Ok(())
            }
        }
    }

    fn spend(&mut self) -> EvalResult<()> {
        if self.fuel == 0 {
            return Err(EvalErrorKind::LoopLimit(MAX_LOOP_ITERATIONS));
        }
        self.fuel -= 1;
        Ok(())
    }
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

fn flat_index(dims: &[u32], idx: &[CExpr], env: &mut Env<'_>, name: &str) -> EvalResult<usize> {
    let mut flat: usize = 0;
    for (d, e) in dims.iter().zip(idx.iter()) {
        let i = e.ev(env)?;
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
    /// Evaluates against integer variables `vars` and process locations `locs`. Function calls
    /// run with their own frames; an assignment to a variable is an error
    /// ([`EvalErrorKind::SideEffect`]; compilation refuses such guards).
    pub fn eval(&self, vars: &[i32], locs: &[LocationId]) -> EvalResult<i64> {
        self.ev(&mut Env::new(Globals::Read(vars), locs))
    }

    /// Evaluates for the side effects too (updates): assignments write `vars`, each checked
    /// against the range of its variable in `meta`.
    pub fn exec(
        &self,
        vars: &mut [i32],
        meta: &[Variable],
        locs: &[LocationId],
    ) -> EvalResult<i64> {
        self.ev(&mut Env::new(Globals::Write(vars, meta), locs))
    }

    fn ev(&self, env: &mut Env<'_>) -> EvalResult<i64> {
        // Recursive arms only: the others are out of line, which keeps the frame small (deep
        // expressions recurse once per level, and debug builds give each arm its own slots).
        match self {
            CExpr::Const(v) => Ok(*v),
            CExpr::Var(v) => Ok(env.var(v.index())),
            CExpr::Binary(op, l, r) => {
                let a = l.ev(env)?;
                // Short-circuit so `i < N && a[i] > 0` does not index out of bounds.
                match op {
                    BinOp::And if a == 0 => Ok(0),
                    BinOp::Or if a != 0 => Ok(1),
                    BinOp::Imply if a == 0 => Ok(1),
                    BinOp::And | BinOp::Or | BinOp::Imply => Ok(i64::from(r.ev(env)? != 0)),
                    _ => binop(*op, a, r.ev(env)?),
                }
            }
            CExpr::Unary(op, e) => unop(*op, e.ev(env)?),
            CExpr::Cond(c, a, b) => {
                if c.ev(env)? != 0 {
                    a.ev(env)
                } else {
                    b.ev(env)
                }
            }
            _ => self.eval_leaf(env),
        }
    }

    #[inline(never)]
    fn eval_leaf(&self, env: &mut Env<'_>) -> EvalResult<i64> {
        Ok(match self {
            CExpr::Elem {
                base,
                dims,
                idx,
                name,
            } => {
                let k = flat_index(dims, idx, env, name)?;
                env.var(base.index() + k)
            }
            CExpr::Table {
                values,
                dims,
                idx,
                name,
            } => values[flat_index(dims, idx, env, name)?],
            CExpr::AtLoc(p, l) => i64::from(env.locs[p.index()] == *l),
            CExpr::Local(_) | CExpr::LocalElem { .. } | CExpr::Ref(_) | CExpr::RefElem { .. } => {
                let p = self.place(env)?;
                env.read(p)
            }
            CExpr::Call(f, args) => call(f, args, env)?,
            CExpr::Assign { op, target, value } => {
                let p = target.place(env)?;
                let mut v = value.ev(env)?;
                if let Some(op) = op {
                    v = binop(*op, env.read(p), v)?;
                }
                env.write(p, v)?;
                v
            }
            CExpr::IncDec { pre, delta, target } => {
                let p = target.place(env)?;
                let old = env.read(p);
                let new = old
                    .checked_add(i64::from(*delta))
                    .ok_or(EvalErrorKind::Overflow)?;
                env.write(p, new)?;
                if *pre {
                    new
                } else {
                    old
                }
            }
            _ => self.ev(env)?,
        })
    }

    /// The place an assignable expression denotes (its indices evaluated).
    fn place(&self, env: &mut Env<'_>) -> EvalResult<Place> {
        Ok(match self {
            CExpr::Var(v) => Place::Global(v.index()),
            CExpr::Elem {
                base,
                dims,
                idx,
                name,
            } => Place::Global(base.index() + flat_index(dims, idx, env, name)?),
            CExpr::Local(s) => Place::Local(env.base + *s as usize),
            CExpr::LocalElem {
                base,
                dims,
                idx,
                name,
            } => {
                let k = flat_index(dims, idx, env, name)?;
                Place::Local(env.base + *base as usize + k)
            }
            CExpr::Ref(k) => env.refs[env.ref_base + *k as usize],
            CExpr::RefElem { k, dims, idx, name } => {
                let off = flat_index(dims, idx, env, name)?;
                env.refs[env.ref_base + *k as usize].offset(off)
            }
            // Compilation only makes places of the forms above.
            _ => return Err(EvalErrorKind::SideEffect),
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
        if !self.depends_on_state() {
            if let Ok(v) = self.eval(&[], &[]) {
                return CExpr::Const(v);
            }
        }
        self
    }

    /// Whether the value can change with the state: a variable, a location, a local of a
    /// running function or anything with an effect. What does not depends only on constants
    /// and can be evaluated (or folded) without a state.
    pub(crate) fn depends_on_state(&self) -> bool {
        match self {
            CExpr::Const(_) => false,
            CExpr::Var(_) | CExpr::Elem { .. } | CExpr::AtLoc(..) => true,
            CExpr::Local(_)
            | CExpr::LocalElem { .. }
            | CExpr::Ref(_)
            | CExpr::RefElem { .. }
            | CExpr::Call(..)
            | CExpr::Assign { .. }
            | CExpr::IncDec { .. } => true,
            CExpr::Table { idx, .. } => idx.iter().any(CExpr::depends_on_state),
            CExpr::Unary(_, a) => a.depends_on_state(),
            CExpr::Binary(_, a, b) => a.depends_on_state() || b.depends_on_state(),
            CExpr::Cond(a, b, c) => {
                a.depends_on_state() || b.depends_on_state() || c.depends_on_state()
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
            // Return values are checked against the declared return type.
            CExpr::Call(f, _) => f.ret,
            CExpr::Local(_)
            | CExpr::LocalElem { .. }
            | CExpr::Ref(_)
            | CExpr::RefElem { .. }
            | CExpr::Assign { .. }
            | CExpr::IncDec { .. } => None,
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
        BinOp::Pow => {
            if b < 0 {
                return Err(NegativeExponent(b));
            }
            let e = u32::try_from(b).map_err(|_| Overflow)?;
            a.checked_pow(e).ok_or(Overflow)?
        }
    })
}

/// Runs `f` on `args` (evaluated in the caller's frame) in a new frame.
fn call(f: &CFunction, args: &[CArg], env: &mut Env<'_>) -> EvalResult<i64> {
    let mut values: smallvec::SmallVec<[i64; 8]> = smallvec::SmallVec::new();
    let mut refs: smallvec::SmallVec<[Place; 4]> = smallvec::SmallVec::new();
    for a in args {
        match a {
            CArg::Value(e) => values.push(e.ev(env)?),
            CArg::Ref(e) => refs.push(e.place(env)?),
            CArg::Array { array, len } => {
                let first = match array {
                    ArrayPlace::Global(v) => Place::Global(v.index()),
                    ArrayPlace::Local(s) => Place::Local(env.base + *s as usize),
                    ArrayPlace::Ref(k) => env.refs[env.ref_base + *k as usize],
                };
                refs.push(first);
                for i in 0..*len as usize {
                    values.push(env.read(first.offset(i)));
                }
            }
        }
    }
    let saved = (env.base, env.ref_base);
    let base = env.stack.len();
    env.base = base;
    env.ref_base = env.refs.len();
    env.stack.resize(base + f.slots.len(), 0);
    env.ranges.extend_from_slice(&f.slots);
    let (mut vi, mut ri) = (values.into_iter(), refs.into_iter());
    let mut bound = Ok(());
    for (p, a) in f.params.iter().zip(args) {
        match (p, a) {
            (ParamSlot::Value { slot, len, .. }, _) => {
                if matches!(a, CArg::Array { .. }) {
                    ri.next();
                }
                for k in 0..*len as usize {
                    let v = vi.next().unwrap_or(0);
                    if bound.is_ok() {
                        bound = env.write(Place::Local(base + *slot as usize + k), v);
                    }
                }
            }
            (ParamSlot::Ref { .. }, CArg::Array { len, .. }) => {
                env.refs.extend(ri.next());
                for _ in 0..*len {
                    vi.next();
                }
            }
            (ParamSlot::Ref { .. }, _) => env.refs.extend(ri.next()),
        }
    }
    let flow = bound.and_then(|()| exec_block(&f.body, env));
    env.stack.truncate(base);
    env.ranges.truncate(base);
    env.refs.truncate(env.ref_base);
    (env.base, env.ref_base) = saved;
    let value = match (flow?, f.ret) {
        (Flow::Return(Some(v)), Some((lo, hi))) => {
            if v < lo || v > hi {
                return Err(EvalErrorKind::OutOfRange {
                    var: format!("the value of {}()", f.name),
                    value: v,
                    lo,
                    hi,
                });
            }
            v
        }
        (_, None) => 0,
        (_, Some(_)) => return Err(EvalErrorKind::NoReturn(f.name.clone())),
    };
    Ok(value)
}

fn exec_block(body: &[CStmt], env: &mut Env<'_>) -> EvalResult<Flow> {
    for s in body {
        let flow = exec(s, env)?;
        if !matches!(flow, Flow::Normal) {
            return Ok(flow);
        }
    }
    Ok(Flow::Normal)
}

fn exec(s: &CStmt, env: &mut Env<'_>) -> EvalResult<Flow> {
    match s {
        CStmt::Expr(e) => {
            e.ev(env)?;
        }
        CStmt::If(c, a, b) => {
            return if c.ev(env)? != 0 {
                exec_block(a, env)
            } else {
                exec_block(b, env)
            };
        }
        CStmt::Loop {
            cond,
            body,
            step,
            test_first,
        } => {
            let mut first = true;
            loop {
                env.spend()?;
                if *test_first || !first {
                    if let Some(c) = cond {
                        if c.ev(env)? == 0 {
                            break;
                        }
                    }
                }
                first = false;
                match exec_block(body, env)? {
                    Flow::Break => break,
                    r @ Flow::Return(_) => return Ok(r),
                    Flow::Normal | Flow::Continue => {}
                }
                for e in step {
                    e.ev(env)?;
                }
            }
        }
        CStmt::ForRange { slot, lo, hi, body } => {
            for v in *lo..=*hi {
                env.spend()?;
                env.write(Place::Local(env.base + *slot as usize), v)?;
                match exec_block(body, env)? {
                    Flow::Break => break,
                    r @ Flow::Return(_) => return Ok(r),
                    Flow::Normal | Flow::Continue => {}
                }
            }
        }
        CStmt::Return(e) => {
            let v = match e {
                Some(e) => Some(e.ev(env)?),
                None => None,
            };
            return Ok(Flow::Return(v));
        }
        CStmt::Break => return Ok(Flow::Break),
        CStmt::Continue => return Ok(Flow::Continue),
    }
    Ok(Flow::Normal)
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
