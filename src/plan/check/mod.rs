//! The independent plan check (`plan --check`), run on every plan before it is written, for
//! every arm, by MuJoCo alone. It reads nothing of the planner's: the limits and friction come
//! from the model's own fields, the hand from MuJoCo's site `hand`.
//!
//! At every sample: the motion's shape (phases in order, at rest at both ends, s at constant
//! speed covering the path), the hand's tip (`site_xpos`) on the path placed by its work frame
//! and its orientation as the task holds it (`site_xmat`), Rx = Sigma . q and Rv = U^T qd
//! ((7) and (19), U the unit null vector of MuJoCo's task Jacobian), the hand speed |Jp qd|
//! constant on the path, the planned torque equal to MuJoCo's inverse dynamics (`mj_inverse`,
//! Coulomb rows off) plus c sign(qd), and the torque, velocity and range limits.
//! Over every interval (`interval`): q and qd integrating qd and qdd, and the torque at the
//! interval's end with Ra held and on both sides of every curvature jump inside it, the
//! redundant acceleration re-solved from [J; U^T] qdd = [rdd - Jdot qd; Ra].

mod interval;

use super::smoothness::{torque_steps, TorqueSteps};
use super::{Phase, Plan};
use crate::error::{Error, Result};
use crate::mujoco::{Data, Model, ObjType};
use crate::multibody::task::{task_named, Task, TASK_NAMES};
use crate::multibody::Frame;
use crate::path::{HandPath, WorkFrame};
use nalgebra::{DVector, Matrix3, Vector3};
use std::sync::Arc;

/// Tolerances of the check.
pub mod tol {
    /// Hand distance from the path, m.
    pub const PATH: f64 = 1e-6;
    /// Turn of the hand from the orientation its task holds, rad.
    pub const ORIENTATION: f64 = 1e-6;
    /// Relative hand-speed error in the path phase.
    pub const SPEED: f64 = 1e-6;
    /// |(q_k+1 - q_k)/dt - (qd_k + qd_k+1)/2|, rad/s (trapezoid rule: O(dt^2 q'''), measured
    /// below 1e-3 on the default plans).
    pub const Q_FD: f64 = 5e-3;
    /// As Q_FD on an interval with a curvature jump inside: qd has a kink there, so the
    /// trapezoid rule is only first order (dt |jump of qdd| / 4 is about 1e-2 rad/s at 5 mm arcs).
    pub const Q_FD_JUMP: f64 = 5e-2;
    /// |(qd_k+1 - qd_k)/dt - mean qdd over the interval|, relative to max |qdd| (the mean from
    /// qdd_k and the acceleration at the interval's end with Ra held, piecewise across jumps).
    pub const QD_FD: f64 = 2e-3;
    /// As QD_FD on the ramps, against qdd_k alone (first order), relative to max |qdd|.
    pub const RAMP_QD_FD: f64 = 0.1;
    /// Joint speed inside an interval below which the check takes the Coulomb friction with
    /// both signs (a reversal may fall there), rad/s. Half the planner's own 0.02 rad/s: the
    /// check estimates the state inside an interval by a Taylor expansion, the planner by its
    /// integration, and a joint near the planner's threshold must not be judged by a stricter
    /// rule than the planner applied.
    pub const REVERSAL_SPEED: f64 = 0.01;
    /// Plan tau against the recomputed torque, relative to 1 + |tau| (N m).
    pub const TAU: f64 = 1e-8;
    /// Torque above the planning limit allowed inside an interval, relative to the limit: the
    /// state at a jump is estimated here by a Taylor expansion from the interval's start, which
    /// differs from the planner's integration by up to about 1e-4 N m in torque on the Table I
    /// arm (0.04 % of its smallest planning limit) and 6e-3 N m on the iiwa's 1 mm corner
    /// (0.004 % of joint 3's), both measured.
    pub const INTERVAL: f64 = 1e-3;
}

/// What the check measured.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct CheckReport {
    /// Max hand distance from the path, m.
    pub path_deviation_m: f64,
    /// Max turn of the hand from the orientation its task holds (as much of it as the task
    /// holds: the nozzle's axis for `axis`, all of it for `pose`), rad; `None` for `planar`,
    /// which holds none.
    pub orientation_error_rad: Option<f64>,
    /// Max relative hand-speed error in the path phase.
    pub speed_error: f64,
    /// Max |plan tau - MuJoCo tau|, N m.
    pub tau_error: f64,
    /// Max trapezoid residual of q against qd, rad/s.
    pub q_fd_error: f64,
    /// The same over intervals with a curvature jump inside, rad/s.
    pub q_fd_error_at_jumps: f64,
    /// Max residual of qd against qdd in the path phase, relative to max |qdd|.
    pub qd_fd_error: f64,
    /// As `qd_fd_error` on the ramps (first order).
    pub ramp_qd_fd_error: f64,
    /// Peak |tau| / (tau_lim (1 - margin)) per joint at the samples (n).
    pub torque_ratio: Vec<f64>,
    /// Peak over the intervals (ends with Ra held, both sides of curvature jumps) per joint (n).
    pub interval_torque_ratio: Vec<f64>,
    /// Peak |qd| / qd_lim per joint (n).
    pub velocity_ratio: Vec<f64>,
    /// The largest changes of planned torque between two samples, relative to the full
    /// torque limits, at the hand's acceleration jumps and away from them; `None` where the
    /// limits are not judged.
    pub torque_steps: Option<TorqueSteps>,
}

fn fail(what: &'static str, plan: &Plan, k: usize, detail: String) -> Error {
    Error::Check {
        what,
        k,
        t: plan.t[k],
        detail,
    }
}

/// |x| <= tol, false for a NaN (U at a singular J must fail a check, not pass it).
fn within(x: f64, tol: f64) -> bool {
    x.abs() <= tol
}

fn numeric(model: &Model, name: &str, n: usize) -> Result<Vec<f64>> {
    match model.numeric(name) {
        Some(v) if v.len() == n => Ok(v.to_vec()),
        _ => Err(Error::ModelField {
            field: format!("numeric {name}"),
            reason: format!("needs {n} values"),
        }),
    }
}

/// The model's own limits (as judged: infinite where not) and friction, per joint.
struct Joints {
    /// tau_lim (1 - margin), N m.
    tau_lim: Vec<f64>,
    /// qd_lim, rad/s.
    qd_lim: Vec<f64>,
    /// c, N m.
    coulomb: Vec<f64>,
    /// b, N m s/rad.
    viscous: Vec<f64>,
    /// The joint ranges, rad.
    ranges: Vec<Option<(f64, f64)>>,
}

impl Joints {
    /// The joints of `model` with the limits judged (`limits`) or taken as infinite.
    fn of(model: &Model, margin: f64, limits: bool) -> Result<Joints> {
        let n = model.nv();
        if model.njnt() != n {
            let reason = format!(
                "needs one hinge per DOF, got {} joints for {n}",
                model.njnt()
            );
            return Err(Error::ModelField {
                field: "joint".into(),
                reason,
            });
        }
        let judged = |v: Vec<f64>, scale: f64| {
            v.iter()
                .map(|x| if limits { x * scale } else { f64::INFINITY })
                .collect()
        };
        let range = |i: usize| {
            let r = model.jnt_range();
            (limits && model.jnt_limited()[i] != 0).then(|| (r[2 * i], r[2 * i + 1]))
        };
        Ok(Joints {
            tau_lim: judged(numeric(model, "torque_limit", n)?, 1.0 - margin),
            qd_lim: judged(numeric(model, "velocity_limit", n)?, 1.0),
            coulomb: model.dof_frictionloss().to_vec(),
            viscous: model.dof_damping().to_vec(),
            ranges: (0..n).map(range).collect(),
        })
    }
}

/// What the check walks the plan with, and what it measured so far.
struct Checker<'a, 'm> {
    plan: &'a Plan,
    path: HandPath,
    frame: WorkFrame,
    /// The task holding the hand's orientation along the path.
    task: Arc<dyn Task>,
    /// The orientation held (hand -> world, 3x3): z along the frame's -z, x as at the key.
    held: Matrix3<f64>,
    site: usize,
    joints: Joints,
    data: Data<'m>,
    /// Arc lengths where the path's curvature jumps, m.
    jumps: Vec<f64>,
    /// max |qdd| over the plan (at least 1), rad/s^2: the scale of the qd residuals.
    qdd_max: f64,
    r: CheckReport,
}

/// Checks `plan` against the model file it names (`model_file`) with `task` as what the hand
/// follows (a task of the caller's own, placed from MuJoCo's hand at the start key), or the
/// model's `<text name="task">` when `None`: the report, or the first check that failed.
pub fn check(
    plan: &Plan,
    model_file: &std::path::Path,
    task: Option<Arc<dyn Task>>,
) -> Result<CheckReport> {
    run(plan, model_file, task, true)
}

/// The consistency part of [`check`] alone: the model's hash, the motion's shape, the hand on
/// the path at constant speed, Rx and Rv, the integration and tau against MuJoCo's inverse
/// dynamics; not the torque, velocity and range limits (what a simulation judges). The
/// report's limit ratios are 0.
pub fn check_consistency(
    plan: &Plan,
    model_file: &std::path::Path,
    task: Option<Arc<dyn Task>>,
) -> Result<CheckReport> {
    run(plan, model_file, task, false)
}

/// [`check`] with the limits judged or (`limits` false) taken as infinite.
fn run(
    plan: &Plan,
    model_file: &std::path::Path,
    task: Option<Arc<dyn Task>>,
    limits: bool,
) -> Result<CheckReport> {
    plan.check_model(model_file)?;
    let mut model = Model::from_xml(model_file)?;
    let n = model.nv();
    plan.require_joints(n)?;
    let joints = Joints::of(&model, plan.torque_margin, limits)?;
    let full_limits = if limits {
        Some(numeric(&model, "torque_limit", n)?)
    } else {
        None
    };
    let site = model
        .name2id(ObjType::Site, "hand")
        .ok_or_else(|| Error::ModelField {
            field: "site hand".into(),
            reason: "missing".into(),
        })?;
    // no Coulomb rows: mj_inverse then holds M qacc + C qd + g - damping - limit rows
    model.disable_frictionloss();
    let path = HandPath::from_spec(plan.path.clone())?;
    shape(plan, &path)?;
    let frame = plan.path.frame.unwrap_or(WorkFrame::BASE);
    let mut data = Data::new(&model);
    let (task, held) = task_of(&model, task, (&mut data, site), &frame)?;
    // the planar task holds no orientation: nothing to report
    let turn = (task.name() != "planar").then_some(0.0);
    let qdd_max = plan
        .qdd
        .iter()
        .flatten()
        .fold(1.0f64, |m, x| m.max(x.abs()));
    let mut c = Checker {
        plan,
        jumps: path.curvature_jumps(),
        qdd_max,
        path,
        frame,
        task,
        held,
        site,
        joints,
        data,
        r: CheckReport {
            orientation_error_rad: turn,
            torque_ratio: vec![0.0; n],
            interval_torque_ratio: vec![0.0; n],
            velocity_ratio: vec![0.0; n],
            ..CheckReport::default()
        },
    };
    for k in 0..plan.len() {
        c.sample(k)?;
        if k + 1 < plan.len() {
            c.interval(k)?;
        }
    }
    c.r.torque_steps = full_limits.map(|lim| torque_steps(plan, &c.jumps, &lim));
    Ok(c.r)
}

/// The motion's shape: phases ramp_in, path, ramp_out in that order with a path phase; at rest
/// (qd = 0) at the first and last samples; the path phase's s at k sd dt from 0 (within 1e-9
/// m) and covering [0, L] (its last sample at L or less than one sample beyond).
fn shape(plan: &Plan, path: &HandPath) -> Result<()> {
    let rank = |p: Phase| match p {
        Phase::RampIn => 0,
        Phase::Path => 1,
        Phase::RampOut => 2,
    };
    let n = plan.len();
    if let Some(k) = (1..n).find(|&k| rank(plan.phase[k]) < rank(plan.phase[k - 1])) {
        let detail = format!("{:?} after {:?}", plan.phase[k], plan.phase[k - 1]);
        return Err(fail("phases out of order", plan, k, detail));
    }
    for k in [0, n - 1] {
        if !at_rest(plan, k) {
            let detail = format!("qd = {:?} rad/s", plan.qd[k]);
            return Err(fail("not at rest at the start or the end", plan, k, detail));
        }
    }
    let on_path: Vec<usize> = (0..n).filter(|&k| plan.phase[k] == Phase::Path).collect();
    let (Some(&a), Some(&b)) = (on_path.first(), on_path.last()) else {
        let detail = "no sample has phase \"path\"".to_string();
        return Err(fail("no path phase", plan, 0, detail));
    };
    let step = plan.hand_speed * plan.dt;
    // s_k = (k - a) sd dt along the path phase
    if let Some(k) = (a..=b).find(|&k| (plan.s[k] - (k - a) as f64 * step).abs() > 1e-9) {
        let detail = format!("s = {} m, expected {} m", plan.s[k], (k - a) as f64 * step);
        return Err(fail("path phase off its constant-speed s", plan, k, detail));
    }
    if plan.s[b] < path.length - 1e-9 || plan.s[b] - step >= path.length {
        let (s, l) = (plan.s[b], path.length);
        let detail = format!("ends at s = {s} m, the path at L = {l} m");
        return Err(fail("path phase does not cover the path", plan, b, detail));
    }
    Ok(())
}

/// Whether sample k is at rest: every |qd| within 1e-12 rad/s.
fn at_rest(plan: &Plan, k: usize) -> bool {
    plan.qd[k].iter().all(|v| within(*v, 1e-12))
}

impl Checker<'_, '_> {
    /// Sample k: the hand on the path with its task's orientation, Rx and Rv from q and qd,
    /// the hand speed in the path phase, tau against MuJoCo and the limits.
    fn sample(&mut self, k: usize) -> Result<()> {
        let plan = self.plan;
        self.data.qpos_mut().copy_from_slice(&plan.q[k]);
        self.data.qvel_mut().copy_from_slice(&plan.qd[k]);
        self.data.forward()?;
        self.pose(k)?;
        // (7) and (19): Rx = Sigma . q, Rv = U^T qd
        let u = self.null_vector(&self.task_jacobian(), k)?;
        let sigma = DVector::from_column_slice(&plan.sigma);
        let (q, qd) = (&plan.q[k], &plan.qd[k]);
        let rx = sigma.dot(&DVector::from_column_slice(q));
        let rv = u.dot(&DVector::from_column_slice(qd));
        if !(within(rx - plan.rx[k], 1e-9) && within(rv - plan.rv[k], 1e-9)) {
            let detail = format!(
                "plan Rx {} rad, Rv {} rad/s; from q, qd {rx} rad, {rv} rad/s",
                plan.rx[k], plan.rv[k]
            );
            return Err(fail("Rx, Rv inconsistent with q, qd", plan, k, detail));
        }
        self.torques(k)
    }

    /// Sample k's hand (MuJoCo's forward kinematics done): its tip on the path, its
    /// orientation as its task holds it, and the hand speed on the path phase.
    fn pose(&mut self, k: usize) -> Result<()> {
        let plan = self.plan;
        let tip = Vector3::from(self.data.site_xpos(self.site).unwrap_or([f64::NAN; 3]));
        let dev = (tip - self.frame.place(&self.path.point(plan.s[k]).f)).norm();
        self.r.path_deviation_m = self.r.path_deviation_m.max(dev);
        if !within(dev, tol::PATH) {
            let detail = format!("{dev:.3e} m from f(s = {:.5} m)", plan.s[k]);
            return Err(fail("hand off the path", plan, k, detail));
        }
        let x = self.data.site_xmat(self.site).unwrap_or([f64::NAN; 9]);
        let angle = self.orientation_error(&Matrix3::from_row_slice(&x), &tip);
        if let Some(e) = &mut self.r.orientation_error_rad {
            *e = e.max(angle);
        }
        if !within(angle, tol::ORIENTATION) {
            let detail = format!("{angle:.3e} rad off");
            return Err(fail("hand's orientation off its task", plan, k, detail));
        }
        if plan.phase[k] == Phase::Path {
            let speed = self.hand_speed(&plan.qd[k]);
            // ||Jp qd| - sd| / sd
            let e = (speed - plan.hand_speed).abs() / plan.hand_speed;
            self.r.speed_error = self.r.speed_error.max(e);
            if !within(e, tol::SPEED) {
                let detail = format!("{speed:.6} m/s vs {:.6} m/s", plan.hand_speed);
                return Err(fail("hand speed not constant", plan, k, detail));
            }
        }
        Ok(())
    }

    /// |Jp qd| (m/s) at the configuration MuJoCo's forward kinematics last placed.
    fn hand_speed(&self, qd: &[f64]) -> f64 {
        let (jp, _) = self.data.site_jacobian(self.site).unwrap_or_default();
        (jp * DVector::from_column_slice(qd)).norm()
    }

    /// The hand's turn (rad) from the orientation its task holds, measured on MuJoCo's site
    /// frame (`rot`, hand -> world, 3x3; its tip at `tip`): none for `planar`; for `axis` the
    /// angle between the hand's z axis and the held one z*, atan2(|z x z*|, z . z*); for `pose`
    /// the angle of E = R*^T R, atan2(|vee(E - E^T)| / 2, (tr E - 1) / 2) (both exact near 0,
    /// where acos is not); a task of the caller's own by its own error (its m entries with the
    /// hand on its target).
    fn orientation_error(&self, rot: &Matrix3<f64>, tip: &Vector3<f64>) -> f64 {
        let held = &self.held;
        match self.task.name() {
            "planar" => 0.0,
            "axis" => {
                let (z, zh) = (rot.column(2), held.column(2));
                z.cross(&zh).norm().atan2(z.dot(&zh))
            }
            "pose" => {
                let e = held.transpose() * rot;
                let vee = Vector3::new(
                    e[(2, 1)] - e[(1, 2)],
                    e[(0, 2)] - e[(2, 0)],
                    e[(1, 0)] - e[(0, 1)],
                );
                (0.5 * vee.norm()).atan2(0.5 * (e.trace() - 1.0))
            }
            _ => {
                let hand = Frame {
                    rot: *rot,
                    pos: *tip,
                };
                let e = self.task.error(&hand, tip);
                let rows = &e[..self.task.rows()];
                rows.iter().map(|v| v * v).sum::<f64>().sqrt()
            }
        }
    }

    /// Sample k's torque against MuJoCo's inverse dynamics plus the friction, and the torque,
    /// velocity and range limits.
    fn torques(&mut self, k: usize) -> Result<()> {
        let plan = self.plan;
        let (q, qd) = (&plan.q[k], &plan.qd[k]);
        let want = self.torque(q, qd, &plan.qdd[k])?;
        let j = &self.joints;
        for i in 0..q.len() {
            let (tau, want, joint) = (plan.tau[k][i], want[i], i + 1);
            self.r.tau_error = self.r.tau_error.max((tau - want).abs());
            self.r.torque_ratio[i] = self.r.torque_ratio[i].max(tau.abs() / j.tau_lim[i]);
            self.r.velocity_ratio[i] = self.r.velocity_ratio[i].max(qd[i].abs() / j.qd_lim[i]);
            let broken = if !within(tau - want, tol::TAU * (1.0 + want.abs())) {
                let detail = format!("joint {joint}: plan {tau:.6} vs MuJoCo {want:.6} N m");
                Some(("planned torque differs from inverse dynamics", detail))
            } else if tau.abs() > j.tau_lim[i] * (1.0 + 1e-9) {
                let lim = j.tau_lim[i];
                let detail = format!("joint {joint}: |tau| = {:.6} > {lim:.6} N m", tau.abs());
                Some(("torque limit", detail))
            } else if qd[i].abs() > j.qd_lim[i] * (1.0 + 1e-9) {
                let (v, lim) = (qd[i].abs(), j.qd_lim[i]);
                Some((
                    "velocity limit",
                    format!("joint {joint}: |qd| = {v:.4} > {lim:.4} rad/s"),
                ))
            } else if j.ranges[i].is_some_and(|(lo, hi)| !(lo..=hi).contains(&q[i])) {
                let detail = format!("joint {joint}: {:.4} rad", q[i]);
                Some(("joint range left", detail))
            } else {
                None
            };
            if let Some((what, detail)) = broken {
                return Err(fail(what, plan, k, detail));
            }
        }
        Ok(())
    }

    /// The check's own inverse dynamics at (q rad, qd rad/s, qdd rad/s^2), each n: MuJoCo's
    /// M qdd + C + g (`mj_inverse` with the damping and limit rows added back) plus
    /// b qd + c sign(qd) (n), N m.
    fn torque(&mut self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<Vec<f64>> {
        self.data.qpos_mut().copy_from_slice(q);
        self.data.qvel_mut().copy_from_slice(qd);
        self.data.qacc_mut().copy_from_slice(qdd);
        self.data.inverse()?;
        let (d, j) = (&self.data, &self.joints);
        Ok((0..q.len())
            .map(|i| {
                let rigid = d.qfrc_inverse()[i] + d.qfrc_passive()[i] + d.qfrc_constraint()[i];
                // tau = M qdd + C + g + c sign(qd) + b qd
                rigid + j.coulomb[i] * crate::arm::sign(qd[i]) + j.viscous[i] * qd[i]
            })
            .collect())
    }
}

/// `given` or the model's task (`<text name="task">`), holding the hand's z axis along the
/// frame's -z, turned about it as MuJoCo puts the hand (`site`) at the model's start key (its x
/// axis projected onto the plane), and that orientation (hand -> world, 3x3): what the plan's
/// hand must keep. Refused when the task does not leave the arm one redundant DOF.
fn task_of(
    model: &Model,
    given: Option<Arc<dyn Task>>,
    (data, site): (&mut Data, usize),
    frame: &WorkFrame,
) -> Result<(Arc<dyn Task>, Matrix3<f64>)> {
    let field = |reason: String| Error::ModelField {
        field: "text task".into(),
        reason,
    };
    let task = match given {
        Some(task) => task,
        None => {
            let word = model
                .text("task")
                .ok_or_else(|| field(format!("missing: declare {TASK_NAMES}")))?;
            task_named(word).ok_or_else(|| field(format!("must be {TASK_NAMES}, got {word:?}")))?
        }
    };
    let key_x = match model.key_qpos("start") {
        Some(key) => {
            data.qpos_mut().copy_from_slice(key);
            data.forward()?;
            let x = data.site_xmat(site).unwrap_or([f64::NAN; 9]);
            Vector3::new(x[0], x[3], x[6])
        }
        None => frame.rotation().column(0).into_owned(),
    };
    if task.rows() + 1 != model.nv() || task.rows() > 6 {
        return Err(Error::RedundancyDegree {
            task_rows: task.rows(),
            joints: model.nv(),
        });
    }
    let held = frame.hand_rotation(&key_x);
    Ok((task.held_at(&held), held))
}
