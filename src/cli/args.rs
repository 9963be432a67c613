//! The command line's grammar: one clap struct per command, so each command's function takes its
//! own arguments whole (adding a flag touches the struct and the one function that reads it).
//!
//! The `///` comments on the commands and on the fields are the `--help` text, word for word; the
//! structs and the fields that have no help line carry `//` comments instead, because clap turns a
//! doc comment into help text.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// `tvdsim [COMMAND]`: the whole command line, parsed.
#[derive(Parser, Debug)]
#[command(
    name = "tvdsim",
    version,
    about = "Torque vectoring driveline simulator",
    long_about = None
)]
pub struct Cli {
    // The command; none opens the window on the test pad, as `tvdsim drive` does.
    #[command(subcommand)]
    pub(crate) command: Option<Command>,
}

/// The commands; each variant's doc comment is its line in `tvdsim --help`.
#[derive(Subcommand, Debug)]
pub(crate) enum Command {
    /// The twelve Ravigneaux connection arrangements (paper Table 1), analysed from the lever.
    Configs(ConfigsArgs),
    /// Run scenes headless and write their CSV time series and JSON summaries.
    Run(RunArgs),
    /// Recorded runs: play one in the window (`tvdsim replay FILE`), verify that it re-simulates
    /// bit for bit, or export it to CSV.
    Replay(ReplayArgs),
    /// Run scenes and check their expectations; exit code 0 only if all hold.
    Check(CheckArgs),
    /// Open the simulator window on a scene (the default: the Rav-TVD on the pad, keyboard driving).
    Drive(DriveArgs),
    /// Reproduce the reference paper's studies.
    Paper(PaperArgs),
    /// A tire's characteristic curves (Fy, Fx, friction ellipse, cornering stiffness) as PNG
    /// and CSV: the built-in tire, or a .tir file.
    Tire(TireArgs),
    /// A design sweep: a plan's points on all cores or in shards on a cluster, merged into one
    /// results.csv; `merge` and `plot`.
    Sweep(SweepArgs),
    /// The standard maneuvers (ISO 4138, ISO 7401, FMVSS 126, ISO 3888-2) for every driveline,
    /// passive and with the yaw-rate controller, on dry and wet: tables, CSVs, PNGs, --json.
    Maneuvers(ManeuversArgs),
    /// Export an FMI 2.0 Co-Simulation FMU: the vehicle of a scene (`tvdsim fmu SCENE -o car.fmu`),
    /// or a driveline on its own (`tvdsim fmu --driveline Rav-TVD -o rav.fmu`).
    Fmu(FmuArgs),
}

// `tvdsim fmu`: what to export, where, and the library to put in it.
#[derive(Args, Debug)]
pub(crate) struct FmuArgs {
    /// The scene whose vehicle the FMU is (its tire file goes in too).
    #[arg(required_unless_present = "driveline", conflicts_with = "driveline")]
    pub(crate) scene: Option<PathBuf>,
    /// A driveline FMU instead: SA, OD, SPC-TVD, STC-TVD or Rav-TVD, or a RON file holding a
    /// scene's `driveline:` value such as `(kind: Rav-TVD, config: 2)`.
    #[arg(long)]
    pub(crate) driveline: Option<String>,
    /// The FMU file to write (an existing file is refused unless --force).
    #[arg(short, long)]
    pub(crate) out: PathBuf,
    /// Replace an existing FMU file at --out.
    #[arg(long)]
    pub(crate) force: bool,
    /// The FMU library to pack (default: $TVDSIM_FMU_LIBRARY, else the newer of
    /// libtvdsim_fmu.so beside this executable and deps/libtvdsim_fmu.so there, where
    /// `cargo build --release -p tvdsim-fmu` and `cargo test --workspace` put it).
    #[arg(long)]
    pub(crate) library: Option<PathBuf>,
}

// `tvdsim maneuvers`: which maneuvers, drivelines and surface, and where the files go.
#[derive(Args, Debug)]
pub(crate) struct ManeuversArgs {
    /// Only this maneuver: steady_circle, step_steer, sine_with_dwell, double_lane_change.
    #[arg(long)]
    pub(crate) maneuver: Option<String>,
    /// Only this driveline: SA, OD, SPC-TVD, STC-TVD, Rav-TVD.
    #[arg(long)]
    pub(crate) driveline: Option<String>,
    /// Only this surface (dry, wet, snow, ice, split_mu) instead of each maneuver's own set.
    #[arg(long)]
    pub(crate) surface: Option<String>,
    /// The car: a preset of `vehicles/` (bmw_320i, ...) or a vehicle file's path (default: the
    /// paper's car).
    #[arg(long)]
    pub(crate) vehicle: Option<String>,
    /// Print the JSON array of results instead of the tables.
    #[arg(long)]
    pub(crate) json: bool,
    /// Folder for the per-run CSVs and the PNG plots.
    #[arg(long, default_value = "out/maneuvers")]
    pub(crate) out: PathBuf,
}

// `tvdsim configs`: the ratios to analyse the twelve arrangements at.
#[derive(Args, Debug)]
pub(crate) struct ConfigsArgs {
    /// Ring / large-sun ratio i_sl (must satisfy i_ss > i_sl > 1).
    #[arg(long, default_value_t = 1.5, allow_negative_numbers = true)]
    pub(crate) i_sl: f64,
    /// Ring / small-sun ratio i_ss.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub(crate) i_ss: f64,
    /// Print a JSON array instead of the table.
    #[arg(long)]
    pub(crate) json: bool,
}

// `tvdsim run`: the scenes and where their outputs go.
#[derive(Args, Debug)]
pub(crate) struct RunArgs {
    // The scene files to run, on all cores.
    #[arg(required = true)]
    pub(crate) scenes: Vec<PathBuf>,
    /// Folder for `<scene>.csv` and `<scene>.json`.
    #[arg(long, default_value = "out/run")]
    pub(crate) out: PathBuf,
    /// Print one JSON summary per scene on stdout.
    #[arg(long)]
    pub(crate) json: bool,
    /// No progress bars or file notes.
    #[arg(long)]
    pub(crate) quiet: bool,
    /// Record the run (one scene) to this replay file; an existing file is never replaced.
    #[arg(long)]
    pub(crate) record: Option<PathBuf>,
    /// Also write the run (one scene) as MCAP for Foxglove, Lichtblick or Rerun: frames, a 3-D
    /// scene, every CSV quantity on plot topics; an existing file is never replaced.
    #[arg(long, conflicts_with = "record")]
    pub(crate) mcap: Option<PathBuf>,
}

// `tvdsim replay`: a subcommand, or a file to play in the window.
#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub(crate) struct ReplayArgs {
    // `verify` or `export`; none plays [`PlayArgs::file`] in the window.
    #[command(subcommand)]
    pub(crate) action: Option<ReplayAction>,
    // What to play when there is no subcommand.
    #[command(flatten)]
    pub(crate) play: PlayArgs,
}

/// The subcommands of `tvdsim replay`.
#[derive(Subcommand, Debug)]
pub(crate) enum ReplayAction {
    /// Re-simulate headless and compare with the recorded samples; exit 0 only if identical.
    Verify(VerifyArgs),
    /// Re-simulate and write the same CSV columns as `tvdsim run`.
    Export(ExportArgs),
    /// Re-simulate with this build's physics and write a new replay with the same scenes and
    /// commands and new samples (for a recording made before a deliberate physics change); the
    /// original is kept, an existing --out never replaced.
    Upgrade(UpgradeArgs),
}

// `tvdsim replay FILE`: playback in the window.
#[derive(Args, Debug, Default)]
pub(crate) struct PlayArgs {
    /// The replay to play in the window, with a timeline.
    pub(crate) file: Option<PathBuf>,
    /// Save a PNG of the window at scene time --after, then exit.
    #[arg(long)]
    pub(crate) screenshot: Option<PathBuf>,
    /// Timeline time (s) of the screenshot.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub(crate) after: f64,
    /// Start playback this many seconds into the timeline.
    #[arg(long, default_value_t = 0.0)]
    pub(crate) at: f64,
    /// Graphics quality: low, medium, high, or auto (low on a software renderer such as
    /// llvmpipe, high on a GPU); G cycles it in the window.
    #[arg(long, default_value = "auto", value_name = "LEVEL")]
    pub(crate) quality: crate::window_options::QualityRequest,
    /// The window's size in pixels, WIDTHxHEIGHT (default: fitted to the screen).
    #[arg(long, value_name = "WxH")]
    pub(crate) size: Option<crate::window_options::WindowSize>,
}

// `tvdsim replay verify FILE`.
#[derive(Args, Debug)]
pub(crate) struct VerifyArgs {
    // The replay file to re-simulate.
    pub(crate) file: PathBuf,
}

// `tvdsim replay upgrade FILE --out NEW.tvdr`.
#[derive(Args, Debug)]
pub(crate) struct UpgradeArgs {
    // The replay to re-simulate.
    pub(crate) file: PathBuf,
    /// The new replay file (must not exist).
    #[arg(long)]
    pub(crate) out: PathBuf,
}

// `tvdsim replay export FILE --csv OUT --mcap OUT.mcap` (one of them at least).
#[derive(Args, Debug)]
#[command(group(clap::ArgGroup::new("outputs").required(true).multiple(true).args(["csv", "mcap"])))]
pub(crate) struct ExportArgs {
    // The replay file to re-simulate.
    pub(crate) file: PathBuf,
    // The CSV of the first segment; later segments get `-segN` before the extension.
    #[arg(long)]
    pub(crate) csv: Option<PathBuf>,
    // The MCAP file of the first segment (later ones `-segN`, as the CSV); an existing file is
    // never replaced.
    #[arg(long)]
    pub(crate) mcap: Option<PathBuf>,
}

// `tvdsim check`: the scenes and where the JUnit report goes.
#[derive(Args, Debug)]
pub(crate) struct CheckArgs {
    // The scene files to run and check, on all cores.
    #[arg(required = true)]
    pub(crate) scenes: Vec<PathBuf>,
    /// Write JUnit XML here.
    #[arg(long)]
    pub(crate) junit: Option<PathBuf>,
    // No progress bars.
    #[arg(long)]
    pub(crate) quiet: bool,
}

// `tvdsim drive` (and `tvdsim` alone, with these defaults).
#[derive(Args, Debug, Default)]
pub(crate) struct DriveArgs {
    // The scene to drive; none puts the Rav-TVD on the test pad.
    pub(crate) scene: Option<PathBuf>,
    /// Save a PNG of the window at scene time --after, then exit.
    #[arg(long)]
    pub(crate) screenshot: Option<PathBuf>,
    /// Scene time (s, 0 = end of the launch) of the screenshot.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub(crate) after: f64,
    /// Record the drive from the start into this file (saved when recording stops or the
    /// window closes; an existing file is never replaced).
    #[arg(long)]
    pub(crate) record: Option<PathBuf>,
    /// Graphics quality: low, medium, high, or auto (low on a software renderer such as
    /// llvmpipe, high on a GPU); G cycles it in the window.
    #[arg(long, default_value = "auto", value_name = "LEVEL")]
    pub(crate) quality: crate::window_options::QualityRequest,
    /// The window's size in pixels, WIDTHxHEIGHT (default: fitted to the screen).
    #[arg(long, value_name = "WxH")]
    pub(crate) size: Option<crate::window_options::WindowSize>,
}

// `tvdsim paper`: which studies, and where their files go.
#[derive(Args, Debug)]
pub(crate) struct PaperArgs {
    /// Run only this study (repeatable); see --list.
    #[arg(long = "study")]
    pub(crate) studies: Vec<String>,
    /// List the studies and exit.
    #[arg(long)]
    pub(crate) list: bool,
    /// Print one JSON object keyed by study.
    #[arg(long)]
    pub(crate) json: bool,
    /// Folder for CSV and PNG outputs.
    #[arg(long, default_value = "out/paper")]
    pub(crate) out: PathBuf,
}

// `tvdsim tire`: which tire, at which loads, and where its files go.
#[derive(Args, Debug)]
pub(crate) struct TireArgs {
    /// An MF-Tyre property file (.tir); none shows the built-in 205/60R15 with the scaling
    /// factors a scene without a tire file uses.
    #[arg(conflicts_with = "scene")]
    pub(crate) file: Option<PathBuf>,
    /// Show the tire a scene puts on its car instead: its file (or the built-in set) with the
    /// scene's `tire.scaling` applied (and `cornering_stiffness_scale`, the old form), as the run
    /// uses it; the output names the factors applied.
    #[arg(long)]
    pub(crate) scene: Option<PathBuf>,
    /// With `--scene`: the axle whose tire to show, `front` (default) or `rear` (they differ
    /// where the scene gives `tire.front` or `tire.rear`).
    #[arg(long, requires = "scene")]
    pub(crate) axle: Option<crate::vehicle::Axle>,
    /// A wheel load in newtons (repeatable); default 0.5, 1, 1.5 and 2 times FNOMIN.
    #[arg(long = "load", allow_negative_numbers = true)]
    pub(crate) loads: Vec<f64>,
    /// Print one JSON object with the curves instead of the table.
    #[arg(long)]
    pub(crate) json: bool,
    /// Folder for the CSV and PNG files (default out/tire/<tire name>); files there with the
    /// same names are replaced, and named as replaced.
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
}

// `tvdsim sweep`: a subcommand (merge, plot), or a plan to run.
#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub(crate) struct SweepArgs {
    // A subcommand, or none to run a plan.
    #[command(subcommand)]
    pub(crate) action: Option<SweepAction>,
    // What to run when there is no subcommand.
    #[command(flatten)]
    pub(crate) run: SweepRunArgs,
}

/// The subcommands of `tvdsim sweep`.
#[derive(Subcommand, Debug)]
pub(crate) enum SweepAction {
    /// Merges sharded sweep folders into one results.csv; exit 1 (naming them) if a point is
    /// missing or there twice.
    Merge(SweepMergeArgs),
    /// A line plot (one swept parameter) or heatmap (two) of a results column, as PNG.
    Plot(SweepPlotArgs),
}

// `tvdsim sweep PLAN`: which plan, where to, which shard.
#[derive(Args, Debug)]
pub(crate) struct SweepRunArgs {
    /// The plan file (`*.sweep.ron`).
    pub(crate) plan: Option<PathBuf>,
    /// The sweep folder (default out/sweep/<plan name>).
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Print one JSON object about the sweep at the end instead of the text lines.
    #[arg(long)]
    pub(crate) json: bool,
    /// Print the expanded points, one a line, and run nothing.
    #[arg(long)]
    pub(crate) list: bool,
    /// Run only shard K of N (0-based: the points whose index is K modulo N); default from
    /// SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT (minus SLURM_ARRAY_TASK_MIN) or
    /// JOB_COMPLETION_INDEX with --shards.
    #[arg(long)]
    pub(crate) shard: Option<String>,
    /// How many shards a Kubernetes Indexed Job runs (its completions), for JOB_COMPLETION_INDEX.
    #[arg(long)]
    pub(crate) shards: Option<usize>,
    /// Finish a sweep in the folder: run only the points it does not hold yet.
    #[arg(long)]
    pub(crate) resume: bool,
}

// `tvdsim sweep merge DIR...`
#[derive(Args, Debug)]
pub(crate) struct SweepMergeArgs {
    /// The sweep folders (the shards' --out; one shared folder is fine too).
    #[arg(required = true)]
    pub(crate) dirs: Vec<PathBuf>,
    /// Where results.csv goes (default the first folder).
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
}

// `tvdsim sweep plot DIR --x P [--y P] --value C`
#[derive(Args, Debug)]
pub(crate) struct SweepPlotArgs {
    /// The sweep folder holding results.csv.
    pub(crate) dir: PathBuf,
    /// The swept parameter on the x axis (its scene path, as in results.csv).
    #[arg(long)]
    pub(crate) x: String,
    /// A second swept parameter: a heatmap over x and y.
    #[arg(long)]
    pub(crate) y: Option<String>,
    /// The results column to plot.
    #[arg(long)]
    pub(crate) value: String,
    /// Only the rows whose COLUMN reads VALUE (repeatable), e.g. `--only scene=NAME` for one
    /// block of a plan.
    #[arg(long = "only", value_name = "COLUMN=VALUE")]
    pub(crate) only: Vec<String>,
    /// The PNG to write (default DIR/<value>-over-<x>[-<y>].png, every character but letters,
    /// digits, `-` and `_` made `_`; replaced if there).
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_grammar_is_consistent() {
        // clap checks conflicting names, bad defaults and the like only when asked
        Cli::command().debug_assert();
    }

    #[test]
    fn no_command_and_an_empty_drive_mean_the_same_drive() {
        let Cli { command: None } = Cli::parse_from(["tvdsim"]) else {
            panic!("no command expected");
        };
        let Some(Command::Drive(d)) = Cli::parse_from(["tvdsim", "drive"]).command else {
            panic!("drive expected");
        };
        let default = DriveArgs::default();
        assert_eq!(
            (d.scene, d.screenshot, d.after, d.record, d.quality, d.size),
            (
                default.scene,
                default.screenshot,
                default.after,
                default.record,
                default.quality,
                default.size
            )
        );
    }
}
