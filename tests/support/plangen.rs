//! Plan-shaped generators for the differential tests: one small value, a [`Spec`], read two
//! ways: as a plan-shaped STNU ([`Spec::net`]) and as a DDL domain and problem
//! ([`Spec::ddl`]) for the planner.
//!
//! What the older generator (`planner::temporal::random::plan_stnu`) never drew, a spec has:
//! uncertain durations, several tokens in sequence on one timeline (shared timelines), rigid
//! uncertain durations (`l = u`), zero-duration values (`[0, x]`), observations (an external
//! timeline whose token ends nature fixes within windows, each observation's duration bounded
//! too), synchronisations between timelines, and *twins*: a controllable value declared loose
//! in the domain whose duration a synchronisation states instead (fourbythree's `Unscrew`,
//! timed by the `Operating` it starts and ends with), so that the plan's network bounds a
//! token more tightly than its StateVar's duration check does. The spec is a proptest value,
//! so a failing case shrinks to a minimal one.

use proptest::prelude::*;

use super::brute::{Cont, Net, Req};

/// Most uncertain durations in one spec (the brute-force oracle's grid grows with them).
pub const MAX_CONTINGENT: usize = 4;

/// One token of a planned timeline: duration `[lower, lower + width]` (`None`: `+INF`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Tok {
    /// Least duration.
    pub lower: i64,
    /// Width of the duration interval; `None` is unbounded (controllable tokens only).
    pub width: Option<i64>,
    /// Nature ends it (`<u>`).
    pub uncontrollable: bool,
    /// Controllable and not its lane's first: [`Spec::ddl`] declares its value
    /// `[min(lower, 1), +INF]` and states its duration by a twin token of its own component
    /// (`W<i>_<j>`, value `On()` of this duration) that starts and ends with it. The
    /// network is the same ([`Spec::net`] ignores the flag).
    pub twin: bool,
}

/// One observation: nature ends it `[lower, lower + width]` after the previous one ends
/// (the first after the origin).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Obs {
    /// Least duration.
    pub lower: i64,
    /// Width.
    pub width: i64,
}

/// A token's end (or start): lane `lane` (index `lanes.len()` is the observations), token
/// `index` (taken modulo the lane's length).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct End {
    /// Lane.
    pub lane: usize,
    /// Token.
    pub index: usize,
    /// The token's start instead (the previous token's end, or the origin).
    pub start: bool,
}

/// A synchronisation: `to.end − from.end ∈ [lower, upper]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Sync {
    /// Reference end.
    pub from: End,
    /// Constrained end.
    pub to: End,
    /// Lower bound.
    pub lower: i64,
    /// Upper bound (`None`: `+INF`).
    pub upper: Option<i64>,
}

/// A goal window: the end of the last token of `lane` lies within `[at, at + width]` of
/// the origin.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Goal {
    /// Lane.
    pub lane: usize,
    /// Earliest.
    pub at: i64,
    /// Width.
    pub width: i64,
}

/// A small plan-shaped problem.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Spec {
    /// Horizon: every point within `[0, horizon]` of the origin.
    pub horizon: i64,
    /// Planned timelines, tokens in sequence (the first from the origin).
    pub lanes: Vec<Vec<Tok>>,
    /// Observations on one external timeline.
    pub observations: Vec<Obs>,
    /// Synchronisations.
    pub syncs: Vec<Sync>,
    /// Goal windows.
    pub goals: Vec<Goal>,
}

fn tok() -> impl Strategy<Value = Tok> {
    (
        prop_oneof![2 => Just(0i64), 3 => 1i64..=4],
        prop_oneof![1 => Just(Some(0i64)), 3 => (1i64..=4).prop_map(Some), 1 => Just(None)],
        prop::bool::weighted(0.5),
        prop::bool::weighted(0.3),
    )
        .prop_map(|(lower, width, u, twin)| {
            let twin = twin && !u;
            Tok {
                lower,
                width: if u { Some(width.unwrap_or(3)) } else { width },
                uncontrollable: u,
                twin,
            }
        })
}

fn end(lanes: usize) -> impl Strategy<Value = End> {
    (0..=lanes, 0usize..3, prop::bool::weighted(0.3)).prop_map(|(lane, index, start)| End {
        lane,
        index,
        start,
    })
}

/// The synchronisations of value `key` (lane, token) in `blocks`, added empty when new.
fn block(blocks: &mut Vec<((usize, usize), Vec<String>)>, key: (usize, usize)) -> &mut Vec<String> {
    let pos = match blocks.iter().position(|(k, _)| *k == key) {
        Some(p) => p,
        None => {
            blocks.push((key, Vec::new()));
            blocks.len() - 1
        }
    };
    &mut blocks[pos].1
}

/// The proptest strategy of specs: 1 to 3 lanes of 1 to 3 tokens, up to 3 observations,
/// up to 3 synchronisations and 2 goals, horizon 4 to 12.
pub fn spec() -> impl Strategy<Value = Spec> {
    (1usize..=3).prop_flat_map(|lanes| {
        (
            4i64..=12,
            prop::collection::vec(prop::collection::vec(tok(), 1..=3), lanes),
            prop::collection::vec(
                (prop_oneof![Just(0i64), 1i64..=4], 0i64..=3)
                    .prop_map(|(lower, width)| Obs { lower, width }),
                0..=3,
            ),
            prop::collection::vec(
                (
                    end(lanes),
                    end(lanes),
                    prop_oneof![Just(0i64), -2i64..=3],
                    prop_oneof![Just(None), (0i64..=4).prop_map(Some)],
                )
                    .prop_map(|(from, to, lower, up)| Sync {
                        from,
                        to,
                        lower,
                        upper: up.map(|w| lower + w),
                    }),
                0..=3,
            ),
            prop::collection::vec(
                (0..lanes, 0i64..=8, 0i64..=4).prop_map(|(lane, at, width)| Goal {
                    lane,
                    at,
                    width,
                }),
                0..=2,
            ),
        )
            .prop_map(|(horizon, lanes, observations, syncs, goals)| {
                let mut s = Spec {
                    horizon,
                    lanes,
                    observations,
                    syncs,
                    goals,
                };
                s.limit_contingents();
                s.shape_twins();
                s
            })
    })
}

impl Spec {
    /// The (lane, index) of every token `pick` chooses, lane by lane.
    fn positions(&self, pick: impl Fn(&Tok) -> bool) -> Vec<(usize, usize)> {
        let pick = &pick;
        self.lanes
            .iter()
            .enumerate()
            .flat_map(|(i, lane)| {
                lane.iter()
                    .enumerate()
                    .filter(move |(_, t)| pick(t))
                    .map(move |(j, _)| (i, j))
            })
            .collect()
    }

    /// Keeps at most [`MAX_CONTINGENT`] uncertain durations (observations first, then
    /// tokens in order); the others become controllable.
    fn limit_contingents(&mut self) {
        self.observations.truncate(MAX_CONTINGENT);
        let mut left = MAX_CONTINGENT - self.observations.len();
        for t in self.lanes.iter_mut().flatten() {
            if t.uncontrollable {
                if left == 0 {
                    t.uncontrollable = false;
                } else {
                    left -= 1;
                }
            }
        }
    }

    /// Twins as fourbythree's `Unscrew`: never a lane's first token (a fact: its duration is
    /// its value's) nor its last (the goal, which the planner ends at the horizon: a token
    /// follows); at least 2 long, so often longer than its lane's other bounds (`Unscrew`
    /// lasts 6 next to `Idle`'s 1: the game's lane guard then leaves the duration to the
    /// network); starting at or after the end of an uncontrollable token of another lane (the
    /// first there is), as `Unscrew` after the arm's `_MovingTo`, so that nature may start it
    /// later than its end's earliest time minus its domain minimum.
    fn shape_twins(&mut self) {
        for lane in &mut self.lanes {
            lane[0].twin = false;
            for t in lane.iter_mut().filter(|t| t.twin) {
                t.lower = t.lower.max(2);
            }
            if lane.iter().any(|t| t.twin) {
                // `Idle [1, +INF]` before `Unscrew`: a bound below the twin's.
                lane[0].width = None;
                lane[0].lower = lane[0].lower.min(1);
                lane[0].uncontrollable = false;
            }
            if lane.last().is_some_and(|t| t.twin) {
                lane.push(Tok {
                    lower: 1,
                    width: None,
                    uncontrollable: false,
                    twin: false,
                });
            }
        }
        let nature = self.positions(|t| t.uncontrollable);
        for (i, lane) in self.lanes.iter().enumerate() {
            for (j, _) in lane.iter().enumerate().filter(|(_, t)| t.twin) {
                if let Some(&(k, m)) = nature.iter().find(|(k, _)| *k != i) {
                    // The twin's own rule (nature's token does not need a twin after it).
                    self.syncs.push(Sync {
                        from: End {
                            lane: i,
                            index: j,
                            start: true,
                        },
                        to: End {
                            lane: k,
                            index: m,
                            start: false,
                        },
                        lower: -self.horizon,
                        upper: Some(0),
                    });
                }
            }
        }
    }

    /// The point of `e` in [`Spec::net`]'s numbering, if that lane has tokens.
    fn point(&self, e: End, ends: &[Vec<usize>]) -> Option<usize> {
        let lane = ends.get(e.lane)?;
        let i = e.index % lane.len().max(1);
        match (lane.is_empty(), e.start, i) {
            (true, _, _) => None,
            (false, true, 0) => Some(0),
            (false, true, i) => Some(lane[i - 1]),
            (false, false, i) => Some(lane[i]),
        }
    }

    /// The plan-shaped STNU, with point names: `Z` (the origin, where every lane's first
    /// token starts), `L<i>.<j>` the end of token `j` of lane `i`, `O<k>` the end of
    /// observation `k`.
    pub fn net(&self) -> (Net, Vec<String>) {
        let mut names = vec!["Z".to_string()];
        let mut net = Net {
            points: 1,
            ..Net::default()
        };
        let add = |names: &mut Vec<String>, net: &mut Net, name: String| {
            names.push(name);
            net.points += 1;
            net.points - 1
        };
        let mut ends: Vec<Vec<usize>> = Vec::new();
        for (i, lane) in self.lanes.iter().enumerate() {
            let mut prev = 0;
            let mut lane_ends = Vec::new();
            for (j, t) in lane.iter().enumerate() {
                let e = add(&mut names, &mut net, format!("L{i}.{j}"));
                let upper = t.width.map(|w| t.lower + w);
                match (t.uncontrollable, upper) {
                    (true, Some(u)) => net.contingents.push(Cont {
                        activation: prev,
                        contingent: e,
                        lower: t.lower,
                        upper: u,
                    }),
                    _ => net.requirements.push(Req {
                        from: prev,
                        to: e,
                        lower: Some(t.lower),
                        upper,
                    }),
                }
                prev = e;
                lane_ends.push(e);
            }
            ends.push(lane_ends);
        }
        let mut prev = 0;
        let mut obs = Vec::new();
        for (k, o) in self.observations.iter().enumerate() {
            let e = add(&mut names, &mut net, format!("O{k}"));
            net.contingents.push(Cont {
                activation: prev,
                contingent: e,
                lower: o.lower,
                upper: o.lower + o.width,
            });
            prev = e;
            obs.push(e);
        }
        ends.push(obs);
        for p in 1..net.points {
            net.requirements.push(Req {
                from: 0,
                to: p,
                lower: Some(0),
                upper: Some(self.horizon),
            });
        }
        for s in &self.syncs {
            let (Some(a), Some(b)) = (self.point(s.from, &ends), self.point(s.to, &ends)) else {
                continue;
            };
            if a != b {
                net.requirements.push(Req {
                    from: a,
                    to: b,
                    lower: Some(s.lower),
                    upper: s.upper,
                });
            }
        }
        for g in &self.goals {
            if let Some(&e) = ends.get(g.lane).and_then(|l| l.last()) {
                net.requirements.push(Req {
                    from: 0,
                    to: e,
                    lower: Some(g.at),
                    upper: Some(g.at + g.width),
                });
            }
        }
        (net, names)
    }

    /// The spec as a DDL domain and problem for the planner.
    ///
    /// Lane `i` is component `L<i>` with values `V0 … V<m−1>` (its tokens, each `MEETS` the
    /// next) and `Rest` (`[0, +INF]`, after the last and before the first, so that the
    /// planner can close the timeline at the horizon); the fact is `V0` at the origin and the
    /// goal `V<m−1>` (within the goal window of the lane, if any). A synchronisation becomes
    /// `END-END`, `START-END`, `END-START` or `START-START [l, u]` from its reference token's
    /// value to its constrained one (an observation's value with `<?>`: nature's tokens are
    /// never planned). A twin's value is declared `[min(lower, 1), +INF]`; component
    /// `W<i>_<j>` (fact `Off()` at the origin) has `On()` of the twin's duration, which the
    /// twin's rule makes start and end with it. Observations are
    /// facts of the external component `Ext`, end windows cumulated from their durations,
    /// the last one ending at the horizon.
    pub fn ddl(&self) -> (String, String) {
        let h = self.horizon;
        let twins = self.positions(|t| t.twin);
        let mut d = format!("DOMAIN GEN {{\n\tTEMPORAL_MODULE temporal_module = [0, {h}], {h};\n");
        let bound = |w: Option<i64>, lower: i64| match w {
            Some(w) => format!("{}", lower + w),
            None => "+INF".into(),
        };
        for (i, lane) in self.lanes.iter().enumerate() {
            let m = lane.len();
            let values: Vec<String> = (0..m).map(|j| format!("V{j}()")).collect();
            d += &format!(
                "\tCOMP_TYPE SingletonStateVariable T{i} ({}, Rest())\n\t{{\n",
                values.join(", ")
            );
            for (j, t) in lane.iter().enumerate() {
                let next = if j + 1 < m {
                    format!("V{}", j + 1)
                } else {
                    "Rest".into()
                };
                let declared = if t.twin {
                    format!("[{}, +INF]", t.lower.min(1))
                } else {
                    format!("[{}, {}]", t.lower, bound(t.width, t.lower))
                };
                d += &format!(
                    "\t\tVALUE {}V{j}() {declared}\n\t\tMEETS {{ {next}(); }}\n",
                    if t.uncontrollable { "<u> " } else { "" },
                );
            }
            d += "\t\tVALUE Rest() [0, +INF]\n\t\tMEETS { V0(); }\n\t}\n";
        }
        let n_obs = self.observations.len();
        if n_obs > 0 {
            let values: Vec<String> = (0..n_obs).map(|k| format!("O{k}()")).collect();
            d += &format!(
                "\tCOMP_TYPE SingletonStateVariable TExt ({})\n\t{{\n",
                values.join(", ")
            );
            for k in 0..n_obs {
                d += &format!(
                    "\t\tVALUE O{k}() [0, +INF]\n\t\tMEETS {{ O{}(); }}\n",
                    (k + 1) % n_obs
                );
            }
            d += "\t}\n";
        }
        for &(i, j) in &twins {
            let t = &self.lanes[i][j];
            d += &format!(
                "\tCOMP_TYPE SingletonStateVariable TW{i}_{j} (Off(), On())\n\t{{\n\t\tVALUE Off() [0, +INF]\n\t\tMEETS {{ On(); }}\n\t\tVALUE On() [{}, {}]\n\t\tMEETS {{ Off(); }}\n\t}}\n",
                t.lower,
                bound(t.width, t.lower)
            );
        }
        for i in 0..self.lanes.len() {
            d += &format!("\tCOMPONENT L{i} {{FLEXIBLE l(primitive)}} : T{i};\n");
        }
        for &(i, j) in &twins {
            d += &format!("\tCOMPONENT W{i}_{j} {{FLEXIBLE w(primitive)}} : TW{i}_{j};\n");
        }
        if n_obs > 0 {
            d += "\tCOMPONENT Ext {FLEXIBLE e(uncontrollable)} : TExt;\n";
        }
        // Synchronisations, grouped by the timeline and value that trigger them.
        let mut blocks: Vec<((usize, usize), Vec<String>)> = Vec::new();
        for s in &self.syncs {
            if s.from.lane >= self.lanes.len() {
                continue; // nature's tokens trigger nothing
            }
            let from = s.from.index % self.lanes[s.from.lane].len();
            let (target, obs) = if s.to.lane < self.lanes.len() {
                let j = s.to.index % self.lanes[s.to.lane].len();
                (format!("L{}.l.V{j}()", s.to.lane), false)
            } else if n_obs > 0 {
                (format!("Ext.e.O{}()", s.to.index % n_obs), true)
            } else {
                continue;
            };
            if !obs && s.to.lane == s.from.lane {
                continue; // a lane's own order is its MEETS chain
            }
            let list = block(&mut blocks, (s.from.lane, from));
            let c = list.len();
            let side = |start: bool| if start { "START" } else { "END" };
            list.push(format!(
                "\t\t\tcd{c} {}{target};\n\t\t\t{}-{} [{}, {}] cd{c};\n",
                if obs { "<?> " } else { "" },
                side(s.from.start),
                side(s.to.start),
                s.lower,
                s.upper.map_or("+INF".to_string(), |u| u.to_string())
            ));
        }
        for &(i, j) in &twins {
            block(&mut blocks, (i, j)).push(format!(
                "\t\t\ttw W{i}_{j}.w.On();\n\t\t\tSTART-START [0, 0] tw;\n\t\t\tEND-END [0, 0] tw;\n"
            ));
        }
        blocks.sort_by_key(|(k, _)| *k);
        let mut lane_of_block = usize::MAX;
        for ((lane, value), body) in &blocks {
            if *lane != lane_of_block {
                if lane_of_block != usize::MAX {
                    d += "\t}\n";
                }
                d += &format!("\tSYNCHRONIZE L{lane}.l\n\t{{\n");
                lane_of_block = *lane;
            }
            d += &format!("\t\tVALUE V{value}()\n\t\t{{\n{}\t\t}}\n", body.concat());
        }
        if lane_of_block != usize::MAX {
            d += "\t}\n";
        }
        d += "}\n";

        let mut p = "PROBLEM GEN_P (DOMAIN GEN)\n{\n".to_string();
        for (i, lane) in self.lanes.iter().enumerate() {
            p += &format!("\tf{i} <fact> L{i}.l.V0() AT [0, 0] [0, +INF] [0, +INF];\n");
            let m = lane.len();
            let window = self
                .goals
                .iter()
                .find(|g| g.lane == i)
                .map_or("[0, +INF]".to_string(), |g| {
                    format!("[{}, {}]", g.at, g.at + g.width)
                });
            if m > 1 {
                p += &format!(
                    "\tg{i} <goal> L{i}.l.V{}() AT [0, +INF] {window} [0, +INF];\n",
                    m - 1
                );
            }
        }
        for &(i, j) in &twins {
            p += &format!("\ttw{i}_{j} <fact> W{i}_{j}.w.Off() AT [0, 0] [0, +INF] [0, +INF];\n");
        }
        // Each observation's end window is exactly its start window plus its duration (so
        // nature's choice is one contingent link); the one whose end could pass the horizon
        // is the last, and lasts to the horizon (its duration exactly what the windows leave).
        let (mut lo, mut hi) = (0, 0);
        for (k, o) in self.observations.iter().enumerate() {
            let (slo, shi) = (lo, hi);
            let last = k + 1 == n_obs || hi + o.lower + o.width > h;
            let (dlo, dhi) = if last {
                (lo, hi) = (h, h);
                (h - shi, h - slo)
            } else {
                lo += o.lower;
                hi += o.lower + o.width;
                (o.lower, o.lower + o.width)
            };
            p += &format!(
                "\to{k} <fact> Ext.e.O{k}() AT [{slo}, {shi}] [{lo}, {hi}] [{dlo}, {dhi}];\n"
            );
            if last {
                break;
            }
        }
        p += "}\n";
        (d, p)
    }
}
