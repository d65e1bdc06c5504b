//! The batch scripts of a sharded study on SLURM: `DIR/slurm/study.sbatch`, a job array with
//! one task per shard (`--shard $SLURM_ARRAY_TASK_ID/N`), and `DIR/slurm/merge.sbatch`, the
//! merge (`--merge-only`) submitted with `--dependency=afterok` on the array. Each task asks
//! for the size budget's estimate of its shard ([`super::shard::Plan`]) with a margin:
//! memory [`MEMORY_MARGIN`] × the estimate + [`MEMORY_FLOOR`], time [`TIME_MARGIN`] × the
//! estimated work at [`FLOPS_PER_SECOND`] + [`TIME_FLOOR_MINUTES`] (no speed-up is credited to
//! more CPUs: threads shorten a task, they do not lengthen it). The scripts use only
//! `#SBATCH` options of every SLURM release (`--array`, `--cpus-per-task`, `--mem`, `--time`,
//! `--output`, `--job-name`, `--partition`, `--account`) and bash.

use crate::budget::bytes;

/// Work rate assumed per task, in the size budget's estimated flops per second: on one core
/// of the development machine the BEM stages ran at 0.9e10 (a 1025² free solve) to 1.4e10
/// (the reduced BEM study at `--seeds 2`, CPU time), so about half the slowest
/// (docs/architecture.md, "Sharded studies").
pub const FLOPS_PER_SECOND: f64 = 5e9;
/// Time asked = this × estimated time + [`TIME_FLOOR_MINUTES`].
pub const TIME_MARGIN: f64 = 3.0;
/// Minutes added to every task's time (start-up, reading and writing stages).
pub const TIME_FLOOR_MINUTES: f64 = 10.0;
/// Memory asked = this × estimated peak + [`MEMORY_FLOOR`].
pub const MEMORY_MARGIN: f64 = 2.0;
/// Bytes added to every task's memory (the program, the study file, stage JSON text).
pub const MEMORY_FLOOR: f64 = 512.0 * 1024.0 * 1024.0;

/// What the scripts run and ask for.
#[derive(Debug, Clone)]
pub struct SlurmJob {
    /// Job name (the study's name).
    pub name: String,
    /// Absolute output directory (shared by every node).
    pub dir: String,
    /// The program and its arguments common to every task: `roughcontact study FILE -o DIR
    /// [--quick] [--seeds K] ...` (absolute paths).
    pub command: Vec<String>,
    pub shards: usize,
    pub cpus_per_task: usize,
    /// Largest estimated work (flops) and peak memory (bytes) of one shard.
    pub shard_flops: f64,
    pub shard_bytes: f64,
    /// Estimated memory (bytes) of the merge (every stored stage read back).
    pub merge_bytes: f64,
    pub partition: Option<String>,
    pub account: Option<String>,
}

/// A word quoted for bash (single quotes).
pub fn quote(s: &str) -> String {
    if !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || "/._-=:+,".contains(c)) {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// Minutes asked for `flops` of work.
pub fn minutes(flops: f64) -> u64 {
    (TIME_MARGIN * flops / FLOPS_PER_SECOND / 60.0 + TIME_FLOOR_MINUTES).ceil().min(1e7) as u64
}

/// MiB asked for a peak of `bytes`.
pub fn mebibytes(bytes: f64) -> u64 {
    ((MEMORY_MARGIN * bytes + MEMORY_FLOOR) / (1024.0 * 1024.0)).ceil().min(1e12) as u64
}

impl SlurmJob {
    fn header(&self, name: &str, minutes: u64, mib: u64, out: &str) -> String {
        let mut s = String::from("#!/bin/bash\n");
        s.push_str(&format!("#SBATCH --job-name={}\n", quote(name)));
        if let Some(p) = &self.partition {
            s.push_str(&format!("#SBATCH --partition={}\n", quote(p)));
        }
        if let Some(a) = &self.account {
            s.push_str(&format!("#SBATCH --account={}\n", quote(a)));
        }
        s.push_str(&format!("#SBATCH --cpus-per-task={}\n", self.cpus_per_task));
        s.push_str(&format!("#SBATCH --mem={mib}M\n#SBATCH --time={minutes}\n"));
        s.push_str(&format!("#SBATCH --output={}\n", quote(&format!("{}/slurm/{out}", self.dir))));
        s
    }

    fn command(&self) -> String {
        self.command.iter().map(|w| quote(w)).collect::<Vec<_>>().join(" ")
    }

    /// `study.sbatch`: the array of shards.
    pub fn study_script(&self) -> String {
        let (min, mib) = (minutes(self.shard_flops), mebibytes(self.shard_bytes));
        let mut s = self.header(&format!("{}-shards", self.name), min, mib, "study-%A_%a.out");
        s.push_str(&format!("#SBATCH --array=0-{}\n", self.shards - 1));
        s.push_str(&format!(
            "# Written by roughcontact study --emit-slurm: {} shards; the largest is estimated at {:.2e} flops and {} of memory\n# (asked: {} x the time at {:.0e} flops/s + {} min, {} x the memory + {}).\n",
            self.shards,
            self.shard_flops,
            bytes(self.shard_bytes),
            TIME_MARGIN,
            FLOPS_PER_SECOND,
            TIME_FLOOR_MINUTES,
            MEMORY_MARGIN,
            bytes(MEMORY_FLOOR)
        ));
        s.push_str("# A task that is cancelled or lost is resubmitted alone: sbatch --array=I study.sbatch\n");
        s.push_str("set -euo pipefail\nexport ROUGHCONTACT_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n");
        // The shard's own budget: what was asked for, so that the size check does not refuse it.
        s.push_str(&format!(
            "exec {} --shard \"${{SLURM_ARRAY_TASK_ID}}/{}\" --max-work {:e} --max-memory {}M\n",
            self.command(),
            self.shards,
            (2.0 * self.shard_flops).max(1.0),
            mib
        ));
        s
    }

    /// `merge.sbatch`: the report from the stored stages, computing nothing.
    pub fn merge_script(&self) -> String {
        let mib = mebibytes(self.merge_bytes);
        let mut s = self.header(&format!("{}-merge", self.name), 2 * TIME_FLOOR_MINUTES as u64, mib, "merge-%j.out");
        s.push_str("# Written by roughcontact study --emit-slurm: the merge of the shards (submit with\n# --dependency=afterok:<array job id>); it computes nothing and lists what is missing.\n");
        s.push_str("set -euo pipefail\nexport ROUGHCONTACT_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n");
        s.push_str(&format!("exec {} --merge-only --max-memory {mib}M\n", self.command()));
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scripts_ask_for_the_estimate_with_its_margin() {
        let job = SlurmJob {
            name: "t".into(),
            dir: "/scratch/my run".into(),
            command: vec![
                "/bin/roughcontact".into(),
                "study".into(),
                "/s/t.toml".into(),
                "-o".into(),
                "/scratch/my run".into(),
            ],
            shards: 4,
            cpus_per_task: 2,
            shard_flops: 6e12,
            shard_bytes: 1024.0 * 1024.0 * 1024.0,
            merge_bytes: 0.0,
            partition: Some("short".into()),
            account: None,
        };
        let s = job.study_script();
        // 3 × 6e12 / 5e9 s = 60 min, + 10; 2 × 1024 MiB + 512 MiB.
        assert!(s.contains("#SBATCH --time=70\n") && s.contains("#SBATCH --mem=2560M\n"), "{s}");
        assert!(s.contains("#SBATCH --array=0-3\n") && s.contains("#SBATCH --partition=short\n"), "{s}");
        assert!(s.contains("'/scratch/my run'") && s.contains("--shard \"${SLURM_ARRAY_TASK_ID}/4\""), "{s}");
        assert!(!s.contains("--account"));
        assert!(job.merge_script().contains("--merge-only"));
        assert_eq!(quote("it's"), "'it'\\''s'");
    }
}
