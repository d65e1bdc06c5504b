//! `roughcontact frc`: frequency-response curves of the contact oscillator (one or several
//! exponents), with folds, jumps, stability and the free-vibration backbone.

use super::oscillator_args::{ModelArg, RestoringArg};
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use roughcontact::dynamics::branches::stretches;
use roughcontact::dynamics::frc::{frequency_response, Frc, FrcSettings, Method};
use roughcontact::dynamics::free;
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
    #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
    pub omega_min: f64,
    /// Highest frequency Ω.
    #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
    pub omega_max: f64,
    #[arg(long, value_enum, default_value_t = MethodArg::Continuation)]
    pub method: MethodArg,
    #[arg(long, value_enum, default_value_t = RestoringArg::Exact)]
    pub restoring: RestoringArg,
    /// Harmonic balance: number of harmonics H (default: adapted).
    #[arg(long)]
    pub harmonics: Option<usize>,
    /// Continuation: largest arclength step (smaller resolves narrow superharmonic peaks).
    #[arg(long, default_value_t = 0.03)]
    pub max_step: f64,
    /// Sweep: number of frequencies.
    #[arg(long, default_value_t = 121)]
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
    if a.continue_in == ContinueArg::Force {
        if a.method != MethodArg::Continuation {
            bail!("--continue force supports --method continuation only");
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
    for osc in &oscillators {
        let frc = frequency_response(osc, &settings).with_context(|| format!("FRC for n = {}", osc.exponent))?;
        curves.push(frc);
        bar.inc(1);
    }
    bar.finish_and_clear();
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
    value["method"] = json!(method);
    if let Some(f) = &from_fit {
        value["from_fit"] = f.json();
    }
    if curves.len() > 1 {
        value["curves"] =
            json!(curves.iter().zip(&oscillators).map(|(f, o)| curve_json(o.exponent, f)).collect::<Vec<_>>());
    }
    dir.write("frc.json", serde_json::to_string_pretty(&value)?.as_bytes())?;
    // The wall time varies from run to run: in run.json and on stdout, not in frc.json.
    run.set("frc_seconds", seconds).write(&dir)?;
    value["seconds"] = json!(seconds);

    let mut human = from_fit.as_ref().map(|f| f.human()).unwrap_or_default();
    for (frc, osc) in curves.iter().zip(&oscillators) {
        human.push_str(&human_curve(osc.exponent, frc));
    }
    human.push_str(&format!("{seconds:.3} s; wrote {}, {}\n", csv.display(), svg.display()));
    a.out.emit(&value, &human);
    Ok(())
}
