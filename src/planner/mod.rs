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

pub use crate::error::stop;
use crate::error::Result;
use crate::path::HandPath;
use crate::plan::{self, Plan, Section};
pub use chain::{Chain, EdgeState, Stats};
pub use config::{
    check_config, Method, PlannerConfig, RampConfig, SearchConfig, SectionMode, MIN_BINS,
};
pub use model::{ArmModel, VectorOf};
use motion::{Found, Generated, Motion};
pub use problem::Problem;
pub use progress::{Progress, Quiet};
use std::path::Path;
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

/// Plans the fastest constant-hand-speed motion of `arm` (any arm behind [`ArmModel`], with
/// Sigma `sigma`, n) along `path` with `config`'s method (the speeds tried reported to
/// `progress`).
pub fn plan_on<A: ArmModel>(
    arm: &A,
    sigma: VectorOf<A::Point>,
    path: &HandPath,
    config: &PlannerConfig,
    progress: &dyn Progress,
) -> Result<Planned<VectorOf<A::Point>>> {
    check_config(config)?;
    let problem = Problem::of(arm, path, &config.search, sigma);
    let (found, sections) = run_method(&problem, config, progress)?;
    let sigma = (0..arm.joints()).map(|i| sigma[i]).collect();
    Ok(Planned::of(found, sigma, sections))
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
        let absolute = std::path::absolute(model_file).ok();
        let mut plan = Plan {
            format: plan::FORMAT.to_string(),
            model: plan::ModelRef {
                file: model_file.display().to_string(),
                absolute: absolute.map(|a| a.display().to_string()),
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
            metadata_sha256: String::new(),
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
        };
        plan.metadata_sha256 = plan.metadata_digest();
        Ok(plan)
    }
}
