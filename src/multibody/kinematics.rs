//! Forward kinematics of the chain: every link's world frame at q, the hand site's pose, its
//! Jacobian (translation and rotation, each 3 x n) and Jdot qd, and the links' velocities and
//! accelerations that the Newton-Euler recursion (`dynamics`) builds on.

use super::{Chain, Frame, V3};
use nalgebra::{DMatrix, Rotation3, Unit};

/// Where every link is at one configuration q (n, rad), in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    /// Each link's frame (n).
    pub frames: Vec<Frame>,
    /// Each joint's unit axis z_i (n x 3).
    pub axes: Vec<V3>,
    /// A point a_i on each joint's axis (n x 3), m.
    pub anchors: Vec<V3>,
}

/// A link's motion: angular velocity omega (rad/s) and acceleration alpha (rad/s^2), and the
/// linear acceleration of its joint's anchor a_i (m/s^2), all in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkMotion {
    /// Angular velocity (3), rad/s.
    pub omega: V3,
    /// Angular acceleration (3), rad/s^2.
    pub alpha: V3,
    /// Linear acceleration of the anchor (3), m/s^2.
    pub anchor_acc: V3,
}

impl LinkMotion {
    /// Acceleration of the point x (world, m) fixed on this link whose anchor is at `anchor`:
    /// a(x) = a(anchor) + alpha x d + omega x (omega x d), d = x - anchor (m/s^2).
    pub fn point_acc(&self, anchor: &V3, x: &V3) -> V3 {
        let d = x - anchor;
        self.anchor_acc + self.alpha.cross(&d) + self.omega.cross(&self.omega.cross(&d))
    }
}

impl Chain {
    /// The world frame of every link at q (n, rad): frame_i = frame_{i-1} fixed_i
    /// Rot(axis_i, q_i - q0_i) about the anchor.
    pub fn placement(&self, q: &[f64]) -> Placement {
        let n = self.dof();
        let mut p = Placement {
            frames: Vec::with_capacity(n),
            axes: Vec::with_capacity(n),
            anchors: Vec::with_capacity(n),
        };
        let mut world = Frame::identity();
        for (link, &qi) in self.links.iter().zip(q) {
            let before = world.then(&link.fixed);
            let r = Rotation3::from_axis_angle(&Unit::new_unchecked(link.axis), qi - link.q0)
                .into_inner();
            // turning about the anchor c: x -> R (x - c) + c
            let joint = Frame {
                rot: r,
                pos: link.anchor - r * link.anchor,
            };
            world = before.then(&joint);
            p.axes.push(before.rot * link.axis);
            p.anchors.push(before.point(&link.anchor));
            p.frames.push(world);
        }
        p
    }

    /// The hand site's world frame at a placement.
    pub fn hand_frame(&self, p: &Placement) -> Frame {
        p.frames[self.dof() - 1].then(&self.hand)
    }

    /// The hand's Jacobians at a placement: translational (3 x n, m/rad), column i
    /// z_i x (p_hand - a_i), and rotational (3 x n), column i z_i.
    pub fn hand_jacobian(&self, p: &Placement) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.dof();
        let x = self.hand_frame(p).pos;
        let (mut jp, mut jr) = (DMatrix::zeros(3, n), DMatrix::zeros(3, n));
        for i in 0..n {
            jp.column_mut(i)
                .copy_from(&p.axes[i].cross(&(x - p.anchors[i])));
            jr.column_mut(i).copy_from(&p.axes[i]);
        }
        (jp, jr)
    }

    /// The time derivatives of the hand's Jacobians at joint velocity qd (n, rad/s), each 3 x n:
    /// with omega_j = sum_{i<j} z_i qd_i the velocity of the body before joint j,
    /// zdot_j = omega_j x z_j, adot_j = sum_{i<j} z_i qd_i x (a_j - a_i) and pdot = Jp qd,
    /// column j of Jpdot is zdot_j x (p - a_j) + z_j x (pdot - adot_j), of Jrdot zdot_j.
    pub fn hand_jacobian_dot(&self, p: &Placement, qd: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.dof();
        let x = self.hand_frame(p).pos;
        let (jp, _) = self.hand_jacobian(p);
        let xdot = &jp * nalgebra::DVector::from_column_slice(qd);
        let xdot = V3::new(xdot[0], xdot[1], xdot[2]);
        let (mut dp, mut dr) = (DMatrix::zeros(3, n), DMatrix::zeros(3, n));
        let (mut omega, mut adot) = (V3::zeros(), V3::zeros());
        for (j, &qdj) in qd.iter().enumerate().take(n) {
            if j > 0 {
                // the anchor a_j moves with link j - 1
                adot += omega.cross(&(p.anchors[j] - p.anchors[j - 1]));
            }
            let zdot = omega.cross(&p.axes[j]);
            let col = zdot.cross(&(x - p.anchors[j])) + p.axes[j].cross(&(xdot - adot));
            dp.column_mut(j).copy_from(&col);
            dr.column_mut(j).copy_from(&zdot);
            omega += p.axes[j] * qdj;
        }
        (dp, dr)
    }

    /// Each link's motion at joint velocity qd (n, rad/s) and acceleration qdd (n, rad/s^2),
    /// the base's anchor accelerating at `base_acc` (m/s^2; -gravity puts gravity in):
    /// omega_i = omega_{i-1} + z_i qd_i, alpha_i = alpha_{i-1} + z_i qdd_i + omega_{i-1} x z_i qd_i,
    /// a(a_i) = the acceleration of a_i as a point of link i - 1.
    pub fn motion(&self, p: &Placement, qd: &[f64], qdd: &[f64], base_acc: V3) -> Vec<LinkMotion> {
        let mut out: Vec<LinkMotion> = Vec::with_capacity(self.dof());
        for i in 0..self.dof() {
            let (prev, anchor_acc) = match i.checked_sub(1).map(|j| (out[j], j)) {
                Some((m, j)) => (m, m.point_acc(&p.anchors[j], &p.anchors[i])),
                None => (
                    LinkMotion {
                        omega: V3::zeros(),
                        alpha: V3::zeros(),
                        anchor_acc: base_acc,
                    },
                    base_acc,
                ),
            };
            let spin = p.axes[i] * qd[i];
            out.push(LinkMotion {
                omega: prev.omega + spin,
                alpha: prev.alpha + p.axes[i] * qdd[i] + prev.omega.cross(&spin),
                anchor_acc,
            });
        }
        out
    }

    /// Jdot qd of the hand at joint velocity qd (n, rad/s): the hand's linear (m/s^2) and
    /// angular (rad/s^2) acceleration at qdd = 0 without gravity.
    pub fn hand_jdot_qd(&self, p: &Placement, qd: &[f64]) -> (V3, V3) {
        let n = self.dof();
        let zero = vec![0.0; n];
        let m = self.motion(p, qd, &zero, V3::zeros());
        let last = m[n - 1];
        let x = self.hand_frame(p).pos;
        (last.point_acc(&p.anchors[n - 1], &x), last.alpha)
    }
}
