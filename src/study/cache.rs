//! Resumable stages: a stage's result is stored as JSON together with a hash of everything it
//! was computed from (its inputs and the crate version); when the stored hash matches, the
//! stored result is returned instead of recomputing. Hash: 64-bit FNV-1a of the inputs'
//! canonical JSON (Fowler, Noll & Vo; not cryptographic: it detects changes, not tampering).

use crate::error::{Error, Result};
use crate::report::OutputDir;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// 64-bit FNV-1a of `bytes`, as 16 hex digits.
pub fn fnv1a(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The hash of a stage's inputs.
pub fn input_hash(stage: &str, inputs: &impl Serialize) -> String {
    let json = serde_json::to_string(&(stage, env!("CARGO_PKG_VERSION"), inputs)).expect("stage inputs serialise");
    fnv1a(json.as_bytes())
}

#[derive(Serialize, Deserialize)]
struct Stored<T> {
    stage: String,
    input_hash: String,
    value: T,
}

/// Whether a stage was computed or taken from the store.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Computed,
    Reused,
}

/// Return the stored value of `stage` at `file` (relative to `out`) if its input hash matches
/// `inputs`, else compute it, store it atomically and return it.
pub fn cached<T: Serialize + DeserializeOwned>(
    out: &OutputDir,
    file: &str,
    stage: &str,
    inputs: &impl Serialize,
    compute: impl FnOnce() -> Result<T>,
) -> Result<(T, Outcome)> {
    let hash = input_hash(stage, inputs);
    let path = out.file(file);
    if let Ok(text) = std::fs::read_to_string(&path) {
        if let Ok(s) = serde_json::from_str::<Stored<T>>(&text) {
            if s.input_hash == hash && s.stage == stage {
                return Ok((s.value, Outcome::Reused));
            }
        }
    }
    let value = compute()?;
    let stored = Stored { stage: stage.to_string(), input_hash: hash, value };
    let json =
        serde_json::to_string(&stored).map_err(|detail| Error::Serialise { what: format!("stage {stage}"), detail })?;
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(|e| Error::io("cannot create directory", parent, e))?;
    }
    out.write(file, json.as_bytes())?;
    Ok((stored.value, Outcome::Computed))
}
