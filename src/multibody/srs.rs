//! Closed-form inverse kinematics of a spherical-revolute-spherical (SRS) arm with its third
//! joint held: the KUKA LBR iiwa's geometry, where joints 1-3 meet at the shoulder S, joints
//! 5-7 at the wrist W, and Sigma selects joint 3 (Rx = sigma_3 q3). A `pose` task fixes the
//! hand's frame H*, so with the product of exponentials about the joints' world axes at the
//! reference configuration q0 (theta = q - q0, e_i = exp(xi_i theta_i), H(q) = e_1 .. e_7 H0):
//!
//! 1. the wrist W* = H* H0^-1 W0 (e_5, e_6, e_7 leave W0 where it is);
//! 2. theta_4 from |e_4 W0 - S| = |W* - S| (e_1 .. e_3 turn about lines through S; Paden-Kahan
//!    subproblem 3);
//! 3. theta_1, theta_2 from e_1 e_2 (e_3 e_4 W0) = W* (subproblem 2);
//! 4. theta_5, theta_6 from e_5 e_6 z_7 = G z_7 with G = (e_1 .. e_4)^-1 H* H0^-1 (subproblem 2
//!    on joint 7's axis), theta_7 from the rest of G (subproblem 1).
//!
//! Each step has two solutions; the seed's is taken (the branch by continuity, as Newton's
//! method from the seed keeps it): for theta_4 the one nearer the seed's angle, for the pairs
//! of subproblem 2 the one on the seed's side of the plane of the two axes. The result is a start for Newton's method
//! (`ik`), which checks it: where a step degenerates (the wrist or the shoulder singular, the
//! target out of reach) there is no closed form and Newton starts from the seed.

use super::{Chain, Frame, M3, V3};
use crate::arm::wrap_pi;

/// Joints of an SRS arm.
pub const SRS_JOINTS: usize = 7;
/// Axes meet when they pass within this of one point, m.
const MEET: f64 = 1e-9;
/// A vector's part across an axis below this (of its length) leaves the angle undetermined.
const DEGENERATE: f64 = 1e-6;
/// The closed form is a start only when no joint lies farther than this from the seed, rad.
const NEAR_SEED: f64 = 0.5;

/// An SRS arm's axes at its reference configuration, in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Srs {
    /// Each joint's unit axis at q0 (3).
    axes: [V3; SRS_JOINTS],
    /// A point on each joint's axis at q0 (3), m.
    points: [V3; SRS_JOINTS],
    /// The reference configuration q0 (7), rad.
    q0: [f64; SRS_JOINTS],
    /// Where axes 1-3 meet (3), m.
    shoulder: V3,
    /// Where axes 5-7 meet at q0 (3), m.
    wrist: V3,
    /// The inverse of the hand's frame at q0 (world -> hand).
    hand0_inverse: Frame,
    /// A unit direction across joint 7's axis at q0 (3).
    across7: V3,
    /// Sigma's entry on joint 3 (the others are zero).
    sigma3: f64,
}

/// A unit direction across the unit `axis` (3).
fn across(axis: &V3) -> V3 {
    let other = if axis.x.abs() < 0.9 { V3::x() } else { V3::y() };
    axis.cross(&other).normalize()
}

/// The closest point to both lines (point, unit direction), midway between their nearest
/// points; `None` when they are parallel.
fn meeting(a: (&V3, &V3), b: (&V3, &V3)) -> Option<V3> {
    let ((pa, da), (pb, db)) = (a, b);
    let c = da.dot(db);
    let den = 1.0 - c * c;
    if den < DEGENERATE {
        return None;
    }
    let w = pa - pb;
    // nearest points pa + s da and pb + t db: s = (c (db.w) - da.w) / den, t = (db.w - c (da.w)) / den
    let s = (c * db.dot(&w) - da.dot(&w)) / den;
    let t = (db.dot(&w) - c * da.dot(&w)) / den;
    Some(0.5 * (pa + da * s + pb + db * t))
}

/// Distance from x to the line through p along the unit d, m.
fn off_line(x: &V3, p: &V3, d: &V3) -> f64 {
    let v = x - p;
    (v - d * d.dot(&v)).norm()
}

/// `theta` moved by whole turns to within pi of `near` (rad).
fn nearest_turn(theta: f64, near: f64) -> f64 {
    near + wrap_pi(theta - near)
}

/// An angle with its sine and cosine (rad).
#[derive(Debug, Clone, Copy)]
struct Angle {
    t: f64,
    sin: f64,
    cos: f64,
}

impl Angle {
    /// The angle t (rad).
    fn of(t: f64) -> Angle {
        let (sin, cos) = t.sin_cos();
        Angle { t, sin, cos }
    }

    /// The angle of (x, y) = r (cos t, sin t), r > 0.
    fn atan2(y: f64, x: f64) -> Angle {
        let r = x.hypot(y);
        Angle {
            t: y.atan2(x),
            sin: y / r,
            cos: x / r,
        }
    }

    /// The same angle moved by whole turns to within pi of `near` (rad).
    fn near(self, near: f64) -> Angle {
        Angle {
            t: nearest_turn(self.t, near),
            ..self
        }
    }

    /// Rot(axis, t) (3x3) about the unit `axis`: cos t I + sin t [axis]x + (1 - cos t) axis
    /// axis^T (Rodrigues).
    fn rotation(&self, axis: &V3) -> M3 {
        let (w, s, c) = (axis, self.sin, self.cos);
        let k = 1.0 - c;
        M3::new(
            c + k * w.x * w.x,
            k * w.x * w.y - s * w.z,
            k * w.x * w.z + s * w.y,
            k * w.y * w.x + s * w.z,
            c + k * w.y * w.y,
            k * w.y * w.z - s * w.x,
            k * w.z * w.x - s * w.y,
            k * w.z * w.y + s * w.x,
            c + k * w.z * w.z,
        )
    }
}

/// Paden-Kahan subproblem 1: the angle of the turn about the unit `w` taking u to v (u and v
/// at the same distance from the axis); `None` when u lies on the axis.
fn subproblem1(w: &V3, u: &V3, v: &V3) -> Option<Angle> {
    // u' = u - w (w.u), v' = v - w (w.v): theta = atan2(w . (u' x v'), u' . v')
    let up = u - w * w.dot(u);
    let vp = v - w * w.dot(v);
    if up.norm() < DEGENERATE * u.norm().max(1e-12) || vp.norm() < DEGENERATE * v.norm().max(1e-12)
    {
        return None;
    }
    Some(Angle::atan2(w.dot(&up.cross(&vp)), up.dot(&vp)))
}

/// Paden-Kahan subproblem 2: the angles (t1, t2) of turns about the unit axes w1 and w2
/// (through one point; u, v relative to it) with Rot(w1, t1) Rot(w2, t2) u = v; of the two
/// solutions the one on the seed's side (rad): whose intermediate z = Rot(w2, t2) u lies on
/// the same side of the plane of w1 and w2 as the seed's; `None` when v is out of reach of u
/// or an angle is undetermined.
fn subproblem2(w: (&V3, &V3), u: &V3, v: &V3, seed: (f64, f64)) -> Option<(Angle, Angle)> {
    let (w1, w2) = w;
    let c = w1.dot(w2);
    let cross = w1.cross(w2);
    let den = c * c - 1.0;
    // z = Rot(w2, t2) u = Rot(w1, -t1) v = alpha w1 + beta w2 + gamma (w1 x w2):
    // alpha = (c w2.u - w1.v) / (c^2 - 1), beta = (c w1.v - w2.u) / (c^2 - 1)
    let alpha = (c * w2.dot(u) - w1.dot(v)) / den;
    let beta = (c * w1.dot(v) - w2.dot(u)) / den;
    // |z| = |u|: gamma^2 = (|u|^2 - alpha^2 - beta^2 - 2 alpha beta c) / |w1 x w2|^2
    let g2 = (u.norm_squared() - alpha * alpha - beta * beta - 2.0 * alpha * beta * c)
        / cross.norm_squared();
    if g2 < -DEGENERATE * u.norm_squared() {
        return None;
    }
    // the seed's z = Rot(w2, s2) u = cos s2 u + sin s2 (w2 x u) + (1 - cos s2) w2 (w2 . u); its
    // side sign(cross . z) (cross . w2 = 0)
    let (ss, cs) = seed.1.sin_cos();
    let side = (cs * cross.dot(u) + ss * cross.dot(&w2.cross(u))).signum();
    let z = w1 * alpha + w2 * beta + cross * (side * g2.max(0.0).sqrt());
    let t2 = subproblem1(w2, u, &z)?.near(seed.1);
    let t1 = subproblem1(w1, &z, v)?.near(seed.0);
    Some((t1, t2))
}

impl Srs {
    /// The chain's closed form for Sigma (7): `None` unless it has 7 joints, axes 1-3 meet at
    /// one point and axes 5-7 at another (within 1e-9 m at q0), and Sigma is zero but on joint
    /// 3. A `pose` task is the caller's to require (the closed form sets the hand's frame).
    pub fn of(chain: &Chain, sigma: &[f64]) -> Option<Srs> {
        if chain.dof() != SRS_JOINTS || sigma.len() != SRS_JOINTS {
            return None;
        }
        let held = sigma
            .iter()
            .enumerate()
            .all(|(i, &s)| (i == 2) == (s != 0.0));
        if !held {
            return None;
        }
        let q0: [f64; SRS_JOINTS] = std::array::from_fn(|i| chain.links[i].q0);
        let p = chain.placement(&q0);
        let axes: [V3; SRS_JOINTS] = std::array::from_fn(|i| p.axes()[i]);
        let points: [V3; SRS_JOINTS] = std::array::from_fn(|i| p.anchors()[i]);
        let meet = |a: usize, b: usize, c: usize| {
            let x = meeting((&points[a], &axes[a]), (&points[b], &axes[b]))?;
            [a, b, c]
                .iter()
                .all(|&i| off_line(&x, &points[i], &axes[i]) < MEET)
                .then_some(x)
        };
        Some(Srs {
            shoulder: meet(0, 1, 2)?,
            wrist: meet(4, 5, 6)?,
            hand0_inverse: chain.hand_frame(&p).inverse(),
            across7: across(&axes[6]),
            axes,
            points,
            q0,
            sigma3: sigma[2],
        })
    }

    /// e_i W: joint i's turn (0-based) by `r` about its axis at q0 applied to the point w:
    /// a_i + R (w - a_i), m.
    fn turned(&self, i: usize, r: &M3, w: &V3) -> V3 {
        self.points[i] + r * (w - self.points[i])
    }

    /// q (7, rad) with the hand's frame at (`rot`, `target`) (hand -> world, and m) and
    /// sigma_3 q3 = rx (rad), each step's solution on the seed's side (7, rad); `None` where a
    /// step degenerates or is out of reach, the seed has not 7 entries, or a joint lands
    /// farther than 0.5 rad from the seed.
    pub fn solve(&self, target: &V3, rot: &M3, rx: f64, seed: &[f64]) -> Option<[f64; SRS_JOINTS]> {
        if seed.len() != SRS_JOINTS {
            return None;
        }
        let s: [f64; SRS_JOINTS] = std::array::from_fn(|i| seed[i] - self.q0[i]);
        // G = H* H0^-1, the motion e_1 .. e_7: W* = G W0
        let g = Frame {
            rot: *rot,
            pos: *target,
        }
        .then(&self.hand0_inverse);
        let w = g.point(&self.wrist);
        // Rx = sigma_3 q3: theta_3 = rx / sigma_3 - q0_3
        let t3 = Angle::of(rx / self.sigma3 - self.q0[2]);
        let t4 = Angle::of(self.elbow((w - self.shoulder).norm_squared(), s[3])?);
        let (r3, r4) = (t3.rotation(&self.axes[2]), t4.rotation(&self.axes[3]));
        // x = e_3 e_4 W0, taken to W* by e_1 e_2
        let x = self.turned(2, &r3, &self.turned(3, &r4, &self.wrist));
        let (u, v) = (x - self.shoulder, w - self.shoulder);
        let (t1, t2) = subproblem2((&self.axes[0], &self.axes[1]), &u, &v, (s[0], s[1]))?;
        let arm = t1.rotation(&self.axes[0]) * t2.rotation(&self.axes[1]) * r3 * r4;
        // e_5 e_6 e_7 = (e_1 .. e_4)^-1 G turns about axes through W0: its rotation
        // m = R_arm^T R_G = R5 R6 R7, and R7 z7 = z7
        let m = arm.transpose() * g.rot;
        let (z5, z6, z7) = (&self.axes[4], &self.axes[5], &self.axes[6]);
        let (t5, t6) = subproblem2((z5, z6), z7, &(m * z7), (s[4], s[5]))?;
        // R7 = (R5 R6)^T m, tested on a direction across z7
        let r56 = t5.rotation(z5) * t6.rotation(z6);
        let t7 = subproblem1(z7, &self.across7, &(r56.transpose() * m * self.across7))?;
        let t = [t1, t2, t3, t4, t5, t6, t7.near(s[6])].map(|a| a.t);
        let q: [f64; SRS_JOINTS] = std::array::from_fn(|i| self.q0[i] + t[i]);
        q.iter()
            .zip(seed)
            .all(|(a, b)| (a - b).abs() <= NEAR_SEED)
            .then_some(q)
    }

    /// theta_4 (rad) with |e_4 W0 - S|^2 = d2 (m^2), of the two the one nearest `seed`
    /// (Paden-Kahan subproblem 3); `None` out of reach.
    fn elbow(&self, d2: f64, seed: f64) -> Option<f64> {
        let (w, a) = (&self.axes[3], &self.points[3]);
        // e_4 W0 = a + p_par + cos t p_perp + sin t (w x p), p = W0 - a; with d = a - S:
        // |e_4 W0 - S|^2 = c0 + c1 cos t + c2 sin t
        let p = self.wrist - a;
        let p_par = w * w.dot(&p);
        let p_perp = p - p_par;
        let d = a - self.shoulder;
        let c0 = (d + p_par).norm_squared() + p_perp.norm_squared();
        let c1 = 2.0 * d.dot(&p_perp);
        let c2 = 2.0 * d.dot(&w.cross(&p));
        let rho = c1.hypot(c2);
        // cos(t - phi) = (d2 - c0) / rho, phi = atan2(c2, c1)
        let ratio = (d2 - c0) / rho;
        if !ratio.is_finite() || ratio.abs() > 1.0 + DEGENERATE {
            return None;
        }
        let (phi, delta) = (c2.atan2(c1), ratio.clamp(-1.0, 1.0).acos());
        let (a, b) = (
            nearest_turn(phi + delta, seed),
            nearest_turn(phi - delta, seed),
        );
        Some(if (a - seed).abs() <= (b - seed).abs() {
            a
        } else {
            b
        })
    }
}
