//! The driver of the (Ω, F̂) map (see [`super`]): one seeding FRC at F̂_max, then every curve
//! traced from its seeds, cusps located, and pointwise refinements for checks.

use super::folds::{self, MultiplierSystem};
use super::grazing::GrazingSystem;
use super::orbit::Orbit;
use super::taylor::{self, TaylorSystem};
use super::tracer::{self, Bound, Joined, System, TraceSettings};
use super::{Cusp, CuspKind, Map, MapCurve, MapPoint, MapSettings};
use crate::dynamics::continuation;
use crate::dynamics::frc::{frequency_response, Frc, FrcSettings};
use crate::dynamics::model::{Oscillator, Restoring};
use crate::error::{require, Result};
use nalgebra::DVector;

fn validate(osc: &Oscillator, s: &MapSettings) -> Result<()> {
    osc.validate()?;
    require(s.omega_min.is_finite() && s.omega_min > 0.0, "omega_min", s.omega_min, "must be finite and > 0")?;
    require(s.omega_max.is_finite() && s.omega_max > s.omega_min, "omega_max", s.omega_max, "must be > omega_min")?;
    require(
        s.omega_max <= crate::dynamics::model::MAX_OMEGA,
        "omega_max",
        s.omega_max,
        "Ω must be at most 1e4 (as for frc): far above resonance the response is the high-frequency limit",
    )?;
    require(s.force_min.is_finite() && s.force_min > 0.0, "force_min", s.force_min, "must be finite and > 0")?;
    require(s.force_max.is_finite() && s.force_max > s.force_min, "force_max", s.force_max, "must be > force_min")?;
    require(s.tolerance.is_finite() && s.tolerance > 0.0, "tolerance", s.tolerance, "must be finite and > 0")?;
    Ok(())
}

/// Trace settings with the box on components (Ω, F̂) = (`iw`, `iw` + 1).
/// Newton stops at 100 × rtol (as `frc`), at 1e-6 for the exact law with n < 1 (difference
/// monodromy).
fn trace_settings(osc: &Oscillator, s: &MapSettings, iw: usize) -> TraceSettings {
    let mut t = s.trace.clone();
    t.tolerance = t.tolerance.max(100.0 * s.shooting.rtol);
    if osc.restoring == Restoring::Exact && osc.exponent < 1.0 {
        t.tolerance = t.tolerance.max(1e-6);
    }
    t.bounds = vec![
        Bound { index: iw, lo: s.omega_min, hi: s.omega_max, name: "omega" },
        Bound { index: iw + 1, lo: s.force_min, hi: s.force_max, name: "force" },
    ];
    t
}

/// The map point at z (orbit unknowns first, then Ω, F̂ at `iw`, `iw` + 1).
fn map_point(orbit: &Orbit, z: &DVector<f64>, iw: usize, with_stability: bool) -> MapPoint {
    let (w, f) = (z[iw], z[iw + 1]);
    let amplitude = orbit.summary(&[z[0], z[1]], w, f).map(|q| q.amplitude).unwrap_or(f64::NAN);
    let stable = with_stability.then(|| orbit.evaluate(&[z[0], z[1]], w, f).map(|l| Orbit::stable(&l)).ok()).flatten();
    MapPoint { omega: w, force: f, amplitude, stable, unknowns: z.iter().copied().collect() }
}

fn to_curve(orbit: &Orbit, j: &Joined, iw: usize, with_stability: bool, seed: String) -> MapCurve {
    MapCurve {
        points: j.points.iter().map(|z| map_point(orbit, z, iw, with_stability)).collect(),
        start: j.start.clone(),
        end: j.end.clone(),
        seed,
        restoring: None,
        taylor_error: vec![],
    }
}

/// Seeds on F̂ = F̂_max: trace each into the box unless an earlier curve already ended there.
fn trace_from_top(
    system: &dyn System,
    seeds: Vec<(DVector<f64>, String)>,
    ts: &TraceSettings,
    notes: &mut Vec<String>,
    what: &str,
) -> Vec<Joined> {
    let fmax = ts.bounds[1].hi;
    let mut curves: Vec<Joined> = vec![];
    for (guess, label) in seeds {
        let covered = curves.iter().any(|c| {
            [c.points.first(), c.points.last()].into_iter().flatten().any(|z| {
                (z[3] - fmax).abs() <= 1e-9 * fmax && (z[2] - guess[2]).abs() < 1e-4 && (z[0] - guess[0]).abs() < 1e-3
            })
        });
        if covered {
            continue;
        }
        let mut down = DVector::zeros(guess.len());
        down[3] = -1.0;
        let start = folds::fix(system, &guess, 3, fmax, ts).and_then(|z| Ok((tracer::tangent(system, &z, &down)?, z)));
        match start {
            Ok((t, z)) => curves.push(tracer::trace_both(system, &z, &t, ts)),
            Err(e) => notes.push(format!("{what} seeded at {label} could not be started: {e}")),
        }
    }
    curves
}

fn bifurcation_seeds(frc: &Frc, which: &[crate::dynamics::frc::Bifurcation], fmax: f64) -> Vec<(DVector<f64>, String)> {
    let mut unique: Vec<&crate::dynamics::frc::Bifurcation> = vec![];
    for b in which {
        if !unique.iter().any(|u| (u.omega - b.omega).abs() < 1e-9 && (u.amplitude - b.amplitude).abs() < 1e-9) {
            unique.push(b);
        }
    }
    unique
        .into_iter()
        .filter_map(|b| {
            let p = frc.points.iter().find(|p| p.omega == b.omega && p.amplitude == b.amplitude)?;
            let z = DVector::from_vec(vec![p.unknowns[0], p.unknowns[1], p.omega, fmax]);
            Some((z, format!("frc F̂ = {fmax}, Ω = {:.6}", p.omega)))
        })
        .collect()
}

fn grazing_seeds(frc: &Frc, fmax: f64) -> Vec<(DVector<f64>, String)> {
    let mut out = vec![];
    for w in frc.points.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a.piece != b.piece || (a.min + 1.0).signum() == (b.min + 1.0).signum() {
            continue;
        }
        let t = (-1.0 - a.min) / (b.min - a.min);
        let lerp = |p: f64, q: f64| p + t * (q - p);
        let z = DVector::from_vec(vec![
            lerp(a.unknowns[0], b.unknowns[0]),
            lerp(a.unknowns[1], b.unknowns[1]),
            lerp(a.omega, b.omega),
            fmax,
        ]);
        out.push((z, format!("frc F̂ = {fmax}, Ω ≈ {:.6} (min u = −1)", lerp(a.omega, b.omega))));
    }
    out
}

fn cusps_of(system: &dyn System, orbit: &Orbit, curves: &[Joined], ts: &TraceSettings) -> Vec<Cusp> {
    let mut out = vec![];
    for c in curves {
        for turn in folds::force_turns(system, c, ts) {
            let p = map_point(orbit, &turn.z, 2, false);
            let kind = if turn.tangent[2].abs() < 1e-3 { CuspKind::Cusp } else { CuspKind::ForceTurn };
            out.push(Cusp { omega: p.omega, force: p.force, amplitude: p.amplitude, kind, minimum: turn.minimum });
        }
    }
    out
}

fn taylor_boundary(osc: &Oscillator, s: &MapSettings, notes: &mut Vec<String>) -> Vec<MapCurve> {
    let exact = Orbit { oscillator: Oscillator { restoring: Restoring::Exact, ..*osc }, options: s.shooting };
    let taylor = Orbit { oscillator: Oscillator { restoring: Restoring::Taylor, ..*osc }, options: s.shooting };
    let ts = trace_settings(osc, s, 4);
    let cs = continuation::Settings { tolerance: ts.tolerance, ..Default::default() };
    let m = s.taylor_levels.max(2);
    let levels: Vec<f64> =
        (0..m).map(|k| s.force_min * (s.force_max / s.force_min).powf(k as f64 / (m - 1) as f64)).collect();
    let mut curves: Vec<MapCurve> = vec![];
    let mut seeded = 0;
    for line in 0..s.taylor_lines {
        let omega = s.omega_min + (line as f64 + 0.5) / s.taylor_lines as f64 * (s.omega_max - s.omega_min);
        let probe = TaylorSystem { exact: exact.clone(), taylor: taylor.clone(), tolerance: s.tolerance, sign: 1.0 };
        let Some((guess, sign)) = taylor::seed_on_line(&probe, omega, &levels, &cs) else { continue };
        seeded += 1;
        let on_existing = curves.iter().any(|c| {
            c.points.windows(2).any(|w| {
                let (a, b) = (&w[0], &w[1]);
                (a.omega - omega) * (b.omega - omega) <= 0.0
                    && ((a.force + b.force) / 2.0 - guess[5]).abs() < 0.05 * guess[5]
            })
        });
        if on_existing {
            continue;
        }
        let system = TaylorSystem { sign, ..probe };
        let mut orient = DVector::zeros(6);
        orient[4] = 1.0;
        let start =
            folds::fix(&system, &guess, 4, omega, &ts).and_then(|z| Ok((tracer::tangent(&system, &z, &orient)?, z)));
        match start {
            Ok((t, z)) => {
                let j = tracer::trace_both(&system, &z, &t, &ts);
                curves.push(to_curve(&exact, &j, 4, false, format!("line Ω = {omega:.4}")));
            }
            Err(e) => notes.push(format!("Taylor boundary seeded on Ω = {omega:.4} could not be started: {e}")),
        }
    }
    if seeded == 0 && s.taylor_lines > 0 {
        notes.push(format!(
            "Taylor boundary: on none of the {} lines of constant Ω does the amplitude difference cross {} between F̂ = {} and {} (adequate everywhere on them, or already beyond at F̂_min)",
            s.taylor_lines, s.tolerance, s.force_min, s.force_max
        ));
    }
    curves
}

/// The map of `osc` (its Ω and excitation amplitude are ignored) over the box of `s`.
pub fn compute_map(osc: &Oscillator, s: &MapSettings) -> Result<Map> {
    validate(osc, s)?;
    let orbit = Orbit { oscillator: *osc, options: s.shooting };
    let ts = trace_settings(osc, s, 2);
    let mut notes = vec![];
    if osc.restoring == Restoring::Exact && osc.exponent < 1.0 {
        notes.push("n < 1: g'(u) is unbounded at u = -1, the monodromy is a difference quotient and the curves are converged to 1e-6 only".to_string());
    }
    let mut fs =
        FrcSettings { omega_min: s.omega_min, omega_max: s.omega_max, shooting: s.shooting, ..Default::default() };
    fs.continuation.max_step = s.frc_max_step;
    let top = Oscillator { excitation: super::orbit::with_amplitude(&osc.excitation, s.force_max), ..*osc };
    // Without the seeding FRC no fold, period-doubling or contact-loss curve can be seeded:
    // its failure is the map's (an empty map would read as "no fold in the box").
    let mut seed_settings = fs.continuation.clone();
    seed_settings.lambda_range = (s.omega_min, s.omega_max);
    seed_settings.validate().map_err(|e| e.within("the seeding FRC of the map"))?;
    let frc = Some(frequency_response(&top, &fs).map_err(|e| {
        e.within(format!(
            "the seeding FRC at F̂ = {} (no fold, period-doubling or contact-loss curve is seeded without it)",
            crate::error::number(s.force_max)
        ))
    })?);
    let (mut fold_curves, mut pd_curves, mut graze_curves, mut cusps) = (vec![], vec![], vec![], vec![]);
    if let Some(frc) = &frc {
        let fold_sys = MultiplierSystem::new(orbit.clone(), 1.0);
        let seeds = bifurcation_seeds(frc, &frc.folds, s.force_max);
        if seeds.is_empty() {
            notes.push(format!("no fold on the FRC at F̂ = {}: no fold curve reaches the top of the box", s.force_max));
        }
        let labels: Vec<String> = seeds.iter().map(|x| x.1.clone()).collect();
        let joined = trace_from_top(&fold_sys, seeds, &ts, &mut notes, "fold curve");
        cusps = cusps_of(&fold_sys, &orbit, &joined, &ts);
        fold_curves = joined.iter().zip(&labels).map(|(j, l)| to_curve(&orbit, j, 2, false, l.clone())).collect();
        let pd_sys = MultiplierSystem::new(orbit.clone(), -1.0);
        let seeds = bifurcation_seeds(frc, &frc.period_doublings, s.force_max);
        if seeds.is_empty() {
            notes.push(format!("no period doubling on the FRC at F̂ = {}", s.force_max));
        }
        let labels: Vec<String> = seeds.iter().map(|x| x.1.clone()).collect();
        let joined = trace_from_top(&pd_sys, seeds, &ts, &mut notes, "period-doubling curve");
        pd_curves = joined.iter().zip(&labels).map(|(j, l)| to_curve(&orbit, j, 2, true, l.clone())).collect();
        if osc.restoring == Restoring::Exact {
            let gs = GrazingSystem { orbit: orbit.clone() };
            let seeds = grazing_seeds(frc, s.force_max);
            if seeds.is_empty() {
                notes.push(format!(
                    "the FRC at F̂ = {} never reaches u = -1: no contact loss at the top of the box",
                    s.force_max
                ));
            }
            let labels: Vec<String> = seeds.iter().map(|x| x.1.clone()).collect();
            let joined = trace_from_top(&gs, seeds, &ts, &mut notes, "contact-loss curve");
            graze_curves = joined.iter().zip(&labels).map(|(j, l)| to_curve(&orbit, j, 2, true, l.clone())).collect();
        } else {
            notes.push("the Taylor law has no contact loss: no contact-loss curve".to_string());
        }
    }
    let taylor_boundary = if s.taylor_lines > 0 { taylor_boundary(osc, s, &mut notes) } else { vec![] };
    Ok(Map {
        fold_curves,
        cusps,
        contact_loss_curve: graze_curves,
        taylor_boundary,
        period_doubling_curves: pd_curves,
        method: "shooting (rtol as frc) + pseudo-arclength continuation of minimally augmented systems in (Ω, F̂)"
            .to_string(),
        notes,
    })
}

/// Points of `curves` at F̂ = `force`, Newton-refined on `system` from the polyline's crossings.
fn refine(
    system: &dyn System,
    orbit: &Orbit,
    curves: &[MapCurve],
    index: usize,
    value: f64,
    s: &MapSettings,
) -> Result<Vec<MapPoint>> {
    let ts = trace_settings(&orbit.oscillator, s, 2);
    let mut out = vec![];
    for c in curves {
        for w in c.points.windows(2) {
            let (a, b) = (DVector::from_vec(w[0].unknowns.clone()), DVector::from_vec(w[1].unknowns.clone()));
            if (a[index] - value) * (b[index] - value) > 0.0 || a[index] == b[index] {
                continue;
            }
            let t = (value - a[index]) / (b[index] - a[index]);
            let z = folds::fix(system, &(&a + t * (&b - &a)), index, value, &ts)?;
            out.push(map_point(orbit, &z, 2, index == 2));
        }
    }
    Ok(out)
}

/// The fold points of the map at F̂ = `force`: Newton on the fold system from the fold curves.
pub fn fold_points_at_force(osc: &Oscillator, s: &MapSettings, map: &Map, force: f64) -> Result<Vec<MapPoint>> {
    let orbit = Orbit { oscillator: *osc, options: s.shooting };
    let sys = MultiplierSystem::new(orbit.clone(), 1.0);
    refine(&sys, &orbit, &map.fold_curves, 3, force, s)
}

/// The grazing points of the map at Ω = `omega` (with stability).
pub fn grazing_point_at_omega(osc: &Oscillator, s: &MapSettings, map: &Map, omega: f64) -> Result<Vec<MapPoint>> {
    let orbit = Orbit { oscillator: *osc, options: s.shooting };
    let sys = GrazingSystem { orbit: orbit.clone() };
    refine(&sys, &orbit, &map.contact_loss_curve, 2, omega, s)
}
