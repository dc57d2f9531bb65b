//! The trait every arm is planned through ([`Robot`]) and what its check reports
//! ([`Checked`]).

use crate::error::Result;
use crate::path::HandPath;
use crate::plan::Plan;
use crate::planner::bound::BoundPoint;
use crate::planner::optimal::profile::ProfilePoint;
use crate::planner::{PlannerConfig, Progress};
use std::path::Path;

/// What the independent check of a plan measured, for any arm.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Checked {
    /// Max hand distance from the path, m.
    pub path_deviation_m: f64,
    /// Max turn of the hand from the orientation its task holds, rad (`None`: the check of
    /// the Table I arm, whose task holds none).
    pub orientation_error_rad: Option<f64>,
    /// Max relative hand-speed error in the path phase.
    pub speed_error: f64,
    /// Max |plan tau - recomputed tau|, N m.
    pub tau_error: f64,
    /// Peak |tau| / limit per joint at the samples (n).
    pub torque_ratio: Vec<f64>,
    /// Peak |tau| / limit per joint inside the intervals (n), where the check judges them.
    pub interval_torque_ratio: Option<Vec<f64>>,
    /// Peak |qd| / qd_lim per joint (n).
    pub velocity_ratio: Vec<f64>,
    /// The check's whole report (its own fields), as `plan --check` prints it.
    pub report: serde_json::Value,
}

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
    ) -> Result<(Plan, Checked)>;
    /// The independent check of a plan file against `model_file` (`plan --check`).
    fn check(&self, plan: &Plan, model_file: &Path) -> Result<Checked>;
    /// The pointwise upper bound on the speed along `path` every `ds` m, under the planning
    /// limits with `margin` (`plan --bound`).
    fn bound(&self, path: &HandPath, margin: f64, ds: f64) -> Result<Vec<BoundPoint>>;
    /// The optimal method's viable sets along `plan` with `bins` Rx bins (`plan --sets`).
    fn profile(&self, path: &HandPath, plan: &Plan, bins: usize) -> Result<Vec<ProfilePoint>>;
    /// What the model declares and how the arm meets `path` (`plan --info`; `model_file` as
    /// shown).
    fn summary(&self, model_file: &str, path: &HandPath) -> Result<String>;
}
