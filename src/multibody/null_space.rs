//! The redundancy of an n-joint arm with an m = n - 1 row task Jacobian J: the pseudo-inverse
//! J+ = J^T (J J^T)^-1 (n x m), the unit null vector U (n) with Sigma . U > 0, and its rate
//! Udot. The paper's (5) and (6) then hold for any n: qd = J+ rd + U Rv,
//! qdd = J+ (rdd - Jdot qd) + U Ra. Computed at the fixed size N ([`FixedNullSpace`], the
//! planner's: J in an N x N matrix whose last row is zero); [`NullSpace`] takes any n.

use super::{too_many_joints, with_joints};
use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

/// |Sigma . U| below this: [J; Sigma] is taken as singular.
pub const SIGMA_TOL: f64 = 1e-9;
/// The smallest singular value of J (m, or rad for orientation rows) below which J is singular.
pub const SINGULAR_TOL: f64 = 1e-9;

/// J+, U at one configuration of an N-joint arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedNullSpace<const N: usize> {
    /// J+ = J^T (J J^T)^-1 (N x m, m = N - 1, in an N x N matrix whose last column is zero).
    pub jpinv: SMatrix<f64, N, N>,
    /// Unit null vector of J (N), Sigma . U > 0.
    pub u: SVector<f64, N>,
}

impl<const N: usize> FixedNullSpace<N> {
    /// J+ and U of J (m x N, m = N - 1, in an N x N matrix whose last row is zero) with Sigma
    /// (N) at q (N, rad; only to describe a failure): refused when J loses rank or when
    /// [J; Sigma] is singular (Sigma . U ~ 0). J+ = J^T (J J^T)^-1 by Cholesky (of J J^T with
    /// a 1 in its empty last diagonal entry: the first m rows and columns are J J^T's own); U
    /// from the null-space projector I - J+ J = U U^T (its column with the largest diagonal
    /// entry, normalised: that entry is at least 1/N).
    pub fn new(j: &SMatrix<f64, N, N>, sigma: &SVector<f64, N>, q: &[f64]) -> Result<Self> {
        let m = N.saturating_sub(1);
        let mut jjt = j * j.transpose();
        if N > 0 {
            jjt[(m, m)] = 1.0;
        }
        let singular = || {
            // the smallest singular value, for the message only
            let lambda = jjt
                .view((0, 0), (m, m))
                .into_owned()
                .symmetric_eigenvalues()
                .min();
            Error::Singular {
                q: q.to_vec(),
                sigma_min: lambda.max(0.0).sqrt(),
            }
        };
        let chol = jjt.cholesky().ok_or_else(singular)?;
        // every pivot of the factor above the tolerance: no direction lost
        if chol
            .l_dirty()
            .diagonal()
            .iter()
            .take(m)
            .any(|d| d.is_nan() || d.abs() <= SINGULAR_TOL)
        {
            return Err(singular());
        }
        // J+ = J^T (J J^T)^-1 = ((J J^T)^-1 J)^T
        let jpinv = chol.solve(j).transpose();
        // I - J+ J = U U^T
        let projector = SMatrix::<f64, N, N>::identity() - jpinv * j;
        let (c, _) =
            projector
                .diagonal()
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |best, (i, d)| {
                    if *d > best.1 {
                        (i, *d)
                    } else {
                        best
                    }
                });
        let col = projector.column(c).into_owned();
        let norm = col.norm();
        let sigma_u = if norm > 0.0 {
            sigma.dot(&col) / norm
        } else {
            0.0
        };
        if sigma_u.is_nan() || sigma_u.abs() <= SIGMA_TOL {
            return Err(Error::SigmaSingular {
                q: q.to_vec(),
                sigma_u,
            });
        }
        Ok(FixedNullSpace {
            jpinv,
            u: col * (sigma_u.signum() / norm),
        })
    }

    /// Udot (N, 1/s) given Jdot (m x N, in an N x N matrix whose last row is zero) along the
    /// joint velocity: from J U = 0 and U . U = 1, Udot = -J+ Jdot U.
    pub fn u_dot(&self, jdot: &SMatrix<f64, N, N>) -> SVector<f64, N> {
        -(self.jpinv * (jdot * self.u))
    }
}

/// J+, U at one configuration, for any n.
#[derive(Debug, Clone, PartialEq)]
pub struct NullSpace {
    /// J+ = J^T (J J^T)^-1 (n x m).
    pub jpinv: DMatrix<f64>,
    /// Unit null vector of J (n), Sigma . U > 0.
    pub u: DVector<f64>,
}

impl NullSpace {
    /// [`FixedNullSpace::new`] for J (m x n, m = n - 1) with Sigma (n) at q (n, rad); refused
    /// as there, or when J has not n - 1 rows or Sigma not n entries.
    pub fn new(j: &DMatrix<f64>, sigma: &[f64], q: &[f64]) -> Result<NullSpace> {
        let n = j.ncols();
        if j.nrows() + 1 != n || sigma.len() != n {
            return Err(Error::RedundancyDegree {
                task_rows: j.nrows(),
                joints: n,
            });
        }
        with_joints!(
            n,
            N => {
                let padded = SMatrix::<f64, N, N>::from_fn(|r, c| if r + 1 < N { j[(r, c)] } else { 0.0 });
                let ns = FixedNullSpace::new(&padded, &SVector::from_column_slice(sigma), q)?;
                Ok(NullSpace {
                    jpinv: DMatrix::from_fn(n, n - 1, |r, c| ns.jpinv[(r, c)]),
                    u: DVector::from_column_slice(ns.u.as_slice()),
                })
            },
            Err(too_many_joints(n))
        )
    }

    /// Udot (n, 1/s) given Jdot (m x n) along the joint velocity: from J U = 0 and U . U = 1,
    /// Udot = -J+ Jdot U.
    pub fn u_dot(&self, jdot: &DMatrix<f64>) -> DVector<f64> {
        -(&self.jpinv * (jdot * &self.u))
    }
}
