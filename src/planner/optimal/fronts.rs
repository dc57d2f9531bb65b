//! Fronts: where the viable set ends in Rx between two bins. Each non-empty bin next to an
//! empty one keeps how far its interval reaches towards it, as an affine function of Rv (each
//! Rv drifts in Rx at its own rate), moved back by the drift of Rx at every sample. Pinned to the
//! bins instead (a state counting only when both neighbours do), the set could not grow
//! against the drift and lost a bin of Rx every few samples at a corner. A bin where no Rv keeps
//! the limits at all (a static limit of the arm there) holds its neighbour's front at half a bin.

use super::grid::{bin_rx, spacing, Cell, Front, STATIC_FRONT};
use super::reach::{is_limit, successor, Side};
use crate::planner::step::Stepper;
use crate::redundancy::Configuration;

/// The front of `next` beyond bin i towards `dir` (+1 higher Rx, -1 lower), bin spacings from
/// bin i's centre, with the Rv interval of the cell it belongs to: 1 when bin i and the
/// neighbour are both non-empty, bin i's reach when only it is, the neighbour-behind's reach
/// less one when bin i is empty and that one is not, else 0 (which errs on the small side).
pub(super) fn front_at(next: &[Cell], i: usize, dir: i64) -> (Front, f64, f64) {
    let bins = next.len() as i64;
    let at = |j: i64| next[j.rem_euclid(bins) as usize];
    let (here, ahead, behind) = (at(i as i64), at(i as i64 + dir), at(i as i64 - dir));
    let reach = |c: &Cell| if dir > 0 { c.right } else { c.left };
    match (here.is_empty(), ahead.is_empty()) {
        (false, false) => (Front::fixed(1.0), here.lo, here.hi),
        (false, true) => (reach(&here), here.lo, here.hi),
        (true, _) if !behind.is_empty() => {
            let f = reach(&behind);
            let f = Front {
                at0: f.at0 - 1.0,
                ..f
            };
            (f, behind.lo, behind.hi)
        }
        _ => (Front::fixed(0.0), here.lo, here.hi),
    }
}

/// The front of cell i at sample k towards `dir` from the front of k + 1: backwards in time it
/// moves against the drift dt Sigma qd of each Rv, and each Rv takes the Ra that reaches the
/// best Rv' of the next cell:
/// front_k(v) = max_Ra front_k+1(v') - dir dt Sigma qd(v) / h, v' = v + dt (r_v + Ra) kept
/// inside the next cell's interval; evaluated at the ends of the cell's interval, affine between.
pub(super) fn moved_front(
    st: &Stepper,
    config: &Configuration,
    k: usize,
    cell: &Cell,
    next: &[Cell],
    i: usize,
    dir: i64,
) -> Front {
    let h = spacing(next.len());
    let dt = st.track.dt;
    let (f, lo1, hi1) = front_at(next, i, dir);
    if lo1 > hi1 {
        return f;
    }
    let at = |v: f64| {
        let n = successor(st, config, k, v, next, Side::Both);
        let best = if f.slope > 0.0 { n.reach.1 } else { n.reach.0 };
        let v1 = best.clamp(lo1, hi1);
        f.at0 + f.slope * v1 - dir as f64 * dt * n.rx_rate / h
    };
    let (g_lo, g_hi) = (at(cell.lo), at(cell.hi));
    let slope = if cell.hi - cell.lo > 1e-9 {
        (g_hi - g_lo) / (cell.hi - cell.lo)
    } else {
        0.0
    };
    Front {
        at0: g_lo - slope * cell.lo,
        slope,
    }
}

/// Cell i of sample k with its fronts set from those of k + 1 (`cells`: sample k's cells).
pub(super) fn with_fronts(st: &Stepper, k: usize, cells: &[Cell], i: usize, next: &[Cell]) -> Cell {
    let bins = cells.len();
    let mut cell = cells[i];
    let task = st.track.samples[k].task;
    if cell.is_empty() {
        return cell;
    }
    let Ok(config) = Configuration::new(st.arm, &st.sigma, &task.r, bin_rx(i, bins), st.elbow)
    else {
        return cell;
    };
    for dir in [1i64, -1] {
        let j = (i as i64 + dir).rem_euclid(bins as i64) as usize;
        let ahead = cells[j];
        let reach = if !ahead.is_empty() {
            Front::fixed(1.0)
        } else {
            let f = moved_front(st, &config, k, &cell, next, i, dir);
            // the empty neighbour's centre is not viable: the front stays short of it (short
            // of half-way to a limit) for every Rv of the cell
            let limit = ahead.limit || is_limit(st, k, bin_rx(j, bins));
            let most = if limit { STATIC_FRONT } else { 1.0 };
            let top = f.slope * if f.slope > 0.0 { cell.hi } else { cell.lo };
            Front {
                at0: f.at0.min(most - top),
                ..f
            }
        };
        if dir > 0 {
            cell.right = reach;
        } else {
            cell.left = reach;
        }
    }
    cell
}
