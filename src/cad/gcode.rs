//! G-code (RS-274) into lines and arcs, parsed by the `gcode` crate and interpreted here: the
//! XY plane (G17); G1 lines and G2/G3 arcs (clockwise, counter-clockwise) by I/J (the centre
//! relative to the start) or R (negative: the arc longer than half a turn); G20/G21 inches or
//! millimetres; G90/G91 absolute or incremental X/Y; comments; modal motion (a line of bare
//! X/Y continues the last G0-G3). G0 moves before the first cut place the start; after the last
//! they are ignored; between cuts they are refused (two strokes). Z, F, S, M and T words and
//! the modal no-ops G40, G49, G54-G59, G61, G64, G80, G94 are ignored.

use super::piece::{Piece, JOIN_TOLERANCE};
use crate::arm::Vec2;
use crate::error::{io, CadProblem, Error, Result};
use gcode::{Code, Value};
use std::path::Path;

/// Where the interpreter stands.
struct State {
    /// Metres per program unit (1e-3 for G21, 0.0254 for G20).
    unit: f64,
    /// G90 (true) or G91.
    absolute: bool,
    /// The modal motion: 0 to 3.
    motion: Option<u32>,
    /// The tool's position, m.
    at: Vec2,
    /// The cutting moves so far.
    pieces: Vec<Piece>,
    /// A rapid move came after the last cut (line), so another cut would start a new stroke.
    rapid_after_cut: Option<usize>,
}

/// The words of one block that a move reads, in program units.
#[derive(Default)]
struct Words {
    x: Option<f64>,
    y: Option<f64>,
    i: Option<f64>,
    j: Option<f64>,
    r: Option<f64>,
}

/// The G codes ignored: modal settings that do not change the XY geometry.
const NO_OPS: [u32; 14] = [17, 40, 49, 54, 55, 56, 57, 58, 59, 61, 64, 80, 94, 21];

/// The cutting moves of a G-code file, m.
pub fn read(file: &Path) -> Result<Vec<Piece>> {
    let src = std::fs::read_to_string(file).map_err(io(file))?;
    parse(&src)
}

/// The cutting moves of a G-code program, m.
pub fn parse(src: &str) -> Result<Vec<Piece>> {
    let program = gcode::parse(src).map_err(|d| {
        let first = d.iter().next();
        Error::Cad(CadProblem::Syntax {
            line: first.map_or(0, |x| x.span.line + 1),
            message: first.map_or("unreadable".into(), |x| {
                x.kind.to_string().escape_debug().to_string()
            }),
        })
    })?;
    let mut st = State {
        unit: 1e-3,
        absolute: true,
        motion: None,
        at: Vec2::zeros(),
        pieces: Vec::new(),
        rapid_after_cut: None,
    };
    for block in &program.blocks {
        let line = block.span.line + 1;
        let mut words = Words::default();
        let mut args = Vec::new();
        for code in &block.codes {
            if let Code::General(g) = code {
                modal(&mut st, g.number, line)?;
                args.extend(g.args.iter().map(|a| (a.letter, &a.value, a.span)));
            }
        }
        args.extend(
            block
                .word_addresses
                .iter()
                .map(|w| (w.letter, &w.value, w.span)),
        );
        for (letter, value, span) in args {
            let v = number(src, value, span, line)?;
            match letter.to_ascii_uppercase() {
                'X' => words.x = Some(v),
                'Y' => words.y = Some(v),
                'I' => words.i = Some(v),
                'J' => words.j = Some(v),
                'R' => words.r = Some(v),
                _ => {}
            }
        }
        motion(&mut st, &words, line)?;
    }
    Ok(st.pieces)
}

/// A word's value in full precision: the source text after its letter (the crate keeps f32).
fn number(src: &str, value: &Value, span: gcode::core::Span, line: usize) -> Result<f64> {
    if let Value::Variable(_) = value {
        return Err(Error::Cad(CadProblem::Variable { line }));
    }
    let text = src.get(span.start..span.start + span.length).unwrap_or("");
    let digits: String = text
        .chars()
        .skip(1)
        .filter(|c| !c.is_whitespace())
        .collect();
    match (digits.parse::<f64>(), value) {
        (Ok(v), _) if v.is_finite() => Ok(v),
        (_, &Value::Literal(v)) => Ok(f64::from(v)),
        _ => Err(Error::Cad(CadProblem::Variable { line })),
    }
}

/// The state a G code sets: units, distance mode, motion mode; other planes are refused.
fn modal(st: &mut State, n: gcode::core::Number, line: usize) -> Result<()> {
    let code = match n.minor() {
        Some(m) => format!("G{}.{m}", n.major()),
        None => format!("G{}", n.major()),
    };
    match (n.major(), n.minor()) {
        (0..=3, None) => st.motion = Some(n.major()),
        (20, None) => st.unit = 0.0254,
        (21, None) => st.unit = 1e-3,
        (90, None) => st.absolute = true,
        (91, None) => st.absolute = false,
        (18 | 19, None) => return Err(Error::Cad(CadProblem::Plane { line, code })),
        (m, None) if NO_OPS.contains(&m) => {}
        _ => return Err(Error::Cad(CadProblem::Unsupported { line, code })),
    }
    Ok(())
}

/// The move a block's words make in the current motion mode (none without X or Y, or I/J for
/// a full circle).
fn motion(st: &mut State, w: &Words, line: usize) -> Result<()> {
    let moves = w.x.is_some() || w.y.is_some();
    let full_circle = w.i.is_some() || w.j.is_some();
    let Some(mode) = st.motion.filter(|_| moves || full_circle) else {
        return Ok(());
    };
    // absolute: the word, or the current coordinate; incremental: added to it
    let coord = |word: Option<f64>, now: f64| match (word, st.absolute) {
        (Some(v), true) => v * st.unit,
        (Some(v), false) => now + v * st.unit,
        (None, _) => now,
    };
    let to = Vec2::new(coord(w.x, st.at.x), coord(w.y, st.at.y));
    if mode == 0 {
        if !st.pieces.is_empty() && (to - st.at).norm() > 0.0 {
            st.rapid_after_cut = Some(line);
        }
        st.at = to;
        return Ok(());
    }
    if st.rapid_after_cut.is_some() {
        return Err(Error::Cad(CadProblem::RapidInside { line }));
    }
    let piece = match mode {
        1 if (to - st.at).norm() > 0.0 => Some(Piece::Line { a: st.at, b: to }),
        1 => None,
        _ => Some(arc(st, w, to, mode == 3, line)?),
    };
    st.pieces.extend(piece);
    st.at = to;
    Ok(())
}

/// A G2 (clockwise) or G3 (`ccw`) arc from the current point to `to`, m.
fn arc(st: &State, w: &Words, to: Vec2, ccw: bool, line: usize) -> Result<Piece> {
    let a = st.at;
    let c = match w.r {
        Some(r) => centre_of_radius(a, to, r * st.unit, ccw, line)?,
        // I and J: the centre relative to the start, whatever G90/G91
        None => a + Vec2::new(w.i.unwrap_or(0.0), w.j.unwrap_or(0.0)) * st.unit,
    };
    let (ra, rb) = ((a - c).norm(), (to - c).norm());
    if (ra - rb).abs() > JOIN_TOLERANCE + 1e-6 * ra {
        return Err(Error::Cad(CadProblem::ArcRadius {
            line,
            start: ra,
            end: rb,
        }));
    }
    Ok(Piece::arc(a, to, c, ccw))
}

/// The centre of the arc of radius |r| from a to b (r < 0: the longer arc), m.
fn centre_of_radius(a: Vec2, b: Vec2, r: f64, ccw: bool, line: usize) -> Result<Vec2> {
    let half = 0.5 * (b - a).norm();
    if r.abs() < half || half == 0.0 {
        return Err(Error::Cad(CadProblem::ArcTooSmall {
            line,
            radius: r.abs(),
            half_chord: half,
        }));
    }
    let u = (b - a) / (2.0 * half);
    // the left normal of the chord; the shorter arc's centre lies to the left when it turns
    // left (G3), to the right when it turns right (G2), and across for the longer arc
    let left = Vec2::new(-u.y, u.x);
    let side = if ccw == (r > 0.0) { 1.0 } else { -1.0 };
    // d = sqrt(r^2 - half^2): from the chord's middle to the centre
    let d = (r * r - half * half).sqrt();
    Ok(0.5 * (a + b) + left * (side * d))
}
