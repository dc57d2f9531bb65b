//! Any serial chain with one redundant DOF behind [`Robot`] (3 to 7 joints; a planar, pose or
//! axis task, or the caller's own): the chain planner at the arm's joint count, and the check
//! by MuJoCo alone (`plan::check`).

use super::interface::Robot;
use crate::error::Result;
use crate::multibody::placed::PlacedRobot;
use crate::multibody::robot::Robot as Chain;
use crate::multibody::task::Task;
use crate::path::HandPath;
use crate::plan::check::CheckReport;
use crate::plan::Plan;
use crate::planner::bound::BoundPoint;
use crate::planner::optimal::profile::ProfilePoint;
use crate::planner::{bound_chain, checked_plan_chain, profile_chain, PlannerConfig, Progress};
use std::path::Path;
use std::sync::Arc;

/// A chain arm read from its model.
#[derive(Debug, Clone)]
pub struct ChainArm(pub Chain);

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
    ) -> Result<(Plan, CheckReport)> {
        checked_plan_chain(&self.0, path, config, model_file, progress)
    }
    fn task(&self) -> Arc<dyn Task> {
        self.0.task.clone()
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
