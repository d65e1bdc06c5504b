//! `--restoring auto`: the cubic Taylor model u'' + 2ζu' + u + α₂u² + α₃u³ = p where its
//! amplitude error against the exact law (1/n)[(1+u)₊ⁿ − 1] is within ε at the reached
//! amplitude, the exact law elsewhere (docs/theory.md, Taylor form; thesis "Dynamic Contact
//! Interactions of Rough Fractal Surfaces", eq. 3.5).
//!
//! Given: an oscillator, ε, and the settings of a time history or of a shooting FRC. Computed:
//! both laws' answers at the same parameters, the relative difference d = (A_t − A_e)/A_e and
//! the choice [`taylor_adequate`] (the criterion of the map's Taylor boundary). For a time
//! history both laws are integrated from the same initial state. For an FRC the exact law's
//! curve is continued and, at each of its frequencies, the Taylor orbit is found by shooting
//! (Newton from the previous Taylor orbit on the curve, else from the exact one); where that
//! fails the point stays exact. Folds and jumps are those of the exact curve.

use super::taylor::{relative_difference, taylor_adequate};
use crate::dynamics::continuation::correct_at;
use crate::dynamics::frc::{frequency_response, Frc, FrcSettings, Method};
use crate::dynamics::model::{Oscillator, Restoring};
use crate::dynamics::response::{time_history, ResponseOptions, TimeHistory};
use crate::dynamics::shooting::{OrbitSummary, Shooting};
use crate::error::{require, Result};
use nalgebra::DVector;

/// Which law answered, and the Taylor model's measured error there.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AutoChoice {
    /// "taylor" or "exact".
    pub restoring: &'static str,
    /// d = (A_t − A_e)/A_e, when the Taylor orbit was found.
    pub taylor_error: Option<f64>,
}

impl AutoChoice {
    fn from_error(d: Option<f64>, tolerance: f64) -> AutoChoice {
        let taylor = d.is_some_and(|d| taylor_adequate(d, tolerance));
        AutoChoice { restoring: if taylor { "taylor" } else { "exact" }, taylor_error: d }
    }

    pub fn taylor(&self) -> bool {
        self.restoring == "taylor"
    }
}

fn with_law(osc: &Oscillator, restoring: Restoring) -> Oscillator {
    Oscillator { restoring, ..*osc }
}

fn check_tolerance(tolerance: f64) -> Result<()> {
    require(tolerance.is_finite() && tolerance > 0.0, "tolerance", tolerance, "must be finite and > 0")
}

/// The time history of the law chosen by the amplitudes over the last forcing period.
pub fn auto_response(
    osc: &Oscillator,
    u0: f64,
    v0: f64,
    opts: &ResponseOptions,
    tolerance: f64,
) -> Result<(TimeHistory, AutoChoice)> {
    check_tolerance(tolerance)?;
    let exact = time_history(&with_law(osc, Restoring::Exact), u0, v0, opts)?;
    let taylor = time_history(&with_law(osc, Restoring::Taylor), u0, v0, opts)?;
    let choice = AutoChoice::from_error(Some(relative_difference(exact.amplitude, taylor.amplitude)), tolerance);
    Ok((if choice.taylor() { taylor } else { exact }, choice))
}

/// An FRC with one law per point.
#[derive(Debug, Clone)]
pub struct AutoFrc {
    pub frc: Frc,
    pub choices: Vec<AutoChoice>,
}

impl AutoFrc {
    /// The Ω ranges (first, last point) of consecutive Taylor points, in curve order.
    pub fn taylor_ranges(&self) -> Vec<(f64, f64)> {
        let mut out: Vec<(f64, f64)> = vec![];
        let mut open = false;
        for (p, c) in self.frc.points.iter().zip(&self.choices) {
            match (c.taylor(), open) {
                (true, true) => out.last_mut().expect("open range").1 = p.omega,
                (true, false) => out.push((p.omega, p.omega)),
                _ => {}
            }
            open = c.taylor();
        }
        out
    }
}

/// The Taylor orbit at Ω by Newton from `guess`: summary, stability, Poincaré point.
fn taylor_orbit(
    taylor: &Oscillator,
    omega: f64,
    guess: Vec<f64>,
    s: &FrcSettings,
) -> Result<(OrbitSummary, bool, Vec<f64>)> {
    let sh = Shooting { oscillator: Oscillator { omega, ..*taylor }, options: s.shooting };
    let p = correct_at(&sh, &DVector::from_vec(guess), omega, &s.continuation)?;
    Ok((sh.summary(p.x.as_slice(), omega)?, p.stable, p.x.as_slice().to_vec()))
}

/// The exact law's shooting FRC with each point replaced by the Taylor orbit where adequate.
pub fn auto_frc(osc: &Oscillator, s: &FrcSettings, tolerance: f64) -> Result<AutoFrc> {
    check_tolerance(tolerance)?;
    require(
        s.method == Method::Continuation,
        "restoring",
        "auto",
        "needs method continuation (shooting orbits of both laws)",
    )?;
    let mut frc = frequency_response(&with_law(osc, Restoring::Exact), s)?;
    let taylor = with_law(osc, Restoring::Taylor);
    let mut choices = Vec::with_capacity(frc.points.len());
    let mut previous: Option<Vec<f64>> = None;
    for p in frc.points.iter_mut() {
        let guesses = previous.iter().cloned().chain(std::iter::once(p.unknowns.clone()));
        let found = guesses.into_iter().find_map(|g| taylor_orbit(&taylor, p.omega, g, s).ok());
        let d = found.as_ref().map(|(q, _, _)| relative_difference(p.amplitude, q.amplitude));
        let choice = AutoChoice::from_error(d, tolerance);
        previous = found.as_ref().map(|f| f.2.clone());
        if let (true, Some((q, stable, x))) = (choice.taylor(), found) {
            p.amplitude = q.amplitude;
            p.max = q.max;
            p.min = q.min;
            p.first_harmonic = q.first_harmonic;
            p.contact_loss = false;
            p.stable = stable;
            p.unknowns = x;
        }
        choices.push(choice);
    }
    frc.notes.push(format!(
        "restoring auto: Taylor where |A_taylor − A_exact|/A_exact ≤ {tolerance} at the point, exact elsewhere; folds and jumps located on the exact curve"
    ));
    Ok(AutoFrc { frc, choices })
}
