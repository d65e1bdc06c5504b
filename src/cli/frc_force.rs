//! `roughcontact frc --continue force`: the response against forcing at a fixed frequency
//! (S-curves), stable and unstable branches, folds and jumps; the JSON of `frc` with `force` in
//! place of `omega`.

use super::frc::FrcCmd;
use super::oscillator_args::ModelArg;
use anyhow::{bail, Context, Result};
use roughcontact::dynamics::continuation;
use roughcontact::dynamics::map::force_curve::{force_response, ForceResponse};
use roughcontact::dynamics::model::{Excitation, Oscillator};
use roughcontact::dynamics::shooting;
use roughcontact::plot::{Arrow, LinePlot, Style};
use serde_json::json;
use std::time::Instant;

fn curve_json(n: f64, r: &ForceResponse) -> serde_json::Value {
    let largest = |up: bool| {
        r.jumps
            .iter()
            .filter(|j| (j.to_amplitude > j.from_amplitude) == up)
            .max_by(|a, b| {
                (a.to_amplitude - a.from_amplitude).abs().total_cmp(&(b.to_amplitude - b.from_amplitude).abs())
            })
            .map(|j| j.force)
    };
    json!({
        "exponent": n,
        "omega": r.omega,
        "points": r.points,
        "folds": r.folds,
        "period_doublings": r.period_doublings,
        "jumps": r.jumps,
        "jump_up": largest(true),
        "jump_down": largest(false),
        "harmonics": null,
        "notes": r.notes,
    })
}

pub fn run(a: FrcCmd, exponents: &[f64], from_fit: Option<super::FromFit>) -> Result<()> {
    let Some(omega) = a.omega else { bail!("--continue force needs --omega W") };
    let (f0, f1) = (a.force_min.unwrap_or(0.01), a.force_max.unwrap_or(0.3));
    if !(f1.is_finite() && f0.is_finite() && f0 >= 0.0 && f1 > f0) {
        bail!("--force-min {f0} and --force-max {f1}: need 0 <= force-min < force-max");
    }
    let excitation = match a.model {
        ModelArg::Force => Excitation::Force { amplitude: f0 },
        ModelArg::Base => Excitation::Base { amplitude: f0 },
        ModelArg::BaseThesis => Excitation::BaseThesis { amplitude: f0 },
    };
    let oscillators: Vec<Oscillator> = exponents
        .iter()
        .map(|&n| Oscillator {
            exponent: n,
            damping_ratio: a.damping,
            excitation,
            restoring: a.restoring.into(),
            omega,
        })
        .collect();
    for o in &oscillators {
        o.validate()?;
    }
    if !(a.max_step.is_finite() && a.max_step > 0.0) {
        bail!("--max-step must be finite and > 0 (got {})", a.max_step);
    }
    let cs = continuation::Settings { max_step: a.max_step, max_turn: 0.1, ..Default::default() };
    let start = Instant::now();
    let curves = oscillators
        .iter()
        .map(|o| {
            force_response(o, omega, f0, f1, shooting::default_options(), &cs)
                .with_context(|| format!("S-curve for n = {}", o.exponent))
        })
        .collect::<Result<Vec<_>>>()?;
    let seconds = start.elapsed().as_secs_f64();
    let dir = a.out.create()?;
    let header = ["exponent", "force", "amplitude", "max", "min", "first_harmonic", "stable", "branch", "contact_loss"];
    let mut rows = vec![];
    let label = if a.model == ModelArg::Force { "F̂" } else { "Z" };
    let mut plot = LinePlot::new(&format!("Response against forcing at Ω = {omega}"), label, "amplitude (max − min)/2");
    for (c, (r, o)) in curves.iter().zip(&oscillators).enumerate() {
        for p in &r.points {
            rows.push(vec![
                o.exponent,
                p.force,
                p.amplitude,
                p.max,
                p.min,
                p.first_harmonic,
                p.stable as u8 as f64,
                p.branch as f64,
                p.contact_loss as u8 as f64,
            ]);
        }
        let mut i = 0;
        while i < r.points.len() {
            let b = r.points[i].branch;
            let mut j = i;
            while j + 1 < r.points.len() && r.points[j + 1].branch == b {
                j += 1;
            }
            let end = (j + 1).min(r.points.len() - 1);
            let pts = r.points[i..=end].iter().map(|p| (p.force, p.amplitude)).collect();
            let style = if r.points[i].stable { Style::Solid } else { Style::Dashed };
            let name =
                if i == 0 { format!("n = {} (stable solid, unstable dashed)", o.exponent) } else { String::new() };
            plot.add(&name, pts, style, c);
            i = j + 1;
        }
        for j in &r.jumps {
            plot.arrows.push(Arrow { from: (j.force, j.from_amplitude), to: (j.force, j.to_amplitude), colour: c });
        }
    }
    let csv = dir.write_csv("frc.csv", &header, &rows)?;
    let svg = dir.file("frc.svg");
    plot.save(&svg)?;
    let mut value = curve_json(oscillators[0].exponent, &curves[0]);
    value["method"] = json!("continuation");
    value["continue"] = json!("force");
    value["seconds"] = json!(seconds);
    if let Some(f) = &from_fit {
        value["from_fit"] = f.json();
    }
    if curves.len() > 1 {
        value["curves"] =
            json!(curves.iter().zip(&oscillators).map(|(r, o)| curve_json(o.exponent, r)).collect::<Vec<_>>());
    }
    dir.write("frc.json", serde_json::to_string_pretty(&value)?.as_bytes())?;
    let mut human = from_fit.as_ref().map(|f| f.human()).unwrap_or_default();
    for (r, o) in curves.iter().zip(&oscillators) {
        human.push_str(&format!("n = {}: {} points at Ω = {omega}\n", o.exponent, r.points.len()));
        for f in &r.folds {
            human.push_str(&format!("  fold at {label} = {:.6}, amplitude {:.6}\n", f.force, f.amplitude));
        }
        for f in &r.period_doublings {
            human.push_str(&format!("  period doubling at {label} = {:.6}, amplitude {:.6}\n", f.force, f.amplitude));
        }
        for n in &r.notes {
            human.push_str(&format!("  note: {n}\n"));
        }
    }
    human.push_str(&format!("{seconds:.3} s; wrote {}, {}\n", csv.display(), svg.display()));
    a.out.emit(&value, &human);
    Ok(())
}
