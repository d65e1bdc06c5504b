//! The `roughcontact` command line. No numerics here: each subcommand parses its flags,
//! calls the library and writes outputs. Conventions shared by every subcommand:
//! `-o DIR` for outputs, `--json` for one JSON object on stdout (human text otherwise),
//! exit code 0 on success, non-zero with a one-line `error: ...` on stderr on failure.

mod cli;

fn main() {
    let args = cli::parse();
    if let Err(e) = cli::run(args) {
        eprintln!("error: {}", cli::error_line(&e));
        std::process::exit(1);
    }
}
