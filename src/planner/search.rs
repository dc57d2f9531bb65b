//! The motion planning algorithm of Fig. 2: edge states on a grid at the start of every
//! difficult section, path finding on the difficult sections, connection on the easy sections,
//! then the speed stepped up with edge states added around those that had a path.
//!
//! One speed is one [`attempt`]; [`search`] drives the speeds: from the initial speed (halved
//! until feasible), up by the speed step while a complete motion exists, then bisection between
//! the last success and the first failure down to the resolution (the paper stops at sd - dsd).

use super::attempt::attempt;
use super::chain::{sample_of, EdgeState, Stats};
use super::config::SearchConfig;
use super::model::{ArmModel, ModelConfig, ModelPoint, VectorOf};
use super::motion::Found;
use super::problem::Problem;
use super::progress::Progress;
use super::speed::{fastest_speed, Schedule};
use super::step::State;
use super::track::Track;
use crate::arm::Elbow;
use crate::error::stop::{Failure, Stop};
use crate::error::Result;
use crate::plan::{Section, SectionKind};
use std::collections::BTreeSet;

/// The Rx values of the initial edge-state grid: the centres of `n` bins over [-pi, pi),
/// computed as -pi + (i + 1/2) (2 pi / n). This rounds differently from [`rx_grid`]'s
/// -pi + (i + 1/2) 2 pi / n when n is not a power of two (n = 16 at the default spacing), so it
/// is kept as the paper's grid was first written: plans stay byte-identical for every spacing.
fn edge_grid(n: usize) -> impl Iterator<Item = f64> {
    let pi = std::f64::consts::PI;
    // -pi + (i + 1/2) (2 pi / n)
    (0..n).map(move |i| -pi + (i as f64 + 0.5) * (2.0 * pi / n as f64))
}

/// The initial grid of edge states with spacing w = [w_Rx rad, w_Rv rad/s] over the
/// operational area at sample k of `track`.
pub fn initial_edges<A: ArmModel>(
    problem: &Problem<A>,
    track: &Track,
    k: usize,
    w: [f64; 2],
) -> Vec<EdgeState> {
    let mut out = Vec::new();
    let n_rx = (2.0 * std::f64::consts::PI / w[0]).round() as usize;
    for elbow in Elbow::BOTH {
        let st = problem.stepper(track, elbow);
        for rx in edge_grid(n_rx) {
            let sample = &st.track.samples[k];
            let Some(probe) = st
                .node(k, State { rx, rv: 0.0 })
                .map(|n| *n.point.config())
                .or_else(|| st.config(sample.s, &sample.task, rx))
            else {
                continue;
            };
            let vb = probe.velocity_bounds(&sample.task.rd, &st.limits.velocity);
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

/// Fig. 2 over the given sections.
pub fn search<A: ArmModel>(
    problem: &Problem<A>,
    sections: &[Section],
    config: &SearchConfig,
    progress: &dyn Progress,
) -> Result<Found<VectorOf<A::Point>>> {
    let mut stats = Stats::default();
    let n_difficult = sections
        .iter()
        .filter(|s| s.kind == SectionKind::Difficult)
        .count();
    let grid_at = |sd: f64| -> Vec<Vec<EdgeState>> {
        let track = problem.track(sd);
        let n = track.intervals();
        sections
            .iter()
            .filter(|s| s.kind == SectionKind::Difficult)
            .map(|s| {
                let k = sample_of(s.s0, sd, problem.dt, n);
                initial_edges(problem, &track, k, config.grid)
            })
            .collect()
    };
    let run = |sd: f64, edges: &[Vec<EdgeState>], stats: &mut Stats| {
        stats.speeds += 1;
        progress.speed(sd, edges.iter().map(Vec::len).sum());
        attempt(problem, sections, edges, sd, config, stats, progress)
    };
    // the paper's schedule: halve until a motion exists, then up by the speed step, then
    // bisection; after the first success each speed starts from the edge states of the last
    // success and their neighbours at half the spacing
    let schedule = Schedule::Stepped {
        initial: config.initial_speed,
        step: config.speed_step,
        lowest: config.lowest_speed,
        halving_bounds: false,
    };
    let mut w = config.grid;
    let mut alive: Option<Vec<Vec<EdgeState>>> = None;
    let found = fastest_speed(&schedule, config.resolution, progress, &mut |sd| {
        let edges = match &alive {
            None => grid_at(sd),
            Some(a) => {
                w = [w[0] / 2.0, w[1] / 2.0];
                (0..n_difficult)
                    .map(|d| expand(&a[d], w, config.keep))
                    .collect()
            }
        };
        let a = run(sd, &edges, &mut stats);
        match a.generated {
            Some(found) => {
                alive = Some(a.alive);
                Ok(found)
            }
            None => Err(a.failure.unwrap_or(Failure {
                s: 0.0,
                stop: Stop::NoEdgeState,
            })),
        }
    });
    let (_, generated) = found?;
    Ok(Found { generated, stats })
}
