//! The contact law valid at the static operating point, for the dynamics (`--from-fit`).
//!
//! Given a fit report of P* = k δ*^n (single law, or a continuous piecewise law whose
//! segment j holds k_j, n_j on [δ*_j, δ*_{j+1}]) and the static operating point, return the
//! (k, n) of the law that holds there. The operating point is the normalised static
//! interference δ*_s = z_s / L, given
//! - directly (`OperatingPoint::DeltaStar`),
//! - or through the static load (`OperatingPoint::Load`): P*_s = W / (A_0 E'), and
//!   δ*_s = (P*_s / k_j)^(1/n_j) for the segment j whose δ* range contains the result
//!   (a continuous, increasing law has exactly one such segment),
//! - or by default as the geometric middle of the fit window, δ*_s = sqrt(δ*_lo δ*_hi).
//!
//! A point outside the fitted curve's δ* range is an error naming the value and the range;
//! for a single law a point inside the curve but outside the fit window is accepted with a
//! warning in the note. The dynamics then use n (docs/theory.md, the oscillator: ω_s² = n k_d z_s^(n-1)/m with
//! k_d = A_0 E' k / L^n).

use super::report::FitReport;
use crate::error::{require, Error, Result};
use serde::{Deserialize, Serialize};

/// How the static operating point is stated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OperatingPoint {
    /// Normalised static interference δ*_s = z_s / L.
    DeltaStar(f64),
    /// Static load W, nominal length L, nominal area A_0 and effective modulus E' (SI units):
    /// P*_s = W / (A_0 E'), δ*_s from inverting the fitted law.
    Load { load: f64, length: f64, area: f64, e_star: f64 },
    /// The geometric middle of the fit window.
    WindowMiddle,
}

/// The law chosen at the operating point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OperatingLaw {
    pub k: f64,
    pub n: f64,
    /// δ*_s used.
    pub delta_star: f64,
    /// Piecewise segment used (1-based), `None` for a single law.
    pub segment: Option<usize>,
    /// Static interference z_s = δ*_s L in metres (dimensional route only).
    pub z_s: Option<f64>,
    /// Which law, segment or window was taken, and why.
    pub note: String,
}

/// Choose δ*_s from `point` and return the law of `report` valid there (see module docs).
pub fn operating_law(report: &FitReport, point: OperatingPoint) -> Result<OperatingLaw> {
    let piecewise = report.offers_piecewise();
    let w = report.window.delta_star;
    let (delta_star, how, z_s) = match point {
        OperatingPoint::DeltaStar(d) => {
            require(d.is_finite() && d > 0.0, "operating-point", d, "must be finite and > 0")?;
            (d, format!("operating point delta*_s = {d:.6e} given"), None)
        }
        OperatingPoint::WindowMiddle => {
            let d = (w[0] * w[1]).sqrt();
            (d, format!("no operating point given: delta*_s = {d:.6e}, the geometric middle of the fit window [{:.4e}, {:.4e}]", w[0], w[1]), None)
        }
        OperatingPoint::Load { load, length, area, e_star } => {
            for (name, v) in [("static-load", load), ("length", length), ("area", area), ("e-star", e_star)] {
                require(v.is_finite() && v > 0.0, name, v, "must be finite and > 0")?;
            }
            let p = load / (area * e_star);
            let d = invert(report, p, piecewise);
            (d, format!("static load W = {load:e} N gives P*_s = W/(A0 E') = {p:.6e}, delta*_s = {d:.6e} (z_s = {:.6e} m) by inverting the fitted law", d * length), Some(d * length))
        }
    };
    let (lo, hi) = curve_range(report);
    let tol = 1e-9;
    if !(delta_star >= lo * (1.0 - tol) && delta_star <= hi * (1.0 + tol)) {
        return Err(Error::param(
            "operating-point",
            format!("delta*_s = {delta_star:.6e}"),
            &format!("lies outside the fitted curve, delta* in [{lo:.6e}, {hi:.6e}]"),
        ));
    }
    let law = report.law_at(delta_star);
    let segment = report.segment_at(delta_star).filter(|_| piecewise).map(|(i, _)| i + 1);
    let why = if piecewise { "the segment that contains the operating point" } else { "the single fitted law" };
    Ok(OperatingLaw {
        k: law.k,
        n: law.n,
        delta_star,
        segment,
        z_s,
        note: format!("{how}; using {why}: {}; n = {:.6}, k = {:.6e}", law.source, law.n, law.k),
    })
}

/// δ* where the fitted law reaches P*: the segment whose range contains (P*/k_j)^(1/n_j),
/// else (below / above the curve) the first / last segment's extrapolation.
fn invert(report: &FitReport, p: f64, piecewise: bool) -> f64 {
    if !piecewise {
        return (p / report.k).powf(1.0 / report.n);
    }
    let segs = &report.segments;
    let d_of = |j: usize| (p / segs[j].k).powf(1.0 / segs[j].n);
    let tol = 1e-9;
    (0..segs.len())
        .map(d_of)
        .zip(segs)
        .find(|(d, s)| *d >= s.delta_star[0] * (1.0 - tol) && *d <= s.delta_star[1] * (1.0 + tol))
        .map(|(d, _)| d)
        .unwrap_or_else(|| {
            if p < segs[0].k * segs[0].delta_star[0].powf(segs[0].n) {
                d_of(0)
            } else {
                d_of(segs.len() - 1)
            }
        })
}

/// δ* range of the fitted curve: every point the report knows of (window, residuals,
/// local exponents, segments).
fn curve_range(report: &FitReport) -> (f64, f64) {
    let all = report
        .window
        .delta_star
        .iter()
        .copied()
        .chain(report.residuals.iter().map(|r| r.delta_star))
        .chain(report.local_exponent.iter().map(|l| l.delta_star))
        .chain(report.segments.iter().flat_map(|s| s.delta_star));
    all.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| (lo.min(d), hi.max(d)))
}
