//! Run control, shared by every layer: the number of threads a run may use, and what happens
//! when the run is interrupted by SIGINT or SIGTERM.
//!
//! Threads: [`set_threads`] fixes the count for the surface synthesis and faer's sparse
//! Cholesky (1: sequential); 0 means all cores. The binary takes it from `ROUGHCONTACT_THREADS`.
//!
//! Interruption: [`install_signal_handlers`] starts a watcher thread. On SIGINT/SIGTERM it
//! records the signal ([`interrupted`]), terminates the process group of every registered
//! child ([`register_child`]: gmsh, the solvers, mpirun and its ranks run in their own group),
//! writes the marker file [`INTERRUPTED_MARKER`] into each child's work dir, gives the main
//! thread a moment to stop in order (the process runner and the stage cache check
//! [`interrupted`] and store nothing), then prints one line saying what was interrupted and
//! exits with 128 + signal (130 for SIGINT, 143 for SIGTERM). Nothing here is numerical.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicI32, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Duration;

/// The file written into an external program's work dir when the run was interrupted while
/// the program ran: what is in that directory is not a result.
pub const INTERRUPTED_MARKER: &str = "INTERRUPTED";

static THREADS: AtomicUsize = AtomicUsize::new(0);
static SIGNAL: AtomicI32 = AtomicI32::new(0);
static REPORTED: AtomicBool = AtomicBool::new(false);
static ACTIVITY: Mutex<Vec<String>> = Mutex::new(Vec::new());
static CHILDREN: Mutex<Vec<Child>> = Mutex::new(Vec::new());
static KILLED: Mutex<Vec<String>> = Mutex::new(Vec::new());
/// What was running when the signal came (the main thread unwinds its activities before it
/// reports).
static DURING: Mutex<Option<String>> = Mutex::new(None);

/// Use `n` threads (0: all cores) in the surface synthesis and the sparse factorisation.
pub fn set_threads(n: usize) {
    THREADS.store(n, Ordering::Relaxed);
    let par = match n {
        0 => faer::Par::rayon(0),
        1 => faer::Par::Seq,
        n => faer::Par::rayon(n),
    };
    faer::set_global_parallelism(par);
}

/// The number of threads to use (at least 1).
pub fn threads() -> usize {
    match THREADS.load(Ordering::Relaxed) {
        0 => std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        n => n,
    }
}

/// The signal that interrupted the run, if one did.
pub fn interrupted() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// Mark the run interrupted by `sig` without a signal (a library caller's Ctrl-C, e.g. the
/// Python binding's): every [`interrupted`] poll sees it, the process runner terminates its
/// child's group, the numerical loops that poll return [`crate::error::Error::Interrupted`]. Nothing
/// exits; [`clear_interrupt`] ends it.
pub fn request_interrupt(sig: i32) {
    SIGNAL.store(sig, Ordering::SeqCst);
}

/// Forget an interruption of [`request_interrupt`], so that the next run goes on.
pub fn clear_interrupt() {
    SIGNAL.store(0, Ordering::SeqCst);
}

/// `Err(Error::Interrupted)` naming `during` when the run was interrupted, else `Ok`. The
/// numerical loops poll this between iterations (one atomic load).
pub fn check(during: &str) -> crate::error::Result<()> {
    match interrupted() {
        None => Ok(()),
        Some(signal) => Err(crate::error::Error::Interrupted { signal, during: during.to_string() }),
    }
}

/// "SIGINT", "SIGTERM" or "signal N".
pub use crate::error::signal_name;

/// While the returned guard lives, `label` (e.g. "stage static D2.4-r0") is what an
/// interruption message says was running.
pub fn activity(label: impl Into<String>) -> ActivityGuard {
    let mut a = ACTIVITY.lock().unwrap_or_else(|e| e.into_inner());
    a.push(label.into());
    ActivityGuard { depth: a.len() }
}

/// See [`activity`].
pub struct ActivityGuard {
    depth: usize,
}

impl Drop for ActivityGuard {
    fn drop(&mut self) {
        let mut a = ACTIVITY.lock().unwrap_or_else(|e| e.into_inner());
        a.truncate(self.depth.saturating_sub(1));
    }
}

struct Child {
    id: u64,
    pgid: i32,
    what: String,
    workdir: PathBuf,
}

/// Register a running child whose process group is `pgid` (its own pid, started with
/// `process_group(0)`), so that an interruption terminates the group and marks `workdir`.
/// Deregistered when the guard drops (after the child has been reaped).
pub fn register_child(pgid: u32, what: &str, workdir: &Path) -> ChildGuard {
    static NEXT: AtomicUsize = AtomicUsize::new(1);
    let id = NEXT.fetch_add(1, Ordering::Relaxed) as u64;
    let child = Child { id, pgid: pgid as i32, what: what.to_string(), workdir: workdir.to_path_buf() };
    CHILDREN.lock().unwrap_or_else(|e| e.into_inner()).push(child);
    ChildGuard { id }
}

/// See [`register_child`].
pub struct ChildGuard {
    id: u64,
}

impl Drop for ChildGuard {
    fn drop(&mut self) {
        CHILDREN.lock().unwrap_or_else(|e| e.into_inner()).retain(|c| c.id != self.id);
    }
}

/// Send `sig` to the process group `pgid` (never to group 0 or 1, i.e. never to our own).
pub fn kill_group(pgid: u32, sig: i32) {
    let own = unsafe { libc::getpgrp() };
    if pgid > 1 && pgid as i32 != own {
        // SAFETY: killpg has no memory-safety preconditions.
        unsafe {
            libc::killpg(pgid as libc::pid_t, sig);
        }
    }
}

/// Write the interruption marker into `workdir` (best effort: the directory may be gone).
pub fn mark_interrupted(workdir: &Path, what: &str) {
    let sig = interrupted().map_or("an interruption".to_string(), signal_name);
    let text = format!(
        "{what} was interrupted by {sig} (roughcontact process {}); nothing here is a result\n",
        std::process::id()
    );
    let _ = std::fs::write(workdir.join(INTERRUPTED_MARKER), text);
}

/// Note that the child `what` (process group `pgid`) was killed for the interruption message.
pub fn note_killed(what: &str, pgid: u32, workdir: &Path) {
    let line =
        format!("killed {what} (process group {pgid}; work dir {} marked {INTERRUPTED_MARKER})", workdir.display());
    let mut k = KILLED.lock().unwrap_or_else(|e| e.into_inner());
    if !k.contains(&line) {
        k.push(line);
    }
}

/// The one line printed when the run is interrupted: what was running and what was killed.
pub fn interruption_message(sig: i32) -> String {
    let during = DURING.lock().unwrap_or_else(|e| e.into_inner()).clone();
    let act = during.unwrap_or_else(current_activity);
    let killed = KILLED.lock().unwrap_or_else(|e| e.into_inner()).join("; ");
    let mut s = format!("interrupted by {}", signal_name(sig));
    if !act.is_empty() {
        s.push_str(&format!(" during {act} (not stored; the next run recomputes it)"));
    }
    if !killed.is_empty() {
        s.push_str(&format!("; {killed}"));
    }
    s
}

fn current_activity() -> String {
    ACTIVITY.lock().unwrap_or_else(|e| e.into_inner()).join(" / ")
}

/// Print the interruption line once and exit with 128 + signal. A second caller (the main
/// thread and the watcher may both get here) waits for the first one's exit.
pub fn exit_interrupted(sig: i32) -> ! {
    if REPORTED.swap(true, Ordering::SeqCst) {
        loop {
            std::thread::sleep(Duration::from_secs(1));
        }
    }
    terminate_children(libc::SIGKILL);
    // Not eprintln!: that panics when stderr is gone (a closed pipe, the usual case when the
    // run was stopped with its pipeline), which would end the watcher thread and leave the
    // run going.
    let _ = writeln!(std::io::stderr(), "error: {}", interruption_message(sig));
    std::process::exit(128 + sig)
}

/// Signal every registered child group, marking its work dir.
fn terminate_children(sig: i32) {
    let children = CHILDREN.lock().unwrap_or_else(|e| e.into_inner());
    for c in children.iter() {
        mark_interrupted(&c.workdir, &c.what);
        note_killed(&c.what, c.pgid as u32, &c.workdir);
        kill_group(c.pgid as u32, sig);
    }
}

fn children_running() -> bool {
    !CHILDREN.lock().unwrap_or_else(|e| e.into_inner()).is_empty()
}

/// Start the watcher thread for SIGINT and SIGTERM (see the module doc). Call once, from the
/// binary's `main`.
pub fn install_signal_handlers() -> std::io::Result<()> {
    let mut signals = signal_hook::iterator::Signals::new([libc::SIGINT, libc::SIGTERM])?;
    std::thread::Builder::new().name("roughcontact-signals".into()).spawn(move || {
        if let Some(sig) = signals.forever().next() {
            *DURING.lock().unwrap_or_else(|e| e.into_inner()) = Some(current_activity());
            SIGNAL.store(sig, Ordering::SeqCst);
            terminate_children(libc::SIGTERM);
            // The process runner polls every 50 ms: let it reap its child and return, and the
            // main thread stop in order; then stop regardless (a numerical stage does not poll).
            for _ in 0..40 {
                if !children_running() {
                    break;
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            std::thread::sleep(Duration::from_millis(200));
            exit_interrupted(sig);
        }
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn message_names_the_signal_activity_and_killed_children() {
        let _a = activity("stage static D2.4-r0");
        note_killed("ccx", 4321, Path::new("/tmp/w"));
        let m = interruption_message(libc::SIGTERM);
        assert!(m.starts_with("interrupted by SIGTERM during stage static D2.4-r0"), "{m}");
        assert!(m.contains("killed ccx (process group 4321"), "{m}");
        assert_eq!(signal_name(libc::SIGINT), "SIGINT");
    }
}
