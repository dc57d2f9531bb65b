//! Diagnostics on failure: when no speed down to the lowest allowed is feasible, the error says
//! where (s) and which limit of which joint binds. Each case uses the Table I arm with one limit
//! cut so that it, and no other, binds on the default path.

use crate::common;

use redundant_plan::path::HandPath;
use redundant_plan::planner::PlannerConfig;
use redundant_plan::planner::{Binding, Quiet, SearchConfig, Stop};
use redundant_plan::robot::table1::plan;
use redundant_plan::Error;

/// The planner's error on the default path for an arm changed by `cut`, refusing speeds below
/// the initial 0.15 m/s.
fn failure(cut: &dyn Fn(&mut redundant_plan::arm::Arm)) -> (f64, Stop) {
    let (_, mut arm) = common::load();
    cut(&mut arm);
    let path = HandPath::from_file(&common::root().join("paths/frame.json")).unwrap();
    let config = PlannerConfig {
        search: SearchConfig {
            lowest_speed: 0.15,
            ..SearchConfig::default()
        },
        ..PlannerConfig::default()
    };
    match plan(&arm, &path, &config, &Quiet) {
        Err(Error::Infeasible { s, stop, .. }) => (s, stop),
        other => panic!("expected an infeasible plan, got {other:?}"),
    }
}

#[test]
fn a_cut_torque_limit_of_joint_2_is_named() {
    // measured: s = 0.0372 m, "torque limits: joint 2 sets F_tau, joint 2 sets G_tau, ..."
    let (s, stop) = failure(&|arm| arm.torque_limit[1] *= 0.05);
    // joints counted from 0: joint 2 sets both bounds of the admissible Ra
    assert!(
        matches!(
            stop,
            Stop::Limit(Binding::Torque {
                lower: Some(1),
                upper: Some(1),
                ..
            })
        ),
        "{stop:?}"
    );
    assert!(stop
        .to_string()
        .starts_with("torque limits: joint 2 sets F_tau, joint 2 sets G_tau"));
    assert!(s > 0.0, "s = {s}");
}

#[test]
fn a_cut_velocity_limit_of_joint_1_is_named() {
    // measured: s = 0.2585 m, "joint 1 velocity limit"
    let (s, stop) = failure(&|arm| arm.velocity_limit[0] *= 0.02);
    assert_eq!(stop, Stop::Limit(Binding::Velocity { joint: Some(0) }));
    assert_eq!(stop.to_string(), "joint 1 velocity limit");
    assert!(s > 0.0, "s = {s}");
}
