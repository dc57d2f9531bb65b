//! Rigid-body dynamics of the chain, (1) without friction: tau = M(q) qdd + C(q, qd) qd + g(q),
//! by recursive Newton-Euler (Luh, Walker and Paul) in the world frame, and the inertia matrix
//! M(q) from the links' centre-of-mass Jacobians. The rotor inertia (armature) adds to M's
//! diagonal, as in MuJoCo. Each quantity is computed once into a matrix or slice of the
//! caller's size: dynamic (any n) or fixed (N, the planner's, no allocation).

use super::kinematics::{Placement, MAX_JOINTS};
use super::{Chain, Mass, V3};
use nalgebra::{DMatrix, DVector, Dim, Matrix, SMatrix, SVector, StorageMut};

impl Chain {
    /// tau = M qdd + C qd + g (n, N m) at q (n, rad), qd (n, rad/s), qdd (n, rad/s^2).
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
        let p = self.placement(q);
        self.newton_euler(&p, qd, qdd, -self.gravity)
    }

    /// The bias C(q, qd) qd + g(q) (n, N m): MuJoCo's qfrc_bias.
    pub fn bias(&self, q: &[f64], qd: &[f64]) -> DVector<f64> {
        self.bias_at(&self.placement(q), qd)
    }

    /// The bias at a placement (n, N m).
    pub fn bias_at(&self, p: &Placement, qd: &[f64]) -> DVector<f64> {
        self.newton_euler(p, qd, &[0.0; MAX_JOINTS], -self.gravity)
    }

    /// The bias at a placement of an N-joint chain (N, N m).
    pub fn bias_fixed<const N: usize>(&self, p: &Placement, qd: &[f64]) -> SVector<f64, N> {
        let mut tau = SVector::<f64, N>::zeros();
        let zero = [0.0; MAX_JOINTS];
        self.newton_euler_into(p, (qd, &zero), -self.gravity, tau.as_mut_slice());
        tau
    }

    /// The gravity torque g(q) (n, N m).
    pub fn gravity_torque(&self, q: &[f64]) -> DVector<f64> {
        let zero = [0.0; MAX_JOINTS];
        let n = self.dof().min(MAX_JOINTS);
        self.inverse_dynamics(q, &zero[..n], &zero[..n])
    }

    /// The recursion at a placement, the base accelerating at `base_acc` (m/s^2): tau (n, N m)
    /// (see [`Chain::newton_euler_into`]).
    pub fn newton_euler(
        &self,
        p: &Placement,
        qd: &[f64],
        qdd: &[f64],
        base_acc: V3,
    ) -> DVector<f64> {
        let mut tau = DVector::zeros(self.dof());
        self.newton_euler_into(p, (qd, qdd), base_acc, tau.as_mut_slice());
        tau
    }

    /// The recursion at a placement with joint velocity and acceleration (qd, qdd) (n each,
    /// rad/s and rad/s^2), the base accelerating at `base_acc` (m/s^2), into tau (n, N m):
    /// forwards each link's motion, then backwards the force f_i and moment n_i (about a_i) the
    /// link receives through its joint,
    /// f_i = m_i a(c_i) + f_{i+1},
    /// n_i = I_i alpha_i + omega_i x I_i omega_i + (c_i - a_i) x m_i a(c_i) + n_{i+1}
    ///       + (a_{i+1} - a_i) x f_{i+1},
    /// tau_i = z_i . n_i + armature_i qdd_i.
    pub fn newton_euler_into(
        &self,
        p: &Placement,
        (qd, qdd): (&[f64], &[f64]),
        base_acc: V3,
        tau: &mut [f64],
    ) {
        let n = self.dof().min(tau.len()).min(p.frames().len());
        let motion = self.motion(p, qd, qdd, base_acc);
        let (frames, anchors, axes) = (p.frames(), p.anchors(), p.axes());
        let (mut f, mut moment) = (V3::zeros(), V3::zeros());
        for i in (0..n).rev() {
            let link = &self.links[i];
            let frame = &frames[i];
            let (m, a) = (&motion[i], &anchors[i]);
            let c = frame.point(&link.com);
            // I_world = R I R^T
            let inertia = frame.rot * link.inertia * frame.rot.transpose();
            let force = link.mass * m.point_acc(a, &c);
            let torque = inertia * m.alpha + m.omega.cross(&(inertia * m.omega));
            // the outer link's joint force acts at its anchor
            let lever = if i + 1 < n {
                anchors[i + 1] - a
            } else {
                V3::zeros()
            };
            moment = torque + (c - a).cross(&force) + moment + lever.cross(&f);
            f += force;
            tau[i] = axes[i].dot(&moment) + link.armature * qdd[i];
        }
    }

    /// M(q) (n x n, kg m^2) by composite rigid bodies (see [`Chain::mass_matrix_into`]).
    pub fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        self.mass_matrix_at(&self.placement(q))
    }

    /// M at a placement (n x n), kg m^2.
    pub fn mass_matrix_at(&self, p: &Placement) -> DMatrix<f64> {
        let n = self.dof();
        let mut m = DMatrix::zeros(n, n);
        self.mass_matrix_into(p, &mut m);
        m
    }

    /// M at a placement of an N-joint chain (N x N), kg m^2.
    pub fn mass_matrix_fixed<const N: usize>(&self, p: &Placement) -> SMatrix<f64, N, N> {
        let mut m = SMatrix::zeros();
        self.mass_matrix_into(p, &mut m);
        m
    }

    /// M at a placement into `m` (n x n, zero on entry), kg m^2, by composite rigid bodies: for
    /// each joint k, the links k..n taken as one rigid body (mass m_k*, centre c_k*, inertia
    /// I_k* about it), turned about z_k at unit acceleration from rest; joint j <= k feels the
    /// moment of its inertial reaction about a_j:
    /// M_jk = z_j . (I_k* z_k + (c_k* - a_j) x m_k* (z_k x (c_k* - a_k))); armature on the
    /// diagonal.
    pub fn mass_matrix_into<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
        &self,
        p: &Placement,
        m: &mut Matrix<f64, R, C, S>,
    ) {
        let n = self
            .dof()
            .min(m.nrows())
            .min(m.ncols())
            .min(p.frames().len());
        let (frames, anchors, axes) = (p.frames(), p.anchors(), p.axes());
        let mut composite = Mass::zero();
        for k in (0..n).rev() {
            let link = &self.links[k];
            let frame = &frames[k];
            // I_world = R I R^T
            let inertia = frame.rot * link.inertia * frame.rot.transpose();
            composite.add(link.mass, &frame.point(&link.com), &inertia);
            let (mass, c, i) = composite.total();
            let z = axes[k];
            let force = mass * z.cross(&(c - anchors[k]));
            let spin = i * z;
            for j in 0..=k {
                let mjk = axes[j].dot(&(spin + (c - anchors[j]).cross(&force)));
                m[(j, k)] = mjk;
                m[(k, j)] = mjk;
            }
            m[(k, k)] += link.armature;
        }
    }
}
