//! Parameter variables over finite domains, with bounds propagation.
//!
//! Numeric variables keep an interval `[lo, hi]`; enumeration variables a set of symbols (a
//! sorted vector of symbol ids). Constraints are the model's [`ParamConstraint`]s over
//! [`VarId`]s. Propagation runs to a fixpoint: linear constraints by interval reasoning on
//! each term (exact for the equalities and comparisons of two variables that domains use),
//! `!=` once one side is fixed, enumeration (in)equalities by set filtering. The store is a
//! plain value: the search clones it at each branch, so no undo is needed.

use domain_lang::model::{
    CmpOp, Domain, EnumOperand, ParamConstraint, ParamTypeId, ParamTypeKind, ParamValue, SymbolId,
};
use domain_lang::time::Bound;
use std::rc::Rc;

/// A parameter variable of the plan database.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct VarId(pub u32);

/// The values a variable may still take.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Dom {
    /// Integers in `[lo, hi]` (i128 so that sums of terms never overflow).
    Int {
        /// Least value.
        lo: i128,
        /// Greatest value.
        hi: i128,
    },
    /// Symbols, sorted.
    Sym(Vec<SymbolId>),
}

impl Dom {
    fn is_empty(&self) -> bool {
        match self {
            Dom::Int { lo, hi } => lo > hi,
            Dom::Sym(s) => s.is_empty(),
        }
    }

    /// The single value, when the domain has one.
    pub fn value(&self) -> Option<ParamValue> {
        match self {
            Dom::Int { lo, hi } if lo == hi => i64::try_from(*lo).ok().map(ParamValue::Number),
            Dom::Sym(s) if s.len() == 1 => Some(ParamValue::Symbol(s[0])),
            _ => None,
        }
    }
}

/// Domains and constraints.
#[derive(Clone, Debug, Default)]
pub struct Params {
    doms: Vec<Dom>,
    /// Shared with the clones of this store (constraints are never changed once posted).
    cons: Vec<Rc<ParamConstraint<VarId>>>,
    /// Per variable: the constraints mentioning it.
    /// Copy on write: a clone shares the lists until one of them grows.
    watch: Vec<Rc<Vec<u32>>>,
}

/// Propagation found an empty domain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Wipeout;

/// Integers of a numeric type beyond this magnitude are clamped: no DDL.3 file uses them, and
/// the clamp keeps every sum exact in i128.
const CLAMP: i128 = 1 << 62;

impl Params {
    /// A new variable over the full domain of `ty`.
    pub fn new_var(&mut self, domain: &Domain, ty: ParamTypeId) -> VarId {
        let dom = match &domain.param_types[ty].kind {
            ParamTypeKind::Numeric { range } => {
                let b = |x: Bound, inf: i128| match x {
                    Bound::Finite(v) => v as i128,
                    _ => inf,
                };
                Dom::Int {
                    lo: b(range.lb, -CLAMP),
                    hi: b(range.ub, CLAMP),
                }
            }
            ParamTypeKind::Enumeration { symbols } => {
                let mut s = symbols.clone();
                s.sort();
                Dom::Sym(s)
            }
        };
        self.doms.push(dom);
        self.watch.push(Rc::default());
        VarId(self.doms.len() as u32 - 1)
    }

    /// The current domain of `v`.
    pub fn dom(&self, v: VarId) -> &Dom {
        &self.doms[v.0 as usize]
    }

    /// Restrict `v` to one value and propagate.
    pub fn assign(&mut self, v: VarId, val: ParamValue) -> Result<(), Wipeout> {
        let d = &mut self.doms[v.0 as usize];
        match (d, val) {
            (Dom::Int { lo, hi }, ParamValue::Number(x)) => {
                let x = x as i128;
                if x < *lo || x > *hi {
                    return Err(Wipeout);
                }
                *lo = x;
                *hi = x;
            }
            (Dom::Sym(s), ParamValue::Symbol(x)) => {
                if !s.contains(&x) {
                    return Err(Wipeout);
                }
                *s = vec![x];
            }
            _ => return Err(Wipeout),
        }
        self.propagate_from(&[v])
    }

    /// Post a constraint and propagate.
    pub fn post(&mut self, c: ParamConstraint<VarId>) -> Result<(), Wipeout> {
        let idx = self.cons.len() as u32;
        let vars = c.vars();
        for &v in &vars {
            if !self.watch[v.0 as usize].contains(&idx) {
                Rc::make_mut(&mut self.watch[v.0 as usize]).push(idx);
            }
        }
        self.cons.push(Rc::new(c));
        self.run(vec![idx])
    }

    /// Whether `c` alone has no solution over the current domains, so that posting it would
    /// surely wipe out (a cheap test before a branch is cloned; `false` proves nothing).
    pub fn refutes(&self, c: &ParamConstraint<VarId>) -> bool {
        match c {
            ParamConstraint::Linear { terms, op, rhs } => {
                let (mut smin, mut smax) = (0i128, 0i128);
                for &(k, v) in terms {
                    let Dom::Int { lo, hi } = self.doms[v.0 as usize] else {
                        return true;
                    };
                    let (a, b) = (k as i128 * lo, k as i128 * hi);
                    smin += a.min(b);
                    smax += a.max(b);
                }
                let rhs = *rhs as i128;
                match op {
                    CmpOp::Eq => rhs < smin || rhs > smax,
                    CmpOp::Le => smin > rhs,
                    CmpOp::Lt => smin >= rhs,
                    CmpOp::Ge => smax < rhs,
                    CmpOp::Gt => smax <= rhs,
                    CmpOp::Ne => smin == smax && smin == rhs,
                }
            }
            &ParamConstraint::Enum { lhs, equal, rhs } => {
                let Dom::Sym(mine) = &self.doms[lhs.0 as usize] else {
                    return true;
                };
                let other: &[SymbolId] = match &rhs {
                    EnumOperand::Symbol(s) => std::slice::from_ref(s),
                    EnumOperand::Var(r) => match &self.doms[r.0 as usize] {
                        Dom::Sym(s) => s,
                        Dom::Int { .. } => return true,
                    },
                };
                if equal {
                    !mine.iter().any(|x| other.contains(x))
                } else {
                    mine.len() == 1 && other.len() == 1 && mine[0] == other[0]
                }
            }
        }
    }

    /// `a = b`, for two variables of the same type.
    pub fn equate(&mut self, a: VarId, b: VarId) -> Result<(), Wipeout> {
        if a == b {
            return Ok(());
        }
        let c = match (self.dom(a), self.dom(b)) {
            (Dom::Int { .. }, Dom::Int { .. }) => ParamConstraint::Linear {
                terms: vec![(1, a), (-1, b)].into(),
                op: CmpOp::Eq,
                rhs: 0,
            },
            (Dom::Sym(_), Dom::Sym(_)) => ParamConstraint::Enum {
                lhs: a,
                equal: true,
                rhs: EnumOperand::Var(b),
            },
            _ => return Err(Wipeout),
        };
        self.post(c)
    }

    fn propagate_from(&mut self, vars: &[VarId]) -> Result<(), Wipeout> {
        let mut q = Vec::new();
        for v in vars {
            q.extend(self.watch[v.0 as usize].iter().copied());
        }
        self.run(q)
    }

    fn run(&mut self, mut queue: Vec<u32>) -> Result<(), Wipeout> {
        let mut queued = vec![false; self.cons.len()];
        for &c in &queue {
            queued[c as usize] = true;
        }
        while let Some(ci) = queue.pop() {
            queued[ci as usize] = false;
            let changed = self.revise(ci as usize)?;
            for v in changed {
                for &c in self.watch[v.0 as usize].iter() {
                    if c != ci && !queued[c as usize] {
                        queued[c as usize] = true;
                        queue.push(c);
                    }
                }
            }
        }
        Ok(())
    }

    /// Narrow the domains of one constraint's variables; returns the variables that changed.
    fn revise(&mut self, ci: usize) -> Result<Vec<VarId>, Wipeout> {
        let mut changed = Vec::new();
        let c = Rc::clone(&self.cons[ci]);
        match &*c {
            ParamConstraint::Linear { terms, op, rhs } => {
                let rhs = *rhs as i128;
                // Bounds of each term k·x.
                let tb = |d: &Dom, k: i64| -> Result<(i128, i128), Wipeout> {
                    match d {
                        Dom::Int { lo, hi } => {
                            let (a, b) = (k as i128 * lo, k as i128 * hi);
                            Ok((a.min(b), a.max(b)))
                        }
                        Dom::Sym(_) => Err(Wipeout),
                    }
                };
                let bounds: Vec<(i128, i128)> = terms
                    .iter()
                    .map(|&(k, v)| tb(&self.doms[v.0 as usize], k))
                    .collect::<Result<_, _>>()?;
                let (smin, smax) = bounds
                    .iter()
                    .fold((0i128, 0i128), |(a, b), &(l, h)| (a + l, b + h));
                // sum ∈ [need_lo, need_hi] by the operator.
                let (need_lo, need_hi) = match op {
                    CmpOp::Eq => (rhs, rhs),
                    CmpOp::Le => (i128::MIN / 4, rhs),
                    CmpOp::Lt => (i128::MIN / 4, rhs - 1),
                    CmpOp::Ge => (rhs, i128::MAX / 4),
                    CmpOp::Gt => (rhs + 1, i128::MAX / 4),
                    CmpOp::Ne => {
                        if smin == smax && smin == rhs {
                            return Err(Wipeout);
                        }
                        // Prune only when all but one term are fixed and the free one is at a bound.
                        let free: Vec<usize> = (0..terms.len())
                            .filter(|&i| bounds[i].0 != bounds[i].1)
                            .collect();
                        if let [i] = free[..] {
                            let (k, v) = terms[i];
                            let rest: i128 = (0..terms.len())
                                .filter(|&j| j != i)
                                .map(|j| bounds[j].0)
                                .sum();
                            let target = rhs - rest;
                            if target % k as i128 == 0 {
                                let x = target / k as i128;
                                if let Dom::Int { lo, hi } = &mut self.doms[v.0 as usize] {
                                    if *lo == x {
                                        *lo += 1;
                                        changed.push(v);
                                    } else if *hi == x {
                                        *hi -= 1;
                                        changed.push(v);
                                    }
                                    if lo > hi {
                                        return Err(Wipeout);
                                    }
                                }
                            }
                        }
                        return Ok(changed);
                    }
                };
                if smax < need_lo || smin > need_hi {
                    return Err(Wipeout);
                }
                for (i, &(k, v)) in terms.iter().enumerate() {
                    // k·x ∈ [need_lo − (smax − hi_i), need_hi − (smin − lo_i)]
                    let (tl, th) = bounds[i];
                    let lo_t = need_lo - (smax - th);
                    let hi_t = need_hi - (smin - tl);
                    let k = k as i128;
                    let (xl, xh) = if k > 0 {
                        (div_ceil(lo_t, k), div_floor(hi_t, k))
                    } else {
                        (div_ceil(hi_t, k), div_floor(lo_t, k))
                    };
                    if let Dom::Int { lo, hi } = &mut self.doms[v.0 as usize] {
                        let (nl, nh) = ((*lo).max(xl), (*hi).min(xh));
                        if nl > nh {
                            return Err(Wipeout);
                        }
                        if (nl, nh) != (*lo, *hi) {
                            *lo = nl;
                            *hi = nh;
                            changed.push(v);
                        }
                    }
                }
            }
            &ParamConstraint::Enum { lhs, equal, rhs } => {
                let other: Vec<SymbolId> = match rhs {
                    EnumOperand::Symbol(s) => vec![s],
                    EnumOperand::Var(r) => match &self.doms[r.0 as usize] {
                        Dom::Sym(s) => s.clone(),
                        Dom::Int { .. } => return Err(Wipeout),
                    },
                };
                let mine = match &self.doms[lhs.0 as usize] {
                    Dom::Sym(s) => s.clone(),
                    Dom::Int { .. } => return Err(Wipeout),
                };
                let filter = |from: &[SymbolId], by: &[SymbolId]| -> Vec<SymbolId> {
                    if equal {
                        from.iter().copied().filter(|x| by.contains(x)).collect()
                    } else if by.len() == 1 {
                        from.iter().copied().filter(|x| *x != by[0]).collect()
                    } else {
                        from.to_vec()
                    }
                };
                let nl = filter(&mine, &other);
                if nl.len() != mine.len() {
                    changed.push(lhs);
                    self.doms[lhs.0 as usize] = Dom::Sym(nl.clone());
                }
                if let EnumOperand::Var(r) = rhs {
                    let nr = filter(&other, &nl);
                    if nr.len() != other.len() {
                        changed.push(r);
                        self.doms[r.0 as usize] = Dom::Sym(nr);
                    }
                }
            }
        }
        for &v in &changed {
            if self.doms[v.0 as usize].is_empty() {
                return Err(Wipeout);
            }
        }
        Ok(changed)
    }

    /// Give every open variable a value (smallest first), backtracking over at most `budget`
    /// trial assignments; `None` when no total assignment is found within it.
    pub fn ground(&self, budget: &mut usize) -> Option<Params> {
        let Some(v) = (0..self.doms.len()).find(|&i| self.doms[i].value().is_none()) else {
            return Some(self.clone());
        };
        let candidates: Box<dyn Iterator<Item = ParamValue>> = match &self.doms[v] {
            Dom::Int { lo, hi } => {
                let (lo, hi) = (*lo, *hi);
                // Prefer 0 when allowed (neutral positions), then the lower bound upwards.
                let first = (lo..=hi).contains(&0).then_some(0i128);
                Box::new(
                    first
                        .into_iter()
                        .chain((lo..=hi).filter(move |x| Some(*x) != first))
                        .filter_map(|x| i64::try_from(x).ok())
                        .map(ParamValue::Number),
                )
            }
            Dom::Sym(s) => Box::new(s.clone().into_iter().map(ParamValue::Symbol)),
        };
        for val in candidates {
            if *budget == 0 {
                return None;
            }
            *budget -= 1;
            let mut next = self.clone();
            if next.assign(VarId(v as u32), val).is_ok() {
                if let Some(done) = next.ground(budget) {
                    return Some(done);
                }
            }
        }
        None
    }
}

fn div_floor(a: i128, b: i128) -> i128 {
    let q = a / b;
    if (a % b != 0) && ((a < 0) != (b < 0)) {
        q - 1
    } else {
        q
    }
}

fn div_ceil(a: i128, b: i128) -> i128 {
    let q = a / b;
    if (a % b != 0) && ((a < 0) == (b < 0)) {
        q + 1
    } else {
        q
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn store(doms: &[(i128, i128)]) -> Params {
        let mut p = Params::default();
        for &(lo, hi) in doms {
            p.doms.push(Dom::Int { lo, hi });
            p.watch.push(Rc::default());
        }
        p
    }

    #[test]
    fn linear_equalities_and_bounds() {
        let mut p = store(&[(0, 10), (3, 20), (-5, 5)]);
        p.equate(VarId(0), VarId(1)).unwrap();
        assert_eq!(p.dom(VarId(0)), &Dom::Int { lo: 3, hi: 10 });
        // x0 + 2·x2 <= 4
        p.post(ParamConstraint::Linear {
            terms: vec![(1, VarId(0)), (2, VarId(2))].into(),
            op: CmpOp::Le,
            rhs: 4,
        })
        .unwrap();
        assert_eq!(p.dom(VarId(2)), &Dom::Int { lo: -5, hi: 0 });
        p.assign(VarId(1), ParamValue::Number(7)).unwrap();
        assert_eq!(p.dom(VarId(0)).value(), Some(ParamValue::Number(7)));
        assert_eq!(p.dom(VarId(2)), &Dom::Int { lo: -5, hi: -2 });
        assert!(p.clone().assign(VarId(2), ParamValue::Number(-1)).is_err());
    }

    #[test]
    fn disequality_prunes_fixed_bound_and_grounding_backtracks() {
        let mut p = store(&[(0, 1), (0, 1)]);
        p.post(ParamConstraint::Linear {
            terms: vec![(1, VarId(0)), (-1, VarId(1))].into(),
            op: CmpOp::Ne,
            rhs: 0,
        })
        .unwrap();
        let mut budget = 100;
        let g = p.ground(&mut budget).unwrap();
        assert_ne!(g.dom(VarId(0)).value(), g.dom(VarId(1)).value());
        let mut q = store(&[(2, 2), (2, 2)]);
        assert!(q
            .post(ParamConstraint::Linear {
                terms: vec![(1, VarId(0)), (-1, VarId(1))].into(),
                op: CmpOp::Ne,
                rhs: 0
            })
            .is_err());
    }

    fn sym_store(doms: &[&[u32]]) -> Params {
        let mut p = Params::default();
        for d in doms {
            p.doms
                .push(Dom::Sym(d.iter().map(|&i| SymbolId(i)).collect()));
            p.watch.push(Rc::default());
        }
        p
    }

    #[test]
    fn refutes_enumeration_clashes_only() {
        let p = sym_store(&[&[0, 1], &[2], &[1]]);
        let eq = |a: u32, b: u32, equal: bool| ParamConstraint::Enum {
            lhs: VarId(a),
            equal,
            rhs: EnumOperand::Var(VarId(b)),
        };
        assert!(p.refutes(&eq(0, 1, true)));
        assert!(!p.refutes(&eq(0, 2, true)));
        assert!(!p.refutes(&eq(0, 2, false)));
        assert!(p.refutes(&eq(2, 2, false)));
        for c in [eq(0, 1, true), eq(2, 2, false)] {
            assert!(p.clone().post(c).is_err());
        }
    }

    proptest::proptest! {
        /// `refutes` is a sound test: when it says so, no assignment satisfies the constraint
        /// and posting it wipes out.
        #[test]
        fn refutes_only_unsatisfiable_linear_constraints(
            doms in proptest::collection::vec((-4i128..=4, 0i128..=4), 3),
            terms in proptest::collection::vec((-3i64..=3, 0u32..3), 1..=3),
            op in 0usize..6,
            rhs in -12i64..=12,
        ) {
            let doms: Vec<(i128, i128)> = doms.iter().map(|&(lo, w)| (lo, lo + w)).collect();
            let p = store(&doms);
            let op = [CmpOp::Eq, CmpOp::Ne, CmpOp::Lt, CmpOp::Le, CmpOp::Gt, CmpOp::Ge][op];
            // Merge per variable, drop zero coefficients (the model's normal form).
            let mut merged = std::collections::BTreeMap::new();
            for &(k, v) in &terms {
                *merged.entry(v).or_insert(0i64) += k;
            }
            let terms: Vec<(i64, VarId)> =
                merged.into_iter().filter(|&(_, k)| k != 0).map(|(v, k)| (k, VarId(v))).collect();
            proptest::prop_assume!(!terms.is_empty());
            let c = ParamConstraint::Linear { terms: terms.as_slice().into(), op, rhs };
            if p.refutes(&c) {
                proptest::prop_assert!(p.clone().post(c).is_err());
                for x in doms[0].0..=doms[0].1 {
                    for y in doms[1].0..=doms[1].1 {
                        for z in doms[2].0..=doms[2].1 {
                            let val = [x, y, z];
                            let sum: i128 =
                                terms.iter().map(|&(k, v)| k as i128 * val[v.0 as usize]).sum();
                            proptest::prop_assert!(!op.holds(sum, rhs as i128));
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn rounding_helpers() {
        assert_eq!(
            (
                div_floor(-7, 2),
                div_ceil(-7, 2),
                div_floor(7, -2),
                div_ceil(7, 2)
            ),
            (-4, -3, -4, 4)
        );
    }
}
