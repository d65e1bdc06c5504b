//! Running a solve from Python: on its own thread, inside a thread pool built for this call
//! (so that a process forked after a solve starts with no pool to deadlock on), with the GIL
//! released. The calling thread waits, runs the optional progress callback and checks for
//! signals every 50 ms: on Ctrl-C it asks the library to stop ([`runctl::request_interrupt`]:
//! the BEM's CG polls it, the process runner terminates its child's process group) and raises
//! `KeyboardInterrupt`.

use crate::errors::{to_py, SolverError};
use pyo3::prelude::*;
use roughcontact::{runctl, Error, Result};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::Duration;

enum Msg<T> {
    Progress(usize, usize),
    Done(Result<T>),
}

/// How a solve reports progress: `report(done, total)`.
pub type Report<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// Run `job` as described in the module doc; `progress(done, total)` is called from the
/// calling thread with the GIL held.
pub fn solve<T: Send + 'static>(
    py: Python<'_>,
    progress: Option<Py<PyAny>>,
    job: impl FnOnce(Report<'_>) -> Result<T> + Send + 'static,
) -> PyResult<T> {
    let (tx, rx) = mpsc::channel::<Msg<T>>();
    let threads = runctl::threads();
    std::thread::Builder::new()
        .name("roughcontact-solve".into())
        .spawn(move || {
            let ptx = tx.clone();
            let report = move |done: usize, total: usize| {
                let _ = ptx.send(Msg::Progress(done, total));
            };
            let out = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
                Ok(pool) => pool.install(|| {
                    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| job(&report))).unwrap_or_else(|p| {
                        let what = p
                            .downcast_ref::<String>()
                            .cloned()
                            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                            .unwrap_or_default();
                        Err(Error::Other(format!("internal error (panic): {what}")))
                    })
                }),
                Err(e) => Err(Error::Other(format!("cannot start a pool of {threads} threads: {e}"))),
            };
            let _ = tx.send(Msg::Done(out));
        })
        .map_err(|e| SolverError::new_err(format!("cannot start the solve thread: {e}")))?;
    let waited: PyResult<Result<T>> = py.detach(|| loop {
        match rx.recv_timeout(Duration::from_millis(50)) {
            Ok(Msg::Done(r)) => return Ok(r),
            Ok(Msg::Progress(done, total)) => {
                if let Some(cb) = &progress {
                    if let Err(e) = Python::attach(|py| cb.call1(py, (done, total)).map(|_| ())) {
                        stop(rx);
                        return Err(e);
                    }
                }
            }
            Err(RecvTimeoutError::Timeout) => {
                if let Err(e) = Python::attach(|py| py.check_signals()) {
                    stop(rx);
                    return Err(e);
                }
            }
            Err(RecvTimeoutError::Disconnected) => {
                return Err(SolverError::new_err("the solve thread ended without a result"));
            }
        }
    });
    waited?.map_err(to_py)
}

/// Ask the running job to stop and wait for it up to 0.8 s; if it has not stopped by then,
/// a reaper thread waits for it and lifts the interruption after.
fn stop<T: Send + 'static>(rx: Receiver<Msg<T>>) {
    runctl::request_interrupt(libc_sigint());
    let deadline = std::time::Instant::now() + Duration::from_millis(800);
    loop {
        let left = deadline.saturating_duration_since(std::time::Instant::now());
        match rx.recv_timeout(left) {
            Ok(Msg::Progress(..)) => continue,
            Ok(Msg::Done(_)) | Err(RecvTimeoutError::Disconnected) => break,
            Err(RecvTimeoutError::Timeout) => {
                let _ = std::thread::Builder::new().name("roughcontact-reaper".into()).spawn(move || {
                    while let Ok(Msg::Progress(..)) = rx.recv() {}
                    runctl::clear_interrupt();
                });
                return;
            }
        }
    }
    runctl::clear_interrupt();
}

/// SIGINT's number (2 on every POSIX system).
fn libc_sigint() -> i32 {
    2
}
