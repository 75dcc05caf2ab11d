//! Recursive-descent parser for UPPAAL 4 textual syntax, accepting the UPPAAL 3 forms
//! (`:=`, `and`/`or`/`not`, `state`/`trans`/`assign`) and the TIGA edge arrow `-u->`.

use super::lexer::{lex, Tok, Token};
use super::ParseError;
use crate::expr::{binop_prec, AssignOp, BinOp, Expr, IncDec, Quantifier, UnOp};
use crate::model::{
    BaseType, Decl, EdgeDecl, Field, Function, Init, Instantiation, LocationDecl, LocationKind,
    Param, SelectDecl, Stmt, SyncDecl, SyncDir, System, Template, Type,
};
use std::collections::HashSet;

/// Limit on the depth of expression trees (nesting, and the length of left-associative chains,
/// which nest in the tree), so hostile input cannot overflow the stack of the parser or of the
/// recursive walks over the tree.
const MAX_DEPTH: u32 = 300;
/// Extra depth charged for a parenthesised, indexed, quantified or argument sub-expression,
/// which costs about ten parser frames per level.
const NESTING_COST: u32 = 6;

/// What earlier parts of a model declared that later parts must know while parsing (the
/// labels of an `.xml` file are parsed one by one).
#[derive(Debug, Default)]
pub(crate) struct Known {
    /// Names declared by `typedef` (they start declarations).
    pub(crate) types: HashSet<String>,
    /// Functions that assign variables other than their own locals (directly or by calling
    /// such a function): guards, invariants and synchronisations may not call them.
    pub(crate) impure: HashSet<String>,
}

/// Parser state over one token stream.
pub(crate) struct Parser<'t> {
    toks: Vec<Token>,
    pos: usize,
    file: String,
    pub(crate) typedefs: &'t mut Known,
    depth: u32,
    /// Inside a guard, an invariant or a synchronisation: side effects are refused.
    pure: bool,
}

type PResult<T> = Result<T, ParseError>;

impl<'t> Parser<'t> {
    pub(crate) fn new(
        src: &str,
        file: &str,
        line: u32,
        col: u32,
        typedefs: &'t mut Known,
    ) -> PResult<Parser<'t>> {
        Ok(Parser {
            toks: lex(src, file, line, col)?,
            pos: 0,
            file: file.to_string(),
            typedefs,
            depth: 0,
            pure: false,
        })
    }

    pub(crate) fn peek(&self) -> &Tok {
        &self.toks[self.pos].tok
    }

    /// The token `k` places ahead, if any.
    pub(crate) fn peek_at(&self, k: usize) -> Option<&Tok> {
        self.toks.get(self.pos + k).map(|t| &t.tok)
    }

    pub(crate) fn bump(&mut self) -> Tok {
        let t = self.toks[self.pos].tok.clone();
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
        t
    }

    pub(crate) fn error(&self, expected: &str) -> ParseError {
        let t = &self.toks[self.pos];
        ParseError::new(&self.file, t.line, t.col, expected, &t.tok.to_string())
    }

    /// The refusal of an unsupported feature at the current token.
    pub(crate) fn unsupported(&self, message: &str) -> ParseError {
        let t = &self.toks[self.pos];
        ParseError::unsupported(&self.file, t.line, t.col, message)
    }

    pub(crate) fn is_punct(&self, p: &str) -> bool {
        matches!(self.peek(), Tok::Punct(q) if *q == p)
    }

    pub(crate) fn is_word(&self, w: &str) -> bool {
        matches!(self.peek(), Tok::Ident(s) if s == w)
    }

    pub(crate) fn eat_punct(&mut self, p: &str) -> bool {
        if self.is_punct(p) {
            self.bump();
            true
        } else {
            false
        }
    }

    pub(crate) fn eat_word(&mut self, w: &str) -> bool {
        if self.is_word(w) {
            self.bump();
            true
        } else {
            false
        }
    }

    pub(crate) fn expect_punct(&mut self, p: &str) -> PResult<()> {
        if self.eat_punct(p) {
            Ok(())
        } else {
            Err(self.error(&format!("`{p}`")))
        }
    }

    pub(crate) fn expect_word(&mut self, w: &str) -> PResult<()> {
        if self.eat_word(w) {
            Ok(())
        } else {
            Err(self.error(&format!("`{w}`")))
        }
    }

    pub(crate) fn at_eof(&self) -> bool {
        matches!(self.peek(), Tok::Eof)
    }

    pub(crate) fn expect_eof(&self) -> PResult<()> {
        if self.at_eof() {
            Ok(())
        } else {
            Err(self.error("end of input"))
        }
    }

    pub(crate) fn ident(&mut self, what: &str) -> PResult<String> {
        match self.peek().clone() {
            Tok::Ident(s) if !is_reserved(&s) => {
                self.bump();
                Ok(s)
            }
            _ => Err(self.error(what)),
        }
    }

    fn side_effect(&self) -> ParseError {
        self.unsupported(
            "side effects are not allowed here (UPPAAL requires guards, invariants and \
             synchronisations to be side-effect free)",
        )
    }

    /// Runs `f` with side effects refused (guards, invariants, synchronisations).
    pub(crate) fn pure<T>(&mut self, f: impl FnOnce(&mut Self) -> PResult<T>) -> PResult<T> {
        let was = self.pure;
        self.pure = true;
        let r = f(self);
        self.pure = was;
        r
    }

    /// A full sub-expression nested in brackets of some kind.
    fn nested_expr(&mut self) -> PResult<Expr> {
        self.depth += NESTING_COST;
        if self.depth > MAX_DEPTH {
            return Err(self.error("less deeply nested input"));
        }
        let e = self.expr()?;
        self.depth -= NESTING_COST;
        Ok(e)
    }

    fn enter(&mut self) -> PResult<()> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.error("less deeply nested input"));
        }
        Ok(())
    }

    // ---------------------------------------------------------------- expressions

    /// A full expression, including the keyword operators `imply`, `or`, `and`, `not`, which
    /// bind weaker than assignment (as in UPPAAL).
    pub(crate) fn expr(&mut self) -> PResult<Expr> {
        self.enter()?;
        let mark = self.depth;
        let mut l = self.kw_or()?;
        while self.eat_word("imply") {
            self.enter()?;
            let r = self.kw_or()?;
            l = Expr::bin(BinOp::Imply, l, r);
        }
        self.depth = mark - 1;
        Ok(l)
    }

    fn kw_or(&mut self) -> PResult<Expr> {
        let mark = self.depth;
        let mut l = self.kw_and()?;
        while self.eat_word("or") {
            self.enter()?;
            let r = self.kw_and()?;
            l = Expr::bin(BinOp::Or, l, r);
        }
        self.depth = mark;
        Ok(l)
    }

    fn kw_and(&mut self) -> PResult<Expr> {
        let mark = self.depth;
        let mut l = self.kw_not()?;
        while self.eat_word("and") {
            self.enter()?;
            let r = self.kw_not()?;
            l = Expr::bin(BinOp::And, l, r);
        }
        self.depth = mark;
        Ok(l)
    }

    fn kw_not(&mut self) -> PResult<Expr> {
        if self.eat_word("not") {
            self.enter()?;
            let e = self.kw_not()?;
            self.depth -= 1;
            return Ok(Expr::Unary(UnOp::Not, Box::new(e)));
        }
        self.assign()
    }

    /// An assignment-level expression (no keyword operators at the top): updates, arguments.
    pub(crate) fn assign(&mut self) -> PResult<Expr> {
        self.enter()?;
        let l = self.cond()?;
        let op = match self.peek() {
            Tok::Punct("=") | Tok::Punct(":=") => Some(AssignOp::Set),
            Tok::Punct("+=") => Some(AssignOp::Add),
            Tok::Punct("-=") => Some(AssignOp::Sub),
            Tok::Punct("*=") => Some(AssignOp::Mul),
            Tok::Punct("/=") => Some(AssignOp::Div),
            Tok::Punct("%=") => Some(AssignOp::Mod),
            Tok::Punct("&=") => Some(AssignOp::BitAnd),
            Tok::Punct("|=") => Some(AssignOp::BitOr),
            Tok::Punct("^=") => Some(AssignOp::BitXor),
            Tok::Punct("<<=") => Some(AssignOp::Shl),
            Tok::Punct(">>=") => Some(AssignOp::Shr),
            _ => None,
        };
        let r = match op {
            Some(_) if self.pure => return Err(self.side_effect()),
            Some(op) => {
                self.bump();
                let r = self.assign()?;
                Expr::Assign(op, Box::new(l), Box::new(r))
            }
            None => l,
        };
        self.depth -= 1;
        Ok(r)
    }

    fn cond(&mut self) -> PResult<Expr> {
        let c = self.binary(binop_prec(BinOp::Or))?;
        if self.eat_punct("?") {
            self.enter()?;
            let a = self.cond()?;
            self.expect_punct(":")?;
            let b = self.cond()?;
            self.depth -= 1;
            return Ok(Expr::Cond(Box::new(c), Box::new(a), Box::new(b)));
        }
        Ok(c)
    }

    fn peek_binop(&self) -> Option<BinOp> {
        Some(match self.peek() {
            Tok::Punct(p) => match *p {
                "*" => BinOp::Mul,
                "/" => BinOp::Div,
                "%" => BinOp::Mod,
                "+" => BinOp::Add,
                "-" => BinOp::Sub,
                "<<" => BinOp::Shl,
                ">>" => BinOp::Shr,
                "<" => BinOp::Lt,
                "<=" => BinOp::Le,
                ">=" => BinOp::Ge,
                ">" => BinOp::Gt,
                "==" => BinOp::Eq,
                "!=" => BinOp::Ne,
                "&" => BinOp::BitAnd,
                "^" => BinOp::BitXor,
                "|" => BinOp::BitOr,
                "&&" => BinOp::And,
                "||" => BinOp::Or,
                "**" => BinOp::Pow,
                _ => return None,
            },
            _ => return None,
        })
    }

    fn binary(&mut self, min: u8) -> PResult<Expr> {
        let mark = self.depth;
        let mut l = self.unary()?;
        while let Some(op) = self.peek_binop() {
            let p = binop_prec(op);
            if p < min {
                break;
            }
            self.bump();
            self.enter()?;
            let r = self.binary(p + 1)?;
            l = Expr::bin(op, l, r);
        }
        self.depth = mark;
        Ok(l)
    }

    fn unary(&mut self) -> PResult<Expr> {
        self.enter()?;
        let e = match self.peek() {
            Tok::Punct("-") => {
                self.bump();
                Expr::Unary(UnOp::Neg, Box::new(self.unary()?))
            }
            Tok::Punct("+") => {
                self.bump();
                Expr::Unary(UnOp::Plus, Box::new(self.unary()?))
            }
            Tok::Punct("!") => {
                self.bump();
                Expr::Unary(UnOp::Not, Box::new(self.unary()?))
            }
            Tok::Ident(w) if w == "not" => {
                self.bump();
                Expr::Unary(UnOp::Not, Box::new(self.unary()?))
            }
            Tok::Punct("++" | "--") if self.pure => return Err(self.side_effect()),
            Tok::Punct("++") => {
                self.bump();
                Expr::IncDec(IncDec::PreInc, Box::new(self.unary()?))
            }
            Tok::Punct("--") => {
                self.bump();
                Expr::IncDec(IncDec::PreDec, Box::new(self.unary()?))
            }
            _ => self.postfix()?,
        };
        self.depth -= 1;
        Ok(e)
    }

    fn postfix(&mut self) -> PResult<Expr> {
        let mark = self.depth;
        let mut e = self.primary()?;
        loop {
            self.enter()?;
            if self.eat_punct("[") {
                let i = self.nested_expr()?;
                self.expect_punct("]")?;
                e = Expr::Index(Box::new(e), Box::new(i));
            } else if self.is_punct(".") {
                self.bump();
                let n = self.ident("a name after `.`")?;
                e = Expr::Dot(Box::new(e), n);
            } else if self.pure && (self.is_punct("++") || self.is_punct("--")) {
                return Err(self.side_effect());
            } else if self.is_punct("++") {
                self.bump();
                e = Expr::IncDec(IncDec::PostInc, Box::new(e));
            } else if self.is_punct("--") {
                self.bump();
                e = Expr::IncDec(IncDec::PostDec, Box::new(e));
            } else if self.is_punct("'") {
                return Err(self.unsupported("clock rates are not supported (hybrid automata)"));
            } else {
                self.depth = mark;
                return Ok(e);
            }
        }
    }

    fn primary(&mut self) -> PResult<Expr> {
        match self.peek().clone() {
            Tok::Int(v) => {
                self.bump();
                Ok(Expr::Int(v))
            }
            Tok::Float(_) => {
                Err(self.unsupported("doubles (floating-point values) are not supported"))
            }
            Tok::Str(_) => Err(self.unsupported("strings are not supported")),
            Tok::Punct("(") => {
                self.bump();
                let e = self.nested_expr()?;
                self.expect_punct(")")?;
                Ok(e)
            }
            Tok::Ident(w) => match w.as_str() {
                "true" => {
                    self.bump();
                    Ok(Expr::Bool(true))
                }
                "false" => {
                    self.bump();
                    Ok(Expr::Bool(false))
                }
                "deadlock" => {
                    self.bump();
                    Ok(Expr::Deadlock)
                }
                // `exit` and `numOf` are ordinary names unless called (UPPAAL's dynamic
                // templates); models name channels `exit`.
                "spawn" => Err(self.unsupported("dynamic templates (spawn) are not supported")),
                "exit" | "numOf"
                    if matches!(
                        self.toks.get(self.pos + 1),
                        Some(Token {
                            tok: Tok::Punct("("),
                            ..
                        })
                    ) =>
                {
                    Err(self.unsupported("dynamic templates (exit, numOf) are not supported"))
                }
                "forall" | "exists" | "sum" => {
                    self.bump();
                    let q = match w.as_str() {
                        "forall" => Quantifier::Forall,
                        "exists" => Quantifier::Exists,
                        _ => Quantifier::Sum,
                    };
                    self.expect_punct("(")?;
                    let name = self.ident("a bound variable")?;
                    self.expect_punct(":")?;
                    // Queries are parsed without the model's typedefs: any name is a type here.
                    let ty = match self.ty()? {
                        Some(t) => t,
                        None => Type::plain(BaseType::Named(self.ident("a type")?)),
                    };
                    self.expect_punct(")")?;
                    let body = self.nested_expr()?;
                    Ok(Expr::Quant(q, name, Box::new(ty), Box::new(body)))
                }
                _ if is_reserved(&w) => Err(self.error("an expression")),
                _ => {
                    if self.pure && self.typedefs.impure.contains(&w) {
                        return Err(ParseError::unsupported(
                            &self.file,
                            self.toks[self.pos].line,
                            self.toks[self.pos].col,
                            &format!(
                                "side effects are not allowed here (UPPAAL requires guards, \
                                 invariants and synchronisations to be side-effect free): \
                                 function `{w}` assigns variables that are not its own"
                            ),
                        ));
                    }
                    self.bump();
                    if self.is_punct("(") {
                        self.bump();
                        let mut args = Vec::new();
                        if !self.eat_punct(")") {
                            loop {
                                args.push(self.nested_expr()?);
                                if self.eat_punct(")") {
                                    break;
                                }
                                self.expect_punct(",")?;
                            }
                        }
                        return Ok(Expr::Call(w, args));
                    }
                    Ok(Expr::Ident(w))
                }
            },
            _ => Err(self.error("an expression")),
        }
    }

    // ---------------------------------------------------------------- types and declarations

    fn starts_type(&self) -> bool {
        match self.peek() {
            Tok::Ident(w) => {
                matches!(
                    w.as_str(),
                    "const"
                        | "urgent"
                        | "broadcast"
                        | "int"
                        | "bool"
                        | "clock"
                        | "chan"
                        | "meta"
                        | "scalar"
                        | "struct"
                        | "double"
                        | "hybrid"
                        | "string"
                ) || self.typedefs.types.contains(w)
            }
            _ => false,
        }
    }

    /// A type, or `None` if the next token does not start one.
    pub(crate) fn ty(&mut self) -> PResult<Option<Type>> {
        if !self.starts_type() {
            return Ok(None);
        }
        let mut t = Type::plain(BaseType::Int(None));
        loop {
            if self.eat_word("const") {
                t.is_const = true;
            } else if self.eat_word("urgent") {
                t.urgent = true;
            } else if self.eat_word("broadcast") {
                t.broadcast = true;
            } else if self.eat_word("meta") {
                t.meta = true;
            } else if self.is_word("hybrid") {
                return Err(self.unsupported("hybrid clocks are not supported (hybrid automata)"));
            } else {
                break;
            }
        }
        if self.is_word("double") {
            return Err(self.unsupported("doubles (floating-point values) are not supported"));
        }
        if self.is_word("string") {
            return Err(self.unsupported("strings are not supported"));
        }
        if self.eat_word("struct") {
            t.base = BaseType::Struct(self.struct_fields()?);
            return Ok(Some(t));
        }
        if self.eat_word("scalar") {
            self.expect_punct("[")?;
            let n = self.expr()?;
            self.expect_punct("]")?;
            t.base = BaseType::Scalar(n);
            return Ok(Some(t));
        }
        t.base = match self.bump() {
            Tok::Ident(w) if w == "int" => {
                if self.eat_punct("[") {
                    let lo = self.expr()?;
                    self.expect_punct(",")?;
                    let hi = self.expr()?;
                    self.expect_punct("]")?;
                    BaseType::Int(Some((lo, hi)))
                } else {
                    BaseType::Int(None)
                }
            }
            Tok::Ident(w) if w == "bool" => BaseType::Bool,
            Tok::Ident(w) if w == "clock" => BaseType::Clock,
            Tok::Ident(w) if w == "chan" => BaseType::Chan,
            Tok::Ident(w) if self.typedefs.types.contains(&w) => BaseType::Named(w),
            _ => {
                self.pos -= 1;
                return Err(self.error("a type (int, bool, clock, chan or a typedef name)"));
            }
        };
        let chan_prefix =
            (t.urgent || t.broadcast) && !matches!(t.base, BaseType::Chan | BaseType::Named(_));
        if chan_prefix {
            return Err(self.error("`chan` after `urgent` / `broadcast`"));
        }
        Ok(Some(t))
    }

    /// `{ int a; bool b[2], c; }` after `struct`.
    fn struct_fields(&mut self) -> PResult<Vec<Field>> {
        self.expect_punct("{")?;
        let mut out = Vec::new();
        while !self.eat_punct("}") {
            self.enter()?;
            let ty = self
                .ty()?
                .ok_or_else(|| self.error("a field type or `}`"))?;
            loop {
                let name = self.ident("a field name")?;
                let dims = self.dims()?;
                out.push(Field {
                    ty: ty.clone(),
                    name,
                    dims,
                });
                if self.eat_punct(";") {
                    break;
                }
                self.expect_punct(",")?;
            }
            self.depth -= 1;
        }
        if out.is_empty() {
            return Err(self.error("a struct field"));
        }
        Ok(out)
    }

    fn dims(&mut self) -> PResult<Vec<Expr>> {
        let mut dims = Vec::new();
        while self.eat_punct("[") {
            dims.push(self.expr()?);
            self.expect_punct("]")?;
        }
        Ok(dims)
    }

    fn init(&mut self) -> PResult<Init> {
        self.enter()?;
        let r = if self.eat_punct("{") {
            let mut items = Vec::new();
            loop {
                items.push(self.init()?);
                if self.eat_punct("}") {
                    break;
                }
                self.expect_punct(",")?;
            }
            Init::List(items)
        } else {
            Init::Expr(self.assign()?)
        };
        self.depth -= 1;
        Ok(r)
    }

    /// Whether the next tokens start a declaration.
    pub(crate) fn starts_decl(&self) -> bool {
        self.is_word("typedef")
            || self.is_word("void")
            || self.is_word("import")
            || self.is_word("dynamic")
            || self.starts_type()
    }

    /// One declaration statement (possibly several variables, or a function) into `out`.
    pub(crate) fn decl(&mut self, out: &mut Vec<Decl>) -> PResult<()> {
        self.decl_in(out, true)
    }

    /// Refusals of the declarations of features keen does not support.
    fn refuse_unsupported_decl(&self) -> PResult<()> {
        let message = match self.peek() {
            Tok::Ident(w) => match w.as_str() {
                "import" => "external functions (import) are not supported",
                "dynamic" => "dynamic templates are not supported",
                "chan" if matches!(self.toks.get(self.pos + 1), Some(Token { tok: Tok::Ident(p), .. }) if p == "priority") => {
                    "channel priorities are not supported"
                }
                "progress" => "progress measures are not supported",
                "gantt" => "Gantt charts are not supported",
                _ => return Ok(()),
            },
            _ => return Ok(()),
        };
        Err(self.unsupported(message))
    }

    /// One declaration into `out`; `functions` says whether functions may be declared here
    /// (not inside a function body).
    fn decl_in(&mut self, out: &mut Vec<Decl>, functions: bool) -> PResult<()> {
        self.refuse_unsupported_decl()?;
        if self.eat_word("typedef") {
            let ty = self.ty()?.ok_or_else(|| self.error("a type"))?;
            let name = self.ident("a type name")?;
            if self.is_punct("[") {
                return Err(self.error("`;` (array typedefs are not supported)"));
            }
            self.expect_punct(";")?;
            self.typedefs.types.insert(name.clone());
            out.push(Decl::Typedef { ty, name });
            return Ok(());
        }
        if functions && self.eat_word("void") {
            let name = self.ident("a function name")?;
            out.push(Decl::Function(self.function(None, name)?));
            return Ok(());
        }
        let ty = self.ty()?.ok_or_else(|| self.error("a declaration"))?;
        let mut first = true;
        loop {
            let name = self.ident("a name")?;
            if first && self.is_punct("(") {
                if !functions {
                    return Err(self.error("`;` (functions cannot be declared inside functions)"));
                }
                out.push(Decl::Function(self.function(Some(ty), name)?));
                return Ok(());
            }
            first = false;
            let dims = self.dims()?;
            let init = if self.eat_punct("=") || self.eat_punct(":=") {
                Some(self.init()?)
            } else {
                None
            };
            out.push(Decl::Var {
                ty: ty.clone(),
                name,
                dims,
                init,
            });
            if self.eat_punct(";") {
                return Ok(());
            }
            if !self.eat_punct(",") {
                return Err(self.error("`;` or `,`"));
            }
        }
    }

    /// The parameters and body of a function, after its name.
    fn function(&mut self, ret: Option<Type>, name: String) -> PResult<Function> {
        self.expect_punct("(")?;
        let params = self.params(Some(")"))?;
        self.expect_punct(")")?;
        let body = self.block()?;
        let f = Function {
            ret,
            name,
            params,
            body,
        };
        if writes_non_locals(&f, &self.typedefs.impure) {
            self.typedefs.impure.insert(f.name.clone());
        }
        Ok(f)
    }

    /// `{ statements }`.
    fn block(&mut self) -> PResult<Vec<Stmt>> {
        self.expect_punct("{")?;
        let mut out = Vec::new();
        while !self.eat_punct("}") {
            if self.at_eof() {
                return Err(self.error("`}`"));
            }
            self.stmt(&mut out)?;
        }
        Ok(out)
    }

    /// One statement into `out` (a declaration of several variables gives several).
    fn stmt(&mut self, out: &mut Vec<Stmt>) -> PResult<()> {
        self.depth += NESTING_COST;
        if self.depth > MAX_DEPTH {
            return Err(self.error("less deeply nested input"));
        }
        let r = self.stmt_inner(out);
        self.depth -= NESTING_COST;
        r
    }

    fn one_stmt(&mut self) -> PResult<Stmt> {
        let mut v = Vec::new();
        if self.starts_decl() {
            return Err(self.error("a statement (a declaration must be inside `{ }`)"));
        }
        self.stmt(&mut v)?;
        Ok(v.pop().unwrap_or(Stmt::Empty))
    }

    fn paren_expr(&mut self) -> PResult<Expr> {
        self.expect_punct("(")?;
        let e = self.expr()?;
        self.expect_punct(")")?;
        Ok(e)
    }

    fn expr_list(&mut self, close: &str) -> PResult<Vec<Expr>> {
        let mut v = Vec::new();
        if self.is_punct(close) {
            return Ok(v);
        }
        loop {
            v.push(self.assign()?);
            if !self.eat_punct(",") {
                return Ok(v);
            }
        }
    }

    fn stmt_inner(&mut self, out: &mut Vec<Stmt>) -> PResult<()> {
        if self.eat_punct(";") {
            out.push(Stmt::Empty);
            return Ok(());
        }
        if self.is_punct("{") {
            out.push(Stmt::Block(self.block()?));
            return Ok(());
        }
        if self.starts_decl() {
            let mut ds = Vec::new();
            self.decl_in(&mut ds, false)?;
            out.extend(ds.into_iter().map(Stmt::Local));
            return Ok(());
        }
        let s = if self.eat_word("if") {
            let c = self.paren_expr()?;
            let a = self.one_stmt()?;
            let b = if self.eat_word("else") {
                Some(Box::new(self.one_stmt()?))
            } else {
                None
            };
            Stmt::If(c, Box::new(a), b)
        } else if self.eat_word("while") {
            let c = self.paren_expr()?;
            Stmt::While(c, Box::new(self.one_stmt()?))
        } else if self.eat_word("do") {
            let b = self.one_stmt()?;
            self.expect_word("while")?;
            let c = self.paren_expr()?;
            self.expect_punct(";")?;
            Stmt::DoWhile(Box::new(b), c)
        } else if self.eat_word("for") {
            self.expect_punct("(")?;
            let ranged = matches!(self.peek(), Tok::Ident(_))
                && matches!(
                    self.toks.get(self.pos + 1),
                    Some(Token {
                        tok: Tok::Punct(":"),
                        ..
                    })
                );
            if ranged {
                let n = self.ident("a loop variable")?;
                self.expect_punct(":")?;
                let t = self.ty()?.ok_or_else(|| self.error("a type"))?;
                self.expect_punct(")")?;
                Stmt::ForRange(n, t, Box::new(self.one_stmt()?))
            } else {
                let init = self.expr_list(";")?;
                self.expect_punct(";")?;
                let cond = if self.is_punct(";") {
                    None
                } else {
                    Some(self.expr()?)
                };
                self.expect_punct(";")?;
                let step = self.expr_list(")")?;
                self.expect_punct(")")?;
                Stmt::For {
                    init,
                    cond,
                    step,
                    body: Box::new(self.one_stmt()?),
                }
            }
        } else if self.eat_word("return") {
            let e = if self.is_punct(";") {
                None
            } else {
                Some(self.expr()?)
            };
            self.expect_punct(";")?;
            Stmt::Return(e)
        } else if self.eat_word("break") {
            self.expect_punct(";")?;
            Stmt::Break
        } else if self.eat_word("continue") {
            self.expect_punct(";")?;
            Stmt::Continue
        } else if self.is_word("switch") || self.is_word("case") {
            return Err(self.unsupported("`switch` statements are not supported"));
        } else {
            let e = self.expr()?;
            self.expect_punct(";")?;
            Stmt::Expr(e)
        };
        out.push(s);
        Ok(())
    }

    /// Declarations until end of input.
    pub(crate) fn decls_to_eof(&mut self) -> PResult<Vec<Decl>> {
        let mut out = Vec::new();
        while !self.at_eof() {
            self.decl(&mut out)?;
        }
        Ok(out)
    }

    /// Template parameters, without the parentheses; empty input gives none.
    pub(crate) fn params(&mut self, close: Option<&str>) -> PResult<Vec<Param>> {
        let mut out = Vec::new();
        let at_end = |p: &Self| match close {
            Some(c) => p.is_punct(c),
            None => p.at_eof(),
        };
        if at_end(self) {
            return Ok(out);
        }
        loop {
            let ty = self.ty()?.ok_or_else(|| self.error("a parameter type"))?;
            let by_ref = self.eat_punct("&");
            let name = self.ident("a parameter name")?;
            let dims = self.dims()?;
            out.push(Param {
                ty,
                by_ref,
                name,
                dims,
            });
            if at_end(self) {
                return Ok(out);
            }
            self.expect_punct(",")?;
        }
    }

    // ---------------------------------------------------------------- edge labels

    /// `i : T, j : T`.
    pub(crate) fn selects(&mut self) -> PResult<Vec<SelectDecl>> {
        let mut out = Vec::new();
        loop {
            let name = self.ident("a select variable")?;
            self.expect_punct(":")?;
            let ty = self.ty()?.ok_or_else(|| self.error("a type"))?;
            out.push(SelectDecl { name, ty });
            if !self.eat_punct(",") {
                return Ok(out);
            }
        }
    }

    /// `c!` / `c[i]?`.
    pub(crate) fn sync(&mut self) -> PResult<SyncDecl> {
        let channel = self.postfix()?;
        let dir = if self.eat_punct("!") {
            SyncDir::Send
        } else if self.eat_punct("?") {
            SyncDir::Receive
        } else {
            return Err(self.error("`!` or `?`"));
        };
        Ok(SyncDecl { channel, dir })
    }

    /// Comma-separated updates.
    pub(crate) fn updates(&mut self) -> PResult<Vec<Expr>> {
        let mut out = vec![self.assign()?];
        while self.eat_punct(",") {
            out.push(self.assign()?);
        }
        Ok(out)
    }

    // ---------------------------------------------------------------- xta structure

    fn process(&mut self) -> PResult<Template> {
        let name = self.ident("a template name")?;
        self.expect_punct("(")?;
        let params = self.params(Some(")"))?;
        self.expect_punct(")")?;
        self.expect_punct("{")?;
        let mut declarations = Vec::new();
        while !self.is_word("state") {
            if !self.starts_decl() {
                return Err(self.error("a declaration or `state`"));
            }
            self.decl(&mut declarations)?;
        }
        self.expect_word("state")?;
        let mut locations = Vec::new();
        loop {
            let name = self.ident("a location name")?;
            let invariant = if self.eat_punct("{") {
                let e = if self.is_punct("}") {
                    None
                } else {
                    Some(self.pure(Self::expr)?)
                };
                self.expect_punct("}")?;
                e
            } else {
                None
            };
            locations.push(LocationDecl {
                name,
                invariant,
                kind: LocationKind::Normal,
            });
            if self.eat_punct(";") {
                break;
            }
            self.expect_punct(",")?;
        }
        let mut init = None;
        let mut edges = Vec::new();
        loop {
            if self.eat_punct("}") {
                break;
            }
            let kind = if self.eat_word("commit") {
                Some(LocationKind::Committed)
            } else if self.eat_word("urgent") {
                Some(LocationKind::Urgent)
            } else {
                None
            };
            if let Some(kind) = kind {
                loop {
                    let n = self.ident("a location name")?;
                    match locations.iter_mut().find(|l| l.name == n) {
                        Some(l) => l.kind = kind,
                        None => {
                            self.pos -= 1;
                            return Err(self.error("a declared location"));
                        }
                    }
                    if self.eat_punct(";") {
                        break;
                    }
                    self.expect_punct(",")?;
                }
            } else if self.eat_word("init") {
                init = Some(self.ident("the initial location")?);
                self.expect_punct(";")?;
            } else if self.eat_word("trans") {
                if !self.eat_punct(";") {
                    loop {
                        edges.push(self.edge()?);
                        if self.eat_punct(";") {
                            break;
                        }
                        self.expect_punct(",")?;
                    }
                }
            } else {
                return Err(self.error("`commit`, `urgent`, `init`, `trans` or `}`"));
            }
        }
        let init = match init {
            Some(i) => i,
            None => {
                self.pos -= 1;
                return Err(self.error("`init` before the end of the process"));
            }
        };
        Ok(Template {
            name,
            params,
            declarations,
            locations,
            init,
            edges,
        })
    }

    fn edge(&mut self) -> PResult<EdgeDecl> {
        let source = self.ident("a source location")?;
        let controllable = if self.eat_punct("->") {
            true
        } else if self.eat_punct("-u->") {
            false
        } else {
            return Err(self.error("`->` or `-u->`"));
        };
        let target = self.ident("a target location")?;
        let mut e = EdgeDecl {
            source,
            target,
            controllable,
            select: Vec::new(),
            guard: None,
            sync: None,
            updates: Vec::new(),
        };
        self.expect_punct("{")?;
        loop {
            if self.eat_punct("}") {
                return Ok(e);
            }
            if self.eat_word("select") {
                e.select = self.selects()?;
            } else if self.eat_word("guard") {
                e.guard = Some(self.pure(Self::expr)?);
            } else if self.eat_word("sync") {
                e.sync = Some(self.pure(Self::sync)?);
            } else if self.eat_word("assign") {
                e.updates = self.updates()?;
            } else {
                return Err(self.error("`select`, `guard`, `sync`, `assign` or `}`"));
            }
            if !self.eat_punct(";") && !self.is_punct("}") {
                return Err(self.error("`;`"));
            }
        }
    }

    /// Instantiations, declarations and the `system` line (the `.xml` `<system>` section and
    /// the tail of an `.xta` file), into `sys`.
    pub(crate) fn system_part(&mut self, sys: &mut System, allow_process: bool) -> PResult<()> {
        loop {
            if self.at_eof() {
                return Err(self.error("`system`"));
            }
            if self.eat_word("system") {
                loop {
                    sys.processes.push(self.ident("a process name")?);
                    if self.eat_punct(";") {
                        break;
                    }
                    if self.is_punct("<") {
                        return Err(self.unsupported("process priorities are not supported"));
                    }
                    self.expect_punct(",")?;
                }
                return self.expect_eof();
            }
            if allow_process && self.is_word("process") {
                self.bump();
                sys.templates.push(self.process()?);
                continue;
            }
            if self.starts_decl() {
                self.decl(&mut sys.declarations)?;
                continue;
            }
            // name = Template(args);
            let name = self.ident("a declaration, an instantiation or `system`")?;
            if !(self.eat_punct("=") || self.eat_punct(":=")) {
                return Err(self.error("`=` of an instantiation"));
            }
            let template = self.ident("a template name")?;
            self.expect_punct("(")?;
            let mut args = Vec::new();
            if !self.eat_punct(")") {
                loop {
                    args.push(self.expr()?);
                    if self.eat_punct(")") {
                        break;
                    }
                    self.expect_punct(",")?;
                }
            }
            self.expect_punct(";")?;
            sys.instantiations.push(Instantiation {
                name,
                template,
                args,
            });
        }
    }
}

/// Words that cannot be names.
fn is_reserved(w: &str) -> bool {
    matches!(
        w,
        "const"
            | "urgent"
            | "broadcast"
            | "int"
            | "bool"
            | "clock"
            | "chan"
            | "typedef"
            | "struct"
            | "meta"
            | "and"
            | "or"
            | "not"
            | "imply"
            | "true"
            | "false"
            | "system"
            | "process"
            | "forall"
            | "exists"
            | "sum"
            | "deadlock"
            | "void"
            | "if"
            | "else"
            | "while"
            | "do"
            | "for"
            | "return"
            | "break"
            | "continue"
            | "scalar"
            | "double"
            | "hybrid"
    )
}

/// Parses a whole `.xta` file.
pub(crate) fn parse_xta(src: &str, file: &str) -> PResult<System> {
    let mut typedefs = Known::default();
    let mut p = Parser::new(src, file, 1, 1, &mut typedefs)?;
    let mut sys = System::default();
    p.system_part(&mut sys, true)?;
    Ok(sys)
}

/// Whether `f` assigns a variable that is not one of its by-value parameters or locals, or
/// calls a function of `impure`. Names are compared without scopes (a local of one block
/// counts for the whole body): this is the parser's positioned first check; compilation
/// checks the resolved names exactly.
fn writes_non_locals(f: &Function, impure: &HashSet<String>) -> bool {
    let mut locals: HashSet<&str> = f
        .params
        .iter()
        .filter(|p| !p.by_ref)
        .map(|p| p.name.as_str())
        .collect();
    fn collect<'a>(s: &'a Stmt, out: &mut HashSet<&'a str>) {
        match s {
            Stmt::Local(Decl::Var { name, .. }) => {
                out.insert(name);
            }
            Stmt::ForRange(n, _, b) => {
                out.insert(n);
                collect(b, out);
            }
            Stmt::Block(v) => v.iter().for_each(|s| collect(s, out)),
            Stmt::If(_, a, b) => {
                collect(a, out);
                if let Some(b) = b {
                    collect(b, out);
                }
            }
            Stmt::While(_, b) | Stmt::DoWhile(b, _) | Stmt::For { body: b, .. } => collect(b, out),
            _ => {}
        }
    }
    f.body.iter().for_each(|s| collect(s, &mut locals));
    let mut exprs: Vec<&Expr> = Vec::new();
    fn stmt_exprs<'a>(s: &'a Stmt, out: &mut Vec<&'a Expr>) {
        match s {
            Stmt::Expr(e) | Stmt::Return(Some(e)) => out.push(e),
            Stmt::Local(Decl::Var {
                init: Some(Init::Expr(e)),
                ..
            }) => out.push(e),
            Stmt::Block(v) => v.iter().for_each(|s| stmt_exprs(s, out)),
            Stmt::If(c, a, b) => {
                out.push(c);
                stmt_exprs(a, out);
                if let Some(b) = b {
                    stmt_exprs(b, out);
                }
            }
            Stmt::While(c, b) | Stmt::DoWhile(b, c) => {
                out.push(c);
                stmt_exprs(b, out);
            }
            Stmt::For {
                init,
                cond,
                step,
                body,
            } => {
                out.extend(init.iter().chain(cond).chain(step.iter()));
                stmt_exprs(body, out);
            }
            Stmt::ForRange(_, _, b) => stmt_exprs(b, out),
            _ => {}
        }
    }
    f.body.iter().for_each(|s| stmt_exprs(s, &mut exprs));
    let root = |mut e: &Expr| -> Option<String> {
        loop {
            match e {
                Expr::Index(a, _) | Expr::Dot(a, _) => e = a,
                Expr::Ident(n) => return Some(n.clone()),
                _ => return None,
            }
        }
    };
    while let Some(e) = exprs.pop() {
        match e {
            Expr::Assign(_, t, v) => {
                if root(t).is_none_or(|n| !locals.contains(n.as_str())) {
                    return true;
                }
                exprs.extend([&**t, &**v]);
            }
            Expr::IncDec(_, t) => {
                if root(t).is_none_or(|n| !locals.contains(n.as_str())) {
                    return true;
                }
                exprs.push(t);
            }
            Expr::Call(n, args) => {
                if impure.contains(n) {
                    return true;
                }
                exprs.extend(args.iter());
            }
            Expr::Index(a, b) | Expr::Binary(_, a, b) => exprs.extend([&**a, &**b]),
            Expr::Unary(_, a) | Expr::Dot(a, _) | Expr::Quant(_, _, _, a) => exprs.push(a),
            Expr::Cond(a, b, c) => exprs.extend([&**a, &**b, &**c]),
            Expr::Int(_) | Expr::Bool(_) | Expr::Ident(_) | Expr::Deadlock => {}
        }
    }
    false
}
