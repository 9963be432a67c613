//! `tvdsim sweep`: a plan's points on all cores (or one shard of them) into a sweep folder,
//! `merge` of sharded folders into one results.csv, and `plot` of a results column.

use std::path::{Path, PathBuf};

use super::Exit;
use super::args::{SweepAction, SweepArgs, SweepMergeArgs, SweepPlotArgs, SweepRunArgs};
use super::output::json_line;
use crate::sweep::{
    PlanRecord, ResultRow, Shard, SweepDir, SweepPlan, coverage, index_ranges, load_plan, run_shard,
};

/// Dispatches to the subcommand, or runs the plan.
pub(super) fn run(args: &SweepArgs) -> Result<(), Exit> {
    match &args.action {
        Some(SweepAction::Merge(a)) => merge(a),
        Some(SweepAction::Plot(a)) => plot(a),
        None => run_plan(&args.run),
    }
}

/// A plan file read, or its error (bad input: exit 2 with file:line:column).
fn read_plan(plan_file: &Path) -> Result<SweepPlan, Exit> {
    load_plan(plan_file).map_err(|e| Exit::Usage(e.to_string()))
}

/// Prints each point of the plan as it is built (index, hash, values), holding one at a time.
fn list(plan: &SweepPlan) -> Result<(), Exit> {
    use std::io::Write;
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let broken = |e: std::io::Error| Exit::Failure(format!("standard output: {e}"));
    for p in plan.stream() {
        let p = p.map_err(|e| Exit::Usage(e.to_string()))?;
        write!(out, "{} {}", p.index, p.hash).map_err(broken)?;
        for (k, v) in &p.values {
            write!(out, " {k}={v}").map_err(broken)?;
        }
        writeln!(out).map_err(broken)?;
    }
    out.flush().map_err(broken)
}

/// This process's shard: `--shard`, else the cluster's job index, else the whole sweep.
fn shard_of(args: &SweepRunArgs) -> Result<Shard, Exit> {
    if let Some(s) = &args.shard {
        return Shard::parse(s).map_err(Exit::Usage);
    }
    Shard::from_env(|k| std::env::var(k).ok(), args.shards)
        .map(|s| s.unwrap_or(Shard::ALL))
        .map_err(Exit::Usage)
}

fn run_plan(args: &SweepRunArgs) -> Result<(), Exit> {
    let Some(plan_file) = &args.plan else {
        return Err(Exit::Usage(
            "tvdsim sweep: name a plan file (tvdsim sweep PLAN.sweep.ron), or merge / plot".into(),
        ));
    };
    let plan = read_plan(plan_file)?;
    if args.list {
        return list(&plan);
    }
    // Two passes over the points, each building one scene at a time: the record first (every
    // point's index, hash and values, which plan.json holds before anything runs), then the runs.
    let record = PlanRecord::from_stream(plan_file, plan.parameter_paths(), plan.stream())
        .map_err(|e| Exit::Usage(e.to_string()))?;
    let shard = shard_of(args)?;
    let out = args.out.clone().unwrap_or_else(|| default_out(plan_file));
    let dir = SweepDir::new(&out);
    if dir.has_results_of(shard) && !args.resume {
        return Err(Exit::Usage(format!(
            "{} already holds results of shard {shard}: pass --resume to finish the sweep, or \
             another --out",
            out.display()
        )));
    }
    dir.write_plan(&record)
        .map_err(|e| Exit::Usage(crate::files::error_chain(&*e)))?;
    let bar = progress_bar(args.json);
    let shard_run = run_shard(
        &record,
        plan.stream(),
        shard,
        &dir,
        args.resume,
        |done, total| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        },
    )?;
    bar.finish_and_clear();
    let rtf = shard_run.real_time_factor_per_core();
    let failed = &shard_run.failed;
    let results = if shard == Shard::ALL {
        Some(write_results(&dir, &record, &dir.read_rows()?)?)
    } else {
        None
    };
    if args.json {
        let v = serde_json::json!({
            "dir": out.display().to_string(),
            "shard": shard.to_string(),
            "points": record.points.len(),
            "shard_points": shard_run.shard_points,
            "ran": shard_run.ran,
            "resumed": shard_run.resumed,
            "failed": failed,
            "results": results.as_ref().map(|p| p.display().to_string()),
            "real_time_factor_per_core": rtf,
        });
        println!("{}", json_line(&v)?);
    } else {
        eprintln!(
            "shard {shard}: {} of {} points ({} run now, {} resumed){}",
            shard_run.shard_points,
            record.points.len(),
            shard_run.ran,
            shard_run.resumed,
            rtf.map_or(String::new(), |r| format!("; {r:.0}x real time per core")),
        );
        match &results {
            Some(p) => eprintln!("wrote {}", p.display()),
            None => eprintln!(
                "parts in {}; when every shard is done: tvdsim sweep merge {}",
                out.join("parts").display(),
                out.display()
            ),
        }
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(Exit::Failure(format!(
            "points {} could not run (their error is in results.csv)",
            index_ranges(failed)
        )))
    }
}

/// Writes results.csv once every point is there exactly once; otherwise names what is not.
fn write_results(dir: &SweepDir, plan: &PlanRecord, rows: &[ResultRow]) -> Result<PathBuf, Exit> {
    let c = coverage(plan, rows);
    if !c.complete() {
        let mut what = Vec::new();
        for (name, list) in [
            ("missing", &c.missing),
            ("there twice", &c.doubled),
            ("not of this plan", &c.foreign),
        ] {
            if !list.is_empty() {
                what.push(format!("{name}: points {}", index_ranges(list)));
            }
        }
        return Err(Exit::Failure(format!(
            "{} points of {}: {}",
            plan.plan,
            plan.points.len(),
            what.join("; ")
        )));
    }
    Ok(dir.write_results(plan, rows)?)
}

fn merge(args: &SweepMergeArgs) -> Result<(), Exit> {
    let dirs: Vec<SweepDir> = args.dirs.iter().map(SweepDir::new).collect();
    let plan = dirs[0]
        .read_plan()
        .map_err(|e| Exit::Usage(crate::files::error_chain(&*e)))?;
    let mut rows = Vec::new();
    for d in &dirs {
        let p = d
            .read_plan()
            .map_err(|e| Exit::Usage(crate::files::error_chain(&*e)))?;
        if p.points != plan.points || p.parameters != plan.parameters {
            return Err(Exit::Usage(format!(
                "{} holds another plan's sweep than {}",
                d.path.display(),
                dirs[0].path.display()
            )));
        }
        rows.extend(d.read_rows()?);
    }
    let out = SweepDir::new(args.out.clone().unwrap_or_else(|| args.dirs[0].clone()));
    if out.path != dirs[0].path {
        out.write_plan(&plan)
            .map_err(|e| Exit::Usage(crate::files::error_chain(&*e)))?;
    }
    let file = write_results(&out, &plan, &rows)?;
    eprintln!("wrote {} ({} points)", file.display(), plan.points.len());
    Ok(())
}

fn plot(args: &SweepPlotArgs) -> Result<(), Exit> {
    let file = args.dir.join("results.csv");
    // The reader's own messages do not always name the file (a CSV error gives only the record).
    let mut table = crate::sweep::read_results(&file).map_err(|e| {
        let shown = file.display().to_string();
        let message = crate::files::error_chain(&*e);
        Exit::Usage(if message.contains(&shown) {
            message
        } else {
            format!("{shown}: {message}")
        })
    })?;
    for f in &args.only {
        let (column, value) = f.split_once('=').ok_or_else(|| {
            Exit::Usage(format!(
                "--only {f:?}: allowed COLUMN=VALUE, e.g. scene=NAME"
            ))
        })?;
        table = table.filtered(column, value).map_err(|e| {
            Exit::Usage(format!(
                "{}: {}",
                file.display(),
                crate::files::error_chain(&*e)
            ))
        })?;
    }
    let plan = SweepDir::new(&args.dir)
        .read_plan()
        .map_err(|e| Exit::Usage(crate::files::error_chain(&*e)))?;
    let out = args.out.clone().unwrap_or_else(|| {
        let name = match &args.y {
            Some(y) => format!("{}-over-{}-{}", args.value, args.x, y),
            None => format!("{}-over-{}", args.value, args.x),
        };
        args.dir
            .join(format!("{}.png", crate::files::safe_file_stem(&name)))
    });
    let axes = crate::sweep::PlotAxes {
        x: &args.x,
        y: args.y.as_deref(),
        value: &args.value,
    };
    crate::sweep::plot_results(&table, &plan.parameters, &axes, &out).map_err(|e| {
        Exit::Usage(format!(
            "{}: {}",
            file.display(),
            crate::files::error_chain(&*e)
        ))
    })?;
    eprintln!("wrote {}", out.display());
    Ok(())
}

fn default_out(plan_file: &Path) -> PathBuf {
    let name = plan_file
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "sweep".into());
    let stem = name
        .strip_suffix(".sweep.ron")
        .or_else(|| name.strip_suffix(".ron"))
        .unwrap_or(&name)
        .to_string();
    PathBuf::from("out/sweep").join(stem)
}

/// One bar for the whole sweep: points done, rate, time left.
fn progress_bar(quiet: bool) -> indicatif::ProgressBar {
    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    let bar = ProgressBar::with_draw_target(
        Some(0),
        if quiet {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        },
    );
    bar.set_style(
        ProgressStyle::with_template(
            "sweep [{bar:30}] {pos}/{len} points, {per_sec}, {eta} left ({elapsed})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar
}
