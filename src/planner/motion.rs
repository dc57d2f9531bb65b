//! Generating the motion (Fig. 2, last box): the chain found by the search replayed sample by
//! sample, with straight ramps in and out (Fig. 9) whose trapezoidal hand speed starts and ends
//! at rest and whose redundancy is steered to meet the planned (Rx, Rv) at s0 and leave from
//! the final state at s1.

use super::chain::{Chain, Stats};
use super::config::RampConfig;
use super::model::{ArmModel, ModelConfig, ModelPoint, VectorOf};
use super::problem::Problem;
use super::step::{Choice, Node, Stepper};
use super::track::{Profile, Track};
use crate::arm::Vec3;
use crate::error::stop::Stop;
use crate::error::{Error, Result};
use crate::path::HandPath;
use crate::plan::Phase;

/// One sample of the planned motion (sample k at t = k dt).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionSample<V = Vec3> {
    /// Phase.
    pub phase: Phase,
    /// Arc length (negative on the lead-in, beyond L on the lead-out), m.
    pub s: f64,
    /// Joint angles (n; made continuous along the motion), rad.
    pub q: V,
    /// Joint velocities (n), rad/s.
    pub qd: V,
    /// Joint accelerations with this sample's Ra (n), rad/s^2.
    pub qdd: V,
    /// Joint torques of (1) with this sample's Ra (n), N m.
    pub tau: V,
    /// Redundant pose, velocity and acceleration (held over the interval).
    pub rx: f64,
    /// Rv, rad/s.
    pub rv: f64,
    /// Ra, rad/s^2.
    pub ra: f64,
}

/// Accelerating (in) or decelerating (out) at a along the straight extension.
struct Ramp {
    s0: f64,
    sd0: f64,
    a: f64,
    t_end: f64,
}

impl Profile for Ramp {
    fn at(&self, t: f64, left: bool) -> (f64, f64, f64) {
        let t = t.clamp(0.0, self.t_end);
        let sdd = if (t == 0.0 && left) || (t >= self.t_end && !left) {
            0.0
        } else {
            self.a
        };
        (
            self.s0 + self.sd0 * t + 0.5 * self.a * t * t,
            self.sd0 + self.a * t,
            sdd,
        )
    }
    fn sdd_jumps(&self) -> Vec<f64> {
        Vec::new()
    }
}

/// Replays Ra on a track from `start`, every step keeping the limits.
fn replay<A: ArmModel>(
    stepper: &Stepper<A>,
    start: Node<A::Point>,
    ras: &[f64],
) -> Option<Vec<Node<A::Point>>> {
    let mut nodes = vec![start];
    for &ra in ras {
        let last = nodes.last()?;
        nodes.push(stepper.step(last, Choice::Exact(ra))?.next);
    }
    Some(nodes)
}

/// A ramp from or to rest, as found.
struct RampMotion<P> {
    /// Its nodes, one per sample (intervals + 1).
    nodes: Vec<Node<P>>,
    /// Ra per interval, rad/s^2.
    ras: Vec<f64>,
    /// The hand acceleration used (its magnitude), m/s^2.
    acceleration: f64,
}

/// Guidance over a ramp: the Ra that makes Rv fall linearly to 0 in the remaining time t (s):
/// Rvdot = Ra + drift = -Rv / t, the drift Udot^T qd being (10) at Ra = 0.
fn to_rest<P: ModelPoint>(node: &Node<P>, t: f64) -> f64 {
    -node.x.rv / t - node.point.state_derivative(0.0)[1]
}

/// Secant on the Ra of one last interval so that `rv_of(ra)` is 0.
pub(super) fn last_interval(rv_of: impl Fn(f64) -> Option<f64>, guess: f64) -> Option<f64> {
    let (mut a, mut b) = (guess, guess + 1.0);
    let mut fa = rv_of(a)?;
    for _ in 0..30 {
        let fb = rv_of(b)?;
        if fb.abs() < 1e-12 {
            return Some(b);
        }
        let c = b - fb * (b - a) / (fb - fa);
        (a, fa, b) = (b, fb, c);
        if !b.is_finite() {
            return None;
        }
    }
    None
}

/// Intervals of a ramp from 0 to sd (m/s) at about `a` (m/s^2), and the acceleration that makes
/// it a whole number of samples of dt.
pub(super) fn ramp_samples(sd: f64, a: f64, dt: f64) -> (usize, f64) {
    // a ratio a rounding above a whole number counts as that number (so that an acceleration
    // already made whole gives its own sample count back)
    let n = (sd / (a * dt) * (1.0 - 1e-12)).ceil().max(2.0) as usize;
    (n, sd / (n as f64 * dt))
}

fn ramp_track(path: &HandPath, s0: f64, sd0: f64, a: f64, n: usize, dt: f64) -> Track {
    let ramp = Ramp {
        s0,
        sd0,
        a,
        t_end: n as f64 * dt,
    };
    Track::new(path, &ramp, n, dt)
}

/// The ramp-in: nodes from rest at the lead-in's start to `first` (the path's sample 0), grown
/// backwards with Rv guided to 0 at the start; then replayed forwards.
fn ramp_in<A: ArmModel>(
    path: &HandPath,
    stepper: &Stepper<A>,
    first: &Node<A::Point>,
    sd: f64,
    a: f64,
) -> Option<RampMotion<A::Point>> {
    let dt = stepper.track.dt;
    let (n, a) = ramp_samples(sd, a, dt);
    let track = ramp_track(path, -0.5 * sd * n as f64 * dt, 0.0, a, n, dt);
    let st = stepper.on(&track);
    let mut node = st.node(n, first.x)?;
    let mut ras = Vec::with_capacity(n);
    let mut jacobian = None;
    while node.k > 1 {
        // backwards, Rv_k = Rv_k+1 - dt (Ra + drift): the same law with the time left to s0
        let want = node.x.rv / (node.k as f64 * dt) - node.point.state_derivative(0.0)[1];
        let (prev, step) = st.step_back_with(&node, Choice::Value(want), &mut jacobian)?;
        ras.push(step.ra);
        node = prev;
    }
    let ra = last_interval(
        |c| st.step_back(&node, Choice::Value(c)).map(|(p, _)| p.x.rv),
        node.x.rv / dt,
    )?;
    let (start, step) = st.step_back(&node, Choice::Value(ra))?;
    ras.push(step.ra);
    ras.reverse();
    let nodes = replay(&st, st.node(0, start.x)?, &ras)?;
    Some(RampMotion {
        nodes,
        ras,
        acceleration: a,
    })
}

/// The ramp-out: nodes from `last` (the path's final sample) to rest, Rv guided to 0.
fn ramp_out<A: ArmModel>(
    path: &HandPath,
    stepper: &Stepper<A>,
    last: &Node<A::Point>,
    s: f64,
    sd: f64,
    a: f64,
) -> Option<RampMotion<A::Point>> {
    let dt = stepper.track.dt;
    let (n, a) = ramp_samples(sd, a, dt);
    let track = ramp_track(path, s, sd, -a, n, dt);
    let st = stepper.on(&track);
    let mut nodes = vec![st.node(0, last.x)?];
    let mut ras = Vec::with_capacity(n);
    for k in 0..n - 1 {
        let node = nodes[k];
        let step = st.step(&node, Choice::Value(to_rest(&node, (n - k) as f64 * dt)))?;
        ras.push(step.ra);
        nodes.push(step.next);
    }
    let node = nodes[n - 1];
    let ra = last_interval(
        |c| st.step(&node, Choice::Value(c)).map(|s| s.next.x.rv),
        to_rest(&node, dt),
    )?;
    let step = st.step(&node, Choice::Value(ra))?;
    ras.push(step.ra);
    nodes.push(step.next);
    Some(RampMotion {
        nodes,
        ras,
        acceleration: a,
    })
}

/// Complete motions whose ramps are tried per speed.
pub const RAMP_TRIES: usize = 8;

/// A chain and the motion generated from it, ramps included.
#[derive(Debug, Clone)]
pub struct Generated<V = Vec3> {
    /// The chain: branch, speed, start state and Ra per interval of the path.
    pub chain: Chain,
    /// Its motion with the ramps, every dt.
    pub motion: Motion<V>,
}

/// What a method found: the fastest motion and the search's counters.
#[derive(Debug, Clone)]
pub struct Found<V = Vec3> {
    /// The fastest chain and its motion.
    pub generated: Generated<V>,
    /// Counters of the search (`ra0` counts nothing; `optimal` only the speeds tried).
    pub stats: Stats,
}

/// The first of (at most [`RAMP_TRIES`] of) `chains` whose motion, ramps included, keeps the
/// limits ([`generate`] succeeds), with that motion; the candidates generated in parallel;
/// samples every dt (s).
pub fn first_with_ramps<A: ArmModel>(
    problem: &Problem<A>,
    chains: &[Chain],
) -> Option<Generated<VectorOf<A::Point>>> {
    use rayon::prelude::*;
    let motions: Vec<Option<Motion<VectorOf<A::Point>>>> = chains
        .par_iter()
        .take(RAMP_TRIES)
        .map(|c| generate(problem, c).ok())
        .collect();
    chains.iter().zip(motions).find_map(|(c, m)| {
        m.map(|motion| Generated {
            chain: c.clone(),
            motion,
        })
    })
}

/// Whether some ramp from rest (the configured acceleration, halved up to five times) reaches
/// `first`, the state at the path's sample 0 on `stepper`'s track, at hand speed sd (m/s),
/// within the limits.
pub fn ramp_in_feasible<A: ArmModel>(
    path: &HandPath,
    stepper: &Stepper<A>,
    first: &Node<A::Point>,
    sd: f64,
    ramp: &RampConfig,
) -> bool {
    (0..6).any(|i| ramp_in(path, stepper, first, sd, ramp.acceleration / 2f64.powi(i)).is_some())
}

/// A motion sample from a node with the Ra held on its interval.
pub(super) fn sample<P: ModelPoint>(
    phase: Phase,
    s: f64,
    node: &Node<P>,
    ra: f64,
) -> MotionSample<VectorOf<P>> {
    let p = &node.point;
    MotionSample {
        phase,
        s,
        q: p.config().q(),
        qd: p.qd(),
        qdd: p.joint_acceleration(ra),
        tau: p.torque(ra),
        rx: node.x.rx,
        rv: node.x.rv,
        ra,
    }
}

/// A sample at rest at `node`'s pose: qd = qdd = 0, tau = g(q) (gravity's alone: no motion,
/// sign(0) = 0).
pub(super) fn rest<A: ArmModel>(
    arm: &A,
    phase: Phase,
    s: f64,
    node: &Node<A::Point>,
) -> MotionSample<VectorOf<A::Point>> {
    let zeros = A::Config::zeros();
    MotionSample {
        phase,
        s,
        q: node.point.config().q(),
        qd: zeros,
        qdd: zeros,
        tau: arm.rest_torque(node.point.config()),
        rx: node.x.rx,
        rv: 0.0,
        ra: 0.0,
    }
}

/// The generated motion with its ramps.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion<V = Vec3> {
    /// Samples at t = k dt.
    pub samples: Vec<MotionSample<V>>,
    /// Ramp-in hand acceleration actually used, m/s^2.
    pub ramp_in_acceleration: f64,
    /// Ramp-out hand deceleration actually used, m/s^2.
    pub ramp_out_acceleration: f64,
}

/// Replays the chain on the path and adds the ramps; a ramp's acceleration is halved (up to
/// five times) until its motion keeps the limits. Samples every dt (s) of the problem.
pub fn generate<A: ArmModel>(
    problem: &Problem<A>,
    chain: &Chain,
) -> Result<Motion<VectorOf<A::Point>>> {
    let (path, ramp) = (problem.path, &problem.ramp);
    let track = problem.track(chain.speed);
    let st = problem.stepper(&track, chain.elbow);
    let fail = |s: f64, stop: Stop| Error::Infeasible {
        speed: chain.speed,
        s,
        stop,
    };
    let start = st
        .node(0, chain.start)
        .ok_or_else(|| fail(0.0, Stop::StartOutside))?;
    let nodes = replay(&st, start, &chain.ras).ok_or_else(|| fail(0.0, Stop::NoReplay))?;
    let n = track.intervals();
    let tries = |f: &dyn Fn(f64) -> Option<RampMotion<A::Point>>| {
        (0..6).find_map(|i| f(ramp.acceleration / 2f64.powi(i)))
    };
    let into = tries(&|a| ramp_in(path, &st, &nodes[0], chain.speed, a))
        .ok_or_else(|| fail(0.0, Stop::NoRampIn))?;
    let s_n = track.samples[n].s;
    let out_of = tries(&|a| ramp_out(path, &st, &nodes[n], s_n, chain.speed, a))
        .ok_or_else(|| fail(s_n, Stop::NoRampOut))?;
    let hold = (ramp.hold / problem.dt).round() as usize;
    let whole = Whole {
        sd: chain.speed,
        dt: problem.dt,
        hold,
    };
    let mut out = whole.ramp_in(problem.arm, &into);
    for ((node, sample_k), ra) in nodes.iter().zip(&track.samples).zip(&chain.ras) {
        out.push(sample(Phase::Path, sample_k.s, node, *ra));
    }
    out.extend(whole.ramp_out(problem.arm, &out_of, s_n));
    unwrap_q::<A::Config>(&mut out);
    Ok(Motion {
        samples: out,
        ramp_in_acceleration: into.acceleration,
        ramp_out_acceleration: out_of.acceleration,
    })
}

/// How the ramps join the path's samples: the path's hand speed sd (m/s), the time step dt (s)
/// and the samples held at rest before and after (`hold`).
struct Whole {
    sd: f64,
    dt: f64,
    hold: usize,
}

impl Whole {
    /// The samples at rest, then the ramp-in's samples (s = s0 + a t^2 / 2 from s0 = -sd^2/(2a)
    /// behind the path's start), up to the path's first sample.
    fn ramp_in<A: ArmModel>(
        &self,
        arm: &A,
        ramp: &RampMotion<A::Point>,
    ) -> Vec<MotionSample<VectorOf<A::Point>>> {
        let (dt, a) = (self.dt, ramp.acceleration);
        let in_s0 = -0.5 * self.sd * (ramp.ras.len() as f64 * dt);
        let mut out = vec![rest(arm, Phase::RampIn, in_s0, &ramp.nodes[0]); self.hold];
        // s = s0 + a t^2 / 2
        let track_s = |i: usize| in_s0 + 0.5 * a * (i as f64 * dt).powi(2);
        for (i, ra) in ramp.ras.iter().enumerate() {
            out.push(sample(Phase::RampIn, track_s(i), &ramp.nodes[i], *ra));
        }
        out
    }

    /// The ramp-out's samples from the path's last sample at s_n (m) (s = s_n + sd t - a t^2 / 2),
    /// then the samples at rest.
    fn ramp_out<A: ArmModel>(
        &self,
        arm: &A,
        ramp: &RampMotion<A::Point>,
        s_n: f64,
    ) -> Vec<MotionSample<VectorOf<A::Point>>> {
        let (dt, a, sd) = (self.dt, ramp.acceleration, self.sd);
        // s = s_n + sd t - a t^2 / 2
        let track_s = |t: f64| s_n + sd * t - 0.5 * a * t * t;
        let mut out = Vec::with_capacity(ramp.ras.len() + self.hold + 1);
        for (i, ra) in ramp.ras.iter().enumerate() {
            let phase = if i == 0 { Phase::Path } else { Phase::RampOut };
            out.push(sample(phase, track_s(i as f64 * dt), &ramp.nodes[i], *ra));
        }
        let t_out = ramp.ras.len() as f64 * dt;
        let rest_out = rest(
            arm,
            Phase::RampOut,
            track_s(t_out),
            &ramp.nodes[ramp.ras.len()],
        );
        out.extend(std::iter::repeat_n(rest_out, self.hold + 1));
        out
    }
}

/// Makes q continuous along the motion where the model's angles wrap
/// ([`ModelConfig::continue_from`]).
pub(super) fn unwrap_q<C: ModelConfig>(samples: &mut [MotionSample<C::Vector>]) {
    let mut prev: Option<C::Vector> = None;
    for s in samples {
        if let Some(p) = &prev {
            C::continue_from(p, &mut s.q);
        }
        prev = Some(s.q);
    }
}
