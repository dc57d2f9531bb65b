//! The motion extracted forwards with the full stepper, the viable sets aiming it: a depth-first
//! search over a few Ra per sample (aimed inside the next sample's viable interval, the
//! preferred first), backtracking within a budget where the sets promised more than the stepper
//! grants — they are an approximation on a grid.

use super::grid::{bin_rx, lookup, Viability};
use crate::arm::Elbow;
use crate::planner::chain::Chain;
use crate::planner::motion::{Generated, Motion};
use crate::planner::problem::Problem;
use crate::planner::step::{Choice, Node, State, Stepper};
use crate::planner::track::Track;

/// Start states tried, best first.
const STARTS: usize = 24;
/// Steps the search may take per sample of the track, per start, backtracking included.
const BUDGET_PER_SAMPLE: usize = 8;
/// Where inside the next viable interval the candidates aim after the preferred one, as
/// fractions from its low end.
const AIMS: [f64; 5] = [0.5, 0.25, 0.75, 0.1, 0.9];
/// The preferred candidate keeps this fraction of the next interval's width to either end.
const MARGIN: f64 = 0.1;

/// Start states at s0 with their branch (the index into `Elbow::BOTH`): per non-empty bin,
/// Rv = 0 where that is viable (else the middle of the interval), ordered by the room they
/// leave (Rv = 0 first).
fn starts(v: &Viability) -> Vec<(usize, State)> {
    let mut starts: Vec<(f64, usize, State)> = Vec::new();
    for e in 0..Elbow::BOTH.len() {
        for (i, iv) in v.sets[0][e]
            .iter()
            .enumerate()
            .filter(|(_, iv)| !iv.is_empty())
        {
            let rv = if iv.lo <= 0.0 && 0.0 <= iv.hi {
                0.0
            } else {
                0.5 * (iv.lo + iv.hi)
            };
            let room = (rv - iv.lo).min(iv.hi - rv) + if rv == 0.0 { 10.0 } else { 0.0 };
            let rx = bin_rx(i, v.bins);
            starts.push((room, e, State { rx, rv }));
        }
    }
    starts.sort_by(|a, b| b.0.total_cmp(&a.0));
    starts.into_iter().map(|(_, e, s)| (e, s)).collect()
}

/// The Ra to try from `node`, preferred first: the natural motion (Ra = 0) clamped to keep the
/// next state MARGIN inside the next viable interval, then the AIMS inside it, then the
/// admissible extremes G_tau and F_tau (where the set is thin, only they reach it).
fn candidates(st: &Stepper, v: &Viability, e: usize, node: &Node) -> Vec<Choice> {
    let dt = st.track.dt;
    let r = node.point.state_derivative(0.0);
    let target = lookup(&v.sets[node.k + 1][e], node.x.rx + dt * r[0]);
    if target.is_empty() {
        return Vec::new();
    }
    let width = target.hi - target.lo;
    let natural = node.x.rv + dt * r[1];
    let want = natural.clamp(target.lo + MARGIN * width, target.hi - MARGIN * width);
    // Rv' = Rv + dt (r_v + Ra) by (10)
    let ra = |rv1: f64| (rv1 - node.x.rv) / dt - r[1];
    let mut out = vec![Choice::Value(ra(want))];
    out.extend(
        AIMS.iter()
            .map(|f| Choice::Value(ra(target.lo + f * width))),
    );
    out.extend([Choice::Fraction(1.0), Choice::Fraction(0.0)]);
    out
}

/// A depth-first search from one start; `None` when the budget runs out or every branch fails.
/// A sample whose candidates all fail sends the search back one sample, then twice as far at
/// every further failure short of the deepest sample reached (a bad choice is usually made well
/// before the sample where it shows).
fn search(st: &Stepper, v: &Viability, e: usize, start: State) -> Option<Vec<f64>> {
    let n = st.track.intervals();
    let mut budget = BUDGET_PER_SAMPLE * n;
    // per depth: the node, its candidates and the next one to try
    let mut stack: Vec<(Node, Vec<Choice>, usize)> = Vec::with_capacity(n + 1);
    let first = st.node(0, start)?;
    stack.push((first, candidates(st, v, e, &first), 0));
    let mut ras: Vec<f64> = Vec::with_capacity(n);
    let (mut deepest, mut jump) = (0, 1);
    while let Some((node, cands, next)) = stack.last_mut() {
        if node.k == n {
            return Some(ras);
        }
        if node.k > deepest {
            (deepest, jump) = (node.k, 1);
        }
        let Some(&choice) = cands.get(*next) else {
            let keep = stack.len().saturating_sub(jump);
            stack.truncate(keep);
            ras.truncate(keep.saturating_sub(1));
            jump *= 2;
            continue;
        };
        *next += 1;
        budget = budget.checked_sub(1)?;
        let Some(step) = st.step(node, choice) else {
            continue;
        };
        // no test that the child lies in its own viable interval: the sets are pessimistic in
        // places (a check within 0.02 rad/s cost 20 mm/s on the frame); a child that cannot go
        // on has no candidates and sends the search back
        let child = step.next;
        let child_cands = if child.k < n {
            candidates(st, v, e, &child)
        } else {
            Vec::new()
        };
        ras.push(step.ra);
        stack.push((child, child_cands, 0));
    }
    None
}

/// Extracts a motion forwards through the viable sets from the best starts; the first that
/// reaches s1 and that `accept` takes (the motion generated with its ramps, when they keep the
/// limits) wins, with that motion.
pub fn extract(
    problem: &Problem,
    track: &Track,
    v: &Viability,
    accept: &dyn Fn(&Chain) -> Option<Motion>,
) -> Option<Generated> {
    let speed = track.samples.first().map_or(0.0, |s| s.sd);
    starts(v).into_iter().take(STARTS).find_map(|(e, start)| {
        let elbow = Elbow::BOTH[e];
        let st = problem.stepper(track, elbow);
        let ras = search(&st, v, e, start)?;
        let chain = Chain {
            elbow,
            speed,
            start,
            ras,
        };
        accept(&chain).map(|motion| Generated { chain, motion })
    })
}
