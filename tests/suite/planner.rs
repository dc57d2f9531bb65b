//! The planner on the default path: every method's plan passes the independent check, the check
//! can fail, proposed beats ra0, the output is deterministic, and the partition is sound.

use crate::common;

use redundant_plan::arm::Arm;
use redundant_plan::path::HandPath;
use redundant_plan::plan::Phase;
use redundant_plan::plan::Plan;
use redundant_plan::plan::SectionKind;
use redundant_plan::planner::sections::partition;
use redundant_plan::planner::Quiet;
use redundant_plan::planner::{Method, PlannerConfig};
use redundant_plan::robot::table1::plan;
use std::sync::OnceLock;

fn setup() -> (Arm, HandPath) {
    let (_, arm) = common::load();
    let path = HandPath::from_file(&common::root().join("paths/frame.json")).unwrap();
    (arm, path)
}

fn make(method: Method) -> Plan {
    let (arm, path) = setup();
    let config = PlannerConfig {
        method,
        ..PlannerConfig::default()
    };
    let planned = plan(&arm, &path, &config, &Quiet).unwrap();
    planned
        .plan_file(&config, &common::model_path(), &path)
        .unwrap()
}

/// Each method planned once for the whole file.
fn plans() -> &'static [(Method, Plan); 3] {
    static PLANS: OnceLock<[(Method, Plan); 3]> = OnceLock::new();
    PLANS.get_or_init(|| [Method::Proposed, Method::Previous, Method::Ra0].map(|m| (m, make(m))))
}

#[test]
fn every_method_plans_a_motion_that_passes_the_check() {
    for (method, p) in plans() {
        let r = common::check(p).unwrap_or_else(|e| panic!("{method:?}: {e}"));
        assert!(
            p.hand_speed >= 0.15,
            "{method:?} reached only {} m/s",
            p.hand_speed
        );
        assert!(
            r.path_deviation_m < 1e-9 && r.speed_error < 1e-9,
            "{method:?}: {r:?}"
        );
        // torque-bound: a joint within 1 % of its planning limit (the check refuses above it)
        let peak = r.torque_ratio.iter().fold(0.0f64, |m, t| m.max(*t));
        assert!(peak > 0.99, "{method:?}: {r:?}");
        // the plan starts and ends at rest, with the ramps on the path's straight extensions
        let (first, last) = (0, p.len() - 1);
        assert!(p.qd[first]
            .iter()
            .chain(p.qd[last].iter())
            .all(|v| v.abs() < 1e-9));
        assert!(
            p.s[first] < 0.0 && p.s[last] > HandPath::from_spec(p.path.clone()).unwrap().length
        );
    }
}

#[test]
fn proposed_is_faster_in_hand_speed_than_ra0() {
    let speed = |m: Method| {
        plans()
            .iter()
            .find(|(x, _)| *x == m)
            .map(|(_, p)| p.hand_speed)
            .unwrap()
    };
    assert!(
        speed(Method::Proposed) > speed(Method::Ra0),
        "proposed {} vs ra0 {}",
        speed(Method::Proposed),
        speed(Method::Ra0)
    );
}

#[test]
fn proposed_and_previous_reach_the_same_speed() {
    let speed = |m: Method| plans().iter().find(|(x, _)| *x == m).unwrap().1.hand_speed;
    let (a, b) = (speed(Method::Proposed), speed(Method::Previous));
    // the target; 2 mm/s is twice the bisection's resolution
    assert!((a - b).abs() <= 2e-3, "proposed {a} vs previous {b}");
}

/// At speed a start at rest in the redundancy (Rv = 0 at s0) can be out of every ramp's reach:
/// the limits at s0 force Rv to change faster than the ramp from rest can follow. Such starts
/// must not be taken for granted; when they were (until Dec 2026), proposed and previous
/// stopped at 0.2381 m/s on the frame with "no ramp from or to rest meets the motion".
#[test]
fn a_start_at_rest_in_rv_is_not_always_reachable_by_a_ramp() {
    use redundant_plan::arm::{Elbow, Vec3};
    use redundant_plan::planner::motion::ramp_in_feasible;
    use redundant_plan::planner::step::{State, Stepper};
    use redundant_plan::planner::track::Track;
    use redundant_plan::planner::RampConfig;
    let (arm, path) = setup();
    let sd = 0.24;
    let track = Track::constant_speed(&path, sd, 1e-3);
    let st = Stepper {
        arm: &arm,
        sigma: Vec3::from(redundant_plan::redundancy::SIGMA_HAND_ANGLE),
        limits: redundant_plan::planner::step::limits_of(&arm, 0.1),
        elbow: Elbow::Positive,
        track: &track,
    };
    let reachable = |rx: f64| {
        let node = st
            .node(0, State { rx, rv: 0.0 })
            .expect("in the operational area");
        ramp_in_feasible(&path, &st, &node, sd, &RampConfig::default())
    };
    assert!(
        !reachable(-2.8),
        "expected no ramp to reach Rx = -2.8 rad, Rv = 0"
    );
    assert!(reachable(0.5), "a ramp should reach Rx = 0.5 rad, Rv = 0");
    for m in [Method::Proposed, Method::Previous] {
        let p = &plans().iter().find(|(x, _)| *x == m).unwrap().1;
        assert!(
            p.hand_speed > 0.24,
            "{m:?} reached only {} m/s",
            p.hand_speed
        );
    }
}

#[test]
fn the_check_fails_on_perturbed_plans() {
    let good = &plans()[0].1;
    let k = good.len() / 2;
    // a perturbed q is caught by the finite differences of the interval before it, or as the
    // hand leaving the path
    let mut bad_q = good.clone();
    bad_q.q[k][1] += 1e-3;
    let mut bad_qd = good.clone();
    bad_qd.qd[k][2] += 0.5;
    let mut bad_tau = good.clone();
    bad_tau.tau[k][0] += 1e-3;
    let mut over = good.clone();
    // the same torques against tighter limits
    over.torque_margin = 0.5;
    // the shape of the motion: covering the path, in phase order, from and to rest
    let mut truncated = good.clone();
    let last_path = (0..good.len())
        .rev()
        .find(|&k| good.phase[k] == Phase::Path)
        .unwrap();
    // the last 100 samples of the path phase removed from every per-sample array (t stays k dt)
    macro_rules! cut {
        ($($field:ident),*) => { $( truncated.$field.drain(last_path - 99..=last_path); )* };
    }
    cut!(q, qd, qdd, tau, s, rx, rv, ra, phase);
    truncated.t.truncate(truncated.q.len());
    let mut moving = good.clone();
    moving.qd[0][0] = 1e-3;
    let mut disordered = good.clone();
    disordered.phase[k] = Phase::RampIn;
    let mut bad_rx = good.clone();
    bad_rx.rx[k] += 1e-6;
    let mut bad_rv = good.clone();
    bad_rv.rv[k] -= 1e-6;
    // Ra enters only the interval rules: the acceleration at the interval's end with Ra held
    let mut bad_ra = good.clone();
    bad_ra.ra[k] += 2.0;
    let ra_failure = format!("qd does not integrate qdd at sample {k}");
    let mut other_sigma = good.clone();
    other_sigma.sigma = vec![1.0, 1.0, 2.0];
    let mut steep_ramp = good.clone();
    steep_ramp.ramp_acceleration[0] *= 2.0;
    let mut soft_stop = good.clone();
    soft_stop.ramp_acceleration[1] *= 0.5;
    let cases = [
        (truncated, vec!["path phase does not cover the path"]),
        (moving, vec!["not at rest"]),
        (disordered, vec!["phases out of order"]),
        (bad_rx, vec!["Rx, Rv inconsistent with q, qd"]),
        (bad_rv, vec!["Rx, Rv inconsistent with q, qd"]),
        (bad_ra, vec![ra_failure.as_str()]),
        (other_sigma, vec!["Rx, Rv inconsistent with q, qd"]),
        (steep_ramp, vec!["hand speed off the ramp's trapezoid"]),
        (soft_stop, vec!["hand speed off the ramp's trapezoid"]),
        (bad_q, vec!["hand off the path", "q does not integrate qd"]),
        (
            bad_qd,
            vec!["does not integrate", "hand speed not constant"],
        ),
        (bad_tau, vec!["planned torque differs"]),
        (over, vec!["torque limit"]),
    ];
    for (plan, want) in cases {
        let err = common::check(&plan).expect_err(want[0]).to_string();
        assert!(want.iter().any(|w| err.contains(w)), "{err}");
    }
    let mut nan = good.clone();
    nan.rv[3] = f64::NAN;
    assert!(common::check(&nan)
        .unwrap_err()
        .to_string()
        .contains("not finite"));
    let mut short = good.clone();
    short.tau.pop();
    assert!(common::check(&short)
        .unwrap_err()
        .to_string()
        .contains("plan tau: has"));
}

#[test]
fn the_same_input_gives_a_byte_identical_plan() {
    let a = serde_json::to_string(&plans()[0].1).unwrap();
    let b = serde_json::to_string(&make(Method::Proposed)).unwrap();
    assert!(a == b, "two runs of the proposed planner differ");
}

#[test]
fn plan_file_round_trip() {
    let dir = std::env::temp_dir().join(format!("rp-plan-{}", std::process::id()));
    let file = dir.join("plan.json");
    plans()[0].1.write(&file).unwrap();
    let back = Plan::read(&file).unwrap();
    assert!(
        back == plans()[0].1,
        "the plan read back differs from the one written"
    );
    assert!(!dir.join("plan.json.partial").exists());
}

#[test]
fn partition_has_no_gap_and_no_overlap() {
    let (_, path) = setup();
    for lead in [0.0, 0.005, 0.01, 0.03, 0.2] {
        let sections = partition(&path, lead);
        assert_eq!(sections[0].s0, 0.0);
        assert_eq!(sections.last().unwrap().s1, path.length);
        for w in sections.windows(2) {
            assert_eq!(w[0].s1, w[1].s0, "lead {lead}");
            assert_ne!(w[0].kind, w[1].kind, "neighbours alternate");
        }
        // every arc lies inside a difficult section
        for seg in path.segments.iter().filter(|s| s.curvature != 0.0) {
            assert!(sections.iter().any(|s| s.kind == SectionKind::Difficult
                && s.s0 <= seg.s0
                && seg.s0 + seg.length <= s.s1 + 1e-15));
        }
    }
    let default = partition(&path, 0.01);
    assert_eq!(
        default.len(),
        8,
        "frame: easy first, difficult last, alternating"
    );
    assert_eq!(default[0].kind, SectionKind::Easy);
}

#[test]
fn every_plan_stays_below_the_pointwise_bound() {
    let (arm, path) = setup();
    let bound = redundant_plan::robot::table1::pointwise_bound(&arm, &path, 0.1, 5e-3);
    let min = bound.iter().map(|b| b.speed).fold(f64::INFINITY, f64::min);
    for (method, p) in plans() {
        assert!(
            p.hand_speed <= min,
            "{method:?}: {} m/s above the pointwise bound {min}",
            p.hand_speed
        );
    }
    // every point below the cap names what binds there
    for b in bound
        .iter()
        .filter(|b| b.speed < redundant_plan::planner::bound::SPEED_CAP)
    {
        use redundant_plan::planner::Binding;
        assert!(
            matches!(
                b.binding,
                Binding::Torque { .. } | Binding::Velocity { joint: Some(_) }
            ),
            "{b:?}"
        );
    }
    // a point the planner found feasible at its speed is feasible for the bound too: the bound
    // at s = 0 is at least the plan's speed there (same state, same limits)
    assert!(bound[0].speed >= plans()[0].1.hand_speed);
}

#[test]
fn automatic_sections_cover_the_corners_of_the_frame() {
    let (arm, path) = setup();
    let config = redundant_plan::planner::SearchConfig::default();
    let problem = redundant_plan::robot::table1::problem(&arm, &path, &config);
    let sections = redundant_plan::planner::auto::partition(&problem, &config);
    assert_eq!(sections[0].s0, 0.0);
    assert_eq!(sections.last().unwrap().s1, path.length);
    for w in sections.windows(2) {
        assert_eq!(w[0].s1, w[1].s0);
        assert_ne!(w[0].kind, w[1].kind);
    }
    // the measured difficulty finds every corner: each arc overlaps a difficult section
    for seg in path.segments.iter().filter(|s| s.curvature != 0.0) {
        let (a, b) = (seg.s0, seg.s0 + seg.length);
        assert!(
            sections
                .iter()
                .any(|s| s.kind == SectionKind::Difficult && s.s0 < b && a < s.s1),
            "arc at {a:.4}..{b:.4} m not in a difficult section: {sections:?}"
        );
    }
    assert!(
        sections.iter().any(|s| s.kind == SectionKind::Easy),
        "some of the frame is easy"
    );
}

#[test]
fn diagnostics_name_the_binding_joint_and_limit() {
    use redundant_plan::arm::{Elbow, Vec3};
    use redundant_plan::planner::step::{State, Stepper};
    use redundant_plan::planner::track::Track;
    let (arm, path) = setup();
    let track = Track::constant_speed(&path, 0.2, 1e-3);
    let limits = redundant_plan::planner::step::limits_of(&arm, 0.1);
    let st = Stepper {
        arm: &arm,
        sigma: Vec3::new(1.0, 1.0, 1.0),
        limits,
        elbow: Elbow::Positive,
        track: &track,
    };
    let k = 300;
    let task = track.samples[k].task;
    let mut checked = 0;
    for i in 0..36 {
        let rx = -3.1 + 0.17 * i as f64;
        let Ok(c) = redundant_plan::redundancy::Configuration::new(
            &arm,
            &st.sigma,
            &task.r,
            rx,
            Elbow::Positive,
        ) else {
            continue;
        };
        let vb = c.velocity_bounds(&task.rd, &limits.velocity);
        // just inside the upper velocity bound: the joint that sets G_v is named
        let x = State {
            rx,
            rv: vb.hi - 1e-3 * vb.width(),
        };
        if let Some(node) = st.node(k, x) {
            let binding = st.diagnose(&node);
            let want = redundant_plan::planner::Binding::Velocity { joint: vb.hi_joint };
            assert!(
                vb.hi_joint.is_some() && binding == want,
                "rx {rx}: {binding:?}"
            );
            checked += 1;
        }
        // in the middle of the velocity range the torque limits are named, with the joints
        // that set F_tau and G_tau
        if let Some(node) = st.node(
            k,
            State {
                rx,
                rv: 0.5 * (vb.lo + vb.hi),
            },
        ) {
            let b = node.point.torque_bounds(&limits.torque);
            let binding = st.diagnose(&node);
            assert!(
                matches!(binding, redundant_plan::planner::Binding::Torque { lower, upper, .. }
                    if lower == b.lo_joint && upper == b.hi_joint && lower.is_some() && upper.is_some()),
                "{binding:?}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 10, "only {checked} states checked");
}

#[test]
fn settings_out_of_range_are_errors_before_any_planning() {
    use redundant_plan::planner::SearchConfig;
    let (arm, path) = setup();
    let with = |f: &dyn Fn(&mut SearchConfig)| {
        let mut config = PlannerConfig::default();
        f(&mut config.search);
        config
    };
    let cases = [
        (with(&|s| s.dt = 0.0), "invalid setting dt = 0"),
        (
            with(&|s| s.resolution = -1e-3),
            "invalid setting resolution",
        ),
        (with(&|s| s.grid = [0.4, f64::NAN]), "grid Rv spacing"),
        (with(&|s| s.keep = 0), "invalid setting keep = 0"),
        (with(&|s| s.tries_per_terminal = 0), "tries per terminal"),
        (with(&|s| s.ramp.hold = f64::INFINITY), "ramp hold"),
    ];
    for (config, want) in cases {
        let err = plan(&arm, &path, &config, &Quiet).unwrap_err().to_string();
        assert!(err.contains(want), "{err}");
    }
}

/// Cancels after `after` speeds were tried, counting them.
struct CancelAfter {
    after: usize,
    tried: std::sync::atomic::AtomicUsize,
}

impl redundant_plan::Progress for CancelAfter {
    fn speed(&self, _sd: f64, _edge_states: usize) {
        self.tried
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        self.tried.load(std::sync::atomic::Ordering::Relaxed) >= self.after
    }
}

#[test]
fn a_cancelled_progress_stops_every_method_at_the_next_speed() {
    // through the library's front door, as the Python package calls it
    let path = redundant_plan::read_path(&common::root().join("paths/frame.json"), None).unwrap();
    for method in [Method::Optimal, Method::Proposed, Method::Ra0] {
        let progress = CancelAfter {
            after: 1,
            tried: 0.into(),
        };
        let config = PlannerConfig {
            method,
            ..PlannerConfig::default()
        };
        let model = common::root().join("models/arm3.xml");
        let r = redundant_plan::checked_plan(&path, Some(&model), &config, &progress);
        assert!(
            matches!(r, Err(redundant_plan::Error::Interrupted)),
            "{method:?}: {:?}",
            r.map(|(p, _)| p.hand_speed)
        );
        // the first speed only: none after the cancel
        assert_eq!(progress.tried.into_inner(), 1, "{method:?}");
    }
}
