//! The executive: observations in, commands out, every observation checked against the plan.

use std::fmt;

use planner::plan::{Endpoint, TokenId, TokenRole};
use planner::temporal::{Decision, DispatchError, Dispatcher, TimePointId};
use planner::time::PlanInterval;
use serde::{Deserialize, Serialize};

use super::strategy::{GameFault, GameRun};
use super::{units, Controller};

/// What was observed about a token.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObservationKind {
    /// The token started.
    Started,
    /// The token ended.
    Ended,
    /// An observation window (a token of an external timeline) opened: its start.
    WindowOpened,
    /// An observation window closed: its end.
    WindowClosed,
}

/// One observation: `token` `kind` at plan time `time` (integer plan units, absolute).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Observation {
    /// What happened.
    pub kind: ObservationKind,
    /// Which token (its global id in the plan).
    pub token: TokenId,
    /// When, in plan units.
    pub time: i64,
}

/// An observation (or a silence) the plan does not allow: the rule broken.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Rejection {
    /// The token concerned, if any.
    pub token: Option<TokenId>,
    /// The rule broken.
    pub rule: String,
    /// The bound, in plan units.
    pub bound: String,
    /// The observed (or current) time, in plan units.
    pub time: String,
}

impl fmt::Display for Rejection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(t) = self.token {
            write!(f, "token {}: ", t.0)?;
        }
        write!(
            f,
            "{} (bound {}, time {})",
            self.rule, self.bound, self.time
        )
    }
}

/// "Do this now": a controllable time point to execute, i.e. tokens to end and start.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Command {
    /// The plan time point.
    pub point: u32,
    /// Tokens to end now.
    pub end: Vec<TokenId>,
    /// Tokens to start now.
    pub start: Vec<TokenId>,
    /// The tick it is executed at.
    pub tick: i64,
}

/// What the executive says at an instant.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "next", rename_all = "snake_case")]
pub enum Step {
    /// Execute these now; then ask again at `until` (or on the next observation).
    Act {
        /// The commands.
        commands: Vec<Command>,
    },
    /// Nothing to do before tick `until` unless an observation arrives; `None`: only an
    /// observation can make progress.
    Wait {
        /// The wake-up tick.
        until: Option<i64>,
    },
    /// Every time point has happened.
    Done,
}

/// The engine deciding the controllable points.
enum Engine<'a> {
    Dispatch(Dispatcher<'a>),
    Game(Box<GameRun>),
}

/// The executive over a [`Controller`].
pub struct Executive<'a> {
    c: &'a Controller,
    engine: Engine<'a>,
    now: i64,
}

impl<'a> Executive<'a> {
    /// Nothing executed yet, at tick 0.
    pub fn new(c: &'a Controller) -> Self {
        let engine = match &c.game {
            Some(g) => Engine::Game(Box::new(GameRun::new(g, c.len()))),
            None => Engine::Dispatch(Dispatcher::new(&c.form)),
        };
        Executive { c, engine, now: 0 }
    }

    /// The tick at which an event at plan time `time` (units) is observed at point `p`.
    pub fn tick_of(&self, p: TimePointId, time: i64) -> Option<i64> {
        let k = self.c.ticks_per_unit();
        time.checked_sub(self.c.plan().origin)?
            .checked_mul(k)?
            .checked_add(self.c.observation_delay(p))
    }

    /// Observation tick of every point so far (controllable points: execution tick).
    pub fn schedule(&self) -> &[Option<i64>] {
        match &self.engine {
            Engine::Dispatch(d) => d.schedule(),
            Engine::Game(g) => g.schedule(),
        }
    }

    /// The last tick the executive was asked about.
    pub fn now(&self) -> i64 {
        self.now
    }

    fn reject(&self, token: Option<TokenId>, rule: String, bound: String, tick: i64) -> Rejection {
        rejection(self.c, token, rule, bound, tick)
    }

    fn real(&self, tick: i64) -> i64 {
        real(self.c, tick)
    }

    /// A requirement `from -> to` in `[lo, hi]` whose `to` has not happened although `from`
    /// has and `hi` has passed.
    fn missed_deadline(&self, now: i64) -> Option<Rejection> {
        let k = self.c.ticks_per_unit();
        let s = self.schedule();
        self.c.plan().network.requirements.iter().find_map(|r| {
            let (from, to) = (TimePointId(r.from.0), TimePointId(r.to.0));
            let tf = (*s.get(from.index())?)? - self.c.observation_delay(from);
            if s.get(to.index())?.is_some() {
                return None;
            }
            let deadline = tf
                .checked_add(r.bounds.ub.as_finite()?.checked_mul(k)?)?
                .checked_add(self.c.observation_delay(to))?;
            (now > deadline).then(|| {
                let rule = format!(
                    "deadline of {} missed: requirement {} -> {} in {}",
                    self.c.point_name(to),
                    self.c.point_name(from),
                    self.c.point_name(to),
                    PlanInterval(r.bounds)
                );
                self.reject(None, rule, units(self.real(deadline), k), now)
            })
        })
    }

    /// Records an observation in plan units.
    pub fn observe(&mut self, obs: Observation) -> Result<(), Rejection> {
        let token = self.c.plan().token(obs.token).ok_or_else(|| Rejection {
            token: Some(obs.token),
            rule: "no such token in the plan".into(),
            bound: "-".into(),
            time: obs.time.to_string(),
        })?;
        let window = matches!(
            obs.kind,
            ObservationKind::WindowOpened | ObservationKind::WindowClosed
        );
        if window && token.role != TokenRole::Observation {
            return Err(Rejection {
                token: Some(obs.token),
                rule: format!("`{}` is not an observation window", token.display_value()),
                bound: "-".into(),
                time: obs.time.to_string(),
            });
        }
        let end = match obs.kind {
            ObservationKind::Started | ObservationKind::WindowOpened => Endpoint::Start,
            ObservationKind::Ended | ObservationKind::WindowClosed => Endpoint::End,
        };
        let p = self.c.point_of(obs.token, end).expect("token exists");
        let tick = self.tick_of(p, obs.time).ok_or_else(|| Rejection {
            token: Some(obs.token),
            rule: "time out of range".into(),
            bound: "-".into(),
            time: obs.time.to_string(),
        })?;
        if window && self.c.contingent_ticks(p).is_none() {
            // A window fixed by the plan (not a contingent link): the dispatcher keeps its
            // time itself; the observation must agree with the plan's window.
            let w = if end == Endpoint::Start {
                token.start_window
            } else {
                token.end_window
            };
            if !w.contains(planner::time::Bound::Finite(obs.time)) {
                return Err(Rejection {
                    token: Some(obs.token),
                    rule: format!(
                        "window `{}` {} outside the plan's window",
                        token.display_value(),
                        if end == Endpoint::Start {
                            "opened"
                        } else {
                            "closed"
                        }
                    ),
                    bound: PlanInterval(w).to_string(),
                    time: obs.time.to_string(),
                });
            }
            return Ok(());
        }
        self.observe_tick(p, tick).map_err(|mut r| {
            r.token = Some(obs.token);
            r
        })
    }

    /// Records the observation of point `p` at observation tick `tick`.
    pub fn observe_tick(&mut self, p: TimePointId, tick: i64) -> Result<(), Rejection> {
        let name = self.c.point_name(p);
        let k = self.c.ticks_per_unit();
        if p.index() >= self.c.len() {
            return Err(self.reject(None, format!("no time point t{}", p.0), "-".into(), tick));
        }
        let Some((a, lo, hi)) = self.c.contingent_ticks(p) else {
            return Err(self.reject(
                None,
                format!("{name} is controllable: the executive decides it, nature cannot"),
                "-".into(),
                tick,
            ));
        };
        if let Some(t) = self.schedule()[p.index()] {
            return Err(self.reject(
                None,
                format!("{name} observed twice"),
                format!("already at {}", units(self.real(t), k)),
                tick,
            ));
        }
        if tick < self.now {
            return Err(self.reject(
                None,
                format!("observation of {name} in the past"),
                format!("now is {}", units(self.real(self.now), k)),
                tick,
            ));
        }
        let Some(ta) = self.schedule()[a.index()] else {
            return Err(self.reject(
                None,
                format!("{name} happened before {} started it", self.c.point_name(a)),
                "-".into(),
                tick,
            ));
        };
        let (min, max) = (ta.saturating_add(lo), ta.saturating_add(hi));
        if tick < min || tick > max {
            let link = self
                .c
                .stnu
                .contingent_link_of(p)
                .map(|l| self.c.stnu.contingents()[l]);
            let bound = link.map_or(String::new(), |l| {
                format!("duration in [{}, {}]", l.lower, l.upper)
            });
            let rule = if tick < min { "too early" } else { "too late" };
            return Err(self.reject(
                None,
                format!(
                    "{name} {rule}: {} - {} out of bounds",
                    units(self.real(tick), k),
                    units(self.real(ta), k)
                ),
                bound,
                tick,
            ));
        }
        self.now = tick;
        let r = match &mut self.engine {
            Engine::Dispatch(d) => d.observe(p, tick).map_err(|e| e.to_string()),
            Engine::Game(g) => {
                let g_c = self.c.game.as_deref().expect("game engine has its game");
                g.observe(g_c, p, tick).map_err(|f| match f {
                    GameFault::Broken(m) | GameFault::Lost(m) => format!("{name}: {m}"),
                })
            }
        };
        r.map_err(|m| self.reject(None, m, "-".into(), tick))
    }

    /// What to do at tick `now` (after delivering every observation of ticks ≤ `now`).
    /// Fails when nature is overdue (a contingent end not observed by its latest time) or a
    /// controllable deadline passed.
    pub fn step(&mut self, now: i64) -> Result<Step, Rejection> {
        let k = self.c.ticks_per_unit();
        if now < self.now {
            return Err(self.reject(
                None,
                "time went backwards".into(),
                format!("now is {}", units(self.real(self.now), k)),
                now,
            ));
        }
        self.now = now;
        for &(p, a, _, hi) in &self.c.nature {
            if let (None, Some(ta)) = (self.schedule()[p.index()], self.schedule()[a.index()]) {
                if now > ta.saturating_add(hi) {
                    return Err(self.reject(
                        None,
                        format!(
                            "{} overdue: not observed by its latest time",
                            self.c.point_name(p)
                        ),
                        units(self.real(ta.saturating_add(hi)), k),
                        now,
                    ));
                }
            }
        }
        if let Engine::Game(g) = &mut self.engine {
            let game = self.c.game.as_deref().expect("game engine has its game");
            let mut points = Vec::new();
            let next = match g.decide(game, now, &mut points) {
                Ok(n) => n,
                Err(GameFault::Broken(m)) => {
                    // The game's monitor fired: name the plan constraint when it is a deadline.
                    return Err(self.missed_deadline(now).unwrap_or_else(|| {
                        self.reject(
                            None,
                            format!("plan constraint broken: {m}"),
                            "-".into(),
                            now,
                        )
                    }));
                }
                Err(GameFault::Lost(m)) => return Err(self.reject(None, m, "-".into(), now)),
            };
            let commands: Vec<Command> = points
                .into_iter()
                .filter_map(|x| command(self.c, x, now))
                .collect();
            return Ok(match (next, commands.is_empty()) {
                (_, false) => Step::Act { commands },
                (None, true) => Step::Done,
                (Some(until), true) => Step::Wait { until },
            });
        }
        let c = self.c;
        let Engine::Dispatch(dispatcher) = &mut self.engine else {
            unreachable!("the game engine returned above")
        };
        let mut commands = Vec::new();
        loop {
            match dispatcher.decide(now) {
                Ok(Decision::Execute(points)) => {
                    // Activation copies (rigidly tied to their original) are not commands.
                    commands.extend(
                        points
                            .into_iter()
                            .filter(|x| x.index() < self.c.len())
                            .filter_map(|x| command(c, x, now)),
                    );
                }
                Ok(Decision::WaitUntil(t)) => {
                    return Ok(if commands.is_empty() {
                        Step::Wait { until: t }
                    } else {
                        Step::Act { commands }
                    })
                }
                Ok(Decision::Done) => {
                    return Ok(if commands.is_empty() {
                        Step::Done
                    } else {
                        Step::Act { commands }
                    })
                }
                Err(DispatchError::Deadline {
                    name,
                    deadline,
                    now,
                }) => {
                    let p = c.stnu.time_point(&name).unwrap_or(TimePointId(u32::MAX));
                    let rule = format!("deadline of {} missed", c.point_name(p));
                    return Err(rejection(c, None, rule, units(real(c, deadline), k), now));
                }
                Err(e) => return Err(rejection(c, None, e.to_string(), "-".into(), now)),
            }
        }
    }
}

/// The command executing plan point `x` at `tick`: the tokens it ends and starts. Nature's
/// fixed windows and the bare origin are not commands.
fn command(c: &Controller, x: TimePointId, tick: i64) -> Option<Command> {
    let o = c.owners.get(x.index())?;
    let mine = |t: &TokenId| {
        c.plan()
            .token(*t)
            .is_some_and(|t| t.role != TokenRole::Observation)
    };
    o.ends.iter().chain(&o.starts).any(mine).then(|| Command {
        point: x.0,
        end: o.ends.clone(),
        start: o.starts.clone(),
        tick,
    })
}

fn rejection(
    c: &Controller,
    token: Option<TokenId>,
    rule: String,
    bound: String,
    tick: i64,
) -> Rejection {
    Rejection {
        token,
        rule,
        bound,
        time: units(real(c, tick), c.ticks_per_unit()),
    }
}

/// An executive tick as absolute plan ticks (the origin added).
fn real(c: &Controller, tick: i64) -> i64 {
    tick.saturating_add(c.plan().origin.saturating_mul(c.ticks_per_unit()))
}
