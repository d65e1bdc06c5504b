//! The adhesive runs of `response`, `free`, `frc` and `map` (`docs/theory.md` §3.1): the same
//! outputs as the non-adhesive commands where they apply, plus the branch, the switches and the
//! energy accounts. No numerics here: they are in `roughcontact::dynamics::adhesion`.

use super::adhesion_args::Adhesive;
use super::FromFit;
use anyhow::{bail, Context, Result};
use roughcontact::dynamics::adhesion::continuation::{adhesive_continuation, AdhesiveContinuationSettings};
use roughcontact::dynamics::adhesion::free::{adhesive_free_orbit, adhesive_u_max, equilibrium};
use roughcontact::dynamics::adhesion::sweep::{adhesive_frc, adhesive_map, AdhesiveSweepSettings};
use roughcontact::dynamics::adhesion::{adhesive_time_history, AdhesiveOscillator, Branches, Contact};
use roughcontact::dynamics::model::{Excitation, Oscillator};
use roughcontact::dynamics::response::ResponseOptions;
use roughcontact::plot::{LinePlot, Style};
use serde_json::json;

fn attached(c: Contact) -> f64 {
    (c == Contact::Attached) as u8 as f64
}

fn paths(p: &[&std::path::PathBuf]) -> Vec<String> {
    p.iter().map(|p| p.display().to_string()).collect()
}

/// `response` with the adhesive law.
pub fn response(
    out: &super::OutputArgs,
    osc: Oscillator,
    ad: Adhesive,
    u0: f64,
    v0: f64,
    opts: &ResponseOptions,
    from_fit: Option<&FromFit>,
) -> Result<()> {
    let ao = AdhesiveOscillator::new(osc, ad.law)?;
    let th = adhesive_time_history(&ao, u0, v0, opts).context("adhesive time history")?;
    let dir = out.create()?;
    let rows: Vec<Vec<f64>> =
        (0..th.tau.len()).map(|i| vec![th.tau[i], th.u[i], th.v[i], attached(th.contact[i])]).collect();
    let csv = dir.write_csv("response.csv", &["tau", "u", "v", "attached"], &rows)?;
    let prow: Vec<Vec<f64>> =
        th.poincare.iter().zip(&th.poincare_contact).map(|(p, c)| vec![p[0], p[1], p[2], attached(*c)]).collect();
    let pcsv = dir.write_csv("poincare.csv", &["tau", "u", "v", "attached"], &prow)?;
    let label = format!("n = {}, ζ = {}, Ω = {}, adhesion {}", osc.exponent, osc.damping_ratio, osc.omega, ad.name);
    let time_svg = dir.file("response.svg");
    LinePlot::new("Time history", "time τ", "displacement u")
        .with(&label, th.tau.iter().copied().zip(th.u.iter().copied()).collect(), Style::Solid, 0)
        .save(&time_svg)?;
    let phase_svg = dir.file("phase.svg");
    LinePlot::new("Phase portrait", "displacement u", "velocity u'")
        .with(&label, th.u.iter().copied().zip(th.v.iter().copied()).collect(), Style::Solid, 0)
        .save(&phase_svg)?;
    let files = paths(&[&csv, &pcsv, &time_svg, &phase_svg]);
    let residual = (th.forcing_work - th.viscous_loss - th.hysteresis_loss).abs() / th.forcing_work.abs().max(1e-300);
    let mut value = json!({
        "exponent": osc.exponent,
        "damping": osc.damping_ratio,
        "excitation_amplitude": osc.excitation.amplitude(),
        "omega": osc.omega,
        "restoring": format!("adhesive-{}", ad.name),
        "adhesion": ad.info,
        "periods": opts.periods,
        "max": th.max,
        "min": th.min,
        "amplitude": th.amplitude,
        "contact_loss": th.contact_loss,
        "contact_losses": th.contact_losses,
        "jump_ins": th.switches.iter().filter(|w| w.to == Contact::Attached).count(),
        "pull_offs_last_period": th.pull_offs_last_period,
        "forcing_work": th.forcing_work,
        "viscous_loss": th.viscous_loss,
        "hysteresis_loss": th.hysteresis_loss,
        "energy_residual": residual,
        "periodic": th.periodic,
        "poincare_mismatch": th.poincare_mismatch,
        "rhs_evaluations": th.stats.rhs_evaluations,
        "files": files,
    });
    let mut human = from_fit.map(|f| f.human()).unwrap_or_default();
    human += &format!(
        "adhesive ({}) response, {label}: over the last period max = {:.8}, min = {:.8}, amplitude = {:.8}; pull-offs {} (whole run {}); forcing work {:.6e} = viscous {:.6e} + hysteresis {:.6e} (residual {:.1e}); periodic: {}\nwrote {}\n",
        ad.name, th.max, th.min, th.amplitude, th.pull_offs_last_period, th.contact_losses, th.forcing_work, th.viscous_loss, th.hysteresis_loss, residual, th.periodic, files.join(", ")
    );
    if let Some(f) = from_fit {
        value["from_fit"] = f.json();
    }
    out.emit(&value, &human);
    Ok(())
}

/// `free` with the adhesive law.
pub fn free(
    out: &super::OutputArgs,
    ad: Adhesive,
    u0s: Option<&[f64]>,
    points: u64,
    from_fit: Option<&FromFit>,
) -> Result<()> {
    let law = &ad.law;
    let u_max = adhesive_u_max(law);
    let list: Vec<f64> = match (u0s, u_max) {
        (Some(l), _) => l.to_vec(),
        (None, Some(um)) => {
            let lo = law.pull_off();
            (0..points).map(|i| lo + (um - lo) * (i as f64 + 0.5) / points as f64).collect()
        }
        (None, None) => bail!("free with --restoring table takes the initial displacements --u0 LIST"),
    };
    let orbits = list
        .iter()
        .map(|&u0| adhesive_free_orbit(law, u0).with_context(|| format!("adhesive free vibration u0 = {u0:e}")))
        .collect::<Result<Vec<_>>>()?;
    let dir = out.create()?;
    let rows: Vec<Vec<f64>> = orbits
        .iter()
        .map(|o| vec![law.exponent, o.u0, o.omega0, o.period, o.pull_off as u8 as f64, o.u_low, o.u_high])
        .collect();
    let csv =
        dir.write_csv("free.csv", &["exponent", "u0", "omega0", "period", "pull_off", "u_low", "u_high"], &rows)?;
    let svg = dir.file("free.svg");
    LinePlot::new(
        "Natural frequency of the adhesive contact oscillator",
        "initial displacement u0",
        "natural frequency Ω0",
    )
    .with(
        &format!("n = {}, adhesion {}", law.exponent, ad.name),
        orbits.iter().map(|o| (o.u0, o.omega0)).collect(),
        if u0s.is_some() { Style::LinePoints } else { Style::Solid },
        0,
    )
    .save(&svg)?;
    let equilibrium = match &law.branches {
        Branches::Closed(c) => Some(equilibrium(law.exponent, c.gamma)),
        Branches::Table(_) => None,
    };
    let mut value = json!({
        "exponent": law.exponent,
        "restoring": format!("adhesive-{}", ad.name),
        "adhesion": ad.info,
        "u_max": u_max,
        "equilibrium": equilibrium,
        "points": orbits,
        "files": paths(&[&csv, &svg]),
    });
    let mut human = from_fit.map(|f| f.human()).unwrap_or_default();
    if let Some(f) = from_fit {
        value["from_fit"] = f.json();
    }
    let (lo, hi) =
        orbits.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), o| (l.min(o.omega0), h.max(o.omega0)));
    human += &format!(
        "n = {} with adhesion ({}): attached below u_max = {}, Ω0 in [{lo:.6}, {hi:.6}] over {} points\nwrote {} and {}\n",
        law.exponent,
        ad.name,
        u_max.map_or("(table: not computed)".into(), |u| format!("{u:.6}")),
        orbits.len(),
        csv.display(),
        svg.display()
    );
    out.emit(&value, &human);
    Ok(())
}

fn grid(lo: f64, hi: f64, m: usize) -> Result<Vec<f64>> {
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        bail!("invalid parameter omega-min/omega-max = {lo}/{hi}: the frequencies must be finite with 0 < min < max");
    }
    if m < 2 {
        bail!("invalid parameter sweep points = {m}: an adhesive sweep needs at least 2 frequencies");
    }
    Ok((0..m).map(|i| lo + (hi - lo) * i as f64 / (m - 1) as f64).collect())
}

/// `frc --method sweep` with the adhesive law.
pub fn frc(
    out: &super::OutputArgs,
    osc: Oscillator,
    ad: Adhesive,
    omega: (f64, f64),
    points: usize,
    from_fit: Option<&FromFit>,
) -> Result<()> {
    let omegas = grid(omega.0, omega.1, points)?;
    let ao = AdhesiveOscillator::new(osc, ad.law)?;
    let frc = adhesive_frc(&ao, &omegas, &AdhesiveSweepSettings::default()).context("adhesive frequency sweep")?;
    let dir = out.create()?;
    let mut rows = Vec::new();
    for (up, list) in [(1.0, &frc.up), (0.0, &frc.down)] {
        for o in list.iter() {
            rows.push(vec![
                o.omega,
                up,
                o.amplitude,
                o.max,
                o.min,
                o.pull_offs as f64,
                o.forcing_work,
                o.viscous_loss,
                o.hysteresis_loss,
                o.stable as u8 as f64,
                o.max_multiplier,
            ]);
        }
    }
    let csv = dir.write_csv(
        "frc.csv",
        &[
            "omega",
            "sweep_up",
            "amplitude",
            "max",
            "min",
            "pull_offs",
            "forcing_work",
            "viscous_loss",
            "hysteresis_loss",
            "stable",
            "max_multiplier",
        ],
        &rows,
    )?;
    let svg = dir.file("frc.svg");
    LinePlot::new("Frequency response with adhesion", "frequency Ω", "amplitude (max − min)/2")
        .with("sweep up", frc.up.iter().map(|o| (o.omega, o.amplitude)).collect(), Style::LinePoints, 0)
        .with("sweep down", frc.down.iter().map(|o| (o.omega, o.amplitude)).collect(), Style::Dashed, 1)
        .save(&svg)?;
    let loss: Vec<f64> = frc.up.iter().chain(&frc.down).filter(|o| o.pull_offs > 0).map(|o| o.omega).collect();
    let residual = frc.up.iter().chain(&frc.down).map(|o| o.energy_residual).fold(0.0, f64::max);
    let mut value = json!({
        "method": "sweep",
        "exponent": osc.exponent,
        "damping": osc.damping_ratio,
        "excitation_amplitude": osc.excitation.amplitude(),
        "restoring": format!("adhesive-{}", ad.name),
        "adhesion": ad.info,
        "up": frc.up,
        "down": frc.down,
        "jumps": frc.jumps,
        "contact_loss_omega": if loss.is_empty() { serde_json::Value::Null } else { json!([loss.iter().cloned().fold(f64::INFINITY, f64::min), loss.iter().cloned().fold(f64::NEG_INFINITY, f64::max)]) },
        "max_energy_residual": residual,
        "files": paths(&[&csv, &svg]),
    });
    let mut human = from_fit.map(|f| f.human()).unwrap_or_default();
    if let Some(f) = from_fit {
        value["from_fit"] = f.json();
    }
    human += &format!(
        "adhesive ({}) FRC, n = {}, ζ = {}: {} frequencies up and down, {} jumps, contact loss at {} of {} points, energy balance residual ≤ {residual:.1e}\n",
        ad.name,
        osc.exponent,
        osc.damping_ratio,
        omegas.len(),
        frc.jumps.len(),
        loss.len(),
        2 * omegas.len()
    );
    for j in &frc.jumps {
        human += &format!(
            "  jump {} at Ω ≈ {:.5}: amplitude {:.5} → {:.5}\n",
            if j.sweeping_up { "up-sweep" } else { "down-sweep" },
            j.omega,
            j.from_amplitude,
            j.to_amplitude
        );
    }
    human += &format!("wrote {}, {}\n", csv.display(), svg.display());
    out.emit(&value, &human);
    Ok(())
}

/// The forcing levels of a map, from force.0 to force.1 (one level: force.1).
pub fn force_levels(force: (f64, f64), levels: usize) -> Result<Vec<f64>> {
    if !(force.0.is_finite() && force.1.is_finite() && force.0 >= 0.0 && force.1 >= force.0) || levels < 1 {
        bail!(
            "invalid parameter force-min/force-max/force-levels = {}/{}/{levels}: 0 <= min <= max, at least one level",
            force.0,
            force.1
        );
    }
    Ok(if levels == 1 {
        vec![force.1]
    } else {
        (0..levels).map(|i| force.0 + (force.1 - force.0) * i as f64 / (levels - 1) as f64).collect()
    })
}

/// `map` with the adhesive law: a grid of sweeps.
#[allow(clippy::too_many_arguments)]
pub fn map(
    out: &super::OutputArgs,
    osc: Oscillator,
    ad: Adhesive,
    omega: (f64, f64),
    omega_points: usize,
    force: (f64, f64),
    levels: usize,
    from_fit: Option<&FromFit>,
) -> Result<()> {
    let omegas = grid(omega.0, omega.1, omega_points)?;
    let forces = force_levels(force, levels)?;
    let ao = AdhesiveOscillator::new(osc, ad.law)?;
    let map = adhesive_map(&ao, &omegas, &forces, &AdhesiveSweepSettings::default()).context("adhesive map")?;
    let dir = out.create()?;
    let mut rows = Vec::new();
    for l in &map {
        for (i, w) in omegas.iter().enumerate() {
            let bistable = (l.up[i] - l.down[i]).abs() > 1e-6 * (1.0 + l.up[i].abs());
            let loss = l.hysteresis_up[i] > 0.0 || l.hysteresis_down[i] > 0.0;
            rows.push(vec![
                l.force,
                *w,
                l.up[i],
                l.down[i],
                bistable as u8 as f64,
                loss as u8 as f64,
                l.hysteresis_up[i],
                l.hysteresis_down[i],
            ]);
        }
    }
    let csv = dir.write_csv(
        "map.csv",
        &[
            "force",
            "omega",
            "amplitude_up",
            "amplitude_down",
            "bistable",
            "contact_loss",
            "hysteresis_up",
            "hysteresis_down",
        ],
        &rows,
    )?;
    let svg = dir.file("map.svg");
    let mut plot =
        LinePlot::new("Adhesive (Ω, forcing) map: sweeps up (solid) and down (dashed)", "frequency Ω", "amplitude");
    for (k, l) in map.iter().enumerate() {
        plot.add(
            &format!("F = {} up", l.force),
            omegas.iter().copied().zip(l.up.iter().copied()).collect(),
            Style::Solid,
            k,
        );
        plot.add(
            &format!("F = {} down", l.force),
            omegas.iter().copied().zip(l.down.iter().copied()).collect(),
            Style::Dashed,
            k,
        );
    }
    plot.save(&svg)?;
    let mut value = json!({
        "exponent": osc.exponent,
        "damping": osc.damping_ratio,
        "restoring": format!("adhesive-{}", ad.name),
        "adhesion": ad.info,
        "omegas": omegas,
        "levels": map,
        "csv": csv.display().to_string(),
        "figure": svg.display().to_string(),
    });
    let mut human = from_fit.map(|f| f.human()).unwrap_or_default();
    if let Some(f) = from_fit {
        value["from_fit"] = f.json();
    }
    let show = |r: Option<[f64; 2]>| r.map_or("none".to_string(), |r| format!("[{:.4}, {:.4}]", r[0], r[1]));
    for l in &map {
        human +=
            &format!("forcing {}: bistable Ω {}, contact loss Ω {}\n", l.force, show(l.bistable), show(l.contact_loss));
    }
    dir.write("map.json", serde_json::to_string_pretty(&value)?.as_bytes())?;
    human += &format!("wrote {}, {}\n", csv.display(), svg.display());
    out.emit(&value, &human);
    Ok(())
}

fn continuation_settings(omega: (f64, f64), max_step: f64) -> Result<AdhesiveContinuationSettings> {
    let (lo, hi) = omega;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        bail!("invalid parameter omega-min/omega-max = {lo}/{hi}: the frequencies must be finite with 0 < min < max");
    }
    if !(max_step.is_finite() && max_step > 0.0) {
        bail!("invalid parameter max-step = {max_step}: the continuation step must be finite and > 0");
    }
    let mut st = AdhesiveContinuationSettings { omega_min: lo, omega_max: hi, ..Default::default() };
    st.continuation.max_step = max_step;
    Ok(st)
}

fn interval(r: Option<[f64; 2]>) -> serde_json::Value {
    r.map_or(serde_json::Value::Null, |r| json!(r))
}

/// `frc --method continuation` with the adhesive law: the pieces between grazings, with
/// stability, folds, period doublings and grazing events.
pub fn frc_continuation(
    out: &super::OutputArgs,
    osc: Oscillator,
    ad: Adhesive,
    omega: (f64, f64),
    max_step: f64,
    from_fit: Option<&FromFit>,
) -> Result<()> {
    let st = continuation_settings(omega, max_step)?;
    let ao = AdhesiveOscillator::new(osc, ad.law)?;
    let start = std::time::Instant::now();
    let c = adhesive_continuation(&ao, &st).context("adhesive continuation")?;
    let seconds = start.elapsed().as_secs_f64();
    let dir = out.create()?;
    let mut rows = Vec::new();
    for p in &c.pieces {
        for q in &p.points {
            let o = &q.orbit;
            rows.push(vec![
                o.omega,
                o.amplitude,
                o.max,
                o.min,
                o.pull_offs as f64,
                o.stable as u8 as f64,
                o.max_multiplier,
                q.piece as f64,
                q.grazing_margin,
                o.forcing_work,
                o.viscous_loss,
                o.hysteresis_loss,
            ]);
        }
    }
    let csv = dir.write_csv(
        "frc.csv",
        &[
            "omega",
            "amplitude",
            "max",
            "min",
            "pull_offs",
            "stable",
            "max_multiplier",
            "piece",
            "grazing_margin",
            "forcing_work",
            "viscous_loss",
            "hysteresis_loss",
        ],
        &rows,
    )?;
    let svg = dir.file("frc.svg");
    let mut plot = LinePlot::new(
        "Frequency response with adhesion (continuation: stable solid, unstable dashed)",
        "frequency Ω",
        "amplitude (max − min)/2",
    );
    for (k, p) in c.pieces.iter().enumerate() {
        let mut stretch: Vec<(f64, f64)> = Vec::new();
        let mut stable = p.points.first().is_some_and(|q| q.orbit.stable);
        let mut first = true;
        let label = |first: bool| {
            if first {
                format!("piece {k}: {} pull-off(s) per period", p.pull_offs)
            } else {
                String::new()
            }
        };
        for q in &p.points {
            if q.orbit.stable != stable && !stretch.is_empty() {
                let last = *stretch.last().unwrap();
                plot.add(
                    &label(first),
                    std::mem::take(&mut stretch),
                    if stable { Style::Solid } else { Style::Dashed },
                    k,
                );
                first = false;
                stretch.push(last);
                stable = q.orbit.stable;
            }
            stretch.push((q.orbit.omega, q.orbit.amplitude));
        }
        if !stretch.is_empty() {
            plot.add(&label(first), stretch, if stable { Style::Solid } else { Style::Dashed }, k);
        }
    }
    if !c.folds.is_empty() {
        plot.add("folds", c.folds.iter().map(|f| (f.omega, f.amplitude)).collect(), Style::Points, c.pieces.len());
    }
    if !c.grazings.is_empty() {
        plot.add(
            "grazings",
            c.grazings.iter().map(|g| (g.omega, g.amplitude)).collect(),
            Style::Points,
            c.pieces.len() + 1,
        );
    }
    plot.save(&svg)?;
    let value = json!({
        "method": "continuation",
        "exponent": osc.exponent,
        "damping": osc.damping_ratio,
        "excitation_amplitude": osc.excitation.amplitude(),
        "restoring": format!("adhesive-{}", ad.name),
        "adhesion": ad.info,
        "pieces": c.pieces,
        "folds": c.folds,
        "period_doublings": c.period_doublings,
        "grazings": c.grazings,
        "bistable": interval(c.bistable()),
        "contact_loss_omega": interval(c.contact_loss()),
        "notes": c.notes,
        "files": paths(&[&csv, &svg]),
    });
    dir.write("frc.json", serde_json::to_string_pretty(&value)?.as_bytes())?;
    let mut human = from_fit.map(|f| f.human()).unwrap_or_default();
    human += &format!(
        "adhesive ({}) FRC by continuation, n = {}, ζ = {}: {} pieces, {} points, {seconds:.2} s\n",
        ad.name,
        osc.exponent,
        osc.damping_ratio,
        c.pieces.len(),
        rows.len()
    );
    for f in &c.folds {
        human += &format!("  fold at Ω = {:.6}, amplitude {:.6} (piece {})\n", f.omega, f.amplitude, f.piece);
    }
    for f in &c.period_doublings {
        human +=
            &format!("  period doubling at Ω = {:.6}, amplitude {:.6} (piece {})\n", f.omega, f.amplitude, f.piece);
    }
    for g in &c.grazings {
        human += &format!(
            "  grazing at Ω = {:.6}, amplitude {:.6} (piece {}, {}, margin {:.1e})\n",
            g.omega,
            g.amplitude,
            g.piece,
            if g.stable { "stable" } else { "unstable" },
            g.margin
        );
    }
    let show = |r: Option<[f64; 2]>| r.map_or("none".to_string(), |r| format!("[{:.5}, {:.5}]", r[0], r[1]));
    human += &format!("  bistable Ω {}, stable contact loss Ω {}\n", show(c.bistable()), show(c.contact_loss()));
    for n in &c.notes {
        human += &format!("  note: {n}\n");
    }
    human += &format!("wrote {}, {}\n", csv.display(), svg.display());
    out.emit(&value, &human);
    Ok(())
}

/// One row of the continuation summary of a map: w, the level, and what the curve shows.
#[derive(serde::Serialize)]
struct ContinuedLevel {
    work: Option<f64>,
    force: f64,
    bistable: Option<[f64; 2]>,
    contact_loss: Option<[f64; 2]>,
    folds: Vec<roughcontact::dynamics::adhesion::continuation::Fold>,
    period_doublings: Vec<roughcontact::dynamics::adhesion::continuation::Fold>,
    grazings: Vec<roughcontact::dynamics::adhesion::continuation::Grazing>,
    notes: Vec<String>,
}

/// `map --continuation` (and `--work-series`): the adhesive continuation at each forcing
/// level, for each law of `laws` ((w, law); w None: the law of the flags).
pub fn map_continuation(
    out: &super::OutputArgs,
    osc: Oscillator,
    laws: Vec<(Option<f64>, Adhesive)>,
    omega: (f64, f64),
    max_step: f64,
    forces: &[f64],
) -> Result<()> {
    let st = continuation_settings(omega, max_step)?;
    let mut levels = Vec::new();
    for (w, ad) in &laws {
        for &f in forces {
            let excitation = match osc.excitation {
                Excitation::Force { .. } => Excitation::Force { amplitude: f },
                Excitation::Base { .. } => Excitation::Base { amplitude: f },
                Excitation::BaseThesis { .. } => Excitation::BaseThesis { amplitude: f },
            };
            let ao = AdhesiveOscillator::new(Oscillator { excitation, ..osc }, ad.law.clone())?;
            let c = adhesive_continuation(&ao, &st).with_context(|| {
                format!("adhesive continuation at forcing {f}{}", w.map_or(String::new(), |w| format!(", w = {w}")))
            })?;
            levels.push(ContinuedLevel {
                work: *w,
                force: f,
                bistable: c.bistable(),
                contact_loss: c.contact_loss(),
                folds: c.folds.clone(),
                period_doublings: c.period_doublings.clone(),
                grazings: c.grazings.clone(),
                notes: c.notes.clone(),
            });
        }
    }
    let dir = out.create()?;
    // One row per located value: kind 0 fold, 1 grazing, 2 period doubling, 3/4 the bistable
    // interval's ends, 5/6 the stable contact-loss interval's ends (amplitude 0 for 3-6).
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for l in &levels {
        let w = l.work.unwrap_or(0.0);
        let mut add = |kind: f64, omega: f64, amplitude: f64| rows.push(vec![w, l.force, kind, omega, amplitude]);
        for f in &l.folds {
            add(0.0, f.omega, f.amplitude);
        }
        for g in &l.grazings {
            add(1.0, g.omega, g.amplitude);
        }
        for f in &l.period_doublings {
            add(2.0, f.omega, f.amplitude);
        }
        if let Some(b) = l.bistable {
            add(3.0, b[0], 0.0);
            add(4.0, b[1], 0.0);
        }
        if let Some(c) = l.contact_loss {
            add(5.0, c[0], 0.0);
            add(6.0, c[1], 0.0);
        }
    }
    let csv = dir.write_csv("map_continuation.csv", &["work", "force", "kind", "omega", "amplitude"], &rows)?;
    let svg = dir.file("map_continuation.svg");
    let mut plot = LinePlot::new(
        "Adhesive map by continuation: bistable Ω interval (solid ends) and grazings (points) per forcing",
        "frequency Ω",
        "forcing",
    );
    for (k, (w, ad)) in laws.iter().enumerate() {
        let mine: Vec<&ContinuedLevel> = levels.iter().filter(|l| l.work == *w).collect();
        let tag = w.map_or(ad.name.to_string(), |w| format!("w = {w}"));
        let lo: Vec<(f64, f64)> = mine.iter().filter_map(|l| l.bistable.map(|b| (b[0], l.force))).collect();
        let hi: Vec<(f64, f64)> = mine.iter().filter_map(|l| l.bistable.map(|b| (b[1], l.force))).collect();
        if !lo.is_empty() {
            plot.add(&format!("{tag}: bistable from"), lo, Style::LinePoints, k);
            plot.add(&format!("{tag}: bistable to"), hi, Style::Dashed, k);
        }
        let g: Vec<(f64, f64)> = mine.iter().flat_map(|l| l.grazings.iter().map(move |g| (g.omega, l.force))).collect();
        if !g.is_empty() {
            plot.add(&format!("{tag}: grazings"), g, Style::Points, k);
        }
    }
    plot.save(&svg)?;
    let value = json!({
        "method": "continuation",
        "exponent": osc.exponent,
        "damping": osc.damping_ratio,
        "adhesion": laws.iter().map(|(w, ad)| json!({"work": w, "law": ad.info})).collect::<Vec<_>>(),
        "forces": forces,
        "continuation_levels": levels,
        "files": paths(&[&csv, &svg]),
    });
    dir.write("map_continuation.json", serde_json::to_string_pretty(&value)?.as_bytes())?;
    let show = |r: Option<[f64; 2]>| r.map_or("none".to_string(), |r| format!("[{:.5}, {:.5}]", r[0], r[1]));
    let mut human = String::new();
    for l in &levels {
        human += &format!(
            "{}forcing {}: bistable Ω {}, stable contact loss Ω {}, folds {:?}, grazings {:?}\n",
            l.work.map_or(String::new(), |w| format!("w = {w}, ")),
            l.force,
            show(l.bistable),
            show(l.contact_loss),
            l.folds.iter().map(|f| (f.omega * 1e5).round() / 1e5).collect::<Vec<_>>(),
            l.grazings.iter().map(|g| (g.omega * 1e5).round() / 1e5).collect::<Vec<_>>()
        );
    }
    human += &format!("wrote {}, {}\n", csv.display(), svg.display());
    out.emit(&value, &human);
    Ok(())
}
