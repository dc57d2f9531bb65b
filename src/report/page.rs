//! report.html: the one page of a results folder, to open or attach to a review. A pass/fail
//! banner naming the worst joint (or, where the settings' servo passes and a servo of a range
//! does not, the worst of the range), the per-joint table (the numbers of summary.json), the
//! servos of a range with their peaks, the run's
//! facts (path, method, speed, margin, model and its SHA-256, servo settings), the figures
//! inline (SVG: the page needs no network and no script) and links to every file beside it.
//! Rendered by askama from `templates/report.html`.

use crate::error::{io, Error, Result};
use crate::plan::Plan;
use crate::sim::scenario::{Fig6Summary, Fig8Summary};
use crate::sim::servo_range::{verdict, Servo};
use crate::validate::Trial;
use askama::Template;
use std::path::Path;

/// The page's file name in a results folder.
pub const REPORT_FILE: &str = "report.html";

/// One named value of the page (`key`: the summary's or the settings' field name).
pub struct Fact {
    /// What a person reads.
    pub name: String,
    /// The field's name in summary.json (or the settings).
    pub key: String,
    /// The value as shown.
    pub value: String,
}

impl Fact {
    fn new(name: &str, key: &str, value: String) -> Fact {
        Fact {
            name: name.into(),
            key: key.into(),
            value,
        }
    }
}

/// A table row; `flagged` rows (a joint over its limit, a margin that failed) are marked.
pub struct Row {
    /// Whether the row is marked as failed.
    pub flagged: bool,
    /// The cells as shown.
    pub cells: Vec<String>,
}

/// A figure inlined from an SVG file of the folder.
pub struct Figure {
    /// The SVG file's name.
    pub file: String,
    /// What it shows.
    pub caption: String,
    /// The SVG document without its XML declaration.
    pub svg: String,
}

#[derive(Template)]
#[template(path = "report.html")]
struct Page<'a> {
    title: &'a str,
    pass: bool,
    banner: String,
    joint_header: Vec<&'static str>,
    joints: Vec<Row>,
    hand: Vec<Fact>,
    trial_joints: Vec<usize>,
    trial_range: bool,
    trials: Vec<Row>,
    servo_joints: Vec<usize>,
    servos: Vec<Row>,
    facts: Vec<Fact>,
    figures: Vec<Figure>,
    files: Vec<String>,
}

/// The per-joint table's header (the fig8 runs).
const JOINT_HEADER: [&str; 7] = [
    "joint",
    "peak |τ|/τ_lim",
    "over the planned bound [%]",
    "peak at [s]",
    "tracking RMS [rad]",
    "tracking max [rad]",
    "in the creep band [s]",
];

/// The banner: PASS naming the joint nearest its limit, or FAIL naming the joint furthest
/// over it (`ratios`: peak |tau| / tau_lim per joint; `times`: when each peaked, s, where
/// known) and the joints over it.
fn banner(ratios: &[f64], times: Option<&[f64]>, pass: bool) -> String {
    let (worst, r) = ratios
        .iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, f64::NAN));
    let at = times
        .and_then(|t| t.get(worst))
        .map_or(String::new(), |t| format!(" at t = {t:.3} s"));
    if pass {
        return format!(
            "PASS: every joint's torque stays within τ_lim; the nearest, joint {}, peaks at {r:.4} of it{at}",
            worst + 1
        );
    }
    let over: Vec<String> = (0..ratios.len())
        .filter(|&j| ratios[j] > 1.0)
        .map(|j| (j + 1).to_string())
        .collect();
    format!(
        "FAIL: joint {} exceeds τ_lim most, peaking at {r:.4} of it{at} (joints over: {})",
        worst + 1,
        over.join(", ")
    )
}

/// The fields of a serialisable settings struct as facts, `prefix` before each name.
fn settings(prefix: &str, value: &impl serde::Serialize) -> Vec<Fact> {
    let Ok(serde_json::Value::Object(map)) = serde_json::to_value(value) else {
        return Vec::new();
    };
    map.iter()
        .map(|(k, v)| Fact::new(&format!("{prefix} {k}"), k, v.to_string()))
        .collect()
}

/// The plan's facts.
fn plan_facts(plan: &Plan) -> Vec<Fact> {
    vec![
        Fact::new("path", "path", path_name(plan)),
        Fact::new("method", "method", plan.method.clone()),
        Fact::new(
            "hand speed [m/s]",
            "hand_speed",
            format!("{:.4}", plan.hand_speed),
        ),
        Fact::new(
            "torque margin",
            "torque_margin",
            format!("{}", plan.torque_margin),
        ),
        Fact::new("model", "model_file", plan.model.file.clone()),
        Fact::new("model SHA-256", "model_sha256", plan.model.sha256.clone()),
        Fact::new("elbow", "elbow", format!("{:?}", plan.elbow).to_lowercase()),
        Fact::new("sample period [s]", "dt", format!("{}", plan.dt)),
        Fact::new(
            "ramp accelerations in, out [m/s²]",
            "ramp_acceleration",
            format!(
                "{:.4}, {:.4}",
                plan.ramp_acceleration[0], plan.ramp_acceleration[1]
            ),
        ),
    ]
}

/// The plan's path by name ("unnamed" when its spec has none).
fn path_name(plan: &Plan) -> String {
    plan.path
        .name
        .clone()
        .unwrap_or_else(|| "unnamed path".into())
}

/// The figure `file` of `dir`, inlined.
fn figure(dir: &Path, file: &str, caption: &str) -> Result<Figure> {
    let path = dir.join(file);
    let text = std::fs::read_to_string(&path).map_err(io(&path))?;
    // the XML declaration is not allowed inside HTML
    let svg = match text.find("<svg") {
        Some(at) => text[at..].to_string(),
        None => text,
    };
    Ok(Figure {
        file: file.into(),
        caption: caption.into(),
        svg,
    })
}

/// The files of `dir` the page links to: every file there but the page, sorted.
fn folder_files(dir: &Path) -> Result<Vec<String>> {
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .map_err(io(dir))?
        .filter_map(|e| e.ok())
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|name| name != REPORT_FILE)
        .collect();
    files.sort();
    Ok(files)
}

/// Renders `page` into `dir`/report.html.
fn write(dir: &Path, page: &Page) -> Result<()> {
    let path = dir.join(REPORT_FILE);
    let html = page.render().map_err(|source| Error::Template {
        path: path.clone(),
        source,
    })?;
    std::fs::write(&path, html).map_err(io(&path))
}

/// The per-joint rows of a fig8 run.
fn joint_rows(summary: &Fig8Summary) -> Vec<Row> {
    summary
        .joints
        .iter()
        .enumerate()
        .map(|(j, s)| Row {
            // over its limit (the gate's failure is one of these)
            flagged: s.peak_torque_ratio > 1.0,
            cells: vec![
                format!("{}", j + 1),
                format!("{:.4}", s.peak_torque_ratio),
                format!("{:+.2}", 100.0 * s.overshoot_above_planned),
                format!("{:.3}", s.peak_time_s),
                format!("{:.3e}", s.rms_tracking_error_rad),
                format!("{:.3e}", s.max_tracking_error_rad),
                format!("{:.3}", s.time_in_creep_band_s),
            ],
        })
        .collect()
}

/// The hand's figures of a fig8 run.
fn hand_facts(summary: &Fig8Summary) -> Vec<Fact> {
    vec![
        Fact::new(
            "max distance from the plan's point on the path [mm]",
            "max_hand_deviation_mm",
            format!("{:.4}", summary.max_hand_deviation_mm),
        ),
        Fact::new(
            "speed error RMS [%]",
            "hand_speed_error_rms_pct",
            format!("{:.3}", summary.hand_speed_error_rms_pct),
        ),
        Fact::new(
            "speed error max [%]",
            "hand_speed_error_max_pct",
            format!("{:.3}", summary.hand_speed_error_max_pct),
        ),
    ]
}

/// The rows of the margins `validate` tried, by margin (with `range`, the worst peak over the
/// servo range last).
fn trial_rows(trials: &[Trial], joints: usize, range: bool) -> Vec<Row> {
    crate::validate::by_margin(trials)
        .iter()
        .map(|t| {
            let mut cells = vec![
                format!("{:.4}", t.margin),
                t.speed.map_or("no plan".into(), |v| format!("{v:.4}")),
            ];
            match &t.peak_torque_ratio {
                Some(r) => cells.extend(r.iter().map(|x| format!("{x:.4}"))),
                None => cells.extend(vec![String::new(); joints]),
            }
            if range {
                cells.push(t.servo_peak.map_or(String::new(), |p| format!("{p:.4}")));
            }
            Row {
                flagged: !t.pass,
                cells,
            }
        })
        .collect()
}

/// The rows of the servos of a range a plan was run at: the servo, then the peak
/// |tau| / tau_lim per joint.
fn servo_rows(servos: &[(Servo, Fig8Summary)]) -> Vec<Row> {
    servos
        .iter()
        .map(|(servo, s)| {
            let mut cells = vec![servo.to_string()];
            cells.extend(
                s.joints
                    .iter()
                    .map(|j| format!("{:.4}", j.peak_torque_ratio)),
            );
            Row {
                flagged: !s.pass,
                cells,
            }
        })
        .collect()
}

/// The banner over a servo range where the settings' servo passed and some servo of the range
/// did not: how many fail, the worst and the joint it drives furthest.
fn range_banner(servos: &[(Servo, Fig8Summary)]) -> Option<String> {
    let v = verdict(servos);
    let (servo, j, r) = v.worst.filter(|_| !v.pass())?;
    Some(format!(
        "FAIL over the servo range: {} of {} servos exceed τ_lim; the worst, {servo}, drives joint {} to {r:.4} of it",
        v.failed,
        v.total,
        j + 1
    ))
}

/// How far the validated plan's speed lies below the speed planned at the smallest margin
/// tried, % of the latter; none without trials.
fn below_least_margin(plan: &Plan, trials: &[Trial]) -> Option<Fact> {
    let (margin, below) = crate::validate::below_least_margin(plan.hand_speed, trials)?;
    Some(Fact::new(
        &format!("below the speed planned at margin {margin:.4} [%]"),
        "below_least_margin_pct",
        format!("{below:.1}"),
    ))
}

/// report.html of a fig8 run (`sim`, or `validate` with the margins it tried) into `dir`,
/// after its figures and files are written there.
pub fn write_fig8_page(
    dir: &Path,
    plan: &Plan,
    summary: &Fig8Summary,
    (trials, servos): (&[Trial], &[(Servo, Fig8Summary)]),
) -> Result<()> {
    let ratios: Vec<f64> = summary.joints.iter().map(|j| j.peak_torque_ratio).collect();
    let times: Vec<f64> = summary.joints.iter().map(|j| j.peak_time_s).collect();
    let title = if trials.is_empty() {
        format!("sim: {} plan of {}", plan.method, path_name(plan))
    } else {
        format!(
            "validate: {} on {}, the fastest margin the harness accepts",
            plan.method,
            path_name(plan)
        )
    };
    let mut facts = plan_facts(plan);
    facts.extend(below_least_margin(plan, trials));
    facts.push(Fact::new(
        "physics steps",
        "steps",
        summary.steps.to_string(),
    ));
    facts.extend(settings("servo", &summary.config));
    let figures = vec![
        figure(
            dir,
            "fig8.svg",
            "joint angles, speeds and torques: plan against the simulated response (the paper's Fig. 8)",
        )?,
        figure(dir, "hand.svg", "the hand's path, planned and simulated")?,
    ];
    let n = summary.joints.len();
    // the settings' servo first; where it passes, the range's verdict
    let over = range_banner(servos).filter(|_| summary.pass);
    let trial_range = trials.iter().any(|t| t.servo_peak.is_some());
    let page = Page {
        title: &title,
        pass: summary.pass && over.is_none(),
        banner: over.unwrap_or_else(|| banner(&ratios, Some(&times), summary.pass)),
        joint_header: JOINT_HEADER.to_vec(),
        joints: joint_rows(summary),
        hand: hand_facts(summary),
        trial_joints: if trials.is_empty() {
            vec![]
        } else {
            (1..=n).collect()
        },
        trial_range,
        trials: trial_rows(trials, n, trial_range),
        servo_joints: if servos.is_empty() {
            vec![]
        } else {
            (1..=n).collect()
        },
        servos: servo_rows(servos),
        facts,
        figures,
        files: folder_files(dir)?,
    };
    write(dir, &page)
}

/// report.html of a fig6 run (the hand held still while the elbow swings) into `dir`.
pub fn write_fig6_page(dir: &Path, summary: &Fig6Summary) -> Result<()> {
    let ratios = summary.peak_torque_ratio.to_vec();
    let joints = ratios
        .iter()
        .enumerate()
        .map(|(j, r)| Row {
            flagged: *r > 1.0,
            cells: vec![format!("{}", j + 1), format!("{r:.4}")],
        })
        .collect();
    let relative = |name: &str, key: &str, v: f64| Fact::new(name, key, format!("{v:.4}"));
    let mut facts = settings("scenario", &summary.scenario);
    facts.extend(settings("servo", &summary.config));
    let page = Page {
        title: "sim: fig6, the hand held still while the elbow swings",
        pass: summary.pass,
        banner: banner(&ratios, None, summary.pass),
        joint_header: JOINT_HEADER[..2].to_vec(),
        joints,
        hand: vec![
            relative("Rx estimate: RMS error / range", "rx_rms_rel", summary.rx_rms_rel),
            relative("Rv estimate: RMS error / range", "rv_rms_rel", summary.rv_rms_rel),
            relative("Ra estimate: RMS error / range", "ra_rms_rel", summary.ra_rms_rel),
        ],
        trial_joints: vec![],
        trial_range: false,
        trials: vec![],
        servo_joints: vec![],
        servos: vec![],
        facts,
        figures: vec![figure(
            dir,
            "fig6.svg",
            "the redundant state estimated from the encoders against the reference (the paper's Fig. 6)",
        )?],
        files: folder_files(dir)?,
    };
    write(dir, &page)
}
