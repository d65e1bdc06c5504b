//! The full fit of a force curve, [`FitReport`]: what `roughcontact fit` writes as `fit.json`
//! and what the dynamics read back with `--from-fit` ([`super::read_fit`],
//! [`FitReport::law_at`]). Made by [`super::analyse()`].

use super::local::LocalExponent;
use super::nonlinear::NonlinearFit;
use super::options::{Law, Method};
use super::piecewise::{segment_index, Segment};
use super::window::FitWindow;
use super::PowerLaw;
use serde::{Deserialize, Serialize};

/// One point of the fit window with its fitted value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Residual {
    pub step: usize,
    pub delta_star: f64,
    pub force_star: f64,
    /// k δ*^n of the reported single law.
    pub fitted: f64,
    /// ln P* - ln(k δ*^n).
    pub log_residual: f64,
}

/// The law of a report valid at one δ*, with where it came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LawAt {
    pub k: f64,
    pub n: f64,
    /// Which law was taken and why, e.g. "piecewise segment 2 of 2 (δ* in [..])".
    pub source: String,
}

/// Everything `roughcontact fit` reports (and writes to fit.json). The reported single law
/// (k, n, k_ci, n_ci, r2 by `method`) is serialised at the top level; field access
/// (`report.k`) reads through to it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitReport {
    pub law: Law,
    pub method: Method,
    /// The single power law P* = k δ*^n over the window, by `method`.
    #[serde(flatten)]
    pub single: PowerLaw,
    pub window: FitWindow,
    /// Both single-law fits over the window.
    pub loglog: PowerLaw,
    pub nonlinear: Option<NonlinearFit>,
    pub residuals: Vec<Residual>,
    /// n_loc at every usable point of the curve.
    pub local_exponent: Vec<LocalExponent>,
    /// Stencil half-width used for n_loc.
    pub smoothing: usize,
    /// The piecewise law over the whole curve (empty when the curve is too short).
    pub segments: Vec<Segment>,
    pub breakpoints: Vec<f64>,
    pub breakpoint_ci: Vec<[f64; 2]>,
    pub piecewise_r2: Option<f64>,
    pub warnings: Vec<String>,
}

impl std::ops::Deref for FitReport {
    type Target = PowerLaw;
    fn deref(&self) -> &PowerLaw {
        &self.single
    }
}

impl FitReport {
    /// The piecewise segment holding δ* (the first / last outside the curve) and its 0-based
    /// index; `None` without a piecewise law.
    pub fn segment_at(&self, delta_star: f64) -> Option<(usize, &Segment)> {
        if self.segments.is_empty() {
            return None;
        }
        let i = segment_index(&self.breakpoints, delta_star);
        Some((i, &self.segments[i]))
    }

    /// Whether the law offered downstream is the piecewise one (law = piecewise and fitted).
    pub fn offers_piecewise(&self) -> bool {
        self.law == Law::Piecewise && !self.segments.is_empty()
    }

    /// The law valid at δ*: the piecewise segment holding δ* (law = piecewise), else the
    /// single law (noting when δ* lies outside its window).
    pub fn law_at(&self, delta_star: f64) -> LawAt {
        if let Some((i, s)) = self.segment_at(delta_star).filter(|_| self.law == Law::Piecewise) {
            return LawAt {
                k: s.k,
                n: s.n,
                source: format!(
                    "piecewise segment {} of {} (delta* in [{:.4e}, {:.4e}]) at delta* = {:.4e}",
                    i + 1,
                    self.segments.len(),
                    s.delta_star[0],
                    s.delta_star[1],
                    delta_star
                ),
            };
        }
        let w = &self.window;
        let inside = delta_star >= w.delta_star[0] * (1.0 - 1e-12) && delta_star <= w.delta_star[1] * (1.0 + 1e-12);
        LawAt {
            k: self.k,
            n: self.n,
            source: format!(
                "single power law over steps {}-{} (delta* in [{:.4e}, {:.4e}]){}",
                w.first_step,
                w.last_step,
                w.delta_star[0],
                w.delta_star[1],
                if inside { String::new() } else { format!("; delta* = {delta_star:.4e} is OUTSIDE the fit window") }
            ),
        }
    }

    /// The exponent n valid at the static operating point δ* (see [`FitReport::law_at`]).
    pub fn exponent_at(&self, delta_star: f64) -> f64 {
        self.law_at(delta_star).n
    }
}
