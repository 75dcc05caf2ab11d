//! The typed, resolved `Domain` / `Problem` model the planner consumes.
//!
//! Everything is stored in dense vectors indexed by typed ids ([`IdVec`]): a
//! [`ComponentType`] owns a contiguous range of [`Value`]s; a [`Component`] instantiates a
//! type and owns one or more [`Timeline`]s; a timeline's tokens take the values of its
//! component's type. Names survive for messages, spans point into the source text (the
//! domain file for [`Domain`] items, the problem file for [`Problem`] items).
//!
//! Conventions:
//! - times and bounds are [`Bound`](crate::time::Bound)s (explicit `±INF`, finite values within `MAX_FINITE`);
//! - a time-point constraint `Y − X ∈ [l, u]` is a [`TemporalConstraint`] `{from: X, to: Y}`;
//! - parameter constraints are [`ParamConstraint`]s over parameter slots `P`: a value's and
//!   its successor's parameters ([`TransitionParam`]), a synchronization's tokens' parameters
//!   ([`SyncParam`]), or the problem's variables ([`ProblemVarId`]).

use crate::fxhash::FxHashMap;
use smallvec::SmallVec;
use std::fmt;
use std::marker::PhantomData;
use std::ops::{Index, IndexMut};

use serde::{Serialize, Serializer};

use crate::diagnostic::Span;
use crate::relation::{Point, RelationKind};
use crate::time::Interval;

/// A dense typed index.
pub trait Id: Copy + Eq + Ord + std::hash::Hash + fmt::Debug {
    /// The id of position `i` (panics past `u32::MAX`, which no input file can reach since
    /// every item takes at least one byte of a text of at most `u32::MAX` bytes).
    fn from_index(i: usize) -> Self;
    /// The position.
    fn index(self) -> usize;
}

macro_rules! ids {
    ($($(#[$doc:meta])* $name:ident;)*) => {$(
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
        #[serde(transparent)]
        pub struct $name(pub u32);

        impl Id for $name {
            fn from_index(i: usize) -> Self {
                $name(u32::try_from(i).expect("fewer than 2^32 items"))
            }
            fn index(self) -> usize {
                self.0 as usize
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "{}#{}", stringify!($name), self.0)
            }
        }
    )*};
}

ids! {
    /// Index into [`Domain::param_types`].
    ParamTypeId;
    /// Index into [`Domain::symbols`].
    SymbolId;
    /// Index into [`Domain::component_types`].
    ComponentTypeId;
    /// Index into [`Domain::values`].
    ValueId;
    /// Index into [`Domain::components`].
    ComponentId;
    /// Index into [`Domain::timelines`].
    TimelineId;
    /// Index into [`Domain::synchronizations`].
    SyncId;
    /// Index into [`Domain::sync_rules`].
    SyncRuleId;
    /// Index into [`Problem::tokens`].
    ProblemTokenId;
    /// Index into [`Problem::vars`].
    ProblemVarId;
}

/// A vector indexed by a typed id.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IdVec<I, T> {
    items: Vec<T>,
    _id: PhantomData<fn(I) -> I>,
}

impl<I: Id, T> IdVec<I, T> {
    /// An empty vector.
    pub fn new() -> Self {
        IdVec {
            items: Vec::new(),
            _id: PhantomData,
        }
    }
    /// Make room for `additional` more items (one allocation for a known count).
    pub fn reserve(&mut self, additional: usize) {
        self.items.reserve(additional);
    }
    /// Append `item`, returning its id.
    pub fn push(&mut self, item: T) -> I {
        let id = I::from_index(self.items.len());
        self.items.push(item);
        id
    }
    /// Number of items.
    pub fn len(&self) -> usize {
        self.items.len()
    }
    /// Whether there are no items.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }
    /// The item of `id`, if in range.
    pub fn get(&self, id: I) -> Option<&T> {
        self.items.get(id.index())
    }
    /// Items in id order.
    pub fn iter(&self) -> std::slice::Iter<'_, T> {
        self.items.iter()
    }
    /// `(id, item)` pairs in id order.
    pub fn iter_enumerated(&self) -> impl ExactSizeIterator<Item = (I, &T)> + '_ {
        self.items
            .iter()
            .enumerate()
            .map(|(i, t)| (I::from_index(i), t))
    }
    /// All ids in order.
    pub fn ids(&self) -> impl ExactSizeIterator<Item = I> {
        (0..self.items.len()).map(I::from_index)
    }
    /// The items as a slice.
    pub fn as_slice(&self) -> &[T] {
        &self.items
    }
}

impl<I: Id, T> Default for IdVec<I, T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<I: Id, T> Index<I> for IdVec<I, T> {
    type Output = T;
    fn index(&self, id: I) -> &T {
        &self.items[id.index()]
    }
}

impl<I: Id, T> IndexMut<I> for IdVec<I, T> {
    fn index_mut(&mut self, id: I) -> &mut T {
        &mut self.items[id.index()]
    }
}

impl<'a, I: Id, T> IntoIterator for &'a IdVec<I, T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.items.iter()
    }
}

impl<I, T: Serialize> Serialize for IdVec<I, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.items.serialize(s)
    }
}

/// A resolved domain.
#[derive(Clone, Debug, Serialize)]
pub struct Domain {
    /// The name after `DOMAIN`.
    pub name: String,
    /// `TEMPORAL_MODULE name = [origin, horizon], resolution;`.
    pub temporal_module: TemporalModule,
    /// Parameter types, including one implicit numeric type per resource type (its amount).
    pub param_types: IdVec<ParamTypeId, ParamType>,
    /// Enumeration symbols of every enumeration type.
    pub symbols: IdVec<SymbolId, Symbol>,
    /// Component types.
    pub component_types: IdVec<ComponentTypeId, ComponentType>,
    /// Values of every component type (contiguous per type).
    pub values: IdVec<ValueId, Value>,
    /// Components.
    pub components: IdVec<ComponentId, Component>,
    /// Timelines of every component (contiguous per component).
    pub timelines: IdVec<TimelineId, Timeline>,
    /// One synchronization per (trigger timeline, trigger value) that has rules.
    pub synchronizations: IdVec<SyncId, Synchronization>,
    /// Every rule (alternative) of every synchronization.
    pub sync_rules: IdVec<SyncRuleId, SyncRule>,
    /// Span of the `DOMAIN` header.
    pub span: Span,
    #[serde(skip)]
    pub(crate) sync_index: FxHashMap<(TimelineId, ValueId), SyncId>,
    #[serde(skip)]
    pub(crate) names: NameIndex,
}

fn name_hash(name: &str) -> u64 {
    use std::hash::Hasher;
    let mut h = crate::fxhash::FxHasher::default();
    h.write(name.as_bytes());
    h.finish()
}

/// Name lookups of a domain (built by lowering, in step with the vectors).
#[derive(Clone, Debug, Default)]
pub(crate) struct NameIndex {
    pub(crate) component_types: FxHashMap<String, ComponentTypeId>,
    pub(crate) components: FxHashMap<String, ComponentId>,
    /// (component type, Fx hash of a value name) → the values of that type with a name of
    /// that hash (one but for a collision). Keyed by hash so no name is copied.
    pub(crate) values: FxHashMap<(ComponentTypeId, u64), SmallVec<[ValueId; 1]>>,
}

/// The planning horizon and time resolution.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct TemporalModule {
    /// Its name (unused by the planner).
    pub name: String,
    /// First time point of every timeline.
    pub origin: i64,
    /// Last time point of every timeline (`origin <= horizon`, finite).
    pub horizon: i64,
    /// The trailing number (`points` in DDL.3), kept for round trips; no planner uses it.
    pub resolution: i64,
    /// Span of the declaration.
    pub span: Span,
}

/// A parameter type.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ParamType {
    /// Name (`<Type>.amount` for the implicit amount type of a resource type).
    pub name: String,
    /// Numeric range or symbols.
    pub kind: ParamTypeKind,
    /// Span of the declaration.
    pub span: Span,
}

/// What values a parameter type admits.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub enum ParamTypeKind {
    /// Integers in `range` (bounds may be infinite).
    Numeric {
        /// `[lo, hi]`.
        range: Interval,
    },
    /// One of `symbols`, in declaration order.
    Enumeration {
        /// The symbols.
        symbols: Vec<SymbolId>,
    },
}

/// An enumeration symbol.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Symbol {
    /// Its name.
    pub name: String,
    /// The enumeration type declaring it.
    pub ty: ParamTypeId,
    /// Its position in the type's symbol list.
    pub ordinal: u32,
}

/// A component type.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ComponentType {
    /// Name.
    pub name: String,
    /// State variable or resource.
    pub kind: ComponentKind,
    /// Its values (for resources: the implicit `REQUIREMENT`, or `PRODUCTION`/`CONSUMPTION`).
    pub values: Vec<ValueId>,
    /// Span of the name.
    pub span: Span,
}

/// The flavour of a component type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum ComponentKind {
    /// `SingletonStateVariable`: values with parameters.
    SingletonStateVariable,
    /// `SimpleGroundStateVariable`: values without parameters.
    SimpleGroundStateVariable,
    /// `RenewableResource (capacity)`: levels `[0, capacity]`, initially `capacity`.
    RenewableResource {
        /// The capacity.
        capacity: i64,
    },
    /// `ConsumableResource (min, max[, initial])`: levels `[min, max]`, initially `initial`
    /// (`max` when not given).
    ConsumableResource {
        /// Minimum level.
        min: i64,
        /// Maximum level.
        max: i64,
        /// Initial level, when given.
        initial: Option<i64>,
    },
}

impl ComponentKind {
    /// Whether this is a resource (a renewable or a consumable).
    pub fn is_resource(self) -> bool {
        matches!(
            self,
            ComponentKind::RenewableResource { .. } | ComponentKind::ConsumableResource { .. }
        )
    }

    /// A resource's `(min, max, initial)` levels with PLATINUm's defaults resolved, `None`
    /// for a state variable.
    ///
    /// PLATINUm's `DDLv3Compiler.addDiscreteResource` makes a renewable of capacity `c` a
    /// resource of levels `[0, c]` starting at `c`; `addReservoirResource` starts a
    /// two-number consumable `(min, max)` at `max` (every version up to 2021-01) and takes a
    /// three-number one's third number as its initial level (`getInitCapacity`, 2021-03 on).
    pub fn resource_levels(self) -> Option<(i64, i64, i64)> {
        match self {
            ComponentKind::RenewableResource { capacity } => Some((0, capacity, capacity)),
            ComponentKind::ConsumableResource { min, max, initial } => {
                Some((min, max, initial.unwrap_or(max)))
            }
            ComponentKind::SingletonStateVariable | ComponentKind::SimpleGroundStateVariable => {
                None
            }
        }
    }
}

/// Who decides a value's duration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Controllability {
    /// The plan chooses the duration within its bounds.
    Controllable,
    /// Nature chooses the duration within its bounds (contingent): `<u>`, a leading `_`, or
    /// a bounded activity of a `trex_external` timeline (see [`ControllabilitySource`]).
    Uncontrollable,
}

/// Why a value has its [`Controllability`]: the first of these that applies decides.
///
/// 1. a `<u>` / `<c>` marker on its `VALUE` head;
/// 2. a leading `_` in its name (PLATINUm's convention: uncontrollable);
/// 3. a `trex_external` tag on a timeline of its type, when its maximum duration is finite
///    (an activity whose end the functional layer reports; one without an upper bound is a
///    state the controller leaves by commanding its successor, so it stays controllable);
/// 4. otherwise controllable.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub enum ControllabilitySource {
    /// No marker, prefix or tag applies: the plan decides.
    Default,
    /// The name starts with `_`.
    Prefix,
    /// `<u>` or `<c>` on the `VALUE` head (this span).
    Marker(Span),
    /// A tag (`trex_external`) of this timeline, whose type declares the value.
    Tag {
        /// The tag as written.
        tag: String,
        /// The first timeline so tagged.
        timeline: TimelineId,
        /// Span of the tag.
        span: Span,
    },
}

impl ControllabilitySource {
    /// A short account: `default`, `prefix _`, `marker <u>`, `tag trex_external on C.tl`.
    pub fn describe(&self, domain: &Domain, c: Controllability) -> String {
        match self {
            ControllabilitySource::Default => "default".to_string(),
            ControllabilitySource::Prefix => "prefix `_`".to_string(),
            ControllabilitySource::Marker(_) => match c {
                Controllability::Uncontrollable => "marker `<u>`".to_string(),
                Controllability::Controllable => "marker `<c>`".to_string(),
            },
            ControllabilitySource::Tag { tag, timeline, .. } => {
                format!("tag `{tag}` on {}", domain.timeline_name(*timeline))
            }
        }
    }
}

/// A value (state) of a component type.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Value {
    /// Name, as declared (including a leading `_`).
    pub name: String,
    /// The type declaring it.
    pub component_type: ComponentTypeId,
    /// Parameter types, in order.
    pub params: Vec<ParamTypeId>,
    /// Controllable or contingent duration.
    pub controllability: Controllability,
    /// Why it has that controllability.
    pub controllability_source: ControllabilitySource,
    /// `[dmin, dmax]`: finite, non-negative `dmin`; `dmax` finite or `+INF`.
    pub duration: Interval,
    /// Allowed successors (the `MEETS` block), in source order.
    pub transitions: Vec<Transition>,
    /// Whether a `VALUE` block defines it (otherwise: default duration, no successors).
    pub defined: bool,
    /// Span of the declaration in the type header.
    pub span: Span,
    /// Span of the `VALUE` block's head, when defined.
    pub definition_span: Option<Span>,
}

/// An allowed succession `value MEETS to` with its parameter constraints.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Transition {
    /// The successor value.
    pub to: ValueId,
    /// Constraints between the predecessor's and the successor's parameters.
    pub constraints: Vec<ParamConstraint<TransitionParam>>,
    /// Span of the successor entry.
    pub span: Span,
}

/// A parameter in a transition's constraint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum TransitionParam {
    /// The i-th parameter of the predecessor (the value whose `MEETS` block this is).
    From(u32),
    /// The i-th parameter of the successor.
    To(u32),
}

/// A component: an instance of a component type with its timelines.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Component {
    /// Name.
    pub name: String,
    /// Its type.
    pub ty: ComponentTypeId,
    /// Its timelines.
    pub timelines: Vec<TimelineId>,
    /// Span of the name.
    pub span: Span,
}

/// A timeline of a component.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Timeline {
    /// Name (second part of `Component.timeline`).
    pub name: String,
    /// The owning component.
    pub component: ComponentId,
    /// `FLEXIBLE`, `BOUNDED`, `ESTA_LIGHT`, … as written (the planner treats all alike).
    pub kind: String,
    /// External (tag `uncontrollable` or `external`): the planner never adds tokens; they
    /// come from the problem as observations whose times are nature's.
    pub external: bool,
    /// The tag that makes it external, with its span.
    pub external_tag: Option<(String, Span)>,
    /// Tag `functional`: a goal-level timeline.
    pub functional: bool,
    /// Tag `trex_external` (with its span): a planned timeline whose bounded activities end
    /// when the functional layer says (see [`ControllabilitySource`]).
    pub delegated: Option<Span>,
    /// Every tag as written.
    pub tags: Vec<String>,
    /// Span of the name.
    pub span: Span,
}

/// All rules for one trigger: a token of `value` on `timeline` must satisfy one of them.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Synchronization {
    /// The trigger's timeline.
    pub timeline: TimelineId,
    /// The trigger's value.
    pub value: ValueId,
    /// The alternatives (a disjunction the planner chooses from), in source order.
    pub rules: Vec<SyncRuleId>,
}

/// A token of a synchronization rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum TokenRef {
    /// The triggering token.
    Trigger,
    /// The i-th target of the rule.
    Target(u32),
}

/// A parameter of a token of a synchronization rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct SyncParam {
    /// The token.
    pub token: TokenRef,
    /// The parameter's position in the token's value.
    pub index: u32,
}

/// How a synchronization target is obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum TargetMode {
    /// `<!>`: a new token must be added.
    New,
    /// `<?>`: it must unify with an existing token.
    Unify,
    /// No flag: the planner may do either.
    Either,
}

/// One alternative of a synchronization.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct SyncRule {
    /// The synchronization it belongs to.
    pub sync: SyncId,
    /// Parameter variable names of the trigger, as written in `VALUE V(?p, …)`.
    pub trigger_args: Vec<String>,
    /// Required tokens.
    pub targets: Vec<SyncTarget>,
    /// Relations as written (for display and for tools that prefer Allen form).
    pub relations: Vec<Relation<TokenRef>>,
    /// The relations as time-point constraints over trigger and target end points.
    pub temporal: Vec<TemporalConstraint<TokenRef>>,
    /// Parameter constraints (explicit ones, inline bindings, and the equalities implied by
    /// a variable occurring in several tokens).
    pub params: Vec<ParamConstraint<SyncParam>>,
    /// Span of the `VALUE V(…)` head.
    pub span: Span,
}

/// A required token of a synchronization rule.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct SyncTarget {
    /// Its label.
    pub label: String,
    /// Timeline.
    pub timeline: TimelineId,
    /// Value.
    pub value: ValueId,
    /// New, unify or either.
    pub mode: TargetMode,
    /// Parameter variable names as written.
    pub args: Vec<String>,
    /// Span of the whole target line.
    pub span: Span,
}

/// A relation as written: `from KIND bounds to`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Relation<T> {
    /// The relation keyword.
    pub kind: RelationKind,
    /// Left operand (the trigger when omitted in a synchronization).
    pub from: T,
    /// Right operand.
    pub to: T,
    /// Bounds as written (possibly none).
    pub bounds: Vec<Interval>,
    /// Span of the relation line.
    pub span: Span,
}

/// A time point: the start or end of a token.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Endpoint<T> {
    /// The token.
    pub token: T,
    /// Start or end.
    pub point: Point,
}

/// `to − from ∈ bounds`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct TemporalConstraint<T> {
    /// `X`.
    pub from: Endpoint<T>,
    /// `Y`.
    pub to: Endpoint<T>,
    /// `[l, u]`.
    pub bounds: Interval,
}

pub use crate::ast::CmpOp;

impl CmpOp {
    /// Whether `lhs op rhs` holds.
    pub fn holds(self, lhs: i128, rhs: i128) -> bool {
        match self {
            CmpOp::Eq => lhs == rhs,
            CmpOp::Ne => lhs != rhs,
            CmpOp::Lt => lhs < rhs,
            CmpOp::Le => lhs <= rhs,
            CmpOp::Gt => lhs > rhs,
            CmpOp::Ge => lhs >= rhs,
        }
    }
}

/// A constraint over parameter slots `P`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub enum ParamConstraint<P> {
    /// `Σ coef·var  op  rhs` over numeric parameters; terms are merged per variable, sorted,
    /// and have non-zero coefficients (`?x = 2*?y + 3` is `x − 2·y = 3`).
    Linear {
        /// `(coefficient, variable)` terms (inline up to two: `x = y + c`, `x ≤ c` and the
        /// like are most constraints).
        terms: SmallVec<[(i64, P); 2]>,
        /// The operator.
        op: CmpOp,
        /// The constant right-hand side.
        rhs: i64,
    },
    /// `var = symbol`, `var != symbol`, `var = var`, `var != var` over enumeration parameters.
    Enum {
        /// Left variable.
        lhs: P,
        /// `true` for `=`, `false` for `!=`.
        equal: bool,
        /// A symbol or another variable.
        rhs: EnumOperand<P>,
    },
}

/// The right-hand side of an enumeration constraint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum EnumOperand<P> {
    /// A symbol of the variable's type.
    Symbol(SymbolId),
    /// Another variable of the same type.
    Var(P),
}

impl<P: Copy> ParamConstraint<P> {
    /// Every variable the constraint mentions.
    pub fn vars(&self) -> Vec<P> {
        match self {
            ParamConstraint::Linear { terms, .. } => terms.iter().map(|&(_, p)| p).collect(),
            ParamConstraint::Enum {
                lhs,
                rhs: EnumOperand::Var(r),
                ..
            } => vec![*lhs, *r],
            ParamConstraint::Enum { lhs, .. } => vec![*lhs],
        }
    }
}

/// A concrete parameter value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum ParamValue {
    /// An integer of a numeric type.
    Number(i64),
    /// A symbol of an enumeration type.
    Symbol(SymbolId),
}

impl Domain {
    /// An empty domain named `name` over `temporal_module`.
    pub fn new(name: String, temporal_module: TemporalModule, span: Span) -> Domain {
        Domain {
            name,
            temporal_module,
            param_types: IdVec::new(),
            symbols: IdVec::new(),
            component_types: IdVec::new(),
            values: IdVec::new(),
            components: IdVec::new(),
            timelines: IdVec::new(),
            synchronizations: IdVec::new(),
            sync_rules: IdVec::new(),
            span,
            sync_index: FxHashMap::default(),
            names: NameIndex::default(),
        }
    }

    /// The component type named `name`.
    pub fn component_type_by_name(&self, name: &str) -> Option<ComponentTypeId> {
        self.names.component_types.get(name).copied()
    }

    /// The component named `name`.
    pub fn component_by_name(&self, name: &str) -> Option<ComponentId> {
        self.names.components.get(name).copied()
    }

    /// The value named `name` of component type `ty`.
    pub fn value_by_name(&self, ty: ComponentTypeId, name: &str) -> Option<ValueId> {
        self.names
            .values
            .get(&(ty, name_hash(name)))?
            .iter()
            .copied()
            .find(|&v| self.values[v].name == name)
    }

    /// The timeline `component.timeline`.
    pub fn timeline_by_name(&self, component: &str, timeline: &str) -> Option<TimelineId> {
        let c = &self.components[self.component_by_name(component)?];
        c.timelines
            .iter()
            .copied()
            .find(|&t| self.timelines[t].name == timeline)
    }

    /// Every broken internal invariant (ids out of range, parameter slots past a value's
    /// arity, values on timelines of another type, empty or inverted bounds, …), as messages.
    /// Lowering guarantees none; tests and fuzzing check it.
    pub fn invariant_violations(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut check = |ok: bool, what: &dyn Fn() -> String| {
            if !ok {
                out.push(what());
            }
        };
        let tm = &self.temporal_module;
        check(tm.origin <= tm.horizon, &|| {
            format!("origin {} after horizon {}", tm.origin, tm.horizon)
        });
        for (tid, t) in self.component_types.iter_enumerated() {
            for &v in &t.values {
                check(
                    self.values.get(v).is_some_and(|x| x.component_type == tid),
                    &|| format!("{}: value {v} not of this type", t.name),
                );
            }
        }
        for t in &self.component_types {
            let Some((min, max, initial)) = t.kind.resource_levels() else {
                continue;
            };
            check(min <= initial && initial <= max, &|| {
                format!("{}: initial level {initial} outside [{min}, {max}]", t.name)
            });
            let names: Vec<&str> = t
                .values
                .iter()
                .filter_map(|&v| self.values.get(v))
                .map(|v| v.name.as_str())
                .collect();
            let expected: &[&str] = match t.kind {
                ComponentKind::RenewableResource { .. } => &["REQUIREMENT"],
                _ => &["PRODUCTION", "CONSUMPTION"],
            };
            check(names == expected, &|| {
                format!("{}: resource activities {names:?}", t.name)
            });
            // The amount: one parameter, 0 up to what one activity can move.
            let amount = ParamTypeKind::Numeric {
                range: Interval::finite(0, max - min),
            };
            for v in t.values.iter().filter_map(|&v| self.values.get(v)) {
                let ok = matches!(v.params.as_slice(), [p] if self.param_types.get(*p)
                    .is_some_and(|p| p.kind == amount))
                    && v.controllability == Controllability::Controllable
                    && v.transitions.is_empty();
                check(ok, &|| {
                    format!("{}.{}: not a resource activity", t.name, v.name)
                });
            }
        }
        for (tid, tl) in self.timelines.iter_enumerated() {
            let resource = self
                .components
                .get(tl.component)
                .and_then(|c| self.component_types.get(c.ty))
                .is_some_and(|t| t.kind.is_resource());
            check(
                !resource || (!tl.external && tl.delegated.is_none()),
                &|| format!("timeline {tid}: a resource timeline is external or delegated"),
            );
        }
        let arity = |v: ValueId| self.values.get(v).map_or(0, |x| x.params.len() as u32);
        for (vid, v) in self.values.iter_enumerated() {
            check(
                v.params.iter().all(|&p| self.param_types.get(p).is_some()),
                &|| format!("{}: parameter type out of range", v.name),
            );
            check(
                !v.duration.is_empty() && v.duration.lb >= crate::time::Bound::ZERO,
                &|| format!("{}: bad duration {}", v.name, v.duration),
            );
            for t in &v.transitions {
                let same = self
                    .values
                    .get(t.to)
                    .is_some_and(|w| w.component_type == v.component_type);
                check(same, &|| {
                    format!("{}: successor {} of another type", v.name, t.to)
                });
                for c in &t.constraints {
                    for p in c.vars() {
                        let ok = match p {
                            TransitionParam::From(i) => i < arity(vid),
                            TransitionParam::To(i) => i < arity(t.to),
                        };
                        check(ok, &|| {
                            format!("{}: constraint slot {p:?} past arity", v.name)
                        });
                    }
                }
            }
        }
        for (cid, c) in self.components.iter_enumerated() {
            check(self.component_types.get(c.ty).is_some(), &|| {
                format!("{}: type out of range", c.name)
            });
            for &t in &c.timelines {
                check(
                    self.timelines.get(t).is_some_and(|x| x.component == cid),
                    &|| format!("{}: timeline {t} not its own", c.name),
                );
            }
        }
        for (sid, s) in self.synchronizations.iter_enumerated() {
            let on_timeline = |tl: TimelineId, v: ValueId| {
                self.timelines.get(tl).is_some() && self.timeline_values(tl).contains(&v)
            };
            check(on_timeline(s.timeline, s.value), &|| {
                format!("{sid}: trigger value not on its timeline")
            });
            check(
                self.synchronization(s.timeline, s.value) == Some(sid),
                &|| format!("{sid}: not indexed"),
            );
            for &r in &s.rules {
                let Some(rule) = self.sync_rules.get(r) else {
                    check(false, &|| format!("{sid}: rule {r} out of range"));
                    continue;
                };
                check(rule.sync == sid, &|| {
                    format!("{r}: belongs to another synchronization")
                });
                let token_arity = |t: TokenRef| match t {
                    TokenRef::Trigger => Some(arity(s.value)),
                    TokenRef::Target(i) => rule.targets.get(i as usize).map(|x| arity(x.value)),
                };
                for t in &rule.targets {
                    check(on_timeline(t.timeline, t.value), &|| {
                        format!("{r}: target {} value not on its timeline", t.label)
                    });
                }
                for c in &rule.temporal {
                    let ok = token_arity(c.from.token).is_some()
                        && token_arity(c.to.token).is_some()
                        && !c.bounds.is_empty();
                    check(ok, &|| format!("{r}: bad temporal constraint {c:?}"));
                }
                for c in &rule.params {
                    for p in c.vars() {
                        check(token_arity(p.token).is_some_and(|a| p.index < a), &|| {
                            format!("{r}: parameter slot {p:?} out of range")
                        });
                    }
                }
            }
        }
        out
    }

    /// Register a component type (and its values) in the vectors and the name index.
    pub(crate) fn push_component_type(&mut self, t: ComponentType) -> ComponentTypeId {
        let id = ComponentTypeId::from_index(self.component_types.len());
        self.names.values.reserve(t.values.len());
        for &v in &t.values {
            let key = (id, name_hash(&self.values[v].name));
            self.names.values.entry(key).or_default().push(v);
        }
        self.names.component_types.insert(t.name.clone(), id);
        self.component_types.push(t)
    }

    /// Register a component in the vectors and the name index.
    pub(crate) fn push_component(&mut self, c: Component) -> ComponentId {
        self.names.components.insert(
            c.name.clone(),
            ComponentId::from_index(self.components.len()),
        );
        self.components.push(c)
    }

    /// The synchronization triggered by `value` on `timeline`, if any.
    pub fn synchronization(&self, timeline: TimelineId, value: ValueId) -> Option<SyncId> {
        self.sync_index.get(&(timeline, value)).copied()
    }

    /// The component type of a timeline.
    pub fn timeline_type(&self, timeline: TimelineId) -> ComponentTypeId {
        self.components[self.timelines[timeline].component].ty
    }

    /// The values a token on `timeline` may take.
    pub fn timeline_values(&self, timeline: TimelineId) -> &[ValueId] {
        &self.component_types[self.timeline_type(timeline)].values
    }

    /// `Component.timeline`, for messages.
    pub fn timeline_name(&self, timeline: TimelineId) -> String {
        let t = &self.timelines[timeline];
        format!("{}.{}", self.components[t.component].name, t.name)
    }

    /// Whether the domain declares a resource component type.
    pub fn uses_resources(&self) -> bool {
        self.component_types.iter().any(|t| t.kind.is_resource())
    }

    /// Number of transitions over all values.
    pub fn transition_count(&self) -> usize {
        self.values.iter().map(|v| v.transitions.len()).sum()
    }

    pub(crate) fn index_synchronization(&mut self, timeline: TimelineId, value: ValueId) -> SyncId {
        if let Some(&id) = self.sync_index.get(&(timeline, value)) {
            return id;
        }
        let id = self.synchronizations.push(Synchronization {
            timeline,
            value,
            rules: Vec::new(),
        });
        self.sync_index.insert((timeline, value), id);
        id
    }
}

/// A resolved problem.
#[derive(Clone, Debug, Serialize)]
pub struct Problem {
    /// The name after `PROBLEM`.
    pub name: String,
    /// The domain name it names (equal to [`Domain::name`] once lowered).
    pub domain: String,
    /// The domain's origin.
    pub origin: i64,
    /// The domain's horizon.
    pub horizon: i64,
    /// Facts, goals and observations, in source order.
    pub tokens: IdVec<ProblemTokenId, ProblemToken>,
    /// The problem's parameter variables (global to the problem).
    pub vars: IdVec<ProblemVarId, ProblemVar>,
    /// Parameter constraints other than simple bindings (bindings are in [`ProblemVar::binding`]).
    pub constraints: Vec<ParamConstraint<ProblemVarId>>,
    /// Relations between problem tokens, as written.
    pub relations: Vec<Relation<ProblemTokenId>>,
    /// The same relations as time-point constraints.
    pub temporal: Vec<TemporalConstraint<ProblemTokenId>>,
    /// Span of the `PROBLEM` header.
    pub span: Span,
}

/// The role of a problem token.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum TokenKind {
    /// An initial or known token the plan must contain as given.
    Fact,
    /// A token the plan must achieve.
    Goal,
    /// A fact or goal on an external timeline: nature's token, within the given windows.
    Observation,
}

/// A fact, goal or observation.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ProblemToken {
    /// Label.
    pub label: String,
    /// Fact, goal or observation.
    pub kind: TokenKind,
    /// Timeline.
    pub timeline: TimelineId,
    /// Value.
    pub value: ValueId,
    /// One variable per parameter of the value.
    pub args: Vec<ProblemVarId>,
    /// `<!>` / `<?>` flags (goals: new token or unify); `Either` without flag.
    pub mode: TargetMode,
    /// `AT [start] [end] [duration]`; defaults `[origin, horizon]`, `[origin, horizon]`,
    /// `[0, +INF]` when `AT` is omitted.
    pub window: Window,
    /// Span of the whole token line.
    pub span: Span,
}

/// Time windows of a problem token.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Window {
    /// Start window.
    pub start: Interval,
    /// End window.
    pub end: Interval,
    /// Duration window.
    pub duration: Interval,
}

/// A problem parameter variable.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ProblemVar {
    /// Name (without `?`); anonymous variables are named `_<n>`.
    pub name: String,
    /// Its type (from the first parameter position it occupies).
    pub ty: ParamTypeId,
    /// Its value, when bound (`?x = 3;` or inline `V(?x = 3)`).
    pub binding: Option<ParamValue>,
    /// Span of its first occurrence.
    pub span: Span,
}

impl Problem {
    /// Every broken invariant of the problem against `domain` (see
    /// [`Domain::invariant_violations`]).
    pub fn invariant_violations(&self, domain: &Domain) -> Vec<String> {
        let mut out = Vec::new();
        for t in &self.tokens {
            let on = domain.timelines.get(t.timeline).is_some()
                && domain.timeline_values(t.timeline).contains(&t.value);
            if !on {
                out.push(format!("{}: value not on its timeline", t.label));
                continue;
            }
            let v = &domain.values[t.value];
            if t.args.len() != v.params.len() || t.args.iter().any(|&a| self.vars.get(a).is_none())
            {
                out.push(format!("{}: arguments do not match the value", t.label));
            }
            let w = &t.window;
            if w.start.is_empty() || w.end.is_empty() || w.duration.is_empty() {
                out.push(format!("{}: empty window", t.label));
            }
            if (t.kind == TokenKind::Observation) != domain.timelines[t.timeline].external {
                out.push(format!(
                    "{}: observation iff on an external timeline",
                    t.label
                ));
            }
        }
        for c in &self.temporal {
            if self.tokens.get(c.from.token).is_none()
                || self.tokens.get(c.to.token).is_none()
                || c.bounds.is_empty()
            {
                out.push(format!("bad temporal constraint {c:?}"));
            }
        }
        for c in &self.constraints {
            if c.vars().iter().any(|&v| self.vars.get(v).is_none()) {
                out.push(format!("constraint over unknown variable {c:?}"));
            }
        }
        out
    }

    /// Tokens of a given kind.
    pub fn tokens_of(
        &self,
        kind: TokenKind,
    ) -> impl Iterator<Item = (ProblemTokenId, &ProblemToken)> + '_ {
        self.tokens
            .iter_enumerated()
            .filter(move |(_, t)| t.kind == kind)
    }
}

#[cfg(test)]
mod tests {
    use super::ComponentKind;

    #[test]
    fn resource_levels_resolve_platinum_defaults() {
        assert_eq!(
            ComponentKind::RenewableResource { capacity: 10 }.resource_levels(),
            Some((0, 10, 10))
        );
        let two = ComponentKind::ConsumableResource {
            min: 2,
            max: 30,
            initial: None,
        };
        assert_eq!(two.resource_levels(), Some((2, 30, 30)));
        let three = ComponentKind::ConsumableResource {
            min: 0,
            max: 30,
            initial: Some(5),
        };
        assert_eq!(three.resource_levels(), Some((0, 30, 5)));
        assert_eq!(
            ComponentKind::SingletonStateVariable.resource_levels(),
            None
        );
    }
}
