//! Every setting of a planning run, with its default and its range: the method, the search
//! (speed schedule, edge-state grid, margin, dt), the ramps. A leaf: it depends on nothing else
//! of the planner.

use crate::error::Result;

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
    /// Beyond the paper: the viable set over (Rx, Rv) of the whole motion from rest to rest,
    /// backwards from the final rest, bisection on the speed, the motion extracted through it.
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

/// Settings of the search (defaults in [`SearchConfig::default`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchConfig {
    /// Sample period, s.
    pub dt: f64,
    /// Fraction of tau_lim held back while planning.
    pub margin: f64,
    /// First constant hand speed tried, m/s (the paper's 0.15).
    pub initial_speed: f64,
    /// Speed step, m/s (the paper's 0.01).
    pub speed_step: f64,
    /// Bisection resolution on the speed, m/s.
    pub resolution: f64,
    /// Lowest speed tried before giving up, m/s.
    pub lowest_speed: f64,
    /// Initial edge-state spacing w = [w_Rx rad, w_Rv rad/s].
    pub grid: [f64; 2],
    /// Edge states with a path kept per section for the 8-neighbour expansion.
    pub keep: usize,
    /// x0 candidates tried per terminal edge state on an easy section.
    pub tries_per_terminal: usize,
    /// Sigma (1x3).
    pub sigma: [f64; 3],
    /// Ramps in and out (a motion counts only when its ramps keep the limits).
    pub ramp: RampConfig,
}

impl SearchConfig {
    /// The settings a plan was made with (its margin, Sigma when it has the Table I arm's
    /// length, dt), the defaults otherwise.
    pub fn of_plan(plan: &crate::plan::Plan) -> SearchConfig {
        let defaults = SearchConfig::default();
        SearchConfig {
            margin: plan.torque_margin,
            sigma: plan.sigma.as_slice().try_into().unwrap_or(defaults.sigma),
            dt: plan.dt,
            ..defaults
        }
    }
}

impl Default for SearchConfig {
    fn default() -> Self {
        SearchConfig {
            dt: 1e-3,
            margin: 0.1,
            initial_speed: 0.15,
            speed_step: 0.01,
            resolution: 0.001,
            lowest_speed: 0.002,
            grid: [0.4, 2.0],
            keep: 24,
            tries_per_terminal: 6,
            sigma: crate::redundancy::SIGMA_HAND_ANGLE,
            ramp: RampConfig::default(),
        }
    }
}

/// Ramp settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampConfig {
    /// Hand acceleration of the trapezoid, m/s^2 (lowered automatically when the limits need).
    pub acceleration: f64,
    /// Time at rest before and after, s.
    pub hold: f64,
}

impl Default for RampConfig {
    fn default() -> Self {
        RampConfig {
            acceleration: 2.0,
            hold: 0.05,
        }
    }
}

/// Fewest Rx bins per branch the optimal method accepts.
pub const MIN_BINS: usize = 8;
/// Most Rx bins per branch the optimal method accepts (its sets grow with them: 1024 bins
/// plan the frame in about 50 s).
pub const MAX_BINS: usize = 4096;
/// The bins' range as a refusal states it.
const BINS_RANGE: &str = "8 to 4096 Rx bins per branch (0.8 rad apart at most)";

/// Every setting of `c` in its range (an [`Error::Setting`] naming the first that is not).
pub fn check_config(c: &PlannerConfig) -> Result<()> {
    let s = &c.search;
    // lo <= x <= hi (false for NaN): every setting bounded, so that no setting alone makes the
    // work or the memory unbounded (the path bounds those)
    let range = |name, x: f64, (lo, hi): (f64, f64), reason| (name, x, lo <= x && x <= hi, reason);
    let count = |x: usize| x as f64;
    let checks: [(&'static str, f64, bool, &'static str); 14] = [
        range("dt", s.dt, (1e-4, 1e-2), "0.1 to 10 ms"),
        range("resolution", s.resolution, (1e-5, 1.0), "1e-5 to 1 m/s"),
        range("grid Rx spacing", s.grid[0], (1e-3, 1.0), "1e-3 to 1 rad"),
        range(
            "grid Rv spacing",
            s.grid[1],
            (1e-3, 10.0),
            "1e-3 to 10 rad/s",
        ),
        range("keep", count(s.keep), (1.0, 1e4), "1 to 10000 edge states"),
        range(
            "tries per terminal",
            count(s.tries_per_terminal),
            (1.0, 1e3),
            "1 to 1000",
        ),
        range("ramp hold", s.ramp.hold, (0.0, 10.0), "0 to 10 s"),
        (
            "margin",
            s.margin,
            (0.0..1.0).contains(&s.margin),
            "0 <= margin < 1",
        ),
        range(
            "initial speed",
            s.initial_speed,
            (1e-4, 10.0),
            "1e-4 to 10 m/s",
        ),
        range(
            "lowest speed",
            s.lowest_speed,
            (1e-4, 10.0),
            "1e-4 to 10 m/s",
        ),
        range("speed step", s.speed_step, (1e-4, 1.0), "1e-4 to 1 m/s"),
        range("lead", c.lead, (0.0, 10.0), "0 to 10 m"),
        range(
            "ramp acceleration",
            s.ramp.acceleration,
            (1e-2, 1e3),
            "0.01 to 1000 m/s^2",
        ),
        range(
            "bins",
            count(c.bins),
            (count(MIN_BINS), count(MAX_BINS)),
            BINS_RANGE,
        ),
    ];
    crate::error::check_settings(&checks)
}
