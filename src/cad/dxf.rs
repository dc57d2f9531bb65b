//! DXF into lines and arcs, read by the `dxf` crate: LINE, ARC and LWPOLYLINE (bulges are
//! arcs: bulge = tan(sweep / 4)) in one XY plane, joined end to end by [`super::join`]. Units
//! from the header's $INSUNITS (none: millimetres; a code that names no unit is refused). An
//! ARC or LWPOLYLINE drawn with the extrusion direction -z (mirrored geometry) is read in its
//! object coordinates, x mirrored and the turning sense reversed; another direction is
//! refused. Every entity must lie at the height of the first (a LINE whose ends differ in z, or
//! an entity above or below the others, is refused). Zero-length lines are dropped. TEXT,
//! MTEXT, linear dimensions and POINT are ignored, and so is an INSERT of a block holding only
//! those; an INSERT of a block with geometry is refused (blocks are not expanded), and so is
//! every other entity, named by its place in the file and its handle. A panic of the `dxf`
//! crate is this file's refusal, and its text never reaches the terminal.

use super::join::join;
use super::piece::{Piece, JOIN_TOLERANCE};
use crate::arm::Vec2;
use crate::error::{CadProblem, Error, Result};
use dxf::entities::{Entity, EntityType, Insert};
use dxf::enums::Units;
use std::cell::Cell;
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

/// An ASCII DXF document (in any code page) read once, line by line: the document without the
/// header's [`DATE_VARIABLES`] (each four lines: the group code 9, the name, the value's code
/// and the value), and its $INSUNITS as written (the lines "9", "$INSUNITS", "70", value: a
/// `$INSUNITS` in a comment or a text is no header variable).
fn without_dates(bytes: &[u8]) -> (Vec<u8>, Option<String>) {
    let lines: Vec<&[u8]> = bytes.split(|&b| b == b'\n').collect();
    let is = |i: usize, word: &str| {
        lines
            .get(i)
            .is_some_and(|l| l.trim_ascii() == word.as_bytes())
    };
    let mut kept: Vec<u8> = Vec::with_capacity(bytes.len());
    let mut units = None;
    let mut i = 0;
    while i < lines.len() {
        if is(i, "9") && DATE_VARIABLES.iter().any(|d| is(i + 1, d)) {
            i += 4;
            continue;
        }
        if units.is_none() && is(i, "9") && is(i + 1, "$INSUNITS") && is(i + 2, "70") {
            let value = lines.get(i + 3).map(|l| l.trim_ascii()).unwrap_or_default();
            units = Some(String::from_utf8_lossy(value).into_owned());
        }
        kept.extend_from_slice(lines[i]);
        if i + 1 < lines.len() {
            kept.push(b'\n');
        }
        i += 1;
    }
    (kept, units)
}

/// The header's $INSUNITS as written (the dxf crate reads a code naming no unit as none),
/// or None when the header has none: `ascii` (what [`without_dates`] found) for an ASCII
/// document, else from the binary one.
fn written_units(bytes: &[u8], ascii: Option<String>) -> Option<String> {
    const BINARY: &[u8] = b"AutoCAD Binary DXF";
    if bytes.starts_with(BINARY) {
        binary_units(bytes)
    } else {
        ascii
    }
}

/// $INSUNITS of a binary DXF (R12's one-byte or R13's two-byte group codes): the name after
/// the group code 9, then the code 70 and a little-endian i16.
fn binary_units(bytes: &[u8]) -> Option<String> {
    const NAME: &[u8] = b"$INSUNITS\0";
    let mut from = 0;
    while let Some(i) = bytes[from..].windows(NAME.len()).position(|w| w == NAME) {
        let at = from + i;
        let named = bytes[..at].ends_with(&[9, 0]) || bytes[..at].ends_with(&[9]);
        let rest = &bytes[at + NAME.len()..];
        let value = rest
            .strip_prefix(&[70, 0])
            .or_else(|| rest.strip_prefix(&[70]));
        if let (true, Some(v)) = (named, value) {
            return Some(i16::from_le_bytes([*v.first()?, *v.get(1)?]).to_string());
        }
        from = at + NAME.len();
    }
    None
}

thread_local! {
    /// Whether a panic on this thread is caught and expected (its text is not printed).
    static QUIET: Cell<bool> = const { Cell::new(false) };
}

/// `f` run with its panics caught and their text kept off the terminal (on this thread; the
/// panic hook of every other thread, and of this one after, is the one installed before).
fn quietly<T>(f: impl FnOnce() -> T + std::panic::UnwindSafe) -> std::thread::Result<T> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(Cell::get) {
                previous(info)
            }
        }));
    });
    QUIET.with(|q| q.set(true));
    let caught = std::panic::catch_unwind(f);
    QUIET.with(|q| q.set(false));
    caught
}

/// The lines and arcs of a DXF document (ASCII or binary), chained end to end, m.
pub fn parse(bytes: &[u8]) -> Result<Vec<Piece>> {
    let (bytes, ascii_units) = without_dates(bytes);
    let refused = |message: String| {
        Error::Cad(CadProblem::DxfRead {
            message: message.replace(['\n', '\r'], " "),
        })
    };
    // the reader is a dependency's: a panic inside it is this file's refusal, not a crash
    let loaded = quietly(|| dxf::Drawing::load(&mut std::io::Cursor::new(&bytes)))
        .map_err(|_| refused("the DXF reader failed on this file".into()))?;
    let drawing = loaded.map_err(|e| refused(e.to_string()))?;
    let unit = unit(
        written_units(&bytes, ascii_units),
        drawing.header.default_drawing_units,
    )?;
    let mut plane: Option<(f64, String)> = None;
    let mut pieces = Vec::new();
    for (n, entity) in drawing.entities().enumerate() {
        let name = named(n, entity);
        if let EntityType::Insert(insert) = &entity.specific {
            annotation_only(insert, &drawing, &name)?;
            continue;
        }
        let (drawn, z) = entity_pieces(&entity.specific, entity.common.elevation, unit, &name)?;
        if let Some(z) = z {
            on_plane(&mut plane, z, name)?;
        }
        pieces.extend(drawn);
    }
    join(pieces)
}

/// An entity as messages name it: its place in the ENTITIES section, type and handle.
fn named(n: usize, entity: &Entity) -> String {
    let kind = match &entity.specific {
        EntityType::Line(_) => "LINE".to_string(),
        EntityType::Arc(_) => "ARC".to_string(),
        EntityType::LwPolyline(_) => "LWPOLYLINE".to_string(),
        EntityType::Insert(_) => "INSERT".to_string(),
        // another type: its name, from its Debug text (the entity is refused or ignored)
        other => {
            let text = format!("{other:?}");
            text.split('(').next().unwrap_or("unknown").to_uppercase()
        }
    };
    let handle = entity.common.handle.as_string();
    format!("entity {} ({kind}, handle {handle})", n + 1)
}

/// Whether an entity is annotation (not part of the path).
fn is_annotation(e: &EntityType) -> bool {
    matches!(
        e,
        EntityType::Text(_)
            | EntityType::MText(_)
            | EntityType::RotatedDimension(_)
            | EntityType::ModelPoint(_)
    )
}

/// An INSERT is taken as annotation when its block holds only annotation; a block with
/// geometry (or one the drawing does not hold) is refused: blocks are not expanded.
fn annotation_only(insert: &Insert, drawing: &dxf::Drawing, name: &str) -> Result<()> {
    let Some(block) = drawing.blocks().find(|b| b.name == insert.name) else {
        return Err(Error::Cad(CadProblem::DxfBlockMissing {
            entity: name.to_string(),
            block: insert.name.clone(),
        }));
    };
    let drawn = block
        .entities
        .iter()
        .filter(|e| !is_annotation(&e.specific))
        .count();
    if drawn == 0 {
        return Ok(());
    }
    Err(Error::Cad(CadProblem::DxfBlock {
        entity: name.to_string(),
        block: insert.name.clone(),
        drawn,
    }))
}

/// The path's plane: the first entity's height, m; an entity at another height is refused.
fn on_plane(plane: &mut Option<(f64, String)>, z: f64, name: String) -> Result<()> {
    match plane {
        None => *plane = Some((z, name)),
        Some((z0, first)) if (z - *z0).abs() > JOIN_TOLERANCE => {
            return Err(Error::Cad(CadProblem::DxfHeight {
                entity: name,
                z,
                first: first.clone(),
                z0: *z0,
            }))
        }
        Some(_) => {}
    }
    Ok(())
}

/// Metres per drawing unit, from $INSUNITS as written and as the dxf crate read it.
fn unit(written: Option<String>, units: Units) -> Result<f64> {
    // the crate reads a code naming no unit as none: the written code says which it was
    if let Some(code) = written {
        // the codes of $INSUNITS: 0 (none) to 24 (US survey miles)
        let known = code
            .trim()
            .parse::<i16>()
            .is_ok_and(|c| (0..=24).contains(&c));
        if !known {
            return Err(Error::Cad(CadProblem::DxfUnitsCode { code }));
        }
    }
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
fn mirrored(name: &str, n: &dxf::Vector) -> Result<bool> {
    // the arbitrary-axis algorithm gives world x for +z and world -x for -z
    let flat = n.x.abs() < 1e-9 && n.y.abs() < 1e-9;
    match (flat, n.z) {
        (true, z) if z > 0.0 => Ok(false),
        (true, z) if z < 0.0 => Ok(true),
        _ => Err(Error::Cad(CadProblem::DxfPlane {
            entity: name.to_string(),
            normal: [n.x, n.y, n.z],
        })),
    }
}

/// The range of a number of an entity: its bounds and how a message says them.
type Range = (f64, f64, &'static str);

/// A number of an entity checked against its range (finite, and inside it).
fn value(name: &str, what: &'static str, v: f64, range: Range) -> Result<f64> {
    if v.is_finite() && (range.0..=range.1).contains(&v) {
        return Ok(v);
    }
    Err(Error::Cad(CadProblem::DxfValue {
        entity: name.to_string(),
        what,
        value: v,
        range: range.2,
    }))
}

/// Any finite number.
const FINITE: Range = (f64::MIN, f64::MAX, "the finite numbers");
/// A radius.
const RADIUS: Range = (f64::MIN_POSITIVE, f64::MAX, "the positive numbers");
/// The angles a drawing writes, degrees (ten turns either way: past them an angle in f64 no
/// longer locates its point to the drawing's resolution, and no CAD program writes them).
const ANGLE_DEG: Range = (-3600.0, 3600.0, "[-3600, 3600] degrees");

/// The pieces of one entity, m, and its height (world z, m; none for annotation).
fn entity_pieces(
    e: &EntityType,
    elevation: f64,
    unit: f64,
    name: &str,
) -> Result<(Vec<Piece>, Option<f64>)> {
    let p = |x: f64, y: f64| Vec2::new(x * unit, y * unit);
    // object coordinates to world: x mirrored for an extrusion direction of -z
    let ocs = |x: f64, y: f64, mirror: bool| p(if mirror { -x } else { x }, y);
    // an object height is world z along +-z
    let height = |z: f64, mirror: bool| Some(if mirror { -z } else { z } * unit);
    let finite = |what: &'static str, v: f64| value(name, what, v, FINITE);
    Ok(match e {
        EntityType::Line(l) => line_piece(l, unit, name)?,
        EntityType::Arc(a) => arc_piece(a, unit, name)?,
        EntityType::LwPolyline(pl) => {
            let m = mirrored(name, &pl.extrusion_direction)?;
            // a mirrored bulge turns the other way
            let sign = if m { -1.0 } else { 1.0 };
            let mut v: Vec<(Vec2, f64)> = Vec::with_capacity(pl.vertices.len());
            for vertex in &pl.vertices {
                let (x, y) = (
                    finite("a vertex's x", vertex.x)?,
                    finite("a vertex's y", vertex.y)?,
                );
                v.push((ocs(x, y, m), sign * finite("a bulge", vertex.bulge)?));
            }
            let z = height(finite("the elevation", elevation)?, m);
            (polyline_pieces(&v, pl.is_closed()), z)
        }
        e if is_annotation(e) => (vec![], None),
        _ => {
            return Err(Error::Cad(CadProblem::DxfEntity {
                entity: name.to_string(),
            }))
        }
    })
}

/// A LINE's piece, m (none when its ends meet), and its height (world z, m).
fn line_piece(l: &dxf::entities::Line, unit: f64, name: &str) -> Result<(Vec<Piece>, Option<f64>)> {
    let (p, q) = (&l.p1, &l.p2);
    let numbers = [
        ("the start's x", p.x),
        ("the start's y", p.y),
        ("the start's z", p.z),
        ("the end's x", q.x),
        ("the end's y", q.y),
        ("the end's z", q.z),
    ];
    for (what, v) in numbers {
        value(name, what, v, FINITE)?;
    }
    if (l.p2.z - l.p1.z).abs() * unit > JOIN_TOLERANCE {
        return Err(Error::Cad(CadProblem::DxfNotFlat {
            entity: name.to_string(),
            from: l.p1.z * unit,
            to: l.p2.z * unit,
        }));
    }
    let at = |p: &dxf::Point| Vec2::new(p.x * unit, p.y * unit);
    let (a, b) = (at(&l.p1), at(&l.p2));
    let drawn = if (b - a).norm() > 0.0 {
        vec![Piece::Line { a, b }]
    } else {
        vec![]
    };
    Ok((drawn, Some(l.p1.z * unit)))
}

/// An ARC's piece, m, and its height (world z, m): counter-clockwise, seen along its
/// extrusion direction, from the start angle to the end.
fn arc_piece(a: &dxf::entities::Arc, unit: f64, name: &str) -> Result<(Vec<Piece>, Option<f64>)> {
    let m = mirrored(name, &a.normal)?;
    let finite = |what: &'static str, v: f64| value(name, what, v, FINITE);
    let (cx, cy, cz) = (
        finite("the centre's x", a.center.x)?,
        finite("the centre's y", a.center.y)?,
        finite("the centre's z", a.center.z)?,
    );
    let r = value(name, "the radius", a.radius, RADIUS)?;
    let start = value(name, "the start angle", a.start_angle, ANGLE_DEG)?;
    let end = value(name, "the end angle", a.end_angle, ANGLE_DEG)?;
    // object coordinates to world: x mirrored for an extrusion direction of -z
    let ocs = |x: f64, y: f64| Vec2::new(if m { -x } else { x } * unit, y * unit);
    let at = |deg: f64| {
        let t: f64 = deg.to_radians();
        ocs(cx + r * t.cos(), cy + r * t.sin())
    };
    let z = if m { -cz } else { cz } * unit;
    Ok((
        vec![Piece::arc(at(start), at(end), ocs(cx, cy), !m)],
        Some(z),
    ))
}

/// The pieces between a polyline's vertices (world, m; with the bulge of the first of each
/// pair), closing back to the first vertex when `closed`; zero-length segments are dropped.
fn polyline_pieces(v: &[(Vec2, f64)], closed: bool) -> Vec<Piece> {
    let n = v.len();
    let segments = if closed { n } else { n.saturating_sub(1) };
    (0..segments)
        .filter_map(|i| {
            let ((a, bulge), (b, _)) = (v[i], v[(i + 1) % n]);
            ((b - a).norm() > 0.0).then(|| bulge_piece(a, b, bulge))
        })
        .collect()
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
