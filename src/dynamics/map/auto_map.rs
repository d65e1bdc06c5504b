//! The (Ω, F̂) map with `--restoring auto`: fold curves (and their cusps) of the cubic Taylor
//! model u'' + 2ζu' + u + α₂u² + α₃u³ = p where the Taylor amplitude is within ε of the exact
//! law's at the point, of the exact law (1/n)[(1+u)₊ⁿ − 1] elsewhere (docs/theory.md, Taylor
//! form; thesis "Dynamic Contact Interactions of Rough Fractal Surfaces", eq. 3.5).
//!
//! Given: an oscillator and [`MapSettings`]. Method: the map of each law ([`compute_map`]; the
//! Taylor boundary, the contact-loss and period-doubling curves are the exact law's); at every
//! fold point of either law the other law's orbit at the same (Ω, F̂) is found by Newton from
//! the point's Poincaré point and d = (A_t − A_e)/A_e is tested by [`taylor_adequate`] (the
//! criterion of the Taylor boundary). The Taylor curves keep their adequate runs, the exact
//! curves the others; a run that ends inside the box ends on `Boundary { parameter:
//! "taylor_error", value: ±ε }`. A point where the other law's orbit is not found counts as not
//! adequate.

use super::build::compute_map;
use super::orbit::Orbit;
use super::taylor::{relative_difference, taylor_adequate};
use super::{Map, MapCurve, MapSettings, StopReason};
use crate::dynamics::continuation::{correct_at, Settings};
use crate::dynamics::model::{Oscillator, Restoring};
use crate::error::Result;
use nalgebra::DVector;

/// d at each point of `curve` (of the law of `own`), the other law's orbit from `other`.
fn errors(curve: &MapCurve, own_is_taylor: bool, other: &Orbit, cs: &Settings) -> Vec<f64> {
    curve
        .points
        .iter()
        .map(|p| {
            let x = DVector::from_column_slice(&p.unknowns[..2]);
            let a = correct_at(&other.shooting(p.force), &x, p.omega, cs)
                .and_then(|q| other.summary(q.x.as_slice(), p.omega, p.force))
                .map(|q| q.amplitude);
            match (a, own_is_taylor) {
                (Ok(e), true) => relative_difference(e, p.amplitude),
                (Ok(t), false) => relative_difference(p.amplitude, t),
                (Err(_), _) => f64::NAN,
            }
        })
        .collect()
}

/// The runs of `curve` whose adequacy equals `keep_adequate`, as curves of their own.
fn runs(curve: &MapCurve, d: &[f64], keep_adequate: bool, tolerance: f64, law: &'static str) -> Vec<MapCurve> {
    let keep: Vec<bool> = d.iter().map(|&e| taylor_adequate(e, tolerance) == keep_adequate).collect();
    let switch = |e: f64| StopReason::Boundary {
        parameter: "taylor_error".into(),
        value: if e.is_finite() && e < 0.0 { -tolerance } else { tolerance },
    };
    let mut out = vec![];
    let mut i = 0;
    while i < keep.len() {
        if !keep[i] {
            i += 1;
            continue;
        }
        let mut j = i;
        while j + 1 < keep.len() && keep[j + 1] {
            j += 1;
        }
        let whole = i == 0 && j + 1 == keep.len();
        out.push(MapCurve {
            points: curve.points[i..=j].to_vec(),
            start: if i == 0 { curve.start.clone() } else { switch(d[i]) },
            end: if whole || j + 1 == keep.len() { curve.end.clone() } else { switch(d[j]) },
            seed: curve.seed.clone(),
            restoring: Some(law.to_string()),
            taylor_error: d[i..=j].to_vec(),
        });
        i = j + 1;
    }
    out
}

/// The map with the fold curves and cusps chosen per point (see the module documentation).
pub fn compute_auto_map(osc: &Oscillator, s: &MapSettings) -> Result<Map> {
    let exact_osc = Oscillator { restoring: Restoring::Exact, ..*osc };
    let taylor_osc = Oscillator { restoring: Restoring::Taylor, ..*osc };
    let mut map = compute_map(&exact_osc, s)?;
    let taylor_map = compute_map(&taylor_osc, &MapSettings { taylor_lines: 0, ..s.clone() })?;
    let cs = Settings { tolerance: s.trace.tolerance.max(100.0 * s.shooting.rtol), ..Default::default() };
    let exact = Orbit { oscillator: exact_osc, options: s.shooting };
    let taylor = Orbit { oscillator: taylor_osc, options: s.shooting };
    let mut folds = vec![];
    let mut cusps = vec![];
    for c in &taylor_map.fold_curves {
        let d = errors(c, true, &exact, &cs);
        folds.extend(runs(c, &d, true, s.tolerance, "taylor"));
    }
    for c in &map.fold_curves {
        let d = errors(c, false, &taylor, &cs);
        folds.extend(runs(c, &d, false, s.tolerance, "exact"));
    }
    // A cusp is kept from the law of the nearest kept fold point.
    for (from_taylor, list) in [(true, &taylor_map.cusps), (false, &map.cusps)] {
        for cusp in list {
            let nearest = folds.iter().flat_map(|c| c.points.iter().map(move |p| (&c.restoring, p))).min_by(|a, b| {
                let dist = |p: &super::MapPoint| (p.omega - cusp.omega).hypot(p.force - cusp.force);
                dist(a.1).total_cmp(&dist(b.1))
            });
            if nearest.is_some_and(|(law, _)| (law.as_deref() == Some("taylor")) == from_taylor) {
                cusps.push(cusp.clone());
            }
        }
    }
    map.fold_curves = folds;
    map.cusps = cusps;
    map.notes.extend(taylor_map.notes.into_iter().map(|n| format!("Taylor law: {n}")));
    map.notes.push(format!(
        "restoring auto: fold curves and cusps of the Taylor law where |A_taylor − A_exact|/A_exact ≤ {} at the point, of the exact law elsewhere; contact-loss and period-doubling curves of the exact law",
        s.tolerance
    ));
    map.method = format!("{} (restoring auto)", map.method);
    Ok(map)
}
