//! The N-joint arm as the planner sees it (src/planner/spatial.rs) on the KUKA iiwa and its
//! path, against MuJoCo: the configurations it solves put the nozzle on the path (pointing
//! down, Sigma . q = Rx), and the torque of its points is MuJoCo's inverse dynamics plus the
//! friction model, for hand motions along the path.

mod common;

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
        let rate = arm.state_rate(&sigma, &c, &task.rd, rv, ra);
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
            assert!(
                (tau[i] - want).abs() < 1e-9 * (1.0 + want.abs()),
                "joint {}: tau {} against MuJoCo's {want}",
                i + 1,
                tau[i]
            );
        }
    }
    assert!(checked > 50, "only {checked} of 100 points on the branch");
}
