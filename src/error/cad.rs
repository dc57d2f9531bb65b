//! Why a G-code or DXF drawing cannot be planned as drawn: [`CadProblem`], one named variant
//! per cause, each naming the line (or the entity) it met.

use super::shown::shown;

/// Why a G-code or DXF path cannot be planned as drawn (lines counted from 1, points in m).
#[derive(Debug, thiserror::Error)]
pub enum CadProblem {
    /// A word the reader does not interpret: it never guesses what a word means.
    #[error("G-code line {line}: {letter} is not read: {why}")]
    Word {
        /// Line.
        line: usize,
        /// The word's letter.
        letter: char,
        /// What it would mean, and why it is not taken.
        why: &'static str,
    },
    /// Two codes of one modal group in one block: two motions, two units or two distance modes.
    #[error("G-code line {line}: {first} and {second} in one block set the same mode; which one holds is not guessed")]
    ModalConflict {
        /// Line.
        line: usize,
        /// The first code.
        first: String,
        /// The second.
        second: String,
    },
    /// An arc given both by its radius R and by its centre I/J.
    #[error("G-code line {line}: an arc given by R and by I/J at once; give one of them")]
    ArcBothForms {
        /// Line.
        line: usize,
    },
    /// A comment opened with "(" and not closed on its line (RS-274 closes it there).
    #[error("G-code line {line}: a comment \"(\" is not closed on its line")]
    OpenComment {
        /// Line.
        line: usize,
    },
    /// The G-code parser's diagnostic.
    #[error("G-code line {line}: {message}")]
    Syntax {
        /// Line.
        line: usize,
        /// The parser's words.
        message: String,
    },
    /// Arcs in another plane than XY.
    #[error("G-code line {line}: {code} selects another plane than XY (G17); the path is planar")]
    Plane {
        /// Line.
        line: usize,
        /// G18 or G19.
        code: String,
    },
    /// A code the reader does not interpret.
    #[error("G-code line {line}: {code} is not supported (G0-G3, G17, G20/G21, G90/G91 and modal no-ops are)")]
    Unsupported {
        /// Line.
        line: usize,
        /// The code.
        code: String,
    },
    /// A parameter (#n) where a number must stand.
    #[error("G-code line {line}: parameters (#) are not evaluated; write the number")]
    Variable {
        /// Line.
        line: usize,
    },
    /// A cut after the stroke ended (a rapid move away, a dwell, a move home): two strokes.
    #[error("G-code line {line}: a cut after the {code} on line {at} ended the stroke; a path is one continuous stroke")]
    StrokeBreak {
        /// The cut's line.
        line: usize,
        /// The line that ended the stroke.
        at: usize,
        /// Its code (G0, G4, G28, G30, G53).
        code: String,
    },
    /// X or Y with no motion mode in force (after G80, or before any G0-G3).
    #[error(
        "G-code line {line}: X or Y with no motion mode in force (G80 cancels it); give G0-G3"
    )]
    NoMotionMode {
        /// Line.
        line: usize,
    },
    /// A move whose start is unknown (after G28, G30 or G53, before absolute X and Y).
    #[error("G-code line {line}: the position is unknown after a move home or in machine coordinates; give absolute X and Y first")]
    UnknownPosition {
        /// Line.
        line: usize,
    },
    /// An arc whose end is not on the circle its start and centre make.
    #[error(
        "G-code line {line}: the arc's end is {end:.6} m from its centre, its start {start:.6} m"
    )]
    ArcRadius {
        /// Line.
        line: usize,
        /// Start radius, m.
        start: f64,
        /// End radius, m.
        end: f64,
    },
    /// An R arc that ends where it starts: every circle of that radius through the point fits.
    #[error("G-code line {line}: an arc by R that ends where it starts (within 1 um: a full circle) has no one centre; give its centre by I/J")]
    ArcFullCircleByRadius {
        /// Line.
        line: usize,
    },
    /// An R arc whose radius is shorter than half its chord.
    #[error("G-code line {line}: radius {radius:.6} m is shorter than half the chord, {half_chord:.6} m")]
    ArcTooSmall {
        /// Line.
        line: usize,
        /// Radius, m.
        radius: f64,
        /// Half the distance from start to end, m.
        half_chord: f64,
    },
    /// No cutting move in the file.
    #[error("no line or arc to follow (G1-G3 moves, or LINE, ARC, LWPOLYLINE entities)")]
    NoMotion,
    /// Two consecutive pieces that do not meet.
    #[error("the path breaks at ({x:.6}, {y:.6}) m: the next piece starts {gap:.3e} m away")]
    Gap {
        /// Where the last piece ends, m.
        x: f64,
        /// m.
        y: f64,
        /// m.
        gap: f64,
    },
    /// A junction where the direction jumps.
    #[error("the direction jumps by {turn_deg:.2} degrees at ({x:.6}, {y:.6}) m (before piece {piece}): a constant hand speed cannot follow a corner; round it with --fillet R")]
    Corner {
        /// The corner, m.
        x: f64,
        /// m.
        y: f64,
        /// The turn, degrees (positive: left).
        turn_deg: f64,
        /// The piece after it, from 1.
        piece: usize,
    },
    /// A corner --fillet cannot round: it joins an arc.
    #[error(
        "--fillet rounds corners between two lines; the corner at ({x:.6}, {y:.6}) m joins an arc"
    )]
    FilletNotBetweenLines {
        /// m.
        x: f64,
        /// m.
        y: f64,
    },
    /// A fillet longer than a line it would cut.
    #[error("a fillet of radius {radius} m does not fit the corner at ({x:.6}, {y:.6}) m: a line beside it is too short")]
    FilletTooLarge {
        /// m.
        x: f64,
        /// m.
        y: f64,
        /// m.
        radius: f64,
    },
    /// An entity in another plane than XY (its extrusion direction is not +-z).
    #[error("DXF: {entity} is drawn in a plane other than XY (extrusion direction {normal:?})")]
    DxfPlane {
        /// The entity: its place in the file, type and handle.
        entity: String,
        /// Its extrusion direction.
        normal: [f64; 3],
    },
    /// A LINE whose ends lie at different heights: a 3-D line, not one of the plane's.
    #[error("DXF: {entity} runs from z = {} m to z = {} m: the path is drawn in one XY plane", shown(*from), shown(*to))]
    DxfNotFlat {
        /// The entity.
        entity: String,
        /// Its start's height, m.
        from: f64,
        /// Its end's, m.
        to: f64,
    },
    /// An entity at another height than the path's first.
    #[error("DXF: {entity} lies at z = {} m, {first} at z = {} m: the path is drawn in one XY plane", shown(*z), shown(*z0))]
    DxfHeight {
        /// The entity.
        entity: String,
        /// Its height, m.
        z: f64,
        /// The first entity of the path.
        first: String,
        /// Its height, m.
        z0: f64,
    },
    /// A number of an entity that is not finite or outside what the format means by it.
    #[error("DXF: {entity}: {what} {} is outside {range}", shown(*value))]
    DxfValue {
        /// The entity.
        entity: String,
        /// Which number.
        what: &'static str,
        /// As read.
        value: f64,
        /// Its range, as the message says it.
        range: &'static str,
    },
    /// An INSERT of a block with geometry: blocks are not expanded.
    #[error("DXF: {entity} places block \"{block}\", whose entities include {drawn} that are not annotation; blocks are not expanded: explode the block and save again")]
    DxfBlock {
        /// The INSERT.
        entity: String,
        /// The block's name.
        block: String,
        /// How many of its entities are not annotation.
        drawn: usize,
    },
    /// An INSERT of a block the drawing does not hold.
    #[error("DXF: {entity} places block \"{block}\", which the drawing does not hold")]
    DxfBlockMissing {
        /// The INSERT.
        entity: String,
        /// The block's name.
        block: String,
    },
    /// The path rebuilt from the pieces' lengths, radii and turns does not pass through the
    /// drawing (small turns at junctions taken as tangent add up).
    #[error("the path built from the drawing passes {off:.3e} m from the end of piece {piece} at ({x:.6}, {y:.6}) m: its junctions are not tangent enough to join without a corner")]
    Drift {
        /// The piece, from 1.
        piece: usize,
        /// Its drawn end, m.
        x: f64,
        /// m.
        y: f64,
        /// How far the built path passes, m.
        off: f64,
    },
    /// --fillet on a JSON path, whose segments join tangentially by construction.
    #[error("--fillet applies to G-code and DXF paths (a JSON path's segments join tangentially by construction)")]
    FilletOnJson,
    /// The dxf crate could not read the file.
    #[error("DXF: {message}")]
    DxfRead {
        /// The reader's words.
        message: String,
    },
    /// A DXF entity that would be part of the path but is not read.
    #[error("DXF: {entity} is not read (LINE, ARC and LWPOLYLINE are); convert it")]
    DxfEntity {
        /// The entity: its place in the file, type and handle.
        entity: String,
    },
    /// DXF units other than lengths this reader scales.
    #[error("DXF: drawing units {units} are not supported (millimetres, centimetres, metres, inches, or none: millimetres)")]
    DxfUnits {
        /// As the header says.
        units: String,
    },
    /// A $INSUNITS code that names no unit (the codes are 0 to 24).
    #[error("DXF: $INSUNITS {code} names no unit (the codes are 0 to 24; 4 is millimetres)")]
    DxfUnitsCode {
        /// As written.
        code: String,
    },
    /// DXF entities that do not join the chain.
    #[error(
        "DXF: {count} entities do not join the path end to end (the first at ({x:.6}, {y:.6}) m)"
    )]
    Disconnected {
        /// How many.
        count: usize,
        /// Where the first starts, m.
        x: f64,
        /// m.
        y: f64,
    },
}
