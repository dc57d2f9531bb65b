//! The Table I arm (3 joints in a horizontal plane, the hand's x and y) behind [`Robot`] and
//! behind the planner's [`ArmModel`]: its closed forms (`arm`, `redundancy`) plan, and the
//! check by MuJoCo (`plan::check`) judges the plans with the planar task.

use super::interface::Robot;
use crate::arm::{Arm, Elbow, Vec2, Vec3};
use crate::error::Result;
use crate::multibody::task::{Planar, Task};
use crate::path::HandPath;
use crate::plan::check::{check, CheckReport};
use crate::plan::Plan;
use crate::planner::bound::{pointwise_bound_of, BoundPoint};
use crate::planner::model::Family;
use crate::planner::optimal::profile::{profile_of_plan, ProfilePoint};
use crate::planner::{plan_on, ArmModel, Planned, PlannerConfig, Problem, Progress, SearchConfig};
use crate::redundancy::{state_rate, Configuration, RedundantPoint, TaskPoint, SIGMA_HAND_ANGLE};
use std::path::Path;
use std::sync::Arc;

/// The Table I arm.
#[derive(Debug, Clone)]
pub struct Table1(pub Arm);

/// Plans the fastest constant-hand-speed motion of the Table I arm along `path` with `config`'s
/// method (Sigma from its search settings), once every point of the path is within reach.
pub fn plan(
    arm: &Arm,
    path: &HandPath,
    config: &PlannerConfig,
    progress: &dyn Progress,
) -> Result<Planned> {
    crate::planner::check_config(config)?;
    path.check_reach(arm.reach(), 1e-3)?;
    plan_on(arm, Vec3::from(config.search.sigma), path, config, progress)
}

/// The plan file of a planned motion ([`Planned::plan_file`]) once it has passed the
/// independent [`check`] with the planar task, with the check's report.
pub fn checked_plan(
    planned: &Planned,
    config: &PlannerConfig,
    model_file: &Path,
    path: &HandPath,
) -> Result<(Plan, CheckReport)> {
    let plan = planned.plan_file(config, model_file, path)?;
    let report = check(&plan, model_file, Some(Arc::new(Planar)))?;
    Ok((plan, report))
}

/// The planning problem of `path` on the Table I arm under the search settings (margin, Sigma,
/// dt, ramps).
pub fn problem<'a>(arm: &'a Arm, path: &'a HandPath, config: &SearchConfig) -> Problem<'a, Arm> {
    Problem::of(arm, path, config, Vec3::from(config.sigma))
}

/// The pointwise bound on the speed of the Table I arm along the path every `ds` (m) and at
/// every curvature jump, under the planning limits with `margin`.
pub fn pointwise_bound(arm: &Arm, path: &HandPath, margin: f64, ds: f64) -> Vec<BoundPoint> {
    pointwise_bound_of(arm, Vec3::from(SIGMA_HAND_ANGLE), path, margin, ds)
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
        let problem = problem(&self.0, path, &SearchConfig::of_plan(plan));
        Ok(profile_of_plan(&problem, plan, bins))
    }
    fn summary(&self, model_file: &str, path: &HandPath) -> Result<String> {
        let arm = &self.0;
        Ok(super::summary::arm_summary(arm, model_file) + &super::summary::path_summary(path, arm))
    }
}

/// The Table I arm as the planner sees it: its closed-form configurations and points.
impl ArmModel for Arm {
    type Config = Configuration;
    type Point = RedundantPoint;

    fn joints(&self) -> usize {
        3
    }
    fn torque_limit(&self) -> [f64; 3] {
        self.torque_limit
    }
    fn velocity_limit(&self) -> [f64; 3] {
        self.velocity_limit
    }
    fn scaled(&self, limits: &[f64; 3], factor: f64) -> [f64; 3] {
        limits.map(|t| t * factor)
    }
    fn configuration(
        &self,
        sigma: &Vec3,
        _s: f64,
        r: &Vec2,
        rx: f64,
        branch: Elbow,
    ) -> Result<Configuration> {
        Configuration::new(self, sigma, r, rx, branch)
    }
    fn point(
        &self,
        sigma: &Vec3,
        config: Configuration,
        task: &TaskPoint,
        rv: f64,
    ) -> RedundantPoint {
        RedundantPoint::from_config(self, sigma, config, task, rv)
    }
    type FamilyParts = ();
    fn family(&self, config: Configuration, task: &TaskPoint) -> Family<Configuration, ()> {
        Family {
            config,
            task: *task,
            parts: (),
        }
    }
    fn family_point(
        &self,
        sigma: &Vec3,
        family: &Family<Configuration, ()>,
        rv: f64,
    ) -> RedundantPoint {
        self.point(sigma, family.config, &family.task, rv)
    }
    fn state_rate(
        &self,
        sigma: &Vec3,
        config: &Configuration,
        rd: &Vec2,
        rv: f64,
        ra: f64,
    ) -> [f64; 2] {
        state_rate(self, sigma, config, rd, rv, ra)
    }
    fn with_coulomb_sign(&self, p: &RedundantPoint, i: usize, sign: f64) -> RedundantPoint {
        p.with_coulomb_sign(self, i, sign)
    }
    fn rest_torque(&self, _config: &Configuration) -> Vec3 {
        // the arm moves in a horizontal plane: gravity exerts no joint torque
        Vec3::zeros()
    }
}
