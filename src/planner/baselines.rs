//! The general method of Table II: Ra = 0 everywhere (the minimum joint-acceleration-norm
//! motion), with the best initial Rx found by search over a grid on both elbow branches
//! (Rv = 0 at s0), and the highest speed at which some start keeps the limits.
//! The previous method [3] is the search of Fig. 2 with the whole path one difficult section
//! (`sections::whole`).

use super::attempt::Chain;
use super::search::{Progress, SearchConfig};
use super::step::{Choice, Limits, State, Stepper};
use super::track::Track;
use crate::arm::{Arm, Elbow, Vec3};
use crate::error::{Error, Result};
use crate::path::HandPath;
use rayon::prelude::*;

/// Initial Rx values tried per branch.
pub const RX_GRID: usize = 360;

/// Initial states of the Ra = 0 search: both branches, RX_GRID values of Rx, Rv = 0.
pub fn starts() -> Vec<(Elbow, f64)> {
    Elbow::BOTH
        .iter()
        .flat_map(|&e| {
            (0..RX_GRID).map(move |i| {
                (
                    e,
                    -std::f64::consts::PI
                        + (i as f64 + 0.5) * 2.0 * std::f64::consts::PI / RX_GRID as f64,
                )
            })
        })
        .collect()
}

/// Intervals the Ra = 0 motion completes from each start in `starts` at speed sd.
pub fn reach(
    arm: &Arm,
    path: &HandPath,
    sd: f64,
    config: &SearchConfig,
    starts: &[(Elbow, f64)],
) -> (Vec<usize>, usize) {
    let track = Track::constant_speed(path, sd, config.dt);
    reach_on(arm, &track, config, starts)
}

/// As [`reach`] on any track (starting at its sample 0 with Rv = 0).
pub fn reach_on(
    arm: &Arm,
    track: &Track,
    config: &SearchConfig,
    starts: &[(Elbow, f64)],
) -> (Vec<usize>, usize) {
    let n = track.intervals();
    let limits = Limits::new(arm, config.margin);
    let reached = starts
        .par_iter()
        .map(|&(elbow, rx)| {
            let st = Stepper {
                arm,
                sigma: Vec3::from(config.sigma),
                limits,
                elbow,
                track,
            };
            let Some(mut node) = st.node(0, State { rx, rv: 0.0 }) else {
                return 0;
            };
            let mut k = 0;
            while k < n {
                match st.step(&node, Choice::Exact(0.0)) {
                    Some(s) => node = s.next,
                    None => break,
                }
                k += 1;
            }
            k
        })
        .collect();
    (reached, n)
}

/// How far each start gets with Ra = 0 at speed sd: (elbow, Rx0, intervals completed).
fn best_start(
    arm: &Arm,
    path: &HandPath,
    sd: f64,
    config: &SearchConfig,
) -> (Elbow, f64, usize, usize) {
    let starts = starts();
    let (reached, n) = reach(arm, path, sd, config, &starts);
    let (i, &k) = reached
        .iter()
        .enumerate()
        .max_by_key(|(i, k)| (**k, usize::MAX - i))
        .unwrap_or((0, &0));
    (starts[i].0, starts[i].1, k, n)
}

/// The fastest Ra = 0 motion: halve the speed until some start completes the path, then bisect.
pub fn ra0(
    arm: &Arm,
    path: &HandPath,
    config: &SearchConfig,
    progress: &dyn Progress,
) -> Result<Chain> {
    let feasible = |sd: f64| {
        progress.speed(sd, 2 * RX_GRID);
        let (elbow, rx, k, n) = best_start(arm, path, sd, config);
        (k == n).then_some((elbow, rx, n, k)).ok_or((k, n))
    };
    let mut sd = config.initial_speed;
    let mut ok = loop {
        match feasible(sd) {
            Ok(v) => break (sd, v),
            Err((k, _)) if sd / 2.0 < config.lowest_speed => {
                let s = k as f64 * sd * config.dt;
                return Err(Error::Infeasible {
                    speed: sd,
                    s,
                    cause: "Ra = 0 from every initial Rx breaks a limit".into(),
                });
            }
            Err(_) => sd /= 2.0,
        }
    };
    let mut hi = if ok.0 < config.initial_speed {
        2.0 * ok.0
    } else {
        f64::INFINITY
    };
    while hi - ok.0 > config.resolution + 1e-12 {
        let next = if hi.is_finite() {
            0.5 * (ok.0 + hi)
        } else {
            ok.0 + config.speed_step
        };
        match feasible(next) {
            Ok(v) => ok = (next, v),
            Err(_) => hi = next,
        }
    }
    let (speed, (elbow, rx, n, _)) = ok;
    Ok(Chain {
        elbow,
        speed,
        start: State { rx, rv: 0.0 },
        ras: vec![0.0; n],
    })
}
