//! An arm with one redundant degree of freedom as its model declares it (README, "Your own
//! arm"): the serial chain, the task (`<text name="task">`: planar or pose), Sigma
//! (`<numeric name="sigma">`, n values), the start configuration (`<key name="start">`, the
//! inverse kinematics' branch, followed by continuity), the torque and velocity limits (n
//! values each) and each joint's Coulomb (`frictionloss`) and viscous (`damping`) friction.
//! Refused when the task does not leave exactly one redundant DOF, or [J; Sigma] is singular at
//! the start.

use super::null_space::NullSpace;
use super::srs::Srs;
use super::task::{Task, TaskKind};
use super::{field, Chain};
use crate::error::{Error, Result};
use crate::mujoco::Model;

/// The planar arm's Sigma when its model gives none: Rx = q1 + q2 + q3, the hand's angle.
pub const PLANAR_SIGMA: [f64; 3] = [1.0, 1.0, 1.0];

/// A redundant arm read from its model.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// Kinematics and rigid-body dynamics.
    pub chain: Chain,
    /// What the hand follows.
    pub task: TaskKind,
    /// Sigma (n): Rx = Sigma . q.
    pub sigma: Vec<f64>,
    /// The start configuration (n, rad), when the model gives one (required for `pose`).
    pub start: Option<Vec<f64>>,
    /// Torque limits tau_lim (n), N m.
    pub torque_limit: Vec<f64>,
    /// Joint velocity limits qd_lim (n), rad/s.
    pub velocity_limit: Vec<f64>,
    /// Coulomb friction per joint (n), N m.
    pub coulomb: Vec<f64>,
    /// Viscous friction per joint (n), N m s/rad.
    pub viscous: Vec<f64>,
    /// The closed-form inverse kinematics of a `pose` task, where the arm has one (an SRS
    /// arm with Sigma on joint 3: `srs`); Newton's method starts from it.
    pub closed_form: Option<Box<Srs>>,
}

/// The custom numeric `name` with n values, each passing `ok` (described by `what`); `None`
/// when the model has none.
pub(crate) fn numeric(
    model: &Model,
    name: &str,
    n: usize,
    ok: fn(f64) -> bool,
    what: &str,
) -> Result<Option<Vec<f64>>> {
    let Some(v) = model.numeric(name) else {
        return Ok(None);
    };
    if v.len() != n || !v.iter().all(|&x| ok(x)) {
        return Err(field(
            format!("numeric {name}"),
            format!("needs {n} {what} values (one per joint), got {v:?}"),
        ));
    }
    Ok(Some(v.to_vec()))
}

/// A joint array (n values) of the model, each finite and not negative.
fn per_joint(values: &[f64], what: &str) -> Result<Vec<f64>> {
    for (i, v) in values.iter().enumerate() {
        if !(v.is_finite() && *v >= 0.0) {
            return Err(field(
                format!("joint {} {what}", i + 1),
                format!("must be finite and not negative, got {v}"),
            ));
        }
    }
    Ok(values.to_vec())
}

impl Robot {
    /// Reads the arm from a loaded model (see the module's documentation).
    pub fn from_model(model: &Model) -> Result<Robot> {
        let chain = Chain::from_model(model)?;
        let n = chain.dof();
        let task = match model.text("task") {
            None if n == 3 => TaskKind::Planar,
            None => return Err(field("text task", "missing: declare planar or pose")),
            Some("planar") => TaskKind::Planar,
            Some("pose") => TaskKind::Pose,
            Some(other) => {
                return Err(field(
                    "text task",
                    format!("must be planar or pose, got {other:?}"),
                ))
            }
        };
        if task.rows() + 1 != n {
            return Err(Error::RedundancyDegree {
                task_rows: task.rows(),
                joints: n,
            });
        }
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let limit = |name: &str| {
            numeric(model, name, n, positive, "positive")?
                .ok_or_else(|| field(format!("numeric {name}"), "missing <custom><numeric>"))
        };
        let sigma = match numeric(model, "sigma", n, f64::is_finite, "finite")? {
            Some(s) => s,
            None if task == TaskKind::Planar && n == 3 => PLANAR_SIGMA.to_vec(),
            None => return Err(field("numeric sigma", "missing: give n values")),
        };
        let start = model.key_qpos("start").map(<[f64]>::to_vec);
        if task == TaskKind::Pose && start.is_none() {
            return Err(field(
                "key start",
                "missing: a pose task needs the start configuration (its IK branch)",
            ));
        }
        let robot = Robot {
            torque_limit: limit("torque_limit")?,
            velocity_limit: limit("velocity_limit")?,
            coulomb: per_joint(model.dof_frictionloss(), "frictionloss")?,
            viscous: per_joint(model.dof_damping(), "damping")?,
            closed_form: (task == TaskKind::Pose)
                .then(|| Srs::of(&chain, &sigma).map(Box::new))
                .flatten(),
            chain,
            task,
            sigma,
            start,
        };
        if let Some(q) = &robot.start {
            robot.null_space_at(q)?;
        }
        Ok(robot)
    }

    /// Rx = Sigma . q (rad) of q (n, rad).
    pub fn rx(&self, q: &[f64]) -> f64 {
        self.sigma.iter().zip(q).map(|(s, x)| s * x).sum()
    }

    /// The task with the hand's orientation at q (for `pose`), its Jacobian's J+ and U there:
    /// an error when J loses rank or [J; Sigma] is singular.
    pub fn null_space_at(&self, q: &[f64]) -> Result<NullSpace> {
        let p = self.chain.placement(q);
        let task = match self.task {
            TaskKind::Planar => Task::Planar,
            TaskKind::Pose => Task::Pose {
                rot: self.chain.hand_frame(&p).rot,
            },
        };
        NullSpace::new(&self.chain.task_jacobian(&task, &p), &self.sigma, q)
    }
}

/// The joint count the planner is built for beyond the Table I arm's 3 (its chain arms are
/// planned at this fixed size: `planner::spatial::SpatialArm<PLANNED_JOINTS>`).
pub const PLANNED_JOINTS: usize = 7;

/// The arm of a model the closed form refused (`planar`: why) as the spatial planner takes it:
/// [`PLANNED_JOINTS`] joints (the planner is built for 3 and 7); a 3-joint model gets the closed form's reason,
/// other joint counts [`Error::JointCountNotBuilt`], a model that is no arm with one redundant
/// DOF its own reason.
pub fn robot_for_planning(model: &Model, file: &std::path::Path, planar: Error) -> Result<Robot> {
    match Robot::from_model(model) {
        Ok(r) if r.chain.dof() == PLANNED_JOINTS => Ok(r),
        Ok(r) if r.chain.dof() == 3 => Err(planar),
        Ok(r) => Err(Error::JointCountNotBuilt {
            model: file.to_path_buf(),
            joints: r.chain.dof(),
            task: r.task.name(),
        }),
        // neither reads it: a 3-joint model gets the closed form's reason, another the chain's
        Err(e) if model.njnt() != 3 => Err(e),
        Err(_) => Err(planar),
    }
}
