//! Paths from CAD/CAM: the shipped G-code and DXF examples planned by `plan`; G-code's units,
//! distance modes and arc forms; DXF chaining; a non-tangent corner refused by name, and
//! rounded with --fillet (with the departure from the drawing it reports).

use crate::common;

use redundant_plan::arm::Vec2;
use redundant_plan::cad::{self, gcode, Piece};
use redundant_plan::path::HandPath;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rp-cad-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn close(a: Vec2, b: Vec2) -> bool {
    (a - b).norm() < 1e-9
}

#[test]
fn the_gcode_frame_is_the_json_frame() {
    let root = common::root();
    let (nc, imported) = cad::read_path(&root.join("paths/frame.nc"), None).unwrap();
    let json = HandPath::from_file(&root.join("paths/frame.json")).unwrap();
    assert!(
        imported.rounded.is_none() && imported.off < 1e-9,
        "{imported:?}"
    );
    assert!(
        (nc.length - json.length).abs() < 1e-9,
        "{} {}",
        nc.length,
        json.length
    );
    for i in 0..=200 {
        let s = json.length * i as f64 / 200.0;
        let (p, q) = (nc.point(s), json.point(s));
        assert!(
            close(p.f, q.f) && (p.curvature - q.curvature).abs() < 1e-6,
            "s = {s}"
        );
    }
}

#[test]
fn gcode_units_modes_and_arc_forms() {
    // inches, incremental: a 1 in line, then a half turn to the left of radius 0.5 in by R
    let p = gcode::parse("G20 G91\nG0 X10 Y0\nG1 X1\nG3 X0 Y1 R0.5 ; half circle\n").unwrap();
    assert_eq!(p.len(), 2);
    let inch = 0.0254;
    assert!(close(p[0].ends().0, Vec2::new(10.0 * inch, 0.0)));
    assert!(close(p[0].ends().1, Vec2::new(11.0 * inch, 0.0)));
    let Piece::Arc { c, sweep, .. } = p[1] else {
        panic!("{:?}", p[1])
    };
    assert!(close(c, Vec2::new(11.0 * inch, 0.5 * inch)) && (sweep - PI).abs() < 1e-9);
    // clockwise by I/J, a quarter; R negative: the longer way round (three quarters)
    let q = gcode::parse("G21 G90 G0 X0 Y0\nG2 X10 Y-10 I0 J-10\nG2 X0 Y-20 R-10\n").unwrap();
    let sweeps: Vec<f64> = q
        .iter()
        .map(|x| match x {
            Piece::Arc { sweep, .. } => *sweep,
            Piece::Line { .. } => 0.0,
        })
        .collect();
    assert!((sweeps[0] + FRAC_PI_2).abs() < 1e-9, "{sweeps:?}");
    assert!((sweeps[1] + 1.5 * PI).abs() < 1e-9, "{sweeps:?}");
    // modal motion: bare coordinates continue G1; comments of both kinds
    let m = gcode::parse("G1 X1 Y0 (first)\nX2 ; second\nY1\n").unwrap();
    assert_eq!(m.len(), 3);
    assert!(close(m[2].ends().1, Vec2::new(2e-3, 1e-3)));
}

#[test]
fn gcode_that_is_not_one_planar_stroke_is_refused_by_line() {
    let refused = |src: &str, words: &str| {
        let e = gcode::parse(src).unwrap_err().to_string();
        assert!(e.contains(words), "{src:?}: {e}");
    };
    refused("G18\nG1 X1\n", "line 1: G18 selects another plane");
    refused(
        "G1 X1\nG0 X5\nG1 X6\n",
        "line 3: a cut after the G0 on line 2 ended the stroke",
    );
    refused(
        "G1 X1\nG4 P1\nG1 X6\n",
        "line 3: a cut after the G4 on line 2",
    );
    refused(
        "G1 X1\nG28 X0 Y0\nG1 X6\n",
        "line 3: a cut after the G28 on line 2",
    );
    // a dwell inside the stroke, in a block of its own or before the block's move
    refused(
        "G1 X1\nG4 P1 G1 X6\n",
        "line 2: a cut after the G4 on line 2",
    );
    // G80 cancels the motion mode: coordinates after it are refused, not guessed
    refused("G1 X1\nG80\nX5 Y5\n", "line 3: X or Y with no motion mode");
    // after a move home the position is unknown until absolute X and Y
    refused("G28\nG1 X5\n", "line 2: the position is unknown");
    let homed = gcode::parse("G28\nG4 P1\nG0 X10 Y0\nG1 X20\n").unwrap();
    assert!(homed.len() == 1 && close(homed[0].ends().0, Vec2::new(0.01, 0.0)));
    // tool length offsets and the like are settings, not moves
    assert_eq!(gcode::parse("G43 H1 Z15\nG61.1\nG1 X1\n").unwrap().len(), 1);
    refused("G1 X#1\n", "G-code line 1: Unexpected");
    refused("G1 X0 Y0\nG3 X10 Y0 I4 J0\n", "line 2: the arc's end is");
    refused("G2 X10 Y0 R2\n", "line 1: radius");
    refused("G33 X1\n", "line 1: G33 is not supported");
    // a reader never guesses: words it does not read, exponents, open comments (each was read
    // as something else and planned with exit 0)
    refused(
        "G1 X1\nG1 X2 (feed on\nG1 X3\n",
        "line 2: a comment \"(\" is not closed",
    );
    refused(
        "G1 X1e2\n",
        "line 1: E is not read: a number with an exponent",
    );
    refused(
        "G1 X2.9e2\n",
        "line 1: E is not read: a number with an exponent",
    );
    refused("G1 X1 A30\n", "line 1: A is not read: a rotary axis");
    refused("G1 X1 W2\n", "line 1: W is not read: a parallel axis");
    refused("G1 X1\nG3 X0 Y1 I-1 J0 P2\n", "line 2: P is not read");
    refused("G1 X1\nG2 X0 Y1 I-1 K0\n", "line 2: K is not read");
    refused("G1 X1 E0.5\n", "line 1: E is not read: not a word");
    refused("G1 X1\nM0\nG1 X2\n", "line 3: a cut after the M0 on line 2");
    refused(
        "G1 X1\nG0 G1 X2\n",
        "line 2: G0 and G1 in one block set the same mode",
    );
    refused("G20 G21 G1 X1\n", "line 1: G20 and G21 in one block");
    refused("G90 G91 G1 X1\n", "line 1: G90 and G91 in one block");
    refused(
        "G1 X1\nG3 X0 Y1 R1 I-1 J0\n",
        "line 2: an arc given by R and by I/J",
    );
    refused("G1 X1\nM1\nG1 X2\n", "line 3: a cut after the M1 on line 2");
    // the program ends at M2 or M30: what follows is not part of it
    for end in ["M2", "M30"] {
        let p = gcode::parse(&format!("G1 X1\nG1 X2 {end}\nG1 X3 Y5\n")).unwrap();
        assert!(
            p.len() == 2 && close(p[1].ends().1, Vec2::new(0.002, 0.0)),
            "{end}"
        );
    }
    // a byte-order mark is no word, and a lone CR ends a line as LF does
    let bom = gcode::parse("\u{feff}G21 G90\nG0 X250 Y0\nG1 X270 Y0\n").unwrap();
    assert!(
        bom.len() == 1 && close(bom[0].ends().1, Vec2::new(0.27, 0.0)),
        "{bom:?}"
    );
    let cr = gcode::parse("G21 G90\rG0 X250 Y0\rG1 X270 Y0\rG1 X280\r").unwrap();
    assert!(
        cr.len() == 2 && close(cr[1].ends().1, Vec2::new(0.28, 0.0)),
        "{cr:?}"
    );
    refused("G1 X1\rG1 X2 A3\r", "line 2: A is not read");
    refused(
        "G2 X0 Y0 R5\n",
        "line 1: an arc by R that ends where it starts",
    );
    // a rapid after the last cut (back to the home position) is not part of the path
    assert_eq!(gcode::parse("G1 X1\nG0 X0 Y0\n").unwrap().len(), 1);
}

/// An L-shaped G-code path with a square corner at (0.25, -0.03) m.
const CORNER_NC: &str = "G21 G90\nG0 X220 Y-30\nG1 X250\nG1 Y0\n";

fn plan(args: &[&str]) -> common::Run {
    common::run_bin("plan", args, &common::root())
}

#[test]
fn a_square_corner_is_refused_by_name_and_planned_with_a_fillet() {
    let nc = temp("corner.nc");
    std::fs::write(&nc, CORNER_NC).unwrap();
    let out = temp("corner.json");
    let _ = std::fs::remove_file(&out);
    let base = [
        nc.to_str().unwrap(),
        "--method",
        "proposed",
        "--quiet",
        "-o",
    ];
    let r = plan(&[&base[..], &[out.to_str().unwrap()]].concat());
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(
        r.stderr
            .contains("jumps by 90.00 degrees at (0.250000, -0.030000) m")
            && r.stderr.contains("--fillet"),
        "{}",
        r.stderr
    );
    assert!(!out.exists(), "nothing written on a refusal");
    assert!(
        !out.with_extension("path.json").exists(),
        "no path file either"
    );
    // not --quiet: the departure is reported on stderr
    let loud: Vec<&str> = base.iter().copied().filter(|a| *a != "--quiet").collect();
    let r = plan(&[&loud[..], &[out.to_str().unwrap(), "--fillet", "0.005"]].concat());
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    // R (1 / cos(45 deg) - 1) = 2.0711 mm from the corner to the arc's middle
    assert!(r.stderr.contains("departs up to 2.0711 mm"), "{}", r.stderr);
    let spec = std::fs::read_to_string(out.with_extension("path.json")).unwrap();
    let path = HandPath::from_json(&spec, "the path planned").unwrap();
    assert_eq!(path.segments.len(), 3);
    assert!((path.segments[1].curvature - 200.0).abs() < 1e-6);
    // the rounded corner's arc is tangent to both lines and starts 5 mm before the corner
    assert!(close(path.segments[1].p0, Vec2::new(0.245, -0.03)));
}

#[test]
fn the_papers_methods_plan_a_1_mm_corner_with_a_motion_their_check_accepts() {
    // a 1 mm fillet: about five samples of the corner at the speed found (the paper's methods
    // once failed their own check there: "qdd inconsistent with qd", "torque limit inside the
    // interval 0.982 > 0.810 N m")
    let nc = temp("corner1.nc");
    std::fs::write(&nc, CORNER_NC).unwrap();
    for method in ["proposed", "previous"] {
        let out = temp(&format!("corner1-{method}.json"));
        let args = [
            nc.to_str().unwrap(),
            "--fillet",
            "0.001",
            "--method",
            method,
        ];
        let r = plan(&[&args[..], &["--quiet", "-o", out.to_str().unwrap()]].concat());
        assert_eq!(r.code, Some(0), "{method}: {}", r.stderr);
        let r = plan(&["--check", out.to_str().unwrap()]);
        assert_eq!(r.code, Some(0), "{method}: {}", r.stderr);
        assert!(r.stdout.contains("check passed"), "{}", r.stdout);
    }
}

/// A DXF of two LINEs meeting at a square corner, the second drawn towards the corner.
fn corner_dxf(file: &Path) {
    use dxf::entities::{Entity, EntityType, Line};
    let mut d = dxf::Drawing::new();
    d.header.default_drawing_units = dxf::enums::Units::Millimeters;
    let line = |a: (f64, f64), b: (f64, f64)| {
        Entity::new(EntityType::Line(Line::new(
            dxf::Point::new(a.0, a.1, 0.0),
            dxf::Point::new(b.0, b.1, 0.0),
        )))
    };
    d.add_entity(line((250.0, 0.0), (250.0, -30.0)));
    d.add_entity(line((220.0, -30.0), (250.0, -30.0)));
    d.save_file(file).unwrap();
}

#[test]
fn dxf_lines_are_chained_end_to_end_and_their_corner_named() {
    let file = temp("corner.dxf");
    corner_dxf(&file);
    let pieces = cad::dxf::read(&file).unwrap();
    // the chain starts at the first entity's free end (250, 0) mm and runs the second line
    // backwards, to (220, -30) mm
    assert!(close(pieces[0].ends().0, Vec2::new(0.25, 0.0)));
    assert!(close(pieces[1].ends().1, Vec2::new(0.22, -0.03)));
    let e = cad::read_path(&file, None).unwrap_err().to_string();
    // a right turn
    assert!(
        e.contains("by -90.00 degrees at (0.250000, -0.030000)"),
        "{e}"
    );
    let (path, imported) = cad::read_path(&file, Some(0.005)).unwrap();
    let r = imported.rounded.unwrap();
    assert_eq!(r.corners, 1);
    assert!((r.departure - 0.005 * (2f64.sqrt() - 1.0)).abs() < 1e-12);
    assert!((path.length - (0.025 + 0.025 + 0.005 * FRAC_PI_2)).abs() < 1e-9);
}

#[test]
fn the_shipped_gcode_and_dxf_paths_are_planned() {
    for (file, length) in [("paths/frame.nc", 0.266416), ("paths/cover.dxf", 0.253133)] {
        let out = temp(&format!("{}.json", file.replace('/', "_")));
        let r = plan(&[
            file,
            "--method",
            "proposed",
            "--quiet",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(r.code, Some(0), "{file}: {}", r.stderr);
        let written = out.with_extension("path.json");
        let path = HandPath::from_file(&written).unwrap();
        assert!(
            (path.length - length).abs() < 1e-4,
            "{file}: {}",
            path.length
        );
        let check = plan(&["--check", out.to_str().unwrap()]);
        assert_eq!(check.code, Some(0), "{file}: {}", check.stderr);
    }
}

#[test]
fn rounded_coordinates_keep_semicircles_and_inch_arcs() {
    // exact semicircles by R whose half chord rounds a hair above R (0.1 mm values)
    for (y0, r) in [(0.1, 0.6), (0.3, 0.7), (1.1, 2.3)] {
        let src = format!("G1 X0 Y{y0}\nG3 X0 Y{} R{r}\n", y0 + 2.0 * r);
        let p = gcode::parse(&src).unwrap_or_else(|e| panic!("{src}: {e}"));
        let Piece::Arc { sweep, .. } = p[1] else {
            panic!("{p:?}")
        };
        assert!((sweep - PI).abs() < 1e-6, "{src}: {sweep}");
    }
    // a 6.35 mm slot end posted with R a micrometre over half its chord: still a half circle
    // (the root would put the centre 0.08 mm off the chord and the ends' tangents 1.5 deg off)
    let p = gcode::parse("G3 X0 Y6.35 R3.176\n").unwrap();
    let Piece::Arc { c, sweep, .. } = p[0] else {
        panic!("{p:?}")
    };
    assert!(
        (sweep - PI).abs() < 1e-9 && close(c, Vec2::new(0.0, 3.175e-3)),
        "{c:?} {sweep}"
    );
    // a 1 in quarter arc posted to 4 decimals: its radii differ by a few um
    let src = "G20 G90 G0 X0 Y0\nG1 X0.3333\nG3 X1.3333 Y1.0001 I0.0001 J1.0000\n";
    assert_eq!(gcode::parse(src).unwrap().len(), 2);
}

#[test]
fn small_turns_that_add_up_are_refused_not_straightened() {
    // 40 lines of 1 mm, each turning by 0.9 mrad (under the tangent tolerance): a gentle
    // curve that a spec of straight lines would lay out as one straight line
    let mut src = String::from("G21 G90 G0 X0 Y0\n");
    let (mut x, mut y, mut h) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..40 {
        (x, y) = (x + h.cos(), y + h.sin());
        src += &format!("G1 X{x:.6} Y{y:.6}\n");
        h += 0.9e-3;
    }
    let file = temp("gentle.nc");
    std::fs::write(&file, src).unwrap();
    let e = cad::read_path(&file, None).unwrap_err().to_string();
    assert!(e.contains("the path built from the drawing passes"), "{e}");
}

#[test]
fn mirrored_dxf_arcs_and_zero_lines() {
    use dxf::entities::{Arc, Entity, EntityType, Line};
    let mut d = dxf::Drawing::new();
    d.header.default_drawing_units = dxf::enums::Units::Millimeters;
    // a quarter arc seen from below (extrusion -z): object centre (-250, 0) is world (250, 0);
    // counter-clockwise from 270 to 360 degrees in object coordinates runs clockwise in the
    // world
    let mut arc = Arc::new(dxf::Point::new(-250.0, 0.0, 0.0), 10.0, 270.0, 360.0);
    arc.normal = dxf::Vector::new(0.0, 0.0, -1.0);
    d.add_entity(Entity::new(EntityType::Arc(arc)));
    let point = dxf::Point::new(240.0, 0.0, 0.0);
    d.add_entity(Entity::new(EntityType::Line(Line::new(
        point.clone(),
        point,
    ))));
    let file = temp("mirrored.dxf");
    d.save_file(&file).unwrap();
    let pieces = cad::dxf::read(&file).unwrap();
    assert_eq!(
        pieces.len(),
        1,
        "the zero-length line is dropped: {pieces:?}"
    );
    let Piece::Arc { a, b, c, sweep } = pieces[0] else {
        panic!("{pieces:?}")
    };
    assert!(close(c, Vec2::new(0.25, 0.0)), "{c:?}");
    assert!((sweep + FRAC_PI_2).abs() < 1e-9, "{sweep}");
    // object (-250, -10) and (-240, 0): world (0.25, -0.01) to (0.24, 0)
    assert!(
        close(a, Vec2::new(0.25, -0.01)) && close(b, Vec2::new(0.24, 0.0)),
        "{a:?} {b:?}"
    );
}

#[test]
fn the_nearest_point_of_the_path_ignores_the_lag_along_it() {
    let path = HandPath::from_file(&common::root().join("paths/frame.json")).unwrap();
    // 0.1 mm beside the first line, 2 mm along it from where the plan is
    let (s, d) = path.nearest(Vec2::new(0.252, -0.0301), 0.0);
    assert!(
        (s - 0.002).abs() < 1e-12 && (d - 1e-4).abs() < 1e-12,
        "{s} {d}"
    );
    // before the start, on the lead-in's extension: 50 um beside it, 1 mm behind
    let (s, d) = path.nearest(Vec2::new(0.249, -0.03 + 5e-5), 0.0);
    assert!(
        (s + 0.001).abs() < 1e-12 && (d - 5e-5).abs() < 1e-12,
        "{s} {d}"
    );
    // on the first corner's arc (centre (0.295, -0.025), radius 5 mm), 20 um outside it
    let t = std::f64::consts::FRAC_PI_4;
    let p = Vec2::new(0.295 + 0.00502 * t.sin(), -0.025 - 0.00502 * t.cos());
    let (_, d) = path.nearest(p, 0.045);
    assert!((d - 2e-5).abs() < 1e-9, "{d}");
}
