//! The `tvdsim` command line: parse, dispatch, map errors to exit codes.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use tvdsim::cli::{self, Exit};

#[derive(Parser)]
#[command(
    name = "tvdsim",
    version,
    about = "Torque vectoring driveline simulator"
)]
struct Args {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum ReplayAction {
    /// Re-simulate headless and compare with the recorded samples; exit 0 only if identical.
    Verify { file: PathBuf },
    /// Re-simulate and write the same CSV columns as `tvdsim run`.
    Export {
        file: PathBuf,
        #[arg(long)]
        csv: PathBuf,
    },
}

#[derive(Subcommand)]
enum Command {
    /// The twelve Ravigneaux connection arrangements (paper Table 1), analysed from the lever.
    Configs {
        /// Ring / large-sun ratio i_sl (must satisfy i_ss > i_sl > 1).
        #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
        i_sl: f64,
        /// Ring / small-sun ratio i_ss.
        #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
        i_ss: f64,
        /// Print a JSON array instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Run scenes headless and write their CSV time series and JSON summaries.
    Run {
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
        /// Folder for `<scene>.csv` and `<scene>.json`.
        #[arg(long, default_value = "out/run")]
        out: PathBuf,
        /// Print one JSON summary per scene on stdout.
        #[arg(long)]
        json: bool,
        /// No progress bars or file notes.
        #[arg(long)]
        quiet: bool,
        /// Record the run (one scene) to this replay file; an existing file is never replaced.
        #[arg(long)]
        record: Option<PathBuf>,
    },
    /// Recorded runs: play one in the window (`tvdsim replay FILE`), verify that it re-simulates
    /// bit for bit, or export it to CSV.
    #[command(args_conflicts_with_subcommands = true)]
    Replay {
        #[command(subcommand)]
        action: Option<ReplayAction>,
        /// The replay to play in the window, with a timeline.
        file: Option<PathBuf>,
        /// Save a PNG of the window at scene time --after, then exit.
        #[arg(long)]
        screenshot: Option<PathBuf>,
        /// Timeline time (s) of the screenshot.
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        after: f64,
        /// Start playback this many seconds into the timeline.
        #[arg(long, default_value_t = 0.0)]
        at: f64,
    },
    /// Run scenes and check their expectations; exit code 0 only if all hold.
    Check {
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
        /// Write JUnit XML here.
        #[arg(long)]
        junit: Option<PathBuf>,
        #[arg(long)]
        quiet: bool,
    },
    /// Open the simulator window on a scene (the default: the Rav-TVD on the pad, keyboard driving).
    Drive {
        scene: Option<PathBuf>,
        /// Save a PNG of the window at scene time --after, then exit.
        #[arg(long)]
        screenshot: Option<PathBuf>,
        /// Scene time (s, 0 = end of the launch) of the screenshot.
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        after: f64,
        /// Record the drive from the start into this file (saved when recording stops or the
        /// window closes; an existing file is never replaced).
        #[arg(long)]
        record: Option<PathBuf>,
    },
    /// Reproduce the reference paper's studies.
    Paper {
        /// Run only this study (repeatable); see --list.
        #[arg(long = "study")]
        studies: Vec<String>,
        /// List the studies and exit.
        #[arg(long)]
        list: bool,
        /// Print one JSON object keyed by study.
        #[arg(long)]
        json: bool,
        /// Folder for CSV and PNG outputs.
        #[arg(long, default_value = "out/paper")]
        out: PathBuf,
    },
}

fn main() -> ExitCode {
    let args = Args::parse();
    let result = match args.command {
        None => cli::drive(None, None, 0.0, None),
        Some(Command::Drive {
            scene,
            screenshot,
            after,
            record,
        }) => cli::drive(scene.as_deref(), screenshot, after, record),
        Some(Command::Configs { i_sl, i_ss, json }) => cli::configs(i_sl, i_ss, json),
        Some(Command::Run {
            scenes,
            out,
            json,
            quiet,
            record: Some(file),
        }) => cli::record(&scenes, &file, &out, json, quiet),
        Some(Command::Run {
            scenes,
            out,
            json,
            quiet,
            record: None,
        }) => cli::run(&scenes, &out, json, quiet),
        Some(Command::Replay {
            action: Some(ReplayAction::Verify { file }),
            ..
        }) => cli::replay_verify(&file),
        Some(Command::Replay {
            action: Some(ReplayAction::Export { file, csv }),
            ..
        }) => cli::replay_export(&file, &csv),
        Some(Command::Replay {
            action: None,
            file: Some(file),
            screenshot,
            after,
            at,
        }) => cli::replay_window(&file, screenshot, after, at),
        Some(Command::Replay {
            action: None,
            file: None,
            ..
        }) => Err(Exit::Usage(
            "replay: give a FILE to play, or `verify FILE`, or `export FILE --csv OUT`".to_string(),
        )),
        Some(Command::Check {
            scenes,
            junit,
            quiet,
        }) => cli::check(&scenes, junit.as_deref(), quiet),
        Some(Command::Paper {
            studies,
            list,
            json,
            out,
        }) => cli::paper(&studies, list, json, &out),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.message());
            finish(&e)
        }
    }
}

fn finish(e: &Exit) -> ExitCode {
    ExitCode::from(e.code() as u8)
}
