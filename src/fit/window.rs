//! The fit window: the range of a force curve's points over which the single power law is
//! fitted, chosen by a [`WindowChoice`].
//!
//! Automatic window: the longest run of consecutive points (at least [`MIN_WINDOW_POINTS`])
//! over which every n_loc lies within ± `tolerance` of the run's own log-log slope; among
//! runs of equal length the one with the smallest largest deviation. When no run holds, the
//! shortest run with the smallest largest deviation.

use super::options::WindowChoice;
use crate::error::{require, Result};
use serde::{Deserialize, Serialize};

/// Fewest points an automatic window may hold.
pub const MIN_WINDOW_POINTS: usize = 5;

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
/// every row and `tol` the n_loc tolerance of the automatic rule.
pub fn select(choice: WindowChoice, rows: &[Row], nloc: &[f64], tol: f64) -> Result<(usize, usize)> {
    let inside = |keep: &dyn Fn(&Row) -> bool| -> Result<(usize, usize)> {
        let idx: Vec<usize> = (0..rows.len()).filter(|&i| keep(&rows[i])).collect();
        require(idx.len() >= 3, "window", choice, "holds fewer than 3 usable points")?;
        Ok((idx[0], idx[idx.len() - 1]))
    };
    match choice {
        WindowChoice::All => Ok((0, rows.len() - 1)),
        WindowChoice::Auto => Ok(auto(rows, nloc, tol)),
        WindowChoice::Steps { first, last } => inside(&|r| r.step >= first && r.step <= last),
        WindowChoice::Delta { lo, hi } => inside(&|r| r.delta_star >= lo && r.delta_star <= hi),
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
fn auto(rows: &[Row], nloc: &[f64], tol: f64) -> (usize, usize) {
    let m = rows.len();
    let logs: Vec<(f64, f64)> = rows.iter().map(|r| (r.delta_star.ln(), r.force_star.ln())).collect();
    let min_len = MIN_WINDOW_POINTS.min(m);
    for len in (min_len..=m).rev() {
        if let Some((lo, worst)) = best_run(&logs, nloc, len) {
            if worst <= tol {
                return (lo, lo + len - 1);
            }
        }
    }
    // Nothing holds: the shortest window with the smallest deviation.
    let lo = best_run(&logs, nloc, min_len).map_or(0, |b| b.0);
    (lo, lo + min_len - 1)
}

/// Among the runs of `len` consecutive points, the first with the smallest largest deviation
/// of n_loc from the run's own log-log slope: (start, deviation).
fn best_run(logs: &[(f64, f64)], nloc: &[f64], len: usize) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for lo in 0..=logs.len() - len {
        let Some(f) = super::line(&logs[lo..lo + len]) else { continue };
        let worst = nloc[lo..lo + len].iter().map(|v| (v - f.slope).abs()).fold(0.0, f64::max);
        if best.is_none_or(|b| worst < b.1) {
            best = Some((lo, worst));
        }
    }
    best
}
