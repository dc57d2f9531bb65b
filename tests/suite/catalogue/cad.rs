//! Catalogue cases: G-code and DXF the readers once misread (and planned with exit 0), and the messages they give.

use super::{case, Case, DXF_ANGLE, DXF_INSERT, DXF_PANIC, DXF_TILTED, DXF_UNITS, M};

/// The cases of this part.
pub fn cases() -> Vec<Case> {
    vec![
        case(
            "G-code arc by R and I/J at once",
            "plan",
            &["a.nc", "--model", M],
            &[("a.nc", "G0 X250 Y0\nG3 X240 Y10 R10 I-10 J0\n")],
            "a.nc: G-code line 2: an arc given by R and by I/J at once",
        ),
        case(
            "G-code two unit codes in a block",
            "plan",
            &["a.nc", "--model", M],
            &[("a.nc", "G20 G21 G0 X250 Y0\nG1 X260\n")],
            "line 1: G20 and G21 in one block set the same mode",
        ),
        case(
            "G-code cut after M2's end of program is not read, a cut after M0 is refused",
            "plan",
            &["a.nc", "--model", M],
            &[("a.nc", "G0 X250 Y0\nG1 X260\nM0\nG1 X270\n")],
            "line 4: a cut after the M0 on line 3 ended the stroke",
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
            "line 2: an arc by R that ends where it starts (within 1 um: a full circle) has no one centre",
        ),
        case(
            "plan over its own G-code",
            "plan",
            &["a.nc", "--model", M, "-o", "a.nc"],
            &[("a.nc", "G21 G90\nG0 X250 Y0\nG1 X270 Y0\n")],
            "a.nc: refusing to write over a.nc, an input of this run",
        ),
    ]
}
