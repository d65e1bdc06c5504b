//! Side by side with SurfaceTopography (Pastewka et al., `pip install SurfaceTopography`): on a
//! file of each format, Rq (its `Sq`), rms slope (`rms_gradient`), rms curvature
//! (`rms_curvature_from_area`) and the isotropic PSD (`power_spectrum_from_area`, Hann window,
//! log bins) agree to 1e-9 relative. Runs when `SURFACETOPOGRAPHY_PYTHON` names a Python with
//! SurfaceTopography, or the venv .ci/run makes has it; otherwise skips, saying so (tests/common).

mod common;

use roughcontact::topography::analysis::{analyse, Options};
use roughcontact::topography::detrend::Detrend;
use roughcontact::topography::format::{self, Format, ReadOptions};
use roughcontact::topography::Topography;
use std::path::{Path, PathBuf};
use std::process::Command;

fn python() -> Option<PathBuf> {
    common::python_with("SurfaceTopography", "SURFACETOPOGRAPHY_PYTHON", "surfacetopography", "SurfaceTopography")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn agrees_with_surfacetopography_on_every_format() {
    let Some(py) = python() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    // A rough non-square test surface on non-square pixels, heights exact in float32 (GSF).
    let (nx, ny) = (48, 40);
    let z = (0..nx * ny)
        .map(|p| {
            let (i, j) = ((p / ny) as f64, (p % ny) as f64);
            let v = 3e-8 * (0.37 * i).sin() * (0.23 * j + 1.0).cos() + 1e-9 * ((p * 7919) % 101) as f64 + 2e-10 * i;
            (v * 2f64.powi(40)).round() * 2f64.powi(-40)
        })
        .collect();
    let t = Topography::new(nx, ny, 1.3e-7, 3.1e-7, z).unwrap();
    let mut files: Vec<PathBuf> = Vec::new();
    for fmt in [Format::X3p, Format::Gsf, Format::Matrix, Format::Xyz] {
        let p = dir.path().join(format!("s.{}", fmt.extension()));
        std::fs::write(&p, format::write(&t, fmt).unwrap()).unwrap();
        files.push(p);
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/support/st_compare.py");
    let o = Command::new(&py).arg(&script).args(&files).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let opts = Options { detrend: Detrend::Mean, ..Options::default() };
    for f in &files {
        let st = &v[f.to_str().unwrap()];
        let ours = analyse(&format::read(f, &ReadOptions::default()).unwrap().topography, &opts).unwrap();
        assert_eq!((st["nx"].as_u64().unwrap(), st["ny"].as_u64().unwrap()), (nx as u64, ny as u64));
        let m = &ours.moments;
        // Tolerance 1e-9 relative (the issue's); the same formulas give round-off ~1e-14.
        for (name, a, b) in [
            ("rq", m.rq, st["rq"].as_f64().unwrap()),
            ("rms_slope", m.rms_slope, st["rms_slope"].as_f64().unwrap()),
            ("rms_curvature", m.rms_curvature, st["rms_curvature"].as_f64().unwrap()),
        ] {
            assert!(rel(a, b) < 1e-9, "{}: {name} {a} vs SurfaceTopography {b}", f.display());
        }
        let (q, c) = (st["psd_q"].as_array().unwrap(), st["psd_c"].as_array().unwrap());
        assert_eq!(q.len(), ours.psd.q.len(), "{}: number of PSD bins", f.display());
        for k in 0..q.len() {
            assert!(rel(ours.psd.q[k], q[k].as_f64().unwrap()) < 1e-9, "{}: q[{k}]", f.display());
            assert!(
                rel(ours.psd.c[k], c[k].as_f64().unwrap()) < 1e-9,
                "{}: C[{k}] {} vs {}",
                f.display(),
                ours.psd.c[k],
                c[k]
            );
        }
        eprintln!(
            "{}: Rq, rms slope, rms curvature and {} PSD bins agree with SurfaceTopography",
            f.display(),
            q.len()
        );
    }
}
