//! The fit window: the range of a force curve's points over which the single power law is
//! fitted, chosen by a [`WindowChoice`].
//!
//! Automatic window: the longest run of consecutive points (at least [`MIN_WINDOW_POINTS`])
//! over which every n_loc_i lies within its band ± (tolerance + z·se_i) of the run's own
//! log-log slope ([`super::noise`]: the band widens with the noise of n_loc); among runs of
//! equal length the one with the smallest largest excess |n_loc_i - slope| - band_i. When no
//! run holds, the shortest run with the smallest largest excess.
//!
//! Cost: for one run length, every start is tried in O(1) each (the run's slope from prefix
//! sums, [`super::sums`]; the band limits max(n_loc - band), min(n_loc + band) from monotone
//! deques), O(m) per length. Up to [`EXACT_SCAN_POINTS`] points every length is tried from the
//! longest down (O(m²)); beyond, the longest length that holds is found by bisection on the
//! length (O(m log m)), exact when a run that holds contains shorter runs that hold (true up
//! to the drift of a sub-run's own slope).

use super::options::WindowChoice;
use super::sums::LinePrefix;
use crate::error::{require, Result};
use serde::{Deserialize, Serialize};

/// Fewest points an automatic window may hold.
pub const MIN_WINDOW_POINTS: usize = 5;

/// Curves up to this many points try every run length (see the module doc).
pub const EXACT_SCAN_POINTS: usize = 4096;

/// The window actually used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitWindow {
    /// "auto", "all", "steps" or "delta".
    pub rule: String,
    /// First and last step (1-based rows of the input curve) in the window.
    pub first_step: usize,
    pub last_step: usize,
    /// δ* of the first and last point in the window.
    pub delta_star: [f64; 2],
    pub points: usize,
    /// The n_loc tolerance (auto rule).
    pub tolerance: Option<f64>,
    /// Whether the window holds every usable point.
    pub whole_curve: bool,
}

/// A usable row of the curve: its 1-based step, δ* and P*.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    pub step: usize,
    pub delta_star: f64,
    pub force_star: f64,
}

/// Indices (into `rows`, inclusive) of the window `choice` selects; `nloc` holds n_loc at
/// every row and `band` the half-width of its band (tolerance + z·se) for the automatic rule.
pub fn select(choice: WindowChoice, rows: &[Row], nloc: &[f64], band: &[f64]) -> Result<(usize, usize)> {
    let inside = |keep: &dyn Fn(&Row) -> bool| -> Result<(usize, usize)> {
        let idx: Vec<usize> = (0..rows.len()).filter(|&i| keep(&rows[i])).collect();
        require(idx.len() >= 3, "window", choice, "holds fewer than 3 usable points")?;
        Ok((idx[0], idx[idx.len() - 1]))
    };
    match choice {
        WindowChoice::All => Ok((0, rows.len() - 1)),
        WindowChoice::Auto => Ok(auto(rows, nloc, band)),
        WindowChoice::Steps { first, last } => {
            // A window reaching past the curve would be clamped silently to the rows there are.
            let (lo, hi) = (rows.first().map_or(0, |r| r.step), rows.last().map_or(0, |r| r.step));
            require(
                last <= hi,
                "window",
                choice,
                &format!("reaches past the data: the curve's usable rows are steps {lo} to {hi}, the window asks for {first} to {last}"),
            )?;
            inside(&|r| r.step >= first && r.step <= last)
        }
        WindowChoice::Delta { lo, hi } => {
            // The same for δ*: a bound outside the usable rows' range would be clamped silently.
            let (first, last) = (rows.first().map_or(0.0, |r| r.delta_star), rows.last().map_or(0.0, |r| r.delta_star));
            let slack = 1e-12 * last.abs();
            require(
                lo >= first - slack && hi <= last + slack,
                "window",
                choice,
                &format!(
                    "is wider than the data: the curve's usable rows span δ* = {} to {}, the window asks for {} to {}",
                    crate::error::number(first),
                    crate::error::number(last),
                    crate::error::number(lo),
                    crate::error::number(hi)
                ),
            )?;
            inside(&|r| r.delta_star >= lo && r.delta_star <= hi)
        }
    }
}

/// The window record for rows `lo..=hi` of `rows`.
pub fn describe(choice: WindowChoice, rows: &[Row], (lo, hi): (usize, usize), tol: f64) -> FitWindow {
    FitWindow {
        rule: choice.rule().into(),
        first_step: rows[lo].step,
        last_step: rows[hi].step,
        delta_star: [rows[lo].delta_star, rows[hi].delta_star],
        points: hi - lo + 1,
        tolerance: (choice == WindowChoice::Auto).then_some(tol),
        whole_curve: lo == 0 && hi == rows.len() - 1,
    }
}

/// The automatic window (see the module doc).
fn auto(rows: &[Row], nloc: &[f64], band: &[f64]) -> (usize, usize) {
    let m = rows.len();
    let logs: Vec<(f64, f64)> = rows.iter().map(|r| (r.delta_star.ln(), r.force_star.ln())).collect();
    let runs = Runs::new(&logs, nloc, band);
    let min_len = MIN_WINDOW_POINTS.min(m);
    let holds = |len: usize| runs.best(len).filter(|b| b.1 <= 0.0);
    let found = if m <= EXACT_SCAN_POINTS {
        (min_len..=m).rev().find_map(|len| holds(len).map(|b| (b.0, len)))
    } else if let Some(b) = holds(m) {
        Some((b.0, m))
    } else if let Some(mut good) = holds(min_len).map(|b| (b.0, min_len)) {
        let mut bad = m; // holds(good.1), not holds(bad)
        while bad - good.1 > 1 {
            let mid = good.1 + (bad - good.1) / 2;
            match holds(mid) {
                Some(b) => good = (b.0, mid),
                None => bad = mid,
            }
        }
        Some(good)
    } else {
        None
    };
    let (lo, len) = found.unwrap_or_else(|| (runs.best(min_len).map_or(0, |b| b.0), min_len));
    (lo, lo + len - 1)
}

/// The runs of consecutive points: slopes from prefix sums, band limits from sliding extrema.
struct Runs {
    prefix: LinePrefix,
    /// n_loc - band and n_loc + band at every point.
    low: Vec<f64>,
    high: Vec<f64>,
}

impl Runs {
    fn new(logs: &[(f64, f64)], nloc: &[f64], band: &[f64]) -> Runs {
        Runs {
            prefix: LinePrefix::new(logs),
            low: nloc.iter().zip(band).map(|(v, b)| v - b).collect(),
            high: nloc.iter().zip(band).map(|(v, b)| v + b).collect(),
        }
    }

    /// Among the runs of `len` points, the first with the smallest largest excess of
    /// |n_loc - slope| over the band: (start, excess); the run holds when excess ≤ 0.
    fn best(&self, len: usize) -> Option<(usize, f64)> {
        let m = self.low.len();
        if len == 0 || len > m {
            return None;
        }
        let mut max_low = SlidingExtremum::new(len, |a, b| a >= b);
        let mut min_high = SlidingExtremum::new(len, |a, b| a <= b);
        let mut best: Option<(usize, f64)> = None;
        for i in 0..m {
            max_low.push(i, self.low[i]);
            min_high.push(i, self.high[i]);
            if i + 1 < len {
                continue;
            }
            let lo = i + 1 - len;
            let Some(f) = self.prefix.line(lo, i) else { continue };
            let excess = (max_low.value() - f.slope).max(f.slope - min_high.value());
            if best.is_none_or(|b| excess < b.1) {
                best = Some((lo, excess));
            }
        }
        best
    }
}

/// The extremum (by `keep(a, b)`: a dominates b) of the last `width` values pushed, by a
/// monotone deque: O(1) amortised per push.
struct SlidingExtremum<F: Fn(f64, f64) -> bool> {
    width: usize,
    keep: F,
    deque: std::collections::VecDeque<(usize, f64)>,
}

impl<F: Fn(f64, f64) -> bool> SlidingExtremum<F> {
    fn new(width: usize, keep: F) -> Self {
        SlidingExtremum { width, keep, deque: std::collections::VecDeque::new() }
    }
    fn push(&mut self, i: usize, v: f64) {
        while self.deque.back().is_some_and(|&(_, b)| (self.keep)(v, b)) {
            self.deque.pop_back();
        }
        self.deque.push_back((i, v));
        while self.deque.front().is_some_and(|&(j, _)| j + self.width <= i) {
            self.deque.pop_front();
        }
    }
    fn value(&self) -> f64 {
        self.deque.front().map_or(f64::NAN, |&(_, v)| v)
    }
}
