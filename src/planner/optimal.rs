//! The optimum over the redundant state (beyond the paper): for a given constant speed, the
//! viable set at every sample — the (Rx, Rv) from which the rest of the path can still be
//! completed within the limits — computed backwards from the free end; the highest speed at
//! which it is non-empty at s0 is found by bisection, and the motion is extracted forwards
//! through it.
//!
//! Representation: per sample, per elbow branch and per Rx bin (RX_BINS over a full turn), the
//! viable Rv form an interval. A state (Rx, Rv) at k is viable when some admissible Ra (13)
//! moves it into the interval of sample k + 1 at its next Rx (interpolated between bins): the
//! next Rv spans Rv + dt (drift + [F_tau, G_tau]) by (10). The interval's ends are found on a
//! grid of RV_SAMPLES then refined by bisection. This is an approximation of the viability
//! kernel: the extraction replays the motion with the full stepper (limits over every interval)
//! and a speed counts only when it succeeds.

use super::attempt::Chain;
use super::step::{Choice, Limits, State, Stepper};
use super::track::Track;
use crate::arm::{Arm, Elbow, Vec3};
use crate::redundancy::{Configuration, RedundantPoint};
use rayon::prelude::*;

/// Rv samples across [F_v, G_v] per bin before the ends are refined.
pub const RV_SAMPLES: usize = 16;
/// Bisection steps refining each end of a viable interval.
pub const RV_REFINE: usize = 6;

/// Viable Rv interval of one bin (empty when lo > hi).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lowest viable Rv, rad/s.
    pub lo: f64,
    /// Highest viable Rv, rad/s.
    pub hi: f64,
}

impl Interval {
    const EMPTY: Interval = Interval {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
    };
    fn is_empty(&self) -> bool {
        self.lo > self.hi
    }
}

/// The viable sets at every sample: `sets[k][elbow][bin]`.
pub struct Viability {
    /// Rx bin count over [-pi, pi).
    pub bins: usize,
    /// Per sample, per branch (positive, negative), per bin.
    pub sets: Vec<[Vec<Interval>; 2]>,
}

fn bin_rx(i: usize, bins: usize) -> f64 {
    -std::f64::consts::PI + (i as f64 + 0.5) * 2.0 * std::f64::consts::PI / bins as f64
}

/// The viable interval at Rx (rad) interpolated between the two nearest bins (wrapping); empty
/// when either is.
fn lookup(set: &[Interval], rx: f64) -> Interval {
    let bins = set.len();
    let two_pi = 2.0 * std::f64::consts::PI;
    let x = ((rx + std::f64::consts::PI).rem_euclid(two_pi)) / two_pi * bins as f64 - 0.5;
    let i0 = x.floor();
    let w = x - i0;
    let a = set[(i0 as i64).rem_euclid(bins as i64) as usize];
    let b = set[((i0 as i64) + 1).rem_euclid(bins as i64) as usize];
    if a.is_empty() || b.is_empty() {
        return Interval::EMPTY;
    }
    Interval {
        lo: a.lo + w * (b.lo - a.lo),
        hi: a.hi + w * (b.hi - a.hi),
    }
}

/// Whether (Rx, Rv) at sample k can move into `next` with some admissible Ra.
fn viable(st: &Stepper, config: &Configuration, k: usize, rv: f64, next: &[Interval]) -> bool {
    let task = st.track.samples[k].task;
    let p = RedundantPoint::from_config(st.arm, &st.sigma, *config, &task, rv);
    let b = p.torque_bounds(&st.limits.torque);
    if !b.feasible() || (0..3).any(|i| p.qd[i].abs() > st.limits.velocity[i]) {
        return false;
    }
    let r = p.state_derivative(0.0);
    let dt = st.track.dt;
    let target = lookup(next, config.rx + dt * r[0]);
    let (lo, hi) = (rv + dt * (r[1] + b.lo), rv + dt * (r[1] + b.hi));
    !target.is_empty() && lo <= target.hi && hi >= target.lo
}

/// The viable interval of one bin at sample k (or all feasible states at the last sample).
fn bin_interval(st: &Stepper, k: usize, rx: f64, next: Option<&[Interval]>) -> Interval {
    let task = st.track.samples[k].task;
    let Ok(config) = Configuration::new(st.arm, &st.sigma, &task.r, rx, st.elbow) else {
        return Interval::EMPTY;
    };
    let vb = config.velocity_bounds(&task.rd, &st.limits.velocity);
    if !vb.feasible() {
        return Interval::EMPTY;
    }
    let ok = |rv: f64| match next {
        Some(n) => viable(st, &config, k, rv, n),
        None => st.node(k, State { rx, rv }).is_some(),
    };
    let grid: Vec<f64> = (0..=RV_SAMPLES)
        .map(|j| vb.lo + vb.width() * j as f64 / RV_SAMPLES as f64)
        .collect();
    let hits: Vec<usize> = (0..grid.len()).filter(|&j| ok(grid[j])).collect();
    let (Some(&first), Some(&last)) = (hits.first(), hits.last()) else {
        return Interval::EMPTY;
    };
    // refine each end between the last miss and the first hit
    let refine = |mut inside: f64, mut outside: f64| {
        for _ in 0..RV_REFINE {
            let mid = 0.5 * (inside + outside);
            if ok(mid) {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        inside
    };
    let lo = if first > 0 {
        refine(grid[first], grid[first - 1])
    } else {
        grid[first]
    };
    let hi = if last + 1 < grid.len() {
        refine(grid[last], grid[last + 1])
    } else {
        grid[last]
    };
    Interval { lo, hi }
}

/// The viable sets at speed sd, backwards from the free end.
pub fn viability(arm: &Arm, track: &Track, limits: Limits, sigma: Vec3, bins: usize) -> Viability {
    let n = track.intervals();
    let mut sets: Vec<[Vec<Interval>; 2]> = vec![[Vec::new(), Vec::new()]; n + 1];
    for k in (0..=n).rev() {
        for (e, elbow) in Elbow::BOTH.iter().enumerate() {
            let st = Stepper {
                arm,
                sigma,
                limits,
                elbow: *elbow,
                track,
            };
            let next = (k < n).then(|| sets[k + 1][e].clone());
            sets[k][e] = (0..bins)
                .into_par_iter()
                .map(|i| bin_interval(&st, k, bin_rx(i, bins), next.as_deref()))
                .collect();
        }
    }
    Viability { bins, sets }
}

/// Extracts a motion forwards through the viable sets: start at Rv = 0 where that is viable
/// (else the middle of the widest interval), then at every sample the Ra nearest 0 that keeps
/// the next state inside the next interval with a 10 % margin.
pub fn extract(
    arm: &Arm,
    track: &Track,
    limits: Limits,
    sigma: Vec3,
    v: &Viability,
    speed: f64,
) -> Option<Chain> {
    let n = track.intervals();
    let mut starts: Vec<(f64, Elbow, State)> = Vec::new();
    for (e, elbow) in Elbow::BOTH.iter().enumerate() {
        for (i, iv) in v.sets[0][e]
            .iter()
            .enumerate()
            .filter(|(_, iv)| !iv.is_empty())
        {
            let rv = if iv.lo <= 0.0 && 0.0 <= iv.hi {
                0.0
            } else {
                0.5 * (iv.lo + iv.hi)
            };
            let room = (rv - iv.lo).min(iv.hi - rv) + if rv == 0.0 { 10.0 } else { 0.0 };
            starts.push((
                room,
                *elbow,
                State {
                    rx: bin_rx(i, v.bins),
                    rv,
                },
            ));
        }
    }
    starts.sort_by(|a, b| b.0.total_cmp(&a.0));
    starts.into_iter().take(8).find_map(|(_, elbow, start)| {
        let e = (elbow == Elbow::Negative) as usize;
        let st = Stepper {
            arm,
            sigma,
            limits,
            elbow,
            track,
        };
        let mut node = st.node(0, start)?;
        let mut ras = Vec::with_capacity(n);
        for k in 0..n {
            let dt = track.dt;
            let r = node.point.state_derivative(0.0);
            let target = lookup(&v.sets[k + 1][e], node.x.rx + dt * r[0]);
            if target.is_empty() {
                return None;
            }
            let m = 0.1 * (target.hi - target.lo);
            let natural = node.x.rv + dt * r[1];
            let want = natural.clamp(target.lo + m, (target.hi - m).max(target.lo + m));
            let step = st.step(&node, Choice::Value((want - node.x.rv) / dt - r[1]))?;
            ras.push(step.ra);
            node = step.next;
        }
        Some(Chain {
            elbow,
            speed,
            start,
            ras,
        })
    })
}

/// Counters of an optimal search.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct OptimalStats {
    /// Speeds tried.
    pub speeds: usize,
    /// Rx bins per branch.
    pub bins: usize,
}

/// A complete motion at speed sd through the viable sets, with ramps that keep the limits.
fn at_speed(
    arm: &Arm,
    path: &crate::path::HandPath,
    config: &super::search::SearchConfig,
    sd: f64,
    bins: usize,
) -> Option<Chain> {
    let track = Track::constant_speed(path, sd, config.dt);
    let limits = Limits::new(arm, config.margin);
    let sigma = Vec3::from(config.sigma);
    let v = viability(arm, &track, limits, sigma, bins);
    let chain = extract(arm, &track, limits, sigma, &v, sd)?;
    super::motion::generate(arm, path, &chain, sigma, limits, config.dt, &config.ramp).ok()?;
    Some(chain)
}

/// The highest speed with a viable motion (and ramps): from the initial speed (halved while
/// infeasible) up by the speed step, then bisection to the resolution.
pub fn optimal(
    arm: &Arm,
    path: &crate::path::HandPath,
    config: &super::search::SearchConfig,
    bins: usize,
    progress: &dyn super::search::Progress,
) -> crate::Result<(Chain, OptimalStats)> {
    let mut stats = OptimalStats { speeds: 0, bins };
    let mut try_at = |sd: f64| {
        stats.speeds += 1;
        progress.speed(sd, 2 * bins);
        let r = at_speed(arm, path, config, sd, bins);
        progress.outcome(sd, r.is_some(), None);
        r
    };
    let mut sd = config.initial_speed;
    let mut best = loop {
        if let Some(c) = try_at(sd) {
            break c;
        }
        if sd / 2.0 < config.lowest_speed {
            return Err(crate::Error::Infeasible {
                speed: sd,
                s: 0.0,
                cause: "the viable set at s0 is empty at every speed tried".into(),
            });
        }
        sd /= 2.0;
    };
    let (mut lo, mut hi) = (sd, f64::INFINITY);
    while hi - lo > config.resolution + 1e-12 {
        let next = if hi.is_finite() {
            0.5 * (lo + hi)
        } else {
            lo + config.speed_step
        };
        match try_at(next) {
            Some(c) => {
                best = c;
                lo = next;
            }
            None => hi = next,
        }
    }
    Ok((best, stats))
}
