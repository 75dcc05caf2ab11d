//! Instantiation and name resolution: [`System`] → [`Network`].

use super::eval::{ArrayPlace, CArg, CExpr, CFunction, CStmt, EvalErrorKind, ParamSlot};
use super::network::*;
use super::{BaseType, Decl, EdgeDecl, Function, Init, Stmt, System, Template, Type};
use crate::expr::{AssignOp, BinOp, Expr, IncDec, Quantifier, UnOp};
use std::cell::Cell;
use std::collections::HashMap;
use std::sync::Arc;

/// Default range of `int`, as in UPPAAL.
pub const INT_MIN: i64 = -32768;
/// Default range of `int`, as in UPPAAL.
pub const INT_MAX: i64 = 32767;

/// Upper limit on edges produced by `select` expansion, per template edge.
const MAX_SELECT_EXPANSION: usize = 100_000;
/// Upper limit on quantifier instances expanded in one compilation.
const MAX_QUANTIFIER_INSTANCES: usize = 100_000;
/// Upper limit on processes produced by partial instantiation, and on array sizes.
const MAX_INSTANCES: usize = 100_000;

/// What a name stands for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Entity {
    Const(i64),
    ConstArray {
        dims: Arc<[u32]>,
        values: Arc<[i64]>,
    },
    Var {
        slot: VarId,
    },
    VarArray {
        base: VarId,
        dims: Arc<[u32]>,
    },
    Clock(ClockId),
    ClockArray {
        base: ClockId,
        dims: Arc<[u32]>,
    },
    Chan(ChannelId),
    ChanArray {
        base: ChannelId,
        dims: Arc<[u32]>,
    },
    Type(Type),
    /// A location of a process (queries address them as `P.loc`).
    Location(ProcessId, LocationId),
    Function(Arc<CFunction>),
    /// A local variable or by-value parameter of the function being compiled (frame slot).
    Local {
        slot: u32,
    },
    LocalArray {
        base: u32,
        dims: Arc<[u32]>,
    },
    /// A scalar parameter by reference of the function being compiled.
    RefParam(u32),
    RefArrayParam {
        k: u32,
        dims: Arc<[u32]>,
    },
    /// A variable of a struct type: its fields are declared as `name.field` (arrays of structs
    /// as one array per field, the struct's dimensions first).
    Struct,
}

/// The frame of the function being compiled.
#[derive(Default)]
struct Frame {
    slots: Vec<(i64, i64)>,
    refs: u32,
}

/// A resolved scalar type.
#[derive(Clone, Debug)]
enum RType {
    Int { lo: i64, hi: i64, is_const: bool },
    Clock,
    Chan { kind: ChannelKind, urgent: bool },
}

type Scope = Vec<(String, Entity)>;

pub(crate) struct Compiler {
    /// Quantifier instances left to expand (nested quantifiers multiply).
    budget: std::cell::Cell<usize>,
    /// Whether assignments may occur in the expression being compiled (updates and function
    /// bodies), and whether one assigned something outside the current function's frame.
    effects: Cell<bool>,
    wrote_outside: Cell<bool>,
    frame: Option<Frame>,
    net: Network,
    scopes: Vec<Scope>,
    context: String,
}

fn invalid(context: &str, message: impl Into<String>) -> ModelError {
    ModelError::Invalid {
        context: context.to_string(),
        message: message.into(),
    }
}

impl Network {
    /// Instantiates and compiles a system.
    pub fn compile(sys: &System) -> Result<Network, ModelError> {
        let mut c = Compiler {
            budget: std::cell::Cell::new(MAX_QUANTIFIER_INSTANCES),
            effects: Cell::new(false),
            wrote_outside: Cell::new(false),
            frame: None,
            net: Network {
                clocks: vec!["0".to_string()],
                ..Network::empty()
            },
            scopes: vec![Vec::new()],
            context: "global declarations".to_string(),
        };
        for d in &sys.declarations {
            c.declare(d, "")?;
        }
        let instances = c.instances(sys)?;
        for (name, template, args) in instances {
            c.instantiate(&name, template, &args)?;
        }
        c.net.globals = c.scopes.pop().unwrap_or_default();
        c.finish();
        Ok(c.net)
    }
}

impl Compiler {
    pub(crate) fn lookup(&self, name: &str) -> Option<&Entity> {
        for s in self.scopes.iter().rev() {
            if let Some((_, e)) = s.iter().rev().find(|(n, _)| n == name) {
                return Some(e);
            }
        }
        None
    }

    fn bind(&mut self, name: &str, e: Entity) -> Result<(), ModelError> {
        let scope = self.scopes.last_mut().expect("a scope is always open");
        if scope.iter().any(|(n, _)| n == name) {
            return Err(invalid(&self.context, format!("`{name}` declared twice")));
        }
        scope.push((name.to_string(), e));
        Ok(())
    }

    fn undeclared(&self, name: &str) -> ModelError {
        ModelError::Undeclared {
            context: self.context.clone(),
            name: name.to_string(),
        }
    }

    fn eval_err(&self, k: EvalErrorKind) -> ModelError {
        invalid(&self.context, k.to_string())
    }

    /// Evaluates an expression that must be known at compile time.
    fn const_eval(&self, e: &Expr) -> Result<i64, ModelError> {
        let c = self.int_expr_raw(e)?;
        if c.depends_on_state() {
            return Err(invalid(
                &self.context,
                format!("`{e}` is not a compile-time constant"),
            ));
        }
        c.eval(&[], &[]).map_err(|k| self.eval_err(k))
    }

    fn resolve_type(&self, ty: &Type) -> Result<RType, ModelError> {
        let t = match &ty.base {
            BaseType::Int(None) => RType::Int {
                lo: INT_MIN,
                hi: INT_MAX,
                is_const: ty.is_const,
            },
            BaseType::Int(Some((lo, hi))) => {
                let lo = self.const_eval(lo)?;
                let hi = self.const_eval(hi)?;
                if lo > hi || lo < i64::from(i32::MIN) || hi > i64::from(i32::MAX) {
                    return Err(invalid(
                        &self.context,
                        format!("invalid integer range [{lo}, {hi}]"),
                    ));
                }
                RType::Int {
                    lo,
                    hi,
                    is_const: ty.is_const,
                }
            }
            BaseType::Bool => RType::Int {
                lo: 0,
                hi: 1,
                is_const: ty.is_const,
            },
            BaseType::Scalar(n) => {
                let n = self.const_eval(n)?;
                if n <= 0 || n > i64::from(i32::MAX) {
                    return Err(invalid(&self.context, format!("invalid scalar size {n}")));
                }
                RType::Int {
                    lo: 0,
                    hi: n - 1,
                    is_const: ty.is_const,
                }
            }
            BaseType::Struct(_) => {
                return Err(invalid(
                    &self.context,
                    format!("`{ty}`: structs are supported as variables only (not as parameters, return values or ranges)"),
                ))
            }
            BaseType::Clock => RType::Clock,
            BaseType::Chan => RType::Chan {
                kind: if ty.broadcast {
                    ChannelKind::Broadcast
                } else {
                    ChannelKind::Binary
                },
                urgent: ty.urgent,
            },
            BaseType::Named(n) => match self.lookup(n) {
                Some(Entity::Type(inner)) => {
                    let inner = inner.clone();
                    let mut r = self.resolve_type(&inner)?;
                    match &mut r {
                        RType::Int { is_const, .. } => *is_const |= ty.is_const,
                        RType::Chan { kind, urgent } => {
                            *urgent |= ty.urgent;
                            if ty.broadcast {
                                *kind = ChannelKind::Broadcast;
                            }
                        }
                        RType::Clock => {}
                    }
                    r
                }
                Some(_) => return Err(invalid(&self.context, format!("`{n}` is not a type"))),
                None => return Err(self.undeclared(n)),
            },
        };
        Ok(t)
    }

    fn dims(&self, dims: &[Expr]) -> Result<Arc<[u32]>, ModelError> {
        let mut out = Vec::with_capacity(dims.len());
        let mut total: usize = 1;
        for d in dims {
            let v = self.const_eval(d)?;
            if v <= 0 || v > MAX_INSTANCES as i64 {
                return Err(invalid(&self.context, format!("invalid array size {v}")));
            }
            total = total.saturating_mul(v as usize);
            if total > MAX_INSTANCES {
                return Err(invalid(&self.context, "array too large"));
            }
            out.push(v as u32);
        }
        Ok(out.into())
    }

    /// Flattens an initialiser into `n` values (missing initialiser: `None`).
    fn init_values(
        &self,
        init: Option<&Init>,
        dims: &[u32],
    ) -> Result<Option<Vec<i64>>, ModelError> {
        let Some(init) = init else { return Ok(None) };
        let mut out = Vec::new();
        self.flatten_init(init, dims, &mut out, Self::const_eval)?;
        Ok(Some(out))
    }

    /// Flattens an initialiser of the shape `dims` into `out`, in row-major order, turning each
    /// element expression into a value with `leaf` (global initialisers are constants, local
    /// ones are compiled expressions).
    fn flatten_init<T>(
        &self,
        init: &Init,
        dims: &[u32],
        out: &mut Vec<T>,
        leaf: fn(&Self, &Expr) -> Result<T, ModelError>,
    ) -> Result<(), ModelError> {
        match (init, dims.split_first()) {
            (Init::Expr(e), None) => {
                out.push(leaf(self, e)?);
                Ok(())
            }
            (Init::List(items), Some((d, rest))) if items.len() == *d as usize => {
                for i in items {
                    self.flatten_init(i, rest, out, leaf)?;
                }
                Ok(())
            }
            _ => Err(invalid(
                &self.context,
                "initialiser does not match the declared shape",
            )),
        }
    }

    fn new_var(&mut self, name: String, lo: i64, hi: i64, init: i64) -> Result<VarId, ModelError> {
        if init < lo || init > hi {
            return Err(invalid(
                &self.context,
                format!("initial value {init} of {name} out of range [{lo}, {hi}]"),
            ));
        }
        let id = VarId(self.net.vars.len() as u32);
        self.net.vars.push(Variable {
            name,
            lo,
            hi,
            initial: init as i32,
        });
        self.net.ranges.push((lo, hi));
        Ok(id)
    }

    fn element_names(prefix: &str, dims: &[u32]) -> Vec<String> {
        let mut names = vec![prefix.to_string()];
        for d in dims {
            names = names
                .iter()
                .flat_map(|n| (0..*d).map(move |i| format!("{n}[{i}]")))
                .collect();
        }
        names
    }

    /// Declares `d`; `prefix` qualifies process-local names (`P1.`).
    fn declare(&mut self, d: &Decl, prefix: &str) -> Result<(), ModelError> {
        if self.frame.is_some() {
            return self.declare_local(d);
        }
        match d {
            Decl::Function(f) => {
                let saved =
                    std::mem::replace(&mut self.context, format!("{}function {}", prefix, f.name));
                let r = self.function(f);
                self.context = saved;
                let cf = r?;
                self.bind(&f.name, Entity::Function(Arc::new(cf)))
            }
            Decl::Typedef { ty, name } if self.struct_fields(ty).is_some() => {
                self.bind(name, Entity::Type(ty.clone()))
            }
            Decl::Var {
                ty,
                name,
                dims,
                init,
            } if self.struct_fields(ty).is_some() => {
                let fields = self.struct_fields(ty).unwrap_or_default();
                self.declare_struct(ty.is_const, name, dims, &fields, init.as_ref(), prefix)
            }
            Decl::Typedef { ty, name } => {
                // Resolve now so ranges refer to the constants visible here.
                let rt = self.resolve_type(ty)?;
                let resolved = match rt {
                    RType::Int { lo, hi, .. } => Type {
                        is_const: ty.is_const,
                        meta: ty.meta,
                        urgent: false,
                        broadcast: false,
                        base: BaseType::Int(Some((Expr::Int(lo), Expr::Int(hi)))),
                    },
                    _ => ty.clone(),
                };
                self.bind(name, Entity::Type(resolved))
            }
            Decl::Var {
                ty,
                name,
                dims,
                init,
            } => {
                let rt = self.resolve_type(ty)?;
                let dims = self.dims(dims)?;
                let qualified = format!("{prefix}{name}");
                let entity = match rt {
                    RType::Int { lo, hi, is_const } => {
                        let n: usize = dims.iter().map(|d| *d as usize).product();
                        let values = self.init_values(init.as_ref(), &dims)?;
                        if is_const {
                            let Some(values) = values else {
                                return Err(invalid(
                                    &self.context,
                                    format!("constant `{name}` has no value"),
                                ));
                            };
                            for v in &values {
                                if *v < lo || *v > hi {
                                    return Err(invalid(&self.context, format!("value {v} of constant `{name}` out of range [{lo}, {hi}]")));
                                }
                            }
                            if dims.is_empty() {
                                Entity::Const(values[0])
                            } else {
                                Entity::ConstArray {
                                    dims,
                                    values: values.into(),
                                }
                            }
                        } else {
                            let default = if lo > 0 || hi < 0 { lo } else { 0 };
                            let values = values.unwrap_or_else(|| vec![default; n]);
                            let names = Self::element_names(&qualified, &dims);
                            let mut base = None;
                            for (nm, v) in names.into_iter().zip(values) {
                                let id = self.new_var(nm, lo, hi, v)?;
                                base.get_or_insert(id);
                            }
                            let base = base.expect("arrays are non-empty");
                            if dims.is_empty() {
                                Entity::Var { slot: base }
                            } else {
                                Entity::VarArray { base, dims }
                            }
                        }
                    }
                    RType::Clock => {
                        if init.is_some() {
                            return Err(invalid(&self.context, "clocks cannot be initialised"));
                        }
                        let base = ClockId(self.net.clocks.len() as u32);
                        self.net
                            .clocks
                            .extend(Self::element_names(&qualified, &dims));
                        if dims.is_empty() {
                            Entity::Clock(base)
                        } else {
                            Entity::ClockArray { base, dims }
                        }
                    }
                    RType::Chan { kind, urgent } => {
                        if init.is_some() {
                            return Err(invalid(&self.context, "channels cannot be initialised"));
                        }
                        let base = ChannelId(self.net.channels.len() as u32);
                        for n in Self::element_names(&qualified, &dims) {
                            self.net.channels.push(Channel {
                                name: n,
                                kind,
                                urgent,
                            });
                        }
                        if dims.is_empty() {
                            Entity::Chan(base)
                        } else {
                            Entity::ChanArray { base, dims }
                        }
                    }
                };
                self.bind(name, entity)
            }
        }
    }

    /// The fields of a struct type (directly or through typedefs), `None` for other types.
    fn struct_fields(&self, ty: &Type) -> Option<Vec<super::Field>> {
        match &ty.base {
            BaseType::Struct(f) => Some(f.clone()),
            BaseType::Named(n) => match self.lookup(n) {
                Some(Entity::Type(t)) => self.struct_fields(&t.clone()),
                _ => None,
            },
            _ => None,
        }
    }

    /// Declares a struct variable as one variable per field, named `name.field`, with the
    /// variable's dimensions before the field's.
    fn declare_struct(
        &mut self,
        is_const: bool,
        name: &str,
        dims: &[Expr],
        fields: &[super::Field],
        init: Option<&Init>,
        prefix: &str,
    ) -> Result<(), ModelError> {
        let inits: Vec<Option<Init>> = match init {
            None => vec![None; fields.len()],
            Some(Init::List(items)) if dims.is_empty() && items.len() == fields.len() => {
                items.iter().cloned().map(Some).collect()
            }
            Some(_) => {
                return Err(invalid(
                    &self.context,
                    format!("initialiser of struct `{name}`: one value per field (arrays of structs cannot be initialised)"),
                ))
            }
        };
        for (f, i) in fields.iter().zip(inits) {
            let mut ty = f.ty.clone();
            ty.is_const |= is_const;
            let d = Decl::Var {
                ty,
                name: format!("{name}.{}", f.name),
                dims: dims.iter().chain(&f.dims).cloned().collect(),
                init: i,
            };
            self.declare(&d, prefix)?;
        }
        self.bind(name, Entity::Struct)
    }

    /// `s.a`, `arr[i].b[j]` as the flattened field variable `s.a`, `arr.b[i][j]`, when the
    /// root is a struct variable.
    pub(crate) fn flat_field(&self, e: &Expr) -> Option<Expr> {
        let mut idx = Vec::new();
        let mut fields = Vec::new();
        let mut cur = e;
        let root = loop {
            match cur {
                Expr::Index(a, i) => {
                    idx.push((**i).clone());
                    cur = a;
                }
                Expr::Dot(a, f) => {
                    fields.push(f.as_str());
                    cur = a;
                }
                Expr::Ident(n) => break n,
                _ => return None,
            }
        };
        if fields.is_empty() || !matches!(self.lookup(root), Some(Entity::Struct)) {
            return None;
        }
        fields.reverse();
        let name = format!("{root}.{}", fields.join("."));
        Some(idx.into_iter().rev().fold(Expr::Ident(name), |a, i| {
            Expr::Index(Box::new(a), Box::new(i))
        }))
    }

    /// Inside a function body: typedefs only (variables are statements, see [`Self::stmts`]).
    fn declare_local(&mut self, d: &Decl) -> Result<(), ModelError> {
        match d {
            Decl::Typedef { ty, name } => {
                self.resolve_type(ty)?;
                self.bind(name, Entity::Type(ty.clone()))
            }
            Decl::Function(f) => Err(invalid(
                &self.context,
                format!("function `{}` declared inside a function", f.name),
            )),
            Decl::Var { name, .. } => Err(invalid(
                &self.context,
                format!("`{name}` declared outside a statement"),
            )),
        }
    }

    fn int_range_of(&self, ty: &Type, what: &str) -> Result<(i64, i64), ModelError> {
        match self.resolve_type(ty)? {
            RType::Int { lo, hi, .. } => Ok((lo, hi)),
            _ => Err(invalid(
                &self.context,
                format!("{what} of type `{ty}`: functions support integers and booleans only"),
            )),
        }
    }

    /// Allocates `n` frame slots of range `[lo, hi]`; returns the first.
    fn alloc(&mut self, n: usize, lo: i64, hi: i64) -> Result<u32, ModelError> {
        let frame = self.frame.as_mut().expect("inside a function");
        if frame.slots.len() + n > MAX_INSTANCES {
            return Err(invalid(&self.context, "function frame too large"));
        }
        let first = frame.slots.len() as u32;
        frame.slots.extend(std::iter::repeat_n((lo, hi), n));
        Ok(first)
    }

    /// Compiles a function of the declarations.
    fn function(&mut self, f: &Function) -> Result<CFunction, ModelError> {
        let ret = match &f.ret {
            None => None,
            Some(t) => Some(self.int_range_of(t, "a return value")?),
        };
        self.frame = Some(Frame::default());
        self.scopes.push(Vec::new());
        let saved_effects = self.effects.replace(true);
        let saved_wrote = self.wrote_outside.replace(false);
        let r = self.function_body(f, ret.is_some());
        self.effects.set(saved_effects);
        let impure = self.wrote_outside.replace(saved_wrote);
        self.scopes.pop();
        let frame = self.frame.take().unwrap_or_default();
        let (params, body) = r?;
        Ok(CFunction {
            name: f.name.clone(),
            params,
            slots: frame.slots,
            refs: frame.refs,
            ret,
            body,
            impure,
        })
    }

    fn function_body(
        &mut self,
        f: &Function,
        returns: bool,
    ) -> Result<(Vec<ParamSlot>, Vec<CStmt>), ModelError> {
        let mut params = Vec::with_capacity(f.params.len());
        for p in &f.params {
            let (lo, hi) = self.int_range_of(&p.ty, &format!("parameter `{}`", p.name))?;
            let dims = self.dims(&p.dims)?;
            let len: usize = dims.iter().map(|d| *d as usize).product();
            let array = !dims.is_empty();
            let (slot, entity) = if p.by_ref {
                let frame = self.frame.as_mut().expect("inside a function");
                let k = frame.refs;
                frame.refs += 1;
                let e = if array {
                    Entity::RefArrayParam { k, dims }
                } else {
                    Entity::RefParam(k)
                };
                (
                    ParamSlot::Ref {
                        k,
                        array: array.then_some(len as u32),
                    },
                    e,
                )
            } else {
                let slot = self.alloc(len, lo, hi)?;
                let e = if array {
                    Entity::LocalArray { base: slot, dims }
                } else {
                    Entity::Local { slot }
                };
                (
                    ParamSlot::Value {
                        slot,
                        len: len as u32,
                        array,
                    },
                    e,
                )
            };
            self.bind(&p.name, entity)?;
            params.push(slot);
        }
        let body = self.stmts(&f.body, returns, 0)?;
        Ok((params, body))
    }

    /// Compiles a block of statements in its own scope; `loops` counts the enclosing loops.
    fn stmts(
        &mut self,
        body: &[Stmt],
        returns: bool,
        loops: u32,
    ) -> Result<Vec<CStmt>, ModelError> {
        self.scopes.push(Vec::new());
        let mut out = Vec::new();
        let r = body
            .iter()
            .try_for_each(|s| self.stmt(s, returns, loops, &mut out));
        self.scopes.pop();
        r.map(|()| out)
    }

    fn one(&mut self, s: &Stmt, returns: bool, loops: u32) -> Result<Vec<CStmt>, ModelError> {
        self.stmts(std::slice::from_ref(s), returns, loops)
    }

    fn stmt(
        &mut self,
        s: &Stmt,
        returns: bool,
        loops: u32,
        out: &mut Vec<CStmt>,
    ) -> Result<(), ModelError> {
        match s {
            Stmt::Expr(e) => out.push(CStmt::Expr(self.int_expr(e)?)),
            Stmt::Local(Decl::Var {
                ty,
                name,
                dims,
                init,
            }) => {
                let (lo, hi) = self.int_range_of(ty, &format!("local variable `{name}`"))?;
                let dims = self.dims(dims)?;
                let n: usize = dims.iter().map(|d| *d as usize).product();
                let mut values: Vec<CExpr> = Vec::with_capacity(n);
                match init {
                    Some(i) => self.flatten_init(i, &dims, &mut values, Self::int_expr)?,
                    None => {
                        let default = if lo > 0 || hi < 0 { lo } else { 0 };
                        values.resize(n, CExpr::Const(default));
                    }
                }
                let base = self.alloc(n, lo, hi)?;
                for (k, v) in values.into_iter().enumerate() {
                    out.push(CStmt::Expr(CExpr::Assign {
                        op: None,
                        target: Box::new(CExpr::Local(base + k as u32)),
                        value: Box::new(v),
                    }));
                }
                let e = if dims.is_empty() {
                    Entity::Local { slot: base }
                } else {
                    Entity::LocalArray { base, dims }
                };
                self.bind(name, e)?;
            }
            Stmt::Local(d) => self.declare_local(d)?,
            Stmt::Block(b) => out.extend(self.stmts(b, returns, loops)?),
            Stmt::If(c, a, b) => {
                let c = self.int_expr(c)?;
                let a = self.one(a, returns, loops)?;
                let b = match b {
                    Some(b) => self.one(b, returns, loops)?,
                    None => Vec::new(),
                };
                out.push(CStmt::If(c, a, b));
            }
            Stmt::While(c, b) | Stmt::DoWhile(b, c) => {
                let cond = Some(self.int_expr(c)?);
                let body = self.one(b, returns, loops + 1)?;
                out.push(CStmt::Loop {
                    cond,
                    body,
                    step: Vec::new(),
                    test_first: matches!(s, Stmt::While(..)),
                });
            }
            Stmt::For {
                init,
                cond,
                step,
                body,
            } => {
                for e in init {
                    out.push(CStmt::Expr(self.int_expr(e)?));
                }
                let cond = cond.as_ref().map(|c| self.int_expr(c)).transpose()?;
                let step = step
                    .iter()
                    .map(|e| self.int_expr(e))
                    .collect::<Result<_, _>>()?;
                let body = self.one(body, returns, loops + 1)?;
                out.push(CStmt::Loop {
                    cond,
                    body,
                    step,
                    test_first: true,
                });
            }
            Stmt::ForRange(n, ty, b) => {
                let (lo, hi) = self.int_range_of(ty, &format!("loop variable `{n}`"))?;
                let slot = self.alloc(1, lo, hi)?;
                self.scopes.push(vec![(n.clone(), Entity::Local { slot })]);
                let body = self.one(b, returns, loops + 1);
                self.scopes.pop();
                out.push(CStmt::ForRange {
                    slot,
                    lo,
                    hi,
                    body: body?,
                });
            }
            Stmt::Return(e) => {
                let e = match (e, returns) {
                    (Some(e), true) => Some(self.int_expr(e)?),
                    (None, false) => None,
                    (Some(_), false) => {
                        return Err(invalid(&self.context, "a void function returns a value"))
                    }
                    (None, true) => {
                        return Err(invalid(&self.context, "`return;` without a value"))
                    }
                };
                out.push(CStmt::Return(e));
            }
            Stmt::Break | Stmt::Continue if loops == 0 => {
                return Err(invalid(
                    &self.context,
                    "`break` or `continue` outside a loop",
                ))
            }
            Stmt::Break => out.push(CStmt::Break),
            Stmt::Continue => out.push(CStmt::Continue),
            Stmt::Empty => {}
        }
        Ok(())
    }

    /// An assignable place (`x`, `a[i]`, a local, a reference) for an assignment.
    fn place_expr(&self, e: &Expr) -> Result<CExpr, ModelError> {
        if self.clock_of(e)?.is_some() {
            return Err(invalid(
                &self.context,
                format!("`{e}`: clocks can only be assigned by edge updates, not inside functions or expressions"),
            ));
        }
        let t = self.int_expr_raw(e)?;
        match t {
            CExpr::Var(_) | CExpr::Elem { .. } | CExpr::Ref(_) | CExpr::RefElem { .. } => {
                self.wrote_outside.set(true);
                Ok(t)
            }
            CExpr::Local(_) | CExpr::LocalElem { .. } => Ok(t),
            _ => Err(invalid(&self.context, format!("`{e}` cannot be assigned"))),
        }
    }

    /// A call of a function of the declarations.
    fn call(&self, name: &str, args: &[Expr]) -> Result<CExpr, ModelError> {
        let f = match self.lookup(name) {
            Some(Entity::Function(f)) => f.clone(),
            Some(_) => {
                return Err(invalid(
                    &self.context,
                    format!("`{name}` is not a function"),
                ))
            }
            None => return Err(self.undeclared(name)),
        };
        if f.params.len() != args.len() {
            return Err(invalid(
                &self.context,
                format!(
                    "`{name}` takes {} arguments, {} given",
                    f.params.len(),
                    args.len()
                ),
            ));
        }
        if f.impure {
            if !self.effects.get() {
                return Err(invalid(
                    &self.context,
                    format!("side effects are not allowed here: function `{name}` assigns variables that are not its own (UPPAAL requires guards, invariants and synchronisations to be side-effect free)"),
                ));
            }
            self.wrote_outside.set(true);
        }
        let mut out = Vec::with_capacity(args.len());
        for (p, a) in f.params.iter().zip(args) {
            out.push(match p {
                ParamSlot::Value { array: false, .. } => CArg::Value(self.int_expr_raw(a)?),
                ParamSlot::Ref { array: None, .. } => {
                    let place = self.int_expr_raw(a)?;
                    if !matches!(
                        place,
                        CExpr::Var(_)
                            | CExpr::Elem { .. }
                            | CExpr::Ref(_)
                            | CExpr::RefElem { .. }
                            | CExpr::Local(_)
                            | CExpr::LocalElem { .. }
                    ) {
                        return Err(invalid(
                            &self.context,
                            format!("`{a}` cannot be passed by reference to `{name}`"),
                        ));
                    }
                    CArg::Ref(place)
                }
                ParamSlot::Value { len, .. }
                | ParamSlot::Ref {
                    array: Some(len), ..
                } => CArg::Array {
                    array: self.array_place(a, *len, name)?,
                    len: *len,
                },
            });
        }
        Ok(CExpr::Call(f, out.into()))
    }

    fn array_place(&self, a: &Expr, len: u32, f: &str) -> Result<ArrayPlace, ModelError> {
        let total = |dims: &[u32]| dims.iter().map(|d| *d as u64).product::<u64>();
        let (place, dims) = match a {
            Expr::Ident(n) => match self.lookup(n) {
                Some(Entity::VarArray { base, dims }) => (ArrayPlace::Global(*base), dims),
                Some(Entity::LocalArray { base, dims }) => (ArrayPlace::Local(*base), dims),
                Some(Entity::RefArrayParam { k, dims }) => (ArrayPlace::Ref(*k), dims),
                None => return Err(self.undeclared(n)),
                _ => {
                    return Err(invalid(
                        &self.context,
                        format!("`{a}` is not an integer array variable (argument of `{f}`)"),
                    ))
                }
            },
            _ => {
                return Err(invalid(
                    &self.context,
                    format!("`{a}`: arrays are passed by their name (argument of `{f}`)"),
                ))
            }
        };
        if total(dims) != u64::from(len) {
            return Err(invalid(
                &self.context,
                format!("`{a}` has the wrong size for `{f}`"),
            ));
        }
        Ok(place)
    }

    /// The processes of the `system` line: (name, template, arguments).
    fn instances<'s>(&self, sys: &'s System) -> Result<Vec<Instance<'s>>, ModelError> {
        let mut out = Vec::new();
        if sys.processes.is_empty() {
            return Err(invalid("system", "no `system` line"));
        }
        for name in &sys.processes {
            if let Some(inst) = sys.instantiations.iter().find(|i| &i.name == name) {
                let t = sys.template(&inst.template).ok_or_else(|| {
                    invalid(
                        &format!("instantiation {name}"),
                        format!("no template `{}`", inst.template),
                    )
                })?;
                if t.params.len() != inst.args.len() {
                    return Err(invalid(
                        &format!("instantiation {name}"),
                        format!(
                            "template `{}` takes {} arguments, {} given",
                            t.name,
                            t.params.len(),
                            inst.args.len()
                        ),
                    ));
                }
                out.push((name.clone(), t, inst.args.iter().map(Arg::Expr).collect()));
            } else if let Some(t) = sys.template(name) {
                // Partial instantiation: every combination of the parameters' ranges.
                let mut combos: Vec<Vec<i64>> = vec![Vec::new()];
                for p in &t.params {
                    let ctx = format!("system {name}");
                    if p.by_ref || !p.dims.is_empty() {
                        return Err(invalid(
                            &ctx,
                            format!("parameter `{}` needs an argument", p.name),
                        ));
                    }
                    let RType::Int { lo, hi, .. } = self.resolve_type(&p.ty)? else {
                        return Err(invalid(
                            &ctx,
                            format!("parameter `{}` needs an argument", p.name),
                        ));
                    };
                    if (hi - lo + 1) as usize * combos.len() > MAX_INSTANCES
                        || (lo == INT_MIN && hi == INT_MAX)
                    {
                        return Err(invalid(
                            &ctx,
                            format!("parameter `{}` has too many values to instantiate", p.name),
                        ));
                    }
                    combos = combos
                        .into_iter()
                        .flat_map(|c| {
                            (lo..=hi).map(move |v| {
                                let mut c2 = c.clone();
                                c2.push(v);
                                c2
                            })
                        })
                        .collect();
                }
                for c in combos {
                    let pname = if t.params.is_empty() {
                        name.clone()
                    } else {
                        format!(
                            "{name}({})",
                            c.iter()
                                .map(|v| v.to_string())
                                .collect::<Vec<_>>()
                                .join(",")
                        )
                    };
                    out.push((pname, t, c.into_iter().map(Arg::Value).collect()));
                }
            } else {
                return Err(invalid(
                    "system",
                    format!("`{name}` is neither an instantiation nor a template"),
                ));
            }
        }
        Ok(out)
    }

    fn instantiate(
        &mut self,
        name: &str,
        t: &Template,
        args: &[Arg<'_>],
    ) -> Result<(), ModelError> {
        self.context = format!("process {name}");
        let pid = ProcessId(self.net.processes.len() as u32);
        let prefix = format!("{name}.");
        // Arguments are evaluated in the global scope, then bound in the process scope.
        let mut bound = Vec::with_capacity(args.len());
        for (p, a) in t.params.iter().zip(args) {
            let e = match a {
                Arg::Value(v) => Entity::Const(*v),
                Arg::Expr(e) if p.by_ref => self.reference(e)?,
                Arg::Expr(e) => Entity::Const(self.const_eval(e)?),
            };
            bound.push(e);
        }
        self.scopes.push(Vec::new());
        for (p, e) in t.params.iter().zip(bound) {
            let rt = self.resolve_type(&p.ty)?;
            let e = match (rt, e) {
                (RType::Int { lo, hi, is_const }, Entity::Const(v)) if !p.by_ref => {
                    if v < lo || v > hi {
                        return Err(invalid(
                            &self.context,
                            format!("argument {v} for `{}` out of range [{lo}, {hi}]", p.name),
                        ));
                    }
                    if is_const {
                        Entity::Const(v)
                    } else {
                        Entity::Var {
                            slot: self.new_var(format!("{prefix}{}", p.name), lo, hi, v)?,
                        }
                    }
                }
                (
                    RType::Int { .. },
                    e @ (Entity::Var { .. }
                    | Entity::VarArray { .. }
                    | Entity::Const(_)
                    | Entity::ConstArray { .. }),
                ) => e,
                (RType::Clock, e @ (Entity::Clock(_) | Entity::ClockArray { .. })) => e,
                (RType::Chan { .. }, e @ (Entity::Chan(_) | Entity::ChanArray { .. })) => e,
                _ => {
                    return Err(invalid(
                        &self.context,
                        format!("argument for `{}` has the wrong kind", p.name),
                    ))
                }
            };
            self.bind(&p.name, e)?;
        }
        for d in &t.declarations {
            self.declare(d, &prefix)?;
        }
        let mut locations = Vec::with_capacity(t.locations.len());
        let mut loc_ids: HashMap<&str, LocationId> = HashMap::new();
        for (k, l) in t.locations.iter().enumerate() {
            if loc_ids.insert(&l.name, LocationId(k as u32)).is_some() {
                return Err(invalid(
                    &self.context,
                    format!("location `{}` declared twice", l.name),
                ));
            }
        }
        for l in &t.locations {
            self.context = format!("process {name}, invariant of {}", l.name);
            let invariant = match &l.invariant {
                Some(e) => self.constraint(e)?,
                None => CompiledConstraint::default(),
            };
            locations.push(Location {
                name: l.name.clone(),
                kind: l.kind,
                invariant,
            });
        }
        let initial = *loc_ids.get(t.init.as_str()).ok_or_else(|| {
            invalid(
                &format!("process {name}"),
                format!("initial location `{}` is not declared", t.init),
            )
        })?;
        let mut edges = Vec::new();
        for e in &t.edges {
            self.context = format!("process {name}, edge {} -> {}", e.source, e.target);
            let src = *loc_ids
                .get(e.source.as_str())
                .ok_or_else(|| invalid(&self.context, format!("no location `{}`", e.source)))?;
            let dst = *loc_ids
                .get(e.target.as_str())
                .ok_or_else(|| invalid(&self.context, format!("no location `{}`", e.target)))?;
            self.edge(e, src, dst, 0, &mut Vec::new(), &mut edges)?;
        }
        let mut outgoing = vec![Vec::new(); locations.len()];
        for (k, e) in edges.iter().enumerate() {
            outgoing[e.source.index()].push(EdgeId(k as u32));
        }
        let mut local = self.scopes.pop().unwrap_or_default();
        for (k, l) in t.locations.iter().enumerate() {
            local.push((l.name.clone(), Entity::Location(pid, LocationId(k as u32))));
        }
        self.net.locals.push(local);
        self.net.processes.push(Process {
            name: name.to_string(),
            template: t.name.clone(),
            locations,
            initial,
            edges,
            outgoing,
        });
        Ok(())
    }

    /// Compiles `e`, expanding its `select` bindings from index `k` on.
    fn edge(
        &mut self,
        e: &EdgeDecl,
        src: LocationId,
        dst: LocationId,
        k: usize,
        chosen: &mut Vec<(String, i64)>,
        out: &mut Vec<Edge>,
    ) -> Result<(), ModelError> {
        if let Some(sel) = e.select.get(k) {
            let RType::Int { lo, hi, .. } = self.resolve_type(&sel.ty)? else {
                return Err(invalid(&self.context, "select needs an integer range"));
            };
            if (hi - lo + 1) as usize > MAX_SELECT_EXPANSION {
                return Err(invalid(
                    &self.context,
                    format!("select `{}` has too many values", sel.name),
                ));
            }
            for v in lo..=hi {
                if out.len() > MAX_SELECT_EXPANSION {
                    return Err(invalid(&self.context, "select expansion too large"));
                }
                self.scopes.push(vec![(sel.name.clone(), Entity::Const(v))]);
                chosen.push((sel.name.clone(), v));
                let r = self.edge(e, src, dst, k + 1, chosen, out);
                chosen.pop();
                self.scopes.pop();
                r?;
            }
            return Ok(());
        }
        let guard = match &e.guard {
            Some(g) => self.constraint(g)?,
            None => CompiledConstraint::default(),
        };
        let sync = match &e.sync {
            None => None,
            Some(s) => Some(self.sync(&s.channel, s.dir)?),
        };
        if let Some(sy) = &sync {
            let ch = &self.net.channels[sy.base.index()];
            if !guard.clocks.is_empty() && ch.urgent {
                return Err(invalid(
                    &self.context,
                    "edges on urgent channels cannot have clock guards",
                ));
            }
            if !guard.clocks.is_empty()
                && ch.kind == ChannelKind::Broadcast
                && sy.dir == SyncDir::Receive
            {
                return Err(invalid(
                    &self.context,
                    "receiving edges of broadcast channels cannot have clock guards",
                ));
            }
        }
        let mut updates = Vec::new();
        for u in &e.updates {
            updates.push(self.update(u)?);
        }
        out.push(Edge {
            source: src,
            target: dst,
            controllable: e.controllable,
            guard,
            sync,
            updates,
            select: chosen.clone(),
        });
        Ok(())
    }

    fn sync(&self, chan: &Expr, dir: SyncDir) -> Result<Sync, ModelError> {
        let (name, idx) = split_index(chan);
        let Some(name) = name else {
            return Err(invalid(&self.context, format!("`{chan}` is not a channel")));
        };
        match self.lookup(name) {
            Some(Entity::Chan(c)) if idx.is_empty() => Ok(Sync {
                base: *c,
                dims: Vec::new(),
                index: Vec::new(),
                dir,
                array_name: name.to_string(),
            }),
            Some(Entity::ChanArray { base, dims }) if idx.len() == dims.len() => {
                let index = idx
                    .iter()
                    .map(|i| self.int_expr(i))
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(Sync {
                    base: *base,
                    dims: dims.to_vec(),
                    index,
                    dir,
                    array_name: name.to_string(),
                })
            }
            None => Err(self.undeclared(name)),
            _ => Err(invalid(&self.context, format!("`{chan}` is not a channel"))),
        }
    }

    /// The entity an argument for a reference parameter denotes.
    fn reference(&self, e: &Expr) -> Result<Entity, ModelError> {
        let (name, idx) = split_index(e);
        let Some(name) = name else {
            return Err(invalid(
                &self.context,
                format!("`{e}` cannot be passed by reference"),
            ));
        };
        let ent = self
            .lookup(name)
            .ok_or_else(|| self.undeclared(name))?
            .clone();
        if idx.is_empty() {
            return Ok(ent);
        }
        let consts = idx
            .iter()
            .map(|i| self.const_eval(i))
            .collect::<Result<Vec<_>, _>>()?;
        let flat = |dims: &[u32]| -> Result<u32, ModelError> {
            if consts.len() != dims.len() {
                return Err(invalid(
                    &self.context,
                    format!("`{e}`: wrong number of indices"),
                ));
            }
            let mut f = 0u32;
            for (d, i) in dims.iter().zip(&consts) {
                if *i < 0 || *i >= i64::from(*d) {
                    return Err(invalid(
                        &self.context,
                        format!("`{e}`: index {i} out of bounds"),
                    ));
                }
                f = f * d + *i as u32;
            }
            Ok(f)
        };
        match ent {
            Entity::VarArray { base, dims } => Ok(Entity::Var {
                slot: VarId(base.0 + flat(&dims)?),
            }),
            Entity::ClockArray { base, dims } => Ok(Entity::Clock(ClockId(base.0 + flat(&dims)?))),
            Entity::ChanArray { base, dims } => Ok(Entity::Chan(ChannelId(base.0 + flat(&dims)?))),
            Entity::ConstArray { dims, values } => Ok(Entity::Const(values[flat(&dims)? as usize])),
            _ => Err(invalid(&self.context, format!("`{e}` is not an array"))),
        }
    }

    /// The clock `e` denotes, if it is a clock (indices must be constant).
    fn clock_of(&self, e: &Expr) -> Result<Option<ClockId>, ModelError> {
        let (name, idx) = split_index(e);
        let Some(name) = name else { return Ok(None) };
        match self.lookup(name) {
            Some(Entity::Clock(c)) if idx.is_empty() => Ok(Some(*c)),
            Some(Entity::ClockArray { base, dims }) => {
                if idx.len() != dims.len() {
                    return Err(invalid(
                        &self.context,
                        format!("`{e}`: wrong number of indices"),
                    ));
                }
                let mut f = 0u32;
                for (d, i) in dims.iter().zip(idx) {
                    let v = self.const_eval(i)?;
                    if v < 0 || v >= i64::from(*d) {
                        return Err(invalid(
                            &self.context,
                            format!("`{e}`: index {v} out of bounds"),
                        ));
                    }
                    f = f * d + v as u32;
                }
                Ok(Some(ClockId(base.0 + f)))
            }
            _ => Ok(None),
        }
    }

    pub(crate) fn mentions_clock(&self, e: &Expr) -> Result<bool, ModelError> {
        // An explicit stack: expressions may be deep.
        let mut todo = vec![e];
        while let Some(e) = todo.pop() {
            if matches!(e, Expr::Ident(_) | Expr::Index(..)) && self.clock_of(e)?.is_some() {
                return Ok(true);
            }
            match e {
                Expr::Index(a, i) => todo.extend([&**a, &**i]),
                Expr::Unary(_, a)
                | Expr::IncDec(_, a)
                | Expr::Dot(a, _)
                | Expr::Quant(_, _, _, a) => todo.push(a),
                Expr::Binary(_, a, b) | Expr::Assign(_, a, b) => todo.extend([&**a, &**b]),
                Expr::Cond(a, b, c) => todo.extend([&**a, &**b, &**c]),
                Expr::Call(_, args) => todo.extend(args.iter()),
                Expr::Int(_) | Expr::Bool(_) | Expr::Ident(_) | Expr::Deadlock => {}
            }
        }
        Ok(false)
    }

    /// Splits a guard or invariant into integer conditions and clock constraints.
    pub(crate) fn constraint(&self, e: &Expr) -> Result<CompiledConstraint, ModelError> {
        let mut out = CompiledConstraint::default();
        for c in e.conjuncts() {
            if self.mentions_clock(c)? {
                out.clocks.extend(self.clock_atoms(c)?);
            } else {
                match self.int_expr(c)? {
                    CExpr::Const(v) if v != 0 => {}
                    ce => out.ints.push(ce),
                }
            }
        }
        Ok(out)
    }

    /// `l ≺ r` with clocks as one or two constraints `x_i - x_j ≺ bound`.
    pub(crate) fn clock_atoms(&self, e: &Expr) -> Result<Vec<ClockAtom>, ModelError> {
        let bad = || {
            invalid(&self.context, format!("unsupported clock constraint `{e}` (expected x - y ~ e or x ~ e, in a conjunction)"))
        };
        let (op, l, r) = match e {
            Expr::Binary(
                op @ (BinOp::Lt | BinOp::Le | BinOp::Ge | BinOp::Gt | BinOp::Eq),
                l,
                r,
            ) => (*op, l, r),
            Expr::Unary(UnOp::Not, inner) => {
                if let Expr::Binary(op @ (BinOp::Lt | BinOp::Le | BinOp::Ge | BinOp::Gt), l, r) =
                    &**inner
                {
                    let neg = match op {
                        BinOp::Lt => BinOp::Ge,
                        BinOp::Le => BinOp::Gt,
                        BinOp::Ge => BinOp::Lt,
                        _ => BinOp::Le,
                    };
                    return self.clock_atoms(&Expr::Binary(neg, l.clone(), r.clone()));
                }
                return Err(bad());
            }
            _ => return Err(bad()),
        };
        // (lhs - rhs) ≺ 0 for <, <=; (rhs - lhs) ≺ 0 for >, >=.
        let atom = |pos: &Expr, neg: &Expr, strict: bool| -> Result<ClockAtom, ModelError> {
            let mut clocks: Vec<(ClockId, i32)> = Vec::new();
            let mut ints: Vec<(i32, &Expr)> = Vec::new();
            self.linear(pos, 1, &mut clocks, &mut ints)?;
            self.linear(neg, -1, &mut clocks, &mut ints)?;
            let mut net: Vec<(ClockId, i32)> = Vec::new();
            for (c, s) in clocks {
                match net.iter_mut().find(|(d, _)| *d == c) {
                    Some(x) => x.1 += s,
                    None => net.push((c, s)),
                }
            }
            net.retain(|(_, s)| *s != 0);
            let plus: Vec<ClockId> = net
                .iter()
                .filter(|(_, s)| *s == 1)
                .map(|(c, _)| *c)
                .collect();
            let minus: Vec<ClockId> = net
                .iter()
                .filter(|(_, s)| *s == -1)
                .map(|(c, _)| *c)
                .collect();
            if net.iter().any(|(_, s)| s.abs() != 1)
                || plus.len() > 1
                || minus.len() > 1
                || net.is_empty()
            {
                return Err(bad());
            }
            let i = plus.first().copied().unwrap_or(ClockId::ZERO);
            let j = minus.first().copied().unwrap_or(ClockId::ZERO);
            // x_i - x_j + Σ ints ≺ 0  ⇔  x_i - x_j ≺ -Σ ints.
            let mut bound = CExpr::Const(0);
            for (s, t) in ints {
                let t = self.int_expr(t)?;
                bound = CExpr::Binary(
                    if s > 0 { BinOp::Sub } else { BinOp::Add },
                    Box::new(bound),
                    Box::new(t),
                );
            }
            Ok(ClockAtom {
                i,
                j,
                bound: bound.fold(),
                strict,
            })
        };
        Ok(match op {
            BinOp::Lt => vec![atom(l, r, true)?],
            BinOp::Le => vec![atom(l, r, false)?],
            BinOp::Gt => vec![atom(r, l, true)?],
            BinOp::Ge => vec![atom(r, l, false)?],
            _ => vec![atom(l, r, false)?, atom(r, l, false)?],
        })
    }

    fn linear<'e>(
        &self,
        e: &'e Expr,
        sign: i32,
        clocks: &mut Vec<(ClockId, i32)>,
        ints: &mut Vec<(i32, &'e Expr)>,
    ) -> Result<(), ModelError> {
        if let Some(c) = self.clock_of(e)? {
            clocks.push((c, sign));
            return Ok(());
        }
        match e {
            Expr::Binary(BinOp::Add, a, b) => {
                self.linear(a, sign, clocks, ints)?;
                self.linear(b, sign, clocks, ints)
            }
            Expr::Binary(BinOp::Sub, a, b) => {
                self.linear(a, sign, clocks, ints)?;
                self.linear(b, -sign, clocks, ints)
            }
            Expr::Unary(UnOp::Neg, a) => self.linear(a, -sign, clocks, ints),
            Expr::Unary(UnOp::Plus, a) => self.linear(a, sign, clocks, ints),
            _ if self.mentions_clock(e)? => Err(invalid(
                &self.context,
                format!("clocks may only be added and subtracted, in `{e}`"),
            )),
            _ => {
                ints.push((sign, e));
                Ok(())
            }
        }
    }

    fn update(&self, u: &Expr) -> Result<Update, ModelError> {
        let lhs_is_clock = match u {
            Expr::Assign(_, l, _) | Expr::IncDec(_, l) => self.clock_of(l)?.is_some(),
            _ => false,
        };
        if !lhs_is_clock && has_inner_effects(u) {
            // Calls, and assignments nested in an update (`a[i++] = 0`), run as one
            // evaluation with side effects, in order.
            let was = self.effects.replace(true);
            let r = self.int_expr(u);
            self.effects.set(was);
            return Ok(Update::Effect(r?));
        }
        let (op, lhs, rhs): (AssignOp, &Expr, Expr) = match u {
            Expr::Assign(op, l, r) => (*op, l, (**r).clone()),
            Expr::IncDec(k, l) => {
                let op = if matches!(k, IncDec::PreInc | IncDec::PostInc) {
                    AssignOp::Add
                } else {
                    AssignOp::Sub
                };
                (op, l, Expr::Int(1))
            }
            _ => {
                return Err(invalid(
                    &self.context,
                    format!("`{u}` is not an assignment"),
                ))
            }
        };
        if let Some(c) = self.clock_of(lhs)? {
            if op != AssignOp::Set || self.mentions_clock(&rhs)? {
                return Err(invalid(
                    &self.context,
                    format!("`{u}`: clocks can only be assigned integer expressions"),
                ));
            }
            return Ok(Update::Clock {
                clock: c,
                value: self.int_expr(&rhs)?,
            });
        }
        if self.mentions_clock(&rhs)? {
            return Err(invalid(
                &self.context,
                format!("`{u}`: clocks cannot be assigned to integers"),
            ));
        }
        let target = self.int_expr(lhs)?;
        if !matches!(target, CExpr::Var(_) | CExpr::Elem { .. }) {
            return Err(invalid(
                &self.context,
                format!("`{lhs}` cannot be assigned"),
            ));
        }
        let value = match assign_binop(op) {
            None => self.int_expr(&rhs)?,
            Some(bop) => CExpr::Binary(
                bop,
                Box::new(target.clone()),
                Box::new(self.int_expr(&rhs)?),
            )
            .fold(),
        };
        Ok(Update::Int { target, value })
    }

    /// Compiles an integer / boolean expression (no clocks, no side effects).
    pub(crate) fn int_expr(&self, e: &Expr) -> Result<CExpr, ModelError> {
        Ok(self.int_expr_raw(e)?.fold())
    }

    fn int_expr_raw(&self, e: &Expr) -> Result<CExpr, ModelError> {
        // The recursive arms live in a small function: debug builds give every arm of a large
        // `match` its own stack slots, and deep expressions recurse once per level.
        match e {
            Expr::Unary(op, a) => Ok(CExpr::Unary(*op, Box::new(self.int_expr_raw(a)?))),
            Expr::Binary(op, a, b) => {
                let l = self.int_expr_raw(a)?;
                let r = self.int_expr_raw(b)?;
                Ok(CExpr::Binary(*op, Box::new(l), Box::new(r)))
            }
            Expr::Cond(c, a, b) => {
                let c = self.int_expr_raw(c)?;
                let a = self.int_expr_raw(a)?;
                let b = self.int_expr_raw(b)?;
                Ok(CExpr::Cond(Box::new(c), Box::new(a), Box::new(b)))
            }
            _ => self.int_expr_leaf(e),
        }
    }

    #[inline(never)]
    fn int_expr_leaf(&self, e: &Expr) -> Result<CExpr, ModelError> {
        Ok(match e {
            Expr::Int(v) => CExpr::Const(*v),
            Expr::Bool(b) => CExpr::Const(i64::from(*b)),
            Expr::Ident(n) => match self.lookup(n) {
                Some(Entity::Const(v)) => CExpr::Const(*v),
                Some(Entity::Var { slot }) => CExpr::Var(*slot),
                Some(Entity::Local { slot }) => CExpr::Local(*slot),
                Some(Entity::RefParam(k)) => CExpr::Ref(*k),
                Some(Entity::Location(p, l)) => CExpr::AtLoc(*p, *l),
                Some(Entity::Clock(_)) | Some(Entity::ClockArray { .. }) => {
                    return Err(invalid(
                        &self.context,
                        format!("clock `{n}` used in an integer expression"),
                    ))
                }
                Some(_) => {
                    return Err(invalid(
                        &self.context,
                        format!("`{n}` is not an integer value"),
                    ))
                }
                None => return Err(self.undeclared(n)),
            },
            Expr::Index(..) | Expr::Dot(..) if self.flat_field(e).is_some() => {
                let flat = self.flat_field(e).expect("checked");
                self.int_expr_raw(&flat)?
            }
            Expr::Index(..) => {
                let (name, idx) = split_index(e);
                let Some(name) = name else {
                    return Err(invalid(&self.context, format!("`{e}` cannot be indexed")));
                };
                let idx: Box<[CExpr]> = idx
                    .iter()
                    .map(|i| self.int_expr(i))
                    .collect::<Result<_, _>>()?;
                match self.lookup(name) {
                    Some(Entity::VarArray { base, dims }) if dims.len() == idx.len() => {
                        CExpr::Elem {
                            base: *base,
                            dims: dims.clone(),
                            idx,
                            name: name.into(),
                        }
                    }
                    Some(Entity::ConstArray { dims, values }) if dims.len() == idx.len() => {
                        CExpr::Table {
                            values: values.clone(),
                            dims: dims.clone(),
                            idx,
                            name: name.into(),
                        }
                    }
                    Some(Entity::LocalArray { base, dims }) if dims.len() == idx.len() => {
                        CExpr::LocalElem {
                            base: *base,
                            dims: dims.clone(),
                            idx,
                            name: name.into(),
                        }
                    }
                    Some(Entity::RefArrayParam { k, dims }) if dims.len() == idx.len() => {
                        CExpr::RefElem {
                            k: *k,
                            dims: dims.clone(),
                            idx,
                            name: name.into(),
                        }
                    }
                    Some(
                        Entity::VarArray { .. }
                        | Entity::ConstArray { .. }
                        | Entity::LocalArray { .. }
                        | Entity::RefArrayParam { .. },
                    ) => {
                        return Err(invalid(
                            &self.context,
                            format!("`{e}`: wrong number of indices"),
                        ))
                    }
                    None => return Err(self.undeclared(name)),
                    _ => {
                        return Err(invalid(
                            &self.context,
                            format!("`{e}` is not an integer array element"),
                        ))
                    }
                }
            }
            Expr::Unary(..) | Expr::Binary(..) | Expr::Cond(..) => self.int_expr_raw(e)?,
            Expr::Quant(q, name, ty, body) => {
                let RType::Int { lo, hi, .. } = self.resolve_type(ty)? else {
                    return Err(invalid(&self.context, "quantifier needs an integer range"));
                };
                if hi - lo >= MAX_SELECT_EXPANSION as i64 {
                    return Err(invalid(&self.context, "quantifier range too large"));
                }
                let (op, unit) = match q {
                    Quantifier::Forall => (BinOp::And, 1),
                    Quantifier::Exists => (BinOp::Or, 0),
                    Quantifier::Sum => (BinOp::Add, 0),
                };
                let mut parts = Vec::new();
                for v in lo..=hi {
                    self.spend()?;
                    parts.push(self.int_expr_raw(&substitute(body, name, v))?);
                }
                balanced(parts, CExpr::Const(unit), &|l, r| {
                    CExpr::Binary(op, Box::new(l), Box::new(r))
                })
            }
            Expr::Assign(op, l, r) if self.effects.get() => {
                let target = self.place_expr(l)?;
                let value = self.int_expr_raw(r)?;
                CExpr::Assign {
                    op: assign_binop(*op),
                    target: Box::new(target),
                    value: Box::new(value),
                }
            }
            Expr::IncDec(k, l) if self.effects.get() => CExpr::IncDec {
                pre: matches!(k, IncDec::PreInc | IncDec::PreDec),
                delta: if matches!(k, IncDec::PreInc | IncDec::PostInc) {
                    1
                } else {
                    -1
                },
                target: Box::new(self.place_expr(l)?),
            },
            Expr::Assign(..) | Expr::IncDec(..) => {
                return Err(invalid(
                    &self.context,
                    format!("side effects are not allowed here: assignment `{e}` (UPPAAL requires guards, invariants and synchronisations to be side-effect free)"),
                ))
            }
            Expr::Call(name, args) => self.call(name, args)?,
            Expr::Deadlock | Expr::Dot(..) => {
                return Err(invalid(
                    &self.context,
                    format!("`{e}` is only allowed in queries"),
                ))
            }
        })
    }

    /// Computes the clock bounds once everything is compiled.
    fn finish(&mut self) {
        let mut b = ClockBounds::new(self.net.clocks.len());
        for p in &self.net.processes {
            for l in &p.locations {
                for a in &l.invariant.clocks {
                    b.add_atom(a, &self.net.ranges);
                }
            }
            for e in &p.edges {
                for a in &e.guard.clocks {
                    b.add_atom(a, &self.net.ranges);
                }
                for u in &e.updates {
                    if let Update::Clock { clock, value } = u {
                        b.add_assignment(*clock, value, &self.net.ranges);
                    }
                }
            }
        }
        self.net.bounds = b;
    }
}

/// A process to create: its name, template and arguments.
type Instance<'s> = (String, &'s Template, Vec<Arg<'s>>);

/// An argument of an instance: written expression, or a value from partial instantiation.
enum Arg<'s> {
    Expr(&'s Expr),
    Value(i64),
}

/// `a[i][j]` → (`a`, [i, j]); `a` → (`a`, []).
fn split_index(e: &Expr) -> (Option<&str>, Vec<&Expr>) {
    let mut idx = Vec::new();
    let mut cur = e;
    while let Expr::Index(a, i) = cur {
        idx.push(&**i);
        cur = a;
    }
    idx.reverse();
    match cur {
        Expr::Ident(n) => (Some(n), idx),
        _ => (None, idx),
    }
}

/// Whether `u` is more than one plain assignment: a call anywhere, an assignment below the
/// top, or no assignment at the top.
fn has_inner_effects(u: &Expr) -> bool {
    fn inner(e: &Expr) -> bool {
        let mut todo = vec![e];
        while let Some(e) = todo.pop() {
            match e {
                Expr::Call(..) | Expr::Assign(..) | Expr::IncDec(..) => return true,
                Expr::Index(a, b) | Expr::Binary(_, a, b) => todo.extend([&**a, &**b]),
                Expr::Unary(_, a) | Expr::Dot(a, _) | Expr::Quant(_, _, _, a) => todo.push(a),
                Expr::Cond(a, b, c) => todo.extend([&**a, &**b, &**c]),
                Expr::Int(_) | Expr::Bool(_) | Expr::Ident(_) | Expr::Deadlock => {}
            }
        }
        false
    }
    match u {
        Expr::Assign(_, l, r) => inner(l) || inner(r),
        Expr::IncDec(_, l) => inner(l),
        _ => true,
    }
}

/// The binary operator of a compound assignment (`None` for `=`).
fn assign_binop(op: AssignOp) -> Option<BinOp> {
    Some(match op {
        AssignOp::Set => return None,
        AssignOp::Add => BinOp::Add,
        AssignOp::Sub => BinOp::Sub,
        AssignOp::Mul => BinOp::Mul,
        AssignOp::Div => BinOp::Div,
        AssignOp::Mod => BinOp::Mod,
        AssignOp::BitAnd => BinOp::BitAnd,
        AssignOp::BitOr => BinOp::BitOr,
        AssignOp::BitXor => BinOp::BitXor,
        AssignOp::Shl => BinOp::Shl,
        AssignOp::Shr => BinOp::Shr,
    })
}

impl Compiler {
    /// A compiler resolving names as queries see them: globals, and `P.x` / `P.loc` for every
    /// process `P` (process names may contain parentheses: `P(1).cs`).
    pub(crate) fn for_queries(net: &Network) -> Compiler {
        let mut qualified = Vec::new();
        for (p, local) in net.processes.iter().zip(&net.locals) {
            for (n, e) in local {
                qualified.push((format!("{}.{n}", p.name), e.clone()));
            }
        }
        Compiler {
            budget: std::cell::Cell::new(MAX_QUANTIFIER_INSTANCES),
            effects: Cell::new(false),
            wrote_outside: Cell::new(false),
            frame: None,
            net: Network::empty(),
            scopes: vec![net.globals.clone(), qualified],
            context: "query".to_string(),
        }
    }

    /// The range of an integer type (quantifier bounds).
    pub(crate) fn int_range(&self, ty: &Type) -> Result<(i64, i64), ModelError> {
        match self.resolve_type(ty)? {
            RType::Int { lo, hi, .. } if hi - lo < MAX_SELECT_EXPANSION as i64 => Ok((lo, hi)),
            _ => Err(invalid(
                &self.context,
                format!("`{ty}` is not a small integer range"),
            )),
        }
    }

    /// Counts one quantifier instance against the budget.
    pub(crate) fn spend(&self) -> Result<(), ModelError> {
        let left = self.budget.get();
        if left == 0 {
            return Err(invalid(
                &self.context,
                "quantifiers expand to too many instances",
            ));
        }
        self.budget.set(left - 1);
        Ok(())
    }

    /// Evaluates a compile-time constant (query process arguments).
    pub(crate) fn constant(&self, e: &Expr) -> Result<i64, ModelError> {
        self.const_eval(e)
    }
}

/// `body` with free occurrences of `name` replaced by `v` (quantifier expansion).
pub(crate) fn substitute(body: &Expr, name: &str, v: i64) -> Expr {
    let s = |e: &Expr| Box::new(substitute(e, name, v));
    match body {
        Expr::Ident(n) if n == name => Expr::Int(v),
        Expr::Int(_) | Expr::Bool(_) | Expr::Ident(_) | Expr::Deadlock => body.clone(),
        Expr::Index(a, i) => Expr::Index(s(a), s(i)),
        Expr::Dot(a, f) => Expr::Dot(s(a), f.clone()),
        Expr::Call(f, args) => Expr::Call(
            f.clone(),
            args.iter().map(|a| substitute(a, name, v)).collect(),
        ),
        Expr::Unary(op, a) => Expr::Unary(*op, s(a)),
        Expr::Binary(op, a, b) => Expr::Binary(*op, s(a), s(b)),
        Expr::Cond(a, b, c) => Expr::Cond(s(a), s(b), s(c)),
        Expr::Assign(op, a, b) => Expr::Assign(*op, s(a), s(b)),
        Expr::IncDec(k, a) => Expr::IncDec(*k, s(a)),
        Expr::Quant(q, n, ty, b) if n == name => Expr::Quant(*q, n.clone(), ty.clone(), b.clone()),
        Expr::Quant(q, n, ty, b) => Expr::Quant(*q, n.clone(), ty.clone(), s(b)),
    }
}

/// Combines `parts` with `join` as a balanced tree (depth log n, so evaluation of a large
/// quantifier expansion does not recurse deeply); `unit` for no parts.
pub(crate) fn balanced<T>(mut parts: Vec<T>, unit: T, join: &dyn Fn(T, T) -> T) -> T {
    if parts.is_empty() {
        return unit;
    }
    while parts.len() > 1 {
        let mut next = Vec::with_capacity(parts.len().div_ceil(2));
        let mut it = parts.into_iter();
        while let Some(a) = it.next() {
            next.push(match it.next() {
                Some(b) => join(a, b),
                None => a,
            });
        }
        parts = next;
    }
    parts.pop().expect("one part left")
}
