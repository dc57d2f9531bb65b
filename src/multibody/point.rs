//! The redundant state of an n-joint arm at one path point, as the planner uses it (the
//! paper's (5), (6), (10), (13) and (16) for any n, with gravity): from q (n), the task's rd and
//! rdd (m each) and Rv, the joint velocity qd = J+ rd + U Rv, the acceleration
//! qdd = J+ (rdd - Jdot qd) + U Ra, and the torque, affine in Ra:
//! tau = M U Ra + tau_J + d(qd) with tau_J = M J+ (rdd - Jdot qd) + C qd + g.

use super::robot::Robot;
use super::task::Task;
use crate::error::Result;
use crate::redundancy::Bounds;
use nalgebra::{DMatrix, DVector};

/// Everything (6), (10), (13) need at one path point for one redundant state.
#[derive(Debug, Clone, PartialEq)]
pub struct RedundantState {
    /// Joint angles q (n), rad.
    pub q: Vec<f64>,
    /// Redundant velocity Rv, rad/s.
    pub rv: f64,
    /// Unit null vector U (n), Sigma . U > 0.
    pub u: DVector<f64>,
    /// Joint velocity qd (n), rad/s, by (5).
    pub qd: DVector<f64>,
    /// Udot (n), 1/s.
    pub udot: DVector<f64>,
    /// Joint acceleration at Ra = 0, J+ (rdd - Jdot qd) (n), rad/s^2.
    pub qdd0: DVector<f64>,
    /// Torque per unit Ra, M U (n), N m s^2/rad.
    pub m_u: DVector<f64>,
    /// tau_J = M qdd0 + C qd + g (n), N m.
    pub tau_j: DVector<f64>,
    /// Friction d(qd) = c sign(qd) + b qd (n), N m.
    pub friction: DVector<f64>,
    /// The inertia matrix M(q) (n x n), kg m^2.
    pub mass: DMatrix<f64>,
    /// Sigma . U, rad/rad.
    pub sigma_u: f64,
    /// Sigma . J+ rd, rad/s.
    pub sigma_jpinv_rd: f64,
    /// Udot . U (zero since |U| = 1), 1/s.
    pub udot_u: f64,
    /// Udot . J+ rd, rad/s^2.
    pub udot_jpinv_rd: f64,
}

impl Robot {
    /// The state at configuration q (n, rad) for the hand's task velocity rd and acceleration
    /// rdd (m each: m/s and rad/s, m/s^2 and rad/s^2) and redundant velocity rv (rad/s); an
    /// error where J loses rank or [J; Sigma] is singular.
    pub fn redundant_state(
        &self,
        task: &Task,
        q: &[f64],
        rd: &DVector<f64>,
        rdd: &DVector<f64>,
        rv: f64,
    ) -> Result<RedundantState> {
        let chain = &self.chain;
        let p = chain.placement(q);
        let ns = super::null_space::NullSpace::new(&chain.task_jacobian(task, &p), &self.sigma, q)?;
        let jpinv_rd = &ns.jpinv * rd;
        // (5): qd = J+ rd + U Rv
        let qd = &jpinv_rd + &ns.u * rv;
        let jdot = chain.task_jacobian_dot(task, &p, qd.as_slice());
        let udot = ns.u_dot(&jdot);
        // (6) at Ra = 0: qdd0 = J+ (rdd - Jdot qd)
        let qdd0 = &ns.jpinv * (rdd - &jdot * &qd);
        let m = chain.mass_matrix(q);
        let sigma = DVector::from_column_slice(&self.sigma);
        // d_i = c_i sign(qd_i) + b_i qd_i
        let friction = DVector::from_fn(q.len(), |i, _| {
            self.coulomb[i] * crate::arm::sign(qd[i]) + self.viscous[i] * qd[i]
        });
        Ok(RedundantState {
            q: q.to_vec(),
            rv,
            m_u: &m * &ns.u,
            // (16) with gravity: tau_J = M qdd0 + C qd + g
            tau_j: &m * &qdd0 + chain.bias(q, qd.as_slice()),
            friction,
            mass: m,
            sigma_u: sigma.dot(&ns.u),
            sigma_jpinv_rd: sigma.dot(&jpinv_rd),
            udot_u: udot.dot(&ns.u),
            udot_jpinv_rd: udot.dot(&jpinv_rd),
            u: ns.u,
            qd,
            udot,
            qdd0,
        })
    }
}

impl RedundantState {
    /// (6): qdd = qdd0 + U Ra (n), rad/s^2.
    pub fn joint_acceleration(&self, ra: f64) -> DVector<f64> {
        &self.qdd0 + &self.u * ra
    }

    /// (1): tau = M U Ra + tau_J + d(qd) (n), N m.
    pub fn torque(&self, ra: f64) -> DVector<f64> {
        &self.m_u * ra + &self.tau_j + &self.friction
    }

    /// (13): the Ra interval (rad/s^2) keeping |tau_i| <= tau_lim_i (n limits, N m).
    pub fn torque_bounds(&self, tau_lim: &[f64]) -> Bounds {
        let offset = &self.tau_j + &self.friction;
        let mut b = Bounds::unbounded();
        for (i, lim) in tau_lim.iter().enumerate() {
            b.clip(i, self.m_u[i], offset[i], *lim);
        }
        b
    }

    /// (10): d/dt [Rx, Rv] = [Sigma U Rv + Sigma J+ rd, Udot U Rv + Udot J+ rd + Ra] with
    /// input Ra; rad/s and rad/s^2.
    pub fn state_derivative(&self, ra: f64) -> [f64; 2] {
        [
            self.sigma_u * self.rv + self.sigma_jpinv_rd,
            self.udot_u * self.rv + self.udot_jpinv_rd + ra,
        ]
    }
}
