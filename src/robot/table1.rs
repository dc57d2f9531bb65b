//! The Table I arm (3 joints in a horizontal plane, the hand's x and y) behind [`Robot`]: its
//! closed forms (`arm`, `redundancy`) plan, and the check by MuJoCo (`plan::check`) judges the
//! plans with the planar task.

use super::interface::Robot;
use crate::arm::Arm;
use crate::error::Result;
use crate::multibody::task::{Planar, Task};
use crate::path::HandPath;
use crate::plan::check::CheckReport;
use crate::plan::Plan;
use crate::planner::bound::{pointwise_bound, BoundPoint};
use crate::planner::optimal::profile::{profile_of_plan, ProfilePoint};
use crate::planner::{checked_plan, plan, PlannerConfig, Problem, Progress, SearchConfig};
use std::path::Path;
use std::sync::Arc;

/// The Table I arm.
#[derive(Debug, Clone)]
pub struct Table1(pub Arm);

impl Robot for Table1 {
    fn joints(&self) -> usize {
        3
    }
    fn checked_plan(
        &self,
        path: &HandPath,
        config: &PlannerConfig,
        model_file: &Path,
        progress: &dyn Progress,
    ) -> Result<(Plan, CheckReport)> {
        let planned = plan(&self.0, path, config, progress)?;
        checked_plan(&planned, config, model_file, path)
    }
    fn task(&self) -> Arc<dyn Task> {
        Arc::new(Planar)
    }
    fn bound(&self, path: &HandPath, margin: f64, ds: f64) -> Result<Vec<BoundPoint>> {
        Ok(pointwise_bound(&self.0, path, margin, ds))
    }
    fn profile(&self, path: &HandPath, plan: &Plan, bins: usize) -> Result<Vec<ProfilePoint>> {
        let problem = Problem::new(&self.0, path, &SearchConfig::of_plan(plan));
        Ok(profile_of_plan(&problem, plan, bins))
    }
    fn summary(&self, model_file: &str, path: &HandPath) -> Result<String> {
        let arm = &self.0;
        Ok(super::summary::arm_summary(arm, model_file) + &super::summary::path_summary(path, arm))
    }
}
