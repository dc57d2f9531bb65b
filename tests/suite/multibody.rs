//! The n-joint chain of src/multibody against MuJoCo on both shipped arms (the Table I arm and
//! the KUKA LBR iiwa 14), 200 seeded random states each: the hand site's pose against
//! site_xpos / site_xmat, its Jacobians against mj_jacSite, Jdot qd and the Jacobians'
//! time derivatives against a central difference of mj_jacSite along qd, M against mj_fullM, C qd + g against qfrc_bias and the
//! inverse dynamics against mj_inverse, each to 1e-9 of the quantity's largest entry (Jdot qd
//! to 1e-7: the difference quotient's own error).

use crate::common;

use common::Rng;
use nalgebra::DMatrix;
use redundant_plan::mujoco::{Data, Model, ObjType};
use redundant_plan::multibody::null_space::NullSpace;
use redundant_plan::multibody::task::{Planar, Pose};
use redundant_plan::multibody::Chain;

/// Largest |a - b| over the entries, divided by the largest |b| (or 1 when b is all zero).
fn relative(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    worst / if scale > 0.0 { scale } else { 1.0 }
}

/// A state: q within +-2 rad (inside the iiwa's ranges), qd within +-3 rad/s, qdd within +-20.
fn random_state(rng: &mut Rng, n: usize) -> [Vec<f64>; 3] {
    [2.0, 3.0, 20.0].map(|r| (0..n).map(|_| rng.uniform(-r, r)).collect())
}

fn load(name: &str) -> (Model, Chain) {
    load_file(&common::root().join("models").join(name))
}

fn load_file(file: &std::path::Path) -> (Model, Chain) {
    let mut model = Model::from_xml(file).unwrap();
    // no Coulomb rows: mj_inverse then holds M qacc + bias - passive - constraint (limits)
    model.disable_frictionloss();
    let chain = Chain::from_model(&model).unwrap();
    (model, chain)
}

fn set(data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) {
    data.qpos_mut().copy_from_slice(q);
    data.qvel_mut().copy_from_slice(qd);
    data.qacc_mut().copy_from_slice(qdd);
}

/// MuJoCo's hand Jacobians (translational, rotational) at q.
fn mj_jacobian(data: &mut Data, site: usize, q: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
    data.qpos_mut().copy_from_slice(q);
    data.forward().unwrap();
    data.site_jacobian(site).unwrap()
}

/// The worst relative differences over 200 states: [pose, jacobians, Jdot qd, M, bias, tau].
fn worst_over_states(file: &std::path::Path, seed: u64) -> [f64; 6] {
    let (model, chain) = load_file(file);
    let site = model.name2id(ObjType::Site, "hand").unwrap();
    let n = chain.dof();
    let mut data = Data::new(&model);
    let mut rng = Rng::new(seed);
    let mut worst = [0.0f64; 6];
    for _ in 0..200 {
        let [q, qd, qdd] = random_state(&mut rng, n);
        set(&mut data, &q, &qd, &qdd);
        data.forward().unwrap();
        let p = chain.placement(&q);
        let hand = chain.hand_frame(&p);
        let xmat = data.site_xmat(site).unwrap();
        let rot: Vec<f64> = hand.rot.transpose().iter().copied().collect();
        worst[0] = worst[0]
            .max(relative(
                hand.pos.as_slice(),
                &data.site_xpos(site).unwrap(),
            ))
            .max(relative(&rot, &xmat));
        let (jp, jr) = chain.hand_jacobian(&p);
        let (mp, mr) = data.site_jacobian(site).unwrap();
        worst[1] = worst[1]
            .max(relative(jp.as_slice(), mp.as_slice()))
            .max(relative(jr.as_slice(), mr.as_slice()));
        worst[3] = worst[3].max(relative(
            chain.mass_matrix(&q).as_slice(),
            data.full_mass_matrix().as_slice(),
        ));
        worst[4] = worst[4].max(relative(chain.bias(&q, &qd).as_slice(), data.qfrc_bias()));
        // forward overwrote qacc
        data.qacc_mut().copy_from_slice(&qdd);
        data.inverse().unwrap();
        let mj_tau: Vec<f64> = (0..n)
            .map(|i| data.qfrc_inverse()[i] + data.qfrc_passive()[i] + data.qfrc_constraint()[i])
            .collect();
        let tau = chain.inverse_dynamics(&q, &qd, &qdd);
        worst[5] = worst[5].max(relative(tau.as_slice(), &mj_tau));
        // d/dt J = (J(q + h qd) - J(q - h qd)) / 2h
        let h = 1e-5;
        let shifted =
            |s: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + s * h * b).collect() };
        let (plus, minus) = (
            mj_jacobian(&mut data, site, &shifted(1.0)),
            mj_jacobian(&mut data, site, &shifted(-1.0)),
        );
        let jp_fd = (plus.0 - minus.0) / (2.0 * h);
        let jr_fd = (plus.1 - minus.1) / (2.0 * h);
        let (jp_dot, jr_dot) = chain.hand_jacobian_dot(&p, &qd);
        worst[2] = worst[2]
            .max(relative(jp_dot.as_slice(), jp_fd.as_slice()))
            .max(relative(jr_dot.as_slice(), jr_fd.as_slice()));
    }
    worst
}

fn check(name: &str, seed: u64) {
    check_file(&common::root().join("models").join(name), name, seed);
}

fn check_file(file: &std::path::Path, name: &str, seed: u64) {
    let w = worst_over_states(file, seed);
    eprintln!(
        "{name}: worst relative differences {:?}",
        w.map(|x| format!("{x:.1e}"))
    );
    let names = [
        "hand pose",
        "hand Jacobians",
        "Jdot qd",
        "M",
        "C qd + g",
        "inverse dynamics",
    ];
    for (i, (what, err)) in names.iter().zip(w).enumerate() {
        // the issue asks 1e-9; the closed forms agree to about 1e-14
        let tol = if i == 2 { 1e-7 } else { 1e-12 };
        assert!(
            err <= tol,
            "{name}: {what} differs from MuJoCo by {err:.3e} relative"
        );
    }
}

#[test]
fn table1_arm_matches_mujoco() {
    check("arm3.xml", 21);
}

#[test]
fn iiwa14_matches_mujoco() {
    check("iiwa14.xml", 22);
}

/// Four hinges about tilted axes through points off the bodies' origins, bodies turned by
/// quaternions, a body welded between two links: the placement's general turn (every joint of
/// the shipped arms turns about its body's z axis through the origin).
const TILTED: &str = r#"<mujoco><option gravity="0.5 -1 -9.81"/><worldbody>
<body name="a" pos="0 0 0.1" quat="0.9 0.1 0.2 0.3">
 <joint name="j1" axis="0.3 0.4 1" pos="0.02 -0.01 0.03" armature="0.01"/>
 <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="1.5"/>
 <body name="b" pos="0.3 0 0" quat="0.8 -0.3 0.1 0.2">
  <joint name="j2" axis="1 0.2 -0.5" pos="0 0.03 0" armature="0.02"/>
  <geom type="box" size="0.1 0.02 0.03" pos="0.1 0 0" mass="1"/>
  <body name="weld" pos="0.2 0.05 0" quat="0.7 0.2 -0.4 0.1">
   <geom type="sphere" size="0.03" mass="0.3"/>
   <body name="c" pos="0.05 0 0">
    <joint name="j3" axis="0 1 0.7" pos="0.01 0 -0.02"/>
    <geom type="capsule" fromto="0 0 0 0.2 0.02 0" size="0.015" mass="0.7"/>
    <body name="d" pos="0.2 0 0" quat="0.6 0 0.8 0">
     <joint name="j4" axis="0.5 -1 0.2" pos="-0.01 0.01 0"/>
     <geom type="box" size="0.05 0.02 0.02" pos="0.05 0 0" mass="0.4"/>
     <site name="hand" pos="0.1 0.02 0.01" quat="0.9 0.3 0 0.3"/>
    </body>
   </body>
  </body>
 </body>
</body></worldbody></mujoco>"#;

#[test]
fn a_chain_with_tilted_offset_axes_matches_mujoco() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tilted.xml");
    std::fs::write(&file, TILTED).unwrap();
    check_file(&file, "tilted", 24);
}

#[test]
fn iiwa14_gravity_torque_at_home() {
    let (model, chain) = load("iiwa14.xml");
    let q = model.key_qpos("start").unwrap().to_vec();
    let g = chain.gravity_torque(&q);
    // joint 2 holds the outstretched arm, joint 4 the forearm, with opposite signs
    assert!(g[1] < -40.0 && g[3] > 10.0, "g(home) = {g:?}");
    let hand = chain.hand_frame(&chain.placement(&q));
    assert!((hand.pos - nalgebra::Vector3::new(0.55, 0.0, 0.25)).norm() < 1e-5);
    // the nozzle points down
    assert!((hand.rot.column(2)[2] + 1.0).abs() < 1e-5);
}

/// The iiwa's redundancy: Sigma picks joint 3 (the elbow's turn about the upper arm).
const IIWA_SIGMA: [f64; 7] = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0];

/// A state of the iiwa within 0.5 rad of `home` on each joint.
fn near_home(rng: &mut Rng, home: &[f64], r: f64) -> Vec<f64> {
    home.iter().map(|h| h + rng.uniform(-r, r)).collect()
}

fn pose_task(chain: &Chain, q: &[f64]) -> (Pose, nalgebra::Vector3<f64>) {
    let hand = chain.hand_frame(&chain.placement(q));
    (Pose { rot: hand.rot }, hand.pos)
}

#[test]
fn iiwa14_null_vector_identities() {
    let (model, chain) = load("iiwa14.xml");
    let home = model.key_qpos("start").unwrap().to_vec();
    let mut rng = Rng::new(23);
    let mut worst = [0.0f64; 3];
    for _ in 0..200 {
        let q = near_home(&mut rng, &home, 0.5);
        let qd: Vec<f64> = (0..7).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let (task, _) = pose_task(&chain, &q);
        let p = chain.placement(&q);
        let j = chain.task_jacobian(&task, &p);
        let ns = NullSpace::new(&j, &IIWA_SIGMA, &q).unwrap();
        // J U = 0, |U| = 1, Sigma . U > 0, J J+ = I
        worst[0] = worst[0].max((&j * &ns.u).norm());
        worst[1] = worst[1].max((ns.u.norm() - 1.0).abs());
        assert!(ns.u[2] > 0.0, "Sigma . U = {}", ns.u[2]);
        worst[2] = worst[2].max((&j * &ns.jpinv - DMatrix::identity(6, 6)).norm());
        // J+'s columns orthogonal to U: with J J+ = I, the Moore-Penrose pseudo-inverse
        worst[2] = worst[2].max((ns.u.transpose() * &ns.jpinv).norm());
        // Udot against a central difference of U along qd
        let h = 1e-6;
        let u_at = |s: f64| {
            let qs: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * h * b).collect();
            let js = chain.task_jacobian(&task, &chain.placement(&qs));
            NullSpace::new(&js, &IIWA_SIGMA, &qs).unwrap().u
        };
        let fd = (u_at(1.0) - u_at(-1.0)) / (2.0 * h);
        let udot = ns.u_dot(&chain.task_jacobian_dot(&task, &p, &qd));
        assert!(
            (&udot - &fd).norm() <= 1e-6 * (1.0 + fd.norm()),
            "Udot {udot} against {fd}"
        );
    }
    assert!(
        worst.iter().all(|w| *w < 1e-12),
        "J U, |U| - 1, J J+ - I and U^T J+: {worst:?}"
    );
    // upright with every joint at zero, joints 1, 3, 5 and 7 turn about one line: J loses rank
    let upright = vec![0.0; 7];
    let (task, _) = pose_task(&chain, &upright);
    let j = chain.task_jacobian(&task, &chain.placement(&upright));
    let e = NullSpace::new(&j, &IIWA_SIGMA, &upright)
        .unwrap_err()
        .to_string();
    assert!(e.contains("singular configuration"), "{e}");
}

#[test]
fn iiwa14_inverse_kinematics_round_trips_on_its_branch() {
    let (model, chain) = load("iiwa14.xml");
    let home = model.key_qpos("start").unwrap().to_vec();
    let mut rng = Rng::new(24);
    let (mut worst, mut most_iterations) = (0.0f64, 0);
    for _ in 0..2000 {
        let q = near_home(&mut rng, &home, 0.5);
        let (task, target) = pose_task(&chain, &q);
        let rx: f64 = IIWA_SIGMA.iter().zip(&q).map(|(s, x)| s * x).sum();
        // a warm start as the previous sample along a path would give
        let start: Vec<f64> = q.iter().map(|x| x + rng.uniform(-0.05, 0.05)).collect();
        let solved = chain
            .inverse_kinematics(&task, &IIWA_SIGMA, &target, rx, &start)
            .unwrap();
        let err = solved
            .q
            .iter()
            .zip(&q)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        worst = worst.max(err);
        most_iterations = most_iterations.max(solved.iterations);
    }
    eprintln!("IK: worst {worst:e} rad, at most {most_iterations} iterations");
    assert!(worst < 1e-9, "IK returned q off by {worst:e} rad");
    assert!(
        most_iterations <= 8,
        "Newton took {most_iterations} iterations"
    );
}

#[test]
fn out_of_reach_and_wrong_redundancy_are_refused() {
    let (model, chain) = load("iiwa14.xml");
    let home = model.key_qpos("start").unwrap().to_vec();
    let (task, _) = pose_task(&chain, &home);
    let far = nalgebra::Vector3::new(2.0, 0.0, 0.3);
    let e = chain
        .inverse_kinematics(&task, &IIWA_SIGMA, &far, 0.0, &home)
        .unwrap_err();
    assert!(e.to_string().contains("did not converge"), "{e}");
    // the planar task leaves 5 redundant degrees of freedom on 7 joints
    let e = chain
        .inverse_kinematics(&Planar, &IIWA_SIGMA, &far, 0.0, &home)
        .unwrap_err();
    assert!(e.to_string().contains("exactly one redundant"), "{e}");
}

#[test]
fn rotation_vectors_hold_near_the_identity_and_near_a_half_turn() {
    use redundant_plan::multibody::task::rotation_vector;
    let axis = nalgebra::Vector3::new(0.3, -0.5, 0.81).normalize();
    for theta in [
        0.0,
        1e-8,
        0.7,
        2.5,
        std::f64::consts::PI - 1e-8,
        std::f64::consts::PI,
    ] {
        let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), theta);
        let v = rotation_vector(r.matrix());
        let want = axis * theta;
        let err = if theta == std::f64::consts::PI {
            // at exactly a half turn the axis's sign is free
            (v - want).norm().min((v + want).norm())
        } else {
            (v - want).norm()
        };
        assert!(err < 1e-7, "theta {theta}: {v} against {want}");
    }
}

#[test]
fn iiwa14_closed_form_inverse_kinematics_keeps_the_seeds_branch() {
    use redundant_plan::multibody::srs::Srs;
    let (model, chain) = load("iiwa14.xml");
    let home = model.key_qpos("start").unwrap().to_vec();
    let srs = Srs::of(&chain, &IIWA_SIGMA).expect("the iiwa is a spherical-revolute-spherical arm");
    let mut rng = Rng::new(25);
    let (mut worst, mut solved) = (0.0f64, 0);
    for _ in 0..2000 {
        let q = near_home(&mut rng, &home, 0.5);
        let (task, target) = pose_task(&chain, &q);
        let rot = task.rot;
        // a seed up to 0.2 rad away per joint (a step along the path gives about 1e-3, the bins'
        // table about 0.05)
        let step = rng.uniform(0.0, 0.2);
        let seed: Vec<f64> = q.iter().map(|x| x + rng.uniform(-step, step)).collect();
        let Some(got) = srs.solve(&target, &rot, q[2], &seed) else {
            continue;
        };
        solved += 1;
        let err = got
            .iter()
            .zip(&q)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        worst = worst.max(err);
    }
    eprintln!("closed form: {solved} of 2000 solved, worst {worst:e} rad");
    // near home (|q - home| <= 0.5 rad) no step degenerates
    assert_eq!(solved, 2000);
    assert!(
        worst < 1e-12,
        "the closed form returned q off by {worst:e} rad"
    );
    // no start: a target out of reach, a seed farther than 0.5 rad from the solution on its
    // branch, a seed of the wrong length
    let (task, target) = pose_task(&chain, &home);
    let rot = task.rot;
    let far = nalgebra::Vector3::new(2.0, 0.0, 0.3);
    assert!(srs.solve(&far, &rot, home[2], &home).is_none());
    let mut away = home.clone();
    away[0] += 0.8;
    assert!(srs.solve(&target, &rot, home[2], &away).is_none());
    assert!(srs.solve(&target, &rot, home[2], &home[..6]).is_none());
    assert!(srs.solve(&target, &rot, home[2], &home).is_some());
}

#[test]
fn the_closed_form_needs_spherical_joints_and_sigma_on_joint_3() {
    use redundant_plan::multibody::srs::Srs;
    let (_, chain) = load("iiwa14.xml");
    // Sigma on another joint, or on two
    let mut sigma = IIWA_SIGMA;
    sigma.swap(2, 3);
    assert!(Srs::of(&chain, &sigma).is_none());
    assert!(Srs::of(&chain, &[0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0]).is_none());
    // the elbow's link moved 1 cm off the shoulder's axes: they no longer meet
    let text = std::fs::read_to_string(common::root().join("models/iiwa14.xml")).unwrap();
    let shifted = text.replace(
        r#"<body name="link3" pos="0 0.2045 0""#,
        r#"<body name="link3" pos="0.01 0.2045 0""#,
    );
    assert_ne!(shifted, text);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("offset.xml");
    std::fs::write(&file, shifted).unwrap();
    let (_, offset) = load_file(&file);
    assert!(Srs::of(&offset, &IIWA_SIGMA).is_none());
    // a chain of another length
    let (_, arm3) = load("arm3.xml");
    assert!(Srs::of(&arm3, &[1.0, 1.0, 1.0]).is_none());
}

#[test]
fn the_axis_task_frees_the_turn_about_the_nozzle_and_its_jacobian_is_its_errors_rate() {
    use nalgebra::{Rotation3, Unit, Vector3};
    use redundant_plan::multibody::robot::Robot;
    use redundant_plan::multibody::task::{Axis, Task};
    use redundant_plan::multibody::Frame;
    let held = Rotation3::from_euler_angles(0.3, -0.2, 0.5).into_inner();
    let task = Axis::along(&held);
    let at = |rot| Frame {
        rot,
        pos: Vector3::zeros(),
    };
    // the hand tilted by theta about e1: the turn back to the held axis is -theta about e1
    let theta = 0.1;
    let tilt = Rotation3::from_axis_angle(&Unit::new_normalize(task.e1), theta).into_inner();
    let e = task.error(&at(tilt * held), &Vector3::zeros());
    assert!((e[3] + theta).abs() < 1e-12 && e[4].abs() < 1e-12, "{e:?}");
    // a turn about the nozzle's own axis costs nothing: the task's five entries stay 0
    let spin = Rotation3::from_axis_angle(&Unit::new_normalize(task.axis), 0.7).into_inner();
    let e = task.error(&at(spin * held), &Vector3::zeros());
    assert!(e[..5].iter().all(|v| v.abs() < 1e-12), "{e:?}");
    // on the UR5e at its start key, holding the nozzle's axis there: the task Jacobian is minus
    // the rate of the task error (central differences, step 1e-6 rad)
    let model = Model::from_xml(&common::root().join("models/ur5e.xml")).unwrap();
    let robot = Robot::from_model(&model).unwrap();
    let chain = &robot.chain;
    let q0 = robot.start.clone().unwrap();
    let p0 = chain.placement(&q0);
    let hand = chain.hand_frame(&p0);
    let task = robot.task.held_at(&hand.rot);
    assert_eq!(task.rows(), 5);
    let j = chain.task_jacobian(task.as_ref(), &p0);
    let h = 1e-6;
    for c in 0..q0.len() {
        let error_at = |d: f64| {
            let mut q = q0.clone();
            q[c] += d;
            chain.task_error(task.as_ref(), &chain.placement(&q), &hand.pos)
        };
        let rate = (error_at(h) - error_at(-h)) / (2.0 * h);
        for r in 0..5 {
            assert!(
                (rate[r] + j[(r, c)]).abs() < 1e-6,
                "joint {} row {r}: -de/dq {} vs J {}",
                c + 1,
                -rate[r],
                j[(r, c)]
            );
        }
    }
}
