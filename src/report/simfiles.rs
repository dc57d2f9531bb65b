//! What `sim` writes into its results folder: CSV (units in the headers), summary.json and the
//! SVG plots of the same, written into the staging folder of a [`crate::output::OutDir`] (which
//! swaps it in whole, so a failed run leaves no partial output).

use crate::error::{io, Error, Result};
use crate::plan::Plan;
use crate::sim::arm::SimArm;
use crate::sim::harness::Outcome;
use crate::sim::scenario::{Fig6Reference, Fig6Summary, Fig8Summary};
use crate::sim::servo_range::Servo;
use std::path::Path;

/// Writes a CSV file from a header and rows of numbers (shortest round-trip formatting).
fn write_csv(
    path: &Path,
    header: &[String],
    rows: impl Iterator<Item = Vec<String>>,
) -> Result<()> {
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let text = super::csv_text(path, &header, rows)?;
    std::fs::write(path, text).map_err(io(path))
}

fn json(path: &Path, value: &impl serde::Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(value).map_err(|source| Error::Json {
        what: path.display().to_string(),
        source,
    })?;
    std::fs::write(path, text + "\n").map_err(io(path))
}

/// The files a fig8 run (sim or validate) writes into its folder.
pub const FIG8_FILES: [&str; 6] = [
    "fig8.csv",
    "hand.csv",
    "summary.json",
    "fig8.svg",
    "hand.svg",
    super::page::REPORT_FILE,
];

/// The files a fig6 run writes into its folder.
pub const FIG6_FILES: [&str; 4] = [
    "fig6.csv",
    "summary.json",
    "fig6.svg",
    super::page::REPORT_FILE,
];

/// Every file a results folder of either scenario may hold ([`FIG8_FILES`] and
/// [`FIG6_FILES`]): a folder holding only these is replaced by the next run into it
/// ([`crate::output::OutDir`]).
pub fn run_files() -> Vec<&'static str> {
    let mut all: Vec<&'static str> = FIG8_FILES.to_vec();
    all.extend(FIG6_FILES.iter().filter(|f| !FIG8_FILES.contains(f)));
    all.push(CURVE_FILE);
    all.push(SERVO_RANGE_FILE);
    all
}

/// The margin curve `validate` writes beside its run's files.
pub const CURVE_FILE: &str = "curve.csv";

/// curve.csv: every margin `validate` tried, by margin: the planned speed (m/s, empty when no
/// motion was feasible), the simulated peak |tau| / tau_lim per joint and whether the gate
/// passed (and with a servo range, the worst peak over it).
pub fn write_curve(dir: &Path, joints: usize, trials: &[crate::validate::Trial]) -> Result<()> {
    let sorted = crate::validate::by_margin(trials);
    let mut header = vec!["margin".to_string(), "speed_m_per_s".to_string()];
    header.extend((1..=joints).map(|j| format!("peak_ratio_{j}")));
    header.push("pass".into());
    // with a servo range, its worst peak per trial last
    let range = trials.iter().any(|t| t.servo_peak.is_some());
    if range {
        header.push("servo_range_peak_ratio".into());
    }
    let rows = sorted.iter().map(|t| {
        let peaks = match &t.peak_torque_ratio {
            Some(r) => r.iter().map(|x| format!("{x:.4}")).collect(),
            None => vec![String::new(); joints],
        };
        let speed = t.speed.map_or(String::new(), |v| format!("{v:.4}"));
        let mut row = vec![format!("{:.4}", t.margin), speed];
        row.extend(peaks);
        row.push(t.pass.to_string());
        if range {
            row.push(t.servo_peak.map_or(String::new(), |p| format!("{p:.4}")));
        }
        row
    });
    write_csv(&dir.join(CURVE_FILE), &header, rows)
}

/// The runs `sim --servo-range` adds beside its run's files.
pub const SERVO_RANGE_FILE: &str = "servo_range.csv";

/// servo_range.csv: the plan run at every servo of the range, one row each: the servo (gain
/// factor, current lag in s, encoder counts per revolution, friction factor), the simulated
/// peak |tau| / tau_lim per joint and whether the gate passed.
pub fn write_servo_range(dir: &Path, joints: usize, runs: &[(Servo, Fig8Summary)]) -> Result<()> {
    let mut header: Vec<String> = [
        "gain_scale",
        "current_lag_s",
        "encoder_counts",
        "friction_scale",
    ]
    .map(String::from)
    .to_vec();
    header.extend((1..=joints).map(|j| format!("peak_ratio_{j}")));
    header.push("pass".into());
    let rows = runs.iter().map(|(servo, summary)| {
        let mut row = vec![
            f(servo.gain_scale),
            f(servo.current_lag),
            servo.encoder_counts.to_string(),
            f(servo.friction_scale),
        ];
        row.extend(
            summary
                .joints
                .iter()
                .map(|j| format!("{:.4}", j.peak_torque_ratio)),
        );
        row.push(summary.pass.to_string());
        row
    });
    write_csv(&dir.join(SERVO_RANGE_FILE), &header, rows)
}

fn f(x: f64) -> String {
    format!("{x}")
}

/// fig8.csv, hand.csv, summary.json, fig8.svg and hand.svg of a plan run, with the margins
/// `validate` tried (none from `sim`) curve.csv, with the servos of a range it was run at (none
/// without `--servo-range`) servo_range.csv, and last report.html over all of them.
pub fn write_fig8(
    dir: &Path,
    (arm, plan): (&SimArm, &Plan),
    out: &Outcome,
    summary: &Fig8Summary,
    (trials, servos): (&[crate::validate::Trial], &[(Servo, Fig8Summary)]),
) -> Result<()> {
    fig8_csv(dir, plan, out, summary.config.smoother_half_window)?;
    hand_csv(dir, arm, plan, out)?;
    json(&dir.join("summary.json"), summary)?;
    super::figures::fig8_svg(dir, arm, plan, out)?;
    super::figures::hand_svg(dir, arm, plan, out)?;
    if !trials.is_empty() {
        write_curve(dir, arm.joints(), trials)?;
    }
    if !servos.is_empty() {
        write_servo_range(dir, arm.joints(), servos)?;
    }
    super::page::write_fig8_page(dir, plan, summary, (trials, servos))
}

/// The phase of sample k as written in the plan file ("ramp_in", "path", "ramp_out").
fn phase_name(plan: &Plan, k: usize) -> String {
    serde_json::to_value(plan.phase[k])
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default()
}

/// fig8.csv: per joint q, qd and tau, reference against response, and with `half` > 0 the
/// offline smoother's qd and qdd (half window in samples).
fn fig8_csv(dir: &Path, plan: &Plan, out: &Outcome, half: usize) -> Result<()> {
    let rec = &out.record;
    let n = rec.t.len();
    let joints = rec.q.first().map_or(0, Vec::len);
    let smoothed: Vec<Vec<(f64, f64)>> = (0..joints)
        .map(|j| {
            crate::sim::observer::smooth(
                &rec.q.iter().map(|q| q[j]).collect::<Vec<_>>(),
                plan.dt,
                half,
            )
        })
        .collect();
    let mut header = vec!["t_s".to_string(), "phase".to_string()];
    for j in 1..=joints {
        let mut cols = vec![
            "q{j}_ref_rad",
            "q{j}_rad",
            "qd{j}_ref_rad_s",
            "qd{j}_est_rad_s",
            "tau{j}_plan_Nm",
            "tau{j}_Nm",
        ];
        if half > 0 {
            cols.extend(["qd{j}_smooth_rad_s", "qdd{j}_smooth_rad_s2"]);
        }
        header.extend(cols.iter().map(|c| c.replace("{j}", &j.to_string())));
    }
    let rows = (0..n).map(|k| {
        let mut r = vec![f(rec.t[k]), phase_name(plan, k)];
        for (j, sm) in smoothed.iter().enumerate() {
            r.extend(
                [
                    plan.q[k][j],
                    rec.q[k][j],
                    plan.qd[k][j],
                    rec.qd_est[k][j],
                    plan.tau[k][j],
                    rec.tau[k][j],
                ]
                .map(f),
            );
            if half > 0 {
                r.extend([f(sm[k].0), f(sm[k].1)]);
            }
        }
        r
    });
    write_csv(&dir.join("fig8.csv"), &header, rows)
}

/// hand.csv (Fig. 9): the hand's position in the work frame (x, y in the path's plane; z off
/// it, for arms other than the planar Table I arm) and speed, reference against response.
fn hand_csv(dir: &Path, arm: &SimArm, plan: &Plan, out: &Outcome) -> Result<()> {
    let rec = &out.record;
    let spatial = arm.planar_arm().is_none();
    let mut header: Vec<String> = ["t_s", "phase", "x_ref_m", "y_ref_m"]
        .map(String::from)
        .to_vec();
    if spatial {
        header.push("z_ref_m".into());
    }
    header.extend(["x_m", "y_m"].map(String::from));
    if spatial {
        header.push("z_m".into());
    }
    header.extend(["speed_ref_m_s", "speed_m_s"].map(String::from));
    let coordinates = |p: nalgebra::Vector3<f64>| {
        let mut c = vec![f(p.x), f(p.y)];
        if spatial {
            c.push(f(p.z));
        }
        c
    };
    let rows = (0..rec.t.len()).map(|k| {
        let mut row = vec![f(rec.t[k]), phase_name(plan, k)];
        row.extend(coordinates(arm.hand(&plan.q[k])));
        row.extend(coordinates(arm.hand(&rec.q[k])));
        row.push(f(arm.hand_speed(&plan.q[k], &plan.qd[k])));
        row.push(f(arm.hand_speed(&rec.q[k], &rec.qd[k])));
        row
    });
    write_csv(&dir.join("hand.csv"), &header, rows)
}

/// fig6.csv, summary.json, fig6.svg and report.html of the self-motion verification.
pub fn write_fig6(
    dir: &Path,
    reference: &Fig6Reference,
    out: &Outcome,
    est: &[[f64; 3]],
    summary: &Fig6Summary,
) -> Result<()> {
    let t = &out.record.t;
    let header = [
        "t_s",
        "rx_ref_rad",
        "rx_est_rad",
        "rv_ref_rad_s",
        "rv_est_rad_s",
        "ra_ref_rad_s2",
        "ra_est_rad_s2",
    ]
    .map(String::from);
    let rows = (0..t.len()).map(|k| {
        vec![
            f(t[k]),
            f(reference.rx[k]),
            f(est[k][0]),
            f(reference.rv[k]),
            f(est[k][1]),
            f(reference.ra[k]),
            f(est[k][2]),
        ]
    });
    write_csv(&dir.join("fig6.csv"), &header, rows)?;
    json(&dir.join("summary.json"), summary)?;
    super::figures::fig6_svg(dir, reference, out, est)?;
    super::page::write_fig6_page(dir, summary)
}
