//! Von Mises plasticity with bilinear isotropic hardening (fe::material): closed forms of the
//! uniaxial-stress and uniaxial-strain responses, the consistent tangent against central finite
//! differences, and the yield condition after every update.

use roughcontact::bench::material::{uniaxial_strain_exact, uniaxial_strain_path};
use roughcontact::fe::material::{elastic_tangent, stress_update, von_mises, MaterialState, Tangent, Update, Voigt};
use roughcontact::fe::Material;

const E: f64 = 200e9;
const NU: f64 = 0.3;
const Y: f64 = 250e6;

fn bilinear(et: f64) -> Material {
    Material::Bilinear { young: E, poisson: NU, yield_strength: Y, tangent_modulus: et }
}

/// Uniaxial stress: drive ε_xx, solve σ_yy = σ_zz = 0 for ε_yy = ε_zz by Newton on the
/// tangent's lateral 2 × 2 block (all other strains zero; the response is symmetric in y, z).
fn uniaxial_stress(m: &Material, exx: f64, lateral_guess: f64, old: &MaterialState) -> (Update, f64) {
    let mut lat = lateral_guess;
    for _ in 0..50 {
        let u = stress_update(m, &[exx, lat, lat, 0.0, 0.0, 0.0], old);
        let r = u.stress[1];
        if r.abs() <= 1e-13 * Y {
            return (u, lat);
        }
        // d σ_yy / d lat with ε_yy = ε_zz = lat.
        lat -= r / (u.tangent[1][1] + u.tangent[1][2]);
    }
    panic!("uniaxial-stress iteration did not converge at exx = {exx}");
}

/// The bilinear σ-ε curve with unloading, closed form: elastic slope E up to Y, then E_t;
/// unloading from the largest stress reached elastically (isotropic hardening: reverse yield
/// at -σ_max).
struct Bilinear {
    et: f64,
    eps_p: f64,
    sigma_max: f64,
}

impl Bilinear {
    fn stress(&mut self, eps: f64) -> f64 {
        let trial = E * (eps - self.eps_p);
        if trial.abs() <= self.sigma_max {
            return trial;
        }
        // Plastic: |σ| = Y + E_t (ε_total-equivalent) in the form |σ| = σ_max + E_t Δε.
        let h = E * self.et / (E - self.et);
        let dp = (trial.abs() - self.sigma_max) / (E + h);
        self.eps_p += trial.signum() * dp;
        self.sigma_max += h * dp;
        trial.signum() * self.sigma_max
    }
}

#[test]
fn uniaxial_stress_reproduces_bilinear_curve_with_unloading() {
    for &et in &[10e9, 60e9, 100e9, 0.0] {
        let m = bilinear(et);
        let ey = Y / E;
        // Load to 5 ε_y, unload to -3 ε_y (reverse yielding), reload to 6 ε_y.
        let mut path = Vec::new();
        let mut push = |a: f64, b: f64, n: usize| {
            for i in 1..=n {
                path.push(ey * (a + (b - a) * i as f64 / n as f64));
            }
        };
        push(0.0, 5.0, 37);
        push(5.0, -3.0, 41);
        push(-3.0, 6.0, 29);
        let mut state = MaterialState::default();
        let mut exact = Bilinear { et, eps_p: 0.0, sigma_max: Y };
        let mut lat = 0.0;
        let mut plastic_steps = 0;
        for &eps in &path {
            let (u, l) = uniaxial_stress(&m, eps, lat, &state);
            lat = l;
            state = u.state;
            plastic_steps += u.plastic as usize;
            let s = exact.stress(eps);
            // Closed form above; tolerance 1e-10 relative to Y (round-off of the return).
            assert!((u.stress[0] - s).abs() <= 1e-10 * Y, "E_t={et}: eps={eps}: sigma={} exact={s}", u.stress[0]);
            // Uniaxial plastic strain = the equivalent plastic strain accumulated.
            assert!((state.plastic_strain[0] - exact.eps_p).abs() <= 1e-10 * ey);
        }
        assert!(plastic_steps > 30, "the path must yield in forward and reverse: {plastic_steps}");
    }
}

#[test]
fn uniaxial_strain_matches_closed_form() {
    // Closed form in bench::material (module doc there): p = K ε, q = 2μ(|ε| - 3/2 ε̄_p) = Y + H ε̄_p.
    let mu = E / (2.0 * (1.0 + NU));
    for &et in &[10e9, 0.0] {
        let m = bilinear(et);
        let mut state = MaterialState::default();
        for i in 1..=40 {
            let eps = -(Y / (2.0 * mu)) * (0.1 * i as f64 - 0.05); // up to 4 times the yield strain, compressive
            let u = stress_update(&m, &[eps, 0.0, 0.0, 0.0, 0.0, 0.0], &state);
            state = u.state;
            let (sxx, syy, ep) = uniaxial_strain_exact(&m, eps);
            let tol = 1e-10 * Y;
            assert!(
                (u.stress[0] - sxx).abs() <= tol
                    && (u.stress[1] - syy).abs() <= tol
                    && (u.stress[2] - syy).abs() <= tol,
                "eps={eps}: {:?} vs ({sxx}, {syy})",
                u.stress
            );
            assert!((state.equivalent_plastic_strain - ep).abs() <= 1e-12);
            assert_eq!(u.plastic, ep > 0.0);
        }
    }
    // The benchmark path (one update per step, large steps too) meets the same tolerance.
    for row in roughcontact::bench::material::rows(true) {
        assert!(row.error <= 1e-10, "{}: {}", row.method, row.error);
        assert_eq!(row.evaluations, Some(10_000));
    }
    assert!(uniaxial_strain_path(&bilinear(10e9), Y, 3) <= 1e-10);
}

#[test]
fn plane_strain_path_keeps_out_of_plane_shear_zero_and_plastic_flow_isochoric() {
    // Plane strain in x-z (the FE convention: coordinates [x, z, 0]) uses ε_zz = γ_yz = γ_zx = 0
    // in the Voigt slots of the third direction: an in-plane path must give zero out-of-plane
    // shear stress, zero coupling of in-plane strains to out-of-plane shear in the tangent,
    // and a traceless plastic strain.
    let m = bilinear(10e9);
    let ey = Y / E;
    let mut state = MaterialState::default();
    for i in 1..=30 {
        let t = i as f64 / 10.0;
        let strain: Voigt = [-2.0 * ey * t, 0.7 * ey * t * t.sin(), 0.0, 1.5 * ey * t, 0.0, 0.0];
        let u = stress_update(&m, &strain, &state);
        state = u.state;
        assert_eq!(u.stress[4], 0.0);
        assert_eq!(u.stress[5], 0.0);
        for a in [0, 1, 2, 3] {
            for b in [4, 5] {
                assert_eq!(u.tangent[a][b], 0.0);
                assert_eq!(u.tangent[b][a], 0.0);
            }
        }
        let trace = state.plastic_strain[0] + state.plastic_strain[1] + state.plastic_strain[2];
        assert!(trace.abs() <= 1e-14 * state.equivalent_plastic_strain.max(ey));
        assert!(state.plastic_strain[4] == 0.0 && state.plastic_strain[5] == 0.0);
    }
    assert!(state.equivalent_plastic_strain > ey, "the path must be plastic");
}

fn fd_tangent(m: &Material, strain: &Voigt, old: &MaterialState, h: f64) -> Tangent {
    let mut c = [[0.0; 6]; 6];
    for j in 0..6 {
        let mut plus = *strain;
        let mut minus = *strain;
        plus[j] += h;
        minus[j] -= h;
        let sp = stress_update(m, &plus, old).stress;
        let sm = stress_update(m, &minus, old).stress;
        for i in 0..6 {
            c[i][j] = (sp[i] - sm[i]) / (2.0 * h);
        }
    }
    c
}

fn assert_tangent_matches(m: &Material, strain: &Voigt, old: &MaterialState, expect_plastic: bool, label: &str) {
    let u = stress_update(m, strain, old);
    assert_eq!(u.plastic, expect_plastic, "{label}");
    // Central differences with h = 1e-6 ε_y: truncation O(h²) vanishes on each smooth branch
    // (the points below are away from the yield kink); round-off ~ 1e-16 σ / h ~ 1e-10 E (measured max 3.5e-10 E).
    let h = 1e-6 * Y / E;
    let fd = fd_tangent(m, strain, old, h);
    for i in 0..6 {
        for j in 0..6 {
            let err = (u.tangent[i][j] - fd[i][j]).abs();
            assert!(err <= 1e-8 * E, "{label}: C[{i}][{j}] = {} vs FD {}", u.tangent[i][j], fd[i][j]);
        }
    }
    for i in 0..6 {
        for j in 0..6 {
            assert!((u.tangent[i][j] - u.tangent[j][i]).abs() <= 1e-9 * E, "{label}: tangent must be symmetric");
        }
    }
}

#[test]
fn consistent_tangent_matches_finite_differences() {
    let ey = Y / E;
    let general: Voigt = [1.3, -0.4, 0.2, 0.9, -0.6, 0.35].map(|x| x * ey);
    let virgin = MaterialState::default();
    for &et in &[10e9, 100e9, 0.0] {
        let m = bilinear(et);
        let label = format!("E_t={et}");
        // Elastic: a small strain from the virgin state, tangent = D.
        let small = general.map(|x| 0.3 * x);
        assert_tangent_matches(&m, &small, &virgin, false, &format!("{label} elastic"));
        assert_eq!(stress_update(&m, &small, &virgin).tangent, elastic_tangent(E, NU));
        // First yield: just beyond the elastic limit from the virgin state (3 % past it).
        let scale = 1.03 * Y / von_mises(&stress_update(&m, &general, &virgin).stress);
        let first = general.map(|x| x * scale);
        assert_tangent_matches(&m, &first, &virgin, true, &format!("{label} first yield"));
        // Plastic loading from a hardened state with plastic strain, further along a different path.
        let u1 = stress_update(&m, &general.map(|x| 3.0 * x), &virgin);
        assert!(u1.plastic);
        let further: Voigt = std::array::from_fn(|i| 3.0 * general[i] + ey * [0.5, 0.8, -0.9, 0.1, 0.4, -0.2][i]);
        assert_tangent_matches(&m, &further, &u1.state, true, &format!("{label} plastic loading"));
        // Elastic unloading from the hardened state.
        let back = general.map(|x| 2.5 * x);
        assert_tangent_matches(&m, &back, &u1.state, false, &format!("{label} unloading"));
    }
}

#[test]
fn yield_surface_is_never_exceeded_on_random_paths() {
    use rand_chacha::ChaCha8Rng;
    use rand_core::{Rng, SeedableRng};
    let ey = Y / E;
    for (seed, &et) in [10e9, 60e9, 0.0].iter().enumerate() {
        let m = bilinear(et);
        let h = m.hardening_modulus().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed as u64 + 1);
        let mut strain = [0.0; 6];
        let mut state = MaterialState::default();
        let mut plastic = 0;
        for _ in 0..2000 {
            for s in strain.iter_mut() {
                let r = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
                *s += (2.0 * r - 1.0) * 0.8 * ey;
            }
            let u = stress_update(&m, &strain, &state);
            let radius = Y + h * u.state.equivalent_plastic_strain;
            let q = von_mises(&u.stress);
            // On yield the return lands on the surface up to round-off.
            assert!(q <= radius * (1.0 + 1e-12), "q = {q} > {radius}");
            if u.plastic {
                plastic += 1;
                assert!((q - radius).abs() <= 1e-11 * radius);
            }
            assert!(u.state.equivalent_plastic_strain >= state.equivalent_plastic_strain);
            assert!(u.stress.iter().all(|x| x.is_finite()));
            state = u.state;
        }
        assert!(plastic > 100, "random path must yield often: {plastic}");
    }
}
