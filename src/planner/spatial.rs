//! An arm of N joints read from its model (`multibody`), as the planner sees it: the path's
//! points and rates placed by its work frame, the inverse kinematics by Newton warm-started
//! from a table of configurations over (s, Rx) grown by continuity from the start key (the one
//! branch the arm follows), and the torque of (1) with gravity from the chain's dynamics.

use super::model::{ArmModel, Family, ModelConfig};
use crate::arm::{Elbow, Vec2};
use crate::error::{Error, Result};
use crate::multibody::kinematics::Placement;
use crate::multibody::null_space::FixedNullSpace;
use crate::multibody::placed::PlacedRobot;
use crate::multibody::robot::Robot;
use crate::multibody::Factorable;
use crate::path::HandPath;
use crate::redundancy::{Bounds, Point, PointConfig, PointParts, TaskPoint};
use nalgebra::{Const, SMatrix, SVector};

/// The joint counts the chain planner is built for: n = m + 1 for a hand task of m = 2 to 6
/// coordinates (a hand has six, so an arm of 8 joints or more has two redundant DOF at least
/// and is refused as [`Error::RedundancyDegree`] before it gets here).
pub const CHAIN_JOINTS: std::ops::RangeInclusive<usize> = 3..=7;

/// Runs `$body` with the constant `$N` equal to `$n`, the joints of a chain arm in
/// [`CHAIN_JOINTS`], so that the planner built at a fixed size serves every such arm; `$other`
/// for any other `$n`.
macro_rules! with_planned_joints {
    ($n:expr, $N:ident => $body:expr, $other:expr) => {
        $crate::multibody::with_joints!(@ $n, $N => $body, $other; 3 4 5 6 7)
    };
}
pub(crate) use with_planned_joints;

/// The error for a chain arm whose joint count is outside [`CHAIN_JOINTS`].
pub(crate) fn not_built(robot: &Robot) -> Error {
    Error::ChainJoints {
        joints: robot.chain.dof(),
        lo: *CHAIN_JOINTS.start(),
        hi: *CHAIN_JOINTS.end(),
    }
}

/// Arc-length spacing of the seed table, m.
pub const SEED_DS: f64 = 2e-3;
/// Rx spacing of the seed table, rad.
pub const SEED_DRX: f64 = 0.02;
/// How far the seed table reaches beyond the path's ends (the ramps' straight extensions), m.
pub const SEED_EXTENSION: f64 = 0.15;

/// A configuration of the N-joint arm at a path point for one Rx.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialConfig<const N: usize> {
    /// The hand's point in the path plane (2), m.
    pub r: Vec2,
    /// Rx, rad.
    pub rx: f64,
    /// q (N), rad.
    pub q: SVector<f64, N>,
    /// J+ T (N x 2): joint velocity per unit hand velocity along the path's x and y, rad/m.
    pub jpinv: SMatrix<f64, N, 2>,
    /// U (N), Sigma . U > 0.
    pub u: SVector<f64, N>,
    /// J+ (N x m, m = N - 1, in an N x N matrix whose last columns are zero), rad/m.
    pub jpinv_task: SMatrix<f64, N, N>,
    /// M(q) (N x N), kg m^2.
    pub mass: SMatrix<f64, N, N>,
    /// The links' placement at q.
    pub placement: Placement,
}

impl<const N: usize> PointConfig<N> for SpatialConfig<N> {
    fn jpinv(&self) -> SMatrix<f64, N, 2> {
        self.jpinv
    }
    fn u(&self) -> SVector<f64, N> {
        self.u
    }
}

impl<const N: usize> ModelConfig for SpatialConfig<N> {
    type Vector = SVector<f64, N>;
    type Limits = [f64; N];
    fn rx(&self) -> f64 {
        self.rx
    }
    fn q(&self) -> SVector<f64, N> {
        self.q
    }
    fn velocity_bounds(&self, rd: &Vec2, qd_lim: &[f64; N]) -> Bounds {
        // (14) with (5): qd = J+ rd + U Rv
        let base = self.jpinv * rd;
        let mut b = Bounds::unbounded();
        for i in 0..N {
            b.clip(i, self.u[i], base[i], qd_lim[i]);
        }
        b
    }
    fn zeros() -> SVector<f64, N> {
        SVector::zeros()
    }
    fn continue_from(_prev: &SVector<f64, N>, _q: &mut SVector<f64, N>) {
        // Newton's q is continuous already
    }
}

/// Configurations over a grid of (s, Rx): row i at s = s0 + i ds, entry j at
/// Rx = rx0 + (lo_i + j) drx.
#[derive(Debug, Clone, PartialEq)]
struct Seeds<const N: usize> {
    s0: f64,
    rx0: f64,
    rows: Vec<(i64, Vec<Seed<N>>)>,
}

/// One configuration of the table and its rates along Rx at fixed hand pose and along the
/// path at fixed Rx.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Seed<const N: usize> {
    /// q (N), rad.
    q: SVector<f64, N>,
    /// dq/dRx = U / (Sigma . U) (N): the self-motion per unit of Rx, rad/rad.
    dq_drx: SVector<f64, N>,
    /// dq/ds at fixed Rx (N), rad/m: J dq = T f'(s) and Sigma . dq = 0.
    dq_ds: SVector<f64, N>,
}

impl<const N: usize> Seed<N>
where
    Const<N>: Factorable<N>,
{
    /// The seed at q (the links placed at `p`) where the path's unit tangent is `tangent`
    /// (path plane), or `None` where [J; Sigma] is singular.
    fn at(
        placed: &PlacedRobot,
        q: SVector<f64, N>,
        p: &Placement,
        tangent: &Vec2,
    ) -> Option<Seed<N>> {
        let robot = placed.robot;
        let sigma = SVector::<f64, N>::from_column_slice(&robot.sigma);
        let j = robot
            .chain
            .task_jacobian_padded::<N>(placed.task.as_ref(), p);
        let ns = FixedNullSpace::new(&j, &sigma, q.as_slice()).ok()?;
        let sigma_u = sigma.dot(&ns.u);
        // dq/ds = J+ T f' + U alpha with Sigma . dq = 0: alpha = -(Sigma . J+ T f') / (Sigma . U)
        let base = ns.jpinv * placed.task_rates_padded::<N>(tangent);
        let alpha = -sigma.dot(&base) / sigma_u;
        Some(Seed {
            q,
            dq_drx: ns.u / sigma_u,
            dq_ds: base + ns.u * alpha,
        })
    }
}

impl<const N: usize> Seeds<N> {
    /// The seed nearest (s, rx) with its offsets from it, (seed, s - s_i m, rx - rx_j rad), or
    /// `None` when rx lies beyond the row's reach by more than a spacing: the table's domain.
    fn nearest(&self, s: f64, rx: f64) -> Option<(&Seed<N>, f64, f64)> {
        // the row at s, none beyond the table's ends (a seed far away may sit on another
        // branch)
        let i = ((s - self.s0) / SEED_DS).round();
        if !(0.0..self.rows.len() as f64).contains(&i) {
            return None;
        }
        let (lo, qs) = self.rows.get(i as usize)?;
        if qs.is_empty() {
            return None;
        }
        // the bin in f64 first: an rx far off the table (or not finite) is outside its domain
        let jf = ((rx - self.rx0) / SEED_DRX).round() - *lo as f64;
        let last = qs.len() as i64 - 1;
        if !(-1.0..=(last + 1) as f64).contains(&jf) {
            return None;
        }
        let j = jf as i64;
        // one spacing beyond either end: that end's seed
        let j = if j == -1 || j == last + 1 {
            j.clamp(0, last)
        } else {
            j
        };
        let seed = qs.get(usize::try_from(j).ok()?)?;
        let rx_j = self.rx0 + (lo + j) as f64 * SEED_DRX;
        Some((seed, s - (self.s0 + i * SEED_DS), rx - rx_j))
    }

    /// The start for Newton at (s, rx): the nearest seed moved to first order to rx and s
    /// (q + (rx - rx_j) dq/dRx + (s - s_i) dq/ds), `None` outside the table's domain.
    fn near(&self, s: f64, rx: f64) -> Option<SVector<f64, N>> {
        let (seed, d_s, d_rx) = self.nearest(s, rx)?;
        Some(seed.q + seed.dq_drx * d_rx + seed.dq_ds * d_s)
    }
}

/// An N-joint arm on a path, ready to plan.
#[derive(Debug)]
pub struct SpatialArm<'a, const N: usize> {
    /// The arm and the path's work frame.
    pub placed: PlacedRobot<'a>,
    /// T (m x 2, in an N x 2 matrix whose last row is zero): a hand velocity along the
    /// path's x and y as the task's rates.
    t: SMatrix<f64, N, 2>,
    seeds: Seeds<N>,
}

/// A joint-array (N) of a per-joint vector.
fn array<const N: usize>(v: &[f64]) -> [f64; N] {
    let mut a = [0.0; N];
    a.iter_mut().zip(v).for_each(|(a, v)| *a = *v);
    a
}

impl<'a, const N: usize> SpatialArm<'a, N>
where
    Const<N>: Factorable<N>,
{
    /// The arm of `robot` (N joints) on `path`: the seed table over the path and
    /// [`SEED_EXTENSION`] beyond its ends, refused where the path itself leaves the reach of
    /// the start key's branch.
    pub fn new(robot: &'a Robot, path: &HandPath) -> Result<SpatialArm<'a, N>> {
        if robot.chain.dof() != N {
            return Err(Error::RedundancyDegree {
                task_rows: robot.task.rows(),
                joints: robot.chain.dof(),
            });
        }
        let placed = PlacedRobot::new(robot, path.spec.frame);
        let (ex, ey) = (Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0));
        let t = SMatrix::<f64, N, 2>::from_columns(&[
            placed.task_rates_padded::<N>(&ex),
            placed.task_rates_padded::<N>(&ey),
        ]);
        let seeds = seeds(&placed, path)?;
        Ok(SpatialArm { placed, t, seeds })
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        self.placed.robot
    }

    /// Sigma (N).
    pub fn sigma(&self) -> SVector<f64, N> {
        SVector::from_column_slice(&self.robot().sigma)
    }
}

/// The seed table of `placed` along `path`: the start key's q moved to the path's start, then
/// along s every [`SEED_DS`] at its Rx (forwards to L + extension, backwards to -extension),
/// then from each of those along Rx every [`SEED_DRX`] both ways while the inverse kinematics
/// keeps its way and the joints their ranges.
fn seeds<const N: usize>(placed: &PlacedRobot, path: &HandPath) -> Result<Seeds<N>>
where
    Const<N>: Factorable<N>,
{
    use rayon::prelude::*;
    let (rx0, q0) = placed.at_path_start(path)?;
    let n_back = (SEED_EXTENSION / SEED_DS).ceil() as usize;
    let n_fwd = ((path.length + SEED_EXTENSION) / SEED_DS).ceil() as usize;
    let fwd: Vec<f64> = (0..=n_fwd).map(|i| i as f64 * SEED_DS).collect();
    let (ahead, failure) = placed.march(path, rx0, q0.clone(), &fwd);
    if let (Some(e), true) = (failure, ahead.s.last().is_none_or(|&s| s < path.length)) {
        return Err(e);
    }
    let back: Vec<f64> = (1..=n_back).map(|i| -(i as f64) * SEED_DS).collect();
    let (behind, _) = placed.march(path, rx0, q0, &back);
    let along: Vec<(f64, Vec<f64>)> = behind
        .s
        .into_iter()
        .zip(behind.q)
        .rev()
        .chain(ahead.s.into_iter().zip(ahead.q))
        .collect();
    let s0 = along.first().map_or(0.0, |(s, _)| *s);
    let rows = along
        .par_iter()
        .map(|(s, q)| across(placed, path, *s, rx0, q))
        .collect();
    Ok(Seeds { s0, rx0, rows })
}

/// One row of the seed table: from q (at s, Rx = rx0) along Rx both ways.
fn across<const N: usize>(
    placed: &PlacedRobot,
    path: &HandPath,
    s: f64,
    rx0: f64,
    q: &[f64],
) -> (i64, Vec<Seed<N>>)
where
    Const<N>: Factorable<N>,
{
    let point = path.point(s);
    let (f, tangent) = (point.f, point.f1);
    let most = (std::f64::consts::PI / SEED_DRX) as i64;
    let (q, sigma) = (
        SVector::<f64, N>::from_column_slice(q),
        SVector::<f64, N>::from_column_slice(&placed.robot.sigma),
    );
    let walk = |dir: i64| {
        let mut out = Vec::new();
        let mut last = q;
        for j in 1..=most {
            let rx = rx0 + (dir * j) as f64 * SEED_DRX;
            let Ok(solved) = placed.solve_fixed(&f, (&sigma, rx), &last) else {
                break;
            };
            if placed
                .robot
                .chain
                .out_of_range(solved.q.as_slice())
                .is_some()
            {
                break;
            }
            let Some(seed) = Seed::at(placed, solved.q, &solved.placement, &tangent) else {
                break;
            };
            last = seed.q;
            out.push(seed);
        }
        out
    };
    let (up, mut down) = (walk(1), walk(-1));
    let lo = -(down.len() as i64);
    down.reverse();
    let placement = placed.robot.chain.placement(q.as_slice());
    let Some(seed) = Seed::at(placed, q, &placement, &tangent) else {
        return (0, Vec::new());
    };
    down.push(seed);
    down.extend(up);
    (lo, down)
}

impl<const N: usize> ArmModel for SpatialArm<'_, N>
where
    Const<N>: Factorable<N>,
{
    type Config = SpatialConfig<N>;
    type Point = Point<SpatialConfig<N>, N>;

    fn joints(&self) -> usize {
        N
    }
    fn torque_limit(&self) -> [f64; N] {
        array(&self.robot().torque_limit)
    }
    fn velocity_limit(&self) -> [f64; N] {
        array(&self.robot().velocity_limit)
    }
    fn scaled(&self, limits: &[f64; N], factor: f64) -> [f64; N] {
        limits.map(|t| t * factor)
    }

    fn configuration(
        &self,
        sigma: &SVector<f64, N>,
        s: f64,
        r: &Vec2,
        rx: f64,
        branch: Elbow,
    ) -> Result<SpatialConfig<N>> {
        let off = || Error::OffBranch { s, rx };
        // one branch: the start key's, followed by continuity
        if branch != Elbow::Positive {
            return Err(off());
        }
        let seed = self.seeds.near(s, rx).ok_or_else(off)?;
        self.solved_config(sigma, s, r, rx, &seed)
    }

    fn configuration_near(
        &self,
        sigma: &SVector<f64, N>,
        s: f64,
        r: &Vec2,
        rx: f64,
        branch: Elbow,
        near: &SpatialConfig<N>,
    ) -> Result<SpatialConfig<N>> {
        // the same domain as `configuration`: the start key's branch, within the table's reach
        if branch != Elbow::Positive || self.seeds.nearest(s, rx).is_none() {
            return Err(Error::OffBranch { s, rx });
        }
        // Newton's first step from `near` with its Jacobian: dq = J+ T dr + U beta, with
        // Sigma . dq = rx - Rx_near: beta = (rx - Rx_near - Sigma . J+ T dr) / (Sigma . U)
        let along = near.jpinv * (r - near.r);
        let beta = (rx - near.rx - sigma.dot(&along)) / sigma.dot(&near.u);
        let seed = near.q + along + near.u * beta;
        self.solved_config(sigma, s, r, rx, &seed)
    }

    fn point(
        &self,
        sigma: &SVector<f64, N>,
        config: SpatialConfig<N>,
        task: &TaskPoint,
        rv: f64,
    ) -> Self::Point {
        let jpinv_rd = config.jpinv * task.rd;
        // (5): qd = J+ rd + U Rv
        let qd = jpinv_rd + config.u * rv;
        let chain = &self.robot().chain;
        let motion = Motion {
            rv,
            qd,
            jpinv_rd,
            jdot: self.jdot(&config, &qd),
            bias: chain.bias_fixed::<N>(&config.placement, qd.as_slice()),
        };
        self.assembled(sigma, config, task, &motion)
    }

    type FamilyParts = FamilyParts<N>;

    fn family(
        &self,
        config: SpatialConfig<N>,
        task: &TaskPoint,
    ) -> Family<SpatialConfig<N>, FamilyParts<N>> {
        let chain = &self.robot().chain;
        let jpinv_rd = config.jpinv * task.rd;
        let u = config.u;
        // Jdot is linear in qd = J+ rd + U Rv; C(q, qd) qd + g quadratic: from Rv = 0, 1, -1,
        // h(Rv) = h0 + h1 Rv + h2 Rv^2 with h1 = (h(1) - h(-1)) / 2, h2 = (h(1) + h(-1)) / 2 - h0
        let bias = |qd: SVector<f64, N>| chain.bias_fixed::<N>(&config.placement, qd.as_slice());
        let (h0, hp, hm) = (bias(jpinv_rd), bias(jpinv_rd + u), bias(jpinv_rd - u));
        let parts = FamilyParts {
            jpinv_rd,
            jdot: [self.jdot(&config, &jpinv_rd), self.jdot(&config, &u)],
            bias: [h0, (hp - hm) * 0.5, (hp + hm) * 0.5 - h0],
        };
        Family {
            config,
            task: *task,
            parts,
        }
    }

    fn family_point(
        &self,
        sigma: &SVector<f64, N>,
        family: &Family<SpatialConfig<N>, FamilyParts<N>>,
        rv: f64,
    ) -> Self::Point {
        let f = &family.parts;
        let motion = Motion {
            rv,
            // (5): qd = J+ rd + U Rv
            qd: f.jpinv_rd + family.config.u * rv,
            jpinv_rd: f.jpinv_rd,
            // Jdot(qd) = Jdot(J+ rd) + Rv Jdot(U)
            jdot: f.jdot[0] + f.jdot[1] * rv,
            // h = h0 + h1 Rv + h2 Rv^2
            bias: f.bias[0] + (f.bias[1] + f.bias[2] * rv) * rv,
        };
        self.assembled(sigma, family.config, &family.task, &motion)
    }

    fn state_rate(
        &self,
        sigma: &SVector<f64, N>,
        config: &SpatialConfig<N>,
        rd: &Vec2,
        rv: f64,
        ra: f64,
    ) -> [f64; 2] {
        let jpinv_rd = config.jpinv * rd;
        let qd = jpinv_rd + config.u * rv;
        let jdot = self.jdot(config, &qd);
        let udot = udot(config, &jdot);
        // (10): [Sigma U Rv + Sigma J+ rd, Udot U Rv + Udot J+ rd + Ra]
        [
            sigma.dot(&config.u) * rv + sigma.dot(&jpinv_rd),
            udot.dot(&config.u) * rv + udot.dot(&jpinv_rd) + ra,
        ]
    }

    fn rest_torque(&self, config: &SpatialConfig<N>) -> SVector<f64, N> {
        // g(q): the bias at rest
        let chain = &self.robot().chain;
        chain.bias_fixed::<N>(&chain.placement(config.q.as_slice()), &[0.0; N])
    }

    fn with_coulomb_sign(&self, p: &Self::Point, i: usize, sign: f64) -> Self::Point {
        let r = self.robot();
        p.with_friction_sign(i, sign, r.coulomb[i], r.viscous[i])
    }
}

impl<const N: usize> SpatialArm<'_, N>
where
    Const<N>: Factorable<N>,
{
    /// The point of `config` under `task` with its `motion` at one Rv: Udot, qdd0 (6) at
    /// Ra = 0 and the friction, assembled with M.
    fn assembled(
        &self,
        sigma: &SVector<f64, N>,
        config: SpatialConfig<N>,
        task: &TaskPoint,
        m: &Motion<N>,
    ) -> Point<SpatialConfig<N>, N> {
        let robot = self.robot();
        let udot = udot(&config, &m.jdot);
        // (6) at Ra = 0: qdd0 = J+ rdd - J+ Jdot qd
        let qdd0 = config.jpinv * task.rdd - config.jpinv_task * (m.jdot * m.qd);
        // d_i = c_i sign(qd_i) + b_i qd_i
        let qd = m.qd;
        let friction = SVector::from_fn(|i, _| {
            robot.coulomb[i] * crate::arm::sign(qd[i]) + robot.viscous[i] * qd[i]
        });
        let parts = PointParts {
            rv: m.rv,
            qd,
            udot,
            rdd: task.rdd,
            mass: config.mass,
            qdd0,
            bias: m.bias,
            friction,
            sigma: *sigma,
            jpinv_rd: m.jpinv_rd,
        };
        Point::assemble(config, parts)
    }

    /// The configuration by Newton from `seed` (N, rad), refused off the joints' ranges.
    fn solved_config(
        &self,
        sigma: &SVector<f64, N>,
        s: f64,
        r: &Vec2,
        rx: f64,
        seed: &SVector<f64, N>,
    ) -> Result<SpatialConfig<N>> {
        let solved = self.placed.solve_fixed(r, (sigma, rx), seed)?;
        let (q, p) = (solved.q, solved.placement);
        let chain = &self.robot().chain;
        if chain.out_of_range(q.as_slice()).is_some() {
            return Err(Error::OffBranch { s, rx });
        }
        let j = chain.task_jacobian_padded::<N>(self.placed.task.as_ref(), &p);
        let ns = FixedNullSpace::new(&j, sigma, q.as_slice())?;
        Ok(SpatialConfig {
            r: *r,
            rx,
            q,
            jpinv: ns.jpinv * self.t,
            u: ns.u,
            jpinv_task: ns.jpinv,
            mass: chain.mass_matrix_fixed::<N>(&p),
            placement: p,
        })
    }

    /// The task's Jdot at the configuration (m x N, in an N x N matrix whose last row is
    /// zero) along qd (N, rad/s).
    fn jdot(&self, config: &SpatialConfig<N>, qd: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let chain = &self.robot().chain;
        chain.task_jacobian_dot_padded::<N>(
            self.placed.task.as_ref(),
            &config.placement,
            qd.as_slice(),
        )
    }
}

/// A point's motion at one Rv: qd (N, rad/s), J+ rd (N, rad/s), the task's Jdot along qd
/// (m x N in N x N) and the bias C(q, qd) qd + g (N, N m).
struct Motion<const N: usize> {
    rv: f64,
    qd: SVector<f64, N>,
    jpinv_rd: SVector<f64, N>,
    jdot: SMatrix<f64, N, N>,
    bias: SVector<f64, N>,
}

/// What a configuration's points share at every Rv ([`ArmModel::family`]): J+ rd (N, rad/s),
/// the task's Jdot along J+ rd and along U (m x N in N x N), and the bias's coefficients in
/// Rv (N each, N m, N m s/rad, N m s^2/rad^2).
#[derive(Debug, Clone, Copy)]
pub struct FamilyParts<const N: usize> {
    jpinv_rd: SVector<f64, N>,
    jdot: [SMatrix<f64, N, N>; 2],
    bias: [SVector<f64, N>; 3],
}

/// Udot = -J+ Jdot U (N, 1/s) at a configuration, given Jdot (m x N, in an N x N matrix whose
/// last row is zero) along the joint velocity.
fn udot<const N: usize>(config: &SpatialConfig<N>, jdot: &SMatrix<f64, N, N>) -> SVector<f64, N> {
    -(config.jpinv_task * (jdot * config.u))
}
