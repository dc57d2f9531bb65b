//! DXF into lines and arcs, read by the `dxf` crate: LINE, ARC and LWPOLYLINE (bulges are
//! arcs: bulge = tan(sweep / 4)) in the XY plane, chained end to end (each entity run forwards
//! or backwards): an open chain from the free end of the first entity in the file that has one
//! (so it runs the way that entity was drawn when its start is free), a closed loop from the
//! first entity's start. Units from the header's $INSUNITS (none: millimetres). An ARC or
//! LWPOLYLINE drawn with the extrusion direction -z (mirrored geometry) is read in its object
//! coordinates, x mirrored and the turning sense reversed; another direction is refused.
//! Zero-length lines are dropped. TEXT, MTEXT, linear dimensions, POINT and INSERT are
//! ignored; every other entity is refused, named.

use super::piece::{Piece, JOIN_TOLERANCE};
use crate::arm::Vec2;
use crate::error::{CadProblem, Error, Result};
use dxf::entities::EntityType;
use dxf::enums::Units;
use std::path::Path;

/// The lines and arcs of a DXF file, chained end to end, m.
pub fn read(file: &Path) -> Result<Vec<Piece>> {
    let bytes = std::fs::read(file).map_err(crate::error::io(file))?;
    parse(&bytes)
}

/// Header variables holding dates and durations: the dxf crate panics on some values of them
/// (chrono's range), and the path needs none of them.
const DATE_VARIABLES: [&str; 6] = [
    "$TDCREATE",
    "$TDUCREATE",
    "$TDUPDATE",
    "$TDUUPDATE",
    "$TDINDWG",
    "$TDUSRTIMER",
];

/// An ASCII DXF document (in any code page) without the header's [`DATE_VARIABLES`] (each
/// four lines: the group code 9, the name, the value's code and the value).
fn without_dates(bytes: &[u8]) -> Vec<u8> {
    let lines: Vec<&[u8]> = bytes.split(|&b| b == b'\n').collect();
    let is = |line: &[u8], word: &str| line.trim_ascii() == word.as_bytes();
    let mut kept: Vec<u8> = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < lines.len() {
        let dated = is(lines[i], "9")
            && lines
                .get(i + 1)
                .is_some_and(|n| DATE_VARIABLES.iter().any(|d| is(n, d)));
        if dated {
            i += 4;
            continue;
        }
        kept.extend_from_slice(lines[i]);
        if i + 1 < lines.len() {
            kept.push(b'\n');
        }
        i += 1;
    }
    kept
}

/// The lines and arcs of a DXF document (ASCII or binary), chained end to end, m.
pub fn parse(bytes: &[u8]) -> Result<Vec<Piece>> {
    let bytes = without_dates(bytes);
    let refused = |message: String| {
        Error::Cad(CadProblem::DxfRead {
            message: message.replace(['\n', '\r'], " "),
        })
    };
    // the reader is a dependency's: a panic inside it is this file's refusal, not a crash
    let loaded = std::panic::catch_unwind(|| dxf::Drawing::load(&mut std::io::Cursor::new(&bytes)))
        .map_err(|_| refused("the DXF reader failed on this file".into()))?;
    let drawing = loaded.map_err(|e| refused(e.to_string()))?;
    let unit = unit(drawing.header.default_drawing_units)?;
    let mut pieces = Vec::new();
    for entity in drawing.entities() {
        pieces.extend(entity_pieces(&entity.specific, unit)?);
    }
    chain(pieces)
}

/// Metres per drawing unit.
fn unit(units: Units) -> Result<f64> {
    Ok(match units {
        Units::Unitless | Units::Millimeters => 1e-3,
        Units::Centimeters => 1e-2,
        Units::Meters => 1.0,
        Units::Inches => 0.0254,
        other => {
            return Err(Error::Cad(CadProblem::DxfUnits {
                units: format!("{other:?}"),
            }))
        }
    })
}

/// Whether an entity with extrusion direction `n` is mirrored (-z: its object x runs along
/// world -x); another direction than +-z is refused.
fn mirrored(kind: &'static str, n: &dxf::Vector) -> Result<bool> {
    // the arbitrary-axis algorithm gives world x for +z and world -x for -z
    let flat = n.x.abs() < 1e-9 && n.y.abs() < 1e-9;
    match (flat, n.z) {
        (true, z) if z > 0.0 => Ok(false),
        (true, z) if z < 0.0 => Ok(true),
        _ => Err(Error::Cad(CadProblem::DxfPlane {
            kind,
            normal: [n.x, n.y, n.z],
        })),
    }
}

/// The pieces of one entity, m (none for annotation).
fn entity_pieces(e: &EntityType, unit: f64) -> Result<Vec<Piece>> {
    let p = |x: f64, y: f64| Vec2::new(x * unit, y * unit);
    // object coordinates to world: x mirrored for an extrusion direction of -z
    let ocs = |x: f64, y: f64, mirror: bool| p(if mirror { -x } else { x }, y);
    Ok(match e {
        EntityType::Line(l) => {
            let (a, b) = (p(l.p1.x, l.p1.y), p(l.p2.x, l.p2.y));
            if (b - a).norm() > 0.0 {
                vec![Piece::Line { a, b }]
            } else {
                vec![]
            }
        }
        EntityType::Arc(a) => {
            let m = mirrored("ARC", &a.normal)?;
            // counter-clockwise (seen along the extrusion) from the start angle to the end
            let at = |deg: f64| {
                let t = deg.to_radians();
                ocs(
                    a.center.x + a.radius * t.cos(),
                    a.center.y + a.radius * t.sin(),
                    m,
                )
            };
            let c = ocs(a.center.x, a.center.y, m);
            vec![Piece::arc(at(a.start_angle), at(a.end_angle), c, !m)]
        }
        EntityType::LwPolyline(pl) => {
            let m = mirrored("LWPOLYLINE", &pl.extrusion_direction)?;
            // a mirrored bulge turns the other way
            let sign = if m { -1.0 } else { 1.0 };
            let v: Vec<(Vec2, f64)> = pl
                .vertices
                .iter()
                .map(|v| (ocs(v.x, v.y, m), sign * v.bulge))
                .collect();
            let mut out = Vec::new();
            let n = v.len();
            let segments = if pl.is_closed() {
                n
            } else {
                n.saturating_sub(1)
            };
            for i in 0..segments {
                let ((a, bulge), (b, _)) = (v[i], v[(i + 1) % n]);
                if (b - a).norm() > 0.0 {
                    out.push(bulge_piece(a, b, bulge));
                }
            }
            out
        }
        EntityType::Text(_)
        | EntityType::MText(_)
        | EntityType::RotatedDimension(_)
        | EntityType::ModelPoint(_)
        | EntityType::Insert(_) => vec![],
        other => {
            let kind = format!("{other:?}");
            let kind = kind.split('(').next().unwrap_or("unknown").to_uppercase();
            return Err(Error::Cad(CadProblem::DxfEntity { kind }));
        }
    })
}

/// The piece from a to b with `bulge` = tan(sweep / 4) (0: a line; positive: turning left).
fn bulge_piece(a: Vec2, b: Vec2, bulge: f64) -> Piece {
    if bulge.abs() < 1e-12 {
        return Piece::Line { a, b };
    }
    let sweep = 4.0 * bulge.atan();
    // the centre: from the chord's middle along its left normal by (chord / 2) / tan(sweep / 2)
    let half = 0.5 * (b - a);
    let left = Vec2::new(-half.y, half.x);
    let c = a + half + left / (0.5 * sweep).tan();
    Piece::Arc { a, b, c, sweep }
}

/// The pieces joined end to end (run backwards where needed), from the one whose start no
/// other piece's end reaches (any, for a closed loop); pieces left over are refused.
fn chain(mut left: Vec<Piece>) -> Result<Vec<Piece>> {
    let near = |p: Vec2, q: Vec2| (p - q).norm() <= JOIN_TOLERANCE;
    let touches = |p: Vec2, pieces: &[Piece]| {
        pieces
            .iter()
            .any(|x| near(x.ends().0, p) || near(x.ends().1, p))
    };
    // a free end: the start of a chain that is not a loop
    let first = (0..left.len()).find_map(|i| {
        let (a, b) = left[i].ends();
        let others: Vec<Piece> = [&left[..i], &left[i + 1..]].concat();
        if !touches(a, &others) {
            Some((i, false))
        } else if !touches(b, &others) {
            Some((i, true))
        } else {
            None
        }
    });
    let (i, flip) = first.unwrap_or((0, false));
    if left.is_empty() {
        return Ok(left);
    }
    let start = left.remove(i);
    let mut out = vec![if flip { start.reversed() } else { start }];
    loop {
        let end = out.last().map(|p| p.ends().1).unwrap_or_default();
        let Some(j) = left
            .iter()
            .position(|x| near(x.ends().0, end) || near(x.ends().1, end))
        else {
            break;
        };
        let next = left.remove(j);
        out.push(if near(next.ends().0, end) {
            next
        } else {
            next.reversed()
        });
    }
    if let Some(stray) = left.first() {
        let a = stray.ends().0;
        return Err(Error::Cad(CadProblem::Disconnected {
            count: left.len(),
            x: a.x,
            y: a.y,
        }));
    }
    Ok(out)
}
