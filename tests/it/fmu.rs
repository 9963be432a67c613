//! `tvdsim fmu`: the FMUs it writes, imported by FMPy (an independent FMI importer) from the
//! venv `.ci/run` makes: both validate; the vehicle FMU at 10 ms steps gives `tvdsim run`'s CSV
//! cell for cell; the driveline FMU fed the vehicle's wheel speeds gives its hub torques
//! (tests/it/fmu_check.py); the docs' yaw-rate controller example runs. The exported functions'
//! bad-input paths and the bit-for-bit comparison at full precision are the `tvdsim-fmu` crate's
//! own tests.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::{python_that_imports, tvdsim};

const SCENE: &str = "scenes/paper/actuation_ravtvd_5deg_b1.ron";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fmpy() -> Option<PathBuf> {
    python_that_imports("fmpy, numpy", "TVDSIM_REQUIRE_FMPY", "Python with FMPy")
}

/// Writes an FMU with `tvdsim fmu ARGS -o dir/name`, failing the test with its stderr.
fn export(args: &[&str], dir: &Path, name: &str) -> PathBuf {
    let out = dir.join(name);
    let mut all: Vec<&str> = args.to_vec();
    let o = out.to_str().unwrap();
    all.extend(["-o", o]);
    let r = tvdsim(&all);
    assert!(
        r.status.success(),
        "tvdsim fmu {all:?}: {}",
        String::from_utf8_lossy(&r.stderr)
    );
    out
}

fn run_python(python: &Path, args: &[&OsStr]) -> String {
    let r = Command::new(python).args(args).output().unwrap();
    assert!(
        r.status.success(),
        "{args:?}:\n{}\n{}",
        String::from_utf8_lossy(&r.stdout),
        String::from_utf8_lossy(&r.stderr)
    );
    String::from_utf8_lossy(&r.stdout).into_owned()
}

#[test]
fn fmpy_validates_both_fmus_and_the_vehicle_gives_the_runs_csv() {
    let Some(python) = fmpy() else { return };
    let dir = tempfile::tempdir().unwrap();
    let scene = root().join(SCENE);
    let car = export(&["fmu", scene.to_str().unwrap()], dir.path(), "car.fmu");
    let rav = export(&["fmu", "--driveline", "Rav-TVD"], dir.path(), "rav.fmu");
    let out = dir.path().join("run");
    let r = tvdsim(&[
        "run",
        scene.to_str().unwrap(),
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let loaded = tvdsim::scene::load_scene(&scene).unwrap();
    let maneuver = serde_json::to_string(&loaded.maneuver).unwrap();
    let csv = out.join(format!("{}.csv", loaded.name));
    let script = root().join("tests/it/fmu_check.py");
    let printed = run_python(
        &python,
        &[
            script.as_os_str(),
            car.as_os_str(),
            rav.as_os_str(),
            csv.as_os_str(),
            OsStr::new(&maneuver),
        ],
    );
    let figures: serde_json::Value = serde_json::from_str(printed.trim().lines().last().unwrap())
        .unwrap_or_else(|e| panic!("{e}: {printed}"));
    eprintln!("fmu_check.py: {figures}");
    // The scene's 10 s at 20 ms, each row a 10 ms communication point.
    assert!(
        figures["csv rows compared"].as_u64().unwrap() >= 500,
        "{figures}"
    );
}

#[test]
fn the_yaw_rate_controller_example_closes_its_loop_through_fmpy() {
    let Some(python) = fmpy() else { return };
    let dir = tempfile::tempdir().unwrap();
    let car = export(
        &[
            "fmu",
            root()
                .join("scenes/paper/actuation_ravtvd_5deg_none.ron")
                .to_str()
                .unwrap(),
        ],
        dir.path(),
        "car.fmu",
    );
    let example = root().join("examples/fmu/yaw_control.py");
    let printed = run_python(&python, &[example.as_os_str(), car.as_os_str()]);
    let last: serde_json::Value = serde_json::from_str(printed.trim().lines().last().unwrap())
        .unwrap_or_else(|e| panic!("{e}: {printed}"));
    eprintln!("yaw_control.py: {last}");
    let open = last["open_loop_error_degps"].as_f64().unwrap();
    let closed = last["closed_loop_error_degps"].as_f64().unwrap();
    // The controller brings the yaw rate nearer its reference than the passive car gets.
    assert!(closed < 0.5 * open, "{last}");
}

#[test]
fn a_missing_library_or_a_bad_driveline_is_exit_code_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.fmu");
    let r = tvdsim(&[
        "fmu",
        "--driveline",
        "OD",
        "--library",
        "/nonexistent/libtvdsim_fmu.so",
        "-o",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(
        err.contains("/nonexistent/libtvdsim_fmu.so (--library) does not exist")
            && err.contains("cargo build --release -p tvdsim-fmu"),
        "{err}"
    );
    let r = tvdsim(&["fmu", "--driveline", "XX-TVD", "-o", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--driveline XX-TVD") && err.contains("Rav-TVD"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn an_existing_fmu_file_is_kept_unless_force_is_given() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rav.fmu");
    std::fs::write(&out, b"the user's own file").unwrap();
    let args = ["fmu", "--driveline", "Rav-TVD", "-o", out.to_str().unwrap()];
    let r = tvdsim(&args);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(
        err.contains("exists already") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(std::fs::read(&out).unwrap(), b"the user's own file");
    let r = tvdsim(&[&args[..], &["--force"]].concat());
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert_eq!(
        &std::fs::read(&out).unwrap()[..2],
        b"PK",
        "a zip replaced it"
    );
}
