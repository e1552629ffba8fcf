//! The `graspless` command-line tool. See `graspless --help` and the README.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    cli::run()
}
