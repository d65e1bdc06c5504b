//! Hostile command lines (issue 14): each class of bad input ends in one `error:` line that
//! names the flag or the size, exit code 1, no panic, no hang and no file written.
//! Classes: validation, the size budget, the plotting guard, stdout closed or full, timeouts.

use std::path::Path;
use std::process::{Command, Output, Stdio};

fn run_in(out: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roughcontact")).args(args).arg("-o").arg(out).output().unwrap()
}

/// The one-line error of a refused command, after checking it wrote nothing.
fn refused(args: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = run_in(&out, args);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    assert!(err.starts_with("error: ") && err.trim_end().lines().count() == 1, "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(!out.exists() || std::fs::read_dir(&out).unwrap().next().is_none(), "{args:?} wrote files");
    err
}

#[test]
fn validation_names_the_flag_and_the_reason() {
    // Negative numbers reach the range check on every flag (a long plain form prints in
    // scientific form: -1e-20, not twenty zeros).
    let e = refused(&["surface", "--roughness", "-1e-11"]);
    assert!(e.contains("roughness = -0.00000000001") && e.contains("G must be > 0"), "{e}");
    let e = refused(&["surface", "--roughness", "-1e-20"]);
    assert!(e.contains("roughness = -1e-20"), "{e}");
    let e = refused(&["surface", "--cutoff", "-1.5e-7"]);
    assert!(e.contains("cutoff"), "{e}");
    // δ_max deeper than the block.
    let e = refused(&["static", "--delta-max", "2e-6"]);
    assert!(e.contains("delta-max = 0.000002") && e.contains("block edge"), "{e}");
    // Plane strain on a surface that varies in y: refused, saying why and what to do.
    let e = refused(&["static", "--delta-max", "1e-8", "--space", "2d", "--ridges", "3", "--grid", "8"]);
    assert!(e.contains("varies in y") && e.contains("--space 3d"), "{e}");
    // A numerical overflow is named by its input, not by a pivot index.
    let e = refused(&["static", "--delta-max", "1e-8", "--young", "1e308"]);
    assert!(e.contains("young = 1e308") && !e.contains("Pivot"), "{e}");
    // Floats print in scientific form, never 309 digits.
    let e = refused(&["surface", "--length", "1e308"]);
    assert!(e.len() < 200 && !e.contains("00000000"), "{e}");
}

#[test]
fn locking_is_a_warning_with_advice() {
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(
        &dir.path().join("out"),
        &["static", "--delta-max", "1e-8", "--poisson", "0.495", "--grid", "6", "--layers", "2", "--steps", "3"],
    );
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("warning: Poisson's ratio 0.495") && err.contains("quadratic elements"), "{err}");
}

#[test]
fn fenicsx_ranks_are_bounded() {
    for ranks in ["0", "1", "100000"] {
        let e = refused(&["deck", "--solver", "fenicsx", "--delta-max", "1e-8", "--ranks", ranks]);
        assert!(e.contains("ranks"), "--ranks {ranks}: {e}");
    }
}

#[test]
fn the_size_budget_refuses_what_cannot_fit_before_starting() {
    let cases: &[&[&str]] = &[
        &["surface", "--grid", "100000"],
        &["surface", "--ridges", "1000000000"],
        &["surface", "--gamma", "1.0000000001"],
        &["static", "--delta-max", "1e-8", "--steps", "100000000000"],
        &["static", "--delta-max", "1e-8", "--layers", "100000000"],
        &["static", "--delta-max", "1e-8", "--refine", "100000"],
        &["free", "--exponent", "1.5", "--points", "100000000000"],
        &[
            "response",
            "--exponent",
            "1.5",
            "--damping",
            "0.05",
            "--force",
            "0.1",
            "--omega",
            "1",
            "--periods",
            "1000000000",
        ],
        &[
            "frc",
            "--exponent",
            "1.5",
            "--damping",
            "0.05",
            "--force",
            "0.1",
            "--method",
            "sweep",
            "--sweep-points",
            "100000000000",
        ],
    ];
    for args in cases {
        let e = refused(args);
        assert!(e.contains("would need about") && e.contains("--max-"), "{args:?}: {e}");
    }
    // f_max infinite (L/L_s overflows) is a validation error, not an endless loop.
    let e = refused(&["surface", "--length", "1e308"]);
    assert!(e.contains("L/L_s"), "{e}");
    // The limit is a flag: a small surface refused under a tiny budget, accepted by default.
    let e = refused(&["surface", "--grid", "20", "--max-memory", "1K"]);
    assert!(e.contains("1.0 KiB"), "{e}");
}

#[test]
fn figures_with_unplottable_data_write_nothing() {
    // Heights that overflow, and heights too large to plot: errors before any file.
    let e = refused(&["surface", "--roughness", "1e308"]);
    assert!(e.contains("roughness"), "{e}");
    let e = refused(&["surface", "--kind", "paraboloid", "--radius", "1e-320"]);
    assert!(e.contains("cannot be plotted") || e.contains("radius"), "{e}");
}

#[test]
fn a_closed_pipe_exits_quietly_and_a_full_disk_says_so() {
    let dir = tempfile::tempdir().unwrap();
    // A closed stdout: the reader is gone before we write.
    let mut child = Command::new(env!("CARGO_BIN_EXE_roughcontact"))
        .args(["surface", "--grid", "4", "--json", "-o"])
        .arg(dir.path().join("a"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && !err.contains("panicked"), "{:?} {err}", o.status);
    // A full disk.
    if Path::new("/dev/full").exists() {
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_roughcontact"))
            .args(["surface", "--grid", "4", "-o"])
            .arg(dir.path().join("b"))
            .stdout(full)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.starts_with("error: cannot write to standard output") && !err.contains("panicked"), "{err}");
        // The OS error text once, not repeated along the chain.
        assert_eq!(err.matches("No space left on device").count(), 1, "{err}");
    }
}

#[test]
fn timeout_is_a_flag_of_the_commands_that_run_programs() {
    for cmd in ["static", "compare", "study"] {
        let o = Command::new(env!("CARGO_BIN_EXE_roughcontact")).args([cmd, "--help"]).output().unwrap();
        assert!(String::from_utf8_lossy(&o.stdout).contains("--timeout <SECONDS>"), "{cmd}");
    }
    // A bad value is a clap usage error (exit 2) naming the flag.
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(&dir.path().join("out"), &["static", "--delta-max", "1e-8", "--timeout", "-5"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--timeout") && err.contains("need a finite number > 0"), "{err}");
}
