//! src/redundancy.rs: U and J+, the maps (4)-(7), (19), (20), the limit projections (13), (14),
//! the minimum-torque-norm Ra (18), and the numerical version of the paper's V-A verification of
//! the state equation (10).

use crate::common;

use common::Rng;
use redundant_plan::arm::{Arm, Elbow, Vec2, Vec3};
use redundant_plan::path::HandPath;
use redundant_plan::redundancy::{
    null_vector, pseudo_inverse, redundant_from_joint, JointMotion, RedundantPoint, TaskPoint,
    SIGMA_HAND_ANGLE,
};

fn sigma() -> Vec3 {
    Vec3::from(SIGMA_HAND_ANGLE)
}

/// A random reachable hand point in the frame's neighbourhood and a random redundant state.
fn random_point(rng: &mut Rng) -> (TaskPoint, f64, f64, Elbow) {
    let task = TaskPoint {
        r: Vec2::new(rng.uniform(0.15, 0.33), rng.uniform(-0.08, 0.08)),
        rd: Vec2::new(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)),
        rdd: Vec2::new(rng.uniform(-20.0, 20.0), rng.uniform(-20.0, 20.0)),
    };
    let elbow = if rng.uniform(0.0, 1.0) < 0.5 {
        Elbow::Positive
    } else {
        Elbow::Negative
    };
    (task, rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0), elbow)
}

#[test]
fn null_vector_is_unit_orthogonal_and_signed() {
    let (_, arm) = common::load();
    let mut rng = Rng::new(20);
    let mut checked = 0;
    for _ in 0..1000 {
        let q = rng.vec3(-3.0, 3.0);
        let j = arm.jacobian(&q);
        let (Ok(u), Ok(jp)) = (null_vector(&j, &sigma(), &q), pseudo_inverse(&j, &q)) else {
            continue;
        };
        checked += 1;
        assert!((j * u).norm() < 1e-12, "J U = 0");
        assert!((u.norm() - 1.0).abs() < 1e-12, "|U| = 1");
        assert!(sigma().dot(&u) > 0.0, "Sigma·U > 0");
        assert!(
            (j * jp - nalgebra::Matrix2::identity()).norm() < 1e-9,
            "J J+ = I"
        );
        assert!(
            (jp.transpose() * u).norm() < 1e-9,
            "J+ columns orthogonal to U"
        );
    }
    assert!(
        checked > 900,
        "only {checked} of 1000 configurations were regular"
    );
}

#[test]
fn redundant_state_round_trip() {
    let (_, arm) = common::load();
    let mut rng = Rng::new(21);
    let mut done = 0;
    for _ in 0..2000 {
        let (task, rx, rv, elbow) = random_point(&mut rng);
        let ra = rng.uniform(-500.0, 500.0);
        let Ok(p) = RedundantPoint::new(&arm, &sigma(), &task, rx, rv, elbow) else {
            continue;
        };
        let motion = JointMotion {
            q: p.config.q(),
            qd: p.qd,
            qdd: p.joint_acceleration(ra),
        };
        // the joint motion realises the hand motion (2)
        assert!((arm.forward_kinematics(&motion.q) - task.r).norm() < 1e-12);
        assert!((arm.jacobian(&motion.q) * motion.qd - task.rd).norm() < 1e-10);
        let rdd = arm.jacobian(&motion.q) * motion.qdd
            + arm.jacobian_dot_qd_of(&arm.pose(&motion.q), &motion.qd);
        assert!((rdd - task.rdd).norm() < 1e-8);
        let back = redundant_from_joint(&arm, &sigma(), &motion).unwrap();
        assert!(
            (back.rx - rx).abs() < 1e-12
                && (back.rv - rv).abs() < 1e-10
                && (back.ra - ra).abs() < 1e-8
        );
        done += 1;
    }
    assert!(done > 1500, "only {done} states were regular");
}

#[test]
fn torque_bounds_13_are_tight_and_velocity_bounds_14_hold() {
    let (_, arm) = common::load();
    let lim = arm.torque_limit;
    let mut rng = Rng::new(22);
    let mut feasible = 0;
    for _ in 0..2000 {
        let (task, rx, rv, elbow) = random_point(&mut rng);
        let Ok(p) = RedundantPoint::new(&arm, &sigma(), &task, rx, rv, elbow) else {
            continue;
        };
        let b = p.torque_bounds(&lim);
        if !b.feasible() {
            // then no Ra on a fine grid keeps all torques inside
            let none = (-2000..=2000).all(|k| {
                let t = p.torque(k as f64 * 5.0);
                (0..3).any(|i| t[i].abs() > lim[i])
            });
            assert!(none, "F > G but some Ra satisfies the limits");
            continue;
        }
        feasible += 1;
        for (ra, joint) in [(b.lo, b.lo_joint), (b.hi, b.hi_joint)] {
            let t = p.torque(ra);
            let i = joint.unwrap();
            assert!(
                (t[i].abs() - lim[i]).abs() < 1e-9,
                "the binding joint sits on its limit"
            );
            assert!((0..3).all(|k| t[k].abs() <= lim[k] + 1e-9));
        }
        let outside = p.torque(b.hi + 1e-3 * (1.0 + b.hi.abs()));
        assert!(
            (0..3).any(|k| outside[k].abs() > lim[k]),
            "just above G_tau a limit is broken"
        );
        // (14)
        let vb = p.config.velocity_bounds(&task.rd, &arm.velocity_limit);
        for rv in [vb.lo, vb.hi, 0.5 * (vb.lo + vb.hi)] {
            let qd = p.config.joint_velocity(&task.rd, rv);
            assert!((0..3).all(|k| qd[k].abs() <= arm.velocity_limit[k] + 1e-9));
        }
    }
    assert!(feasible > 200, "only {feasible} feasible states sampled");
}

#[test]
fn min_torque_norm_ra_18_minimises_the_normalised_torque() {
    let (_, arm) = common::load();
    let lim = arm.torque_limit;
    let norm = |t: Vec3| (0..3).map(|i| (t[i] / lim[i]).powi(2)).sum::<f64>();
    let mut rng = Rng::new(23);
    let mut checked = 0;
    for _ in 0..500 {
        let (task, rx, rv, elbow) = random_point(&mut rng);
        let Ok(p) = RedundantPoint::new(&arm, &sigma(), &task, rx, rv, elbow) else {
            continue;
        };
        checked += 1;
        // (16)-(18): the torque without friction, tau = M U Ra + tau_J
        let dynamic = |ra: f64| p.m_u * ra + p.tau_j;
        let ra = p.min_torque_norm_ra(&lim);
        let best = norm(dynamic(ra));
        for d in [-1.0, -1e-2, 1e-2, 1.0] {
            assert!(norm(dynamic(ra + d)) >= best - 1e-12);
        }
    }
    assert!(
        checked > 100,
        "only {checked} of 500 random points were reachable"
    );
}

/// (10) along the path at constant hand speed `sd`: d/dt (Rx, Rv) at arc length s.
fn state_rate(
    arm: &Arm,
    path: &HandPath,
    sd: f64,
    elbow: Elbow,
    s: f64,
    x: [f64; 2],
    ra: f64,
) -> [f64; 2] {
    let pt = path.point(s);
    let task = TaskPoint {
        r: pt.f,
        rd: pt.f1 * sd,
        rdd: pt.f2 * sd * sd,
    };
    let p = RedundantPoint::new(arm, &sigma(), &task, x[0], x[1], elbow).unwrap();
    p.state_derivative(ra)
}

/// One RK4 step of length h (s) of dx/dt = rate(t offset, x).
fn rk4(rate: impl Fn(f64, [f64; 2]) -> [f64; 2], x: [f64; 2], h: f64) -> [f64; 2] {
    let add = |x: [f64; 2], k: [f64; 2], c: f64| [x[0] + c * k[0], x[1] + c * k[1]];
    let k1 = rate(0.0, x);
    let k2 = rate(0.5 * h, add(x, k1, 0.5 * h));
    let k3 = rate(0.5 * h, add(x, k2, 0.5 * h));
    let k4 = rate(h, add(x, k3, h));
    [
        x[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
        x[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
    ]
}

#[test]
fn state_equation_10_verified_numerically_as_in_section_v_a() {
    // Integrate (10) with a given Ra(t) while the hand moves through the first corner of the
    // frame at 0.1 m/s, rebuild q, qd, qdd with (4)-(6), and check that differentiating q gives
    // qd and qdd and that (7), (19), (20) give back Rx, Rv, Ra.
    let (_, arm) = common::load();
    let path = HandPath::from_file(&common::root().join("paths/frame.json")).unwrap();
    let (sd, h, steps_per_sample, samples) = (0.1, 1e-5, 100, 300); // 1 ms samples over 0.3 s
    let ra_of = |s: f64| 40.0 * (2.0 * std::f64::consts::PI * (s - 0.03) / 0.02).sin();
    let elbow = Elbow::Positive;
    let (mut s, mut x) = (0.03, [0.4, 0.0]);
    let mut rec = Vec::new();
    for _ in 0..=samples {
        let pt = path.point(s);
        let task = TaskPoint {
            r: pt.f,
            rd: pt.f1 * sd,
            rdd: pt.f2 * sd * sd,
        };
        let p = RedundantPoint::new(&arm, &sigma(), &task, x[0], x[1], elbow).unwrap();
        rec.push((s, x, p.config.q(), p.qd, p.joint_acceleration(ra_of(s))));
        for _ in 0..steps_per_sample {
            let rate = |t: f64, x: [f64; 2]| {
                state_rate(&arm, &path, sd, elbow, s + t * sd, x, ra_of(s + t * sd))
            };
            x = rk4(rate, x, h);
            s += h * sd;
        }
    }
    let dt = h * steps_per_sample as f64;
    let junctions = path.junctions();
    let (mut worst_qd, mut worst_qdd, mut checked_qdd) = (0.0f64, 0.0f64, 0);
    for k in 1..rec.len() - 1 {
        let (s, x, q, qd, qdd) = rec[k];
        // qdd jumps where the curvature does, so qd has a kink there: central differences are
        // only first order on a stencil that straddles a junction; skip those samples
        if junctions.iter().all(|j| (j - s).abs() > 1.5 * dt * sd) {
            let fd_qd = (rec[k + 1].2 - rec[k - 1].2) / (2.0 * dt);
            worst_qd = worst_qd.max((fd_qd - qd).norm() / qd.norm().max(1e-3));
            let fd_qdd = (rec[k + 1].3 - rec[k - 1].3) / (2.0 * dt);
            worst_qdd = worst_qdd.max((fd_qdd - qdd).norm() / qdd.norm().max(1.0));
            checked_qdd += 1;
        }
        let back = redundant_from_joint(&arm, &sigma(), &JointMotion { q, qd, qdd }).unwrap();
        assert!((back.rx - x[0]).abs() < 1e-12, "(7) at s = {s}");
        assert!((back.rv - x[1]).abs() < 1e-10, "(19) at s = {s}");
        assert!((back.ra - ra_of(s)).abs() < 1e-8, "(20) at s = {s}");
    }
    assert!(checked_qdd > 250);
    // central differences at 1 ms: O(dt^2) truncation, measured 1e-4..3e-4 relative here
    assert!(
        worst_qd < 1e-3,
        "FD of q vs qd: worst relative error {worst_qd:e}"
    );
    assert!(
        worst_qdd < 1e-3,
        "FD of qd vs qdd: worst relative error {worst_qdd:e}"
    );
}
