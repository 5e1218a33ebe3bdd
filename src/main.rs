//! The `wheelrail` command-line tool. See `wheelrail --help` and README.md.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    cli::main()
}
