//! Networks of timed (game) automata.
//!
//! Two layers:
//! - [`System`]: the model as written (declarations, templates, instantiations, the `system`
//!   line), with names unresolved. This is what the `.xta` / `.xml` readers produce and the
//!   writers print; `System` equality is the round-trip notion of "same model".
//! - [`Network`]: the instantiated, resolved and compiled form for evaluation. Processes,
//!   locations, edges, integer variable slots, clocks and channels are addressed by typed ids;
//!   expressions are compiled to [`CExpr`]; guards and invariants are split into an integer part
//!   and a list of clock constraints `x_i - x_j ≺ e`. See [`Network`] for the evaluation API
//!   used by the symbolic engine, the game solver and the simulator.

pub(crate) mod compile;
mod eval;
mod network;

pub use compile::{INT_MAX, INT_MIN};
pub use eval::{
    ArrayPlace, CArg, CExpr, CFunction, CStmt, EvalError, EvalErrorKind, ParamSlot, Site,
    MAX_LOOP_ITERATIONS,
};
pub use network::{
    Channel, ChannelId, ChannelKind, ClockAssign, ClockAtom, ClockBounds, ClockConstraint, ClockId,
    CompiledConstraint, DiscreteState, Edge, EdgeId, Location, LocationId, ModelError, Network,
    Process, ProcessId, Sync, SyncDir, Transition, Update, VarId, Variable,
};

use crate::expr::Expr;
use std::fmt;

/// Kind of a location.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum LocationKind {
    /// Time may pass (subject to the invariant).
    #[default]
    Normal,
    /// Time may not pass while some process is here.
    Urgent,
    /// Time may not pass, and the next transition must involve a committed process.
    Committed,
}

/// The base of a type.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum BaseType {
    /// `int` (default range `[-32768, 32767]`) or `int[lo, hi]`.
    Int(Option<(Expr, Expr)>),
    Bool,
    Clock,
    Chan,
    /// `scalar[n]`: a symmetric set of `n` values, read as `int[0, n-1]` (keen does no
    /// symmetry reduction, so the verdicts are the same, only the state space is larger).
    Scalar(Expr),
    /// `struct { int a; bool b[2]; }`: fields with their types and array dimensions.
    Struct(Vec<Field>),
    /// A `typedef` name.
    Named(String),
}

/// A field of a struct type.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Field {
    pub ty: Type,
    pub name: String,
    pub dims: Vec<Expr>,
}

/// A type with its prefixes: `const int[0,3]`, `urgent broadcast chan`, `clock`, `id_t`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Type {
    pub is_const: bool,
    /// `meta`: a variable UPPAAL leaves out of state comparisons. keen keeps it in the state,
    /// which is the exact semantics (UPPAAL's merge is an abstraction that is only sound for
    /// temporaries, the intended use).
    pub meta: bool,
    pub urgent: bool,
    pub broadcast: bool,
    pub base: BaseType,
}

impl Type {
    /// A type without prefixes.
    pub fn plain(base: BaseType) -> Type {
        Type {
            is_const: false,
            meta: false,
            urgent: false,
            broadcast: false,
            base,
        }
    }
}

/// An initialiser: an expression or a brace list (arrays).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Init {
    Expr(Expr),
    List(Vec<Init>),
}

/// One declaration. `int a, b[2];` reads as two `Var` declarations.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Decl {
    /// Variable, constant, clock or channel (possibly an array, one expression per dimension).
    Var {
        ty: Type,
        name: String,
        dims: Vec<Expr>,
        init: Option<Init>,
    },
    /// `typedef T name;`
    Typedef { ty: Type, name: String },
    /// `T f(params) { … }` (`ret` is `None` for `void`).
    Function(Function),
}

/// A function of the declarations.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Function {
    pub ret: Option<Type>,
    pub name: String,
    pub params: Vec<Param>,
    pub body: Vec<Stmt>,
}

/// A statement of a function body.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Stmt {
    /// `e;`
    Expr(Expr),
    /// A local declaration (`int i = 0;` reads as one `Local` per variable).
    Local(Decl),
    Block(Vec<Stmt>),
    If(Expr, Box<Stmt>, Option<Box<Stmt>>),
    While(Expr, Box<Stmt>),
    DoWhile(Box<Stmt>, Expr),
    /// `for (init; cond; step) body`, each part possibly empty.
    For {
        init: Vec<Expr>,
        cond: Option<Expr>,
        step: Vec<Expr>,
        body: Box<Stmt>,
    },
    /// `for (i : T) body`: `i` ranges over the integer type `T`.
    ForRange(String, Type, Box<Stmt>),
    Return(Option<Expr>),
    Break,
    Continue,
    /// `;`
    Empty,
}

/// A template parameter: `const int id`, `int &x`, `clock &c`, `id_t pid`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Param {
    pub ty: Type,
    pub by_ref: bool,
    pub name: String,
    pub dims: Vec<Expr>,
}

/// A location of a template.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct LocationDecl {
    pub name: String,
    pub invariant: Option<Expr>,
    pub kind: LocationKind,
}

/// `select i : int[0,3]` binding on an edge.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct SelectDecl {
    pub name: String,
    pub ty: Type,
}

/// Synchronisation label `c!` / `c?` (`c` possibly an indexed channel array).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct SyncDecl {
    pub channel: Expr,
    pub dir: SyncDir,
}

/// An edge of a template.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct EdgeDecl {
    pub source: String,
    pub target: String,
    /// `false` for uncontrollable edges (`-u->` in `.xta`, `controllable="false"` in `.xml`).
    pub controllable: bool,
    pub select: Vec<SelectDecl>,
    pub guard: Option<Expr>,
    pub sync: Option<SyncDecl>,
    /// Assignments, increments, clock resets, in order.
    pub updates: Vec<Expr>,
}

/// A template (UPPAAL 3: `process`).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Template {
    pub name: String,
    pub params: Vec<Param>,
    pub declarations: Vec<Decl>,
    pub locations: Vec<LocationDecl>,
    pub init: String,
    pub edges: Vec<EdgeDecl>,
}

/// `P1 = P(1, 2);` (also written `P1 := P(1, 2);`).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Instantiation {
    pub name: String,
    pub template: String,
    pub args: Vec<Expr>,
}

/// A whole model as written.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct System {
    pub declarations: Vec<Decl>,
    pub templates: Vec<Template>,
    pub instantiations: Vec<Instantiation>,
    /// The `system` line: instantiation names, or template names (a template with unbound
    /// bounded-integer parameters is instantiated for every combination of values, named
    /// `P(1)`, `P(2)`, … as UPPAAL does).
    pub processes: Vec<String>,
}

impl System {
    /// The template named `name`.
    pub fn template(&self, name: &str) -> Option<&Template> {
        self.templates.iter().find(|t| t.name == name)
    }
}

impl fmt::Display for Type {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.meta {
            write!(f, "meta ")?;
        }
        if self.is_const {
            write!(f, "const ")?;
        }
        if self.urgent {
            write!(f, "urgent ")?;
        }
        if self.broadcast {
            write!(f, "broadcast ")?;
        }
        match &self.base {
            BaseType::Int(None) => write!(f, "int"),
            BaseType::Int(Some((lo, hi))) => write!(f, "int[{lo},{hi}]"),
            BaseType::Bool => write!(f, "bool"),
            BaseType::Clock => write!(f, "clock"),
            BaseType::Chan => write!(f, "chan"),
            BaseType::Scalar(n) => write!(f, "scalar[{n}]"),
            BaseType::Struct(fields) => {
                write!(f, "struct {{")?;
                for fl in fields {
                    write!(f, " {} {}", fl.ty, fl.name)?;
                    for d in &fl.dims {
                        write!(f, "[{d}]")?;
                    }
                    write!(f, ";")?;
                }
                write!(f, " }}")
            }
            BaseType::Named(n) => write!(f, "{n}"),
        }
    }
}

impl fmt::Display for Init {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Init::Expr(e) => write!(f, "{e}"),
            Init::List(items) => {
                write!(f, "{{")?;
                for (k, i) in items.iter().enumerate() {
                    if k > 0 {
                        write!(f, ", ")?;
                    }
                    write!(f, "{i}")?;
                }
                write!(f, "}}")
            }
        }
    }
}

impl fmt::Display for Decl {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Decl::Var {
                ty,
                name,
                dims,
                init,
            } => {
                write!(f, "{ty} {name}")?;
                for d in dims {
                    write!(f, "[{d}]")?;
                }
                if let Some(i) = init {
                    write!(f, " = {i}")?;
                }
                write!(f, ";")
            }
            Decl::Typedef { ty, name } => write!(f, "typedef {ty} {name};"),
            Decl::Function(func) => {
                match &func.ret {
                    Some(t) => write!(f, "{t} ")?,
                    None => write!(f, "void ")?,
                }
                writeln!(f, "{}({})", func.name, comma_list(&func.params))?;
                write_block(f, &func.body, 0)
            }
        }
    }
}

fn indent(f: &mut fmt::Formatter<'_>, depth: usize) -> fmt::Result {
    write!(f, "{:1$}", "", 4 * depth)
}

fn write_block(f: &mut fmt::Formatter<'_>, body: &[Stmt], depth: usize) -> fmt::Result {
    writeln!(f, "{{")?;
    for s in body {
        indent(f, depth + 1)?;
        write_stmt(f, s, depth + 1)?;
        writeln!(f)?;
    }
    indent(f, depth)?;
    write!(f, "}}")
}

/// Prints a statement from the current position, without a final newline; a nested statement
/// that is not a block follows on the same line, so `else` binds as it did when parsed.
fn write_stmt(f: &mut fmt::Formatter<'_>, s: &Stmt, depth: usize) -> fmt::Result {
    match s {
        Stmt::Expr(e) => write!(f, "{e};"),
        Stmt::Local(d) => write!(f, "{d}"),
        Stmt::Block(b) => write_block(f, b, depth),
        Stmt::If(c, a, b) => {
            write!(f, "if ({c}) ")?;
            write_stmt(f, a, depth)?;
            if let Some(b) = b {
                write!(f, " else ")?;
                write_stmt(f, b, depth)?;
            }
            Ok(())
        }
        Stmt::While(c, b) => {
            write!(f, "while ({c}) ")?;
            write_stmt(f, b, depth)
        }
        Stmt::DoWhile(b, c) => {
            write!(f, "do ")?;
            write_stmt(f, b, depth)?;
            write!(f, " while ({c});")
        }
        Stmt::For {
            init,
            cond,
            step,
            body,
        } => {
            write!(f, "for ({}; ", comma_list(init))?;
            if let Some(c) = cond {
                write!(f, "{c}")?;
            }
            write!(f, "; {}) ", comma_list(step))?;
            write_stmt(f, body, depth)
        }
        Stmt::ForRange(n, t, b) => {
            write!(f, "for ({n} : {t}) ")?;
            write_stmt(f, b, depth)
        }
        Stmt::Return(None) => write!(f, "return;"),
        Stmt::Return(Some(e)) => write!(f, "return {e};"),
        Stmt::Break => write!(f, "break;"),
        Stmt::Continue => write!(f, "continue;"),
        Stmt::Empty => write!(f, ";"),
    }
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} {}{}",
            self.ty,
            if self.by_ref { "&" } else { "" },
            self.name
        )?;
        for d in &self.dims {
            write!(f, "[{d}]")?;
        }
        Ok(())
    }
}

impl fmt::Display for SyncDecl {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let d = match self.dir {
            SyncDir::Send => "!",
            SyncDir::Receive => "?",
        };
        write!(f, "{}{d}", self.channel.postfix_operand())
    }
}

impl fmt::Display for SelectDecl {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} : {}", self.name, self.ty)
    }
}

/// Prints comma-separated items.
pub(crate) fn comma_list<T: fmt::Display>(items: &[T]) -> String {
    items
        .iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}
