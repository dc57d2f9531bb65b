//! The simulation in the loop: MuJoCo physics at the model's timestep (0.1 ms), a host
//! controller every `host_period` (zero-order hold between) sending each joint a "perfect
//! following" speed command (and optionally the plan's torque as feed-forward), and a servo per
//! joint in speed-input mode running at every physics step: velocity PI loop on its own speed
//! estimate, torque following the current loop with a first-order lag, saturation at the
//! motor's peak torque. The encoder quantises the angles; the host's observer estimates qd and
//! qdd from them.

use super::arm::SimArm;
use super::config::HarnessConfig;
use super::observer::{quantise, Tracker2, Tracker3};
use crate::error::{Error, Result};
use crate::mujoco::{Data, Model};

/// What the host follows: samples every `dt` of q, qd, qdd and the planned torque, each a row
/// of n joint values.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Sample period, s (equal to the host period).
    pub dt: f64,
    /// Joint angles (samples x n), rad.
    pub q: Vec<Vec<f64>>,
    /// Joint velocities (samples x n), rad/s.
    pub qd: Vec<Vec<f64>>,
    /// Joint accelerations (samples x n), rad/s^2.
    pub qdd: Vec<Vec<f64>>,
    /// Planned torques (samples x n), N m.
    pub tau: Vec<Vec<f64>>,
}

impl Reference {
    /// Equal, non-zero lengths of q, qd, qdd and tau, rows of `joints` values, and a model of
    /// that many joints and motors.
    fn check_lengths(&self, model: &Model, joints: usize) -> Result<()> {
        let n = self.q.len();
        let row = |rows: &[Vec<f64>]| {
            rows.iter()
                .map(Vec::len)
                .find(|&l| l != joints)
                .unwrap_or(joints)
        };
        let checks = [
            ("model nq", joints, model.nq()),
            ("model nv", joints, model.nv()),
            ("model nu (actuators)", joints, model.nu()),
            ("reference qd", n, self.qd.len()),
            ("reference qdd", n, self.qdd.len()),
            ("reference tau", n, self.tau.len()),
            ("reference q row", joints, row(&self.q)),
            ("reference qd row", joints, row(&self.qd)),
            ("reference qdd row", joints, row(&self.qdd)),
            ("reference tau row", joints, row(&self.tau)),
        ];
        if n == 0 {
            return Err(Error::Length {
                what: "reference q",
                expected: 1,
                got: 0,
            });
        }
        match checks.into_iter().find(|c| c.1 != c.2) {
            Some((what, expected, got)) => Err(Error::Length {
                what,
                expected,
                got,
            }),
            None => Ok(()),
        }
    }

    /// From a plan file's arrays.
    pub fn from_plan(plan: &crate::plan::Plan) -> Reference {
        Reference {
            dt: plan.dt,
            q: plan.q.clone(),
            qd: plan.qd.clone(),
            qdd: plan.qdd.clone(),
            tau: plan.tau.clone(),
        }
    }
}

/// Per host tick, what the controller saw and what the arm did; rows of n joint values.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Record {
    /// Tick times, s.
    pub t: Vec<f64>,
    /// True joint angles (ticks x n), rad.
    pub q: Vec<Vec<f64>>,
    /// True joint velocities (ticks x n), rad/s.
    pub qd: Vec<Vec<f64>>,
    /// Observer's speed estimate from the quantised angles (ticks x n), rad/s.
    pub qd_est: Vec<Vec<f64>>,
    /// Observer's acceleration estimate (ticks x n), rad/s^2.
    pub qdd_est: Vec<Vec<f64>>,
    /// Mean motor torque over the tick that starts here (what the arm received while the
    /// tick's command was held; ticks x n), N m.
    pub tau: Vec<Vec<f64>>,
    /// Peak |motor torque| within the tick (over its physics steps; ticks x n), N m.
    pub tau_peak: Vec<Vec<f64>>,
}

/// The outcome of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The per-tick record.
    pub record: Record,
    /// Peak |motor torque| over the whole run per joint (n), N m.
    pub peak_torque: Vec<f64>,
    /// Time of each peak (n), s.
    pub peak_time: Vec<f64>,
    /// Physics steps taken.
    pub steps: usize,
}

/// One joint's speed-mode servo: its own speed estimate, the PI integral, the torque applied.
#[derive(Debug, Clone, Copy)]
struct Servo {
    speed: Tracker2,
    integral: f64,
    torque: f64,
}

/// One joint's servo settings.
#[derive(Debug, Clone, Copy)]
struct Loop {
    /// Velocity-loop proportional gain, N m s/rad.
    kp: f64,
    /// Velocity-loop integral gain, N m/rad.
    ki: f64,
    /// Motor peak torque (saturation), N m.
    peak: f64,
    /// Current-loop factor per servo period: 1 - exp(-h / lag) (1: no lag).
    lag: f64,
    /// Servo period (the physics step), s.
    h: f64,
    /// Encoder counts per revolution (0: exact angles).
    counts: u64,
}

impl Loop {
    /// Every joint's servo settings from the harness settings (their gains filled in for the
    /// arm, [`HarnessConfig::for_arm`]), the arm's motor peaks and the physics step h (s).
    fn per_joint(config: &HarnessConfig, arm: &SimArm, h: f64) -> Result<Vec<Loop>> {
        // 1 - exp(-h / lag): the share of the gap a first-order lag closes in one step
        let lag = if config.current_lag > 0.0 {
            1.0 - (-h / config.current_lag).exp()
        } else {
            1.0
        };
        // the gains resolved for the arm: n values each (no silent zero gain)
        let missing = || Error::ServoGainsMissing {
            joints: arm.joints(),
        };
        let kp = config.velocity_kp.as_ref().ok_or_else(missing)?;
        let ki = config.velocity_ki.as_ref().ok_or_else(missing)?;
        Ok((0..arm.joints())
            .map(|j| Loop {
                kp: kp[j],
                ki: ki[j],
                peak: arm.peak_torque[j],
                lag,
                h,
                counts: config.encoder_counts,
            })
            .collect())
    }
}

impl Servo {
    /// One servo period: the speed estimate from the encoder's angle of `q` (rad), the velocity
    /// PI towards `v_cmd` (rad/s) plus the feed-forward `ff` (N m), saturated at the motor's
    /// peak, then the current loop's first-order lag; the torque applied, N m.
    fn update(&mut self, l: &Loop, q: f64, v_cmd: f64, ff: f64) -> f64 {
        self.speed.update(quantise(q, l.counts), l.h);
        // velocity PI on the servo's own speed estimate
        let e = v_cmd - self.speed.v;
        self.integral += l.ki * e * l.h;
        let demand = (ff + l.kp * e + self.integral).clamp(-l.peak, l.peak);
        // current loop: first-order lag towards the demand
        self.torque += l.lag * (demand - self.torque);
        self.torque
    }
}

/// Physics steps per host tick: the host period must be a whole number of physics steps and
/// equal the reference's sample period.
fn steps_per_tick(model: &Model, config: &HarnessConfig, reference: &Reference) -> Result<usize> {
    let h = model.timestep();
    let per_tick = (config.host_period / h).round() as usize;
    if per_tick == 0 || ((per_tick as f64) * h - config.host_period).abs() > 1e-9 {
        return Err(Error::Setting {
            name: "host_period",
            value: config.host_period,
            reason: "must be a whole number of physics steps",
        });
    }
    if (reference.dt - config.host_period).abs() > 1e-12 {
        return Err(Error::Setting {
            name: "plan dt",
            value: reference.dt,
            reason: "must equal the host period",
        });
    }
    Ok(per_tick)
}

/// What a host tick sees and sends: the measured angles (n, rad, quantised) and, held for the
/// tick, the speed command v_cmd = qd_ref + k (q_ref - q_meas) (n, rad/s) and the
/// feed-forward torque (n, N m).
fn host_tick(
    config: &HarnessConfig,
    reference: &Reference,
    k: usize,
    qpos: &[f64],
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q_meas: Vec<f64> = qpos
        .iter()
        .map(|&q| quantise(q, config.encoder_counts))
        .collect();
    // "perfect following": v_cmd = qd_ref + k (q_ref - q_meas)
    let v_cmd = (0..q_meas.len())
        .map(|j| reference.qd[k][j] + config.position_gain * (reference.q[k][j] - q_meas[j]))
        .collect();
    let ff = if config.feed_forward {
        reference.tau[k].clone()
    } else {
        vec![0.0; q_meas.len()]
    };
    (q_meas, v_cmd, ff)
}

/// Runs `reference` on the model with the harness `config` (its gains filled in for `arm`,
/// [`HarnessConfig::for_arm`]). The arm starts at rest at the reference's first pose.
pub fn run(
    model: &Model,
    arm: &SimArm,
    config: &HarnessConfig,
    reference: &Reference,
) -> Result<Outcome> {
    config.validate()?;
    let config = &config.for_arm(arm)?;
    let h = model.timestep();
    let per_tick = steps_per_tick(model, config, reference)?;
    let nj = arm.joints();
    reference.check_lengths(model, nj)?;
    let n = reference.q.len();
    let q0 = reference.q[0].clone();
    let mut data = Data::new(model);
    data.qpos_mut().copy_from_slice(&q0);
    data.qvel_mut().fill(0.0);
    data.forward()?;
    let loops = Loop::per_joint(config, arm, h)?;
    let mut servos: Vec<Servo> = q0
        .iter()
        .map(|&q| Servo {
            speed: Tracker2::new(config.servo_speed_bandwidth, q),
            integral: 0.0,
            torque: 0.0,
        })
        .collect();
    let mut observers: Vec<Tracker3> = q0
        .iter()
        .map(|&q| Tracker3::new(config.observer_bandwidth, q))
        .collect();
    let mut rec = Record::default();
    let (mut peak, mut peak_time) = (vec![0.0f64; nj], vec![0.0f64; nj]);
    for k in 0..n {
        let (q_meas, v_cmd, ff) = host_tick(config, reference, k, data.qpos());
        if k > 0 {
            for (o, q) in observers.iter_mut().zip(&q_meas) {
                o.update(*q, config.host_period);
            }
        }
        rec.t.push(k as f64 * config.host_period);
        rec.q.push(data.qpos().to_vec());
        rec.qd.push(data.qvel().to_vec());
        rec.qd_est.push(observers.iter().map(|o| o.v).collect());
        rec.qdd_est.push(observers.iter().map(|o| o.a).collect());
        let (mut tick_peak, mut tick_sum) = (vec![0.0; nj], vec![0.0; nj]);
        for _ in 0..per_tick {
            for (j, s) in servos.iter_mut().enumerate() {
                let torque = s.update(&loops[j], data.qpos()[j], v_cmd[j], ff[j]);
                data.ctrl_mut()[j] = torque;
                tick_peak[j] = f64::max(tick_peak[j], torque.abs());
                tick_sum[j] += torque;
            }
            data.step()?;
        }
        for j in 0..nj {
            if tick_peak[j] > peak[j] {
                peak[j] = tick_peak[j];
                peak_time[j] = k as f64 * config.host_period;
            }
        }
        rec.tau_peak.push(tick_peak);
        rec.tau
            .push(tick_sum.iter().map(|x| x / per_tick as f64).collect());
    }
    Ok(Outcome {
        record: rec,
        peak_torque: peak,
        peak_time,
        steps: n * per_tick,
    })
}
