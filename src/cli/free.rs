//! `roughcontact free`: u_max and the natural frequency Ω₀(u₀) of the free undamped contact
//! oscillator (thesis §3.4, Figs. 3.4-3.8), for one exponent or a comma list in one plot.

use super::oscillator_args::RestoringArg;
use anyhow::{bail, Context, Result};
use clap::Args;
use roughcontact::dynamics::free::{orbit, FreeOrbit};
use roughcontact::dynamics::free_options::FreeOptions;
use roughcontact::plot::{LinePlot, Style};
use roughcontact::reference::oscillator::u_max;
use serde_json::json;

#[derive(Args, Debug)]
pub struct FreeCmd {
    /// Exponent n > 0, or a comma list (one curve each, in one plot). Required unless --from-fit.
    #[arg(long, required_unless_present = "from_fit", value_delimiter = ',', allow_negative_numbers = true)]
    pub exponent: Vec<f64>,
    #[command(flatten)]
    pub fit: super::FromFitArgs,
    /// Initial displacements u₀ (at rest), comma list; default: a curve over -1 ≤ u₀ ≤ u_max.
    /// Values beyond u_max (or ≤ -1) give orbits with contact loss.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub u0: Option<Vec<f64>>,
    /// Points of the default curve.
    #[arg(long, default_value_t = FreeOptions::default().points, value_parser = clap::value_parser!(u64).range(2..))]
    pub points: u64,
    /// Restoring law: exact, or `table FILE` (a tabulated static curve, docs/theory.md §3.1).
    #[arg(long, value_enum, default_value_t = RestoringArg::Exact)]
    pub restoring: RestoringArg,
    #[command(flatten)]
    pub adhesion: super::adhesion_args::AdhesionArgs,
    #[command(flatten)]
    pub out: super::OutputArgs,
}

pub fn run(mut a: FreeCmd) -> Result<()> {
    a.out.check()?;
    let from_fit = a.fit.resolve()?;
    if let Some(f) = &from_fit {
        a.exponent = vec![f.law.n];
    }
    if matches!(a.restoring, RestoringArg::Taylor | RestoringArg::Auto) {
        bail!("free computes the exact law's orbits: --restoring takes exact or table FILE");
    }
    if let Some(&n) = a.exponent.first() {
        if let Some(ad) = a.adhesion.law(a.restoring, n, &a.fit, from_fit.as_ref())? {
            if a.exponent.len() > 1 {
                bail!("the adhesive law is normalised with one exponent: give one --exponent");
            }
            return super::adhesive::free(&a.out, ad, a.u0.as_deref(), a.points, from_fit.as_ref());
        }
    }
    let mut orbits: Vec<Vec<FreeOrbit>> = Vec::new();
    for &n in &a.exponent {
        let u0s = FreeOptions { u0: a.u0.clone(), points: a.points }.u0s(n);
        let curve = u0s
            .iter()
            .map(|&u0| orbit(n, u0).with_context(|| format!("free vibration n = {n}, u0 = {u0:e}")))
            .collect::<Result<Vec<_>>>()?;
        orbits.push(curve);
    }

    let dir = a.out.create()?;
    let rows: Vec<Vec<f64>> = orbits
        .iter()
        .flatten()
        .map(|o| {
            vec![o.exponent, o.u0, o.omega0, o.period, o.contact_loss as u8 as f64, o.u_low, o.u_high, o.flight_time]
        })
        .collect();
    let csv = dir.write_csv(
        "free.csv",
        &["exponent", "u0", "omega0", "period", "contact_loss", "u_low", "u_high", "flight_time"],
        &rows,
    )?;
    let style = if a.u0.is_some() { Style::LinePoints } else { Style::Solid };
    let mut plot = LinePlot::new(
        "Natural frequency of the free contact oscillator",
        "initial displacement u0",
        "natural frequency Ω0",
    );
    for (i, curve) in orbits.iter().enumerate() {
        plot.add(&format!("n = {}", a.exponent[i]), curve.iter().map(|o| (o.u0, o.omega0)).collect(), style, i);
    }
    let svg = dir.file("free.svg");
    plot.save(&svg)?;

    let u_maxes: Vec<f64> = a.exponent.iter().map(|&n| u_max(n)).collect();
    let points: Vec<serde_json::Value> = orbits
        .iter()
        .flatten()
        .map(|o| json!({"exponent": o.exponent, "u0": o.u0, "omega0": o.omega0, "period": o.period, "contact_loss": o.contact_loss}))
        .collect();
    let (exponent, u_max_json) = if a.exponent.len() == 1 {
        (json!(a.exponent[0]), json!(u_maxes[0]))
    } else {
        (json!(a.exponent), json!(u_maxes))
    };
    let mut value = json!({
        "exponent": exponent,
        "u_max": u_max_json,
        "points": points,
        "files": [csv.display().to_string(), svg.display().to_string()],
    });
    let mut human = String::new();
    if let Some(f) = &from_fit {
        value["from_fit"] = f.json();
        human += &f.human();
    }
    for (i, &n) in a.exponent.iter().enumerate() {
        let c = &orbits[i];
        let (lo, hi) =
            c.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), o| (l.min(o.omega0), h.max(o.omega0)));
        human += &format!("n = {n}: u_max = {:.6}, Ω0 in [{lo:.6}, {hi:.6}] over {} points\n", u_maxes[i], c.len());
    }
    human += &format!("wrote {} and {}\n", csv.display(), svg.display());
    a.out.emit(&value, &human);
    Ok(())
}
