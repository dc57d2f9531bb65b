//! The validated speed: the plan found passes the harness gate, and a slightly smaller margin
//! (a faster plan) does not, at the settings' servo and over a range of servos; the margin
//! curve written as curve.csv holds every trial.

use crate::common;

use redundant_plan::path::HandPath;
use redundant_plan::planner::{PlannerConfig, Quiet};
use redundant_plan::sim::config::HarnessConfig;
use redundant_plan::sim::servo_range::{peak, run_range, ServoRange};
use redundant_plan::validate::{validate, Setup, Validated};

/// The margin search on the default path with the default planner and harness.
fn validate_frame(range: [f64; 2], resolution: f64) -> redundant_plan::Result<Validated> {
    validate_frame_over(range, resolution, None)
}

/// [`validate_frame`] with every trial judged over `servos` too.
fn validate_frame_over(
    range: [f64; 2],
    resolution: f64,
    servos: Option<&ServoRange>,
) -> redundant_plan::Result<Validated> {
    let (model, arm) = common::load();
    let arm = redundant_plan::robot::table1::Table1(arm);
    let path = HandPath::from_file(&common::root().join("paths/frame.json")).unwrap();
    let setup = Setup {
        model: &model,
        arm: &arm,
        model_file: &common::model_path(),
        path: &path,
        base: &PlannerConfig::default(),
        harness: &HarnessConfig::default(),
        servos,
        planning: &redundant_plan::Quiet,
    };
    validate(&setup, range, resolution, &|_| {})
}

/// The trial at the nearest margin below the validated one, asserted failed and within
/// `resolution` of it (the bisection ends next to a failing margin).
fn failed_below(v: &Validated, resolution: f64) -> &redundant_plan::validate::Trial {
    let m = v.plan.torque_margin;
    let below = v
        .trials
        .iter()
        .filter(|t| t.margin < m)
        .max_by(|a, b| a.margin.total_cmp(&b.margin))
        .expect("a smaller margin was tried");
    assert!(
        !below.pass && m - below.margin <= resolution + 1e-12,
        "{:?}",
        v.trials
    );
    below
}

#[test]
fn a_plan_validated_over_a_servo_range_passes_at_each_servo_and_a_faster_one_fails_one() {
    // a range the default path can pass (the built-in one it cannot up to margin 0.3: gains
    // x2 with 2^13 counts drive joint 1 to 1.83 tau_lim there); measured with optimal at margin
    // resolution 0.005: 0.2377 m/s at margin 0.1875, peaks over the range up to 0.994; here the
    // library's default method (proposed), as the other tests of this file
    let servos = ServoRange {
        gain_scale: [0.7, 1.4],
        encoder_counts: [1 << 15, 1 << 17],
        friction_scale: [0.9, 1.1],
        ..ServoRange::default()
    };
    let resolution = 0.02;
    let v = validate_frame_over([0.0, 0.3], resolution, Some(&servos)).unwrap();
    let (model, table1) = common::load();
    let arm = redundant_plan::sim::arm::SimArm::planar(&table1);
    let config = HarnessConfig::default();
    // the validated plan again, at every servo of the range
    let runs = run_range(&model, &arm, &v.plan, &config, &servos).unwrap();
    assert!(
        runs.iter().all(|(_, s)| s.pass),
        "{:?}",
        runs.iter().map(|r| peak(&r.1)).collect::<Vec<_>>()
    );
    // the nearest smaller margin tried plans faster and fails at a servo of the range
    let below = failed_below(&v, resolution);
    let mut faster = PlannerConfig::default();
    faster.search.margin = below.margin;
    let path = HandPath::from_file(&common::root().join("paths/frame.json")).unwrap();
    let planned = redundant_plan::robot::table1::plan(&table1, &path, &faster, &Quiet).unwrap();
    let p = planned
        .plan_file(&faster, &common::model_path(), &path)
        .unwrap();
    assert!(
        p.hand_speed > v.plan.hand_speed,
        "{} {}",
        p.hand_speed,
        v.plan.hand_speed
    );
    let runs = run_range(&model, &arm, &p, &config, &servos).unwrap();
    assert!(
        runs.iter().any(|(_, s)| !s.pass),
        "the faster plan passed at every servo"
    );
}

#[test]
fn validated_plan_passes_and_a_slightly_faster_one_does_not() {
    let resolution = 0.01;
    let v = validate_frame([0.0, 0.3], resolution).unwrap();
    assert!(v.summary.pass, "{:?}", v.summary.joints);
    assert!(v.summary.joints.iter().all(|j| j.peak_torque_ratio <= 1.0));
    // the bisection ended next to a failing margin: the nearest smaller one tried failed
    let below = failed_below(&v, resolution);
    assert!(
        below.speed.unwrap_or(0.0) > v.plan.hand_speed * 0.99,
        "the failing plan is (about) as fast or faster"
    );
    // curve.csv and report.html: every margin tried, by margin, with its speed, peaks and
    // verdict
    let dir = std::env::temp_dir().join(format!("rp-curve-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (_, arm) = common::load();
    let arm = redundant_plan::sim::arm::SimArm::planar(&arm);
    let files = (&arm, &v.plan);
    redundant_plan::report::simfiles::write_fig8(
        &dir,
        files,
        &v.outcome,
        &v.summary,
        (&v.trials, &[]),
    )
    .unwrap();
    let text = std::fs::read_to_string(dir.join("curve.csv")).unwrap();
    let p = common::page::read(&dir);
    common::page::links_resolve(&p, &dir);
    let shown = common::page::rows(&p, "trials");
    // the validated speed's distance below the plan at margin 0 (the smallest margin tried)
    let v0 = v
        .trials
        .iter()
        .find(|t| t.margin == 0.0)
        .and_then(|t| t.speed);
    let below = 100.0 * (v0.expect("margin 0 planned") - v.plan.hand_speed) / v0.unwrap_or(1.0);
    let fact = common::page::fact(&p, "below_least_margin_pct");
    assert!(common::page::shows(&fact, below), "{fact} vs {below}");
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(shown.len(), v.trials.len());
    for t in &v.trials {
        let row = shown
            .iter()
            .find(|r| common::page::shows(&r[0], t.margin))
            .expect("the trial's row on the page");
        let speed = t.speed.expect("every margin tried planned");
        assert!(common::page::shows(&row[1], speed), "{row:?}");
        let peaks = t
            .peak_torque_ratio
            .as_ref()
            .expect("every margin tried planned");
        assert!(
            (0..3).all(|j| common::page::shows(&row[2 + j], peaks[j])),
            "{row:?}"
        );
        assert_eq!(row[5], if t.pass { "pass" } else { "fail" });
    }
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), v.trials.len(), "{text}");
    let margins: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert!(margins.windows(2).all(|w| w[0] < w[1]), "{text}");
    for t in &v.trials {
        let row = rows
            .iter()
            .find(|r| (r[0].parse::<f64>().unwrap() - t.margin).abs() < 1e-4)
            .expect("the trial's row");
        let speed = t.speed.map_or(String::new(), |s| format!("{s:.4}"));
        assert_eq!(
            (row[1], row[5]),
            (speed.as_str(), if t.pass { "true" } else { "false" })
        );
    }
}

#[test]
fn no_passing_margin_is_an_error_naming_the_overshoot() {
    // margins up to 0.01 plan at about 0.295 m/s, which the harness cannot hold within tau_lim
    let err = validate_frame([0.0, 0.01], 0.005).unwrap_err().to_string();
    assert!(
        err.contains("at margins up to 0.01")
            && err.contains("drives joint")
            && err.contains("N m at t ="),
        "{err}"
    );
}
