//! DXF is never misread: a 3-D line, entities at two heights, a block reference with
//! geometry, a units code that names no unit, an angle or a coordinate that is no number are
//! refused naming the entity (its place in the file and handle); a panic of the dxf crate
//! reaches the terminal as one `error:` line. What is read is joined end to end in drawing
//! order, and joining takes about linear time in the entities.

use crate::common;

use redundant_plan::arm::Vec2;
use redundant_plan::cad::{dxf, Piece};

/// A LINE entity in ASCII DXF, with its handle, mm.
fn line(handle: &str, a: [f64; 3], b: [f64; 3]) -> String {
    format!(
        "0\nLINE\n5\n{handle}\n8\n0\n10\n{}\n20\n{}\n30\n{}\n11\n{}\n21\n{}\n31\n{}\n",
        a[0], a[1], a[2], b[0], b[1], b[2]
    )
}

/// An ARC entity, mm and degrees (the angles as written).
fn arc(handle: &str, centre: [&str; 3], radius: &str, angles: [&str; 2]) -> String {
    format!(
        "0\nARC\n5\n{handle}\n8\n0\n10\n{}\n20\n{}\n30\n{}\n40\n{radius}\n50\n{}\n51\n{}\n",
        centre[0], centre[1], centre[2], angles[0], angles[1]
    )
}

/// An ASCII DXF document: its header variables (as group-code lines), sections before the
/// entities (BLOCKS), the entities, and sections after them (OBJECTS).
fn document(header: &str, before: &str, entities: &[String], after: &str) -> String {
    let header = if header.is_empty() {
        String::new()
    } else {
        format!("0\nSECTION\n2\nHEADER\n{header}0\nENDSEC\n")
    };
    format!(
        "{header}{before}0\nSECTION\n2\nENTITIES\n{}0\nENDSEC\n{after}0\nEOF\n",
        entities.concat()
    )
}

/// A block named PART holding `entities`, as a BLOCKS section.
fn blocks(entities: &[String]) -> String {
    format!(
        "0\nSECTION\n2\nBLOCKS\n0\nBLOCK\n2\nPART\n10\n0\n20\n0\n30\n0\n{}0\nENDBLK\n0\nENDSEC\n",
        entities.concat()
    )
}

/// An INSERT of block PART.
const INSERT: &str = "0\nINSERT\n5\n4D\n8\n0\n2\nPART\n10\n250\n20\n0\n30\n0\n";

fn refused(text: &str, words: &str) {
    let e = dxf::parse(text.as_bytes()).unwrap_err().to_string();
    assert!(e.contains(words), "{words:?} not in: {e}");
}

#[test]
fn dxf_geometry_outside_one_plane_or_in_blocks_is_refused_by_entity() {
    let down = line("1A", [250.0, 0.0, 0.0], [250.0, -30.0, 0.0]);
    let tilted = line("1A", [250.0, 0.0, 0.0], [250.0, -30.0, 5.0]);
    refused(
        &document("", "", &[tilted], ""),
        "entity 1 (LINE, handle 1A) runs from z = 0 m to z = 0.005 m",
    );
    // a vertical line (its ends at one x, y) was dropped as zero-length
    let vertical = line("1B", [250.0, -30.0, 0.0], [250.0, -30.0, 5.0]);
    refused(
        &document("", "", &[down.clone(), vertical], ""),
        "entity 2 (LINE, handle 1B) runs from z = 0 m to z = 0.005 m",
    );
    let raised = line("1C", [250.0, -30.0, 3.0], [260.0, -30.0, 3.0]);
    refused(
        &document("", "", &[down.clone(), raised.clone()], ""),
        "entity 2 (LINE, handle 1C) lies at z = 0.003 m, entity 1 (LINE, handle 1A) at z = 0 m",
    );
    // a whole drawing above the origin's plane is one plane
    let high = line("1A", [250.0, 0.0, 3.0], [250.0, -30.0, 3.0]);
    assert_eq!(
        dxf::parse(document("", "", &[high, raised], "").as_bytes())
            .unwrap()
            .len(),
        2
    );
    // geometry inside a block reference was dropped; annotation in one is still ignored
    let part = blocks(&[line("3A", [0.0; 3], [10.0, 0.0, 0.0])]);
    refused(
        &document("", &part, &[down.clone(), INSERT.into()], ""),
        "entity 2 (INSERT, handle 4D) places block \"PART\", whose entities include 1 that are not annotation",
    );
    refused(
        &document("", "", &[down.clone(), INSERT.into()], ""),
        "places block \"PART\", which the drawing does not hold",
    );
    let title = blocks(&["0\nTEXT\n5\n3B\n8\n0\n10\n0\n20\n0\n30\n0\n40\n2\n1\nPART\n".into()]);
    let pieces = dxf::parse(document("", &title, &[down, INSERT.into()], "").as_bytes()).unwrap();
    assert_eq!(pieces.len(), 1);
}

#[test]
fn dxf_numbers_and_units_that_mean_nothing_are_refused() {
    let down = line("1A", [250.0, 0.0, 0.0], [250.0, -30.0, 0.0]);
    for code in ["999", "-3", "25"] {
        refused(
            &document(
                &format!("9\n$INSUNITS\n70\n{code}\n"),
                "",
                std::slice::from_ref(&down),
                "",
            ),
            &format!("$INSUNITS {code} names no unit"),
        );
    }
    // a code that names a length is read as that unit (6: metres)
    let metres = document("9\n$INSUNITS\n70\n6\n", "", std::slice::from_ref(&down), "");
    let p = dxf::parse(metres.as_bytes()).unwrap();
    assert!((p[0].length() - 30.0).abs() < 1e-12, "{p:?}");
    // an end angle of 1e300 degrees was read as a 318 degree sweep
    refused(
        &document(
            "",
            "",
            &[arc("2C", ["250", "0", "0"], "10", ["0", "1e300"])],
            "",
        ),
        "entity 1 (ARC, handle 2C): the end angle 1e300 is outside [-3600, 3600] degrees",
    );
    refused(
        &document(
            "",
            "",
            &[arc("2C", ["nan", "0", "0"], "10", ["0", "90"])],
            "",
        ),
        "the centre's x NaN is outside the finite numbers",
    );
    refused(
        &document(
            "",
            "",
            &[arc("2C", ["250", "0", "0"], "0", ["0", "90"])],
            "",
        ),
        "the radius 0 is outside the positive numbers",
    );
    let far = line("1A", [250.0, 0.0, 0.0], [f64::INFINITY, -30.0, 0.0]);
    refused(&document("", "", &[far], ""), "the end's x inf is outside");
}

#[test]
fn a_panic_in_the_dxf_reader_is_one_error_line() {
    // a date past chrono's range in the OBJECTS section panics inside the dxf crate
    let objects = "0\nSECTION\n2\nOBJECTS\n0\nLAYER_INDEX\n5\n77\n100\nAcDbLayerIndex\n40\n1e300\n0\nENDSEC\n";
    let down = line("1A", [250.0, 0.0, 0.0], [250.0, -30.0, 0.0]);
    let dir = std::env::temp_dir().join(format!("rp-dxf-panic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("d.dxf"), document("", "", &[down], objects)).unwrap();
    let model = common::model_path();
    let model = model.to_str().unwrap();
    let r = common::run_bin("plan", &["d.dxf", "--model", model, "--info"], &dir);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(r.code, Some(2), "{r:?}");
    assert_eq!(
        r.stderr, "error: d.dxf: DXF: the DXF reader failed on this file\n",
        "{r:?}"
    );
}

/// `n` lines around a square of side `n` mm, in a shuffled drawing order and directions.
fn square_of_lines(n: usize) -> Vec<String> {
    let corner = |k: usize| -> [f64; 3] {
        let (side, t) = (k / (n / 4), (k % (n / 4)) as f64 * 4.0);
        let s = n as f64;
        let p = match side % 4 {
            0 => [t, 0.0],
            1 => [s, t],
            2 => [s - t, s],
            _ => [0.0, s - t],
        };
        [200.0 + p[0], p[1], 0.0]
    };
    // a fixed permutation: k -> k * 7919 mod n (7919 is prime, n a power of two)
    (0..n)
        .map(|i| {
            let k = (i * 7919) % n;
            let (a, b) = (corner(k), corner((k + 1) % n));
            let h = format!("{:X}", i + 16);
            if i % 2 == 0 {
                line(&h, a, b)
            } else {
                line(&h, b, a)
            }
        })
        .collect()
}

#[test]
fn drawing_order_and_directions_do_not_change_the_joined_loop() {
    let n = 1024;
    let pieces = dxf::parse(document("", "", &square_of_lines(n), "").as_bytes()).unwrap();
    assert_eq!(pieces.len(), n);
    for w in pieces.windows(2) {
        assert!((w[0].ends().1 - w[1].ends().0).norm() < 1e-9, "{w:?}");
    }
    // a closed loop starts at the first entity's start: entity 1 is k = 0, (200, 0) mm
    let Piece::Line { a, .. } = pieces[0] else {
        panic!("{pieces:?}")
    };
    assert!((a - Vec2::new(0.2, 0.0)).norm() < 1e-12, "{a:?}");
}
