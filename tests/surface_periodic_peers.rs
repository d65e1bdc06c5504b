//! The surface given is the surface solved, checked against a peer and a closed form on files
//! as other tools write them (issue 25):
//!
//! - a measured-style 256 × 256 Gwyddion text matrix (nm, `# Width:` header, an edge that does
//!   not repeat: an open grid): the periodic `bem` and Tamaas agree on the approach within
//!   1e-4 at three mean pressures from sparse contact to a few per cent, and
//!   `contact_fraction` is a count over 256²;
//! - a generated 512² spectral surface given as a file (its grid tag: open, periodic): `bem`
//!   and Tamaas agree within 1e-4 at three loads, with the default preparation;
//! - Westergaard (1939): a sinusoid z = A cos(2π x/λ) given as a 512² height file with the
//!   default preparation (no detrending, the open grid of its samples) has the contact width
//!   2a, a = (λ/π) asin √(p̄/p*), within one cell at 0.05, 0.2, 0.5 and 0.8 p*.
//!
//! Tamaas runs skip without its Python (tests/common).

mod common;

use roughcontact::bem::{BemOptions, BemSolver};
use roughcontact::external::Tamaas;
use roughcontact::fe::{ContactCase, Material, MeshSpec, Space, WorkDir};
use roughcontact::reference::westergaard;
use roughcontact::surface::{Grid, HeightMap, SpectralAmplitude, SpectralParams, SurfaceKind};
use roughcontact::topography::prepare::{Measured, Preparation};
use std::path::Path;

const STEEL: Material = Material::Elastic { young: 200e9, poisson: 0.3 };

/// The height map of `path` as `static --surface PATH` makes it with its default flags.
fn read_default(path: &Path) -> (HeightMap, String) {
    let m = Measured::read(path, "file", &Preparation::default()).unwrap();
    m.height_map(None).unwrap()
}

fn case(surface: HeightMap, space: Space) -> ContactCase {
    let delta_max = 1e-9;
    ContactCase { surface, space, mesh: MeshSpec::default(), material: STEEL, delta_max, steps: 1 }
}

fn tamaas() -> Option<Tamaas> {
    common::tamaas_python().map(|python| Tamaas { python: Some(python), ..Tamaas::default() })
}

/// bem (periodic) and Tamaas by load control at `pressures` (Pa): the approaches agree to 1e-4.
fn bem_and_tamaas_agree(map: HeightMap, pressures: &[f64], label: &str) {
    let n = map.n;
    let area = map.length * map.length;
    let loads: Vec<f64> = pressures.iter().map(|p| p * area).collect();
    let c = case(map, Space::ThreeD);
    let bem = BemSolver::new(BemOptions::default()).solve_detailed(&c, Some(&loads)).unwrap();
    assert_eq!((bem.rows, bem.cols), (n, n), "{label}: every sample is a cell");
    for s in &bem.steps {
        assert_eq!(s.contact_fraction, s.contact_points as f64 / (n * n) as f64, "{label}: fraction over {n}²");
        assert!(s.contact_points > 0 && s.contact_fraction < 0.2, "{label}: {} points in contact", s.contact_points);
    }
    let Some(t) = tamaas() else { return };
    let work = WorkDir::temporary().unwrap();
    let peer = t.approach_at_loads(&c, &loads, &work).unwrap();
    for ((p, b), t) in pressures.iter().zip(&bem.curve.points).zip(&peer.points) {
        let rel = (b.delta / t.delta - 1.0).abs();
        assert!(rel < 1e-4, "{label}, p = {p:e} Pa: bem δ = {:e}, Tamaas δ = {:e} ({rel:e})", b.delta, t.delta);
    }
}

#[test]
fn a_measured_style_256_matrix_bem_and_tamaas_agree() {
    // A 256 × 256 window of a 384² periodic spectral surface: not periodic itself; pixels of
    // 39 nm, heights written in nm as a Gwyddion text export.
    let pixel = 39e-9;
    let p = SpectralParams {
        hurst: 0.8,
        length: 384.0 * pixel,
        rolloff: 96.0 * pixel,
        cutoff: 4.0 * pixel,
        amplitude: SpectralAmplitude::Rq(1e-7),
        seed: 11,
    };
    let big = HeightMap::generate(&SurfaceKind::Spectral(p), 384).unwrap();
    let n = 256;
    let mut text = format!(
        "# Channel: Height\n# Width: {} µm\n# Height: {} µm\n# Value units: nm\n",
        n as f64 * 0.039,
        n as f64 * 0.039
    );
    for j in 0..n {
        let row: Vec<String> = (0..n).map(|i| format!("{:.6}", big.at(i, j) * 1e9)).collect();
        text.push_str(&row.join(" "));
        text.push('\n');
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scan.txt");
    std::fs::write(&path, text).unwrap();
    let (map, note) = read_default(&path);
    assert_eq!((map.n, map.grid, map.periodic), (n, Grid::Open, false), "{note}");
    assert!((map.spacing() / pixel - 1.0).abs() < 1e-12, "{note}");
    assert!(note.contains("not detrended"), "{note}");
    bem_and_tamaas_agree(map, &[2e7, 1e8, 4e8], "256² matrix");
}

#[test]
fn a_generated_512_spectral_file_bem_and_tamaas_agree() {
    let p = SpectralParams {
        hurst: 0.7,
        length: 1e-5,
        rolloff: 2.5e-6,
        cutoff: 1e-5 / 128.0,
        amplitude: SpectralAmplitude::Rq(1e-7),
        seed: 5,
    };
    let map = HeightMap::generate(&SurfaceKind::Spectral(p), 512).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("surface.csv");
    std::fs::write(&path, map.csv_bytes()).unwrap();
    let (back, note) = read_default(&path);
    assert_eq!((back.grid, back.periodic, back.length.to_bits()), (Grid::Open, true, map.length.to_bits()), "{note}");
    assert!(back.z.iter().zip(&map.z).all(|(a, b)| a.to_bits() == b.to_bits()));
    bem_and_tamaas_agree(back, &[2e7, 1e8, 4e8], "512² spectral file");
}

#[test]
fn westergaard_sinusoid_file_has_the_closed_form_contact_width() {
    let (n, lambda, amp) = (512, 1e-4, 1e-7);
    let h = lambda / n as f64;
    // One period in x, constant in y: z(x_i) = A cos(2π i/N) on N distinct samples (the
    // matrix's rows are y lines); heights in m, no header beyond the width.
    let mut text = format!("# Width: {lambda:e} m\n# Height: {lambda:e} m\n");
    let row: Vec<String> =
        (0..n).map(|i| format!("{:e}", amp * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())).collect();
    let line = row.join(" ");
    for _ in 0..n {
        text.push_str(&line);
        text.push('\n');
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sine.txt");
    std::fs::write(&path, text).unwrap();
    let (map, note) = read_default(&path);
    assert_eq!((map.n, map.grid), (n, Grid::Open), "{note}");
    assert!(map.is_extruded_in_y(), "--space auto: plane strain");
    let e_star = STEEL.e_star();
    let p_star = westergaard::full_contact_pressure(e_star, amp, lambda);
    let ratios = [0.05, 0.2, 0.5, 0.8];
    // Total forces for the full depth L = λ, as the plane-strain solver reports them.
    let loads: Vec<f64> = ratios.iter().map(|r| r * p_star * lambda * lambda).collect();
    let c = case(map, Space::TwoD);
    let res = BemSolver::new(BemOptions::default()).solve_detailed(&c, Some(&loads)).unwrap();
    assert_eq!(res.cols, n, "every sample of the period");
    for (r, s) in ratios.iter().zip(&res.steps) {
        let width = s.contact_points as f64 * h;
        let exact = 2.0 * westergaard::half_width(r * p_star, p_star, lambda);
        assert!(
            (width - exact).abs() <= h,
            "p̄ = {r} p*: width {width:e} vs {exact:e} ({:.2} cells)",
            (width - exact) / h
        );
    }
}
