//! The files a model is read from (`plan::model_files`): an MJCF's includes (nested, relative
//! to the main file's folder) and asset files (relative to the compiler's meshdir, texturedir
//! or assetdir), a URDF's sidecar; the model's SHA-256 covers them, and `plan` never writes
//! over one of them.

use crate::common;

use common::run_bin;
use redundant_plan::plan::model_files;

/// Exit 2 with one `error:` line holding `want`.
fn refused(r: &common::Run, want: &str) {
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(
        r.stderr.lines().count() == 1 && r.stderr.starts_with("error: "),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains(want), "{want:?} not in {}", r.stderr);
}

#[test]
fn an_mjcf_is_read_from_its_includes_and_assets_as_mujoco_resolves_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir_all(d.join("parts/meshes")).unwrap();
    let main = r#"<mujoco><compiler meshdir="parts/meshes" texturedir="tex"/>
      <include file="parts/a.xml"/><asset><mesh file="m.stl"/>
      <texture name="t" type="cube" fileright="r.png" fileleft="l.png"/></asset></mujoco>"#;
    std::fs::write(d.join("main.xml"), main).unwrap();
    // an include inside an include is relative to the main file's folder too
    std::fs::write(
        d.join("parts/a.xml"),
        r#"<mujoco><include file="parts/b.xml"/></mujoco>"#,
    )
    .unwrap();
    std::fs::write(d.join("parts/b.xml"), "<mujoco/>").unwrap();
    let files = model_files(&d.join("main.xml")).unwrap();
    let want = [
        d.join("main.xml"),
        d.join("parts/a.xml"),
        d.join("parts/b.xml"),
        d.join("parts/meshes/m.stl"),
        d.join("tex/r.png"),
        d.join("tex/l.png"),
    ];
    assert_eq!(files, want);
    // a URDF's model is the URDF and its sidecar
    let urdf = common::root().join("models/ur5e.urdf");
    let files = model_files(&urdf).unwrap();
    assert_eq!(files, [urdf.clone(), urdf.with_extension("urdf.toml")]);
}

/// The Table I model as `dir/m.xml` with its actuators in `dir/actuators.xml` (included), and
/// the short line as `dir/line.json`; the included file's text.
fn with_included_actuators(dir: &std::path::Path) -> String {
    let xml = std::fs::read_to_string(common::model_path()).unwrap();
    let (a, b) = (
        xml.find("<actuator>").unwrap(),
        xml.find("</actuator>").unwrap() + 11,
    );
    let actuators = format!("<mujoco>{}</mujoco>", &xml[a..b]);
    std::fs::write(dir.join("actuators.xml"), &actuators).unwrap();
    let main = format!(
        "{}<include file=\"actuators.xml\"/>{}",
        &xml[..a],
        &xml[b..]
    );
    std::fs::write(dir.join("m.xml"), main).unwrap();
    std::fs::write(dir.join("line.json"), common::LINE_PATH).unwrap();
    actuators
}

#[test]
fn a_plan_made_for_a_model_with_includes_is_another_models_after_an_included_file_changes() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let actuators = with_included_actuators(dir);
    let args = [
        "line.json",
        "--model",
        "m.xml",
        "--method",
        "ra0",
        "-o",
        "p.json",
    ];
    let r = run_bin("plan", &args, dir);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let r = run_bin("plan", &["--check", "p.json"], dir);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    // a stronger motor in the included file: the same top-level file, another model
    let stronger = actuators.replacen(
        "forcerange=\"-2.700 2.700\"",
        "forcerange=\"-2.800 2.800\"",
        1,
    );
    assert_ne!(stronger, actuators);
    std::fs::write(dir.join("actuators.xml"), stronger).unwrap();
    let r = run_bin("plan", &["--check", "p.json", "--model", "m.xml"], dir);
    refused(&r, "the plan was made for another model");
}

#[test]
fn plan_never_writes_over_a_file_its_model_includes() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let actuators = with_included_actuators(d);
    let args = ["line.json", "--model", "m.xml", "-o", "actuators.xml"];
    let r = run_bin("plan", &args, d);
    refused(
        &r,
        "refusing to write over actuators.xml, an input of this run",
    );
    assert_eq!(
        std::fs::read_to_string(d.join("actuators.xml")).unwrap(),
        actuators
    );
}
