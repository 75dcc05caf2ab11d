//! Mutations of valid plans: the planner's `validate_mutations` test names them one by one,
//! keen's `game_rejects_invalid` property test draws them (it includes this file by
//! `#[path]`). Each mutation edits the plan's own data (network, values, parameters); the
//! stored windows, which are derived from the network, are recomputed by the caller.
#![allow(dead_code)]

use domain_lang::model::{ComponentTypeId, Domain, ParamTypeKind, ValueId};
use planner::plan::{
    ContingentLink, Controllability, ParamValue, Plan, RequirementLink, TimePointId, TokenId,
    TokenRole,
};
use planner::time::{Bound, Interval};

/// The first token of `value`: (timeline index, token index).
pub fn find(plan: &Plan, value: &str) -> (usize, usize) {
    for (ti, tl) in plan.timelines.iter().enumerate() {
        if let Some(k) = tl.tokens.iter().position(|t| t.value == value) {
            return (ti, k);
        }
    }
    panic!("no {value}")
}

/// The contingent link that ends the first `value` token.
pub fn contingent_of<'a>(plan: &'a mut Plan, value: &str) -> &'a mut ContingentLink {
    let (ti, k) = find(plan, value);
    let end = plan.timelines[ti].tokens[k].end;
    plan.network
        .contingents
        .iter_mut()
        .find(|l| l.contingent == end)
        .unwrap()
}

/// Renumber token ids densely after removing tokens (relations, which name them, go).
pub fn renumber(plan: &mut Plan) {
    let mut i = 0;
    for tl in &mut plan.timelines {
        for t in &mut tl.tokens {
            t.id = TokenId(i);
            i += 1;
        }
    }
    plan.relations.clear();
}

/// One edit of a valid plan. Indices are taken modulo what the plan has, so every draw names
/// some target; `by` is at least 1.
#[derive(Clone, Copy, Debug)]
pub enum Mutation {
    /// Token `tok` (with `last`: the last token of timeline `tok`) lasts `by` beyond its
    /// value's duration bounds: above the upper bound when it is finite, else below the lower
    /// one (a controllable token by a requirement, an uncontrollable one by its link).
    DurationOutside { tok: usize, last: bool, by: i64 },
    /// Tokens `k` and `k + 1` of timeline `tl` exchange values and parameters (a `MEETS`
    /// succession breaks unless both orders are allowed).
    SwapValues { tl: usize, k: usize },
    /// Token `tok` holds the `with`-th other value of its type that takes as many parameters.
    ReplaceValue { tok: usize, with: usize },
    /// Requirement `link`'s bounds move by `lb` and `ub` (finite bounds only).
    ShiftRequirement { link: usize, lb: i64, ub: i64 },
    /// Requirement `link` is dropped.
    RemoveRequirement { link: usize },
    /// Contingent `link`'s bounds move by `lb` and `ub`: widened or narrowed.
    ContingentBounds { link: usize, lb: i64, ub: i64 },
    /// Parameter `param` of the `tok`-th token that has parameters changes: an integer by
    /// `by`, a symbol to another one of its type.
    Parameter { tok: usize, param: usize, by: i64 },
    /// The requirement that holds fact or goal `tok`'s start (with `end`: its end) in its
    /// window from the origin moves `by` past the window's finite bound.
    WindowBroken { tok: usize, end: bool, by: i64 },
}

impl Mutation {
    /// The mutation's kind, for counting.
    pub fn class(&self) -> &'static str {
        match self {
            Mutation::DurationOutside { last: false, .. } => "duration outside bounds",
            Mutation::DurationOutside { last: true, .. } => "last token's duration outside bounds",
            Mutation::SwapValues { .. } => "swapped values",
            Mutation::ReplaceValue { .. } => "replaced value",
            Mutation::ShiftRequirement { .. } => "shifted requirement",
            Mutation::RemoveRequirement { .. } => "removed requirement",
            Mutation::ContingentBounds { .. } => "contingent bounds changed",
            Mutation::Parameter { .. } => "changed parameter",
            Mutation::WindowBroken { .. } => "fact/goal window broken",
        }
    }

    /// Applies the mutation; `None` when it cannot apply to this plan (no finite bound to
    /// break, no other value, …), else what it did.
    pub fn apply(&self, domain: &Domain, plan: &mut Plan) -> Option<String> {
        let ntok = plan.tokens().count();
        match *self {
            Mutation::DurationOutside { tok, last, by } => {
                let (ti, k) = if last {
                    let ti = tok % plan.timelines.len();
                    (ti, plan.timelines[ti].tokens.len().checked_sub(1)?)
                } else {
                    plan.locate(TokenId((tok % ntok.max(1)) as u32))?
                };
                let t = plan.timelines[ti].tokens[k].clone();
                let v = value_of(domain, plan, ti, &t.value)?;
                let bounds = domain.values[v].duration;
                let outside = match (bounds.ub, bounds.lb) {
                    (Bound::Finite(u), _) => u + by,
                    (_, Bound::Finite(l)) if l - by >= 0 => l - by,
                    (_, Bound::Finite(l)) if l > 0 => 0,
                    _ => return None,
                };
                let what = format!("{} #{} lasts {outside}, outside {bounds}", t.value, t.id.0);
                if let Some(c) = plan
                    .network
                    .contingents
                    .iter_mut()
                    .find(|c| c.contingent == t.end)
                {
                    // Nature may now take `outside` too.
                    c.bounds = if Bound::Finite(outside) > bounds.ub {
                        Interval::new(c.bounds.lb, Bound::Finite(outside))
                    } else {
                        Interval::new(Bound::Finite(outside), c.bounds.ub)
                    };
                } else {
                    let ends = [t.start, t.end];
                    plan.network
                        .requirements
                        .retain(|r| !(ends.contains(&r.from) && ends.contains(&r.to)));
                    plan.network.requirements.push(RequirementLink {
                        from: t.start,
                        to: t.end,
                        bounds: Interval::finite(outside, outside),
                    });
                }
                Some(what)
            }
            Mutation::SwapValues { tl, k } => {
                let ti = tl % plan.timelines.len();
                let n = plan.timelines[ti].tokens.len();
                if n < 2 {
                    return None;
                }
                let k = k % (n - 1);
                let toks = &mut plan.timelines[ti].tokens;
                let (a, b) = (toks[k].clone(), toks[k + 1].clone());
                if a.value == b.value {
                    return None;
                }
                for (t, from) in [(k, &b), (k + 1, &a)] {
                    toks[t].value = from.value.clone();
                    toks[t].parameters = from.parameters.clone();
                    toks[t].controllability = from.controllability;
                }
                Some(format!(
                    "swapped {} #{} and {} #{}",
                    a.value, a.id.0, b.value, b.id.0
                ))
            }
            Mutation::ReplaceValue { tok, with } => {
                let (ti, k) = plan.locate(TokenId((tok % ntok.max(1)) as u32))?;
                let t = plan.timelines[ti].tokens[k].clone();
                let v = value_of(domain, plan, ti, &t.value)?;
                let ty = domain.values[v].component_type;
                let others: Vec<ValueId> = domain.component_types[ty]
                    .values
                    .iter()
                    .copied()
                    .filter(|&o| {
                        o != v && domain.values[o].params.len() == domain.values[v].params.len()
                    })
                    .collect();
                if others.is_empty() {
                    return None;
                }
                let o = &domain.values[others[with % others.len()]];
                let t = &mut plan.timelines[ti].tokens[k];
                let what = format!("{} #{} holds {} instead", t.value, t.id.0, o.name);
                t.value = o.name.clone();
                // Controllability follows the value; the contingent links stay as they were.
                if o.controllability == domain_lang::model::Controllability::Uncontrollable {
                    t.controllability = Controllability::Uncontrollable;
                }
                Some(what)
            }
            Mutation::ShiftRequirement { link, lb, ub } => {
                let n = plan.network.requirements.len();
                let r = plan.network.requirements.get_mut(link % n.max(1))?;
                let old = r.bounds;
                r.bounds = shifted(old, lb, ub, i64::MIN);
                if r.bounds == old || r.bounds.is_empty() {
                    return None;
                }
                Some(format!(
                    "requirement t{} -> t{} {old} becomes {}",
                    r.from.0, r.to.0, r.bounds
                ))
            }
            Mutation::RemoveRequirement { link } => {
                let n = plan.network.requirements.len();
                if n == 0 {
                    return None;
                }
                let r = plan.network.requirements.remove(link % n);
                Some(format!("removed t{} -> t{} {}", r.from.0, r.to.0, r.bounds))
            }
            Mutation::ContingentBounds { link, lb, ub } => {
                let n = plan.network.contingents.len();
                let c = plan.network.contingents.get_mut(link % n.max(1))?;
                let old = c.bounds;
                // Nature's durations stay non-negative.
                c.bounds = shifted(old, lb, ub, 0);
                if c.bounds == old || c.bounds.is_empty() {
                    return None;
                }
                Some(format!(
                    "contingent t{} -> t{} {old} becomes {}",
                    c.activation.0, c.contingent.0, c.bounds
                ))
            }
            Mutation::Parameter { tok, param, by } => {
                let with_params: Vec<(usize, usize)> = plan
                    .timelines
                    .iter()
                    .enumerate()
                    .flat_map(|(ti, tl)| {
                        tl.tokens
                            .iter()
                            .enumerate()
                            .filter(|(_, t)| !t.parameters.is_empty())
                            .map(move |(k, _)| (ti, k))
                    })
                    .collect();
                if with_params.is_empty() {
                    return None;
                }
                let (ti, k) = with_params[tok % with_params.len()];
                let t = plan.timelines[ti].tokens[k].clone();
                let i = param % t.parameters.len();
                let v = value_of(domain, plan, ti, &t.value)?;
                let ty = &domain.param_types[domain.values[v].params[i]];
                let new = match (&t.parameters[i], &ty.kind) {
                    (ParamValue::Int(x), _) => ParamValue::Int(x + by),
                    (ParamValue::Sym(s), ParamTypeKind::Enumeration { symbols }) => {
                        let others: Vec<&str> = symbols
                            .iter()
                            .map(|&sy| domain.symbols[sy].name.as_str())
                            .filter(|n| n != s)
                            .collect();
                        if others.is_empty() {
                            return None;
                        }
                        ParamValue::Sym(others[by as usize % others.len()].to_string())
                    }
                    _ => return None,
                };
                let what = format!(
                    "parameter {i} of {} #{}: {} becomes {new}",
                    t.value, t.id.0, t.parameters[i]
                );
                plan.timelines[ti].tokens[k].parameters[i] = new;
                Some(what)
            }
            Mutation::WindowBroken { tok, end, by } => {
                let held: Vec<(usize, usize)> = plan
                    .timelines
                    .iter()
                    .enumerate()
                    .flat_map(|(ti, tl)| {
                        tl.tokens
                            .iter()
                            .enumerate()
                            .filter(|(_, t)| matches!(t.role, TokenRole::Fact | TokenRole::Goal))
                            .map(move |(k, _)| (ti, k))
                    })
                    .collect();
                if held.is_empty() {
                    return None;
                }
                let (ti, k) = held[tok % held.len()];
                let t = plan.timelines[ti].tokens[k].clone();
                let point = if end { t.end } else { t.start };
                let r = plan
                    .network
                    .requirements
                    .iter_mut()
                    .find(|r| r.from == TimePointId::ORIGIN && r.to == point)?;
                let old = r.bounds;
                let at = match (old.ub, old.lb) {
                    (Bound::Finite(u), _) => u + by,
                    (_, Bound::Finite(l)) => l - by,
                    _ => return None,
                };
                r.bounds = Interval::finite(at, at);
                Some(format!(
                    "{} of {} #{} pinned at {at}, outside {old}",
                    if end { "end" } else { "start" },
                    t.value,
                    t.id.0
                ))
            }
        }
    }
}

/// The domain value of a token of plan timeline `ti` named `name`.
pub fn value_of(domain: &Domain, plan: &Plan, ti: usize, name: &str) -> Option<ValueId> {
    let c = domain.component_by_name(&plan.timelines[ti].component)?;
    let ty: ComponentTypeId = domain.components[c].ty;
    domain.value_by_name(ty, name)
}

/// `iv` with its finite bounds moved by `lb` and `ub`, none below `floor`.
fn shifted(iv: Interval, lb: i64, ub: i64, floor: i64) -> Interval {
    let mv = |b: Bound, d: i64| match b {
        Bound::Finite(v) => Bound::Finite((v + d).max(floor)),
        other => other,
    };
    Interval::new(mv(iv.lb, lb), mv(iv.ub, ub))
}
