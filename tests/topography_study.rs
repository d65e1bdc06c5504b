//! Measured topographies in `study` (`file = "..."` in a `[[surface]]`) and in `compare`
//! case files: the study runs end to end on fixtures/topography/study_scan.txt (33 × 33 square
//! pixels of 31.25 nm, heights in nm, tilted, one NaN) and gives the k and n that `static` and
//! `fit` give on the same file; the notes say what was done to the file; the BEM takes a
//! non-square file on square cells of its finer pixel size; bad entries are one-line errors
//! naming the key and value, before anything is written; `compare` runs builtin and bem on a
//! case file with a measured surface.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_roughcontact"))
}

fn fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/topography/study_scan.txt")
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().unwrap()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

const MATERIAL: &str = r#"
[[material]]
name = "steel"
kind = "elastic"
young = 200e9
poisson = 0.3
"#;

/// A study of one case on `surface` (the body of a `[[surface]]` named "scan").
fn study_text(surface: &str, solver: &str) -> String {
    // Mesh keys only for a solver with a mesh: the half-space solvers refuse them.
    let mesh = if solver.starts_with("bem") { "" } else { "\n[static.mesh]\nlayers = 3\n" };
    format!(
        "[study]\nname = \"measured\"\n\n[[surface]]\nname = \"scan\"\n{surface}\n{MATERIAL}\n[[case]]\nname = \"scan-steel\"\nsurface = \"scan\"\nmaterial = \"steel\"\n\n[static]\nsolver = \"{solver}\"\nspace = \"3d\"\nsteps = 6\ndelta_max = 3e-9\n{mesh}"
    )
}

/// A study directory with the fixture at data/scan.txt and `text` as study.toml.
fn study_dir(text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("data")).unwrap();
    std::fs::copy(fixture(), dir.path().join("data/scan.txt")).unwrap();
    let p = dir.path().join("study.toml");
    std::fs::write(&p, text).unwrap();
    (dir, p)
}

#[test]
fn a_study_on_a_measured_file_gives_the_k_and_n_of_static_and_fit() {
    let (dir, toml) = study_dir(&study_text("file = \"data/scan.txt\"\ndetrend = \"plane\"", "builtin"));
    let out = dir.path().join("out");
    let v = json(&run(&["study", toml.to_str().unwrap(), "--no-dynamics", "--json", "-o", out.to_str().unwrap()]));
    let case = &v["cases"][0];
    let note = case["surface_note"].as_str().unwrap();
    // Square grid of square pixels: taken as it is (no grid tag, edges that do not repeat: open,
    // not periodic); the NaN filled, the tilt removed as asked.
    assert!(note.contains("surface data/scan.txt (matrix): native grid 33 x 33 of spacing 3.125e-8 m"), "{note}");
    assert!(note.contains("open grid, not periodic (no grid tag, edges do not repeat)"), "{note}");
    assert!(note.contains("1 missing points filled") && note.contains("tilt removed"), "{note}");
    // The plane fit finds the fixture's tilt: 5.00169e-3 along x, 1.96556e-3 along y is the
    // least-squares slope of its heights on the full grid (computed from make_fixtures.py's
    // formula beside this test); the one filled point moves it by less than 2e-5.
    let slopes: Vec<f64> = note
        .split("slopes ")
        .nth(1)
        .unwrap()
        .trim_end_matches(')')
        .split(',')
        .map(|s| s.trim().parse().unwrap())
        .collect();
    assert!((slopes[0] - 5.00169e-3).abs() < 2e-5 && (slopes[1] - 1.96556e-3).abs() < 2e-5, "{note}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains(&format!("- scan: measured, {note}")), "{report}");
    assert!(report.contains("grid 33 × 33"), "{report}");

    // The same file through static (same case: 3D, 6 steps to 3 nm, 3 layers) and fit.
    let st = dir.path().join("static");
    let fixture = fixture();
    let s = json(&run(&[
        "static",
        "--surface",
        fixture.to_str().unwrap(),
        "--space",
        "3d",
        "--delta-max",
        "3e-9",
        "--steps",
        "6",
        "--layers",
        "3",
        "--surface-detrend",
        "plane",
        "--json",
        "-o",
        st.to_str().unwrap(),
    ]));
    assert!(s["space_note"].as_str().unwrap().contains("native grid 33 x 33"), "{s}");
    let fit_dir = dir.path().join("fit");
    let f = json(&run(&["fit", st.join("force.csv").to_str().unwrap(), "--json", "-o", fit_dir.to_str().unwrap()]));
    // The same heights, case and fit options: the same numbers up to the last bits of the
    // curve's CSV round trip (shortest round-trip floats: none).
    for key in ["k", "n"] {
        let (a, b) = (case[key].as_f64().unwrap(), f[key].as_f64().unwrap());
        assert!((a - b).abs() <= 1e-12 * b.abs(), "{key}: study {a}, static + fit {b}");
    }
    let n = case["n"].as_f64().unwrap();
    assert!(n > 1.0 && n < 3.0, "n = {n}");

    // A rerun reuses both stages (the measured surface and its static solve).
    let v = json(&run(&["study", toml.to_str().unwrap(), "--no-dynamics", "--json", "-o", out.to_str().unwrap()]));
    assert_eq!((v["stages_computed"].as_u64(), v["stages_reused"].as_u64()), (Some(0), Some(2)), "{v}");
    assert_eq!(v["cases"][0]["k"], case["k"]);
    // A changed file (its missing point given a height) recomputes both.
    let scan = dir.path().join("data/scan.txt");
    let text = std::fs::read_to_string(&scan).unwrap().replacen("NaN", "1.0", 1);
    std::fs::write(&scan, text).unwrap();
    let v = json(&run(&["study", toml.to_str().unwrap(), "--no-dynamics", "--json", "-o", out.to_str().unwrap()]));
    assert_eq!((v["stages_computed"].as_u64(), v["stages_reused"].as_u64()), (Some(2), Some(0)), "{v}");
    assert!(!v["cases"][0]["surface_note"].as_str().unwrap().contains("missing"), "{v}");
}

#[test]
fn the_bem_takes_a_measured_file_on_its_own_grid() {
    // The fixture (square, 33 x 33) and a 17 x 11 scan of 62.5 x 100 nm pixels (1 µm x 1 µm).
    let text = study_text("file = \"data/scan.txt\"", "bem").replace(
        "[[case]]",
        "[[surface]]\nname = \"rect\"\nfile = \"data/rect.txt\"\ndetrend = \"mean\"\n\n[[case]]\nname = \"rect-steel\"\nsurface = \"rect\"\nmaterial = \"steel\"\n\n[[case]]",
    );
    let (dir, toml) = study_dir(&text);
    let (nx, ny) = (17, 11);
    let rows: Vec<String> = (0..ny)
        .map(|j| {
            (0..nx)
                .map(|i| {
                    let (x, y) = (i as f64 * 62.5, j as f64 * 100.0);
                    format!("{}", 8.0 * (x / 160.0).cos() * (y / 230.0).sin())
                })
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect();
    let rect = format!("# Width: 1.0625 µm\n# Height: 1.1 µm\n# Value units: nm\n{}\n", rows.join("\n"));
    std::fs::write(dir.path().join("data/rect.txt"), rect).unwrap();
    let out = dir.path().join("out");
    let v = json(&run(&[
        "study",
        toml.to_str().unwrap(),
        "--no-dynamics",
        "--seeds",
        "2",
        "--json",
        "-o",
        out.to_str().unwrap(),
    ]));
    // A measured surface is one realisation: both seeds are the same solve.
    for c in 0..2 {
        let case = &v["cases"][c];
        assert_eq!((case["k_mean"].as_f64(), case["k_std"].as_f64()), (case["k"].as_f64(), Some(0.0)), "{case}");
    }
    let notes: Vec<&str> = (0..2).map(|c| v["cases"][c]["surface_note"].as_str().unwrap()).collect();
    assert!(notes[1].contains("native grid 33 x 33"), "{}", notes[1]);
    // L = min(16 × 62.5 nm, 10 × 100 nm) = 1 µm on cells of the finer pixel, 62.5 nm: 17 points
    // per side (not the study's default grid of 50), the mean removed.
    assert!(
        notes[0].contains("resampled (bilinear) from 17 x 11 points")
            && notes[0].contains("to a square 17 x 17 grid of spacing 6.25e-8 m over 1e-6 m")
            && notes[0].ends_with("; mean removed"),
        "{}",
        notes[0]
    );
    assert_eq!(v["solver"], "bem");
    // `static --solver bem --surface` does the same.
    let st = dir.path().join("static");
    let rect = dir.path().join("data/rect.txt");
    let s = json(&run(&[
        "static",
        "--solver",
        "bem",
        "--surface",
        rect.to_str().unwrap(),
        "--surface-detrend",
        "mean",
        "--delta-max",
        "3e-9",
        "--steps",
        "6",
        "--json",
        "-o",
        st.to_str().unwrap(),
    ]));
    let note = s["space_note"].as_str().unwrap();
    assert!(note.contains("to a square 17 x 17 grid of spacing 6.25e-8 m"), "{note}");
}

/// Run `args` expecting a one-line `error: ...` containing every one of `needles`, with no
/// output directory created.
fn fails_naming(args: &[&str], out: &Path, needles: &[&str]) {
    let o = run(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{args:?} succeeded");
    assert!(err.starts_with("error: ") && err.trim_end().lines().count() == 1, "not one line: {err}");
    for n in needles {
        assert!(err.contains(n), "{n:?} not in: {err}");
    }
    assert!(!out.exists(), "{} was created", out.display());
}

#[test]
fn bad_measured_entries_are_one_line_errors_naming_key_and_value() {
    for (surface, needles) in [
        ("file = \"data/nope.txt\"", vec!["key `surface[0].file`", "\"data/nope.txt\": no such file"]),
        (
            "file = \"data/scan.txt\"\ndimension = 2.4\nroughness = 1.36e-11",
            vec!["key `surface[0].file`", "given together with `dimension`, `roughness`"],
        ),
        ("file = \"data/scan.txt\"\nkind = \"flat\"", vec!["key `surface[0].file`", "`kind`"]),
        ("dimension = 2.4\nroughness = 1.36e-11\nunit = \"nm\"", vec!["key `surface[0].unit`", "given without `file`"]),
        ("file = \"data/scan.txt\"\nformat = \"tiff\"", vec!["key `surface[0].format`", "tiff"]),
        ("file = \"data/scan.txt\"\nunit = \"furlong\"", vec!["key `surface[0].unit`", "furlong"]),
        ("file = \"data/scan.txt\"\ndetrend = \"cubic\"", vec!["key `surface[0].detrend`", "cubic"]),
        ("file = \"data/scan.txt\"\npixel_size = -1e-9", vec!["key `surface[0].pixel_size`", "-1e-9"]),
        (
            "file = \"data/scan.txt\"\nmissing = \"refuse\"",
            vec!["key `surface[0].missing`", "refuse", "1 of 1089 points are missing"],
        ),
        ("file = \"data/scan.txt\"\ngrid = 1", vec!["key `surface[0].grid`", "1: need >= 2"]),
        // An overflowing size and a grid that cannot be allocated: errors, not a NaN mesh or
        // an allocation abort.
        (
            "file = \"data/scan.txt\"\npixel_size = 1e308",
            vec!["key `surface[0].pixel_size`", "1e308, 1e308", "must lie in [1e-30, 1e30] m"],
        ),
        ("file = \"data/scan.txt\"\ngrid = 100000000", vec!["grid = 100000000", "more than the limit"]),
    ] {
        let (dir, toml) = study_dir(&study_text(surface, "builtin"));
        let out = dir.path().join("out");
        let mut needles = needles;
        needles.push("study.toml:");
        fails_naming(&["study", toml.to_str().unwrap(), "-o", out.to_str().unwrap()], &out, &needles);
    }
    // A case file: the same checks at `surface`.
    let (dir, _) = study_dir("");
    let case = dir.path().join("case.toml");
    std::fs::write(&case, case_text("file = \"data/scan.txt\"\nseed = 3")).unwrap();
    let out = dir.path().join("out");
    fails_naming(
        &["compare", case.to_str().unwrap(), "--solvers", "builtin", "-o", out.to_str().unwrap()],
        &out,
        &["case.toml:", "key `surface.file`", "given together with `seed`"],
    );
}

fn case_text(surface: &str) -> String {
    format!(
        "[surface]\n{surface}\n\n[material]\nkind = \"elastic\"\nyoung = 200e9\npoisson = 0.3\n\n[static]\nspace = \"3d\"\nsteps = 5\ndelta_max = 2e-9\n\n[static.mesh]\nlayers = 3\n"
    )
}

#[test]
fn compare_runs_builtin_and_bem_on_a_measured_case_file() {
    let (dir, _) = study_dir("");
    let case = dir.path().join("case.toml");
    std::fs::write(&case, case_text("file = \"data/scan.txt\"")).unwrap();
    let out = dir.path().join("out");
    let v = json(&run(&[
        "compare",
        case.to_str().unwrap(),
        "--solvers",
        "builtin,bem",
        // Measured: the BEM's P is up to 1.16 times above the FE's, a coarse 3-layer FE block
        // of depth L against a periodic half-space (their agreement on converged meshes is
        // tests/bem_*.rs's); here both must run on the one measured surface.
        "--tolerance",
        "2",
        "--json",
        "-o",
        out.to_str().unwrap(),
    ]));
    let note = v["surface_note"].as_str().unwrap();
    assert!(note.contains("native grid 33 x 33") && note.contains("1 missing points filled"), "{note}");
    assert_eq!(v["ran"], serde_json::json!(["builtin", "bem"]), "{v}");
    // Both on the native 33 x 33 grid: FE 33² nodes × (3 layers + 1) × 3 DOFs, the periodic
    // BEM every one of the 33 × 33 samples (an open grid: the edge does not repeat).
    let dofs: Vec<u64> = v["solvers"].as_array().unwrap().iter().map(|r| r["dofs"].as_u64().unwrap()).collect();
    assert_eq!(dofs, [33 * 33 * 4 * 3, 33 * 33], "{v}");
    let curves = v["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 2);
    for c in curves {
        let pts = c["points"].as_array().unwrap();
        assert_eq!(pts.len(), 5, "{c}");
        assert!(pts.last().unwrap()["force"].as_f64().unwrap() > 0.0, "{c}");
    }
    let stored: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("compare.json")).unwrap()).unwrap();
    assert_eq!(stored["surface_note"], v["surface_note"]);
}
