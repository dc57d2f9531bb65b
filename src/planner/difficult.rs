//! Path finding on a difficult section (Section IV-B-1): from an edge state, choose Ra at every
//! sample among admissible values by the evaluation function (15); the path does not branch.

use super::model::{ArmModel, ModelConfig, ModelPoint};
use super::step::{Choice, Node, Step, Stepper};
use crate::error::stop::{Failure, Stop};

/// Values of E closer than this are ties. E saturates far from the limits (both terms tend to
/// 1 once the margins exceed a few units), and there its differences carry no information.
pub const TIE: f64 = 1e-2;

/// Candidates tried per sample: F + f (G - F) at the interval's start for f = 0, 1/(n-1), ..., 1,
/// plus (18); each is clamped to the admissible interval over the whole interval.
pub const CANDIDATES: usize = 5;

/// The evaluation function (15) at a node: E = E_tau + E_v with
/// E_tau = 1 - exp(-min(G_v - Rv, Rv - F_v)) and E_v = 1 - exp(-(G_tau - F_tau)).
/// (The paper's labels are swapped: E_tau measures the velocity margin, E_v the torque room.)
pub fn evaluation<A: ArmModel>(stepper: &Stepper<A>, node: &Node<A::Point>) -> f64 {
    let rd = stepper.track.samples[node.k].task.rd;
    let vb = node
        .point
        .config()
        .velocity_bounds(&rd, &stepper.limits.velocity);
    let tb = node.point.torque_bounds(&stepper.limits.torque);
    // E_tau = 1 - exp(-min(G_v - Rv, Rv - F_v))
    let e_tau = 1.0 - (-(vb.hi - node.x.rv).min(node.x.rv - vb.lo)).exp();
    // E_v = 1 - exp(-(G_tau - F_tau))
    let e_v = 1.0 - (-tb.width()).exp();
    e_tau + e_v
}

/// [`find_path`], and where it dies the natural path from the same edge state (Ra = 0 where
/// admissible, the nearest admissible value elsewhere) as a second chance; still one path per
/// edge state, neither branching nor joining.
pub fn find_path_or_natural<A: ArmModel>(
    stepper: &Stepper<A>,
    start: Node<A::Point>,
    k_end: usize,
) -> Result<Vec<Step<A::Point>>, Failure> {
    find_path(stepper, start, k_end).or_else(|dead| {
        let mut steps = Vec::new();
        let mut node = start;
        while node.k < k_end {
            let Some(step) = stepper.step(&node, Choice::Value(0.0)) else {
                return Err(dead);
            };
            node = step.next;
            steps.push(step);
        }
        Ok(steps)
    })
}

/// Greedy path from `start` to sample `k_end` (inclusive): at each sample the candidate with the
/// highest E at the next sample; ties (within [`TIE`]) go to the smallest |Ra|, the minimum
/// joint-acceleration motion, which keeps the self-motion smooth while the limits are far.
pub fn find_path<A: ArmModel>(
    stepper: &Stepper<A>,
    start: Node<A::Point>,
    k_end: usize,
) -> Result<Vec<Step<A::Point>>, Failure> {
    let mut steps = Vec::with_capacity(k_end.saturating_sub(start.k));
    let mut node = start;
    while node.k < k_end {
        let b0 = node.point.torque_bounds(&stepper.limits.torque);
        let ra_mt = b0.clamp(node.point.min_torque_norm_ra(&stepper.limits.torque));
        // candidates spread over the start's [F, G] (fixed values: one stepping pass each)
        let values =
            (0..CANDIDATES).map(|i| b0.lo + b0.width() * i as f64 / (CANDIDATES - 1) as f64);
        let mut best: Option<(f64, f64, Step<A::Point>)> = None;
        // the natural candidate first: when its E is within TIE of the maximum 2 no other can
        // beat it, and it has the smallest |Ra| of all admissible values
        if let Some(step) = stepper.step(&node, Choice::Value(0.0)) {
            let e = evaluation(stepper, &step.next);
            if e >= 2.0 - TIE {
                node = step.next;
                steps.push(step);
                continue;
            }
            best = Some((e, step.ra.abs(), step));
        }
        for v in values.chain([ra_mt]) {
            let Some(step) = stepper.step(&node, Choice::Value(v)) else {
                continue;
            };
            let e = evaluation(stepper, &step.next);
            let d = step.ra.abs();
            let better = match &best {
                None => true,
                Some((be, bd, _)) => e > be + TIE || ((e - be).abs() <= TIE && d < *bd),
            };
            if better {
                best = Some((e, d, step));
            }
        }
        let Some((_, _, step)) = best else {
            return Err(Failure {
                s: stepper.track.samples[node.k].s,
                stop: Stop::Limit(stepper.diagnose(&node)),
            });
        };
        node = step.next;
        steps.push(step);
    }
    Ok(steps)
}
