//! A robot with the work plane its path lies in: the 2-D path's points and rates as task
//! targets (for `pose`: placed by the path's frame, the hand's orientation fixed to it; for
//! `planar`: x, y as they are), and the configurations along the path from the start key by
//! continuity (the inverse kinematics' branch).

use super::ik::Solved;
use super::robot::Robot;
use super::srs::SRS_JOINTS;
use super::task::{rotation_vector, Task};
use super::{Factorable, V3};
use crate::arm::Vec2;
use crate::error::{Error, Result};
use crate::path::{HandPath, WorkFrame};
use nalgebra::{Const, DVector, Rotation3, SVector};
use std::sync::Arc;

/// Largest move of the hand target between two solves on the way from the start key to the
/// path's start, m (and 0.1 rad of turn).
const APPROACH_STEP: f64 = 0.005;

/// A robot and its path's work plane.
#[derive(Debug, Clone)]
pub struct PlacedRobot<'a> {
    /// The arm.
    pub robot: &'a Robot,
    /// Where the path lies (the base frame when the path gives none).
    pub frame: WorkFrame,
    /// The task along the path, holding the orientation `held`.
    pub task: Arc<dyn Task>,
    /// The hand's orientation along the path (hand -> base, 3x3): z along the frame's -z.
    pub held: nalgebra::Matrix3<f64>,
}

/// Configurations along a path at one Rx.
#[derive(Debug, Clone, PartialEq)]
pub struct Followed {
    /// Arc lengths, m.
    pub s: Vec<f64>,
    /// q (n, rad) at each s.
    pub q: Vec<Vec<f64>>,
    /// Most Newton iterations any point took.
    pub most_iterations: usize,
}

impl<'a> PlacedRobot<'a> {
    /// The robot with `frame` (the base frame when `None`), its task holding the hand's z
    /// axis along the frame's -z, turned about it as at the start key (its x axis projected
    /// onto the plane; the frame's x without a key): all of it for `pose`, the axis for
    /// `axis`, nothing for `planar`.
    pub fn new(robot: &'a Robot, frame: Option<WorkFrame>) -> PlacedRobot<'a> {
        let frame = frame.unwrap_or(WorkFrame::BASE);
        let key_x = robot
            .start
            .as_ref()
            .map_or(frame.rotation().column(0).into_owned(), |q| {
                let chain = &robot.chain;
                chain
                    .hand_frame(&chain.placement(q))
                    .rot
                    .column(0)
                    .into_owned()
            });
        let held = frame.hand_rotation(&key_x);
        PlacedRobot {
            robot,
            frame,
            task: robot.task.held_at(&held),
            held,
        }
    }

    /// The hand target (3, m, base frame) of path point f: origin + R (f, 0).
    pub fn target(&self, f: &Vec2) -> V3 {
        self.frame.place(f)
    }

    /// A path velocity or acceleration (m/s, m/s^2) as the task's m rates: its entries of
    /// [R (v, 0); 0] (the orientation held).
    pub fn task_rates(&self, v: &Vec2) -> DVector<f64> {
        let d = self.frame.direction(v);
        let r = self.task.pick(&d, &V3::zeros());
        DVector::from_column_slice(&r[..self.task.rows()])
    }

    /// q with the hand at path point f and Sigma . q = rx, by Newton from `start`.
    pub fn solve(&self, f: &Vec2, rx: f64, start: &[f64]) -> Result<Solved> {
        let target = self.target(f);
        let closed = self.closed_start(&target, (&self.robot.sigma, rx), start);
        let start = closed.as_ref().map_or(start, |q| q.as_slice());
        self.robot.chain.inverse_kinematics(
            self.task.as_ref(),
            &self.robot.sigma,
            &target,
            rx,
            start,
        )
    }

    /// Newton's start at the hand `target` (3, m) and Sigma . q = rx (Sigma n, rx rad): the
    /// closed form's q (7, rad) on `start`'s branch where the arm has one for this Sigma (`srs`;
    /// Newton then only checks it), else `None` (Newton starts from `start`).
    fn closed_start(
        &self,
        target: &V3,
        (sigma, rx): (&[f64], f64),
        start: &[f64],
    ) -> Option<[f64; SRS_JOINTS]> {
        let (Some(srs), Some(rot)) = (&self.robot.closed_form, self.task.full_rotation()) else {
            return None;
        };
        // the closed form was made for the robot's own Sigma
        if sigma != self.robot.sigma.as_slice() {
            return None;
        }
        srs.solve(target, rot, rx, start)
    }

    /// [`PlacedRobot::solve`] at the fixed size N (the planner's): q (N, rad) from `start`
    /// (N, rad) with Sigma (N).
    pub fn solve_fixed<const N: usize>(
        &self,
        f: &Vec2,
        (sigma, rx): (&SVector<f64, N>, f64),
        start: &SVector<f64, N>,
    ) -> Result<Solved<SVector<f64, N>>>
    where
        Const<N>: Factorable<N>,
    {
        let target = self.target(f);
        let closed = (N == SRS_JOINTS)
            .then(|| self.closed_start(&target, (sigma.as_slice(), rx), start.as_slice()))
            .flatten()
            .map(|q| SVector::from_fn(|i, _| q[i]));
        self.robot.chain.inverse_kinematics_fixed(
            self.task.as_ref(),
            sigma,
            &target,
            rx,
            closed.as_ref().unwrap_or(start),
        )
    }

    /// A path velocity or acceleration's task rates (N - 1 of N, the last zero), as
    /// [`PlacedRobot::task_rates`].
    pub fn task_rates_padded<const N: usize>(&self, v: &Vec2) -> SVector<f64, N> {
        let r = self.task_rates(v);
        SVector::from_fn(|i, _| r.get(i).copied().unwrap_or(0.0))
    }

    /// The start key's q moved to the path's start (the hand target and orientation moved in
    /// steps of [`APPROACH_STEP`], Rx held at the key's), then along the path every `step` m at
    /// that Rx: the branch the planner follows. Refused where the inverse kinematics loses the
    /// way or a joint leaves its range, naming the point.
    pub fn follow(&self, path: &HandPath, step: f64) -> Result<Followed> {
        let (rx, q0) = self.at_path_start(path)?;
        let n = (path.length / step).ceil().max(1.0) as usize;
        let s: Vec<f64> = (0..=n).map(|i| path.length * i as f64 / n as f64).collect();
        let (followed, failure) = self.march(path, rx, q0, &s);
        match failure {
            Some(e) => Err(e),
            None => Ok(followed),
        }
    }

    /// The start key's Rx and its q moved to the path's start (refused, naming the point,
    /// when the inverse kinematics loses the way there).
    pub fn at_path_start(&self, path: &HandPath) -> Result<(f64, Vec<f64>)> {
        let key = self.robot.start.clone().ok_or_else(|| {
            super::field(
                "key start",
                "missing: following the path needs the start configuration",
            )
        })?;
        let rx = self.robot.rx(&key);
        let f0 = path.point(0.0).f;
        let q0 = self
            .approach(&key, rx, &f0)
            .map_err(|e| Error::Unreachable {
                s: 0.0,
                x: f0.x,
                y: f0.y,
                reason: format!("not reached from the start key by continuity: {e}"),
            })?;
        Ok((rx, q0))
    }

    /// From q (at the path's point of s[0]) through the arc lengths `s` in turn at Rx = rx, each
    /// solve warm-started from the last: the configurations as far as they go, and why they
    /// stop when they do (the inverse kinematics loses the way, or a joint leaves its range).
    pub fn march(
        &self,
        path: &HandPath,
        rx: f64,
        mut q: Vec<f64>,
        s: &[f64],
    ) -> (Followed, Option<Error>) {
        let mut out = Followed {
            s: Vec::with_capacity(s.len()),
            q: Vec::with_capacity(s.len()),
            most_iterations: 0,
        };
        for &si in s {
            let f = path.point(si).f;
            let refuse = |why: String| Error::Unreachable {
                s: si,
                x: f.x,
                y: f.y,
                reason: why,
            };
            let solved = match self.solve(&f, rx, &q) {
                Ok(solved) => solved,
                Err(e) => {
                    let why = format!("the inverse kinematics loses the way: {e}");
                    return (out, Some(refuse(why)));
                }
            };
            if let Some(j) = self.robot.chain.out_of_range(&solved.q) {
                let why = format!("joint {} leaves its range ({:.4} rad)", j + 1, solved.q[j]);
                return (out, Some(refuse(why)));
            }
            out.most_iterations = out.most_iterations.max(solved.iterations);
            q = solved.q;
            out.s.push(si);
            out.q.push(q.clone());
        }
        (out, None)
    }

    /// From the key's q to the path's start f0 at Rx = rx: the hand's target moved in a
    /// straight line and its orientation turned about one axis, in equal steps.
    fn approach(&self, key: &[f64], rx: f64, f0: &Vec2) -> Result<Vec<f64>> {
        let chain = &self.robot.chain;
        let from = chain.hand_frame(&chain.placement(key));
        let to = self.target(f0);
        // the turn w with R_to = R_from exp(w), zero for a task that holds no orientation
        let turn = if self.task.turn_to_held(&from.rot) == V3::zeros() {
            V3::zeros()
        } else {
            rotation_vector(&(from.rot.transpose() * self.held))
        };
        let steps = ((to - from.pos).norm() / APPROACH_STEP)
            .max(turn.norm() / 0.1)
            .ceil()
            .max(1.0) as usize;
        let mut q = key.to_vec();
        for i in 1..=steps {
            let t = i as f64 / steps as f64;
            let task = self
                .task
                .held_at(&(from.rot * Rotation3::from_scaled_axis(turn * t).into_inner()));
            let target = from.pos + t * (to - from.pos);
            q = chain
                .inverse_kinematics(task.as_ref(), &self.robot.sigma, &target, rx, &q)?
                .q;
        }
        Ok(q)
    }
}
