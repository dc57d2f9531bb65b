//! A serial chain of n hinge joints read from the MuJoCo model's body tree, for any n: its
//! forward kinematics, the hand site's pose and Jacobian, Jdot qd (`kinematics`), and the
//! rigid-body dynamics M(q), the bias C(q, qd) qd + g(q) and the inverse dynamics by recursive
//! Newton-Euler (`dynamics`). It holds no friction or limits (those are the arm's) and never
//! calls MuJoCo after it is read: MuJoCo is what the tests check it against.
//!
//! Conventions (MuJoCo's): a body's frame is its parent's moved by `pos` and turned by `quat`;
//! a hinge turns its body by q - qpos0 about `axis` through `jnt_pos` (both in the body's
//! frame). A body without a joint is welded to its parent: its mass is folded into the nearest
//! jointed ancestor (link), or into the fixed base when there is none.

pub mod dynamics;
pub mod ik;
pub mod kinematics;
pub mod null_space;
pub mod placed;
pub mod robot;
pub mod srs;
pub mod task;

use crate::error::{Error, Result};
use crate::mujoco::{Model, ObjType};
use nalgebra::{Const, DimMin, Matrix3, Quaternion, UnitQuaternion, Vector3};

/// A 3-vector, m, rad/s or N depending on use.
pub type V3 = Vector3<f64>;
/// A 3x3 matrix: a rotation or an inertia tensor (kg m^2).
pub type M3 = Matrix3<f64>;

/// MuJoCo's joint type number of a hinge (mjJNT_HINGE).
const HINGE: i32 = 3;

/// A rigid transform: x_parent = rot x_child + pos.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Rotation child -> parent (3x3).
    pub rot: M3,
    /// Child origin in the parent's frame (3), m.
    pub pos: V3,
}

impl Frame {
    /// No motion.
    pub fn identity() -> Frame {
        Frame {
            rot: M3::identity(),
            pos: V3::zeros(),
        }
    }

    /// This frame followed by `child` (a frame given in this one).
    pub fn then(&self, child: &Frame) -> Frame {
        // x = R_a (R_b x + p_b) + p_a
        Frame {
            rot: self.rot * child.rot,
            pos: self.rot * child.pos + self.pos,
        }
    }

    /// The inverse motion, parent -> child: x -> R^T (x - p).
    pub fn inverse(&self) -> Frame {
        let rt = self.rot.transpose();
        Frame {
            rot: rt,
            pos: -(rt * self.pos),
        }
    }

    /// A point given in this frame, in the parent's (3), m.
    pub fn point(&self, x: &V3) -> V3 {
        self.rot * x + self.pos
    }
}

/// One link: a hinge and every body welded to its body.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// The link's frame at q = qpos0 in the previous link's frame (the world for the first).
    pub fixed: Frame,
    /// Joint axis, unit, in the link's frame (3).
    pub axis: V3,
    /// Point on the axis in the link's frame (3), m.
    pub anchor: V3,
    /// Reference angle qpos0, rad: the link has `fixed` at q = qpos0.
    pub q0: f64,
    /// Mass of the link and its welded bodies, kg.
    pub mass: f64,
    /// Their centre of mass in the link's frame (3), m.
    pub com: V3,
    /// Their inertia about that centre, in the link's frame (3x3), kg m^2.
    pub inertia: M3,
    /// Rotor inertia (MuJoCo's armature) on the joint, kg m^2.
    pub armature: f64,
    /// The joint's range (lo, hi), rad, when the model limits it.
    pub range: Option<(f64, f64)>,
}

/// A serial chain of hinge joints from the base to the hand site.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// The links from the base outwards, one per joint (joint i is qpos[i]).
    pub links: Vec<Link>,
    /// The hand site's frame in the last link's frame.
    pub hand: Frame,
    /// Gravity in the world frame (3), m/s^2.
    pub gravity: V3,
}

/// The most joints a chain may have: the capacity of a placement (`kinematics`).
pub const MAX_JOINTS: usize = 8;

/// Runs `$body` with the constant `$N` equal to `$n`, the joints of a chain (1 to
/// [`MAX_JOINTS`]), so that a computation made at a fixed size serves any chain;
/// `$other` for any other `$n` (a chain has at most `MAX_JOINTS`: `Chain::from_model`). With
/// `@` and a list of sizes after `;`, those sizes alone.
macro_rules! with_joints {
    ($n:expr, $N:ident => $body:expr, $other:expr) => {
        $crate::multibody::with_joints!(@ $n, $N => $body, $other; 1 2 3 4 5 6 7 8)
    };
    (@ $n:expr, $N:ident => $body:expr, $other:expr; $($k:literal)*) => {
        match $n {
            $(
                $k => {
                    const $N: usize = $k;
                    $body
                }
            )*
            _ => $other,
        }
    };
}
pub(crate) use with_joints;

/// The fixed sizes N whose N x N matrices nalgebra factors by LU: every joint count (nalgebra
/// states it per size, so code generic in N names it as `Const<N>: Factorable<N>`).
pub trait Factorable<const N: usize>: DimMin<Const<N>, Output = Const<N>> {}

impl<const N: usize> Factorable<N> for Const<N> where Const<N>: DimMin<Const<N>, Output = Const<N>> {}

/// A chain of `n` joints, more than a placement holds.
pub(crate) fn too_many_joints(n: usize) -> Error {
    field(
        "joint",
        format!("{n} joints: a chain has at most {}", MAX_JOINTS),
    )
}

/// The model's field `name` refused for `reason`.
pub(super) fn field(name: impl Into<String>, reason: impl Into<String>) -> Error {
    Error::ModelField {
        field: name.into(),
        reason: reason.into(),
    }
}

/// MuJoCo's (w, x, y, z) quaternion as a rotation matrix.
fn rotation(q: &[f64]) -> M3 {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
        .to_rotation_matrix()
        .into_inner()
}

/// Rows 3i..3i+3 of a flat array as a vector.
fn v3(a: &[f64], i: usize) -> V3 {
    V3::new(a[3 * i], a[3 * i + 1], a[3 * i + 2])
}

/// Body b's frame in its parent's.
fn body_frame(model: &Model, b: usize) -> Frame {
    Frame {
        rot: rotation(&model.body_quat()[4 * b..4 * b + 4]),
        pos: v3(model.body_pos(), b),
    }
}

/// Mass, centre of mass and inertia about it of body b, in b's frame.
fn body_inertial(model: &Model, b: usize) -> (f64, V3, M3) {
    let r = rotation(&model.body_iquat()[4 * b..4 * b + 4]);
    let principal = M3::from_diagonal(&v3(model.body_inertia(), b));
    // I_body = R_i diag(I) R_i^T
    let inertia = r * principal * r.transpose();
    (model.body_mass()[b], v3(model.body_ipos(), b), inertia)
}

/// Mass properties (m, c, I about c) being summed in one frame.
pub(super) struct Mass {
    m: f64,
    /// Sum of m_b c_b, kg m.
    first: V3,
    /// Sum over bodies of I_b + m_b (|c_b|^2 E - c_b c_b^T), about the frame's origin.
    second: M3,
}

impl Mass {
    pub(super) fn zero() -> Mass {
        Mass {
            m: 0.0,
            first: V3::zeros(),
            second: M3::zeros(),
        }
    }

    /// Adds a body of mass m, centre c and inertia i about c, all in this frame.
    pub(super) fn add(&mut self, m: f64, c: &V3, i: &M3) {
        self.m += m;
        self.first += m * c;
        // parallel axes: I_o = I_c + m (|c|^2 E - c c^T)
        self.second += i + m * (M3::identity() * c.norm_squared() - c * c.transpose());
    }

    /// (mass, centre, inertia about the centre).
    pub(super) fn total(&self) -> (f64, V3, M3) {
        if self.m <= 0.0 {
            return (0.0, V3::zeros(), M3::zeros());
        }
        let c = self.first / self.m;
        let i = self.second - self.m * (M3::identity() * c.norm_squared() - c * c.transpose());
        (self.m, c, i)
    }
}

impl Chain {
    /// Reads the chain from a loaded model: every joint a hinge, one per body, each body's
    /// nearest jointed ancestor the previous joint's (a serial chain, joints numbered from the
    /// base), and the site `hand` on the last link or a body welded to it. Refused otherwise,
    /// naming the model field.
    pub fn from_model(model: &Model) -> Result<Chain> {
        let links = jointed_bodies(model)?;
        let owner = owners(model, &links)?;
        let parent = |b: usize| model.body_parentid()[b] as usize;
        // each body's frame in its owner's (the world's when it has none)
        let mut in_owner = vec![Frame::identity(); model.nbody()];
        for b in 1..model.nbody() {
            if owner[b] == owner[parent(b)] {
                in_owner[b] = in_owner[parent(b)].then(&body_frame(model, b));
            }
        }
        let mut mass: Vec<Mass> = links.iter().map(|_| Mass::zero()).collect();
        for b in 1..model.nbody() {
            if let Some(k) = owner[b] {
                let (m, c, i) = body_inertial(model, b);
                let t = in_owner[b];
                mass[k].add(m, &t.point(&c), &(t.rot * i * t.rot.transpose()));
            }
        }
        let site = model
            .name2id(ObjType::Site, "hand")
            .ok_or_else(|| field("site hand", "missing"))?;
        let sb = model.site_bodyid()[site] as usize;
        if owner[sb] != Some(links.len() - 1) {
            return Err(field(
                "site hand",
                "must be on the last jointed body or a body welded to it",
            ));
        }
        let hand = in_owner[sb].then(&Frame {
            rot: rotation(&model.site_quat()[4 * site..4 * site + 4]),
            pos: v3(model.site_pos(), site),
        });
        let links = links
            .iter()
            .zip(&mass)
            .enumerate()
            .map(|(k, (&b, mass))| {
                let (m, com, inertia) = mass.total();
                Link {
                    // the welded bodies between the previous link and this one, then this one
                    fixed: in_owner[parent(b)].then(&body_frame(model, b)),
                    axis: v3(model.jnt_axis(), k).normalize(),
                    anchor: v3(model.jnt_pos(), k),
                    q0: model.qpos0()[k],
                    mass: m,
                    com,
                    inertia,
                    armature: model.dof_armature()[k],
                    range: (model.jnt_limited()[k] != 0).then(|| {
                        let r = model.jnt_range();
                        (r[2 * k], r[2 * k + 1])
                    }),
                }
            })
            .collect();
        let g = model.gravity();
        Ok(Chain {
            links,
            hand,
            gravity: V3::new(g[0], g[1], g[2]),
        })
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// The first joint (0-based) of q (n, rad) outside its range, if any.
    pub fn out_of_range(&self, q: &[f64]) -> Option<usize> {
        self.links
            .iter()
            .zip(q)
            .position(|(l, &x)| l.range.is_some_and(|(lo, hi)| !(lo..=hi).contains(&x)))
    }
}

/// The body of each joint, checked to make a serial chain of hinges numbered from the base.
fn jointed_bodies(model: &Model) -> Result<Vec<usize>> {
    let n = model.njnt();
    if n == 0 || model.nq() != n || model.nv() != n {
        return Err(field(
            "joint",
            format!(
                "need n >= 1 hinge joints (nq = nv = n), got {n} joints, nq {}, nv {}",
                model.nq(),
                model.nv()
            ),
        ));
    }
    if n > MAX_JOINTS {
        return Err(too_many_joints(n));
    }
    let bodies: Vec<usize> = model.jnt_bodyid().iter().map(|&b| b as usize).collect();
    for (j, &t) in model.jnt_type().iter().enumerate() {
        if t != HINGE {
            return Err(field(format!("jnt_type[{j}]"), "must be a hinge"));
        }
        if bodies[..j].contains(&bodies[j]) {
            return Err(field(
                format!("jnt_bodyid[{j}]"),
                "one joint per body (a body with two joints is not a serial link)",
            ));
        }
    }
    Ok(bodies)
}

/// The link (joint index) each body moves with: its own joint's, else its parent's; `None` for
/// the world and the bodies welded to it. Errors when the joints do not follow one another.
fn owners(model: &Model, links: &[usize]) -> Result<Vec<Option<usize>>> {
    let mut owner = vec![None; model.nbody()];
    for b in 1..model.nbody() {
        let parent = model.body_parentid()[b] as usize;
        let own = links.iter().position(|&l| l == b);
        // joint k's body hangs from link k - 1 (from the base for k = 0)
        if let Some(k) = own {
            if owner[parent] != k.checked_sub(1) {
                return Err(field(
                    format!("jnt_bodyid[{k}]"),
                    "the joints must form one serial chain numbered from the base",
                ));
            }
        }
        owner[b] = own.or(owner[parent]);
    }
    Ok(owner)
}
