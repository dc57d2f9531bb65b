//! The independent check of a plan for an arm beyond the Table I arm (any n), by MuJoCo alone:
//! at every sample the nozzle tip (`site_xpos`) on the path placed by its work frame and the
//! hand's orientation as the model's task holds it (`site_xmat`: for `pose` the whole of it,
//! for `axis` the nozzle's axis along the frame's -z), the hand speed |Jp qd| (`mj_jacSite`)
//! constant on the path, the planned torque equal to MuJoCo's inverse dynamics (`mj_inverse`,
//! Coulomb rows off, damping from `qfrc_passive`) plus c sign(qd), and the torque, velocity
//! and range limits; between samples, q and qd integrating qd and qdd (trapezoid rule).
//! It reads the planner's nothing: the limits and friction come from the model's own fields.

use super::check::{tol, within};
use super::{Phase, Plan};
use crate::error::{Error, Result};
use crate::mujoco::{Data, Model, ObjType};
use crate::multibody::task::{task_named, Task, TASK_NAMES};
use crate::multibody::Frame;
use crate::path::{HandPath, WorkFrame};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use std::sync::Arc;

/// What the check measured.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct SpatialReport {
    /// Max nozzle-tip distance from the path, m.
    pub path_deviation_m: f64,
    /// Max turn of the hand from the orientation its task holds (as much of it as the task
    /// holds: none for `planar`, the nozzle's axis for `axis`), rad.
    pub orientation_error_rad: f64,
    /// Max relative hand-speed error in the path phase.
    pub speed_error: f64,
    /// Max |plan tau - MuJoCo tau|, N m.
    pub tau_error: f64,
    /// Max trapezoid residual of q against qd, rad/s.
    pub q_fd_error: f64,
    /// Max residual of qd against qdd, relative to max |qdd|.
    pub qd_fd_error: f64,
    /// Peak |tau| / tau_lim per joint at the samples.
    pub torque_ratio: Vec<f64>,
    /// Peak |qd| / qd_lim per joint.
    pub velocity_ratio: Vec<f64>,
}

fn fail(what: &'static str, plan: &Plan, k: usize, detail: String) -> Error {
    Error::Check {
        what,
        k,
        t: plan.t[k],
        detail,
    }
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

/// The model's own limits and friction, per joint.
struct Joints {
    tau_lim: Vec<f64>,
    qd_lim: Vec<f64>,
    coulomb: Vec<f64>,
    viscous: Vec<f64>,
    ranges: Vec<Option<(f64, f64)>>,
}

impl Joints {
    fn of(model: &Model) -> Result<Joints> {
        let n = model.nv();
        if model.njnt() != n {
            return Err(Error::ModelField {
                field: "joint".into(),
                reason: format!(
                    "needs one hinge per degree of freedom, got {} joints for {n}",
                    model.njnt()
                ),
            });
        }
        let range = |i: usize| {
            let r = model.jnt_range();
            (model.jnt_limited()[i] != 0).then(|| (r[2 * i], r[2 * i + 1]))
        };
        Ok(Joints {
            tau_lim: numeric(model, "torque_limit", n)?,
            qd_lim: numeric(model, "velocity_limit", n)?,
            coulomb: model.dof_frictionloss().to_vec(),
            viscous: model.dof_damping().to_vec(),
            ranges: (0..n).map(range).collect(),
        })
    }
}

/// What the check walks the plan with.
struct Checker<'a, 'm> {
    plan: &'a Plan,
    path: HandPath,
    frame: WorkFrame,
    /// The model's task holding the hand's orientation along the path.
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
    r: SpatialReport,
}

/// Checks `plan` against the model file it names (`model_file`): the report, or the first
/// check that failed.
pub fn check_spatial(plan: &Plan, model_file: &std::path::Path) -> Result<SpatialReport> {
    check_spatial_with(plan, model_file, None)
}

/// [`check_spatial`] with `task` as what the hand follows (a task of the caller's own, placed
/// here from MuJoCo's hand at the start key), or the model's `<text name="task">` when `None`.
pub fn check_spatial_with(
    plan: &Plan,
    model_file: &std::path::Path,
    task: Option<Arc<dyn Task>>,
) -> Result<SpatialReport> {
    plan.check_model(model_file)?;
    let mut model = Model::from_xml(model_file)?;
    let n = model.nv();
    plan.require_joints(n)?;
    let joints = Joints::of(&model)?;
    let site = model
        .name2id(ObjType::Site, "hand")
        .ok_or_else(|| Error::ModelField {
            field: "site hand".into(),
            reason: "missing".into(),
        })?;
    // no Coulomb rows: mj_inverse then holds M qacc + C qd + g - damping - limit rows
    model.disable_frictionloss();
    let path = HandPath::from_spec(plan.path.clone())?;
    let frame = plan.path.frame.unwrap_or(WorkFrame::BASE);
    let mut data = Data::new(&model);
    let (task, held) = task_of(&model, task, (&mut data, site), &frame)?;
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
        r: SpatialReport {
            torque_ratio: vec![0.0; n],
            velocity_ratio: vec![0.0; n],
            ..SpatialReport::default()
        },
    };
    for k in [0, plan.len() - 1] {
        if !plan.qd[k].iter().all(|v| within(*v, 1e-12)) {
            return Err(fail(
                "not at rest",
                plan,
                k,
                format!("qd = {:?}", plan.qd[k]),
            ));
        }
    }
    for k in 0..plan.len() {
        c.pose(k)?;
        c.torques(k)?;
        c.integration(k)?;
    }
    Ok(c.r)
}

impl Checker<'_, '_> {
    /// Sample k's nozzle: its tip on the path, its axis along the frame's -z, and the hand
    /// speed on the path phase.
    fn pose(&mut self, k: usize) -> Result<()> {
        let plan = self.plan;
        self.data.qpos_mut().copy_from_slice(&plan.q[k]);
        self.data.qvel_mut().copy_from_slice(&plan.qd[k]);
        self.data.forward()?;
        let tip = Vector3::from(self.data.site_xpos(self.site).unwrap_or([f64::NAN; 3]));
        let dev = (tip - self.frame.place(&self.path.point(plan.s[k]).f)).norm();
        self.r.path_deviation_m = self.r.path_deviation_m.max(dev);
        if !within(dev, tol::PATH) {
            let detail = format!("{dev:.3e} m from f(s = {:.5} m)", plan.s[k]);
            return Err(fail("nozzle off the path", plan, k, detail));
        }
        let x = self.data.site_xmat(self.site).unwrap_or([f64::NAN; 9]);
        let angle = self.orientation_error(&Matrix3::from_row_slice(&x), &tip);
        self.r.orientation_error_rad = self.r.orientation_error_rad.max(angle);
        if !within(angle, 1e-6) {
            let detail = format!("{angle:.3e} rad off");
            return Err(fail("hand's orientation off its task", plan, k, detail));
        }
        if plan.phase[k] == Phase::Path {
            let (jp, _) = self.data.site_jacobian(self.site).unwrap_or_default();
            let speed = (jp * DVector::from_column_slice(&plan.qd[k])).norm();
            let e = (speed - plan.hand_speed).abs() / plan.hand_speed;
            self.r.speed_error = self.r.speed_error.max(e);
            if !within(e, tol::SPEED) {
                let detail = format!("{speed:.6} m/s vs {:.6} m/s", plan.hand_speed);
                return Err(fail("hand speed not constant", plan, k, detail));
            }
        }
        Ok(())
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
                e[..self.task.rows()]
                    .iter()
                    .map(|v| v * v)
                    .sum::<f64>()
                    .sqrt()
            }
        }
    }

    /// Sample k's torque against MuJoCo's inverse dynamics plus the friction, and the torque,
    /// velocity and range limits.
    fn torques(&mut self, k: usize) -> Result<()> {
        let plan = self.plan;
        let (q, qd) = (&plan.q[k], &plan.qd[k]);
        self.data.qacc_mut().copy_from_slice(&plan.qdd[k]);
        self.data.inverse()?;
        let j = &self.joints;
        let held = 1.0 - plan.torque_margin;
        for i in 0..q.len() {
            let d = &self.data;
            let rigid = d.qfrc_inverse()[i] + d.qfrc_passive()[i] + d.qfrc_constraint()[i];
            // d_i = c_i sign(qd_i) + b_i qd_i
            let want = rigid + j.coulomb[i] * crate::arm::sign(qd[i]) + j.viscous[i] * qd[i];
            let tau = plan.tau[k][i];
            self.r.tau_error = self.r.tau_error.max((tau - want).abs());
            self.r.torque_ratio[i] = self.r.torque_ratio[i].max(tau.abs() / j.tau_lim[i]);
            self.r.velocity_ratio[i] = self.r.velocity_ratio[i].max(qd[i].abs() / j.qd_lim[i]);
            let joint = i + 1;
            let broken = if !within(tau - want, tol::TAU * (1.0 + want.abs())) {
                Some((
                    "planned torque differs from inverse dynamics",
                    format!("joint {joint}: plan {tau:.6} vs MuJoCo {want:.6} N m"),
                ))
            } else if tau.abs() > j.tau_lim[i] * held + tol::INTERVAL {
                Some((
                    "torque limit broken",
                    format!(
                        "joint {joint}: {tau:.4} N m, limit {:.4}",
                        j.tau_lim[i] * held
                    ),
                ))
            } else if qd[i].abs() > j.qd_lim[i] * (1.0 + 1e-9) {
                Some((
                    "velocity limit broken",
                    format!(
                        "joint {joint}: {:.4} rad/s, limit {:.4}",
                        qd[i], j.qd_lim[i]
                    ),
                ))
            } else if j.ranges[i].is_some_and(|(lo, hi)| !(lo..=hi).contains(&q[i])) {
                Some((
                    "joint range left",
                    format!("joint {joint}: {:.4} rad", q[i]),
                ))
            } else {
                None
            };
            if let Some((what, detail)) = broken {
                return Err(fail(what, plan, k, detail));
            }
        }
        Ok(())
    }

    /// The trapezoid rule's own error over interval k on a turn, relative to the rate's
    /// amplitude A (max |qdd| for qd against qdd, the interval's largest |qd| for q against qd):
    /// the joints' rates turn with the hand's tangent at omega = v kappa (kappa the larger
    /// |curvature| at the interval's ends), and for a rate A sin(omega t) the rule's error is
    /// A (omega dt)^2 / 12. 2.3e-3 on a 2 mm arc at 0.33 m/s and 1 ms; 7.1e-3 on a 1 mm arc at
    /// 0.29 m/s; 9e-5 on the iiwa's 10 mm corners.
    fn turning_error(&self, k: usize) -> f64 {
        let plan = self.plan;
        let kappa = [plan.s[k], plan.s[k + 1]]
            .map(|s| self.path.point(s).curvature.abs())
            .into_iter()
            .fold(0.0, f64::max);
        // (omega dt)^2 / 12 with omega = v kappa
        (plan.hand_speed * kappa * plan.dt).powi(2) / 12.0
    }

    /// Interval k: (q_k+1 - q_k) / dt against (qd_k + qd_k+1) / 2 (to [`tol::Q_FD`], or
    /// [`tol::Q_FD_JUMP`] across a curvature jump), and (qd_k+1 - qd_k) / dt against
    /// (qdd_k + qdd_end) / 2, qdd_end = qdd_k+1 - U_k+1 (Ra_k+1 - Ra_k) the acceleration at the
    /// interval's end with Ra_k still held (to [`tol::QD_FD`] of max |qdd| inside the path
    /// phase, plus the rule's own error on a turn, [`Checker::turning_error`]; on the ramps
    /// against qdd_k alone, to [`tol::RAMP_QD_FD`]; not across a curvature jump, where the
    /// acceleration jumps inside the interval).
    fn integration(&mut self, k: usize) -> Result<()> {
        let plan = self.plan;
        if k + 1 >= plan.len() {
            return Ok(());
        }
        let n = plan.q[k].len();
        let (q0, q1, v0, v1) = (&plan.q[k], &plan.q[k + 1], &plan.qd[k], &plan.qd[k + 1]);
        let jump = self
            .jumps
            .iter()
            .any(|&s| s > plan.s[k] && s <= plan.s[k + 1]);
        let e = (0..n)
            .map(|i| ((q1[i] - q0[i]) / plan.dt - 0.5 * (v0[i] + v1[i])).abs())
            .fold(0.0, f64::max);
        self.r.q_fd_error = self.r.q_fd_error.max(e);
        // on a turn the rule's own error, scaled by the interval's largest |qd|
        let qd_here = v0.iter().chain(v1).fold(0.0f64, |m, x| m.max(x.abs()));
        let q_tol = if jump {
            tol::Q_FD_JUMP
        } else {
            tol::Q_FD + self.turning_error(k) * qd_here
        };
        if !within(e, q_tol) {
            let detail = format!("{e:.3e} rad/s");
            return Err(fail("q does not integrate qd", plan, k, detail));
        }
        // inside the path phase: its last sample is the ramp-out's first, where the hand's
        // acceleration jumps (sdd from 0 to -a)
        let on_path = (k..(k + 3).min(plan.len())).all(|i| plan.phase[i] == Phase::Path)
            && k + 2 < plan.len();
        if jump {
            // the hand's acceleration jumps inside: no rule of one interval holds qd there (the
            // torques on both sides are judged at the samples)
            return Ok(());
        }
        let (qdd0, qdd1) = (&plan.qdd[k], &plan.qdd[k + 1]);
        let e = if on_path {
            let u = self.null_vector(q1)?;
            let dra = plan.ra[k + 1] - plan.ra[k];
            (0..n)
                .map(|i| ((v1[i] - v0[i]) / plan.dt - 0.5 * (qdd0[i] + qdd1[i] - u[i] * dra)).abs())
                .fold(0.0, f64::max)
                / self.qdd_max
        } else {
            (0..n)
                .map(|i| ((v1[i] - v0[i]) / plan.dt - qdd0[i]).abs())
                .fold(0.0, f64::max)
                / self.qdd_max
        };
        self.r.qd_fd_error = self.r.qd_fd_error.max(e);
        let qd_tol = if on_path && !jump {
            tol::QD_FD + self.turning_error(k)
        } else {
            tol::RAMP_QD_FD
        };
        if !within(e, qd_tol) {
            let detail = format!("{e:.3e} of max |qdd|");
            return Err(fail("qd does not integrate qdd", plan, k, detail));
        }
        Ok(())
    }

    /// U (n) at q from MuJoCo's Jacobian of the task (its rows of the stacked [Jp; Jr]): the
    /// generalised cross product of its m = n - 1 rows (entry i: (-1)^i det(J without
    /// column i)), normalised, Sigma . U > 0.
    fn null_vector(&mut self, q: &[f64]) -> Result<DVector<f64>> {
        self.data.qpos_mut().copy_from_slice(q);
        self.data.forward()?;
        let (jp, jr) = self.data.site_jacobian(self.site).unwrap_or_default();
        let n = q.len();
        // m = n - 1 (`task_of`)
        let rows = self.task.rows();
        let cols: Vec<[f64; 6]> = (0..n)
            .map(|c| {
                let col = |m: &DMatrix<f64>| Vector3::new(m[(0, c)], m[(1, c)], m[(2, c)]);
                self.task.pick(&col(&jp), &col(&jr))
            })
            .collect();
        let j = DMatrix::from_fn(rows, n, |r, c| cols[c][r]);
        let c = DVector::from_fn(n, |i, _| {
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            sign * j.clone().remove_column(i).determinant()
        });
        let sigma = DVector::from_column_slice(&self.plan.sigma);
        let u = c.normalize();
        Ok(if sigma.dot(&u) < 0.0 { -u } else { u })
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
