//! G-code (RS-274) into lines and arcs, parsed by the `gcode` crate and interpreted here: the
//! XY plane (G17); G1 lines and G2/G3 arcs (clockwise, counter-clockwise) by I/J (the centre
//! relative to the start) or R (negative: the arc longer than half a turn); G20/G21 inches or
//! millimetres; G90/G91 absolute or incremental X/Y; comments; modal motion (a line of bare
//! X/Y continues the last G0-G3; G80 cancels it). G0 moves before the first cut place the
//! start; a G0 away from the path, a dwell (G4) or a move to a home or machine position (G28,
//! G30, G53) after a cut ends the stroke: a cut after it is refused (two strokes, or a stop).
//! After G28/G30/G53 the position is unknown until a move gives absolute X and Y; X or Y
//! without a motion mode (after G80) is refused. The program starts at the origin.
//! Z, F, S, H, N and T words, M codes but M0, M1 (a stop: it ends the stroke, as G4), M2 and
//! M30 (the program's end: nothing after it is read), and the modal settings G40, G43, G49,
//! G54-G59, G61, G61.1, G64, G91.1, G94 are ignored (none moves the nozzle in XY); P is read as
//! a dwell's time with G4 alone. Any other word (A, B, C, U, V, W, K, Q, E, ..., a number with an
//! exponent, which G-code has not) and a comment not closed on its line are refused naming
//! the line: the reader never guesses. A UTF-8 byte-order mark is skipped; line ends are LF,
//! CR LF or CR.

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
    /// What ended the stroke after the last cut (its line and code): another cut would start a
    /// new one.
    ended: Option<(usize, String)>,
    /// Whether `at` is known (not after a move home or in machine coordinates, until absolute X
    /// and Y are given again); the program starts at the origin.
    known: bool,
}

impl State {
    /// The stroke ends here (`code` on `line`) when a cut came before and it had not ended.
    fn end_stroke(&mut self, line: usize, code: &str) {
        if !self.pieces.is_empty() && self.ended.is_none() {
            self.ended = Some((line, code.into()));
        }
    }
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

/// Tolerance of an arc's end on its circle and of an R arc's radius against half its chord, m
/// (a post writing inches to 4 decimals rounds each word by up to 1.27 um).
pub const ARC_TOLERANCE: f64 = 2e-5;

/// The G codes ignored: modal settings that do not move the nozzle in XY.
const NO_OPS: [u32; 13] = [17, 40, 43, 49, 54, 55, 56, 57, 58, 59, 61, 64, 94];

/// What a G code does to the block it stands in.
enum Effect {
    /// Sets a mode; the block's words move in the motion mode.
    Mode,
    /// Moves home or in machine coordinates (G28, G30, G53): the block's words are its own,
    /// the position is unknown after it, and a cut after it starts a second stroke.
    Leaves(String),
    /// A dwell (G4): the nozzle stops before the block's move, so a cut after it (in the block
    /// or later) starts a second stroke.
    Dwell,
}

/// The cutting moves of a G-code file, m.
pub fn read(file: &Path) -> Result<Vec<Piece>> {
    let src = std::fs::read_to_string(file).map_err(io(file))?;
    parse(&src)
}

/// What a block's G and M codes do: their words, and whether the block moves home or in
/// machine coordinates (the code), dwells (G4) or ends the program (M2, M30).
struct Codes<'a> {
    args: Vec<(char, &'a Value, gcode::core::Span)>,
    leaves: Option<String>,
    dwell: bool,
    ends: bool,
}

/// The G and M codes of `block` (on `line`) applied to `st`: M0 and M1 end the stroke as G4.
fn codes<'a>(st: &mut State, block: &'a gcode::Block, line: usize) -> Result<Codes<'a>> {
    let mut c = Codes {
        args: Vec::new(),
        leaves: None,
        dwell: false,
        ends: false,
    };
    // the block's code in each modal group: motion, units, distance mode
    let mut groups: [Option<String>; 3] = Default::default();
    for code in &block.codes {
        let args = match code {
            Code::General(g) => {
                one_per_group(&mut groups, g.number, line)?;
                match modal(st, g.number, line)? {
                    Effect::Leaves(code) => c.leaves = Some(code),
                    Effect::Dwell => {
                        st.end_stroke(line, "G4");
                        c.dwell = true;
                    }
                    Effect::Mode => {}
                }
                &g.args
            }
            Code::Miscellaneous(m) => {
                match (m.number.major(), m.number.minor()) {
                    (0 | 1, None) => st.end_stroke(line, &format!("M{}", m.number.major())),
                    (2 | 30, None) => c.ends = true,
                    _ => {}
                }
                &m.args
            }
            _ => continue,
        };
        c.args
            .extend(args.iter().map(|a| (a.letter, &a.value, a.span)));
    }
    Ok(c)
}

/// G code `n` (on `line`) as the only one of its modal group in its block (`groups`: the
/// codes seen so far for motion G0-G3/G80, units G20/G21, distance G90/G91).
fn one_per_group(
    groups: &mut [Option<String>; 3],
    n: gcode::core::Number,
    line: usize,
) -> Result<()> {
    let group = match (n.major(), n.minor()) {
        (0..=3 | 80, None) => 0,
        (20 | 21, None) => 1,
        (90 | 91, None) => 2,
        _ => return Ok(()),
    };
    let code = format!("G{}", n.major());
    match groups[group].replace(code.clone()) {
        Some(first) => Err(Error::Cad(CadProblem::ModalConflict {
            line,
            first,
            second: code,
        })),
        None => Ok(()),
    }
}

/// Every "(" comment closed on its own line (a ";" comment runs to the line's end).
fn comments_closed(src: &str) -> Result<()> {
    for (i, text) in src.lines().enumerate() {
        let mut open = false;
        for c in text.chars() {
            match (c, open) {
                (';', false) => break,
                ('(', false) => open = true,
                (')', true) => open = false,
                _ => {}
            }
        }
        if open {
            return Err(Error::Cad(CadProblem::OpenComment { line: i + 1 }));
        }
    }
    Ok(())
}

/// Why a word's letter is not read (`None`: it is, or it is ignored as documented); `after` is
/// the character before the letter in the source, `dwell` whether the block holds G4.
fn refused_word(letter: char, after: Option<char>, dwell: bool) -> Option<&'static str> {
    match letter {
        'X' | 'Y' | 'I' | 'J' | 'R' | 'Z' | 'F' | 'S' | 'H' | 'T' | 'N' => None,
        'P' if dwell => None,
        'E' if after.is_some_and(|c| c.is_ascii_digit() || c == '.') => {
            Some("a number with an exponent (G-code numbers have none: write it in full)")
        }
        'P' => Some("P outside a G4 dwell (on an arc: extra turns) is not read"),
        'A' | 'B' | 'C' => Some("a rotary axis; the nozzle's path is planar"),
        'U' | 'V' | 'W' => Some("a parallel axis; the nozzle's path is X and Y"),
        'K' => Some("an arc centre's Z offset (arcs outside XY); give I and J"),
        _ => Some("not a word of this reader (X, Y, Z, I, J, R, F, S, H, T, N; P with G4)"),
    }
}

/// The cutting moves of a G-code program, m.
pub fn parse(src: &str) -> Result<Vec<Piece>> {
    // a UTF-8 byte-order mark is no part of the program, and a lone CR (an old Mac's line
    // end) ends a line as LF and CR LF do
    let src = src.strip_prefix('\u{feff}').unwrap_or(src);
    let src: std::borrow::Cow<str> = if src.contains('\r') {
        src.replace("\r\n", "\n").replace('\r', "\n").into()
    } else {
        src.into()
    };
    let src = src.as_ref();
    comments_closed(src)?;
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
        ended: None,
        known: true,
    };
    for block in &program.blocks {
        let line = block.span.line + 1;
        let mut words = Words::default();
        let Codes {
            mut args,
            leaves,
            dwell,
            ends,
        } = codes(&mut st, block, line)?;
        if let Some(code) = leaves {
            st.end_stroke(line, &code);
            st.known = false;
            continue;
        }
        args.extend(
            block
                .word_addresses
                .iter()
                .map(|w| (w.letter, &w.value, w.span)),
        );
        for (letter, value, span) in args {
            let letter = letter.to_ascii_uppercase();
            let after = src.get(..span.start).and_then(|s| s.chars().next_back());
            if let Some(why) = refused_word(letter, after, dwell) {
                return Err(Error::Cad(CadProblem::Word { line, letter, why }));
            }
            let v = number(src, value, span, line)?;
            match letter {
                'X' => words.x = Some(v),
                'Y' => words.y = Some(v),
                'I' => words.i = Some(v),
                'J' => words.j = Some(v),
                'R' => words.r = Some(v),
                _ => {}
            }
        }
        motion(&mut st, &words, line)?;
        if ends {
            // M2 or M30: the program ends after this block's move
            break;
        }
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

/// The state a G code sets (units, distance mode, motion mode), or that it leaves the path;
/// other planes and unknown codes are refused.
fn modal(st: &mut State, n: gcode::core::Number, line: usize) -> Result<Effect> {
    let minor = n.minor().map(std::num::NonZeroU32::get);
    let code = match minor {
        Some(m) => format!("G{}.{m}", n.major()),
        None => format!("G{}", n.major()),
    };
    match (n.major(), minor) {
        (0..=3, None) => st.motion = Some(n.major()),
        (80, None) => st.motion = None,
        (20, None) => st.unit = 0.0254,
        (21, None) => st.unit = 1e-3,
        (90, None) => st.absolute = true,
        (91, None) => st.absolute = false,
        (4, None) => return Ok(Effect::Dwell),
        (28 | 30 | 53, None) => return Ok(Effect::Leaves(code)),
        (18 | 19, None) => return Err(Error::Cad(CadProblem::Plane { line, code })),
        // G61.1 exact stop, G91.1 incremental I/J (what is read anyway)
        (61 | 91, Some(1)) => {}
        (m, None) if NO_OPS.contains(&m) => {}
        _ => return Err(Error::Cad(CadProblem::Unsupported { line, code })),
    }
    Ok(Effect::Mode)
}

/// The move a block's words make in the current motion mode (none without X or Y, or I/J for
/// a full circle).
fn motion(st: &mut State, w: &Words, line: usize) -> Result<()> {
    let moves = w.x.is_some() || w.y.is_some();
    let full_circle = w.i.is_some() || w.j.is_some();
    if !(moves || full_circle) {
        return Ok(());
    }
    let Some(mode) = st.motion else {
        return Err(Error::Cad(CadProblem::NoMotionMode { line }));
    };
    if let (1..=3, Some((at, code))) = (mode, &st.ended) {
        return Err(Error::Cad(CadProblem::StrokeBreak {
            line,
            at: *at,
            code: code.clone(),
        }));
    }
    // after a move home, the position is known again once absolute X and Y are given
    let both = st.absolute && w.x.is_some() && w.y.is_some();
    if !st.known && !both {
        return Err(Error::Cad(CadProblem::UnknownPosition { line }));
    }
    st.known = true;
    // absolute: the word, or the current coordinate; incremental: added to it
    let coord = |word: Option<f64>, now: f64| match (word, st.absolute) {
        (Some(v), true) => v * st.unit,
        (Some(v), false) => now + v * st.unit,
        (None, _) => now,
    };
    let to = Vec2::new(coord(w.x, st.at.x), coord(w.y, st.at.y));
    if mode == 0 {
        if (to - st.at).norm() > 0.0 {
            st.end_stroke(line, "G0");
        }
        st.at = to;
        return Ok(());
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
    if w.r.is_some() && (w.i.is_some() || w.j.is_some()) {
        return Err(Error::Cad(CadProblem::ArcBothForms { line }));
    }
    let c = match w.r {
        Some(r) => centre_of_radius(a, to, r * st.unit, ccw, line)?,
        // I and J: the centre relative to the start, whatever G90/G91
        None => a + Vec2::new(w.i.unwrap_or(0.0), w.j.unwrap_or(0.0)) * st.unit,
    };
    let (ra, rb) = ((a - c).norm(), (to - c).norm());
    if (ra - rb).abs() > ARC_TOLERANCE {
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
    // ends that meet (within the join tolerance, 1 um): a full circle, every centre at |r| fits
    if half <= 0.5 * JOIN_TOLERANCE && r != 0.0 {
        return Err(Error::Cad(CadProblem::ArcFullCircleByRadius { line }));
    }
    if r.abs() < half - ARC_TOLERANCE || r == 0.0 {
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
    // d = sqrt(r^2 - half^2): from the chord's middle to the centre; a radius within the
    // tolerance of half the chord is a half circle (the root is steep there: 1 um over half a
    // 3 mm chord would move the centre 0.08 mm)
    let d = if (r.abs() - half).abs() <= ARC_TOLERANCE {
        0.0
    } else {
        (r * r - half * half).sqrt()
    };
    Ok(0.5 * (a + b) + left * (side * d))
}
