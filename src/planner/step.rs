//! One interval of the discrete motion: the state equation (10) integrated over dt with the
//! redundant acceleration Ra held, and the admissible Ra over that whole interval (13) and (14).
//!
//! A state (Rx, Rv) at sample k is a [`Node`]. [`Stepper::step`] finds the Ra nearest a wish
//! ([`Choice`]) that keeps |tau| <= tau_lim at the interval's start, at its end (Ra still held),
//! on both sides of every acceleration jump inside it, and |qd| <= qd_lim at its end.

use super::track::Track;
use crate::arm::{Arm, Elbow, Vec3};
use crate::redundancy::{state_rate, Bounds, Configuration, RedundantPoint, TaskPoint};

/// Planning limits: Table I's tau_lim scaled by (1 - margin), and qd_lim.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Torque limits used while planning, N m.
    pub torque: [f64; 3],
    /// Joint velocity limits, rad/s.
    pub velocity: [f64; 3],
}

impl Limits {
    /// tau_lim (1 - margin) and qd_lim of the arm.
    pub fn new(arm: &Arm, margin: f64) -> Limits {
        Limits {
            torque: arm.torque_limit.map(|t| t * (1.0 - margin)),
            velocity: arm.velocity_limit,
        }
    }
}

/// Redundant state (Rx rad, Rv rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Redundant pose, rad.
    pub rx: f64,
    /// Redundant velocity, rad/s.
    pub rv: f64,
}

/// A state at sample k that satisfies the velocity limits and has some admissible Ra.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Sample index.
    pub k: usize,
    /// The state.
    pub x: State,
    /// Kinematics and dynamics there, for the interval that starts at k.
    pub point: RedundantPoint,
}

/// How to pick Ra inside the admissible interval [F, G].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Choice {
    /// This value, clamped.
    Value(f64),
    /// F + f (G - F): 0 is the decelerative bound F, 1 the accelerative bound G.
    Fraction(f64),
    /// The minimum-torque-norm Ra of (18), clamped.
    MinTorque,
}

/// One interval taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// Ra held over the interval, rad/s^2.
    pub ra: f64,
    /// Admissible interval of Ra over the interval, rad/s^2.
    pub bounds: Bounds,
    /// The state reached at k + 1.
    pub next: Node,
}

/// Steps along a track on one elbow branch under given limits.
#[derive(Debug, Clone, Copy)]
pub struct Stepper<'a> {
    /// The arm.
    pub arm: &'a Arm,
    /// Sigma (1x3).
    pub sigma: Vec3,
    /// Planning limits.
    pub limits: Limits,
    /// Elbow branch of the inverse kinematics (4).
    pub elbow: Elbow,
    /// The sampled hand motion.
    pub track: &'a Track,
}

impl<'a> Stepper<'a> {
    fn config(&self, task: &TaskPoint, rx: f64) -> Option<Configuration> {
        Configuration::new(self.arm, &self.sigma, &task.r, rx, self.elbow).ok()
    }

    /// The node at sample k for state x, or `None` when x is outside the operational area
    /// (unreachable, singular, a velocity limit broken, or no Ra keeps the torques inside).
    pub fn node(&self, k: usize, x: State) -> Option<Node> {
        let task = self.track.samples.get(k)?.task;
        let config = self.config(&task, x.rx)?;
        let point = RedundantPoint::from_config(self.arm, &self.sigma, config, &task, x.rv);
        let ok_v = (0..3).all(|i| point.qd[i].abs() <= self.limits.velocity[i]);
        (ok_v && point.torque_bounds(&self.limits.torque).feasible()).then_some(Node {
            k,
            x,
            point,
        })
    }

    /// Heun integration of (10) over `fraction` of interval k from `from` with Ra held; the
    /// state there, or `None` when the motion leaves the workspace.
    fn integrate(
        &self,
        from: &Node,
        ra: f64,
        fraction: f64,
        task_end: &TaskPoint,
    ) -> Option<State> {
        let h = fraction * self.track.dt;
        let k1 = from.point.state_derivative(ra);
        let pred = State {
            rx: from.x.rx + h * k1[0],
            rv: from.x.rv + h * k1[1],
        };
        let config = self.config(task_end, pred.rx)?;
        let k2 = state_rate(self.arm, &self.sigma, &config, &task_end.rd, pred.rv, ra);
        Some(State {
            rx: from.x.rx + 0.5 * h * (k1[0] + k2[0]),
            rv: from.x.rv + 0.5 * h * (k1[1] + k2[1]),
        })
    }

    /// Ra bounds from the torque limits at a point inside the interval, both sides of a jump.
    fn jump_bounds(&self, from: &Node, ra: f64) -> Option<Bounds> {
        let sample = &self.track.samples[from.k];
        let mut b = Bounds::unbounded();
        for jump in &sample.jumps {
            let x = self.integrate(from, ra, jump.fraction, &jump.task)?;
            let config = self.config(&jump.task, x.rx)?;
            let after =
                RedundantPoint::from_config(self.arm, &self.sigma, config, &jump.task, x.rv);
            let before = after.with_hand_acceleration(jump.rdd_before);
            b = b
                .intersect(&after.torque_bounds(&self.limits.torque))
                .intersect(&before.torque_bounds(&self.limits.torque));
        }
        Some(b)
    }

    /// Takes interval k from `from` with the Ra chosen by `choice` inside the admissible
    /// interval; `None` when no Ra keeps the limits over the interval.
    pub fn step(&self, from: &Node, choice: Choice) -> Option<Step> {
        let next_sample = self.track.samples.get(from.k + 1)?;
        let lim = &self.limits;
        let b0 = from.point.torque_bounds(&lim.torque);
        let pick = |b: &Bounds| match choice {
            Choice::Value(v) => b.clamp(v),
            Choice::Fraction(f) => b.lo + f * b.width(),
            Choice::MinTorque => b.clamp(from.point.min_torque_norm_ra(&lim.torque)),
        };
        let mut ra = pick(&b0);
        let end_task = TaskPoint {
            rdd: next_sample.rdd_left,
            ..next_sample.task
        };
        for _ in 0..6 {
            let x1 = self.integrate(from, ra, 1.0, &end_task)?;
            let config = self.config(&end_task, x1.rx)?;
            let end = RedundantPoint::from_config(self.arm, &self.sigma, config, &end_task, x1.rv);
            // (14) at the end, linearised in Ra: Rv1 moves by dt per unit Ra
            let vb = config.velocity_bounds(&end_task.rd, &lim.velocity);
            let dt = self.track.dt;
            let v_as_ra = Bounds::new(ra + (vb.lo - x1.rv) / dt, ra + (vb.hi - x1.rv) / dt);
            let b = b0
                .intersect(&end.torque_bounds(&lim.torque))
                .intersect(&self.jump_bounds(from, ra)?)
                .intersect(&v_as_ra);
            if !b.feasible() {
                return None;
            }
            let want = pick(&b);
            let tol = 1e-9 * (1.0 + want.abs());
            if (want - ra).abs() <= tol && vb.lo <= x1.rv && x1.rv <= vb.hi {
                let point = end.with_hand_acceleration(next_sample.task.rdd);
                let next = Node {
                    k: from.k + 1,
                    x: x1,
                    point,
                };
                return Some(Step {
                    ra,
                    bounds: b,
                    next,
                });
            }
            ra = want;
        }
        None
    }

    /// The node at sample k from which `policy` steps exactly to `to` (at k + 1): the backward
    /// step used to grow paths towards s0 from a terminal edge state. Fixed-point iteration.
    pub fn step_back(&self, to: &Node, choice: Choice) -> Option<(Node, Step)> {
        let k = to.k.checked_sub(1)?;
        let dt = self.track.dt;
        let r = to.point.state_derivative(0.0);
        let mut x = State {
            rx: to.x.rx - dt * r[0],
            rv: to.x.rv - dt * r[1],
        };
        for _ in 0..8 {
            let node = self.node(k, x)?;
            let step = self.step(&node, choice)?;
            let (ex, ev) = (to.x.rx - step.next.x.rx, to.x.rv - step.next.x.rv);
            if ex.abs() < 1e-12 && ev.abs() < 1e-10 {
                return Some((node, step));
            }
            x = State {
                rx: x.rx + ex,
                rv: x.rv + ev,
            };
        }
        None
    }
}
