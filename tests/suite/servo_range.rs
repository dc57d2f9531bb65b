//! The verdict over a range of servos: the friction factor reaches MuJoCo's model (and only
//! the copy's), a range shrunk to the settings' own servo reproduces the nominal run at every
//! corner, the default range on the default plan is judged run by run, and the CLI writes
//! servo_range.csv and exits as its verdict says.

use crate::common;
use redundant_plan::sim::arm::SimArm;
use redundant_plan::sim::config::HarnessConfig;
use redundant_plan::sim::scenario::{fig8, Fig8Summary};
use redundant_plan::sim::servo_range::{peak, run_range, worst, Servo, ServoRange};

#[test]
fn a_copied_model_takes_the_friction_factor_and_the_original_keeps_its_own() {
    let (m, _) = common::load();
    let mut copy = m.copied().expect("MuJoCo copies the model");
    copy.scale_friction(1.2);
    for (a, b) in m.dof_frictionloss().iter().zip(copy.dof_frictionloss()) {
        assert!(
            (b - 1.2 * a).abs() <= 1e-12 * a.abs().max(1.0),
            "{a} -> {b}"
        );
    }
    for (a, b) in m.dof_damping().iter().zip(copy.dof_damping()) {
        assert!(
            (b - 1.2 * a).abs() <= 1e-12 * a.abs().max(1.0),
            "{a} -> {b}"
        );
    }
    assert!(
        m.dof_frictionloss().iter().any(|&f| f > 0.0),
        "the arm has friction"
    );
}

/// The default plan run at every servo of `range` with the default settings.
fn runs_of(range: &ServoRange) -> Vec<(Servo, Fig8Summary)> {
    let (m, arm) = common::load();
    let plan = common::frame_optimal_plan();
    let config = HarnessConfig::default();
    run_range(&m, &SimArm::planar(&arm), plan, &config, range).unwrap()
}

#[test]
fn a_range_shrunk_to_the_settings_servo_reproduces_the_nominal_run_at_every_corner() {
    let (m, arm) = common::load();
    let config = HarnessConfig::default();
    let plan = common::frame_optimal_plan();
    let (_, nominal) = fig8(&m, &SimArm::planar(&arm), plan, &config).unwrap();
    let range = ServoRange {
        gain_scale: [1.0, 1.0],
        current_lag: [config.current_lag; 2],
        encoder_counts: [config.encoder_counts; 2],
        friction_scale: [1.0, 1.0],
    };
    let runs = runs_of(&range);
    assert_eq!(runs.len(), 16);
    for (servo, s) in &runs {
        let peaks = |x: &Fig8Summary| {
            x.joints
                .iter()
                .map(|j| j.peak_torque_ratio)
                .collect::<Vec<_>>()
        };
        assert_eq!(peaks(s), peaks(&nominal), "{servo}");
        assert_eq!(s.pass, nominal.pass, "{servo}");
    }
}

#[test]
fn the_default_range_on_the_default_plan_is_judged_run_by_run() {
    // measured at 4865fef: 15 of 16 corners exceed tau_lim; friction x1.2 raises joint 3's peak
    // to 1.08 - 1.12 (its Coulomb friction is a large share of its limit), 2^13 counts with
    // gains x2 joint 1's to 2.37
    let range = ServoRange::default();
    let runs = runs_of(&range);
    let corners = range.corners();
    assert_eq!(runs.iter().map(|r| r.0).collect::<Vec<_>>(), corners);
    // each run's verdict is its own peaks against tau_lim
    for (servo, s) in &runs {
        assert_eq!(s.pass, peak(s).1 <= 1.0, "{servo}: {:?}", s.joints);
    }
    // more friction, all else equal, never lowers the friction-bound joint 3's peak
    for pair in runs.chunks(2) {
        let [(lo, a), (hi, b)] = pair else {
            panic!("corners come in friction pairs")
        };
        assert!(lo.friction_scale < hi.friction_scale);
        assert!(
            b.joints[2].peak_torque_ratio > a.joints[2].peak_torque_ratio,
            "{lo} {:.4} against {hi} {:.4}",
            a.joints[2].peak_torque_ratio,
            b.joints[2].peak_torque_ratio
        );
    }
    let (_, w) = worst(&runs).unwrap();
    assert!(runs.iter().all(|(_, s)| peak(s).1 <= peak(w).1));
}

#[test]
fn sim_with_a_range_writes_its_runs_and_exits_as_they_pass() {
    let plan = common::short_plan();
    let dir = tempfile::tempdir().unwrap();
    let range = dir.path().join("r.toml");
    // the settings' own servo at every corner, and one just like it with 10 % more friction
    std::fs::write(
        &range,
        "gain_scale = [1.0, 1.0]\nfriction_scale = [1.0, 1.1]\n",
    )
    .unwrap();
    let model = common::model_path();
    let args = |out: &str| {
        vec![
            plan.to_str().unwrap().to_string(),
            "--model".into(),
            model.to_str().unwrap().into(),
            "--out".into(),
            out.into(),
            "--servo-range".into(),
            range.to_str().unwrap().into(),
        ]
    };
    let a = args("run");
    let r = common::run_bin(
        "sim",
        &a.iter().map(String::as_str).collect::<Vec<_>>(),
        dir.path(),
    );
    let csv = std::fs::read_to_string(dir.path().join("run/servo_range.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 16, "{csv}");
    let failed = rows.iter().filter(|l| l.ends_with(",false")).count();
    assert_eq!(
        r.code,
        Some(if failed == 0 { 0 } else { 1 }),
        "{}",
        r.stderr
    );
    assert!(r.stdout.contains("servo range: worst peak"), "{}", r.stdout);
}
