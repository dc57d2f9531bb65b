//! The arm as the planner sees it, whatever its joints: at a path point and a redundant pose
//! Rx (on an inverse-kinematics branch) a configuration, and with Rv a point that carries what
//! (6), (10), (13), (14) and (18) need. Every method plans through this trait; each arm
//! implements it in its own file: the Table I arm's closed forms in `robot/table1.rs`, a chain
//! arm's in `spatial.rs`.

use crate::arm::{Elbow, Vec2, Vec3};
use crate::error::Result;
use crate::redundancy::{Bounds, Configuration, Point, PointConfig, TaskPoint};
use nalgebra::SVector;
use std::fmt::Debug;
use std::ops::{Index, IndexMut};

/// The configuration at a path point for one Rx: q and what (5) needs.
pub trait ModelConfig: Copy + Send + Sync + Debug + PartialEq {
    /// Joint-space values (n): q, qd, qdd, tau, Sigma; rad, rad/s, rad/s^2, N m.
    type Vector: Copy + Send + Sync + Debug + PartialEq + IndexMut<usize, Output = f64>;
    /// Per-joint limits (n), N m or rad/s.
    type Limits: Copy + Send + Sync + Debug + PartialEq + Index<usize, Output = f64>;
    /// Rx, rad.
    fn rx(&self) -> f64;
    /// q (n), rad.
    fn q(&self) -> Self::Vector;
    /// (14): the Rv interval (rad/s) keeping |qd_i| <= qd_lim_i at hand velocity rd (m/s).
    fn velocity_bounds(&self, rd: &Vec2, qd_lim: &Self::Limits) -> Bounds;
    /// A joint-space vector of zeros.
    fn zeros() -> Self::Vector;
    /// q (the next sample's) made continuous with `prev` where the model's angles wrap: the
    /// closed form's q1 comes from atan2 in (-pi, pi] (q3 = Rx - q1 - q2 follows it).
    fn continue_from(prev: &Self::Vector, q: &mut Self::Vector);
}

/// The point for one state (Rx, Rv): the configuration, qd, and the torque affine in Ra.
pub trait ModelPoint: Copy + Send + Sync + Debug + PartialEq {
    /// Its configuration's type.
    type Config: ModelConfig;
    /// The configuration.
    fn config(&self) -> &Self::Config;
    /// qd (n), rad/s.
    fn qd(&self) -> VectorOf<Self>;
    /// Sigma . U.
    fn sigma_u(&self) -> f64;
    /// (13): the Ra interval (rad/s^2) keeping |tau_i| <= tau_lim_i.
    fn torque_bounds(&self, tau_lim: &LimitsOf<Self>) -> Bounds;
    /// (1): tau at Ra (n), N m.
    fn torque(&self, ra: f64) -> VectorOf<Self>;
    /// (6): qdd at Ra (n), rad/s^2.
    fn joint_acceleration(&self, ra: f64) -> VectorOf<Self>;
    /// (10): d/dt [Rx, Rv] with input Ra (rad/s, rad/s^2).
    fn state_derivative(&self, ra: f64) -> [f64; 2];
    /// (18): the minimum-torque-norm Ra, rad/s^2.
    fn min_torque_norm_ra(&self, tau_lim: &LimitsOf<Self>) -> f64;
    /// The same state under another hand acceleration rdd (m/s^2).
    fn with_hand_acceleration(&self, rdd: Vec2) -> Self;
}

/// A point's joint-space vector type.
pub type VectorOf<P> = <<P as ModelPoint>::Config as ModelConfig>::Vector;
/// A point's per-joint limits type.
pub type LimitsOf<P> = <<P as ModelPoint>::Config as ModelConfig>::Limits;

/// One configuration's points at many Rv under one hand motion, with what the arm computed
/// for them once (`parts`).
#[derive(Debug, Clone, Copy)]
pub struct Family<C, X> {
    /// The configuration.
    pub config: C,
    /// The hand motion.
    pub task: TaskPoint,
    /// The arm's own (the parts of the point that do not depend on Rv, or how they do).
    pub parts: X,
}

/// The family of an arm's points ([`ArmModel::family`]).
pub type FamilyOf<A> = Family<<A as ArmModel>::Config, <A as ArmModel>::FamilyParts>;

/// What an arm gives the planner.
pub trait ArmModel: Sync {
    /// The configuration type.
    type Config: ModelConfig;
    /// The point type.
    type Point: ModelPoint<Config = Self::Config>;

    /// Joints n.
    fn joints(&self) -> usize;
    /// tau_lim (n), N m.
    fn torque_limit(&self) -> LimitsOf<Self::Point>;
    /// qd_lim (n), rad/s.
    fn velocity_limit(&self) -> LimitsOf<Self::Point>;
    /// `limits` scaled by `factor`.
    fn scaled(&self, limits: &LimitsOf<Self::Point>, factor: f64) -> LimitsOf<Self::Point>;
    /// (4): the configuration with the hand at r (m, path plane) at arc length s (m) and
    /// Sigma . q = rx (rad) on `branch`; an error where the arm cannot be there.
    fn configuration(
        &self,
        sigma: &VectorOf<Self::Point>,
        s: f64,
        r: &Vec2,
        rx: f64,
        branch: Elbow,
    ) -> Result<Self::Config>;
    /// As [`ArmModel::configuration`], given `near`: a configuration a step away along the
    /// path or in Rx (a start for an arm solved by iteration; closed forms need none).
    fn configuration_near(
        &self,
        sigma: &VectorOf<Self::Point>,
        s: f64,
        r: &Vec2,
        rx: f64,
        branch: Elbow,
        near: &Self::Config,
    ) -> Result<Self::Config> {
        let _ = near;
        self.configuration(sigma, s, r, rx, branch)
    }
    /// The point of state (config's Rx, rv) under the hand motion `task`.
    fn point(
        &self,
        sigma: &VectorOf<Self::Point>,
        config: Self::Config,
        task: &TaskPoint,
        rv: f64,
    ) -> Self::Point;
    /// What the arm computes once for the points of one configuration at many Rv under one
    /// hand motion ([`Family`]; nothing for the Table I arm's closed forms).
    type FamilyParts: Send + Sync;
    /// The points of `config` under the hand motion `task`, to be taken at many Rv
    /// ([`ArmModel::family_point`]: the viable sets test a bin's configuration at many).
    fn family(
        &self,
        config: Self::Config,
        task: &TaskPoint,
    ) -> Family<Self::Config, Self::FamilyParts>;
    /// The point of state (the family's Rx, rv) under its hand motion: the same as
    /// [`ArmModel::point`] (to rounding).
    fn family_point(
        &self,
        sigma: &VectorOf<Self::Point>,
        family: &Family<Self::Config, Self::FamilyParts>,
        rv: f64,
    ) -> Self::Point;
    /// (10) without the dynamics: d/dt [Rx, Rv] at `config` with hand velocity rd (m/s).
    fn state_rate(
        &self,
        sigma: &VectorOf<Self::Point>,
        config: &Self::Config,
        rd: &Vec2,
        rv: f64,
        ra: f64,
    ) -> [f64; 2];
    /// The point with joint i's Coulomb friction taken with `sign` (+1 or -1).
    fn with_coulomb_sign(&self, p: &Self::Point, i: usize, sign: f64) -> Self::Point;
    /// The torque holding the arm at rest at `config` (n, N m): gravity's, g(q).
    fn rest_torque(&self, config: &Self::Config) -> VectorOf<Self::Point>;
}

impl ModelConfig for Configuration {
    type Vector = Vec3;
    type Limits = [f64; 3];
    fn rx(&self) -> f64 {
        self.rx
    }
    fn q(&self) -> Vec3 {
        Configuration::q(self)
    }
    fn velocity_bounds(&self, rd: &Vec2, qd_lim: &[f64; 3]) -> Bounds {
        Configuration::velocity_bounds(self, rd, qd_lim)
    }
    fn zeros() -> Vec3 {
        Vec3::zeros()
    }
    fn continue_from(prev: &Vec3, q: &mut Vec3) {
        let two_pi = 2.0 * std::f64::consts::PI;
        let turns = ((prev[0] - q[0]) / two_pi).round();
        q[0] += turns * two_pi;
        q[2] -= turns * two_pi;
    }
}

impl<C, const N: usize> ModelPoint for Point<C, N>
where
    C: ModelConfig<Vector = SVector<f64, N>, Limits = [f64; N]> + PointConfig<N>,
{
    type Config = C;
    fn config(&self) -> &C {
        &self.config
    }
    fn qd(&self) -> SVector<f64, N> {
        self.qd
    }
    fn sigma_u(&self) -> f64 {
        self.sigma_u
    }
    fn torque_bounds(&self, tau_lim: &[f64; N]) -> Bounds {
        Point::torque_bounds(self, tau_lim)
    }
    fn torque(&self, ra: f64) -> SVector<f64, N> {
        Point::torque(self, ra)
    }
    fn joint_acceleration(&self, ra: f64) -> SVector<f64, N> {
        Point::joint_acceleration(self, ra)
    }
    fn state_derivative(&self, ra: f64) -> [f64; 2] {
        Point::state_derivative(self, ra)
    }
    fn min_torque_norm_ra(&self, tau_lim: &[f64; N]) -> f64 {
        Point::min_torque_norm_ra(self, tau_lim)
    }
    fn with_hand_acceleration(&self, rdd: Vec2) -> Self {
        Point::with_hand_acceleration(self, rdd)
    }
}
