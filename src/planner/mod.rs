//! The planner: the paper's partitioned state-space path finding (Fig. 2), its two baselines,
//! and motion generation with ramps. It never depends on the simulator.
//!
//! Modules: `track` (the hand's motion sampled every dt), `step` (one interval of (10) with the
//! limits (13), (14) kept over it), `sections` (easy/difficult partitioning), `difficult` (15),
//! `easy` (Fig. 3, Fig. 4), `attempt` (one speed), `search` (Fig. 2), `baselines` (Ra = 0),
//! `motion` (tracing the result, ramps).

pub mod attempt;
pub mod auto;
pub mod baselines;
pub mod bound;
pub mod chain;
pub mod config;
pub mod difficult;
pub mod easy;
pub mod model;
pub mod motion;
pub mod optimal;
pub mod problem;
pub mod progress;
pub mod rest_to_rest;
pub mod search;
pub mod sections;
pub mod spatial;
pub mod speed;
pub mod step;
pub mod track;

use crate::arm::Arm;
pub use crate::error::stop;
use crate::error::Result;
use crate::path::HandPath;
use crate::plan::check::{check, CheckReport};
use crate::plan::{self, Plan, Section};
pub use chain::{Chain, EdgeState, Stats};
pub use config::{
    check_config, Method, PlannerConfig, RampConfig, SearchConfig, SectionMode, MIN_BINS,
};
use model::{ArmModel, VectorOf};
use motion::{Found, Generated, Motion};
pub use problem::Problem;
pub use progress::{Progress, Quiet};
use std::path::Path;
use std::sync::Arc;
pub use stop::{Binding, Failure, Stop};

/// A planned motion and how it was found.
#[derive(Debug, Clone)]
pub struct Planned<V = crate::arm::Vec3> {
    /// The motion, ramps included.
    pub motion: Motion<V>,
    /// Sigma (n): Rx = Sigma q.
    pub sigma: Vec<f64>,
    /// Constant hand speed reached, m/s.
    pub speed: f64,
    /// Elbow branch.
    pub elbow: crate::arm::Elbow,
    /// Sections used.
    pub sections: Vec<Section>,
    /// Search counters.
    pub stats: Stats,
}

/// Plans the fastest constant-hand-speed motion along `path` with the chosen method.
pub fn plan(
    arm: &Arm,
    path: &HandPath,
    config: &PlannerConfig,
    progress: &dyn Progress,
) -> Result<Planned> {
    check_config(config)?;
    path.check_reach(arm.reach(), 1e-3)?;
    let problem = Problem::new(arm, path, &config.search);
    let (found, sections) = run_method(&problem, config, progress)?;
    Ok(Planned::of(found, config.search.sigma.to_vec(), sections))
}

/// The sections `config`'s method plans over: the paper's (arcs with their leads, or measured
/// by [`auto::partition`]) for `proposed`, the whole path as one difficult section otherwise.
fn sections_for<A: ArmModel>(problem: &Problem<A>, config: &PlannerConfig) -> Vec<Section> {
    match config.method {
        Method::Proposed if config.sections == SectionMode::Auto => {
            auto::partition(problem, &config.search)
        }
        Method::Proposed => sections::partition(problem.path, config.lead),
        Method::Previous | Method::Ra0 | Method::Optimal => sections::whole(problem.path),
    }
}

/// What a method finds on arm `A`: its motion's joint vectors are the arm's own.
type FoundOn<A> = Found<VectorOf<<A as ArmModel>::Point>>;

/// `config`'s method on `problem` (any arm): what it found and the sections it used.
fn run_method<A: ArmModel>(
    problem: &Problem<A>,
    config: &PlannerConfig,
    progress: &dyn Progress,
) -> Result<(FoundOn<A>, Vec<Section>)> {
    let sections = sections_for(problem, config);
    let found = match config.method {
        Method::Ra0 => baselines::ra0(problem, &config.search, progress)?,
        Method::Optimal => optimal::optimal(problem, &config.search, config.bins, progress)?,
        Method::Proposed | Method::Previous => {
            search::search(problem, &sections, &config.search, progress)?
        }
    };
    Ok((found, sections))
}

impl<V> Planned<V> {
    /// What a method found (every method generated its motion, ramps included, when it
    /// accepted the chain), with Sigma (n) and the sections used.
    fn of(found: Found<V>, sigma: Vec<f64>, sections: Vec<Section>) -> Planned<V> {
        let Found {
            generated: Generated { chain, motion },
            stats,
        } = found;
        Planned {
            motion,
            sigma,
            speed: chain.speed,
            elbow: chain.elbow,
            sections,
            stats,
        }
    }
}

impl<V: std::ops::Index<usize, Output = f64>> Planned<V> {
    /// The plan file of this motion (samples every dt from t = 0), for `config`, the model
    /// file it was planned on and its path.
    pub fn plan_file(
        &self,
        config: &PlannerConfig,
        model_file: &Path,
        path: &HandPath,
    ) -> Result<Plan> {
        let planned = self;
        let samples = &planned.motion.samples;
        let dt = config.search.dt;
        let n = self.sigma.len();
        let arr = |v: &V| (0..n).map(|i| v[i]).collect::<Vec<f64>>();
        Ok(Plan {
            format: plan::FORMAT.to_string(),
            model: plan::ModelRef {
                file: model_file.display().to_string(),
                sha256: plan::sha256_file(model_file)?,
            },
            method: config.method.name().to_string(),
            hand_speed: planned.speed,
            torque_margin: config.search.margin,
            sigma: self.sigma.clone(),
            elbow: planned.elbow,
            dt,
            path: path.spec.clone(),
            sections: planned.sections.clone(),
            ramp_acceleration: [
                planned.motion.ramp_in_acceleration,
                planned.motion.ramp_out_acceleration,
            ],
            stats: serde_json::to_value(planned.stats).unwrap_or(serde_json::Value::Null),
            t: (0..samples.len()).map(|k| k as f64 * dt).collect(),
            s: samples.iter().map(|m| m.s).collect(),
            phase: samples.iter().map(|m| m.phase).collect(),
            q: samples.iter().map(|m| arr(&m.q)).collect(),
            qd: samples.iter().map(|m| arr(&m.qd)).collect(),
            qdd: samples.iter().map(|m| arr(&m.qdd)).collect(),
            tau: samples.iter().map(|m| arr(&m.tau)).collect(),
            rx: samples.iter().map(|m| m.rx).collect(),
            rv: samples.iter().map(|m| m.rv).collect(),
            ra: samples.iter().map(|m| m.ra).collect(),
        })
    }
}

/// The plan file of a planned motion ([`Planned::plan_file`]) once it has passed the
/// independent [`check`], with the check's report: what every command writes or simulates.
pub fn checked_plan(
    planned: &Planned,
    config: &PlannerConfig,
    model_file: &Path,
    path: &HandPath,
) -> Result<(Plan, CheckReport)> {
    let plan = planned.plan_file(config, model_file, path)?;
    let task = crate::multibody::task::Planar;
    let report = check(&plan, model_file, Some(Arc::new(task)))?;
    Ok((plan, report))
}

/// Plans the fastest constant-hand-speed motion of an N-joint arm read from its model along
/// `path`, with any method (the paper's search runs on the arm's seeded inverse kinematics).
fn plan_spatial<const N: usize>(
    robot: &crate::multibody::robot::Robot,
    path: &HandPath,
    config: &PlannerConfig,
    progress: &dyn Progress,
) -> Result<Planned<nalgebra::SVector<f64, N>>>
where
    nalgebra::Const<N>: crate::multibody::Factorable<N>,
{
    check_config(config)?;
    let arm = spatial::SpatialArm::<N>::new(robot, path)?;
    let problem = Problem::of(&arm, path, &config.search, arm.sigma());
    let (found, sections) = run_method(&problem, config, progress)?;
    Ok(Planned::of(found, robot.sigma.clone(), sections))
}

/// Plans `path` on the chain arm `robot` (any joint count in [`spatial::CHAIN_JOINTS`]) with
/// `config`'s method and checks the plan by MuJoCo against `model_file`
/// ([`crate::plan::check::check`], the hand judged by the robot's task):
/// the plan file and the check's report.
pub fn checked_plan_chain(
    robot: &crate::multibody::robot::Robot,
    path: &HandPath,
    config: &PlannerConfig,
    model_file: &Path,
    progress: &dyn Progress,
) -> Result<(Plan, CheckReport)> {
    spatial::with_planned_joints!(
        robot.chain.dof(),
        N => {
            let planned = plan_spatial::<N>(robot, path, config, progress)?;
            let plan = planned.plan_file(config, model_file, path)?;
            let task = Some(robot.task.clone());
            let report = check(&plan, model_file, task)?;
            Ok((plan, report))
        },
        Err(spatial::not_built(robot))
    )
}

/// The pointwise bound on the speed ([`bound::pointwise_bound_of`]) of the chain arm `robot`
/// (any joint count in [`spatial::CHAIN_JOINTS`]) along `path` every `ds` (m), with `margin`.
pub fn bound_chain(
    robot: &crate::multibody::robot::Robot,
    path: &HandPath,
    margin: f64,
    ds: f64,
) -> Result<Vec<bound::BoundPoint>> {
    spatial::with_planned_joints!(
        robot.chain.dof(),
        N => {
            let arm = spatial::SpatialArm::<N>::new(robot, path)?;
            Ok(bound::pointwise_bound_of(&arm, arm.sigma(), path, margin, ds))
        },
        Err(spatial::not_built(robot))
    )
}

/// The viable sets along `plan` ([`optimal::profile::profile_of_plan`]) of the chain arm
/// `robot` (any joint count in [`spatial::CHAIN_JOINTS`]) with `bins` Rx bins.
pub fn profile_chain(
    robot: &crate::multibody::robot::Robot,
    path: &HandPath,
    plan: &Plan,
    bins: usize,
) -> Result<Vec<optimal::profile::ProfilePoint>> {
    spatial::with_planned_joints!(
        robot.chain.dof(),
        N => {
            let arm = spatial::SpatialArm::<N>::new(robot, path)?;
            let problem = Problem::of(&arm, path, &SearchConfig::of_plan(plan), arm.sigma());
            Ok(optimal::profile::profile_of_plan(&problem, plan, bins))
        },
        Err(spatial::not_built(robot))
    )
}
