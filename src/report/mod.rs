//! The files and figures the tool writes: tables (Table II, --bound, --sets), CSV, SVG, the
//! simulation's report page, progress.

use crate::output::OutFile;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// One row of Table II.
#[derive(Debug, Clone)]
pub struct Table2Row {
    /// Method name.
    pub method: &'static str,
    /// Maximum constant hand speed, m/s.
    pub speed: f64,
    /// Calculation time, s.
    pub seconds: f64,
    /// Planner counters.
    pub stats: serde_json::Value,
}

/// The paper's Table II: (method, speed m/s, time as printed).
pub const PAPER_TABLE2: [(&str, f64, &str); 3] = [
    ("proposed", 0.16, "18 h 17 min"),
    ("previous", 0.16, "74 h 30 min"),
    ("ra0", 0.01, "27 s"),
];

/// The two files of a report in `dir` (`<stem>.<a>`, `<stem>.<b>`), checked as outputs now,
/// before the work that fills them.
pub fn outputs(dir: &Path, stem: &str, ext: [&str; 2]) -> crate::Result<[OutFile; 2]> {
    Ok([
        OutFile::in_folder(dir, &format!("{stem}.{}", ext[0]))?,
        OutFile::in_folder(dir, &format!("{stem}.{}", ext[1]))?,
    ])
}

/// CSV text (the `csv` crate: quoting where a field needs it) from a header and rows of
/// already formatted fields; `name` is the file named in an error.
pub fn csv_text<R, F>(
    name: &Path,
    header: &[&str],
    rows: impl IntoIterator<Item = R>,
) -> crate::Result<String>
where
    R: IntoIterator<Item = F>,
    F: AsRef<[u8]>,
{
    let fail = |e: csv::Error| crate::Error::File {
        path: name.to_path_buf(),
        reason: e.to_string(),
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header).map_err(fail)?;
    for r in rows {
        w.write_record(r).map_err(fail)?;
    }
    let bytes = w.into_inner().map_err(|e| fail(e.into_error().into()))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Writes each text to its file; returns the files' paths.
fn write_all(files: &[OutFile], texts: &[&str]) -> crate::Result<Vec<PathBuf>> {
    for (f, t) in files.iter().zip(texts) {
        f.write(t.as_bytes())?;
    }
    Ok(files.iter().map(|f| f.path.clone()).collect())
}

/// Writes `table2.md` and `table2.csv` (`out`, from [`outputs`]); returns their paths (md
/// first).
pub fn write_table2(rows: &[Table2Row], out: &[OutFile; 2]) -> crate::Result<Vec<PathBuf>> {
    let mut md = String::from("| method | max constant hand speed [m/s] | calculation time [s] | edge states | connections | paper: speed [m/s] | paper: time |\n|---|---|---|---|---|---|---|\n");
    let mut records = Vec::new();
    for r in rows {
        let (ps, pt) = PAPER_TABLE2
            .iter()
            .find(|p| p.0 == r.method)
            .map_or((f64::NAN, "-"), |p| (p.1, p.2));
        let (edges, connections) = (&r.stats["edge_states"], &r.stats["connections"]);
        let _ = writeln!(
            md,
            "| {} | {:.4} | {:.2} | {edges} | {connections} | {ps:.2} | {pt} |",
            r.method, r.speed, r.seconds
        );
        records.push([
            r.method.to_string(),
            format!("{:.4}", r.speed),
            format!("{:.3}", r.seconds),
            edges.to_string(),
            connections.to_string(),
            format!("{ps:.2}"),
            pt.to_string(),
        ]);
    }
    let header = [
        "method",
        "speed_m_per_s",
        "time_s",
        "edge_states",
        "connections",
        "paper_speed_m_per_s",
        "paper_time",
    ];
    let csv = csv_text(&out[1].path, &header, records)?;
    write_all(out, &[&md, &csv])
}

/// Writes `viability.csv` and `viability.svg` (`out`, from [`outputs`]: the optimal method's
/// sets along the plan, where they narrow, and how closely the plan rides them); returns their
/// paths.
pub fn write_viability(
    points: &[crate::planner::optimal::profile::ProfilePoint],
    out: &[OutFile; 2],
) -> crate::Result<Vec<PathBuf>> {
    let header = [
        "s_m",
        "viable_share_positive",
        "viable_share_negative",
        "rv_lo",
        "rv_hi",
        "rv_plan",
    ];
    let records = points.iter().map(|p| {
        [
            p.s,
            p.share[0],
            p.share[1],
            p.interval.0,
            p.interval.1,
            p.rv,
        ]
        .map(|x| x.to_string())
    });
    let csv = csv_text(&out[0].path, &header, records)?;
    let line = |name: &str,
                reference: bool,
                f: &dyn Fn(&crate::planner::optimal::profile::ProfilePoint) -> f64| {
        plots::Series {
            name: name.into(),
            points: points
                .iter()
                .map(|p| (p.s, f(p)))
                .filter(|q| q.1.is_finite())
                .collect(),
            reference,
        }
    };
    let shares = plots::Panel {
        x_label: None,
        title: "share of Rx bins with a viable Rv (narrow: hard)".into(),
        series: vec![
            line("positive elbow", false, &|p| p.share[0]),
            line("negative elbow", false, &|p| p.share[1]),
        ],
        ..plots::Panel::default()
    };
    let rv = plots::Panel {
        x_label: None,
        title: "plan's Rv, viable Rv at its Rx [rad/s]".into(),
        series: vec![
            line("viable: lowest", true, &|p| p.interval.0),
            line("viable: highest", true, &|p| p.interval.1),
            line("plan", false, &|p| p.rv),
        ],
        ..plots::Panel::default()
    };
    let svg = plots::Figure {
        title: "Viable sets along the path",
        grid: (2, 1),
        row_heights: &[],
        x_label: "s [m]",
        panels: &[shares, rv],
        keys: &[],
    }
    .svg(&out[1].path)?;
    write_all(out, &[&csv, &svg])
}

pub mod figures;
pub mod methods;
pub mod page;
pub mod plots;
pub mod progress;
pub mod simfiles;

/// Writes `bound.csv` (s, bound, what binds) and `bound.svg` (`out`, from [`outputs`]);
/// returns their paths.
pub fn write_bound(
    points: &[crate::planner::bound::BoundPoint],
    out: &[OutFile; 2],
) -> crate::Result<Vec<PathBuf>> {
    let records = points
        .iter()
        .map(|p| [p.s.to_string(), p.speed.to_string(), p.binding.short()]);
    let csv = csv_text(&out[0].path, &["s_m", "bound_m_s", "binding"], records)?;
    let series = plots::Series {
        name: "pointwise bound".into(),
        points: points.iter().map(|p| (p.s, p.speed)).collect(),
        reference: false,
    };
    let min = points.iter().map(|p| p.speed).fold(f64::INFINITY, f64::min);
    let panel = plots::Panel {
        x_label: None,
        title: format!("highest constant hand speed at each s [m/s] (minimum {min:.4})"),
        series: vec![series],
        limits: vec![min],
        ..plots::Panel::default()
    };
    let svg = plots::Figure {
        title: "Pointwise physical upper bound",
        grid: (1, 1),
        row_heights: &[],
        x_label: "s [m]",
        panels: &[panel],
        keys: &[plots::Key::Limits("the lowest bound")],
    }
    .svg(&out[1].path)?;
    write_all(out, &[&csv, &svg])
}
