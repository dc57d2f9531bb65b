//! One interval of the discrete motion: the state equation (10) integrated over dt with the
//! redundant acceleration Ra held, and the admissible Ra over that whole interval (13) and (14).
//!
//! A state (Rx, Rv) at sample k is a [`Node`]. [`Stepper::step`] finds the Ra nearest a wish
//! ([`Choice`]) that keeps |tau| <= tau_lim at the interval's start, at its end (Ra still held),
//! on both sides of every acceleration jump inside it, and |qd| <= qd_lim at its end.

use super::model::{ArmModel, FamilyOf, LimitsOf, ModelConfig, ModelPoint, VectorOf};
use super::track::Track;
use crate::arm::Elbow;
use crate::error::stop::Binding;
use crate::redundancy::{Bounds, RedundantPoint, TaskPoint};
use nalgebra::{Matrix2, Vector2};

/// Below this joint speed (rad/s) at an acceleration jump inside an interval, the joint may be
/// reversing there: its Coulomb friction is taken with both signs.
pub const AMBIGUOUS_SPEED: f64 = 0.02;

/// Planning limits: the arm's tau_lim scaled by (1 - margin), and qd_lim (n each).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits<L> {
    /// Torque limits used while planning, N m.
    pub torque: L,
    /// Joint velocity limits, rad/s.
    pub velocity: L,
}

/// tau_lim (1 - margin) and qd_lim of any arm.
pub fn limits_of<A: ArmModel>(arm: &A, margin: f64) -> Limits<LimitsOf<A::Point>> {
    Limits {
        torque: arm.scaled(&arm.torque_limit(), 1.0 - margin),
        velocity: arm.velocity_limit(),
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
pub struct Node<P = RedundantPoint> {
    /// Sample index.
    pub k: usize,
    /// The state.
    pub x: State,
    /// Kinematics and dynamics there, for the interval that starts at k.
    pub point: P,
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
    /// This value (a replayed plan), or no step when it lies outside the admissible interval
    /// by more than 1e-6 relative; within that it is clamped (replay drift).
    Exact(f64),
}

/// One interval taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step<P = RedundantPoint> {
    /// Ra held over the interval, rad/s^2.
    pub ra: f64,
    /// Admissible interval of Ra over the interval, rad/s^2.
    pub bounds: Bounds,
    /// The state reached at k + 1.
    pub next: Node<P>,
}

/// A backward step: the node it starts from and the step to the node it was asked for.
pub type BackStep<P> = (Node<P>, Step<P>);

/// Steps along a track on one elbow branch under given limits.
#[derive(Debug)]
pub struct Stepper<'a, A: ArmModel> {
    /// The arm.
    pub arm: &'a A,
    /// Sigma (n).
    pub sigma: VectorOf<A::Point>,
    /// Planning limits.
    pub limits: Limits<LimitsOf<A::Point>>,
    /// Elbow branch of the inverse kinematics (4).
    pub elbow: Elbow,
    /// The sampled hand motion.
    pub track: &'a Track,
}

impl<A: ArmModel> Clone for Stepper<'_, A> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<A: ArmModel> Copy for Stepper<'_, A> {}

impl<'a, A: ArmModel> Stepper<'a, A> {
    /// The same stepper (arm, Sigma, limits, branch) along another track.
    pub fn on<'t>(&self, track: &'t Track) -> Stepper<'t, A>
    where
        'a: 't,
    {
        Stepper { track, ..*self }
    }

    /// The configuration at arc length s (m) with the hand at task.r and Sigma . q = rx.
    pub fn config(&self, s: f64, task: &TaskPoint, rx: f64) -> Option<A::Config> {
        self.arm
            .configuration(&self.sigma, s, &task.r, rx, self.elbow)
            .ok()
    }

    /// The point of state (config's Rx, rv) under `task`.
    pub fn point(&self, config: A::Config, task: &TaskPoint, rv: f64) -> A::Point {
        self.arm.point(&self.sigma, config, task, rv)
    }

    /// The points of `config` under `task` at many Rv ([`Stepper::family_point`]).
    pub fn family(&self, config: A::Config, task: &TaskPoint) -> FamilyOf<A> {
        self.arm.family(config, task)
    }

    /// The point of state (the family's Rx, rv) under the family's hand motion.
    pub fn family_point(&self, family: &FamilyOf<A>, rv: f64) -> A::Point {
        self.arm.family_point(&self.sigma, family, rv)
    }

    /// (10) without the dynamics at `config`, hand velocity rd (m/s), Rv and Ra.
    pub fn state_rate(
        &self,
        config: &A::Config,
        rd: &crate::arm::Vec2,
        rv: f64,
        ra: f64,
    ) -> [f64; 2] {
        self.arm.state_rate(&self.sigma, config, rd, rv, ra)
    }

    /// Whether every |qd_i| of `point` keeps its limit.
    pub fn velocity_ok(&self, point: &A::Point) -> bool {
        let qd = point.qd();
        (0..self.arm.joints()).all(|i| qd[i].abs() <= self.limits.velocity[i])
    }

    /// The node at sample k for state x, or `None` when x is outside the operational area
    /// (unreachable, singular, a velocity limit broken, or no Ra keeps the torques inside).
    pub fn node(&self, k: usize, x: State) -> Option<Node<A::Point>> {
        let sample = self.track.samples.get(k)?;
        let task = sample.task;
        let config = self.config(sample.s, &task, x.rx)?;
        let point = self.point(config, &task, x.rv);
        let ok_v = self.velocity_ok(&point);
        (ok_v && point.torque_bounds(&self.limits.torque).feasible()).then_some(Node {
            k,
            x,
            point,
        })
    }

    /// The configurations at the Heun predictor's Rx over interval k from `from`: at its end
    /// and at each acceleration jump inside it; `None` when one is outside the workspace or k
    /// is the last sample. The predictor's Rx does not depend on Ra (the first row of (10)),
    /// so the trials of one step share them, and so do the steps from one node at several Ra
    /// ([`Stepper::step_with`], [`Stepper::interval_torque_bounds_with`]).
    pub fn predicted(&self, from: &Node<A::Point>) -> Option<Predicted<A::Config>> {
        self.predicted_at(from, from.point.torque_bounds(&self.limits.torque))
    }

    /// [`Stepper::predicted`] given the torque bounds (13) at `from` (they are kept with it).
    fn predicted_at(&self, from: &Node<A::Point>, b0: Bounds) -> Option<Predicted<A::Config>> {
        let next_sample = self.track.samples.get(from.k + 1)?;
        // the hand's motion at the interval's end, its acceleration the left limit
        let end_task = TaskPoint {
            rdd: next_sample.rdd_left,
            ..next_sample.task
        };
        let at = |fraction: f64, task: &TaskPoint| {
            let h = fraction * self.track.dt;
            // Rx + h Rxdot, Rxdot = Sigma U Rv + Sigma J+ rd whatever Ra
            let rx = from.x.rx + h * from.point.state_derivative(0.0)[0];
            self.config_near(self.s_at(from.k, fraction), task, rx, from.point.config())
        };
        let jumps = self.track.samples[from.k].jumps.iter();
        Some(Predicted {
            b0,
            end: at(1.0, &end_task)?,
            end_task,
            s1: next_sample.s,
            jumps: jumps
                .map(|j| at(j.fraction, &j.task))
                .collect::<Option<_>>()?,
        })
    }

    /// Heun integration of (10) over `fraction` of interval k from `from` with Ra held, given
    /// the configuration at the predictor's Rx there ([`Stepper::predicted`]); the state
    /// there.
    fn integrate(
        &self,
        from: &Node<A::Point>,
        ra: f64,
        fraction: f64,
        task_end: &TaskPoint,
        predicted: &A::Config,
    ) -> State {
        let h = fraction * self.track.dt;
        let k1 = from.point.state_derivative(ra);
        // the predictor's Rv (its Rx is the configuration's)
        let rv = from.x.rv + h * k1[1];
        let k2 = self.state_rate(predicted, &task_end.rd, rv, ra);
        State {
            rx: from.x.rx + 0.5 * h * (k1[0] + k2[0]),
            rv: from.x.rv + 0.5 * h * (k1[1] + k2[1]),
        }
    }

    /// The configuration at arc length s (m) with the hand at task.r and Sigma . q = rx, given
    /// `near`, one a step away (along the path or in Rx).
    fn config_near(
        &self,
        s: f64,
        task: &TaskPoint,
        rx: f64,
        near: &A::Config,
    ) -> Option<A::Config> {
        self.arm
            .configuration_near(&self.sigma, s, &task.r, rx, self.elbow, near)
            .ok()
    }

    /// Torque bounds (13) at a point inside an interval, where the state is interpolated: a
    /// joint slower than [`AMBIGUOUS_SPEED`] may be on either side of a reversal, so its Coulomb
    /// friction is taken with both signs.
    fn robust_bounds(&self, p: &A::Point) -> Bounds {
        let mut b = p.torque_bounds(&self.limits.torque);
        let qd = p.qd();
        for i in (0..self.arm.joints()).filter(|&i| qd[i].abs() < AMBIGUOUS_SPEED) {
            for sign in [-1.0, 1.0] {
                b = b.intersect(
                    &self
                        .arm
                        .with_coulomb_sign(p, i, sign)
                        .torque_bounds(&self.limits.torque),
                );
            }
        }
        b
    }

    /// The arc length a `fraction` of interval k along the track, m.
    fn s_at(&self, k: usize, fraction: f64) -> f64 {
        let samples = &self.track.samples;
        let s0 = samples[k].s;
        let s1 = samples.get(k + 1).map_or(s0, |n| n.s);
        s0 + fraction * (s1 - s0)
    }

    /// Ra bounds from the torque limits at a point inside the interval, both sides of a jump.
    fn jump_bounds(
        &self,
        from: &Node<A::Point>,
        ra: f64,
        predicted: &Predicted<A::Config>,
    ) -> Option<Bounds> {
        let sample = &self.track.samples[from.k];
        let mut b = Bounds::unbounded();
        for (jump, near) in sample.jumps.iter().zip(&predicted.jumps) {
            let x = self.integrate(from, ra, jump.fraction, &jump.task, near);
            let s = self.s_at(from.k, jump.fraction);
            let config = self.config_near(s, &jump.task, x.rx, near)?;
            let after = self.point(config, &jump.task, x.rv);
            let before = after.with_hand_acceleration(jump.rdd_before);
            b = b
                .intersect(&self.robust_bounds(&after))
                .intersect(&self.robust_bounds(&before));
        }
        Some(b)
    }

    /// Everything about interval k from `from` with Ra held at `ra`: the admissible interval
    /// over it (torque at start, end and jumps; velocity at the end, linearised in Ra), the end
    /// state and point, and whether the end state keeps the velocity limits.
    fn trial(
        &self,
        from: &Node<A::Point>,
        ra: f64,
        predicted: &Predicted<A::Config>,
    ) -> Option<Trial<A::Point>> {
        let (b0, end_task) = (&predicted.b0, predicted.end_task);
        let lim = &self.limits;
        let x1 = self.integrate(from, ra, 1.0, &end_task, &predicted.end);
        let config = self.config_near(predicted.s1, &end_task, x1.rx, &predicted.end)?;
        let end = self.point(config, &end_task, x1.rv);
        // (14) at the end, linearised in Ra: Rv1 moves by dt per unit Ra
        let vb = config.velocity_bounds(&end_task.rd, &lim.velocity);
        let dt = self.track.dt;
        let v_as_ra = Bounds::new(ra + (vb.lo - x1.rv) / dt, ra + (vb.hi - x1.rv) / dt);
        let torque = b0
            .intersect(&end.torque_bounds(&lim.torque))
            .intersect(&self.jump_bounds(from, ra, predicted)?);
        Some(Trial {
            bounds: torque.intersect(&v_as_ra),
            torque,
            x1,
            end,
            v_ok: vb.lo <= x1.rv && x1.rv <= vb.hi,
        })
    }

    /// The Ra keeping the torque limits over interval k from `from` with Ra = `ra` held (at
    /// the start, the end and both sides of every jump), rad/s^2, and the state reached at
    /// k + 1; `None` when the motion leaves the workspace or k is the last sample.
    pub fn interval_torque_bounds(
        &self,
        from: &Node<A::Point>,
        ra: f64,
    ) -> Option<(Bounds, State)> {
        self.interval_torque_bounds_with(from, ra, &self.predicted(from)?)
    }

    /// [`Stepper::interval_torque_bounds`] given the interval's [`Stepper::predicted`]
    /// configurations from `from`.
    pub fn interval_torque_bounds_with(
        &self,
        from: &Node<A::Point>,
        ra: f64,
        predicted: &Predicted<A::Config>,
    ) -> Option<(Bounds, State)> {
        let t = self.trial(from, ra, predicted)?;
        Some((t.torque, t.x1))
    }

    /// Takes interval k from `from` with the Ra chosen by `choice` inside the admissible
    /// interval; `None` when no Ra keeps the limits over the interval. The admissible interval
    /// depends (weakly) on Ra through the end state, so Ra = pick(bounds(Ra)) is solved by the
    /// secant method.
    pub fn step(&self, from: &Node<A::Point>, choice: Choice) -> Option<Step<A::Point>> {
        let b0 = from.point.torque_bounds(&self.limits.torque);
        // no Ra admissible at the start: nothing to predict
        if !b0.feasible() {
            return None;
        }
        self.step_with(from, choice, &self.predicted_at(from, b0)?)
    }

    /// [`Stepper::step`] given the interval's [`Stepper::predicted`] configurations from
    /// `from` (the steps from one node at several Ra share them).
    pub fn step_with(
        &self,
        from: &Node<A::Point>,
        choice: Choice,
        predicted: &Predicted<A::Config>,
    ) -> Option<Step<A::Point>> {
        let lim = &self.limits;
        let b0 = predicted.b0;
        if !b0.feasible() {
            return None;
        }
        let pick = |b: &Bounds| match choice {
            Choice::Value(v) => b.clamp(v),
            Choice::Fraction(f) => b.lo + f * b.width(),
            Choice::MinTorque => b.clamp(from.point.min_torque_norm_ra(&lim.torque)),
            Choice::Exact(v) => b.clamp(v),
        };
        let exact_tol = |v: f64| 1e-6 * (1.0 + v.abs());
        let (mut r0, mut g0) = (pick(&b0), f64::NAN);
        let mut r1 = r0;
        for _ in 0..10 {
            let t = self.trial(from, r1, predicted)?;
            if !t.bounds.feasible()
                || matches!(choice, Choice::Exact(v) if v < t.bounds.lo - exact_tol(v) || v > t.bounds.hi + exact_tol(v))
            {
                return None;
            }
            let g1 = pick(&t.bounds) - r1;
            if g1.abs() <= 1e-9 * (1.0 + r1.abs()) && t.v_ok {
                let next_sample = &self.track.samples[from.k + 1];
                let point = t.end.with_hand_acceleration(next_sample.task.rdd);
                let next = Node {
                    k: from.k + 1,
                    x: t.x1,
                    point,
                };
                return Some(Step {
                    ra: r1,
                    bounds: t.bounds,
                    next,
                });
            }
            let slope = (g1 - g0) / (r1 - r0);
            // secant on g(ra) = pick(bounds(ra)) - ra; plain iteration when no slope yet
            let r2 = if g0.is_finite()
                && slope.is_finite()
                && (slope - 1.0).abs() > 1e-12
                && slope != 0.0
            {
                r1 - g1 / slope
            } else {
                r1 + g1
            };
            (r0, g0, r1) = (r1, g1, r2);
        }
        None
    }

    /// The node at sample k from which `choice` steps exactly to `to` (at k + 1): the backward
    /// step used to grow paths towards s0 from a terminal edge state. Newton's method on the
    /// one-step map with a finite-difference Jacobian.
    pub fn step_back(&self, to: &Node<A::Point>, choice: Choice) -> Option<BackStep<A::Point>> {
        self.step_back_with(to, choice, &mut None)
    }

    /// As [`Stepper::step_back`], reusing `jacobian` (the inverse 2x2 Jacobian of the one-step
    /// map, d x_k+1 / d x_k, from the last step that computed one) when Newton's method
    /// converges with it, and leaving there any one computed anew: along a path it changes
    /// little from one sample to the next, so most backward steps skip the two finite-difference
    /// evaluations.
    pub fn step_back_with(
        &self,
        to: &Node<A::Point>,
        choice: Choice,
        jacobian: &mut Option<Matrix2<f64>>,
    ) -> Option<BackStep<A::Point>> {
        let k = to.k.checked_sub(1)?;
        let dt = self.track.dt;
        // predictor x_k = x_k+1 - dt f(x_k+1, Ra), Ra as the choice would pick it at `to`
        let r = to.point.state_derivative(self.pick_at(to, choice));
        let guess = State {
            rx: to.x.rx - dt * r[0],
            rv: to.x.rv - dt * r[1],
        };
        if let Some(inv) = *jacobian {
            if let Some(found) = self.newton_back(k, to, choice, guess, inv, 4) {
                return Some(found);
            }
        }
        let (node, step) = self.back_trial(k, guess, choice)?;
        if back_converged(&step, to) {
            return Some((node, step));
        }
        // finite-difference Jacobian of the one-step map at the guess
        let (hx, hv) = (1e-7, 1e-6);
        let end_from = |x: State| self.back_trial(k, x, choice).map(|(_, s)| s.next.x);
        let ex = end_from(State {
            rx: guess.rx + hx,
            ..guess
        })?;
        let ev = end_from(State {
            rv: guess.rv + hv,
            ..guess
        })?;
        let e0 = step.next.x;
        let jac = Matrix2::new(
            (ex.rx - e0.rx) / hx,
            (ev.rx - e0.rx) / hv,
            (ex.rv - e0.rv) / hx,
            (ev.rv - e0.rv) / hv,
        );
        let inv = jac.try_inverse()?;
        *jacobian = Some(inv);
        self.newton_back(k, to, choice, newton_update(guess, &step, to, &inv), inv, 9)
    }

    /// The Ra `choice` picks at `node` within its start bounds (a predictor only).
    fn pick_at(&self, node: &Node<A::Point>, choice: Choice) -> f64 {
        let b = node.point.torque_bounds(&self.limits.torque);
        if !b.feasible() {
            return 0.0;
        }
        match choice {
            Choice::Value(v) | Choice::Exact(v) => b.clamp(v),
            Choice::Fraction(f) => b.lo + f * b.width(),
            Choice::MinTorque => b.clamp(node.point.min_torque_norm_ra(&self.limits.torque)),
        }
    }

    /// The node at k from state x and the step `choice` takes from it.
    fn back_trial(&self, k: usize, x: State, choice: Choice) -> Option<BackStep<A::Point>> {
        let node = self.node(k, x)?;
        let step = self.step(&node, choice)?;
        Some((node, step))
    }

    /// Newton iterations x <- x - J^-1 (step(x) - to) with a fixed inverse Jacobian.
    fn newton_back(
        &self,
        k: usize,
        to: &Node<A::Point>,
        choice: Choice,
        mut x: State,
        inv: Matrix2<f64>,
        iterations: usize,
    ) -> Option<BackStep<A::Point>> {
        for _ in 0..iterations {
            let (node, step) = self.back_trial(k, x, choice)?;
            if back_converged(&step, to) {
                return Some((node, step));
            }
            x = newton_update(x, &step, to, &inv);
        }
        None
    }
}

/// One Newton update x - J^-1 (step(x) - to) of a backward step's start state.
fn newton_update<P>(x: State, step: &Step<P>, to: &Node<P>, inv: &Matrix2<f64>) -> State {
    let d = inv * Vector2::new(step.next.x.rx - to.x.rx, step.next.x.rv - to.x.rv);
    State {
        rx: x.rx - d[0],
        rv: x.rv - d[1],
    }
}

/// Whether a backward step landed on `to`: |Rx| within 1e-12 rad, |Rv| within 1e-10 rad/s.
fn back_converged<P>(step: &Step<P>, to: &Node<P>) -> bool {
    (step.next.x.rx - to.x.rx).abs() < 1e-12 && (step.next.x.rv - to.x.rv).abs() < 1e-10
}

/// What the trials of one interval share ([`Stepper::predicted`]).
pub struct Predicted<C> {
    /// The torque bounds (13) on Ra at the interval's start.
    b0: Bounds,
    /// The hand's motion at the interval's end (its acceleration the left limit).
    end_task: TaskPoint,
    /// Arc length at the interval's end, m.
    s1: f64,
    /// The configuration at the end at the predictor's Rx.
    end: C,
    /// The configuration at each acceleration jump inside the interval at the predictor's Rx.
    jumps: Vec<C>,
}

/// One evaluation of an interval at a trial Ra.
struct Trial<P> {
    bounds: Bounds,
    torque: Bounds,
    x1: State,
    end: P,
    v_ok: bool,
}

impl<A: ArmModel> Stepper<'_, A> {
    /// Which limits bind at `node` when no step can be taken from it: the joints whose torque
    /// limits set F_tau and G_tau over the interval, or the velocity limit.
    pub fn diagnose(&self, node: &Node<A::Point>) -> Binding {
        let b0 = node.point.torque_bounds(&self.limits.torque);
        let vb = node
            .point
            .config()
            .velocity_bounds(&self.track.samples[node.k].task.rd, &self.limits.velocity);
        let v_margin = (vb.hi - node.x.rv).min(node.x.rv - vb.lo);
        if v_margin < 0.05 * vb.width().max(1e-9) {
            let joint = if vb.hi - node.x.rv < node.x.rv - vb.lo {
                vb.hi_joint
            } else {
                vb.lo_joint
            };
            return Binding::Velocity { joint };
        }
        Binding::Torque {
            lower: b0.lo_joint,
            upper: b0.hi_joint,
            width: b0.width(),
        }
    }
}
