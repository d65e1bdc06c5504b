//! The thesis's elastic-plastic trends (docs/theory.md, the static contact problem) on its WM surfaces, averaged over random
//! seeds (one surface is one sample), in plane strain (M = 1: the surface varies in x only, so
//! 2D is exact and cheap). δ_max = 10 nm on L = 1 µm, 10 steps, fit from the second step.
//!
//! Measured with 4 seeds, grid 50, refine 2 (not asserted, reported): elastic n = 1.108,
//! 1.289, 1.506, 1.297 for D = 2.3, 2.4, 2.5, 2.6 and n = 1.424, 1.289, 1.174 for
//! G = 0.5, 1.36, 4 × 1e-11 m: at a fixed δ_max these run against the thesis's D and G trends.
//! E_t = 10, 60, 100 GPa: n = 0.955, 1.079, 1.155 (rises with E_t, as in the thesis);
//! Y = 250, 911.5, 1619 MPa, ∞: n = 0.955, 1.068, 1.139, 1.289 (rises towards the elastic
//! limit, against the thesis's claim that n falls as Y rises).

use roughcontact::fe::solver::case_mesh;
use roughcontact::fe::{solve_on_mesh, ContactCase, Material, MeshSpec, Space};
use roughcontact::surface::{HeightMap, RidgeIndexing, SurfaceKind, WmParams};

const SEEDS: [u64; 2] = [1, 2];

fn mean_n(material: Material) -> f64 {
    let mut sum = 0.0;
    for seed in SEEDS {
        let kind = SurfaceKind::Wm(WmParams {
            fractal_dimension: 2.4,
            roughness: 1.36e-11,
            length: 1e-6,
            cutoff: 1.5e-7,
            gamma: 1.5,
            ridges: 1,
            indexing: RidgeIndexing::FromOne,
            seed,
        });
        let surface = HeightMap::generate(&kind, 50).unwrap();
        let case = ContactCase {
            surface,
            space: Space::TwoD,
            mesh: MeshSpec { layers: 10, ..MeshSpec::default() },
            material,
            delta_max: 1e-8,
            steps: 10,
        };
        let curve = solve_on_mesh(&case_mesh(&case).unwrap(), &case, &mut |_| {}).unwrap();
        let pts: Vec<(f64, f64)> = curve.normalized().into_iter().skip(1).collect();
        sum += roughcontact::fit::power_law(&pts).unwrap().n;
    }
    sum / SEEDS.len() as f64
}

fn bilinear(y: f64, et: f64) -> Material {
    Material::Bilinear { young: 200e9, poisson: 0.3, yield_strength: y, tangent_modulus: et }
}

/// n rises with E_t (thesis Table 2.1 trend): 10 GPa below 100 GPa by a clear margin (> 0.05;
/// measured 0.20 with 4 seeds at refine 2).
#[test]
fn n_rises_with_tangent_modulus() {
    let (soft, stiff) = (mean_n(bilinear(250e6, 10e9)), mean_n(bilinear(250e6, 100e9)));
    assert!(stiff > soft + 0.05, "n(E_t = 10 GPa) = {soft}, n(E_t = 100 GPa) = {stiff}");
}

/// As Y grows n moves up towards its elastic value (the limit Y → ∞ must be the elastic curve),
/// so the thesis's "n falls as Y rises" is not reproduced: n(250 MPa) < n(1619 MPa) < n(elastic).
#[test]
fn n_tends_to_elastic_value_as_yield_grows() {
    let low = mean_n(bilinear(250e6, 10e9));
    let high = mean_n(bilinear(1619e6, 10e9));
    let elastic = mean_n(Material::Elastic { young: 200e9, poisson: 0.3 });
    assert!(low < high && high < elastic, "n = {low} (Y = 250 MPa), {high} (1619 MPa), {elastic} (elastic)");
}

/// Elastic n of the D = 2.4 surface with roughness `g` and `seed`, pressed to δ_max (10 steps,
/// whole-curve fit); `relative` makes δ_max that fraction of the surface's peak-to-valley height.
fn elastic_n(g: f64, seed: u64, delta_max: f64, relative: bool) -> f64 {
    let kind = SurfaceKind::Wm(WmParams {
        fractal_dimension: 2.4,
        roughness: g,
        length: 1e-6,
        cutoff: 1.5e-7,
        gamma: 1.5,
        ridges: 1,
        indexing: RidgeIndexing::FromOne,
        seed,
    });
    let surface = HeightMap::generate(&kind, 50).unwrap();
    let st = surface.stats();
    let delta_max = if relative { delta_max * (st.z_max - st.z_min) } else { delta_max };
    let case = ContactCase {
        surface,
        space: Space::TwoD,
        mesh: MeshSpec { layers: 10, ..MeshSpec::default() },
        material: Material::Elastic { young: 200e9, poisson: 0.3 },
        delta_max,
        steps: 10,
    };
    let curve = solve_on_mesh(&case_mesh(&case).unwrap(), &case, &mut |_| {}).unwrap();
    roughcontact::fit::power_law(&curve.normalized()).unwrap().n
}

/// At D fixed, G only scales the heights (z ∝ G^(D-2)), so pressed to the same fraction of its
/// peak-to-valley height (30 %) the linear elastic problem is similar and n cannot depend on G
/// (fixtures/trends.md: 1.166 vs 1.167 over 8 seeds for G = 1.36e-10 and 1.36e-13 m). The
/// thesis's "n rises with G" is therefore a δ_max-protocol effect, not a surface property.
#[test]
fn n_is_independent_of_roughness_at_a_fixed_fraction_of_peak_to_valley() {
    for seed in [1, 2] {
        let (rough, smooth) = (elastic_n(1.36e-10, seed, 0.3, true), elastic_n(1.36e-13, seed, 0.3, true));
        assert!((rough - smooth).abs() < 0.01, "seed {seed}: n = {rough} (G = 1.36e-10), {smooth} (1.36e-13)");
    }
}

/// At a fixed δ_max = 10 nm the roughest surface (peak-to-valley ≈ 67 nm) is barely pressed
/// (few contacts, n near 1 in plane strain) while G = 1.36e-12 m (≈ 11 nm) is pressed to about
/// its full height: n FALLS as G rises, against the thesis. Measured (fixtures/trends.md, 8 seeds,
/// whole curve): 1.070 ± 0.040 vs 1.421 ± 0.142, difference 0.35 ≈ 7 standard errors.
#[test]
fn n_falls_with_roughness_at_fixed_delta_max() {
    let seeds = [1, 2, 3, 4];
    let mean = |g: f64| seeds.iter().map(|&s| elastic_n(g, s, 1e-8, false)).sum::<f64>() / seeds.len() as f64;
    let (rough, smooth) = (mean(1.36e-10), mean(1.36e-12));
    assert!(smooth > rough + 0.15, "n = {rough} (G = 1.36e-10), {smooth} (1.36e-12)");
}
