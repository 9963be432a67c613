//! What the end-to-end tests share: the `tvdsim` binary this package builds.

use std::process::{Command, Output};

/// A command that runs the `tvdsim` binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tvdsim"))
}

/// Runs `tvdsim ARGS` in the repository's root and waits for it.
pub fn tvdsim(args: &[&str]) -> Output {
    bin().args(args).output().expect("run tvdsim")
}
