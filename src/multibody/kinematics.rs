//! Forward kinematics of the chain: every link's world frame at q, the hand site's pose, its
//! Jacobian (translation and rotation, each 3 x n) and Jdot qd, and the links' velocities and
//! accelerations that the Newton-Euler recursion (`dynamics`) builds on. The placement and the
//! Jacobians' columns are held in arrays of [`MAX_JOINTS`] (no allocation per state: the
//! planner places the links millions of times); the matrices are built from them at the
//! size the caller needs (`task`).

pub use super::MAX_JOINTS;
use super::{Chain, Frame, M3, V3};
use nalgebra::{DMatrix, Rotation3, Unit};

/// Where every link is at one configuration q (n, rad), in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// Joints n.
    n: usize,
    /// Each link's frame (the first n).
    frames: [Frame; MAX_JOINTS],
    /// Each joint's unit axis z_i (the first n).
    axes: [V3; MAX_JOINTS],
    /// A point a_i on each joint's axis (the first n), m.
    anchors: [V3; MAX_JOINTS],
}

impl Placement {
    /// Each link's frame (n).
    pub fn frames(&self) -> &[Frame] {
        &self.frames[..self.n]
    }
    /// Each joint's unit axis z_i (n x 3).
    pub fn axes(&self) -> &[V3] {
        &self.axes[..self.n]
    }
    /// A point a_i on each joint's axis (n x 3), m.
    pub fn anchors(&self) -> &[V3] {
        &self.anchors[..self.n]
    }
}

/// Per joint one 3-vector (the first n of [`MAX_JOINTS`]): a Jacobian's columns.
pub type Columns = [V3; MAX_JOINTS];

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
    /// At rest, the anchor accelerating at `anchor_acc` (m/s^2).
    fn still(anchor_acc: V3) -> LinkMotion {
        LinkMotion {
            omega: V3::zeros(),
            alpha: V3::zeros(),
            anchor_acc,
        }
    }

    /// Acceleration of the point x (world, m) fixed on this link whose anchor is at `anchor`:
    /// a(x) = a(anchor) + alpha x d + omega x (omega x d), d = x - anchor (m/s^2).
    pub fn point_acc(&self, anchor: &V3, x: &V3) -> V3 {
        let d = x - anchor;
        self.anchor_acc + self.alpha.cross(&d) + self.omega.cross(&self.omega.cross(&d))
    }
}

/// The link's frame `before` its joint turned by `angle` (rad) about the joint's axis through
/// its anchor c: x -> R (x - c) + c. A joint about its body's z axis through the origin (every
/// joint of a MuJoCo Menagerie arm) turns the first two columns only:
/// [b0 b1 b2] Rz = [c b0 + s b1, c b1 - s b0, b2].
fn turned(before: &Frame, link: &super::Link, angle: f64) -> Frame {
    if link.axis == V3::z() && link.anchor == V3::zeros() {
        let (s, c) = angle.sin_cos();
        let b = &before.rot;
        let (b0, b1) = (b.column(0), b.column(1));
        let rot = M3::from_columns(&[b0 * c + b1 * s, b1 * c - b0 * s, b.column(2).into_owned()]);
        return Frame {
            rot,
            pos: before.pos,
        };
    }
    let r = Rotation3::from_axis_angle(&Unit::new_unchecked(link.axis), angle).into_inner();
    before.then(&Frame {
        rot: r,
        pos: link.anchor - r * link.anchor,
    })
}

/// The translational Jacobian's columns at a placement with the hand at x (m): column i
/// z_i x (x - a_i), m/rad.
fn translation_columns(p: &Placement, x: &V3) -> Columns {
    let mut jp = [V3::zeros(); MAX_JOINTS];
    for ((c, z), a) in jp.iter_mut().zip(p.axes()).zip(p.anchors()) {
        *c = z.cross(&(x - a));
    }
    jp
}

/// A 3 x n matrix of the first n columns.
fn matrix(cols: &Columns, n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(3, n, |r, c| cols[c][r])
}

impl Chain {
    /// The world frame of every link at q (n, rad): frame_i = frame_{i-1} fixed_i
    /// Rot(axis_i, q_i - q0_i) about the anchor. The links q reaches, at most [`MAX_JOINTS`]
    /// (`Chain::from_model` refuses longer chains).
    pub fn placement(&self, q: &[f64]) -> Placement {
        let mut p = Placement {
            n: self.dof().min(q.len()).min(MAX_JOINTS),
            frames: [Frame::identity(); MAX_JOINTS],
            axes: [V3::zeros(); MAX_JOINTS],
            anchors: [V3::zeros(); MAX_JOINTS],
        };
        let mut world = Frame::identity();
        for (i, (link, &qi)) in self.links.iter().zip(q).take(MAX_JOINTS).enumerate() {
            let before = world.then(&link.fixed);
            world = turned(&before, link, qi - link.q0);
            p.axes[i] = before.rot * link.axis;
            p.anchors[i] = before.point(&link.anchor);
            p.frames[i] = world;
        }
        p
    }

    /// The hand site's world frame at a placement.
    pub fn hand_frame(&self, p: &Placement) -> Frame {
        p.frames[p.n.saturating_sub(1)].then(&self.hand)
    }

    /// The hand's Jacobians at a placement: translational (3 x n, m/rad), column i
    /// z_i x (p_hand - a_i), and rotational (3 x n), column i z_i.
    pub fn hand_jacobian(&self, p: &Placement) -> (DMatrix<f64>, DMatrix<f64>) {
        let (jp, jr) = self.hand_jacobian_columns(p);
        (matrix(&jp, p.n), matrix(&jr, p.n))
    }

    /// [`Chain::hand_jacobian`]'s columns (translational, rotational).
    pub fn hand_jacobian_columns(&self, p: &Placement) -> (Columns, Columns) {
        (translation_columns(p, &self.hand_frame(p).pos), p.axes)
    }

    /// The time derivatives of the hand's Jacobians at joint velocity qd (n, rad/s), each 3 x n:
    /// with omega_j = sum_{i<j} z_i qd_i the velocity of the body before joint j,
    /// zdot_j = omega_j x z_j, adot_j = sum_{i<j} z_i qd_i x (a_j - a_i) and pdot = Jp qd,
    /// column j of Jpdot is zdot_j x (p - a_j) + z_j x (pdot - adot_j), of Jrdot zdot_j.
    pub fn hand_jacobian_dot(&self, p: &Placement, qd: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        let (dp, dr) = self.hand_jacobian_dot_columns(p, qd);
        (matrix(&dp, p.n), matrix(&dr, p.n))
    }

    /// [`Chain::hand_jacobian_dot`]'s columns (translational, rotational).
    pub fn hand_jacobian_dot_columns(&self, p: &Placement, qd: &[f64]) -> (Columns, Columns) {
        let x = self.hand_frame(p).pos;
        let jp = translation_columns(p, &x);
        // pdot = Jp qd
        let xdot = jp.iter().zip(qd).fold(V3::zeros(), |s, (c, v)| s + c * *v);
        let (mut dp, mut dr) = ([V3::zeros(); MAX_JOINTS], [V3::zeros(); MAX_JOINTS]);
        let (mut omega, mut adot) = (V3::zeros(), V3::zeros());
        for (j, &qdj) in qd.iter().enumerate().take(p.n) {
            if j > 0 {
                // the anchor a_j moves with link j - 1
                adot += omega.cross(&(p.anchors[j] - p.anchors[j - 1]));
            }
            let zdot = omega.cross(&p.axes[j]);
            dp[j] = zdot.cross(&(x - p.anchors[j])) + p.axes[j].cross(&(xdot - adot));
            dr[j] = zdot;
            omega += p.axes[j] * qdj;
        }
        (dp, dr)
    }

    /// Each link's motion (the first n; as many as qd and qdd give) at joint velocity qd (n,
    /// rad/s) and acceleration qdd
    /// (n, rad/s^2), the base's anchor accelerating at `base_acc` (m/s^2; -gravity puts
    /// gravity in): omega_i = omega_{i-1} + z_i qd_i,
    /// alpha_i = alpha_{i-1} + z_i qdd_i + omega_{i-1} x z_i qd_i,
    /// a(a_i) = the acceleration of a_i as a point of link i - 1.
    pub fn motion(
        &self,
        p: &Placement,
        qd: &[f64],
        qdd: &[f64],
        base_acc: V3,
    ) -> [LinkMotion; MAX_JOINTS] {
        let mut out = [LinkMotion::still(base_acc); MAX_JOINTS];
        let mut prev = LinkMotion::still(base_acc);
        for i in 0..p.n.min(qd.len()).min(qdd.len()) {
            let anchor_acc = match i.checked_sub(1) {
                Some(j) => prev.point_acc(&p.anchors[j], &p.anchors[i]),
                None => base_acc,
            };
            let spin = p.axes[i] * qd[i];
            out[i] = LinkMotion {
                omega: prev.omega + spin,
                alpha: prev.alpha + p.axes[i] * qdd[i] + prev.omega.cross(&spin),
                anchor_acc,
            };
            prev = out[i];
        }
        out
    }
}
