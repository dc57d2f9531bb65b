//! How fast a plan's torques change: the largest change of the planned torque between two
//! consecutive samples, relative to the joint's limit, at the hand's acceleration jumps (the
//! path's curvature jumps, where the ramps start and end) and away from them. At a jump the
//! path forces a step of the torque; away from one a large step is a switch of Ra between its
//! extremes, which the servo follows with a lag and overshoots.

use super::{Phase, Plan};
use crate::error::Result;
use crate::path::HandPath;

/// The largest change of planned torque between two consecutive samples.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct TorqueStep {
    /// |tau_k,i - tau_k-1,i| / tau_lim_i (dimensionless).
    pub ratio: f64,
    /// The joint (1-based).
    pub joint: usize,
    /// The hand's arc length at sample k, m (negative on the ramp-in, beyond L on the
    /// ramp-out).
    pub s: f64,
}

impl TorqueStep {
    /// The larger of two.
    fn max(self, other: TorqueStep) -> TorqueStep {
        if other.ratio > self.ratio {
            other
        } else {
            self
        }
    }
}

/// The largest torque steps of a plan: at the hand's acceleration jumps and away from them.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct TorqueSteps {
    /// Over the intervals within one sample of a jump (the interval holding it and its two
    /// neighbours).
    pub at_jumps: TorqueStep,
    /// Over every other interval.
    pub away: TorqueStep,
}

/// The largest torque steps of `plan` with torque limits `limit` (n, N m; the full limits, not
/// the planning ones).
pub fn torque_steps(plan: &Plan, limit: &[f64]) -> Result<TorqueSteps> {
    let path = HandPath::from_spec(plan.path.clone())?;
    let jumps = path.curvature_jumps();
    let n = plan.len();
    // the intervals (k - 1, k) with a jump of the hand's acceleration: a curvature jump inside
    // [s_k-1, s_k], a change of phase, the first and the last interval (rest to ramp)
    let jump_in = |k: usize| {
        let (a, b) = (plan.s[k - 1], plan.s[k]);
        k == 1
            || k + 1 == n
            || plan.phase[k] != plan.phase[k - 1]
            || (plan.phase[k] == Phase::Path && jumps.iter().any(|&j| a <= j && j <= b))
    };
    let mut steps = TorqueSteps::default();
    for k in 1..n {
        let near = (k.saturating_sub(1).max(1)..=(k + 1).min(n - 1)).any(jump_in);
        for (i, lim) in limit.iter().enumerate() {
            let step = TorqueStep {
                ratio: (plan.tau[k][i] - plan.tau[k - 1][i]).abs() / lim,
                joint: i + 1,
                s: plan.s[k],
            };
            if near {
                steps.at_jumps = steps.at_jumps.max(step);
            } else {
                steps.away = steps.away.max(step);
            }
        }
    }
    Ok(steps)
}
