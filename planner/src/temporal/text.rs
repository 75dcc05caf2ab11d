//! Our plain text STNU format (documented in `FORMAT.md` next to this file).
//!
//! ```text
//! # a comment
//! point Z                    # declares a time point (optional: links declare their ends)
//! req A B [2, 5]             # requirement  B − A ∈ [2, 5]; bounds may be -inf / +inf
//! ctg A C [1, 10]            # contingent link: nature picks C − A in [1, 10]
//! ```
//!
//! As in the CSTNU Tool's files, a point named `Z` is the origin: every point is at or after
//! it ([`super::after_origin`]). A file that declares no time point is refused.

use super::{after_origin, Position, Stnu, TemporalError, TimePointId};

struct Line<'a> {
    file: &'a str,
    line: usize,
    text: &'a str,
    pos: usize,
}

impl<'a> Line<'a> {
    fn error(&self, at: usize, message: impl Into<String>) -> TemporalError {
        TemporalError::Parse {
            file: self.file.to_string(),
            position: Position {
                line: self.line,
                column: self.text[..at].chars().count() + 1,
            },
            message: message.into(),
        }
    }

    fn skip_spaces(&mut self) {
        while self.text[self.pos..].starts_with([' ', '\t']) {
            self.pos += 1;
        }
    }

    fn at_end(&mut self) -> bool {
        self.skip_spaces();
        self.pos == self.text.len()
    }

    /// A word: anything up to whitespace, `[`, `]` or `,`.
    fn word(&mut self, what: &str) -> Result<(usize, &'a str), TemporalError> {
        self.skip_spaces();
        let start = self.pos;
        let rest = &self.text[start..];
        let len = rest
            .find(|c: char| c.is_whitespace() || matches!(c, '[' | ']' | ','))
            .unwrap_or(rest.len());
        if len == 0 {
            return Err(self.error(start, format!("expected {what}")));
        }
        self.pos += len;
        Ok((start, &rest[..len]))
    }

    fn punct(&mut self, c: char) -> Result<(), TemporalError> {
        self.skip_spaces();
        if self.text[self.pos..].starts_with(c) {
            self.pos += 1;
            Ok(())
        } else {
            Err(self.error(self.pos, format!("expected `{c}`")))
        }
    }

    fn bound(&mut self, infinite: &str) -> Result<Option<i64>, TemporalError> {
        let (at, w) = self.word("a bound")?;
        match w {
            "-inf" | "-INF" if infinite == "-inf" => Ok(None),
            "inf" | "+inf" | "INF" | "+INF" if infinite == "+inf" => Ok(None),
            _ => w.parse::<i64>().map(Some).map_err(|_| {
                self.error(at, format!("`{w}` is not an integer bound (or {infinite})"))
            }),
        }
    }

    fn interval(&mut self) -> Result<(usize, Option<i64>, Option<i64>), TemporalError> {
        self.skip_spaces();
        let at = self.pos;
        self.punct('[')?;
        let lo = self.bound("-inf")?;
        self.punct(',')?;
        let hi = self.bound("+inf")?;
        self.punct(']')?;
        Ok((at, lo, hi))
    }
}

fn point(net: &mut Stnu, name: &str) -> TimePointId {
    match net.time_point(name) {
        Some(x) => x,
        None => net.add_time_point(name).expect("name is new"),
    }
}

/// Reads our text format; `file` names the input in error messages.
pub fn read_text(file: &str, input: &str) -> Result<Stnu, TemporalError> {
    let mut net = Stnu::new();
    for (i, raw) in input.lines().enumerate() {
        let text = raw.split('#').next().unwrap_or("").trim_end();
        let mut line = Line {
            file,
            line: i + 1,
            text,
            pos: 0,
        };
        if line.at_end() {
            continue;
        }
        let (at, keyword) = line.word("a keyword")?;
        match keyword {
            "point" => {
                while !line.at_end() {
                    let (at, name) = line.word("a time point name")?;
                    if net.time_point(name).is_some() {
                        return Err(line.error(at, format!("time point `{name}` declared twice")));
                    }
                    point(&mut net, name);
                }
            }
            "req" | "ctg" => {
                let (_, a) = line.word("a time point name")?;
                let (_, b) = line.word("a time point name")?;
                let (at_interval, lo, hi) = line.interval()?;
                if !line.at_end() {
                    return Err(line.error(line.pos, "unexpected text after the interval"));
                }
                let (a, b) = (point(&mut net, a), point(&mut net, b));
                let added = if keyword == "req" {
                    net.add_requirement(a, b, lo, hi)
                } else {
                    match (lo, hi) {
                        (Some(lo), Some(hi)) => net.add_contingent(a, b, lo, hi),
                        _ => {
                            return Err(line.error(at_interval, "contingent bounds must be finite"))
                        }
                    }
                };
                added.map_err(|e| line.error(at_interval, e.to_string()))?;
            }
            _ => {
                return Err(line.error(
                    at,
                    format!("unknown keyword `{keyword}` (expected point, req or ctg)"),
                ))
            }
        }
    }
    if net.is_empty() {
        return Err(TemporalError::Parse {
            file: file.to_string(),
            position: Position { line: 1, column: 1 },
            message: "no time point: an empty file is not a network".into(),
        });
    }
    after_origin(&mut net);
    Ok(net)
}

/// Writes our text format; `read_text` of the result gives back the same network.
pub fn write_text(net: &Stnu) -> String {
    let mut out = String::from("# STNU, keen text format\n");
    for x in net.time_points() {
        out.push_str(&format!("point {}\n", net.name(x)));
    }
    let b = |v: Option<i64>, inf: &str| v.map_or(inf.to_string(), |v| v.to_string());
    for r in net.requirements() {
        out.push_str(&format!(
            "req {} {} [{}, {}]\n",
            net.name(r.from),
            net.name(r.to),
            b(r.lower, "-inf"),
            b(r.upper, "+inf")
        ));
    }
    for c in net.contingents() {
        out.push_str(&format!(
            "ctg {} {} [{}, {}]\n",
            net.name(c.activation),
            net.name(c.contingent),
            c.lower,
            c.upper
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_errors() {
        let src =
            "# demo\npoint Z\nreq Z A [0, +inf]\nctg A C [1, 10]  # nature\nreq C X [-inf, 3]\n";
        let net = read_text("demo", src).unwrap();
        assert_eq!(net.len(), 4);
        let again = read_text("again", &write_text(&net)).unwrap();
        assert_eq!(write_text(&again), write_text(&net));
        let err = read_text("bad", "req A B [1, x]").unwrap_err().to_string();
        assert_eq!(err, "bad:1:13: `x` is not an integer bound (or +inf)");
        let err = read_text("bad", "\nctg A C [5, 1]")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("bad:2:9: link A -> C: lower bound 5"),
            "{err}"
        );
        assert!(read_text("bad", "frob A").is_err());
        assert!(read_text("bad", "ctg A C [1, inf]").is_err());
    }
}
