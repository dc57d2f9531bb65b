//! models/arm3.xml against the paper's Table I, value by value. This is the only place that
//! holds Table I's numbers: the code reads the arm from the model.

use crate::common;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

fn assert_row(what: &str, got: [f64; 3], want: [f64; 3]) {
    for i in 0..3 {
        assert!(
            close(got[i], want[i]),
            "{what} joint/link {}: model {} vs Table I {}",
            i + 1,
            got[i],
            want[i]
        );
    }
}

#[test]
fn model_matches_table_1() {
    let (model, arm) = common::load();
    assert_row("length [m]", arm.length, [0.200, 0.150, 0.050]);
    assert_row("mass [kg]", arm.mass, [0.228, 0.119, 0.087]);
    assert_row(
        "centre of gravity [m]",
        arm.com.map(|c| c[0]),
        [0.0958, 0.0749, 0.0036],
    );
    assert_row(
        "centre of gravity off-axis [m]",
        arm.com.map(|c| c[1]),
        [0.0; 3],
    );
    assert_row("inertia [kg m^2]", arm.inertia, [174.0e-5, 50.8e-5, 3.2e-5]);
    assert_row("armature [kg m^2]", arm.armature, [0.0; 3]);
    assert_row(
        "torque limit [N m]",
        arm.torque_limit,
        [0.900, 0.550, 0.305],
    );
    assert_row(
        "velocity limit [rad/s]",
        arm.velocity_limit,
        [8.38, 8.38, 13.98],
    );
    assert_row("Coulomb friction [N m]", arm.coulomb, [0.1, 0.3, 0.2]);
    assert_row(
        "viscous friction [N m s/rad]",
        arm.viscous,
        [0.10, 0.10, 0.02],
    );
    for i in 0..3 {
        assert!(
            arm.peak_torque[i] > arm.torque_limit[i],
            "motor {} peak must exceed the planning limit",
            i + 1
        );
    }
    assert!(model.contacts_disabled(), "contacts must be off");
    assert!(
        model.timestep() <= 1e-4,
        "physics timestep must be 0.1 ms or finer"
    );
}

#[test]
fn model_friction_is_made_stiff() {
    // DESIGN.md: solreffriction="0.0002 1" solimpfriction="0.99 0.999 0.001" on every joint.
    let text = std::fs::read_to_string(common::model_path()).unwrap();
    assert!(text.contains(r#"solreffriction="0.0002 1""#));
    assert!(text.contains(r#"solimpfriction="0.99 0.999 0.001""#));
}

#[test]
fn model_that_is_not_the_arm_is_refused() {
    let dir = std::env::temp_dir().join(format!("rp-model-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("two_links.xml");
    std::fs::write(
        &bad,
        r#"<mujoco><worldbody><body><joint type="hinge" axis="0 0 1"/><geom size="0.01"/>
           <body pos="0.1 0 0"><joint type="hinge" axis="0 0 1"/><geom size="0.01"/></body></body>
           </worldbody></mujoco>"#,
    )
    .unwrap();
    let err = redundant_plan::arm::Arm::from_file(&bad)
        .unwrap_err()
        .to_string();
    assert!(err.contains("need 3 links"), "{err}");
    let broken = dir.join("broken.xml");
    std::fs::write(
        &broken,
        "<mujoco><worldbody><body><joint type=\"nonsense\"/></body></worldbody></mujoco>",
    )
    .unwrap();
    let err = redundant_plan::arm::Arm::from_file(&broken)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("MuJoCo could not load") && err.len() > 40,
        "MuJoCo's own text expected: {err}"
    );
}
