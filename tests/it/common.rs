//! What the end-to-end tests share: the `tvdsim` binary this package builds.

use std::path::PathBuf;
use std::process::{Command, Output};

/// A command that runs the `tvdsim` binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tvdsim"))
}

/// Runs `tvdsim ARGS` in the repository's root and waits for it.
pub fn tvdsim(args: &[&str]) -> Output {
    bin().args(args).output().expect("run tvdsim")
}

/// The interpreter in `TVDSIM_PYTHON` if it imports `modules` (a Python import list), else `None`
/// after saying why the test skipped; where the environment variable `required` is `1` (as
/// `.ci/run` sets it) a missing interpreter or module fails the test instead. `what` names what
/// the test needs, for the messages.
pub fn python_that_imports(modules: &str, required: &str, what: &str) -> Option<PathBuf> {
    let python = std::env::var_os("TVDSIM_PYTHON").map(PathBuf::from);
    let why = match &python {
        None => "TVDSIM_PYTHON is not set".to_string(),
        Some(p) => match Command::new(p)
            .args(["-c", &format!("import {modules}")])
            .output()
        {
            Ok(o) if o.status.success() => return Some(p.clone()),
            Ok(o) => format!(
                "{} cannot import {modules}: {}",
                p.display(),
                String::from_utf8_lossy(&o.stderr)
            ),
            Err(e) => format!("{}: {e}", p.display()),
        },
    };
    let is_required = std::env::var(required).is_ok_and(|v| v == "1");
    assert!(!is_required, "{required}=1 but no {what}: {why}");
    eprintln!("skipped: no {what} ({why}); .ci/run makes one");
    None
}
