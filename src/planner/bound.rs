//! The pointwise physical upper bound on the constant hand speed: at each s, the highest speed
//! for which some (elbow branch, Rx, Rv) keeps every limit at that point alone, with some
//! admissible Ra ((13) non-empty and (14) holding), ignoring continuity. Its minimum over s
//! bounds what any planner can reach on the path. The sup over (Rx, Rv) is found on a grid
//! (the branches the arm has, Rx every 2 degrees, Rv over [F_v, G_v] in 24 steps) refined locally around
//! the best point, so it is a numerical estimate of the bound, not a proof.

use super::model::{ArmModel, LimitsOf, ModelConfig, ModelPoint, VectorOf};
use super::step::{limits_of, Limits};
use crate::arm::Elbow;
use crate::error::stop::Binding;
use crate::path::HandPath;
use crate::redundancy::TaskPoint;
use rayon::prelude::*;
use serde::Serialize;

/// Rx values per branch on the grid.
pub const RX_GRID: usize = 180;
/// Rv values across [F_v, G_v] on the grid.
pub const RV_GRID: usize = 24;
/// Highest speed considered, m/s.
pub const SPEED_CAP: f64 = 2.0;

/// The bound at one arc length.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundPoint {
    /// Arc length, m.
    pub s: f64,
    /// Highest feasible constant hand speed there, m/s.
    pub speed: f64,
    /// What binds just above it (written "torque j<lo>/j<hi>" or "velocity j<i>" in
    /// bound.csv, [`Binding::short`]).
    pub binding: Binding,
}

/// The limits, Sigma and path an arm's bound is taken under.
struct Under<'a, A: ArmModel> {
    arm: &'a A,
    limits: Limits<LimitsOf<A::Point>>,
    sigma: VectorOf<A::Point>,
    path: &'a HandPath,
}

/// Feasibility margin of a state at path point s under the hand motion `task`: the torque
/// interval's width G - F (rad/s^2, negative when empty), or -inf outside the velocity limits
/// or where the arm cannot be.
fn margin<A: ArmModel>(
    u: &Under<A>,
    (s, task): (f64, &TaskPoint),
    elbow: Elbow,
    rx: f64,
    rv: f64,
) -> (f64, Binding) {
    let Ok(c) = u.arm.configuration(&u.sigma, s, &task.r, rx, elbow) else {
        return (f64::NEG_INFINITY, Binding::Workspace);
    };
    let p = u.arm.point(&u.sigma, c, task, rv);
    let qd = p.qd();
    if let Some(j) = (0..u.arm.joints()).find(|&i| qd[i].abs() > u.limits.velocity[i]) {
        return (f64::NEG_INFINITY, Binding::Velocity { joint: Some(j) });
    }
    let b = p.torque_bounds(&u.limits.torque);
    let binding = Binding::Torque {
        lower: b.lo_joint,
        upper: b.hi_joint,
        width: b.width(),
    };
    (b.width(), binding)
}

/// A state at one point of the path and how far it keeps the limits.
#[derive(Debug, Clone, Copy)]
struct Probe {
    /// The smallest relative margin to a limit (negative: one is broken).
    margin: f64,
    /// The limit with that margin.
    binding: Binding,
    /// The elbow branch.
    elbow: Elbow,
    /// Rx, rad.
    rx: f64,
    /// Rv, rad/s.
    rv: f64,
}

/// The best (largest margin) state at speed sd: grid over both branches, then a local
/// pattern search around the best grid point.
fn best_margin<A: ArmModel>(u: &Under<A>, s: f64, left: bool, sd: f64) -> (f64, Binding) {
    let (arm, path) = (u.arm, u.path);
    let pt = if left {
        path.point_left(s)
    } else {
        path.point(s)
    };
    let task = TaskPoint {
        r: pt.f,
        rd: pt.f1 * sd,
        rdd: pt.f2 * sd * sd,
    };
    let mut best = Probe {
        margin: f64::NEG_INFINITY,
        binding: Binding::Workspace,
        elbow: Elbow::Positive,
        rx: 0.0,
        rv: 0.0,
    };
    // the least empty Rv interval of the joint speeds (its width, rad/s, the largest of the
    // negative ones) and the joint setting its lower end (else its upper)
    let mut closest = (f64::NEG_INFINITY, None);
    for elbow in Elbow::BOTH {
        for rx in super::problem::rx_grid(RX_GRID) {
            let Ok(c) = arm.configuration(&u.sigma, s, &task.r, rx, elbow) else {
                continue;
            };
            let vb = c.velocity_bounds(&task.rd, &u.limits.velocity);
            if !vb.feasible() {
                // no Rv keeps the joint speeds here: the least empty interval names what
                // binds where no state keeps them
                if vb.width() > closest.0 {
                    closest = (vb.width(), vb.lo_joint.or(vb.hi_joint));
                }
                continue;
            }
            for j in 0..=RV_GRID {
                let rv = vb.lo + vb.width() * j as f64 / RV_GRID as f64;
                let (m, binding) = margin(u, (s, &task), elbow, rx, rv);
                if m > best.margin {
                    best = Probe {
                        margin: m,
                        binding,
                        elbow,
                        rx,
                        rv,
                    };
                }
            }
        }
    }
    if best.margin == f64::NEG_INFINITY && closest.0 > f64::NEG_INFINITY {
        best.binding = Binding::Velocity { joint: closest.1 };
    }
    // pattern search around the best grid point
    let Probe {
        margin: mut m,
        binding: mut why,
        elbow,
        mut rx,
        mut rv,
    } = best;
    let (mut hx, mut hv) = (std::f64::consts::PI / RX_GRID as f64, 0.5);
    for _ in 0..30 {
        let mut moved = false;
        for (dx, dv) in [(hx, 0.0), (-hx, 0.0), (0.0, hv), (0.0, -hv)] {
            let (mm, w) = margin(u, (s, &task), elbow, rx + dx, rv + dv);
            if mm > m {
                (m, why, rx, rv, moved) = (mm, w, rx + dx, rv + dv, true);
            }
        }
        if !moved {
            hx /= 2.0;
            hv /= 2.0;
        }
    }
    (m, why)
}

/// The highest speed at s (bisection on the sign of the best margin, both sides of a jump).
fn bound_at<A: ArmModel>(u: &Under<A>, s: f64) -> BoundPoint {
    let sides: &[bool] = if u
        .path
        .curvature_jumps()
        .iter()
        .any(|&j| (j - s).abs() < 1e-12)
    {
        &[false, true]
    } else {
        &[false]
    };
    let feasible = |sd: f64| {
        sides
            .iter()
            .all(|&left| best_margin(u, s, left, sd).0 >= 0.0)
    };
    let (mut lo, mut hi) = (0.0, SPEED_CAP);
    if feasible(hi) {
        return BoundPoint {
            s,
            speed: hi,
            binding: Binding::None,
        };
    }
    for _ in 0..14 {
        let mid = 0.5 * (lo + hi);
        if feasible(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let binding = sides
        .iter()
        .map(|&left| best_margin(u, s, left, hi))
        .find(|m| m.0 < 0.0)
        .map_or(Binding::Unnamed, |m| m.1);
    BoundPoint {
        s,
        speed: lo,
        binding,
    }
}

/// The bound of any arm (with its Sigma, n) along the path every `ds` (m) and at every
/// curvature jump, under the planning limits with `margin`. Rx is gridded over the whole turn
/// on both branches; an arm that cannot be at an (s, Rx) (off its branch or its seed table)
/// contributes nothing there.
pub fn pointwise_bound_of<A: ArmModel>(
    arm: &A,
    sigma: VectorOf<A::Point>,
    path: &HandPath,
    margin: f64,
    ds: f64,
) -> Vec<BoundPoint> {
    let under = Under {
        arm,
        limits: limits_of(arm, margin),
        sigma,
        path,
    };
    let n = (path.length / ds).ceil().max(1.0) as usize;
    let mut s: Vec<f64> = (0..=n).map(|k| (k as f64 * ds).min(path.length)).collect();
    s.extend(path.curvature_jumps());
    s.sort_by(f64::total_cmp);
    s.dedup();
    s.par_iter().map(|&s| bound_at(&under, s)).collect()
}
