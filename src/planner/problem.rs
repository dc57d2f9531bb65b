//! The planning problem every method works on: the arm, the hand path, the limits (torque
//! scaled by the margin), Sigma, the sample period and the ramp settings, with the stepper of
//! one elbow branch along a sampled track and the grid of Rx values the searches start from
//! (the problem object of toppra's `algorithm/`: path, constraints and grid in one place).

use super::config::{RampConfig, SearchConfig};
use super::model::{ArmModel, LimitsOf, VectorOf};
use super::step::{limits_of, Limits, Stepper};
use super::track::Track;
use crate::arm::Elbow;
use crate::path::HandPath;

/// Everything a method needs besides its own settings.
#[derive(Debug)]
pub struct Problem<'a, A: ArmModel> {
    /// The arm.
    pub arm: &'a A,
    /// The hand path.
    pub path: &'a HandPath,
    /// Planning limits: tau_lim (1 - margin) N m, qd_lim rad/s.
    pub limits: Limits<LimitsOf<A::Point>>,
    /// Sigma (n): Rx = Sigma q.
    pub sigma: VectorOf<A::Point>,
    /// Sample period, s.
    pub dt: f64,
    /// Ramps in and out.
    pub ramp: RampConfig,
}

impl<A: ArmModel> Clone for Problem<'_, A> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<A: ArmModel> Copy for Problem<'_, A> {}

impl<'a, A: ArmModel> Problem<'a, A> {
    /// The problem of `path` on any arm with its Sigma, under the search settings (margin,
    /// dt, ramps).
    pub fn of(
        arm: &'a A,
        path: &'a HandPath,
        config: &SearchConfig,
        sigma: VectorOf<A::Point>,
    ) -> Problem<'a, A> {
        Problem {
            arm,
            path,
            limits: limits_of(arm, config.margin),
            sigma,
            dt: config.dt,
            ramp: config.ramp,
        }
    }

    /// The hand moving along the path at constant speed `sd` (m/s), sampled every dt.
    pub fn track(&self, sd: f64) -> Track {
        Track::constant_speed(self.path, sd, self.dt)
    }

    /// The stepper of (10) on branch `elbow` along `track`.
    pub fn stepper<'t>(&self, track: &'t Track, elbow: Elbow) -> Stepper<'t, A>
    where
        'a: 't,
    {
        Stepper {
            arm: self.arm,
            sigma: self.sigma,
            limits: self.limits,
            elbow,
            track,
        }
    }
}

/// Start states of a search over the redundancy: both elbow branches (positive first), each
/// with the `n` values of [`rx_grid`].
pub fn start_grid(n: usize) -> Vec<(Elbow, f64)> {
    Elbow::BOTH
        .iter()
        .flat_map(|&e| rx_grid(n).map(move |rx| (e, rx)))
        .collect()
}

/// The centres of `n` equal bins of Rx over [-pi, pi), rad: [`bin_centre`] of 0..n.
pub fn rx_grid(n: usize) -> impl Iterator<Item = f64> + Clone {
    (0..n).map(move |i| bin_centre(i, n))
}

/// The centre of bin i of `n` equal bins of Rx over [-pi, pi), rad.
pub fn bin_centre(i: usize, n: usize) -> f64 {
    let pi = std::f64::consts::PI;
    // -pi + (i + 1/2) 2 pi / n, in this order of operations: the start grids, the bound's
    // and the viable sets' bins were written so (the edge-state grid of `search` rounds its
    // own way and keeps it)
    -pi + (i as f64 + 0.5) * 2.0 * pi / n as f64
}
