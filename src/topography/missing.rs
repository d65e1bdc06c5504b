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
            let mean = mean(&defined);
            t.z.iter_mut().filter(|v| !v.is_finite()).for_each(|v| *v = mean);
            Ok(missing)
        }
        FillRule::Neighbours => {
            fill_neighbours(t);
            Ok(missing)
        }
    }
}

/// The mean of finite values, without overflow (each value divided by the count first, so
/// heights near the largest f64 average to a finite value).
fn mean(v: &[f64]) -> f64 {
    let n = v.len() as f64;
    v.iter().map(|x| x / n).sum()
}

/// The layered fill: pass k gives every missing point with a point defined before pass k
/// among its 4-neighbours the mean of those. Each point is visited a bounded number of times
/// (the next layer is found from the neighbours of the points just filled), so the work is
/// O(nx ny) whatever the pattern; a point is marked filled by a flag, never by the
/// finiteness of its value, so no pass can repeat.
fn fill_neighbours(t: &mut Topography) {
    let (nx, ny) = (t.nx, t.ny);
    let mut defined: Vec<bool> = t.z.iter().map(|v| v.is_finite()).collect();
    let neighbours = |p: usize| {
        let (i, j) = (p / ny, p % ny);
        [(i > 0).then(|| p - ny), (i + 1 < nx).then(|| p + ny), (j > 0).then(|| p - 1), (j + 1 < ny).then(|| p + 1)]
            .into_iter()
            .flatten()
    };
    let mut queued = vec![false; t.z.len()];
    let mut layer: Vec<usize> = Vec::new();
    for p in 0..t.z.len() {
        if !defined[p] && neighbours(p).any(|q| defined[q]) {
            queued[p] = true;
            layer.push(p);
        }
    }
    while !layer.is_empty() {
        let values: Vec<f64> = layer
            .iter()
            .map(|&p| {
                let near: Vec<f64> = neighbours(p).filter(|&q| defined[q]).map(|q| t.z[q]).collect();
                mean(&near)
            })
            .collect();
        for (&p, v) in layer.iter().zip(values) {
            t.z[p] = v;
            defined[p] = true;
        }
        let mut next = Vec::new();
        for &p in &layer {
            for q in neighbours(p) {
                if !defined[q] && !queued[q] {
                    queued[q] = true;
                    next.push(q);
                }
            }
        }
        layer = next;
    }
}
