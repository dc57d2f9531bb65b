//! The independent plan check (`plan --check`), run on every plan before it is written. It
//! shares no code with the search beyond the model: the hand position comes from the arm's
//! forward kinematics, the torques from MuJoCo's inverse dynamics (`mj_inverse`, with the
//! Coulomb rows off) plus c sign(qd), and the redundant acceleration over an interval is
//! re-solved here from [J; U^T] qdd = [rdd - Jdot qd; Ra].

use super::{Phase, Plan};
use crate::arm::{Arm, Vec2, Vec3};
use crate::error::{Error, Result};
use crate::mujoco::{Data, Model};
use crate::path::HandPath;
use nalgebra::Matrix3;

/// Tolerances of the check.
pub mod tol {
    /// Hand distance from the path, m.
    pub const PATH: f64 = 1e-6;
    /// Relative hand-speed error in the path phase.
    pub const SPEED: f64 = 1e-6;
    /// |(q_k+1 - q_k)/dt - (qd_k + qd_k+1)/2|, rad/s (trapezoid rule: O(dt^2 q'''), measured
    /// below 1e-3 on the default plans).
    pub const Q_FD: f64 = 5e-3;
    /// As Q_FD on an interval with a curvature jump inside: qd has a kink there, so the
    /// trapezoid rule is only first order (dt |jump of qdd| / 4 is about 1e-2 rad/s at 5 mm arcs).
    pub const Q_FD_JUMP: f64 = 5e-2;
    /// |(qd_k+1 - qd_k)/dt - (qdd_k + qdd_end)/2|, rad/s^2, relative to max |qdd| (qdd_end: the
    /// acceleration at the end of the interval with Ra held).
    pub const QD_FD: f64 = 2e-3;
    /// As QD_FD on the ramps, against qdd_k alone (first order), relative to max |qdd|.
    pub const RAMP_QD_FD: f64 = 0.1;
    /// Joint speed inside an interval below which the check takes the Coulomb friction with
    /// both signs (a reversal may fall there), rad/s. Half the planner's own 0.02 rad/s: the
    /// check estimates the state inside an interval by a Taylor expansion, the planner by its
    /// integration, and a joint near the planner's threshold must not be judged by a stricter
    /// rule than the planner applied.
    pub const REVERSAL_SPEED: f64 = 0.01;
    /// Plan tau against the recomputed torque, N m.
    pub const TAU: f64 = 1e-8;
    /// Torque above the planning limit allowed inside an interval, N m: the state at a jump is
    /// estimated here by a Taylor expansion from the interval's start, which differs from the
    /// planner's integration by about 1e-4 N m in torque (measured); 1e-3 N m is 0.4 % of the
    /// smallest planning limit.
    pub const INTERVAL: f64 = 1e-3;
}

/// What the check measured.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct CheckReport {
    /// Max hand distance from the path, m.
    pub path_deviation_m: f64,
    /// Max relative hand-speed error in the path phase.
    pub speed_error: f64,
    /// Max trapezoid residual of q, rad/s.
    pub q_fd_error: f64,
    /// The same over intervals with a curvature jump inside, rad/s.
    pub q_fd_error_at_jumps: f64,
    /// Max residual of qd against qdd, relative to max |qdd|.
    pub qd_fd_error: f64,
    /// As `qd_fd_error` on the ramps (first order).
    pub ramp_qd_fd_error: f64,
    /// Max |tau_plan - tau_recomputed|, N m.
    pub tau_error: f64,
    /// Peak |tau| / (tau_lim (1 - margin)) over the samples, per joint.
    pub torque_ratio: [f64; 3],
    /// Peak over the intervals (ends with Ra held and both sides of curvature jumps), per joint.
    pub interval_torque_ratio: [f64; 3],
    /// Peak |qd| / qd_lim, per joint.
    pub velocity_ratio: [f64; 3],
}

fn fail(what: &'static str, plan: &Plan, k: usize, detail: String) -> Error {
    Error::Check {
        what,
        k,
        t: plan.t[k],
        detail,
    }
}

/// Arcs passed in fewer samples than this are too short for finite differences at dt.
pub const SHORT_ARC_SAMPLES: f64 = 8.0;

/// When interval k lies on an arc the samples cannot resolve (passed in fewer than
/// [`SHORT_ARC_SAMPLES`] samples at the plan's speed), a hint naming it; empty otherwise.
fn short_arc_hint(path: &HandPath, plan: &Plan, k: usize) -> String {
    let (a, b) = (plan.s[k], plan.s[(k + 1).min(plan.len() - 1)]);
    path.segments
        .iter()
        .filter(|g| g.curvature != 0.0 && g.s0 < b && g.s0 + g.length > a)
        .map(|g| (g, g.length / (plan.hand_speed * plan.dt)))
        .find(|(_, samples)| *samples < SHORT_ARC_SAMPLES)
        .map_or(String::new(), |(g, samples)| {
            format!(
                "; the hand is on an arc of radius {:.2} mm passed in {samples:.1} samples at \
                 {:.4} m/s: too short to be followed at {} ms samples, give it a larger radius",
                1e3 / g.curvature.abs(),
                plan.hand_speed,
                plan.dt * 1e3
            )
        })
}

/// The check's own inverse dynamics: MuJoCo's M qdd + C + b qd, plus c sign(qd).
struct Torque<'m> {
    data: Data<'m>,
    coulomb: [f64; 3],
}

impl Torque<'_> {
    fn at(&mut self, q: &Vec3, qd: &Vec3, qdd: &Vec3) -> Result<Vec3> {
        self.data.qpos_mut().copy_from_slice(q.as_slice());
        self.data.qvel_mut().copy_from_slice(qd.as_slice());
        self.data.qacc_mut().copy_from_slice(qdd.as_slice());
        self.data.inverse()?;
        let f = self.data.qfrc_inverse();
        Ok(Vec3::from_fn(|i, _| {
            f[i] + self.coulomb[i] * crate::arm::sign(qd[i])
        }))
    }
}

/// qdd solving J qdd = rdd - Jdot qd and U^T qdd = ra at (q, qd), U the unit null vector of J.
fn redundant_qdd(arm: &Arm, q: &Vec3, qd: &Vec3, rdd: &Vec2, ra: f64) -> Option<Vec3> {
    let j = arm.jacobian(q);
    let u = null_u(&j);
    let rhs = rdd - arm.jacobian_dot_qd(q, qd);
    let a = Matrix3::from_rows(&[j.row(0).into_owned(), j.row(1).into_owned(), u.transpose()]);
    a.try_inverse().map(|inv| inv * Vec3::new(rhs.x, rhs.y, ra))
}

/// The unit null vector U (3) of J (2x3) with Sigma·U > 0 for Sigma = [1, 1, 1]: the
/// normalised cross product of J's rows.
fn null_u(j: &crate::arm::Mat23) -> Vec3 {
    let u = j
        .row(0)
        .transpose()
        .cross(&j.row(1).transpose())
        .normalize();
    if u.sum() < 0.0 {
        -u
    } else {
        u
    }
}

/// The motion's shape: Sigma = [1, 1, 1] (the check's U assumes it); phases ramp_in, path,
/// ramp_out in that order with a path phase; at rest (qd = 0) at the first and last samples;
/// the path phase's s at k sd dt from 0 (within 1e-9 m) and covering [0, L] (its last sample at
/// L or less than one sample beyond).
fn shape(plan: &Plan, path: &HandPath) -> Result<()> {
    if plan.sigma != [1.0, 1.0, 1.0] {
        return Err(fail(
            "unsupported Sigma",
            plan,
            0,
            format!("{:?}: the check needs [1, 1, 1]", plan.sigma),
        ));
    }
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
        let detail = format!(
            "ends at s = {} m, the path at L = {} m",
            plan.s[b], path.length
        );
        return Err(fail("path phase does not cover the path", plan, b, detail));
    }
    Ok(())
}

/// Whether sample k is at rest: every |qd| within 1e-12 rad/s.
fn at_rest(plan: &Plan, k: usize) -> bool {
    plan.qd[k].iter().all(|v| within(*v, 1e-12))
}

/// |x| <= tol, false for a NaN (U at a singular J must fail a check, not pass it).
pub(super) fn within(x: f64, tol: f64) -> bool {
    x.abs() <= tol
}

/// A row of a validated 3-joint plan (see `run`).
fn v3(a: &[f64]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// Checks `plan` against the arm, the model and its own path; the report of what was
/// measured, or the first check that failed.
pub fn check(plan: &Plan, arm: &Arm, model_file: &std::path::Path) -> Result<CheckReport> {
    run(plan, arm, model_file, true)
}

/// The consistency part of [`check`] alone: the model's hash, the motion's shape, the hand on
/// the path at constant speed, Rx and Rv from q and qd, the finite differences and tau against
/// MuJoCo's inverse dynamics; not the torque and velocity limits (what a simulation judges).
/// The report's limit ratios are 0.
pub fn check_consistency(
    plan: &Plan,
    arm: &Arm,
    model_file: &std::path::Path,
) -> Result<CheckReport> {
    run(plan, arm, model_file, false)
}

/// [`check`] with the limits judged or (`limits` false) taken as infinite.
fn run(plan: &Plan, arm: &Arm, model_file: &std::path::Path, limits: bool) -> Result<CheckReport> {
    plan.check_model(model_file)?;
    // the Table I arm's check: 3 values in every row (see `v3`)
    plan.require_joints(3)?;
    let path = HandPath::from_spec(plan.path.clone())?;
    let mut model = Model::from_xml(model_file)?;
    model.disable_frictionloss();
    let judged = |v: f64| if limits { v } else { f64::INFINITY };
    let mut c = Checker {
        plan,
        arm,
        torque: Torque {
            data: Data::new(&model),
            coulomb: arm.coulomb,
        },
        lim: arm
            .torque_limit
            .map(|t| judged(t * (1.0 - plan.torque_margin))),
        vlim: arm.velocity_limit.map(judged),
        qdd_max: plan
            .qdd
            .iter()
            .flat_map(|v| v.iter())
            .fold(1.0f64, |m, x| m.max(x.abs())),
        r: CheckReport::default(),
        path,
    };
    shape(plan, &c.path)?;
    let n = plan.len();
    for k in 0..n {
        c.sample(k)?;
        if k + 1 < n {
            c.interval(k)?;
        }
    }
    Ok(c.r)
}

/// What the check works with while it walks the plan, and what it measured so far.
struct Checker<'p, 'm> {
    plan: &'p Plan,
    arm: &'p Arm,
    path: HandPath,
    torque: Torque<'m>,
    /// Torque limits judged, N m (infinite: not judged).
    lim: [f64; 3],
    /// Velocity limits judged, rad/s (infinite: not judged).
    vlim: [f64; 3],
    /// max |qdd| over the plan (at least 1), rad/s^2: the scale of the qdd residuals.
    qdd_max: f64,
    r: CheckReport,
}

impl Checker<'_, '_> {
    /// Sample k: the hand on the path (its straight extensions on the ramps), Rx and Rv from q
    /// and qd, the hand speed in the path phase, tau against MuJoCo and the limits.
    fn sample(&mut self, k: usize) -> Result<()> {
        let plan = self.plan;
        let (q, qd, qdd) = (v3(&plan.q[k]), v3(&plan.qd[k]), v3(&plan.qdd[k]));
        let dev = (self.arm.forward_kinematics(&q) - self.path.point(plan.s[k]).f).norm();
        self.r.path_deviation_m = self.r.path_deviation_m.max(dev);
        if dev > tol::PATH {
            let detail = format!("{:.3e} m from f(s = {:.5} m)", dev, plan.s[k]);
            return Err(fail("hand off the path", plan, k, detail));
        }
        // (7) and (19): Rx = Sigma q, Rv = U^T qd
        let j = self.arm.jacobian(&q);
        let (rx, rv) = (q.sum(), null_u(&j).dot(&qd));
        if !(within(rx - plan.rx[k], 1e-9) && within(rv - plan.rv[k], 1e-9)) {
            let detail = format!(
                "plan Rx {} rad, Rv {} rad/s; from q, qd {rx} rad, {rv} rad/s",
                plan.rx[k], plan.rv[k]
            );
            return Err(fail("Rx, Rv inconsistent with q, qd", plan, k, detail));
        }
        if plan.phase[k] == Phase::Path {
            let speed = (j * qd).norm();
            let e = (speed - plan.hand_speed).abs() / plan.hand_speed;
            self.r.speed_error = self.r.speed_error.max(e);
            if e > tol::SPEED {
                let detail = format!("{speed:.6} m/s vs {:.6} m/s", plan.hand_speed);
                return Err(fail("hand speed not constant", plan, k, detail));
            }
        }
        let tau = self.torque.at(&q, &qd, &qdd)?;
        for i in 0..3 {
            let e = (tau[i] - plan.tau[k][i]).abs();
            self.r.tau_error = self.r.tau_error.max(e);
            if e > tol::TAU {
                let detail = format!(
                    "joint {}: plan {:.6} vs MuJoCo {:.6} N m",
                    i + 1,
                    plan.tau[k][i],
                    tau[i]
                );
                return Err(fail(
                    "planned torque differs from inverse dynamics",
                    plan,
                    k,
                    detail,
                ));
            }
            self.limits_at(k, i, tau[i], qd[i])?;
        }
        Ok(())
    }

    /// Joint i's torque (N m) and speed (rad/s) at sample k against the limits judged.
    fn limits_at(&mut self, k: usize, i: usize, tau: f64, qd: f64) -> Result<()> {
        let (lim, vlim) = (self.lim[i], self.vlim[i]);
        self.r.torque_ratio[i] = self.r.torque_ratio[i].max(tau.abs() / lim);
        self.r.velocity_ratio[i] = self.r.velocity_ratio[i].max(qd.abs() / vlim);
        if tau.abs() > lim * (1.0 + 1e-9) {
            let detail = format!("joint {}: |tau| = {:.6} > {:.6} N m", i + 1, tau.abs(), lim);
            return Err(fail("torque limit", self.plan, k, detail));
        }
        if qd.abs() > vlim * (1.0 + 1e-9) {
            let detail = format!(
                "joint {}: |qd| = {:.4} > {:.4} rad/s",
                i + 1,
                qd.abs(),
                vlim
            );
            return Err(fail("velocity limit", self.plan, k, detail));
        }
        Ok(())
    }

    /// One interval k -> k+1: the trapezoid rule on q, then the ramp's or the path's own
    /// checks.
    fn interval(&mut self, k: usize) -> Result<()> {
        let plan = self.plan;
        let dt = plan.dt;
        let (q0, q1) = (v3(&plan.q[k]), v3(&plan.q[k + 1]));
        let (qd0, qd1) = (v3(&plan.qd[k]), v3(&plan.qd[k + 1]));
        let jumps: Vec<f64> = self
            .path
            .curvature_jumps()
            .into_iter()
            .filter(|&sj| sj > plan.s[k] && sj < plan.s[k + 1])
            .collect();
        // trapezoid rule on q
        let e_q = ((q1 - q0) / dt - 0.5 * (qd0 + qd1)).amax();
        let limit = if jumps.is_empty() {
            tol::Q_FD
        } else {
            tol::Q_FD_JUMP
        };
        if jumps.is_empty() {
            self.r.q_fd_error = self.r.q_fd_error.max(e_q);
        } else {
            self.r.q_fd_error_at_jumps = self.r.q_fd_error_at_jumps.max(e_q);
        }
        if e_q > limit {
            let hint = short_arc_hint(&self.path, plan, k);
            let detail = format!("trapezoid residual {e_q:.3e} rad/s{hint}");
            return Err(fail("qd inconsistent with q", plan, k, detail));
        }
        let both_path = plan.phase[k] == Phase::Path && plan.phase[k + 1] == Phase::Path;
        if both_path {
            self.path_interval(k, &jumps)
        } else {
            self.ramp_interval(k)
        }
    }

    /// A ramp interval: qdd against qd (first order: no end-of-interval acceleration to average
    /// with), the hand speed against the recorded trapezoid, the torque at its end with Ra held
    /// under the ramp's hand acceleration (straight extensions: rdd = f' sdd).
    fn ramp_interval(&mut self, k: usize) -> Result<()> {
        let (plan, arm, dt) = (self.plan, self.arm, self.plan.dt);
        let (q0, q1) = (v3(&plan.q[k]), v3(&plan.q[k + 1]));
        let (qd0, qd1) = (v3(&plan.qd[k]), v3(&plan.qd[k + 1]));
        let e = ((qd1 - qd0) / dt - v3(&plan.qdd[k])).amax() / self.qdd_max;
        self.r.ramp_qd_fd_error = self.r.ramp_qd_fd_error.max(e);
        if e > tol::RAMP_QD_FD {
            let detail = format!("relative residual {e:.3e}");
            return Err(fail("qdd inconsistent with qd on a ramp", plan, k, detail));
        }
        let Some(sdd) = ramp_sdd(plan, k) else {
            return Ok(());
        };
        // the hand speed |J qd| changes by sdd dt over a ramp interval
        let (v0, v1) = (
            (arm.jacobian(&q0) * qd0).norm(),
            (arm.jacobian(&q1) * qd1).norm(),
        );
        if !within(v1 - v0 - sdd * dt, 1e-9) {
            let detail = format!(
                "{v0:.6} -> {v1:.6} m/s in one sample, the recorded ramp acceleration {sdd} m/s^2"
            );
            return Err(fail("hand speed off the ramp's trapezoid", plan, k, detail));
        }
        let rdd = self.path.point_left(plan.s[k + 1]).f1 * sdd;
        let qdd_end = end_qdd(arm, plan, k, &rdd)?;
        self.interval_torques(k, &[(q1, qd1, qdd_end, 1.0)])
    }

    /// A path interval: qdd against qd by the mean qdd over it (piecewise where the curvature
    /// jumps inside it), the torque at its end with Ra held and on both sides of every jump.
    fn path_interval(&mut self, k: usize, jumps: &[f64]) -> Result<()> {
        let (plan, arm, dt) = (self.plan, self.arm, self.plan.dt);
        let (q0, q1) = (v3(&plan.q[k]), v3(&plan.q[k + 1]));
        let (qd0, qd1) = (v3(&plan.qd[k]), v3(&plan.qd[k + 1]));
        let (sd, ra) = (plan.hand_speed, plan.ra[k]);
        let end_rdd = self.path.point_left(plan.s[k + 1]).f2 * sd * sd;
        let qdd_end = end_qdd(arm, plan, k, &end_rdd)?;
        let mut points = vec![(q1, qd1, qdd_end, 1.0)];
        let (mut mean, mut phi0, mut qdd0) = (Vec3::zeros(), 0.0, v3(&plan.qdd[k]));
        for &sj in jumps {
            let phi = (sj - plan.s[k]) / (plan.s[k + 1] - plan.s[k]);
            // state at the jump by Taylor expansion from the interval's start (qdd_k holds there)
            let h = phi * dt;
            let q = q0 + h * qd0 + 0.5 * h * h * v3(&plan.qdd[k]);
            let qd = qd0 + h * v3(&plan.qdd[k]);
            let solve = |rdd: Vec2| {
                redundant_qdd(arm, &q, &qd, &rdd, ra).ok_or_else(|| {
                    let detail = "[J; U] not invertible".into();
                    fail("singular configuration", plan, k, detail)
                })
            };
            let before = solve(self.path.point_left(sj).f2 * sd * sd)?;
            let after = solve(self.path.point(sj).f2 * sd * sd)?;
            mean += (phi - phi0) * 0.5 * (qdd0 + before);
            (phi0, qdd0) = (phi, after);
            points.push((q, qd, before, phi));
            points.push((q, qd, after, phi));
        }
        mean += (1.0 - phi0) * 0.5 * (qdd0 + qdd_end);
        let e = ((qd1 - qd0) / dt - mean).amax() / self.qdd_max;
        self.r.qd_fd_error = self.r.qd_fd_error.max(e);
        if e > tol::QD_FD {
            let hint = short_arc_hint(&self.path, plan, k);
            let detail = format!("relative residual {e:.3e}{hint}");
            return Err(fail("qdd inconsistent with qd", plan, k, detail));
        }
        self.interval_torques(k, &points)
    }

    /// The torques (MuJoCo's inverse dynamics plus Coulomb) at the given points inside interval
    /// k, each (q rad, qd rad/s, qdd rad/s^2, fraction of the interval), against the limits.
    fn interval_torques(&mut self, k: usize, points: &[(Vec3, Vec3, Vec3, f64)]) -> Result<()> {
        for &(q, qd, qdd, phi) in points {
            let tau = self.torque.at(&q, &qd, &qdd)?;
            // a joint this slow inside the interval may be reversing: both friction signs must fit
            let slow = |i: usize| phi < 1.0 && qd[i].abs() < tol::REVERSAL_SPEED;
            for i in 0..3 {
                // max over both signs of |x + c sign| = |x| + c, x the torque without Coulomb
                let c = self.arm.coulomb[i];
                let without = tau[i] - c * crate::arm::sign(qd[i]);
                let worst = if slow(i) {
                    without.abs() + c
                } else {
                    tau[i].abs()
                };
                let lim = self.lim[i];
                let ratio = &mut self.r.interval_torque_ratio[i];
                *ratio = ratio.max(worst / lim);
                if worst > lim + tol::INTERVAL {
                    let detail = format!(
                        "joint {} at {:.2} of the interval: |tau| = {:.6} > {:.6} N m",
                        i + 1,
                        phi,
                        worst,
                        lim
                    );
                    return Err(fail(
                        "torque limit inside the interval",
                        self.plan,
                        k,
                        detail,
                    ));
                }
            }
        }
        Ok(())
    }
}

/// qdd (3, rad/s^2) at the end of interval k (the state of sample k + 1) with interval k's Ra
/// held, under hand acceleration `rdd` (2, m/s^2) just before sample k + 1.
fn end_qdd(arm: &Arm, plan: &Plan, k: usize, rdd: &Vec2) -> Result<Vec3> {
    let (q1, qd1) = (v3(&plan.q[k + 1]), v3(&plan.qd[k + 1]));
    redundant_qdd(arm, &q1, &qd1, rdd, plan.ra[k]).ok_or_else(|| {
        fail(
            "singular configuration",
            plan,
            k + 1,
            "[J; U] not invertible".into(),
        )
    })
}

/// The hand's acceleration along the ramp over interval k, m/s^2 (+a_in on the ramp-in and
/// into the path, -a_out out of it); `None` while the arm holds at rest.
fn ramp_sdd(plan: &Plan, k: usize) -> Option<f64> {
    if at_rest(plan, k) && at_rest(plan, k + 1) {
        return None;
    }
    match (plan.phase[k], plan.phase[k + 1]) {
        (_, Phase::RampIn) | (Phase::RampIn, _) => Some(plan.ramp_acceleration[0]),
        (_, Phase::RampOut) => Some(-plan.ramp_acceleration[1]),
        _ => None,
    }
}
