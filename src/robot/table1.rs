//! The Table I arm (3 joints in a horizontal plane, the hand's x and y) behind [`Robot`]: its
//! closed forms (`arm`, `redundancy`) plan, and its own check (`plan::check`) judges the plans,
//! intervals and junctions included.

use super::interface::{Checked, Robot};
use crate::arm::Arm;
use crate::error::Result;
use crate::path::HandPath;
use crate::plan::check::{check, CheckReport};
use crate::plan::Plan;
use crate::planner::bound::{pointwise_bound, BoundPoint};
use crate::planner::optimal::profile::{profile_of_plan, ProfilePoint};
use crate::planner::{checked_plan, plan, PlannerConfig, Problem, Progress, SearchConfig};
use std::path::Path;

/// The Table I arm.
#[derive(Debug, Clone)]
pub struct Table1(pub Arm);

/// What the Table I arm's check measured.
fn checked(r: CheckReport) -> Checked {
    Checked {
        path_deviation_m: r.path_deviation_m,
        orientation_error_rad: None,
        speed_error: r.speed_error,
        tau_error: r.tau_error,
        torque_ratio: r.torque_ratio.to_vec(),
        interval_torque_ratio: Some(r.interval_torque_ratio.to_vec()),
        velocity_ratio: r.velocity_ratio.to_vec(),
        report: serde_json::to_value(&r).unwrap_or_default(),
    }
}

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
    ) -> Result<(Plan, Checked)> {
        let planned = plan(&self.0, path, config, progress)?;
        let (plan, report) = checked_plan(&planned, config, &self.0, model_file, path)?;
        Ok((plan, checked(report)))
    }
    fn check(&self, plan: &Plan, model_file: &Path) -> Result<Checked> {
        check(plan, &self.0, model_file).map(checked)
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
