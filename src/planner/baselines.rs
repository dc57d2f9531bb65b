//! The general method of Table II: Ra = 0 everywhere (the minimum joint-acceleration-norm
//! motion), with the best initial Rx found by search over a grid on both elbow branches
//! (Rv = 0 at s0), and the highest speed at which some start keeps the limits, its ramps from
//! and to rest included.
//! The previous method [3] is the search of Fig. 2 with the whole path one difficult section
//! (`sections::whole`).

use super::chain::{Chain, Stats};
use super::config::SearchConfig;
use super::model::{ArmModel, VectorOf};
use super::motion::{first_with_ramps, Found, Generated, RAMP_TRIES};
use super::problem::{start_grid, Problem};
use super::progress::Progress;
use super::speed::{fastest_speed, Schedule};
use super::step::{Choice, State};
use super::track::Track;
use crate::arm::Elbow;
use crate::error::stop::{Failure, Stop};
use crate::error::Result;
use rayon::prelude::*;

/// Initial Rx values tried per branch.
pub const RX_GRID: usize = 360;

/// Initial states of the Ra = 0 search: both branches, RX_GRID values of Rx, Rv = 0.
pub fn starts() -> Vec<(Elbow, f64)> {
    start_grid(RX_GRID)
}

/// Intervals the Ra = 0 motion completes from each start (elbow, Rx rad) in `starts` on
/// `track` (starting at its sample 0 with Rv = 0), and the track's interval count.
pub fn reach_on<A: ArmModel>(
    problem: &Problem<A>,
    track: &Track,
    starts: &[(Elbow, f64)],
) -> (Vec<usize>, usize) {
    let n = track.intervals();
    let reached = starts
        .par_iter()
        .map(|&(elbow, rx)| {
            let st = problem.stepper(track, elbow);
            let Some(mut node) = st.node(0, State { rx, rv: 0.0 }) else {
                return 0;
            };
            let mut k = 0;
            while k < n {
                match st.step(&node, Choice::Exact(0.0)) {
                    Some(s) => node = s.next,
                    None => break,
                }
                k += 1;
            }
            k
        })
        .collect();
    (reached, n)
}

/// The Ra = 0 motion at speed sd from the first start (in [`starts`] order) that completes the
/// path and whose ramps from and to rest keep the limits (of the first
/// [`RAMP_TRIES`] that complete); otherwise how far the best start got, or that the ramps
/// failed.
fn best_start<A: ArmModel>(
    problem: &Problem<A>,
    sd: f64,
) -> std::result::Result<Generated<VectorOf<A::Point>>, Failure> {
    let starts = starts();
    let (reached, n) = reach_on(problem, &problem.track(sd), &starts);
    let chains: Vec<Chain> = starts
        .iter()
        .zip(&reached)
        .filter(|(_, &k)| k == n)
        .take(RAMP_TRIES)
        .map(|(&(elbow, rx), _)| Chain {
            elbow,
            speed: sd,
            start: State { rx, rv: 0.0 },
            ras: vec![0.0; n],
        })
        .collect();
    let ramps_failed = !chains.is_empty();
    let deepest = reached.iter().copied().max().unwrap_or(0);
    first_with_ramps(problem, &chains).ok_or(if ramps_failed {
        Failure {
            s: 0.0,
            stop: Stop::NaturalWithoutRamps,
        }
    } else {
        Failure {
            s: deepest as f64 * sd * problem.dt,
            stop: Stop::NaturalBreaksLimit,
        }
    })
}

/// The fastest Ra = 0 motion (its chain and generated motion): halve the speed until some
/// start completes the path (ramps included), then bisect. Counts no search (no edge states,
/// no connections).
pub fn ra0<A: ArmModel>(
    problem: &Problem<A>,
    config: &SearchConfig,
    progress: &dyn Progress,
) -> Result<Found<VectorOf<A::Point>>> {
    let schedule = Schedule::Stepped {
        initial: config.initial_speed,
        step: config.speed_step,
        lowest: config.lowest_speed,
        halving_bounds: true,
    };
    let (_, generated) = fastest_speed(&schedule, config.resolution, progress, &mut |sd| {
        progress.speed(sd, 2 * RX_GRID);
        best_start(problem, sd)
    })?;
    Ok(Found {
        generated,
        stats: Stats::default(),
    })
}
