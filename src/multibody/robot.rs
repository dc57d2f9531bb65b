//! An arm with one redundant degree of freedom as its model declares it (docs/arms.md):
//! the serial chain, the task (`<text name="task">`: planar, pose or axis), Sigma
//! (`<numeric name="sigma">`, n values), the start configuration (`<key name="start">`, the
//! inverse kinematics' branch, followed by continuity), the torque and velocity limits (n
//! values each) and each joint's Coulomb (`frictionloss`) and viscous (`damping`) friction.
//! Refused when the task does not leave exactly one redundant DOF, or [J; Sigma] is singular at
//! the start.

use super::null_space::NullSpace;
use super::srs::Srs;
use super::task::{task_named, Planar, Task, TASK_NAMES};
use super::{field, Chain};
use crate::error::{Error, Result};
use crate::mujoco::Model;
use std::sync::Arc;

/// The planar arm's Sigma when its model gives none: Rx = q1 + q2 + q3, the hand's angle.
pub const PLANAR_SIGMA: [f64; 3] = [1.0, 1.0, 1.0];

/// A redundant arm read from its model.
#[derive(Debug, Clone)]
pub struct Robot {
    /// Kinematics and rigid-body dynamics.
    pub chain: Chain,
    /// What the hand follows (its held orientation placed by the path: `placed`).
    pub task: Arc<dyn Task>,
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
    /// The closed-form inverse kinematics of the hand's pose, where the arm has one (an SRS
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
        let task: Arc<dyn Task> = match model.text("task") {
            None if n == 3 => Arc::new(Planar),
            None => return Err(field("text task", format!("missing: declare {TASK_NAMES}"))),
            Some(word) => task_named(word)
                .ok_or_else(|| field("text task", format!("must be {TASK_NAMES}, got {word:?}")))?,
        };
        Robot::of_chain(model, chain, task)
    }

    /// Reads the arm from a loaded model with `task` as what its hand follows (a task of the
    /// caller's own; the model's `<text name="task">` is not read).
    pub fn with_task(model: &Model, task: Arc<dyn Task>) -> Result<Robot> {
        Robot::of_chain(model, Chain::from_model(model)?, task)
    }

    /// The arm of `model` whose chain is `chain` and whose hand follows `task`.
    fn of_chain(model: &Model, chain: Chain, task: Arc<dyn Task>) -> Result<Robot> {
        let n = chain.dof();
        // a task picks at most the hand's six coordinates
        if task.rows() + 1 != n || !(1..=6).contains(&task.rows()) {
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
            None if task.name() == "planar" && n == 3 => PLANAR_SIGMA.to_vec(),
            None => return Err(field("numeric sigma", "missing: give n values")),
        };
        let start = model.key_qpos("start").map(<[f64]>::to_vec);
        if task.name() != "planar" && start.is_none() {
            return Err(field(
                "key start",
                format!(
                    "missing: a {} task needs the start configuration (its IK branch)",
                    task.name()
                ),
            ));
        }
        let robot = Robot {
            torque_limit: limit("torque_limit")?,
            velocity_limit: limit("velocity_limit")?,
            coulomb: per_joint(model.dof_frictionloss(), "frictionloss")?,
            viscous: per_joint(model.dof_damping(), "damping")?,
            closed_form: Srs::of(&chain, &sigma).map(Box::new),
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

    /// The task holding the hand's orientation at q, its Jacobian's J+ and U there: an error
    /// when J loses rank or [J; Sigma] is singular.
    pub fn null_space_at(&self, q: &[f64]) -> Result<NullSpace> {
        let p = self.chain.placement(q);
        let task = self.task.held_at(&self.chain.hand_frame(&p).rot);
        NullSpace::new(&self.chain.task_jacobian(task.as_ref(), &p), &self.sigma, q)
    }
}

/// The arm of a model the closed form refused (`planar`: why) as the chain planner takes it: a
/// 3-joint model gets the closed form's reason (its task, x and y in the plane, is the Table I
/// arm's: a 3-joint chain with a task of its own is built by [`Robot::with_task`]), any other
/// model the chain's when it is no arm with one redundant DOF.
pub fn robot_for_planning(model: &Model, planar: Error) -> Result<Robot> {
    if model.njnt() == 3 {
        return Err(planar);
    }
    Robot::from_model(model)
}
