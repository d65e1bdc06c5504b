//! Work-precision measurements shared by `roughcontact bench` and the benchmarks: every
//! numerical method reports rows of (work, error) on a sample problem with a known answer.

pub mod fe;
pub mod material;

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
pub mod frc;
