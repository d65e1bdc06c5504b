//! Issue 19: runs that can be trusted twice. A study killed at random points and resumed gives
//! the bytes of a fresh run; the results do not depend on the thread count; a second run into
//! a held output directory is refused, a stale lock is taken over; SIGTERM during an external
//! program kills its whole process group and exits 143. No timing assertions: waits are
//! bounded polls on files and pids.

mod common;

use common::outputs::{assert_same, results};
use rand_core::{Rng, SeedableRng};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_roughcontact");
const THESIS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/thesis.toml");

fn study(out: &Path, threads: usize) -> Command {
    let mut c = Command::new(BIN);
    c.args(["study", THESIS, "--quick", "--json", "-o", out.to_str().unwrap()])
        .env("ROUGHCONTACT_THREADS", threads.to_string())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

/// One fresh, uninterrupted quick thesis study on one thread, shared by the tests.
fn fresh() -> &'static (tempfile::TempDir, BTreeMap<String, Vec<u8>>) {
    static FRESH: OnceLock<(tempfile::TempDir, BTreeMap<String, Vec<u8>>)> = OnceLock::new();
    FRESH.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("fresh");
        let o = study(&out, 1).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let r = results(&out);
        (dir, r)
    })
}

fn stage_count(out: &Path) -> usize {
    std::fs::read_dir(out.join("stages")).map_or(0, |d| d.count())
}

/// Poll (bounded) until `cond` holds; false if it never did.
fn wait_for(mut cond: impl FnMut() -> bool) -> bool {
    for _ in 0..6000 {
        if cond() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    false
}

fn signal(child: &Child, sig: &str) {
    let ok = Command::new("kill").args([sig, &child.id().to_string()]).status().unwrap().success();
    assert!(ok, "kill {sig} {}", child.id());
}

/// True once the run `pid` holds the lock of `out` (its signal handlers are installed before
/// it takes the lock: a signal sent earlier, while the process is still being exec'd, meets the
/// kernel's default disposition, which no program can handle).
fn holds_lock(out: &Path, pid: u32) -> bool {
    std::fs::read_to_string(out.join(".roughcontact.lock")).is_ok_and(|s| s.trim() == pid.to_string())
}

#[test]
fn study_killed_at_random_points_and_resumed_equals_a_fresh_run() {
    let (_keep, want) = fresh();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("resumed");
    // Five kill points: after a random number of stored stages (the quick study stores 48;
    // thresholds leave stages to do), alternately SIGKILL (no clean-up at all) and SIGTERM.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(19);
    let mut points: Vec<usize> = (0..5).map(|_| 1 + (rng.next_u32() % 40) as usize).collect();
    points.sort_unstable();
    for (i, &k) in points.iter().enumerate() {
        let before = stage_count(&out);
        let mut child = study(&out, 2).spawn().unwrap();
        let pid = child.id();
        // Killed once it runs and has stored at least one new stage (and k in all).
        assert!(wait_for(|| {
            (holds_lock(&out, pid) && stage_count(&out) >= k.max(before + 1)) || matches!(child.try_wait(), Ok(Some(_)))
        }));
        let sig = if i % 2 == 0 { "-KILL" } else { "-TERM" };
        signal(&child, sig);
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "kill point {k}: the run finished before it was killed");
        if sig == "-TERM" {
            assert_eq!(o.status.code(), Some(143), "{err}");
            assert!(err.lines().any(|l| l.starts_with("error: interrupted by SIGTERM")), "{err}");
        }
    }
    let o = study(&out, 2).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_same(want, &results(&out), &format!("resumed after kills at {points:?} stages"));
}

#[test]
fn sigterm_stops_a_run_whose_stderr_pipe_is_closed() {
    // A run stopped with its pipeline (`roughcontact study ... 2>&1 | head`): the reader of its
    // stderr is gone when the signal arrives. The run must still stop, with 143.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("closed");
    let mut child = study(&out, 1).spawn().unwrap();
    let pid = child.id();
    drop(child.stderr.take());
    assert!(wait_for(|| holds_lock(&out, pid) || matches!(child.try_wait(), Ok(Some(_)))));
    signal(&child, "-TERM");
    let mut status = None;
    assert!(wait_for(|| {
        status = child.try_wait().unwrap();
        status.is_some()
    }));
    assert_eq!(status.unwrap().code(), Some(143));
}

#[test]
fn same_results_with_one_and_two_threads() {
    let (_keep, one) = fresh();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("two");
    let o = study(&out, 2).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_same(one, &results(&out), "study, 1 against 2 threads");
    // A 3D case (9984 DOFs) where the sparse Cholesky has supernodes to share between threads.
    let force = |threads: usize| {
        let o = dir.path().join(format!("static{threads}"));
        let s = Command::new(BIN)
            .args(["static", "--space", "3d", "--grid", "16", "--delta-max", "1e-8", "--steps", "4", "--json", "-o"])
            .arg(&o)
            .env("ROUGHCONTACT_THREADS", threads.to_string())
            .output()
            .unwrap();
        assert!(s.status.success(), "{}", String::from_utf8_lossy(&s.stderr));
        std::fs::read(o.join("force.csv")).unwrap()
    };
    assert!(force(1) == force(2), "force.csv differs between 1 and 2 threads");
}

/// A fake external program on a search path: ignores SIGTERM, starts a child that does too,
/// writes both pids and its work dir, and waits.
fn fake_programs(dir: &Path) -> PathBuf {
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let script = "#!/bin/sh\n[ \"$FAKE_MODE\" = fail ] && exit 3\ntrap '' TERM\necho $$ > \"$FAKE_PIDS/solver.pid\"\nsleep 300 &\necho $! > \"$FAKE_PIDS/child.pid\"\npwd > \"$FAKE_PIDS/workdir\"\nwait\n";
    for name in ["gmsh", "ccx"] {
        let p = bin.join(name);
        std::fs::write(&p, script).unwrap();
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    bin
}

/// Running means: /proc/PID exists and is not a zombie (a killed process whose parent is gone
/// stays a zombie until init reaps it).
fn running(pid: &str) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .is_ok_and(|s| s.rsplit_once(')').is_some_and(|(_, r)| !r.trim_start().starts_with('Z')))
}

const TINY: &str = r#"
[study]
name = "tiny"
description = "one case on an external solver"
seeds = 1
[surface_defaults]
length = 1e-6
cutoff = 1.5e-7
gamma = 1.5
ridges = 1
ridge_start = 1
grid = 8
seed = 1
[[surface]]
name = "S"
dimension = 2.4
roughness = 1.36e-11
[[material]]
name = "elastic"
kind = "elastic"
young = 200e9
poisson = 0.3
[[case]]
name = "C"
surface = "S"
material = "elastic"
[static]
solver = "calculix"
space = "3d"
steps = 4
delta_max = 1e-8
[static.mesh]
layers = 2
grading = 2.0
[fit]
window = "auto"
"#;

#[test]
fn held_directory_is_refused_and_sigterm_kills_the_external_program() {
    let dir = tempfile::tempdir().unwrap();
    let bin = fake_programs(dir.path());
    let pids = dir.path().join("pids");
    std::fs::create_dir_all(&pids).unwrap();
    let cfg = dir.path().join("tiny.toml");
    std::fs::write(&cfg, TINY).unwrap();
    let out = dir.path().join("out");
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let mut first = Command::new(BIN)
        .args(["study", cfg.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .env("PATH", &path)
        .env("FAKE_PIDS", &pids)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    assert!(wait_for(|| pids.join("workdir").is_file()), "the fake solver never started");
    let solver = std::fs::read_to_string(pids.join("solver.pid")).unwrap().trim().to_string();
    let grandchild = std::fs::read_to_string(pids.join("child.pid")).unwrap().trim().to_string();
    let workdir = PathBuf::from(std::fs::read_to_string(pids.join("workdir")).unwrap().trim());
    assert!(running(&solver) && running(&grandchild));

    // A second run into the held directory.
    let second = Command::new(BIN).args(["surface", "--grid", "8", "-o", out.to_str().unwrap()]).output().unwrap();
    assert!(!second.status.success());
    assert_eq!(
        String::from_utf8_lossy(&second.stderr),
        format!("error: {} is in use by process {}\n", out.display(), first.id())
    );
    assert!(!out.join("surface.csv").exists(), "the refused run wrote a result");

    // SIGTERM: exit 143, one line naming what was interrupted, no process of the solver left.
    signal(&first, "-TERM");
    let status = first.wait().unwrap();
    let mut err = String::new();
    std::io::Read::read_to_string(first.stderr.as_mut().unwrap(), &mut err).unwrap();
    assert_eq!(status.code(), Some(143), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].starts_with("error: interrupted by SIGTERM during stage static"), "{err}");
    assert!(lines[0].contains("killed gmsh"), "{err}");
    for pid in [&solver, &grandchild] {
        assert!(wait_for(|| !running(pid)), "process {pid} survived the interrupted run");
    }
    // Its (temporary) work dir is removed, or else marked as not holding results.
    assert!(!workdir.exists() || workdir.join("INTERRUPTED").is_file());
    // The stage in progress was not stored.
    assert!(!out.join("stages/static-C-r0.json").exists());
}

#[test]
fn stale_lock_of_a_dead_process_is_taken_over() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    let mut dead = Command::new("true").spawn().unwrap();
    let pid = dead.id();
    dead.wait().unwrap();
    std::fs::write(out.join(".roughcontact.lock"), format!("{pid}\n")).unwrap();
    let o = Command::new(BIN).args(["surface", "--grid", "8", "-o", out.to_str().unwrap()]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains(&format!("taking over the lock of {} from process {pid}", out.display())), "{err}");
    assert!(out.join("surface.csv").is_file());
    // Released cleanly: the file is empty, so the next run says nothing.
    assert_eq!(std::fs::read_to_string(out.join(".roughcontact.lock")).unwrap(), "");
    let o = Command::new(BIN).args(["surface", "--grid", "8", "-o", out.to_str().unwrap()]).output().unwrap();
    assert!(o.status.success() && o.stderr.is_empty(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// `static` keeps its work dir (DIR/work-calculix): SIGTERM marks it INTERRUPTED, and the next
/// run into it removes the marker before it starts the program again.
#[test]
fn sigterm_during_static_marks_the_kept_work_dir_and_the_next_run_reuses_it() {
    let dir = tempfile::tempdir().unwrap();
    let bin = fake_programs(dir.path());
    let pids = dir.path().join("pids");
    std::fs::create_dir_all(&pids).unwrap();
    let out = dir.path().join("out");
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let run = |mode: &str| {
        let mut c = Command::new(BIN);
        c.args(["static", "--solver", "calculix", "--space", "3d", "--grid", "8", "--steps", "4"])
            .args(["--delta-max", "1e-8", "-o", out.to_str().unwrap()])
            .env("PATH", &path)
            .env("FAKE_PIDS", &pids)
            .env("FAKE_MODE", mode)
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        c
    };
    let first = run("sleep").spawn().unwrap();
    assert!(wait_for(|| pids.join("workdir").is_file()), "the fake gmsh never started");
    let solver = std::fs::read_to_string(pids.join("solver.pid")).unwrap().trim().to_string();
    let grandchild = std::fs::read_to_string(pids.join("child.pid")).unwrap().trim().to_string();
    signal(&first, "-TERM");
    let o = first.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(143), "{err}");
    assert!(err.starts_with("error: interrupted by SIGTERM") && err.contains("killed gmsh"), "{err}");
    for pid in [&solver, &grandchild] {
        assert!(wait_for(|| !running(pid)), "process {pid} survived the interrupted run");
    }
    let marker = out.join("work-calculix/INTERRUPTED");
    assert!(marker.is_file(), "no marker in the interrupted work dir");
    assert!(!out.join("force.csv").exists());
    // The next run reuses the directory: the marker goes before the program starts (this
    // fake gmsh then fails at once, which the run reports as a gmsh failure, exit 1).
    let o = run("fail").output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("gmsh"), "{err}");
    assert!(!marker.exists(), "the marker outlived the next run");
}
