//! Automatic partitioning (the paper's future work) from a measured difficulty: where the
//! natural motion (Ra = 0) breaks a limit. The Ra = 0 motion is run from a grid of Rx (both
//! branches, Rv = 0) at probe starts every PROBE_SPACING along the path, for PROBE_LENGTH, at a
//! ladder of speeds from the initial speed up; the arc lengths where those runs stop are where
//! the path is hard. Each such place, with a lead before it (the state has to be
//! prepared) and a shorter one after, becomes a difficult section; ones that overlap or lie less
//! than MIN_GAP apart merge.

use super::baselines::reach_on;
use super::config::SearchConfig;
use super::model::ArmModel;
use super::problem::{start_grid, Problem};
use super::sections::from_difficult;
use super::track::{ConstantSpeed, Track};
use crate::plan::Section;

/// Speeds tried: initial speed x (1 + STEP i), i = 0..RUNGS.
pub const RUNGS: usize = 6;
/// Spacing of the probe starts along the path, m.
pub const PROBE_SPACING: f64 = 0.02;
/// How far each probe runs, m.
pub const PROBE_LENGTH: f64 = 0.05;
/// Initial Rx values per branch of each probe.
pub const PROBE_RX: usize = 36;
/// Relative step of the speed ladder.
pub const STEP: f64 = 0.15;
/// Lead kept before a stopping point, m.
pub const LEAD_BEFORE: f64 = 0.015;
/// Lead kept after a stopping point, m.
pub const LEAD_AFTER: f64 = 0.005;
/// Easy stretches shorter than this between two difficult sections are made difficult, m
/// (measured on paths/freeform.json: a 21 mm easy section between its first two corners cost
/// 0.053 m/s).
pub const MIN_GAP: f64 = 0.025;
/// A stopping point counts when at least this fraction of the runs that stop at that speed stop
/// within 1 mm of it.
pub const SHARE: f64 = 0.05;

/// Where the Ra = 0 probes stop on `problem`'s path (arc lengths, m), over the speed ladder
/// from `config`'s initial speed, at its sample period.
pub fn stopping_points<A: ArmModel>(problem: &Problem<A>, config: &SearchConfig) -> Vec<f64> {
    let path = problem.path;
    let starts = start_grid(PROBE_RX);
    let probes = (path.length / PROBE_SPACING).ceil() as usize;
    let mut points = Vec::new();
    for i in 0..RUNGS {
        let sd = config.initial_speed * (1.0 + STEP * i as f64);
        let samples = (PROBE_LENGTH / (sd * config.dt)).ceil() as usize;
        for p in 0..probes {
            let s0 = p as f64 * PROBE_SPACING;
            let track = Track::new(path, &ConstantSpeed { s0, sd }, samples, config.dt);
            let (reached, n) = reach_on(problem, &track, &starts);
            // runs that got somewhere (started inside the operational area), stopped on the path
            let stops: Vec<f64> = reached
                .iter()
                .filter(|&&k| k > 0 && k < n)
                .map(|&k| s0 + k as f64 * sd * config.dt)
                .filter(|&s| s < path.length)
                .collect();
            for &s in &stops {
                let near = stops.iter().filter(|&&t| (t - s).abs() < 1e-3).count();
                if near as f64 >= SHARE * stops.len() as f64 {
                    points.push(s);
                }
            }
        }
    }
    points.sort_by(f64::total_cmp);
    points.dedup_by(|a, b| (*a - *b).abs() < 1e-4);
    points
}

/// Sections from the stopping points: difficult [s - LEAD_BEFORE, s + LEAD_AFTER], merged where
/// less than MIN_GAP apart, easy between. Falls back to the whole path difficult when the
/// natural motion never stops (then no place is harder than another at these speeds).
pub fn partition<A: ArmModel>(problem: &Problem<A>, config: &SearchConfig) -> Vec<Section> {
    let points = stopping_points(problem, config);
    if points.is_empty() {
        return super::sections::whole(problem.path);
    }
    // a short easy stretch between two hard places leaves too little room to steer the
    // redundancy from one's exit to the other's entry through fixed edge states: bridged
    from_difficult(
        points
            .into_iter()
            .map(|s| (s - LEAD_BEFORE, s + LEAD_AFTER)),
        problem.path.length,
        MIN_GAP,
    )
}
