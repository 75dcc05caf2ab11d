//! The instance grid of a sweep: which (pictures, windows, flex) triples to run, in a fixed
//! order (pictures, then windows, then flex), so rows never depend on scheduling.

use crate::rover::RoverParams;

use super::SweepError;

/// The three axes of the rover family to sweep.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Grid {
    /// Picture counts N.
    pub pictures: Vec<u32>,
    /// Visibility window counts K.
    pub windows: Vec<u32>,
    /// End tolerances F (seconds).
    pub flex: Vec<u32>,
}

impl Default for Grid {
    /// The paper's 60 instances.
    fn default() -> Self {
        Grid {
            pictures: crate::rover::FAMILY_PICTURES.collect(),
            windows: crate::rover::FAMILY_WINDOWS.collect(),
            flex: crate::rover::FAMILY_FLEX.to_vec(),
        }
    }
}

impl Grid {
    /// Every instance, pictures-major, each validated by the generator's own rules.
    pub fn instances(&self) -> Result<Vec<RoverParams>, SweepError> {
        let mut out = Vec::new();
        for &pictures in &self.pictures {
            for &windows in &self.windows {
                for &flex in &self.flex {
                    let p = RoverParams {
                        pictures,
                        windows,
                        flex,
                    };
                    p.validate().map_err(|e| SweepError::Grid(e.to_string()))?;
                    out.push(p);
                }
            }
        }
        if out.is_empty() {
            return Err(SweepError::Grid("the grid has no instance".into()));
        }
        Ok(out)
    }
}

/// Parses an axis: `3`, `1..5` (inclusive), `0,10,20`, or a comma list of those
/// (`1..2,5`). Values come out sorted, without duplicates.
pub fn parse_axis(text: &str) -> Result<Vec<u32>, SweepError> {
    let bad = |why: &str| SweepError::Grid(format!("`{text}`: {why}"));
    let num = |s: &str| {
        s.trim()
            .parse::<u32>()
            .map_err(|_| bad(&format!("`{}` is not a non-negative integer", s.trim())))
    };
    let mut out = Vec::new();
    for part in text.split(',') {
        if part.trim().is_empty() {
            return Err(bad("empty item"));
        }
        match part.split_once("..") {
            Some((lo, hi)) => {
                let hi = hi.strip_prefix('=').unwrap_or(hi);
                let (lo, hi) = (num(lo)?, num(hi)?);
                if lo > hi {
                    return Err(bad(&format!("empty range {lo}..{hi}")));
                }
                if hi - lo > 1000 {
                    return Err(bad("range longer than 1000 values"));
                }
                out.extend(lo..=hi);
            }
            None => out.push(num(part)?),
        }
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse() {
        assert_eq!(parse_axis("1..5").unwrap(), vec![1, 2, 3, 4, 5]);
        assert_eq!(parse_axis("1..=2").unwrap(), vec![1, 2]);
        assert_eq!(parse_axis("20,0,10,10").unwrap(), vec![0, 10, 20]);
        assert_eq!(parse_axis(" 3 ").unwrap(), vec![3]);
        assert_eq!(parse_axis("1..2,5").unwrap(), vec![1, 2, 5]);
        for bad in ["", "a", "5..1", "1,,2", "-1", "1..", "0..100000"] {
            assert!(parse_axis(bad).is_err(), "{bad:?} accepted");
        }
    }

    #[test]
    fn default_grid_is_the_family_in_order() {
        let g = Grid::default().instances().unwrap();
        let f: Vec<_> = RoverParams::family().collect();
        assert_eq!(g, f);
        assert_eq!(g.len(), 60);
    }

    #[test]
    fn invalid_instances_are_errors() {
        let g = Grid {
            pictures: vec![1],
            windows: vec![9],
            flex: vec![0],
        };
        assert!(matches!(g.instances(), Err(SweepError::Grid(_))));
        let empty = Grid {
            pictures: vec![],
            windows: vec![1],
            flex: vec![0],
        };
        assert!(empty.instances().is_err());
    }
}
