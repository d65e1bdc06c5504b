//! Running an external program: locate it (`which`, or an explicit search path), run it in a
//! work dir with a timeout, in a process group of its own (so that it and everything it starts
//! are killed at the timeout or when the run is interrupted, see [`crate::runctl`]), keep its
//! stdout and stderr as log files there, and turn every failure into [`Error::External`] with
//! the command, the work dir, the status and the log tail. Nothing here is numerical.

use crate::error::{Error, Result};
use std::ffi::OsString;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// An external program and where to find it.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    /// Executable name (looked up in the search path) or a path to it.
    pub name: String,
    /// The Debian package that provides it (named in the error when it is missing).
    pub debian_package: String,
    /// Search path used instead of `$PATH` (a `:`-separated list), for tests and odd installs.
    pub search_path: Option<OsString>,
}

impl Program {
    pub fn new(name: &str, debian_package: &str) -> Program {
        Program { name: name.to_string(), debian_package: debian_package.to_string(), search_path: None }
    }

    /// The full path of the executable, or an error naming the Debian package to install.
    pub fn locate(&self) -> Result<PathBuf> {
        let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("/"));
        let found = match &self.search_path {
            Some(p) => which::which_in(&self.name, Some(p), &cwd),
            None => which::which(&self.name),
        };
        found.map_err(|_| Error::External {
            program: self.name.clone(),
            command: self.name.clone(),
            workdir: cwd,
            status: "not found".into(),
            log_tail: format!(
                "'{}' is not on the search path {:?}; install the Debian package '{}' (apt-get install {})",
                self.name,
                self.search_path.clone().or_else(|| std::env::var_os("PATH")).unwrap_or_default(),
                self.debian_package,
                self.debian_package
            ),
        })
    }
}

/// One invocation: program, arguments and extra environment.
#[derive(Debug, Clone)]
pub struct Invocation {
    pub program: Program,
    pub args: Vec<String>,
    pub env: Vec<(String, String)>,
    /// Log files are `<log_stem>.stdout.log` and `<log_stem>.stderr.log` in the work dir.
    pub log_stem: String,
    pub timeout: Duration,
}

/// What a successful run leaves behind.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub seconds: f64,
    /// Peak summed resident memory of the process and its descendants, sampled every 50 ms
    /// while it ran (bytes; a lower bound for runs shorter than that).
    pub peak_memory_bytes: Option<u64>,
    pub stdout_log: PathBuf,
    pub stderr_log: PathBuf,
}

impl Invocation {
    pub fn new(program: Program, args: &[&str], log_stem: &str, timeout: Duration) -> Invocation {
        Invocation {
            program,
            args: args.iter().map(|s| s.to_string()).collect(),
            env: Vec::new(),
            log_stem: log_stem.to_string(),
            timeout,
        }
    }

    pub fn with_env(mut self, key: &str, value: &str) -> Invocation {
        self.env.push((key.to_string(), value.to_string()));
        self
    }

    /// The command line as a shell would read it (environment first).
    pub fn command_line(&self) -> String {
        let mut parts: Vec<String> = self.env.iter().map(|(k, v)| format!("{k}={}", shell_quote(v))).collect();
        parts.push(shell_quote(&self.program.name));
        parts.extend(self.args.iter().map(|a| shell_quote(a)));
        parts.join(" ")
    }

    /// Run in `workdir`; an error unless the program exits 0 within the timeout. The program
    /// runs in its own process group, which is killed at the timeout or when the run is
    /// interrupted ([`crate::runctl`]); an interrupted work dir is marked
    /// ([`crate::runctl::INTERRUPTED_MARKER`]) and the marker is removed when the directory is
    /// used again.
    pub fn run(&self, workdir: &Path) -> Result<RunOutcome> {
        let exe = self.program.locate()?;
        let marker = workdir.join(crate::runctl::INTERRUPTED_MARKER);
        if marker.exists() {
            std::fs::remove_file(&marker).map_err(|e| Error::io("cannot remove the marker", &marker, e))?;
        }
        let stdout_log = workdir.join(format!("{}.stdout.log", self.log_stem));
        let stderr_log = workdir.join(format!("{}.stderr.log", self.log_stem));
        let out = std::fs::File::create(&stdout_log).map_err(|e| Error::io("cannot create log", &stdout_log, e))?;
        let err = std::fs::File::create(&stderr_log).map_err(|e| Error::io("cannot create log", &stderr_log, e))?;
        let mut cmd = Command::new(&exe);
        cmd.args(&self.args).current_dir(workdir).stdin(Stdio::null()).stdout(out).stderr(err);
        cmd.process_group(0);
        for (k, v) in &self.env {
            cmd.env(k, v);
        }
        if let Some(sig) = crate::runctl::interrupted() {
            return Err(self.interrupted(workdir, sig));
        }
        let start = Instant::now();
        let mut child = cmd.spawn().map_err(|e| self.failure(workdir, &format!("cannot start: {e}")))?;
        let pid = child.id();
        let _registered = crate::runctl::register_child(pid, &self.program.name, workdir);
        let mut peak: Option<u64> = None;
        let status = loop {
            match child.try_wait() {
                Ok(Some(s)) => break s,
                Ok(None) => {}
                Err(e) => return Err(self.failure(workdir, &format!("wait failed: {e}"))),
            }
            if let Some(sig) = crate::runctl::interrupted() {
                stop(&mut child);
                crate::runctl::mark_interrupted(workdir, &self.command_line());
                crate::runctl::note_killed(&self.program.name, pid, workdir);
                return Err(self.interrupted(workdir, sig));
            }
            if let Some(rss) = tree_rss_bytes(pid) {
                peak = Some(peak.map_or(rss, |p: u64| p.max(rss)));
            }
            if start.elapsed() > self.timeout {
                stop(&mut child);
                return Err(
                    self.failure(workdir, &format!("killed at the timeout of {:.1} s", self.timeout.as_secs_f64()))
                );
            }
            std::thread::sleep(Duration::from_millis(50));
        };
        let seconds = start.elapsed().as_secs_f64();
        if let Some(sig) = crate::runctl::interrupted() {
            crate::runctl::mark_interrupted(workdir, &self.command_line());
            return Err(self.interrupted(workdir, sig));
        }
        if !status.success() {
            return Err(self.failure(workdir, &status.to_string()));
        }
        Ok(RunOutcome { seconds, peak_memory_bytes: peak, stdout_log, stderr_log })
    }

    /// The error of a run stopped by the signal `sig`.
    fn interrupted(&self, workdir: &Path, sig: i32) -> Error {
        Error::Other(format!(
            "{} interrupted by {} in {}",
            self.program.name,
            crate::runctl::signal_name(sig),
            workdir.display()
        ))
    }

    /// An [`Error::External`] for this invocation with the tail of its logs.
    pub fn failure(&self, workdir: &Path, status: &str) -> Error {
        let tail = |suffix: &str| {
            let p = workdir.join(format!("{}.{suffix}.log", self.log_stem));
            std::fs::read_to_string(&p).map(|s| last_lines(&s, 20)).unwrap_or_default()
        };
        Error::External {
            program: self.program.name.clone(),
            command: self.command_line(),
            workdir: workdir.to_path_buf(),
            status: status.to_string(),
            log_tail: format!("[stderr]\n{}\n[stdout]\n{}", tail("stderr"), tail("stdout")),
        }
    }
}

/// The last `n` lines of `text`.
pub fn last_lines(text: &str, n: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

fn shell_quote(s: &str) -> String {
    if !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c)) {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// Stop a child started in its own process group, and everything it started: SIGTERM to the
/// group, up to 0.5 s to exit, then SIGKILL to the group and to every descendant found before
/// (mpirun's ranks may sit in groups of their own); the child is reaped.
fn stop(child: &mut std::process::Child) {
    let pid = child.id();
    let mut tree = process_tree(pid);
    tree.sort_unstable();
    tree.dedup();
    crate::runctl::kill_group(pid, libc::SIGTERM);
    for _ in 0..10 {
        if matches!(child.try_wait(), Ok(Some(_))) {
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    crate::runctl::kill_group(pid, libc::SIGKILL);
    for p in tree.into_iter().filter(|&p| p > 1 && p != std::process::id()) {
        // SAFETY: kill has no memory-safety preconditions; p is a positive pid of the tree.
        unsafe {
            libc::kill(p as libc::pid_t, libc::SIGKILL);
        }
    }
    let _ = child.kill();
    let _ = child.wait();
}

/// The pids of `root` and its descendants, from /proc (Linux).
fn process_tree(root: u32) -> Vec<u32> {
    let mut parent = std::collections::HashMap::new();
    if let Ok(dir) = std::fs::read_dir("/proc") {
        for entry in dir.flatten() {
            let Some(pid) = entry.file_name().to_str().and_then(|s| s.parse::<u32>().ok()) else { continue };
            let Ok(stat) = std::fs::read_to_string(format!("/proc/{pid}/stat")) else { continue };
            // Fields after the parenthesised command: state ppid ...
            let ppid = stat
                .rsplit_once(')')
                .and_then(|(_, r)| r.split_whitespace().nth(1))
                .and_then(|s| s.parse::<u32>().ok());
            if let Some(ppid) = ppid {
                parent.insert(pid, ppid);
            }
        }
    }
    let in_tree = |mut pid: u32| {
        for _ in 0..64 {
            if pid == root {
                return true;
            }
            match parent.get(&pid) {
                Some(&p) if p > 1 => pid = p,
                _ => return false,
            }
        }
        false
    };
    parent.keys().copied().filter(|&p| in_tree(p)).collect()
}

/// Summed VmRSS of the process `root` and all its descendants (mpirun's ranks included).
fn tree_rss_bytes(root: u32) -> Option<u64> {
    let mut total = 0u64;
    let mut any = false;
    for pid in process_tree(root) {
        let Ok(status) = std::fs::read_to_string(format!("/proc/{pid}/status")) else { continue };
        if let Some(kb) = status
            .lines()
            .find(|l| l.starts_with("VmRSS:"))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|s| s.parse::<u64>().ok())
        {
            total += kb * 1024;
            any = true;
        }
    }
    any.then_some(total)
}

/// Replace every `{{key}}` in `template` by its value; an error if a placeholder is left.
pub fn render(template: &str, values: &[(&str, String)]) -> Result<String> {
    let mut out = template.to_string();
    for (k, v) in values {
        out = out.replace(&format!("{{{{{k}}}}}"), v);
    }
    if let Some(pos) = out.find("{{") {
        let end = out[pos..].find("}}").map(|e| pos + e + 2).unwrap_or(out.len().min(pos + 40));
        return Err(Error::Other(format!("template placeholder {} was not filled", &out[pos..end])));
    }
    Ok(out)
}

/// Write `text` to `dir/name` atomically.
pub fn write_file(dir: &Path, name: &str, text: &str) -> Result<PathBuf> {
    let p = dir.join(name);
    crate::report::write_atomic(&p, text.as_bytes())?;
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn render_fills_placeholders_and_rejects_leftovers() {
        assert_eq!(render("a {{x}} b {{y}}", &[("x", "1".into()), ("y", "2".into())]).unwrap(), "a 1 b 2");
        let e = render("a {{x}} b {{zz}}", &[("x", "1".into())]).unwrap_err().to_string();
        assert!(e.contains("{{zz}}"), "{e}");
    }

    #[test]
    fn command_line_quotes_what_a_shell_would_split() {
        let inv = Invocation::new(Program::new("prog", "pkg"), &["-i", "a b", "x'y"], "log", Duration::from_secs(1))
            .with_env("K", "v 1");
        assert_eq!(inv.command_line(), "K='v 1' prog -i 'a b' 'x'\\''y'");
    }

    /// A work dir marked by an interrupted run is reused: the next run removes the marker.
    #[test]
    fn next_run_clears_the_interruption_marker() {
        let d = tempfile::tempdir().unwrap();
        let marker = d.path().join(crate::runctl::INTERRUPTED_MARKER);
        std::fs::write(&marker, "interrupted\n").unwrap();
        let inv = Invocation::new(Program::new("true", "coreutils"), &[], "t", Duration::from_secs(30));
        inv.run(d.path()).unwrap();
        assert!(!marker.exists());
    }

    /// At the timeout the whole process group goes, grandchildren included.
    #[test]
    fn timeout_kills_the_process_group() {
        let d = tempfile::tempdir().unwrap();
        let inv = Invocation::new(
            Program::new("sh", "dash"),
            &["-c", "sleep 60 & echo $! > child.pid; wait"],
            "t",
            Duration::from_millis(300),
        );
        let e = inv.run(d.path()).unwrap_err().to_string();
        assert!(e.contains("timeout"), "{e}");
        let pid = std::fs::read_to_string(d.path().join("child.pid")).unwrap();
        let stat = format!("/proc/{}/stat", pid.trim());
        // Killed: gone, or a zombie waiting for init to reap it (bounded wait, not a timing test).
        let dead = (0..200).any(|_| {
            let gone = std::fs::read_to_string(&stat)
                .map_or(true, |s| s.rsplit_once(')').is_some_and(|(_, r)| r.trim_start().starts_with('Z')));
            if !gone {
                std::thread::sleep(Duration::from_millis(50));
            }
            gone
        });
        assert!(dead, "child {} still running", pid.trim());
    }

    #[test]
    fn last_lines_keeps_the_tail() {
        assert_eq!(last_lines("1\n2\n3\n", 2), "2\n3");
        assert_eq!(last_lines("1", 5), "1");
    }
}
