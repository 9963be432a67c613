//! The `tvdsim` command line: its grammar ([`Cli`]), one module per command, and the output
//! writing they share.
//!
//! Exit codes, the same for every command:
//! - **0**: the work was done (for `check` and `replay verify`: everything held);
//! - **1**: the work could not be done or a check failed (an expectation, a replay that diverges, a
//!   scene that could not run, a file that could not be written, no display for the window);
//! - **2**: bad input: a scene or replay file that does not read, or an argument out of range. The
//!   message names the file (or the flag), the place in it, the field and what is allowed.

mod args;
mod check;
mod configs;
mod drive;
mod fmu;
mod maneuvers;
mod mcap;
mod output;
mod paper;
mod record;
mod replay;
mod run;
mod scenes;
mod sweep;
mod tire;
mod window;

use std::process::ExitCode;

pub use args::Cli;
use args::Command;

/// How a command ended when it did not succeed; the variant is the exit code (see the module
/// docs), the text is the one line printed after `error: `.
#[derive(Debug)]
pub enum Exit {
    /// Bad input (exit code 2): names the file or flag, the place, the field and what is allowed.
    Usage(String),
    /// The work could not be done, or a check failed (exit code 1).
    Failure(String),
}

impl Exit {
    /// The process exit code: 2 for [`Exit::Usage`], 1 for [`Exit::Failure`].
    pub fn code(&self) -> u8 {
        match self {
            Exit::Usage(_) => 2,
            Exit::Failure(_) => 1,
        }
    }

    /// The message, without the `error: ` prefix.
    pub fn message(&self) -> &str {
        match self {
            Exit::Usage(m) | Exit::Failure(m) => m,
        }
    }

    /// Prints `error: <message>` on stderr and gives the exit code.
    pub fn report(&self) -> ExitCode {
        eprintln!("error: {}", self.message());
        ExitCode::from(self.code())
    }
}

impl From<anyhow::Error> for Exit {
    fn from(e: anyhow::Error) -> Self {
        Exit::Failure(crate::files::error_chain(&*e))
    }
}

/// Runs the parsed command line; no command means `tvdsim drive` with its defaults.
pub fn run(cli: Cli) -> Result<(), Exit> {
    match cli.command {
        None => drive::run(&args::DriveArgs::default()),
        Some(Command::Drive(a)) => drive::run(&a),
        Some(Command::Configs(a)) => configs::run(&a),
        Some(Command::Run(a)) => run::run(&a),
        Some(Command::Replay(a)) => replay::run(&a),
        Some(Command::Check(a)) => check::run(&a),
        Some(Command::Paper(a)) => paper::run(&a),
        Some(Command::Tire(a)) => tire::run(&a),
        Some(Command::Sweep(a)) => sweep::run(&a),
        Some(Command::Maneuvers(a)) => maneuvers::run(&a),
        Some(Command::Fmu(a)) => fmu::run(&a),
    }
}
