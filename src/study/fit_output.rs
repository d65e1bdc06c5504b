//! Files of one power-law fit, shared by `roughcontact fit` and the study: `fit.json` (the
//! [`FitReport`], read back by `--from-fit`), `fit_points.csv` (every point with its n_loc,
//! fitted values and whether it is in the window) and `fit.svg` (log-log data with the single
//! and piecewise laws, n_loc against δ* beside it). On long curves (measured indentation
//! data: 10⁶ rows) the per-point lists of fit.json (`residuals`, `local_exponent`) and the
//! figure's points are thinned to at most [`MAX_PER_POINT`] evenly strided rows, said in
//! fit.json's `per_point`; fit_points.csv keeps every row.

use crate::error::{Error, Result};
use crate::fit::FitReport;
use crate::plot::{side_by_side, LinePlot, Style};
use crate::report::OutputDir;
use std::path::PathBuf;

/// Write fit.json, fit_points.csv and fit.svg under `prefix` (e.g. "" or "cases/d2.4-") in
/// `out`; `curve` is the (δ*, P*) input of the fit. Returns the paths written.
pub fn write_fit_files(
    out: &OutputDir,
    prefix: &str,
    curve: &[(f64, f64)],
    report: &FitReport,
    title: &str,
) -> Result<Vec<PathBuf>> {
    let json = serde_json::to_string_pretty(&report_json(report)?).map_err(serialise)?;
    let mut files = vec![out.write(&format!("{prefix}fit.json"), json.as_bytes())?];
    files.push(out.write_csv(&format!("{prefix}fit_points.csv"), &POINT_HEADER, &point_rows(curve, report))?);
    files.push(out.write(&format!("{prefix}fit.svg"), fit_figure(curve, report, title)?.as_bytes())?);
    Ok(files)
}

fn serialise(detail: serde_json::Error) -> Error {
    Error::Serialise { what: "fit report".into(), detail }
}

/// The most per-point rows fit.json and the figure hold.
pub const MAX_PER_POINT: usize = 4000;

/// Every `stride`-th item of `v` and its last one, the stride making at most `max` items.
fn strided<T: Clone>(v: &[T], max: usize) -> Vec<T> {
    if v.len() <= max {
        return v.to_vec();
    }
    let stride = v.len().div_ceil(max - 1);
    let mut out: Vec<T> = v.iter().step_by(stride).cloned().collect();
    if !(v.len() - 1).is_multiple_of(stride) {
        out.extend(v.last().cloned());
    }
    out
}

/// The report as fit.json holds it (and `fit --json` prints it): its per-point lists thinned to
/// [`MAX_PER_POINT`] rows, with `per_point` saying how many rows there are and how many are kept.
pub fn report_json(report: &FitReport) -> Result<serde_json::Value> {
    let rows = report.local_exponent.len().max(report.residuals.len());
    let mut shown = report.clone();
    shown.local_exponent = strided(&report.local_exponent, MAX_PER_POINT);
    shown.residuals = strided(&report.residuals, MAX_PER_POINT);
    let mut v = serde_json::to_value(&shown).map_err(serialise)?;
    v["per_point"] = serde_json::json!({
        "rows": rows,
        "kept": shown.local_exponent.len().max(shown.residuals.len()),
        "note": if rows > MAX_PER_POINT {
            format!("residuals and local_exponent thinned to every {}-th row (and the last); fit_points.csv has every row", rows.div_ceil(MAX_PER_POINT - 1))
        } else {
            "every row".to_string()
        },
    });
    Ok(v)
}

const POINT_HEADER: [&str; 7] =
    ["step", "delta_star", "force_star", "n_loc", "fitted_single", "fitted_piecewise", "in_window"];

/// One row per usable point of the curve (δ*, P* > 0).
fn point_rows(curve: &[(f64, f64)], r: &FitReport) -> Vec<Vec<f64>> {
    let usable = curve.iter().enumerate().filter(|(_, p)| p.0 > 0.0 && p.1 > 0.0);
    usable
        .zip(&r.local_exponent)
        .map(|((i, &(x, y)), e)| {
            let step = i + 1;
            let inside = step >= r.window.first_step && step <= r.window.last_step;
            vec![step as f64, x, y, e.n_loc, r.k * x.powf(r.n), piecewise_eval(r, x), inside as u8 as f64]
        })
        .collect()
}

/// P* of the report's piecewise law at δ* (0 when there is none).
fn piecewise_eval(r: &FitReport, x: f64) -> f64 {
    r.segment_at(x).map_or(0.0, |(_, s)| s.k * x.powf(s.n))
}

/// The two-panel figure: P* against δ* (log-log) with the fits, and n_loc against δ*.
pub fn fit_figure(curve: &[(f64, f64)], r: &FitReport, title: &str) -> Result<String> {
    let all: Vec<(f64, f64)> = curve.iter().copied().filter(|p| p.0 > 0.0 && p.1 > 0.0).collect();
    // Thinned for drawing: the first and last points stay, so the axes' ranges do not change.
    let pts = strided(&all, MAX_PER_POINT);
    let w = r.window.delta_star;
    let in_window: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.0 >= w[0] && p.0 <= w[1]).collect();
    let span = |a: f64, b: f64| -> Vec<f64> { (0..=60).map(|i| a * (b / a).powf(i as f64 / 60.0)).collect() };
    let (x0, x1) = (pts[0].0, pts[pts.len() - 1].0);
    let mut left = LinePlot::new(&format!("{title}: P* = k δ*^n"), "δ* = δ / L", "P* = P / (A₀ E')").log_log();
    left.size = Some((700, 520));
    left.add("all points", pts.clone(), Style::Points, 7);
    left.add("fit window", in_window, Style::Points, 0);
    left.add(
        &format!("single: k = {:.4}, n = {:.4} (steps {}-{})", r.k, r.n, r.window.first_step, r.window.last_step),
        span(x0, x1).into_iter().map(|x| (x, r.k * x.powf(r.n))).collect(),
        Style::Solid,
        1,
    );
    if !r.segments.is_empty() {
        let ns: Vec<String> = r.segments.iter().map(|s| format!("{:.3}", s.n)).collect();
        left.add(
            &format!("piecewise: n = {}", ns.join(", ")),
            span(x0, x1).into_iter().map(|x| (x, piecewise_eval(r, x))).collect(),
            Style::Dashed,
            2,
        );
    }
    let mut right = LinePlot::new("local exponent n_loc = d ln P* / d ln δ*", "δ* = δ / L", "n_loc");
    right.log_x = true;
    right.size = Some((700, 520));
    let n_loc: Vec<(f64, f64)> = r.local_exponent.iter().map(|e| (e.delta_star, e.n_loc)).collect();
    right.add("n_loc", strided(&n_loc, MAX_PER_POINT), Style::LinePoints, 0);
    right.add(&format!("single n = {:.4}", r.n), vec![(x0, r.n), (x1, r.n)], Style::Solid, 1);
    if let Some(tol) = r.window.tolerance {
        right.add(&format!("window, n ± {tol}"), vec![(w[0], r.n + tol), (w[1], r.n + tol)], Style::Dashed, 3);
        right.add("", vec![(w[0], r.n - tol), (w[1], r.n - tol)], Style::Dashed, 3);
    }
    for s in &r.segments {
        right.add("", vec![(s.delta_star[0], s.n), (s.delta_star[1], s.n)], Style::Dashed, 2);
    }
    side_by_side(&[&left, &right])
}

#[cfg(test)]
mod tests {
    use super::strided;

    #[test]
    fn thinning_keeps_the_ends_and_at_most_the_limit() {
        let v: Vec<usize> = (0..1_000_003).collect();
        let t = strided(&v, 4000);
        assert!(t.len() <= 4000 && t.len() > 3900, "{}", t.len());
        assert_eq!((t[0], *t.last().unwrap()), (0, 1_000_002));
        assert!(t.windows(2).all(|w| w[1] > w[0]));
        let short: Vec<usize> = (0..10).collect();
        assert_eq!(strided(&short, 4000), short);
    }
}
