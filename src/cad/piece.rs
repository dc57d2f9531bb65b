//! A line or a circular arc of a CAD path, in the plane (m): its ends, length, headings and
//! its segment of the path spec. A leaf of `cad`: the readers and the chain depend on it.

use crate::arm::Vec2;
use crate::path::{ArcSpec, SegmentSpec};

/// Two pieces meet when their ends are this close, m (CAD files round coordinates).
pub const JOIN_TOLERANCE: f64 = 1e-6;
/// A junction turns the direction when it does by more than this, rad (0.057 degrees: a
/// tangent arc written to 1 um on a 1 mm radius stays below it).
pub const TANGENT_TOLERANCE: f64 = 1e-3;

/// A line or a circular arc in the plane, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Piece {
    /// From a to b.
    Line {
        /// Start, m.
        a: Vec2,
        /// End, m.
        b: Vec2,
    },
    /// From a to b around centre c, `sweep` radians (positive counter-clockwise; a full circle
    /// is +-2 pi).
    Arc {
        /// Start, m.
        a: Vec2,
        /// End, m.
        b: Vec2,
        /// Centre, m.
        c: Vec2,
        /// Turning angle, rad.
        sweep: f64,
    },
}

/// Heading of a direction vector, rad.
fn heading(v: Vec2) -> f64 {
    v.y.atan2(v.x)
}

impl Piece {
    /// The arc from a to b around c, counter-clockwise when `ccw` (a full circle when a = b).
    pub fn arc(a: Vec2, b: Vec2, c: Vec2, ccw: bool) -> Piece {
        let (ta, tb) = (heading(a - c), heading(b - c));
        let tau = 2.0 * std::f64::consts::PI;
        // the counter-clockwise angle from a to b, in (0, 2 pi] (2 pi: a full circle)
        let mut ccw_angle = (tb - ta).rem_euclid(tau);
        if ccw_angle < 1e-9 {
            ccw_angle = tau;
        }
        let sweep = if ccw {
            ccw_angle
        } else if ccw_angle >= tau {
            -tau
        } else {
            ccw_angle - tau
        };
        Piece::Arc { a, b, c, sweep }
    }

    /// Start and end points, m.
    pub fn ends(&self) -> (Vec2, Vec2) {
        match *self {
            Piece::Line { a, b } | Piece::Arc { a, b, .. } => (a, b),
        }
    }

    /// An arc's middle point, m (none for a line).
    pub fn arc_middle(&self) -> Option<Vec2> {
        match *self {
            Piece::Line { .. } => None,
            Piece::Arc { a, c, sweep, .. } => {
                // a turned about c by half the sweep
                let (sin, cos) = (0.5 * sweep).sin_cos();
                let r = a - c;
                Some(c + Vec2::new(cos * r.x - sin * r.y, sin * r.x + cos * r.y))
            }
        }
    }

    /// Length, m.
    pub fn length(&self) -> f64 {
        match *self {
            Piece::Line { a, b } => (b - a).norm(),
            Piece::Arc { a, c, sweep, .. } => (a - c).norm() * sweep.abs(),
        }
    }

    /// Heading at the start and at the end, rad.
    pub fn headings(&self) -> (f64, f64) {
        match *self {
            Piece::Line { a, b } => (heading(b - a), heading(b - a)),
            Piece::Arc { a, b, c, sweep } => {
                // the tangent is the radius turned by +-90 degrees, with the turning sense
                let quarter = std::f64::consts::FRAC_PI_2 * sweep.signum();
                (heading(a - c) + quarter, heading(b - c) + quarter)
            }
        }
    }

    /// The same piece run backwards.
    pub fn reversed(&self) -> Piece {
        match *self {
            Piece::Line { a, b } => Piece::Line { a: b, b: a },
            Piece::Arc { a, b, c, sweep } => Piece::Arc {
                a: b,
                b: a,
                c,
                sweep: -sweep,
            },
        }
    }

    /// As a segment of the path spec.
    pub fn spec(&self) -> SegmentSpec {
        match *self {
            Piece::Line { .. } => SegmentSpec::Line(self.length()),
            Piece::Arc { a, c, sweep, .. } => SegmentSpec::Arc(ArcSpec {
                radius: (a - c).norm(),
                angle_deg: sweep.to_degrees(),
            }),
        }
    }
}
