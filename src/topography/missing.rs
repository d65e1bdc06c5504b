//! Missing points (NaN heights, the X3P invalid marker): counted, then refused or filled by a
//! stated rule. `Neighbours` fills from the outside in: each pass gives every missing point
//! with at least one defined 4-neighbour the mean of those neighbours, until none is left
//! (a discrete harmonic-like fill that keeps the surface continuous). `Mean` puts the mean of
//! the defined heights.

use super::Topography;
use crate::error::{Error, Result};
use serde::Serialize;

/// What to do with missing points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FillRule {
    /// An error when any point is missing.
    Refuse,
    /// The mean of the defined heights.
    Mean,
    /// Layer by layer, the mean of the defined 4-neighbours.
    Neighbours,
}

impl FillRule {
    pub fn parse(s: &str) -> Result<FillRule> {
        match s {
            "refuse" => Ok(FillRule::Refuse),
            "mean" => Ok(FillRule::Mean),
            "neighbours" | "neighbors" => Ok(FillRule::Neighbours),
            _ => Err(Error::param("missing", s, "the rule for missing points is one of refuse, mean, neighbours")),
        }
    }
    pub fn describe(self) -> &'static str {
        match self {
            FillRule::Refuse => "refused",
            FillRule::Mean => "filled with the mean height",
            FillRule::Neighbours => "filled layer by layer with the mean of their defined 4-neighbours",
        }
    }
}

/// Fill the missing points of `t` by `rule`; returns how many there were.
pub fn fill(t: &mut Topography, rule: FillRule) -> Result<usize> {
    let missing = t.missing();
    if missing == 0 {
        return Ok(0);
    }
    if missing == t.z.len() {
        return Err(Error::Numerical { context: "missing points".into(), detail: "every height is missing".into() });
    }
    match rule {
        FillRule::Refuse => Err(Error::param(
            "missing",
            "refuse",
            &format!(
                "{missing} of {} points are missing (NaN or invalid); choose the rule mean or neighbours",
                t.z.len()
            ),
        )),
        FillRule::Mean => {
            let defined: Vec<f64> = t.z.iter().cloned().filter(|v| v.is_finite()).collect();
            let mean = defined.iter().sum::<f64>() / defined.len() as f64;
            t.z.iter_mut().filter(|v| !v.is_finite()).for_each(|v| *v = mean);
            Ok(missing)
        }
        FillRule::Neighbours => {
            let (nx, ny) = (t.nx, t.ny);
            let mut todo: Vec<usize> = (0..t.z.len()).filter(|&p| !t.z[p].is_finite()).collect();
            while !todo.is_empty() {
                let mut filled = Vec::new();
                let mut left = Vec::new();
                for &p in &todo {
                    let (i, j) = (p / ny, p % ny);
                    let mut acc = (0.0, 0usize);
                    let mut take = |q: usize| {
                        if t.z[q].is_finite() {
                            acc = (acc.0 + t.z[q], acc.1 + 1);
                        }
                    };
                    if i > 0 {
                        take(p - ny);
                    }
                    if i + 1 < nx {
                        take(p + ny);
                    }
                    if j > 0 {
                        take(p - 1);
                    }
                    if j + 1 < ny {
                        take(p + 1);
                    }
                    if acc.1 > 0 {
                        filled.push((p, acc.0 / acc.1 as f64));
                    } else {
                        left.push(p);
                    }
                }
                for (p, v) in filled {
                    t.z[p] = v;
                }
                todo = left;
            }
            Ok(missing)
        }
    }
}
