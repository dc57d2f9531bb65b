//! The figures of a simulation run, as a person judges them: fig8.svg (per joint the angle,
//! the speed, the torque with the plan in grey and the response in colour, and a thin
//! panel of response minus plan against the margin band; chain lines where the constant-speed
//! motion starts and ends), hand.svg (the path at equal scales with the arm drawn every 50 ms
//! and the section boundaries circled, the hand speed, and the hand's distance from the path,
//! to its nearest point, along s in micrometres) and fig6.svg.

use super::plots::{Figure, Key, Panel, Series};
use crate::error::Result;
use crate::path::HandPath;
use crate::plan::{Phase, Plan};
use crate::sim::arm::SimArm;
use crate::sim::harness::Outcome;
use crate::sim::scenario::Fig6Reference;
use std::path::Path;

/// The arm is drawn this often along the motion, s.
const STICK_PERIOD: f64 = 0.05;

/// A named line.
fn line(name: &str, reference: bool, points: Vec<(f64, f64)>) -> Series {
    Series {
        name: name.to_string(),
        points,
        reference,
    }
}

/// The times where the constant-speed motion starts and ends (the first sample on the path,
/// the first after it), s.
fn phase_marks(plan: &Plan) -> Vec<f64> {
    (1..plan.phase.len())
        .filter(|&k| plan.phase[k] != plan.phase[k - 1])
        .map(|k| plan.t[k])
        .collect()
}

/// The arc lengths where the sections meet, and where the first starts and the last ends, m.
fn section_marks(plan: &Plan) -> Vec<f64> {
    let mut s: Vec<f64> = plan.sections.iter().map(|x| x.s0).collect();
    s.extend(plan.sections.last().map(|x| x.s1));
    s
}

/// The joint panels of fig8.svg, row by row: angle, speed, torque, response - plan.
fn joint_panels(arm: &SimArm, plan: &Plan, out: &Outcome) -> Vec<Panel> {
    let rec = &out.record;
    let t = &rec.t;
    let col = |v: &dyn Fn(usize) -> f64| (0..t.len()).map(|k| (t[k], v(k))).collect::<Vec<_>>();
    let marks = phase_marks(plan);
    let panel = |title: String, series: Vec<Series>, limits: Vec<f64>| Panel {
        title,
        series,
        limits,
        marks: marks.clone(),
        ..Panel::default()
    };
    // plan (grey) and response (in colour) of one quantity
    let pair = |p: &dyn Fn(usize) -> f64, r: &dyn Fn(usize) -> f64| {
        vec![line("plan", true, col(p)), line("response", false, col(r))]
    };
    let mut ps = Vec::new();
    for j in 0..arm.joints() {
        let series = pair(&|k| plan.q[k][j], &|k| rec.q[k][j]);
        ps.push(panel(
            format!("joint {} angle [rad]", j + 1),
            series,
            vec![],
        ));
    }
    for j in 0..arm.joints() {
        let lim = arm.velocity_limit[j];
        let series = pair(&|k| plan.qd[k][j], &|k| rec.qd_est[k][j]);
        let near = plan.qd.iter().any(|v| v[j].abs() > 0.5 * lim);
        let limits = if near { vec![-lim, lim] } else { vec![] };
        let title = format!("joint {} speed [rad/s] (the observer's)", j + 1);
        ps.push(panel(title, series, limits));
    }
    for j in 0..arm.joints() {
        let lim = arm.torque_limit[j];
        let series = pair(&|k| plan.tau[k][j], &|k| rec.tau[k][j]);
        ps.push(panel(
            format!("joint {} torque [N m]", j + 1),
            series,
            vec![-lim, lim],
        ));
    }
    for j in 0..arm.joints() {
        // the room between the planned bound and tau_lim: margin * tau_lim
        let room = plan.torque_margin * arm.torque_limit[j];
        let series = vec![line(
            "response - plan",
            false,
            col(&|k| rec.tau[k][j] - plan.tau[k][j]),
        )];
        ps.push(Panel {
            band: Some(room),
            ..panel(
                format!("joint {} response - plan [N m]", j + 1),
                series,
                vec![],
            )
        });
    }
    ps
}

/// fig8.svg (the paper's Fig. 8).
pub fn fig8_svg(dir: &Path, arm: &SimArm, plan: &Plan, out: &Outcome) -> Result<()> {
    let title = format!(
        "Fig. 8: {} plan at {:.4} m/s, margin {}: plan and simulated response",
        plan.method, plan.hand_speed, plan.torque_margin
    );
    Figure {
        title: &title,
        grid: (4, arm.joints()),
        row_heights: &[220, 220, 260, 170],
        x_label: "t [s]",
        panels: &joint_panels(arm, plan, out),
        keys: &[
            Key::Limits("limit (qd_lim, tau_lim)"),
            Key::Band("margin band: tau_lim - planned bound"),
            Key::Marks("constant speed starts / ends"),
        ],
    }
    .write(&dir.join("fig8.svg"))
}

/// The hand path panel: plan and response in the plane at equal scales, the arm every
/// [`STICK_PERIOD`] along the plan, the section boundaries circled.
fn path_panel(arm: &SimArm, plan: &Plan, path: &HandPath, out: &Outcome) -> Panel {
    let rec = &out.record;
    let xy = |q: &Vec<f64>| {
        let p = arm.hand(q);
        (p.x, p.y)
    };
    let every = ((STICK_PERIOD / plan.dt).round() as usize).max(1);
    let sticks = (0..plan.q.len())
        .step_by(every)
        .map(|k| arm.stick(&plan.q[k]))
        .collect();
    let dots = section_marks(plan)
        .into_iter()
        .map(|s| {
            let p = path.point(s).f;
            (p.x, p.y)
        })
        .collect();
    Panel {
        title: "hand path (x, y) [m], the arm every 50 ms".into(),
        x_label: Some("x [m]".into()),
        series: vec![
            line("plan", true, plan.q.iter().map(xy).collect()),
            line("response", false, rec.q.iter().map(xy).collect()),
        ],
        sticks,
        dots,
        equal_aspect: true,
        ..Panel::default()
    }
}

/// hand.svg (the paper's Fig. 9, with the arm and the deviation along s).
pub fn hand_svg(dir: &Path, arm: &SimArm, plan: &Plan, out: &Outcome) -> Result<()> {
    let rec = &out.record;
    let path = HandPath::from_spec(plan.path.clone())?;
    let speed = |q: &[f64], qd: &[f64]| arm.hand_speed(q, qd);
    let n = rec.t.len();
    let sp = Panel {
        title: "hand speed [m/s]".into(),
        series: vec![
            line(
                "plan",
                true,
                (0..n)
                    .map(|k| (rec.t[k], speed(&plan.q[k], &plan.qd[k])))
                    .collect(),
            ),
            line(
                "response",
                false,
                (0..n)
                    .map(|k| (rec.t[k], speed(&rec.q[k], &rec.qd[k])))
                    .collect(),
            ),
        ],
        marks: phase_marks(plan),
        ..Panel::default()
    };
    let on_path = |k: &usize| plan.phase[*k] == Phase::Path;
    // the distance to the path's nearest point (across it), not to where the plan is along it
    let across = |k: usize| {
        let p = arm.hand(&rec.q[k]);
        let d = path.nearest(crate::arm::Vec2::new(p.x, p.y), plan.s[k]).1;
        // sqrt(d^2 + z^2): d in the plane to the nearest point, z off it (0 for the planar arm)
        (plan.s[k], (d * d + p.z * p.z).sqrt() * 1e6)
    };
    let dev = Panel {
        title: "the hand's distance from the path [µm]".into(),
        x_label: Some("s [m]".into()),
        series: vec![line(
            "response",
            false,
            (0..n).filter(on_path).map(across).collect(),
        )],
        marks: section_marks(plan),
        ..Panel::default()
    };
    let title = format!("Fig. 9: the hand at {:.4} m/s", plan.hand_speed);
    Figure {
        title: &title,
        grid: (1, 3),
        row_heights: &[420],
        x_label: "t [s]",
        panels: &[path_panel(arm, plan, &path, out), sp, dev],
        keys: &[
            Key::Sticks("arm (plan)"),
            Key::Dots("section boundaries"),
            Key::Marks("constant speed / section boundaries"),
        ],
    }
    .write(&dir.join("hand.svg"))
}

/// fig6.svg (the paper's Fig. 6): the redundant state's reference and its estimate from the
/// encoders.
pub fn fig6_svg(
    dir: &Path,
    reference: &Fig6Reference,
    out: &Outcome,
    est: &[[f64; 3]],
) -> Result<()> {
    let t = &out.record.t;
    let col = |v: &dyn Fn(usize) -> f64| (0..t.len()).map(|k| (t[k], v(k))).collect::<Vec<_>>();
    let names = ["Rx [rad]", "Rv [rad/s]", "Ra [rad/s²]"];
    let refs = [&reference.rx, &reference.rv, &reference.ra];
    let ps: Vec<Panel> = (0..3)
        .map(|i| Panel {
            title: names[i].to_string(),
            series: vec![
                line("reference", true, col(&|k| refs[i][k])),
                line("estimate", false, col(&|k| est[k][i])),
            ],
            ..Panel::default()
        })
        .collect();
    Figure {
        title: "Fig. 6: the redundant state with the hand held still, reference and estimate",
        grid: (3, 1),
        row_heights: &[],
        x_label: "t [s]",
        panels: &ps,
        keys: &[],
    }
    .write(&dir.join("fig6.svg"))
}
