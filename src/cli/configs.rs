//! `tvdsim configs`: the twelve Ravigneaux arrangements (paper Table 1), as a table or JSON.

use super::Exit;
use super::args::ConfigsArgs;
use super::output::print_json;
use crate::driveline::RavRatios;
use crate::driveline::{ConfigAnalysis, analyse_all, format_table1};

/// Analyses every arrangement at the given ratios; impossible ratios are bad input, named by flag.
pub(super) fn run(args: &ConfigsArgs) -> Result<(), Exit> {
    let ratios = RavRatios::new(args.i_sl, args.i_ss).map_err(|e| {
        Exit::Usage(format!(
            "--{} {}: not allowed ({})",
            e.field.replace('_', "-"),
            e.value,
            e.allowed
        ))
    })?;
    if args.json {
        let rows: Vec<_> = analyse_all(&ratios)
            .iter()
            .map(ConfigAnalysis::to_json)
            .collect();
        print_json(&serde_json::Value::Array(rows))
    } else {
        print!("{}", format_table1(&ratios));
        Ok(())
    }
}
