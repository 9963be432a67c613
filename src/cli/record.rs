//! `tvdsim run SCENE --record FILE`: one scene run and recorded; the run's outputs as `run`
//! writes them, and the replay file, which never replaces an existing one.

use std::path::Path;

use super::Exit;
use super::args::RunArgs;
use super::output::{format_summary, json_line, write_run_outputs};
use super::scenes::load_scenes;

/// Records `args.scenes` (exactly one) into `file`; both refusals (more scenes, an existing file)
/// come before anything runs.
pub(super) fn run(args: &RunArgs, file: &Path) -> Result<(), Exit> {
    let [path] = args.scenes.as_slice() else {
        return Err(Exit::Usage(format!(
            "--record {}: records exactly one scene ({} given)",
            file.display(),
            args.scenes.len()
        )));
    };
    if file.exists() {
        return Err(Exit::Usage(format!(
            "--record {}: the file exists already; a recording is never overwritten",
            file.display()
        )));
    }
    let scene = load_scenes(std::slice::from_ref(path))?.remove(0);
    let (result, replay) = crate::replay::record_scene(&scene)?;
    write_run_outputs(&result, &args.out)?;
    replay
        .write_new(file)
        .map_err(|e| Exit::Failure(e.to_string()))?;
    if args.json {
        println!("{}", json_line(&result.summary)?);
    } else if !args.quiet {
        print!("{}", format_summary(&result.summary));
        let seg = &replay.segments[0];
        eprintln!(
            "recorded {} ({} command changes, {} samples)",
            file.display(),
            seg.commands.len(),
            seg.samples.len()
        );
    }
    Ok(())
}
