//! `tvdsim configs`: the twelve Ravigneaux arrangements (paper Table 1), as a table or JSON.

use super::Exit;
use super::args::ConfigsArgs;
use super::output::print_json;
use crate::driveline::configs;
use crate::driveline::gearsets::RavRatios;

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
        let rows: Vec<_> = configs::analyse_all(&ratios)
            .iter()
            .map(configs::to_json)
            .collect();
        print_json(&serde_json::Value::Array(rows))
    } else {
        print!("{}", configs::format_table(&ratios));
        Ok(())
    }
}
