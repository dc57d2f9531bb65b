//! Inverse kinematics at (s, Rx) for any chain: the q (n) that puts the hand at the task's
//! target with Sigma . q = Rx, by Newton's method on the square system [J; Sigma] dq = [task
//! error; Rx - Sigma . q], from a start nearby (the previous sample's q along the path, which
//! keeps the solution on the branch it started on), with a backtracking line search. Solved at
//! the fixed size N of the chain ([`Chain::inverse_kinematics_fixed`], the planner's: no
//! allocation per step); [`Chain::inverse_kinematics`] takes any n as slices.

use super::kinematics::Placement;
use super::task::Task;
use super::{too_many_joints, with_joints, Chain, Factorable, V3};
use crate::error::{Error, Result};
use nalgebra::{Const, SVector};

/// Newton iterations at most.
pub const MAX_ITERATIONS: usize = 50;
/// Converged when |[task error; Rx error]| is below this (m and rad).
pub const TOLERANCE: f64 = 1e-12;
/// Halvings of a step that does not reduce the residual.
const LINE_SEARCH: usize = 12;

/// A solved configuration and how the solver got there; q (n, rad) as `Q`: a `Vec<f64>`, or
/// an `SVector<f64, N>` at the fixed size.
#[derive(Debug, Clone, PartialEq)]
pub struct Solved<Q = Vec<f64>> {
    /// Joint angles (n), rad.
    pub q: Q,
    /// Newton iterations taken.
    pub iterations: usize,
    /// |[task error; Rx error]| at q.
    pub residual: f64,
    /// Where the links are at q.
    pub placement: Placement,
}

impl Chain {
    /// [task error (m); Rx - Sigma . q] (N, m = N - 1) at q (N, rad), and the placement there.
    fn ik_residual<const N: usize>(
        &self,
        (task, target): (&dyn Task, &V3),
        sigma: &SVector<f64, N>,
        rx: f64,
        q: &SVector<f64, N>,
    ) -> (SVector<f64, N>, Placement) {
        let p = self.placement(q.as_slice());
        let (e, m) = (self.task_error_entries(task, &p, target), task.rows());
        let rx_error = rx - sigma.dot(q);
        let r = SVector::from_fn(|i, _| if i < m { e[i] } else { rx_error });
        (r, p)
    }

    /// q (N, rad) with the hand at `target` (3, m) for `task` and Sigma . q = rx (rad), by
    /// Newton from `start` (N, rad); errors when the chain has not N joints or the task not
    /// N - 1 rows, when it does not converge to [`TOLERANCE`] in [`MAX_ITERATIONS`] (out of
    /// reach, or the start too far away), or when [J; Sigma] is singular.
    pub fn inverse_kinematics_fixed<const N: usize>(
        &self,
        task: &dyn Task,
        sigma: &SVector<f64, N>,
        target: &V3,
        rx: f64,
        start: &SVector<f64, N>,
    ) -> Result<Solved<SVector<f64, N>>>
    where
        Const<N>: Factorable<N>,
    {
        if task.rows() + 1 != N || self.dof() != N {
            return Err(Error::RedundancyDegree {
                task_rows: task.rows(),
                joints: self.dof(),
            });
        }
        let aim = (task, target);
        let mut q = *start;
        let (mut e, mut placement) = self.ik_residual(aim, sigma, rx, &q);
        for iterations in 0..=MAX_ITERATIONS {
            if e.norm() <= TOLERANCE {
                return Ok(Solved {
                    q,
                    iterations,
                    residual: e.norm(),
                    placement,
                });
            }
            if iterations == MAX_ITERATIONS {
                break;
            }
            // A = [J; Sigma^T] (N x N)
            let mut a = self.task_jacobian_padded::<N>(task, &placement);
            a.set_row(N - 1, &sigma.transpose());
            let Some(dq) = a.lu().solve(&e) else {
                return Err(Error::SigmaSingular {
                    q: q.as_slice().to_vec(),
                    sigma_u: 0.0,
                });
            };
            // the full step, halved until the residual falls
            let mut t = 1.0;
            let mut next = None;
            for _ in 0..=LINE_SEARCH {
                let trial = q + dq * t;
                let (et, pt) = self.ik_residual(aim, sigma, rx, &trial);
                if et.norm() < e.norm() {
                    next = Some((trial, et, pt));
                    break;
                }
                t *= 0.5;
            }
            let Some((trial, et, pt)) = next else {
                // no step along Newton's direction lowers the residual: stalled
                return Err(Error::IkNotConverged {
                    iterations,
                    residual: e.norm(),
                });
            };
            (q, e, placement) = (trial, et, pt);
        }
        Err(Error::IkNotConverged {
            iterations: MAX_ITERATIONS,
            residual: e.norm(),
        })
    }

    /// [`Chain::inverse_kinematics_fixed`] for any n: q (n, rad) from `start` (n, rad) with
    /// Sigma (n); refused when the task has not n - 1 rows or the lengths differ from n.
    pub fn inverse_kinematics(
        &self,
        task: &dyn Task,
        sigma: &[f64],
        target: &V3,
        rx: f64,
        start: &[f64],
    ) -> Result<Solved> {
        let n = self.dof();
        if task.rows() + 1 != n || sigma.len() != n || start.len() != n {
            return Err(Error::RedundancyDegree {
                task_rows: task.rows(),
                joints: n,
            });
        }
        with_joints!(
            n,
            N => {
                let (sigma, start) = (SVector::<f64, N>::from_column_slice(sigma), SVector::from_column_slice(start));
                let s = self.inverse_kinematics_fixed(task, &sigma, target, rx, &start)?;
                Ok(Solved {
                    q: s.q.as_slice().to_vec(),
                    iterations: s.iterations,
                    residual: s.residual,
                    placement: s.placement,
                })
            },
            Err(too_many_joints(n))
        )
    }
}
