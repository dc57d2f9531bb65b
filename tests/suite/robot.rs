//! An arm with one redundant DOF read from its model (src/multibody/robot.rs) and its redundant
//! on its path (placed.rs) on the KUKA LBR iiwa 14: what the model declares, what is refused,
//! the path followed from the start key, and the work frame.

use crate::common;

use redundant_plan::mujoco::{Data, Model, ObjType};
use redundant_plan::multibody::placed::PlacedRobot;
use redundant_plan::multibody::robot::Robot;
use redundant_plan::path::HandPath;

fn iiwa_text() -> String {
    std::fs::read_to_string(common::root().join("models/iiwa14.xml")).unwrap()
}

/// The iiwa model with `from` replaced by `to` (which must occur), loaded from a temporary file.
fn iiwa_with(from: &str, to: &str) -> Model {
    let text = iiwa_text();
    assert!(text.contains(from), "{from} not in the model");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("iiwa.xml");
    std::fs::write(&path, text.replace(from, to)).unwrap();
    Model::from_xml(&path).unwrap()
}

fn load(name: &str) -> (Model, Robot) {
    let model = Model::from_xml(&common::root().join("models").join(name)).unwrap();
    let robot = Robot::from_model(&model).unwrap();
    (model, robot)
}

#[test]
fn both_arms_declare_what_the_planner_needs() {
    let (_, arm3) = load("arm3.xml");
    assert_eq!((arm3.task.name(), arm3.task.rows()), ("planar", 2));
    assert_eq!(arm3.sigma, vec![1.0; 3]);
    assert_eq!(arm3.start, None);
    let (_, iiwa) = load("iiwa14.xml");
    assert_eq!(
        (iiwa.chain.dof(), iiwa.task.name(), iiwa.task.rows()),
        (7, "pose", 6)
    );
    assert_eq!(
        iiwa.torque_limit,
        vec![320.0, 320.0, 176.0, 176.0, 110.0, 40.0, 40.0]
    );
    assert_eq!(iiwa.coulomb[0], 6.40);
    // Sigma . U at the start is well away from zero: Rx = q3 follows the self-motion
    let start = iiwa.start.clone().unwrap();
    let sigma_u = iiwa.null_space_at(&start).unwrap().u[2];
    eprintln!("Sigma . U at the start: {sigma_u:.4}");
    assert!(sigma_u > 0.3, "Sigma . U = {sigma_u}");
}

#[test]
fn models_without_one_redundant_dof_or_with_singular_sigma_are_refused() {
    let planar = iiwa_with(r#"data="pose""#, r#"data="planar""#);
    let e = Robot::from_model(&planar).unwrap_err().to_string();
    assert!(e.contains("2 coordinates and the arm 7 joints"), "{e}");
    // at the start (q1 = q3 = q5 = q7 = 0, the arm in a vertical plane) the self-motion turns
    // the odd joints only: Sigma = q2 does not follow it
    let q2 = iiwa_with(r#"data="0 0 1 0 0 0 0""#, r#"data="0 1 0 0 0 0 0""#);
    let e = Robot::from_model(&q2).unwrap_err().to_string();
    assert!(e.contains("[J; Sigma] is singular"), "{e}");
    let no_start = iiwa_with(r#"<key name="start""#, r#"<key name="other""#);
    let e = Robot::from_model(&no_start).unwrap_err().to_string();
    assert!(e.contains("key start"), "{e}");
    let short = iiwa_with(r#"data="0 0 1 0 0 0 0""#, r#"data="0 0 1""#);
    let e = Robot::from_model(&short).unwrap_err().to_string();
    assert!(e.contains("numeric sigma") && e.contains("needs 7"), "{e}");
}

fn iiwa_path(frame_origin: &str) -> HandPath {
    let text = std::fs::read_to_string(common::root().join("paths/iiwa_frame.json")).unwrap();
    let from = r#""origin": [0.55, 0.0, 0.25]"#;
    assert!(text.contains(from));
    HandPath::from_json(&text.replace(from, frame_origin), "iiwa path").unwrap()
}

#[test]
fn iiwa14_follows_its_path_from_the_start_key() {
    let (model, robot) = load("iiwa14.xml");
    let path = iiwa_path(r#""origin": [0.55, 0.0, 0.25]"#);
    let placed = PlacedRobot::new(&robot, path.spec.frame);
    let followed = placed.follow(&path, 1e-3).unwrap();
    assert_eq!(followed.q.len(), 624);
    // the closed form (a spherical-revolute-spherical arm, Rx = q3) starts Newton at the solution
    assert_eq!(followed.most_iterations, 0);
    let site = model.name2id(ObjType::Site, "hand").unwrap();
    let mut data = Data::new(&model);
    let mut worst_step = 0.0f64;
    for (i, (s, q)) in followed.s.iter().zip(&followed.q).enumerate() {
        // MuJoCo puts the nozzle tip on the path, pointing down
        data.qpos_mut().copy_from_slice(q);
        data.forward().unwrap();
        let tip = nalgebra::Vector3::from(data.site_xpos(site).unwrap());
        let want = placed.target(&path.point(*s).f);
        assert!(
            (tip - want).norm() < 1e-9,
            "tip {tip} off {want} at s = {s}"
        );
        let axis_z = data.site_xmat(site).unwrap()[8];
        assert!((axis_z + 1.0).abs() < 1e-9, "nozzle z . world z = {axis_z}");
        // Rx = q3 held, and the branch kept: no jumps between points 1 mm apart
        assert!((q[2] - robot.start.as_ref().unwrap()[2]).abs() < 1e-9);
        if i > 0 {
            let d = q
                .iter()
                .zip(&followed.q[i - 1])
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            worst_step = worst_step.max(d);
        }
    }
    assert!(worst_step < 0.01, "a joint moved {worst_step} rad in 1 mm");
}

#[test]
fn a_path_out_of_the_iiwas_reach_is_refused_with_its_point() {
    let (_, robot) = load("iiwa14.xml");
    let path = iiwa_path(r#""origin": [1.2, 0.0, 0.25]"#);
    let e = PlacedRobot::new(&robot, path.spec.frame)
        .follow(&path, 1e-3)
        .unwrap_err()
        .to_string();
    assert!(e.contains("out of reach") && e.contains("start key"), "{e}");
}

#[test]
fn plan_table2_judges_its_folder_on_the_iiwa_and_info_follows_it() {
    let root = common::root();
    // --table2 takes the iiwa (its three methods are tested in tests/spatial.rs): its folder is
    // judged before anything is planned, here a file where the table's folder would be
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("taken"), "not ours").unwrap();
    let o = dir.path().join("taken/plan.json");
    let run = common::run_bin(
        "plan",
        &[
            "paths/iiwa_frame.json",
            "--table2",
            "-o",
            o.to_str().unwrap(),
        ],
        &root,
    );
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("cannot create a folder here: it is a regular file"),
        "{}",
        run.stderr
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("taken")).unwrap(),
        "not ours"
    );
    // a destination refused before any planning (a folder)
    let run = common::run_bin("plan", &["paths/iiwa_frame.json", "-o", "paths"], &root);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("it is a folder"), "{}", run.stderr);
    let info = common::run_bin("plan", &["paths/iiwa_frame.json", "--info"], &root);
    assert_eq!(info.code, Some(0), "{}", info.stderr);
    assert!(
        info.stdout
            .contains("followed from the start key by continuity"),
        "{}",
        info.stdout
    );
    assert!(
        info.stdout.contains("7 joints, task pose"),
        "{}",
        info.stdout
    );
}

#[test]
fn work_frames_are_validated() {
    let text = std::fs::read_to_string(common::root().join("paths/iiwa_frame.json")).unwrap();
    let from = r#""rpy_deg": [0.0, 0.0, 0.0]"#;
    for (to, says) in [
        (r#""rpy_deg": [0.0, 0.0, 0.0], "scale": 2"#, "unknown field"),
        (r#""rpy_deg": [0.0, 0.0]"#, "expected an array of length 3"),
    ] {
        let e = HandPath::from_json(&text.replace(from, to), "p")
            .unwrap_err()
            .to_string();
        assert!(e.contains(says), "{e}");
    }
    let e = HandPath::from_json(
        &text
            .replace(r#""frame": {"#, r#""frame": [{"#)
            .replace("0.0]},", "0.0]}],"),
        "p",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("frame"), "{e}");
}

#[test]
fn a_turned_work_frame_places_the_path_and_the_nozzle() {
    use redundant_plan::path::WorkFrame;
    let f = WorkFrame {
        origin: [0.5, 0.1, 0.3],
        rpy_deg: [30.0, -20.0, 45.0],
    };
    let (r, p, y) = (
        30f64.to_radians(),
        (-20f64).to_radians(),
        45f64.to_radians(),
    );
    let rx = nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, r.cos(), -r.sin(), 0.0, r.sin(), r.cos());
    let ry = nalgebra::Matrix3::new(p.cos(), 0.0, p.sin(), 0.0, 1.0, 0.0, -p.sin(), 0.0, p.cos());
    let rz = nalgebra::Matrix3::new(y.cos(), -y.sin(), 0.0, y.sin(), y.cos(), 0.0, 0.0, 0.0, 1.0);
    let want = rz * ry * rx;
    assert!((f.rotation() - want).norm() < 1e-12);
    let placed = f.place(&nalgebra::Vector2::new(0.02, -0.01));
    let expect =
        nalgebra::Vector3::new(0.5, 0.1, 0.3) + want * nalgebra::Vector3::new(0.02, -0.01, 0.0);
    assert!((placed - expect).norm() < 1e-12);
    // the nozzle into the plane, its x along the projection of the one given
    let hand = f.hand_rotation(&nalgebra::Vector3::new(1.0, 0.0, 0.0));
    assert!((hand.column(2) + want.column(2)).norm() < 1e-12);
    assert!(hand.column(0).dot(&want.column(2)).abs() < 1e-12);
    assert!((hand.determinant() - 1.0).abs() < 1e-12);
    // and the iiwa follows its path on a plane tilted by 10 degrees, the nozzle perpendicular
    let (_, robot) = load("iiwa14.xml");
    let text = std::fs::read_to_string(common::root().join("paths/iiwa_frame.json")).unwrap();
    let tilted = text.replace(
        r#""rpy_deg": [0.0, 0.0, 0.0]"#,
        r#""rpy_deg": [0.0, 10.0, 0.0]"#,
    );
    assert_ne!(tilted, text);
    let path = HandPath::from_json(&tilted, "tilted").unwrap();
    let placed = PlacedRobot::new(&robot, path.spec.frame);
    let followed = placed.follow(&path, 2e-3).unwrap();
    let last = followed.q.last().unwrap();
    let hand = robot.chain.hand_frame(&robot.chain.placement(last));
    let normal = path.spec.frame.unwrap().rotation().column(2).into_owned();
    assert!((hand.rot.column(2) + normal).norm() < 1e-9);
}

#[test]
fn sets_and_convergence_run_on_the_iiwa() {
    let root = common::root();
    let dir = tempfile::tempdir().unwrap();
    // a corner of the iiwa's path (20 mm line, 10 mm arc, 20 mm line), its model named as the
    // shipped path names it (relative to the working folder)
    let path = dir.path().join("corner.json");
    std::fs::write(&path, common::iiwa_corner(0.02)).unwrap();
    let out = dir.path().join("plan.json");
    let args = [
        path.to_str().unwrap(),
        "--bins",
        "8",
        "--ramp-acceleration",
        "8",
        "--sets",
        "--convergence",
        "-o",
        out.to_str().unwrap(),
        "--quiet",
    ];
    // the sets' files are judged before planning: a folder where one goes stops the run
    std::fs::create_dir(dir.path().join("viability.csv")).unwrap();
    let run = common::run_bin("plan", &args, &root);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("viability.csv"), "{}", run.stderr);
    assert!(
        !out.exists(),
        "planned although the sets could not be written"
    );
    std::fs::remove_dir(dir.path().join("viability.csv")).unwrap();
    let run = common::run_bin("plan", &args, &root);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    // "convergence: V8 m/s at 8 bins, V16 m/s at 16 bins (...)": the corner's speed is set by
    // the velocity limits, so the finer grid plans the same within its resolution
    let line = run
        .stdout
        .lines()
        .find(|l| l.starts_with("convergence:"))
        .unwrap_or_else(|| panic!("no convergence line: {}", run.stdout));
    let speeds: Vec<f64> = line
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    assert!(
        line.contains("at 8 bins") && line.contains("at 16 bins") && speeds.len() >= 3,
        "{line}"
    );
    assert!(
        speeds[0] > 0.3 && (speeds[0] - speeds[2]).abs() <= 2e-3,
        "{line}"
    );
    // the plan rides inside the viable interval at its own (Rx, Rv) on the path, and the
    // other branch, which a chain arm does not follow, holds nothing
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let mut rows = csv::Reader::from_path(dir.path().join("viability.csv")).unwrap();
    let mut n = 0;
    for row in rows.records() {
        let row = row.unwrap();
        let x: Vec<f64> = row.iter().map(|v| v.parse().unwrap()).collect();
        let (positive, negative, lo, hi, rv) = (x[1], x[2], x[3], x[4], x[5]);
        assert!(positive > 0.0 && negative == 0.0, "{row:?}");
        assert!(lo - 1e-9 <= rv && rv <= hi + 1e-9, "{row:?}");
        n += 1;
    }
    let samples = plan["rv"].as_array().unwrap().len();
    assert!(
        n > samples / 2 && n <= samples,
        "{n} rows for {samples} samples"
    );
    assert!(dir.path().join("viability.svg").is_file());
}

#[test]
fn a_chain_of_more_joints_than_a_placement_holds_is_refused() {
    // nine hinges in a row, each link a capsule 0.1 m long
    let mut bodies = String::new();
    for i in 0..9 {
        bodies += &format!(
            r#"<body name="l{i}" pos="0.1 0 0"><joint name="j{i}" axis="0 0 1"/><geom type="capsule" fromto="0 0 0 0.1 0 0" size="0.01"/>"#
        );
    }
    bodies += r#"<site name="hand" pos="0.1 0 0"/>"#;
    bodies += &"</body>".repeat(9);
    let xml = format!(r#"<mujoco><worldbody>{bodies}</worldbody></mujoco>"#);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("nine.xml");
    std::fs::write(&path, xml).unwrap();
    let model = Model::from_xml(&path).unwrap();
    let e = Robot::from_model(&model).unwrap_err().to_string();
    assert!(e.contains("9 joints: a chain has at most 8"), "{e}");
}
