//! The redundancy of an n-joint arm with an m = n - 1 row task Jacobian J: the pseudo-inverse
//! J+ = J^T (J J^T)^-1 (n x m), the unit null vector U (n) with Sigma . U > 0, and its rate
//! Udot. The paper's (5) and (6) then hold for any n: qd = J+ rd + U Rv,
//! qdd = J+ (rdd - Jdot qd) + U Ra.

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// |Sigma . U| below this: [J; Sigma] is taken as singular.
pub const SIGMA_TOL: f64 = 1e-9;
/// The smallest singular value of J (m, or rad for orientation rows) below which J is singular.
pub const SINGULAR_TOL: f64 = 1e-9;

/// J+, U at one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct NullSpace {
    /// J+ = J^T (J J^T)^-1 (n x m).
    pub jpinv: DMatrix<f64>,
    /// Unit null vector of J (n), Sigma . U > 0.
    pub u: DVector<f64>,
}

impl NullSpace {
    /// J+ and U of J (m x n, m = n - 1) with Sigma (n) at q (n, rad; only to describe a
    /// failure): refused when J loses rank or when [J; Sigma] is singular (Sigma . U ~ 0).
    /// J+ = J^T (J J^T)^-1 by Cholesky; U from the null-space projector I - J+ J = U U^T (its
    /// column with the largest diagonal entry, normalised: that entry is at least 1/n).
    pub fn new(j: &DMatrix<f64>, sigma: &[f64], q: &[f64]) -> Result<NullSpace> {
        let n = j.ncols();
        let jjt = j * j.transpose();
        let singular = || {
            // the smallest singular value, for the message only
            let lambda = jjt.clone().symmetric_eigenvalues().min();
            Error::Singular {
                q: q.to_vec(),
                sigma_min: lambda.max(0.0).sqrt(),
            }
        };
        let chol = jjt.clone().cholesky().ok_or_else(singular)?;
        // every pivot of the factor above the tolerance: no direction lost
        if chol
            .l_dirty()
            .diagonal()
            .iter()
            .any(|d| d.is_nan() || d.abs() <= SINGULAR_TOL)
        {
            return Err(singular());
        }
        // J+ = J^T (J J^T)^-1 = ((J J^T)^-1 J)^T
        let jpinv = chol.solve(j).transpose();
        // I - J+ J = U U^T
        let projector = DMatrix::identity(n, n) - &jpinv * j;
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
        let sigma = DVector::from_column_slice(sigma);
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
        Ok(NullSpace {
            jpinv,
            u: col * (sigma_u.signum() / norm),
        })
    }

    /// Udot (n, 1/s) given Jdot (m x n) along the joint velocity: from J U = 0 and U . U = 1,
    /// Udot = -J+ Jdot U.
    pub fn u_dot(&self, jdot: &DMatrix<f64>) -> DVector<f64> {
        -(&self.jpinv * (jdot * &self.u))
    }
}
