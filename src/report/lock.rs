//! The lock of an output directory: while a run writes there it holds an advisory lock
//! (`flock`, released by the kernel when the process ends, however it ends) on
//! [`LOCK_FILE`] in the directory, and the file holds its PID. A second run into the same
//! directory is refused with "OUTDIR is in use by process PID". A clean release empties the
//! file, so a PID found in an unlocked file is that of a run that died: the lock is taken
//! over, saying so on stderr. Nothing here is numerical.

use crate::error::{Error, Result};
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, Weak};

/// The lock file's name in an output directory (not a result).
pub const LOCK_FILE: &str = ".roughcontact.lock";

/// A held lock on an output directory; released when the last clone of its `Arc` drops.
#[derive(Debug)]
pub struct DirLock {
    file: File,
    dir: PathBuf,
}

/// Locks this process holds, by canonical directory, so that a second `OutputDir` on the same
/// directory in the same process shares the lock instead of refusing itself.
static HELD: Mutex<Vec<(PathBuf, Weak<DirLock>)>> = Mutex::new(Vec::new());

impl DirLock {
    /// Lock `dir` (which exists) for this process, or share the lock this process holds.
    pub fn acquire(dir: &Path) -> Result<Arc<DirLock>> {
        let canon = dir.canonicalize().map_err(|e| Error::io("cannot resolve output directory", dir, e))?;
        let mut held = HELD.lock().unwrap_or_else(|e| e.into_inner());
        held.retain(|(_, w)| w.strong_count() > 0);
        if let Some(l) = held.iter().find(|(p, _)| *p == canon).and_then(|(_, w)| w.upgrade()) {
            return Ok(l);
        }
        let path = canon.join(LOCK_FILE);
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| Error::io("cannot create the lock file", &path, e))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(Error::Other(format!("{} is in use by process {}", dir.display(), holder(&path))));
            }
            // A file system without locks: run unlocked rather than not at all.
            Err(TryLockError::Error(e)) if e.kind() == std::io::ErrorKind::Unsupported => {}
            Err(TryLockError::Error(e)) => return Err(Error::io("cannot lock", &path, e)),
        }
        let previous = read_pid(&mut file);
        if let Some(pid) = previous.filter(|&p| p != std::process::id()) {
            eprintln!(
                "note: taking over the lock of {} from process {pid}, which is no longer running (an interrupted run)",
                dir.display()
            );
        }
        let write = |f: &mut File| -> std::io::Result<()> {
            f.set_len(0)?;
            f.seek(SeekFrom::Start(0))?;
            writeln!(f, "{}", std::process::id())?;
            f.flush()
        };
        write(&mut file).map_err(|e| Error::io("cannot write the lock file", &path, e))?;
        let lock = Arc::new(DirLock { file, dir: canon.clone() });
        held.push((canon, Arc::downgrade(&lock)));
        Ok(lock)
    }

    /// The (canonical) directory this lock holds.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}

impl Drop for DirLock {
    /// A clean release: the file is emptied (a PID left in it marks a run that died), then
    /// closing it releases the lock.
    fn drop(&mut self) {
        let _ = self.file.set_len(0);
    }
}

/// The PID written in a lock file, if any.
fn read_pid(file: &mut File) -> Option<u32> {
    let mut s = String::new();
    file.seek(SeekFrom::Start(0)).ok()?;
    file.read_to_string(&mut s).ok()?;
    s.trim().parse().ok()
}

/// The PID of the holder of the lock at `path` ("unknown" if it has not written it yet).
fn holder(path: &Path) -> String {
    // The holder writes its PID right after taking the lock: give it a moment.
    for _ in 0..20 {
        if let Some(pid) = File::open(path).ok().and_then(|mut f| read_pid(&mut f)) {
            return pid.to_string();
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    "unknown".into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_process_shares_its_own_lock_and_releases_it_cleanly() {
        let d = tempfile::tempdir().unwrap();
        let a = DirLock::acquire(d.path()).unwrap();
        let b = DirLock::acquire(d.path()).unwrap();
        assert!(Arc::ptr_eq(&a, &b));
        let text = std::fs::read_to_string(d.path().join(LOCK_FILE)).unwrap();
        assert_eq!(text.trim(), std::process::id().to_string());
        drop((a, b));
        assert_eq!(std::fs::read_to_string(d.path().join(LOCK_FILE)).unwrap(), "");
    }

    #[test]
    fn a_lock_held_elsewhere_is_refused_with_its_pid() {
        let d = tempfile::tempdir().unwrap();
        // Another open file description holding the flock stands for another process.
        let path = d.path().join(LOCK_FILE);
        let other = File::create(&path).unwrap();
        other.try_lock().unwrap();
        std::fs::write(&path, "4242\n").unwrap();
        let e = DirLock::acquire(d.path()).unwrap_err().to_string();
        assert_eq!(e, format!("{} is in use by process 4242", d.path().display()));
    }
}
