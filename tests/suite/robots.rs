//! Arms beyond the Table I and iiwa ones through the one chain planner: the UR5e with a bent,
//! symmetric nozzle (6 joints, the `axis` task, m = 5) planned at the command line's defaults,
//! checked by MuJoCo and simulated through the gate; a 4-joint planar arm whose task (hand
//! position and angle in the plane, m = 3) is written here, beside the three the models name;
//! and models with two redundant DOF or none refused by name.

use crate::common;

use redundant_plan::mujoco::Model;
use redundant_plan::multibody::robot::Robot;
use redundant_plan::multibody::task::Task;
use redundant_plan::multibody::{M3, V3};
use redundant_plan::path::HandPath;
use redundant_plan::planner::{Method, PlannerConfig, Quiet};
use redundant_plan::robot::chain::checked_plan_chain;
use redundant_plan::sim::arm::SimArm;
use redundant_plan::sim::config::HarnessConfig;
use redundant_plan::sim::scenario::fig8;
use std::path::Path;
use std::sync::Arc;

#[test]
fn the_ur5e_plans_at_the_defaults_passes_the_check_and_the_gate() {
    let root = common::root();
    let file = root.join("models/ur5e.xml");
    let model = Model::from_xml(&file).unwrap();
    let robot = Robot::from_model(&model).unwrap();
    assert_eq!(
        (robot.chain.dof(), robot.task.name(), robot.task.rows()),
        (6, "axis", 5)
    );
    let path = HandPath::from_file(&root.join("paths/ur5e_frame.json")).unwrap();
    // the command line's defaults: optimal, 64 bins, margin 0.1
    let config = PlannerConfig {
        method: Method::Optimal,
        ..PlannerConfig::default()
    };
    assert_eq!(config.bins, 64);
    let (plan, report) = checked_plan_chain(&robot, &path, &config, &file, &Quiet).unwrap();
    assert_eq!(plan.joints(), 6);
    assert!(
        report.path_deviation_m < 1e-9 && report.orientation_error_rad.is_some_and(|e| e < 1e-9),
        "{report:?}"
    );
    assert!(report.tau_error < 1e-8, "{report:?}");
    // torque-bound: a joint at its planning limit (the check refuses anything above)
    let peak = report.torque_ratio.iter().fold(0.0f64, |m, r| m.max(*r));
    assert!(peak > 0.99, "{report:?}");
    // the nozzle turns about its own axis along the path (what the spare DOF buys): Rx = q6
    let (lo, hi) = plan
        .rx
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi - lo > 0.05, "Rx spans {lo}..{hi} rad");
    let arm = SimArm::from_model(&model, path.spec.frame).unwrap();
    let (_, summary) = fig8(&model, &arm, &plan, &HarnessConfig::default()).unwrap();
    assert!(
        summary.pass && summary.failure.is_none(),
        "{:?}",
        summary.failure
    );
    let peak = summary
        .joints
        .iter()
        .map(|j| j.peak_torque_ratio)
        .fold(0.0, f64::max);
    assert!(peak <= 1.0 && peak > 0.5, "peak {peak}");
}

/// Hand x, y and its angle about the base's z in the plane (m = 3), held at `phi` (rad).
#[derive(Debug)]
struct PlanarAngle {
    phi: f64,
}

/// The hand's angle in the base plane: its x axis's direction, rad.
fn angle_of(rot: &M3) -> f64 {
    rot[(1, 0)].atan2(rot[(0, 0)])
}

impl Task for PlanarAngle {
    fn name(&self) -> &'static str {
        "planar-angle"
    }
    fn rows(&self) -> usize {
        3
    }
    fn pick(&self, linear: &V3, angular: &V3) -> [f64; 6] {
        [linear.x, linear.y, angular.z, 0.0, 0.0, 0.0]
    }
    fn turn_to_held(&self, rot: &M3) -> V3 {
        let d = self.phi - angle_of(rot);
        // wrapped into (-pi, pi]
        V3::new(0.0, 0.0, d.sin().atan2(d.cos()))
    }
    fn held_at(&self, rot: &M3) -> Arc<dyn Task> {
        Arc::new(PlanarAngle { phi: angle_of(rot) })
    }
}

/// A horizontal 4R arm (links 0.25, 0.25, 0.2, 0.1 m), written for the test.
const ARM4: &str = r#"<mujoco model="arm4">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.0001" gravity="0 0 -9.81"><flag contact="disable"/></option>
  <default><joint type="hinge" axis="0 0 1" frictionloss="0.05" damping="0.01"/></default>
  <custom>
    <numeric name="torque_limit" data="20 10 4 1"/>
    <numeric name="velocity_limit" data="4 4 4 4"/>
    <numeric name="sigma" data="1 0 0 0"/>
  </custom>
  <worldbody>
    <body name="l1">
      <joint name="j1"/><inertial pos="0.125 0 0" mass="2" diaginertia="0.001 0.011 0.011"/>
      <body name="l2" pos="0.25 0 0">
        <joint name="j2"/><inertial pos="0.125 0 0" mass="1.5" diaginertia="0.001 0.008 0.008"/>
        <body name="l3" pos="0.25 0 0">
          <joint name="j3"/><inertial pos="0.1 0 0" mass="1" diaginertia="0.0005 0.0035 0.0035"/>
          <body name="l4" pos="0.2 0 0">
            <joint name="j4"/><inertial pos="0.05 0 0" mass="0.3" diaginertia="0.0001 0.0003 0.0003"/>
            <site name="hand" pos="0.1 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <keyframe><key name="start" qpos="0.5 -1.0 0.9 -0.4"/></keyframe>
</mujoco>"#;

const CORNER: &str = r#"{"start": [0.6, -0.03], "heading_deg": 90.0,
  "segments": [{"line": 0.03}, {"arc": {"radius": 0.01, "angle_deg": 90}}, {"line": 0.03}]}"#;

#[test]
fn a_four_joint_arm_with_a_task_of_its_own_plans_and_passes_the_check() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("arm4.xml");
    std::fs::write(&file, ARM4).unwrap();
    let model = Model::from_xml(&file).unwrap();
    let task: Arc<dyn Task> = Arc::new(PlanarAngle { phi: 0.0 });
    let robot = Robot::with_task(&model, task.clone()).unwrap();
    assert_eq!(robot.chain.dof(), 4);
    let path = HandPath::from_spec(serde_json::from_str(CORNER).unwrap()).unwrap();
    for method in [Method::Optimal, Method::Ra0] {
        let config = common::steep_ramps(PlannerConfig {
            method,
            bins: 16,
            ..PlannerConfig::default()
        });
        let (plan, report) = checked_plan_chain(&robot, &path, &config, &file, &Quiet).unwrap();
        assert_eq!(plan.joints(), 4);
        assert!(plan.hand_speed > 0.05, "{}", plan.hand_speed);
        // the hand's angle held: the check judges the task's third row
        assert!(
            report.orientation_error_rad.is_some_and(|e| e < 1e-9),
            "{report:?}"
        );
        let phi0 = plan.q[0].iter().sum::<f64>();
        for q in &plan.q {
            assert!((q.iter().sum::<f64>() - phi0).abs() < 1e-9);
        }
    }
    // the same model without the test's task: a planar task (m = 2) leaves two redundant DOF
    let e = Robot::from_model(&model).unwrap_err().to_string();
    assert!(e.contains("missing: declare planar, pose or axis"), "{e}");
}

/// `plan` on `model` (a shipped model with its task replaced by `task`): exit 2, one error
/// line naming the redundancy, nothing written.
fn refused(model: &str, task: &str) {
    let root = common::root();
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root.join(model)).unwrap();
    let old = text
        .lines()
        .find(|l| l.contains(r#"<text name="task""#))
        .unwrap();
    let bent = text.replace(old, &format!(r#"    <text name="task" data="{task}"/>"#));
    let file = dir.path().join(Path::new(model).file_name().unwrap());
    std::fs::write(&file, bent).unwrap();
    let out_file = dir.path().join("plan.json");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_plan"))
        .args(["--model", file.to_str().unwrap(), "--quiet", "-o"])
        .arg(&out_file)
        .arg(root.join(if model.contains("ur5e") {
            "paths/ur5e_frame.json"
        } else {
            "paths/iiwa_frame.json"
        }))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(
        lines[0].contains("exactly one redundant degree of freedom"),
        "{err}"
    );
    assert!(!out_file.exists());
}

#[test]
fn arms_with_two_redundant_dof_or_none_are_refused_by_name() {
    // the UR5e holding its whole pose: 6 coordinates for 6 joints, none left over
    refused("models/ur5e.xml", "pose");
    // the iiwa holding only its nozzle's axis: 5 coordinates for 7 joints, two left over
    refused("models/iiwa14.xml", "axis");
}

/// The UR5e of `models/ur5e.xml` and of `models/ur5e.urdf` with its sidecar.
fn both_ur5e() -> [(Model, Robot); 2] {
    ["models/ur5e.xml", "models/ur5e.urdf"].map(|f| {
        let model = Model::from_xml(&common::root().join(f)).unwrap();
        let robot = Robot::from_model(&model).unwrap();
        (model, robot)
    })
}

#[test]
fn the_ur5e_as_a_urdf_with_its_sidecar_is_the_same_arm() {
    let [(mjcf, a), (urdf, b)] = both_ur5e();
    assert_eq!(
        (a.task.name(), &a.sigma, &a.start),
        (b.task.name(), &b.sigma, &b.start)
    );
    assert_eq!(a.torque_limit, b.torque_limit);
    assert_eq!(a.velocity_limit, b.velocity_limit);
    assert_eq!((&a.coulomb, &a.viscous), (&b.coulomb, &b.viscous));
    assert_eq!(mjcf.timestep(), urdf.timestep());
    let peaks = |m: &Model| redundant_plan::arm::actuator_peaks(m, 6).unwrap();
    assert_eq!(peaks(&mjcf), peaks(&urdf));
    let mut rng = common::Rng::new(5);
    for _ in 0..50 {
        let q: Vec<f64> = (0..6).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let qd: Vec<f64> = (0..6).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let qdd: Vec<f64> = (0..6).map(|_| rng.uniform(-5.0, 5.0)).collect();
        let (pa, pb) = (a.chain.placement(&q), b.chain.placement(&q));
        let (ha, hb) = (a.chain.hand_frame(&pa), b.chain.hand_frame(&pb));
        assert!((ha.pos - hb.pos).norm() < 1e-9, "{} vs {}", ha.pos, hb.pos);
        assert!((ha.rot.column(2) - hb.rot.column(2)).norm() < 1e-9);
        let (ta, tb) = (
            a.chain.inverse_dynamics(&q, &qd, &qdd),
            b.chain.inverse_dynamics(&q, &qd, &qdd),
        );
        // measured: up to 1e-8 relative (MuJoCo diagonalises the URDF's full nozzle inertia
        // itself, and the body turns are written as roll/pitch/yaw)
        assert!(
            (&ta - &tb).norm() < 1e-6 * (1.0 + ta.norm()),
            "{ta} vs {tb}"
        );
    }
}

#[test]
fn the_ur5e_urdf_plans_the_speed_of_its_mjcf_and_needs_its_sidecar() {
    let root = common::root();
    // a corner of the shipped frame, 16 bins: both files plan it at one speed
    let spec = r#"{"model": "models/ur5e.xml", "frame": {"origin": [0.45, 0.0, 0.2], "rpy_deg": [0, 0, 0]},
        "start": [0.07, -0.06], "heading_deg": 0.0,
        "segments": [{"line": 0.02}, {"arc": {"radius": 0.01, "angle_deg": 90}}, {"line": 0.02}]}"#;
    let path = HandPath::from_json(spec, "corner").unwrap();
    let config = common::steep_ramps(PlannerConfig {
        method: Method::Optimal,
        bins: 16,
        ..PlannerConfig::default()
    });
    let speeds: Vec<f64> = both_ur5e()
        .iter()
        .zip(["models/ur5e.xml", "models/ur5e.urdf"])
        .map(|((_, robot), f)| {
            let (plan, _) =
                checked_plan_chain(robot, &path, &config, &root.join(f), &Quiet).unwrap();
            plan.hand_speed
        })
        .collect();
    assert_eq!(speeds[0], speeds[1], "{speeds:?}");
    // without its sidecar: refused naming the file looked for, exit 2, nothing written
    let dir = tempfile::tempdir().unwrap();
    let lone = dir.path().join("ur5e.urdf");
    std::fs::copy(root.join("models/ur5e.urdf"), &lone).unwrap();
    let out_file = dir.path().join("plan.json");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_plan"))
        .arg(root.join("paths/ur5e_frame.json"))
        .args(["--quiet", "--model"])
        .arg(&lone)
        .arg("-o")
        .arg(&out_file)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("a URDF needs its sidecar") && err.contains("ur5e.urdf.toml"),
        "{err}"
    );
    assert!(!out_file.exists());
}
