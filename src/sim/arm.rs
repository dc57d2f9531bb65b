//! The arm as the harness and its reports see it, for any number of joints: the joints' limits
//! and motors, the servo gains a model may declare, and where the hand is in the path's work
//! frame (its x-y plane holds the 2-D path; for the Table I arm, the base's plane).

use crate::arm::{actuator_peaks, Arm, Vec3};
use crate::error::{Error, Result};
use crate::mujoco::Model;
use crate::multibody::robot::{numeric, Robot};
use crate::path::WorkFrame;
use nalgebra::{Matrix3, Vector3};

/// How the hand's place is computed.
#[derive(Debug, Clone)]
enum Kinematics {
    /// The Table I arm's closed forms; the work plane is the base's x-y plane.
    Planar(Box<Arm>),
    /// Any other arm: its chain from the model, and the work frame (origin, m, in the base
    /// frame; rotation frame -> base, 3x3).
    Chain {
        robot: Box<Robot>,
        origin: Vector3<f64>,
        rot: Matrix3<f64>,
    },
}

/// An arm of n joints as the harness runs it.
#[derive(Debug, Clone)]
pub struct SimArm {
    /// Planning torque limit per joint (n), N m: the harness gate.
    pub torque_limit: Vec<f64>,
    /// Joint speed limit (n), rad/s.
    pub velocity_limit: Vec<f64>,
    /// Motor peak torque (n; the actuators' force range), N m: where the servo saturates.
    pub peak_torque: Vec<f64>,
    /// Velocity-loop gains the model declares (`servo_kp`, N m s/rad, and `servo_ki`, N m/rad,
    /// n values each), if it does.
    pub servo_gains: Option<(Vec<f64>, Vec<f64>)>,
    kinematics: Kinematics,
}

impl SimArm {
    /// The Table I arm (no gains declared: the harness's defaults apply).
    pub fn planar(arm: &Arm) -> SimArm {
        SimArm {
            torque_limit: arm.torque_limit.to_vec(),
            velocity_limit: arm.velocity_limit.to_vec(),
            peak_torque: arm.peak_torque.to_vec(),
            servo_gains: None,
            kinematics: Kinematics::Planar(Box::new(arm.clone())),
        }
    }

    /// The arm of a loaded model: the Table I arm where `arm::Arm` reads it, else the chain of
    /// a model with one redundant DOF (`multibody::robot`), its path's work frame `frame`
    /// (the base frame when `None`). Its servo gains, if it declares them.
    pub fn from_model(model: &Model, frame: Option<WorkFrame>) -> Result<SimArm> {
        let mut arm = match Arm::from_model(model) {
            Ok(arm) => SimArm::planar(&arm),
            Err(planar) => {
                let robot = match Robot::from_model(model) {
                    Ok(r) if r.task.name() == "planar" && r.chain.dof() == 3 => return Err(planar),
                    Ok(r) => r,
                    Err(_) if model.njnt() == 3 => return Err(planar),
                    Err(e) => return Err(e),
                };
                let frame = frame.unwrap_or(WorkFrame::BASE);
                let n = robot.chain.dof();
                SimArm {
                    torque_limit: robot.torque_limit.clone(),
                    velocity_limit: robot.velocity_limit.clone(),
                    peak_torque: actuator_peaks(model, n)?,
                    servo_gains: None,
                    kinematics: Kinematics::Chain {
                        robot: Box::new(robot),
                        origin: Vector3::from(frame.origin),
                        rot: frame.rotation(),
                    },
                }
            }
        };
        let n = arm.joints();
        let gain = |name| numeric(model, name, n, |g| g.is_finite() && g >= 0.0, "gains >= 0");
        arm.servo_gains = match (gain("servo_kp")?, gain("servo_ki")?) {
            (Some(kp), Some(ki)) => Some((kp, ki)),
            (None, None) => None,
            _ => {
                return Err(Error::ModelField {
                    field: "numeric servo_kp / servo_ki".into(),
                    reason: "declare both velocity-loop gains or neither".into(),
                })
            }
        };
        Ok(arm)
    }

    /// The number of joints n.
    pub fn joints(&self) -> usize {
        self.torque_limit.len()
    }

    /// The Table I arm, when this is it.
    pub fn planar_arm(&self) -> Option<&Arm> {
        match &self.kinematics {
            Kinematics::Planar(arm) => Some(arm),
            Kinematics::Chain { .. } => None,
        }
    }

    /// The hand's position at q (n, rad) in the work frame (3), m: x, y in the path's plane,
    /// z off it.
    pub fn hand(&self, q: &[f64]) -> Vector3<f64> {
        match &self.kinematics {
            Kinematics::Planar(arm) => {
                let p = arm.forward_kinematics(&Vec3::from_column_slice(q));
                Vector3::new(p.x, p.y, 0.0)
            }
            Kinematics::Chain { robot, origin, rot } => {
                let chain = &robot.chain;
                to_work(origin, rot, &chain.hand_frame(&chain.placement(q)).pos)
            }
        }
    }

    /// The hand's speed |Jp qd| at q (n, rad) and qd (n, rad/s), m/s.
    pub fn hand_speed(&self, q: &[f64], qd: &[f64]) -> f64 {
        match &self.kinematics {
            Kinematics::Planar(arm) => {
                (arm.jacobian(&Vec3::from_column_slice(q)) * Vec3::from_column_slice(qd)).norm()
            }
            Kinematics::Chain { robot, .. } => {
                let chain = &robot.chain;
                let (jp, _) = chain.hand_jacobian(&chain.placement(q));
                (jp * nalgebra::DVector::from_column_slice(qd)).norm()
            }
        }
    }

    /// The joints' and the hand's positions at q (n, rad), projected onto the work plane
    /// (x, y in m): the arm as drawn over the path.
    pub fn stick(&self, q: &[f64]) -> Vec<(f64, f64)> {
        match &self.kinematics {
            Kinematics::Planar(arm) => arm
                .joint_positions(&Vec3::from_column_slice(q))
                .iter()
                .map(|p| (p.x, p.y))
                .collect(),
            Kinematics::Chain { robot, origin, rot } => {
                let chain = &robot.chain;
                let p = chain.placement(q);
                let local = |x: &Vector3<f64>| {
                    let w = to_work(origin, rot, x);
                    (w.x, w.y)
                };
                let mut points: Vec<(f64, f64)> = p.anchors().iter().map(local).collect();
                points.push(local(&chain.hand_frame(&p).pos));
                points
            }
        }
    }
}

/// A base-frame point x (3, m) in the work frame of `origin` (3, m) and `rot` (frame -> base,
/// 3x3): R^T (x - origin).
fn to_work(origin: &Vector3<f64>, rot: &Matrix3<f64>, x: &Vector3<f64>) -> Vector3<f64> {
    rot.transpose() * (x - origin)
}
