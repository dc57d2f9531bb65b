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
    let pairs = [
        (m.dof_frictionloss(), copy.dof_frictionloss()),
        (m.dof_damping(), copy.dof_damping()),
    ];
    for (original, scaled) in pairs {
        for (a, b) in original.iter().zip(scaled) {
            assert!(
                (b - 1.2 * a).abs() <= 1e-12 * a.abs().max(1.0),
                "{a} -> {b}"
            );
        }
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
    run_range(&m, &SimArm::planar(&arm), &plan, &config, range).unwrap()
}

#[test]
fn a_range_shrunk_to_the_settings_servo_reproduces_the_nominal_run_at_every_corner() {
    let (m, arm) = common::load();
    let config = HarnessConfig::default();
    let plan = common::frame_optimal_plan();
    let (_, nominal) = fig8(&m, &SimArm::planar(&arm), &plan, &config).unwrap();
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
    // the plan passes at the settings' servo (sim's test of the default) but not over the range
    assert!(
        runs.iter().any(|(_, s)| !s.pass),
        "every servo of the range passed"
    );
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

/// What `sim` of the short plan gave: its run, servo_range.csv's rows (None when not written),
/// report.html's banner class and its servo table's rows.
struct Over {
    run: common::Run,
    rows: Option<Vec<String>>,
    banner: String,
    servos: usize,
}

/// `sim` of the short plan into `run` in a scratch folder holding r.toml with `range` (no
/// `--servo-range` when None).
fn sim_over(range: Option<&str>) -> Over {
    let plan = common::short_plan();
    let dir = tempfile::tempdir().unwrap();
    let model = common::model_path();
    let mut args = vec![
        plan.to_str().unwrap().to_string(),
        "--model".into(),
        model.to_str().unwrap().into(),
        "--out".into(),
        "run".into(),
    ];
    if let Some(text) = range {
        std::fs::write(dir.path().join("r.toml"), text).unwrap();
        args.push("--servo-range=r.toml".into());
    }
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let r = common::run_bin("sim", &a, dir.path());
    let csv = std::fs::read_to_string(dir.path().join("run/servo_range.csv")).ok();
    let page = common::page::read(&dir.path().join("run"));
    Over {
        run: r,
        rows: csv.map(|t| t.lines().skip(1).map(String::from).collect()),
        banner: common::page::class(&page, "#banner"),
        servos: common::page::rows(&page, "servos").len(),
    }
}

/// `o` ran 16 servos and its csv, exit code, verdict line and page banner agree on `pass`.
fn judged_as(o: &Over, pass: bool) {
    let rows = o.rows.as_ref().expect("servo_range.csv written");
    assert_eq!((rows.len(), o.servos), (16, 16), "{rows:?}");
    let all = rows.iter().all(|l| l.ends_with(",true"));
    assert_eq!(all, pass, "{rows:?}");
    assert_eq!(
        o.run.code,
        Some(if pass { 0 } else { 1 }),
        "{}",
        o.run.stderr
    );
    let said = if pass { &o.run.stdout } else { &o.run.stderr };
    assert!(said.contains(" over the servo range"), "{said}");
    let class = if pass { "pass" } else { "fail" };
    assert!(o.banner.contains(class), "{}", o.banner);
}

#[test]
fn sim_with_a_range_writes_its_runs_and_exits_as_they_pass() {
    // the settings' own servo at all 16 corners: the verdict is the settings' run's
    let o = sim_over(Some(
        "gain_scale = [1.0, 1.0]\ncurrent_lag = [2e-4, 2e-4]\nencoder_counts = [131072, 131072]\n\
         friction_scale = [1.0, 1.0]\n",
    ));
    judged_as(&o, true);
    // doubled gains with 2^13 counts fail somewhere: the exit and the page say so
    judged_as(
        &sim_over(Some(
            "gain_scale = [1.0, 2.0]\nencoder_counts = [8192, 131072]\n",
        )),
        false,
    );
    // without the option, no servo_range.csv and no servo table
    let o = sim_over(None);
    assert_eq!(o.run.code, Some(0), "{}", o.run.stderr);
    assert!(o.rows.is_none() && o.servos == 0);
}
