//! The study's `[adhesion]` series (issue 30) on a small sphere case: a sphere R = 1 mm on
//! E* = 1.1 MPa, the Maugis-Dugdale law σ₀ = 10 kPa at w = 0, 2 and 4 mJ/m², 16² periodic
//! BEM cells. What it checks, with where the reference comes from:
//!
//! - w = 0 reproduces the non-adhesive results: the w = 0 static stage's approach rows are the
//!   study's non-adhesive static stage to the last bit, with no pull-off and no hysteresis
//!   (round-off), and its dynamics are, bit for bit, the sweeps of the one-branch table built
//!   here, by the library, from the non-adhesive stage;
//! - the pull-off force is tensile and its magnitude grows with w, and the pull-off
//!   displacement u_off lies below the first touch and moves further out with w;
//! - the contact-loss boundary moves the way adhesion pushes it (measured: u₀* = 0.777, 0.928,
//!   1.068; contact-loss bands at F̂ = 0.3 of width 0.2, 0.1, none): the free orbit needs a larger
//!   initial displacement to lose contact, and the forced response loses contact over a
//!   narrower band of Ω (or none) at the same F̂;
//! - every periodic orbit balances its energy (forcing work = viscous + hysteresis) to 1e-6;
//! - a rerun reuses every stage (files untouched), and adding a w computes only its stages.

mod common;

use common::outputs::{assert_same, results};
use roughcontact::dynamics::adhesion::sweep::AdhesiveSweepSettings;
use roughcontact::dynamics::adhesion::table::TableLaw;
use roughcontact::dynamics::adhesion::{AdhesiveLaw, AdhesiveOscillator, Branches};
use roughcontact::dynamics::model::{Excitation, Oscillator, Restoring};
use roughcontact::study::adhesion::sweep_level;
use serde_json::Value;
use std::path::Path;
use std::process::Command;

const STUDY: &str = r#"
[study]
name = "adhesion-test"

[surface_defaults]
length = 2e-4
grid = 17

[[surface]]
name = "sphere"
kind = "paraboloid"
radius = 1e-3

[[material]]
name = "soft"
kind = "elastic"
young = 1e6
poisson = 0.3

[[case]]
name = "sphere"
surface = "sphere"
material = "soft"

[static]
solver = "bem"
space = "3d"
steps = 12
delta_max = 2e-6

[adhesion]
law = "maugis"
works = WORKS
stress = 1e4
damping_ratio = 0.05
force = 0.3
omega = [0.6, 1.2]
points = 7
forces = [0.3]
u0_points = 5
max_periods = 300
"#;

fn run(dir: &Path, works: &str) -> Value {
    let file = dir.join("study.toml");
    std::fs::write(&file, STUDY.replace("WORKS", works)).unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_roughcontact"))
        .args(["study", file.to_str().unwrap(), "-o", out.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("adhesion.json")).unwrap()).unwrap()
}

fn stage(dir: &Path, name: &str) -> Value {
    let text = std::fs::read_to_string(dir.join("out/stages").join(name)).unwrap();
    serde_json::from_str::<Value>(&text).unwrap()["value"].clone()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn mtimes(dir: &Path) -> Vec<(String, std::time::SystemTime)> {
    let mut v: Vec<_> = std::fs::read_dir(dir.join("out/stages"))
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (e.file_name().to_string_lossy().into_owned(), e.metadata().unwrap().modified().unwrap())
        })
        .collect();
    v.sort();
    v
}

#[test]
fn adhesion_series_runs_from_the_half_space_to_the_oscillator() {
    let dir = tempfile::tempdir().unwrap();
    let r = run(dir.path(), "[0.0, 0.002, 0.004]");
    let pts = r["points"].as_array().unwrap();
    assert_eq!(pts.len(), 3);
    assert!(r["failures"].as_array().unwrap().is_empty(), "{}", r["failures"]);

    // w = 0: the approach rows are the non-adhesive stage to the last bit.
    let plain = stage(dir.path(), "static-sphere-r0.json");
    let plain: Vec<(f64, f64)> =
        plain["points"].as_array().unwrap().iter().map(|p| (f(&p["delta"]), f(&p["force"]))).collect();
    let s0 = &pts[0]["statics"];
    let approach: Vec<(f64, f64)> =
        s0["approach"].as_array().unwrap().iter().map(|r| (f(&r[0]), f(&r[1]))).filter(|r| r.0 > 0.0).collect();
    assert_eq!(approach.len(), plain.len());
    for (a, p) in approach.iter().zip(&plain) {
        assert_eq!(a.0.to_bits(), p.0.to_bits());
        assert_eq!(a.1.to_bits(), p.1.to_bits(), "w = 0 at δ = {}", p.0);
    }
    let top = plain.last().unwrap().1;
    assert!(f(&s0["pull_off_force"]) >= -1e-9 * top, "{}", s0["pull_off_force"]);
    assert!(f(&s0["hysteresis_energy"]).abs() < 1e-8 * top * 2e-6, "{}", s0["hysteresis_energy"]);

    // w = 0 dynamics: the one-branch table of the non-adhesive stage, swept here.
    let d0 = &pts[0]["dynamics"];
    assert_eq!(d0["hysteretic"], false);
    let n = f(&d0["exponent"]);
    let load = f(&d0["load"]);
    let t = TableLaw::from_curves("plain", &plain, None, n, load).unwrap();
    let osc = Oscillator {
        exponent: n,
        damping_ratio: 0.05,
        excitation: Excitation::Force { amplitude: 0.3 },
        restoring: Restoring::Exact,
        omega: 0.6,
    };
    let ao = AdhesiveOscillator::new(osc, AdhesiveLaw { exponent: n, branches: Branches::Table(Box::new(t)) }).unwrap();
    let omegas: Vec<f64> = (0..7).map(|i| 0.6 + 0.6 * i as f64 / 6.0).collect();
    let st = AdhesiveSweepSettings { max_periods: 300, ..AdhesiveSweepSettings::default() };
    let direct = serde_json::to_value(sweep_level(&ao, 0.3, &omegas, &st, -1.0).unwrap()).unwrap();
    assert_eq!(d0["frc"], direct, "w = 0 FRC differs from the non-adhesive table's");

    // Pull-off force: tensile, growing in magnitude with w; the pull-off displacement u_off
    // below the first touch (u = -1) and moving further out with w.
    let pull: Vec<f64> = pts.iter().map(|p| f(&p["statics"]["pull_off_force"])).collect();
    let hyst: Vec<f64> = pts.iter().map(|p| f(&p["statics"]["hysteresis_energy"])).collect();
    eprintln!("pull-off forces {pull:?} N, hysteresis energies {hyst:?} J");
    assert!(pull[1] < 0.0 && pull[2] < pull[1], "{pull:?}");
    let u_off: Vec<f64> = pts[1..].iter().map(|p| f(&p["dynamics"]["pull_off"])).collect();
    eprintln!("pull-off u_off {u_off:?}");
    assert!(u_off[0] < -1.0 && u_off[1] < u_off[0], "{u_off:?}");
    for p in &pts[1..] {
        assert_eq!(p["dynamics"]["hysteretic"], true);
    }

    // The contact-loss boundary moves with w: free orbits hold contact from further out.
    let u0: Vec<Option<f64>> = pts.iter().map(|p| p["dynamics"]["contact_loss_u0"].as_f64()).collect();
    eprintln!("free contact loss from u0 = {u0:?}");
    let u00 = u0[0].expect("w = 0 loses contact within the table");
    for w in u0[1..].windows(1) {
        assert!(w[0].is_none_or(|u| u > u00), "{u0:?}");
    }
    if let (Some(a), Some(b)) = (u0[1], u0[2]) {
        assert!(b > a, "{u0:?}");
    }
    // ... and the forced response loses contact over a narrower band.
    let band = |p: &Value| p["dynamics"]["frc"]["contact_loss"].as_array().map(|a| f(&a[1]) - f(&a[0]));
    let bands: Vec<Option<f64>> = pts.iter().map(band).collect();
    eprintln!("contact-loss bands in Ω at F̂ = 0.3: {bands:?}");
    let b0 = bands[0].expect("w = 0 loses contact at F̂ = 0.3");
    assert!(bands[2].is_none_or(|b| b < b0), "{bands:?}");

    // Energy balance on every periodic orbit.
    for p in pts {
        let d = &p["dynamics"];
        for o in d["frc"]["up"].as_array().unwrap().iter().chain(d["frc"]["down"].as_array().unwrap()) {
            if o["periodic"] == true {
                assert!(f(&o["energy_residual"]) < 1e-6, "{o}");
            }
        }
    }

    // Resume: a rerun reuses every stage; one more w computes only its two stages.
    let before = mtimes(dir.path());
    let again = run(dir.path(), "[0.0, 0.002, 0.004]");
    assert_eq!(again["points"], r["points"]);
    assert_eq!((again["computed"].as_u64(), again["reused"].as_u64()), (Some(0), Some(6)));
    assert_eq!(mtimes(dir.path()), before);
    let more = run(dir.path(), "[0.0, 0.002, 0.004, 0.003]");
    let after = mtimes(dir.path());
    assert_eq!(after.len(), before.len() + 2);
    for (name, t) in &before {
        assert_eq!(after.iter().find(|a| &a.0 == name).map(|a| a.1), Some(*t), "{name} recomputed");
    }
    assert_eq!(more["points"].as_array().unwrap()[..3], r["points"].as_array().unwrap()[..3]);
    assert_eq!((more["computed"].as_u64(), more["reused"].as_u64()), (Some(2), Some(6)));
    assert!(f(&more["points"][3]["statics"]["pull_off_force"]) < pull[1]);
}

#[test]
fn bad_adhesion_sections_give_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let base = STUDY.replace("WORKS", "[0.0, 0.001]");
    for (from, to, needles) in [
        ("works = [0.0, 0.001]", "works = [0.0, -0.1]", &["works", "-0.1"][..]),
        ("stress = 1e4", "stress = 0.0", &["stress", "0"]),
        ("stress = 1e4", "range = 1e-7", &["adhesion.range", "maugis takes stress"]),
        ("works = [0.0, 0.001]", "work = 0.1\nworks = [0.1]", &["not both"]),
        ("omega = [0.6, 1.2]", "omega = [1.2, 0.6]", &["omega"]),
        ("law = \"maugis\"", "law = \"jkr\"", &["law"]),
    ] {
        let file = dir.path().join("bad.toml");
        assert!(base.contains(from), "{from}");
        std::fs::write(&file, base.replace(from, to)).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_roughcontact"))
            .args(["study", file.to_str().unwrap(), "-o", dir.path().join("o").to_str().unwrap()])
            .output()
            .unwrap();
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        for n in needles {
            assert!(err.contains(n), "'{n}' not in {err}");
        }
        assert!(!dir.path().join("o").exists(), "an output was written for {to}");
    }
}

/// Two surfaces (two chains), the series on the first: the one-process run counts the
/// series' stages in run.json; two shards then `--merge-only` give its report, tables,
/// figures and adhesion.json byte for byte, with nothing computed by the merge; the merge
/// before the shard that owns the series has run is refused, naming the missing stage.
#[test]
fn a_sharded_adhesion_study_merges_to_the_bytes_of_one_process() {
    let text = STUDY
        .replace("WORKS", "[0.002]")
        .replace("points = 7", "points = 3")
        .replace("u0_points = 5", "u0_points = 2")
        .replace("max_periods = 300", "max_periods = 60")
        .replace("[[material]]", "[[surface]]\nname = \"wide\"\nkind = \"paraboloid\"\nradius = 1.2e-3\n\n[[material]]")
        .replace("[static]", "[[case]]\nname = \"wide\"\nsurface = \"wide\"\nmaterial = \"soft\"\n\n[static]");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("study.toml");
    std::fs::write(&file, text).unwrap();
    let study = |out: &Path, extra: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_roughcontact"))
            .args(["study", file.to_str().unwrap(), "--json", "-o", out.to_str().unwrap()])
            .args(extra)
            .env("ROUGHCONTACT_THREADS", "1")
            .output()
            .unwrap()
    };
    let ok = |o: std::process::Output, what: &str| -> Value {
        assert!(o.status.success(), "{what}: {}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let one = dir.path().join("one");
    let v = ok(study(&one, &[]), "one process");
    // 2 surfaces + 2 static solves + the series' static and dynamics stages.
    assert_eq!(v["stages_computed"], 6, "{v}");
    let run: Value = serde_json::from_str(&std::fs::read_to_string(one.join("run.json")).unwrap()).unwrap();
    assert_eq!((run["stages_computed"].as_u64(), run["stages_reused"].as_u64()), (Some(6), Some(0)), "{run}");
    let again = ok(study(&one, &[]), "rerun");
    assert_eq!((again["stages_computed"].as_u64(), again["stages_reused"].as_u64()), (Some(0), Some(6)));

    // The estimate places the series in the chain of the sphere's realisation 0.
    let out = dir.path().join("sharded");
    let status = ok(study(&out, &["--status", "--shards", "2"]), "status");
    let shards = status["shard"].as_array().unwrap();
    let left: Vec<f64> = shards.iter().map(|s| f(&s["work_left"])).collect();
    let sphere_shard = shards
        .iter()
        .position(|s| s["pending"].to_string().contains("sphere-r0"))
        .unwrap_or_else(|| panic!("{status}"));
    // 14 × the steps of half-space work for the series against the steps of one static solve.
    assert!(left[sphere_shard] > 2.0 * left[1 - sphere_shard], "the series' work is not counted: {left:?}");

    let shard = |i: usize| ok(study(&out, &["--shard", &format!("{i}/2")]), &format!("shard {i}/2"));
    let other = shard(1 - sphere_shard);
    assert_eq!(other["stages_computed"], 2, "{other}");
    let o = study(&out, &["--merge-only"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("--merge-only computes nothing"), "{err}");
    let mine = shard(sphere_shard);
    assert_eq!(mine["stages_computed"], 4, "{mine}");
    let merged = ok(study(&out, &["--merge-only"]), "merge");
    assert_eq!((merged["stages_computed"].as_u64(), merged["stages_reused"].as_u64()), (Some(0), Some(6)));
    let (a, b) = (results(&one), results(&out));
    assert!(
        a.contains_key("figures/adhesion_static.svg") && a.contains_key("tables/adhesion_static.csv"),
        "{:?}",
        a.keys()
    );
    assert_same(&a, &b, "two shards and the merge");
    assert_eq!(std::fs::read(one.join("adhesion.json")).unwrap(), std::fs::read(out.join("adhesion.json")).unwrap());
}
