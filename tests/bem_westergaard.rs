//! Periodic plane-strain BEM against Westergaard (1939) for a sinusoidal profile
//! z = h cos(2π x/λ) (Johnson, Contact Mechanics, §13.2): p* = π E* h/λ and
//! p̄ = p* sin²(π a/λ).

use roughcontact::bem::profile::profile_problem;
use roughcontact::bem::{Boundary, CgSettings};
use roughcontact::reference::westergaard;
use std::f64::consts::PI;

const LAMBDA: f64 = 1e-4;
const AMP: f64 = 1e-7;
const E_STAR: f64 = 1e11;
const CELLS: usize = 1 << 15;

fn profile() -> Vec<f64> {
    (0..=CELLS).map(|i| AMP * (2.0 * PI * i as f64 / CELLS as f64).cos()).collect()
}

fn settings() -> CgSettings {
    CgSettings { tolerance: 1e-11, max_iterations: 20_000, hardness: f64::INFINITY }
}

#[test]
fn full_contact_pressure() {
    let h = LAMBDA / CELLS as f64;
    let mut problem = profile_problem(&profile(), CELLS, h, Boundary::Periodic, E_STAR, LAMBDA).unwrap();
    let p_star = westergaard::full_contact_pressure(E_STAR, AMP, LAMBDA);
    let (steps, state) = problem.load_control(&[p_star * LAMBDA], &settings()).unwrap();
    // At p̄ = p* the pressure is p*(1 + cos(2πx/λ)) (full contact; Johnson eq. 13.8): 1e-3 of p*.
    let worst = (0..CELLS)
        .map(|i| (state.p[i] - p_star * (1.0 + (2.0 * PI * i as f64 / CELLS as f64).cos())).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-3 * p_star, "worst {:e} p*", worst / p_star);
    assert!(steps[0].contact_fraction > 0.999, "fraction {}", steps[0].contact_fraction);
    // Just below p*, contact is partial.
    let (below, _) = problem.load_control(&[0.99 * p_star * LAMBDA], &settings()).unwrap();
    assert!(below[0].contact_fraction < 1.0);
}

#[test]
fn contact_half_width_against_mean_pressure() {
    let h = LAMBDA / CELLS as f64;
    let mut problem = profile_problem(&profile(), CELLS, h, Boundary::Periodic, E_STAR, LAMBDA).unwrap();
    let p_star = westergaard::full_contact_pressure(E_STAR, AMP, LAMBDA);
    let ratios = [0.05, 0.2, 0.5, 0.8, 0.95];
    let loads: Vec<f64> = ratios.iter().map(|r| r * p_star * LAMBDA).collect();
    let (steps, _) = problem.load_control(&loads, &settings()).unwrap();
    for (r, s) in ratios.iter().zip(&steps) {
        let a = s.contact_points as f64 * h / 2.0;
        let exact = westergaard::half_width(r * p_star, p_star, LAMBDA);
        // Closed form of Westergaard (Johnson eq. 13.10): within 1e-3.
        assert!((a / exact - 1.0).abs() < 1e-3, "p̄/p* = {r}: a = {a:e}, exact {exact:e}");
        assert!((s.force / (r * p_star * LAMBDA) - 1.0).abs() < 1e-12);
    }
}
