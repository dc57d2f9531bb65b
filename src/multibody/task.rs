//! The task the hand follows: m coordinates of its motion, picked from the stacked hand
//! quantities [linear (3); angular (3)] in the world frame, and its Jacobian (m x n), Jdot qd
//! and error at a placement. One trait, [`Task`], with three implementations a model can
//! declare (`<text name="task">`): [`Planar`] (the hand's x and y in the base plane, m = 2;
//! the Table I arm), [`Pose`] (the hand's position and its whole orientation held, m = 6: a
//! 7-joint arm), [`Axis`] (the hand's position and its z axis held, the turn about that axis
//! free, m = 5: a 6-joint arm with a symmetric nozzle). Any other task implements the trait
//! (a test plans a 4-joint planar arm whose task adds the hand's angle).

use super::kinematics::{Columns, Placement, MAX_JOINTS};
use super::{Chain, Frame, M3, V3};
use nalgebra::{DMatrix, DVector, SMatrix};
use std::fmt::Debug;
use std::sync::Arc;

/// What the hand must follow: m of the six stacked hand quantities (or m combinations of them).
pub trait Task: Debug + Send + Sync {
    /// The model's word for it (`<text name="task">`).
    fn name(&self) -> &'static str;
    /// Task coordinates m (1 to 6: a hand has six).
    fn rows(&self) -> usize;
    /// The task's m entries (the first m of 6) of a stacked hand quantity: a linear part
    /// (3: velocity m/s, acceleration m/s^2 or position error m) and an angular part (3:
    /// rad/s, rad/s^2 or rad), both in the world frame.
    fn pick(&self, linear: &V3, angular: &V3) -> [f64; 6];
    /// The turn (world frame, 3, rad) from the hand's orientation `rot` (hand -> world, 3x3)
    /// to the one the task holds, as a rotation vector (what [`Task::pick`] takes of it is the
    /// orientation error); zero for a task that holds none.
    fn turn_to_held(&self, rot: &M3) -> V3 {
        let _ = rot;
        V3::zeros()
    }
    /// The same task holding the orientation `rot` (hand -> world, 3x3; all of it for `pose`,
    /// its z axis for `axis`, none for `planar`).
    fn held_at(&self, rot: &M3) -> Arc<dyn Task>;
    /// The whole orientation the task holds (hand -> world), when it holds all of it: what a
    /// closed-form inverse kinematics of the hand's pose takes.
    fn full_rotation(&self) -> Option<&M3> {
        None
    }
    /// The task error (first m of 6) from the hand frame `hand` to the point `target` (3, m):
    /// the task's entries of [target - p; the turn to the held orientation].
    fn error(&self, hand: &Frame, target: &V3) -> [f64; 6] {
        self.pick(&(target - hand.pos), &self.turn_to_held(&hand.rot))
    }
}

/// The task a model names: `planar`, `pose` or `axis` (holding the identity orientation until
/// [`Task::held_at`] places it); `None` for another word.
pub fn task_named(word: &str) -> Option<Arc<dyn Task>> {
    match word {
        "planar" => Some(Arc::new(Planar)),
        "pose" => Some(Arc::new(Pose {
            rot: M3::identity(),
        })),
        "axis" => Some(Arc::new(Axis::along(&M3::identity()))),
        _ => None,
    }
}

/// The words [`task_named`] knows.
pub const TASK_NAMES: &str = "planar, pose or axis";

/// Hand x, y in the base plane (m = 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planar;

impl Task for Planar {
    fn name(&self) -> &'static str {
        "planar"
    }
    fn rows(&self) -> usize {
        2
    }
    fn pick(&self, linear: &V3, _angular: &V3) -> [f64; 6] {
        [linear.x, linear.y, 0.0, 0.0, 0.0, 0.0]
    }
    fn held_at(&self, _rot: &M3) -> Arc<dyn Task> {
        Arc::new(Planar)
    }
}

/// Hand position (3) and orientation fixed at `rot` (hand frame -> world, 3x3): m = 6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// The hand's orientation throughout, hand frame -> world.
    pub rot: M3,
}

impl Task for Pose {
    fn name(&self) -> &'static str {
        "pose"
    }
    fn rows(&self) -> usize {
        6
    }
    fn pick(&self, linear: &V3, angular: &V3) -> [f64; 6] {
        [
            linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
        ]
    }
    fn turn_to_held(&self, rot: &M3) -> V3 {
        // log(R* R^T)
        rotation_vector(&(self.rot * rot.transpose()))
    }
    fn held_at(&self, rot: &M3) -> Arc<dyn Task> {
        Arc::new(Pose { rot: *rot })
    }
    fn full_rotation(&self) -> Option<&M3> {
        Some(&self.rot)
    }
}

/// Hand position (3) and the direction of its z axis fixed at `axis` (unit, world), the turn
/// about it free: m = 5. The angular rows are the angular velocity's components along `e1`
/// and `e2`, two unit directions perpendicular to `axis` and to each other.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// The hand's z axis throughout (world, unit).
    pub axis: V3,
    /// The first direction across the axis (world, unit).
    pub e1: V3,
    /// The second, axis x e1 (world, unit).
    pub e2: V3,
}

impl Axis {
    /// The axis task holding the z axis of `rot` (hand -> world, 3x3), across it its x and y.
    pub fn along(rot: &M3) -> Axis {
        Axis {
            axis: rot.column(2).into_owned(),
            e1: rot.column(0).into_owned(),
            e2: rot.column(1).into_owned(),
        }
    }
}

impl Task for Axis {
    fn name(&self) -> &'static str {
        "axis"
    }
    fn rows(&self) -> usize {
        5
    }
    fn pick(&self, linear: &V3, angular: &V3) -> [f64; 6] {
        [
            linear.x,
            linear.y,
            linear.z,
            self.e1.dot(angular),
            self.e2.dot(angular),
            0.0,
        ]
    }
    fn turn_to_held(&self, rot: &M3) -> V3 {
        // the least turn taking the hand's z axis a onto a*: about a x a* by atan2(|a x a*|, a . a*)
        let a = rot.column(2).into_owned();
        let w = a.cross(&self.axis);
        let (s, c) = (w.norm(), a.dot(&self.axis));
        let theta = s.atan2(c);
        if s > 1e-300 {
            w * (theta / s)
        } else if c > 0.0 {
            V3::zeros()
        } else {
            // opposite: a half turn about any direction across the axis
            self.e1 * std::f64::consts::PI
        }
    }
    fn held_at(&self, rot: &M3) -> Arc<dyn Task> {
        Arc::new(Axis::along(rot))
    }
}

/// Per joint the task's entries of a stacked column [linear; angular] (the first m used).
type TaskColumns = [[f64; 6]; MAX_JOINTS];

impl Chain {
    /// The task Jacobian J (m x n): the task's rows of [Jp; Jr].
    pub fn task_jacobian(&self, task: &dyn Task, p: &Placement) -> DMatrix<f64> {
        let (jp, jr) = self.hand_jacobian_columns(p);
        dynamic(task_columns(task, &jp, &jr), p.axes().len())
    }

    /// J (m x N, m = N - 1) in an N x N matrix whose rows from m on are zero: the square
    /// system [J; Sigma^T] of the inverse kinematics and the null space take it at a fixed
    /// size.
    pub fn task_jacobian_padded<const N: usize>(
        &self,
        task: &dyn Task,
        p: &Placement,
    ) -> SMatrix<f64, N, N> {
        let (jp, jr) = self.hand_jacobian_columns(p);
        padded(task_columns(task, &jp, &jr))
    }

    /// Jdot (m x n) along qd (n, rad/s).
    pub fn task_jacobian_dot(&self, task: &dyn Task, p: &Placement, qd: &[f64]) -> DMatrix<f64> {
        let (dp, dr) = self.hand_jacobian_dot_columns(p, qd);
        dynamic(task_columns(task, &dp, &dr), p.axes().len())
    }

    /// Jdot (m x N) along qd (N, rad/s) in an N x N matrix whose rows from m on are zero.
    pub fn task_jacobian_dot_padded<const N: usize>(
        &self,
        task: &dyn Task,
        p: &Placement,
        qd: &[f64],
    ) -> SMatrix<f64, N, N> {
        let (dp, dr) = self.hand_jacobian_dot_columns(p, qd);
        padded(task_columns(task, &dp, &dr))
    }

    /// The task error (m) from the hand at a placement to `target` (3, m).
    pub fn task_error(&self, task: &dyn Task, p: &Placement, target: &V3) -> DVector<f64> {
        let e = self.task_error_entries(task, p, target);
        DVector::from_column_slice(&e[..task.rows()])
    }

    /// [`Chain::task_error`]'s entries (the first m of 6).
    pub fn task_error_entries(&self, task: &dyn Task, p: &Placement, target: &V3) -> [f64; 6] {
        task.error(&self.hand_frame(p), target)
    }
}

/// The task's entries of the columns [lin_i; ang_i] (each n of [`MAX_JOINTS`]), and m.
fn task_columns(task: &dyn Task, lin: &Columns, ang: &Columns) -> (TaskColumns, usize) {
    let mut cols = [[0.0; 6]; MAX_JOINTS];
    for (c, (l, a)) in cols.iter_mut().zip(lin.iter().zip(ang)) {
        *c = task.pick(l, a);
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
