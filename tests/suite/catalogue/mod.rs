//! A catalogue of named bad inputs across `plan`, `sim` and `validate`: each with its expected
//! exit code and message fragment, run in a folder of its own whose content is compared before
//! and after (nothing written, nothing replaced, nothing half-written).

use crate::common;

use common::{run_bin, snapshot};

/// One bad input: its name, the binary, its arguments (relative to the case's folder), the
/// files to create there first (name, content; a name ending in '/' is a folder, "fifo:" a
/// FIFO), the exit code and a fragment of the message.
pub(super) struct Case {
    name: &'static str,
    bin: &'static str,
    args: &'static [&'static str],
    files: &'static [(&'static str, &'static str)],
    code: i32,
    want: &'static str,
    /// For an exit-1 run (judged, not refused): the results folder it writes whole.
    writes: Option<&'static str>,
}

pub(super) const fn case(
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
pub(super) const fn judged(
    name: &'static str,
    bin: &'static str,
    args: &'static [&'static str],
    files: &'static [(&'static str, &'static str)],
    want: &'static str,
    writes: Option<&'static str>,
) -> Case {
    Case {
        code: 1,
        writes,
        ..case(name, bin, args, files, want)
    }
}

/// Paths and settings used by the cases (beside the fixtures every case folder has:
/// line.json, plan.json, m.xml, a model copy).
pub(super) const ARRAY_PATH: &str = r#"[[0.25, 0.0], 0, [{"line": 0.1}]]"#;
pub(super) const NESTED_ARRAY: &str = r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{"line": 0.01}, {"arc": [0.005, 90]}]}"#;
pub(super) const NEG_LINE: &str =
    r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{"line": -0.01}]}"#;
pub(super) const ZERO_R: &str = r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{"line": 0.01}, {"arc": {"radius": 0, "angle_deg": 90}}]}"#;
pub(super) const BIG_ANGLE: &str = r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{"arc": {"radius": 0.01, "angle_deg": 400}}]}"#;
pub(super) const UNKNOWN: &str =
    r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{"line": 0.1}], "speed": 1}"#;
pub(super) const HUGE_HEADING: &str =
    r#"{"start": [0.25, 0.0], "heading_deg": 1e300, "segments": [{"line": 0.1}]}"#;
pub(super) const TINY: &str =
    r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": [{"line": 1e-9}]}"#;
pub(super) const EMPTY: &str = r#"{"start": [0.25, 0.0], "heading_deg": 0, "segments": []}"#;
pub(super) const FAR_START: &str =
    r#"{"start": [1e300, 0.0], "heading_deg": 0, "segments": [{"line": 0.01}]}"#;
pub(super) const FAR: &str =
    r#"{"start": [0.35, 0.0], "heading_deg": 0, "segments": [{"line": 0.1}]}"#;
pub(super) const AT_BASE: &str =
    r#"{"start": [0.0, 0.0], "heading_deg": 0, "segments": [{"line": 0.01}]}"#;

/// DXF drawings the reader once misread (ASCII, mm): a LINE rising 5 mm, an INSERT of a block
/// with a line, $INSUNITS 999, an ARC ending at 1e300 degrees, a date the dxf crate panics on.
pub(super) const DXF_TILTED: &str = "0\nSECTION\n2\nENTITIES\n0\nLINE\n5\n1A\n8\n0\n10\n250\n20\n0\n30\n0\n11\n250\n21\n-30\n31\n5\n0\nENDSEC\n0\nEOF\n";
pub(super) const DXF_INSERT: &str = "0\nSECTION\n2\nBLOCKS\n0\nBLOCK\n2\nPART\n10\n0\n20\n0\n30\n0\n0\nLINE\n5\n3A\n8\n0\n10\n0\n20\n0\n30\n0\n11\n10\n21\n0\n31\n0\n0\nENDBLK\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n0\nLINE\n5\n1A\n8\n0\n10\n250\n20\n0\n30\n0\n11\n250\n21\n-30\n31\n0\n0\nINSERT\n5\n4D\n8\n0\n2\nPART\n10\n250\n20\n0\n30\n0\n0\nENDSEC\n0\nEOF\n";
pub(super) const DXF_UNITS: &str = "0\nSECTION\n2\nHEADER\n9\n$INSUNITS\n70\n999\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n0\nLINE\n5\n1A\n8\n0\n10\n250\n20\n0\n30\n0\n11\n250\n21\n-30\n31\n0\n0\nENDSEC\n0\nEOF\n";
pub(super) const DXF_ANGLE: &str = "0\nSECTION\n2\nENTITIES\n0\nARC\n5\n2C\n8\n0\n10\n250\n20\n0\n30\n0\n40\n10\n50\n0\n51\n1e300\n0\nENDSEC\n0\nEOF\n";
pub(super) const DXF_PANIC: &str = "0\nSECTION\n2\nENTITIES\n0\nLINE\n5\n1A\n8\n0\n10\n250\n20\n0\n30\n0\n11\n250\n21\n-30\n31\n0\n0\nENDSEC\n0\nSECTION\n2\nOBJECTS\n0\nLAYER_INDEX\n5\n77\n100\nAcDbLayerIndex\n40\n1e300\n0\nENDSEC\n0\nEOF\n";

/// The model copy in every case folder.
pub(super) const M: &str = "m.xml";

mod cad;
mod paths;
mod plans;
mod runs;

/// Every case, by part.
fn catalogue() -> Vec<Case> {
    [paths::cases(), cad::cases(), plans::cases(), runs::cases()]
        .into_iter()
        .flatten()
        .collect()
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
