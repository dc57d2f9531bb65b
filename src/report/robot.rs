//! `plan --info` for an arm the model declares (any n, `multibody::robot`): what it declares,
//! and how the path is followed from its start key.

use crate::multibody::placed::Followed;
use crate::multibody::robot::Robot;
use std::fmt::Write;

/// Numbers as "[a, b, ...]" with `digits` decimals.
fn list(v: &[f64], digits: usize) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.digits$}")).collect();
    format!("[{}]", items.join(", "))
}

/// The model's arm: joints, task, Sigma, start key, and per joint its limits, friction and
/// range.
pub fn robot_summary(robot: &Robot, model_file: &str) -> String {
    let mut out = String::new();
    let n = robot.chain.dof();
    let _ = writeln!(
        out,
        "model {model_file} (MuJoCo {}): {n} joints, task {} (m = {}), Sigma {}",
        crate::mujoco::version(),
        robot.task.name(),
        robot.task.rows(),
        list(&robot.sigma, 3)
    );
    if let Some(q) = &robot.start {
        let _ = writeln!(out, "  start key q = {} rad", list(q, 4));
    }
    let _ = writeln!(
        out,
        "  joint  tau_lim_Nm  qd_lim_rad/s  coulomb_Nm  viscous_Nms/rad  range_rad"
    );
    for (i, link) in robot.chain.links.iter().enumerate() {
        let range = link
            .range
            .map_or("none".to_string(), |(lo, hi)| format!("{lo:.4}..{hi:.4}"));
        let _ = writeln!(
            out,
            "  {:<5}  {:<10.2}  {:<12.4}  {:<10.3}  {:<15.3}  {range}",
            i + 1,
            robot.torque_limit[i],
            robot.velocity_limit[i],
            robot.coulomb[i],
            robot.viscous[i]
        );
    }
    out
}

/// The path followed at the start key's Rx: points, Newton iterations, each joint's span and
/// its nearest approach to its range.
pub fn follow_summary(robot: &Robot, followed: &Followed) -> String {
    let mut out = String::new();
    let rx = followed.q.first().map_or(0.0, |q| robot.rx(q));
    let spacing = followed.s.get(1).map_or(0.0, |s| s * 1e3);
    let _ = writeln!(
        out,
        "  followed from the start key by continuity at Rx = {rx:.4} rad: {} points {spacing:.2} mm apart, at most {} Newton iterations each",
        followed.q.len(),
        followed.most_iterations
    );
    for (i, link) in robot.chain.links.iter().enumerate() {
        let (lo, hi) = followed
            .q
            .iter()
            .map(|q| q[i])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
        let room = link.range.map_or(String::new(), |(rl, rh)| {
            format!(", {:.4} rad from its range", (lo - rl).min(rh - hi))
        });
        let _ = writeln!(out, "    joint {}: {lo:.4}..{hi:.4} rad{room}", i + 1);
    }
    out
}
