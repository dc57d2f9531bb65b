//! Inverse kinematics at (s, Rx) for any chain: the q (n) that puts the hand at the task's
//! target with Sigma . q = Rx, by Newton's method on the square system [J; Sigma] dq = [task
//! error; Rx - Sigma . q], from a start nearby (the previous sample's q along the path, which
//! keeps the solution on the branch it started on), with a backtracking line search.

use super::kinematics::Placement;
use super::task::Task;
use super::{Chain, V3};
use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// Newton iterations at most.
pub const MAX_ITERATIONS: usize = 50;
/// Converged when |[task error; Rx error]| is below this (m and rad).
pub const TOLERANCE: f64 = 1e-12;
/// Halvings of a step that does not reduce the residual.
const LINE_SEARCH: usize = 12;

/// A solved configuration and how the solver got there.
#[derive(Debug, Clone, PartialEq)]
pub struct Solved {
    /// Joint angles (n), rad.
    pub q: Vec<f64>,
    /// Newton iterations taken.
    pub iterations: usize,
    /// |[task error; Rx error]| at q.
    pub residual: f64,
    /// Where the links are at q.
    pub placement: Placement,
}

impl Chain {
    /// [task error (m); Rx - Sigma . q] (n) at q.
    fn ik_residual(
        &self,
        task: &Task,
        sigma: &[f64],
        target: &V3,
        rx: f64,
        q: &[f64],
    ) -> (DVector<f64>, Placement) {
        let p = self.placement(q);
        let e = self.task_error(task, &p, target);
        let sq: f64 = sigma.iter().zip(q).map(|(s, x)| s * x).sum();
        let r = DVector::from_iterator(e.len() + 1, e.iter().copied().chain([rx - sq]));
        (r, p)
    }

    /// q (n, rad) with the hand at `target` (3, m) for `task` and Sigma . q = rx (rad), by
    /// Newton from `start` (n, rad); errors when it does not converge to [`TOLERANCE`] in
    /// [`MAX_ITERATIONS`] (out of reach, or the start too far away) or [J; Sigma] is singular.
    pub fn inverse_kinematics(
        &self,
        task: &Task,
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
        let mut q = start.to_vec();
        let (mut e, mut placement) = self.ik_residual(task, sigma, target, rx, &q);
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
            let j = self.task_jacobian(task, &placement);
            // A = [J; Sigma^T] (n x n)
            let a = DMatrix::from_fn(n, n, |r, c| if r < n - 1 { j[(r, c)] } else { sigma[c] });
            let Some(dq) = a.lu().solve(&e) else {
                return Err(Error::SigmaSingular { q, sigma_u: 0.0 });
            };
            // the full step, halved until the residual falls
            let mut t = 1.0;
            let mut next = None;
            for _ in 0..=LINE_SEARCH {
                let trial: Vec<f64> = q.iter().zip(dq.iter()).map(|(x, d)| x + t * d).collect();
                let (et, pt) = self.ik_residual(task, sigma, target, rx, &trial);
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
}
