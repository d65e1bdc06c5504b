//! Issue 27: a study split into shards on one machine. Four `--shard I/4` processes at once
//! into one directory, then the merge: the report, tables, cases and figures of a
//! single-process run, byte for byte, with nothing computed by the merge. A second process
//! with a shard index in use is refused; the claim of a killed shard is taken over with a
//! note, and the killed shard lost at most its stage in progress; the merge before every
//! shard finished is refused, naming exactly the stages missing. No timing assertions: waits
//! are bounded polls on files.

mod common;

use common::outputs::results;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_roughcontact");
const STUDY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/support/shard-study.toml");

/// The same files and bytes, and the run has cases and tables at all.
fn assert_same(a: &BTreeMap<String, Vec<u8>>, b: &BTreeMap<String, Vec<u8>>, what: &str) {
    assert!(a.keys().any(|k| k.starts_with("cases/")) && a.keys().any(|k| k.starts_with("tables/")));
    common::outputs::assert_same(a, b, what);
}

fn study(out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args(["study", STUDY, "--json", "-o", out.to_str().unwrap()])
        .args(extra)
        .env("ROUGHCONTACT_THREADS", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    c
}

fn ok(o: Output, what: &str) -> serde_json::Value {
    assert!(o.status.success(), "{what}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{what}: {e}"))
}

/// One single-process run of the study, shared by the tests.
fn fresh() -> &'static (tempfile::TempDir, BTreeMap<String, Vec<u8>>) {
    static FRESH: OnceLock<(tempfile::TempDir, BTreeMap<String, Vec<u8>>)> = OnceLock::new();
    FRESH.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("one");
        ok(study(&out, &[]).output().unwrap(), "single-process run");
        let r = results(&out);
        (dir, r)
    })
}

/// The stage files stored in `dir` (temporary files of a stage being written excluded), each
/// checked to be a whole stage.
fn stored(dir: &Path) -> BTreeSet<String> {
    let Ok(entries) = std::fs::read_dir(dir.join("stages")) else { return BTreeSet::new() };
    let mut s = BTreeSet::new();
    for e in entries {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue;
        }
        let text = std::fs::read_to_string(dir.join("stages").join(&name)).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{name} half-written: {e}"));
        assert!(v["input_hash"].is_string() && !v["value"].is_null(), "{name}");
        s.insert(format!("stages/{name}"));
    }
    s
}

fn wait_for(mut cond: impl FnMut() -> bool) -> bool {
    for _ in 0..12000 {
        if cond() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    false
}

fn claim(dir: &Path, i: usize) -> PathBuf {
    dir.join(format!(".roughcontact.shard-{i}.lock"))
}

#[test]
fn four_shards_at_once_then_the_merge_give_the_bytes_of_one_process() {
    let (_keep, want) = fresh();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sharded");
    let children: Vec<_> = (0..4).map(|i| study(&out, &["--shard", &format!("{i}/4")]).spawn().unwrap()).collect();
    let mut chains = 0;
    let mut computed = 0;
    for (i, c) in children.into_iter().enumerate() {
        let v = ok(c.wait_with_output().unwrap(), &format!("shard {i}/4"));
        assert_eq!(v["shard"], i);
        chains += v["chains"].as_u64().unwrap();
        computed += v["stages_computed"].as_u64().unwrap();
    }
    // 3 surfaces x 3 realisations, each chain in one shard; 9 surfaces and 12 solves, each
    // computed once.
    assert_eq!(chains, 9);
    assert_eq!(computed, 21);
    assert_eq!(stored(&out).len(), 21);
    let status = ok(study(&out, &["--status"]).output().unwrap(), "status");
    assert_eq!((status["shards"].as_u64(), status["pending"].as_u64()), (Some(4), Some(0)), "{status}");
    let merged = ok(study(&out, &["--merge-only"]).output().unwrap(), "merge");
    assert_eq!(merged["stages_computed"], 0);
    assert_same(want, &results(&out), "four shards and the merge");
    // The merge without --merge-only reuses all as well.
    assert_eq!(ok(study(&out, &[]).output().unwrap(), "rerun")["stages_computed"], 0);
}

#[test]
fn a_shard_index_in_use_is_refused_and_a_dead_shards_claim_is_taken_over() {
    let (_keep, want) = fresh();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("claims");
    // Shard 0 of 2 holds the three 129² chains' first two (the split is by work).
    let mut first = study(&out, &["--shard", "0/2"]).spawn().unwrap();
    let pid = first.id();
    let holds = || std::fs::read_to_string(claim(&out, 0)).is_ok_and(|s| s.starts_with(&format!("{pid} 0/2")));
    assert!(wait_for(|| holds() || matches!(first.try_wait(), Ok(Some(_)))), "shard 0/2 never took its claim");
    // Stopped, it cannot finish before the second process asks.
    assert!(Command::new("kill").args(["-STOP", &pid.to_string()]).status().unwrap().success());
    let second = study(&out, &["--shard", "0/2"]).output().unwrap();
    let err = String::from_utf8_lossy(&second.stderr);
    assert!(!second.status.success());
    assert_eq!(
        err.trim(),
        format!(
            "error: shard 0/2 of {} is already being computed by process {pid}",
            out.canonicalize().unwrap().display()
        )
    );
    // Another split while this one holds the directory: refused too, and a whole run.
    let other = study(&out, &["--shard", "1/3"]).output().unwrap();
    assert!(!other.status.success() && String::from_utf8_lossy(&other.stderr).starts_with("error: "));
    let whole = study(&out, &[]).output().unwrap();
    let err = String::from_utf8_lossy(&whole.stderr);
    assert!(!whole.status.success() && err.contains(&format!("in use by shard(s) 0/2 (process {pid})")), "{err}");
    // Killed (SIGKILL: no clean-up) once it has stored something: at most the stage in
    // progress is lost, nothing half-written is left under a stage's name.
    assert!(Command::new("kill").args(["-CONT", &pid.to_string()]).status().unwrap().success());
    assert!(wait_for(|| !stored(&out).is_empty() || matches!(first.try_wait(), Ok(Some(_)))));
    assert!(Command::new("kill").args(["-KILL", &pid.to_string()]).status().unwrap().success());
    let o = first.wait_with_output().unwrap();
    assert!(!o.status.success(), "shard 0/2 finished before it was killed");
    let before = stored(&out);
    let again = study(&out, &["--shard", "0/2"]).output().unwrap();
    let err = String::from_utf8_lossy(&again.stderr).into_owned();
    let v = ok(again, "shard 0/2 again");
    assert!(
        err.lines().any(|l| l.starts_with("note: taking over the claim of shard 0/2")
            && l.contains(&format!("from process {pid},"))),
        "{err}"
    );
    assert_eq!(v["stages_reused"].as_u64().unwrap() as usize, before.len(), "the killed shard's stages are reused");
    ok(study(&out, &["--shard", "1/2"]).output().unwrap(), "shard 1/2");
    ok(study(&out, &["--merge-only"]).output().unwrap(), "merge");
    assert_same(want, &results(&out), "killed, taken over and merged");
}

#[test]
fn the_merge_before_every_shard_finished_is_refused_naming_what_is_missing() {
    let (_keep, want) = fresh();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("partial");
    for i in [0, 1, 3] {
        ok(study(&out, &["--shard", &format!("{i}/4")]).output().unwrap(), &format!("shard {i}/4"));
    }
    let have = stored(&out);
    let o = study(&out, &["--merge-only"]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!o.status.success() && err.starts_with("error: --merge-only computes nothing"), "{err}");
    assert!(!out.join("report.md").exists(), "a refused merge writes no report");
    // Shard 2's stages are exactly those named, each with its shard.
    ok(study(&out, &["--shard", "2/4"]).output().unwrap(), "shard 2/4");
    let added: BTreeSet<String> = stored(&out).difference(&have).cloned().collect();
    assert!(!added.is_empty());
    let named: BTreeSet<String> =
        err.split([' ', ',']).filter(|w| w.starts_with("stages/")).map(str::to_string).collect();
    assert_eq!(named, added, "{err}");
    assert_eq!(err.matches("(shard 2/4)").count(), added.len(), "{err}");
    ok(study(&out, &["--merge-only"]).output().unwrap(), "merge");
    assert_same(want, &results(&out), "merged after the last shard");
}
