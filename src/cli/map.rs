//! `roughcontact map`: the (Ω, F̂) map of the contact oscillator: fold curves and cusps
//! (bistable region), the contact-loss boundary, the Taylor-adequacy boundary and
//! period-doubling curves, with a figure of the regions.

use super::oscillator_args::{ModelArg, RestoringArg};
use anyhow::{bail, Context, Result};
use clap::Args;
use roughcontact::budget::{self, Estimate};
use roughcontact::dynamics::map::tracer::TraceSettings;
use roughcontact::dynamics::map::{compute_auto_map, compute_map, Map, MapCurve, MapSettings};
use roughcontact::dynamics::model::{Excitation, Oscillator};
use roughcontact::plot::map::{save_map, MapBox};
use serde_json::json;
use std::time::Instant;

#[derive(Args, Debug)]
pub struct MapCmd {
    /// Excitation model (for base and base-thesis the "force" is the base amplitude Z).
    #[arg(long, value_enum, default_value_t = ModelArg::Force)]
    pub model: ModelArg,
    /// Exponent n of the contact law (> 0). Required unless --from-fit.
    #[arg(long, required_unless_present = "from_fit", allow_negative_numbers = true)]
    pub exponent: Option<f64>,
    #[command(flatten)]
    pub fit: super::FromFitArgs,
    /// Damping ratio ζ ≥ 0.
    #[arg(long, allow_negative_numbers = true)]
    pub damping: f64,
    #[arg(long, default_value_t = MapSettings::default().omega_min, allow_negative_numbers = true)]
    pub omega_min: f64,
    #[arg(long, default_value_t = MapSettings::default().omega_max, allow_negative_numbers = true)]
    pub omega_max: f64,
    /// Lowest forcing F̂ (Model I) or base amplitude Z (Model II).
    #[arg(long, alias = "base-min", default_value_t = MapSettings::default().force_min, allow_negative_numbers = true)]
    pub force_min: f64,
    /// Highest forcing F̂ (Model I) or base amplitude Z (Model II).
    #[arg(long, alias = "base-max", default_value_t = MapSettings::default().force_max, allow_negative_numbers = true)]
    pub force_max: f64,
    /// Restoring law of the map (the Taylor boundary always compares Taylor with exact; auto:
    /// the Taylor law's fold curves where adequate at the point, the exact law's elsewhere).
    #[arg(long, value_enum, default_value_t = RestoringArg::Exact)]
    pub restoring: RestoringArg,
    /// Relative amplitude difference Taylor vs exact bounding the Taylor-adequate region.
    #[arg(long, default_value_t = MapSettings::default().tolerance, allow_negative_numbers = true)]
    pub tolerance: f64,
    /// Largest step of the seeding FRC (as `frc --max-step`).
    #[arg(long, default_value_t = MapSettings::default().frc_max_step, allow_negative_numbers = true)]
    pub max_step: f64,
    /// Lines of constant Ω seeding the Taylor boundary (0: skip it).
    #[arg(long, default_value_t = MapSettings::default().taylor_lines)]
    pub taylor_lines: usize,
    /// Adhesive law: frequencies of each sweep of the map's grid.
    #[arg(long, default_value_t = 21)]
    pub omega_points: usize,
    /// Adhesive law: forcing levels of the map's grid, from --force-min to --force-max.
    #[arg(long, default_value_t = 4)]
    pub force_levels: usize,
    /// Adhesive law: also trace the FRC of each forcing level by continuation (stable and
    /// unstable orbits, folds, grazings): map_continuation.{csv,svg,json}.
    #[arg(long)]
    pub continuation: bool,
    /// Adhesive law (--adhesion dmt|maugis): a series in the work of adhesion w > 0 [J/m²],
    /// each traced by continuation at every forcing level (implies --continuation, replaces --work).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub work_series: Option<Vec<f64>>,
    #[command(flatten)]
    pub adhesion: super::adhesion_args::AdhesionArgs,
    #[command(flatten)]
    pub out: super::OutputArgs,
}

/// The work of a map (before it runs): orbit evaluations ([`budget::orbit`] at the lowest Ω
/// of the box) of the seeding FRC (its λ range in steps of --max-step, a few Newton
/// iterations each, at most the continuation's point limit), of the fold, period-doubling
/// and contact-loss curves (a handful, each at most [`TraceSettings::default`]'s point limit
/// with its Newton iterations, a monodromy each), and of the Taylor lines (their force levels
/// for both laws, then a curve each).
pub fn estimate(a: &MapCmd) -> Estimate {
    let per = budget::orbit(a.omega_min, a.damping);
    let step = if a.max_step > 0.0 && a.max_step.is_finite() { a.max_step } else { 0.03 };
    let range = if (a.omega_max - a.omega_min).is_finite() { (a.omega_max - a.omega_min).abs() } else { 1.0 };
    let cs = roughcontact::dynamics::continuation::Settings::default();
    let frc = (3.0 * range / step).min(cs.max_points as f64) * 2.0 * 5.0;
    let ts = TraceSettings::default();
    let per_curve = ts.max_points as f64 * ts.max_newton as f64 * 3.0;
    let curves = 8.0 * per_curve;
    let s = MapSettings::default();
    let taylor = a.taylor_lines as f64 * (s.taylor_levels as f64 * 2.0 * 10.0 + 2.0 * per_curve);
    Estimate::new(1e6 + 1e4 * a.taylor_lines as f64, (frc + curves + taylor) * per)
}

fn curve_rows(kind: f64, curves: &[MapCurve], rows: &mut Vec<Vec<f64>>) {
    for (k, c) in curves.iter().enumerate() {
        for p in &c.points {
            rows.push(vec![kind, k as f64, p.omega, p.force, p.amplitude]);
        }
    }
}

fn human(map: &Map, seconds: f64) -> String {
    let mut h = String::new();
    let count = |c: &[MapCurve]| c.iter().map(|c| c.points.len()).sum::<usize>();
    h.push_str(&format!("fold curves: {} ({} points)\n", map.fold_curves.len(), count(&map.fold_curves)));
    for c in map.fold_curves.iter().filter(|c| c.restoring.is_some()) {
        let (a, b) = (&c.points[0], &c.points[c.points.len() - 1]);
        h.push_str(&format!(
            "  {} law from (Ω, F̂) = ({:.4}, {:.4}) to ({:.4}, {:.4}), {} points\n",
            c.restoring.as_deref().unwrap_or("exact"),
            a.omega,
            a.force,
            b.omega,
            b.force,
            c.points.len()
        ));
    }
    for c in &map.cusps {
        h.push_str(&format!(
            "  {:?} at Ω = {:.6}, F̂ = {:.6}, amplitude {:.4}\n",
            c.kind, c.omega, c.force, c.amplitude
        ));
    }
    h.push_str(&format!("contact-loss curves: {}\n", map.contact_loss_curve.len()));
    h.push_str(&format!("Taylor boundary curves: {}\n", map.taylor_boundary.len()));
    h.push_str(&format!("period-doubling curves: {}\n", map.period_doubling_curves.len()));
    for n in &map.notes {
        h.push_str(&format!("  note: {n}\n"));
    }
    h.push_str(&format!("{seconds:.3} s\n"));
    h
}

pub fn run(a: MapCmd) -> Result<()> {
    a.out.check()?;
    let from_fit = a.fit.resolve()?;
    let n = a.fit.exponent(&from_fit, a.exponent)?;
    if !(a.max_step.is_finite() && a.max_step > 0.0) {
        bail!("--max-step must be finite and > 0 (got {})", a.max_step);
    }
    let excitation = match a.model {
        ModelArg::Force => Excitation::Force { amplitude: a.force_max },
        ModelArg::Base => Excitation::Base { amplitude: a.force_max },
        ModelArg::BaseThesis => Excitation::BaseThesis { amplitude: a.force_max },
    };
    let osc =
        Oscillator { exponent: n, damping_ratio: a.damping, excitation, restoring: a.restoring.into(), omega: 1.0 };
    osc.validate()?;
    if let Some(series) = &a.work_series {
        if a.adhesion.adhesion.is_none() {
            bail!("--work-series is a series of the adhesive law: give --adhesion dmt|maugis");
        }
        if series.is_empty() {
            bail!("invalid parameter work-series: give at least one w > 0");
        }
        let mut laws = Vec::new();
        for &w in series {
            if !(w.is_finite() && w > 0.0) {
                bail!(
                    "invalid parameter work-series = {}: each w must be finite and > 0 (J/m²; w = 0 is the non-adhesive map: run map without --adhesion)",
                    roughcontact::error::number(w)
                );
            }
            let args = super::adhesion_args::AdhesionArgs { work: Some(w), ..a.adhesion.clone() };
            let ad = args.law(a.restoring, n, &a.fit, from_fit.as_ref())?.context("adhesive law of the series")?;
            laws.push((Some(w), ad));
        }
        let forces = super::adhesive::force_levels((a.force_min, a.force_max), a.force_levels)?;
        return super::adhesive::map_continuation(&a.out, osc, laws, (a.omega_min, a.omega_max), a.max_step, &forces);
    }
    if let Some(ad) = a.adhesion.law(a.restoring, n, &a.fit, from_fit.as_ref())? {
        if a.continuation {
            let forces = super::adhesive::force_levels((a.force_min, a.force_max), a.force_levels)?;
            return super::adhesive::map_continuation(
                &a.out,
                osc,
                vec![(None, ad)],
                (a.omega_min, a.omega_max),
                a.max_step,
                &forces,
            );
        }
        return super::adhesive::map(
            &a.out,
            osc,
            ad,
            (a.omega_min, a.omega_max),
            a.omega_points,
            (a.force_min, a.force_max),
            a.force_levels,
            from_fit.as_ref(),
        );
    }
    let s = MapSettings {
        omega_min: a.omega_min,
        omega_max: a.omega_max,
        force_min: a.force_min,
        force_max: a.force_max,
        tolerance: a.tolerance,
        frc_max_step: a.max_step,
        taylor_lines: a.taylor_lines,
        ..Default::default()
    };
    let start = Instant::now();
    let map = if a.restoring == RestoringArg::Auto {
        compute_auto_map(&osc, &s).context("map (restoring auto)")?
    } else {
        compute_map(&osc, &s).context("map")?
    };
    let seconds = start.elapsed().as_secs_f64();

    let dir = a.out.create()?;
    let mut rows = vec![];
    curve_rows(0.0, &map.fold_curves, &mut rows);
    curve_rows(1.0, &map.contact_loss_curve, &mut rows);
    curve_rows(2.0, &map.taylor_boundary, &mut rows);
    curve_rows(3.0, &map.period_doubling_curves, &mut rows);
    let csv = dir.write_csv("map.csv", &["kind", "curve", "omega", "force", "amplitude"], &rows)?;
    let svg = dir.file("map.svg");
    let bx = MapBox { omega: (s.omega_min, s.omega_max), force: (s.force_min, s.force_max) };
    let label = if a.model == ModelArg::Force { "F̂ = F/W" } else { "Z = Y/z_s" };
    save_map(&svg, &map, bx, &format!("(Ω, {label}) map, n = {n}, ζ = {}", a.damping), label)?;
    let mut value = serde_json::to_value(&map)?;
    value["seconds"] = json!(seconds);
    value["exponent"] = json!(n);
    value["damping"] = json!(a.damping);
    value["tolerance"] = json!(a.tolerance);
    value["restoring"] = json!(match a.restoring {
        RestoringArg::Exact => "exact",
        RestoringArg::Taylor => "taylor",
        RestoringArg::Auto => "auto",
        RestoringArg::Table => "table",
    });
    value["csv"] = json!(csv.display().to_string());
    value["figure"] = json!(svg.display().to_string());
    if let Some(f) = &from_fit {
        value["from_fit"] = f.json();
    }
    dir.write("map.json", serde_json::to_string_pretty(&value)?.as_bytes())?;
    let mut text = from_fit.as_ref().map(|f| f.human()).unwrap_or_default();
    text.push_str(&human(&map, seconds));
    text.push_str(&format!("wrote {}, {}\n", csv.display(), svg.display()));
    a.out.emit(&value, &text);
    Ok(())
}
