//! `tvdsim paper`: the reference paper's studies, each a report (or JSON) and files in `--out`.

use super::Exit;
use super::args::PaperArgs;
use super::output::print_json;
use crate::study;

/// Lists the studies, or runs the chosen ones in the order given (all of them, in the list's order,
/// if none is chosen); an unknown name is bad input, answered with the known ones.
pub(super) fn run(args: &PaperArgs) -> Result<(), Exit> {
    if args.list {
        for st in study::STUDIES {
            println!("{:<10} {}", st.name, st.about);
        }
        return Ok(());
    }
    for s in &args.studies {
        if !study::is_known(s) {
            return Err(Exit::Usage(format!(
                "--study {s}: unknown study (allowed: {})",
                study::names()
            )));
        }
    }
    let json = study::run_studies(&args.studies, &args.out, |out| {
        if !args.json {
            println!("== {} ==\n{}", out.name, out.report);
        }
        for f in &out.files {
            eprintln!("wrote {}", f.display());
        }
    })?;
    if args.json {
        print_json(&json)?;
    }
    Ok(())
}
