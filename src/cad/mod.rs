//! Paths from CAD/CAM: G-code (`gcode`) and DXF (`dxf`) read into lines and arcs in the plane
//! ([`Piece`], metres), joined end to end into the JSON path spec of DESIGN.md. A junction
//! where the direction jumps cannot be followed at a constant hand speed: it is refused naming
//! the corner, or, with a fillet radius, a corner between two lines is rounded by an arc of
//! that radius (and the farthest the rounded path departs from the drawn one is reported).

pub mod chain;
pub mod dxf;
pub mod gcode;
pub mod join;
pub mod piece;

pub use chain::{corners, fillet, spec, Corner, Rounded};
pub use piece::{Piece, JOIN_TOLERANCE, TANGENT_TOLERANCE};

use crate::error::{CadProblem, Error, Result};
use crate::path::HandPath;
use std::path::Path;

/// The file formats a path may come in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// The JSON spec of DESIGN.md.
    Json,
    /// G-code (.nc, .ngc, .gcode, .tap).
    GCode,
    /// DXF (.dxf).
    Dxf,
}

impl Format {
    /// The format of a file by its extension (JSON for any other).
    pub fn of(file: &Path) -> Format {
        let ext = file
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "nc" | "ngc" | "gcode" | "tap" => Format::GCode,
            "dxf" => Format::Dxf,
            _ => Format::Json,
        }
    }
}

/// What reading a G-code or DXF path did to the drawing.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Imported {
    /// What rounding its corners did, with --fillet.
    pub rounded: Option<Rounded>,
    /// How far the path planned passes from the drawn pieces' ends and arcs' middles at most,
    /// m (0 for a JSON path).
    pub off: f64,
}

/// A path read from any format, with what reading it did (`fillet_radius`: m, or none).
pub fn read_path(file: &Path, fillet_radius: Option<f64>) -> Result<(HandPath, Imported)> {
    let format = Format::of(file);
    if format == Format::Json {
        if fillet_radius.is_some() {
            return Err(Error::Cad(CadProblem::FilletOnJson));
        }
        return Ok((HandPath::from_file(file)?, Imported::default()));
    }
    let in_file = |e: Error| Error::InFile {
        path: file.to_path_buf(),
        source: Box::new(e),
    };
    let (pieces, kind) = match format {
        Format::GCode => (gcode::read(file).map_err(in_file)?, "G-code"),
        _ => (dxf::read(file).map_err(in_file)?, "DXF"),
    };
    let name = file
        .file_stem()
        .map_or("path".into(), |s| s.to_string_lossy().into_owned());
    let what = format!("{kind} pieces read from {}", file.display());
    // a radius out of range is the option's error, anything else the file's
    path_of_pieces(pieces, &name, &what, fillet_radius).map_err(|e| match e {
        e @ Error::Setting { .. } => e,
        e => in_file(e),
    })
}

/// The path through `pieces` (in the path plane, m; in order, as a drawing's are once
/// joined) named `name` and described as "<count> <what>"; with `fillet_radius` (m), the
/// square corners rounded by arcs of that radius first (and said so in the description). What
/// the CAD readers build from a drawing, and the Python package from pieces given to it.
pub fn path_of_pieces(
    pieces: Vec<Piece>,
    name: &str,
    what: &str,
    fillet_radius: Option<f64>,
) -> Result<(HandPath, Imported)> {
    let (pieces, rounded) = match fillet_radius {
        Some(r) if !(r.is_finite() && r > 0.0) => {
            return Err(Error::Setting {
                name: "--fillet",
                value: r,
                reason: "a radius in metres, positive and finite",
            })
        }
        Some(r) => {
            let (p, done) = fillet(&pieces, r)?;
            (p, Some(done))
        }
        None => (pieces, None),
    };
    let mut description = format!("{} {what}", pieces.len());
    if let Some(r) = rounded {
        description += &format!(
            ", {} corners rounded by {} m (departing up to {:.3e} m from the drawing)",
            r.corners,
            fillet_radius.unwrap_or_default(),
            r.departure
        );
    }
    let spec = spec(&pieces, name, description)?;
    let path = HandPath::from_spec(spec)?;
    let off = follows_drawing(&path, &pieces)?;
    Ok((path, Imported { rounded, off }))
}

/// The path built from a chain passes within this of every drawn piece's end and arc's middle,
/// m. A heading-chained path cannot pass through every point of a drawing whose coordinates
/// are rounded: each arc's sweep, from a rounded centre, turns the following line by up to
/// about 2 (rounding) / radius (the frame turned and posted to 1 um ends up to 44 um off, in
/// inches to 4 decimals up to 115 um, by a reviewer's computation). 0.2 mm keeps such files and
/// refuses a curve drawn as short lines with small turns (0.7 mm off for 40 lines of 1 mm).
pub const DRAWING_TOLERANCE: f64 = 2e-4;

/// How far the path built from `pieces` (one segment per piece) passes from each piece's drawn
/// end and each arc's drawn middle, at most (m); refused beyond [`DRAWING_TOLERANCE`].
fn follows_drawing(path: &HandPath, pieces: &[Piece]) -> Result<f64> {
    let mut s = 0.0;
    let mut worst: f64 = 0.0;
    for (i, (seg, piece)) in path.segments.iter().zip(pieces).enumerate() {
        let mut check = |along: f64, drawn: crate::arm::Vec2| {
            let off = (path.point(along).f - drawn).norm();
            worst = worst.max(off);
            if off > DRAWING_TOLERANCE {
                return Err(Error::Cad(CadProblem::Drift {
                    piece: i + 1,
                    x: drawn.x,
                    y: drawn.y,
                    off,
                }));
            }
            Ok(())
        };
        if let Some(mid) = piece.arc_middle() {
            check(s + 0.5 * seg.length, mid)?;
        }
        s += seg.length;
        check(s, piece.ends().1)?;
    }
    Ok(worst)
}
