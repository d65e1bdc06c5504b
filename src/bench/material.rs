//! Cost and accuracy of the constitutive update (`fe::material::stress_update`) on the
//! uniaxial-strain compression path, whose response has a closed form.
//!
//! Uniaxial strain ε = (ε, 0, 0, 0, 0, 0), monotonic from the virgin state. Plastic flow is
//! isochoric, so the mean stress is p = K ε; the von Mises stress is q = |σ_xx - σ_yy|
//! = 2μ (|ε| - 3/2 ε̄_p), equal to Y + H ε̄_p once yielding, hence
//! ε̄_p = max(0, (2μ|ε| - Y) / (3μ + H)), σ_xx = p + (2/3) q sign ε, σ_yy = σ_zz = p - (1/3) q sign ε.

use super::{time_it, BenchRow};
use crate::fe::material::{stress_update, MaterialState};
use crate::fe::Material;

/// Closed-form (σ_xx, σ_yy = σ_zz, ε̄_p) under monotonic uniaxial strain `strain` (see the
/// module doc). An elastic material is the limit Y → ∞.
pub fn uniaxial_strain_exact(material: &Material, strain: f64) -> (f64, f64, f64) {
    let (e, nu) = (material.young(), material.poisson());
    let mu = e / (2.0 * (1.0 + nu));
    let bulk = e / (3.0 * (1.0 - 2.0 * nu));
    let ep = match *material {
        Material::Elastic { .. } => 0.0,
        Material::Bilinear { yield_strength, .. } => {
            let h = material.hardening_modulus().unwrap_or(0.0);
            ((2.0 * mu * strain.abs() - yield_strength) / (3.0 * mu + h)).max(0.0)
        }
    };
    let q = 2.0 * mu * (strain.abs() - 1.5 * ep) * strain.signum();
    let p = bulk * strain;
    (p + 2.0 / 3.0 * q, p - q / 3.0, ep)
}

/// The uniaxial-strain path: `steps` equal increments to 4 times the yield strain 2μ|ε| = Y
/// (compressive), each one update from the previous state. Returns the largest stress error
/// against [`uniaxial_strain_exact`] relative to `yield_strength`.
pub fn uniaxial_strain_path(material: &Material, yield_strength: f64, steps: usize) -> f64 {
    let mu = material.young() / (2.0 * (1.0 + material.poisson()));
    let eps_max = -4.0 * yield_strength / (2.0 * mu);
    let mut state = MaterialState::default();
    let mut err: f64 = 0.0;
    for i in 1..=steps {
        let eps = eps_max * i as f64 / steps as f64;
        let u = stress_update(material, &[eps, 0.0, 0.0, 0.0, 0.0, 0.0], &state);
        state = u.state;
        let (sxx, syy, _) = uniaxial_strain_exact(material, eps);
        err = err.max((u.stress[0] - sxx).abs().max((u.stress[1] - syy).abs()).max((u.stress[2] - syy).abs()));
    }
    err / yield_strength
}

/// Time per update for elastic and bilinear (E_t = 10 GPa and E_t = 0) steel of docs/theory.md §2 static contact
/// (E = 200 GPa, ν = 0.3, Y = 250 MPa). `seconds` is for all `evaluations` updates of the path.
pub fn rows(quick: bool) -> Vec<BenchRow> {
    let (young, poisson, y) = (200e9, 0.3, 250e6);
    let steps = if quick { 10_000 } else { 1_000_000 };
    let materials = [
        ("elastic", Material::Elastic { young, poisson }),
        ("radial-return E_t=10GPa", Material::Bilinear { young, poisson, yield_strength: y, tangent_modulus: 10e9 }),
        ("radial-return E_t=0", Material::Bilinear { young, poisson, yield_strength: y, tangent_modulus: 0.0 }),
    ];
    materials
        .iter()
        .map(|(method, m)| {
            let (seconds, spread, error) = time_it(if quick { 3 } else { 5 }, || uniaxial_strain_path(m, y, steps));
            BenchRow {
                case: "uniaxial strain to 4 x yield, error / Y vs closed form; time for all updates".into(),
                method: method.to_string(),
                parameter: format!("updates={steps}"),
                error,
                seconds,
                seconds_spread: spread,
                evaluations: Some(steps as u64),
                peak_memory_bytes: None,
            }
        })
        .collect()
}
