//! `tvdsim replay verify FILE`: re-simulate headless and compare every sample bit for bit.

use super::read_replay;
use crate::cli::Exit;
use crate::cli::args::VerifyArgs;

/// `Ok` only if every segment re-simulates to exactly the recorded samples; the first divergence
/// is the failure's message.
pub(super) fn run(args: &VerifyArgs) -> Result<(), Exit> {
    let file = &args.file;
    let replay = read_replay(file)?;
    let samples: Vec<_> = crate::replay::resimulate(&replay)?
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    match crate::replay::first_divergence(&replay, &samples) {
        None => {
            println!(
                "{}: re-simulates bit for bit ({} segment(s), {} samples compared, recorded by tvdsim {})",
                file.display(),
                samples.len(),
                samples.iter().map(Vec::len).sum::<usize>(),
                replay.tool_version
            );
            Ok(())
        }
        Some(d) => Err(Exit::Failure(format!("{}: diverges: {d}", file.display()))),
    }
}
