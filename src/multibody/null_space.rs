//! The redundancy of an n-joint arm with an m = n - 1 row task Jacobian J: the pseudo-inverse
//! J+ = J^T (J J^T)^-1 (n x m), the unit null vector U (n) with Sigma . U > 0, and its rate
//! Udot. The paper's (5) and (6) then hold for any n: qd = J+ rd + U Rv,
//! qdd = J+ (rdd - Jdot qd) + U Ra. Computed at the fixed size N ([`FixedNullSpace`], the
//! planner's: J in an N x N matrix whose last row is zero); [`NullSpace`] takes any n.

use super::{too_many_joints, with_joints, Factorable};
use crate::error::{Error, Result};
use nalgebra::{Const, DMatrix, DVector, SMatrix, SVector};

/// |Sigma . U| below this: [J; Sigma] is taken as singular.
pub const SIGMA_TOL: f64 = 1e-9;
/// J is taken as singular when |J+|_F = sqrt(sum 1 / sigma_i^2) reaches 1 / SINGULAR_TOL (its
/// smallest singular value, m or rad for orientation rows, is then below sqrt(m) SINGULAR_TOL).
pub const SINGULAR_TOL: f64 = 1e-9;

/// J+, U at one configuration of an N-joint arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedNullSpace<const N: usize> {
    /// J+ = J^T (J J^T)^-1 (N x m, m = N - 1, in an N x N matrix whose last column is zero).
    pub jpinv: SMatrix<f64, N, N>,
    /// Unit null vector of J (N), Sigma . U > 0.
    pub u: SVector<f64, N>,
}

impl<const N: usize> FixedNullSpace<N>
where
    Const<N>: Factorable<N>,
{
    /// J+ and U of J (m x N, m = N - 1, in an N x N matrix whose last row is zero) with Sigma
    /// (N) at q (N, rad; only to describe a failure), from the inverse of the square system
    /// A = [J; Sigma^T] (by LU): A^-1 = [B | w] with J B = I, Sigma^T B = 0, J w = 0 and
    /// Sigma . w = 1, so U = w / |w| (Sigma . U = 1 / |w| > 0) and J+ = (I - U U^T) B (the
    /// right inverse of J orthogonal to U). Refused when J loses rank (|J+|_F at
    /// 1 / [`SINGULAR_TOL`] or more) or when [J; Sigma] is singular (Sigma . U ~ 0).
    pub fn new(j: &SMatrix<f64, N, N>, sigma: &SVector<f64, N>, q: &[f64]) -> Result<Self> {
        let m = N.saturating_sub(1);
        let mut a = *j;
        a.set_row(m, &sigma.transpose());
        let Some(inverse) = a.lu().try_inverse() else {
            return Err(singular_or_not(j, 0.0, q));
        };
        let w = inverse.column(m).into_owned();
        let norm = w.norm();
        let sigma_u = 1.0 / norm;
        if !sigma_u.is_finite() || sigma_u <= SIGMA_TOL {
            let known = if sigma_u.is_finite() { sigma_u } else { 0.0 };
            return Err(singular_or_not(j, known, q));
        }
        let u = w * sigma_u;
        let mut b = inverse;
        b.set_column(m, &SVector::zeros());
        // J+ = (I - U U^T) B
        let jpinv = b - u * (u.transpose() * b);
        let size = jpinv.norm();
        // NaN entries fail too
        if size.is_nan() || size >= 1.0 / SINGULAR_TOL {
            return Err(Error::Singular {
                q: q.to_vec(),
                sigma_min: smallest(j),
            });
        }
        Ok(FixedNullSpace { jpinv, u })
    }

    /// Udot (N, 1/s) given Jdot (m x N, in an N x N matrix whose last row is zero) along the
    /// joint velocity: from J U = 0 and U . U = 1, Udot = -J+ Jdot U.
    pub fn u_dot(&self, jdot: &SMatrix<f64, N, N>) -> SVector<f64, N> {
        -(self.jpinv * (jdot * self.u))
    }
}

/// The singular values of J (m x N, in an N x N matrix whose last row is zero) by its SVD
/// (accurate to about eps |J|, where J J^T's eigenvalues lose half the digits); none for
/// m = 0, `None` when J is not finite (the SVD would not converge).
fn singular_values<const N: usize>(j: &SMatrix<f64, N, N>) -> Option<Vec<f64>> {
    let m = N.saturating_sub(1);
    if j.iter().any(|x| !x.is_finite()) {
        return None;
    }
    if m == 0 {
        return Some(Vec::new());
    }
    let rows = j.view((0, 0), (m, N)).into_owned();
    Some(rows.singular_values().iter().copied().collect())
}

/// J's smallest singular value (NaN when J is not finite, infinite when it has no rows).
fn smallest<const N: usize>(j: &SMatrix<f64, N, N>) -> f64 {
    singular_values(j).map_or(f64::NAN, |sv| {
        sv.iter().copied().fold(f64::INFINITY, f64::min)
    })
}

/// J singular by [`FixedNullSpace::new`]'s measure, |J+|_F = sqrt(sum 1 / sigma_i^2) at
/// 1 / [`SINGULAR_TOL`] or more: the error naming its smallest singular value (NaN for a J
/// that is not finite), else `None`.
fn singular_j<const N: usize>(j: &SMatrix<f64, N, N>, q: &[f64]) -> Option<Error> {
    // a J that is not finite counts as singular
    let size = singular_values(j).map_or(f64::INFINITY, |sv| {
        sv.iter().map(|s| 1.0 / (s * s)).sum::<f64>().sqrt()
    });
    (size >= 1.0 / SINGULAR_TOL).then(|| Error::Singular {
        q: q.to_vec(),
        sigma_min: smallest(j),
    })
}

/// Why [J; Sigma] (J m x N in an N x N matrix whose last row is zero) has no usable inverse
/// at q: J singular ([`singular_j`]), else Sigma . U ~ 0 (`sigma_u`: its value, 0 where the
/// inverse that would give it failed).
fn singular_or_not<const N: usize>(j: &SMatrix<f64, N, N>, sigma_u: f64, q: &[f64]) -> Error {
    singular_j(j, q).unwrap_or(Error::SigmaSingular {
        q: q.to_vec(),
        sigma_u,
    })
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
