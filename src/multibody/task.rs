//! The task the hand follows, m coordinates of its pose, and its Jacobian (m x n), Jdot qd and
//! error at a placement. `Planar`: the hand's x and y in the base plane (m = 2; the Table I
//! arm). `Pose`: the hand's position and its orientation held at a fixed rotation (m = 6; the
//! nozzle kept perpendicular to a work plane), the orientation error as the rotation vector of
//! R* R^T.

use super::kinematics::Placement;
use super::{Chain, M3, V3};
use nalgebra::{DMatrix, DVector};

/// The kind of task a model declares (`<text name="task">`): the orientation of a `Pose`
/// task is set by the path's work plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskKind {
    /// Hand x, y in the base plane (m = 2).
    Planar,
    /// Hand position and orientation (m = 6).
    Pose,
}

impl TaskKind {
    /// Task coordinates m.
    pub fn rows(&self) -> usize {
        match self {
            TaskKind::Planar => 2,
            TaskKind::Pose => 6,
        }
    }

    /// The model's word for it.
    pub fn name(&self) -> &'static str {
        match self {
            TaskKind::Planar => "planar",
            TaskKind::Pose => "pose",
        }
    }
}

/// What the hand must follow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Task {
    /// Hand x, y in the base plane (m = 2).
    Planar,
    /// Hand position (3) and orientation fixed at `rot` (hand frame -> world, 3x3): m = 6.
    Pose {
        /// The hand's orientation throughout, hand frame -> world.
        rot: M3,
    },
}

impl Task {
    /// Task coordinates m.
    pub fn rows(&self) -> usize {
        match self {
            Task::Planar => 2,
            Task::Pose { .. } => 6,
        }
    }

    /// The task's rows of the stacked hand quantities [linear (3); angular (3)]: the first
    /// two of the linear ones for `Planar`, all six for `Pose`.
    fn pick(&self, linear: &[f64], angular: &[f64]) -> Vec<f64> {
        match self {
            Task::Planar => linear[..2].to_vec(),
            Task::Pose { .. } => linear.iter().chain(angular).copied().collect(),
        }
    }
}

impl Chain {
    /// The task Jacobian J (m x n): rows x, y of Jp (`Planar`), or [Jp; Jr] (`Pose`).
    pub fn task_jacobian(&self, task: &Task, p: &Placement) -> DMatrix<f64> {
        let (jp, jr) = self.hand_jacobian(p);
        stack(task, &jp, &jr)
    }

    /// Jdot (m x n) along qd (n, rad/s).
    pub fn task_jacobian_dot(&self, task: &Task, p: &Placement, qd: &[f64]) -> DMatrix<f64> {
        let (dp, dr) = self.hand_jacobian_dot(p, qd);
        stack(task, &dp, &dr)
    }

    /// Jdot qd (m): the hand's acceleration at qdd = 0 in the task's coordinates.
    pub fn task_jdot_qd(&self, task: &Task, p: &Placement, qd: &[f64]) -> DVector<f64> {
        let (lin, ang) = self.hand_jdot_qd(p, qd);
        DVector::from_vec(task.pick(lin.as_slice(), ang.as_slice()))
    }

    /// The task error (m) from the hand at a placement to `target` (3, m; its x, y only for
    /// `Planar`): [target - p; log(R* R^T)] (m, rad).
    pub fn task_error(&self, task: &Task, p: &Placement, target: &V3) -> DVector<f64> {
        let hand = self.hand_frame(p);
        let dp = target - hand.pos;
        let dr = match task {
            Task::Planar => V3::zeros(),
            Task::Pose { rot } => rotation_vector(&(rot * hand.rot.transpose())),
        };
        DVector::from_vec(task.pick(dp.as_slice(), dr.as_slice()))
    }
}

/// [Jp; Jr] (each 3 x n) restricted to the task's rows.
fn stack(task: &Task, jp: &DMatrix<f64>, jr: &DMatrix<f64>) -> DMatrix<f64> {
    match task {
        Task::Planar => jp.rows(0, 2).into_owned(),
        Task::Pose { .. } => DMatrix::from_fn(6, jp.ncols(), |r, c| {
            if r < 3 {
                jp[(r, c)]
            } else {
                jr[(r - 3, c)]
            }
        }),
    }
}

/// The rotation vector theta a of a rotation matrix (3, rad), theta in [0, pi]: from its skew
/// part v = vee(R - R^T) / 2 = sin(theta) a and cos(theta) = (tr R - 1) / 2 (accurate near the
/// identity, where the trace alone loses half the digits: the Newton steps stalled at 1e-8);
/// beyond 120 degrees, where v fades towards the half turn, the axis from the symmetric part:
/// (R + R^T) / 4 - cos(theta) I / 2 = (1 - cos(theta)) a a^T / 2, its column with the largest
/// diagonal entry normalised, signed by v.
pub fn rotation_vector(r: &M3) -> V3 {
    let v = 0.5
        * V3::new(
            r[(2, 1)] - r[(1, 2)],
            r[(0, 2)] - r[(2, 0)],
            r[(1, 0)] - r[(0, 1)],
        );
    let (s, c) = (v.norm(), 0.5 * (r.trace() - 1.0));
    // theta = atan2(sin, cos)
    let theta = s.atan2(c);
    if c > -0.5 {
        // theta / sin -> 1 at the identity
        return if s > 0.0 { v * (theta / s) } else { v };
    }
    // (R + R^T) / 4 - c I / 2 = (1 - c) a a^T / 2
    let b = 0.25 * (r + r.transpose()) - 0.5 * c * M3::identity();
    let i = (0..3).fold(0, |m, i| if b[(i, i)] > b[(m, m)] { i } else { m });
    let mut a = b.column(i).into_owned();
    let norm = a.norm();
    if norm == 0.0 {
        return V3::zeros();
    }
    a /= norm;
    // the axis's sign is v's (any sign at exactly a half turn)
    if a.dot(&v) < 0.0 {
        a = -a;
    }
    a * theta
}
