//! The optimum over the redundant state (beyond the paper): for a given constant speed, the
//! viable set at every sample of the whole motion from rest to rest (ramp-in, path, ramp-out:
//! `rest_to_rest`) — the (Rx, Rv) from which the rest of the motion can still be completed
//! within the limits, ending at rest — computed backwards from the final rest (`viability`);
//! the highest speed at which it holds a state at rest at the start is found by bisection, and
//! the motion is extracted forwards from rest, the sets aiming each step. The sets are an
//! approximation of the viability kernel on a grid: the extraction takes every step with the
//! full stepper (limits over every interval), and where it fails the speed is lowered.

pub mod extract;
pub mod grid;
pub mod profile;
mod reach;
pub mod viability;

use super::chain::Stats;
use super::model::{ArmModel, VectorOf};
use super::motion::Found;
use super::problem::Problem;
use super::progress::{Progress, Stage, ALONG_EVERY};
use super::rest_to_rest::{Leg, RestToRest};
use super::speed::{fastest_speed, Schedule};
use super::track::Track;
use crate::arm::Elbow;
use crate::error::stop::{Failure, Stop};
use extract::extract;
use grid::Cell;
pub use grid::Viability;
use viability::{rest_cells, sample_cells};

/// A sample's viable set is thin when it has fewer non-empty cells over both branches than the
/// bins asked for divided by this: it is computed again at twice the bins.
const THIN_DIVISOR: usize = 2;
/// The most bins a thin sample is computed at, as a multiple of the bins asked for.
const MAX_REFINE: usize = 8;

/// The viable sets along a rest-to-rest `track` (bins Rx bins per branch), backwards from its
/// last sample, where the hand is at rest and only Rv = 0 is viable. Each sample has its own
/// bins: where its set is thin (or empty: it may lie between the bins' centres) it is computed
/// again at twice the bins, up to [`MAX_REFINE`] times `bins`, and where every cell of both
/// branches is viable the next sample starts at half of `bins`; so twice the bins refines every
/// sample twice as finely. (Measured at the first version of this scheme, edges bisected from
/// the centre to 1/16 bin: on the frame at margin 0.1 the highest speed with sets was about
/// 0.2835 m/s at 64 bins, as with uniform 256 bins; uniform 128, 256, 512, 1024 bins gave
/// 0.2825, 0.2835, 0.2850, 0.2860 m/s, uniform 64 bins less than 0.268.)
pub fn viability<A: ArmModel>(
    problem: &Problem<A>,
    track: &Track,
    bins: usize,
    along: &dyn Fn(f64),
) -> Viability {
    let n = track.intervals();
    let mut sets: Vec<[Vec<Cell>; 2]> = vec![[Vec::new(), Vec::new()]; n + 1];
    let steppers = Elbow::BOTH.map(|elbow| problem.stepper(track, elbow));
    let count = |set: &[Vec<Cell>; 2]| set.iter().flatten().filter(|c| !c.is_empty()).count();
    let thin = bins / THIN_DIVISOR;
    // the bins of the sample computed last: the next one starts there
    let mut b = bins;
    let mut emptied = None;
    for k in (0..=n).rev() {
        if k % ALONG_EVERY == 0 {
            along(track.samples[k].s);
        }
        sets[k] = if k == n {
            rest_cells(&steppers, k, bins)
        } else {
            let mut cells = sample_cells(&steppers, k, b, sets.get(k + 1));
            while count(&cells) < thin && b < bins * MAX_REFINE {
                b *= 2;
                cells = sample_cells(&steppers, k, b, sets.get(k + 1));
            }
            // every cell viable (2 b = 4 thin at b = bins): the next sample starts at half
            if count(&cells) >= 4 * thin && b >= bins && b > 1 {
                b /= 2;
            }
            cells
        };
        if sets[k].iter().flatten().all(Cell::is_empty) {
            // nothing before k can be viable either
            for set in sets.iter_mut().take(k) {
                *set = [vec![Cell::EMPTY; bins], vec![Cell::EMPTY; bins]];
            }
            emptied = Some(k);
            break;
        }
    }
    Viability {
        bins,
        sets,
        emptied,
    }
}

/// Times a ramp's acceleration is halved when its leg empties the viable set.
const RAMP_HALVINGS: usize = 5;
/// Speeds below the fastest one with viable sets tried for the extraction, in steps of the
/// resolution, when it fails there.
const EXTRACTION_STEPS: usize = 8;

/// The viable sets of a rest-to-rest track at one speed, with a state at rest at its start.
struct Sets {
    whole: RestToRest,
    v: Viability,
}

/// The viable sets from rest to rest at speed sd: where the set empties on a ramp, that
/// ramp's acceleration is halved (up to [`RAMP_HALVINGS`] times) and the sets computed again.
/// Otherwise where the viable set emptied (the last sample, going back from the end, whose set
/// is empty), or that it holds no state at rest at the start.
fn sets_at<A: ArmModel>(
    problem: &Problem<A>,
    sd: f64,
    bins: usize,
    progress: &dyn Progress,
) -> std::result::Result<Sets, Failure> {
    let a = problem.ramp.acceleration;
    let (mut a_in, mut a_out) = (a, a);
    let floor = a / 2f64.powi(RAMP_HALVINGS as i32);
    loop {
        let whole = RestToRest::new(problem, sd, a_in, a_out);
        let v = viability(problem, &whole.track, bins, &|s| {
            progress.along(sd, Stage::Sets, s)
        });
        let at_rest = || {
            v.sets[0]
                .iter()
                .flatten()
                .any(|c| c.lo <= 0.0 && 0.0 <= c.hi)
        };
        let (k, leg, stop) = match v.emptied {
            None if at_rest() => return Ok(Sets { whole, v }),
            // no start at rest: the ramp-in is too steep to reach the path's viable states
            None => (0, Leg::RampIn, Stop::NoViableRest),
            Some(k) => (k, whole.leg(k), Stop::ViableSetEmpty),
        };
        match leg {
            Leg::RampOut if a_out > floor * 1.5 => a_out /= 2.0,
            Leg::RampIn if a_in > floor * 1.5 => a_in /= 2.0,
            _ => {
                return Err(Failure {
                    s: whole.track.samples[k].s,
                    stop,
                })
            }
        }
    }
}

/// The extraction's report of where it is, for `extract`.
fn along(progress: &dyn Progress, sd: f64) -> impl Fn(f64) + '_ {
    move |s| progress.along(sd, Stage::Extraction, s)
}

/// The progress of the speed search over the sets: failures as they are; a success is only
/// viable sets (the motion is reported when it is extracted), so it is not reported as found.
struct SetsProgress<'a>(&'a dyn Progress);

impl Progress for SetsProgress<'_> {
    fn speed(&self, sd: f64, edge_states: usize) {
        self.0.speed(sd, edge_states);
    }
    fn along(&self, sd: f64, stage: Stage, s: f64) {
        self.0.along(sd, stage, s);
    }
    fn outcome(&self, sd: f64, found: bool, failure: Option<&Failure>) {
        if !found {
            self.0.outcome(sd, found, failure);
        }
    }
    fn cancelled(&self) -> bool {
        self.0.cancelled()
    }
}

/// Speed factor of the steps up from a feasible probe.
const GROWTH: f64 = 1.5;
/// Speed factor of the steps down from an infeasible probe.
const SHRINK: f64 = 0.85;

/// The highest speed with viable sets from rest to rest (geometric steps from twice the
/// initial speed until feasible and infeasible speeds bracket it, then bisection to the
/// resolution), and the motion extracted through them; where the extraction fails (the sets
/// are an approximation on a grid), the speed is lowered by the resolution up to
/// [`EXTRACTION_STEPS`] times, and below that searched again on extraction itself
/// ([`extracted_below`]).
pub fn optimal<A: ArmModel>(
    problem: &Problem<A>,
    config: &super::config::SearchConfig,
    bins: usize,
    progress: &dyn Progress,
) -> crate::Result<Found<VectorOf<A::Point>>> {
    let mut stats = Stats::default();
    let mut try_at = |sd: f64| {
        stats.speeds += 1;
        progress.speed(sd, 0);
        sets_at(problem, sd, bins, progress)
    };
    // a first probe at twice the initial speed, then geometric steps up (after a success) or
    // down (after a failure) until the other outcome brackets the optimum; an infeasible speed
    // costs less than a feasible one (the backward pass stops where the viable set empties),
    // unless a ramp is halved and the sets computed again
    let schedule = Schedule::Geometric {
        first: 2.0 * config.initial_speed,
        up: GROWTH,
        down: SHRINK,
        lowest: config.lowest_speed,
    };
    let sets_progress = SetsProgress(progress);
    let (top, sets) = fastest_speed(&schedule, config.resolution, &sets_progress, &mut try_at)?;
    let mut sets = Ok(sets);
    for i in 0..=EXTRACTION_STEPS {
        if progress.cancelled() {
            return Err(crate::Error::Interrupted);
        }
        let sd = top - i as f64 * config.resolution;
        if i > 0 {
            stats.speeds += 1;
            progress.speed(sd, 0);
            sets = sets_at(problem, sd, bins, progress);
        }
        let found = sets
            .as_ref()
            .ok()
            .and_then(|s| extract(problem, &s.whole, &s.v, &along(progress, sd)));
        if let Some(generated) = found {
            progress.outcome(sd, true, None);
            return Ok(Found { generated, stats });
        }
        let last = sets.as_ref().err().copied().unwrap_or(Failure {
            s: 0.0,
            stop: Stop::NotExtracted,
        });
        progress.outcome(sd, false, Some(&last));
    }
    // the fastest speed tried without a motion bounds the search from above
    let failed = top - EXTRACTION_STEPS as f64 * config.resolution;
    let (generated, tried) = extracted_below(problem, config, bins, failed, progress)?;
    stats.speeds += tried;
    Ok(Found { generated, stats })
}

/// The lowest speed [`extracted_below`] tries, as a share of the speed it starts below.
pub const EXTRACTION_FLOOR: f64 = 0.5;

/// Where the sets hold states at speeds no motion is extracted through (they are tested at
/// the samples, the extraction over every interval: a corner a few samples long can hide a
/// torque peak between them), the highest speed below `failed` (m/s, where nothing was
/// extracted) with a motion extracted: steps down by `SHRINK` (0.85) from `failed` until one is
/// (not below [`EXTRACTION_FLOOR`] times `failed`, nor below `config.lowest_speed`), then
/// bisection between it and the last speed that failed, to `config.resolution` (m/s); the sets
/// at `bins` Rx bins per branch. The motion and the speeds tried; infeasible, with the last
/// failure, when nothing is extracted down to the floor.
pub fn extracted_below<A: ArmModel>(
    problem: &Problem<A>,
    config: &super::config::SearchConfig,
    bins: usize,
    failed: f64,
    progress: &dyn Progress,
) -> crate::Result<(super::motion::Generated<VectorOf<A::Point>>, usize)> {
    let mut tried = 0;
    let mut attempt = |sd: f64| {
        tried += 1;
        progress.speed(sd, 0);
        let r = sets_at(problem, sd, bins, progress).and_then(|sets| {
            extract(problem, &sets.whole, &sets.v, &along(progress, sd)).ok_or(Failure {
                s: 0.0,
                stop: Stop::NotExtracted,
            })
        });
        progress.outcome(sd, r.is_ok(), r.as_ref().err());
        r
    };
    let floor = (EXTRACTION_FLOOR * failed).max(config.lowest_speed);
    let (mut bad, mut sd) = (failed, failed * SHRINK);
    let (mut good, mut found) = loop {
        if progress.cancelled() {
            return Err(crate::Error::Interrupted);
        }
        match attempt(sd) {
            Ok(g) => break (sd, g),
            Err(f) if sd * SHRINK < floor => {
                return Err(crate::Error::Infeasible {
                    speed: sd,
                    s: f.s,
                    stop: f.stop,
                })
            }
            Err(_) => (bad, sd) = (sd, sd * SHRINK),
        }
    };
    // bisection between the fastest extracted and the slowest failed speed
    while bad - good > config.resolution {
        if progress.cancelled() {
            return Err(crate::Error::Interrupted);
        }
        let mid = 0.5 * (good + bad);
        match attempt(mid) {
            Ok(g) => (good, found) = (mid, g),
            Err(_) => bad = mid,
        }
    }
    Ok((found, tried))
}
