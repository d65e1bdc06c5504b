//! The (Ω, F̂) map against covering the plane with `frc` runs: the thesis case n = 1.5372
//! (thesis Table 2.1, D = 2.4), ζ = 0.05, Ω 0.5..1.5, F̂ 0.01..0.3.
//!
//! Error measure: the cusp forcing F̂_c (the onset of bistability), against a reference map at
//! shooting rtol 1e-12. The map locates it by continuation; a stack of FRCs at equispaced
//! levels only brackets it between the highest level without folds and the lowest with folds
//! (error: half that gap, the best estimate being the midpoint). Fold frequencies at each
//! level agree with `frc` to 1e-12 (tests/dynamics_map.rs), so the cusp is the accuracy
//! that the two approaches differ in.

use crate::bench::{time_it, BenchRow};
use crate::dynamics::frc::{frequency_response, FrcSettings};
use crate::dynamics::map::{compute_map, CuspKind, Map, MapSettings};
use crate::dynamics::model::{Excitation, Oscillator, Restoring};
use crate::dynamics::ode::Options;

fn case() -> Oscillator {
    Oscillator {
        exponent: 1.5372,
        damping_ratio: 0.05,
        excitation: Excitation::Force { amplitude: 0.3 },
        restoring: Restoring::Exact,
        omega: 1.0,
    }
}

fn cusp_force(map: &Map) -> Option<f64> {
    map.cusps.iter().find(|c| c.kind == CuspKind::Cusp).map(|c| c.force)
}

/// Rows: the full map (folds, cusps, contact loss, Taylor boundary) and FRC stacks.
pub fn rows(quick: bool) -> Vec<BenchRow> {
    let osc = case();
    let s = MapSettings::default();
    let mut rs = MapSettings {
        taylor_lines: 0,
        shooting: Options { rtol: 1e-12, atol: 1e-14, ..Options::default() },
        ..s.clone()
    };
    rs.trace.tolerance = 1e-10;
    let Some(reference) = compute_map(&osc, &rs).ok().as_ref().and_then(cusp_force) else { return vec![] };
    let label = "map n=1.5372 zeta=0.05 Omega 0.5..1.5 F 0.01..0.3 (cusp F vs map rtol 1e-12)";
    let mut out = vec![];
    let (sec, spread, map) = time_it(if quick { 0 } else { 2 }, || compute_map(&osc, &s));
    if let Ok(map) = map {
        out.push(BenchRow {
            case: label.into(),
            method: "map".into(),
            parameter: "rtol=1e-10".into(),
            error: cusp_force(&map).map_or(1.0, |f| (f - reference).abs()),
            seconds: sec,
            seconds_spread: spread,
            evaluations: None,
            peak_memory_bytes: None,
        });
    }
    let stacks: &[usize] = if quick { &[5] } else { &[10, 30] };
    for &levels in stacks {
        let fs = FrcSettings { omega_min: s.omega_min, omega_max: s.omega_max, ..Default::default() };
        let t = std::time::Instant::now();
        let (mut below, mut above) = (s.force_min, s.force_max);
        for k in 0..levels {
            let f = s.force_min + (s.force_max - s.force_min) * k as f64 / (levels - 1) as f64;
            let o = Oscillator { excitation: Excitation::Force { amplitude: f }, ..osc };
            match frequency_response(&o, &fs) {
                Ok(frc) if !frc.folds.is_empty() => above = above.min(f),
                Ok(_) => below = below.max(f),
                Err(_) => {}
            }
        }
        let estimate = 0.5 * (below + above);
        out.push(BenchRow {
            case: label.into(),
            method: "frc stack".into(),
            parameter: format!("levels={levels}"),
            error: (estimate - reference).abs().max(0.5 * (above - below)),
            seconds: t.elapsed().as_secs_f64(),
            seconds_spread: 0.0,
            evaluations: Some(levels as u64),
            peak_memory_bytes: None,
        });
    }
    out
}
