//! Progress of a long search, reported to the front end (a progress line). A leaf module.

use crate::error::stop::Failure;

/// Progress of a search, for a progress line.
pub trait Progress: Sync {
    /// Called before each speed is tried.
    fn speed(&self, sd: f64, edge_states: usize);
    /// Called after each speed with its outcome.
    fn outcome(&self, _sd: f64, _found: bool, _failure: Option<&Failure>) {}
    /// Called after each difficult section of an attempt: sections done of `total`, and how
    /// many edge states there joined the motion.
    fn section(&self, _sd: f64, _done: usize, _total: usize, _alive: usize) {}
}

/// No progress output.
pub struct Quiet;
impl Progress for Quiet {
    fn speed(&self, _: f64, _: usize) {}
}
