//! The hand's motion sampled every dt (sample k at t = k dt): what the planner steps along.
//!
//! The controller holds each sample's command for one interval, so the limits must hold over the
//! whole interval [t_k, t_k+1), not only at the samples (DESIGN.md). Each sample therefore keeps
//! the hand acceleration approached from the left (end of the previous interval, Ra still held)
//! and every instant inside its interval where the hand acceleration jumps (a line meeting an
//! arc, a ramp's acceleration switching off).

use crate::arm::Vec2;
use crate::path::HandPath;
use crate::redundancy::TaskPoint;

/// A jump of the hand acceleration strictly inside an interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jump {
    /// Where in the interval, as a fraction in (0, 1) of dt.
    pub fraction: f64,
    /// Hand motion just after the jump.
    pub task: TaskPoint,
    /// Hand acceleration just before the jump, m/s^2.
    pub rdd_before: Vec2,
}

/// One sample of the hand's motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Arc length s, m.
    pub s: f64,
    /// Hand speed sd, m/s.
    pub sd: f64,
    /// Hand motion at t_k, with the acceleration of the interval that starts here.
    pub task: TaskPoint,
    /// Hand acceleration approached from the left (end of interval k-1), m/s^2.
    pub rdd_left: Vec2,
    /// Acceleration jumps inside (t_k, t_k+1).
    pub jumps: Vec<Jump>,
}

/// The sampled hand motion: samples 0..=n at t = k dt.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Sample period, s.
    pub dt: f64,
    /// The samples.
    pub samples: Vec<Sample>,
}

/// A scalar motion along the path: (s, sd, sdd) at time t (m, m/s, m/s^2), left or right limit.
pub trait Profile {
    /// s, sd and sdd at t; `left` asks for the limit from below where sdd jumps.
    fn at(&self, t: f64, left: bool) -> (f64, f64, f64);
    /// Times (s) where sdd jumps.
    fn sdd_jumps(&self) -> Vec<f64>;
}

/// Constant hand speed from s = s0.
#[derive(Debug, Clone, Copy)]
pub struct ConstantSpeed {
    /// Start arc length, m.
    pub s0: f64,
    /// Hand speed, m/s.
    pub sd: f64,
}

impl Profile for ConstantSpeed {
    fn at(&self, t: f64, _left: bool) -> (f64, f64, f64) {
        (self.s0 + self.sd * t, self.sd, 0.0)
    }
    fn sdd_jumps(&self) -> Vec<f64> {
        Vec::new()
    }
}

/// (3) generalised to a varying speed: r = f, rd = f' sd, rdd = f' sdd + f'' sd^2.
fn task_point(path: &HandPath, s: f64, sd: f64, sdd: f64, left: bool) -> TaskPoint {
    let p = if left {
        path.point_left(s)
    } else {
        path.point(s)
    };
    TaskPoint {
        r: p.f,
        rd: p.f1 * sd,
        rdd: p.f1 * sdd + p.f2 * sd * sd,
    }
}

impl Track {
    /// Samples `n + 1` instants t = k dt of `profile` along `path`.
    pub fn new(path: &HandPath, profile: &dyn Profile, n: usize, dt: f64) -> Track {
        // instants where the hand acceleration jumps: curvature jumps crossed, and sdd jumps
        // (time, exact arc length for curvature jumps)
        let mut jump_times: Vec<(f64, Option<f64>)> =
            profile.sdd_jumps().into_iter().map(|t| (t, None)).collect();
        let (s_first, _, _) = profile.at(0.0, false);
        let (s_last, _, _) = profile.at(n as f64 * dt, false);
        for sj in path.curvature_jumps() {
            if sj > s_first && sj < s_last {
                jump_times.push((crossing_time(profile, sj, n as f64 * dt), Some(sj)));
            }
        }
        jump_times.sort_by(|a, b| a.0.total_cmp(&b.0));
        let samples = (0..=n)
            .map(|k| {
                let t = k as f64 * dt;
                let (s, sd, sdd) = profile.at(t, false);
                let (sl, sdl, sddl) = profile.at(t, true);
                let jumps = jump_times
                    .iter()
                    .filter(|(tj, _)| *tj > t + 1e-12 * dt && *tj < t + dt - 1e-12 * dt)
                    .map(|&(tj, s_exact)| {
                        let (sj, sdj, sddj) = profile.at(tj, false);
                        let (_, sdl, sddl) = profile.at(tj, true);
                        let sj = s_exact.unwrap_or(sj);
                        Jump {
                            fraction: (tj - t) / dt,
                            task: task_point(path, sj, sdj, sddj, false),
                            rdd_before: task_point(path, sj, sdl, sddl, true).rdd,
                        }
                    })
                    .collect();
                Sample {
                    s,
                    sd,
                    task: task_point(path, s, sd, sdd, false),
                    rdd_left: task_point(path, sl, sdl, sddl, true).rdd,
                    jumps,
                }
            })
            .collect();
        Track { dt, samples }
    }

    /// Constant speed `sd` (m/s) over the whole path from s = 0: samples until s >= L.
    pub fn constant_speed(path: &HandPath, sd: f64, dt: f64) -> Track {
        let n = Track::constant_speed_intervals(path, sd, dt);
        Track::new(path, &ConstantSpeed { s0: 0.0, sd }, n, dt)
    }

    /// Intervals of [`Track::constant_speed`]: the fewest of dt (s) at sd (m/s) that cover the
    /// path, ceil(L / (sd dt)).
    pub fn constant_speed_intervals(path: &HandPath, sd: f64, dt: f64) -> usize {
        (path.length / (sd * dt) - 1e-9).ceil().max(1.0) as usize
    }

    /// Number of intervals (samples - 1).
    pub fn intervals(&self) -> usize {
        self.samples.len() - 1
    }
}

/// Time in [0, horizon] at which a monotone profile reaches arc length `s` (bisection).
fn crossing_time(profile: &dyn Profile, s: f64, horizon: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, horizon);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if profile.at(mid, false).0 < s {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}
