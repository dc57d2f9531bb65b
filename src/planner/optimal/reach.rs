//! Where a state goes in one interval and the ends of a bin's viable interval: the successor of
//! (Rx, Rv) by (10) with the Ra admissible over the interval (13), as the stepper takes it, and
//! the Rv where the reachable Rv just touch the next viable interval (secant) or where the
//! admissible Ra closes (regula falsi).

use super::grid::{lookup, Cell};
use crate::planner::model::{ArmModel, FamilyOf, ModelConfig, ModelPoint};
use crate::planner::step::{Node, State, Stepper};
use crate::redundancy::Bounds;

/// Rv samples across [F_v, G_v] per bin where the ends cannot be solved for directly.
pub const RV_SAMPLES: usize = 16;
/// Bisection steps refining a sampled end of a viable interval.
pub const RV_REFINE: usize = 6;
/// Secant iterations solving for an end of the viable interval, at most.
const END_ITERATIONS: usize = 8;
/// The cheap secant iteration hands over to the stepper's below this residual, rad/s.
const CHEAP_TOLERANCE: f64 = 1e-4;
/// The secant iteration stops once the residual is below this, rad/s.
const END_TOLERANCE: f64 = 1e-5;
/// Regula falsi steps for an end set by the torque limits.
const TORQUE_END_STEPS: usize = 6;
/// Half-width of the first bracket around the next sample's end, rad/s.
pub(super) const WARM: f64 = 0.05;
/// Regula falsi stops once the bracket is this narrow, rad/s.
const TORQUE_END_TOLERANCE: f64 = 1e-3;
/// Where (Rx, Rv) at sample k leads.
pub(super) struct Successor {
    /// The Rv reachable at k + 1 with the admissible Ra, rad/s.
    pub(super) reach: (f64, f64),
    /// The viable interval of k + 1 at the Rx reached.
    pub(super) target: Cell,
    /// Whether (Rx, Rv) keeps the limits itself: |qd| <= qd_lim and some Ra is admissible.
    pub(super) keeps_limits: bool,
    /// Width G_tau - F_tau of the admissible Ra (negative: none), rad/s^2.
    pub(super) width: f64,
}

/// How a successor is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Side {
    /// The bounds at the interval's start and Euler's end state: a cheap first guess.
    Cheap,
    /// The bounds over the whole interval as the stepper takes it (start, end and jumps) with Ra
    /// held at the admissible value nearest 0 at the start.
    Middle,
    /// As `Middle` with Ra at F_tau: the lowest reachable Rv' is exact.
    Lower,
    /// As `Middle` with Ra at G_tau: the highest reachable Rv' is exact.
    Upper,
    /// `Lower` and `Upper` both.
    Both,
}

pub(super) fn successor<A: ArmModel>(
    st: &Stepper<A>,
    family: &FamilyOf<A>,
    k: usize,
    rv: f64,
    next: &[Cell],
    side: Side,
) -> Successor {
    let config = &family.config;
    let point = st.family_point(family, rv);
    let b0 = point.torque_bounds(&st.limits.torque);
    let v_ok = st.velocity_ok(&point);
    let dt = st.track.dt;
    let r = point.state_derivative(0.0);
    let node = Node {
        k,
        x: State {
            rx: config.rx(),
            rv,
        },
        point,
    };
    // Rv' = Rv + dt (r_v + Ra) by (10); the stepper's end state moves by dt per unit Ra
    let euler = |ra: f64| State {
        rx: config.rx() + dt * r[0],
        rv: rv + dt * (r[1] + ra),
    };
    // a motion that leaves the workspace within the interval: the start bounds stand in (the
    // extraction's stepper refuses such a step); the predictor's configurations do not depend
    // on Ra, so both ends share them
    let predicted = (side != Side::Cheap).then(|| st.predicted(&node)).flatten();
    let held = |ra: f64| {
        predicted
            .as_ref()
            .and_then(|p| st.interval_torque_bounds_with(&node, ra, p))
            .unwrap_or((b0, euler(ra)))
    };
    let mid = b0.clamp(0.0);
    // (bounds, end state, Ra held) for the lower and the upper end of the reach
    let (lower, upper) = match side {
        Side::Cheap => ((b0, euler(mid), mid), (b0, euler(mid), mid)),
        Side::Middle => {
            let (b, e) = held(mid);
            ((b, e, mid), (b, e, mid))
        }
        Side::Lower => {
            let (b, e) = held(b0.lo);
            ((b, e, b0.lo), (b, e, b0.lo))
        }
        Side::Upper => {
            let (b, e) = held(b0.hi);
            ((b, e, b0.hi), (b, e, b0.hi))
        }
        Side::Both => {
            let (bl, el) = held(b0.lo);
            let (bu, eu) = held(b0.hi);
            ((bl, el, b0.lo), (bu, eu, b0.hi))
        }
    };
    let feasible = lower.0.feasible() || upper.0.feasible();
    // where no Ra is admissible the reach is taken at the middle one (the state is not viable)
    let reach_at = |(b, e, ra): (Bounds, State, f64), upper_end: bool| {
        let a = if !b.feasible() {
            0.5 * (b.lo + b.hi)
        } else if upper_end {
            b.hi
        } else {
            b.lo
        };
        e.rv + dt * (a - ra)
    };
    Successor {
        reach: (reach_at(lower, false), reach_at(upper, true)),
        target: lookup(next, upper.1.rx),
        keeps_limits: v_ok && feasible && b0.feasible(),
        width: upper.0.hi.min(lower.0.hi) - lower.0.lo.max(upper.0.lo),
    }
}

/// How far the cheap successor's reach may miss the next interval and the state still be
/// tested with the stepper, rad/s (the two differ by O(dt^2), about 1e-4 rad/s).
pub(super) const CHEAP_MARGIN: f64 = 1e-2;

/// Whether (Rx, Rv) at sample k can move into `next` with some admissible Ra, the successor
/// taken as `side` says, its reach allowed to miss the next interval by `margin` (rad/s):
/// viable with `Side::Both` and 0; with `Side::Cheap` (bounds at the interval's start, Euler's
/// end state) and [`CHEAP_MARGIN`], a necessary test that costs no step of the stepper.
pub(super) fn reaches_next<A: ArmModel>(
    st: &Stepper<A>,
    (family, k): (&FamilyOf<A>, usize),
    rv: f64,
    next: &[Cell],
    (side, margin): (Side, f64),
) -> bool {
    let n = successor(st, family, k, rv, next, side);
    n.keeps_limits
        && !n.target.is_empty()
        && n.reach.0 <= n.target.hi + margin
        && n.reach.1 >= n.target.lo - margin
}

/// The boundary between an Rv where `ok` holds and one where it does not, by `steps` halvings;
/// the last Rv found where it holds.
pub(super) fn bisect(
    ok: &dyn Fn(f64) -> bool,
    mut inside: f64,
    mut outside: f64,
    steps: usize,
) -> f64 {
    for _ in 0..steps {
        let mid = 0.5 * (inside + outside);
        if ok(mid) {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    inside
}

/// The first and last of RV_SAMPLES + 1 Rv over [lo, hi] where `ok` holds, each refined by
/// bisection towards its missing neighbour; `None` when it holds nowhere.
pub(super) fn sampled(lo: f64, hi: f64, ok: &dyn Fn(f64) -> bool) -> Option<(f64, f64)> {
    let grid: Vec<f64> = (0..=RV_SAMPLES)
        .map(|j| lo + (hi - lo) * j as f64 / RV_SAMPLES as f64)
        .collect();
    let hits: Vec<usize> = (0..grid.len()).filter(|&j| ok(grid[j])).collect();
    let (&first, &last) = (hits.first()?, hits.last()?);
    let lo = match first {
        0 => grid[0],
        j => bisect(ok, grid[j], grid[j - 1], RV_REFINE),
    };
    let hi = if last + 1 < grid.len() {
        bisect(ok, grid[last], grid[last + 1], RV_REFINE)
    } else {
        grid[last]
    };
    Some((lo, hi))
}

/// Residual of an end of the viable interval at Rv: how far the reachable Rv overlap the next
/// interval there (`low_end`: Rv'(G_tau) - lo', else Rv'(F_tau) - hi'); `None` off the next set.
pub(super) fn end_residual(n: &Successor, low_end: bool) -> Option<f64> {
    let g = if low_end {
        n.reach.1 - n.target.lo
    } else {
        n.reach.0 - n.target.hi
    };
    (!n.target.is_empty()).then_some(g)
}

/// Secant steps on an end's residual from (v, g) with `slope`, until |g| < tol; the last Rv,
/// residual, slope and successor there.
pub(super) fn secant(
    eval: &dyn Fn(f64) -> Option<(f64, Successor)>,
    mut v: f64,
    mut g: f64,
    mut slope: f64,
    mut last: Successor,
    tol: f64,
    steps: usize,
) -> Option<(f64, f64, f64, Successor)> {
    for _ in 0..steps {
        if g.abs() < tol {
            break;
        }
        let v1 = v - g / slope;
        let (g1, n1) = eval(v1)?;
        let s = (g1 - g) / (v1 - v);
        // secant slope, kept positive and away from zero (the dynamics give ~1)
        slope = if s.is_finite() && s > 0.05 { s } else { 1.0 };
        (v, g, last) = (v1, g1, n1);
    }
    v.is_finite().then_some((v, g, slope, last))
}

/// The ends of the viable interval where the reachable Rv just touch the next interval: the
/// lowest Rv solves Rv'(G_tau) = lo' and the highest Rv'(F_tau) = hi', each by the secant
/// method from `start`, the next interval where the states go (Rv' moves with Rv at slope ~1):
/// first with the
/// cheap successor, then with the stepper's. Each end comes with whether the state there keeps
/// the limits itself; `None` when an iterate leaves the next set.
pub(super) fn touching_ends<A: ArmModel>(
    st: &Stepper<A>,
    family: &FamilyOf<A>,
    k: usize,
    next: &[Cell],
    start: Cell,
) -> Option<((f64, bool), (f64, bool))> {
    if start.is_empty() {
        return None;
    }
    let solve = |v0: f64, low_end: bool| -> Option<(f64, bool)> {
        let cheap = |v: f64| {
            let n = successor(st, family, k, v, next, Side::Cheap);
            Some((end_residual(&n, low_end)?, n))
        };
        let full = |v: f64| {
            let side = if low_end { Side::Upper } else { Side::Lower };
            let n = successor(st, family, k, v, next, side);
            Some((end_residual(&n, low_end)?, n))
        };
        let (g0, n0) = cheap(v0)?;
        let (v, _, slope, _) = secant(&cheap, v0, g0, 1.0, n0, CHEAP_TOLERANCE, END_ITERATIONS)?;
        let (g, n) = full(v)?;
        let (v, _, _, n) = secant(&full, v, g, slope, n, END_TOLERANCE, END_ITERATIONS)?;
        Some((v, n.keeps_limits))
    };
    Some((solve(start.lo, true)?, solve(start.hi, false)?))
}

/// Where the admissible Ra closes (G_tau = F_tau over the interval) between an Rv inside,
/// where it is open, and one outside: regula falsi (Illinois) on the width G_tau - F_tau, the
/// last Rv found inside; `None` when the two do not bracket it.
pub(super) fn torque_end<A: ArmModel>(
    st: &Stepper<A>,
    family: &FamilyOf<A>,
    k: usize,
    next: &[Cell],
    inside: f64,
    outside: f64,
) -> Option<f64> {
    let width = |v: f64| successor(st, family, k, v, next, Side::Middle).width;
    let (mut a, mut fa) = (inside, width(inside));
    let (mut b, mut fb) = (outside, width(outside));
    if !(fa > 0.0 && fb < 0.0) {
        return None;
    }
    let mut side = 0;
    for _ in 0..TORQUE_END_STEPS {
        let c = b - fb * (b - a) / (fb - fa);
        let fc = width(c);
        if fc > 0.0 {
            (a, fa) = (c, fc);
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        } else {
            (b, fb) = (c, fc);
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        }
        if (b - a).abs() < TORQUE_END_TOLERANCE {
            break;
        }
    }
    Some(a)
}

/// The first and last sampled Rv within the velocity bounds `vb` where (Rx, Rv) at sample k
/// keeps the limits itself (rad/s); `None` when none does.
pub(super) fn keeping_limits<A: ArmModel>(
    st: &Stepper<A>,
    k: usize,
    rx: f64,
    vb: &Bounds,
) -> Option<(f64, f64)> {
    let keeps = |rv: f64| st.node(k, State { rx, rv }).is_some();
    sampled(vb.lo, vb.hi, &keeps)
}
