//! Dynamics of src/arm.rs against MuJoCo: M against mj_fullM, H against qfrc_bias, the inverse
//! dynamics with viscous friction against mj_inverse, and the Coulomb term against MuJoCo's
//! friction constraint rows on moving joints.

use crate::common;

use common::Rng;
use redundant_plan::arm::Vec3;
use redundant_plan::mujoco::{Data, Model};

fn set_state(data: &mut Data, q: &Vec3, qd: &Vec3) {
    data.qpos_mut().copy_from_slice(q.as_slice());
    data.qvel_mut().copy_from_slice(qd.as_slice());
}

#[test]
fn mass_matrix_and_bias_match_mujoco() {
    let (model, arm) = common::load();
    let mut data = Data::new(&model);
    let mut rng = Rng::new(10);
    let (mut worst_m, mut worst_h) = (0.0f64, 0.0f64);
    for _ in 0..200 {
        let (q, qd) = (
            rng.vec3(-std::f64::consts::PI, std::f64::consts::PI),
            rng.vec3(-14.0, 14.0),
        );
        set_state(&mut data, &q, &qd);
        data.forward().unwrap();
        let m_mj = data.full_mass_matrix();
        let m = arm.mass_matrix(&q);
        for i in 0..3 {
            for j in 0..3 {
                worst_m = worst_m.max((m[(i, j)] - m_mj[(i, j)]).abs());
            }
            worst_h = worst_h.max((arm.coriolis(&q, &qd)[i] - data.qfrc_bias()[i]).abs());
        }
    }
    assert!(worst_m <= 1e-10, "max |M - mj_fullM| = {worst_m:e}");
    assert!(worst_h <= 1e-10, "max |H - qfrc_bias| = {worst_h:e}");
}

/// The arm model with the Coulomb friction rows removed, so mj_inverse holds M qdd + H + b qd.
fn viscous_only_model() -> Model {
    let text = std::fs::read_to_string(common::model_path()).unwrap();
    let stripped = regex_free_strip(&text, "frictionloss=\"");
    let path = std::env::temp_dir().join(format!("rp-viscous-{}.xml", std::process::id()));
    std::fs::write(&path, stripped).unwrap();
    Model::from_xml(&path).unwrap()
}

/// Removes every attribute that starts with `attr` (e.g. `frictionloss="0.1"`).
fn regex_free_strip(text: &str, attr: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(i) = rest.find(attr) {
        out.push_str(&rest[..i]);
        let after = &rest[i + attr.len()..];
        let close = after.find('"').unwrap();
        rest = &after[close + 1..];
    }
    out.push_str(rest);
    out
}

#[test]
fn inverse_dynamics_with_viscous_friction_matches_mj_inverse() {
    let (_, arm) = common::load();
    let model = viscous_only_model();
    let mut data = Data::new(&model);
    let mut rng = Rng::new(11);
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let (q, qd, qdd) = (
            rng.vec3(-std::f64::consts::PI, std::f64::consts::PI),
            rng.vec3(-10.0, 10.0),
            rng.vec3(-200.0, 200.0),
        );
        set_state(&mut data, &q, &qd);
        data.qacc_mut().copy_from_slice(qdd.as_slice());
        data.inverse().unwrap();
        // planner's (1) without the Coulomb term (that model has none)
        let viscous = Vec3::from_fn(|i, _| arm.viscous[i] * qd[i]);
        let tau = arm.mass_matrix(&q) * qdd + arm.coriolis(&q, &qd) + viscous;
        for i in 0..3 {
            worst = worst.max((tau[i] - data.qfrc_inverse()[i]).abs());
        }
    }
    assert!(worst <= 1e-10, "max |tau - qfrc_inverse| = {worst:e}");
}

/// Random signs (each +1 or -1).
fn signs(rng: &mut Rng) -> Vec3 {
    Vec3::from_fn(|_, _| {
        if rng.uniform(0.0, 1.0) < 0.5 {
            -1.0
        } else {
            1.0
        }
    })
}

#[test]
fn coulomb_term_matches_mujoco_friction_rows_on_moving_joints() {
    // Drive the real model (stiff frictionloss rows) with the planner's torque (1) for a target
    // acceleration: MuJoCo's friction rows must then deliver exactly -c sign(qd) and the
    // resulting qacc must be the target.
    let (model, arm) = common::load();
    let mut data = Data::new(&model);
    let mut rng = Rng::new(12);
    let mut worst_qacc = 0.0f64;
    for _ in 0..200 {
        let q = rng.vec3(-3.0, 3.0);
        let qd = rng.vec3(0.05, 5.0).component_mul(&signs(&mut rng));
        let qdd = rng.vec3(-100.0, 100.0);
        let tau = arm.inverse_dynamics(&q, &qd, &qdd);
        set_state(&mut data, &q, &qd);
        // applied directly as joint torque: the motors' force range would clip large values
        data.ctrl_mut().fill(0.0);
        data.qfrc_applied_mut().copy_from_slice(tau.as_slice());
        data.forward().unwrap();
        assert_eq!(data.nefc(), 3, "one friction row per joint");
        for i in 0..3 {
            let coulomb = arm.coulomb[i] * qd[i].signum();
            let mj = -data.qfrc_constraint()[i];
            assert!(
                (mj - coulomb).abs() <= 1e-3 * arm.coulomb[i],
                "joint {}: MuJoCo {mj} vs c sign(qd) {coulomb}",
                i + 1
            );
            // viscous part: qfrc_passive = -b qd exactly
            assert!((data.qfrc_passive()[i] + arm.viscous[i] * qd[i]).abs() < 1e-14);
            worst_qacc = worst_qacc.max((data.qacc()[i] - qdd[i]).abs());
        }
    }
    assert!(
        worst_qacc < 1e-3 * 100.0,
        "max |qacc - target| = {worst_qacc:e} rad/s^2"
    );
}

#[test]
fn nan_state_is_an_error_not_a_silent_reset() {
    let (model, _) = common::load();
    let mut data = Data::new(&model);
    data.qpos_mut()[1] = f64::NAN;
    let err = data.step().unwrap_err().to_string();
    assert!(err.contains("BADQPOS"), "{err}");
    // the next step of a clean state succeeds again
    data.reset();
    data.step().unwrap();
}
