//! The paper's experiments as scenarios: fig8 runs a whole plan (ramps included); fig6 holds the
//! hand still while a bang-bang redundant acceleration drives pure self-motion (Section V-A),
//! and compares Rx, Rv, Ra estimated by (7), (19), (20) with their references.

use super::arm::SimArm;
use super::config::HarnessConfig;
use super::harness::{run, Outcome, Record, Reference};
use super::observer::quantise;
pub use super::self_motion::Fig6Reference;
use super::self_motion::{
    bang_bang, rk4_step, self_motion_estimates, self_motion_reference, SelfMotionConfig,
};
use crate::arm::{Arm, Elbow, Vec2, Vec3};
use crate::error::{Error, Result};
use crate::mujoco::Model;
use crate::multibody::robot::Robot;
use crate::path::HandPath;
use crate::plan::Phase;
use crate::plan::Plan;
use crate::redundancy::{null_vector, RedundantPoint, TaskPoint, SIGMA_HAND_ANGLE};
use serde::Serialize;

/// Joint speeds below which MuJoCo's friction stays under c (DESIGN.md), rad/s.
pub const CREEP_BAND: [f64; 3] = [2e-5, 2e-3, 7e-3];

/// Per-joint figures of a fig8 run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct JointSummary {
    /// Peak |tau| / tau_lim over the run.
    pub peak_torque_ratio: f64,
    /// Peak |tau| / (tau_lim (1 - margin)) - 1: overshoot above the planned bound.
    pub overshoot_above_planned: f64,
    /// When the peak happened, s.
    pub peak_time_s: f64,
    /// RMS of q - q_ref, rad.
    pub rms_tracking_error_rad: f64,
    /// Max |q - q_ref|, rad.
    pub max_tracking_error_rad: f64,
    /// Time the plan moves the joint while the arm's joint creeps below the friction band, s.
    pub time_in_creep_band_s: f64,
}

/// summary.json of a fig8 run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Fig8Summary {
    /// Plan's method and constant hand speed, m/s.
    pub method: String,
    /// Constant hand speed, m/s.
    pub hand_speed: f64,
    /// Planning margin.
    pub torque_margin: f64,
    /// Per joint.
    pub joints: Vec<JointSummary>,
    /// Max hand distance from the path (ramps on its extensions), mm.
    pub max_hand_deviation_mm: f64,
    /// RMS and max hand speed error over the path phase, % of the planned speed.
    pub hand_speed_error_rms_pct: f64,
    /// Max of the same, %.
    pub hand_speed_error_max_pct: f64,
    /// Every joint's peak |tau| within tau_lim.
    pub pass: bool,
    /// The first joint over its limit.
    pub failure: Option<OverLimit>,
    /// Physics steps simulated.
    pub steps: usize,
    /// The harness settings used.
    pub config: HarnessConfig,
}

/// A joint whose simulated torque left its limit: the harness gate's failure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OverLimit {
    /// The joint, counted from 1.
    pub joint: usize,
    /// When its |tau| peaked, s.
    pub time_s: f64,
    /// Its peak |tau|, N m.
    pub torque_nm: f64,
}

/// The gate: the first joint whose peak |tau| exceeds tau_lim.
fn first_over_limit(arm: &SimArm, out: &Outcome) -> Option<OverLimit> {
    (0..arm.joints())
        .find(|&j| out.peak_torque[j] > arm.torque_limit[j])
        .map(|j| OverLimit {
            joint: j + 1,
            time_s: out.peak_time[j],
            torque_nm: out.peak_torque[j],
        })
}

/// The simulated hand's distance from the path point the plan is at, per sample (m): |f(q) -
/// (r(s_k), 0)| in the work frame (on the ramps, on the path's straight extensions).
pub fn hand_deviation(arm: &SimArm, plan: &Plan, path: &HandPath, rec: &Record) -> Vec<f64> {
    (0..rec.t.len())
        .map(|k| {
            let r = path.point(plan.s[k]).f;
            (arm.hand(&rec.q[k]) - nalgebra::Vector3::new(r.x, r.y, 0.0)).norm()
        })
        .collect()
}

/// The creep band of joint j (0-based), rad/s: the Table I arm's [`CREEP_BAND`]; for other
/// arms 1e-3 of the joint's speed limit.
fn creep_band(arm: &SimArm, j: usize) -> f64 {
    match arm.planar_arm() {
        Some(_) => CREEP_BAND[j],
        None => 1e-3 * arm.velocity_limit[j],
    }
}

/// Runs a plan and measures it against its reference and the limits (the harness settings'
/// gains filled in for the arm, [`HarnessConfig::for_arm`], and echoed so).
pub fn fig8(
    model: &Model,
    arm: &SimArm,
    plan: &Plan,
    config: &HarnessConfig,
) -> Result<(Outcome, Fig8Summary)> {
    let config = &config.for_arm(arm)?;
    let reference = Reference::from_plan(plan);
    let out = run(model, arm, config, &reference)?;
    let path = HandPath::from_spec(plan.path.clone())?;
    let rec = &out.record;
    let n = rec.t.len();
    let mut joints = Vec::new();
    for j in 0..arm.joints() {
        let band = &creep_band(arm, j);
        let errs: Vec<f64> = (0..n)
            .map(|k| (rec.q[k][j] - reference.q[k][j]).abs())
            .collect();
        let creep = (0..n)
            .filter(|&k| reference.qd[k][j].abs() > *band && rec.qd[k][j].abs() < *band)
            .count() as f64
            * plan.dt;
        joints.push(JointSummary {
            peak_torque_ratio: out.peak_torque[j] / arm.torque_limit[j],
            overshoot_above_planned: out.peak_torque[j]
                / (arm.torque_limit[j] * (1.0 - plan.torque_margin))
                - 1.0,
            peak_time_s: out.peak_time[j],
            rms_tracking_error_rad: (errs.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt(),
            max_tracking_error_rad: errs.iter().copied().fold(0.0, f64::max),
            time_in_creep_band_s: creep,
        });
    }
    let deviation = hand_deviation(arm, plan, &path, rec)
        .into_iter()
        .fold(0.0, f64::max);
    let speed_err: Vec<f64> = (0..n)
        .filter(|&k| plan.phase[k] == Phase::Path)
        .map(|k| {
            (arm.hand_speed(&rec.q[k], &rec.qd[k]) - plan.hand_speed).abs() / plan.hand_speed
                * 100.0
        })
        .collect();
    let failure = first_over_limit(arm, &out);
    let summary = Fig8Summary {
        method: plan.method.clone(),
        hand_speed: plan.hand_speed,
        torque_margin: plan.torque_margin,
        joints,
        max_hand_deviation_mm: deviation * 1e3,
        hand_speed_error_rms_pct: (speed_err.iter().map(|e| e * e).sum::<f64>()
            / speed_err.len().max(1) as f64)
            .sqrt(),
        hand_speed_error_max_pct: speed_err.iter().copied().fold(0.0, f64::max),
        pass: failure.is_none(),
        failure,
        steps: out.steps,
        config: config.clone(),
    };
    Ok((out, summary))
}

/// Settings of the fig6 scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fig6Config {
    /// Hand point held still, m.
    pub point: [f64; 2],
    /// Initial redundant pose, rad.
    pub rx0: f64,
    /// Elbow branch.
    pub elbow: Elbow,
    /// Bang-bang Ra amplitude, rad/s^2: +A for T/4, -A for T/2, +A for T/4.
    pub amplitude: f64,
    /// Duration T of the bang-bang profile, s.
    pub duration: f64,
    /// Rest before and after, s.
    pub rest: f64,
}

impl Default for Fig6Config {
    fn default() -> Self {
        Fig6Config {
            point: [0.25, 0.0],
            rx0: 0.0,
            elbow: Elbow::Positive,
            amplitude: 20.0,
            duration: 0.4,
            rest: 0.1,
        }
    }
}

/// Builds the fig6 reference on the arm (RK4 of (10) with rd = rdd = 0, Ra held per sample).
pub fn fig6_reference(arm: &Arm, c: &Fig6Config, dt: f64) -> Result<Fig6Reference> {
    let sigma = Vec3::from(SIGMA_HAND_ANGLE);
    let task = TaskPoint {
        r: Vec2::new(c.point[0], c.point[1]),
        rd: Vec2::zeros(),
        rdd: Vec2::zeros(),
    };
    let n = ((c.duration + 2.0 * c.rest) / dt).round() as usize;
    let point = |rx: f64, rv: f64| RedundantPoint::new(arm, &sigma, &task, rx, rv, c.elbow);
    let (mut rx, mut rv) = (c.rx0, 0.0);
    let mut out = Fig6Reference::empty(dt);
    for k in 0..=n {
        let ra = bang_bang(c.amplitude, c.duration, c.rest, k as f64 * dt);
        let p = point(rx, rv)?;
        let (q, qdd, tau) = (p.config.q(), p.joint_acceleration(ra), p.torque(ra));
        out.push(
            [rx, rv, ra],
            [
                q.as_slice(),
                p.qd.as_slice(),
                qdd.as_slice(),
                tau.as_slice(),
            ],
        );
        // RK4 of (10) over one sample with Ra held
        let f = |x: [f64; 2]| point(x[0], x[1]).map(|p| p.state_derivative(ra));
        [rx, rv] = rk4_step([rx, rv], dt, f([rx, rv])?, f)?;
    }
    Ok(out)
}

/// The settings of a fig6 run, as its summary echoes them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Fig6Scenario {
    /// The Table I arm: the hand held at a point of the plane.
    Planar(Fig6Config),
    /// A chain arm: the hand held at its start key's pose.
    Chain(SelfMotionConfig),
}

/// summary of fig6: RMS error of each estimate relative to the range of its reference.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Fig6Summary {
    /// RMS(Rx_est - Rx_ref) / range(Rx_ref).
    pub rx_rms_rel: f64,
    /// Same for Rv.
    pub rv_rms_rel: f64,
    /// Same for Ra (the estimate may vibrate, as the paper's did).
    pub ra_rms_rel: f64,
    /// Peak |tau| / tau_lim per joint (n).
    pub peak_torque_ratio: Vec<f64>,
    /// Every joint's peak |tau| within tau_lim.
    pub pass: bool,
    /// The first joint over its limit.
    pub failure: Option<OverLimit>,
    /// Scenario settings.
    pub scenario: Fig6Scenario,
    /// Harness settings.
    pub config: HarnessConfig,
}

/// Estimates (Rx rad, Rv rad/s, Ra rad/s^2) per tick by (7), (19), (20) from the measured
/// angles (the true angles quantised as the encoder of `counts` per revolution reads them) and
/// the observer's qd, qdd.
pub fn fig6_estimates(arm: &Arm, out: &Outcome, counts: u64) -> Result<Vec<[f64; 3]>> {
    let sigma = Vec3::from(SIGMA_HAND_ANGLE);
    let rec = &out.record;
    (0..rec.t.len())
        .map(|k| {
            let q = Vec3::from_iterator(rec.q[k].iter().map(|&x| quantise(x, counts)));
            let u = null_vector(&arm.jacobian(&q), &sigma, &q)?;
            let (qd, qdd) = (
                Vec3::from_column_slice(&rec.qd_est[k]),
                Vec3::from_column_slice(&rec.qdd_est[k]),
            );
            Ok([sigma.dot(&q), u.dot(&qd), u.dot(&qdd)])
        })
        .collect()
}

/// A fig6 run: the reference, the harness's outcome, the estimated (Rx rad, Rv rad/s, Ra
/// rad/s^2) per sample and the summary.
pub type Fig6Run = (Fig6Reference, Outcome, Vec<[f64; 3]>, Fig6Summary);

impl Fig6Scenario {
    /// The scenario fig6 runs on `arm`: on the Table I arm the hand held at `point` (x, y, m),
    /// on a chain arm at its start key's pose; the default bang-bang Ra on both.
    pub fn for_arm(arm: &SimArm, point: [f64; 2]) -> Fig6Scenario {
        match arm.planar_arm() {
            Some(_) => Fig6Scenario::Planar(Fig6Config {
                point,
                ..Fig6Config::default()
            }),
            None => Fig6Scenario::Chain(SelfMotionConfig::default()),
        }
    }
}

/// Runs fig6 on the model's arm and summarises it: the Table I arm's by its closed forms (the
/// hand held at the scenario's point), a chain arm's by its chain (the hand held at its start
/// key's pose). A Table I scenario on another arm is refused.
pub fn fig6(model: &Model, scenario: &Fig6Scenario, config: &HarnessConfig) -> Result<Fig6Run> {
    // the model's own servo gains, if it declares them
    let sim_arm = SimArm::from_model(model, None)?;
    let config = &config.for_arm(&sim_arm)?;
    let (dt, counts) = (config.host_period, config.encoder_counts);
    let (reference, out, est) = match (scenario, sim_arm.planar_arm()) {
        (Fig6Scenario::Planar(s), Some(arm)) => {
            let reference = fig6_reference(arm, s, dt)?;
            let out = run(model, &sim_arm, config, &reference.joints)?;
            let est = fig6_estimates(arm, &out, counts)?;
            (reference, out, est)
        }
        (Fig6Scenario::Chain(s), _) => {
            let robot = Robot::from_model(model)?;
            let reference = self_motion_reference(&robot, s, dt)?;
            let out = run(model, &sim_arm, config, &reference.joints)?;
            let est = self_motion_estimates(&robot, &out, counts)?;
            (reference, out, est)
        }
        (Fig6Scenario::Planar(_), None) => {
            return Err(Error::ModelField {
                field: "fig6 scenario".into(),
                reason: "a hand point held in the plane is the Table I arm's fig6".into(),
            })
        }
    };
    let summary = fig6_summary((&reference, &out, &est), &sim_arm, *scenario, config);
    Ok((reference, out, est, summary))
}

/// The summary of a fig6 run: each estimate's RMS error relative to its reference's range,
/// the peaks and the gate.
fn fig6_summary(
    (reference, out, est): (&Fig6Reference, &Outcome, &[[f64; 3]]),
    arm: &SimArm,
    scenario: Fig6Scenario,
    config: &HarnessConfig,
) -> Fig6Summary {
    let rel = |i: usize, r: &[f64]| {
        let range = r.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - r.iter().copied().fold(f64::INFINITY, f64::min);
        let rms = (r
            .iter()
            .zip(est)
            .map(|(a, e)| (e[i] - a).powi(2))
            .sum::<f64>()
            / r.len() as f64)
            .sqrt();
        rms / range.max(1e-12)
    };
    let peak_torque_ratio = (0..arm.joints())
        .map(|j| out.peak_torque[j] / arm.torque_limit[j])
        .collect();
    let failure = first_over_limit(arm, out);
    Fig6Summary {
        rx_rms_rel: rel(0, &reference.rx),
        rv_rms_rel: rel(1, &reference.rv),
        ra_rms_rel: rel(2, &reference.ra),
        peak_torque_ratio,
        pass: failure.is_none(),
        failure,
        scenario,
        config: config.clone(),
    }
}
