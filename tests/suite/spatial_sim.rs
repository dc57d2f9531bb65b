//! The harness on the KUKA iiwa (7 joints, a pose task): the hand as the harness measures it
//! agrees with MuJoCo's site; the shipped path's default plan passes the torque gate at the
//! default margin with the hand on the path and its torques do not chatter; the gate fails when the servo gains make the loop chatter; an arm
//! without servo gains is refused by name; the results folder has n joints' columns.

use crate::common;

use common::Rng;
use redundant_plan::mujoco::{Data, Model, ObjType};
use redundant_plan::path::HandPath;
use redundant_plan::plan::Plan;
use redundant_plan::planner::{Method, PlannerConfig, Quiet};
use redundant_plan::robot::chain::checked_plan_chain;
use redundant_plan::sim::arm::SimArm;
use redundant_plan::sim::config::HarnessConfig;
use redundant_plan::sim::scenario::fig8;
use std::sync::OnceLock;

fn setup() -> (Model, SimArm, HandPath) {
    let root = common::root();
    let model = Model::from_xml(&root.join("models/iiwa14.xml")).unwrap();
    let path = HandPath::from_file(&root.join("paths/iiwa_frame.json")).unwrap();
    let arm = SimArm::from_model(&model, path.spec.frame).unwrap();
    (model, arm, path)
}

/// The shipped iiwa path planned as `plan paths/iiwa_frame.json` plans it: optimal at the
/// defaults (64 bins, margin 0.1).
fn default_plan() -> &'static Plan {
    static P: OnceLock<Plan> = OnceLock::new();
    P.get_or_init(|| {
        let root = common::root();
        let model = Model::from_xml(&root.join("models/iiwa14.xml")).unwrap();
        let robot = redundant_plan::multibody::robot::Robot::from_model(&model).unwrap();
        let path = HandPath::from_file(&root.join("paths/iiwa_frame.json")).unwrap();
        // the command line's default method (the library's is the paper's own)
        let config = PlannerConfig {
            method: Method::Optimal,
            ..PlannerConfig::default()
        };
        let file = root.join("models/iiwa14.xml");
        checked_plan_chain(&robot, &path, &config, &file, &Quiet)
            .unwrap()
            .0
    })
}

#[test]
fn the_hand_the_harness_measures_is_mujocos_site_in_the_work_frame() {
    let (model, arm, path) = setup();
    let frame = path.spec.frame.unwrap();
    let (rot, origin) = (frame.rotation(), nalgebra::Vector3::from(frame.origin));
    let site = model.name2id(ObjType::Site, "hand").unwrap();
    let mut data = Data::new(&model);
    let mut rng = Rng::new(7);
    for _ in 0..200 {
        let q: Vec<f64> = (0..7).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let qd: Vec<f64> = (0..7).map(|_| rng.uniform(-1.0, 1.0)).collect();
        data.qpos_mut().copy_from_slice(&q);
        data.forward().unwrap();
        let x = nalgebra::Vector3::from(data.site_xpos(site).unwrap());
        let want = rot.transpose() * (x - origin);
        assert!((arm.hand(&q) - want).norm() < 1e-12, "{q:?}");
        let (jp, _) = data.site_jacobian(site).unwrap();
        let speed = (jp * nalgebra::DVector::from_column_slice(&qd)).norm();
        assert!((arm.hand_speed(&q, &qd) - speed).abs() < 1e-12 * speed.max(1.0));
    }
    assert_eq!(arm.joints(), 7);
    // the motors peak above the planning limit: the gate is not met by clipping
    assert!((0..7).all(|j| arm.peak_torque[j] > arm.torque_limit[j]));
}

#[test]
fn the_iiwa_path_plan_passes_the_gate_at_the_default_margin_with_the_hand_on_the_path() {
    let (model, arm, _) = setup();
    let plan = default_plan();
    let (out, s) = fig8(&model, &arm, plan, &HarnessConfig::default()).unwrap();
    assert!(s.pass, "{:?}", s.failure);
    assert_eq!(s.joints.len(), 7);
    // measured 0.356 tau_lim at 0.3305 m/s (ra0 at the same speed 0.24; the roomiest motion
    // through the same sets, whose Ra switched between its extremes, failed at 1.067); the
    // issue's target, ra0's peak + 0.1 tau_lim, is not met by 0.016
    let peak = s
        .joints
        .iter()
        .map(|j| j.peak_torque_ratio)
        .fold(0.0, f64::max);
    assert!(peak < 0.5, "peak {peak} of tau_lim");
    // Ra held where the sets allow: the planned torque changes by at most 0.107 tau_lim between
    // two samples away from the hand's acceleration jumps, 0.181 at them (measured; 1.795 for
    // the roomiest motion)
    let file = common::root().join("models/iiwa14.xml");
    let steps = redundant_plan::plan::check::check(plan, &file, None)
        .unwrap()
        .torque_steps
        .unwrap();
    assert!(steps.away.unwrap().ratio < 0.2, "{steps:?}");
    // measured 0.25 mm and 0.45 % RMS at 0.3305 m/s (kp = 200 M_jj)
    assert!(s.max_hand_deviation_mm < 0.5, "{}", s.max_hand_deviation_mm);
    assert!(
        s.hand_speed_error_rms_pct < 1.0,
        "{}",
        s.hand_speed_error_rms_pct
    );
    // the gains the model declares are the ones run and echoed
    let (kp, ki) = arm.servo_gains.clone().unwrap();
    assert_eq!(s.config.velocity_kp, Some(kp));
    assert_eq!(s.config.velocity_ki, Some(ki));
    assert_eq!(out.peak_torque.len(), 7);
    // the results folder: 7 joints' columns, the hand in the work frame with z
    let dir = std::env::temp_dir().join(format!("rp-iiwa-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    redundant_plan::report::simfiles::write_fig8(&dir, (&arm, plan), &out, &s, (&[], &[])).unwrap();
    let fig8_csv = std::fs::read_to_string(dir.join("fig8.csv")).unwrap();
    assert!(fig8_csv.lines().next().unwrap().contains("tau7_Nm"));
    let hand = std::fs::read_to_string(dir.join("hand.csv")).unwrap();
    let header = hand.lines().next().unwrap();
    assert!(
        header.contains("z_ref_m") && header.contains(",z_m,"),
        "{header}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_gate_fails_when_the_servo_loop_chatters() {
    let (model, arm, _) = setup();
    // five times the model's gains: a 1000 rad/s loop, where joints 2 and 3 chatter
    let (kp, ki) = arm.servo_gains.clone().unwrap();
    let loud = HarnessConfig {
        velocity_kp: Some(kp.iter().map(|g| 5.0 * g).collect()),
        velocity_ki: Some(ki.iter().map(|g| 5.0 * g).collect()),
        ..HarnessConfig::default()
    };
    let (_, s) = fig8(&model, &arm, default_plan(), &loud).unwrap();
    let f = s.failure.expect("a chattering loop must fail the gate");
    assert!(!s.pass && f.torque_nm > arm.torque_limit[f.joint - 1]);
}

#[test]
fn an_arm_without_servo_gains_or_with_the_wrong_count_is_refused() {
    let (model, mut arm, _) = setup();
    let short = HarnessConfig {
        velocity_kp: Some(vec![1.0; 3]),
        ..HarnessConfig::default()
    };
    let e = fig8(&model, &arm, default_plan(), &short).unwrap_err();
    assert!(
        e.to_string()
            .contains("velocity_kp: expected 7 values, got 3"),
        "{e}"
    );
    arm.servo_gains = None;
    let e = HarnessConfig::default().for_arm(&arm).unwrap_err();
    assert!(
        matches!(e, redundant_plan::Error::ServoGainsMissing { joints: 7 }),
        "{e}"
    );
}

#[test]
fn sim_runs_an_iiwa_plan_and_fig6_from_the_command_line() {
    let root = common::root();
    let dir = std::env::temp_dir().join(format!("rp-iiwa-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plan_file = dir.join("iiwa.json");
    std::fs::write(&plan_file, default_plan().to_json().unwrap()).unwrap();
    let model = root.join("models/iiwa14.xml");
    let (p, m, out) = (
        plan_file.to_str().unwrap(),
        model.to_str().unwrap(),
        dir.join("run"),
    );
    let r = common::run_bin(
        "sim",
        &[p, "--model", m, "--out", out.to_str().unwrap()],
        &dir,
    );
    assert_eq!(r.code, Some(0), "{}{}", r.stdout, r.stderr);
    assert!(
        r.stdout.contains("joint 7: peak |tau|/tau_lim"),
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("PASS"), "{}", r.stdout);
    assert!(out.join("report.html").is_file() && out.join("fig8.svg").is_file());
    let r = common::run_bin("sim", &["--scenario", "fig6", "--model", m], &dir);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let peaks = r
        .stdout
        .split("peak |tau|/tau_lim ")
        .nth(1)
        .unwrap_or_default();
    assert_eq!(peaks.split(" / ").count(), 7, "{}", r.stdout);
    assert!(dir.join("results/fig6/fig6.svg").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn fig6_on_the_iiwa_swings_the_elbow_with_the_hand_still() {
    use redundant_plan::sim::scenario::{fig6, Fig6Scenario};
    use redundant_plan::sim::self_motion::SelfMotionConfig;
    let (model, _, _) = setup();
    let robot = redundant_plan::multibody::robot::Robot::from_model(&model).unwrap();
    let scenario = Fig6Scenario::Chain(SelfMotionConfig::default());
    let (reference, out, _, s) = fig6(&model, &scenario, &HarnessConfig::default()).unwrap();
    // the Table I arm's scenario (a hand point in its plane) is refused on another arm
    let planar = Fig6Scenario::Planar(redundant_plan::sim::scenario::Fig6Config::default());
    let e = fig6(&model, &planar, &HarnessConfig::default()).unwrap_err();
    assert!(e.to_string().contains("the Table I arm's fig6"), "{e}");
    // the hand where the start key puts it, by MuJoCo's site: exactly in the reference, within
    // 0.2 mm in the simulated run (the servos close their loops on 2^17-count encoders: one
    // count, 4.8e-5 rad, moves the nozzle by up to 0.05 mm, and which count a joint settles on
    // turns on round-off in the references: measured 0.13 mm with the fixed-size kinematics,
    // under 0.1 mm before, its Rx, Rv and Ra references equal to 1e-16)
    let site = model.name2id(ObjType::Site, "hand").unwrap();
    let mut data = Data::new(&model);
    let mut hand = |q: &[f64]| {
        data.qpos_mut().copy_from_slice(q);
        data.forward().unwrap();
        nalgebra::Vector3::from(data.site_xpos(site).unwrap())
    };
    let key = hand(robot.start.as_ref().unwrap());
    let worst = |qs: &[Vec<f64>], hand: &mut dyn FnMut(&[f64]) -> nalgebra::Vector3<f64>| {
        qs.iter()
            .map(|q| (hand(q) - key).norm())
            .fold(0.0, f64::max)
    };
    let still = worst(&reference.joints.q, &mut hand);
    assert!(still < 1e-9, "reference hand moved {still} m");
    let run = worst(&out.record.q, &mut hand);
    assert!(run < 2e-4, "simulated hand moved {run} m");
    // the elbow swings: Rx moves by more than 0.05 rad (measured 0.083)
    let swing = reference
        .rx
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
        - reference.rx.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(swing > 0.05, "{swing}");
    // estimates from the encoders: measured 0.0003 / 0.004 / 0.146 of each range
    assert!(
        s.rx_rms_rel < 0.01 && s.rv_rms_rel < 0.02 && s.ra_rms_rel < 0.3,
        "{s:?}"
    );
    assert!(s.pass && s.peak_torque_ratio.len() == 7, "{s:?}");
}

#[test]
fn sim_without_a_plan_plans_the_first_path_made_for_the_model_or_refuses_by_name() {
    let root = common::root();
    // a Table I path first by name, then a corner of the iiwa's path (20 mm, a 10 mm arc, 20 mm)
    let frame = std::fs::read_to_string(root.join("paths/frame.json")).unwrap();
    let dir = common::scratch(&[
        ("a_frame.json", frame),
        ("b_corner.json", common::iiwa_corner(0.02)),
    ]);
    let work = dir.path();
    std::fs::copy(
        root.join("models/iiwa14.xml"),
        work.join("models/other.xml"),
    )
    .unwrap();
    // an arm no path is made for: refused by name before anything is written
    let before = common::snapshot(work);
    let run = common::run_bin("sim", &["--model", "models/other.xml"], work);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("no JSON path in paths/ is made for models/other.xml"),
        "{}",
        run.stderr
    );
    assert_eq!(common::snapshot(work), before);
    // the iiwa: its corner planned (optimal), checked, written and simulated
    let run = common::run_bin("sim", &["--model", "models/iiwa14.xml"], work);
    assert_eq!(run.code, Some(0), "{}\n{}", run.stdout, run.stderr);
    assert!(
        run.stderr.contains("planning paths/b_corner.json first"),
        "{}",
        run.stderr
    );
    let plan = Plan::read(&work.join("results/plan.json")).unwrap();
    assert_eq!(plan.joints(), 7);
    assert_eq!(plan.method, "optimal");
    assert!(work.join("results/plan/summary.json").is_file());
}

#[test]
fn validate_methods_tables_every_method_on_the_iiwas_paths_and_skips_the_others() {
    let root = common::root();
    // the Table I arm's default path (skipped: made for another arm) and a corner of the
    // iiwa's, shorter than the other tests' (5 mm, a 10 mm arc, 5 mm): every method and two
    // margin searches plan it
    let frame = std::fs::read_to_string(root.join("paths/frame.json")).unwrap();
    let dir = common::scratch(&[
        ("frame.json", frame),
        ("corner.json", common::iiwa_corner(0.005)),
    ]);
    let work = dir.path();
    let args = [
        "--methods",
        "--model",
        "models/iiwa14.xml",
        "--margins",
        "0.1",
        "0.15",
        "--resolution",
        "0.05",
        // steep ramps: the corner is 26 mm long, the default ramps would be 90 % of its
        // samples
        "--ramp-acceleration",
        "8",
    ];
    let run = common::run_bin("validate", &args, work);
    assert_eq!(run.code, Some(0), "{}\n{}", run.stdout, run.stderr);
    assert!(
        run.stderr.contains("frame.json: made for"),
        "{}",
        run.stderr
    );
    // every row the corner's, planned (no error), at most the pointwise bound within its Rx
    // grid's error (a maximum over Rx every 2 degrees: on this corner optimal's 0.3961 m/s,
    // with either ramps, lies 0.02 % above the bound's 0.3960)
    let mut rows = csv::Reader::from_path(work.join("results/methods.csv")).unwrap();
    let mut methods = Vec::new();
    for row in rows.records() {
        let row = row.unwrap();
        assert_eq!(&row[0], "corner", "{row:?}");
        assert_eq!(&row[4], "", "{row:?}");
        let (speed, ratio): (f64, f64) = (row[2].parse().unwrap(), row[3].parse().unwrap());
        assert!(speed > 0.1 && ratio <= 1.002, "{row:?}");
        methods.push(row[1].to_string());
    }
    let expected = [
        "pointwise bound",
        "proposed",
        "proposed, auto sections",
        "previous",
        "ra0",
        "optimal (viable sets, 64 bins)",
        // the margin the search validated follows, 0.100 or 0.150
        "validated (proposed, margin 0.1",
        "validated (optimal, margin 0.1",
    ];
    assert_eq!(methods.len(), expected.len(), "{methods:?}");
    for (got, want) in methods.iter().zip(expected) {
        let ok = if want.starts_with("validated") {
            got.starts_with(want)
        } else {
            got == want
        };
        assert!(ok, "{got:?} where {want:?} was expected: {methods:?}");
    }
}
