//! The whole motion from rest to rest as one track: the ramp-in (the hand starts at rest on the
//! path's straight extension before s = 0 and accelerates at a_in to the hand speed sd at
//! s = 0), the path at constant speed sd (samples at s = k sd dt), and the ramp-out
//! (decelerating at a_out from s_n to rest beyond L), sampled every dt. The optimal method
//! computes its viable sets over all of it, so that a speed counts only with ramps from and to
//! rest that keep the limits — the ramps are part of the problem, not fitted afterwards.

use super::model::{ArmModel, VectorOf};
use super::motion::{ramp_samples, rest, sample, unwrap_q, Motion};
use super::problem::Problem;
use super::step::Node;
use super::track::{Profile, Track};
use crate::plan::Phase;

/// The rest-to-rest track of one hand speed and its three legs.
#[derive(Debug, Clone)]
pub struct RestToRest {
    /// Samples 0..=n_in + n_path + n_out, at rest at the first and the last.
    pub track: Track,
    /// Intervals of the ramp-in (the path starts at sample n_in).
    pub n_in: usize,
    /// Intervals of the path at constant speed (it ends at sample n_in + n_path).
    pub n_path: usize,
    /// Intervals of the ramp-out.
    pub n_out: usize,
    /// Hand acceleration of the ramp-in, m/s^2 (a whole number of samples: sd / (n_in dt)).
    pub a_in: f64,
    /// Hand deceleration of the ramp-out, m/s^2 (sd / (n_out dt)).
    pub a_out: f64,
    /// The constant hand speed, m/s.
    pub sd: f64,
}

/// The trapezoidal hand speed: up at a_in for t1, constant for t2 - t1, down at a_out to t3.
/// The junctions are sample instants, computed as the track computes them (k dt), so that each
/// sample falls on its leg exactly.
#[derive(Debug, Clone, Copy)]
struct Trapezoid {
    /// Constant hand speed, m/s.
    sd: f64,
    /// Ramp-in acceleration, m/s^2.
    a_in: f64,
    /// Ramp-out deceleration, m/s^2.
    a_out: f64,
    /// End of the ramp-in, s.
    t1: f64,
    /// End of the path, s.
    t2: f64,
    /// End of the ramp-out (rest), s.
    t3: f64,
}

impl Profile for Trapezoid {
    fn at(&self, t: f64, left: bool) -> (f64, f64, f64) {
        let Trapezoid {
            sd, a_in, a_out, ..
        } = *self;
        let before = |edge: f64| t < edge || (t == edge && left);
        if before(self.t1) {
            // s = -sd t1 / 2 + a_in t^2 / 2 from rest; at rest before t = 0
            let t = t.max(0.0);
            let sdd = if t == 0.0 && left { 0.0 } else { a_in };
            return (-0.5 * sd * self.t1 + 0.5 * a_in * t * t, a_in * t, sdd);
        }
        if before(self.t2) {
            // s = sd (t - t1)
            return (sd * (t - self.t1), sd, 0.0);
        }
        // s = s_n + sd tau - a_out tau^2 / 2, tau = t - t2, at rest from t3 on
        let tau = (t - self.t2).min(self.t3 - self.t2);
        let sdd = if t >= self.t3 && !left { 0.0 } else { -a_out };
        let s_n = sd * (self.t2 - self.t1);
        let v = if t >= self.t3 { 0.0 } else { sd - a_out * tau };
        (s_n + sd * tau - 0.5 * a_out * tau * tau, v, sdd)
    }
    fn sdd_jumps(&self) -> Vec<f64> {
        // every jump falls on a sample
        Vec::new()
    }
}

impl RestToRest {
    /// The track at hand speed sd (m/s) with ramps at about a_in and a_out (m/s^2, rounded to
    /// whole samples of the problem's dt); the path's part as [`Problem::track`] samples it.
    pub fn new<A: ArmModel>(problem: &Problem<A>, sd: f64, a_in: f64, a_out: f64) -> RestToRest {
        let dt = problem.dt;
        let n_path = Track::constant_speed_intervals(problem.path, sd, dt);
        let (n_in, a_in) = ramp_samples(sd, a_in, dt);
        let (n_out, a_out) = ramp_samples(sd, a_out, dt);
        // as Track::new computes the sample instants: k dt
        let t1 = n_in as f64 * dt;
        let t2 = (n_in + n_path) as f64 * dt;
        let t3 = (n_in + n_path + n_out) as f64 * dt;
        let profile = Trapezoid {
            sd,
            a_in,
            a_out,
            t1,
            t2,
            t3,
        };
        RestToRest {
            track: Track::new(problem.path, &profile, n_in + n_path + n_out, dt),
            n_in,
            n_path,
            n_out,
            a_in,
            a_out,
            sd,
        }
    }

    /// The phase of sample k: the ramp-in before the path, the path's samples (the last one
    /// included), the ramp-out after.
    pub fn phase(&self, k: usize) -> Phase {
        if k < self.n_in {
            Phase::RampIn
        } else if k <= self.n_in + self.n_path {
            Phase::Path
        } else {
            Phase::RampOut
        }
    }

    /// Which leg sample k lies on, for a failure there: the ramp-in, the path or the ramp-out.
    pub fn leg(&self, k: usize) -> Leg {
        match self.phase(k) {
            Phase::RampIn => Leg::RampIn,
            Phase::Path if k < self.n_in + self.n_path => Leg::Path,
            _ => Leg::RampOut,
        }
    }

    /// The motion of `nodes` (one per sample, at rest at the first and the last) with `ras`
    /// (rad/s^2, one per interval): held at rest for `hold` samples before and `hold + 1` after
    /// (as [`super::motion::generate`] lays it out).
    pub fn motion<A: ArmModel>(
        &self,
        arm: &A,
        nodes: &[Node<A::Point>],
        ras: &[f64],
        hold: usize,
    ) -> Motion<VectorOf<A::Point>> {
        let samples = &self.track.samples;
        let mut out = vec![rest(arm, Phase::RampIn, samples[0].s, &nodes[0]); hold];
        for (k, ra) in ras.iter().enumerate() {
            out.push(sample(self.phase(k), samples[k].s, &nodes[k], *ra));
        }
        let last = ras.len();
        let rest_out = rest(arm, Phase::RampOut, samples[last].s, &nodes[last]);
        out.extend(std::iter::repeat_n(rest_out, hold + 1));
        unwrap_q::<A::Config>(&mut out);
        Motion {
            samples: out,
            ramp_in_acceleration: self.a_in,
            ramp_out_acceleration: self.a_out,
        }
    }
}

/// A leg of the rest-to-rest track.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Leg {
    /// From rest to the path's start.
    RampIn,
    /// The path at constant speed.
    Path,
    /// From the path's end to rest.
    RampOut,
}
