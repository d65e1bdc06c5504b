//! The stickiness measurement of [`crate::bem::stickiness`] (`roughcontact bench --section
//! stickiness`): the pull-off pressure p_off = -P_off/A₀ of periodic spectral surfaces as
//! their period L grows at a fixed pixel h and fixed statistics, over several seeds, for a
//! sticky and a non-sticky adhesive law, with the verdict of each.
//!
//! Case, in scaled units (h = 1, E* = 1): H = 0.8, λ_r = 16 h, λ_s = 4 h, Rq = 0.5 h (rms slope
//! about 0.4), pressed to the mean gap ḡ = Rq in 10 steps and retracted until it separates, CG
//! and outer tolerance 1e-8; the exponential law
//! - sticky: w = 0.05 E* h, ρ = 0.25 h (peak tension w/ρ = 0.2 E*, cohesive length
//!   E* ρ²/w = 1.25 h);
//! - non-sticky: w = 0.002 E* h, ρ = 0.05 h (peak tension 0.04 E*, cohesive length 1.25 h).
//!
//! Sizes L = 32, 64, 128, 256 h with 4 seeds (quick: 16 and 32 h with 2 seeds). One row per law
//! and size: `error` the seeds' standard error of p_off over its mean (the standard error
//! itself when the mean is not tensile), `seconds` the sweeps of
//! that size, `evaluations` their states; the case gives p_off, the contact and attractive area
//! fractions at the pull-off state, the contact fraction at δ_max and the law's verdict with the
//! exponent α of -P_off ∝ A₀^α.

use super::{BenchRow, SWEEP_PREFIX};
use crate::bem::adhesive::AdhesiveSettings;
use crate::bem::stickiness::{row, summarise, validate, StickinessCase};
use crate::bem::{AdhesionLaw, CgSettings};
use crate::error::Result;
use std::time::Instant;

/// The case of the module doc at the given sizes and seeds and law.
pub fn case(sizes: Vec<usize>, seeds: Vec<u64>, law: AdhesionLaw) -> StickinessCase {
    let cg = CgSettings { tolerance: 1e-8, max_iterations: 100_000, hardness: f64::INFINITY };
    StickinessCase {
        pixel: 1.0,
        sizes,
        seeds,
        hurst: 0.8,
        rolloff: 16.0,
        cutoff: 4.0,
        rq: 0.5,
        e_star: 1.0,
        law,
        mean_gap: 1.0,
        steps: 10,
        settings: AdhesiveSettings { cg, tolerance: 1e-8, max_outer: 5000 },
    }
}

/// The sticky law of the module doc.
pub const STICKY: AdhesionLaw = AdhesionLaw::Exponential { work: 0.05, range: 0.25 };
/// The non-sticky law of the module doc.
pub const NON_STICKY: AdhesionLaw = AdhesionLaw::Exponential { work: 0.002, range: 0.05 };

/// The rows of the module doc.
pub fn run(quick: bool) -> Result<Vec<BenchRow>> {
    let (sizes, seeds): (Vec<usize>, Vec<u64>) =
        if quick { (vec![16, 32], vec![1, 2]) } else { (vec![32, 64, 128, 256], vec![1, 2, 3, 4]) };
    let mut rows = Vec::new();
    for (name, law) in [("sticky", STICKY), ("non-sticky", NON_STICKY)] {
        let c = case(sizes.clone(), seeds.clone(), law);
        // Validated as a whole first (no sweep runs on a bad case).
        validate(&c)?;
        let mut seconds = Vec::new();
        let mut all = Vec::new();
        for &n in &sizes {
            let start = Instant::now();
            for &seed in &seeds {
                all.push(row(&c, n, seed)?);
            }
            seconds.push(start.elapsed().as_secs_f64());
        }
        let m = summarise(&c, all);
        for (s, t) in m.sizes.iter().zip(&seconds) {
            let st: usize = m.rows.iter().filter(|r| r.cells == s.cells).map(|r| r.states).sum();
            rows.push(BenchRow {
                case: format!(
                    "stickiness ({name}: exponential w={:e} ρ={:e}; spectral H=0.8, λ_r=16h, λ_s=4h, Rq=0.5h, E*=h=1, ḡ=Rq, {} seeds): L={}h: p_off = -P_off/A0 = {:.4e} ± {:.1e}, contact {:.4} and attractive {:.4} of A0 at pull-off, contact {:.4} at δ_max; verdict over L: {}",
                    law.work(),
                    law.range(),
                    seeds.len(),
                    s.cells,
                    s.pull_off_pressure,
                    s.standard_error,
                    s.contact_fraction,
                    s.attractive_fraction,
                    s.contact_fraction_at_max,
                    m.verdict()
                ),
                method: format!("bem-stickiness-{name}"),
                parameter: format!("{SWEEP_PREFIX}L={}h", s.cells),
                // (the absolute standard error when there is no tension at all)
                error: if s.pull_off_pressure > 0.0 { s.standard_error / s.pull_off_pressure } else { s.standard_error },
                seconds: *t,
                seconds_spread: 0.0,
                evaluations: Some(st as u64),
                peak_memory_bytes: None,
            });
        }
    }
    Ok(rows)
}
