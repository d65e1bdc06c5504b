//! `roughcontact surface`: outputs, JSON keys, and clear errors that write no file.

use std::process::Command;

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_roughcontact")).args(args).output().unwrap()
}

#[test]
fn writes_csv_vtk_svg_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = run(&["surface", "--ridges", "10", "--grid", "20", "--json", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in ["rq", "ra", "peak", "valley", "rms_slope", "f_max", "grid", "files"] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert_eq!(v["grid"], 20);
    assert_eq!(v["f_max"], 4);
    assert!(v["rq"].as_f64().unwrap() > 0.0 && v["ra"].as_f64().unwrap() <= v["rq"].as_f64().unwrap());
    let csv = std::fs::read_to_string(out.join("surface.csv")).unwrap();
    // The grid tag (W-M: the thesis's closed grid over [0, L], not periodic), then the header.
    assert_eq!(csv.lines().next(), Some("# roughcontact grid=closed periodic=no length=1e-6"));
    assert_eq!((v["grid_convention"].as_str(), v["periodic"].as_bool()), (Some("closed"), Some(false)));
    assert_eq!(csv.lines().nth(1), Some("x,y,z"));
    assert_eq!(csv.lines().count(), 2 + 400);
    // The CSV holds the statistics' surface: its Rq recomputed from the file matches the JSON.
    let z: Vec<f64> = csv.lines().skip(2).map(|l| l.split(',').nth(2).unwrap().parse().unwrap()).collect();
    let mean = z.iter().sum::<f64>() / z.len() as f64;
    let rq = (z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / z.len() as f64).sqrt();
    assert!((rq - v["rq"].as_f64().unwrap()).abs() < 1e-12 * rq);
    let svg = std::fs::read_to_string(out.join("surface.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("z (nm)") && svg.contains("x (µm)"));
    assert!(std::fs::read_to_string(out.join("surface.vtk")).unwrap().contains("STRUCTURED_GRID"));
}

#[test]
fn bad_input_is_an_error_naming_the_parameter_and_writes_nothing() {
    let cases: &[(&[&str], &str)] = &[
        (&["--dimension", "3.2"], "dimension = 3.2"),
        (&["--dimension", "2"], "dimension = 2"),
        (&["--roughness", "0"], "roughness = 0"),
        (&["--roughness=-1e-11"], "roughness = -0.00000000001"),
        (&["--cutoff", "2e-6"], "cutoff = 0.000002"),
        (&["--gamma", "1"], "gamma = 1"),
        (&["--ridges", "0"], "ridges = 0"),
        (&["--grid", "1"], "grid = 1"),
        (&["--kind", "paraboloid", "--radius=-1"], "radius = -1"),
    ];
    for (flags, expect) in cases {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let mut args = vec!["surface", "-o", out.to_str().unwrap()];
        args.extend_from_slice(flags);
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{flags:?} must fail");
        assert!(err.starts_with("error: ") && err.contains(expect), "{flags:?}: {err}");
        assert_eq!(err.lines().count(), 1, "one-line error: {err}");
        assert!(!out.exists(), "{flags:?} must not create the output dir");
    }
}

#[test]
fn unwritable_output_dir_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, "x").unwrap();
    let target = file.join("sub");
    let o = run(&["surface", "-o", target.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.starts_with("error: ") && err.contains("a-file"), "{err}");
}
