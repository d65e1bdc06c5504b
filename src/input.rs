//! Reading an input file a user names, within the memory limit of the run: only a regular
//! file is read (a directory, FIFO, socket or device is refused with the reason, before it is
//! opened, so that a FIFO cannot block and `/dev/zero` cannot fill the memory), its size is
//! compared with the limit before anything is allocated, and it is read through a reader that
//! stops at the limit (a file that grows while it is read is refused too).
//!
//! The limit is the process's memory limit ([`crate::budget::memory_limit`], `--max-memory`).

use crate::budget;
use crate::error::{Error, Result};
use std::io::Read;
use std::path::Path;

/// What `path` is when it is not a regular file ("a directory", "a FIFO", ...), or None for a
/// regular file (symbolic links followed). A path that does not exist is an I/O error.
pub fn not_regular(path: &Path, action: &'static str) -> Result<Option<&'static str>> {
    use std::os::unix::fs::FileTypeExt;
    let meta = std::fs::metadata(path).map_err(|e| Error::io(action, path, e))?;
    let t = meta.file_type();
    Ok(if t.is_file() {
        None
    } else if t.is_dir() {
        Some("a directory")
    } else if t.is_fifo() {
        Some("a FIFO (named pipe)")
    } else if t.is_socket() {
        Some("a socket")
    } else if t.is_char_device() || t.is_block_device() {
        Some("a device")
    } else {
        Some("not a file")
    })
}

/// Refuse `path` unless it is a regular file: "PATH: not a regular file (a FIFO ...)".
pub fn require_regular(path: &Path, action: &'static str) -> Result<()> {
    match not_regular(path, action)? {
        None => Ok(()),
        Some(what) => Err(Error::bad_file(path, format!("not a regular file ({what}): only a regular file is read"))),
    }
}

/// The refusal of a file or part of one that would need `needed` bytes with a limit of `limit`.
pub fn too_large(path: &Path, what: &str, needed: f64, limit: f64) -> Error {
    Error::bad_file(
        path,
        format!(
            "{what} would need {}, more than the memory limit of {} (raise it with --max-memory)",
            budget::bytes(needed),
            budget::bytes(limit)
        ),
    )
}

/// The bytes of the regular file `path`, refused beyond `limit` bytes.
pub fn read_within(path: &Path, action: &'static str, limit: f64) -> Result<Vec<u8>> {
    require_regular(path, action)?;
    let len = std::fs::metadata(path).map_err(|e| Error::io(action, path, e))?.len();
    if len as f64 > limit {
        return Err(too_large(path, &format!("the file ({len} bytes)"), len as f64, limit));
    }
    let f = std::fs::File::open(path).map_err(|e| Error::io(action, path, e))?;
    let mut out = Vec::with_capacity(len as usize);
    // One byte more than the limit: a file that grew past it is seen.
    let cap = limit.min(u64::MAX as f64 / 2.0) as u64;
    f.take(cap.saturating_add(1)).read_to_end(&mut out).map_err(|e| Error::io(action, path, e))?;
    if out.len() as f64 > limit {
        return Err(too_large(path, "the file (it grew while being read)", out.len() as f64, limit));
    }
    Ok(out)
}

/// [`read_within`] at the process's memory limit.
pub fn read(path: &Path, action: &'static str) -> Result<Vec<u8>> {
    read_within(path, action, budget::memory_limit())
}

/// The text of the regular file `path` (UTF-8), at the process's memory limit, held in memory
/// `expansion` times over by its parser (a number of text becomes a few f64): the file's size
/// times `expansion` is compared with the limit.
pub fn read_text(path: &Path, action: &'static str, expansion: f64) -> Result<String> {
    let limit = budget::memory_limit() / expansion.max(1.0);
    let bytes = read_within(path, action, limit)?;
    String::from_utf8(bytes).map_err(|e| Error::bad_file(path, format!("not UTF-8 text: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_regular_files_within_the_limit_are_read() {
        let d = tempfile::tempdir().unwrap();
        let e = read_within(d.path(), "cannot read", 1e6).unwrap_err().to_string();
        assert!(e.contains("not a regular file (a directory)"), "{e}");
        let e = read_within(Path::new("/dev/zero"), "cannot read", 1e6).unwrap_err().to_string();
        assert!(e.contains("not a regular file (a device)"), "{e}");
        let f = d.path().join("a.txt");
        std::fs::write(&f, vec![b'1'; 1000]).unwrap();
        assert_eq!(read_within(&f, "cannot read", 1000.0).unwrap().len(), 1000);
        let e = read_within(&f, "cannot read", 999.0).unwrap_err().to_string();
        assert!(e.contains("more than the memory limit") && e.contains("--max-memory"), "{e}");
        let e = read_within(&d.path().join("none"), "cannot read", 1e6).unwrap_err().to_string();
        assert!(e.contains("No such file"), "{e}");
    }
}
