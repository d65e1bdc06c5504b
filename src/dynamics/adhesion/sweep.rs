//! Frequency-response curves and (Ω, F̂) maps of the adhesive oscillator (`docs/theory.md` §3.1)
//! by sweeps: at each frequency of an increasing list, then back down, the steady state is
//! reached by iterating the hybrid Poincaré map from the previous frequency's state (the
//! criterion of [`crate::dynamics::sweep`]: estimated distance to the fixed point
//! |Δ_k| ρ/(1 - ρ) below `tolerance` (1 + |x|)) and then polished by shooting
//! ([`crate::dynamics::adhesion::periodic`]) to the shooting tolerance, which also gives its
//! stability and energy accounts. So only stable orbits are found (the unstable ones, folds
//! and grazings come from [`crate::dynamics::adhesion::continuation`]); the folds show as jumps
//! between the sweep up and the sweep down, and the bistable region is where the two differ.
//!
//! Where no period-1 steady state is reached within `max_periods` (a subharmonic, a chaotic
//! bouncing response), the point is kept with `periodic = false` and the last period's extremes,
//! and the sweep goes on from its state; where shooting does not converge from a steady state
//! (close to a fold), the iterated state is kept (it is steady to `tolerance`).
//!
//! The map repeats the pair of sweeps at each forcing level and reports, per level, the
//! frequency intervals that are bistable (amplitudes up and down differ by more than 1e-6
//! (1 + A)) and that lose contact (a pull-off per period on either sweep).

use crate::dynamics::adhesion::hybrid::AdhesiveOscillator;
use crate::dynamics::adhesion::law::Contact;
use crate::dynamics::adhesion::periodic::{AdhesiveOrbit, ShootingSettings};
use crate::dynamics::model::Excitation;
use crate::dynamics::sweep::{amplitude_jumps, Jump};
use crate::error::{require, Error, Result};

/// Sweep settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdhesiveSweepSettings {
    /// Steady-state tolerance of the Poincaré iteration (relative).
    pub tolerance: f64,
    /// Error, not a hang, beyond this many periods at one frequency.
    pub max_periods: usize,
    pub shooting: ShootingSettings,
}

impl Default for AdhesiveSweepSettings {
    fn default() -> Self {
        AdhesiveSweepSettings { tolerance: 1e-8, max_periods: 2000, shooting: ShootingSettings::default() }
    }
}

/// A sweep up and down.
#[derive(Debug, Clone, PartialEq)]
pub struct AdhesiveFrc {
    pub up: Vec<AdhesiveOrbit>,
    /// In increasing Ω.
    pub down: Vec<AdhesiveOrbit>,
    pub jumps: Vec<Jump>,
}

/// Iterate the hybrid Poincaré map from (x, s) to the steady state (module doc): the state,
/// the periods used and whether it is steady (false: `max_periods` reached, the last state).
pub fn adhesive_steady_state(
    ao: &AdhesiveOscillator,
    x: [f64; 2],
    s: Contact,
    st: &AdhesiveSweepSettings,
) -> Result<([f64; 2], Contact, usize, bool)> {
    let (mut x, mut s) = (x, s);
    let mut last = f64::INFINITY;
    for k in 1..=st.max_periods {
        let run = ao.period_map(x, s, st.shooting.options)?;
        let y = [run.end.y[0], run.end.y[1]];
        let step = (y[0] - x[0]).hypot(y[1] - x[1]);
        let same = run.end.contact == s;
        (x, s) = (y, run.end.contact);
        let rho = (step / last).min(0.999);
        last = step;
        if k > 2 && same && step * rho / (1.0 - rho) < st.tolerance * (1.0 + x[0].hypot(x[1])) {
            return Ok((x, s, k, true));
        }
    }
    Ok((x, s, st.max_periods, false))
}

fn one_way(
    ao: &AdhesiveOscillator,
    omegas: impl Iterator<Item = f64>,
    mut x: [f64; 2],
    mut s: Contact,
    st: &AdhesiveSweepSettings,
) -> Result<(Vec<AdhesiveOrbit>, [f64; 2], Contact)> {
    let mut out = Vec::new();
    for omega in omegas {
        let a = ao.at(omega);
        let (xs, ss, _, steady) = adhesive_steady_state(&a, x, s, st)?;
        let orbit = if steady {
            match a.periodic_orbit(xs, ss, &st.shooting) {
                Ok(o) => o,
                Err(Error::NotConverged { .. }) => {
                    AdhesiveOrbit { periodic: true, ..a.orbit_over_period(xs, ss, st.shooting.options)? }
                }
                Err(e) => return Err(e),
            }
        } else {
            a.orbit_over_period(xs, ss, st.shooting.options)?
        };
        (x, s) = (orbit.state, orbit.contact);
        out.push(orbit);
    }
    Ok((out, x, s))
}

fn check_omegas(omegas: &[f64]) -> Result<()> {
    require(omegas.len() >= 2, "omegas", omegas.len(), "a sweep needs at least 2 frequencies")?;
    require(
        omegas.iter().all(|w| w.is_finite() && *w > 0.0) && omegas.windows(2).all(|w| w[1] > w[0]),
        "omegas",
        "(list)",
        "frequencies must be finite, > 0 and increasing",
    )
}

/// Sweep up over `omegas` from the static equilibrium at rest, then down.
pub fn adhesive_frc(ao: &AdhesiveOscillator, omegas: &[f64], st: &AdhesiveSweepSettings) -> Result<AdhesiveFrc> {
    check_omegas(omegas)?;
    let s0 = ao.law.initial_state(0.0);
    let (up, x, s) = one_way(ao, omegas.iter().copied(), [0.0, 0.0], s0, st)?;
    let (mut down, _, _) = one_way(ao, omegas.iter().rev().copied(), x, s, st)?;
    let amp = |v: &[AdhesiveOrbit]| v.iter().map(|o| o.amplitude).collect::<Vec<_>>();
    let om = |v: &[AdhesiveOrbit]| v.iter().map(|o| o.omega).collect::<Vec<_>>();
    let mut jumps = amplitude_jumps(&om(&up), &amp(&up), true);
    jumps.extend(amplitude_jumps(&om(&down), &amp(&down), false));
    down.reverse();
    Ok(AdhesiveFrc { up, down, jumps })
}

/// One forcing level of the map.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MapLevel {
    /// F̂ (or Z for Model II).
    pub force: f64,
    /// [Ω_lo, Ω_hi] of the grid frequencies where the sweeps up and down differ.
    pub bistable: Option<[f64; 2]>,
    /// [Ω_lo, Ω_hi] of the grid frequencies with a pull-off on either sweep.
    pub contact_loss: Option<[f64; 2]>,
    /// Amplitudes of the sweeps up and down at the grid frequencies.
    pub up: Vec<f64>,
    pub down: Vec<f64>,
    /// Hysteresis loss per period (pull-offs × loop area), up and down.
    pub hysteresis_up: Vec<f64>,
    pub hysteresis_down: Vec<f64>,
}

fn span(omegas: &[f64], mask: impl Iterator<Item = bool>) -> Option<[f64; 2]> {
    let hit: Vec<f64> = omegas.iter().zip(mask).filter(|(_, m)| *m).map(|(w, _)| *w).collect();
    (!hit.is_empty()).then(|| [hit[0], hit[hit.len() - 1]])
}

/// The map over `forces` × `omegas` (module doc).
pub fn adhesive_map(
    ao: &AdhesiveOscillator,
    omegas: &[f64],
    forces: &[f64],
    st: &AdhesiveSweepSettings,
) -> Result<Vec<MapLevel>> {
    check_omegas(omegas)?;
    require(!forces.is_empty(), "forces", 0, "the map needs at least one forcing level")?;
    let mut levels = Vec::new();
    for &f in forces {
        require(f.is_finite() && f >= 0.0, "force", f, "forcing levels must be finite and >= 0")?;
        let excitation = match ao.oscillator.excitation {
            Excitation::Force { .. } => Excitation::Force { amplitude: f },
            Excitation::Base { .. } => Excitation::Base { amplitude: f },
            Excitation::BaseThesis { .. } => Excitation::BaseThesis { amplitude: f },
        };
        let level = AdhesiveOscillator {
            oscillator: crate::dynamics::model::Oscillator { excitation, ..ao.oscillator },
            law: ao.law.clone(),
        };
        let frc = adhesive_frc(&level, omegas, st).map_err(|e| e.within(format!("forcing level {f}")))?;
        let up: Vec<f64> = frc.up.iter().map(|o| o.amplitude).collect();
        let down: Vec<f64> = frc.down.iter().map(|o| o.amplitude).collect();
        let bistable = span(
            omegas,
            frc.up.iter().zip(&frc.down).map(|(a, b)| {
                a.periodic && b.periodic && (a.amplitude - b.amplitude).abs() > 1e-6 * (1.0 + a.amplitude.abs())
            }),
        );
        let contact_loss = span(omegas, frc.up.iter().zip(&frc.down).map(|(a, b)| a.pull_offs > 0 || b.pull_offs > 0));
        levels.push(MapLevel {
            force: f,
            bistable,
            contact_loss,
            up,
            down,
            hysteresis_up: frc.up.iter().map(|o| o.hysteresis_loss).collect(),
            hysteresis_down: frc.down.iter().map(|o| o.hysteresis_loss).collect(),
        });
    }
    Ok(levels)
}
