//! `roughcontact response`: a forced time history of the contact oscillator (thesis Figs.
//! 3.24-3.27, 4.15-4.20): CSV, time-displacement plot, phase portrait, and a summary of the
//! last forcing period.

use super::oscillator_args::{ModelArg, RestoringArg};
use anyhow::{Context, Result};
use clap::{ArgGroup, Args};
use roughcontact::dynamics::map::auto::AutoChoice;
use roughcontact::dynamics::model::Oscillator;
use roughcontact::dynamics::response_options::ResponseSettings;
use roughcontact::dynamics::response_summary;
use roughcontact::plot::{LinePlot, Style};
use serde_json::json;

#[derive(Args, Debug)]
#[command(group(ArgGroup::new("excitation").required(true).args(["force", "base"])))]
pub struct ResponseCmd {
    /// Excitation model.
    #[arg(long, value_enum, default_value_t = ModelArg::Force)]
    pub model: ModelArg,
    /// Exponent n > 0 (required unless --from-fit).
    #[arg(long, required_unless_present = "from_fit", allow_negative_numbers = true)]
    pub exponent: Option<f64>,
    #[command(flatten)]
    pub fit: super::FromFitArgs,
    /// Damping ratio ζ ≥ 0.
    #[arg(long, allow_negative_numbers = true)]
    pub damping: f64,
    /// Normalised force amplitude F̂ = F/W (model force).
    #[arg(long, allow_negative_numbers = true)]
    pub force: Option<f64>,
    /// Normalised base amplitude Z = Y/z_s (models base, base-thesis).
    #[arg(long, allow_negative_numbers = true)]
    pub base: Option<f64>,
    /// Normalised excitation frequency 0 < Ω ≤ 1e4.
    #[arg(long, allow_negative_numbers = true)]
    pub omega: f64,
    /// Restoring force law.
    #[arg(long, value_enum, default_value_t = RestoringArg::Exact)]
    pub restoring: RestoringArg,
    /// --restoring auto: largest relative amplitude error |A_taylor − A_exact|/A_exact of the Taylor model.
    #[arg(long, default_value_t = ResponseSettings::default().tolerance, allow_negative_numbers = true)]
    pub tolerance: f64,
    /// Initial displacement u(0).
    #[arg(long, default_value_t = ResponseSettings::default().u0, allow_negative_numbers = true)]
    pub u0: f64,
    /// Initial velocity u'(0).
    #[arg(long, default_value_t = ResponseSettings::default().v0, allow_negative_numbers = true)]
    pub v0: f64,
    /// Forcing periods integrated.
    #[arg(long, default_value_t = ResponseSettings::default().periods)]
    pub periods: u64,
    /// Last periods written to the CSV and plots.
    #[arg(long, default_value_t = ResponseSettings::default().record_periods)]
    pub record_periods: u64,
    /// Samples per forcing period in the CSV and plots.
    #[arg(long, default_value_t = ResponseSettings::default().samples_per_period)]
    pub samples_per_period: usize,
    /// Relative tolerance of the integrator (atol = rtol/100), in [1e-13, 1e-2].
    #[arg(long, default_value_t = ResponseSettings::default().rtol)]
    pub rtol: f64,
    /// Most integrator steps before giving up with an error.
    #[arg(long, default_value_t = ResponseSettings::default().max_steps)]
    pub max_steps: u64,
    /// Tolerance for `periodic`: max |Δu|, |Δu'| of the last two Poincaré points.
    #[arg(long, default_value_t = ResponseSettings::default().periodic_tol)]
    pub periodic_tol: f64,
    #[command(flatten)]
    pub adhesion: super::adhesion_args::AdhesionArgs,
    #[command(flatten)]
    pub out: super::OutputArgs,
}

/// --restoring auto: the law used and the Taylor error in the JSON; returns the human line.
fn auto_line(c: &AutoChoice, tolerance: f64) -> String {
    format!(
        "restoring auto: {} law used (Taylor amplitude error {:+.3e} at the reached amplitude, tolerance {tolerance})\n",
        c.restoring,
        c.taylor_error.unwrap_or(f64::NAN),
    )
}

pub fn run(a: ResponseCmd) -> Result<()> {
    a.out.check()?;
    let from_fit = a.fit.resolve()?;
    let exponent = a.fit.exponent(&from_fit, a.exponent)?;
    let excitation = a.model.excitation(a.force, a.base)?;
    let restoring = a.restoring.into();
    let settings = ResponseSettings {
        u0: a.u0,
        v0: a.v0,
        periods: a.periods,
        record_periods: a.record_periods,
        samples_per_period: a.samples_per_period,
        rtol: a.rtol,
        max_steps: a.max_steps,
        periodic_tol: a.periodic_tol,
        tolerance: a.tolerance,
    };
    settings.validate()?;
    let osc = Oscillator { exponent, damping_ratio: a.damping, excitation, restoring, omega: a.omega };
    osc.validate()?;
    let opts = settings.options();
    if let Some(ad) = a.adhesion.law(a.restoring, exponent, &a.fit, from_fit.as_ref())? {
        return super::adhesive::response(&a.out, osc, ad, a.u0, a.v0, &opts, from_fit.as_ref());
    }
    let auto = a.restoring == RestoringArg::Auto;
    let ran = response_summary::run(&osc, a.u0, a.v0, &opts, auto, a.tolerance).context(if auto {
        "time histories"
    } else {
        "time history"
    })?;
    let th = &ran.history;

    let dir = a.out.create()?;
    let rows: Vec<Vec<f64>> = (0..th.tau.len()).map(|i| vec![th.tau[i], th.u[i], th.v[i]]).collect();
    let csv = dir.write_csv("response.csv", &["tau", "u", "v"], &rows)?;
    let prow: Vec<Vec<f64>> = th.poincare.iter().map(|p| p.to_vec()).collect();
    let pcsv = dir.write_csv("poincare.csv", &["tau", "u", "v"], &prow)?;
    let label = format!("n = {}, ζ = {}, Ω = {}", exponent, a.damping, a.omega);
    let displacement = if a.model == ModelArg::Base { "relative displacement u" } else { "displacement u" };
    let time_plot = LinePlot::new("Time history", "time τ", displacement).with(
        &label,
        th.tau.iter().copied().zip(th.u.iter().copied()).collect(),
        Style::Solid,
        0,
    );
    let time_svg = dir.file("response.svg");
    time_plot.save(&time_svg)?;
    let phase_plot = LinePlot::new("Phase portrait", displacement, "velocity u'").with(
        &label,
        th.u.iter().copied().zip(th.v.iter().copied()).collect(),
        Style::Solid,
        0,
    );
    let phase_svg = dir.file("phase.svg");
    phase_plot.save(&phase_svg)?;

    let files: Vec<String> = [&csv, &pcsv, &time_svg, &phase_svg].iter().map(|p| p.display().to_string()).collect();
    let mut value = ran.summary(&osc, a.periods, a.tolerance);
    value["files"] = json!(files);
    let model = response_summary::model_name(&osc.excitation);
    let mut human = from_fit.as_ref().map(|f| f.human()).unwrap_or_default();
    if let Some(c) = &ran.auto {
        human += &auto_line(c, a.tolerance);
    }
    human += &format!(
        "{model} model, {label}: over the last period max = {:.8}, min = {:.8}, amplitude = {:.8}; contact loss: {}; periodic: {} (Poincaré mismatch {:.2e})\nwrote {}\n",
        th.max,
        th.min,
        th.amplitude,
        th.contact_loss,
        th.periodic,
        th.poincare_mismatch,
        files.join(", ")
    );
    if let Some(f) = &from_fit {
        value["from_fit"] = f.json();
    }
    a.out.emit(&value, &human);
    Ok(())
}
