//! The trait every arm is planned through ([`Robot`]).

use crate::error::Result;
use crate::multibody::task::Task;
use crate::path::HandPath;
use crate::plan::check::{check, check_consistency, CheckReport};
use crate::plan::Plan;
use crate::planner::bound::BoundPoint;
use crate::planner::optimal::profile::ProfilePoint;
use crate::planner::{PlannerConfig, Progress};
use std::path::Path;
use std::sync::Arc;

/// An arm with one redundant DOF as the commands use it.
pub trait Robot: std::fmt::Debug + Sync {
    /// Joints n.
    fn joints(&self) -> usize;
    /// Plans `path` with `config`'s method (the speeds tried reported to `progress`) and
    /// checks the plan independently (the plan records `model_file`, the arm's model): the
    /// plan file and what the check measured.
    fn checked_plan(
        &self,
        path: &HandPath,
        config: &PlannerConfig,
        model_file: &Path,
        progress: &dyn Progress,
    ) -> Result<(Plan, CheckReport)>;
    /// The task the hand follows (planar, pose, axis or the model's own), as the check
    /// judges it.
    fn task(&self) -> Arc<dyn Task>;
    /// The independent check of a plan file against `model_file` (`plan --check`).
    fn check(&self, plan: &Plan, model_file: &Path) -> Result<CheckReport> {
        check(plan, model_file, Some(self.task()))
    }
    /// The check's consistency part alone (the limits are what a simulation judges).
    fn check_consistency(&self, plan: &Plan, model_file: &Path) -> Result<CheckReport> {
        check_consistency(plan, model_file, Some(self.task()))
    }
    /// The pointwise upper bound on the speed along `path` every `ds` m, under the planning
    /// limits with `margin` (`plan --bound`).
    fn bound(&self, path: &HandPath, margin: f64, ds: f64) -> Result<Vec<BoundPoint>>;
    /// The optimal method's viable sets along `plan` with `bins` Rx bins (`plan --sets`).
    fn profile(&self, path: &HandPath, plan: &Plan, bins: usize) -> Result<Vec<ProfilePoint>>;
    /// What the model declares and how the arm meets `path` (`plan --info`; `model_file` as
    /// shown).
    fn summary(&self, model_file: &str, path: &HandPath) -> Result<String>;
}
