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
    /// Called during the work on one speed, every [`ALONG_EVERY`] samples: the stage and the
    /// arc length it has reached, s (m; below 0 and past the path's length on the ramps).
    fn along(&self, _sd: f64, _stage: Stage, _s: f64) {}
    /// Whether the caller asked planning to stop (a Python caller's Ctrl-C): checked before
    /// each speed is tried, so planning stops within one speed's work.
    fn cancelled(&self) -> bool {
        false
    }
}

/// What the work on one speed is doing, for [`Progress::along`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// The viable sets, computed backwards from the end at rest.
    Sets,
    /// The motion, extracted forwards through them.
    Extraction,
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Stage::Sets => "viable sets",
            Stage::Extraction => "extraction",
        })
    }
}

/// How often, in samples, the work on one speed reports where it is (50 ms of motion; the
/// front end decides how often it shows it).
pub const ALONG_EVERY: usize = 50;

/// No progress output.
pub struct Quiet;
impl Progress for Quiet {
    fn speed(&self, _: f64, _: usize) {}
}
