//! Property tests (issue 14): parameter validation and every reader (surface CSV, force CSV,
//! fit.json, study TOML, MSH) given random and mutated input return a clean error or a valid
//! result, never a panic. 64 small cases each (a time and memory budget by construction:
//! grids of at most 6 × 6, files of a few kilobytes).

use proptest::prelude::*;
use roughcontact::fe::Material;
use roughcontact::fit::{analyse, FitOptions};
use roughcontact::mesh::msh::parse_msh;
use roughcontact::study::StudyConfig;
use roughcontact::surface::{HeightMap, RidgeIndexing, SurfaceKind, WmParams};
use std::path::Path;

fn config() -> ProptestConfig {
    ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() }
}

/// Floats that hit every edge: extremes, signs, zero, non-finite, and ordinary magnitudes.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>(),
        Just(0.0),
        Just(f64::INFINITY),
        Just(f64::NAN),
        Just(f64::MIN_POSITIVE),
        Just(1e-320),
        Just(1e308),
        (-20.0f64..20.0).prop_map(|e| 10f64.powf(e)),
        (-1.0f64..4.0),
    ]
}

/// Mutations of a valid text: (position fraction, byte, kind) applied in order.
fn mutations() -> impl Strategy<Value = Vec<(f64, u8, u8)>> {
    prop::collection::vec((0.0f64..1.0, any::<u8>(), 0u8..3), 1..8)
}

fn mutate(text: &str, muts: &[(f64, u8, u8)]) -> Vec<u8> {
    let mut b = text.as_bytes().to_vec();
    for &(at, byte, kind) in muts {
        let i = ((at * b.len() as f64) as usize).min(b.len().saturating_sub(1));
        match kind {
            0 if !b.is_empty() => b[i] = byte,
            1 if !b.is_empty() => {
                b.remove(i);
            }
            _ => b.insert(i, byte),
        }
    }
    b
}

fn valid_surface_csv() -> String {
    let map = HeightMap::generate(&SurfaceKind::Wm(WmParams::default()), 4).unwrap();
    map.to_csv()
}

const STUDY: &str =
    "[study]\nname = \"s\"\n\n[[surface]]\nname = \"a\"\ndimension = 2.4\nroughness = 1.36e-11\ngrid = 6\n\n\
[[material]]\nname = \"m\"\nkind = \"elastic\"\nyoung = 200e9\npoisson = 0.3\n\n\
[[case]]\nname = \"c\"\nsurface = \"a\"\nmaterial = \"m\"\n\n\
[static]\nsolver = \"winkler\"\nspace = \"2d\"\nsteps = 5\ndelta_max = 1e-8\n\n\
[dynamics]\ndamping_ratio = 0.05\n\n[dynamics.model1]\nforcing = [0.1]\nomega = [0.8, 1.2]\npoints = 20\n";

const MSH: &str = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 2 1\n\
1 0 0 0 1 1 0 1 1 0\n2 0 0 0 1 0 1 1 2 0\n1 0 0 0 1 1 1 1 10 2 1 2\n$EndEntities\n\
$Nodes\n1 4 10 40\n3 1 0 4\n10\n20\n30\n40\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n\
$Elements\n3 3 1 3\n2 1 2 1\n1 10 30 20\n2 2 2 1\n2 10 20 40\n3 1 4 1\n3 10 20 30 40\n$EndElements\n";

fn power_law_curve() -> Vec<(f64, f64)> {
    (1..=20).map(|i| (1e-3 * i as f64, 2.0 * (1e-3 * i as f64).powf(1.5))).collect()
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn surface_parameters_validate_or_give_finite_heights(
        d in wild(), g in wild(), l in wild(), ls in wild(), gamma in wild(), ridges in 0usize..40, grid in 0usize..6,
    ) {
        let p = WmParams { fractal_dimension: d, roughness: g, length: l, cutoff: ls, gamma, ridges, indexing: RidgeIndexing::FromOne, seed: 1 };
        if let Ok(map) = HeightMap::generate(&SurfaceKind::Wm(p), grid) {
            prop_assert!(map.z.iter().all(|z| z.is_finite()));
        }
        if let Ok(map) = HeightMap::generate(&SurfaceKind::Paraboloid { radius: g, length: l }, grid) {
            prop_assert!(map.z.iter().all(|z| z.is_finite()));
        }
    }

    #[test]
    fn materials_validate_without_panicking(e in wild(), nu in wild(), y in wild(), et in wild()) {
        let m = Material::Bilinear { young: e, poisson: nu, yield_strength: y, tangent_modulus: et };
        if m.validate().is_ok() {
            prop_assert!(m.e_star().is_finite() && m.e_star() > 0.0);
        }
    }

    #[test]
    fn the_surface_csv_reader_never_panics(muts in mutations()) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.csv");
        std::fs::write(&path, mutate(&valid_surface_csv(), &muts)).unwrap();
        if let Ok(map) = HeightMap::read_csv(&path) {
            prop_assert!(map.n >= 2 && map.z.len() == map.n * map.n && map.length > 0.0);
        }
    }

    #[test]
    fn the_force_csv_reader_never_panics(muts in mutations()) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f.csv");
        let text: String = std::iter::once("delta,force\n".to_string())
            .chain(power_law_curve().iter().map(|(d, p)| format!("{d:e},{p:e}\n"))).collect();
        std::fs::write(&path, mutate(&text, &muts)).unwrap();
        if let Ok(rows) = roughcontact::fit::io::read_curve_csv(&path) {
            let _ = analyse(&rows, &FitOptions::default());
        }
    }

    #[test]
    fn the_fit_json_reader_never_panics(muts in mutations()) {
        let report = analyse(&power_law_curve(), &FitOptions::default()).unwrap();
        let text = serde_json::to_string_pretty(&report).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("fit.json");
        std::fs::write(&path, mutate(&text, &muts)).unwrap();
        let _ = roughcontact::fit::read_fit(&path);
    }

    #[test]
    fn the_study_reader_never_panics(muts in mutations()) {
        let bytes = mutate(STUDY, &muts);
        let text = String::from_utf8_lossy(&bytes);
        let _ = StudyConfig::parse(&text, Path::new("s.toml"));
    }

    #[test]
    fn the_msh_reader_never_panics(muts in mutations()) {
        if let Ok(m) = parse_msh(&mutate(MSH, &muts), Path::new("m.msh")) {
            prop_assert!(m.cells.iter().flatten().all(|&i| i < m.nodes.len()));
            prop_assert!(m.node_sets.values().flatten().all(|&i| i < m.nodes.len()));
        }
    }
}
