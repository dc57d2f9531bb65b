//! Any serial chain with one redundant DOF behind [`Robot`] (3 to 7 joints; a planar, pose or
//! axis task, or the caller's own): the chain planner at the arm's joint count, and the check
//! by MuJoCo alone (`plan::spatial_check`).

use super::interface::{Checked, Robot};
use crate::error::Result;
use crate::multibody::placed::PlacedRobot;
use crate::multibody::robot::Robot as Chain;
use crate::path::HandPath;
use crate::plan::spatial_check::{check_spatial_with, SpatialReport};
use crate::plan::Plan;
use crate::planner::bound::BoundPoint;
use crate::planner::optimal::profile::ProfilePoint;
use crate::planner::{bound_chain, checked_plan_chain, profile_chain, PlannerConfig, Progress};
use std::path::Path;

/// A chain arm read from its model.
#[derive(Debug, Clone)]
pub struct ChainArm(pub Chain);

/// What the check by MuJoCo measured.
fn checked(r: SpatialReport) -> Checked {
    Checked {
        path_deviation_m: r.path_deviation_m,
        orientation_error_rad: Some(r.orientation_error_rad),
        speed_error: r.speed_error,
        tau_error: r.tau_error,
        torque_ratio: r.torque_ratio.clone(),
        interval_torque_ratio: None,
        velocity_ratio: r.velocity_ratio.clone(),
        report: serde_json::to_value(&r).unwrap_or_default(),
    }
}

impl Robot for ChainArm {
    fn joints(&self) -> usize {
        self.0.chain.dof()
    }
    fn checked_plan(
        &self,
        path: &HandPath,
        config: &PlannerConfig,
        model_file: &Path,
        progress: &dyn Progress,
    ) -> Result<(Plan, Checked)> {
        let (plan, report) = checked_plan_chain(&self.0, path, config, model_file, progress)?;
        Ok((plan, checked(report)))
    }
    fn check(&self, plan: &Plan, model_file: &Path) -> Result<Checked> {
        check_spatial_with(plan, model_file, Some(self.0.task.clone())).map(checked)
    }
    fn bound(&self, path: &HandPath, margin: f64, ds: f64) -> Result<Vec<BoundPoint>> {
        bound_chain(&self.0, path, margin, ds)
    }
    fn profile(&self, path: &HandPath, plan: &Plan, bins: usize) -> Result<Vec<ProfilePoint>> {
        profile_chain(&self.0, path, plan, bins)
    }
    fn summary(&self, model_file: &str, path: &HandPath) -> Result<String> {
        let robot = &self.0;
        let followed = PlacedRobot::new(robot, path.spec.frame).follow(path, 1e-3)?;
        Ok(super::summary::robot_summary(robot, model_file)
            + &super::summary::path_summary_plain(path)
            + &super::summary::follow_summary(robot, &followed))
    }
}
