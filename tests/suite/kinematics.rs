//! Kinematics of src/arm.rs: J against finite differences of forward kinematics, Jdot against
//! finite differences of J, IK∘FK round trips on both elbow branches, and the hand site in MuJoCo.

use crate::common;

use common::Rng;
use redundant_plan::arm::{Elbow, Vec2, Vec3};
use redundant_plan::mujoco::{Data, ObjType};

#[test]
fn jacobian_matches_finite_differences() {
    let (_, arm) = common::load();
    let mut rng = Rng::new(1);
    let h = 1e-6;
    for _ in 0..500 {
        let q = rng.vec3(-3.0, 3.0);
        let j = arm.jacobian(&q);
        for c in 0..3 {
            let mut dq = Vec3::zeros();
            dq[c] = h;
            let fd =
                (arm.forward_kinematics(&(q + dq)) - arm.forward_kinematics(&(q - dq))) / (2.0 * h);
            assert!((fd - j.column(c)).norm() < 1e-8, "column {c} at q = {q:?}");
        }
    }
}

#[test]
fn jacobian_dot_matches_finite_differences() {
    let (_, arm) = common::load();
    let mut rng = Rng::new(2);
    let h = 1e-6;
    for _ in 0..500 {
        let (q, qd) = (rng.vec3(-3.0, 3.0), rng.vec3(-8.0, 8.0));
        let fd = (arm.jacobian(&(q + h * qd)) - arm.jacobian(&(q - h * qd))) / (2.0 * h);
        assert!((fd - arm.jacobian_dot(&q, &qd)).norm() < 1e-6);
        let jdq = arm.jacobian_dot(&q, &qd) * qd;
        assert!((jdq - arm.jacobian_dot_qd_of(&arm.pose(&q), &qd)).norm() < 1e-10);
    }
}

#[test]
fn inverse_kinematics_round_trip_both_branches() {
    let (_, arm) = common::load();
    let mut rng = Rng::new(3);
    let mut counts = [0usize; 2];
    for _ in 0..2000 {
        let mut q = rng.vec3(-3.1, 3.1);
        if q[1].abs() < 1e-3 {
            continue; // the two branches meet at q2 = 0
        }
        q[0] = redundant_plan::arm::wrap_pi(q[0]);
        let elbow = Elbow::of(&q);
        counts[(elbow == Elbow::Negative) as usize] += 1;
        let r = arm.forward_kinematics(&q);
        let rx = q.sum();
        let back = arm.inverse_kinematics(&r, rx, elbow).unwrap();
        assert!((back - q).norm() < 1e-9, "q = {q:?} -> {back:?}");
        assert!((arm.forward_kinematics(&back) - r).norm() < 1e-12);
        // the other branch reaches the same hand pose with a mirrored elbow
        let other = if elbow == Elbow::Positive {
            Elbow::Negative
        } else {
            Elbow::Positive
        };
        let mirror = arm.inverse_kinematics(&r, rx, other).unwrap();
        assert!((arm.forward_kinematics(&mirror) - r).norm() < 1e-12);
        assert!((mirror.sum() - rx).abs() < 1e-12 && (mirror[1] + q[1]).abs() < 1e-9);
    }
    assert!(
        counts[0] >= 500 && counts[1] >= 500,
        "both branches exercised: {counts:?}"
    );
}

#[test]
fn inverse_kinematics_refuses_unreachable_wrist() {
    let (_, arm) = common::load();
    let err = arm
        .inverse_kinematics(&Vec2::new(0.5, 0.0), 0.0, Elbow::Positive)
        .unwrap_err();
    assert!(err.to_string().contains("out of reach"), "{err}");
}

#[test]
fn forward_kinematics_matches_mujoco_hand_site() {
    let (model, arm) = common::load();
    let hand = model
        .name2id(ObjType::Site, "hand")
        .expect("the model has a hand site");
    let mut data = Data::new(&model);
    let mut rng = Rng::new(4);
    for _ in 0..200 {
        let q = rng.vec3(-3.0, 3.0);
        data.qpos_mut().copy_from_slice(q.as_slice());
        data.forward().unwrap();
        let site = data.site_xpos(hand).unwrap();
        let r = arm.forward_kinematics(&q);
        // the arm moves in the horizontal plane z = const
        assert!(
            (r.x - site[0]).abs() < 1e-12 && (r.y - site[1]).abs() < 1e-12,
            "q = {q:?}: planner {r:?} vs MuJoCo site {site:?}"
        );
    }
    assert!(data.site_xpos(usize::MAX).is_none());
}
