//! A measured-style surface file (tilted, with missing points, on a non-square grid of
//! non-square pixels) through `static` and `fit` end to end: the output states the resampling,
//! the filled points and the tilt removed when asked; by default the tilt is kept and noted.

use roughcontact::topography::format::{self, Format};
use roughcontact::topography::Topography;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_roughcontact"))
}

#[test]
fn measured_style_file_through_static_and_fit() {
    let dir = tempfile::tempdir().unwrap();
    // 17 x 11 points of 62.5 x 100 nm (1 µm square), a few nm of relief, a tilt of 1e-2 along x,
    // three missing points.
    let (nx, ny, dx, dy) = (17, 11, 6.25e-8, 1e-7);
    let z = (0..nx * ny)
        .map(|p| {
            let (x, y) = ((p / ny) as f64 * dx, (p % ny) as f64 * dy);
            4e-9 * (2.0 * std::f64::consts::PI * x / 5e-7).cos() * (2.0 * std::f64::consts::PI * y / 1e-6).sin()
                + 1e-9 * (2.0 * std::f64::consts::PI * (x + 2.0 * y) / 3e-7).sin()
                + 1e-2 * x
        })
        .collect();
    let mut t = Topography::new(nx, ny, dx, dy, z).unwrap();
    for p in [20, 77, 150] {
        t.z[p] = f64::NAN;
    }
    let file = dir.path().join("scan.txt");
    std::fs::write(&file, format::write(&t, Format::Matrix).unwrap()).unwrap();
    let st = dir.path().join("static");
    let o = bin()
        .args(["static", "--surface", file.to_str().unwrap(), "--grid", "9", "--delta-max", "3e-9", "--steps", "6"])
        .args(["--surface-detrend", "plane", "--json", "-o", st.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let note = v["space_note"].as_str().unwrap();
    assert!(note.contains("resampled") && note.contains("17 x 11") && note.contains("9 x 9"), "{note}");
    assert!(note.contains("3 missing points") && note.contains("tilt removed"), "{note}");
    // The plane fit finds the tilt 1e-2 along x: the relief adds 1.0e-5 to the least-squares
    // slope on this grid (computed with the full grid beside this test), the three filled
    // points less; tolerance 1e-4.
    let sx: f64 = note.split("slopes ").nth(1).unwrap().split(',').next().unwrap().trim().parse().unwrap();
    assert!((sx - 1e-2).abs() < 1e-4, "tilt {sx} in: {note}");
    // By default the surface is solved as it is; the tilt (1e-2 against an rms slope of about
    // 0.1) is more than 10 % of the rms slope, so one note names it and the flag.
    let kept = dir.path().join("kept");
    let o = bin()
        .args(["static", "--surface", file.to_str().unwrap(), "--grid", "9", "--delta-max", "3e-9", "--steps", "2"])
        .args(["--json", "-o", kept.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    let line = err.lines().find(|l| l.starts_with("note: ") && l.contains("tilt")).unwrap_or_else(|| panic!("{err}"));
    assert!(line.contains("--surface-detrend plane"), "{line}");
    let tilt: f64 = line.split("tilt (").nth(1).unwrap().split(',').next().unwrap().trim().parse().unwrap();
    assert!((tilt - 1e-2).abs() < 1e-4, "tilt {tilt} in: {line}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["space_note"].as_str().unwrap().contains("not detrended"), "{v}");
    let fit = dir.path().join("fit");
    let o = bin()
        .args(["fit", st.join("force.csv").to_str().unwrap(), "--json", "-o", fit.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let f: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let n = f["n"].as_f64().unwrap();
    // A rough contact stiffens: the exponent of P ∝ δ^n is above 1 (Hertz-like asperities, 1.5).
    assert!(n > 1.0 && n < 3.0, "n = {n}");
}
