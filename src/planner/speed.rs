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
        let r = attempt(sd);
        progress.outcome(sd, r.is_ok(), r.as_ref().err());
        r.map_err(|f| last = f).ok()
    });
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's schedule: from 0.15 m/s, up by 0.01, halved down to 0.002.
    fn paper(halving_bounds: bool) -> Schedule {
        Schedule::Stepped {
            initial: 0.15,
            step: 0.01,
            lowest: 0.002,
            halving_bounds,
        }
    }

    /// The speeds a schedule tries against a threshold: feasible below `v_max`.
    fn tried(schedule: Schedule, v_max: f64) -> (Result<f64, f64>, Vec<f64>) {
        let mut seen = Vec::new();
        let r = fastest(&schedule, 0.001, &mut |v| {
            seen.push(v);
            (v <= v_max).then_some(v)
        });
        (r.map(|x| x.0), seen)
    }

    #[test]
    fn each_schedule_brackets_and_bisects_to_the_threshold() {
        let stepped = paper(false);
        let geometric = Schedule::Geometric {
            first: 0.3,
            up: 1.5,
            down: 0.85,
            lowest: 0.002,
        };
        for v_max in [0.013, 0.2444, 0.9] {
            for s in [stepped, geometric] {
                let (r, seen) = tried(s, v_max);
                let v = r.unwrap_or(f64::NAN);
                assert!(
                    v <= v_max && v_max - v <= 0.001 + 1e-12,
                    "{s:?} at {v_max}: {v}"
                );
                assert!(seen.len() < 200, "{s:?}: {} probes", seen.len());
            }
        }
        // the paper's schedule: 0.15, then up by 0.01: 0.16 ... 0.25 fails, then bisection
        let (_, seen) = tried(stepped, 0.2444);
        assert_eq!(seen[..3], [0.15, 0.16, 0.17]);
        let near = |x: f64| seen.iter().any(|v| (v - x).abs() < 1e-9);
        assert!(near(0.25) && near(0.245) && near(0.2425), "{seen:?}");
        // halving: 0.15 and 0.075 fail; with halving_bounds the bisection is in [0.0375, 0.075]
        let bounded = paper(true);
        let (_, seen) = tried(bounded, 0.05);
        assert_eq!(seen[..3], [0.15, 0.075, 0.0375]);
        assert!((seen[3] - 0.05625).abs() < 1e-12, "{seen:?}");
    }

    #[test]
    fn nothing_feasible_is_an_error_with_the_last_value_tried() {
        let s = paper(false);
        let (r, seen) = tried(s, 0.0);
        assert_eq!(r, Err(*seen.last().unwrap_or(&0.0)));
        assert!(seen.iter().all(|&v| v >= 0.002));
        // the good end of a Between that fails is the error
        let (r, seen) = tried(
            Schedule::Between {
                good: 0.3,
                bad: 0.0,
            },
            -1.0,
        );
        assert_eq!((r, seen), (Err(0.3), vec![0.3]));
    }

    #[test]
    fn between_bisects_towards_the_bad_end_in_either_direction() {
        // the smallest margin that passes: feasible at and above 0.07 (x = margin, good = 0.3)
        let mut seen = Vec::new();
        let r = fastest(
            &Schedule::Between {
                good: 0.3,
                bad: 0.0,
            },
            0.005,
            &mut |m| {
                seen.push(m);
                (m >= 0.07).then_some(m)
            },
        );
        let m = r.map(|x| x.0).unwrap_or(f64::NAN);
        assert!((0.07..0.075 + 1e-12).contains(&m), "{m}");
        assert_eq!(seen[..3], [0.3, 0.0, 0.15]);
        // both ends feasible: the bad end is the answer after two probes
        let r = fastest(
            &Schedule::Between {
                good: 0.3,
                bad: 0.1,
            },
            0.005,
            &mut Some,
        );
        assert_eq!(r.map(|x| x.0), Ok(0.1));
    }

    /// Records every outcome reported.
    #[derive(Default)]
    struct Outcomes(std::sync::Mutex<Vec<(f64, bool, Option<Stop>)>>);

    impl Progress for Outcomes {
        fn speed(&self, _: f64, _: usize) {}
        fn outcome(&self, sd: f64, found: bool, failure: Option<&Failure>) {
            if let Ok(mut v) = self.0.lock() {
                v.push((sd, found, failure.map(|f| f.stop)));
            }
        }
    }

    #[test]
    fn the_speed_driver_reports_each_outcome_and_names_the_last_failure() {
        let geometric = Schedule::Geometric {
            first: 0.3,
            up: 1.5,
            down: 0.85,
            lowest: 0.1,
        };
        // feasible up to 0.2: one outcome per probe, the failures with their cause
        let seen = Outcomes::default();
        let mut probes = 0;
        let found = fastest_speed(&geometric, 0.001, &seen, &mut |sd| {
            probes += 1;
            if sd <= 0.2 {
                Ok(sd)
            } else {
                Err(Failure {
                    s: sd,
                    stop: Stop::ViableSetEmpty,
                })
            }
        });
        let (v, t) = found.unwrap_or((f64::NAN, f64::NAN));
        assert!(v <= 0.2 && 0.2 - v <= 0.001 && v == t, "{v} {t}");
        let outcomes = seen.0.into_inner().unwrap_or_default();
        assert_eq!(outcomes.len(), probes);
        for (sd, ok, stop) in outcomes {
            assert_eq!(ok, sd <= 0.2);
            assert_eq!(stop, (!ok).then_some(Stop::ViableSetEmpty));
        }
        // nothing feasible: Infeasible at the last speed tried, with the last failure's place
        let none = fastest_speed(&geometric, 0.001, &Outcomes::default(), &mut |sd| {
            Err::<f64, _>(Failure {
                s: 10.0 * sd,
                stop: Stop::NoRampIn,
            })
        });
        match none {
            Err(Error::Infeasible { speed, s, stop }) => {
                assert!((0.1..0.1 / 0.85).contains(&speed) && (s - 10.0 * speed).abs() < 1e-12);
                assert_eq!(stop, Stop::NoRampIn);
            }
            other => panic!("{other:?}"),
        }
    }
}
