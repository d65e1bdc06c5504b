//! Writing to stdout without panicking: a closed pipe (`| head`) ends the program quietly
//! (exit 0, as the reader asked for no more), any other failure (a full disk under
//! `> /dev/full`) ends it with an `error:` line and exit code 1.

use std::io::{ErrorKind, Write};

/// Write `text` to stdout and flush it; on failure exit as described in the module doc.
pub fn stdout(text: &str) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        exit_on(e);
    }
}

fn exit_on(e: std::io::Error) -> ! {
    if e.kind() == ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    eprintln!("error: cannot write to standard output: {e}");
    std::process::exit(1);
}
