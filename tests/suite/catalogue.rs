//! A catalogue of named bad inputs across `plan`, `sim` and `validate`: each with its expected
//! exit code and message fragment, run in a folder of its own whose content is compared before
//! and after (nothing written, nothing replaced, nothing half-written).

use crate::common;

use common::{run_bin, snapshot};

/// One bad input: its name, the binary, its arguments (relative to the case's folder), the
/// files to create there first (name, content; a name ending in '/' is a folder, "fifo:" a
/// FIFO), the exit code and a fragment of the message.
struct Case {
    name: &'static str,
    bin: &'static str,
    args: &'static [&'static str],
    files: &'static [(&'static str, &'static str)],
    code: i32,
    want: &'static str,
    /// For an exit-1 run (judged, not refused): the results folder it writes whole.
    writes: Option<&'static str>,
}

const fn case(
    name: &'static str,
    bin: &'static str,
    args: &'static [&'static str],
    files: &'static [(&'static str, &'static str)],
    want: &'static str,
) -> Case {
    Case {
        name,
        bin,
        args,
        files,
        code: 2,
        want,
        writes: None,
    }
}

/// A case judged (exit 1) rather than refused: its message, and the results folder it writes
/// whole (None: nothing written).
const fn judged(
    name: &'static str,
    bin: &'static str,
    args: &'static [&'static str],
    files: &'static [(&'static str, &'static str)],
    want: &'static str,
    writes: Option<&'static str>,
) -> Case {
    Case {
        name,
        bin,
        args,
        files,
        code: 1,
        want,
        writes,
    }
}

/// Paths and settings used by the cases (beside the fixtures every case folder has:
/// line.json, plan.json, m.xml, a model copy).
const ARRAY_PATH: &str = r#"[[0.25, 0.0], 0, [{"line": 0.1}]]"#;
const NESTED_ARRAY: &str = r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{"line": 0.01}, {"arc": [0.005, 90]}]}"#;
const NEG_LINE: &str = r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{"line": -0.01}]}"#;
const ZERO_R: &str = r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{"line": 0.01}, {"arc": {"radius": 0, "angle_deg": 90}}]}"#;
const BIG_ANGLE: &str = r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{"arc": {"radius": 0.01, "angle_deg": 400}}]}"#;
const UNKNOWN: &str =
    r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{"line": 0.1}], "speed": 1}"#;
const HUGE_HEADING: &str =
    r#"{"start": [0.25, 0.0], "heading_deg": 1e300, "segments": [{"line": 0.1}]}"#;
const TINY: &str = r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{"line": 1e-9}]}"#;
const EMPTY: &str = r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": []}"#;
const FAR_START: &str =
    r#"{"start": [1e300, 0.0], "heading_deg": 0, "segments": [{"line": 0.01}]}"#;
const FAR: &str = r#"{"start": [0.35, 0.0], "heading_deg": 0, "segments": [{"line": 0.1}]}"#;
const AT_BASE: &str = r#"{"start": [0.0, 0.0], "heading_deg": 0, "segments": [{"line": 0.01}]}"#;

/// DXF drawings the reader once misread (ASCII, mm): a LINE rising 5 mm, an INSERT of a block
/// with a line, $INSUNITS 999, an ARC ending at 1e300 degrees, a date the dxf crate panics on.
const DXF_TILTED: &str = "0\nSECTION\n2\nENTITIES\n0\nLINE\n5\n1A\n8\n0\n10\n250\n20\n0\n30\n0\n11\n250\n21\n-30\n31\n5\n0\nENDSEC\n0\nEOF\n";
const DXF_INSERT: &str = "0\nSECTION\n2\nBLOCKS\n0\nBLOCK\n2\nPART\n10\n0\n20\n0\n30\n0\n0\nLINE\n5\n3A\n8\n0\n10\n0\n20\n0\n30\n0\n11\n10\n21\n0\n31\n0\n0\nENDBLK\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n0\nLINE\n5\n1A\n8\n0\n10\n250\n20\n0\n30\n0\n11\n250\n21\n-30\n31\n0\n0\nINSERT\n5\n4D\n8\n0\n2\nPART\n10\n250\n20\n0\n30\n0\n0\nENDSEC\n0\nEOF\n";
const DXF_UNITS: &str = "0\nSECTION\n2\nHEADER\n9\n$INSUNITS\n70\n999\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n0\nLINE\n5\n1A\n8\n0\n10\n250\n20\n0\n30\n0\n11\n250\n21\n-30\n31\n0\n0\nENDSEC\n0\nEOF\n";
const DXF_ANGLE: &str = "0\nSECTION\n2\nENTITIES\n0\nARC\n5\n2C\n8\n0\n10\n250\n20\n0\n30\n0\n40\n10\n50\n0\n51\n1e300\n0\nENDSEC\n0\nEOF\n";
const DXF_PANIC: &str = "0\nSECTION\n2\nENTITIES\n0\nLINE\n5\n1A\n8\n0\n10\n250\n20\n0\n30\n0\n11\n250\n21\n-30\n31\n0\n0\nENDSEC\n0\nSECTION\n2\nOBJECTS\n0\nLAYER_INDEX\n5\n77\n100\nAcDbLayerIndex\n40\n1e300\n0\nENDSEC\n0\nEOF\n";

/// The model copy in every case folder.
const M: &str = "m.xml";

fn catalogue() -> Vec<Case> {
    vec![
        // plan: the path file
        case(
            "path file missing",
            "plan",
            &["nope.json", "--model", M],
            &[],
            "nope.json: No such file",
        ),
        case(
            "path not JSON",
            "plan",
            &["p.json", "--model", M],
            &[("p.json", "{")],
            "EOF while parsing",
        ),
        case(
            "path as a positional array",
            "plan",
            &["p.json", "--model", M],
            &[("p.json", ARRAY_PATH)],
            "p.json: the file must be an object with named fields, not an array",
        ),
        case(
            "arc as a positional array",
            "plan",
            &["p.json", "--model", M],
            &[("p.json", NESTED_ARRAY)],
            "p.json: segments[1].arc must be an object with named fields, not an array",
        ),
        case(
            "output name ending in /",
            "plan",
            &["line.json", "--model", M, "-o", "out/"],
            &[],
            "names no file or folder of its own",
        ),
        case(
            "model is a folder",
            "plan",
            &["line.json", "--model", "dir.xml"],
            &[("dir.xml/", "")],
            "model dir.xml: a folder, not an MJCF file",
        ),
        case(
            "check: model field as an array",
            "plan",
            &["--check", "e.json", "--model", M],
            &[("e.json", "EDIT_MODEL_ARRAY")],
            "e.json: model must be an object with named fields, not an array",
        ),
        // what the check cannot verify from the motion is refused when edited
        case(
            "check: method edited",
            "plan",
            &["--check", "e.json", "--model", M],
            &[("e.json", "EDIT_METHOD")],
            "the plan's method, elbow, sections or stats were edited after planning",
        ),
        case(
            "sim: elbow edited",
            "sim",
            &["e.json", "--model", M, "--out", "r"],
            &[("e.json", "EDIT_ELBOW")],
            "the plan's method, elbow, sections or stats were edited after planning",
        ),
        case(
            "check: sections edited",
            "plan",
            &["--check", "e.json", "--model", M],
            &[("e.json", "EDIT_SECTIONS")],
            "were edited after planning",
        ),
        case(
            "check: unknown key",
            "plan",
            &["--check", "e.json", "--model", M],
            &[("e.json", "EDIT_UNKNOWN")],
            "e.json: unknown field `speed_override`",
        ),
        case(
            "check: unknown key in the model",
            "plan",
            &["--check", "e.json", "--model", M],
            &[("e.json", "EDIT_MODEL_UNKNOWN")],
            "unknown field `mesh`",
        ),
        judged(
            "check: a consistent plan over its limits",
            "plan",
            &["--check", "e.json", "--model", M],
            &[("e.json", "EDIT_MARGIN")],
            "plan check failed: torque limit",
            None,
        ),
        judged(
            "sim: a slow current loop trips the gate",
            "sim",
            &[
                "plan.json",
                "--model",
                M,
                "--config",
                "s.toml",
                "--out",
                "run",
            ],
            &[("s.toml", "current_lag = 0.02\n")],
            "FAIL: joint",
            Some("run"),
        ),
        case(
            "sim: --out .",
            "sim",
            &["plan.json", "--model", M, "--out", "."],
            &[],
            "names no file or folder of its own",
        ),
        case(
            "negative line",
            "plan",
            &["p.json", "--model", M],
            &[("p.json", NEG_LINE)],
            "path segment 1 of 1 (counted from 1): line length must be positive",
        ),
        case(
            "zero arc radius",
            "plan",
            &["p.json", "--model", M],
            &[("p.json", ZERO_R)],
            "path segment 2 of 2 (counted from 1): arc radius must be positive",
        ),
        case(
            "arc angle beyond a turn",
            "plan",
            &["p.json", "--model", M],
            &[("p.json", BIG_ANGLE)],
            "within ±360°",
        ),
        case(
            "unknown path field",
            "plan",
            &["p.json", "--model", M],
            &[("p.json", UNKNOWN)],
            "unknown field `speed`",
        ),
        case(
            "heading not an angle",
            "plan",
            &["p.json", "--model", M],
            &[("p.json", HUGE_HEADING)],
            "heading_deg must be an angle within ±360°, got 1e300",
        ),
        case(
            "line of 1 nm",
            "plan",
            &["p.json", "--model", M],
            &[("p.json", TINY)],
            "too short",
        ),
        case(
            "no segments",
            "plan",
            &["p.json", "--model", M],
            &[("p.json", EMPTY)],
            "no segments",
        ),
        case(
            "point out of reach",
            "plan",
            &["p.json", "--model", M],
            &[("p.json", FAR)],
            "is out of reach",
        ),
        case(
            "point at the base",
            "plan",
            &["p.json", "--model", M],
            &[("p.json", AT_BASE)],
            "0.000 mm from the base, the hand reaches 1.000 to 400.000 mm (no closer than 1 mm",
        ),
        // plan: settings
        case(
            "negative margin (space form)",
            "plan",
            &["line.json", "--model", M, "--margin", "-0.5"],
            &[],
            "invalid setting margin = -0.5",
        ),
        case(
            "margin above 1",
            "plan",
            &["line.json", "--model", M, "--margin", "1.5"],
            &[],
            "invalid setting margin = 1.5",
        ),
        case(
            "zero bins",
            "plan",
            &[
                "line.json",
                "--model",
                M,
                "--method",
                "optimal",
                "--bins",
                "0",
            ],
            &[],
            "invalid setting bins = 0",
        ),
        // CAM files the readers would have misread and planned with exit 0
        case(
            "G-code comment never closed",
            "plan",
            &["a.nc", "--model", M],
            &[("a.nc", "G0 X250 Y0\nG1 X260 (feed on\nG1 X270\n")],
            "a.nc: G-code line 2: a comment \"(\" is not closed on its line",
        ),
        case(
            "G-code number with an exponent",
            "plan",
            &["a.nc", "--model", M],
            &[("a.nc", "G0 X250 Y0\nG1 X2.6e2\n")],
            "line 2: E is not read: a number with an exponent",
        ),
        case(
            "G-code rotary axis word",
            "plan",
            &["a.nc", "--model", M],
            &[("a.nc", "G0 X250 Y0\nG1 X260 A30\n")],
            "line 2: A is not read",
        ),
        case(
            "G-code two motion codes in a block",
            "plan",
            &["a.nc", "--model", M],
            &[("a.nc", "G0 X250 Y0\nG0 G1 X260\n")],
            "line 2: G0 and G1 in one block set the same mode",
        ),
        case(
            "DXF 3-D line",
            "plan",
            &["a.dxf", "--model", M],
            &[("a.dxf", DXF_TILTED)],
            "a.dxf: DXF: entity 1 (LINE, handle 1A) runs from z = 0 m to z = 0.005 m",
        ),
        case(
            "DXF block with geometry",
            "plan",
            &["a.dxf", "--model", M],
            &[("a.dxf", DXF_INSERT)],
            "entity 2 (INSERT, handle 4D) places block \"PART\"",
        ),
        case(
            "DXF units code naming no unit",
            "plan",
            &["a.dxf", "--model", M],
            &[("a.dxf", DXF_UNITS)],
            "a.dxf: DXF: $INSUNITS 999 names no unit",
        ),
        case(
            "DXF arc angle of 1e300 degrees",
            "plan",
            &["a.dxf", "--model", M],
            &[("a.dxf", DXF_ANGLE)],
            "the end angle 1e300 is outside [-3600, 3600] degrees",
        ),
        case(
            "DXF that panics the dxf crate",
            "plan",
            &["a.dxf", "--model", M],
            &[("a.dxf", DXF_PANIC)],
            "a.dxf: DXF: the DXF reader failed on this file",
        ),
        case(
            "G-code full circle by R",
            "plan",
            &["a.nc", "--model", M],
            &[("a.nc", "G0 X250 Y0\nG2 X250 Y0 R10\n")],
            "line 2: an arc by R that ends where it starts (a full circle) has no one centre",
        ),
        // messages: one line, MuJoCo's warning inside it, no 300-digit number
        case(
            "path starting 1e300 m away",
            "plan",
            &["p.json", "--model", M],
            &[("p.json", FAR_START)],
            "start is 1.0000e300 m from the base: farther than 10 m",
        ),
        case(
            "model with a NaN",
            "plan",
            &["line.json", "--model", "nan.xml"],
            &[("nan.xml", "NAN_MODEL")],
            "nan.xml: MuJoCo warned: XML contains a 'NaN'",
        ),
        case(
            "sim: velocity_ki of 1e300",
            "sim",
            &[
                "plan.json",
                "--model",
                M,
                "--config",
                "k.toml",
                "--out",
                "r",
            ],
            &[("k.toml", "velocity_ki = [1e300, 6.0, 0.6]\n")],
            "invalid setting velocity_ki = 1e300: 0 to 1e7 N m/rad",
        ),
        // a plan written over the run's own path or model (`plan a.nc -o a.nc` replaced the
        // user's G-code)
        case(
            "plan over its own path",
            "plan",
            &["line.json", "--model", M, "-o", "line.json"],
            &[],
            "line.json: refusing to write over line.json, an input of this run",
        ),
        case(
            "plan over its own G-code",
            "plan",
            &["a.nc", "--model", M, "-o", "a.nc"],
            &[("a.nc", "G21 G90\nG0 X250 Y0\nG1 X270 Y0\n")],
            "a.nc: refusing to write over a.nc, an input of this run",
        ),
        case(
            "plan over its own model",
            "plan",
            &["line.json", "--model", M, "-o", M],
            &[],
            "refusing to write over",
        ),
        // bounds that keep the work and the memory finite: a step of 1e-300 m/s looped for
        // ever, a ramp of 1e-300 m/s^2 overflowed a capacity, 1e11 bins asked for 6.4 TB
        case(
            "speed step too small",
            "plan",
            &["line.json", "--model", M, "--speed-step", "1e-300"],
            &[],
            "invalid setting speed step = 1e-300: 1e-4 to 1 m/s",
        ),
        case(
            "ramp acceleration too small",
            "plan",
            &["line.json", "--model", M, "--ramp-acceleration", "1e-300"],
            &[],
            "invalid setting ramp acceleration = 1e-300: 0.01 to 1000 m/s^2",
        ),
        case(
            "too many bins",
            "plan",
            &["line.json", "--model", M, "--bins", "100000000000"],
            &[],
            "invalid setting bins = 1e11: 8 to 4096",
        ),
        case(
            "initial speed too high",
            "plan",
            &["line.json", "--model", M, "--initial-speed", "1e6"],
            &[],
            "invalid setting initial speed = 1000000: 1e-4 to 10 m/s",
        ),
        case(
            "zero initial speed",
            "plan",
            &["line.json", "--model", M, "--initial-speed", "0"],
            &[],
            "invalid setting initial speed = 0",
        ),
        case(
            "unknown method",
            "plan",
            &["line.json", "--method", "fastest"],
            &[],
            "invalid value 'fastest'",
        ),
        case(
            "unknown option",
            "plan",
            &["line.json", "--speed", "3"],
            &[],
            "unexpected argument '--speed'",
        ),
        // plan: destinations
        case(
            "output is a folder",
            "plan",
            &["line.json", "--model", M, "-o", "out.json"],
            &[("out.json/", "")],
            "refusing to write a file here: it is a folder",
        ),
        case(
            "output is a FIFO",
            "plan",
            &["line.json", "--model", M, "-o", "out.json"],
            &[("out.json", "fifo:")],
            "it is a FIFO",
        ),
        case(
            "output under a file",
            "plan",
            &["line.json", "--model", M, "-o", "f.txt/x.json"],
            &[("f.txt", "mine")],
            "cannot create a folder here: it is a regular file",
        ),
        case(
            "table2 file is a folder",
            "plan",
            &["line.json", "--model", M, "--table2", "-o", "r/plan.json"],
            &[("r/table2.md/", "")],
            "it is a folder",
        ),
        case(
            "bound file is a FIFO",
            "plan",
            &["line.json", "--model", M, "--bound", "-o", "r/plan.json"],
            &[("r/", ""), ("r/bound.csv", "fifo:")],
            "it is a FIFO",
        ),
        case(
            "sets file is a folder",
            "plan",
            &[
                "line.json",
                "--model",
                M,
                "--method",
                "optimal",
                "--sets",
                "-o",
                "r/plan.json",
            ],
            &[("r/viability.svg/", "")],
            "it is a folder",
        ),
        // plan: the model
        case(
            "model missing",
            "plan",
            &["line.json", "--model", "none.xml"],
            &[],
            "no such model file (looked for",
        ),
        case(
            "model not XML",
            "plan",
            &["line.json", "--model", "x.xml"],
            &[("x.xml", "not xml")],
            "MuJoCo could not load x.xml",
        ),
        case(
            "model with negative damping",
            "plan",
            &["line.json", "--model", "neg.xml"],
            &[("neg.xml", "NEG_DAMPING")],
            "joint 1 damping: must be finite and not negative",
        ),
        case(
            "model of two joints",
            "plan",
            &["line.json", "--model", "two.xml"],
            &[("two.xml", "TWO_JOINTS")],
            "model field",
        ),
        // plan --check
        case(
            "check: plan missing",
            "plan",
            &["--check", "nope.json", "--model", M],
            &[],
            "nope.json: No such file",
        ),
        case(
            "check: a path, not a plan",
            "plan",
            &["--check", "line.json", "--model", M],
            &[],
            "line.json: unknown field `start`",
        ),
        case(
            "check: plan as an array",
            "plan",
            &["--check", "a.json", "--model", M],
            &[("a.json", "[1, 2]")],
            "a.json: the file must be an object with named fields, not an array",
        ),
        case(
            "check: plan truncated",
            "plan",
            &["--check", "t.json", "--model", M],
            &[("t.json", "TRUNCATED_PLAN")],
            "EOF while parsing",
        ),
        case(
            "check: plan model not found",
            "plan",
            &["--check", "e.json"],
            &[("e.json", "EDIT_MODEL_GONE")],
            "was not found; looked for",
        ),
        // sim
        case(
            "sim: plan missing",
            "sim",
            &["nope.json", "--model", M, "--out", "run"],
            &[],
            "nope.json: No such file",
        ),
        case(
            "sim: hand speed edited",
            "sim",
            &["e.json", "--model", M, "--out", "run"],
            &[("e.json", "EDIT_SPEED")],
            "plan check failed: path phase off its constant-speed s",
        ),
        case(
            "sim: sigma edited",
            "sim",
            &["e.json", "--model", M, "--out", "run"],
            &[("e.json", "EDIT_SIGMA")],
            "Rx, Rv inconsistent with q, qd",
        ),
        case(
            "sim: another model",
            "sim",
            &["e.json", "--model", M, "--out", "run"],
            &[("e.json", "EDIT_HASH")],
            "made for another model",
        ),
        case(
            "sim: null in a plan",
            "sim",
            &["e.json", "--model", M, "--out", "run"],
            &[("e.json", "EDIT_NULL")],
            "invalid type: null",
        ),
        case(
            "sim: --out is a file",
            "sim",
            &["plan.json", "--model", M, "--out", "f"],
            &[("f", "mine")],
            "refusing to replace this with a results folder: it is a regular file",
        ),
        case(
            "sim: --out holds other files",
            "sim",
            &["plan.json", "--model", M, "--out", "d"],
            &[("d/", ""), ("d/mine.txt", "mine")],
            "refusing to replace this folder: it holds mine.txt",
        ),
        case(
            "sim: settings missing",
            "sim",
            &["plan.json", "--model", M, "--config", "s.toml"],
            &[],
            "s.toml: No such file",
        ),
        case(
            "sim: settings not TOML",
            "sim",
            &["plan.json", "--model", M, "--config", "s.toml"],
            &[("s.toml", "x = = 1")],
            "TOML parse error at line 1",
        ),
        case(
            "sim: unknown setting",
            "sim",
            &["plan.json", "--model", M, "--config", "s.toml"],
            &[("s.toml", "curent_lag = 1\n")],
            "unknown field `curent_lag`",
        ),
        case(
            "sim: negative current lag",
            "sim",
            &["plan.json", "--model", M, "--config", "s.toml"],
            &[("s.toml", "current_lag = -1e-3\n")],
            "current_lag = -0.001: must be finite and >= 0",
        ),
        case(
            "sim: fig6 point of one number",
            "sim",
            &["--scenario", "fig6", "--point", "0.5"],
            &[],
            "expected two numbers",
        ),
        case(
            "sim: fig6 point out of reach",
            "sim",
            &[
                "--scenario",
                "fig6",
                "--point",
                "0.5,0",
                "--model",
                M,
                "--out",
                "f6",
            ],
            &[],
            "is out of reach",
        ),
        // validate
        case(
            "validate: output without .json",
            "validate",
            &["line.json", "--model", M, "-o", "v"],
            &[],
            "must end in .json",
        ),
        case(
            "validate: output is a folder",
            "validate",
            &["line.json", "--model", M, "-o", "v.json"],
            &[("v.json/", "")],
            "it is a folder",
        ),
        case(
            "validate: results folder holds other files",
            "validate",
            &["line.json", "--model", M, "-o", "v.json"],
            &[("v/", ""), ("v/mine.txt", "mine")],
            "it holds mine.txt",
        ),
        case(
            "validate: margins reversed",
            "validate",
            &["line.json", "--model", M, "--margins", "0.3", "0.1"],
            &[],
            "the first (smallest) margin must be below the second",
        ),
        case(
            "validate: negative margin",
            "validate",
            &["line.json", "--model", M, "--margins", "-0.1", "0.3"],
            &[],
            "each margin must be in [0, 1)",
        ),
        case(
            "validate: zero resolution",
            "validate",
            &["line.json", "--model", M, "--resolution", "0"],
            &[],
            "invalid setting margin resolution = 0",
        ),
        case(
            "validate: path missing",
            "validate",
            &["nope.json", "--model", M],
            &[],
            "nope.json: No such file",
        ),
        case(
            "validate: unknown setting",
            "validate",
            &["line.json", "--model", M, "--config", "s.toml"],
            &[("s.toml", "kp = 1\n")],
            "unknown field `kp`",
        ),
    ]
}

/// The content of a fixture placeholder.
fn fixture(content: &str, plan: &str, model: &str) -> String {
    let edit = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v: serde_json::Value = serde_json::from_str(plan).unwrap();
        f(&mut v);
        serde_json::to_string(&v).unwrap()
    };
    match content {
        "NAN_MODEL" => model.replacen(r#"damping="0.10""#, r#"damping="nan""#, 1),
        "NEG_DAMPING" => model.replacen(r#"damping="0.10""#, r#"damping="-0.10""#, 1),
        "TWO_JOINTS" => {
            let a = model.find(r#"<body name="link3""#).unwrap();
            let b = model.find("<site name=\"hand\"").unwrap();
            let m3 = model.find(r#"<motor name="m3""#).unwrap();
            let m3_end = m3 + model[m3..].find("/>").unwrap() + 2;
            format!("{}{}{}", &model[..a], &model[b..m3], &model[m3_end..])
                .replacen("</body>", "", 1)
        }
        "TRUNCATED_PLAN" => plan[..plan.len() / 2].to_string(),
        "EDIT_SPEED" => {
            edit(&|v| v["hand_speed"] = serde_json::json!(v["hand_speed"].as_f64().unwrap() * 1.5))
        }
        "EDIT_SIGMA" => edit(&|v| v["sigma"] = serde_json::json!([1.0, 2.0, 1.0])),
        "EDIT_HASH" => edit(&|v| v["model"]["sha256"] = serde_json::json!("0".repeat(64))),
        "EDIT_NULL" => edit(&|v| v["qd"][3][1] = serde_json::Value::Null),
        "EDIT_MODEL_ARRAY" => edit(&|v| {
            let m = v["model"].clone();
            v["model"] = serde_json::json!([m["file"], m["sha256"]]);
        }),
        "EDIT_MARGIN" => edit(&|v| v["torque_margin"] = serde_json::json!(0.5)),
        "EDIT_METHOD" => edit(&|v| v["method"] = serde_json::json!("ra0")),
        "EDIT_MODEL_GONE" => {
            edit(&|v| v["model"]["absolute"] = serde_json::json!("/nowhere/m.xml"))
        }
        "EDIT_ELBOW" => edit(&|v| {
            let flipped = if v["elbow"] == "positive" {
                "negative"
            } else {
                "positive"
            };
            v["elbow"] = serde_json::json!(flipped)
        }),
        "EDIT_SECTIONS" => edit(&|v| v["sections"] = serde_json::json!([])),
        "EDIT_UNKNOWN" => edit(&|v| v["speed_override"] = serde_json::json!(2.0)),
        "EDIT_MODEL_UNKNOWN" => edit(&|v| v["model"]["mesh"] = serde_json::json!("a.stl")),
        other => other.to_string(),
    }
}

#[test]
fn every_named_bad_input_is_refused_with_its_message_and_nothing_written() {
    let cases = catalogue();
    assert!(cases.len() >= 40, "{} cases", cases.len());
    let plan = std::fs::read_to_string(common::short_plan()).unwrap();
    let model = std::fs::read_to_string(common::model_path()).unwrap();
    let base = std::env::temp_dir().join(format!("rp-catalogue-{}", std::process::id()));
    let mut failures = Vec::new();
    for (i, c) in cases.iter().enumerate() {
        let dir = base.join(format!("case{i}"));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("line.json"), common::LINE_PATH).unwrap();
        std::fs::write(dir.join("plan.json"), &plan).unwrap();
        std::fs::write(dir.join("m.xml"), &model).unwrap();
        for (name, content) in c.files {
            let p = dir.join(name);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            if name.ends_with('/') {
                std::fs::create_dir_all(&p).unwrap();
            } else if *content == "fifo:" {
                assert!(std::process::Command::new("mkfifo")
                    .arg(&p)
                    .status()
                    .unwrap()
                    .success());
            } else {
                std::fs::write(&p, fixture(content, &plan, &model)).unwrap();
            }
        }
        let before = snapshot(&dir);
        let r = run_bin(c.bin, c.args, &dir);
        let mut after = snapshot(&dir);
        // a judged run's results folder, whole, is the only change allowed
        let wrote_whole = c.writes.is_none_or(|w| {
            let files = redundant_plan::report::simfiles::FIG8_FILES;
            let whole = files.iter().all(|f| dir.join(w).join(f).is_file());
            after.retain(|p, _| !p.starts_with(w));
            whole
        });
        // clap's own usage errors carry a usage block; every other error is one line
        let clap = c.want.starts_with("invalid value")
            || c.want.starts_with("unexpected")
            || c.want.starts_with("expected two");
        // one line, and short: no 300-digit number in it
        let one_line =
            r.stderr.lines().count() == 1 && r.stderr.ends_with('\n') && r.stderr.len() < 400;
        let ok = r.code == Some(c.code)
            && (c.code == 1 || r.stderr.starts_with("error: "))
            && (clap || one_line)
            && wrote_whole
            && r.stderr.contains(c.want)
            && before == after;
        if !ok {
            failures.push(format!(
                "{} ({} {:?}): exit {:?}, stderr {:?}, folder {}",
                c.name,
                c.bin,
                c.args,
                r.code,
                r.stderr,
                if before == after {
                    "unchanged"
                } else {
                    "CHANGED"
                }
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&base);
    assert!(
        failures.is_empty(),
        "{} of {} cases:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}
