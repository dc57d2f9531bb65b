//! The simulation in the loop: MuJoCo physics at the model's timestep (0.1 ms), a host
//! controller every `host_period` (zero-order hold between) sending each joint a "perfect
//! following" speed command (and optionally the plan's torque as feed-forward), and a servo per
//! joint in speed-input mode running at every physics step: velocity PI loop on its own speed
//! estimate, torque following the current loop with a first-order lag, saturation at the
//! motor's peak torque. The encoder quantises the angles; the host's observer estimates qd and
//! qdd from them.

use super::config::HarnessConfig;
use super::observer::{quantise, Tracker2, Tracker3};
use crate::arm::{Arm, Vec3};
use crate::error::{Error, Result};
use crate::mujoco::{Data, Model};

/// What the host follows: samples every `dt` of q, qd, qdd and the planned torque.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Sample period, s (equal to the host period).
    pub dt: f64,
    /// Joint angles, rad.
    pub q: Vec<Vec3>,
    /// Joint velocities, rad/s.
    pub qd: Vec<Vec3>,
    /// Joint accelerations, rad/s^2.
    pub qdd: Vec<Vec3>,
    /// Planned torques, N m.
    pub tau: Vec<Vec3>,
}

impl Reference {
    /// Equal, non-zero lengths of q, qd, qdd and tau, and a model of 3 joints and 3 motors.
    fn check_lengths(&self, model: &Model) -> Result<()> {
        let n = self.q.len();
        let checks = [
            ("model nq", 3, model.nq()),
            ("model nv", 3, model.nv()),
            ("model nu (actuators)", 3, model.nu()),
            ("reference qd", n, self.qd.len()),
            ("reference qdd", n, self.qdd.len()),
            ("reference tau", n, self.tau.len()),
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
        // rows of a validated plan for this arm (3 values each)
        let v = |a: &[Vec<f64>]| a.iter().map(|x| Vec3::new(x[0], x[1], x[2])).collect();
        Reference {
            dt: plan.dt,
            q: v(&plan.q),
            qd: v(&plan.qd),
            qdd: v(&plan.qdd),
            tau: v(&plan.tau),
        }
    }
}

/// Per host tick, what the controller saw and what the arm did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Record {
    /// Tick times, s.
    pub t: Vec<f64>,
    /// True joint angles, rad.
    pub q: Vec<Vec3>,
    /// True joint velocities, rad/s.
    pub qd: Vec<Vec3>,
    /// Observer's speed estimate from the quantised angles, rad/s.
    pub qd_est: Vec<Vec3>,
    /// Observer's acceleration estimate, rad/s^2.
    pub qdd_est: Vec<Vec3>,
    /// Mean motor torque over the tick that starts here (what the arm received while the
    /// tick's command was held), N m.
    pub tau: Vec<Vec3>,
    /// Peak |motor torque| within the tick (over its physics steps), N m.
    pub tau_peak: Vec<Vec3>,
}

/// The outcome of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The per-tick record.
    pub record: Record,
    /// Peak |motor torque| over the whole run per joint, N m.
    pub peak_torque: [f64; 3],
    /// Time of each peak, s.
    pub peak_time: [f64; 3],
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
    /// The three joints' servo settings from the harness settings, the arm's motor peaks and
    /// the physics step h (s).
    fn per_joint(config: &HarnessConfig, arm: &Arm, h: f64) -> [Loop; 3] {
        // 1 - exp(-h / lag): the share of the gap a first-order lag closes in one step
        let lag = if config.current_lag > 0.0 {
            1.0 - (-h / config.current_lag).exp()
        } else {
            1.0
        };
        [0, 1, 2].map(|j| Loop {
            kp: config.velocity_kp[j],
            ki: config.velocity_ki[j],
            peak: arm.peak_torque[j],
            lag,
            h,
            counts: config.encoder_counts,
        })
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

/// Runs `reference` on the model with the harness `config`. The arm starts at rest at the
/// reference's first pose.
pub fn run(
    model: &Model,
    arm: &Arm,
    config: &HarnessConfig,
    reference: &Reference,
) -> Result<Outcome> {
    config.validate()?;
    let h = model.timestep();
    let per_tick = steps_per_tick(model, config, reference)?;
    reference.check_lengths(model)?;
    let n = reference.q.len();
    let q0 = reference.q.first().copied().unwrap_or_else(Vec3::zeros);
    let mut data = Data::new(model);
    data.qpos_mut().copy_from_slice(q0.as_slice());
    data.qvel_mut().fill(0.0);
    data.forward()?;
    let loops = Loop::per_joint(config, arm, h);
    let mut servos = [0, 1, 2].map(|j| Servo {
        speed: Tracker2::new(config.servo_speed_bandwidth, q0[j]),
        integral: 0.0,
        torque: 0.0,
    });
    let mut observers = [0, 1, 2].map(|j| Tracker3::new(config.observer_bandwidth, q0[j]));
    let mut rec = Record::default();
    let (mut peak, mut peak_time) = ([0.0f64; 3], [0.0f64; 3]);
    for k in 0..n {
        let q_meas = Vec3::from_fn(|j, _| quantise(data.qpos()[j], config.encoder_counts));
        if k > 0 {
            for (j, o) in observers.iter_mut().enumerate() {
                o.update(q_meas[j], config.host_period);
            }
        }
        rec.t.push(k as f64 * config.host_period);
        rec.q.push(Vec3::from_column_slice(data.qpos()));
        rec.qd.push(Vec3::from_column_slice(data.qvel()));
        rec.qd_est.push(Vec3::from_fn(|j, _| observers[j].v));
        rec.qdd_est.push(Vec3::from_fn(|j, _| observers[j].a));
        // host: "perfect following" speed command, held for the tick
        let v_cmd = reference.qd[k] + config.position_gain * (reference.q[k] - q_meas);
        let ff = if config.feed_forward {
            reference.tau[k]
        } else {
            Vec3::zeros()
        };
        let (mut tick_peak, mut tick_sum) = (Vec3::zeros(), Vec3::zeros());
        for _ in 0..per_tick {
            for (j, s) in servos.iter_mut().enumerate() {
                let torque = s.update(&loops[j], data.qpos()[j], v_cmd[j], ff[j]);
                data.ctrl_mut()[j] = torque;
                tick_peak[j] = tick_peak[j].max(torque.abs());
                tick_sum[j] += torque;
            }
            data.step()?;
        }
        for j in 0..3 {
            if tick_peak[j] > peak[j] {
                peak[j] = tick_peak[j];
                peak_time[j] = k as f64 * config.host_period;
            }
        }
        rec.tau_peak.push(tick_peak);
        rec.tau.push(tick_sum / per_tick as f64);
    }
    Ok(Outcome {
        record: rec,
        peak_torque: peak,
        peak_time,
        steps: n * per_tick,
    })
}
