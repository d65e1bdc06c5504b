//! The thesis's elastic-plastic trends (SPEC.md §2) on its WM surfaces, averaged over random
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
        let kind = SurfaceKind::Wm(WmParams { fractal_dimension: 2.4, roughness: 1.36e-11, length: 1e-6, cutoff: 1.5e-7, gamma: 1.5, ridges: 1, indexing: RidgeIndexing::FromOne, seed });
        let surface = HeightMap::generate(&kind, 50).unwrap();
        let case = ContactCase { surface, space: Space::TwoD, mesh: MeshSpec { layers: 10, ..MeshSpec::default() }, material, delta_max: 1e-8, steps: 10 };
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
