//! Saved PNG plots (plotters, bitmap backend, egui's bundled Ubuntu font so no system fonts needed).

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;

/// One line on a panel.
pub struct Series {
    /// Legend label.
    pub name: String,
    /// (x, y) points in the panel's axis units, drawn in order; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A line labelled `name` through `points`.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
        }
    }
}

/// One chart: title, axis labels and its lines.
pub struct Panel {
    /// Caption above the chart.
    pub title: String,
    /// Horizontal axis label (name and unit).
    pub x_label: String,
    /// Vertical axis label (name and unit).
    pub y_label: String,
    /// The lines, colored in order from a fixed palette.
    pub series: Vec<Series>,
    /// Same scale on both axes (trajectories).
    pub equal_axes: bool,
}

impl Panel {
    /// A panel with independently scaled axes.
    pub fn new(title: &str, x_label: &str, y_label: &str, series: Vec<Series>) -> Self {
        Self {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            series,
            equal_axes: false,
        }
    }

    /// The same panel with the same scale on both axes (for trajectories).
    pub fn equal_axes(mut self) -> Self {
        self.equal_axes = true;
        self
    }
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        )
        .unwrap_or_else(|_| panic!("egui's bundled Ubuntu-Light font must parse"));
    });
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn bounds(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let pts = panel.series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in pts.filter(|(x, y)| x.is_finite() && y.is_finite()) {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        return ((0.0, 1.0), (0.0, 1.0));
    }
    let pad = |a: f64, b: f64| {
        let span = (b - a).abs().max(1e-9);
        (a - 0.05 * span, b + 0.05 * span)
    };
    let (mut xr, mut yr) = (pad(x0, x1), pad(y0, y1));
    if panel.equal_axes {
        let span = (xr.1 - xr.0).max(yr.1 - yr.0);
        let (cx, cy) = ((xr.0 + xr.1) / 2.0, (yr.0 + yr.1) / 2.0);
        xr = (cx - span / 2.0, cx + span / 2.0);
        yr = (cy - span / 2.0, cy + span / 2.0);
    }
    (xr, yr)
}

/// Saves panels in a grid of `columns` to a PNG of `width` x `height` pixels.
pub fn save_panels(
    path: &Path,
    panels: &[Panel],
    columns: usize,
    size: (u32, u32),
) -> anyhow::Result<()> {
    register_font();
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE)?;
    let rows = panels.len().div_ceil(columns.max(1));
    let areas = root.split_evenly((rows, columns.max(1)));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        let ((x0, x1), (y0, y1)) = bounds(panel);
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(&panel.x_label)
            .y_desc(&panel.y_label)
            .label_style(("sans-serif", 14))
            .draw()?;
        for (k, s) in panel.series.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            chart
                .draw_series(LineSeries::new(
                    s.points
                        .iter()
                        .copied()
                        .filter(|(x, y)| x.is_finite() && y.is_finite()),
                    color.stroke_width(2),
                ))?
                .label(&s.name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// A heatmap: a value over a grid of (x, y) points, each cell colored by its value on a
/// blue-to-yellow scale (the end points of matplotlib's viridis), with a color bar.
pub struct Heatmap {
    /// Caption above the chart.
    pub title: String,
    /// Horizontal axis label.
    pub x_label: String,
    /// Vertical axis label.
    pub y_label: String,
    /// The color bar's label.
    pub value_label: String,
    /// (x, y, value); non-finite values are drawn grey.
    pub cells: Vec<(f64, f64, f64)>,
}

/// The distinct values of a grid axis, sorted.
fn grid_axis(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// Viridis-like color at `t` in [0, 1]: dark blue through teal and green to yellow.
fn color_scale(t: f64) -> RGBColor {
    const STOPS: [(f64, (u8, u8, u8)); 5] = [
        (0.0, (68, 1, 84)),
        (0.25, (59, 82, 139)),
        (0.5, (33, 145, 140)),
        (0.75, (94, 201, 98)),
        (1.0, (253, 231, 37)),
    ];
    let t = t.clamp(0.0, 1.0);
    let k = STOPS.iter().rposition(|s| s.0 <= t).unwrap_or(0).min(3);
    let ((t0, a), (t1, b)) = (STOPS[k], STOPS[k + 1]);
    let f = (t - t0) / (t1 - t0);
    let mix = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Saves a heatmap to a PNG of `size` pixels: one rectangle per grid cell, its edges half way to
/// the neighbouring grid values.
pub fn save_heatmap(path: &Path, map: &Heatmap, size: (u32, u32)) -> anyhow::Result<()> {
    register_font();
    let xs = grid_axis(map.cells.iter().map(|c| c.0));
    let ys = grid_axis(map.cells.iter().map(|c| c.1));
    anyhow::ensure!(!xs.is_empty() && !ys.is_empty(), "no finite grid points");
    let edges = |v: &[f64]| -> Vec<f64> {
        let half = |a: f64, b: f64| (a + b) / 2.0;
        let pad = if v.len() > 1 {
            (v[1] - v[0]) / 2.0
        } else {
            v[0].abs().max(1.0) * 0.05
        };
        let mut e = vec![v[0] - pad];
        e.extend(v.windows(2).map(|w| half(w[0], w[1])));
        let last_pad = if v.len() > 1 {
            (v[v.len() - 1] - v[v.len() - 2]) / 2.0
        } else {
            pad
        };
        e.push(v[v.len() - 1] + last_pad);
        e
    };
    let (ex, ey) = (edges(&xs), edges(&ys));
    let finite: Vec<f64> = map
        .cells
        .iter()
        .map(|c| c.2)
        .filter(|v| v.is_finite())
        .collect();
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let t_of = |v: f64| if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE)?;
    let (plot_area, bar_area) = root.split_horizontally(size.0.saturating_sub(130));
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(&map.title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(ex[0]..ex[ex.len() - 1], ey[0]..ey[ey.len() - 1])?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&map.x_label)
        .y_desc(&map.y_label)
        .label_style(("sans-serif", 14))
        .draw()?;
    chart.draw_series(map.cells.iter().filter_map(|&(x, y, v)| {
        let i = xs.iter().position(|&a| a == x)?;
        let j = ys.iter().position(|&b| b == y)?;
        let color = if v.is_finite() {
            color_scale(t_of(v))
        } else {
            RGBColor(200, 200, 200)
        };
        Some(Rectangle::new(
            [(ex[i], ey[j]), (ex[i + 1], ey[j + 1])],
            color.filled(),
        ))
    }))?;
    // The color bar: the scale from the lowest value (bottom) to the highest (top).
    let mut bar = ChartBuilder::on(&bar_area)
        .caption(&map.value_label, ("sans-serif", 14))
        .margin(10)
        .margin_top(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, lo.min(hi)..hi.max(lo + 1e-12))?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style(("sans-serif", 12))
        .draw()?;
    let steps = 64;
    bar.draw_series((0..steps).map(|k| {
        let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
        let (va, vb) = (lo + (hi - lo) * a, lo + (hi - lo) * b);
        Rectangle::new([(0.0, va), (1.0, vb)], color_scale(a).filled())
    }))?;
    root.present()?;
    Ok(())
}
