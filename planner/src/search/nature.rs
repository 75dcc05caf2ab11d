//! Nature's part of the plan: how the tokens of external timelines (declared observations and
//! nature's fillers) and the facts on uncontrollable values get their one contingent link each
//! (module docs of [`crate::search`], *Observations* and *Facts*). Pure interval arithmetic:
//! the search posts what these functions choose.

use domain_lang::model::{Domain, ProblemToken, TimelineId, ValueId};

use crate::time::{Bound, Interval, PlanInterval};

/// The one contingent link that states one of nature's points exactly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Link {
    /// From the origin over the point's window: the duration is implied (or, for a fact, made
    /// a requirement on its start).
    FromOrigin(Interval),
    /// From the token's start over its duration: the window is implied (or, for a fact, a
    /// requirement on its end).
    FromStart(Interval),
}

impl Link {
    /// Nature's range of the point, given nature's range `from` of the token's start.
    pub(super) fn range(self, from: Interval) -> Interval {
        match self {
            Link::FromOrigin(b) => b,
            Link::FromStart(b) => Interval {
                lb: from.lb.checked_add(b.lb).unwrap_or(Bound::NegInf),
                ub: from.ub.checked_add(b.ub).unwrap_or(Bound::PosInf),
            },
        }
    }

    /// The link's bounds.
    pub(super) fn bounds(self) -> Interval {
        match self {
            Link::FromOrigin(b) | Link::FromStart(b) => b,
        }
    }
}

/// `x + y <= z`, false when the sum is undefined or beyond the finite range.
fn le(x: Bound, y: Bound, z: Bound) -> bool {
    x.checked_add(y).is_some_and(|s| s <= z)
}

/// `x + y >= z`, likewise.
fn ge(x: Bound, y: Bound, z: Bound) -> bool {
    x.checked_add(y).is_some_and(|s| s >= z)
}

/// Whether a link from the origin over `window` states a token that starts in `from` and
/// lasts `duration` exactly: every end of the window is at least `l` and at most `u` after
/// every possible start.
fn origin_implies_duration(from: Interval, window: Interval, duration: Interval) -> bool {
    le(from.ub, duration.lb, window.lb) && ge(from.lb, duration.ub, window.ub)
}

/// Whether a link from the start over `duration` keeps every end inside `window`.
fn start_implies_window(from: Interval, window: Interval, duration: Interval) -> bool {
    ge(from.lb, duration.lb, window.lb) && le(from.ub, duration.ub, window.ub)
}

/// The link of a declared observation whose start nature gives in `from`, with end window
/// `end` and duration `duration` (the value's within the problem's). `Ok(None)`: nature
/// cannot do what the problem says (no plan); `Err`: no single link states it (why).
pub(super) fn observation_link(
    from: Interval,
    end: Interval,
    duration: Interval,
) -> Result<Option<Link>, String> {
    if end.is_empty() || duration.is_empty() {
        return Ok(None);
    }
    if origin_implies_duration(from, end, duration) {
        return Ok(Some(Link::FromOrigin(end)));
    }
    if start_implies_window(from, end, duration) {
        return Ok(Some(Link::FromStart(duration)));
    }
    Err(format!(
        "nature ends it in its end window {} and {} after its start, which lies in {}; both \
         bind nature's choice, and no single contingent link states both (make the window cover \
         every start plus every duration, or the duration cover every end from every start)",
        PlanInterval(end),
        PlanInterval(duration),
        PlanInterval(from)
    ))
}

/// The link of a fact on an uncontrollable value of a planned timeline, with end window `end`
/// and duration `duration` (the value's within the fact's). The controller places its start;
/// nature ends it inside `end` and `duration` after the start. Of the two exact statements,
/// the one whose admissible starts are not empty: from the start over `duration` when the
/// window is at least as wide as the duration (the start then keeps `start + duration` inside
/// the window, a requirement), else from the origin over the window (the start then keeps
/// every end of the window within `duration` of it, a requirement). `None`: both are empty
/// (an empty window or duration: no plan).
pub(super) fn fact_link(end: Interval, duration: Interval) -> Option<Link> {
    if end.is_empty() || duration.is_empty() {
        return None;
    }
    let width = |i: Interval| i.ub.checked_add(-i.lb);
    let narrower = match (width(end), width(duration), end.ub.is_finite()) {
        (Some(w), Some(d), true) => w < d,
        (Some(_), None, true) => true,
        _ => false,
    };
    Some(if narrower {
        Link::FromOrigin(end)
    } else {
        Link::FromStart(duration)
    })
}

/// One token of an external timeline, in timeline order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Item {
    /// A filler of nature's in a gap: its value and its end's link.
    Filler { value: ValueId, link: Link },
    /// A declared observation (index into the caller's list) and its end's link.
    Observation { index: usize, link: Link },
}

/// The layout of one external timeline: the declared observations `obs` (with their problem
/// tokens) in order of their windows, nature's fillers in the gaps before and between them,
/// and every point's link. The first token starts at the origin; each next one where the one
/// before ends. `Ok(None)`: nature cannot do what the problem says; `Err((label, after, why))`:
/// a layout no single link per point can state, or overlapping observations.
#[allow(clippy::type_complexity)]
pub(super) fn layout(
    d: &Domain,
    tl: TimelineId,
    obs: &[(usize, &ProblemToken)],
    shift: impl Fn(Interval) -> Interval,
    paths: impl Fn(Option<ValueId>, ValueId) -> Vec<Vec<ValueId>>,
) -> Result<Option<Vec<Item>>, (String, Option<String>, String)> {
    let mut keyed: Vec<(usize, &ProblemToken)> = obs.to_vec();
    keyed.sort_by_key(|(_, pt)| (pt.window.start.lb, pt.window.end.lb));
    let mut items = Vec::new();
    // Nature's range of the current boundary (the origin first), from the links only.
    let mut range = Interval::ZERO;
    let mut prev: Option<&ProblemToken> = None;
    for &(index, pt) in &keyed {
        let start = shift(pt.window.start);
        let err = |why: String| (pt.label.clone(), prev.map(|q| q.label.clone()), why);
        let meets = prev.is_none_or(|q| {
            d.values[q.value]
                .transitions
                .iter()
                .any(|t| t.to == pt.value)
        });
        // At the origin only an exact start: a first start window that holds the origin and
        // later times promises more than a start at the origin (a filler of nature's may come
        // first), and no single link states both.
        let at_origin = prev.is_some() || start == Interval::ZERO;
        if !(meets && at_origin && start.includes(&range)) {
            // A gap: nature's fillers, the last one linked from the origin over the declared
            // start window, the others from their start over their value's duration.
            if range.lb > start.ub || (range.ub > start.lb && !start.includes(&range)) {
                return Err(err(match prev {
                    Some(q) => format!(
                        "it overlaps `{}`: that observation ends in {}, this one starts in {}",
                        q.label,
                        PlanInterval(range),
                        PlanInterval(start)
                    ),
                    None => format!(
                        "its start window {} begins before the origin",
                        PlanInterval(start)
                    ),
                }));
            }
            let mut filled = None;
            for path in paths(prev.map(|q| q.value), pt.value) {
                if path.is_empty() {
                    continue;
                }
                if let Some(f) = fill(d, &path, range, start) {
                    filled = Some(f);
                    break;
                }
            }
            let Some(fillers) = filled else {
                if prev.is_none() && start.includes(&Interval::ZERO) {
                    return Err(err(format!(
                        "its start window {} holds the origin and later times: nature may \
                         start it at the origin or after values of its own, and no single \
                         contingent link states both",
                        PlanInterval(start)
                    )));
                }
                return Err(err(format!(
                    "nature must go from {} in {} to {}() starting in {}, and no path of \
                     {}'s values (each lasting as the domain says, one contingent link per \
                     point) fills that gap",
                    prev.map_or("the origin".to_string(), |q| format!("`{}`'s end", q.label)),
                    PlanInterval(range),
                    d.values[pt.value].name,
                    PlanInterval(start),
                    d.timeline_name(tl)
                )));
            };
            items.extend(fillers);
            range = start;
        }
        let duration = d.values[pt.value].duration.intersect(&pt.window.duration);
        let Some(link) = observation_link(range, shift(pt.window.end), duration).map_err(err)?
        else {
            return Ok(None);
        };
        items.push(Item::Observation { index, link });
        range = link.range(range);
        prev = Some(pt);
    }
    Ok(Some(items))
}

/// Fillers along `path` from a boundary in `from` to a start window `to`: each but the last
/// from its start over its value's (finite) duration, the last from the origin over `to`
/// with its duration implied. `None` when the path cannot be stated so.
fn fill(d: &Domain, path: &[ValueId], from: Interval, to: Interval) -> Option<Vec<Item>> {
    let mut range = from;
    let mut out = Vec::with_capacity(path.len());
    for (i, &v) in path.iter().enumerate() {
        let dur = d.values[v].duration;
        let link = if i + 1 == path.len() {
            if !to.lb.is_finite() || !to.ub.is_finite() || !origin_implies_duration(range, to, dur)
            {
                return None;
            }
            Link::FromOrigin(to)
        } else {
            if !dur.ub.is_finite() {
                return None;
            }
            Link::FromStart(dur)
        };
        range = link.range(range);
        out.push(Item::Filler { value: v, link });
    }
    Some(out)
}
