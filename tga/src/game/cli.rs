//! `keen solve` for timed games: `control:` queries go to the game solver, the others to
//! [`crate::reach::solve`], whose output format (text, JSON `results`, exit codes) is kept.

use super::{solve, solve_time_optimal, Game, SolveOptions, Verdict};
use crate::model::Network;
use crate::query::Query;
use crate::reach::{SolveError, SolveOutput, SolveRequest};
use std::path::PathBuf;

/// The game options of `keen solve`.
#[derive(Clone, Debug, Default)]
pub struct ControlOptions {
    /// Write the strategies of the winning `control:` queries as JSON to this file.
    pub strategy_out: Option<PathBuf>,
    /// Print the strategies in UPPAAL-TIGA's format.
    pub print_strategy: bool,
    /// Solve `control:` queries time-optimally (as `control_t*` queries always are).
    pub optimal: bool,
}

/// Solves the queries of `req`, games included (`keen solve`).
pub fn solve_command(req: &SolveRequest, opts: &ControlOptions) -> Result<SolveOutput, SolveError> {
    let (net, queries) = crate::reach::load(req)?;
    if !queries
        .iter()
        .any(|q| matches!(q.query, Query::Control { .. }))
    {
        return crate::reach::solve(req);
    }
    let limits = SolveOptions {
        max_states: req.limits.max_states.unwrap_or(usize::MAX),
        timeout: req.limits.timeout,
    };
    let mut text = String::new();
    let mut results = Vec::new();
    let mut strategies = Vec::new();
    let mut codes = Vec::new();
    for item in &queries {
        if !matches!(item.query, Query::Control { .. }) {
            // One reachability query at a time through the reachability front end.
            let one = SolveRequest {
                query: Some(item.query.to_string()),
                query_file: None,
                ..req.clone()
            };
            let out = crate::reach::solve(&one)?;
            text.extend(
                out.text
                    .lines()
                    .filter(|l| !l.starts_with("peak memory"))
                    .map(|l| format!("{l}\n")),
            );
            if let Some(r) = out.json["results"].get(0) {
                results.push(r.clone());
            }
            codes.push(out.exit_code);
            continue;
        }
        let (t, j, code, strategy) = control_query(&net, &item.query, &limits, opts);
        text.push_str(&t);
        results.push(j);
        codes.push(code);
        if let Some(s) = strategy {
            strategies.push(serde_json::json!({ "query": item.query.to_string(), "strategy": s }));
        }
    }
    if let Some(path) = &opts.strategy_out {
        let doc = serde_json::json!({ "model": req.model.display().to_string(), "strategies": strategies });
        let body = serde_json::to_string_pretty(&doc).unwrap_or_default();
        std::fs::write(path, body).map_err(|source| SolveError::Read {
            path: path.display().to_string(),
            source,
        })?;
    }
    // Precedence: input error (2) > limit (3) > negative (1) > ok (0).
    let rank = |c: u8| match c {
        2 => 3,
        3 => 2,
        1 => 1,
        _ => 0,
    };
    let exit_code = codes.into_iter().max_by_key(|&c| rank(c)).unwrap_or(0);
    let json = serde_json::json!({ "model": req.model.display().to_string(), "results": results });
    Ok(SolveOutput {
        text,
        json,
        exit_code,
    })
}

fn result_word(v: Verdict) -> (&'static str, u8) {
    match v {
        Verdict::Winning => ("satisfied", 0),
        Verdict::Losing => ("not satisfied", 1),
        Verdict::Unknown => ("unknown within limits", 3),
    }
}

/// Text, JSON, exit code and strategy JSON of one `control:` query.
fn control_query(
    net: &Network,
    q: &Query,
    limits: &SolveOptions,
    opts: &ControlOptions,
) -> (String, serde_json::Value, u8, Option<serde_json::Value>) {
    let name = q.to_string();
    let timed = opts.optimal
        || matches!(
            q,
            Query::Control {
                time_optimal: Some(_),
                ..
            }
        );
    let solved: Result<(Game<'_>, Option<super::TimeBound>), super::GameError> = if timed {
        solve_time_optimal(net, q, limits).map(|r| (r.game, r.optimal))
    } else {
        solve(net, q, limits).map(|g| (g, None))
    };
    let (game, optimal) = match solved {
        Ok(x) => x,
        Err(e) if e.is_range_limit() => {
            // A valid model beyond the numeric range: unknown within limits, with the reason.
            let limit = e.to_string();
            return (
                format!("{name}: unknown within limits ({limit})\n"),
                serde_json::json!({ "query": name, "result": "unknown within limits", "limit": limit }),
                3,
                None,
            );
        }
        Err(e) => {
            return (
                format!("{name}: error: {e}\n"),
                serde_json::json!({ "query": name, "result": "error", "error": e.to_string() }),
                2,
                None,
            )
        }
    };
    let (result, code) = result_word(game.verdict());
    let st = game.stats();
    let mut text = format!("{name}: {result}\n");
    if let Some(b) = optimal {
        text.push_str(&format!("  optimal worst-case time {b}\n"));
    }
    text.push_str(&format!(
        "  symbolic states {}, explored {}, discrete {}, largest federation {} zones; time {:.3} s\n",
        st.symbolic_states, st.explored, st.discrete_states, st.max_federation, st.seconds
    ));
    let mut j = serde_json::json!({
        "query": name,
        "result": result,
        "states_stored": st.symbolic_states,
        "states_explored": st.explored,
        "discrete_states": st.discrete_states,
        "max_federation": st.max_federation,
        "time_s": st.seconds,
    });
    if let Some(b) = optimal {
        j["optimal_time"] =
            serde_json::json!({ "value": b.value, "strict": b.strict, "text": b.to_string() });
    }
    let mut strategy_json = None;
    if let Some(s) = game.strategy() {
        if opts.print_strategy {
            text.push_str(&s.to_text());
        }
        strategy_json = serde_json::to_value(s.to_json()).ok();
    }
    if let Some(c) = game.counter_strategy(8) {
        text.push_str("  counter-strategy:\n");
        text.extend(c.to_text().lines().map(|l| format!("    {l}\n")));
        j["counter_strategy"] = serde_json::to_value(&c).unwrap_or_default();
    }
    (text, j, code, strategy_json)
}
