//! An arm of N joints read from its model (`multibody`), as the planner sees it: the path's
//! points and rates placed by its work frame, the inverse kinematics by Newton warm-started
//! from a table of configurations over (s, Rx) grown by continuity from the start key (the one
//! branch the arm follows), and the torque of (1) with gravity from the chain's dynamics.

use super::model::{ArmModel, ModelConfig};
use crate::arm::{Elbow, Vec2};
use crate::error::{Error, Result};
use crate::multibody::placed::PlacedRobot;
use crate::multibody::robot::Robot;
use crate::path::HandPath;
use crate::redundancy::{Bounds, Point, PointConfig, TaskPoint};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

/// Arc-length spacing of the seed table, m.
pub const SEED_DS: f64 = 2e-3;
/// Rx spacing of the seed table, rad.
pub const SEED_DRX: f64 = 0.02;
/// How far the seed table reaches beyond the path's ends (the ramps' straight extensions), m.
pub const SEED_EXTENSION: f64 = 0.1;

/// A configuration of the N-joint arm at a path point for one Rx.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialConfig<const N: usize> {
    /// Rx, rad.
    pub rx: f64,
    /// q (N), rad.
    pub q: SVector<f64, N>,
    /// J+ T (N x 2): joint velocity per unit hand velocity along the path's x and y, rad/m.
    pub jpinv: SMatrix<f64, N, 2>,
    /// U (N), Sigma . U > 0.
    pub u: SVector<f64, N>,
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
struct Seeds {
    s0: f64,
    rx0: f64,
    rows: Vec<(i64, Vec<Vec<f64>>)>,
}

impl Seeds {
    /// The seed nearest (s, rx), or `None` when rx lies beyond the row's reach by more than
    /// a spacing.
    fn near(&self, s: f64, rx: f64) -> Option<&[f64]> {
        let i = ((s - self.s0) / SEED_DS)
            .round()
            .clamp(0.0, (self.rows.len() - 1) as f64);
        let (lo, qs) = self.rows.get(i as usize)?;
        let j = ((rx - self.rx0) / SEED_DRX).round() as i64 - lo;
        // one spacing beyond either end: that end's seed
        let last = qs.len() as i64 - 1;
        let j = if j == -1 || j == last + 1 {
            j.clamp(0, last)
        } else {
            j
        };
        qs.get(usize::try_from(j).ok()?).map(Vec::as_slice)
    }
}

/// An N-joint arm on a path, ready to plan.
#[derive(Debug)]
pub struct SpatialArm<'a, const N: usize> {
    /// The arm and the path's work frame.
    pub placed: PlacedRobot<'a>,
    /// T (m x 2): a hand velocity along the path's x and y as the task's rates.
    t: DMatrix<f64>,
    seeds: Seeds,
}

/// A joint-array (N) of a per-joint vector.
fn array<const N: usize>(v: &[f64]) -> [f64; N] {
    let mut a = [0.0; N];
    a.iter_mut().zip(v).for_each(|(a, v)| *a = *v);
    a
}

/// A DVector (N) as a fixed vector.
fn fixed<const N: usize>(v: &DVector<f64>) -> SVector<f64, N> {
    SVector::from_iterator(v.iter().copied())
}

impl<'a, const N: usize> SpatialArm<'a, N> {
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
        let t = DMatrix::from_columns(&[placed.task_rates(&ex), placed.task_rates(&ey)]);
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
fn seeds(placed: &PlacedRobot, path: &HandPath) -> Result<Seeds> {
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
fn across(
    placed: &PlacedRobot,
    path: &HandPath,
    s: f64,
    rx0: f64,
    q: &[f64],
) -> (i64, Vec<Vec<f64>>) {
    let f = path.point(s).f;
    let most = (std::f64::consts::PI / SEED_DRX) as i64;
    let walk = |dir: i64| {
        let mut out = Vec::new();
        let mut last = q.to_vec();
        for j in 1..=most {
            let rx = rx0 + (dir * j) as f64 * SEED_DRX;
            let Ok(solved) = placed.solve(&f, rx, &last) else {
                break;
            };
            if placed.robot.chain.out_of_range(&solved.q).is_some() {
                break;
            }
            last = solved.q;
            out.push(last.clone());
        }
        out
    };
    let (up, mut down) = (walk(1), walk(-1));
    let lo = -(down.len() as i64);
    down.reverse();
    down.push(q.to_vec());
    down.extend(up);
    (lo, down)
}

impl<const N: usize> ArmModel for SpatialArm<'_, N> {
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
        _sigma: &SVector<f64, N>,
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
        let q = self.placed.solve(r, rx, seed)?.q;
        if self.robot().chain.out_of_range(&q).is_some() {
            return Err(off());
        }
        let ns = self.robot().null_space_at_task(&self.placed.task, &q)?;
        Ok(SpatialConfig {
            rx,
            q: SVector::from_column_slice(&q),
            jpinv: SMatrix::from_iterator((&ns.jpinv * &self.t).iter().copied()),
            u: fixed(&ns.u),
        })
    }

    fn point(
        &self,
        _sigma: &SVector<f64, N>,
        config: SpatialConfig<N>,
        task: &TaskPoint,
        rv: f64,
    ) -> Self::Point {
        let (rd, rdd) = (&self.t * task.rd, &self.t * task.rdd);
        let q = config.q.as_slice();
        let st = self
            .robot()
            .redundant_state(&self.placed.task, q, &rd, &rdd, rv);
        let Ok(st) = st else {
            // the configuration was solved at this q: not reached; a point no Ra admits
            return nan_point(config, task.rdd, rv);
        };
        let m_jpinv = SMatrix::<f64, N, N>::from_iterator(st.mass.iter().copied()) * config.jpinv;
        Point {
            config,
            rv,
            qd: fixed(&st.qd),
            udot: fixed(&st.udot),
            rdd: task.rdd,
            m_jpinv,
            qdd0: fixed(&st.qdd0),
            m_u: fixed(&st.m_u),
            tau_j: fixed(&st.tau_j),
            friction: fixed(&st.friction),
            sigma_u: st.sigma_u,
            sigma_jpinv_rd: st.sigma_jpinv_rd,
            udot_u: st.udot_u,
            udot_jpinv_rd: st.udot_jpinv_rd,
        }
    }

    fn state_rate(
        &self,
        _sigma: &SVector<f64, N>,
        config: &SpatialConfig<N>,
        rd: &Vec2,
        rv: f64,
        ra: f64,
    ) -> [f64; 2] {
        let rd = &self.t * rd;
        self.robot()
            .state_rate(&self.placed.task, config.q.as_slice(), &rd, rv, ra)
            .unwrap_or([f64::NAN; 2])
    }

    fn with_coulomb_sign(&self, p: &Self::Point, i: usize, sign: f64) -> Self::Point {
        let r = self.robot();
        p.with_friction_sign(i, sign, r.coulomb[i], r.viscous[i])
    }
}

/// A point whose torque is NaN: its torque bounds admit no Ra.
fn nan_point<const N: usize>(
    config: SpatialConfig<N>,
    rdd: Vec2,
    rv: f64,
) -> Point<SpatialConfig<N>, N> {
    let nan = SVector::from_element(f64::NAN);
    Point {
        config,
        rv,
        qd: nan,
        udot: nan,
        rdd,
        m_jpinv: SMatrix::from_element(f64::NAN),
        qdd0: nan,
        m_u: nan,
        tau_j: nan,
        friction: nan,
        sigma_u: f64::NAN,
        sigma_jpinv_rd: f64::NAN,
        udot_u: f64::NAN,
        udot_jpinv_rd: f64::NAN,
    }
}
