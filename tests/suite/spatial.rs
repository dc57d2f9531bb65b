//! The N-joint arm as the planner sees it (src/planner/spatial.rs) on the KUKA iiwa and its
//! path, against MuJoCo: the configurations it solves put the nozzle on the path (pointing
//! down, Sigma . q = Rx), and the torque of its points is MuJoCo's inverse dynamics plus the
//! friction model, for hand motions along the path.

use crate::common;

use common::Rng;
use redundant_plan::arm::Elbow;
use redundant_plan::mujoco::{Data, Model, ObjType};
use redundant_plan::multibody::robot::Robot;
use redundant_plan::path::HandPath;
use redundant_plan::planner::model::{ArmModel, ModelConfig, ModelPoint};
use redundant_plan::planner::spatial::SpatialArm;
use redundant_plan::redundancy::TaskPoint;

fn setup() -> (Model, Robot, HandPath) {
    let root = common::root();
    let mut model = Model::from_xml(&root.join("models/iiwa14.xml")).unwrap();
    let robot = Robot::from_model(&model).unwrap();
    // no Coulomb rows in MuJoCo: mj_inverse then holds M qacc + C qd + g - damping
    model.disable_frictionloss();
    let path = HandPath::from_file(&root.join("paths/iiwa_frame.json")).unwrap();
    (model, robot, path)
}

#[test]
fn iiwa_configurations_and_torques_match_mujoco() {
    let (model, robot, path) = setup();
    let arm = SpatialArm::<7>::new(&robot, &path).unwrap();
    let sigma = arm.sigma();
    let site = model.name2id(ObjType::Site, "hand").unwrap();
    let mut data = Data::new(&model);
    let mut rng = Rng::new(41);
    let mut checked = 0;
    // the other branch is not the arm's
    let f0 = path.point(0.0).f;
    assert!(arm
        .configuration(&sigma, 0.0, &f0, 0.0, Elbow::Negative)
        .is_err());
    for _ in 0..100 {
        let s = rng.uniform(0.0, path.length);
        let pp = path.point(s);
        let rx = rng.uniform(-0.5, 0.5);
        let Ok(c) = arm.configuration(&sigma, s, &pp.f, rx, Elbow::Positive) else {
            continue;
        };
        checked += 1;
        let q = c.q();
        assert!(
            (q[2] - rx).abs() < 1e-9,
            "Sigma . q = {} for Rx = {rx}",
            q[2]
        );
        data.qpos_mut().copy_from_slice(q.as_slice());
        data.forward().unwrap();
        let tip = nalgebra::Vector3::from(data.site_xpos(site).unwrap());
        let want = arm.placed.target(&pp.f);
        assert!(
            (tip - want).norm() < 1e-9,
            "tip {tip} off the path point {want}"
        );
        assert!((data.site_xmat(site).unwrap()[8] + 1.0).abs() < 1e-9);
        // the hand moving along the path at sd with the path's curvature
        let sd = rng.uniform(0.05, 0.4);
        let task = TaskPoint {
            r: pp.f,
            rd: pp.f1 * sd,
            rdd: pp.f2 * (sd * sd),
        };
        let (rv, ra) = (rng.uniform(-0.5, 0.5), rng.uniform(-5.0, 5.0));
        let p = arm.point(&sigma, c, &task, rv);
        let (qd, qdd, tau) = (p.qd(), p.joint_acceleration(ra), p.torque(ra));
        // the same point from the configuration's family (Jdot linear, the bias quadratic in Rv,
        // fitted at Rv = 0, 1, -1): checked against MuJoCo below, and against the direct point
        // across the velocity bounds
        let family = arm.family(c, &task);
        let pf = arm.family_point(&sigma, &family, rv);
        let (qdd_f, tau_f) = (pf.joint_acceleration(ra), pf.torque(ra));
        assert!((qdd_f - qdd).norm() < 1e-9 * (1.0 + qdd.norm()));
        let wide = rng.uniform(-3.0, 3.0);
        let (direct, fitted) = (
            arm.point(&sigma, c, &task, wide).torque(ra),
            arm.family_point(&sigma, &family, wide).torque(ra),
        );
        assert!(
            (direct - fitted).norm() < 1e-9 * (1.0 + direct.norm()),
            "Rv = {wide}: the family's torque {fitted} against the point's {direct}"
        );
        let rate = arm.state_rate(&sigma, &c, &task.rd, rv, ra);
        // (5), (6), (10) for n = 7: J qd = T rd and U . qd = Rv (J from MuJoCo), U . qdd = Ra,
        // Rvdot = Udot . qd + Ra, and U a unit null vector with Sigma . U > 0
        let (jp, jr) = data.site_jacobian(site).unwrap();
        let qd_d = nalgebra::DVector::from_column_slice(qd.as_slice());
        let (v, w) = (&jp * &qd_d, &jr * &qd_d);
        let rd3 = arm.placed.task_rates(&task.rd);
        let hand = (0..3)
            .map(|i| (v[i] - rd3[i]).abs() + w[i].abs())
            .fold(0.0, f64::max);
        assert!(hand < 1e-9, "J qd off the hand's velocity by {hand:e}");
        let u = c.u;
        let ju = ((&jp * nalgebra::DVector::from_column_slice(u.as_slice())).norm()
            + (&jr * nalgebra::DVector::from_column_slice(u.as_slice())).norm())
        .max((u.norm() - 1.0).abs());
        assert!(
            ju < 1e-9 && u[2] > 0.0,
            "U: J U, |U| - 1 = {ju:e}, Sigma . U = {}",
            u[2]
        );
        assert!((u.dot(&qd) - rv).abs() < 1e-9 && (u.dot(&qdd) - ra).abs() < 1e-9);
        assert!(
            (rate[1] - p.udot.dot(&qd) - ra).abs() < 1e-9,
            "Rv rate {}",
            rate[1]
        );
        assert!(
            (rate[0] - qd[2]).abs() < 1e-9,
            "Rx rate {} against Sigma . qd {}",
            rate[0],
            qd[2]
        );
        data.qvel_mut().copy_from_slice(qd.as_slice());
        data.qacc_mut().copy_from_slice(qdd.as_slice());
        data.inverse().unwrap();
        for i in 0..7 {
            // MuJoCo's M qdd + C qd + g (its Coulomb rows set aside) and our friction model
            let rigid = data.qfrc_inverse()[i] + data.qfrc_passive()[i] + data.qfrc_constraint()[i];
            let friction = robot.coulomb[i] * qd[i].signum() + robot.viscous[i] * qd[i];
            let want = rigid + friction;
            for (how, t) in [("", tau[i]), (" (the family's point)", tau_f[i])] {
                assert!(
                    (t - want).abs() < 1e-9 * (1.0 + want.abs()),
                    "joint {}: tau{how} {t} against MuJoCo's {want}",
                    i + 1,
                );
            }
        }
    }
    assert!(checked > 50, "only {checked} of 100 points on the branch");
}

/// A short piece of the iiwa's path: a 20 mm line, a 10 mm corner, a 20 mm line.
fn short_path() -> HandPath {
    let text = std::fs::read_to_string(common::root().join("paths/iiwa_frame.json")).unwrap();
    let mut spec: serde_json::Value = serde_json::from_str(&text).unwrap();
    spec["segments"] = serde_json::json!([
        {"line": 0.02}, {"arc": {"radius": 0.01, "angle_deg": 90}}, {"line": 0.02}
    ]);
    HandPath::from_json(&spec.to_string(), "short iiwa path").unwrap()
}

#[test]
fn iiwa_plans_pass_the_mujoco_check_and_a_perturbed_one_fails() {
    use redundant_plan::planner::{Method, PlannerConfig, Quiet};
    use redundant_plan::robot::chain::checked_plan_chain;
    let (_, robot, _) = setup();
    let path = short_path();
    let file = common::root().join("models/iiwa14.xml");
    let mut speeds = Vec::new();
    for method in [Method::Optimal, Method::Ra0] {
        let config = PlannerConfig {
            method,
            bins: 16,
            ..PlannerConfig::default()
        };
        let (plan, report) = checked_plan_chain(&robot, &path, &config, &file, &Quiet).unwrap();
        assert_eq!(plan.joints(), 7);
        assert!(
            report.tau_error < 1e-8 && report.path_deviation_m < 1e-6,
            "{report:?}"
        );
        // the speed is limit-bound: some joint's torque or speed within 1 % of its limit (the
        // check itself refuses anything above)
        let ratios = report.torque_ratio.iter().chain(&report.velocity_ratio);
        assert!(ratios.fold(0.0f64, |m, r| m.max(*r)) > 0.99, "{report:?}");
        speeds.push(plan.hand_speed);
        if method == Method::Optimal {
            let check = |p: &redundant_plan::plan::Plan, f: &std::path::Path| {
                redundant_plan::plan::check::check(p, f, None)
            };
            let mut bent = plan.clone();
            let k = plan.len() / 2;
            bent.tau[k][1] += 0.1;
            let e = check(&bent, &file).unwrap_err().to_string();
            assert!(e.contains("differs from inverse dynamics"), "{e}");
            let mut off = plan.clone();
            off.q[k][0] += 1e-4;
            // the interval into sample k is judged first
            let e = check(&off, &file).unwrap_err().to_string();
            assert!(
                e.contains(&format!("q does not integrate qd at sample {}", k - 1)),
                "{e}"
            );
            // qd bent by 1 mm/s inside the path phase: the interval into it fails its qdd
            let kp = plan
                .phase
                .iter()
                .position(|p| *p == redundant_plan::plan::Phase::Path)
                .unwrap()
                + 10;
            let mut fast = plan.clone();
            fast.qd[kp][3] += 1e-3;
            let e = check(&fast, &file).unwrap_err().to_string();
            assert!(
                e.contains(&format!("qd does not integrate qdd at sample {}", kp - 1)),
                "{e}"
            );
            let mut all_off = plan.clone();
            all_off.q.iter_mut().for_each(|q| q[0] += 1e-4);
            let e = check(&all_off, &file).unwrap_err().to_string();
            assert!(e.contains("hand off the path at sample 0"), "{e}");
        }
    }
    // the pointwise bound (every 5 mm and at the curvature jumps) is above every plan: no
    // plan outruns what each point alone allows
    let arm = SpatialArm::<7>::new(&robot, &path).unwrap();
    let bound =
        redundant_plan::planner::bound::pointwise_bound_of(&arm, arm.sigma(), &path, 0.1, 5e-3);
    let least = bound
        .iter()
        .min_by(|a, b| a.speed.total_cmp(&b.speed))
        .unwrap();
    assert!(
        speeds.iter().all(|v| *v <= least.speed + 1e-3),
        "{speeds:?} over {least:?}"
    );
    assert!(
        !matches!(
            least.binding,
            redundant_plan::planner::stop::Binding::Workspace
        ),
        "{least:?}"
    );
    // the spare DOF cannot make the plan slower than Ra = 0's
    assert!(
        speeds[0] >= speeds[1] - 1e-3,
        "optimal {} against ra0 {}",
        speeds[0],
        speeds[1]
    );
}

#[test]
fn the_paper_methods_plan_the_iiwa_and_pass_the_mujoco_check() {
    use redundant_plan::plan::SectionKind;
    use redundant_plan::planner::{Method, PlannerConfig, Quiet, SectionMode};
    use redundant_plan::robot::chain::checked_plan_chain;
    let (_, robot, _) = setup();
    let path = short_path();
    let file = common::root().join("models/iiwa14.xml");
    // samples every 4 ms (the default 1 ms takes 4x as long; the check holds at any dt);
    // measured: 0.3856 m/s for each method and for ra0, as at 1 ms
    let coarse = |method| {
        let mut c = PlannerConfig {
            method,
            ..PlannerConfig::default()
        };
        c.search.dt = 4e-3;
        c
    };
    let ra0 = coarse(Method::Ra0);
    let v_ra0 = checked_plan_chain(&robot, &path, &ra0, &file, &Quiet)
        .unwrap()
        .0
        .hand_speed;
    for (method, sections) in [
        (Method::Proposed, SectionMode::Manual),
        (Method::Previous, SectionMode::Manual),
        (Method::Proposed, SectionMode::Auto),
    ] {
        let config = PlannerConfig {
            sections,
            ..coarse(method)
        };
        let (plan, report) = checked_plan_chain(&robot, &path, &config, &file, &Quiet).unwrap();
        let what = format!("{} ({sections:?})", plan.method);
        assert_eq!(plan.dt, 4e-3);
        eprintln!("{what}: {:.4} m/s (ra0 {v_ra0:.4})", plan.hand_speed);
        assert!(
            report.tau_error < 1e-8 && report.path_deviation_m < 1e-6,
            "{what}: {report:?}"
        );
        // limit-bound (the check refuses anything above the limits)
        let ratios = report.torque_ratio.iter().chain(&report.velocity_ratio);
        assert!(
            ratios.fold(0.0f64, |m, r| m.max(*r)) > 0.99,
            "{what}: {report:?}"
        );
        // the spare DOF used by the search: never slower than Ra = 0 beyond the resolution
        assert!(
            plan.hand_speed >= v_ra0 - 1e-3,
            "{what}: {} against ra0 {v_ra0}",
            plan.hand_speed
        );
        // the paper's method partitions the path (the arc and its leads difficult, the lines'
        // rest easy); the previous method searches the whole path as one difficult section
        let kinds: Vec<SectionKind> = plan.sections.iter().map(|s| s.kind).collect();
        match (method, sections) {
            (Method::Previous, _) => assert_eq!(kinds, [SectionKind::Difficult], "{what}"),
            (_, SectionMode::Manual) => assert_eq!(
                kinds,
                [SectionKind::Easy, SectionKind::Difficult, SectionKind::Easy],
                "{what}"
            ),
            // measured: the natural motion never stops on this path, so the whole path is one
            // difficult section
            _ => assert_eq!(kinds, [SectionKind::Difficult], "{what}"),
        }
        let (first, last) = (&plan.sections[0], &plan.sections[plan.sections.len() - 1]);
        assert!(
            first.s0 == 0.0 && (last.s1 - path.length).abs() < 1e-12,
            "{what}"
        );
        assert!(
            plan.sections.windows(2).all(|w| w[0].s1 == w[1].s0),
            "{what}"
        );
    }
}

#[test]
fn configurations_beyond_the_seed_table_are_refused() {
    let (_, robot, path) = setup();
    let arm = SpatialArm::<7>::new(&robot, &path).unwrap();
    let sigma = arm.sigma();
    let s = path.length + 1.0;
    let far = path.point(s).f;
    let e = arm
        .configuration(&sigma, s, &far, 0.0, Elbow::Positive)
        .unwrap_err();
    assert!(e.to_string().contains("start key's branch"), "{e}");
}

#[test]
fn a_defect_inside_a_1_mm_corner_still_fails_the_mujoco_check() {
    use redundant_plan::planner::{PlannerConfig, Quiet};
    use redundant_plan::robot::chain::checked_plan_chain;
    // the short path with a 1 mm corner, turned across the reach (as paths/iiwa_tight.json)
    let text = std::fs::read_to_string(common::root().join("paths/iiwa_tight.json")).unwrap();
    let mut spec: serde_json::Value = serde_json::from_str(&text).unwrap();
    spec["segments"] = serde_json::json!([
        {"line": 0.02}, {"arc": {"radius": 0.001, "angle_deg": 90}}, {"line": 0.02}
    ]);
    let path = HandPath::from_json(&spec.to_string(), "short tight path").unwrap();
    let (_, robot, _) = setup();
    let file = common::root().join("models/iiwa14.xml");
    let config = common::steep_ramps(PlannerConfig {
        method: redundant_plan::planner::Method::Optimal,
        bins: 16,
        ..PlannerConfig::default()
    });
    let (plan, _) = checked_plan_chain(&robot, &path, &config, &file, &Quiet).unwrap();
    // a sample in the middle of the arc (0.02 m to 0.02 + 1.57 mm)
    let k = (0..plan.len())
        .find(|&k| plan.s[k] > 0.0205 && plan.s[k] < 0.0211)
        .expect("a sample inside the corner");
    let check = |p: &redundant_plan::plan::Plan, f: &std::path::Path| {
        redundant_plan::plan::check::check(p, f, None)
    };
    let mut bent = plan.clone();
    bent.qd[k][1] += 1e-2;
    let e = check(&bent, &file).unwrap_err().to_string();
    assert!(e.contains("does not integrate"), "{e}");
    let mut off = plan.clone();
    off.q[k][1] += 1e-4;
    let e = check(&off, &file).unwrap_err().to_string();
    assert!(e.contains("q does not integrate qd"), "{e}");
}
