//! Measurement behind fixtures/trends.md (ignored: run with
//! `cargo test --test fe_trends_measure -- --ignored --nocapture`).
//! Elastic n vs D and G on the thesis's surfaces (M = 1, plane strain) under three δ_max
//! protocols (fixed 10 nm; 30 % and 50 % of each surface's peak-to-valley height) and two fit
//! windows (whole curve; upper half of the steps), mean ± std over seeds.

use roughcontact::fe::solver::case_mesh;
use roughcontact::fe::{solve_on_mesh, ContactCase, Material, MeshSpec, Space};
use roughcontact::surface::{HeightMap, RidgeIndexing, SurfaceKind, WmParams};

fn surface(d: f64, g: f64, seed: u64, indexing: RidgeIndexing) -> HeightMap {
    let kind = SurfaceKind::Wm(WmParams {
        fractal_dimension: d,
        roughness: g,
        length: 1e-6,
        cutoff: 1.5e-7,
        gamma: 1.5,
        ridges: 1,
        indexing,
        seed,
    });
    HeightMap::generate(&kind, 50).unwrap()
}

/// Normalised curve pressed to δ_max in `steps` equal steps.
fn curve(s: &HeightMap, delta_max: f64, steps: usize) -> Vec<(f64, f64)> {
    let case = ContactCase {
        surface: s.clone(),
        space: Space::TwoD,
        mesh: MeshSpec { layers: 10, ..MeshSpec::default() },
        material: Material::Elastic { young: 200e9, poisson: 0.3 },
        delta_max,
        steps,
    };
    solve_on_mesh(&case_mesh(&case).unwrap(), &case, &mut |_| {}).unwrap().normalized()
}

fn n_of(pts: &[(f64, f64)]) -> f64 {
    roughcontact::fit::power_law(pts).map(|f| f.n).unwrap_or(f64::NAN)
}

fn mean_std(v: &[f64]) -> (f64, f64) {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    let s = (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() as f64 - 1.0)).sqrt();
    (m, s)
}

#[test]
#[ignore]
fn measure_trends() {
    let seeds: Vec<u64> = (1..=std::env::var("SEEDS").ok().and_then(|s| s.parse().ok()).unwrap_or(6)).collect();
    let indexing = if std::env::var("RIDGE0").is_ok() { RidgeIndexing::FromZero } else { RidgeIndexing::FromOne };
    let cases: Vec<(&str, f64, f64)> = vec![
        ("D", 2.3, 1.36e-11),
        ("D", 2.4, 1.36e-11),
        ("D", 2.5, 1.36e-11),
        ("D", 2.6, 1.36e-11),
        ("G", 2.4, 1.36e-10),
        ("G", 2.4, 1.36e-12),
        ("G", 2.4, 1.36e-13),
    ];
    // protocol name, per-seed n values: [fixed whole, fixed upper, 30% whole, 30% upper, 50% whole, 50% upper]
    let names = ["10nm whole", "10nm upper", "30%PV whole", "30%PV upper", "50%PV whole", "50%PV upper"];
    println!("| sweep | D | G (m) | PV (nm) mean | {} |", names.join(" | "));
    for (sweep, d, g) in cases {
        let mut vals: Vec<Vec<f64>> = vec![Vec::new(); 6];
        let mut pvs = Vec::new();
        for &seed in &seeds {
            let s = surface(d, g, seed, indexing);
            let st = s.stats();
            let pv = st.z_max - st.z_min;
            pvs.push(pv * 1e9);
            let fixed = curve(&s, 1e-8, 10);
            vals[0].push(n_of(&fixed));
            vals[1].push(n_of(&fixed[5..]));
            let rel = curve(&s, 0.5 * pv, 20); // steps of 2.5 % PV; 30 % is the first 12
            vals[2].push(n_of(&rel[..12]));
            vals[3].push(n_of(&rel[6..12]));
            vals[4].push(n_of(&rel));
            vals[5].push(n_of(&rel[10..]));
            eprintln!(
                "{sweep} D={d} G={g:e} seed={seed} pv={:.2}nm n={:?}",
                pv * 1e9,
                vals.iter().map(|v| *v.last().unwrap()).collect::<Vec<_>>()
            );
        }
        let cells: Vec<String> = vals
            .iter()
            .map(|v| {
                let (m, s) = mean_std(v);
                format!("{m:.3} ± {s:.3}")
            })
            .collect();
        println!("| {sweep} | {d} | {g:.2e} | {:.1} | {} |", mean_std(&pvs).0, cells.join(" | "));
    }
}
