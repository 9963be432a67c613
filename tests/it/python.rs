//! The Python package's own tests (`python/tests`, pytest), run with the interpreter in
//! `TVDSIM_PYTHON`: a virtual environment into which `.ci/run` installs the package from this tree
//! (`pip install ./python`) with pytest and gymnasium. The tests compare the package with this
//! build's `tvdsim` binary, handed to them in `TVDSIM_BIN`. Without such an interpreter the test
//! says it skipped, unless `TVDSIM_REQUIRE_PYTHON_PACKAGE=1` (set by `.ci/run`), where it fails.

use std::path::PathBuf;
use std::process::Command;

use crate::common::python_that_imports;

/// The interpreter that imports the `tvdsim` package and pytest, or `None`.
fn package_python() -> Option<PathBuf> {
    python_that_imports(
        "tvdsim, pytest",
        "TVDSIM_REQUIRE_PYTHON_PACKAGE",
        "Python package (`pip install ./python`)",
    )
}

#[test]
fn the_python_package_passes_its_own_tests() {
    let Some(python) = package_python() else {
        return;
    };
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new(&python)
        .current_dir(root)
        .args([
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            "python/tests",
        ])
        .env("TVDSIM_BIN", env!("CARGO_BIN_EXE_tvdsim"))
        .env("TVDSIM_REQUIRE_BIN", "1")
        .output()
        .expect("run pytest");
    let stdout = String::from_utf8_lossy(&out.stdout);
    // pytest's summary line, kept in the cargo output so a reader sees what ran.
    eprintln!("{stdout}");
    assert!(
        out.status.success(),
        "pytest failed ({}):\n{stdout}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains(" passed"), "pytest ran no test:\n{stdout}");
}
