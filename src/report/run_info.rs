//! `run.json`: what a run was and what it cost (command line, crate version, host, start
//! time, wall seconds, peak memory, thread count), kept apart from the results so that two
//! runs' result files can be diffed and hashed: everything that changes from run to run
//! without the inputs changing goes here, never into a result file. Nothing here is numerical.

use super::OutputDir;
use crate::error::Result;
use serde::Serialize;
use std::path::PathBuf;
use std::time::{Instant, SystemTime, UNIX_EPOCH};

/// The file name of the run record in an output directory.
pub const RUN_FILE: &str = "run.json";

/// The run record, started when the command starts; fields are added as the run goes.
#[derive(Debug, Clone)]
pub struct RunInfo {
    started_unix: f64,
    start: Instant,
    fields: serde_json::Map<String, serde_json::Value>,
}

impl Default for RunInfo {
    fn default() -> RunInfo {
        RunInfo::start()
    }
}

impl RunInfo {
    /// A record starting now.
    pub fn start() -> RunInfo {
        let started_unix = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64());
        RunInfo { started_unix, start: Instant::now(), fields: serde_json::Map::new() }
    }

    /// Add or replace one field (e.g. "solve_seconds", "peak_memory_bytes").
    pub fn set(&mut self, key: &str, value: impl Serialize) -> &mut RunInfo {
        let v = serde_json::to_value(value).unwrap_or(serde_json::Value::Null);
        self.fields.insert(key.to_string(), v);
        self
    }

    /// The record as JSON: the standard fields, then the added ones.
    pub fn to_json(&self) -> serde_json::Value {
        let mut m = serde_json::Map::new();
        m.insert("command".into(), std::env::args().collect::<Vec<_>>().into());
        m.insert("version".into(), env!("CARGO_PKG_VERSION").into());
        m.insert("host".into(), hostname().into());
        m.insert("pid".into(), std::process::id().into());
        m.insert("threads".into(), crate::runctl::threads().into());
        m.insert("started_unix".into(), self.started_unix.into());
        m.insert("seconds".into(), self.start.elapsed().as_secs_f64().into());
        for (k, v) in &self.fields {
            m.insert(k.clone(), v.clone());
        }
        serde_json::Value::Object(m)
    }

    /// Write `run.json` in `out` (atomically).
    pub fn write(&self, out: &OutputDir) -> Result<PathBuf> {
        let text = serde_json::to_string_pretty(&self.to_json()).expect("run record serialises");
        out.write(RUN_FILE, text.as_bytes())
    }
}

/// The host name (from the kernel), or "" when it cannot be read.
fn hostname() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname").map(|s| s.trim().to_string()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn record_has_the_standard_and_added_fields() {
        let mut r = RunInfo::start();
        r.set("solve_seconds", 1.5).set("peak_memory_bytes", Some(10u64));
        let v = r.to_json();
        for k in ["command", "version", "host", "threads", "started_unix", "seconds"] {
            assert!(v.get(k).is_some(), "{k}");
        }
        assert_eq!(v["solve_seconds"], 1.5);
        assert_eq!(v["peak_memory_bytes"], 10);
    }
}
