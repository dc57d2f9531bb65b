//! The methods table of `validate --methods`: per shipped path, each method's speed, its ratio
//! to the pointwise bound and its time, as markdown and CSV (the csv crate quotes what needs
//! it).

use crate::error::Result;
use crate::output::OutFile;
use std::fmt::Write;
use std::path::Path;

/// One row of the methods table: the speed, or why there is none.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodRow {
    /// The path's name.
    pub path: String,
    /// The method as labelled in the table.
    pub method: String,
    /// Its speed, m/s, or the error that stopped it.
    pub speed: std::result::Result<f64, String>,
    /// Time taken, s.
    pub seconds: f64,
}

impl MethodRow {
    /// The speed and ratio cells of the markdown row, and the CSV's speed, ratio and error
    /// fields; `bound` is the path's pointwise bound, m/s.
    fn cells(&self, bound: f64) -> (String, [String; 3]) {
        match &self.speed {
            Ok(v) => (
                format!("{v:.4} | {:.3}", v / bound),
                [
                    format!("{v:.4}"),
                    format!("{:.4}", v / bound),
                    String::new(),
                ],
            ),
            // a '|' inside a cell would split the markdown row
            Err(e) => (
                format!("failed: {} | -", e.replace('|', "\\|")),
                [String::new(), String::new(), e.clone()],
            ),
        }
    }

    /// The progress line of this row, as `validate --methods` prints it on stderr.
    pub fn line(&self, bound: f64) -> String {
        let (cells, _) = self.cells(bound);
        format!(
            "{}: {} {} in {:.2} s",
            self.path, self.method, cells, self.seconds
        )
    }
}

/// The markdown and CSV of `rows`, each path's rows with its pointwise bound (m/s).
pub fn render(rows: &[(MethodRow, f64)]) -> Result<(String, String)> {
    let mut md = String::from(
        "| path | method | speed [m/s] | ratio to bound | time [s] |\n|---|---|---|---|---|\n",
    );
    let header = [
        "path",
        "method",
        "speed_m_per_s",
        "ratio_to_bound",
        "error",
        "time_s",
    ];
    let mut records = Vec::new();
    for (r, bound) in rows {
        let (cells, [speed, ratio, error]) = r.cells(*bound);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.2} |",
            r.path, r.method, cells, r.seconds
        );
        let seconds = format!("{:.3}", r.seconds);
        records.push([
            r.path.clone(),
            r.method.clone(),
            speed,
            ratio,
            error,
            seconds,
        ]);
    }
    let csv = super::csv_text(Path::new("methods.csv"), &header, records)?;
    Ok((md, csv))
}

/// Writes the table into `out` (methods.md, methods.csv, from [`super::outputs`]); returns the
/// markdown.
pub fn write_methods(rows: &[(MethodRow, f64)], out: &[OutFile; 2]) -> Result<String> {
    let (md, csv) = render(rows)?;
    out[0].write(md.as_bytes())?;
    out[1].write(csv.as_bytes())?;
    Ok(md)
}
