//! Syntactic expressions of the UPPAAL language, as written in models and queries.
//!
//! Names are unresolved strings here; [`crate::model::Network::compile`] resolves them into
//! [`crate::model::CExpr`]. The printer emits UPPAAL 4 syntax (`&&`, `=`) and only the
//! parentheses the precedence requires, so `parse(print(e)) == e`.

use std::fmt;

/// Unary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum UnOp {
    /// Arithmetic negation `-e`.
    Neg,
    /// Logical negation `!e` / `not e`.
    Not,
    /// Unary plus `+e` (kept so printing is faithful; evaluates to `e`).
    Plus,
}

/// Binary operators (arithmetic, comparison, logical, bitwise).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    Mul,
    Div,
    Mod,
    Add,
    Sub,
    Shl,
    Shr,
    Lt,
    Le,
    Ge,
    Gt,
    Eq,
    Ne,
    BitAnd,
    BitXor,
    BitOr,
    And,
    Or,
    /// `a imply b` (queries and guards), same as `!a || b`.
    Imply,
    /// `a ** b` (integer power, `b >= 0`).
    Pow,
}

/// Assignment operators of updates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AssignOp {
    /// `=` (UPPAAL 4) or `:=` (UPPAAL 3).
    Set,
    Add,
    Sub,
    Mul,
    Div,
    Mod,
    BitAnd,
    BitOr,
    BitXor,
    Shl,
    Shr,
}

/// Increment / decrement in updates (`x++`, `++x`, `x--`, `--x`; all four have the same effect
/// as a statement, but are kept apart to print faithfully).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum IncDec {
    PreInc,
    PostInc,
    PreDec,
    PostDec,
}

/// Quantifier of `forall (i : T) e` / `exists (i : T) e`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Quantifier {
    Forall,
    Exists,
    /// `sum (i : T) e`: the sum of `e` over the range.
    Sum,
}

/// An expression.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Expr {
    /// Integer literal.
    Int(i64),
    /// `true` / `false`.
    Bool(bool),
    /// A name: variable, constant, clock, channel, or process / location in queries.
    Ident(String),
    /// `deadlock` (queries only).
    Deadlock,
    /// Array indexing `a[i]`.
    Index(Box<Expr>, Box<Expr>),
    /// Member access `P.x` (queries: process location or local variable).
    Dot(Box<Expr>, String),
    /// `f(args)`: in queries, a process instance name such as `P(1)`.
    Call(String, Vec<Expr>),
    Unary(UnOp, Box<Expr>),
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// `c ? a : b`.
    Cond(Box<Expr>, Box<Expr>, Box<Expr>),
    Assign(AssignOp, Box<Expr>, Box<Expr>),
    IncDec(IncDec, Box<Expr>),
    /// `forall (i : int[0,3]) e` / `exists (...)`, bounded by a range type.
    Quant(Quantifier, String, Box<crate::model::Type>, Box<Expr>),
}

impl Expr {
    /// Shorthand for a binary node.
    pub fn bin(op: BinOp, l: Expr, r: Expr) -> Expr {
        Expr::Binary(op, Box::new(l), Box::new(r))
    }

    /// Shorthand for a name.
    pub fn ident(name: &str) -> Expr {
        Expr::Ident(name.to_string())
    }

    /// The top-level conjuncts of `self` (`a && (b && c)` gives `[a, b, c]`).
    pub fn conjuncts(&self) -> Vec<&Expr> {
        let mut out = Vec::new();
        fn walk<'a>(e: &'a Expr, out: &mut Vec<&'a Expr>) {
            match e {
                Expr::Binary(BinOp::And, l, r) => {
                    walk(l, out);
                    walk(r, out);
                }
                _ => out.push(e),
            }
        }
        walk(self, &mut out);
        out
    }
}

/// Binding strength used by the parser and the printer (higher binds tighter).
pub(crate) fn binop_prec(op: BinOp) -> u8 {
    match op {
        BinOp::Imply => 2,
        BinOp::Or => 4,
        BinOp::And => 5,
        BinOp::BitOr => 6,
        BinOp::BitXor => 7,
        BinOp::BitAnd => 8,
        BinOp::Eq | BinOp::Ne => 9,
        BinOp::Lt | BinOp::Le | BinOp::Ge | BinOp::Gt => 10,
        BinOp::Shl | BinOp::Shr => 11,
        BinOp::Add | BinOp::Sub => 12,
        BinOp::Mul | BinOp::Div | BinOp::Mod => 13,
        BinOp::Pow => 14,
    }
}

/// Precedence of `?:`; assignments bind weaker (1), unary operators tighter (15).
pub(crate) const PREC_COND: u8 = 3;
const PREC_ASSIGN: u8 = 1;
const PREC_UNARY: u8 = 15;
const PREC_POSTFIX: u8 = 16;

pub(crate) fn binop_str(op: BinOp) -> &'static str {
    match op {
        BinOp::Mul => "*",
        BinOp::Div => "/",
        BinOp::Mod => "%",
        BinOp::Add => "+",
        BinOp::Sub => "-",
        BinOp::Shl => "<<",
        BinOp::Shr => ">>",
        BinOp::Lt => "<",
        BinOp::Le => "<=",
        BinOp::Ge => ">=",
        BinOp::Gt => ">",
        BinOp::Eq => "==",
        BinOp::Ne => "!=",
        BinOp::BitAnd => "&",
        BinOp::BitXor => "^",
        BinOp::BitOr => "|",
        BinOp::And => "&&",
        BinOp::Or => "||",
        BinOp::Imply => "imply",
        BinOp::Pow => "**",
    }
}

pub(crate) fn assign_str(op: AssignOp) -> &'static str {
    match op {
        AssignOp::Set => "=",
        AssignOp::Add => "+=",
        AssignOp::Sub => "-=",
        AssignOp::Mul => "*=",
        AssignOp::Div => "/=",
        AssignOp::Mod => "%=",
        AssignOp::BitAnd => "&=",
        AssignOp::BitOr => "|=",
        AssignOp::BitXor => "^=",
        AssignOp::Shl => "<<=",
        AssignOp::Shr => ">>=",
    }
}

impl Expr {
    fn prec(&self) -> u8 {
        match self {
            Expr::Binary(op, ..) => binop_prec(*op),
            Expr::Cond(..) => PREC_COND,
            Expr::Assign(..) => PREC_ASSIGN,
            Expr::Unary(..) => PREC_UNARY,
            Expr::IncDec(IncDec::PreInc | IncDec::PreDec, _) => PREC_UNARY,
            // A quantifier extends as far right as possible: parenthesise it whenever nested.
            Expr::Quant(..) => 0,
            Expr::Int(v) if *v < 0 => PREC_UNARY,
            _ => PREC_POSTFIX,
        }
    }

    fn fmt_prec(&self, f: &mut fmt::Formatter<'_>, min: u8) -> fmt::Result {
        if self.prec() < min {
            write!(f, "(")?;
            self.fmt_inner(f)?;
            write!(f, ")")
        } else {
            self.fmt_inner(f)
        }
    }

    fn fmt_inner(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Expr::Int(v) => write!(f, "{v}"),
            Expr::Bool(b) => write!(f, "{b}"),
            Expr::Ident(n) => write!(f, "{n}"),
            Expr::Deadlock => write!(f, "deadlock"),
            Expr::Index(a, i) => {
                a.fmt_prec(f, PREC_POSTFIX)?;
                write!(f, "[{i}]")
            }
            Expr::Dot(a, n) => {
                a.fmt_prec(f, PREC_POSTFIX)?;
                write!(f, ".{n}")
            }
            Expr::Call(n, args) => {
                write!(f, "{n}(")?;
                for (k, a) in args.iter().enumerate() {
                    if k > 0 {
                        write!(f, ", ")?;
                    }
                    a.fmt_prec(f, PREC_COND)?;
                }
                write!(f, ")")
            }
            Expr::Unary(op, e) => {
                let s = match op {
                    UnOp::Neg => "-",
                    UnOp::Not => "!",
                    UnOp::Plus => "+",
                };
                write!(f, "{s}")?;
                // `- -x` must not print as `--x`, nor `-(-3)` as `--3`.
                let needs_space = matches!(
                    (op, &**e),
                    (UnOp::Neg, Expr::Unary(UnOp::Neg, _))
                        | (UnOp::Neg, Expr::Int(i64::MIN..=-1))
                        | (UnOp::Plus, Expr::Unary(UnOp::Plus, _))
                        | (UnOp::Neg, Expr::IncDec(IncDec::PreDec, _))
                        | (UnOp::Plus, Expr::IncDec(IncDec::PreInc, _))
                );
                if needs_space {
                    write!(f, " ")?;
                }
                e.fmt_prec(f, PREC_UNARY)
            }
            Expr::Binary(op, l, r) => {
                let p = binop_prec(*op);
                // Left associative; comparisons do not chain meaningfully, treat them the same.
                l.fmt_prec(f, p)?;
                write!(f, " {} ", binop_str(*op))?;
                r.fmt_prec(f, p + 1)
            }
            Expr::Cond(c, a, b) => {
                c.fmt_prec(f, PREC_COND + 1)?;
                write!(f, " ? ")?;
                a.fmt_prec(f, PREC_COND)?;
                write!(f, " : ")?;
                b.fmt_prec(f, PREC_COND)
            }
            Expr::Assign(op, l, r) => {
                l.fmt_prec(f, PREC_COND + 1)?;
                write!(f, " {} ", assign_str(*op))?;
                // `imply` binds weaker than assignment: parenthesise it on the right.
                r.fmt_prec(f, PREC_COND)
            }
            Expr::IncDec(k, e) => match k {
                IncDec::PreInc => {
                    write!(f, "++")?;
                    e.fmt_prec(f, PREC_UNARY)
                }
                IncDec::PreDec => {
                    write!(f, "--")?;
                    e.fmt_prec(f, PREC_UNARY)
                }
                IncDec::PostInc => {
                    e.fmt_prec(f, PREC_POSTFIX)?;
                    write!(f, "++")
                }
                IncDec::PostDec => {
                    e.fmt_prec(f, PREC_POSTFIX)?;
                    write!(f, "--")
                }
            },
            Expr::Quant(q, name, ty, body) => {
                let k = match q {
                    Quantifier::Forall => "forall",
                    Quantifier::Exists => "exists",
                    Quantifier::Sum => "sum",
                };
                write!(f, "{k} ({name} : {ty}) ")?;
                body.fmt_prec(f, PREC_ASSIGN)
            }
        }
    }
}

impl Expr {
    /// The text of `self` as an operand of a postfix operator (`c!`, `a[i]`): parenthesised
    /// unless it is a primary expression.
    pub(crate) fn postfix_operand(&self) -> String {
        if self.prec() < PREC_POSTFIX {
            format!("({self})")
        } else {
            self.to_string()
        }
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.fmt_prec(f, 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printing_inserts_only_needed_parentheses() {
        let a = Expr::ident("a");
        let b = Expr::ident("b");
        let c = Expr::ident("c");
        let e = Expr::bin(
            BinOp::And,
            Expr::bin(BinOp::Or, a.clone(), b.clone()),
            c.clone(),
        );
        assert_eq!(e.to_string(), "(a || b) && c");
        let e = Expr::bin(
            BinOp::Sub,
            a.clone(),
            Expr::bin(BinOp::Sub, b.clone(), c.clone()),
        );
        assert_eq!(e.to_string(), "a - (b - c)");
        let e = Expr::bin(BinOp::Sub, Expr::bin(BinOp::Sub, a, b), c);
        assert_eq!(e.to_string(), "a - b - c");
    }

    #[test]
    fn conjuncts_flatten_nested_ands() {
        let e = Expr::bin(
            BinOp::And,
            Expr::ident("a"),
            Expr::bin(BinOp::And, Expr::ident("b"), Expr::ident("c")),
        );
        assert_eq!(e.conjuncts().len(), 3);
    }
}
