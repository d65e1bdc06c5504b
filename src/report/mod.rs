//! Writing results: atomic file output (temp file then rename, so a failed run never leaves a
//! half-written file that looks complete), CSV tables (numbers in shortest round-trip form:
//! they parse back to the same bits) and Markdown tables; the output directory's lock
//! ([`lock`]) and the run record kept apart from the results ([`run_info`]).

pub mod lock;
pub mod run_info;

use crate::error::{Error, Result};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub use lock::{DirLock, LOCK_FILE};
pub use run_info::{RunInfo, RUN_FILE};

/// An output directory that has been created, checked to be writable and locked for this run
/// (the lock is shared by clones and released when the last one drops); or, for a shard of a
/// study, held together with the other shards ([`OutputDir::create_shard`]); or only looked
/// at ([`OutputDir::observe`]).
#[derive(Debug, Clone)]
pub struct OutputDir {
    root: PathBuf,
    _lock: Option<Arc<DirLock>>,
    /// Stored stages may be read, none computed (a merge, a status).
    reuse_only: bool,
}

impl OutputDir {
    /// Create `path` (and parents), check that a file can be written in it and lock it: an
    /// error "PATH is in use by process PID" while another run holds it. Nothing is left
    /// behind by the check.
    pub fn create(path: impl AsRef<Path>) -> Result<OutputDir> {
        let root = path.as_ref().to_path_buf();
        std::fs::create_dir_all(&root).map_err(|e| Error::io("cannot create output directory", &root, e))?;
        let probe = tempfile::NamedTempFile::new_in(&root)
            .map_err(|e| Error::io("output directory is not writable", &root, e))?;
        drop(probe);
        let lock = DirLock::acquire(&root)?;
        Ok(OutputDir { root, _lock: Some(lock), reuse_only: false })
    }

    /// [`OutputDir::create`] for shard `index` of `count` of a study: the directory is shared
    /// with the other shards, and a second process with the same index is refused.
    pub fn create_shard(path: impl AsRef<Path>, index: usize, count: usize) -> Result<OutputDir> {
        let root = path.as_ref().to_path_buf();
        std::fs::create_dir_all(&root).map_err(|e| Error::io("cannot create output directory", &root, e))?;
        let probe = tempfile::NamedTempFile::new_in(&root)
            .map_err(|e| Error::io("output directory is not writable", &root, e))?;
        drop(probe);
        let lock = DirLock::acquire_shard(&root, index, count)?;
        Ok(OutputDir { root, _lock: Some(lock), reuse_only: false })
    }

    /// An existing directory, looked at without a lock (what is stored, for a status): its
    /// stages may be read, none computed.
    pub fn observe(path: impl AsRef<Path>) -> OutputDir {
        OutputDir { root: path.as_ref().to_path_buf(), _lock: None, reuse_only: true }
    }

    /// This directory with its stored stages read and none computed (a merge of shards).
    pub fn reuse_only(mut self) -> OutputDir {
        self.reuse_only = true;
        self
    }

    /// Whether a stage missing from this directory may be computed (false: [`OutputDir::reuse_only`]).
    pub fn computes(&self) -> bool {
        !self.reuse_only
    }

    /// Check that `path` could be used as an output dir without creating anything:
    /// it either exists and is a writable directory, or its nearest existing ancestor is.
    pub fn check(path: impl AsRef<Path>) -> Result<()> {
        let p = path.as_ref();
        let mut anc = Some(p);
        while let Some(a) = anc {
            if a.exists() {
                if !a.is_dir() {
                    return Err(Error::io(
                        "output path is not a directory",
                        a,
                        std::io::Error::other("not a directory"),
                    ));
                }
                return tempfile::NamedTempFile::new_in(a)
                    .map(|_| ())
                    .map_err(|e| Error::io("output directory is not writable", p, e));
            }
            anc = a.parent().filter(|x| !x.as_os_str().is_empty());
        }
        Ok(())
    }

    pub fn path(&self) -> &Path {
        &self.root
    }

    /// Full path of a file in this directory.
    pub fn file(&self, name: &str) -> PathBuf {
        self.root.join(name)
    }

    /// Write `bytes` to `name` atomically; returns the path written.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<PathBuf> {
        let path = self.file(name);
        write_atomic(&path, bytes)?;
        Ok(path)
    }

    /// Write a CSV file from a header and rows of numbers (full precision). A non-finite
    /// number is an error naming the file, row and column, and nothing is written: a result
    /// with NaN or infinity is never written as a success.
    pub fn write_csv(&self, name: &str, header: &[&str], rows: &[Vec<f64>]) -> Result<PathBuf> {
        check_finite(name, header, rows)?;
        self.write(name, csv_string(header, rows).as_bytes())
    }
}

/// Every number of a result table `name` finite, else an error naming the first that is not.
pub fn check_finite(name: &str, header: &[&str], rows: &[Vec<f64>]) -> Result<()> {
    for (r, row) in rows.iter().enumerate() {
        if let Some((c, v)) = row.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::Numerical {
                context: format!("result {name}"),
                detail: format!(
                    "row {} column '{}' is {v}: the computation did not give a finite answer, not written",
                    r + 1,
                    header.get(c).copied().unwrap_or("?")
                ),
            });
        }
    }
    Ok(())
}

/// Write a file atomically: write a temporary file in the same directory, then rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(|e| Error::io("cannot write in", dir, e))?;
    tmp.write_all(bytes).map_err(|e| Error::io("cannot write", path, e))?;
    // Temporary files are created 0600; results are ordinary files (rw-r--r--).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = tmp.as_file().set_permissions(std::fs::Permissions::from_mode(0o644));
    }
    tmp.persist(path).map_err(|e| Error::io("cannot write", path, e.error))?;
    Ok(())
}

/// A CSV text from a header and numeric rows; numbers in shortest round-trip form (`{:e}`:
/// `str::parse::<f64>` gives back the same bits, -0.0, subnormals, ±inf and NaN included).
pub fn csv_string(header: &[&str], rows: &[Vec<f64>]) -> String {
    let mut s = header.join(",");
    s.push('\n');
    for r in rows {
        let line: Vec<String> = r.iter().map(|v| format!("{v:e}")).collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    s
}

/// A Markdown table from a header and rows of already formatted cells ('|' in a cell is escaped).
pub fn markdown_table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut s = format!("| {} |\n|{}\n", header.join(" | "), "---|".repeat(header.len()));
    for r in rows {
        let cells: Vec<String> = r.iter().map(|c| c.replace('|', "\\|")).collect();
        s.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    s
}
