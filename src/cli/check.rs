//! `tvdsim check`: scenes run and their expectations checked, one PASS/FAIL/ERROR line each, and
//! optionally a JUnit report.

use super::Exit;
use super::args::CheckArgs;
use super::output::write_atomic;
use super::scenes::{load_scenes, run_all};
use crate::check::{self as expect, SuiteCase, junit_xml};

/// `Ok` only if every expectation of every scene holds (a scene that cannot run counts as failed).
pub(super) fn run(args: &CheckArgs) -> Result<(), Exit> {
    let scenes = load_scenes(&args.scenes)?;
    let results = run_all(scenes, args.quiet);
    let mut cases = Vec::new();
    let mut all_ok = true;
    for (path, r) in args.scenes.iter().zip(results) {
        match r {
            Ok(r) => {
                let checks = expect::check(&r.scene.expect, &r.summary);
                for c in &checks {
                    all_ok &= c.passed;
                    println!(
                        "{} {}: {}: {}",
                        if c.passed { "PASS" } else { "FAIL" },
                        r.summary.scene,
                        c.name,
                        c.detail
                    );
                }
                if checks.is_empty() {
                    println!("PASS {}: ran (no expectations)", r.summary.scene);
                }
                cases.push(SuiteCase {
                    scene: r.summary.scene.clone(),
                    file: path.display().to_string(),
                    results: checks,
                    time_s: r.summary.wall_time_s,
                    error: None,
                });
            }
            Err(e) => {
                all_ok = false;
                println!(
                    "ERROR {}: {}",
                    path.display(),
                    crate::files::error_chain(&*e)
                );
                cases.push(SuiteCase {
                    scene: path.display().to_string(),
                    file: path.display().to_string(),
                    results: vec![],
                    time_s: 0.0,
                    error: Some(crate::files::error_chain(&*e)),
                });
            }
        }
    }
    if let Some(j) = &args.junit {
        let xml = junit_xml(&cases);
        write_atomic(j, |out| out.write_all(xml.as_bytes()))?;
    }
    if all_ok {
        Ok(())
    } else {
        Err(Exit::Failure("some expectations did not hold".to_string()))
    }
}
