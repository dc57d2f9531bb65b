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

/// The generalised cross product of J's m = n - 1 rows (n): entry i is (-1)^i det(J without
/// column i), orthogonal to every row, of length the volume they span.
fn cross(j: &DMatrix<f64>) -> DVector<f64> {
    let n = j.ncols();
    DVector::from_fn(n, |i, _| {
        let minor = j.clone().remove_column(i);
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        sign * minor.determinant()
    })
}

impl NullSpace {
    /// J+ and U of J (m x n, m = n - 1) with Sigma (n) at q (n, rad; only to describe a
    /// failure): refused when J loses rank or when [J; Sigma] is singular (Sigma . U ~ 0).
    pub fn new(j: &DMatrix<f64>, sigma: &[f64], q: &[f64]) -> Result<NullSpace> {
        let jjt = j * j.transpose();
        let singular = |sigma_min: f64| Error::Singular {
            q: q.to_vec(),
            sigma_min,
        };
        let eig = jjt.clone().symmetric_eigenvalues();
        let lambda_min = eig.iter().copied().fold(f64::INFINITY, f64::min);
        // NaN fails too
        if lambda_min.is_nan() || lambda_min <= SINGULAR_TOL * SINGULAR_TOL {
            return Err(singular(lambda_min.max(0.0).sqrt()));
        }
        let inv = jjt
            .cholesky()
            .ok_or_else(|| singular(lambda_min.max(0.0).sqrt()))?
            .inverse();
        let c = cross(j);
        let sigma = DVector::from_column_slice(sigma);
        let norm = c.norm();
        let sigma_u = if norm > 0.0 {
            sigma.dot(&c) / norm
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
            jpinv: j.transpose() * inv,
            u: c * (sigma_u.signum() / norm),
        })
    }

    /// Udot (n, 1/s) given Jdot (m x n) along the joint velocity: from J U = 0 and U . U = 1,
    /// Udot = -J+ Jdot U.
    pub fn u_dot(&self, jdot: &DMatrix<f64>) -> DVector<f64> {
        -(&self.jpinv * (jdot * &self.u))
    }
}
