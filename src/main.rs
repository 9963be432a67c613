//! The `tvdsim` binary: parse the command line, run it, exit with its code (see [`tvdsim::cli`]).

use std::process::ExitCode;

use clap::Parser;
use tvdsim::cli::{self, Cli};

fn main() -> ExitCode {
    match cli::run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => e.report(),
    }
}
