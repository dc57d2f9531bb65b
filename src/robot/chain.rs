//! Any serial chain with one redundant DOF behind [`Robot`] (3 to 7 joints; a planar, pose or
//! axis task, or the caller's own): the chain planner at the arm's joint count, and the check
//! by MuJoCo alone (`plan::check`).

use super::interface::Robot;
use crate::error::Result;
use crate::multibody::placed::PlacedRobot;
use crate::multibody::robot::Robot as Chain;
use crate::multibody::task::Task;
use crate::path::HandPath;
use crate::plan::check::{check, CheckReport};
use crate::plan::Plan;
use crate::planner::bound::pointwise_bound_of;
use crate::planner::bound::BoundPoint;
use crate::planner::optimal::profile::profile_of_plan;
use crate::planner::optimal::profile::ProfilePoint;
use crate::planner::spatial::{not_built, with_planned_joints, SpatialArm};
use crate::planner::{check_config, plan_on, PlannerConfig, Problem, Progress, SearchConfig};
use std::path::Path;
use std::sync::Arc;

/// Plans `path` on the chain arm `robot` (any joint count in
/// [`crate::planner::spatial::CHAIN_JOINTS`]) with `config`'s method and checks the plan by
/// MuJoCo against `model_file` (the hand judged by the robot's task): the plan file and the
/// check's report.
pub fn checked_plan_chain(
    robot: &Chain,
    path: &HandPath,
    config: &PlannerConfig,
    model_file: &Path,
    progress: &dyn Progress,
) -> Result<(Plan, CheckReport)> {
    check_config(config)?;
    with_planned_joints!(
        robot.chain.dof(),
        N => {
            let arm = SpatialArm::<N>::new(robot, path)?;
            let planned = plan_on(&arm, arm.sigma(), path, config, progress)?;
            let plan = planned.plan_file(config, model_file, path)?;
            let report = check(&plan, model_file, Some(robot.task.clone()))?;
            Ok((plan, report))
        },
        Err(not_built(robot))
    )
}

/// The pointwise bound on the speed of the chain arm `robot` along `path` every `ds` (m), with
/// `margin`.
fn bound_chain(robot: &Chain, path: &HandPath, margin: f64, ds: f64) -> Result<Vec<BoundPoint>> {
    with_planned_joints!(
        robot.chain.dof(),
        N => {
            let arm = SpatialArm::<N>::new(robot, path)?;
            Ok(pointwise_bound_of(&arm, arm.sigma(), path, margin, ds))
        },
        Err(not_built(robot))
    )
}

/// The viable sets along `plan` of the chain arm `robot` with `bins` Rx bins.
fn profile_chain(
    robot: &Chain,
    path: &HandPath,
    plan: &Plan,
    bins: usize,
) -> Result<Vec<ProfilePoint>> {
    with_planned_joints!(
        robot.chain.dof(),
        N => {
            let arm = SpatialArm::<N>::new(robot, path)?;
            let problem = Problem::of(&arm, path, &SearchConfig::of_plan(plan), arm.sigma());
            Ok(profile_of_plan(&problem, plan, bins))
        },
        Err(not_built(robot))
    )
}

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
