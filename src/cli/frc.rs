//! `roughcontact frc`: frequency-response curves of the contact oscillator (one or several
//! exponents), with folds, jumps, stability and the free-vibration backbone.

use super::oscillator_args::{ModelArg, RestoringArg};
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use roughcontact::dynamics::branches::stretches;
use roughcontact::dynamics::frc::{frequency_response, Frc, FrcSettings, Method};
use roughcontact::dynamics::free;
use roughcontact::dynamics::map::auto::{auto_frc, AutoFrc};
use roughcontact::dynamics::map::isolas::{find_isolas, IsolaSearch};
use roughcontact::dynamics::map::{compute_map, MapSettings};
use roughcontact::dynamics::model::Oscillator;
use roughcontact::plot::{Arrow, LinePlot, Style};
use roughcontact::report::RunInfo;
use serde_json::json;
use std::time::Instant;

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum MethodArg {
    /// Shooting + pseudo-arclength continuation (stable and unstable branches).
    Continuation,
    /// Harmonic balance + continuation + Hill stability (fast; smooth motion only).
    Hbm,
    /// Time-domain sweep up and down (stable branches only, the thesis's method).
    Sweep,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContinueArg {
    Omega,
    Force,
}

#[derive(Args, Debug)]
pub struct FrcCmd {
    /// Excitation model.
    #[arg(long, value_enum, default_value_t = ModelArg::Force)]
    pub model: ModelArg,
    /// Exponent n of the contact law (> 0); a comma-separated list gives one comparison plot.
    /// Required unless --from-fit.
    #[arg(long, value_delimiter = ',', required_unless_present = "from_fit", allow_negative_numbers = true)]
    pub exponent: Vec<f64>,
    #[command(flatten)]
    pub fit: super::FromFitArgs,
    /// Damping ratio ζ ≥ 0.
    #[arg(long, allow_negative_numbers = true)]
    pub damping: f64,
    /// Force amplitude F̂ = F/W (model force).
    #[arg(long, allow_negative_numbers = true, conflicts_with = "base")]
    pub force: Option<f64>,
    /// Base amplitude Z = Y/z_s (models base, base-thesis).
    #[arg(long, allow_negative_numbers = true)]
    pub base: Option<f64>,
    /// Lowest frequency Ω.
    #[arg(long, default_value_t = FrcSettings::default().omega_min, allow_negative_numbers = true)]
    pub omega_min: f64,
    /// Highest frequency Ω.
    #[arg(long, default_value_t = FrcSettings::default().omega_max, allow_negative_numbers = true)]
    pub omega_max: f64,
    #[arg(long, value_enum, default_value_t = MethodArg::Continuation)]
    pub method: MethodArg,
    #[arg(long, value_enum, default_value_t = RestoringArg::Exact)]
    pub restoring: RestoringArg,
    /// --restoring auto: largest relative amplitude error |A_taylor − A_exact|/A_exact of the Taylor model.
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
    pub tolerance: f64,
    /// Harmonic balance: number of harmonics H (default: adapted).
    #[arg(long)]
    pub harmonics: Option<usize>,
    /// Continuation: largest arclength step (smaller resolves narrow superharmonic peaks).
    #[arg(long, default_value_t = FrcSettings::default().continuation.max_step)]
    pub max_step: f64,
    /// Sweep: number of frequencies.
    #[arg(long, default_value_t = FrcSettings::default().sweep_points)]
    pub sweep_points: usize,
    /// Continuation parameter: omega (the FRC) or force (the S-curve at --omega).
    #[arg(long = "continue", value_enum, default_value_t = ContinueArg::Omega)]
    pub continue_in: ContinueArg,
    /// --continue force: the fixed frequency Ω.
    #[arg(long, allow_negative_numbers = true)]
    pub omega: Option<f64>,
    /// --continue force: lowest F̂ (or Z for Model II).
    #[arg(long, allow_negative_numbers = true)]
    pub force_min: Option<f64>,
    /// --continue force: highest F̂ (or Z for Model II).
    #[arg(long, allow_negative_numbers = true)]
    pub force_max: Option<f64>,
    /// Look for isolas (branches detached from the main curve) from an (Ω, F̂) map over the
    /// Ω range, seeded at its folds at this F̂ that are not on the main curve.
    #[arg(long)]
    pub isolas: bool,
    /// --isolas: top of the map's forcing range (default 2 × the forcing).
    #[arg(long, allow_negative_numbers = true)]
    pub isola_force_max: Option<f64>,
    #[command(flatten)]
    pub adhesion: super::adhesion_args::AdhesionArgs,
    #[command(flatten)]
    pub out: super::OutputArgs,
}

fn oscillator(a: &FrcCmd, n: f64) -> Result<Oscillator> {
    let excitation = a.model.excitation(a.force, a.base)?;
    let restoring = a.restoring.into();
    let osc = Oscillator { exponent: n, damping_ratio: a.damping, excitation, restoring, omega: a.omega_min };
    osc.validate()?;
    Ok(osc)
}

/// The free-vibration backbone Ω₀ against the amplitude (u_high − u_low)/2, up to `amax`
/// (beyond u_max the free orbit flies: contact loss).
fn backbone(n: f64, amax: f64) -> Vec<(f64, f64)> {
    let u_top = 2.0 * amax.max(1e-3);
    (1..=80)
        .filter_map(|i| free::orbit(n, u_top * i as f64 / 80.0).ok())
        .filter(|o| o.amplitude() <= amax * 1.05)
        .map(|o| (o.omega0, o.amplitude()))
        .collect()
}

fn curve_json(n: f64, frc: &Frc) -> serde_json::Value {
    json!({
        "exponent": n,
        "points": frc.points,
        "folds": frc.folds,
        "period_doublings": frc.period_doublings,
        "jumps": frc.jumps,
        "jump_up": frc.jump_up,
        "jump_down": frc.jump_down,
        "harmonics": frc.harmonics,
        "notes": frc.notes,
    })
}

/// --restoring auto: the law of each point, the Taylor error there and the Taylor Ω ranges.
fn auto_json(value: &mut serde_json::Value, auto: &AutoFrc, tolerance: f64) {
    value["restoring"] = json!("auto");
    value["tolerance"] = json!(tolerance);
    value["point_restoring"] = json!(auto.choices.iter().map(|c| c.restoring).collect::<Vec<_>>());
    value["point_taylor_error"] = json!(auto.choices.iter().map(|c| c.taylor_error).collect::<Vec<_>>());
    value["taylor_ranges"] =
        json!(auto.taylor_ranges().iter().map(|r| json!({"omega_from": r.0, "omega_to": r.1})).collect::<Vec<_>>());
}

fn human_auto(auto: &AutoFrc, tolerance: f64) -> String {
    let taylor = auto.choices.iter().filter(|c| c.taylor()).count();
    let mut h = format!(
        "  restoring auto (tolerance {tolerance}): Taylor at {taylor} of {} points, exact at the rest\n",
        auto.choices.len()
    );
    for (w0, w1) in auto.taylor_ranges() {
        h.push_str(&format!("    Taylor for Ω from {w0:.6} to {w1:.6}\n"));
    }
    h
}

/// --isolas: one map per exponent over the FRC's Ω range and F̂ in [F̂/10, top], then the
/// detached branches at F̂.
fn isola_searches(a: &FrcCmd, oscillators: &[Oscillator], curves: &[Frc]) -> Result<Vec<IsolaSearch>> {
    if a.method != MethodArg::Continuation {
        bail!("--isolas needs --method continuation");
    }
    let level = oscillators[0].excitation.amplitude();
    let top = a.isola_force_max.unwrap_or(2.0 * level);
    if !(top.is_finite() && top > level && level > 0.0) {
        bail!("--isola-force-max {top}: must be > the forcing {level} (> 0)");
    }
    let s = MapSettings {
        omega_min: a.omega_min,
        omega_max: a.omega_max,
        force_min: 0.1 * level,
        force_max: top,
        frc_max_step: a.max_step,
        taylor_lines: 0,
        ..Default::default()
    };
    oscillators
        .iter()
        .zip(curves)
        .map(|(o, c)| {
            let map = compute_map(o, &s).context("map for --isolas")?;
            Ok(find_isolas(o, &s, &map, c, level)?)
        })
        .collect()
}

fn human_isolas(search: &IsolaSearch) -> String {
    let mut h = String::new();
    h.push_str(&format!("  isolas: {}\n", search.note));
    for i in &search.isolas {
        let (lo, hi) = i.points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |m, p| (m.0.min(p.0), m.1.max(p.0)));
        h.push_str(&format!(
            "    branch from the fold at Ω = {:.6}: Ω in [{lo:.6}, {hi:.6}], {} points, end {:?}\n",
            i.seed_omega,
            i.points.len(),
            i.end
        ));
    }
    h
}

fn settings(a: &FrcCmd) -> Result<FrcSettings> {
    let method = match a.method {
        MethodArg::Continuation => Method::Continuation,
        MethodArg::Hbm => Method::Hbm,
        MethodArg::Sweep => Method::Sweep,
    };
    if !(a.max_step.is_finite() && a.max_step > 0.0) {
        bail!("--max-step must be finite and > 0 (got {})", a.max_step);
    }
    let mut settings = FrcSettings {
        method,
        omega_min: a.omega_min,
        omega_max: a.omega_max,
        harmonics: a.harmonics,
        sweep_points: a.sweep_points,
        ..Default::default()
    };
    settings.continuation.max_step = a.max_step;
    // A step that cannot cross the range is refused before the output directory is made
    // (an invalid range is left to the FRC's own check, which names the flag).
    if method != Method::Sweep && a.omega_min > 0.0 && a.omega_max > a.omega_min {
        let mut cs = settings.continuation.clone();
        cs.lambda_range = (a.omega_min, a.omega_max);
        cs.validate()?;
    }
    Ok(settings)
}

const CSV_HEADER: [&str; 9] =
    ["exponent", "omega", "amplitude", "max", "min", "first_harmonic", "stable", "branch", "contact_loss"];

/// The CSV rows of one curve (columns of [`CSV_HEADER`]).
fn csv_rows(n: f64, frc: &Frc) -> Vec<Vec<f64>> {
    frc.points
        .iter()
        .map(|p| {
            vec![
                n,
                p.omega,
                p.amplitude,
                p.max,
                p.min,
                p.first_harmonic,
                p.stable as u8 as f64,
                p.branch as f64,
                p.contact_loss as u8 as f64,
            ]
        })
        .collect()
}

/// Draw one curve in colour c: its stretches (stable solid, unstable dashed; sweeps with
/// points), jump arrows and the free-vibration backbone.
fn plot_curve(plot: &mut LinePlot, n: f64, frc: &Frc, method: Method, c: usize) {
    for (k, s) in stretches(&frc.points, method).iter().enumerate() {
        let style = match (method, s.stable) {
            (Method::Sweep, _) => Style::LinePoints,
            (_, true) => Style::Solid,
            (_, false) => Style::Dashed,
        };
        let label = if method == Method::Sweep {
            format!("n = {n}, sweep {}", if s.branch == 0 { "up" } else { "down" })
        } else if k == 0 {
            format!("n = {n} (stable solid, unstable dashed)")
        } else {
            String::new()
        };
        plot.add(&label, s.omega_amplitude(&frc.points), style, c);
    }
    for j in &frc.jumps {
        plot.arrows.push(Arrow { from: (j.omega, j.from_amplitude), to: (j.omega, j.to_amplitude), colour: c });
    }
    let amax = frc.points.iter().map(|p| p.amplitude).fold(0.0, f64::max);
    let bb = backbone(n, amax);
    if !bb.is_empty() {
        plot.add(&format!("n = {n} backbone Ω₀"), bb, Style::Points, c);
    }
}

/// The human summary of one curve: points, harmonics, folds, period doublings, jumps, notes.
fn human_curve(n: f64, frc: &Frc) -> String {
    let mut human = format!("n = {n}: {} points", frc.points.len());
    if let Some(h) = frc.harmonics {
        human.push_str(&format!(", H = {h}"));
    }
    human.push('\n');
    for f in &frc.folds {
        human.push_str(&format!("  fold at Ω = {:.6}, amplitude {:.6}\n", f.omega, f.amplitude));
    }
    for f in &frc.period_doublings {
        human.push_str(&format!("  period doubling at Ω = {:.6}, amplitude {:.6}\n", f.omega, f.amplitude));
    }
    if let Some(w) = frc.jump_up {
        human.push_str(&format!("  jump up at Ω = {w:.6}\n"));
    }
    if let Some(w) = frc.jump_down {
        human.push_str(&format!("  jump down at Ω = {w:.6}\n"));
    }
    for note in &frc.notes {
        human.push_str(&format!("  note: {note}\n"));
    }
    human
}

pub fn run(mut a: FrcCmd) -> Result<()> {
    a.out.check()?;
    let from_fit = a.fit.resolve()?;
    if let Some(f) = &from_fit {
        a.exponent = vec![f.law.n];
    }
    if let Some(&n) = a.exponent.first() {
        if let Some(ad) = a.adhesion.law(a.restoring, n, &a.fit, from_fit.as_ref())? {
            if a.exponent.len() > 1 {
                bail!("the adhesive law is normalised with one exponent: give one --exponent");
            }
            if a.method == MethodArg::Hbm || a.continue_in == ContinueArg::Force || a.isolas {
                bail!(
                    "the adhesive law is hysteretic (two branches switched by events): use --method continuation \
                     (shooting with saltation matrices, piecewise between grazings) or --method sweep; hbm, \
                     --continue force and --isolas assume a smooth law"
                );
            }
            let osc = oscillator(&a, n)?;
            if a.method == MethodArg::Continuation {
                return super::adhesive::frc_continuation(
                    &a.out,
                    osc,
                    ad,
                    (a.omega_min, a.omega_max),
                    a.max_step,
                    from_fit.as_ref(),
                );
            }
            return super::adhesive::frc(
                &a.out,
                osc,
                ad,
                (a.omega_min, a.omega_max),
                a.sweep_points,
                from_fit.as_ref(),
            );
        }
    }
    if a.continue_in == ContinueArg::Force {
        if a.method != MethodArg::Continuation {
            bail!("--continue force supports --method continuation only");
        }
        if a.restoring == RestoringArg::Auto {
            bail!("--restoring auto is not supported with --continue force (use exact or taylor)");
        }
        let exponents = a.exponent.clone();
        return super::frc_force::run(a, &exponents, from_fit);
    }
    let oscillators = a.exponent.iter().map(|&n| oscillator(&a, n)).collect::<Result<Vec<_>>>()?;
    let settings = settings(&a)?;
    let method = settings.method;
    let dir = a.out.create()?;
    let mut run = RunInfo::start();
    let bar = a.out.progress(oscillators.len() as u64, "frequency-response curves");
    let start = Instant::now();
    let mut curves = Vec::new();
    let mut autos = Vec::new();
    for osc in &oscillators {
        let context = || format!("FRC for n = {}", osc.exponent);
        if a.restoring == RestoringArg::Auto {
            let auto = auto_frc(osc, &settings, a.tolerance).with_context(context)?;
            curves.push(auto.frc.clone());
            autos.push(auto);
        } else {
            curves.push(frequency_response(osc, &settings).with_context(context)?);
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let isolas = if a.isolas { Some(isola_searches(&a, &oscillators, &curves)?) } else { None };
    let seconds = start.elapsed().as_secs_f64();

    let mut rows = Vec::new();
    let mut plot = LinePlot::new("Frequency response", "Ω", "amplitude (max − min)/2");
    for (c, (frc, osc)) in curves.iter().zip(&oscillators).enumerate() {
        rows.extend(csv_rows(osc.exponent, frc));
        plot_curve(&mut plot, osc.exponent, frc, method, c);
    }
    let csv = dir.write_csv("frc.csv", &CSV_HEADER, &rows)?;
    let svg = dir.file("frc.svg");
    plot.save(&svg)?;

    let mut value = curve_json(oscillators[0].exponent, &curves[0]);
    if let Some(auto) = autos.first() {
        auto_json(&mut value, auto, a.tolerance);
    }
    value["method"] = json!(method);
    if let Some(list) = &isolas {
        value["isolas"] = json!(list[0]);
    }
    if let Some(f) = &from_fit {
        value["from_fit"] = f.json();
    }
    if curves.len() > 1 {
        let all = curves.iter().zip(&oscillators).enumerate().map(|(k, (f, o))| {
            let mut v = curve_json(o.exponent, f);
            if let Some(auto) = autos.get(k) {
                auto_json(&mut v, auto, a.tolerance);
            }
            v
        });
        value["curves"] = json!(all.collect::<Vec<_>>());
    }
    dir.write("frc.json", serde_json::to_string_pretty(&value)?.as_bytes())?;
    // The wall time varies from run to run: in run.json and on stdout, not in frc.json.
    run.set("frc_seconds", seconds).write(&dir)?;
    value["seconds"] = json!(seconds);

    let mut human = from_fit.as_ref().map(|f| f.human()).unwrap_or_default();
    for (k, (frc, osc)) in curves.iter().zip(&oscillators).enumerate() {
        human.push_str(&human_curve(osc.exponent, frc));
        if let Some(auto) = autos.get(k) {
            human.push_str(&human_auto(auto, a.tolerance));
        }
    }
    for search in isolas.iter().flatten() {
        human.push_str(&human_isolas(search));
    }
    human.push_str(&format!("{seconds:.3} s; wrote {}, {}\n", csv.display(), svg.display()));
    a.out.emit(&value, &human);
    Ok(())
}
