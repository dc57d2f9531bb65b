//! SVG plots (plotters' SVG backend, no fonts needed): a grid of panels under a title and one
//! legend band (outside every data area), each panel with named line series, horizontal limit
//! lines, vertical chain lines (phase or section boundaries), an optional shaded band, marked
//! points, thin stick figures and, for a path, equal scales on both axes.

use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One named line.
pub struct Series {
    /// Legend name (empty: no legend entry).
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// A reference (the plan: grey, wide) or a response (in colour, thin).
    pub reference: bool,
}

/// One panel of the grid.
#[derive(Default)]
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Horizontal lines at these y (limits), drawn in red.
    pub limits: Vec<f64>,
    /// This panel's x axis label, when not the grid's common one.
    pub x_label: Option<String>,
    /// Vertical chain lines (dash-dot) at these x: phase or section boundaries.
    pub marks: Vec<f64>,
    /// A shaded band |y| <= band (the room a difference may take), when given.
    pub band: Option<f64>,
    /// Points marked by open circles (section boundaries on a path).
    pub dots: Vec<(f64, f64)>,
    /// Thin polylines drawn under the series (the arm's stick figures).
    pub sticks: Vec<Vec<(f64, f64)>>,
    /// Whether x and y are drawn at the same scale (a path in the plane).
    pub equal_aspect: bool,
}

/// What the legend says about the figure's other marks, beside the series' names.
#[derive(Debug, Clone, Copy)]
pub enum Key<'a> {
    /// The red limit lines.
    Limits(&'a str),
    /// The chain lines.
    Marks(&'a str),
    /// The shaded band.
    Band(&'a str),
    /// The circles.
    Dots(&'a str),
    /// The stick figures.
    Sticks(&'a str),
}

/// A figure: `panels` in a rows x cols grid under a title and a legend; x is time in seconds
/// unless `x_label` (or a panel's own) says otherwise.
pub struct Figure<'a> {
    /// The title above the grid.
    pub title: &'a str,
    /// Grid rows and columns.
    pub grid: (usize, usize),
    /// Each row's height, px (empty: 300 px each).
    pub row_heights: &'a [u32],
    /// The common x axis label.
    pub x_label: &'a str,
    /// The panels, row by row.
    pub panels: &'a [Panel],
    /// Legend entries for the marks that are not series.
    pub keys: &'a [Key<'a>],
}

/// The plan's colour: mid grey, drawn wide under the responses (which stay visible on it).
const REFERENCE: RGBColor = RGBColor(150, 150, 150);
/// The responses' colours (Okabe and Ito's, told apart by colour-blind readers too).
const COLOURS: [RGBColor; 4] = [
    RGBColor(230, 97, 0),
    RGBColor(0, 114, 178),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
];
/// The chain lines' colour.
const MARK: RGBColor = RGBColor(90, 90, 90);
/// The shaded band's colour and opacity.
const BAND: RGBColor = RGBColor(0, 158, 115);
const BAND_ALPHA: f64 = 0.15;
/// The stick figures' colour and opacity.
const STICK: RGBColor = RGBColor(0, 114, 178);
const STICK_ALPHA: f64 = 0.25;
/// Title band and legend band heights, px.
const TITLE_HEIGHT: u32 = 36;
const LEGEND_HEIGHT: u32 = 26;
/// Panel margins and label areas, px.
const MARGIN: u32 = 8;
const X_LABELS: u32 = 30;
const Y_LABELS: u32 = 56;
const CAPTION: u32 = 24;

fn plot_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::File {
        path: path.to_path_buf(),
        reason: format!("plot: {e}"),
    }
}

/// The style of series i of `series`: the references dark grey, the responses in the palette's
/// order among themselves (the first in orange, whatever references come before it).
fn style(series: &[Series], i: usize) -> ShapeStyle {
    let s = &series[i];
    let responses = series[..i].iter().filter(|r| !r.reference).count();
    let colour = if s.reference {
        REFERENCE
    } else {
        COLOURS[responses % COLOURS.len()]
    };
    ShapeStyle {
        color: colour.to_rgba(),
        filled: false,
        stroke_width: if s.reference { 3 } else { 1 },
    }
}

/// The data range of a panel, padded by 5 % in y.
fn range(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let sticks = panel.sticks.iter().flatten();
    let pts = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .chain(sticks);
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts.filter(|p| p.0.is_finite() && p.1.is_finite()) {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    for &l in panel.limits.iter().chain(&panel.band) {
        (y0, y1) = (y0.min(l), y1.max(l));
    }
    if let Some(b) = panel.band {
        y0 = y0.min(-b);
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

/// `range` widened in x or y so that a unit is as long on both axes in a plotting area of
/// `size` px (w, h).
fn equal_scales(
    ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
    size: (u32, u32),
) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (f64::from(size.0.max(1)), f64::from(size.1.max(1)));
    // metres per pixel: the larger of the two, on both axes
    let scale = ((x1 - x0) / w).max((y1 - y0) / h);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    (
        (cx - 0.5 * scale * w, cx + 0.5 * scale * w),
        (cy - 0.5 * scale * h, cy + 0.5 * scale * h),
    )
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

    /// Each row's height, px.
    fn heights(&self) -> Vec<u32> {
        (0..self.grid.0)
            .map(|r| self.row_heights.get(r).copied().unwrap_or(300))
            .collect()
    }

    /// The SVG text; `path` only names the figure in errors.
    pub fn svg(&self, path: &Path) -> Result<String> {
        let width = (420 * self.grid.1 as u32).max(640);
        let height = TITLE_HEIGHT + LEGEND_HEIGHT + self.heights().iter().sum::<u32>();
        let mut text = String::new();
        draw(&mut text, path, self, (width, height))?;
        Ok(text)
    }
}

/// The title's font size, px: 20, smaller where the title would not fit `width`.
fn title_size(title: &str, width: u32) -> u32 {
    // a sans-serif glyph is about 0.55 of the font size wide
    let fits = f64::from(width) * 0.92 / (0.55 * title.chars().count().max(1) as f64);
    (fits.floor() as u32).clamp(10, 20)
}

/// Draws the figure into `text`.
fn draw(text: &mut String, path: &Path, fig: &Figure, size: (u32, u32)) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| plot_error(path, e);
    let root = SVGBackend::with_string(text, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (head, body) = root.split_vertically(TITLE_HEIGHT + LEGEND_HEIGHT);
    let (title, legend_band) = head.split_vertically(TITLE_HEIGHT);
    let font = ("sans-serif", title_size(fig.title, size.0));
    title.titled(fig.title, font).map_err(|e| err(&e))?;
    legend(&legend_band, fig).map_err(|e| err(&e))?;
    let mut breaks = Vec::new();
    let mut y = 0;
    for h in fig.heights().iter().take(fig.grid.0.saturating_sub(1)) {
        y += *h as i32;
        breaks.push(y);
    }
    let rows = body.split_by_breakpoints(Vec::<i32>::new(), breaks);
    let areas = rows.iter().flat_map(|r| r.split_evenly((1, fig.grid.1)));
    for (area, panel) in areas.zip(fig.panels) {
        draw_panel(&area, panel, fig.x_label).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

type Area<'a, 'b> = DrawingArea<SVGBackend<'a>, Shift>;
type DrawResult<'a> =
    std::result::Result<(), DrawingAreaErrorKind<<SVGBackend<'a> as DrawingBackend>::ErrorType>>;

/// One panel into its area.
fn draw_panel<'a>(area: &Area<'a, '_>, panel: &Panel, x_label: &str) -> DrawResult<'a> {
    let mut r = range(panel);
    if panel.equal_aspect {
        let (w, h) = area.dim_in_pixel();
        let plot = (
            w.saturating_sub(2 * MARGIN + Y_LABELS),
            h.saturating_sub(2 * MARGIN + X_LABELS + CAPTION),
        );
        r = equal_scales(r, plot);
    }
    let ((x0, x1), (y0, y1)) = r;
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 14))
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_deref().unwrap_or(x_label))
        .x_labels(6)
        .y_labels(6)
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    if let Some(b) = panel.band {
        let fill = BAND.mix(BAND_ALPHA).filled();
        chart.draw_series(std::iter::once(Rectangle::new([(x0, -b), (x1, b)], fill)))?;
    }
    let stick = STICK.mix(STICK_ALPHA).stroke_width(1);
    for s in &panel.sticks {
        chart.draw_series(LineSeries::new(s.iter().copied(), stick))?;
    }
    for (i, s) in panel.series.iter().enumerate() {
        let st = style(&panel.series, i);
        chart.draw_series(LineSeries::new(s.points.iter().copied(), st))?;
    }
    for &l in &panel.limits {
        chart.draw_series(LineSeries::new(vec![(x0, l), (x1, l)], RED.stroke_width(1)))?;
    }
    for &x in &panel.marks {
        chart.draw_series(chain_line(x, (y0, y1)))?;
    }
    let dot = BLACK.stroke_width(1);
    chart.draw_series(panel.dots.iter().map(|&p| Circle::new(p, 4, dot)))?;
    Ok(())
}

/// A vertical chain line (long dash, gap, dot, gap) at x over [y0, y1], as segments.
fn chain_line(x: f64, (y0, y1): (f64, f64)) -> Vec<PathElement<(f64, f64)>> {
    let span = y1 - y0;
    // one period: a dash of 6 %, a gap of 2 %, a dot of 1 %, a gap of 2 % of the height
    let pattern = [(0.06, true), (0.02, false), (0.01, true), (0.02, false)];
    let style = MARK.stroke_width(1);
    let mut out = Vec::new();
    // a height too small to step through (or not a number) gets no line
    if !(span > 0.0 && y0 + 0.01 * span > y0) {
        return out;
    }
    let mut y = y0;
    'periods: loop {
        for (len, drawn) in pattern {
            let next = (y + len * span).min(y1);
            if drawn {
                out.push(PathElement::new(vec![(x, y), (x, next)], style));
            }
            y = next;
            if y >= y1 {
                break 'periods;
            }
        }
    }
    out
}

/// The legend band: each named series once (the first panel's style), then the figure's keys.
fn legend<'a>(band: &Area<'a, '_>, fig: &Figure) -> DrawResult<'a> {
    let mut seen: Vec<&str> = Vec::new();
    let mut x = 12i32;
    let y = (LEGEND_HEIGHT / 2) as i32;
    let font = ("sans-serif", 13).into_font().color(&BLACK);
    let mut entry = |name: &str, sample: &dyn Fn(i32) -> DrawResult<'a>| {
        sample(x)?;
        band.draw(&Text::new(name.to_string(), (x + 26, y - 7), font.clone()))?;
        x += 40 + 7 * name.chars().count() as i32;
        Ok(())
    };
    for panel in fig.panels {
        for (i, s) in panel.series.iter().enumerate() {
            if s.name.is_empty() || seen.contains(&s.name.as_str()) {
                continue;
            }
            seen.push(&s.name);
            let st = style(&panel.series, i);
            entry(&s.name, &|x| {
                band.draw(&PathElement::new(vec![(x, y), (x + 20, y)], st))
            })?;
        }
    }
    for key in fig.keys {
        entry(key.name(), &|x| key_sample(band, key, (x, y)))?;
    }
    Ok(())
}

impl Key<'_> {
    /// What the legend says.
    fn name(&self) -> &str {
        match *self {
            Key::Limits(n) | Key::Marks(n) | Key::Band(n) | Key::Dots(n) | Key::Sticks(n) => n,
        }
    }
}

/// A key's sample in the legend, 20 px wide from (x, y) (y: the band's middle).
fn key_sample<'a>(band: &Area<'a, '_>, key: &Key, (x, y): (i32, i32)) -> DrawResult<'a> {
    let path = |pts: Vec<(i32, i32)>, st: ShapeStyle| band.draw(&PathElement::new(pts, st));
    match key {
        Key::Limits(_) => path(vec![(x, y), (x + 20, y)], RED.stroke_width(1)),
        Key::Marks(_) => {
            path(vec![(x, y), (x + 11, y)], MARK.stroke_width(1))?;
            path(vec![(x + 15, y), (x + 17, y)], MARK.stroke_width(1))
        }
        Key::Band(_) => band.draw(&Rectangle::new(
            [(x, y - 6), (x + 20, y + 6)],
            BAND.mix(BAND_ALPHA).filled(),
        )),
        Key::Dots(_) => band.draw(&Circle::new((x + 10, y), 4, BLACK.stroke_width(1))),
        Key::Sticks(_) => path(
            vec![(x, y + 5), (x + 8, y - 5), (x + 20, y)],
            STICK.mix(0.5).stroke_width(1),
        ),
    }
}
