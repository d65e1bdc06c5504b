//! The BEM solver's boundaries, pressure cap, thread independence and bad input.

use roughcontact::bem::solver::surface_problem;
use roughcontact::bem::{BemOptions, BemSolver, Boundary, CgSettings, Problem};
use roughcontact::fe::{ContactCase, Material, MeshSpec, Space};
use roughcontact::surface::{HeightMap, SpectralAmplitude, SpectralParams, SurfaceKind};

const L: f64 = 1e-3;
const R: f64 = 2e-3;
const E_STAR: f64 = 2e11;

fn settings(hardness: f64) -> CgSettings {
    CgSettings { tolerance: 1e-10, max_iterations: 20_000, hardness }
}

fn paraboloid(n: usize) -> HeightMap {
    HeightMap::generate(&SurfaceKind::Paraboloid { radius: R, length: L }, n).unwrap()
}

/// Relative differences (force-free: same load) of contact area and peak pressure between the
/// periodic and free solutions of a Hertz contact of radius a = fraction × L.
fn periodic_vs_free(fraction: f64) -> (f64, f64) {
    let map = paraboloid(161);
    let a = fraction * L;
    let load = roughcontact::reference::hertz::force(E_STAR, R, a * a / R);
    let mut out = Vec::new();
    for b in [Boundary::Periodic, Boundary::Free] {
        let mut pr = surface_problem(&map, b, E_STAR).unwrap();
        let (steps, state) = pr.load_control(&[load], &settings(f64::INFINITY)).unwrap();
        out.push((steps[0].contact_points as f64, state.p.iter().cloned().fold(0.0, f64::max)));
    }
    ((out[0].0 / out[1].0 - 1.0).abs(), (out[0].1 / out[1].1 - 1.0).abs())
}

#[test]
fn periodic_and_free_agree_for_a_small_patch() {
    let (area_small, peak_small) = periodic_vs_free(1.0 / 16.0);
    let (_, peak_large) = periodic_vs_free(1.0 / 4.0);
    // The periodic images act through a nearly uniform field; what is left is of order
    // (a/L)³ (Johnson §13.2): within 1 % for a = L/16, and larger for a = L/4.
    assert!(area_small < 0.01 && peak_small < 0.01, "area {area_small:e}, peak {peak_small:e}");
    assert!(peak_large > peak_small, "large patch {peak_large:e} vs small {peak_small:e}");
}

fn rough(n: usize) -> HeightMap {
    let p = SpectralParams {
        hurst: 0.8,
        length: L,
        rolloff: L / 4.0,
        cutoff: L / 32.0,
        amplitude: SpectralAmplitude::Rq(1e-6),
        seed: 3,
    };
    HeightMap::generate(&SurfaceKind::Spectral(p), n).unwrap()
}

#[test]
fn an_infinite_cap_is_the_elastic_answer_exactly() {
    let map = rough(64);
    let delta = 1.5e-6;
    let mut pr = surface_problem(&map, Boundary::Periodic, E_STAR).unwrap();
    let (elastic, se) = pr.displacement_control(&[delta], &settings(f64::INFINITY)).unwrap();
    let peak = se.p.iter().cloned().fold(0.0, f64::max);
    let (capped, sc) = pr.displacement_control(&[delta], &settings(f64::MAX)).unwrap();
    // H → ∞ (the largest finite H): the box constraint p ≤ H is never active, so every
    // iterate is the elastic one, bit for bit.
    assert_eq!(elastic[0].force.to_bits(), capped[0].force.to_bits());
    assert!(se.p.iter().zip(&sc.p).all(|(a, b)| a.to_bits() == b.to_bits()));
    // A finite cap above the elastic peak: the same answer to the CG tolerance (1e-10 residual;
    // intermediate iterates may touch the cap, so not bit for bit).
    let (above, _) = pr.displacement_control(&[delta], &settings(2.0 * peak)).unwrap();
    assert!((above[0].force / elastic[0].force - 1.0).abs() < 1e-8);
    assert_eq!(above[0].plastic_points, 0);
    // A low cap: less force, some plastic points, no pressure above H.
    let h = 0.3 * peak;
    let (low, sl) = pr.displacement_control(&[delta], &settings(h)).unwrap();
    assert!(low[0].force < elastic[0].force && low[0].plastic_points > 0);
    assert!(sl.p.iter().all(|&p| p <= h));
}

#[test]
fn result_does_not_depend_on_the_thread_count() {
    let map = rough(128);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut pr = surface_problem(&map, Boundary::Periodic, E_STAR).unwrap();
            pr.displacement_control(&[1e-6, 2e-6], &settings(f64::INFINITY)).unwrap()
        })
    };
    let (a, sa) = run(1);
    let (b, sb) = run(3);
    assert_eq!(a, b);
    assert!(sa.p.iter().zip(&sb.p).all(|(x, y)| x.to_bits() == y.to_bits()));
}

fn case(material: Material, delta: f64) -> ContactCase {
    ContactCase {
        surface: rough(32),
        space: Space::ThreeD,
        mesh: MeshSpec::default(),
        material,
        delta_max: delta,
        steps: 2,
    }
}

#[test]
fn bad_input_gives_one_line_errors() {
    let solver = BemSolver::default();
    let msg =
        |r: roughcontact::Result<_>| -> String { r.map(|_: roughcontact::bem::BemResult| ()).unwrap_err().to_string() };
    let e = msg(solver.solve_detailed(&case(Material::Elastic { young: -1.0, poisson: 0.3 }, 1e-6), None));
    assert!(e.contains("young") && !e.contains('\n'), "{e}");
    let capped = BemSolver::new(BemOptions { hardness: Some(0.0), ..BemOptions::default() });
    let e = msg(capped.solve_detailed(&case(Material::Elastic { young: 2e11, poisson: 0.3 }, 1e-6), None));
    assert!(e.contains("hardness"), "{e}");
    // δ beyond z_max - z_mean needs more than full contact on a periodic surface.
    let e = msg(solver.solve_detailed(&case(Material::Elastic { young: 2e11, poisson: 0.3 }, 5e-4), None));
    assert!(e.contains("full contact") && e.contains("delta"), "{e}");
    // Heights that do not fill the grid, and a grid too large for memory.
    let e = Problem::new(&[0.0; 10], 3, 4, (1.0, 1.0), Boundary::Free, E_STAR, 1.0).err().unwrap().to_string();
    assert!(e.contains("grid"), "{e}");
    let e = Problem::new(&[], 1 << 16, 1 << 16, (1.0, 1.0), Boundary::Free, E_STAR, 1.0).err().unwrap().to_string();
    assert!(e.contains("GiB"), "{e}");
}
