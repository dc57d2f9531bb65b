//! The optimum over the redundant state (beyond the paper): for a given constant speed, the
//! viable set at every sample — the (Rx, Rv) from which the rest of the path can still be
//! completed within the limits — computed backwards from the free end (`viability`); the
//! highest speed at which it is non-empty at s0 is found by bisection, and the motion is
//! extracted forwards, the sets aiming each step. The sets are an approximation of the
//! viability kernel on a grid (pessimistic in places, optimistic in others): the extraction
//! takes every step with the full stepper (limits over every interval) and a speed counts only
//! when it reaches the end and its ramps keep the limits.

pub mod extract;
mod fronts;
pub mod grid;
pub mod profile;
mod reach;
pub mod viability;

use super::chain::{Chain, Stats};
use super::motion::{Found, Generated};
use super::problem::Problem;
use super::speed::{fastest_speed, Schedule};
use super::stop::{Failure, Stop};
use super::track::Track;
use crate::arm::Elbow;
use extract::extract;
use grid::Cell;
pub use grid::Viability;
use viability::sample_cells;

/// The viable sets at the track's speed, backwards from the free end.
pub fn viability(problem: &Problem, track: &Track, bins: usize) -> Viability {
    let n = track.intervals();
    let mut sets: Vec<[Vec<Cell>; 2]> = vec![[Vec::new(), Vec::new()]; n + 1];
    let steppers = Elbow::BOTH.map(|elbow| problem.stepper(track, elbow));
    for k in (0..=n).rev() {
        // the last sample has no next one: every state keeping the limits is viable there
        sets[k] = sample_cells(&steppers, k, bins, sets.get(k + 1));
        if sets[k].iter().flatten().all(Cell::is_empty) {
            // nothing before k can be viable either
            for set in sets.iter_mut().take(k) {
                *set = [vec![Cell::EMPTY; bins], vec![Cell::EMPTY; bins]];
            }
            break;
        }
    }
    Viability { bins, sets }
}

/// A complete motion at speed sd through the viable sets, with ramps that keep the limits;
/// otherwise where the viable set emptied (the last sample, going back from the end, whose set
/// is empty) or that the extraction failed.
fn at_speed(problem: &Problem, sd: f64, bins: usize) -> std::result::Result<Generated, Failure> {
    let track = problem.track(sd);
    let v = viability(problem, &track, bins);
    if let Some(k) = (0..v.sets.len())
        .rev()
        .find(|&k| v.sets[k].iter().flatten().all(Cell::is_empty))
    {
        return Err(Failure {
            s: track.samples[k].s,
            stop: Stop::ViableSetEmpty,
        });
    }
    let with_ramps = |chain: &Chain| super::motion::generate(problem, chain).ok();
    extract(problem, &track, &v, &with_ramps).ok_or(Failure {
        s: 0.0,
        stop: Stop::NotExtracted,
    })
}

/// Speed factor of the steps up from a feasible probe.
const GROWTH: f64 = 1.5;
/// Speed factor of the steps down from an infeasible probe.
const SHRINK: f64 = 0.85;

/// The highest speed with a viable motion (and ramps): geometric steps from twice the initial
/// speed until feasible and infeasible speeds bracket it, then bisection to the resolution.
pub fn optimal(
    problem: &Problem,
    config: &super::config::SearchConfig,
    bins: usize,
    progress: &dyn super::progress::Progress,
) -> crate::Result<Found> {
    let mut stats = Stats::default();
    let mut try_at = |sd: f64| {
        stats.speeds += 1;
        progress.speed(sd, 0);
        at_speed(problem, sd, bins)
    };
    // a first probe at twice the initial speed, then geometric steps up (after a success) or
    // down (after a failure) until the other outcome brackets the optimum; infeasible speeds
    // cost little (the backward pass stops where the viable set empties)
    let schedule = Schedule::Geometric {
        first: 2.0 * config.initial_speed,
        up: GROWTH,
        down: SHRINK,
        lowest: config.lowest_speed,
    };
    let (_, generated) = fastest_speed(&schedule, config.resolution, progress, &mut try_at)?;
    Ok(Found { generated, stats })
}
