//! `tvdsim sweep plot`: a results column over one swept parameter (a line per combination of the
//! other swept parameters) or over two (a heatmap).

use std::path::Path;

use anyhow::{Context, bail};

use crate::export::plot::{Heatmap, Panel, Series, save_heatmap, save_panels};

/// A results.csv read back: its header and its rows as text.
#[derive(Debug, Clone, PartialEq)]
pub struct ResultsTable {
    /// Column names.
    pub columns: Vec<String>,
    /// One row per point, cells as written.
    pub rows: Vec<Vec<String>>,
}

impl ResultsTable {
    fn column(&self, name: &str) -> anyhow::Result<usize> {
        self.columns
            .iter()
            .position(|c| c == name)
            .with_context(|| {
                format!(
                    "no column {name:?}; the columns are: {}",
                    self.columns.join(", ")
                )
            })
    }

    /// The rows whose `column` reads `value` exactly (e.g. `scene=paper-rav-b1-no-steer`, to
    /// plot one block of a plan).
    pub fn filtered(&self, column: &str, value: &str) -> anyhow::Result<Self> {
        let k = self.column(column)?;
        let rows: Vec<Vec<String>> = self
            .rows
            .iter()
            .filter(|r| r[k] == value)
            .cloned()
            .collect();
        if rows.is_empty() {
            let mut seen: Vec<&str> = self.rows.iter().map(|r| r[k].as_str()).collect();
            seen.dedup();
            seen.truncate(8);
            bail!(
                "no row has {column} = {value:?}; it holds e.g. {}",
                seen.join(", ")
            );
        }
        Ok(Self {
            columns: self.columns.clone(),
            rows,
        })
    }

    /// A column's cells as numbers (an empty or text cell is NaN).
    fn numbers(&self, name: &str) -> anyhow::Result<Vec<f64>> {
        let k = self.column(name)?;
        Ok(self
            .rows
            .iter()
            .map(|r| r[k].parse().unwrap_or(f64::NAN))
            .collect())
    }
}

/// Reads a sweep's results.csv.
pub fn read_results(file: &Path) -> anyhow::Result<ResultsTable> {
    let mut r = csv::Reader::from_path(file).with_context(|| file.display().to_string())?;
    let columns = r.headers()?.iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|rec| rec.map(|rec| rec.iter().map(str::to_string).collect()))
        .collect::<Result<_, _>>()
        .with_context(|| file.display().to_string())?;
    Ok(ResultsTable { columns, rows })
}

/// What to plot: the column `value` over the swept parameter `x`, and `y` for a heatmap.
#[derive(Debug, Clone, Copy)]
pub struct PlotAxes<'a> {
    /// A swept parameter's path.
    pub x: &'a str,
    /// A second swept parameter's path: a heatmap.
    pub y: Option<&'a str>,
    /// A results column.
    pub value: &'a str,
}

/// The first plotted point that more than one row falls on, as an error naming the point, the
/// columns that differ between those rows and `--only` with their values. Two rows on one point
/// would otherwise be drawn over each other (a heatmap cell, or a line's x twice), showing either
/// one without saying so: e.g. a plan of two blocks that sweep the same values.
fn refuse_shared_points(
    table: &ResultsTable,
    key_columns: &[usize],
    skip: &[usize],
    point: impl Fn(&[String]) -> String,
) -> anyhow::Result<()> {
    let mut groups: Vec<(Vec<&str>, Vec<usize>)> = Vec::new();
    for (i, row) in table.rows.iter().enumerate() {
        let key: Vec<&str> = key_columns.iter().map(|&k| row[k].as_str()).collect();
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, rows)) => rows.push(i),
            None => groups.push((key, vec![i])),
        }
    }
    let Some((_, rows)) = groups.iter().find(|(_, rows)| rows.len() > 1) else {
        return Ok(());
    };
    let index = table.column("index").ok();
    // The columns whose cells differ between the rows: text columns (such as `scene`, a block's
    // scene name) first, as they are the ones that tell blocks apart; numbers after.
    let mut text = Vec::new();
    let mut numeric = Vec::new();
    for k in 0..table.columns.len() {
        if Some(k) == index || table.columns[k] == "hash" || skip.contains(&k) {
            continue;
        }
        let mut values: Vec<&str> = Vec::new();
        for &i in rows {
            let v = table.rows[i][k].as_str();
            if !values.contains(&v) {
                values.push(v);
            }
        }
        if values.len() > 1 {
            if values.iter().all(|v| v.parse::<f64>().is_ok()) {
                numeric.push((k, values));
            } else {
                text.push((k, values));
            }
        }
    }
    // The fewer values a column holds over the whole table, the likelier it names a block (the
    // scene) rather than an outcome (a free text such as `outcome_reason`): those first.
    let distinct = |k: usize| {
        let mut seen: Vec<&str> = Vec::new();
        for r in &table.rows {
            if !seen.contains(&r[k].as_str()) {
                seen.push(&r[k]);
            }
        }
        seen.len()
    };
    text.sort_by_cached_key(|(k, _)| distinct(*k));
    let differing: Vec<&(usize, Vec<&str>)> = text.iter().chain(&numeric).collect();
    let row_names: Vec<String> = rows
        .iter()
        .map(|&i| match index {
            Some(k) => table.rows[i][k].clone(),
            None => format!("#{}", i + 1),
        })
        .collect();
    let point = point(&table.rows[rows[0]]);
    let Some((pick, values)) = differing.first() else {
        bail!(
            "{} rows (index {}) fall on one plotted point, {point}, and agree in every column",
            rows.len(),
            row_names.join(", ")
        );
    };
    const SHOWN: usize = 8;
    let mut names: Vec<&str> = differing
        .iter()
        .take(SHOWN)
        .map(|(k, _)| table.columns[*k].as_str())
        .collect();
    if differing.len() > SHOWN {
        names.push("...");
    }
    let column = &table.columns[*pick];
    let choices: Vec<String> = values
        .iter()
        .map(|v| format!("--only {column}={v}"))
        .collect();
    bail!(
        "{} rows (index {}) fall on one plotted point, {point}: they differ in {} column(s): {}; \
         pick one with --only COLUMN=VALUE, e.g. {}",
        rows.len(),
        row_names.join(", "),
        differing.len(),
        names.join(", "),
        choices.join(" or ")
    )
}

/// Plots the table to a PNG at `out`. With one axis, points that share the other swept
/// parameters' values make one line (labelled with them); with two, each (x, y) cell of the grid
/// shows the value (the other parameters must then be constant, or the cell would be ambiguous).
/// More than one row on one plotted point (one x of one line, or one cell) is refused, naming
/// the columns that tell those rows apart and `--only` to keep one of them.
pub fn plot_results(
    table: &ResultsTable,
    parameters: &[String],
    axes: &PlotAxes,
    out: &Path,
) -> anyhow::Result<()> {
    for p in std::iter::once(axes.x).chain(axes.y) {
        if !parameters.iter().any(|q| q == p) {
            bail!(
                "{p:?} is not a swept parameter; the plan sweeps: {}",
                parameters.join(", ")
            );
        }
    }
    let xs = table.numbers(axes.x)?;
    let vs = table.numbers(axes.value)?;
    let others: Vec<usize> = parameters
        .iter()
        .filter(|p| *p != axes.x && Some(p.as_str()) != axes.y)
        .map(|p| table.column(p))
        .collect::<anyhow::Result<_>>()?;
    let label = |row: &[String]| {
        others
            .iter()
            .map(|&k| format!("{}={}", table.columns[k], row[k]))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let x_column = table.column(axes.x)?;
    let y_column = axes.y.map(|y| table.column(y)).transpose()?;
    let value_column = table.column(axes.value)?;
    let mut key: Vec<usize> = vec![x_column];
    key.extend(y_column);
    if y_column.is_none() {
        key.extend(&others);
    }
    let point = |row: &[String]| {
        let mut at: Vec<String> = vec![format!("{}={}", axes.x, row[x_column])];
        at.extend(y_column.map(|k| format!("{}={}", table.columns[k], row[k])));
        let line = label(row);
        match (y_column, line.is_empty()) {
            (Some(_), _) => format!("the cell {}", at.join(" ")),
            (None, true) => format!("{} of the line", at[0]),
            (None, false) => format!("{} of the line {line}", at[0]),
        }
    };
    if axes.y.is_none() {
        refuse_shared_points(table, &key, &[value_column], point)?;
    }
    match axes.y {
        None => {
            let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
            for (i, row) in table.rows.iter().enumerate() {
                let name = label(row);
                match lines.iter_mut().find(|(n, _)| *n == name) {
                    Some((_, pts)) => pts.push((xs[i], vs[i])),
                    None => lines.push((name, vec![(xs[i], vs[i])])),
                }
            }
            let series = lines
                .into_iter()
                .map(|(name, mut pts)| {
                    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                    let name = if name.is_empty() {
                        axes.value.to_string()
                    } else {
                        name
                    };
                    Series::new(name, pts)
                })
                .collect();
            let title = format!("{} over {}", axes.value, axes.x);
            save_panels(
                out,
                &[Panel::new(&title, axes.x, axes.value, series)],
                1,
                (1000, 700),
            )
        }
        Some(y) => {
            if let Some(row) = table
                .rows
                .iter()
                .find(|r| label(r) != label(&table.rows[0]))
            {
                bail!(
                    "the other swept parameters vary ({} against {}): a heatmap over {} and {y} \
                     needs them constant",
                    label(&table.rows[0]),
                    label(row),
                    axes.x
                );
            }
            refuse_shared_points(table, &key, &[value_column], point)?;
            let ys = table.numbers(y)?;
            let map = Heatmap {
                title: format!("{} over {} and {y}", axes.value, axes.x),
                x_label: axes.x.to_string(),
                y_label: y.to_string(),
                value_label: axes.value.to_string(),
                cells: (0..table.rows.len())
                    .map(|i| (xs[i], ys[i], vs[i]))
                    .collect(),
            };
            save_heatmap(out, &map, (1000, 800))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> ResultsTable {
        let mut rows = Vec::new();
        for (i, a) in [1.35, 1.5, 1.65].into_iter().enumerate() {
            for (j, b) in [1.8, 2.0, 2.2].into_iter().enumerate() {
                let v: f64 = a * 10.0 + b;
                rows.push(vec![
                    (i * 3 + j).to_string(),
                    "h".into(),
                    a.to_string(),
                    b.to_string(),
                    v.to_string(),
                ]);
            }
        }
        ResultsTable {
            columns: ["index", "hash", "i_sl", "i_ss", "radius_m"]
                .map(String::from)
                .to_vec(),
            rows,
        }
    }

    #[test]
    fn lines_and_heatmaps_are_drawn_and_bad_axes_are_named() {
        let dir = tempfile::tempdir().unwrap();
        let params = ["i_sl".to_string(), "i_ss".to_string()];
        let t = table();
        let line = dir.path().join("line.png");
        let axes = PlotAxes {
            x: "i_sl",
            y: None,
            value: "radius_m",
        };
        plot_results(&t, &params, &axes, &line).unwrap();
        let heat = dir.path().join("heat.png");
        let axes = PlotAxes {
            y: Some("i_ss"),
            ..axes
        };
        plot_results(&t, &params, &axes, &heat).unwrap();
        for f in [line, heat] {
            assert!(std::fs::metadata(&f).unwrap().len() > 10_000, "{f:?}");
        }
        let bad = PlotAxes {
            x: "mass",
            y: None,
            value: "radius_m",
        };
        let e = plot_results(&t, &params, &bad, &dir.path().join("x.png")).unwrap_err();
        assert!(e.to_string().contains("not a swept parameter"), "{e}");
        let bad = PlotAxes {
            x: "i_sl",
            y: None,
            value: "nope",
        };
        let e = plot_results(&t, &params, &bad, &dir.path().join("x.png")).unwrap_err();
        assert!(e.to_string().contains("no column \"nope\""), "{e}");
        // a heatmap over i_sl alone while i_ss varies is ambiguous
        let one = ["i_sl".to_string(), "i_ss".to_string(), "index".to_string()];
        let axes = PlotAxes {
            x: "i_sl",
            y: Some("i_ss"),
            value: "radius_m",
        };
        assert!(plot_results(&t, &one, &axes, &dir.path().join("y.png")).is_err());
    }

    /// Two blocks over the same values: each cell, and each x of a line, holds two rows.
    #[test]
    fn rows_sharing_a_plotted_point_are_refused_naming_the_columns_and_only() {
        let mut t = table();
        t.columns.push("scene".into());
        let mut second = t.rows.clone();
        for r in &mut t.rows {
            r.push("a".into());
        }
        for (i, r) in second.iter_mut().enumerate() {
            r[0] = (9 + i).to_string();
            r[4] = (i as f64 * 7.0).to_string();
            r.push("b".into());
        }
        t.rows.extend(second);
        let dir = tempfile::tempdir().unwrap();
        let params = ["i_sl".to_string(), "i_ss".to_string()];
        let heat = PlotAxes {
            x: "i_sl",
            y: Some("i_ss"),
            value: "radius_m",
        };
        let e = plot_results(&t, &params, &heat, &dir.path().join("h.png")).unwrap_err();
        let e = e.to_string();
        assert!(e.contains("index 0, 9"), "{e}");
        assert!(e.contains("the cell i_sl=1.35 i_ss=1.8"), "{e}");
        assert!(e.contains("1 column(s): scene"), "{e}");
        assert!(e.contains("--only scene=a or --only scene=b"), "{e}");
        let line = PlotAxes { y: None, ..heat };
        let e = plot_results(&t, &params, &line, &dir.path().join("l.png")).unwrap_err();
        assert!(
            e.to_string().contains("i_sl=1.35 of the line i_ss=1.8"),
            "{e}"
        );
        let one = t.filtered("scene", "b").unwrap();
        plot_results(&one, &params, &heat, &dir.path().join("h.png")).unwrap();
        plot_results(&one, &params, &line, &dir.path().join("l.png")).unwrap();
    }
}
