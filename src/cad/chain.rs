//! Pieces joined into a path: the corners where the direction jumps, rounding corners between
//! two lines by a fillet arc, and the path spec of a chain without corners.

use super::piece::{Piece, JOIN_TOLERANCE, TANGENT_TOLERANCE};
use crate::arm::{wrap_pi, Vec2};
use crate::error::{CadProblem, Error, Result};
use crate::path::PathSpec;

/// A corner where two pieces meet: where, and by how much the direction turns there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corner {
    /// The junction, m.
    pub at: Vec2,
    /// The turn, rad (positive: left).
    pub turn: f64,
    /// The piece after it, counted from 1.
    pub piece: usize,
}

/// The corners of a chain: junctions whose direction turns by more than
/// [`TANGENT_TOLERANCE`]. A gap between two pieces is an error.
pub fn corners(pieces: &[Piece]) -> Result<Vec<Corner>> {
    let mut out = Vec::new();
    for (i, w) in pieces.windows(2).enumerate() {
        let (end, start) = (w[0].ends().1, w[1].ends().0);
        if (end - start).norm() > JOIN_TOLERANCE {
            return Err(Error::Cad(CadProblem::Gap {
                x: end.x,
                y: end.y,
                gap: (end - start).norm(),
            }));
        }
        let turn = wrap_pi(w[1].headings().0 - w[0].headings().1);
        if turn.abs() > TANGENT_TOLERANCE {
            out.push(Corner {
                at: end,
                turn,
                piece: i + 2,
            });
        }
    }
    Ok(out)
}

/// What rounding the corners did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rounded {
    /// Corners rounded.
    pub corners: usize,
    /// The farthest the rounded path departs from the drawn one, m: R (1 / cos(theta / 2) - 1)
    /// at the sharpest corner (theta its turn).
    pub departure: f64,
}

/// The chain with each corner between two lines rounded by an arc of radius `r` (m): both
/// lines shortened by d = r tan(|theta| / 2) and the arc of turn theta put between.
pub fn fillet(pieces: &[Piece], r: f64) -> Result<(Vec<Piece>, Rounded)> {
    let mut out: Vec<Piece> = Vec::new();
    let mut done = Rounded {
        corners: 0,
        departure: 0.0,
    };
    for &next in pieces {
        let Some(&prev) = out.last() else {
            out.push(next);
            continue;
        };
        let turn = wrap_pi(next.headings().0 - prev.headings().1);
        if turn.abs() <= TANGENT_TOLERANCE {
            out.push(next);
            continue;
        }
        let at = prev.ends().1;
        let (Piece::Line { a: p0, .. }, Piece::Line { b: p2, .. }) = (prev, next) else {
            return Err(Error::Cad(CadProblem::FilletNotBetweenLines {
                x: at.x,
                y: at.y,
            }));
        };
        // d = r tan(|theta| / 2): how far the arc's ends lie from the corner
        let d = r * (0.5 * turn.abs()).tan();
        let (u1, u2) = ((at - p0).normalize(), (p2 - at).normalize());
        if d >= (at - p0).norm() || d >= (p2 - at).norm() {
            return Err(Error::Cad(CadProblem::FilletTooLarge {
                x: at.x,
                y: at.y,
                radius: r,
            }));
        }
        let (t1, t2) = (at - u1 * d, at + u2 * d);
        // the centre lies r to the side the path turns to, from the arc's start
        let normal = Vec2::new(-u1.y, u1.x) * turn.signum();
        let c = t1 + normal * r;
        out.pop();
        out.push(Piece::Line { a: p0, b: t1 });
        out.push(Piece::Arc {
            a: t1,
            b: t2,
            c,
            sweep: turn,
        });
        out.push(Piece::Line { a: t2, b: p2 });
        done.corners += 1;
        // R (1 / cos(theta / 2) - 1): from the corner to the arc's middle
        done.departure = done
            .departure
            .max(r * (1.0 / (0.5 * turn.abs()).cos() - 1.0));
    }
    Ok((out, done))
}

/// The path spec of a chain of pieces (refused at its first corner), named `name`.
pub fn spec(pieces: &[Piece], name: &str, description: String) -> Result<PathSpec> {
    let first = pieces.first().ok_or(Error::Cad(CadProblem::NoMotion))?;
    if let Some(c) = corners(pieces)?.first() {
        return Err(Error::Cad(CadProblem::Corner {
            x: c.at.x,
            y: c.at.y,
            turn_deg: c.turn.to_degrees(),
            piece: c.piece,
        }));
    }
    let start = first.ends().0;
    Ok(PathSpec {
        name: Some(name.into()),
        description: Some(description),
        start: [start.x, start.y],
        heading_deg: first.headings().0.to_degrees(),
        segments: pieces.iter().map(Piece::spec).collect(),
        model: None,
        frame: None,
    })
}
