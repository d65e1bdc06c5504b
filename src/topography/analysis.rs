//! The whole analysis of a topography: missing points filled (or refused), detrended, then its
//! moments ([`super::moments`]), PSDs ([`super::psd`]), Hurst exponent and dimension from the
//! PSD and from the structure function ([`super::hurst`]), and the height histogram.

use super::detrend::{self, Detrend, Removed};
use super::histogram::{histogram, Histogram};
use super::hurst::{self, HurstFit};
use super::missing::{self, FillRule};
use super::moments::{moments, Moments};
use super::psd::{self, Psd, Window};
use super::Topography;
use crate::error::{Error, Result};
use serde::Serialize;

/// Choices of the analysis.
#[derive(Debug, Clone)]
pub struct Options {
    pub detrend: Detrend,
    pub missing: FillRule,
    pub window: Window,
    /// PSD fit range (1/m); default [`hurst::default_q_range`].
    pub q_range: Option<[f64; 2]>,
    /// Histogram bins.
    pub bins: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            detrend: Detrend::Plane,
            missing: FillRule::Neighbours,
            window: Window::Hann,
            q_range: None,
            bins: 50,
        }
    }
}

/// Structure function S(τ) (m²) at lags τ (m).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Structure {
    pub tau: Vec<f64>,
    pub s: Vec<f64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Analysis {
    pub nx: usize,
    pub ny: usize,
    pub dx: f64,
    pub dy: f64,
    pub missing_points: usize,
    pub missing_rule: FillRule,
    pub detrend: Detrend,
    pub removed: Removed,
    pub window: Window,
    #[serde(flatten)]
    pub moments: Moments,
    pub hurst: Option<f64>,
    pub hurst_ci: Option<[f64; 2]>,
    pub dimension: Option<f64>,
    /// The PSD fit (range in 1/m).
    pub hurst_fit: Option<HurstFit>,
    /// The structure-function fit (range in m).
    pub hurst_structure: Option<HurstFit>,
    /// ∫ C d²q/(2π)² of the 2D map; equals Rq² with window none and detrend mean or plane.
    pub psd_integral: f64,
    pub psd: Psd,
    pub psd_x: Psd,
    pub psd_y: Psd,
    pub structure_function: Structure,
    pub histogram: Histogram,
}

/// Analyse `t` (a copy is filled and detrended; `t` is left as it is).
pub fn analyse(t: &Topography, opts: &Options) -> Result<Analysis> {
    let mut t = t.clone();
    let missing_points = missing::fill(&mut t, opts.missing)?;
    let removed = detrend::apply(&mut t, opts.detrend);
    if t.z.iter().any(|v| !v.is_finite()) {
        return Err(Error::Numerical { context: "analysis".into(), detail: "non-finite heights".into() });
    }
    let m = moments(&t);
    let (iso, map) = psd::isotropic(&t, opts.window);
    let psd_integral = psd::integral(&t, &map);
    let q_range = opts.q_range.unwrap_or_else(|| hurst::default_q_range(&t));
    let hurst_fit = hurst::from_psd(&iso, q_range);
    let sf = hurst::structure(&t);
    let hurst_structure = hurst::from_structure(&sf, hurst::default_tau_range(&t));
    Ok(Analysis {
        nx: t.nx,
        ny: t.ny,
        dx: t.dx,
        dy: t.dy,
        missing_points,
        missing_rule: opts.missing,
        detrend: opts.detrend,
        removed,
        window: opts.window,
        moments: m,
        hurst: hurst_fit.as_ref().map(|f| f.hurst),
        hurst_ci: hurst_fit.as_ref().map(|f| f.hurst_ci),
        dimension: hurst_fit.as_ref().map(|f| f.dimension),
        hurst_fit,
        hurst_structure,
        psd_integral,
        psd: iso,
        psd_x: psd::along(&t, opts.window, false),
        psd_y: psd::along(&t, opts.window, true),
        structure_function: Structure { tau: sf.iter().map(|p| p.0).collect(), s: sf.iter().map(|p| p.1).collect() },
        histogram: histogram(&t.z, opts.bins),
    })
}
