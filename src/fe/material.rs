//! Small-strain constitutive update at one integration point.
//!
//! Linear elasticity: σ = D ε with D from E, ν (Lamé λ = Eν/((1+ν)(1-2ν)), μ = E/(2(1+ν))).
//! Von Mises plasticity with bilinear isotropic hardening (SPEC.md §2): yield function
//! f = sqrt(3/2) |s| - (Y + H ε̄_p), H = E E_t / (E - E_t), radial return with the
//! consistent (algorithmic) tangent (Simo & Hughes 1998, Box 3.2 and eq. 3.3.13).
//!
//! Voigt order: xx, yy, zz, xy, yz, zx; strains carry engineering shear γ = 2ε.
//! Plane strain uses the same update with ε_zz = γ_yz = γ_zx = 0.

use super::case::Material;

/// A symmetric tensor in Voigt notation (see the module doc for the order).
pub type Voigt = [f64; 6];
/// A 6 × 6 matrix in Voigt notation, row-major.
pub type Tangent = [[f64; 6]; 6];

/// History variables at one integration point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MaterialState {
    /// Plastic strain (engineering shear).
    pub plastic_strain: Voigt,
    /// Equivalent plastic strain ε̄_p.
    pub equivalent_plastic_strain: f64,
}

/// Result of a constitutive update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Update {
    pub stress: Voigt,
    /// dσ/dε (the consistent tangent for plasticity).
    pub tangent: Tangent,
    pub state: MaterialState,
    /// True when the point is yielding in this update.
    pub plastic: bool,
}

/// The isotropic elastic stiffness D.
pub fn elastic_tangent(young: f64, poisson: f64) -> Tangent {
    let lambda = young * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson));
    let mu = young / (2.0 * (1.0 + poisson));
    let mut d = [[0.0; 6]; 6];
    for i in 0..3 {
        for j in 0..3 {
            d[i][j] = lambda;
        }
        d[i][i] = lambda + 2.0 * mu;
        d[i + 3][i + 3] = mu;
    }
    d
}

fn mat_vec(d: &Tangent, e: &Voigt) -> Voigt {
    let mut s = [0.0; 6];
    for i in 0..6 {
        s[i] = (0..6).map(|j| d[i][j] * e[j]).sum();
    }
    s
}

/// Stress, tangent and new state for total strain `strain`, starting from `old`.
pub fn stress_update(material: &Material, strain: &Voigt, old: &MaterialState) -> Update {
    match *material {
        Material::Elastic { young, poisson } => {
            let d = elastic_tangent(young, poisson);
            Update { stress: mat_vec(&d, strain), tangent: d, state: *old, plastic: false }
        }
        Material::Bilinear { .. } => {
            unimplemented!("J2 radial return: being written (fe::material)")
        }
    }
}
