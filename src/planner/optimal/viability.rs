//! The viable sets: per sample, per elbow branch and per Rx bin (`bins` over a full turn), the
//! Rv from which the rest of the path can still be completed within the limits, as an interval.
//!
//! A state (Rx, Rv) at sample k is viable when some Ra admissible over the whole interval (13)
//! (torque at its start, its end and both sides of every jump, as the stepper takes it) moves
//! it into the viable interval of sample k + 1 at the Rx it reaches: by (10),
//! Rv' = Rv + dt (Udot^T qd + Ra) and Rx' = Rx + dt Sigma qd.
//!
//! Between two non-empty bins the interval ends are interpolated linearly. Where the set ends
//! between two bins, the non-empty one's front says where: found at every sample by bisection
//! between the two centres on whether the interval there is empty (`with_edges`), with the
//! interval at the last Rx inside. Fronts carried from one sample to the next instead (moved by
//! the drift of Rx) gained or lost part of a bin at every crossing: the speed test they gave
//! was not monotone in the speed (at 64 bins on the frame, margin 0.1: sets at 0.2840 m/s but
//! none at 0.2830) and a finer grid could lower the speed (256 bins 0.2875, 512 bins 0.2852).
//! Each sample's set has its own bins: `sample_cells` takes any number, and the lookup into the
//! next sample's set is by Rx, whatever its bins.

use super::grid::{bin_position, bin_rx, lookup, spacing, Cell, Front};
use super::reach::{
    bisect, keeping_limits, reaches_next, sampled, torque_end, touching_ends, Side, CHEAP_MARGIN,
    WARM,
};
use crate::planner::model::{ArmModel, ModelConfig};
use crate::planner::step::Stepper;
use crate::redundancy::Bounds;

/// Bisection steps for an end set by the state's own limits (when regula falsi fails).
const END_REFINE: usize = 10;
/// The solved ends are tested this far inside, rad/s.
const END_NUDGE: f64 = 1e-6;

/// The viable interval of one bin at sample k (`next` = None: the last sample, where every
/// state that keeps the limits is viable).
fn bin_cell<A: ArmModel>(st: &Stepper<A>, k: usize, rx: f64, next: Option<&[Cell]>) -> Cell {
    let sample = &st.track.samples[k];
    let task = sample.task;
    let Some(config) = st.config(sample.s, &task, rx) else {
        return Cell::EMPTY;
    };
    let vb = config.velocity_bounds(&task.rd, &st.limits.velocity);
    if !vb.feasible() {
        return Cell::EMPTY;
    }
    let Some(next) = next else {
        return keeping_limits(st, k, rx, &vb)
            .map_or(Cell::EMPTY, |(lo, hi)| Cell::interval(lo, hi));
    };
    let reached = reached(st, k, &config, &vb, next);
    if reached.iter().all(Cell::is_empty) {
        return Cell::EMPTY;
    }
    // where the states go, a first guess for the ends' solvers: the next interval at the same
    // Rx, or where none is there (the set's edge, drifting), at the first Rx reached with one
    let here = lookup(next, rx);
    let start = if here.is_empty() {
        reached.into_iter().find(|c| !c.is_empty()).unwrap_or(here)
    } else {
        here
    };
    // the bin's configuration is tested at many Rv
    let family = st.family(config, &task);
    let ok = |rv: f64| reaches_next(st, (&family, k), rv, next, (Side::Both, 0.0));
    // an end clipped to the velocity bounds is tested again there
    let clip = |(v, keeps): (f64, bool), bound: f64, low: bool| {
        let clipped = if low { v < bound } else { v > bound };
        let v = if clipped { bound } else { v };
        let v = if low { v + END_NUDGE } else { v - END_NUDGE };
        (v, if clipped { ok(v) } else { keeps })
    };
    let solved = touching_ends(st, &family, k, next, start)
        .map(|(lo, hi)| (clip(lo, vb.lo, true), clip(hi, vb.hi, false)));
    match solved {
        Some(((lo, _), (hi, _))) if lo > hi => Cell::EMPTY,
        Some(((lo, lo_ok), (hi, hi_ok))) if ok(0.5 * (lo + hi)) => {
            // an end the next interval does not set is set by the state's own limits
            let mid = 0.5 * (lo + hi);
            let limit_end = |outside: f64| {
                // the end moves little from one sample to the next: first a narrow bracket
                // around the next sample's end
                let guess = if outside < mid { start.lo } else { start.hi };
                let dir = (outside - mid).signum();
                let near = torque_end(st, &family, k, next, guess - dir * WARM, guess + dir * WARM);
                // where neither bracket holds the end, the middle stands for it, and a warm end
                // inside the middle is kept: both err on the small side (the extraction checks
                // every step with the stepper); bisecting instead changed no 64-bin speed and
                // cost 4 mm/s on freeform at 128 bins
                let v = near.unwrap_or_else(|| {
                    torque_end(st, &family, k, next, mid, outside).unwrap_or(mid)
                });
                if ok(v) {
                    v
                } else {
                    bisect(&ok, mid, outside, END_REFINE)
                }
            };
            let lo = if lo_ok { lo } else { limit_end(lo) };
            let hi = if hi_ok { hi } else { limit_end(hi) };
            Cell::interval(lo, hi)
        }
        // the ends not solved for: sampled, each Rv first tested with the cheap successor
        _ => {
            let near =
                |rv: f64| reaches_next(st, (&family, k), rv, next, (Side::Cheap, CHEAP_MARGIN));
            sampled(vb.lo, vb.hi, &|rv| near(rv) && ok(rv))
                .map_or(Cell::EMPTY, |(lo, hi)| Cell::interval(lo, hi))
        }
    }
}

/// The next set's intervals at the Rx reached in one interval from (sample k, Rx) with Rv at
/// the low end, the middle and the high end of the velocity bounds `vb`: Rx + dt Sigma qd,
/// affine in Rv (10). All empty: no Rv here reaches the next set.
fn reached<A: ArmModel>(
    st: &Stepper<A>,
    k: usize,
    config: &A::Config,
    vb: &Bounds,
    next: &[Cell],
) -> [Cell; 3] {
    let rd = st.track.samples[k].task.rd;
    let dt = st.track.dt;
    let rate = |rv: f64| st.state_rate(config, &rd, rv, 0.0)[0];
    let (a, b) = (
        config.rx() + dt * rate(vb.lo),
        config.rx() + dt * rate(vb.hi),
    );
    [a, 0.5 * (a + b), b].map(|x| lookup(next, x))
}

/// How far each next interval is held back at either end when the cells before it are
/// computed, rad/s (at most a quarter of its width).
pub const SLACK: f64 = 1e-3;

/// `set` with each interval narrowed by SLACK at both ends (a quarter of its width where it is
/// narrower than 4 SLACK, so none empties): the ends the backward pass solves for are accurate
/// to about 1e-4 rad/s and the grid interpolates between bins, so a state computed to reach
/// the narrowed set reaches the set itself with room to spare, and the sets err on the safe
/// side (a viable set that promised more than the stepper grants stops the extraction).
fn held_back(set: &[Cell]) -> Vec<Cell> {
    set.iter()
        .map(|c| {
            if c.is_empty() {
                return *c;
            }
            let d = SLACK.min(0.25 * (c.hi - c.lo));
            let narrow = |f: Front| {
                let d = SLACK.min(0.25 * (f.hi - f.lo).max(0.0));
                Front::fixed(f.reach, f.lo + d, f.hi - d)
            };
            Cell {
                lo: c.lo + d,
                hi: c.hi - d,
                left: narrow(c.left),
                right: narrow(c.right),
            }
        })
        .collect()
}

/// The cells of the last sample of a rest-to-rest track on both branches: the hand at rest, so
/// Rv = 0 (qd = U Rv = 0) wherever the arm can be at that Rx within the limits.
pub fn rest_cells<A: ArmModel>(
    steppers: &[Stepper<A>; 2],
    k: usize,
    bins: usize,
) -> [Vec<Cell>; 2] {
    use crate::planner::step::State;
    steppers.each_ref().map(|st| {
        (0..bins)
            .map(|j| {
                match st.node(
                    k,
                    State {
                        rx: bin_rx(j, bins),
                        rv: 0.0,
                    },
                ) {
                    Some(_) => Cell::interval(0.0, 0.0),
                    None => Cell::EMPTY,
                }
            })
            .collect()
    })
}

/// The cells of sample k on both branches (`steppers`: positive and negative elbow; `next`:
/// the cells of k + 1 on any bins, None at the last sample) on `bins` bins per branch: all bins
/// of both in one parallel pass (those [`within_reach`] of no cell of `next` empty without
/// evaluation), then the fronts of the cells next to an empty bin in another.
pub fn sample_cells<A: ArmModel>(
    steppers: &[Stepper<A>; 2],
    k: usize,
    bins: usize,
    next: Option<&[Vec<Cell>; 2]>,
) -> [Vec<Cell>; 2] {
    use rayon::prelude::*;
    // the cells of k are computed towards the next ones held back by SLACK (see `held_back`)
    let held = next.map(|n| n.each_ref().map(|set| held_back(set)));
    let next = held.as_ref();
    let reach = next.map(|n| [0, 1].map(|e| within_reach(&steppers[e], &n[e], bins)));
    let cells: Vec<Cell> = (0..2 * bins)
        .into_par_iter()
        .map(|j| {
            let e = j / bins;
            if reach.as_ref().is_some_and(|r| !r[e][j % bins]) {
                return Cell::EMPTY;
            }
            let n = next.map(|n| n[e].as_slice());
            bin_cell(&steppers[e], k, bin_rx(j % bins, bins), n)
        })
        .collect();
    let (pos, neg) = cells.split_at(bins);
    let Some(next) = next else {
        return [pos.to_vec(), neg.to_vec()];
    };
    let both = [pos, neg];
    let edged: Vec<Cell> = (0..2 * bins)
        .into_par_iter()
        .map(|j| {
            let e = j / bins;
            with_edges(&steppers[e], k, both[e], j % bins, &next[e])
        })
        .collect();
    let (pos, neg) = edged.split_at(bins);
    [pos.to_vec(), neg.to_vec()]
}

/// How narrow the bracket of a cell's edge is made, bin spacings. On the frame, 1/16, 1/32 and
/// 1/128 gave 0.0890, 0.1138 and 0.1200 m/s at margin 0.3 (a slow track) and 0.2845, 0.2831,
/// 0.2831 m/s at margin 0.1, the last in 10 % more time.
const EDGE_RESOLUTION: f64 = 1.0 / 32.0;
/// Halvings locating the next set's edge on its interpolated lookup (cheap: no dynamics).
const LOOKUP_STEPS: usize = 16;
/// How far a cell's edge is looked for on either side of where the next edge goes, bin
/// spacings.
const EDGE_BRACKET: f64 = 0.125;

/// Cell i of sample k (`cells`: sample k's cells) with its fronts towards empty neighbours.
fn with_edges<A: ArmModel>(
    st: &Stepper<A>,
    k: usize,
    cells: &[Cell],
    i: usize,
    next: &[Cell],
) -> Cell {
    let bins = cells.len();
    let mut cell = cells[i];
    if cell.is_empty() {
        return cell;
    }
    for dir in [1i64, -1] {
        let j = (i as i64 + dir).rem_euclid(bins as i64) as usize;
        if !cells[j].is_empty() {
            continue;
        }
        let front = edge(
            st,
            k,
            &cell,
            bin_rx(i, bins),
            spacing(bins),
            dir as f64,
            next,
        );
        if dir > 0 {
            cell.right = front;
        } else {
            cell.left = front;
        }
    }
    cell
}

/// Where the set of `cell` (centre x, spacing h) ends towards `dir` (+1 or -1), with its
/// interval there: bracketed around [`edge_guess`] (a bracket of EDGE_BRACKET on the side the
/// guess falls, widened to the neighbour's centre when its outer end is still inside, or from
/// the centre to the neighbour's when there is no guess), then bisected to EDGE_RESOLUTION on
/// whether the interval at that Rx against `next` is empty or another piece.
fn edge<A: ArmModel>(
    st: &Stepper<A>,
    k: usize,
    cell: &Cell,
    x: f64,
    h: f64,
    dir: f64,
    next: &[Cell],
) -> Front {
    let at = |t: f64| x + dir * t * h;
    let probe = |t: f64, last: (f64, f64)| {
        let c = bin_cell(st, k, at(t), Some(next));
        // an interval apart from the last one inside is another piece of the set
        (!(c.is_empty() || c.lo > last.1 || c.hi < last.0)).then_some((c.lo, c.hi))
    };
    let own = (cell.lo, cell.hi);
    // a bracket [inside, outside] of the edge, with the interval at `inside`
    let guess = edge_guess(st, k, cell, x, h, dir, next);
    let (mut inside, mut outside, mut interval) = match guess {
        None => (0.0, 1.0, own),
        Some(g) => match probe(g, own) {
            Some(iv) => {
                let out = (g + EDGE_BRACKET).min(1.0);
                match probe(out, iv).filter(|_| out < 1.0) {
                    Some(iv_out) => (out, 1.0, iv_out),
                    None => (g, out, iv),
                }
            }
            None => {
                let below = g - EDGE_BRACKET;
                match (below > 0.0).then(|| probe(below, own)).flatten() {
                    Some(iv) => (below, g, iv),
                    None => (0.0, below.max(g.min(EDGE_BRACKET)), own),
                }
            }
        },
    };
    while outside - inside > EDGE_RESOLUTION {
        let t = 0.5 * (inside + outside);
        match probe(t, interval) {
            Some(iv) => (inside, interval) = (t, iv),
            None => outside = t,
        }
    }
    // the middle of the last bracket: taking its inner end instead lost up to a bracket's width
    // at every sample, and on a slow track (margin 0.3: 2,700 samples at 0.1 m/s) the sets
    // emptied where a motion exists; the extraction checks every step with the stepper
    Front::fixed(0.5 * (inside + outside), interval.0, interval.1)
}

/// Where the edge of `cell`'s set (centre x, spacing h) towards `dir` is first looked for, in
/// spacings from x within (0, 1]: the next set's edge on its lookup, moved back by the drift
/// dt Sigma qd of a state there (so an edge that stays keeps its place rather than the grid's);
/// `None` when the next set is empty at x or the guess falls at the centre or beyond reach.
fn edge_guess<A: ArmModel>(
    st: &Stepper<A>,
    k: usize,
    cell: &Cell,
    x: f64,
    h: f64,
    dir: f64,
    next: &[Cell],
) -> Option<f64> {
    let at = |t: f64| x + dir * t * h;
    let on_next = |t: f64| !lookup(next, at(t)).is_empty();
    if !on_next(0.0) {
        return None;
    }
    let t_next = bisect(&on_next, 0.0, 1.0, LOOKUP_STEPS);
    let sample = &st.track.samples[k];
    let task = sample.task;
    let config = st.config(sample.s, &task, x)?;
    // Rv at the middle of the next interval there (of the cell's own where it is empty)
    let n = lookup(next, at(t_next));
    let rv = if n.is_empty() {
        0.5 * (cell.lo + cell.hi)
    } else {
        0.5 * (n.lo + n.hi)
    };
    // drift dt Sigma qd (10), rad
    let drift = st.track.dt * st.state_rate(&config, &task.rd, rv, 0.0)[0];
    // t = t_next - dir drift / h, spacings
    let guess = t_next - dir * drift / h;
    (guess.is_finite() && guess > 0.0).then_some(guess.min(1.0))
}

/// Which of `bins` bins can reach `next` at all in one interval: those whose centre lies within
/// one of next's bin spacings (the farthest a lookup reaches beyond a non-empty cell) plus the
/// largest drift dt |Sigma qd| <= dt sum |Sigma_i| qd_lim,i of a state of sample k.
fn within_reach<A: ArmModel>(st: &Stepper<A>, next: &[Cell], bins: usize) -> Vec<bool> {
    let drift: f64 = (0..st.arm.joints())
        .map(|i| st.sigma[i].abs() * st.limits.velocity[i])
        .sum::<f64>()
        * st.track.dt;
    let span = spacing(next.len()) + drift;
    let mut reach = vec![false; bins];
    for (j, _) in next.iter().enumerate().filter(|(_, c)| !c.is_empty()) {
        let x = bin_rx(j, next.len());
        // centres i with |x_i - x| <= span: positions (x +- span + pi) / h - 1/2 on the grid
        let lo = (bin_position(x - span, bins) - 0.5).ceil() as i64;
        let steps = (2.0 * span / spacing(bins)).ceil() as i64 + 1;
        for i in lo..lo + steps {
            reach[i.rem_euclid(bins as i64) as usize] = true;
        }
    }
    reach
}
