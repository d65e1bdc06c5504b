//! Boundary-element contact of a rigid flat with a rough elastic half-space, accelerated by FFTs.
//!
//! The body is a half-space with plane-strain modulus E* = E / (1 - ν²); only its surface has
//! unknowns: the pressures p on the cells of the height map's grid. Deflection from pressure is
//! a convolution u = K * p, by the periodic spectral kernel ([`kernel`]: the surface is one
//! period of an infinite surface) or by DC-FFT with Love's influence coefficients
//! ([`influence`]: an isolated patch). The constrained conjugate gradient ([`cg`], Polonsky &
//! Keer 1999) finds p ≥ 0, gap ≥ 0, complementary, optionally with the pressure cap p ≤ H (the
//! elastic-perfectly-plastic model of BEM codes; no hardening). [`drivers`] step the approach
//! δ (displacement control, the thesis protocol) or the total force (load control);
//! [`profile`] is the plane-strain variant for a surface that varies in x only; [`solver`] is
//! the `ContactSolver`. Equations: docs/theory.md §2.1; Johnson, Contact Mechanics
//! (1985), ch. 3 and 13.

pub mod adhesion;
pub mod adhesive;
pub mod adhesive_sweep;
pub mod anderson;
pub mod cg;
pub mod drivers;
pub mod fft;
pub mod influence;
pub mod kernel;
pub mod polonsky_keer;
pub mod precondition;
pub mod profile;
pub mod secant;
pub mod solver;
pub mod stickiness;
pub mod subcell;

pub use adhesion::AdhesionLaw;
pub use adhesive_sweep::{AdhesiveSweep, Branch};
pub use cg::{CgReport, CgSettings, CgState, Control, Method};
pub use drivers::{BemStep, Problem};
pub use solver::{BemOptions, BemResult, BemSolver, Schedule, HARDNESS_FACTOR};

use serde::{Deserialize, Serialize};

/// What lies beyond the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Boundary {
    /// The grid is one period of an infinite surface (spectral kernel).
    #[default]
    Periodic,
    /// The grid is an isolated patch on an infinite half-space (DC-FFT).
    Free,
}

impl std::str::FromStr for Boundary {
    type Err = crate::error::Error;
    fn from_str(s: &str) -> crate::error::Result<Boundary> {
        match s {
            "periodic" => Ok(Boundary::Periodic),
            "free" => Ok(Boundary::Free),
            _ => Err(crate::error::Error::param("boundary", s, "must be periodic or free")),
        }
    }
}

/// A compliance operator u = K p on a grid of cells, with its diagonal K_00 and cell area
/// (cell length for a plane-strain profile: unit depth).
pub struct Influence {
    pub conv: fft::Convolver,
    pub diagonal: f64,
    pub cell_area: f64,
}

/// Memory above which a problem is refused (bytes): 16 GiB.
pub const MEMORY_LIMIT: u64 = 16 << 30;
