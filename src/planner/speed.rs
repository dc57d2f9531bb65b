//! The one speed driver every method shares: bracket the fastest feasible speed by a schedule,
//! then bisect between the last feasible and the first infeasible speed down to a resolution.
//! The probe is the method's own attempt at one speed (it may carry state from probe to probe:
//! the partitioned search seeds its next edge states from the last success). Above the progress
//! and stop modules only.

use super::progress::Progress;
use crate::error::stop::{Failure, Stop};
use crate::error::Error;

/// How the bracket is found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Schedule {
    /// The paper's Fig. 2: from `initial`, halved while infeasible (giving up below `lowest`),
    /// then raised by `step` while feasible. With `halving_bounds`, a speed that failed while
    /// halving bounds the search from above (the bisection starts at once).
    Stepped {
        /// First speed, m/s.
        initial: f64,
        /// Step up, m/s.
        step: f64,
        /// Lowest speed tried, m/s.
        lowest: f64,
        /// Whether the last failed halving bounds the search.
        halving_bounds: bool,
    },
    /// A probe at `first`, then geometric steps up by `up` while feasible, or down by `down`
    /// while not (giving up below `lowest`).
    Geometric {
        /// First speed, m/s.
        first: f64,
        /// Factor up (> 1).
        up: f64,
        /// Factor down (< 1).
        down: f64,
        /// Lowest speed tried, m/s.
        lowest: f64,
    },
    /// A quantity known feasible at `good` (tried first: when it fails, nothing is) and bisected
    /// towards `bad` (tried second: when it is feasible too, it is the answer). `good` may lie
    /// above `bad` (the smallest passing margin).
    Between {
        /// The end that must be feasible (the searched quantity's unit: m/s, or a margin).
        good: f64,
        /// The end sought towards (same unit).
        bad: f64,
    },
}

/// The feasible value nearest the bracket's infeasible end (the fastest speed) and what the
/// probe returned there, after bisecting until the bracket is at most `resolution` wide. `Err`
/// with the last value tried when nothing down to the schedule's lowest is feasible.
pub fn fastest<T>(
    schedule: &Schedule,
    resolution: f64,
    probe: &mut dyn FnMut(f64) -> Option<T>,
) -> Result<(f64, T), f64> {
    let (mut good, mut best, mut bad) = bracket(schedule, probe)?;
    while (bad - good).abs() > resolution + 1e-12 {
        let next = 0.5 * (good + bad);
        match probe(next) {
            Some(t) => (good, best) = (next, t),
            None => bad = next,
        }
    }
    Ok((good, best))
}

/// The fastest feasible constant hand speed (m/s) by `schedule` and bisection to `resolution`,
/// with `attempt` at each speed (`Ok`: the motion found; `Err`: where and why it stopped),
/// every outcome reported to `progress` the same way for every method. When no speed down to
/// the schedule's lowest is feasible, [`Error::Infeasible`] at the last speed tried, with the
/// last failure.
pub fn fastest_speed<T>(
    schedule: &Schedule,
    resolution: f64,
    progress: &dyn Progress,
    attempt: &mut dyn FnMut(f64) -> Result<T, Failure>,
) -> crate::Result<(f64, T)> {
    let mut last = Failure {
        s: 0.0,
        stop: Stop::NothingTried,
    };
    let found = fastest(schedule, resolution, &mut |sd| {
        // once cancelled, no speed is tried: the schedule runs out at once
        if progress.cancelled() {
            return None;
        }
        let r = attempt(sd);
        progress.outcome(sd, r.is_ok(), r.as_ref().err());
        r.map_err(|f| last = f).ok()
    });
    if progress.cancelled() {
        return Err(Error::Interrupted);
    }
    found.map_err(|speed| Error::Infeasible {
        speed,
        s: last.s,
        stop: last.stop,
    })
}

/// (feasible value, its result, infeasible value) by the schedule.
fn bracket<T>(
    schedule: &Schedule,
    probe: &mut dyn FnMut(f64) -> Option<T>,
) -> Result<(f64, T, f64), f64> {
    match *schedule {
        Schedule::Stepped {
            initial,
            step,
            lowest,
            halving_bounds,
        } => {
            let mut sd = initial;
            let mut best = loop {
                if let Some(t) = probe(sd) {
                    break t;
                }
                if sd / 2.0 < lowest {
                    return Err(sd);
                }
                sd /= 2.0;
            };
            if halving_bounds && sd < initial {
                return Ok((sd, best, 2.0 * sd));
            }
            let mut good = sd;
            loop {
                let next = good + step;
                match probe(next) {
                    Some(t) => (good, best) = (next, t),
                    None => return Ok((good, best, next)),
                }
            }
        }
        Schedule::Geometric {
            first,
            up,
            down,
            lowest,
        } => match probe(first) {
            Some(mut best) => {
                let mut good = first;
                loop {
                    let next = good * up;
                    match probe(next) {
                        Some(t) => (good, best) = (next, t),
                        None => return Ok((good, best, next)),
                    }
                }
            }
            None => {
                let mut bad = first;
                loop {
                    let next = bad * down;
                    if next < lowest {
                        return Err(bad);
                    }
                    match probe(next) {
                        Some(t) => return Ok((next, t, bad)),
                        None => bad = next,
                    }
                }
            }
        },
        Schedule::Between { good, bad } => {
            let best = probe(good).ok_or(good)?;
            match probe(bad) {
                Some(t) => Ok((bad, t, bad)),
                None => Ok((good, best, bad)),
            }
        }
    }
}
