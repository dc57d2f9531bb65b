//! How fast a plan's torques change: the largest change of the planned torque between two
//! consecutive samples, relative to the joint's limit, at the hand's acceleration jumps (the
//! path's curvature jumps, where the ramps start and end) and away from them. At a jump the
//! path forces a step of the torque; away from one a large step is a switch of Ra between its
//! extremes, which the servo follows with a lag and overshoots.

use super::{Phase, Plan};

/// The largest change of planned torque between two consecutive samples.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TorqueStep {
    /// |tau_k,i - tau_k-1,i| / tau_lim_i (dimensionless).
    pub ratio: f64,
    /// The joint (1-based).
    pub joint: usize,
    /// The hand's arc length at sample k, m (negative on the ramp-in, beyond L on the
    /// ramp-out).
    pub s: f64,
}

/// The larger of a step so far (none yet) and another.
fn larger(so_far: Option<TorqueStep>, other: TorqueStep) -> Option<TorqueStep> {
    match so_far {
        Some(s) if s.ratio >= other.ratio => Some(s),
        _ => Some(other),
    }
}

/// The largest torque steps of a plan: at the hand's acceleration jumps and away from them
/// (`None` where a plan has no interval of that kind).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct TorqueSteps {
    /// Over the intervals within one interval of a jump (the interval holding it and its two
    /// neighbours).
    pub at_jumps: Option<TorqueStep>,
    /// Over every other interval.
    pub away: Option<TorqueStep>,
}

/// Whether the interval (k - 1, k) of `plan` (1 <= k < n) holds a jump of the hand's
/// acceleration: a curvature jump (`jumps`, arc lengths, m) inside [s_k-1, s_k] on the path, a
/// change of phase, or where the hand starts or stops moving (the ramps' ends at rest).
fn jump_in(plan: &Plan, jumps: &[f64], k: usize) -> bool {
    let n = plan.len();
    let moving = |k: usize| plan.s[k] != plan.s[k - 1];
    let starts_or_stops = if k == 1 {
        moving(1)
    } else {
        moving(k) != moving(k - 1)
    } || (k + 1 == n && moving(k));
    let (a, b) = (plan.s[k - 1], plan.s[k]);
    starts_or_stops
        || plan.phase[k] != plan.phase[k - 1]
        || (plan.phase[k] == Phase::Path && jumps.iter().any(|&j| a <= j && j <= b))
}

/// The largest torque steps of `plan` with the path's curvature jumps at `jumps` (arc lengths,
/// m) and torque limits `limit` (n, N m; the full limits, not the planning ones).
pub fn torque_steps(plan: &Plan, jumps: &[f64], limit: &[f64]) -> TorqueSteps {
    let n = plan.len();
    // per interval (k - 1, k), k >= 1, whether it holds a jump (index 0 unused)
    let jump: Vec<bool> = (0..n).map(|k| k >= 1 && jump_in(plan, jumps, k)).collect();
    let mut steps = TorqueSteps::default();
    for k in 1..n {
        let near = jump[k.saturating_sub(1).max(1)..=(k + 1).min(n - 1)]
            .iter()
            .any(|&j| j);
        for (i, lim) in limit.iter().enumerate() {
            let step = TorqueStep {
                // |tau_k,i - tau_k-1,i| / tau_lim_i
                ratio: (plan.tau[k][i] - plan.tau[k - 1][i]).abs() / lim,
                joint: i + 1,
                s: plan.s[k],
            };
            if near {
                steps.at_jumps = larger(steps.at_jumps, step);
            } else {
                steps.away = larger(steps.away, step);
            }
        }
    }
    steps
}
