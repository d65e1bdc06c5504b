//! Tamaas (the periodic FFT-BEM package) run by the toolkit, verified on its own against the
//! Westergaard wavy surface. Needs a python3 that imports tamaas (`TAMAAS_PYTHON`, or on PATH;
//! the venv .ci/run makes; skips, saying so, where none has it, see tests/common).

mod common;

use roughcontact::error::Error;
use roughcontact::external::Tamaas;
use roughcontact::fe::case::{ContactCase, ContactSolver, Material, MeshSpec, Mesher, Space, WorkDir};
use roughcontact::surface::HeightMap;

const E: f64 = 200e9;
const NU: f64 = 0.3;

/// h(x, y) = A cos(2π x / L) on an n × n grid with both ends (the last row repeats the first).
fn wavy(n: usize, amplitude: f64, length: f64) -> HeightMap {
    let mut z = Vec::with_capacity(n * n);
    for i in 0..n {
        let x = i as f64 * length / (n - 1) as f64;
        z.extend(std::iter::repeat_n(amplitude * (2.0 * std::f64::consts::PI * x / length).cos(), n));
    }
    HeightMap { periodic: true, ..HeightMap::closed(length, n, z) }
}

fn case(surface: HeightMap, space: Space, delta_max: f64, steps: usize) -> ContactCase {
    ContactCase {
        surface,
        space,
        mesh: MeshSpec { mesher: Mesher::Gmsh, refinement: 1, layers: 1, grading: 8.0, order: 1 },
        material: Material::Elastic { young: E, poisson: NU },
        delta_max,
        steps,
    }
}

/// Tamaas with the interpreter the tests find (tests/common: $TAMAAS_PYTHON, the .ci/run venv,
/// or python3); None (after the skip notice) when no Python imports tamaas.
fn tamaas() -> Option<Tamaas> {
    common::tamaas_python().map(|python| Tamaas { python: Some(python), ..Tamaas::default() })
}

/// Westergaard (1939); Johnson, Greenwood & Higginson (1985), "The contact of elastic regular
/// wavy surfaces", Int. J. Mech. Sci. 27: for h = A cos(2π x/λ), p* = π E* A / λ and
/// r = p̄/p* < 1, the mean gap is A (1 - r + r ln r), so the approach from first contact is
/// δ = A r (1 - ln r); the contact fraction is (2/π) arcsin √r. Full contact (r ≥ 1): δ = A.
fn westergaard_approach(r: f64, amplitude: f64) -> f64 {
    if r >= 1.0 {
        amplitude
    } else {
        amplitude * r * (1.0 - r.ln())
    }
}

#[test]
fn tamaas_matches_westergaard_on_the_wavy_surface_in_both_spaces() {
    let (l, a, n) = (1e-6, 1e-9, 257);
    let e_star = E / (1.0 - NU * NU);
    let p_star = std::f64::consts::PI * e_star * a / l;
    let ratios = [0.05, 0.2, 0.5, 0.8, 1.5];
    let loads: Vec<f64> = ratios.iter().map(|r| r * p_star * l * l).collect();
    let Some(tamaas) = tamaas() else { return };
    for space in [Space::TwoD, Space::ThreeD] {
        let c = case(wavy(n, a, l), space, a, 4);
        let curve = tamaas.approach_at_loads(&c, &loads, &WorkDir::temporary().unwrap()).unwrap();
        assert_eq!(curve.solver, "tamaas");
        for (r, p) in ratios.iter().zip(&curve.points) {
            let exact = westergaard_approach(*r, a);
            let rel = (p.delta - exact).abs() / exact;
            eprintln!("{space:?} r = {r}: delta {:e}, Westergaard {exact:e}, rel {rel:e}", p.delta);
            // Full contact is exact (δ = max h - mean h); partial contact carries the
            // discretisation error of 256 points per wavelength, largest for the narrowest
            // contact (measured 1.1e-4 at r = 0.05; 2e-6 at 4096 points in 1D): bound 5e-4.
            let tol = if *r >= 1.0 { 1e-9 } else { 5e-4 };
            assert!(rel < tol, "{space:?} r = {r}: delta {:e} vs {exact:e} ({rel:e})", p.delta);
            let fraction = p.contact_nodes.unwrap() as f64 / curve.dofs as f64;
            let expected = if *r >= 1.0 { 1.0 } else { 2.0 / std::f64::consts::PI * r.sqrt().asin() };
            // One grid point (1/256) of resolution, per side of each contact strip.
            assert!((fraction - expected).abs() <= 2.0 / 256.0 + 1e-12, "{space:?} r = {r}: fraction {fraction}");
        }
    }
}

#[test]
fn displacement_control_inverts_load_control() {
    // The ContactSolver path (δ steps → forces, gap control) and load control (forces → δ)
    // are the same solution: each force put back by load control gives its δ to 1e-8.
    let (l, a) = (1e-6, 1e-9);
    let c = case(wavy(65, a, l), Space::ThreeD, 0.9 * a, 3);
    let Some(tamaas) = tamaas() else { return };
    let by_delta = tamaas.solve(&c, &WorkDir::temporary().unwrap()).unwrap();
    assert!(by_delta.points.windows(2).all(|w| w[1].force > w[0].force && w[0].force > 0.0));
    let loads: Vec<f64> = by_delta.points.iter().map(|p| p.force).collect();
    let by_load = tamaas.approach_at_loads(&c, &loads, &WorkDir::temporary().unwrap()).unwrap();
    for (p, q) in by_delta.points.iter().zip(&by_load.points) {
        assert!((p.delta - q.delta).abs() < 1e-8 * p.delta, "delta {:e} vs {:e}", p.delta, q.delta);
    }
}

#[test]
fn a_missing_tamaas_names_the_pip_command() {
    let t = Tamaas { python: Some("/nonexistent/python3".into()), ..Tamaas::default() };
    let c = case(wavy(9, 1e-9, 1e-6), Space::ThreeD, 1e-10, 2);
    match t.solve(&c, &WorkDir::temporary().unwrap()) {
        Err(Error::External { status, log_tail, .. }) => {
            assert_eq!(status, "not found");
            assert!(log_tail.contains("pip install tamaas") && log_tail.contains("--python"), "{log_tail}");
        }
        other => panic!("expected Error::External, got {other:?}"),
    }
}

#[test]
fn static_and_deck_with_tamaas() {
    // `static --solver tamaas --python P` on a 3D surface, and its deck run by run.sh alone.
    let Some(python) = common::tamaas_python() else { return };
    let dir = tempfile::tempdir().unwrap();
    let common =
        ["--ridges", "3", "--seed", "7", "--grid", "17", "--space", "3d", "--delta-max", "2e-9", "--steps", "3"];
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_roughcontact"))
        .args(["static", "--solver", "tamaas", "--python"])
        .arg(&python)
        .args(common)
        .args(["--json", "-o"])
        .arg(dir.path().join("static"))
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let v: serde_json::Value = serde_json::from_slice(&st.stdout).unwrap();
    assert_eq!(v["solver"], "tamaas");
    assert!(v["provenance"]["programs"]["tamaas"].as_str().is_some_and(|s| s.starts_with("2.9")), "{v}");
    let forces: Vec<f64> = v["curve"].as_array().unwrap().iter().map(|p| p["force"].as_f64().unwrap()).collect();
    assert!(forces.windows(2).all(|w| w[1] > w[0] && w[0] > 0.0), "{forces:?}");
    let deck = dir.path().join("deck");
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_roughcontact"))
        .args(["deck", "--solver", "tamaas", "--python"])
        .arg(&python)
        .args(common)
        .arg("-o")
        .arg(&deck)
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let run = std::process::Command::new("sh").arg(deck.join("run.sh")).current_dir("/").output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let text = std::fs::read_to_string(deck.join("curve_tamaas.csv")).unwrap();
    let from_deck: Vec<f64> = text.lines().skip(1).map(|l| l.split(',').nth(2).unwrap().parse().unwrap()).collect();
    assert_eq!(from_deck.len(), forces.len());
    for (a, b) in from_deck.iter().zip(&forces) {
        // Same script, same interpreter: the same numbers to the printed 17 digits.
        assert!(((a - b) / b).abs() < 1e-12, "deck {a:e} vs static {b:e}");
    }
}
