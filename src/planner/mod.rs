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
pub mod difficult;
pub mod easy;
pub mod motion;
pub mod optimal;
pub mod search;
pub mod sections;
pub mod step;
pub mod track;

use crate::arm::Arm;
use crate::error::{Error, Result};
use crate::path::HandPath;
use motion::Motion;
use search::{Progress, SearchConfig, Stats};
use sections::Section;

/// Which planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// The paper's method: partitioned into easy and difficult sections.
    Proposed,
    /// The method of [3]: the whole path one difficult section.
    Previous,
    /// The general method: Ra = 0 with the best initial Rx.
    Ra0,
    /// Beyond the paper: the viable set over (Rx, Rv) backwards from the free end, bisection
    /// on the speed, the motion extracted through it.
    Optimal,
}

impl Method {
    /// The name written in plans and tables.
    pub fn name(self) -> &'static str {
        match self {
            Method::Proposed => "proposed",
            Method::Previous => "previous",
            Method::Ra0 => "ra0",
            Method::Optimal => "optimal",
        }
    }
}

/// Everything a planning run needs besides the arm and the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerConfig {
    /// The method.
    pub method: Method,
    /// Search settings (speed schedule, grid, margin, dt).
    pub search: SearchConfig,
    /// Lead before and after each arc in a difficult section, m (manual sections).
    pub lead: f64,
    /// How the proposed method's sections are chosen.
    pub sections: SectionMode,
    /// Rx bins per branch of the optimal method's viable sets.
    pub bins: usize,
}

/// How the proposed method partitions the path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum SectionMode {
    /// Each arc plus a lead before and after it.
    Manual,
    /// Where the natural (Ra = 0) motion breaks a limit, measured (`auto`).
    Auto,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            method: Method::Proposed,
            search: SearchConfig::default(),
            lead: 0.01,
            sections: SectionMode::Manual,
            bins: 64,
        }
    }
}

/// A planned motion and how it was found.
#[derive(Debug, Clone)]
pub struct Planned {
    /// The motion, ramps included.
    pub motion: Motion,
    /// Constant hand speed reached, m/s.
    pub speed: f64,
    /// Elbow branch.
    pub elbow: crate::arm::Elbow,
    /// Sections used.
    pub sections: Vec<Section>,
    /// Search counters.
    pub stats: Stats,
}

/// Fewest Rx bins per branch the optimal method accepts.
pub const MIN_BINS: usize = 8;

/// Every setting of `c` in its range (an [`Error::Setting`] naming the first that is not).
pub fn check_config(c: &PlannerConfig) -> Result<()> {
    let s = &c.search;
    let positive = |x: f64| x > 0.0 && x.is_finite();
    let checks: [(&'static str, f64, bool, &'static str); 14] = [
        ("dt", s.dt, positive(s.dt), "> 0 s"),
        (
            "resolution",
            s.resolution,
            positive(s.resolution),
            "> 0 m/s",
        ),
        ("grid Rx spacing", s.grid[0], positive(s.grid[0]), "> 0 rad"),
        (
            "grid Rv spacing",
            s.grid[1],
            positive(s.grid[1]),
            "> 0 rad/s",
        ),
        ("keep", s.keep as f64, s.keep >= 1, ">= 1 edge state"),
        (
            "tries per terminal",
            s.tries_per_terminal as f64,
            s.tries_per_terminal >= 1,
            ">= 1",
        ),
        (
            "ramp hold",
            s.ramp.hold,
            s.ramp.hold >= 0.0 && s.ramp.hold.is_finite(),
            ">= 0 s",
        ),
        (
            "margin",
            s.margin,
            (0.0..1.0).contains(&s.margin),
            "0 <= margin < 1",
        ),
        (
            "initial speed",
            s.initial_speed,
            s.initial_speed > 0.0 && s.initial_speed.is_finite(),
            "> 0 m/s",
        ),
        (
            "lowest speed",
            s.lowest_speed,
            s.lowest_speed > 0.0 && s.lowest_speed.is_finite(),
            "> 0 m/s",
        ),
        (
            "speed step",
            s.speed_step,
            s.speed_step > 0.0 && s.speed_step.is_finite(),
            "> 0 m/s",
        ),
        (
            "lead",
            c.lead,
            c.lead >= 0.0 && c.lead.is_finite(),
            ">= 0 m",
        ),
        (
            "ramp acceleration",
            s.ramp.acceleration,
            s.ramp.acceleration > 0.0 && s.ramp.acceleration.is_finite(),
            "> 0 m/s^2",
        ),
        (
            "bins",
            c.bins as f64,
            c.bins >= MIN_BINS,
            ">= 8 Rx bins per branch (0.8 rad apart at most)",
        ),
    ];
    for (name, value, ok, reason) in checks {
        if !ok {
            return Err(Error::Setting {
                name,
                value,
                reason,
            });
        }
    }
    Ok(())
}

/// Plans the fastest constant-hand-speed motion along `path` with the chosen method.
pub fn plan(
    arm: &Arm,
    path: &HandPath,
    config: &PlannerConfig,
    progress: &dyn Progress,
) -> Result<Planned> {
    check_config(config)?;
    path.check_reach(arm, 1e-3)?;
    let sections = match config.method {
        Method::Proposed if config.sections == SectionMode::Auto => {
            auto::partition(arm, path, &config.search)
        }
        Method::Proposed => sections::partition(path, config.lead),
        Method::Previous | Method::Ra0 | Method::Optimal => sections::whole(path),
    };
    let ((chain, motion), stats) = match config.method {
        Method::Ra0 => (
            baselines::ra0(arm, path, &config.search, progress)?,
            Stats::default(),
        ),
        Method::Optimal => {
            let (generated, s) =
                optimal::optimal(arm, path, &config.search, config.bins, progress)?;
            (
                generated,
                Stats {
                    speeds: s.speeds,
                    ..Stats::default()
                },
            )
        }
        _ => {
            let r = search::search(arm, path, &sections, &config.search, progress)?;
            ((r.chain, r.motion), r.stats)
        }
    };
    // every method generated its motion (ramps included) when it accepted the chain
    Ok(Planned {
        motion,
        speed: chain.speed,
        elbow: chain.elbow,
        sections,
        stats,
    })
}
