//! Issue 27 on a real SLURM cluster (a one-node cluster started by `.ci/slurm.sh`; skipped
//! with a notice where no controller answers, a failure in CI): the scripts of
//! `study --emit-slurm --shards 4` run unchanged, the 4-task array and the merge (submitted
//! with `--dependency=afterok`, waited for with `sbatch --wait`) give the report, tables and
//! cases of a single-process run byte for byte; an array task cancelled with `scancel` in the
//! middle of a solve and resubmitted alone gives the same bytes. Waits are bounded polls.

mod common;

use common::outputs::{assert_same, results};
use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_roughcontact");
const STUDY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/support/shard-study.toml");

fn run(cmd: &mut Command, what: &str) -> String {
    let o = cmd.stderr(Stdio::piped()).stdout(Stdio::piped()).output().unwrap();
    assert!(o.status.success(), "{what}: {}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn study(out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args(["study", STUDY, "--json", "-o", out.to_str().unwrap()]).args(extra).env("ROUGHCONTACT_THREADS", "1");
    c
}

fn fresh() -> &'static (tempfile::TempDir, BTreeMap<String, Vec<u8>>) {
    static FRESH: OnceLock<(tempfile::TempDir, BTreeMap<String, Vec<u8>>)> = OnceLock::new();
    FRESH.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("one");
        run(&mut study(&out, &[]), "single-process run");
        let r = results(&out);
        (dir, r)
    })
}

/// The scripts for 4 shards in `out`; the JSON `--emit-slurm` printed.
fn emit(out: &Path) -> serde_json::Value {
    let text = run(&mut study(out, &["--emit-slurm", "--shards", "4"]), "--emit-slurm");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for f in ["study", "merge"] {
        assert!(out.join(format!("slurm/{f}.sbatch")).is_file());
    }
    v
}

fn sbatch(args: &[&str]) -> String {
    run(Command::new("sbatch").args(args), &format!("sbatch {args:?}")).trim().split(';').next().unwrap().to_string()
}

/// Bounded poll every `ms` milliseconds, up to 20 min (the one-node cluster is shared with
/// the rest of the test suite).
fn wait_for(ms: u64, mut cond: impl FnMut() -> bool) -> bool {
    for _ in 0..1_200_000 / ms {
        if cond() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(ms));
    }
    false
}

fn in_queue(job: &str) -> bool {
    let o = Command::new("squeue").args(["-h", "-j", job, "-o", "%i"]).output().unwrap();
    o.status.success() && !String::from_utf8_lossy(&o.stdout).trim().is_empty()
}

#[test]
fn a_four_task_array_and_its_merge_give_the_bytes_of_one_process() {
    if !common::slurm() {
        return;
    }
    let (_keep, want) = fresh();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("array");
    let v = emit(&out);
    assert_eq!(v["shards"], 4);
    let script = std::fs::read_to_string(out.join("slurm/study.sbatch")).unwrap();
    assert!(script.contains("#SBATCH --array=0-3\n") && script.contains("#SBATCH --cpus-per-task=1\n"), "{script}");
    // The printed commands: the array, then the merge after it.
    let array = sbatch(&["--parsable", out.join("slurm/study.sbatch").to_str().unwrap()]);
    let merge = out.join("slurm/merge.sbatch");
    sbatch(&["--wait", &format!("--dependency=afterok:{array}"), merge.to_str().unwrap()]);
    assert_same(want, &results(&out), "SLURM array and merge");
    for i in 0..4 {
        let log = std::fs::read_to_string(out.join(format!("slurm/study-{array}_{i}.out"))).unwrap();
        assert!(log.contains(&format!("shard {i}/4 of study 'shard-test'")), "task {i}: {log}");
    }
}

#[test]
fn a_task_cancelled_mid_solve_and_resubmitted_gives_the_same_bytes() {
    if !common::slurm() {
        return;
    }
    let (_keep, want) = fresh();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cancelled");
    emit(&out);
    let status: serde_json::Value =
        serde_json::from_str(&run(&mut study(&out, &["--status", "--shards", "4"]), "status")).unwrap();
    // The task to cancel: shard 0, which holds a 129² chain (solves of a second or more).
    let pending: Vec<String> =
        status["shard"][0]["pending"].as_array().unwrap().iter().map(|s| s.as_str().unwrap().to_string()).collect();
    assert_eq!(pending.len(), 1, "{status}");
    let surface = out.join(&pending[0]);
    let statics = surface.to_string_lossy().replace("surface-", "static-");
    let array = sbatch(&["--parsable", out.join("slurm/study.sbatch").to_str().unwrap()]);
    // In the middle of its solve: its surface is stored, its static stage not yet.
    assert!(wait_for(5, || surface.exists() || Path::new(&statics).exists()), "task 0 never stored its surface");
    assert!(!Path::new(&statics).exists(), "the solve ended before the test could cancel it");
    run(Command::new("scancel").arg(format!("{array}_0")), "scancel");
    assert!(wait_for(200, || !in_queue(&array)), "the array never left the queue");
    assert!(!Path::new(&statics).exists(), "the cancelled solve was stored");
    let after: serde_json::Value =
        serde_json::from_str(&run(&mut study(&out, &["--status", "--shards", "4"]), "status")).unwrap();
    assert_eq!(after["shard"][0]["stored"], 0, "{after}");
    for i in 1..4 {
        assert_eq!(after["shard"][i]["stored"], after["shard"][i]["chains"], "task {i}: {after}");
    }
    // The merge now is refused; resubmitted alone, task 0 completes the study.
    let early = Command::new(BIN).args(["study", STUDY, "-o", out.to_str().unwrap(), "--merge-only"]).output().unwrap();
    assert!(!early.status.success() && String::from_utf8_lossy(&early.stderr).contains("(shard 0/4)"));
    sbatch(&["--wait", "--array=0", out.join("slurm/study.sbatch").to_str().unwrap()]);
    sbatch(&["--wait", out.join("slurm/merge.sbatch").to_str().unwrap()]);
    assert_same(want, &results(&out), "cancelled, resubmitted and merged");
}
