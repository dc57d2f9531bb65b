//! SVG plots (plotters' SVG backend, no fonts needed): a grid of panels, each with named line
//! series and optional horizontal limit lines.

use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::Path;

/// One named line.
pub struct Series {
    /// Legend name (empty: no legend entry).
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Dashed (reference) or solid (response).
    pub reference: bool,
}

/// One panel of the grid.
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Horizontal lines at these y (limits), drawn in red.
    pub limits: Vec<f64>,
    /// This panel's x axis label, when not the grid's common one.
    pub x_label: Option<String>,
}

fn plot_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::File {
        path: path.to_path_buf(),
        reason: format!("plot: {e}"),
    }
}

fn range(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let pts = panel.series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    for &l in &panel.limits {
        (y0, y1) = (y0.min(l), y1.max(l));
    }
    if x0.partial_cmp(&x1) != Some(std::cmp::Ordering::Less) {
        (x0, x1) = (0.0, 1.0);
    }
    let pad = 0.05 * (y1 - y0).max(1e-9);
    if y0.partial_cmp(&y1) != Some(std::cmp::Ordering::Less) {
        (y0, y1) = (-1.0, 1.0);
    }
    ((x0, x1), (y0 - pad, y1 + pad))
}

/// A figure: `panels` in a rows x cols grid under a title; x is time in seconds unless
/// `x_label` (or a panel's own) says otherwise.
pub struct Figure<'a> {
    /// The title above the grid.
    pub title: &'a str,
    /// Grid rows and columns.
    pub grid: (usize, usize),
    /// The common x axis label.
    pub x_label: &'a str,
    /// The panels, row by row.
    pub panels: &'a [Panel],
}

impl Figure<'_> {
    /// Writes the SVG file directly (for files inside a staging folder, see
    /// [`crate::output`]).
    pub fn write(&self, path: &Path) -> Result<()> {
        let text = self.svg(path)?;
        std::fs::write(path, text).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })
    }

    /// The SVG text; `path` only names the figure in errors.
    pub fn svg(&self, path: &Path) -> Result<String> {
        let (rows, cols) = self.grid;
        let size = (420 * cols as u32, 300 * rows as u32 + 40);
        let mut text = String::new();
        draw(&mut text, path, self, size)?;
        Ok(text)
    }
}

/// Draws the figure into `text`.
fn draw(text: &mut String, path: &Path, fig: &Figure, size: (u32, u32)) -> Result<()> {
    let (title, x_label, panels) = (fig.title, fig.x_label, fig.panels);
    let root = SVGBackend::with_string(text, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| plot_error(path, e))?;
    let areas = root.split_evenly(fig.grid);
    let colours = [BLUE, GREEN, MAGENTA, CYAN, BLACK];
    for (area, panel) in areas.iter().zip(panels) {
        let ((x0, x1), (y0, y1)) = range(panel);
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 15))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| plot_error(path, e))?;
        chart
            .configure_mesh()
            .x_desc(panel.x_label.as_deref().unwrap_or(x_label))
            .x_labels(6)
            .y_labels(6)
            .draw()
            .map_err(|e| plot_error(path, e))?;
        for (i, s) in panel.series.iter().enumerate() {
            let colour = if s.reference {
                RGBColor(120, 120, 120)
            } else {
                colours[i % colours.len()]
            };
            let style = ShapeStyle {
                color: colour.to_rgba(),
                filled: false,
                stroke_width: if s.reference { 2 } else { 1 },
            };
            let drawn = chart
                .draw_series(LineSeries::new(s.points.iter().copied(), style))
                .map_err(|e| plot_error(path, e))?;
            // an unnamed series (the other half of a named one) has no legend entry
            if !s.name.is_empty() {
                drawn
                    .label(s.name.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], style));
            }
        }
        for &l in &panel.limits {
            chart
                .draw_series(LineSeries::new(vec![(x0, l), (x1, l)], RED.stroke_width(1)))
                .map_err(|e| plot_error(path, e))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| plot_error(path, e))?;
    }
    root.present().map_err(|e| plot_error(path, e))?;
    Ok(())
}
