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

/// Plots the table to a PNG at `out`. With one axis, points that share the other swept
/// parameters' values make one line (labelled with them); with two, each (x, y) cell of the grid
/// shows the value (the other parameters must then be constant, or the cell would be ambiguous).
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
}
