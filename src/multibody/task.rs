//! The task the hand follows, m coordinates of its pose, and its Jacobian (m x n), Jdot qd and
//! error at a placement. `Planar`: the hand's x and y in the base plane (m = 2; the Table I
//! arm). `Pose`: the hand's position and its orientation held at a fixed rotation (m = 6; the
//! nozzle kept perpendicular to a work plane), the orientation error as the rotation vector of
//! R* R^T.

use super::kinematics::{Columns, Placement, MAX_JOINTS};
use super::{Chain, M3, V3};
use nalgebra::{DMatrix, DVector, SMatrix};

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
    /// two of the linear ones for `Planar`, all six for `Pose`; (entries, m).
    fn pick(&self, linear: &V3, angular: &V3) -> ([f64; 6], usize) {
        let all = [
            linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
        ];
        (all, self.rows())
    }
}

/// Per joint the task's entries of a stacked column [linear; angular] (the first m used).
type TaskColumns = [[f64; 6]; MAX_JOINTS];

impl Chain {
    /// The task Jacobian J (m x n): rows x, y of Jp (`Planar`), or [Jp; Jr] (`Pose`).
    pub fn task_jacobian(&self, task: &Task, p: &Placement) -> DMatrix<f64> {
        let (jp, jr) = self.hand_jacobian_columns(p);
        dynamic(task_columns(task, &jp, &jr), p.axes().len())
    }

    /// J (m x N, m = N - 1) in an N x N matrix whose rows from m on are zero: the square
    /// system [J; Sigma^T] of the inverse kinematics and the null space take it at a fixed
    /// size.
    pub fn task_jacobian_padded<const N: usize>(
        &self,
        task: &Task,
        p: &Placement,
    ) -> SMatrix<f64, N, N> {
        let (jp, jr) = self.hand_jacobian_columns(p);
        padded(task_columns(task, &jp, &jr))
    }

    /// Jdot (m x n) along qd (n, rad/s).
    pub fn task_jacobian_dot(&self, task: &Task, p: &Placement, qd: &[f64]) -> DMatrix<f64> {
        let (dp, dr) = self.hand_jacobian_dot_columns(p, qd);
        dynamic(task_columns(task, &dp, &dr), p.axes().len())
    }

    /// Jdot (m x N) along qd (N, rad/s) in an N x N matrix whose rows from m on are zero.
    pub fn task_jacobian_dot_padded<const N: usize>(
        &self,
        task: &Task,
        p: &Placement,
        qd: &[f64],
    ) -> SMatrix<f64, N, N> {
        let (dp, dr) = self.hand_jacobian_dot_columns(p, qd);
        padded(task_columns(task, &dp, &dr))
    }

    /// Jdot qd (m): the hand's acceleration at qdd = 0 in the task's coordinates.
    pub fn task_jdot_qd(&self, task: &Task, p: &Placement, qd: &[f64]) -> DVector<f64> {
        let (lin, ang) = self.hand_jdot_qd(p, qd);
        let (e, m) = task.pick(&lin, &ang);
        DVector::from_column_slice(&e[..m])
    }

    /// The task error (m) from the hand at a placement to `target` (3, m; its x, y only for
    /// `Planar`): [target - p; log(R* R^T)] (m, rad).
    pub fn task_error(&self, task: &Task, p: &Placement, target: &V3) -> DVector<f64> {
        let (e, m) = self.task_error_entries(task, p, target);
        DVector::from_column_slice(&e[..m])
    }

    /// [`Chain::task_error`]'s entries (the first m of 6) and m.
    pub fn task_error_entries(&self, task: &Task, p: &Placement, target: &V3) -> ([f64; 6], usize) {
        let hand = self.hand_frame(p);
        let dp = target - hand.pos;
        let dr = match task {
            Task::Planar => V3::zeros(),
            Task::Pose { rot } => rotation_vector(&(rot * hand.rot.transpose())),
        };
        task.pick(&dp, &dr)
    }
}

/// The task's entries of the columns [lin_i; ang_i] (each n of [`MAX_JOINTS`]), and m.
fn task_columns(task: &Task, lin: &Columns, ang: &Columns) -> (TaskColumns, usize) {
    let mut cols = [[0.0; 6]; MAX_JOINTS];
    for (c, (l, a)) in cols.iter_mut().zip(lin.iter().zip(ang)) {
        *c = task.pick(l, a).0;
    }
    (cols, task.rows())
}

/// The first m rows of the first n columns (m, n) as an m x n matrix.
fn dynamic((cols, m): (TaskColumns, usize), n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(m, n, |r, c| cols[c][r])
}

/// The first m rows of the columns (m, N) in an N x N matrix, zero below.
fn padded<const N: usize>((cols, m): (TaskColumns, usize)) -> SMatrix<f64, N, N> {
    SMatrix::from_fn(|r, c| if r < m { cols[c][r] } else { 0.0 })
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
