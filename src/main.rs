//! The `roughcontact` command line. No numerics here: each subcommand parses its flags,
//! calls the library and writes outputs. Conventions shared by every subcommand:
//! `-o DIR` for outputs, `--json` for one JSON object on stdout (human text otherwise),
//! exit code 0 on success, non-zero with a one-line `error: ...` on stderr on failure;
//! 130 (SIGINT) or 143 (SIGTERM) with one line saying what was interrupted when the run is
//! stopped by a signal (its child processes are killed with it, see `roughcontact::runctl`).
//! `ROUGHCONTACT_THREADS=N` sets the number of threads (default: all cores).

mod cli;

/// The environment variable that sets the thread count.
const THREADS_VAR: &str = "ROUGHCONTACT_THREADS";

fn main() {
    // Signal handlers first: a signal that arrives while the flags are parsed is then an
    // orderly interruption too.
    if let Err(e) = setup() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
    let args = cli::parse();
    let result = cli::run(args);
    if let Some(sig) = roughcontact::runctl::interrupted() {
        roughcontact::runctl::exit_interrupted(sig);
    }
    if let Err(e) = result {
        eprintln!("error: {}", cli::error_line(&e));
        std::process::exit(1);
    }
}

/// The thread count from the environment and the signal watcher.
fn setup() -> Result<(), String> {
    if let Some(v) = std::env::var_os(THREADS_VAR) {
        let s = v.to_string_lossy();
        match s.trim().parse::<usize>() {
            Ok(n) if n >= 1 => roughcontact::runctl::set_threads(n),
            _ => return Err(format!("invalid {THREADS_VAR} = '{s}': need a whole number >= 1")),
        }
    }
    roughcontact::runctl::install_signal_handlers().map_err(|e| format!("cannot install signal handlers: {e}"))
}
