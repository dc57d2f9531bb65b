//! Where the viable sets narrow along the path, for a plot: at the plan's speed, per sample,
//! the share of Rx bins with a viable Rv on each elbow branch, and the viable Rv interval at the
//! plan's own (Rx, Rv) beside its Rv (how closely it rides the set's edge).

use super::grid::lookup;
use crate::arm::Elbow;
use crate::plan::{Phase, Plan};
use crate::planner::model::ArmModel;
use crate::planner::problem::Problem;
use crate::planner::rest_to_rest::RestToRest;

/// The viable sets at one sample of a plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// Arc length, m.
    pub s: f64,
    /// Share of Rx bins with a viable Rv, positive and negative elbow branch, in [0, 1].
    pub share: [f64; 2],
    /// Viable Rv interval at the plan's Rx on its branch (NaN when empty), rad/s.
    pub interval: (f64, f64),
    /// The plan's Rv, rad/s.
    pub rv: f64,
}

/// The profile of a rest-to-rest motion along `whole` on `problem` (its limits, Sigma and dt)
/// with `bins` Rx bins: `rx`, `rv` are the motion's redundant states at the track's samples
/// (rad, rad/s; as many as the track has, extra ones are ignored) on branch `elbow`.
pub fn profile<A: ArmModel>(
    problem: &Problem<A>,
    whole: &RestToRest,
    bins: usize,
    elbow: Elbow,
    (rx, rv): (&[f64], &[f64]),
) -> Vec<ProfilePoint> {
    let track = &whole.track;
    let v = super::viability(problem, track, bins, &|_| {});
    let e = (elbow == Elbow::Negative) as usize;
    let share = |k: usize, b: usize| {
        let set = &v.sets[k][b];
        set.iter().filter(|c| !c.is_empty()).count() as f64 / set.len().max(1) as f64
    };
    track
        .samples
        .iter()
        .enumerate()
        .zip(rx.iter().zip(rv))
        .map(|((k, sample), (&x, &r))| {
            let cell = lookup(&v.sets[k][e], x);
            let interval = if cell.is_empty() {
                (f64::NAN, f64::NAN)
            } else {
                (cell.lo, cell.hi)
            };
            ProfilePoint {
                s: sample.s,
                share: [share(k, 0), share(k, 1)],
                interval,
                rv: r,
            }
        })
        .collect()
}

/// The profile along a plan of `problem`'s arm (its speed, ramps, branch and redundant
/// states) with `bins` Rx bins: the plan's samples from its ramp-in's start.
pub fn profile_of_plan<A: ArmModel>(
    problem: &Problem<A>,
    plan: &Plan,
    bins: usize,
) -> Vec<ProfilePoint> {
    let [a_in, a_out] = plan.ramp_acceleration;
    let whole = RestToRest::new(problem, plan.hand_speed, a_in, a_out);
    // the plan's samples from its ramp-in's start: its path starts n_in samples later
    let on_path = plan
        .phase
        .iter()
        .position(|&p| p == Phase::Path)
        .unwrap_or(whole.n_in);
    let first = on_path.saturating_sub(whole.n_in);
    let states = (&plan.rx[first..], &plan.rv[first..]);
    profile(problem, &whole, bins, plan.elbow, states)
}
