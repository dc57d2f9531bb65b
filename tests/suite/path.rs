//! src/path.rs: lengths, tangents and curvature of lines and arcs, the default frame's geometry,
//! straight extensions, and a catalogue of malformed paths each refused with its message.

use crate::common;

use redundant_plan::arm::Vec2;
use redundant_plan::path::HandPath;

fn frame() -> HandPath {
    HandPath::from_file(&common::root().join("paths/frame.json")).unwrap()
}

#[test]
fn frame_geometry() {
    let p = frame();
    let quarter = std::f64::consts::FRAC_PI_2 * 0.005;
    assert!((p.length - (0.045 + 0.05 + 0.09 + 0.05 + 4.0 * quarter)).abs() < 1e-15);
    assert_eq!(p.segments.len(), 8);
    // start mid-way along the bottom edge heading +x; the four straight edges lie on the rectangle
    assert!((p.point(0.0).f - Vec2::new(0.25, -0.03)).norm() < 1e-15);
    let corners = [(0.30, -0.025), (0.295, 0.03), (0.20, 0.025), (0.205, -0.03)];
    for (k, (x, y)) in corners.iter().enumerate() {
        let arc_end = p.segments[2 * k + 1].s0 + quarter;
        assert!(
            (p.point(arc_end).f - Vec2::new(*x, *y)).norm() < 1e-12,
            "corner {k}"
        );
    }
    // first section straight, last an arc; ends at the end of the fourth corner, heading +x
    assert_eq!(p.segments[0].curvature, 0.0);
    assert!((p.segments[7].curvature - 200.0).abs() < 1e-9);
    let end = p.point(p.length);
    assert!((end.f1 - Vec2::new(1.0, 0.0)).norm() < 1e-12);
    assert_eq!(p.junctions().len(), 7);
    for s in (0..=2664).map(|k| k as f64 * 1e-4) {
        let f = p.point(s).f;
        assert!(
            (0.20 - 1e-12..=0.30 + 1e-12).contains(&f.x)
                && (-0.03 - 1e-12..=0.03 + 1e-12).contains(&f.y)
        );
    }
}

#[test]
fn derivatives_and_curvature_match_finite_differences() {
    let text = r#"{"start": [0.2, 0.1], "heading_deg": 30,
        "segments": [{"line": 0.02}, {"arc": {"radius": 0.01, "angle_deg": -120}},
                     {"arc": {"radius": 0.03, "angle_deg": 45}}, {"line": 0.01}]}"#;
    let p = HandPath::from_json(text, "inline").unwrap();
    let h = 1e-6;
    let mut s = 1e-4;
    while s < p.length - 1e-4 {
        let (a, b, c) = (p.point(s - h), p.point(s), p.point(s + h));
        if a.segment == c.segment {
            assert!(
                ((c.f - a.f) / (2.0 * h) - b.f1).norm() < 1e-8,
                "f' at s = {s}"
            );
            assert!(
                ((c.f1 - a.f1) / (2.0 * h) - b.f2).norm() < 1e-5,
                "f'' at s = {s}"
            );
            assert!((b.f1.norm() - 1.0).abs() < 1e-12);
            assert!((b.f2.norm() - b.curvature.abs()).abs() < 1e-9);
            // signed curvature: f' x f'' = kappa
            assert!((b.f1.x * b.f2.y - b.f1.y * b.f2.x - b.curvature).abs() < 1e-9);
        }
        s += 7e-4;
    }
    assert!(
        (p.point(0.025).curvature + 100.0).abs() < 1e-12,
        "right turn has negative curvature"
    );
    let arc_len = 0.01 * 120f64.to_radians() + 0.03 * 45f64.to_radians();
    assert!((p.length - (0.03 + arc_len)).abs() < 1e-15);
}

#[test]
fn straight_extensions_beyond_the_ends() {
    let p = frame();
    let before = p.point(-0.01);
    assert!((before.f - Vec2::new(0.24, -0.03)).norm() < 1e-15 && before.curvature == 0.0);
    let after = p.point(p.length + 0.01);
    assert!((after.f - Vec2::new(0.215, -0.03)).norm() < 1e-12 && after.curvature == 0.0);
}

#[test]
fn malformed_paths_are_refused_with_their_message() {
    let seg = |s: &str| format!(r#"{{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{s}]}}"#);
    let catalogue = [
        (
            seg(r#"{"line": 0.0}"#),
            "segment 1 of 1 (counted from 1): line length must be positive",
        ),
        (
            seg(r#"{"line": -0.01}"#),
            "segment 1 of 1 (counted from 1): line length must be positive",
        ),
        (
            seg(r#"{"line": 0.01}, {"arc": {"radius": 0.0, "angle_deg": 90}}"#),
            "segment 2 of 2 (counted from 1): arc radius must be positive",
        ),
        (
            seg(r#"{"arc": {"radius": -1, "angle_deg": 90}}"#),
            "arc radius must be positive",
        ),
        (
            seg(r#"{"arc": {"radius": 0.01, "angle_deg": 0}}"#),
            "arc angle must be finite, non-zero",
        ),
        (
            seg(r#"{"arc": {"radius": 0.01, "angle_deg": 400}}"#),
            "within ±360°",
        ),
        (seg(""), "no segments"),
        // two kinds in one segment (serde's externally tagged enum stops at the second key)
        (seg(r#"{"line": 0.01, "arc": 1}"#), "inline: expected value"),
        (seg(r#"{"spline": 0.01}"#), "unknown variant `spline`"),
        (
            seg(r#"{"arc": {"radius": 0.01, "angle_deg": 90, "colour": 1}}"#),
            "unknown field `colour`",
        ),
        (
            r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [], "speed": 1}"#.to_string(),
            "unknown field `speed`",
        ),
        (
            r#"{"start": [0.25], "heading_deg": 0, "segments": [{"line": 0.1}]}"#.to_string(),
            "invalid length 1, expected an array of length 2",
        ),
        (
            r#"{"heading_deg": 0, "segments": [{"line": 0.1}]}"#.to_string(),
            "missing field `start`",
        ),
        (
            r#"{"start": [0.25, 0.0], "heading_deg": 1e999, "segments": [{"line": 0.1}]}"#
                .to_string(),
            "number out of range",
        ),
        ("not json".to_string(), "inline: expected ident"),
        // the fields as a positional array (serde alone would take it)
        (
            r#"[[0.25, 0.0], 0, [{"line": 0.1}]]"#.to_string(),
            "inline: the file must be an object with named fields, not an array",
        ),
        (seg(r#"{"line": 1e-9}"#), "1.000e-9 m long: too short"),
        (
            r#"{"start": [0.25, 0.0], "heading_deg": 1e300, "segments": [{"line": 0.1}]}"#
                .to_string(),
            "heading_deg must be an angle within ±360°, got 1e300",
        ),
        (
            r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{"line": 0.0005}]}"#
                .to_string(),
            "too short to plan (at least 1 mm)",
        ),
    ];
    for (text, want) in catalogue {
        let err = HandPath::from_json(&text, "inline")
            .expect_err(&text)
            .to_string();
        assert!(err.contains(want), "{text}\n  gave: {err}\n  want: {want}");
    }
    // name and description may stand beside the fields
    HandPath::from_json(
        r#"{"name": "n", "description": "d", "start": [0.25, 0.0], "heading_deg": 0, "segments": [{"line": 0.1}]}"#,
        "inline",
    )
    .unwrap();
}

#[test]
fn a_point_out_of_reach_is_reported_with_its_s() {
    let (_, arm) = common::load();
    frame().check_reach(arm.reach(), 1e-3).unwrap();
    let p = HandPath::from_json(
        r#"{"start": [0.3, 0.0], "heading_deg": 0, "segments": [{"line": 0.2}]}"#,
        "x",
    )
    .unwrap();
    let err = p.check_reach(arm.reach(), 1e-3).unwrap_err();
    match err {
        redundant_plan::Error::Unreachable { s, x, .. } => {
            assert!(
                (s - 0.1).abs() < 1.5e-3 && (x - 0.4).abs() < 1.5e-3,
                "s = {s}, x = {x}"
            );
        }
        other => panic!("wrong error {other}"),
    }
}
