//! The (Ω, F̂) map of the contact oscillator u'' + 2ζu' + g(u) = p(τ; F̂) (docs/theory.md,
//! forced response): where the periodic response is bistable (between fold curves), where it
//! loses contact (beyond the grazing curve), where the cubic Taylor model is adequate, and
//! where period doubling occurs, each as curves continued in both parameters rather than read
//! off many frequency-response curves.
//!
//! Given: an [`Oscillator`](crate::dynamics::model::Oscillator) (its Ω and excitation amplitude are the two parameters; for Model II
//! the "force" is the base amplitude Z) and a box [Ω_min, Ω_max] × [F̂_min, F̂_max]. Computed:
//! - fold curves ([`folds`]): seeded at the folds of one shooting-continuation FRC at F̂_max
//!   ([`crate::dynamics::frc`]), traced down into the box; cusps on them;
//! - period-doubling curves, seeded at the FRC's period doublings;
//! - the contact-loss boundary ([`grazing`]), seeded where the FRC's min u crosses −1;
//! - the Taylor-adequacy boundary ([`taylor`]), seeded on a few lines of constant Ω.
//!
//! Curves that reach neither the top of the box nor one of the seed lines (isolas entirely
//! inside the box) are not found from these seeds; the map says which seeds it used. Every
//! curve end carries a [`StopReason`].

pub mod build;
pub mod folds;
pub mod force_curve;
pub mod grazing;
pub mod orbit;
pub mod taylor;
pub mod tracer;

pub use build::{compute_map, fold_points_at_force, grazing_point_at_omega};
pub use tracer::StopReason;

use crate::dynamics::ode::Options;
use crate::dynamics::shooting;

/// Map settings; the defaults give fold frequencies to about 1e-8 (those of `frc`).
#[derive(Debug, Clone)]
pub struct MapSettings {
    pub omega_min: f64,
    pub omega_max: f64,
    pub force_min: f64,
    pub force_max: f64,
    /// Relative amplitude difference Taylor vs exact that bounds the Taylor-adequate region.
    pub tolerance: f64,
    /// Shooting integrator tolerances (as in `frc`).
    pub shooting: Options,
    /// Curve continuation settings (bounds are set from the box).
    pub trace: tracer::TraceSettings,
    /// Largest step of the seeding FRC (as `frc --max-step`).
    pub frc_max_step: f64,
    /// Lines of constant Ω that seed the Taylor boundary (0: skip it).
    pub taylor_lines: usize,
    /// Force levels on each Taylor seed line.
    pub taylor_levels: usize,
}

impl Default for MapSettings {
    fn default() -> Self {
        MapSettings {
            omega_min: 0.5,
            omega_max: 1.5,
            force_min: 0.01,
            force_max: 0.3,
            tolerance: 0.01,
            shooting: shooting::default_options(),
            trace: tracer::TraceSettings::default(),
            frc_max_step: 0.03,
            taylor_lines: 5,
            taylor_levels: 24,
        }
    }
}

/// One point of a map curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MapPoint {
    pub omega: f64,
    /// F̂ (Model I) or Z (Model II).
    pub force: f64,
    /// (max u − min u)/2 of the orbit there (the exact law's, for the Taylor boundary).
    pub amplitude: f64,
    /// Stability of the orbit (contact-loss curve only: folds sit at a multiplier +1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stable: Option<bool>,
    /// The extended system's unknowns (Poincaré point(s), Ω, F̂).
    #[serde(skip)]
    pub unknowns: Vec<f64>,
}

/// A curve of the map: a polyline with the reasons it starts and ends where it does.
#[derive(Debug, Clone, serde::Serialize)]
pub struct MapCurve {
    pub points: Vec<MapPoint>,
    pub start: StopReason,
    pub end: StopReason,
    /// Where it was seeded: "frc F̂ = …, Ω = …" or "line Ω = …".
    pub seed: String,
}

impl MapCurve {
    /// Closed (an isola's fold curve, a closed boundary).
    pub fn closed(&self) -> bool {
        self.end == StopReason::Closed
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CuspKind {
    /// Two fold branches meet with a common tangent, F̂ minimal: the onset of bistability.
    Cusp,
    /// The fold curve turns smoothly in F̂ (Ω not stationary): an isola is born or merges.
    ForceTurn,
}

/// A point where two fold branches meet.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Cusp {
    pub omega: f64,
    pub force: f64,
    pub amplitude: f64,
    pub kind: CuspKind,
    /// F̂ is a minimum along the fold curve there (else a maximum).
    pub minimum: bool,
}

/// The map.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Map {
    pub fold_curves: Vec<MapCurve>,
    pub cusps: Vec<Cusp>,
    pub contact_loss_curve: Vec<MapCurve>,
    pub taylor_boundary: Vec<MapCurve>,
    pub period_doubling_curves: Vec<MapCurve>,
    pub method: String,
    /// What was not found and why (no seed, failed seed, ...).
    pub notes: Vec<String>,
}

/// Even-odd point-in-polygon test.
pub fn inside_polygon(polygon: &[(f64, f64)], p: (f64, f64)) -> bool {
    let mut inside = false;
    let n = polygon.len();
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        if (a.1 > p.1) != (b.1 > p.1) {
            let x = a.0 + (p.1 - a.1) * (b.0 - a.0) / (b.1 - a.1);
            if p.0 < x {
                inside = !inside;
            }
        }
    }
    inside
}

impl Map {
    /// The bistable regions: each fold curve closed by the segment from its end to its start
    /// (both ends on F̂_max for a cusp pair; a closed curve for an isola).
    pub fn bistable_polygons(&self) -> Vec<Vec<(f64, f64)>> {
        self.fold_curves
            .iter()
            .filter(|c| c.points.len() >= 3)
            .map(|c| c.points.iter().map(|p| (p.omega, p.force)).collect())
            .collect()
    }

    /// (Ω, F̂) lies between fold branches (an odd number of fold-polygon boundaries around it).
    pub fn bistable(&self, omega: f64, force: f64) -> bool {
        self.bistable_polygons().iter().any(|poly| inside_polygon(poly, (omega, force)))
    }
}
