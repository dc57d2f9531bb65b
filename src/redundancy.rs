//! The redundant degree of freedom: Sigma, the pseudo-inverse J+, the null vector U, the maps
//! (4)-(7), (19), (20) between (Rx, Rv, Ra) and (q, qd, qdd), the state equation (10), the
//! limit projections (13), (14) and the minimum-torque-norm redundant acceleration (18).
//!
//! Conventions (DESIGN.md): J+ = J^T (J J^T)^-1 (3x2); U (3) is the unit null vector of J with
//! Sigma·U > 0, which keeps U continuous while [J; Sigma] stays regular. Rx = Sigma q (7),
//! Rv = U^T qd (19), Ra = U^T qdd (20).

use crate::arm::{Arm, Elbow, Mat23, Pose, Vec2, Vec3};
use crate::error::{Error, Result};
use nalgebra::{Matrix2, Matrix3x2, SMatrix, SVector};

/// Pseudo-inverse shape: 3 x 2.
pub type Mat32 = Matrix3x2<f64>;

/// The default Sigma = [1, 1, 1]: Rx is the hand's orientation, rad.
pub const SIGMA_HAND_ANGLE: [f64; 3] = [1.0, 1.0, 1.0];

/// Below this smallest singular value of J (m) the configuration is treated as singular.
pub const SINGULAR_TOL: f64 = 1e-9;

/// Hand position, velocity and acceleration on the path at one instant (3): r = f,
/// rd = f' sd, rdd = f'' sd^2 (m, m/s, m/s^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskPoint {
    /// Hand position r (2), m.
    pub r: Vec2,
    /// Hand velocity rd (2), m/s.
    pub rd: Vec2,
    /// Hand acceleration rdd (2), m/s^2.
    pub rdd: Vec2,
}

/// Pseudo-inverse J+ = J^T (J J^T)^-1 (3x2, rad/m); errors near a singularity.
pub fn pseudo_inverse(j: &Mat23, q: &Vec3) -> Result<Mat32> {
    pseudo_inverse_raw(j).map_err(|sigma_min| Error::Singular {
        q: q.as_slice().to_vec(),
        sigma_min,
    })
}

/// J+ or, near a singularity, the smallest singular value of J (m).
fn pseudo_inverse_raw(j: &Mat23) -> std::result::Result<Mat32, f64> {
    let jjt: Matrix2<f64> = j * j.transpose();
    // smallest singular value of J = sqrt(smallest eigenvalue of J J^T)
    let (a, b, d) = (jjt[(0, 0)], jjt[(0, 1)], jjt[(1, 1)]);
    let det = a * d - b * b;
    // lambda_min >= det / trace, so this cheap test is conservative; sigma_min only for errors
    if det.is_nan() || det <= SINGULAR_TOL * SINGULAR_TOL * (a + d) {
        let lambda_min = 0.5 * (a + d) - (0.25 * (a - d) * (a - d) + b * b).sqrt();
        return Err(lambda_min.max(0.0).sqrt());
    }
    // (J J^T)^-1 of a symmetric 2x2
    let inv = Matrix2::new(d, -b, -b, a) / det;
    Ok(j.transpose() * inv)
}

/// Unit null vector U (3) of J with Sigma·U > 0; errors when [J; Sigma] is not regular.
/// U = s (J_1 x J_2) / |J_1 x J_2|, J_i the rows of J, s = sign(Sigma·(J_1 x J_2)).
pub fn null_vector(j: &Mat23, sigma: &Vec3, q: &Vec3) -> Result<Vec3> {
    null_vector_raw(j, sigma).map_err(|sigma_u| Error::SigmaSingular {
        q: q.as_slice().to_vec(),
        sigma_u,
    })
}

/// U or, when [J; Sigma] is not regular, Sigma·U.
fn null_vector_raw(j: &Mat23, sigma: &Vec3) -> std::result::Result<Vec3, f64> {
    let n = j.row(0).transpose().cross(&j.row(1).transpose());
    let norm = n.norm();
    let sigma_u = if norm > 0.0 {
        sigma.dot(&n) / norm
    } else {
        0.0
    };
    if sigma_u.is_nan() || sigma_u.abs() <= 1e-9 {
        return Err(sigma_u);
    }
    Ok(n * (sigma_u.signum() / norm))
}

/// Time derivative of U (3, 1/s) given J, Jdot and U:
/// with n = s (J_1 x J_2), ndot = s (Jdot_1 x J_2 + J_1 x Jdot_2), Udot = (ndot - U (U·ndot)) / |n|.
pub fn null_vector_dot(j: &Mat23, jdot: &Mat23, u: &Vec3) -> Vec3 {
    let (j1, j2) = (j.row(0).transpose(), j.row(1).transpose());
    let (d1, d2) = (jdot.row(0).transpose(), jdot.row(1).transpose());
    let n = j1.cross(&j2);
    let s = n.dot(u).signum();
    let ndot = s * (d1.cross(&j2) + j1.cross(&d2));
    (ndot - u * u.dot(&ndot)) / n.norm()
}

/// Joint motion (q, qd, qdd), each 3: rad, rad/s, rad/s^2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointMotion {
    /// Joint angles, rad.
    pub q: Vec3,
    /// Joint velocities, rad/s.
    pub qd: Vec3,
    /// Joint accelerations, rad/s^2.
    pub qdd: Vec3,
}

/// Redundant state (Rx rad, Rv rad/s, Ra rad/s^2) for Sigma = [1, 1, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RedundantMotion {
    /// Redundant pose Rx = Sigma q (7), rad.
    pub rx: f64,
    /// Redundant velocity Rv = U^T qd (19), rad/s.
    pub rv: f64,
    /// Redundant acceleration Ra = U^T qdd (20), rad/s^2.
    pub ra: f64,
}

/// (7), (19), (20): the redundant state of a joint motion.
pub fn redundant_from_joint(arm: &Arm, sigma: &Vec3, m: &JointMotion) -> Result<RedundantMotion> {
    let u = null_vector(&arm.jacobian(&m.q), sigma, &m.q)?;
    Ok(RedundantMotion {
        rx: sigma.dot(&m.q),
        rv: u.dot(&m.qd),
        ra: u.dot(&m.qdd),
    })
}

/// A bound on Ra (13) or Rv (14) with the joint and side that sets each end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Lower bound F.
    pub lo: f64,
    /// Upper bound G.
    pub hi: f64,
    /// Joint (0-based) whose limit sets `lo`, or `None` when unbounded.
    pub lo_joint: Option<usize>,
    /// Joint (0-based) whose limit sets `hi`, or `None` when unbounded.
    pub hi_joint: Option<usize>,
}

impl Bounds {
    /// The interval [lo, hi] set by no joint in particular.
    pub fn new(lo: f64, hi: f64) -> Bounds {
        Bounds {
            lo,
            hi,
            lo_joint: None,
            hi_joint: None,
        }
    }

    /// The intersection, keeping the joints that set the tighter ends.
    pub fn intersect(&self, other: &Bounds) -> Bounds {
        let (lo, lo_joint) = if other.lo > self.lo {
            (other.lo, other.lo_joint)
        } else {
            (self.lo, self.lo_joint)
        };
        let (hi, hi_joint) = if other.hi < self.hi {
            (other.hi, other.hi_joint)
        } else {
            (self.hi, self.hi_joint)
        };
        Bounds {
            lo,
            hi,
            lo_joint,
            hi_joint,
        }
    }

    /// `x` clamped into [lo, hi] (the middle when empty).
    pub fn clamp(&self, x: f64) -> f64 {
        if !self.feasible() {
            return 0.5 * (self.lo + self.hi);
        }
        x.max(self.lo).min(self.hi)
    }

    /// Width hi - lo.
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }

    /// (-inf, inf).
    pub fn unbounded() -> Bounds {
        Bounds {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
            lo_joint: None,
            hi_joint: None,
        }
    }

    /// Whether some value satisfies both ends (F <= G).
    pub fn feasible(&self) -> bool {
        self.lo <= self.hi
    }

    /// Intersects with -lim_i <= slope_i x + offset_i <= lim_i for joint i.
    pub fn clip(&mut self, i: usize, slope: f64, offset: f64, lim: f64) {
        if slope.abs() < 1e-300 {
            if offset.abs() > lim {
                // no x satisfies this joint: record it as an empty interval set by joint i
                self.lo = f64::INFINITY;
                self.hi = f64::NEG_INFINITY;
                self.lo_joint = Some(i);
                self.hi_joint = Some(i);
            }
            return;
        }
        let (a, b) = ((-lim - offset) / slope, (lim - offset) / slope);
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        if lo > self.lo {
            self.lo = lo;
            self.lo_joint = Some(i);
        }
        if hi < self.hi {
            self.hi = hi;
            self.hi_joint = Some(i);
        }
    }
}

/// Configuration-level quantities at a path point for one Rx: q by (4), J, J+, U.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Configuration {
    /// Redundant pose Rx = Sigma q, rad.
    pub rx: f64,
    /// Link directions and joint positions at q.
    pub pose: Pose,
    /// Jacobian J (2x3), m/rad.
    pub j: Mat23,
    /// Pseudo-inverse J+ (3x2), rad/m.
    pub jpinv: Mat32,
    /// Unit null vector U (3), Sigma·U > 0.
    pub u: Vec3,
}

impl Configuration {
    /// (4): q = P^-1(r, Rx) on the given elbow branch, with J, J+ and U there.
    pub fn new(arm: &Arm, sigma: &Vec3, r: &Vec2, rx: f64, elbow: Elbow) -> Result<Configuration> {
        if *sigma != Vec3::from(SIGMA_HAND_ANGLE) {
            return Err(Error::UnsupportedSigma {
                sigma: [sigma[0], sigma[1], sigma[2]],
            });
        }
        let pose = arm.inverse_kinematics_pose(r, rx, elbow)?;
        Configuration::with_pose(arm, sigma, rx, pose)
    }

    /// J, J+ and U at a known configuration q (3), rad.
    pub fn at(arm: &Arm, sigma: &Vec3, q: Vec3) -> Result<Configuration> {
        Configuration::with_pose(arm, sigma, sigma.dot(&q), arm.pose(&q))
    }

    fn with_pose(arm: &Arm, sigma: &Vec3, rx: f64, pose: Pose) -> Result<Configuration> {
        let j = arm.jacobian_of(&pose);
        // q is only needed to describe a failure: computed lazily (it costs two atan2)
        let (jpinv, u) = match (pseudo_inverse_raw(&j), null_vector_raw(&j, sigma)) {
            (Ok(jpinv), Ok(u)) => (jpinv, u),
            _ => {
                let q = pose.joint_angles(rx);
                (pseudo_inverse(&j, &q)?, null_vector(&j, sigma, &q)?)
            }
        };
        Ok(Configuration {
            rx,
            pose,
            j,
            jpinv,
            u,
        })
    }

    /// Joint angles q (3), rad, with q1 and q2 in (-pi, pi] and q3 = Rx - q1 - q2.
    pub fn q(&self) -> Vec3 {
        self.pose.joint_angles(self.rx)
    }

    /// (5): qd = J+ rd + U Rv (3), rad/s.
    pub fn joint_velocity(&self, rd: &Vec2, rv: f64) -> Vec3 {
        self.jpinv * rd + self.u * rv
    }

    /// (14): the Rv interval [F_v, G_v] (rad/s) keeping |qd_i| <= qd_lim_i, with qd from (5).
    pub fn velocity_bounds(&self, rd: &Vec2, qd_lim: &[f64; 3]) -> Bounds {
        let base = self.jpinv * rd;
        let mut b = Bounds::unbounded();
        for i in 0..3 {
            b.clip(i, self.u[i], base[i], qd_lim[i]);
        }
        b
    }
}

/// (10) alone, without the dynamics: d/dt [Rx, Rv] (rad/s, rad/s^2) at configuration `config`
/// with hand velocity `rd` (2, m/s), redundant velocity `rv` and input `ra`.
pub fn state_rate(
    arm: &Arm,
    sigma: &Vec3,
    config: &Configuration,
    rd: &Vec2,
    rv: f64,
    ra: f64,
) -> [f64; 2] {
    let qd = config.joint_velocity(rd, rv);
    let jdot = arm.jacobian_dot_of(&config.pose, &qd);
    let udot = null_vector_dot(&config.j, &jdot, &config.u);
    let jpinv_rd = config.jpinv * rd;
    [
        sigma.dot(&config.u) * rv + sigma.dot(&jpinv_rd),
        udot.dot(&config.u) * rv + udot.dot(&jpinv_rd) + ra,
    ]
}

/// What a point needs of its configuration: J+ mapped to the path's plane (N x 2: the joint
/// velocity per unit hand velocity along the path's x and y) and the unit null vector U (N).
pub trait PointConfig<const N: usize> {
    /// J+ in the path's plane (N x 2), rad/m.
    fn jpinv(&self) -> SMatrix<f64, N, 2>;
    /// U (N), Sigma . U > 0.
    fn u(&self) -> SVector<f64, N>;
}

impl PointConfig<3> for Configuration {
    fn jpinv(&self) -> Mat32 {
        self.jpinv
    }
    fn u(&self) -> Vec3 {
        self.u
    }
}

/// Everything (6), (10), (13) and (18) need at one path point for one redundant state (Rx, Rv),
/// for an arm of N joints with configuration type C.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point<C, const N: usize> {
    /// Configuration quantities from (4).
    pub config: C,
    /// Redundant velocity Rv, rad/s.
    pub rv: f64,
    /// Joint velocity qd (N) from (5), rad/s.
    pub qd: SVector<f64, N>,
    /// Udot (N), 1/s.
    pub udot: SVector<f64, N>,
    /// Hand acceleration rdd (2, in the path's plane) this point was built for, m/s^2.
    pub rdd: Vec2,
    /// M J+ (N x 2), to move the point to another hand acceleration cheaply.
    pub m_jpinv: SMatrix<f64, N, 2>,
    /// Joint acceleration at Ra = 0, J+ (rdd - Jdot qd) (N), rad/s^2.
    pub qdd0: SVector<f64, N>,
    /// Torque per unit Ra, M U (N), N m s^2/rad; (16).
    pub m_u: SVector<f64, N>,
    /// tau_J = M J+ (rdd - Jdot qd) + H (+ g) (N), N m; (16).
    pub tau_j: SVector<f64, N>,
    /// Friction d(qd) (N), N m.
    pub friction: SVector<f64, N>,
    /// Sigma·U, the (1,2) entry of the matrix of (10).
    pub sigma_u: f64,
    /// Sigma J+ rd, first entry of H_R in (10), rad/s.
    pub sigma_jpinv_rd: f64,
    /// Udot^T U, the (2,2) entry of (10) (zero since |U| = 1, kept as the paper writes it).
    pub udot_u: f64,
    /// Udot^T J+ rd, second entry of H_R in (10), rad/s^2.
    pub udot_jpinv_rd: f64,
}

/// The Table I arm's point.
pub type RedundantPoint = Point<Configuration, 3>;

impl RedundantPoint {
    /// Builds the point for hand motion `task`, redundant pose `rx` (rad) and velocity `rv`
    /// (rad/s) on branch `elbow`.
    pub fn new(
        arm: &Arm,
        sigma: &Vec3,
        task: &TaskPoint,
        rx: f64,
        rv: f64,
        elbow: Elbow,
    ) -> Result<RedundantPoint> {
        let config = Configuration::new(arm, sigma, &task.r, rx, elbow)?;
        Ok(RedundantPoint::from_config(arm, sigma, config, task, rv))
    }

    /// As [`RedundantPoint::new`] from an already solved configuration.
    pub fn from_config(
        arm: &Arm,
        sigma: &Vec3,
        config: Configuration,
        task: &TaskPoint,
        rv: f64,
    ) -> RedundantPoint {
        let pose = config.pose;
        let qd = config.joint_velocity(&task.rd, rv);
        let jdot = arm.jacobian_dot_of(&pose, &qd);
        let udot = null_vector_dot(&config.j, &jdot, &config.u);
        // (6) at Ra = 0: qdd0 = J+ (rdd - Jdot qd)
        let qdd0 = config.jpinv * (task.rdd - jdot * qd);
        let parts = PointParts {
            rv,
            qd,
            udot,
            rdd: task.rdd,
            mass: arm.mass_matrix_of(&pose),
            qdd0,
            bias: arm.coriolis_of(&pose, &qd),
            friction: arm.friction(&qd),
            sigma: *sigma,
            jpinv_rd: config.jpinv * task.rd,
        };
        Point::assemble(config, parts)
    }

    /// The same state with joint i's Coulomb friction taken with sign `sign` (+1 or -1), for a
    /// joint whose velocity is too close to zero for its sign to be trusted.
    pub fn with_coulomb_sign(&self, arm: &Arm, i: usize, sign: f64) -> RedundantPoint {
        self.with_friction_sign(i, sign, arm.coulomb[i], arm.viscous[i])
    }
}

/// What a point is assembled from, for an arm of N joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointParts<const N: usize> {
    /// Rv, rad/s.
    pub rv: f64,
    /// qd (N) by (5), rad/s.
    pub qd: SVector<f64, N>,
    /// Udot (N), 1/s.
    pub udot: SVector<f64, N>,
    /// The hand acceleration (2, path plane), m/s^2.
    pub rdd: Vec2,
    /// M(q) (N x N), kg m^2.
    pub mass: SMatrix<f64, N, N>,
    /// J+ (rdd - Jdot qd) (N), rad/s^2.
    pub qdd0: SVector<f64, N>,
    /// C(q, qd) qd + g(q) (N), N m.
    pub bias: SVector<f64, N>,
    /// d(qd) (N), N m.
    pub friction: SVector<f64, N>,
    /// Sigma (N).
    pub sigma: SVector<f64, N>,
    /// J+ rd (N), rad/s.
    pub jpinv_rd: SVector<f64, N>,
}

impl<C: PointConfig<N> + Copy, const N: usize> Point<C, N> {
    /// The point of `config` from its parts: M J+, M U, (16) tau_J = M qdd0 + C qd + g, and
    /// the entries of (10).
    pub fn assemble(config: C, p: PointParts<N>) -> Point<C, N> {
        let (m, u) = (p.mass, config.u());
        Point {
            rv: p.rv,
            qd: p.qd,
            udot: p.udot,
            rdd: p.rdd,
            m_jpinv: m * config.jpinv(),
            qdd0: p.qdd0,
            m_u: m * u,
            // (16): tau_J = M J+ (rdd - Jdot qd) + H (+ g)
            tau_j: m * p.qdd0 + p.bias,
            friction: p.friction,
            sigma_u: p.sigma.dot(&u),
            sigma_jpinv_rd: p.sigma.dot(&p.jpinv_rd),
            udot_u: p.udot.dot(&u),
            udot_jpinv_rd: p.udot.dot(&p.jpinv_rd),
            config,
        }
    }

    /// The same state under another hand acceleration rdd (2, m/s^2), e.g. just after a
    /// curvature jump: qdd0 and tau_J move by J+ drdd and M J+ drdd.
    pub fn with_hand_acceleration(&self, rdd: Vec2) -> Point<C, N> {
        let delta = rdd - self.rdd;
        Point {
            rdd,
            qdd0: self.qdd0 + self.config.jpinv() * delta,
            tau_j: self.tau_j + self.m_jpinv * delta,
            ..*self
        }
    }

    /// The same state with joint i's friction d_i = c sign + b qd_i (Coulomb c with `sign`,
    /// viscous b; N m, N m s/rad).
    pub fn with_friction_sign(&self, i: usize, sign: f64, c: f64, b: f64) -> Point<C, N> {
        let mut friction = self.friction;
        // d_i = c_i sign + b_i qd_i
        friction[i] = c * sign + b * self.qd[i];
        Point { friction, ..*self }
    }

    /// (6): qdd = J+ (rdd - Jdot qd) + U Ra (3), rad/s^2.
    pub fn joint_acceleration(&self, ra: f64) -> SVector<f64, N> {
        self.qdd0 + self.config.u() * ra
    }

    /// (1) with (16): tau = M U Ra + tau_J + d(qd) (3), N m.
    pub fn torque(&self, ra: f64) -> SVector<f64, N> {
        self.m_u * ra + self.tau_j + self.friction
    }

    /// (13): the Ra interval [F_tau, G_tau] (rad/s^2) keeping |tau_i| <= tau_lim_i.
    pub fn torque_bounds(&self, tau_lim: &[f64; N]) -> Bounds {
        let offset = self.tau_j + self.friction;
        let mut b = Bounds::unbounded();
        for i in 0..N {
            b.clip(i, self.m_u[i], offset[i], tau_lim[i]);
        }
        b
    }

    /// (18): the Ra minimising the normalised torque |W (M U Ra + tau_J)| with
    /// W = diag(tau_lim)^-1 (rad/s^2): Ra = -(U^T M W^2 M U)^-1 U^T M W^2 tau_J. As in the paper,
    /// tau_J (16) leaves the friction d out: with it, the minimiser would spin the self-motion up
    /// to cancel Coulomb friction with inertia. The paper writes W = diag(tau_lim); a
    /// normalisation divides by the limit.
    pub fn min_torque_norm_ra(&self, tau_lim: &[f64; N]) -> f64 {
        let offset = self.tau_j;
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..N {
            let w2 = 1.0 / (tau_lim[i] * tau_lim[i]);
            num += self.m_u[i] * w2 * offset[i];
            den += self.m_u[i] * w2 * self.m_u[i];
        }
        -num / den
    }

    /// (10): d/dt [Rx, Rv] = [Sigma U Rv + Sigma J+ f' sd, Udot^T U Rv + Udot^T J+ f' sd + Ra]
    /// at this state with input Ra; rad/s and rad/s^2. (9): Rvdot = Ra + Udot^T qd.
    pub fn state_derivative(&self, ra: f64) -> [f64; 2] {
        [
            self.sigma_u * self.rv + self.sigma_jpinv_rd,
            self.udot_u * self.rv + self.udot_jpinv_rd + ra,
        ]
    }
}
