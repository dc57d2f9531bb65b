//! What a search produces and passes between its parts: the chain (start state and Ra per
//! interval), edge states, the counters and where an attempt stopped. A leaf module.

use super::step::State;
use crate::arm::Elbow;

/// Counters over a whole search.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct Stats {
    /// Speeds tried.
    pub speeds: usize,
    /// Edge states from which a difficult-section path was searched.
    pub edge_states: usize,
    /// Of those, paths that reached the section's end.
    pub survivors: usize,
    /// Easy-section connections attempted.
    pub connections: usize,
    /// Switching surfaces built.
    pub surfaces: usize,
}

/// A complete motion at one speed: the state at s = 0 and the Ra held on every interval.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// Elbow branch.
    pub elbow: Elbow,
    /// Hand speed, m/s.
    pub speed: f64,
    /// State at sample 0.
    pub start: State,
    /// Ra per interval 0..n, rad/s^2.
    pub ras: Vec<f64>,
}

/// An edge state: (Rx, Rv) at a section switching point, on one elbow branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeState {
    /// Elbow branch.
    pub elbow: Elbow,
    /// The state.
    pub x: State,
}

/// The sample index of arc length s (m) at speed sd (m/s) and period dt (s), at most n.
pub fn sample_of(s: f64, sd: f64, dt: f64, n: usize) -> usize {
    ((s / (sd * dt)).round() as usize).min(n)
}
