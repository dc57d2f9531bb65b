//! Fig. 6 for an arm beyond Table I (a chain read from its model): the hand held still at the
//! start key's pose while a bang-bang redundant acceleration swings the elbow (pure
//! self-motion), and Rx, Rv, Ra estimated from the encoders compared with their references.
//! The references come from the chain's own kinematics and dynamics (`multibody`), not from
//! the planner.

use super::harness::{Outcome, Reference};
use super::observer::quantise;
use crate::error::Result;
use crate::multibody::robot::Robot;
use crate::multibody::task::Task;
use crate::multibody::V3;
use nalgebra::DVector;
use serde::Serialize;
use std::sync::Arc;

/// The fig6 references (either arm): Rx, Rv by integrating (10) with the hand still, Ra, and
/// q, qd, qdd by (4)-(6), sampled every dt.
#[derive(Debug, Clone, PartialEq)]
pub struct Fig6Reference {
    /// Rx_ref, rad.
    pub rx: Vec<f64>,
    /// Rv_ref, rad/s.
    pub rv: Vec<f64>,
    /// Ra_ref, rad/s^2.
    pub ra: Vec<f64>,
    /// The joint reference for the harness.
    pub joints: Reference,
}

impl Fig6Reference {
    /// No samples yet, at sample period dt (s).
    pub fn empty(dt: f64) -> Fig6Reference {
        Fig6Reference {
            rx: vec![],
            rv: vec![],
            ra: vec![],
            joints: Reference {
                dt,
                q: vec![],
                qd: vec![],
                qdd: vec![],
                tau: vec![],
            },
        }
    }

    /// One sample: the state (Rx rad, Rv rad/s, Ra rad/s^2) and the joints' q, qd, qdd, tau
    /// (n each; rad, rad/s, rad/s^2, N m).
    pub fn push(&mut self, state: [f64; 3], joints: [&[f64]; 4]) {
        let [rx, rv, ra] = state;
        self.rx.push(rx);
        self.rv.push(rv);
        self.ra.push(ra);
        let [q, qd, qdd, tau] = joints.map(<[f64]>::to_vec);
        self.joints.q.push(q);
        self.joints.qd.push(qd);
        self.joints.qdd.push(qdd);
        self.joints.tau.push(tau);
    }
}

/// One RK4 step of length dt (s) of (10) from x = (Rx, Rv) with Ra held: k1 the rate at x,
/// `f` the rate at any state.
pub fn rk4_step(
    x: [f64; 2],
    dt: f64,
    k1: [f64; 2],
    f: impl Fn([f64; 2]) -> Result<[f64; 2]>,
) -> Result<[f64; 2]> {
    let [rx, rv] = x;
    let k2 = f([rx + 0.5 * dt * k1[0], rv + 0.5 * dt * k1[1]])?;
    let k3 = f([rx + 0.5 * dt * k2[0], rv + 0.5 * dt * k2[1]])?;
    let k4 = f([rx + dt * k3[0], rv + dt * k3[1]])?;
    Ok([
        rx + dt / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
        rv + dt / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
    ])
}

/// Ra_ref (rad/s^2) at time t (s) of the bang-bang profile of `amplitude` (rad/s^2) and
/// `duration` (s) after `rest` (s): +A for T/4, -A for T/2, +A for T/4, 0 outside.
pub fn bang_bang(amplitude: f64, duration: f64, rest: f64, t: f64) -> f64 {
    let u = (t - rest) / duration;
    match u {
        u if !(0.0..1.0).contains(&u) => 0.0,
        u if !(0.25..0.75).contains(&u) => amplitude,
        _ => -amplitude,
    }
}

/// Settings of the self-motion scenario on a chain arm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SelfMotionConfig {
    /// Bang-bang Ra amplitude, rad/s^2: +A for T/4, -A for T/2, +A for T/4.
    pub amplitude: f64,
    /// Duration T of the bang-bang profile, s.
    pub duration: f64,
    /// Rest before and after, s.
    pub rest: f64,
}

impl Default for SelfMotionConfig {
    /// 2 rad/s^2 over 1 s: Rv peaks at A T / 4 = 0.5 rad/s, and Rx swings by Sigma . U times
    /// A T^2 / 16 = 0.125 rad (0.083 rad on the iiwa).
    fn default() -> Self {
        SelfMotionConfig {
            amplitude: 2.0,
            duration: 1.0,
            rest: 0.1,
        }
    }
}

/// The hand held where the start key puts it: the key's q, the hand's position (3, m) and the
/// task holding it (the key's orientation, as much of it as the task holds).
struct Held<'a> {
    robot: &'a Robot,
    task: Arc<dyn Task>,
    target: V3,
}

/// One state of pure self-motion: q, qd, qdd (n each) and the torque, and (Rx, Rv)'s rates.
struct SelfPoint {
    q: Vec<f64>,
    qd: DVector<f64>,
    qdd: DVector<f64>,
    tau: DVector<f64>,
    /// (Rx', Rv') by (10) with the hand still: (Sigma . U Rv, Udot . qd + Ra).
    rate: [f64; 2],
}

impl Held<'_> {
    /// The state at (rx, rv) with redundant acceleration ra, q solved from `near` (n, rad).
    fn point(&self, rx: f64, rv: f64, ra: f64, near: &[f64]) -> Result<SelfPoint> {
        let chain = &self.robot.chain;
        let solved = chain.inverse_kinematics(
            self.task.as_ref(),
            &self.robot.sigma,
            &self.target,
            rx,
            near,
        )?;
        let p = &solved.placement;
        let ns = crate::multibody::null_space::NullSpace::new(
            &chain.task_jacobian(self.task.as_ref(), p),
            &self.robot.sigma,
            &solved.q,
        )?;
        // the hand still: qd = U Rv, qdd = J+ (0 - Jdot qd) + U Ra
        let qd = &ns.u * rv;
        let jdot = chain.task_jacobian_dot(self.task.as_ref(), p, qd.as_slice());
        let qdd = -(&ns.jpinv * (&jdot * &qd)) + &ns.u * ra;
        let sigma = DVector::from_column_slice(&self.robot.sigma);
        let rate = [sigma.dot(&ns.u) * rv, ns.u_dot(&jdot).dot(&qd) + ra];
        let mut tau = chain.inverse_dynamics(&solved.q, qd.as_slice(), qdd.as_slice());
        for (i, t) in tau.iter_mut().enumerate() {
            // friction: c sign(qd) + b qd
            *t += self.robot.coulomb[i] * crate::arm::sign(qd[i]) + self.robot.viscous[i] * qd[i];
        }
        Ok(SelfPoint {
            q: solved.q,
            qd,
            qdd,
            tau,
            rate,
        })
    }
}

/// The task holding the hand at q (n, rad): its orientation there, as much as it holds.
fn task_at(robot: &Robot, q: &[f64]) -> (Arc<dyn Task>, V3) {
    let chain = &robot.chain;
    let hand = chain.hand_frame(&chain.placement(q));
    (robot.task.held_at(&hand.rot), hand.pos)
}

/// The references on a chain arm whose model has a start key: the hand held at the key's pose,
/// Rx from the key's, RK4 of (10) with Ra held per sample of dt (s), q by the inverse
/// kinematics warm-started from the last sample.
pub fn self_motion_reference(
    robot: &Robot,
    c: &SelfMotionConfig,
    dt: f64,
) -> Result<Fig6Reference> {
    let key = robot
        .start
        .clone()
        .ok_or_else(|| crate::error::Error::ModelField {
            field: "key start".into(),
            reason: "missing: the hand is held where the start key puts it".into(),
        })?;
    let (task, target) = task_at(robot, &key);
    let held = Held {
        robot,
        task,
        target,
    };
    let n = ((c.duration + 2.0 * c.rest) / dt).round() as usize;
    let (mut rx, mut rv, mut q) = (robot.rx(&key), 0.0, key);
    let mut out = Fig6Reference::empty(dt);
    for k in 0..=n {
        let ra = bang_bang(c.amplitude, c.duration, c.rest, k as f64 * dt);
        let p = held.point(rx, rv, ra, &q)?;
        out.push(
            [rx, rv, ra],
            [&p.q, p.qd.as_slice(), p.qdd.as_slice(), p.tau.as_slice()],
        );
        // RK4 of (10) over one sample with Ra held
        let f = |x: [f64; 2]| held.point(x[0], x[1], ra, &p.q).map(|s| s.rate);
        [rx, rv] = rk4_step([rx, rv], dt, p.rate, f)?;
        q = p.q;
    }
    Ok(out)
}

/// Estimates (Rx rad, Rv rad/s, Ra rad/s^2) per tick, as the paper's (7), (19), (20) on the
/// chain: Rx = Sigma . q, Rv = U . qd_est, Ra = U . qdd_est, U at the encoder's angles.
pub fn self_motion_estimates(robot: &Robot, out: &Outcome, counts: u64) -> Result<Vec<[f64; 3]>> {
    let rec = &out.record;
    (0..rec.t.len())
        .map(|k| {
            let q: Vec<f64> = rec.q[k].iter().map(|&x| quantise(x, counts)).collect();
            let u = robot.null_space_at(&q)?.u;
            let dot = |v: &[f64]| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
            Ok([robot.rx(&q), dot(&rec.qd_est[k]), dot(&rec.qdd_est[k])])
        })
        .collect()
}
