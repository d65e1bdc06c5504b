//! The adhesive law through the commands (docs/theory.md §3.1): at w = 0 every command's result
//! is the non-adhesive one bit for bit; the adhesive response, FRC and map report their switches,
//! energies and regions; bad input is a one-line error before any file is written.

use std::process::Command;

fn run(cmd: &str, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_roughcontact")).arg(cmd).args(args).output().expect("run roughcontact")
}

const ASPERITY: [&str; 8] = ["--radius", "1e-6", "--modulus", "2.2e11", "--load", "1e-6", "--static-approach", "1e-9"];

/// The JSON of a run without its file names (the output directories differ).
fn json(cmd: &str, args: &[&str], out: &std::path::Path) -> serde_json::Value {
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["--json", "-o", out.to_str().unwrap()]);
    let r = run(cmd, &all);
    assert!(r.status.success(), "{cmd} {args:?}: {}", String::from_utf8_lossy(&r.stderr));
    let mut v: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    for key in ["files", "csv", "figure", "seconds"] {
        v.as_object_mut().unwrap().remove(key);
    }
    v
}

#[test]
fn zero_work_of_adhesion_is_the_non_adhesive_path_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let zero: Vec<&str> = ["--adhesion", "dmt", "--work", "0"].iter().chain(ASPERITY.iter()).copied().collect();
    let cases: [(&str, Vec<&str>); 4] = [
        (
            "response",
            vec!["--exponent", "1.5", "--damping", "0.1", "--force", "1.0", "--omega", "1.0", "--periods", "40"],
        ),
        ("free", vec!["--exponent", "1.5", "--u0", "-0.5,0.3,2.0"]),
        (
            "frc",
            vec![
                "--exponent",
                "1.5372",
                "--damping",
                "0.05",
                "--force",
                "0.16",
                "--omega-min",
                "0.85",
                "--omega-max",
                "0.97",
                "--method",
                "hbm",
            ],
        ),
        (
            "map",
            vec![
                "--exponent",
                "1.5",
                "--damping",
                "0.1",
                "--omega-min",
                "0.8",
                "--omega-max",
                "1.2",
                "--force-min",
                "0.05",
                "--force-max",
                "0.1",
                "--taylor-lines",
                "0",
            ],
        ),
    ];
    for (k, (cmd, args)) in cases.iter().enumerate() {
        let plain = json(cmd, args, &dir.path().join(format!("p{k}")));
        let mut with: Vec<&str> = args.clone();
        with.extend(zero.iter());
        let adhesive = json(cmd, &with, &dir.path().join(format!("a{k}")));
        // serde_json keeps f64 exactly: equal values are equal bits.
        assert_eq!(plain, adhesive, "{cmd}");
    }
}

#[test]
fn adhesive_response_frc_and_map() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec![
        "--exponent",
        "1.5",
        "--damping",
        "0.1",
        "--force",
        "1.0",
        "--omega",
        "1.0",
        "--adhesion",
        "dmt",
        "--work",
        "0.1",
    ];
    args.extend(ASPERITY);
    args.extend(["--periods", "200", "--rtol", "1e-11"]);
    let v = json("response", &args, &dir.path().join("r"));
    assert_eq!(v["restoring"], "adhesive-dmt");
    assert_eq!(v["pull_offs_last_period"], 1);
    assert_eq!(v["contact_loss"], true);
    // γ = 2πwR/(nW), η = (3/4)(π²w²R/E*²)^(1/3)/δ_s, loop area γη.
    let a = &v["adhesion"];
    let gamma = 2.0 * std::f64::consts::PI * 0.1 * 1e-6 / (1.5 * 1e-6);
    assert!((a["gamma"].as_f64().unwrap() - gamma).abs() < 1e-14);
    let loop_energy = a["loop_energy"].as_f64().unwrap();
    assert!((loop_energy - gamma * a["eta"].as_f64().unwrap()).abs() < 1e-15);
    assert_eq!(v["hysteresis_loss"].as_f64().unwrap(), loop_energy);
    assert!(v["energy_residual"].as_f64().unwrap() < 1e-6, "{}", v["energy_residual"]);
    assert!(v["min"].as_f64().unwrap() < a["pull_off"].as_f64().unwrap());

    // The contact-loss region shrinks as w grows: pull-off needs min u < -1 - η, and the
    // adhesive force holds the orbit down.
    let map = |w: &str, name: &str| {
        let mut m = vec![
            "--exponent",
            "1.5",
            "--damping",
            "0.1",
            "--omega-min",
            "0.8",
            "--omega-max",
            "1.1",
            "--force-min",
            "0.4",
            "--force-max",
            "0.4",
            "--omega-points",
            "4",
            "--force-levels",
            "1",
            "--adhesion",
            "dmt",
            "--work",
            w,
        ];
        m.extend(ASPERITY);
        json("map", &m, &dir.path().join(name))
    };
    let small = map("0.02", "m1");
    let large = map("0.1", "m2");
    let small_loss = &small["levels"][0]["contact_loss"];
    assert!(small_loss.is_array(), "{small}");
    assert!(large["levels"][0]["contact_loss"].is_null(), "{large}");
}

#[test]
fn bad_input_is_one_line_before_any_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never");
    let o = out.to_str().unwrap();
    let base = ["--exponent", "1.5", "--damping", "0.1", "--force", "1.0", "--omega", "1.0", "-o", o];
    let table = dir.path().join("t.csv");
    std::fs::write(&table, "delta,force,branch\n0,0,approach\n2,1,approach\n1,2,approach\n").unwrap();
    let t = table.to_str().unwrap();
    let cases: Vec<(&str, Vec<&str>, &str)> = vec![
        ("response", vec!["--adhesion", "dmt", "--work", "-0.1"], "work = -0.1"),
        (
            "response",
            vec![
                "--adhesion",
                "dmt",
                "--work",
                "1e308",
                "--radius",
                "1",
                "--modulus",
                "1",
                "--load",
                "1",
                "--static-approach",
                "1e-300",
            ],
            "work = 1e308",
        ),
        (
            "response",
            vec![
                "--adhesion",
                "maugis",
                "--work",
                "0.1",
                "--radius",
                "1e-6",
                "--modulus",
                "1e9",
                "--load",
                "1",
                "--static-approach",
                "1e-9",
            ],
            "stress",
        ),
        (
            "response",
            vec![
                "--adhesion",
                "dmt",
                "--work",
                "0.1",
                "--radius",
                "-1e-6",
                "--modulus",
                "1e9",
                "--load",
                "1",
                "--static-approach",
                "1e-9",
            ],
            "radius = -1e-6",
        ),
        ("response", vec!["--work", "0.1"], "--adhesion"),
        ("response", vec!["--restoring", "table"], "--restoring table FILE"),
        ("response", vec!["--restoring", "table", t, "--load", "0.5"], "not monotone"),
        ("response", vec!["--restoring", "taylor", "--adhesion", "dmt", "--work", "0.1"], "taylor"),
    ];
    for (cmd, extra, expect) in cases {
        let mut args: Vec<&str> = base.to_vec();
        args.extend(extra.iter());
        let r = run(cmd, &args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(!r.status.success(), "{extra:?} succeeded");
        assert!(err.starts_with("error: ") && err.trim_end().lines().count() == 1, "{extra:?}: {err}");
        assert!(err.contains(expect), "{extra:?}: {err}");
        assert!(!out.exists(), "{extra:?} wrote {o}");
    }
    let mut args = vec![
        "--exponent",
        "1.5",
        "--damping",
        "0.1",
        "--force",
        "1.0",
        "--method",
        "hbm",
        "-o",
        o,
        "--adhesion",
        "dmt",
        "--work",
        "0.1",
    ];
    args.extend(ASPERITY);
    let r = run("frc", &args);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && err.contains("--method sweep") && err.trim_end().lines().count() == 1, "{err}");
    assert!(!out.exists());
}

/// `frc --method continuation` with adhesion (docs/theory.md §3.1.1): over Ω ∈ [0.5, 0.9] the
/// attached piece folds and grazes the pull-off, the one-pull-off piece is stable there, so the
/// JSON has a bistable interval ending at the grazing (the same numbers as the library run of
/// docs/theory.md: grazing at Ω = 0.784096 for w = 0.1); `map --work-series` refuses w <= 0 in
/// one line before any file.
#[test]
fn adhesive_frc_by_continuation() {
    let dir = tempfile::tempdir().unwrap();
    let mut args =
        vec!["--exponent", "1.5", "--damping", "0.1", "--force", "1.0", "--omega-min", "0.5", "--omega-max", "0.9"];
    args.extend(["--adhesion", "dmt", "--work", "0.1"]);
    args.extend(ASPERITY);
    let v = json("frc", &args, &dir.path().join("c"));
    assert_eq!(v["method"], "continuation");
    let pieces = v["pieces"].as_array().unwrap();
    assert!(pieces.len() >= 2, "{}", pieces.len());
    assert!(pieces.iter().any(|p| p["pull_offs"] == 1) && pieces.iter().any(|p| p["pull_offs"] == 0));
    let grazing = v["grazings"].as_array().unwrap().iter().map(|g| g["omega"].as_f64().unwrap()).collect::<Vec<_>>();
    assert!(grazing.iter().any(|w| (w - 0.784096).abs() < 1e-5), "{grazing:?}");
    let b = v["bistable"].as_array().unwrap();
    assert!((b[1].as_f64().unwrap() - 0.784096).abs() < 1e-5, "{b:?}");
    for p in pieces {
        for q in p["points"].as_array().unwrap() {
            assert_eq!(q["stable"].as_bool().unwrap(), q["max_multiplier"].as_f64().unwrap() < 1.0);
        }
    }
    let out = dir.path().join("bad");
    let mut m = vec!["--exponent", "1.5", "--damping", "0.1", "--adhesion", "dmt", "--work-series", "0.1,0", "-o"];
    m.push(out.to_str().unwrap());
    m.extend(ASPERITY);
    let r = run("map", &m);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && err.starts_with("error: ") && err.contains("work-series = 0"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(!out.exists());
}
