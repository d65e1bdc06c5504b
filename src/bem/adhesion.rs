//! Adhesive interaction laws between the rigid flat and the half-space, per unit area of gap
//! g ≥ 0: an energy φ(g) ≤ 0 with φ(0) = -w (w: the work of adhesion, J/m²) and φ(∞) = 0, and
//! the attractive (tensile) stress it exerts, σ(g) = dφ/dg ≥ 0. The net pressure of a cell out
//! of contact is p = -σ(g); in contact (g = 0) p = λ - σ(0) with a repulsive part λ ≥ 0.
//!
//! - Maugis-Dugdale (Maugis 1992, "Adhesion of spheres: the JKR-DMT transition using a Dugdale
//!   model", J. Colloid Interface Sci. 150, eq. 1): a constant attraction σ₀ over the range
//!   0 ≤ g ≤ h₀ = w/σ₀ and none beyond, φ(g) = -σ₀ (h₀ - g)₊.
//! - Exponential (the form of Tamaas's `ExponentialAdhesionFunctional`; Rey, Anciaux & Molinari
//!   2017, Comput. Mech. 60): φ(g) = -w e^(-g/ρ), σ(g) = (w/ρ) e^(-g/ρ), peak stress w/ρ at
//!   contact.
//!
//! Both energies are concave in g (φ'' ≤ 0): the adhesive problem is not convex, which is what
//! [`super::adhesive`] is built for. The pressure cap H of the plastic model acts on the net
//! pressure as without adhesion.
//!
//! Resolution: the cohesive zone at a contact edge is about ℓ = E* w / σ_max² long (σ_max = σ₀,
//! or w/ρ for the exponential law; Maugis 1992, Müser 2014 Beilstein J. Nanotechnol. 5); a grid
//! whose cell is longer than ℓ cannot resolve it, and such a law is refused with that reason.

use crate::error::{require, Error, Result};
use serde::{Deserialize, Serialize};

/// An adhesive interaction law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "lowercase")]
pub enum AdhesionLaw {
    /// Constant attraction `stress` σ₀ (Pa, > 0) up to the range h₀ = `work` / σ₀.
    Maugis {
        /// Work of adhesion w (J/m², ≥ 0).
        work: f64,
        /// Cohesive stress σ₀ (Pa, > 0).
        stress: f64,
    },
    /// Energy -w e^(-g/ρ).
    Exponential {
        /// Work of adhesion w (J/m², ≥ 0).
        work: f64,
        /// Decay length ρ (m, > 0).
        range: f64,
    },
}

impl AdhesionLaw {
    /// The law by its name (`maugis` or `exponential`), w and its second parameter (σ₀ for
    /// Maugis, ρ for the exponential law).
    pub fn by_name(name: &str, work: f64, parameter: f64) -> Result<AdhesionLaw> {
        match name {
            "maugis" => Ok(AdhesionLaw::Maugis { work, stress: parameter }),
            "exponential" => Ok(AdhesionLaw::Exponential { work, range: parameter }),
            _ => Err(Error::param("adhesion", name, "must be maugis or exponential")),
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            AdhesionLaw::Maugis { .. } => "maugis",
            AdhesionLaw::Exponential { .. } => "exponential",
        }
    }

    /// Work of adhesion w (J/m²).
    pub fn work(&self) -> f64 {
        match *self {
            AdhesionLaw::Maugis { work, .. } | AdhesionLaw::Exponential { work, .. } => work,
        }
    }

    /// The peak attractive stress σ_max (Pa): σ₀, or w/ρ.
    pub fn peak_stress(&self) -> f64 {
        match *self {
            AdhesionLaw::Maugis { stress, .. } => stress,
            AdhesionLaw::Exponential { work, range } => work / range,
        }
    }

    /// The range of the law (m): h₀ = w/σ₀, or ρ.
    pub fn range(&self) -> f64 {
        match *self {
            AdhesionLaw::Maugis { work, stress } => work / stress,
            AdhesionLaw::Exponential { range, .. } => range,
        }
    }

    /// The gap beyond which a cell counts as out of the law's reach (m): h₀, or ρ for the
    /// exponential law (where σ has fallen to 1/e of its peak).
    pub fn reach(&self) -> f64 {
        self.range()
    }

    /// w = 0: no adhesion at all.
    pub fn is_inert(&self) -> bool {
        self.work() == 0.0
    }

    /// The attractive stress σ(g) ≥ 0 (Pa) at gap g ≥ 0.
    pub fn tension(&self, g: f64) -> f64 {
        match *self {
            AdhesionLaw::Maugis { work, stress } => {
                if work > 0.0 && g <= work / stress {
                    stress
                } else {
                    0.0
                }
            }
            AdhesionLaw::Exponential { work, range } => work / range * (-g.max(0.0) / range).exp(),
        }
    }

    /// The interaction energy φ(g) ≤ 0 per unit area (J/m²) at gap g ≥ 0.
    pub fn energy(&self, g: f64) -> f64 {
        match *self {
            AdhesionLaw::Maugis { work, stress } => -stress * (work / stress - g).max(0.0),
            AdhesionLaw::Exponential { work, range } => -work * (-g.max(0.0) / range).exp(),
        }
    }

    /// The parameters alone: w ≥ 0 and finite, σ₀ or ρ > 0 and finite.
    pub fn validate(&self) -> Result<()> {
        let w = self.work();
        require(w.is_finite() && w >= 0.0, "work", w, "the work of adhesion must be >= 0 (J/m²)")?;
        match *self {
            AdhesionLaw::Maugis { stress, .. } => {
                require(stress.is_finite() && stress > 0.0, "stress", stress, "the cohesive stress must be > 0 (Pa)")
            }
            AdhesionLaw::Exponential { range, .. } => {
                require(range.is_finite() && range > 0.0, "range", range, "the range must be > 0 (m)")
            }
        }
    }

    /// The cohesive-zone length ℓ = E* w / σ_max² (m) on a solid of modulus E*.
    pub fn cohesive_length(&self, e_star: f64) -> f64 {
        let s = self.peak_stress();
        e_star * self.work() / (s * s)
    }

    /// [`AdhesionLaw::validate`] and the resolution test of the module doc on cells of length
    /// `cell` (m) of a solid of modulus E*: ℓ = E* w / σ_max² must be at least one cell.
    pub fn validate_on(&self, e_star: f64, cell: f64) -> Result<()> {
        self.validate()?;
        if self.is_inert() {
            return Ok(());
        }
        let l = self.cohesive_length(e_star);
        let (field, value) = match *self {
            AdhesionLaw::Maugis { stress, .. } => ("stress", stress),
            AdhesionLaw::Exponential { range, .. } => ("range", range),
        };
        if !(l >= cell) {
            return Err(Error::param(
                field,
                value,
                &format!(
                    "gives a cohesive zone E* w / σ_max² = {l:.3e} m shorter than the cell size {cell:.3e} m, which cannot resolve it: refine the grid or widen the range"
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stress_is_the_slope_of_the_energy() {
        let laws =
            [AdhesionLaw::Maugis { work: 0.1, stress: 2e6 }, AdhesionLaw::Exponential { work: 0.1, range: 3e-8 }];
        for law in laws {
            assert_eq!(law.energy(0.0), -0.1);
            assert!(law.energy(1e-3).abs() < 1e-30);
            let r = law.range();
            for g in [0.1 * r, 0.5 * r, 2.0 * r] {
                let e = 1e-6 * r;
                let fd = (law.energy(g + e) - law.energy(g - e)) / (2.0 * e);
                assert!((fd - law.tension(g)).abs() <= 1e-6 * law.peak_stress(), "{law:?} at {g}: {fd}");
            }
        }
        // The Maugis range is w/σ₀ and its work is the area under σ(g).
        let m = AdhesionLaw::Maugis { work: 0.1, stress: 2e6 };
        assert_eq!(m.range(), 0.1 / 2e6);
        assert_eq!(m.tension(m.range()), 2e6);
        assert_eq!(m.tension(m.range() * (1.0 + 1e-6)), 0.0);
    }

    #[test]
    fn bad_parameters_name_their_field() {
        let e = AdhesionLaw::Maugis { work: -1.0, stress: 1e6 }.validate().unwrap_err().to_string();
        assert!(e.contains("work") && e.contains("-1"), "{e}");
        let e = AdhesionLaw::Exponential { work: 0.1, range: 0.0 }.validate().unwrap_err().to_string();
        assert!(e.contains("range"), "{e}");
        // E* = 1e11, w = 0.1, ρ = 1e-10: σ_max = 1e9, ℓ = 1e-8 m, shorter than a 1e-7 m cell.
        let law = AdhesionLaw::Exponential { work: 0.1, range: 1e-10 };
        let e = law.validate_on(1e11, 1e-7).unwrap_err().to_string();
        assert!(e.contains("range") && e.contains("cannot resolve"), "{e}");
        assert!(law.validate_on(1e11, 1e-9).is_ok());
        assert!(AdhesionLaw::Maugis { work: 0.0, stress: 1e6 }.validate_on(1e11, 1.0).is_ok());
    }
}
