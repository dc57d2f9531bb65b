//! The speed driver every method shares (`planner::speed`): each schedule brackets and bisects
//! to a threshold, reports each outcome and names the last failure.

use redundant_plan::error::stop::{Failure, Stop};
use redundant_plan::planner::speed::{fastest, fastest_speed, Schedule};
use redundant_plan::planner::Progress;
use redundant_plan::Error;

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
