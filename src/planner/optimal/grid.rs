//! The grid the viable sets live on: Rx bins over a full turn (each sample its own number of
//! them), per bin a cell (an interval of Rv) with its fronts towards empty neighbours (where the
//! set ends between the two centres, and its interval there), and the interpolated lookup by
//! Rx. A leaf of `optimal`: every other part depends on it, it on none of them.

/// Where a cell's viable set ends towards an empty neighbour: `reach` bin spacings from the
/// cell's centre (0 to 1), with the viable Rv interval found there (the set's slice narrows
/// from the cell's interval to this one, linearly in between).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Front {
    /// How far the set reaches beyond the centre, bin spacings.
    pub reach: f64,
    /// Lowest viable Rv at the reach, rad/s.
    pub lo: f64,
    /// Highest viable Rv at the reach, rad/s.
    pub hi: f64,
}

impl Front {
    /// A front `reach` spacings out with the interval [lo, hi] throughout.
    pub(super) const fn fixed(reach: f64, lo: f64, hi: f64) -> Front {
        Front { reach, lo, hi }
    }
}

/// How far a cell's set is taken to reach towards its empty neighbours before the edges are
/// found (the last sample's cells at rest), bin spacings.
pub(super) const STATIC_FRONT: f64 = 0.5;

/// The viable Rv of one bin and how far they reach towards empty neighbours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Lowest viable Rv, rad/s (empty when lo > hi).
    pub lo: f64,
    /// Highest viable Rv, rad/s.
    pub hi: f64,
    /// Reach towards the lower-Rx neighbour when that one is empty.
    pub left: Front,
    /// Reach towards the higher-Rx neighbour when that one is empty.
    pub right: Front,
}

impl Cell {
    /// No viable Rv.
    pub const EMPTY: Cell = Cell {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
        left: Front::fixed(0.0, f64::INFINITY, f64::NEG_INFINITY),
        right: Front::fixed(0.0, f64::INFINITY, f64::NEG_INFINITY),
    };

    /// Whether no Rv is viable.
    pub fn is_empty(&self) -> bool {
        self.lo > self.hi
    }

    pub(super) fn interval(lo: f64, hi: f64) -> Cell {
        Cell {
            lo,
            hi,
            left: Front::fixed(STATIC_FRONT, lo, hi),
            right: Front::fixed(STATIC_FRONT, lo, hi),
        }
    }
}

/// Centre of bin i of `bins` over [-pi, pi), rad.
pub fn bin_rx(i: usize, bins: usize) -> f64 {
    crate::planner::problem::bin_centre(i, bins)
}

/// Bin spacing, rad.
pub(super) fn spacing(bins: usize) -> f64 {
    2.0 * std::f64::consts::PI / bins as f64
}

/// Where Rx (rad) lies on the grid of `bins` bins over a turn, in bins from -pi (wrapped to
/// [0, bins)): (Rx + pi mod 2 pi) / (2 pi) bins; bin i spans [i, i + 1).
pub fn bin_position(rx: f64, bins: usize) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    ((rx + std::f64::consts::PI).rem_euclid(two_pi)) / two_pi * bins as f64
}

/// The viable Rv interval at Rx (rad): interpolated between the two nearest bins (wrapping)
/// when both are non-empty (the nearer one's when their intervals are disjoint: different
/// pieces of the set), the non-empty one's within its front, else empty.
pub fn lookup(set: &[Cell], rx: f64) -> Cell {
    let bins = set.len();
    if bins == 0 || !rx.is_finite() {
        return Cell::EMPTY;
    }
    let x = bin_position(rx, bins) - 0.5;
    let i0 = x.floor();
    let w = x - i0;
    let a = set[(i0 as i64).rem_euclid(bins as i64) as usize];
    let b = set[((i0 as i64) + 1).rem_euclid(bins as i64) as usize];
    match (a.is_empty(), b.is_empty()) {
        // disjoint intervals are different pieces of the set: the nearer one holds
        (false, false) if a.hi < b.lo || b.hi < a.lo => {
            if w < 0.5 {
                a
            } else {
                b
            }
        }
        (false, false) => Cell::interval(a.lo + w * (b.lo - a.lo), a.hi + w * (b.hi - a.hi)),
        (false, true) => within(&a, &a.right, w),
        (true, false) => within(&b, &b.left, 1.0 - w),
        _ => Cell::EMPTY,
    }
}

/// The viable Rv `w` bin spacings from `cell`'s centre towards its empty neighbour: empty
/// beyond the front's reach, else interpolated from the cell's interval to the front's.
fn within(cell: &Cell, front: &Front, w: f64) -> Cell {
    if w > front.reach || front.lo > front.hi {
        return Cell::EMPTY;
    }
    // t = w / reach: 0 at the centre, 1 at the reach
    let t = if front.reach > 0.0 {
        w / front.reach
    } else {
        0.0
    };
    Cell::interval(
        cell.lo + t * (front.lo - cell.lo),
        cell.hi + t * (front.hi - cell.hi),
    )
}

/// The viable sets at every sample: `sets[k][elbow][bin]`.
pub struct Viability {
    /// Rx bins per branch over [-pi, pi) asked for; each sample's set has its own number
    /// (`sets[k][e].len()`), refined where the set is thin.
    pub bins: usize,
    /// Per sample, per branch (positive, negative), per bin.
    pub sets: Vec<[Vec<Cell>; 2]>,
    /// The sample where the set emptied going back from the end (every set before it is empty
    /// too), if it did.
    pub emptied: Option<usize>,
}
