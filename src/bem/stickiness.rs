//! The stickiness of a rough surface: whether its pull-off force grows with the nominal area
//! A₀ = L² (a finite pull-off pressure as L → ∞: sticky) or not (the pull-off pressure falls
//! to 0: not sticky), measured by the adhesive sweep ([`super::adhesive_sweep`]) on periodic
//! spectral surfaces of growing period L at a fixed pixel size h and fixed roughness
//! statistics (Hurst exponent, roll-off and cut-off wavelengths λ_r ≤ L_min, λ_s in metres, Rq
//! of every realisation exactly), over several seeds (the question of Pastewka & Robbins 2014,
//! "Contact between rough surfaces and a criterion for macroscopic adhesion", PNAS 111(9); and
//! Müser 2016, Tribol. Lett. 64).
//!
//! Quantities, per size and seed: each surface is pressed to the same mean gap
//! ḡ = `mean_gap` × Rq (δ_max = (z_max - z_mean) - ḡ: the same nominal pressure at every L,
//! since the statistics are the same), in `steps` approach steps, then retracted until it
//! separates; the pull-off pressure is p_off = -P_off / A₀ (Pa, ≥ 0 with adhesion; P_off the
//! most tensile force of the retract, sampled on the δ grid of step δ_max/steps), with the
//! contact and attractive (tension within the law's reach) area fractions of that state.
//! Per size: the mean of p_off over the seeds and its standard error s/√k.
//!
//! Verdict: the exponent α of -P_off ∝ A₀^α, by least squares on ln(mean -P_off) against ln A₀
//! over the sizes. A sticky surface holds in tension over a contact area that scales with A₀
//! (α → 1, p_off bounded away from 0); a non-sticky one lets go of all but its last few
//! asperities before the force turns tensile, so P_off does not grow with the area (α → 0,
//! p_off ∝ 1/A₀). The verdict is sticky when α ≥ [`STICKY_EXPONENT`], not sticky below, and not
//! sticky when some size has no tensile force at all.

use super::adhesion::AdhesionLaw;
use super::adhesive::AdhesiveSettings;
use super::adhesive_sweep::{sweep, Branch};
use super::drivers::Problem;
use super::Boundary;
use crate::error::{require, Error, Result};
use crate::surface::{HeightMap, SpectralAmplitude, SpectralParams, SurfaceKind};
use serde::Serialize;

/// The exponent α of -P_off ∝ A₀^α at and above which a surface is sticky: halfway between
/// the non-sticky 0 and the sticky 1.
pub const STICKY_EXPONENT: f64 = 0.5;

/// The measurement's inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct StickinessCase {
    /// Pixel size h (m).
    pub pixel: f64,
    /// Cells a side of each size (L = cells × h), ascending.
    pub sizes: Vec<usize>,
    pub seeds: Vec<u64>,
    pub hurst: f64,
    /// Roll-off wavelength λ_r (m), at most the smallest L.
    pub rolloff: f64,
    /// Short-wavelength cut-off λ_s (m).
    pub cutoff: f64,
    /// Rms height Rq (m) of every realisation.
    pub rq: f64,
    /// E* (Pa).
    pub e_star: f64,
    pub law: AdhesionLaw,
    /// ḡ / Rq at the end of the approach.
    pub mean_gap: f64,
    pub steps: usize,
    pub settings: AdhesiveSettings,
}

/// One surface.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StickinessRow {
    pub cells: usize,
    /// L (m).
    pub length: f64,
    pub seed: u64,
    /// p_off = -P_off / A₀ (Pa).
    pub pull_off_pressure: f64,
    /// Contact and attractive area / A₀ at the pull-off state.
    pub contact_fraction: f64,
    pub attractive_fraction: f64,
    /// Contact area / A₀ at δ_max.
    pub contact_fraction_at_max: f64,
    /// States of the sweep.
    pub states: usize,
}

/// The seeds of one size.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StickinessSize {
    pub cells: usize,
    pub length: f64,
    /// Mean p_off over the seeds (Pa) and its standard error s/√k (0 for one seed).
    pub pull_off_pressure: f64,
    pub standard_error: f64,
    pub contact_fraction: f64,
    pub attractive_fraction: f64,
    pub contact_fraction_at_max: f64,
}

/// The measurement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stickiness {
    pub rows: Vec<StickinessRow>,
    pub sizes: Vec<StickinessSize>,
    /// α of -P_off ∝ A₀^α (None when some size has no tensile force).
    pub exponent: Option<f64>,
    pub sticky: bool,
}

impl Stickiness {
    /// "sticky" or "not sticky", with its reason.
    pub fn verdict(&self) -> String {
        match self.exponent {
            Some(a) if self.sticky => format!("sticky: -P_off ∝ A0^{a:.2}, p_off bounded away from 0"),
            Some(a) => format!("not sticky: -P_off ∝ A0^{a:.2}, p_off falls towards 0 as L grows"),
            None => "not sticky: no tensile force at some size".into(),
        }
    }
}

/// One surface of the case: heights (row-major, one period) of `cells` a side.
pub fn surface(case: &StickinessCase, cells: usize, seed: u64) -> Result<Vec<f64>> {
    let length = cells as f64 * case.pixel;
    let p = SpectralParams {
        hurst: case.hurst,
        length,
        rolloff: case.rolloff,
        cutoff: case.cutoff,
        amplitude: SpectralAmplitude::Rq(case.rq),
        seed,
    };
    let map = HeightMap::generate(&SurfaceKind::Spectral(p), cells)?;
    Ok(map.z)
}

/// The measurement of the module doc.
pub fn measure(case: &StickinessCase) -> Result<Stickiness> {
    validate(case)?;
    let mut rows = Vec::new();
    for &cells in &case.sizes {
        for &seed in &case.seeds {
            rows.push(row(case, cells, seed)?);
        }
    }
    Ok(summarise(case, rows))
}

/// The case's inputs (before any sweep runs): a pixel, two ascending sizes or more, a seed, a
/// roll-off within the smallest L, a law with w > 0 that the pixel resolves.
pub fn validate(case: &StickinessCase) -> Result<()> {
    require(case.pixel.is_finite() && case.pixel > 0.0, "pixel", case.pixel, "must be > 0 (m)")?;
    require(case.sizes.len() >= 2, "sizes", case.sizes.len(), "need at least 2 sizes")?;
    require(!case.seeds.is_empty(), "seeds", 0, "need at least one seed")?;
    require(case.sizes.windows(2).all(|w| w[0] < w[1]), "sizes", format!("{:?}", case.sizes), "must ascend")?;
    let smallest = case.sizes[0] as f64 * case.pixel;
    require(
        case.rolloff <= smallest,
        "rolloff",
        case.rolloff,
        &format!("must be at most the smallest L = {smallest:e} m (else the statistics change with L)"),
    )?;
    require(case.mean_gap.is_finite() && case.mean_gap >= 0.0, "mean_gap", case.mean_gap, "must be >= 0")?;
    if case.law.is_inert() {
        return Err(Error::param("work", 0, "stickiness needs a work of adhesion > 0"));
    }
    case.law.validate_on(case.e_star, case.pixel)
}

/// The sizes, exponent and verdict of the rows of [`row`] (every size of the case, each with
/// at least one row).
pub fn summarise(case: &StickinessCase, rows: Vec<StickinessRow>) -> Stickiness {
    let mut sizes = Vec::new();
    for &cells in &case.sizes {
        let of: Vec<&StickinessRow> = rows.iter().filter(|r| r.cells == cells).collect();
        let k = of.len() as f64;
        let mean = |f: fn(&StickinessRow) -> f64| of.iter().map(|r| f(r)).sum::<f64>() / k;
        let p = mean(|r| r.pull_off_pressure);
        let var = if of.len() > 1 {
            of.iter().map(|r| (r.pull_off_pressure - p).powi(2)).sum::<f64>() / (k - 1.0)
        } else {
            0.0
        };
        sizes.push(StickinessSize {
            cells,
            length: cells as f64 * case.pixel,
            pull_off_pressure: p,
            standard_error: (var / k).sqrt(),
            contact_fraction: mean(|r| r.contact_fraction),
            attractive_fraction: mean(|r| r.attractive_fraction),
            contact_fraction_at_max: mean(|r| r.contact_fraction_at_max),
        });
    }
    let exponent = if sizes.iter().all(|s| s.pull_off_pressure > 0.0) {
        // ln(-P_off) = ln(p_off) + ln A₀.
        let pts: Vec<(f64, f64)> = sizes
            .iter()
            .map(|s| {
                let a = (s.length * s.length).ln();
                (a, s.pull_off_pressure.ln() + a)
            })
            .collect();
        Some(slope(&pts))
    } else {
        None
    };
    let sticky = exponent.is_some_and(|a| a >= STICKY_EXPONENT);
    Stickiness { rows, sizes, exponent, sticky }
}

/// The least-squares slope of y on x.
fn slope(pts: &[(f64, f64)]) -> f64 {
    let k = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / k, pts.iter().map(|p| p.1).sum::<f64>() / k);
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

/// One surface of the case: its sweep and pull-off state.
pub fn row(case: &StickinessCase, cells: usize, seed: u64) -> Result<StickinessRow> {
    let z = surface(case, cells, seed)?;
    let h = case.pixel;
    let mut problem = Problem::new(&z, cells, cells, (h, h), Boundary::Periodic, case.e_star, 1.0)?;
    let delta_max = problem.full_contact_approach() - case.mean_gap * case.rq;
    require(
        delta_max > 0.0,
        "mean_gap",
        case.mean_gap,
        &format!("leaves the {cells}² surface of seed {seed} out of contact: (z_max - z_mean)/Rq is below it"),
    )?;
    let sw = sweep(&mut problem, &case.law, delta_max, case.steps, true, &case.settings)?;
    let area = (cells * cells) as f64 * h * h;
    let force = sw.pull_off_force.unwrap_or(0.0);
    let at_pull = sw
        .steps
        .iter()
        .filter(|s| s.branch == Branch::Retract)
        .find(|s| s.report.force == force)
        .ok_or_else(|| Error::Other("the sweep's pull-off state is not on its retract branch".into()))?;
    let at_max = sw
        .steps
        .iter()
        .filter(|s| s.branch == Branch::Approach)
        .max_by(|a, b| a.report.delta.total_cmp(&b.report.delta))
        .map_or(0.0, |s| s.contact_area / area);
    Ok(StickinessRow {
        cells,
        length: cells as f64 * h,
        seed,
        pull_off_pressure: -force / area,
        contact_fraction: at_pull.contact_area / area,
        attractive_fraction: at_pull.attractive_area / area,
        contact_fraction_at_max: at_max,
        states: sw.steps.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slope_is_the_least_squares_one() {
        assert!((slope(&[(0.0, 1.0), (1.0, 3.0), (2.0, 5.0)]) - 2.0).abs() < 1e-15);
        assert!((slope(&[(1.0, 0.0), (2.0, 1.0), (3.0, 0.0)])).abs() < 1e-15);
    }
}
