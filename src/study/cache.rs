//! Resumable stages: a stage's result is stored as JSON together with a hash of everything it
//! was computed from (its inputs and the crate version); when the stored hash matches, the
//! stored result is returned instead of recomputing. Hash: 64-bit FNV-1a of the inputs'
//! canonical JSON (Fowler, Noll & Vo; not cryptographic: it detects changes, not tampering).
//!
//! Reproducibility: numbers are written in shortest round-trip form and read back correctly
//! rounded (serde_json's `float_roundtrip`), so a stored stage is bit-exact; and a freshly
//! computed stage is returned as read back from its own JSON, so that a resumed run and a
//! fresh run continue from the same bits even for values JSON cannot carry (NaN, which
//! serde_json writes as null: such a stage is not stored). A stage interrupted by a signal
//! ([`crate::runctl`]) is not stored.
//!
//! Many writers: the shards of a study store into one directory at once. A stage is written to
//! a temporary file beside it and renamed into place, so a reader (another shard, the merge)
//! sees the whole stage or none, and a process killed mid-stage leaves only an unnamed
//! temporary file. A directory opened to reuse only ([`OutputDir::reuse_only`]: the merge)
//! computes nothing: a missing stage is an error naming it.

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
    if !out.computes() {
        return Err(Error::NotFound { what: "stored stage", name: file.to_string() });
    }
    let value = {
        let _running = crate::runctl::activity(format!("stage {stage} ({file})"));
        compute()?
    };
    if let Some(sig) = crate::runctl::interrupted() {
        return Err(Error::Other(format!(
            "stage {stage} ({file}) interrupted by {}: not stored",
            crate::runctl::signal_name(sig)
        )));
    }
    let stored = Stored { stage: stage.to_string(), input_hash: hash, value };
    let json =
        serde_json::to_string(&stored).map_err(|detail| Error::Serialise { what: format!("stage {stage}"), detail })?;
    let Ok(back) = serde_json::from_str::<Stored<T>>(&json) else {
        return Ok((stored.value, Outcome::Computed));
    };
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(|e| Error::io("cannot create directory", parent, e))?;
    }
    out.write(file, json.as_bytes())?;
    Ok((back.value, Outcome::Computed))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stored stage comes back bit for bit, and the fresh value is the one read back.
    #[test]
    fn stored_floats_come_back_bit_exact() {
        let d = tempfile::tempdir().unwrap();
        let out = OutputDir::create(d.path()).unwrap();
        let v = vec![2.5000000000000005e-3, 0.23224314058748327, 5e-324, -0.0, f64::MAX, f64::MIN_POSITIVE];
        let (a, o) = cached(&out, "s.json", "t", &1, || Ok(v.clone())).unwrap();
        assert_eq!(o, Outcome::Computed);
        let (b, o) = cached(&out, "s.json", "t", &1, || -> Result<Vec<f64>> { panic!("recomputed") }).unwrap();
        assert_eq!(o, Outcome::Reused);
        let bits = |x: &[f64]| x.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&v));
        assert_eq!(bits(&b), bits(&v));
    }

    /// NaN cannot be stored in JSON: the stage is returned but not stored.
    #[test]
    fn a_value_json_cannot_carry_is_not_stored() {
        let d = tempfile::tempdir().unwrap();
        let out = OutputDir::create(d.path()).unwrap();
        let (a, _) = cached(&out, "n.json", "t", &1, || Ok(f64::NAN)).unwrap();
        assert!(a.is_nan());
        assert!(!out.file("n.json").exists());
    }
}
