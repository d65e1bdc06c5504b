//! The two-branch adhesive restoring law of the normalised contact oscillator
//! u'' + 2ζu' + g_s(u) = p(τ) (`docs/theory.md` §3.1): a hysteretic law with a discrete state
//! s ∈ {attached, detached} switched by two events,
//!
//! - jump-in: detached → attached when u rises through u_in,
//! - pull-off: attached → detached when u falls through u_off < u_in,
//!
//! so a cycle that passes both dissipates the loop's area E_h = ∫_{u_off}^{u_in} (g_det - g_att) du
//! (the jumps of the potential at the two switches, `docs/theory.md` §3.1).
//!
//! Two sources of the branches:
//!
//! - **Closed form** (one asperity of radius R, work of adhesion w, on the rough surface's spring
//!   P = W (δ/δ_s)^n): attached, g_att(u) = (1/n)[(1+u)_+^n - 1] - γ for u ≥ u_off = -1 - η;
//!   detached, g_det(u) = (1/n)[(1+u)_+^n - 1] (= -1/n out of contact), jump-in at u_in = -1 (touch).
//!   γ = P̂ π w R / (n W) is the pull-off force in units of nW with P̂ = 2 (DMT) or the
//!   Maugis-Dugdale value P̂(λ) (fit of Piétrement & Troyon 2000, J. Colloid Interface Sci.
//!   226:166, eq. 16: P̂ = 7/4 - (1/4)(4.04λ^{1/4} - 1)/(4.04λ^{1/4} + 1), from 2 at λ = 0 to 3/2
//!   as λ → ∞), λ = 2σ₀ (R/(π w K²))^{1/3}, K = 4E*/3 (Maugis 1992); η = δ_c/δ_s with δ_c =
//!   (3/4)(π² w² R / E*²)^{1/3} the stretch of the adhesive neck at pull-off under displacement
//!   control (Johnson, Kendall & Roberts 1971; Maugis 2000, *Contact, Adhesion and Rupture of
//!   Elastic Solids*, §5). Loop area E_h = γη exactly.
//! - **Table** ([`crate::dynamics::adhesion::table`]): the approach and retract curves P(δ) that
//!   `static --adhesion ... --retract` wrote, interpolated by monotone PCHIP.
//!
//! At w = 0 there is no adhesive law: callers keep the plain [`crate::dynamics::model`] path.

use crate::dynamics::adhesion::table::TableLaw;
use crate::dynamics::restoring::exact_force;
use crate::error::{require, Result};
use std::f64::consts::PI;

/// The discrete state of the hysteretic law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Contact {
    /// On the attached (in contact, adhesive) branch.
    Attached,
    /// On the detached (approach) branch.
    Detached,
}

/// The single-asperity closed form by its two normalised parameters.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ClosedForm {
    /// γ: the pull-off force in units of nW, > 0.
    pub gamma: f64,
    /// η: the pull-off stretch in units of δ_s, > 0.
    pub eta: f64,
}

/// The two branches.
#[derive(Debug, Clone, PartialEq)]
pub enum Branches {
    Closed(ClosedForm),
    Table(Box<TableLaw>),
}

/// A two-branch adhesive law with its exponent n (the normalisation of g).
#[derive(Debug, Clone, PartialEq)]
pub struct AdhesiveLaw {
    pub exponent: f64,
    pub branches: Branches,
}

/// Which single-asperity pull-off force.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AsperityModel {
    /// P̂ = 2 (Derjaguin-Muller-Toporov), λ ≪ 1.
    Dmt,
    /// Maugis-Dugdale P̂(λ) from σ₀.
    Maugis,
}

/// The dimensional data of the closed form (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Asperity {
    pub model: AsperityModel,
    /// Work of adhesion w (J/m²), ≥ 0.
    pub work: f64,
    /// Cohesive (Dugdale) stress σ₀ (Pa), > 0; used by `Maugis` only.
    pub stress: Option<f64>,
    /// Asperity radius R (m), > 0.
    pub radius: f64,
    /// Effective modulus E* (Pa), > 0.
    pub modulus: f64,
    /// Static load W (N), > 0.
    pub load: f64,
    /// Static approach δ_s (m), > 0.
    pub static_approach: f64,
}

/// The derived parameters, reported with the results.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AsperityParameters {
    pub gamma: f64,
    pub eta: f64,
    /// P̂: pull-off force / (π w R).
    pub pull_off_coefficient: f64,
    /// The Maugis parameter λ (None for DMT).
    pub maugis_parameter: Option<f64>,
    /// δ_c (m).
    pub pull_off_stretch: f64,
    /// P̂ π w R (N).
    pub pull_off_force: f64,
}

/// P̂(λ) of Piétrement & Troyon (2000, eq. 16): 2 at λ = 0, → 3/2 as λ → ∞.
pub fn maugis_pull_off_coefficient(lambda: f64) -> f64 {
    let s = 4.04 * lambda.powf(0.25);
    1.75 - 0.25 * (s - 1.0) / (s + 1.0)
}

fn positive(name: &str, v: f64, what: &str) -> Result<()> {
    require(v.is_finite() && v > 0.0, name, crate::error::number(v), what)
}

impl Asperity {
    /// Check every field (errors name the flag-like field and the value).
    pub fn validate(&self) -> Result<()> {
        let w = self.work;
        require(
            w.is_finite() && w >= 0.0,
            "work",
            crate::error::number(w),
            "the work of adhesion w must be finite and >= 0 (J/m²)",
        )?;
        positive("radius", self.radius, "the asperity radius R must be finite and > 0 (m)")?;
        positive("modulus", self.modulus, "the effective modulus E* must be finite and > 0 (Pa)")?;
        positive("load", self.load, "the static load W must be finite and > 0 (N)")?;
        positive("static_approach", self.static_approach, "the static approach δ_s must be finite and > 0 (m)")?;
        match (self.model, self.stress) {
            (AsperityModel::Maugis, None) => Err(crate::error::Error::MissingValue {
                name: "stress".into(),
                reason: "the Maugis-Dugdale law takes the cohesive stress σ₀ (Pa)".into(),
            }),
            (AsperityModel::Maugis, Some(s)) => {
                positive("stress", s, "the cohesive stress σ₀ must be finite and > 0 (Pa)")
            }
            (AsperityModel::Dmt, _) => Ok(()),
        }
    }

    /// γ, η and what they come from (module doc).
    pub fn parameters(&self, exponent: f64) -> Result<AsperityParameters> {
        self.validate()?;
        positive("exponent", exponent, "the exponent n must be finite and > 0")?;
        let (w, r, e) = (self.work, self.radius, self.modulus);
        let lambda = match self.model {
            AsperityModel::Dmt => None,
            AsperityModel::Maugis => {
                let k = 4.0 * e / 3.0;
                Some(2.0 * self.stress.unwrap_or(0.0) * (r / (PI * w * k * k)).cbrt())
            }
        };
        let coefficient = lambda.map_or(2.0, maugis_pull_off_coefficient);
        let force = coefficient * PI * w * r;
        let stretch = 0.75 * (PI * PI * w * w * r / (e * e)).cbrt();
        let p = AsperityParameters {
            gamma: force / (exponent * self.load),
            eta: stretch / self.static_approach,
            pull_off_coefficient: coefficient,
            maugis_parameter: lambda,
            pull_off_stretch: stretch,
            pull_off_force: force,
        };
        require(p.gamma.is_finite(), "work", crate::error::number(w), "the normalised pull-off force γ overflows")?;
        require(p.eta.is_finite(), "work", crate::error::number(w), "the normalised pull-off stretch η overflows")?;
        Ok(p)
    }
}

impl ClosedForm {
    pub fn validate(&self) -> Result<()> {
        positive("gamma", self.gamma, "the normalised pull-off force γ must be finite and > 0")?;
        positive("eta", self.eta, "the normalised pull-off stretch η must be finite and > 0")
    }
}

impl AdhesiveLaw {
    /// The closed form for exponent n.
    pub fn closed(exponent: f64, form: ClosedForm) -> Result<AdhesiveLaw> {
        positive("exponent", exponent, "the exponent n must be finite and > 0")?;
        form.validate()?;
        Ok(AdhesiveLaw { exponent, branches: Branches::Closed(form) })
    }

    /// g_s(u).
    pub fn force(&self, s: Contact, u: f64) -> f64 {
        match &self.branches {
            Branches::Closed(c) => {
                let g = exact_force(self.exponent, u);
                if s == Contact::Attached {
                    g - c.gamma
                } else {
                    g
                }
            }
            Branches::Table(t) => t.force(s, u),
        }
    }

    /// g_s'(u) (the shift γ of the closed form does not change it).
    pub fn stiffness(&self, s: Contact, u: f64) -> f64 {
        match &self.branches {
            Branches::Closed(_) => crate::dynamics::restoring::Restoring::Exact.stiffness(self.exponent, u),
            Branches::Table(t) => t.stiffness(s, u),
        }
    }

    /// u_in: detached → attached when u rises through it.
    pub fn jump_in(&self) -> f64 {
        match &self.branches {
            Branches::Closed(_) => -1.0,
            Branches::Table(t) => t.jump_in(),
        }
    }

    /// u_off < u_in: attached → detached when u falls through it.
    pub fn pull_off(&self) -> f64 {
        match &self.branches {
            Branches::Closed(c) => -1.0 - c.eta,
            Branches::Table(t) => t.pull_off(),
        }
    }

    /// The state a start at u takes: attached unless below the pull-off (the usual start near
    /// the static equilibrium is in contact).
    pub fn initial_state(&self, u: f64) -> Contact {
        if u >= self.pull_off() {
            Contact::Attached
        } else {
            Contact::Detached
        }
    }

    /// The loop's area E_h = ∫_{u_off}^{u_in} (g_det - g_att) du (energy per cycle, units nW δ_s).
    pub fn loop_energy(&self) -> f64 {
        match &self.branches {
            Branches::Closed(c) => c.gamma * c.eta,
            Branches::Table(t) => t.loop_energy(),
        }
    }

    /// Kinks of a branch where the integrator restarts (the contact edge u = -1 of the closed form).
    pub fn kinks(&self, s: Contact) -> Option<f64> {
        match (&self.branches, s) {
            (Branches::Closed(_), Contact::Attached) => Some(-1.0),
            _ => None,
        }
    }

    /// The u range where a branch is defined ((-∞, ∞) for the closed form).
    pub fn domain(&self) -> (f64, f64) {
        match &self.branches {
            Branches::Closed(_) => (f64::NEG_INFINITY, f64::INFINITY),
            Branches::Table(t) => (f64::NEG_INFINITY, t.u_max()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pull_off_coefficient_limits_and_parameters() {
        assert!((maugis_pull_off_coefficient(0.0) - 2.0).abs() < 1e-15);
        assert!((maugis_pull_off_coefficient(1e16) - 1.5).abs() < 1e-4);
        let a = Asperity {
            model: AsperityModel::Dmt,
            work: 0.1,
            stress: None,
            radius: 1e-6,
            modulus: 2.2e11,
            load: 1e-5,
            static_approach: 1e-8,
        };
        let p = a.parameters(1.5).unwrap();
        assert!((p.pull_off_force - 2.0 * PI * 0.1 * 1e-6).abs() < 1e-20);
        assert!((p.gamma - p.pull_off_force / 1.5e-5).abs() < 1e-15);
        let dc = 0.75 * (PI * PI * 0.01 * 1e-6 / (2.2e11f64).powi(2)).cbrt();
        assert!((p.eta - dc / 1e-8).abs() < 1e-12);
        let e = Asperity { work: -0.1, ..a }.parameters(1.5).unwrap_err().to_string();
        assert!(e.contains("work = -0.1"), "{e}");
        let e = Asperity { model: AsperityModel::Maugis, ..a }.parameters(1.5).unwrap_err().to_string();
        assert!(e.contains("stress"), "{e}");
    }

    #[test]
    fn closed_form_branches_and_loop() {
        let law = AdhesiveLaw::closed(1.5, ClosedForm { gamma: 0.2, eta: 0.3 }).unwrap();
        assert_eq!(law.jump_in(), -1.0);
        assert_eq!(law.pull_off(), -1.3);
        assert_eq!(law.force(Contact::Attached, -1.2), -1.0 / 1.5 - 0.2);
        assert_eq!(law.force(Contact::Detached, 0.4), exact_force(1.5, 0.4));
        assert!((law.loop_energy() - 0.06).abs() < 1e-16);
        assert_eq!(law.initial_state(0.0), Contact::Attached);
        assert_eq!(law.initial_state(-1.31), Contact::Detached);
        assert!(AdhesiveLaw::closed(1.5, ClosedForm { gamma: 0.2, eta: 0.0 }).is_err());
    }
}
