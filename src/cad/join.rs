//! Loose pieces joined end to end (a DXF drawing's entities, each drawn in either direction):
//! an open chain from the free end of the first piece in drawing order that has one, a closed
//! loop from the first piece's start; where two pieces continue a chain, the first in drawing
//! order. Ends are found through a grid of cells one [`JOIN_TOLERANCE`] wide, so joining n
//! pieces takes O(n) lookups, not O(n^2) comparisons.

use super::piece::{Piece, JOIN_TOLERANCE};
use crate::arm::Vec2;
use crate::error::{CadProblem, Error, Result};
use std::collections::HashMap;

/// The cell of a point, in units of [`JOIN_TOLERANCE`] (saturating far from the origin).
fn cell(p: Vec2) -> (i64, i64) {
    let q = |v: f64| (v / JOIN_TOLERANCE).floor() as i64;
    (q(p.x), q(p.y))
}

/// Every piece's two ends by cell: (piece, which end: false the start, true the end).
struct Ends {
    pieces: Vec<Piece>,
    cells: HashMap<(i64, i64), Vec<(usize, bool)>>,
}

impl Ends {
    fn new(pieces: Vec<Piece>) -> Ends {
        let mut cells: HashMap<(i64, i64), Vec<(usize, bool)>> = HashMap::new();
        for (i, piece) in pieces.iter().enumerate() {
            let (a, b) = piece.ends();
            cells.entry(cell(a)).or_default().push((i, false));
            cells.entry(cell(b)).or_default().push((i, true));
        }
        Ends { pieces, cells }
    }

    /// The piece ends within [`JOIN_TOLERANCE`] of p (the 3 x 3 cells around it hold them all).
    fn near(&self, p: Vec2) -> impl Iterator<Item = (usize, bool)> + '_ {
        let (cx, cy) = cell(p);
        (-1..=1)
            .flat_map(move |dx| {
                (-1..=1).map(move |dy| (cx.saturating_add(dx), cy.saturating_add(dy)))
            })
            .filter_map(|c| self.cells.get(&c))
            .flatten()
            .copied()
            .filter(move |&(i, end)| {
                let (a, b) = self.pieces[i].ends();
                (if end { b } else { a } - p).norm() <= JOIN_TOLERANCE
            })
    }

    /// Whether an end of a piece other than `i` is within the tolerance of p.
    fn touched(&self, p: Vec2, i: usize) -> bool {
        self.near(p).any(|(j, _)| j != i)
    }

    /// The first piece with a free end, and whether it is run backwards (its end is free).
    fn free_start(&self) -> Option<(usize, bool)> {
        self.pieces.iter().enumerate().find_map(|(i, piece)| {
            let (a, b) = piece.ends();
            if !self.touched(a, i) {
                Some((i, false))
            } else if !self.touched(b, i) {
                Some((i, true))
            } else {
                None
            }
        })
    }
}

/// The pieces joined end to end (run backwards where needed); pieces left over are refused.
pub fn join(pieces: Vec<Piece>) -> Result<Vec<Piece>> {
    if pieces.is_empty() {
        return Ok(pieces);
    }
    let ends = Ends::new(pieces);
    let (first, flip) = ends.free_start().unwrap_or((0, false));
    let mut used = vec![false; ends.pieces.len()];
    used[first] = true;
    let start = ends.pieces[first];
    let mut out = vec![if flip { start.reversed() } else { start }];
    loop {
        let end = out.last().map(|p| p.ends().1).unwrap_or_default();
        // the next piece: the first in drawing order, not yet used, with an end here
        let Some((j, at_end)) = ends.near(end).filter(|&(j, _)| !used[j]).min() else {
            break;
        };
        used[j] = true;
        let next = ends.pieces[j];
        out.push(if at_end { next.reversed() } else { next });
    }
    let stray: Vec<usize> = (0..used.len()).filter(|&i| !used[i]).collect();
    if let Some(&i) = stray.first() {
        let a = ends.pieces[i].ends().0;
        return Err(Error::Cad(CadProblem::Disconnected {
            count: stray.len(),
            x: a.x,
            y: a.y,
        }));
    }
    Ok(out)
}
