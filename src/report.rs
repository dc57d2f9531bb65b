//! Human-readable summaries of what the tool works with (model, path).

use crate::arm::Arm;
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
    let reach = match path.check_reach(arm, 1e-3) {
        Ok(()) => "every point within reach".to_string(),
        Err(e) => e.to_string(),
    };
    let _ = writeln!(out, "  {reach}");
    out
}
