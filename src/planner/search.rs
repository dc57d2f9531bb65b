//! The motion planning algorithm of Fig. 2: edge states on a grid at the start of every
//! difficult section, path finding on the difficult sections, connection on the easy sections,
//! then the speed stepped up with edge states added around those that had a path.
//!
//! One speed is one [`attempt`]; [`search`] drives the speeds: from the initial speed (halved
//! until feasible), up by the speed step while a complete motion exists, then bisection between
//! the last success and the first failure down to the resolution (the paper stops at sd - dsd).

use super::attempt::sample_of;
pub use super::attempt::{attempt, Attempt, Chain, Failure, Stats};
use super::sections::{Section, SectionKind};
use super::step::{Limits, State, Stepper};
use super::track::Track;
use crate::arm::{Arm, Elbow, Vec3};
use crate::error::{Error, Result};
use crate::path::HandPath;
use std::collections::BTreeSet;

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
    pub ramp: super::motion::RampConfig,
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
            ramp: super::motion::RampConfig::default(),
        }
    }
}

/// An edge state: (Rx, Rv) at a section switching point, on one elbow branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeState {
    /// Elbow branch.
    pub elbow: Elbow,
    /// The state.
    pub x: State,
}

/// The initial grid of edge states with spacing w = [w_Rx rad, w_Rv rad/s] over the
/// operational area at sample k.
pub fn initial_edges<'a>(
    stepper_of: &dyn Fn(Elbow) -> Stepper<'a>,
    k: usize,
    w: [f64; 2],
) -> Vec<EdgeState> {
    let mut out = Vec::new();
    let pi = std::f64::consts::PI;
    let n_rx = (2.0 * pi / w[0]).round() as usize;
    for elbow in Elbow::BOTH {
        let st = stepper_of(elbow);
        for i in 0..n_rx {
            let rx = -pi + (i as f64 + 0.5) * (2.0 * pi / n_rx as f64);
            let Some(probe) = st
                .node(k, State { rx, rv: 0.0 })
                .map(|n| n.point.config)
                .or_else(|| {
                    crate::redundancy::Configuration::new(
                        st.arm,
                        &st.sigma,
                        &st.track.samples[k].task.r,
                        rx,
                        elbow,
                    )
                    .ok()
                })
            else {
                continue;
            };
            let vb = probe.velocity_bounds(&st.track.samples[k].task.rd, &st.limits.velocity);
            let (lo, hi) = ((vb.lo / w[1]).ceil() as i64, (vb.hi / w[1]).floor() as i64);
            for j in lo..=hi {
                let x = State {
                    rx,
                    rv: j as f64 * w[1],
                };
                if st.node(k, x).is_some() {
                    out.push(EdgeState { elbow, x });
                }
            }
        }
    }
    out
}

/// The edge states that had a path plus their 8 neighbours at spacing w (deduplicated, in a
/// fixed order), from the best `keep` of them.
pub fn expand(alive: &[EdgeState], w: [f64; 2], keep: usize) -> Vec<EdgeState> {
    let mut seen = BTreeSet::new();
    let mut out = Vec::new();
    let key = |e: &EdgeState| {
        (
            (e.elbow == Elbow::Negative) as i8,
            (e.x.rx / w[0] * 2.0).round() as i64,
            (e.x.rv / w[1] * 2.0).round() as i64,
        )
    };
    for e in alive.iter().take(keep) {
        for (di, dj) in [
            (0, 0),
            (-1, -1),
            (-1, 0),
            (-1, 1),
            (0, -1),
            (0, 1),
            (1, -1),
            (1, 0),
            (1, 1),
        ] {
            let n = EdgeState {
                elbow: e.elbow,
                x: State {
                    rx: e.x.rx + di as f64 * w[0],
                    rv: e.x.rv + dj as f64 * w[1],
                },
            };
            if seen.insert(key(&n)) {
                out.push(n);
            }
        }
    }
    out
}

/// Progress of a search, for a progress line.
pub trait Progress: Sync {
    /// Called before each speed is tried.
    fn speed(&self, sd: f64, edge_states: usize);
    /// Called after each speed with its outcome.
    fn outcome(&self, _sd: f64, _found: bool, _failure: Option<&Failure>) {}
    /// Called after each difficult section of an attempt: sections done of `total`, and how
    /// many edge states there joined the motion.
    fn section(&self, _sd: f64, _done: usize, _total: usize, _alive: usize) {}
}

/// No progress output.
pub struct Quiet;
impl Progress for Quiet {
    fn speed(&self, _: f64, _: usize) {}
}

/// The result of a search.
#[derive(Debug, Clone)]
pub struct SearchResult {
    /// The fastest complete motion found.
    pub chain: Chain,
    /// Its motion, ramps included.
    pub motion: super::motion::Motion,
    /// Counters.
    pub stats: Stats,
}

/// Fig. 2 over the given sections.
pub fn search(
    arm: &Arm,
    path: &HandPath,
    sections: &[Section],
    config: &SearchConfig,
    progress: &dyn Progress,
) -> Result<SearchResult> {
    let mut stats = Stats::default();
    let limits = Limits::new(arm, config.margin);
    let sigma = Vec3::from(config.sigma);
    let n_difficult = sections
        .iter()
        .filter(|s| s.kind == SectionKind::Difficult)
        .count();
    let grid_at = |sd: f64| -> Vec<Vec<EdgeState>> {
        let track = Track::constant_speed(path, sd, config.dt);
        let n = track.intervals();
        let stepper_of = |elbow| Stepper {
            arm,
            sigma,
            limits,
            elbow,
            track: &track,
        };
        sections
            .iter()
            .filter(|s| s.kind == SectionKind::Difficult)
            .map(|s| initial_edges(&stepper_of, sample_of(s.s0, sd, config.dt, n), config.grid))
            .collect()
    };
    let run = |sd: f64, edges: &[Vec<EdgeState>], stats: &mut Stats| {
        stats.speeds += 1;
        progress.speed(sd, edges.iter().map(Vec::len).sum());
        let a = attempt(arm, path, sections, edges, sd, config, stats, progress);
        progress.outcome(sd, a.chain.is_some(), a.failure.as_ref());
        a
    };
    // a proper slow initial speed: halve until a motion exists
    let mut sd = config.initial_speed;
    let (mut best, mut alive) = loop {
        let edges = grid_at(sd);
        let a = run(sd, &edges, &mut stats);
        if let Some(generated) = a.chain {
            break (generated, a.alive);
        }
        if sd / 2.0 < config.lowest_speed {
            let f = a.failure.unwrap_or(Failure {
                s: 0.0,
                cause: "no edge state in the operational area".into(),
            });
            return Err(Error::Infeasible {
                speed: sd,
                s: f.s,
                cause: f.cause,
            });
        }
        sd /= 2.0;
    };
    let mut w = config.grid;
    let (mut lo, mut hi) = (sd, f64::INFINITY);
    let mut step = config.speed_step;
    while hi - lo > config.resolution + 1e-12 {
        w = [w[0] / 2.0, w[1] / 2.0];
        let edges: Vec<Vec<EdgeState>> = (0..n_difficult)
            .map(|d| expand(&alive[d], w, config.keep))
            .collect();
        let next = if hi.is_finite() {
            0.5 * (lo + hi)
        } else {
            lo + step
        };
        let a = run(next, &edges, &mut stats);
        match a.chain {
            Some(generated) => {
                best = generated;
                lo = next;
                alive = a.alive;
            }
            None => {
                hi = next;
                step = 0.0;
            }
        }
    }
    let (chain, motion) = best;
    Ok(SearchResult {
        chain,
        motion,
        stats,
    })
}
