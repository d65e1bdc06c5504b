//! Work-precision measurements shared by `roughcontact bench` and the benchmarks: every
//! numerical method reports rows of (work, error) on a sample problem with a known answer.
//!
//! Why a library room of its own, at the top beside `study` (it imports `fe`, `dynamics`,
//! `external`, `solvers`, ...; only `cli` imports it): it is the one room that measures the
//! process, wall time ([`time_it`]) and peak resident memory ([`peak_rss_bytes`], read from
//! `/proc/self/status`), so that the numerical modules never do (they return their own work
//! counters, e.g. `fe::work`). It is not inside the CLI because the sample problems and their
//! rows are shared by `roughcontact bench`, the Criterion benchmarks (`benches/`) and tests;
//! the CLI only formats them (bench.csv, bench.md, plots).

pub mod adhesion;
pub mod bem;
pub mod bem_fe;
pub mod bem_sweep;
pub mod bem_tamaas;
pub mod dynamics;
pub mod external;
pub mod external_scale;
pub mod fe;
pub mod fit;
pub mod frc;
pub mod map;
pub mod material;
pub mod stickiness;
pub mod surface;

use serde::{Deserialize, Serialize};
use std::time::Instant;

/// One measurement: a method at one setting of its accuracy parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchRow {
    /// The sample problem, e.g. "undamped oscillator n=1.5372".
    pub case: String,
    /// The method, e.g. "dopri5", "shooting", "builtin-3d".
    pub method: String,
    /// The accuracy parameter and its value, e.g. "rtol=1e-8" or "grid=50".
    pub parameter: String,
    /// Achieved error against the exact or reference answer (state which in `case`).
    pub error: f64,
    /// Median wall time over the repetitions (s).
    pub seconds: f64,
    /// Spread of the wall time: (max - min) over the repetitions (s).
    pub seconds_spread: f64,
    /// Work count where meaningful (RHS evaluations, Newton iterations, DOFs...).
    pub evaluations: Option<u64>,
    /// Peak memory of the measured work (bytes), where measured.
    pub peak_memory_bytes: Option<u64>,
}

/// Run `f` once to warm up, then `reps` times; returns (median seconds, spread, last value).
pub fn time_it<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, f64, T) {
    let mut out = f();
    let mut times = Vec::with_capacity(reps.max(1));
    for _ in 0..reps.max(1) {
        let t = Instant::now();
        out = f();
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let med = times[times.len() / 2];
    (med, times[times.len() - 1] - times[0], out)
}

/// Peak resident set size of this process so far (bytes), from /proc/self/status (Linux).
pub fn peak_rss_bytes() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Reset the peak resident set size (Linux `clear_refs` 5), so that [`peak_rss_bytes`]
/// measures what runs next; false where that is not possible (the peak then stays process-wide).
pub fn reset_peak_rss() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// Groups of rows with the same (case, method), in input order.
pub fn groups(rows: &[BenchRow]) -> Vec<((String, String), Vec<&BenchRow>)> {
    let mut out: Vec<((String, String), Vec<&BenchRow>)> = Vec::new();
    for r in rows {
        let key = (r.case.clone(), r.method.clone());
        match out.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(r),
            None => out.push((key, vec![r])),
        }
    }
    out
}

/// The start of a `parameter` that is a state of the problem along a sweep at one accuracy
/// (e.g. the contact fraction of a load step), not an accuracy parameter: such rows are not a
/// work-precision line and [`inconsistent_groups`] leaves them out.
pub const SWEEP_PREFIX: &str = "at ";

/// Internal consistency of a work-precision table: within each (case, method) group whose
/// errors are above round-off (1e-12), the most expensive setting (by evaluations where given,
/// else seconds) is at least as accurate as the cheapest. Returns the groups that fail.
/// Sweeps ([`SWEEP_PREFIX`]) are left out.
pub fn inconsistent_groups(rows: &[BenchRow]) -> Vec<String> {
    groups(rows)
        .into_iter()
        .filter(|(_, g)| !g.iter().all(|r| r.parameter.starts_with(SWEEP_PREFIX)))
        .filter(|(_, g)| g.len() >= 2 && g.iter().any(|r| r.error > 1e-12))
        .filter(|(_, g)| {
            let work = |r: &BenchRow| r.evaluations.map(|e| e as f64).unwrap_or(r.seconds);
            let cheap = g.iter().min_by(|a, b| work(a).partial_cmp(&work(b)).unwrap()).unwrap();
            let dear = g.iter().max_by(|a, b| work(a).partial_cmp(&work(b)).unwrap()).unwrap();
            dear.error.is_nan()
                || cheap.error.is_nan()
                || dear.error > cheap.error
                || g.iter().any(|r| !r.error.is_finite())
        })
        .map(|((c, m), _)| format!("{c} / {m}"))
        .collect()
}
