//! `plan --info`: what a model declares (the Table I arm's parameters, or any chain arm's
//! joints, task, Sigma, start key, limits, friction and ranges), the path's geometry, and how
//! the arm meets the path (the Table I arm's reach, a chain arm's path followed from its start
//! key).

use crate::arm::Arm;
use crate::multibody::placed::Followed;
use crate::multibody::robot::Robot;
use crate::path::{HandPath, SegmentSpec};
use std::fmt::Write;

/// A table of the arm's parameters as read from the model, one row per joint.
pub fn arm_summary(arm: &Arm, model_file: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "model {model_file} (MuJoCo {})",
        crate::mujoco::version()
    );
    let _ = writeln!(
        out,
        "  joint  length_m  mass_kg  cog_m    inertia_kgm2  tau_lim_Nm  qd_lim_rad/s  coulomb_Nm  viscous_Nms/rad  peak_Nm"
    );
    for i in 0..3 {
        let _ = writeln!(
            out,
            "  {:<5}  {:<8.4}  {:<7.3}  {:<7.4}  {:<12.3e}  {:<10.3}  {:<12.2}  {:<10.2}  {:<15.2}  {:.3}",
            i + 1,
            arm.length[i],
            arm.mass[i],
            arm.com[i][0],
            arm.inertia[i],
            arm.torque_limit[i],
            arm.velocity_limit[i],
            arm.coulomb[i],
            arm.viscous[i],
            arm.peak_torque[i]
        );
    }
    let (rmin, rmax) = arm.reach();
    let _ = writeln!(out, "  hand reach: {rmin:.3}..{rmax:.3} m from the base");
    out
}

/// The path's length, segments and junctions, and whether the arm reaches every point.
pub fn path_summary(path: &HandPath, arm: &Arm) -> String {
    let mut out = path_summary_plain(path);
    let reach = match path.check_reach(arm.reach(), 1e-3) {
        Ok(()) => "every point within reach".to_string(),
        Err(e) => e.to_string(),
    };
    let _ = writeln!(out, "  {reach}");
    out
}

/// The path's geometry: length, segments, the tightest arc, its ends (m, in its own plane),
/// and its work frame when it has one.
pub fn path_summary_plain(path: &HandPath) -> String {
    let mut out = String::new();
    let arcs: Vec<f64> = path
        .spec
        .segments
        .iter()
        .filter_map(|s| match s {
            SegmentSpec::Arc(a) => Some(a.radius),
            SegmentSpec::Line(_) => None,
        })
        .collect();
    let _ = writeln!(
        out,
        "path {}: length {:.4} m, {} segments ({} lines, {} arcs), {} curvature junctions",
        path.name(),
        path.length,
        path.segments.len(),
        path.segments.len() - arcs.len(),
        arcs.len(),
        path.junctions().len()
    );
    if let Some(min) = arcs.iter().copied().reduce(f64::min) {
        let _ = writeln!(out, "  tightest arc radius {:.1} mm", min * 1e3);
    }
    let start = path.point(0.0).f;
    let end = path.point(path.length).f;
    let _ = writeln!(
        out,
        "  from ({:.4}, {:.4}) m to ({:.4}, {:.4}) m",
        start.x, start.y, end.x, end.y
    );
    if let Some(f) = &path.spec.frame {
        let _ = writeln!(
            out,
            "  in the work frame at ({:.4}, {:.4}, {:.4}) m, roll/pitch/yaw ({:.2}, {:.2}, {:.2}) deg",
            f.origin[0], f.origin[1], f.origin[2], f.rpy_deg[0], f.rpy_deg[1], f.rpy_deg[2]
        );
    }
    out
}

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
