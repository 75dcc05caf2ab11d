//! Syntax tree of DDL.3 / PDL files, as written, with a byte [`Span`] on every node.
//!
//! The tree is lossless in this sense: every node's span starts and ends on token
//! boundaries, every leaf (identifier, variable, number, keyword, flag) carries the span of
//! exactly one token, and the tokens of [`crate::parser::Parse`] are every token
//! (comments included) so the exact text, trivia included, can be recovered from spans.
//!
//! Nothing here is resolved or checked beyond the shape of the grammar: names are plain
//! [`Ident`]s, numbers keep their digits (a too-long literal is not an error here), relation
//! keywords keep their raw bound lists. Meaning is given by lowering.
//!
//! A node the parser could not complete is left out of the tree (the error is in the
//! diagnostics), so every field here is present when its node is.
//!
//! The tree borrows the text it was parsed from (`'t`): a name is a slice of it, never a
//! copy. Lists that are short in real files (arguments, terms, flags, bounds, …) are
//! [`SmallVec`]s holding their usual length inline. Both keep parsing from being dominated
//! by allocation and copying.

use crate::diagnostic::Span;
use serde::Serialize;
pub use smallvec::SmallVec;

/// A whole file: `domain [problem] | problem`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct SourceFile<'t> {
    /// The whole text.
    pub span: Span,
    /// The `DOMAIN` block, if the file has one.
    pub domain: Option<Domain<'t>>,
    /// The `PROBLEM` block, if the file has one.
    pub problem: Option<Problem<'t>>,
}

/// A name: `[A-Za-z_][A-Za-z0-9_@-]*`. A `-` belongs to the name only when followed by a
/// name character, so `GOAC-Problem` and `MET-BY` are one name each.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize)]
pub struct Ident<'t> {
    /// The name's token.
    pub span: Span,
    /// The name exactly as written (inline up to 24 bytes: names cost no allocation).
    pub text: &'t str,
}

/// A parameter variable `?name`. A `-` belongs to it only when followed by a letter or `_`,
/// so `?y-3` is `?y`, `-`, `3`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize)]
pub struct Var<'t> {
    /// The variable's token, `?` included.
    pub span: Span,
    /// The text exactly as written, `?` included (e.g. `"?x1"`).
    pub text: &'t str,
}

impl<'t> Var<'t> {
    /// The name without the leading `?`.
    pub fn name(&self) -> &str {
        self.text.strip_prefix('?').unwrap_or(self.text)
    }
}

/// An unsigned integer literal. The digits are the text under `span`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub struct IntLit {
    /// The digits' token.
    pub span: Span,
    /// The value, or `None` when it does not fit a `u64` (lowering reports that).
    pub value: Option<u64>,
}

/// `+` or `-`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Sign {
    /// `+`
    Plus,
    /// `-`
    Minus,
}

/// A sign token.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub struct SignTok {
    /// The `+`/`-` token.
    pub span: Span,
    /// Which sign.
    pub sign: Sign,
}

/// The unsigned part of a [`Number`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Magnitude {
    /// Digits.
    Int(IntLit),
    /// The keyword `INF` (its span).
    Inf(Span),
}

/// A possibly signed number: `5`, `-3`, `+INF`, `INF`, `- 7` (the sign is its own token).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub struct Number {
    /// Sign (if any) through the magnitude.
    pub span: Span,
    /// The sign, if written.
    pub sign: Option<SignTok>,
    /// Digits or `INF`.
    pub magnitude: Magnitude,
}

/// The value of a [`Number`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum NumberValue {
    /// A finite value that fits an `i64`.
    Int(i64),
    /// `INF` or `+INF`.
    PosInf,
    /// `-INF`.
    NegInf,
    /// Finite but outside `i64`.
    Overflow,
}

impl Number {
    /// The value, with overflow reported rather than wrapped.
    pub fn value(&self) -> NumberValue {
        let negative = matches!(
            self.sign,
            Some(SignTok {
                sign: Sign::Minus,
                ..
            })
        );
        match self.magnitude {
            Magnitude::Inf(_) if negative => NumberValue::NegInf,
            Magnitude::Inf(_) => NumberValue::PosInf,
            Magnitude::Int(IntLit { value: None, .. }) => NumberValue::Overflow,
            Magnitude::Int(IntLit { value: Some(v), .. }) => {
                let v = i128::from(v);
                let v = if negative { -v } else { v };
                i64::try_from(v).map_or(NumberValue::Overflow, NumberValue::Int)
            }
        }
    }
}

/// `[lo, hi]`: duration bounds, relation bounds, `AT` windows, numeric type domains.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub struct Range {
    /// `[` through `]`.
    pub span: Span,
    /// Lower bound.
    pub lo: Number,
    /// Upper bound.
    pub hi: Number,
}

/// One entry of a flag list `<…>` or of a timeline's tag list `(…)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize)]
pub enum Flag<'t> {
    /// A word: `u`, `c`, `fact`, `goal`, `uncontrollable`, `functional`, …
    Name(Ident<'t>),
    /// `!` (the target must be a new token).
    Bang(Span),
    /// `?` (the target must unify with an existing token).
    Question(Span),
}

impl<'t> Flag<'t> {
    /// The flag's span.
    pub fn span(&self) -> Span {
        match self {
            Flag::Name(i) => i.span,
            Flag::Bang(s) | Flag::Question(s) => *s,
        }
    }

    /// The flag's text (`"u"`, `"!"`, `"?"`, …).
    pub fn text(&self) -> &str {
        match self {
            Flag::Name(i) => i.text,
            Flag::Bang(_) => "!",
            Flag::Question(_) => "?",
        }
    }
}

/// `<flag, flag, …>` (at least one flag).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize)]
pub struct FlagList<'t> {
    /// `<` through `>`.
    pub span: Span,
    /// The flags in order.
    pub flags: SmallVec<[Flag<'t>; 1]>,
}

impl<'t> FlagList<'t> {
    /// Whether some flag has exactly this text.
    pub fn has(&self, text: &str) -> bool {
        self.flags.iter().any(|f| f.text() == text)
    }
}

/// `DOMAIN Name { item* }`
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Domain<'t> {
    /// `DOMAIN` through `}`.
    pub span: Span,
    /// The `DOMAIN` keyword.
    pub kw: Span,
    /// The domain's name.
    pub name: Ident<'t>,
    /// Items in source order.
    pub items: Vec<DomainItem<'t>>,
}

/// An item of a domain. `TEMPORAL_MODULE` is kept as an item in source order; that there is
/// exactly one is a semantic check.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub enum DomainItem<'t> {
    /// `TEMPORAL_MODULE …;`
    TemporalModule(TemporalModule<'t>),
    /// `PAR_TYPE …;`
    ParType(ParType<'t>),
    /// `COMP_TYPE …`
    CompType(CompType<'t>),
    /// `COMPONENT …;`
    Component(Component<'t>),
    /// `SYNCHRONIZE … { … }`
    Synchronize(Synchronize<'t>),
}

impl<'t> DomainItem<'t> {
    /// The item's span.
    pub fn span(&self) -> Span {
        match self {
            DomainItem::TemporalModule(x) => x.span,
            DomainItem::ParType(x) => x.span,
            DomainItem::CompType(x) => x.span,
            DomainItem::Component(x) => x.span,
            DomainItem::Synchronize(x) => x.span,
        }
    }
}

/// `TEMPORAL_MODULE name = [origin, horizon], points;`
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct TemporalModule<'t> {
    /// Keyword through `;`.
    pub span: Span,
    /// The `TEMPORAL_MODULE` keyword.
    pub kw: Span,
    /// The module's name.
    pub name: Ident<'t>,
    /// `[origin, horizon]`.
    pub range: Range,
    /// The number after the range (the resolution, in the original planners).
    pub points: Number,
}

/// `PAR_TYPE NumericParameterType n = [lo, hi];` or
/// `PAR_TYPE EnumerationParameterType e = { a, b };`
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ParType<'t> {
    /// Keyword through `;`.
    pub span: Span,
    /// The `PAR_TYPE` keyword.
    pub kw: Span,
    /// The type's name.
    pub name: Ident<'t>,
    /// Domain<'t> of the type.
    pub def: ParTypeDef<'t>,
}

/// The domain of a parameter type.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub enum ParTypeDef<'t> {
    /// `NumericParameterType … = [lo, hi]`
    Numeric {
        /// The `NumericParameterType` keyword.
        kind_span: Span,
        /// The interval.
        range: Range,
    },
    /// `EnumerationParameterType … = { a, b, … }` (at least one literal).
    Enumeration {
        /// The `EnumerationParameterType` keyword.
        kind_span: Span,
        /// `{` through `}`.
        braces: Span,
        /// The literals in order.
        values: Vec<Ident<'t>>,
    },
}

/// `COMP_TYPE Kind Name …`
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct CompType<'t> {
    /// `COMP_TYPE` through the final `}` or `)` (or `;` if one follows).
    pub span: Span,
    /// The `COMP_TYPE` keyword.
    pub kw: Span,
    /// The kind keyword (`SingletonStateVariable`, …).
    pub kind_span: Span,
    /// The type's name.
    pub name: Ident<'t>,
    /// Kind-specific part.
    pub def: CompTypeDef<'t>,
}

/// The kind-specific part of a component type.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub enum CompTypeDef<'t> {
    /// A state variable type: value signatures and their transitions.
    StateVariable(StateVariableType<'t>),
    /// A resource type: its numeric arguments.
    Resource(ResourceType),
}

/// Which state-variable kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum StateVariableKind {
    /// `SingletonStateVariable`: values may have parameters.
    Singleton,
    /// `SimpleGroundStateVariable`: values have no parameters.
    SimpleGround,
}

/// `( V1(type, …), V2(), … ) { VALUE … }`
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct StateVariableType<'t> {
    /// Which kind.
    pub kind: StateVariableKind,
    /// The value signatures, in order.
    pub signatures: Vec<ValueSignature<'t>>,
    /// `{` through `}` of the body.
    pub body: Span,
    /// The `VALUE` declarations, in order.
    pub values: Vec<ValueDecl<'t>>,
}

/// `V(type, …)` in a state variable type's header.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ValueSignature<'t> {
    /// Name through `)`.
    pub span: Span,
    /// The value's name.
    pub name: Ident<'t>,
    /// Parameter type names, in order.
    pub param_types: SmallVec<[Ident<'t>; 2]>,
}

/// `VALUE [<flags>] V(?p, …) [dmin, dmax] [MEETS { … }]`
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ValueDecl<'t> {
    /// `VALUE` through the end of the `MEETS` block (or the duration).
    pub span: Span,
    /// The `VALUE` keyword.
    pub kw: Span,
    /// Flags, name and parameter variables.
    pub head: Decision<'t>,
    /// Duration bounds.
    pub duration: Range,
    /// Allowed successors, if a `MEETS` block is written.
    pub meets: Option<MeetsBlock<'t>>,
}

/// `MEETS { element; … }`
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct MeetsBlock<'t> {
    /// `MEETS` through `}`.
    pub span: Span,
    /// The `MEETS` keyword.
    pub kw: Span,
    /// Successor values and parameter constraints, in order.
    pub elements: Vec<MeetsElement<'t>>,
}

/// An element of a `MEETS` block.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub enum MeetsElement<'t> {
    /// A successor value `V(?q, …);`
    Successor(Decision<'t>),
    /// A parameter constraint `?p = ?q;`
    Constraint(ParamConstraint<'t>),
}

/// `RenewableResource T (capacity)` or `ConsumableResource T (min, max[, initial])`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ResourceType {
    /// Which kind.
    pub kind: ResourceKind,
    /// `(` through `)`.
    pub parens: Span,
    /// The arguments. The parser checks their count (1 renewable, 2 or 3 consumable).
    pub args: Vec<Number>,
}

/// Which resource kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum ResourceKind {
    /// `RenewableResource (capacity)`
    Renewable,
    /// `ConsumableResource (min, max[, initial])`
    Consumable,
}

/// `[<flags>] Name(arg, …)`: a value pattern. Used for value heads, `MEETS` successors,
/// synchronization triggers and targets, and problem tokens. Resource values are written
/// `REQUIREMENT(?a)`, `PRODUCTION(?a)`, `CONSUMPTION(?a)` (see [`Decision::resource_kind`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Decision<'t> {
    /// Flags (if any) through `)`.
    pub span: Span,
    /// `<…>` before the name (boxed: most decisions have none, and a decision is the
    /// bulk of a `MEETS` block).
    pub flags: Option<Box<FlagList<'t>>>,
    /// The value's name.
    pub name: Ident<'t>,
    /// `(` through `)`.
    pub parens: Span,
    /// Arguments in order.
    pub args: SmallVec<[Arg<'t>; 2]>,
}

/// The resource activity a decision names, if it is one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum ResourceDecisionKind {
    /// `REQUIREMENT(?amount)` on a renewable resource.
    Requirement,
    /// `PRODUCTION(?amount)` on a consumable resource.
    Production,
    /// `CONSUMPTION(?amount)` on a consumable resource.
    Consumption,
}

impl<'t> Decision<'t> {
    /// Whether the name is one of the resource activity keywords.
    pub fn resource_kind(&self) -> Option<ResourceDecisionKind> {
        match self.name.text {
            "REQUIREMENT" => Some(ResourceDecisionKind::Requirement),
            "PRODUCTION" => Some(ResourceDecisionKind::Production),
            "CONSUMPTION" => Some(ResourceDecisionKind::Consumption),
            _ => None,
        }
    }
}

/// An argument `?x` or `?x = literal` (inline binding).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Arg<'t> {
    /// Variable through the literal.
    pub span: Span,
    /// The variable.
    pub var: Var<'t>,
    /// `= literal`, if written.
    pub binding: Option<Box<Literal<'t>>>,
}

/// A constant: a number or an enumeration literal.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub enum Literal<'t> {
    /// A number.
    Number(Number),
    /// An enumeration literal (or any name).
    Name(Ident<'t>),
}

impl<'t> Literal<'t> {
    /// The literal's span.
    pub fn span(&self) -> Span {
        match self {
            Literal::Number(n) => n.span,
            Literal::Name(i) => i.span,
        }
    }
}

/// `COMPONENT Name { timeline* } : Type;`
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Component<'t> {
    /// `COMPONENT` through `;`.
    pub span: Span,
    /// The `COMPONENT` keyword.
    pub kw: Span,
    /// The component's name.
    pub name: Ident<'t>,
    /// Timelines in order (the corpus always has one).
    pub timelines: SmallVec<[Timeline<'t>; 1]>,
    /// The component type's name after `:`.
    pub type_name: Ident<'t>,
}

/// The kind keyword of a timeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum TimelineKind {
    /// `FLEXIBLE`
    Flexible,
    /// `BOUNDED`
    Bounded,
    /// `ESTA_LIGHT`
    EstaLight,
    /// `ESTA_LIGHT_MAX_CONSUMPTION`
    EstaLightMaxConsumption,
}

impl TimelineKind {
    /// All kinds, in grammar order.
    pub const ALL: [TimelineKind; 4] = [
        TimelineKind::Flexible,
        TimelineKind::Bounded,
        TimelineKind::EstaLight,
        TimelineKind::EstaLightMaxConsumption,
    ];

    /// The keyword.
    pub const fn keyword(self) -> &'static str {
        match self {
            TimelineKind::Flexible => "FLEXIBLE",
            TimelineKind::Bounded => "BOUNDED",
            TimelineKind::EstaLight => "ESTA_LIGHT",
            TimelineKind::EstaLightMaxConsumption => "ESTA_LIGHT_MAX_CONSUMPTION",
        }
    }

    /// The kind a keyword names.
    pub fn from_keyword(s: &str) -> Option<TimelineKind> {
        TimelineKind::ALL.into_iter().find(|k| k.keyword() == s)
    }
}

/// `FLEXIBLE name(tag, …)`
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Timeline<'t> {
    /// Kind keyword through `)`.
    pub span: Span,
    /// Which kind.
    pub kind: TimelineKind,
    /// The kind keyword.
    pub kind_span: Span,
    /// The timeline's name.
    pub name: Ident<'t>,
    /// Tags in order (`uncontrollable`, `functional`, `trex_internal`, `!`, …).
    pub tags: SmallVec<[Flag<'t>; 1]>,
}

/// `SYNCHRONIZE Component.timeline { rule+ }`
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Synchronize<'t> {
    /// `SYNCHRONIZE` through `}`.
    pub span: Span,
    /// The `SYNCHRONIZE` keyword.
    pub kw: Span,
    /// The triggering component.
    pub component: Ident<'t>,
    /// Its timeline.
    pub timeline: Ident<'t>,
    /// The rules in order; several for the same trigger value are alternatives.
    pub rules: Vec<SyncRule<'t>>,
}

/// `VALUE Trigger(?p, …) { statement* }`
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct SyncRule<'t> {
    /// `VALUE` through `}`.
    pub span: Span,
    /// The `VALUE` keyword.
    pub kw: Span,
    /// The triggering value pattern.
    pub trigger: Decision<'t>,
    /// `{` through `}`.
    pub body: Span,
    /// Targets, relations and parameter constraints, in order.
    pub statements: Vec<Statement<'t>>,
}

/// A statement of a synchronization body or of a problem.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub enum Statement<'t> {
    /// `label [<flags>] C.tl.V(…) [AT r r r];`
    Token(TokenDecl<'t>),
    /// `[from] REL bounds* to;`
    Relation(RelationStmt<'t>),
    /// `lhs op rhs;`
    Constraint(ParamConstraint<'t>),
}

impl<'t> Statement<'t> {
    /// The statement's span (without the `;`).
    pub fn span(&self) -> Span {
        match self {
            Statement::Token(x) => x.span,
            Statement::Relation(x) => x.span,
            Statement::Constraint(x) => x.span,
        }
    }
}

/// `label [<flags>] Component.timeline.Value(args) [AT [s] [e] [d]]`
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct TokenDecl<'t> {
    /// Label through the last range (without `;`).
    pub span: Span,
    /// The label naming this token.
    pub label: Ident<'t>,
    /// `<…>` after the label (`<!>`, `<?>`, `<fact>`, `<goal,!>`, …).
    pub flags: Option<FlagList<'t>>,
    /// The component.
    pub component: Ident<'t>,
    /// Its timeline.
    pub timeline: Ident<'t>,
    /// The value pattern (may carry its own flags, as the grammar allows).
    pub value: Decision<'t>,
    /// `AT [start] [end] [duration]`, if written.
    pub at: Option<AtClause>,
}

/// `AT [s_lb, s_ub] [e_lb, e_ub] [d_lb, d_ub]` (raw list; the parser checks there are 3).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct AtClause {
    /// `AT` through the last range.
    pub span: Span,
    /// The `AT` keyword.
    pub kw: Span,
    /// The ranges as written.
    pub ranges: Vec<Range>,
}

/// `[from] KEYWORD bounds* to` (without `;`). Without `from`, the relation starts at the
/// triggering token of the enclosing synchronization rule.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct RelationStmt<'t> {
    /// `from` (or the keyword) through `to`.
    pub span: Span,
    /// The left token's label.
    pub from: Option<Ident<'t>>,
    /// The keyword.
    pub kind: RelationKind,
    /// The keyword's token.
    pub kind_span: Span,
    /// The bound ranges as written (their number is checked by lowering).
    pub bounds: SmallVec<[Range; 2]>,
    /// The right token's label.
    pub to: Ident<'t>,
}

/// Every temporal relation keyword of the DDL.3 grammar (PLATINUm `ddl3.g`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[allow(missing_docs)]
pub enum RelationKind {
    Meets,
    MetBy,
    Before,
    After,
    Equals,
    Starts,
    StartedBy,
    Finishes,
    FinishedBy,
    During,
    Contains,
    Overlaps,
    OverlappedBy,
    StartsAt,
    EndsAt,
    AtStart,
    AtEnd,
    BeforeStart,
    AfterEnd,
    StartStart,
    StartEnd,
    EndStart,
    EndEnd,
    ContainsStart,
    ContainsEnd,
    StartsDuring,
    EndsDuring,
}

impl RelationKind {
    /// All keywords, in the grammar's order.
    pub const ALL: [RelationKind; 27] = [
        RelationKind::Meets,
        RelationKind::MetBy,
        RelationKind::Before,
        RelationKind::After,
        RelationKind::Equals,
        RelationKind::Starts,
        RelationKind::StartedBy,
        RelationKind::Finishes,
        RelationKind::FinishedBy,
        RelationKind::During,
        RelationKind::Contains,
        RelationKind::Overlaps,
        RelationKind::OverlappedBy,
        RelationKind::StartsAt,
        RelationKind::EndsAt,
        RelationKind::AtStart,
        RelationKind::AtEnd,
        RelationKind::BeforeStart,
        RelationKind::AfterEnd,
        RelationKind::StartStart,
        RelationKind::StartEnd,
        RelationKind::EndStart,
        RelationKind::EndEnd,
        RelationKind::ContainsStart,
        RelationKind::ContainsEnd,
        RelationKind::StartsDuring,
        RelationKind::EndsDuring,
    ];

    /// The keyword as written in DDL.3.
    pub const fn keyword(self) -> &'static str {
        match self {
            RelationKind::Meets => "MEETS",
            RelationKind::MetBy => "MET-BY",
            RelationKind::Before => "BEFORE",
            RelationKind::After => "AFTER",
            RelationKind::Equals => "EQUALS",
            RelationKind::Starts => "STARTS",
            RelationKind::StartedBy => "STARTED-BY",
            RelationKind::Finishes => "FINISHES",
            RelationKind::FinishedBy => "FINISHED-BY",
            RelationKind::During => "DURING",
            RelationKind::Contains => "CONTAINS",
            RelationKind::Overlaps => "OVERLAPS",
            RelationKind::OverlappedBy => "OVERLAPPED-BY",
            RelationKind::StartsAt => "STARTS-AT",
            RelationKind::EndsAt => "ENDS-AT",
            RelationKind::AtStart => "AT-START",
            RelationKind::AtEnd => "AT-END",
            RelationKind::BeforeStart => "BEFORE-START",
            RelationKind::AfterEnd => "AFTER-END",
            RelationKind::StartStart => "START-START",
            RelationKind::StartEnd => "START-END",
            RelationKind::EndStart => "END-START",
            RelationKind::EndEnd => "END-END",
            RelationKind::ContainsStart => "CONTAINS-START",
            RelationKind::ContainsEnd => "CONTAINS-END",
            RelationKind::StartsDuring => "STARTS-DURING",
            RelationKind::EndsDuring => "ENDS-DURING",
        }
    }

    /// The relation a keyword names (exact, case-sensitive).
    pub fn from_keyword(s: &str) -> Option<RelationKind> {
        use RelationKind::*;
        // A `match` (dispatching on the length first), not a scan of `ALL`: the lexer asks
        // this of every upper-case word.
        Some(match s {
            "MEETS" => Meets,
            "MET-BY" => MetBy,
            "BEFORE" => Before,
            "AFTER" => After,
            "EQUALS" => Equals,
            "STARTS" => Starts,
            "STARTED-BY" => StartedBy,
            "FINISHES" => Finishes,
            "FINISHED-BY" => FinishedBy,
            "DURING" => During,
            "CONTAINS" => Contains,
            "OVERLAPS" => Overlaps,
            "OVERLAPPED-BY" => OverlappedBy,
            "STARTS-AT" => StartsAt,
            "ENDS-AT" => EndsAt,
            "AT-START" => AtStart,
            "AT-END" => AtEnd,
            "BEFORE-START" => BeforeStart,
            "AFTER-END" => AfterEnd,
            "START-START" => StartStart,
            "START-END" => StartEnd,
            "END-START" => EndStart,
            "END-END" => EndEnd,
            "CONTAINS-START" => ContainsStart,
            "CONTAINS-END" => ContainsEnd,
            "STARTS-DURING" => StartsDuring,
            "ENDS-DURING" => EndsDuring,
            _ => return None,
        })
    }

    /// How many bound ranges the original DDL.3 grammar requires after this keyword.
    pub const fn grammar_bound_count(self) -> usize {
        use RelationKind::*;
        match self {
            Meets | MetBy | Equals | Starts | StartedBy | Finishes | FinishedBy | StartsAt
            | EndsAt | AtStart | AtEnd => 0,
            Before | After | Overlaps | OverlappedBy | BeforeStart | AfterEnd | StartStart
            | StartEnd | EndStart | EndEnd => 1,
            During | Contains | ContainsStart | ContainsEnd | StartsDuring | EndsDuring => 2,
        }
    }
}

/// A comparison operator of a parameter constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum CmpOp {
    /// `=`
    Eq,
    /// `!=`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
}

impl CmpOp {
    /// The operator as written.
    pub const fn as_str(self) -> &'static str {
        match self {
            CmpOp::Eq => "=",
            CmpOp::Ne => "!=",
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Gt => ">",
            CmpOp::Ge => ">=",
        }
    }
}

/// `lhs op rhs`, e.g. `?x = 2 * ?y + 3`, `?l1 != ?l`, `?loc = location3`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ParamConstraint<'t> {
    /// `lhs` through `rhs` (without `;`).
    pub span: Span,
    /// Left side.
    pub lhs: Expr<'t>,
    /// The operator.
    pub op: CmpOp,
    /// The operator's token.
    pub op_span: Span,
    /// Right side.
    pub rhs: Expr<'t>,
}

/// A sum of terms `t1 ± t2 ± …` (at least one term).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Expr<'t> {
    /// First through last term.
    pub span: Span,
    /// Terms in order.
    pub terms: SmallVec<[Term<'t>; 1]>,
}

/// `[±] [coefficient *] atom`. Every term after the first has a sign (the `+`/`-` joining it).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Term<'t> {
    /// Sign (if any) through the atom.
    pub span: Span,
    /// The sign or joining operator.
    pub sign: Option<SignTok>,
    /// `n *` before the atom.
    pub coefficient: Option<IntLit>,
    /// The operand.
    pub atom: Atom<'t>,
}

/// The operand of a [`Term`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub enum Atom<'t> {
    /// `?x`
    Var(Var<'t>),
    /// Digits (the term's sign applies).
    Int(IntLit),
    /// `INF` (the term's sign applies).
    Inf(Span),
    /// An enumeration literal.
    Name(Ident<'t>),
}

impl<'t> Atom<'t> {
    /// The atom's span.
    pub fn span(&self) -> Span {
        match self {
            Atom::Var(v) => v.span,
            Atom::Int(i) => i.span,
            Atom::Inf(s) => *s,
            Atom::Name(i) => i.span,
        }
    }
}

/// `PROBLEM Name (DOMAIN DomainName) { statement* }`
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Problem<'t> {
    /// `PROBLEM` through `}`.
    pub span: Span,
    /// The `PROBLEM` keyword.
    pub kw: Span,
    /// The problem's name.
    pub name: Ident<'t>,
    /// The `DOMAIN` keyword inside the parentheses.
    pub domain_kw: Span,
    /// The domain it is written for.
    pub domain: Ident<'t>,
    /// Facts, goals, bindings and relations, in order.
    pub statements: Vec<Statement<'t>>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relation_keywords_round_trip() {
        for k in RelationKind::ALL {
            assert_eq!(RelationKind::from_keyword(k.keyword()), Some(k));
        }
        assert_eq!(RelationKind::from_keyword("meets"), None);
    }

    #[test]
    fn number_values_do_not_overflow() {
        let lit = |v| IntLit {
            span: Span::empty(0),
            value: v,
        };
        let minus = Some(SignTok {
            span: Span::empty(0),
            sign: Sign::Minus,
        });
        let n = |sign, magnitude| Number {
            span: Span::empty(0),
            sign,
            magnitude,
        };
        assert_eq!(
            n(minus, Magnitude::Int(lit(Some(1 << 63)))).value(),
            NumberValue::Int(i64::MIN)
        );
        assert_eq!(
            n(None, Magnitude::Int(lit(Some(1 << 63)))).value(),
            NumberValue::Overflow
        );
        assert_eq!(
            n(None, Magnitude::Int(lit(None))).value(),
            NumberValue::Overflow
        );
        assert_eq!(
            n(minus, Magnitude::Inf(Span::empty(0))).value(),
            NumberValue::NegInf
        );
        assert_eq!(
            n(None, Magnitude::Inf(Span::empty(0))).value(),
            NumberValue::PosInf
        );
    }
}
