//! The lock of an output directory: while a run writes there it holds an advisory lock
//! (`flock`, released by the kernel when the process ends, however it ends) on
//! [`LOCK_FILE`] in the directory, and the file holds its PID. A second run into the same
//! directory is refused with "OUTDIR is in use by process PID". A clean release empties the
//! file, so a PID found in an unlocked file is that of a run that died: the lock is taken
//! over, saying so on stderr. Nothing here is numerical.
//!
//! The shards of a study ([`DirLock::acquire_shard`]) share the directory: each holds the
//! lock file *shared* (so that a whole run, which holds it exclusively, is refused while any
//! shard runs, and no shard starts while a whole run holds it) and its own claim
//! `.roughcontact.shard-I.lock` exclusively, holding "PID I/N". A second process with the same
//! shard index is refused; a claim left by a process that died is taken over with a note; a
//! shard of a different split (another N) is refused while a claim of the first is held.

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
    /// A shard's own claim (the lock file is then held shared).
    claim: Option<File>,
    /// "I/N" of a shard.
    split: Option<String>,
}

/// The claim file of shard `index` in a directory.
pub fn claim_file(index: usize) -> String {
    format!(".roughcontact.shard-{index}.lock")
}

/// A shard's claim found in a directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Claim {
    pub index: usize,
    /// N of "I/N" (0 when the file holds none).
    pub count: usize,
    /// The PID written in the claim (None: released cleanly).
    pub pid: Option<u32>,
    /// Whether a process holds it now.
    pub live: bool,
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
                let shards: Vec<String> = claims(&canon)
                    .into_iter()
                    .filter(|c| c.live)
                    .map(|c| {
                        format!(
                            "{}/{} (process {})",
                            c.index,
                            c.count,
                            c.pid.map_or("unknown".into(), |p| p.to_string())
                        )
                    })
                    .collect();
                if !shards.is_empty() {
                    return Err(Error::Other(format!(
                        "{} is in use by shard(s) {}: wait for them to finish",
                        dir.display(),
                        shards.join(", ")
                    )));
                }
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
        let lock = Arc::new(DirLock { file, dir: canon.clone(), claim: None, split: None });
        held.push((canon, Arc::downgrade(&lock)));
        Ok(lock)
    }

    /// Hold `dir` (which exists) as shard `index` of `count`: the lock file shared with the
    /// other shards, the shard's claim exclusively (see the module doc).
    pub fn acquire_shard(dir: &Path, index: usize, count: usize) -> Result<Arc<DirLock>> {
        let canon = dir.canonicalize().map_err(|e| Error::io("cannot resolve output directory", dir, e))?;
        let path = canon.join(LOCK_FILE);
        let open = |p: &Path| OpenOptions::new().read(true).write(true).create(true).truncate(false).open(p);
        let file = open(&path).map_err(|e| Error::io("cannot create the lock file", &path, e))?;
        match file.try_lock_shared() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(Error::Other(format!(
                    "{} is in use by process {} (a whole run, not a shard)",
                    dir.display(),
                    holder(&path)
                )));
            }
            Err(TryLockError::Error(e)) if e.kind() == std::io::ErrorKind::Unsupported => {}
            Err(TryLockError::Error(e)) => return Err(Error::io("cannot lock", &path, e)),
        }
        if let Some(other) = claims(&canon).into_iter().find(|c| c.live && c.count != count) {
            return Err(Error::Other(format!(
                "{} is being computed as {} shards (shard {}/{} is held by process {}): --shard {index}/{count} is another split",
                dir.display(),
                other.count,
                other.index,
                other.count,
                other.pid.map_or("unknown".into(), |p| p.to_string())
            )));
        }
        let claim_path = canon.join(claim_file(index));
        let mut claim = open(&claim_path).map_err(|e| Error::io("cannot create the shard claim", &claim_path, e))?;
        match claim.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(Error::Other(format!(
                    "shard {index}/{count} of {} is already being computed by process {}",
                    dir.display(),
                    holder(&claim_path)
                )));
            }
            Err(TryLockError::Error(e)) if e.kind() == std::io::ErrorKind::Unsupported => {}
            Err(TryLockError::Error(e)) => return Err(Error::io("cannot lock", &claim_path, e)),
        }
        if let Some(pid) = read_pid(&mut claim).filter(|&p| p != std::process::id()) {
            eprintln!(
                "note: taking over the claim of shard {index}/{count} of {} from process {pid}, which is no longer running (an interrupted shard)",
                dir.display()
            );
        }
        let write = |f: &mut File| -> std::io::Result<()> {
            f.set_len(0)?;
            f.seek(SeekFrom::Start(0))?;
            writeln!(f, "{} {index}/{count}", std::process::id())?;
            f.flush()
        };
        write(&mut claim).map_err(|e| Error::io("cannot write the shard claim", &claim_path, e))?;
        Ok(Arc::new(DirLock { file, dir: canon, claim: Some(claim), split: Some(format!("{index}/{count}")) }))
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
        match &mut self.claim {
            // A clean release keeps the split ("- I/N") and drops the PID.
            Some(claim) => {
                let _ = claim.set_len(0).and_then(|_| claim.seek(SeekFrom::Start(0))).and_then(|_| {
                    let text = self.split.clone().unwrap_or_default();
                    claim.write_all(format!("- {text}\n").as_bytes())
                });
            }
            None => {
                let _ = self.file.set_len(0);
            }
        }
    }
}

/// The first word of a lock file or claim, if any.
fn read_text(file: &mut File) -> Option<String> {
    let mut s = String::new();
    file.seek(SeekFrom::Start(0)).ok()?;
    file.read_to_string(&mut s).ok()?;
    Some(s)
}

/// The PID written in a lock file or claim, if any.
fn read_pid(file: &mut File) -> Option<u32> {
    read_text(file)?.split_whitespace().next()?.parse().ok()
}

/// The shard claims in `dir` (by index), and whether a process holds each now.
pub fn claims(dir: &Path) -> Vec<Claim> {
    let Ok(entries) = std::fs::read_dir(dir) else { return vec![] };
    let mut out: Vec<Claim> = entries
        .filter_map(|e| {
            let e = e.ok()?;
            let name = e.file_name().into_string().ok()?;
            let index: usize = name.strip_prefix(".roughcontact.shard-")?.strip_suffix(".lock")?.parse().ok()?;
            let mut f = File::open(e.path()).ok()?;
            let text = read_text(&mut f).unwrap_or_default();
            let mut words = text.split_whitespace();
            let pid = words.next().and_then(|w| w.parse().ok());
            let count = words.next().and_then(|w| w.split('/').nth(1)?.parse().ok()).unwrap_or(0);
            // Held by someone iff it cannot be locked here (taken and let go at once).
            let live = match f.try_lock() {
                Ok(()) => {
                    let _ = f.unlock();
                    false
                }
                Err(_) => true,
            };
            Some(Claim { index, count, pid, live })
        })
        .collect();
    out.sort_by_key(|c| c.index);
    out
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

    /// Shards share a directory, each index once; a whole run is refused while one holds it,
    /// naming the shard; a claim with the PID of a process gone is taken over; a released
    /// claim keeps its split and no PID.
    #[test]
    fn shards_share_a_directory_each_index_once() {
        let d = tempfile::tempdir().unwrap();
        let canon = d.path().canonicalize().unwrap();
        let a = DirLock::acquire_shard(d.path(), 0, 2).unwrap();
        let b = DirLock::acquire_shard(d.path(), 1, 2).unwrap();
        let pid = std::process::id();
        let e = DirLock::acquire_shard(d.path(), 1, 2).unwrap_err().to_string();
        assert_eq!(e, format!("shard 1/2 of {} is already being computed by process {pid}", canon.display()));
        let e = DirLock::acquire_shard(d.path(), 2, 3).unwrap_err().to_string();
        assert!(e.contains("is being computed as 2 shards"), "{e}");
        let e = DirLock::acquire(d.path()).unwrap_err().to_string();
        assert!(e.contains(&format!("in use by shard(s) 0/2 (process {pid}), 1/2 (process {pid})")), "{e}");
        drop(b);
        let live: Vec<(usize, usize, Option<u32>, bool)> =
            claims(d.path()).iter().map(|c| (c.index, c.count, c.pid, c.live)).collect();
        assert_eq!(live, vec![(0, 2, Some(pid), true), (1, 2, None, false)]);
        drop(a);
        std::fs::write(d.path().join(claim_file(0)), "4242 0/2\n").unwrap();
        let again = DirLock::acquire_shard(d.path(), 0, 2).unwrap();
        let text = std::fs::read_to_string(d.path().join(claim_file(0))).unwrap();
        assert_eq!(text, format!("{pid} 0/2\n"));
        drop(again);
        assert!(DirLock::acquire(d.path()).is_ok(), "no shard holds it any more");
    }
}
