//! Small-strain constitutive update at one integration point.
//!
//! Linear elasticity: σ = D ε with D from E, ν (Lamé λ = Eν/((1+ν)(1-2ν)), μ = E/(2(1+ν))).
//! Von Mises plasticity with bilinear isotropic hardening (docs/theory.md §2 static contact): yield function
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
        d[i][..3].fill(lambda);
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
///
/// The material is assumed valid ([`Material::validate`]); the update never returns NaN for a
/// valid material and finite strain.
pub fn stress_update(material: &Material, strain: &Voigt, old: &MaterialState) -> Update {
    match *material {
        Material::Elastic { young, poisson } => {
            let d = elastic_tangent(young, poisson);
            Update { stress: mat_vec(&d, strain), tangent: d, state: *old, plastic: false }
        }
        Material::Bilinear { young, poisson, yield_strength, tangent_modulus } => {
            let hardening = young * tangent_modulus / (young - tangent_modulus);
            radial_return(young, poisson, yield_strength, hardening, strain, old)
        }
    }
}

/// Deviatoric part of a stress-like Voigt vector.
fn deviator(s: &Voigt) -> Voigt {
    let p = (s[0] + s[1] + s[2]) / 3.0;
    [s[0] - p, s[1] - p, s[2] - p, s[3], s[4], s[5]]
}

/// Tensor (Frobenius) norm |s| of a stress-like Voigt vector.
fn tensor_norm(s: &Voigt) -> f64 {
    (s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])).sqrt()
}

/// Von Mises equivalent stress sqrt(3/2) |dev σ|.
pub fn von_mises(stress: &Voigt) -> f64 {
    (1.5f64).sqrt() * tensor_norm(&deviator(stress))
}

/// Simo & Hughes (1998) Box 3.2 with linear isotropic hardening H (no kinematic hardening):
/// elastic trial, then if f_trial = |s_tr| - sqrt(2/3)(Y + H ε̄_p) > 0 the return
/// Δγ = f_trial / (2μ + 2H/3), σ = σ_tr - 2μ Δγ n̂, and the consistent tangent
/// C = K 1⊗1 + 2μθ (I - 1⊗1/3) - 2μθ̄ n̂⊗n̂, θ = 1 - 2μΔγ/|s_tr|, θ̄ = 1/(1 + H/(3μ)) - (1 - θ).
fn radial_return(
    young: f64,
    poisson: f64,
    yield_strength: f64,
    hardening: f64,
    strain: &Voigt,
    old: &MaterialState,
) -> Update {
    let d = elastic_tangent(young, poisson);
    let mu = young / (2.0 * (1.0 + poisson));
    let elastic_strain: Voigt = std::array::from_fn(|i| strain[i] - old.plastic_strain[i]);
    let trial = mat_vec(&d, &elastic_strain);
    let s_trial = deviator(&trial);
    let s_norm = tensor_norm(&s_trial);
    let radius = (2.0f64 / 3.0).sqrt() * (yield_strength + hardening * old.equivalent_plastic_strain);
    let f_trial = s_norm - radius;
    if f_trial <= 0.0 {
        return Update { stress: trial, tangent: d, state: *old, plastic: false };
    }
    let dgamma = f_trial / (2.0 * mu + 2.0 * hardening / 3.0);
    let n: Voigt = std::array::from_fn(|i| s_trial[i] / s_norm);
    let stress: Voigt = std::array::from_fn(|i| trial[i] - 2.0 * mu * dgamma * n[i]);
    let mut state = *old;
    for (i, (ep, ni)) in state.plastic_strain.iter_mut().zip(&n).enumerate() {
        // Engineering shear: the plastic shear strain γ_p = 2 ε_p = 2 Δγ n_ij.
        let factor = if i < 3 { 1.0 } else { 2.0 };
        *ep += factor * dgamma * ni;
    }
    state.equivalent_plastic_strain += (2.0f64 / 3.0).sqrt() * dgamma;

    let bulk = young / (3.0 * (1.0 - 2.0 * poisson));
    let theta = 1.0 - 2.0 * mu * dgamma / s_norm;
    let theta_bar = 1.0 / (1.0 + hardening / (3.0 * mu)) - (1.0 - theta);
    let mut c = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            // Stress per engineering strain: the deviatoric projector has 1/2 on the shear diagonal.
            let volumetric = if i < 3 && j < 3 { bulk } else { 0.0 };
            let projector = match (i < 3, j < 3) {
                (true, true) => {
                    if i == j {
                        2.0 / 3.0
                    } else {
                        -1.0 / 3.0
                    }
                }
                (false, false) if i == j => 0.5,
                _ => 0.0,
            };
            c[i][j] = volumetric + 2.0 * mu * theta * projector - 2.0 * mu * theta_bar * n[i] * n[j];
        }
    }
    Update { stress, tangent: c, state, plastic: true }
}
