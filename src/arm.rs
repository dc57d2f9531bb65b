//! The planar 3R arm: forward and inverse kinematics, the Jacobian J (2x3) and Jdot·qd,
//! the inertia matrix M(q), Coriolis/centrifugal torques H(q, qd), friction d(qd) and the
//! inverse dynamics (1) tau = M qdd + H + g + d, with g = 0 in the horizontal plane.
//!
//! The arm is read from the MJCF model through MuJoCo ([`Arm::from_model`]), so the file is the
//! single source of truth. Conventions: relative joint angles; theta_i = q1 + ... + qi is the
//! absolute angle of link i; e_i = (cos theta_i, sin theta_i); every joint turns about +z.

use crate::error::{Error, Result};
use crate::mujoco::{Model, ObjType};
use nalgebra::{Matrix2x3, Matrix3, Vector2, Vector3};
use std::path::Path;

/// Joint-space vector (3), rad, rad/s, rad/s^2 or N m depending on use.
pub type Vec3 = Vector3<f64>;
/// Task-space vector (2): hand position, m, or its derivatives.
pub type Vec2 = Vector2<f64>;
/// Jacobian shape: 2 x 3.
pub type Mat23 = Matrix2x3<f64>;
/// Joint-space matrix: 3 x 3.
pub type Mat3 = Matrix3<f64>;

/// Which solution of the two-link (shoulder-elbow) sub-chain inverse kinematics to take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Elbow {
    /// q2 >= 0 (elbow bends counter-clockwise).
    Positive,
    /// q2 < 0 (elbow bends clockwise).
    Negative,
}

impl Elbow {
    /// Both branches, positive first.
    pub const BOTH: [Elbow; 2] = [Elbow::Positive, Elbow::Negative];

    /// The branch that configuration `q` lies on.
    pub fn of(q: &Vec3) -> Elbow {
        if q[1] >= 0.0 {
            Elbow::Positive
        } else {
            Elbow::Negative
        }
    }
}

/// Parameters of the planar 3-link arm (Table I), as read from the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Arm {
    /// Link lengths l_i, m (the hand is the tip of link 3).
    pub length: [f64; 3],
    /// Link masses m_i, kg.
    pub mass: [f64; 3],
    /// Centre of gravity of each link in its own frame (x along the link), m.
    pub com: [[f64; 2]; 3],
    /// Link inertia about its centre of gravity, about z, kg m^2 (the rotor's is `armature`).
    pub inertia: [f64; 3],
    /// Rotor (armature) inertia added on the diagonal of M, kg m^2.
    pub armature: [f64; 3],
    /// Coulomb friction c_i, N m.
    pub coulomb: [f64; 3],
    /// Viscous friction b_i, N m s/rad.
    pub viscous: [f64; 3],
    /// Planning torque limits tau_lim (11), N m.
    pub torque_limit: [f64; 3],
    /// Joint velocity limits qd_lim (12), rad/s.
    pub velocity_limit: [f64; 3],
    /// Motor peak torque (actuator force range), N m; above `torque_limit`.
    pub peak_torque: [f64; 3],
}

fn field(name: impl Into<String>, reason: impl Into<String>) -> Error {
    Error::ModelField {
        field: name.into(),
        reason: reason.into(),
    }
}

fn numeric3(model: &Model, name: &str) -> Result<[f64; 3]> {
    let v = model
        .numeric(name)
        .ok_or_else(|| field(format!("numeric {name}"), "missing <custom><numeric>"))?;
    match v {
        [a, b, c] if v.iter().all(|x| x.is_finite() && *x > 0.0) => Ok([*a, *b, *c]),
        _ => Err(field(
            format!("numeric {name}"),
            format!("needs 3 positive values, got {v:?}"),
        )),
    }
}

/// Checks that the model is a serial planar chain world -> link1 -> link2 -> link3 of z hinges.
fn check_planar_chain(model: &Model) -> Result<()> {
    if model.nbody() != 4 || model.njnt() != 3 || model.nv() != 3 || model.nq() != 3 {
        return Err(field(
            "bodies/joints",
            format!(
                "need 3 links with one hinge each, got {} bodies, {} joints",
                model.nbody().saturating_sub(1),
                model.njnt()
            ),
        ));
    }
    let (parent, jbody, jtype) = (model.body_parentid(), model.jnt_bodyid(), model.jnt_type());
    for j in 0..3 {
        if parent[j + 1] != j as i32 || jbody[j] != (j + 1) as i32 || jtype[j] != 3 {
            return Err(field(
                format!("joint {}", j + 1),
                "must be a hinge on link j, child of link j-1",
            ));
        }
        let axis = &model.jnt_axis()[3 * j..3 * j + 3];
        let pos = &model.jnt_pos()[3 * j..3 * j + 3];
        if axis[0].abs() > 1e-12
            || axis[1].abs() > 1e-12
            || axis[2] < 0.0
            || pos.iter().any(|p| *p != 0.0)
        {
            return Err(field(
                format!("jnt_axis[{j}]"),
                format!("must be +z at the body origin, got axis {axis:?} pos {pos:?}"),
            ));
        }
    }
    Ok(())
}

/// Reads a point of a body frame that must lie on the link's x axis (y = z = 0), m.
fn on_link_axis(name: String, p: &[f64]) -> Result<f64> {
    if p[1].abs() > 1e-12 || p[2].abs() > 1e-12 || p[0] <= 0.0 {
        return Err(field(
            name,
            format!("must lie on the link's +x axis, got {p:?}"),
        ));
    }
    Ok(p[0])
}

/// Inertia about the world z axis of a principal inertia `diag` in frame `quat` (w, x, y, z).
fn inertia_zz(diag: &[f64], quat: &[f64]) -> f64 {
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        quat[0], quat[1], quat[2], quat[3],
    ));
    let r = q.to_rotation_matrix();
    // I_zz = sum_k I_k R[2][k]^2
    (0..3).map(|k| diag[k] * r[(2, k)] * r[(2, k)]).sum()
}

/// The model file used when none is named: the Table I arm.
pub const DEFAULT_MODEL: &str = "models/arm3.xml";

impl Arm {
    /// Loads the MJCF file and reads the arm from it. Returns the model too (the simulator
    /// and the tests use it).
    pub fn from_file(path: &Path) -> Result<(Model, Arm)> {
        let model = Model::from_xml(path)?;
        let arm = Arm::from_model(&model)?;
        Ok((model, arm))
    }

    /// Reads the arm's parameters from a loaded model; refuses models that are not a planar
    /// 3R chain with a `hand` site at the tip of link 3 and the custom limit numerics.
    pub fn from_model(model: &Model) -> Result<Arm> {
        check_planar_chain(model)?;
        let g = model.gravity();
        if g[0].abs() > 1e-12 || g[1].abs() > 1e-12 {
            return Err(field(
                "option gravity",
                format!("must be along z (horizontal arm), got {g:?}"),
            ));
        }
        let site = model
            .name2id(ObjType::Site, "hand")
            .ok_or_else(|| field("site hand", "missing"))?;
        if model.site_bodyid()[site] != 3 {
            return Err(field("site hand", "must be on link3"));
        }
        let (bpos, ipos) = (model.body_pos(), model.body_ipos());
        let mut arm = Arm {
            length: [0.0; 3],
            mass: [0.0; 3],
            com: [[0.0; 2]; 3],
            inertia: [0.0; 3],
            armature: [0.0; 3],
            coulomb: [0.0; 3],
            viscous: [0.0; 3],
            torque_limit: numeric3(model, "torque_limit")?,
            velocity_limit: numeric3(model, "velocity_limit")?,
            peak_torque: [0.0; 3],
        };
        for i in 0..3 {
            let b = i + 1;
            arm.length[i] = if i < 2 {
                on_link_axis(
                    format!("body_pos[{}]", b + 1),
                    &bpos[3 * (b + 1)..3 * (b + 2)],
                )?
            } else {
                on_link_axis(
                    "site_pos[hand]".into(),
                    &model.site_pos()[3 * site..3 * site + 3],
                )?
            };
            arm.mass[i] = model.body_mass()[b];
            arm.com[i] = [ipos[3 * b], ipos[3 * b + 1]];
            arm.inertia[i] = inertia_zz(
                &model.body_inertia()[3 * b..3 * b + 3],
                &model.body_iquat()[4 * b..4 * b + 4],
            );
            arm.armature[i] = model.dof_armature()[i];
            arm.coulomb[i] = model.dof_frictionloss()[i];
            arm.viscous[i] = model.dof_damping()[i];
        }
        check_physics(&arm)?;
        let peaks = actuator_peaks(model, 3)?;
        arm.peak_torque = [peaks[0], peaks[1], peaks[2]];
        Ok(arm)
    }
}

/// Every mass, inertia (link and rotor) and friction coefficient is finite and not negative
/// (a negative damping would feed energy in; MuJoCo accepts it), each named by its joint or
/// body.
fn check_physics(arm: &Arm) -> Result<()> {
    for i in 0..3 {
        let values = [
            (format!("joint {} damping", i + 1), arm.viscous[i]),
            (format!("joint {} frictionloss", i + 1), arm.coulomb[i]),
            (format!("joint {} armature", i + 1), arm.armature[i]),
            (format!("link {} body mass", i + 1), arm.mass[i]),
            (format!("link {} body inertia", i + 1), arm.inertia[i]),
        ];
        for (name, v) in values {
            if !(v.is_finite() && v >= 0.0) {
                let why = format!("must be finite and not negative, got {v}");
                return Err(field(name, why));
            }
        }
    }
    Ok(())
}

/// Peak torque per joint from the actuators' force ranges (n values), N m: one motor per
/// joint, gear 1, a symmetric range.
pub fn actuator_peaks(model: &Model, n: usize) -> Result<Vec<f64>> {
    if model.nu() != n {
        return Err(field(
            "actuator",
            format!("need one motor per joint, got {}", model.nu()),
        ));
    }
    let (range, gear) = (model.actuator_forcerange(), model.actuator_gear());
    (0..n)
        .map(|i| {
            let (lo, hi) = (range[2 * i], range[2 * i + 1]);
            if (gear[6 * i] - 1.0).abs() > 1e-12 || hi <= 0.0 || (lo + hi).abs() > 1e-12 {
                return Err(field(
                    format!("actuator {}", i + 1),
                    format!(
                        "need gear 1 and a symmetric forcerange, got gear {} range [{lo}, {hi}]",
                        gear[6 * i]
                    ),
                ));
            }
            Ok(hi)
        })
        .collect()
}

/// Link directions and joint positions of a configuration, computed once and shared by the
/// kinematics and dynamics functions (`*_of`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Unit vectors e_i = (cos theta_i, sin theta_i) of the links.
    pub e: [Vec2; 3],
    /// Joint positions p_1..p_3 and the hand p_4, m.
    pub p: [Vec2; 4],
}

impl Pose {
    /// Relative joint angles (3), rad, for Sigma = [1, 1, 1] and redundant pose rx:
    /// q1 = atan2(e1) in (-pi, pi], q2 = angle from e1 to e2 in (-pi, pi], q3 = rx - q1 - q2.
    pub fn joint_angles(&self, rx: f64) -> Vec3 {
        let [e1, e2, _] = self.e;
        let q1 = e1.y.atan2(e1.x);
        let q2 = (e1.x * e2.y - e1.y * e2.x).atan2(e1.dot(&e2));
        Vec3::new(q1, q2, rx - q1 - q2)
    }
}

/// z x v for a planar vector v: (-v_y, v_x).
fn perp(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

impl Arm {
    /// The pose of configuration q (3), rad.
    pub fn pose(&self, q: &Vec3) -> Pose {
        let mut theta = 0.0;
        let mut e = [Vec2::zeros(); 3];
        let mut p = [Vec2::zeros(); 4];
        for i in 0..3 {
            theta += q[i];
            e[i] = Vec2::new(theta.cos(), theta.sin());
            // p_{i+1} = p_i + l_i e_i
            p[i + 1] = p[i] + self.length[i] * e[i];
        }
        Pose { e, p }
    }

    /// Centre of gravity of link i in the world, m: c_i = p_i + R(theta_i) com_i.
    fn com_world(&self, pose: &Pose, i: usize) -> Vec2 {
        let [cx, cy] = self.com[i];
        pose.p[i] + cx * pose.e[i] + cy * perp(pose.e[i])
    }

    /// Forward kinematics r = P(q) (2): the hand position, m.
    pub fn forward_kinematics(&self, q: &Vec3) -> Vec2 {
        self.pose(q).p[3]
    }

    /// Positions of joints 1, 2, 3 and of the hand, m (for drawing and checks).
    pub fn joint_positions(&self, q: &Vec3) -> [Vec2; 4] {
        self.pose(q).p
    }

    /// Hand Jacobian J = dr/dq^T (2): 2x3, m/rad. Column j is z x (p_hand - p_j).
    pub fn jacobian_of(&self, pose: &Pose) -> Mat23 {
        Mat23::from_columns(&[0, 1, 2].map(|j| perp(pose.p[3] - pose.p[j])))
    }

    /// Time derivative of the Jacobian, Jdot (2x3, m/(rad s)), along the joint velocity qd.
    pub fn jacobian_dot_of(&self, pose: &Pose, qd: &Vec3) -> Mat23 {
        let w = [qd[0], qd[0] + qd[1], qd[0] + qd[1] + qd[2]];
        // velocity of p_k: v_k = sum_{i<k} w_i l_i z x e_i
        let mut v = [Vec2::zeros(); 4];
        for i in 0..3 {
            v[i + 1] = v[i] + w[i] * self.length[i] * perp(pose.e[i]);
        }
        // Jdot column j = z x (v_hand - v_j)
        Mat23::from_columns(&[0, 1, 2].map(|j| perp(v[3] - v[j])))
    }

    /// Jdot·qd (2), m/s^2: the hand acceleration at qdd = 0, -sum_i l_i w_i^2 e_i.
    pub fn jacobian_dot_qd_of(&self, pose: &Pose, qd: &Vec3) -> Vec2 {
        let w = [qd[0], qd[0] + qd[1], qd[0] + qd[1] + qd[2]];
        (0..3).fold(Vec2::zeros(), |acc, i| {
            acc - self.length[i] * w[i] * w[i] * pose.e[i]
        })
    }

    /// Inner and outer radius of the hand's reachable annulus around the base, m.
    pub fn reach(&self) -> (f64, f64) {
        let [l1, l2, l3] = self.length;
        ((((l1 - l2).abs()) - l3).max(0.0), l1 + l2 + l3)
    }

    /// Closed-form inverse kinematics q = P^-1(r, Rx) (4) for Sigma = [1, 1, 1]: the wrist
    /// w = r - l3 (cos Rx, sin Rx) is placed by the two-link sub-chain on the chosen elbow branch.
    /// Returns q (3), rad, with q1 in (-pi, pi] and q3 = Rx - q1 - q2; errors when the wrist is
    /// out of the sub-chain's reach.
    pub fn inverse_kinematics(&self, r: &Vec2, rx: f64, elbow: Elbow) -> Result<Vec3> {
        self.inverse_kinematics_pose(r, rx, elbow)
            .map(|pose| pose.joint_angles(rx))
    }

    /// As [`Arm::inverse_kinematics`] but returns the pose of the solution, built from the same
    /// intermediate values without further trigonometry ([`Pose::joint_angles`] gives q).
    pub fn inverse_kinematics_pose(&self, r: &Vec2, rx: f64, elbow: Elbow) -> Result<Pose> {
        let [l1, l2, l3] = self.length;
        let e3 = Vec2::new(rx.cos(), rx.sin());
        let w = r - l3 * e3;
        // cos q2 = (|w|^2 - l1^2 - l2^2) / (2 l1 l2)
        let c2 = (w.norm_squared() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        if !(-1.0..=1.0).contains(&c2) || !c2.is_finite() {
            return Err(Error::Unreachable {
                s: f64::NAN,
                x: r.x,
                y: r.y,
                reason: format!(
                    "wrist at {:.4} m from the base for Rx = {rx:.4} rad, links 1-2 reach {:.4}..{:.4} m",
                    w.norm(),
                    (l1 - l2).abs(),
                    l1 + l2
                ),
            });
        }
        let s2 = (1.0 - c2 * c2).sqrt() * if elbow == Elbow::Positive { 1.0 } else { -1.0 };
        // e1 = R(-beta) w/|w| with tan beta = l2 sin q2 / (l1 + l2 cos q2); then e2 = (w - l1 e1)/l2
        let (a, b) = (l1 + l2 * c2, l2 * s2);
        let e1 = Vec2::new(a * w.x + b * w.y, a * w.y - b * w.x) / w.norm_squared();
        let e2 = (w - l1 * e1) / l2;
        let p = [Vec2::zeros(), l1 * e1, w, *r];
        Ok(Pose { e: [e1, e2, e3], p })
    }

    /// Inertia matrix M(q) of (1): 3x3, kg m^2.
    /// M = sum_i m_i Jc_i^T Jc_i + I_i Jw_i^T Jw_i, with Jc_i[:, j] = z x (c_i - p_j) for j <= i.
    pub fn mass_matrix_of(&self, pose: &Pose) -> Mat3 {
        let mut m = Mat3::from_diagonal(&Vec3::from(self.armature));
        for i in 0..3 {
            let c = self.com_world(pose, i);
            for j in 0..=i {
                let dj = perp(c - pose.p[j]);
                for k in 0..=i {
                    let dk = perp(c - pose.p[k]);
                    m[(j, k)] += self.mass[i] * dj.dot(&dk) + self.inertia[i];
                }
            }
        }
        m
    }

    /// Coriolis and centrifugal torques H(q, qd) of (1) (3), N m:
    /// H_k = sum_i m_i (z x (c_i - p_k)) · a_i for k <= i, with a_i the acceleration of c_i at
    /// qdd = 0, a_i = -sum_{j<i} l_j w_j^2 e_j - w_i^2 R(theta_i) com_i.
    pub fn coriolis_of(&self, pose: &Pose, qd: &Vec3) -> Vec3 {
        let w = [qd[0], qd[0] + qd[1], qd[0] + qd[1] + qd[2]];
        let mut h = Vec3::zeros();
        let mut a_joint = Vec2::zeros();
        for (i, wi) in w.iter().enumerate() {
            let c = self.com_world(pose, i);
            let a = a_joint - wi * wi * (c - pose.p[i]);
            for k in 0..=i {
                h[k] += self.mass[i] * perp(c - pose.p[k]).dot(&a);
            }
            a_joint -= self.length[i] * wi * wi * pose.e[i];
        }
        h
    }

    /// Hand Jacobian J (2x3, m/rad) at q (3), rad; see [`Arm::jacobian_of`].
    pub fn jacobian(&self, q: &Vec3) -> Mat23 {
        self.jacobian_of(&self.pose(q))
    }

    /// Jdot (2x3) at q along qd; see [`Arm::jacobian_dot_of`].
    pub fn jacobian_dot(&self, q: &Vec3, qd: &Vec3) -> Mat23 {
        self.jacobian_dot_of(&self.pose(q), qd)
    }

    /// M(q) (3x3), kg m^2; see [`Arm::mass_matrix_of`].
    pub fn mass_matrix(&self, q: &Vec3) -> Mat3 {
        self.mass_matrix_of(&self.pose(q))
    }

    /// H(q, qd) (3), N m; see [`Arm::coriolis_of`].
    pub fn coriolis(&self, q: &Vec3, qd: &Vec3) -> Vec3 {
        self.coriolis_of(&self.pose(q), qd)
    }

    /// Friction d(qd) = c ⊙ sign(qd) + b ⊙ qd (Table I), sign(0) = 0: 3, N m.
    pub fn friction(&self, qd: &Vec3) -> Vec3 {
        Vec3::from_fn(|i, _| self.coulomb[i] * sign(qd[i]) + self.viscous[i] * qd[i])
    }

    /// Inverse dynamics (1): tau = M(q) qdd + H(q, qd) + d(qd) (g = 0 in the horizontal plane): 3, N m.
    pub fn inverse_dynamics(&self, q: &Vec3, qd: &Vec3, qdd: &Vec3) -> Vec3 {
        self.mass_matrix(q) * qdd + self.coriolis(q, qd) + self.friction(qd)
    }
}

/// sign with sign(0) = 0 (the friction convention of DESIGN.md).
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Wraps an angle into (-pi, pi], rad.
pub fn wrap_pi(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let w = a - two_pi * (a / two_pi).round();
    if w <= -std::f64::consts::PI {
        w + two_pi
    } else {
        w
    }
}
