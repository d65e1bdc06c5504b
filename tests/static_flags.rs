//! `static`'s solver-specific flags are honoured or refused (issue 25): the whole table of
//! `roughcontact::solvers::options` walked, every flag × every solver `static` runs. A listed
//! pair gets past the flag check (the run then stops at the next check, a bad --young, before
//! anything is solved); any other pair is refused with one `error:` line naming the flag and
//! the solvers that take it, a non-zero status and nothing written in -o DIR. And `--load`
//! alone: bem by load control reads back the δ of the displacement schedule whose forces it
//! was given.

use roughcontact::solvers::options::{option, OPTIONS};
use std::path::Path;
use std::process::{Command, Output};

/// The solvers `static` runs, as they name themselves, and the flags that select them.
const SOLVERS: &[(&str, &[&str])] = &[
    ("builtin", &["--solver", "builtin"]),
    ("builtin-gmsh", &["--solver", "builtin", "--mesher", "gmsh"]),
    ("fenicsx", &["--solver", "fenicsx"]),
    ("freefem", &["--solver", "freefem"]),
    ("calculix", &["--solver", "calculix"]),
    ("tamaas", &["--solver", "tamaas"]),
    ("bem", &["--solver", "bem"]),
    ("bem-free", &["--solver", "bem", "--boundary", "free"]),
];

/// A value for each flag of the table that `static` has (`--order` belongs to `deck` and
/// study files).
fn sample(flag: &str) -> Option<&'static str> {
    Some(match flag {
        "--load" => "1e-4",
        "--boundary" => "periodic",
        "--tolerance" => "1e-8",
        "--hardness" => "1e9",
        "--python" => "/usr/bin/python3",
        "--timeout" => "60",
        "--mesher" => "builtin",
        "--layers" => "4",
        "--refine" => "2",
        "--grading" => "2",
        "--order" => return None,
        // The adhesion flags need each other (a law and its parameters) and `--retract` takes
        // no value: tests/bem_adhesion.rs walks them with their companions.
        "--adhesion" | "--work" | "--stress" | "--range" | "--retract" => return None,
        other => panic!("no sample value for {other}: add one when adding a row to the table"),
    })
}

fn run(args: &[&str], out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roughcontact")).arg("static").args(args).arg("-o").arg(out).output().unwrap()
}

fn one_error_line(o: &Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(!o.status.success(), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: "), "{err}");
    err
}

#[test]
fn every_flag_of_the_table_is_taken_by_its_solvers_and_refused_by_the_others() {
    let help = Command::new(env!("CARGO_BIN_EXE_roughcontact")).args(["static", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&help.stdout).to_string();
    let dir = tempfile::tempdir().unwrap();
    let mut pairs = 0;
    for o in OPTIONS {
        let Some(value) = sample(o.flag) else { continue };
        assert!(help.contains(&format!("{} <", o.flag)), "static --help lacks {}", o.flag);
        for (solver, select) in SOLVERS {
            // The flags that select the solver already give it (builtin-gmsh's --mesher).
            if select.contains(&o.flag) {
                continue;
            }
            pairs += 1;
            let out = dir.path().join(format!("{solver}{}", o.flag));
            let mut args: Vec<&str> = vec!["--grid", "9", "--ridges", "3"];
            args.extend(select.iter());
            args.extend([o.flag, value, "--young", "-1"]);
            if o.flag != "--load" {
                args.extend(["--delta-max", "1e-8"]);
            }
            let r = run(&args, &out);
            let err = one_error_line(&r);
            assert!(!out.exists(), "{solver} {}: {} written", o.flag, out.display());
            if o.solvers.contains(solver) {
                // Accepted: the run went on to the material check.
                assert!(err.contains("invalid parameter young = -1"), "{solver} {}: {err}", o.flag);
            } else {
                assert!(err.contains(&format!("{} is not used by the {solver} solver", o.flag)), "{err}");
                assert!(err.contains(&o.solvers.join(", ")), "{solver} {}: {err}", o.flag);
            }
        }
    }
    assert!(pairs >= 70, "{pairs} pairs walked");
}

#[test]
fn load_and_displacement_schedules_are_refused_together_and_required_apart() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let cases: &[(&[&str], &str)] = &[
        // The item 4: --load alone needs no --delta-max; with an FE solver it is refused.
        (&["--solver", "builtin", "--load", "1e-4"], "--load is not used by the builtin solver"),
        (&["--solver", "calculix", "--load", "1e-4"], "(it is used by bem, bem-free, tamaas)"),
        (&["--solver", "bem", "--load", "1e-4", "--delta-max", "1e-8"], "--delta-max 1e-8 is not used with --load"),
        (&["--solver", "tamaas", "--load", "1e-4", "--steps", "4"], "--steps 4 is not used with --load"),
        (&["--solver", "bem"], "--delta-max is required"),
        (&["--solver", "builtin"], "--delta-max is required"),
        // A pressure cap has no hardening: only E_t = 0 is meaningful there.
        (
            &["--solver", "bem", "--material", "bilinear", "--tangent", "1e9", "--delta-max", "1e-8"],
            "invalid parameter --tangent = 1000000000",
        ),
    ];
    for (args, want) in cases {
        let err = one_error_line(&run(args, &out));
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!out.exists());
    }
    // E_t = 0 with the cap is accepted (the run goes on to the next check).
    let err = one_error_line(&run(
        &["--solver", "bem", "--material", "bilinear", "--tangent", "0", "--delta-max", "1e-8", "--young", "-1"],
        &out,
    ));
    assert!(err.contains("invalid parameter young"), "{err}");
    assert!(option("--tangent").is_none());
}

fn json(args: &[&str], out: &Path) -> serde_json::Value {
    let mut a = args.to_vec();
    a.push("--json");
    let o = run(&a, out);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn column(v: &serde_json::Value, key: &str) -> Vec<f64> {
    v["curve"].as_array().unwrap().iter().map(|p| p[key].as_f64().unwrap()).collect()
}

#[test]
fn bem_load_alone_reads_back_the_displacement_schedule() {
    let dir = tempfile::tempdir().unwrap();
    let common = ["--solver", "bem", "--boundary", "free", "--space", "3d", "--grid", "33", "--ridges", "10"];
    let mut args = common.to_vec();
    args.extend(["--delta-max", "6e-9", "--steps", "3"]);
    let by_delta = json(&args, &dir.path().join("delta"));
    let forces = column(&by_delta, "force");
    let loads = forces.iter().map(|f| format!("{f:e}")).collect::<Vec<_>>().join(",");
    let mut args = common.to_vec();
    args.extend(["--load", loads.as_str()]);
    let by_load = json(&args, &dir.path().join("load"));
    let deltas = column(&by_load, "delta");
    for ((d, want), (f, w)) in deltas.iter().zip([2e-9, 4e-9, 6e-9]).zip(column(&by_load, "force").iter().zip(&forces))
    {
        assert!((d - want).abs() <= 1e-6 * want, "δ at the load {w:e} N: {d:e} m, the schedule's {want:e} m");
        assert!((f - w).abs() <= 1e-9 * w, "force {f:e} N, load {w:e} N");
    }
    // The fit window is over the δ the loads reached.
    let top = by_load["fit_window"]["delta_to"].as_f64().unwrap();
    assert!((top - deltas[2]).abs() <= 1e-15, "{top:e}");
}

#[test]
fn mesh_keys_of_study_and_case_files_are_refused_for_solvers_without_a_mesh() {
    // A study file: the thesis-bem-reduced fixture (solver bem-free) with a [static.mesh] key.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/thesis-bem-reduced.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(roughcontact::study::config::StudyConfig::parse(&text, &path).is_ok());
    let with_layers = format!("{text}\n[static.mesh]\nlayers = 4\n");
    let e = roughcontact::study::config::StudyConfig::parse(&with_layers, &path).err().unwrap().to_string();
    assert!(e.contains("[static.mesh] layers is not used by the bem-free solver"), "{e}");
    // A case file through compare: refused when none of the solvers uses the key, before
    // anything runs; accepted when one does (then stopped by the bad solver name after it).
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("case.toml");
    std::fs::write(
        &case,
        "[surface]\ndimension = 2.4\nroughness = 1.36e-11\nridges = 10\ngrid = 17\n\n[material]\nkind = \"elastic\"\n\
         young = 200e9\npoisson = 0.3\n\n[static]\nspace = \"3d\"\nsteps = 3\ndelta_max = 2e-9\n\n[static.mesh]\nrefinement = 2\n",
    )
    .unwrap();
    let out = dir.path().join("o");
    let compare = |solvers: &str| {
        Command::new(env!("CARGO_BIN_EXE_roughcontact"))
            .arg("compare")
            .arg(&case)
            .args(["--solvers", solvers, "-o"])
            .arg(&out)
            .output()
            .unwrap()
    };
    let err = one_error_line(&compare("bem,tamaas"));
    assert!(err.contains("[static.mesh] refinement is not used by the bem or tamaas solver"), "{err}");
    assert!(!out.exists());
    let err = one_error_line(&compare("builtin,nope"));
    assert!(err.contains("nope") && !err.contains("[static.mesh]"), "{err}");
}
