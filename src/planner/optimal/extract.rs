//! The motion extracted forwards from rest with the full stepper, the viable sets aiming it: a
//! beam search over a few Ra per sample (aimed inside the next sample's viable interval, the Ra
//! of the interval before held where it lands inside), keeping the states with the most room
//! inside their own sets and, among those with nearly as much room, the smoothest motion (the
//! least sum of ((Ra_k - Ra_k-1) dt)^2): Ra is held where the sets allow it and switches
//! between its extremes only where the room needs it, so the torques do not chatter. A
//! depth-first search with backtracking takes over where the beam empties — the sets are an
//! approximation on a grid and may promise more than the stepper grants. The last interval is
//! solved to end exactly at rest (Rv = 0).

use super::grid::{bin_position, bin_rx, lookup, Viability};
use crate::arm::Elbow;
use crate::planner::chain::Chain;
use crate::planner::model::{ArmModel, ModelPoint, VectorOf};
use crate::planner::motion::{last_interval, Generated};
use crate::planner::problem::Problem;
use crate::planner::progress::ALONG_EVERY;
use crate::planner::rest_to_rest::RestToRest;
use crate::planner::step::{Choice, Node, State, Step, Stepper};

/// States kept per sample (the beam), the ones with the most room inside their viable
/// interval, at most one per Rx bin, branch and third of the interval.
const BEAM: usize = 48;
/// Parts of a viable interval the beam keeps a state in, per Rx bin and branch.
const RV_SLOTS: usize = 3;
/// Where inside the next viable interval the candidates aim, as fractions from its low end.
const AIMS: [f64; 5] = [0.5, 0.25, 0.75, 0.1, 0.9];
/// The share of the most room in a cell of the beam (branch, Rx bin, Rv slot) a child needs to
/// be kept there for a smoother motion (least cost) than the roomiest one's. Measured on the
/// default plans of frame, frame3, freeform, iiwa_frame and ur5e_frame (`plan P`, then `sim`
/// of it): at 0.8 every one passes the gate (iiwa_frame at 0.356 tau_lim against 1.067 for the
/// roomiest child alone; iiwa_tight's 1 mm corners fail either way, 1.123 against 1.193); at
/// 0.5 the UR5e's motion is extracted only 1 mm/s lower, at 0.3 the frame fails (1.010).
const ROOM_KEPT: f64 = 0.8;

/// Start states at rest (Rv = 0) with their branch (the index into `Elbow::BOTH`): per bin
/// whose viable interval at the first sample holds Rv = 0, ordered by the room it leaves to
/// the interval's ends.
fn starts(v: &Viability) -> Vec<(usize, State)> {
    let mut starts: Vec<(f64, usize, State)> = Vec::new();
    for e in 0..Elbow::BOTH.len() {
        for (i, iv) in v.sets[0][e]
            .iter()
            .enumerate()
            .filter(|(_, iv)| iv.lo <= 0.0 && 0.0 <= iv.hi)
        {
            let room = (-iv.lo).min(iv.hi);
            let rx = bin_rx(i, v.sets[0][e].len());
            starts.push((room, e, State { rx, rv: 0.0 }));
        }
    }
    starts.sort_by(|a, b| b.0.total_cmp(&a.0));
    starts.into_iter().map(|(_, e, s)| (e, s)).collect()
}

/// The Ra to try from `node`: the AIMS inside the next viable interval at the Rx it reaches,
/// the natural motion (Ra = 0) and the Ra `held` from the interval before when they land
/// inside, and the admissible extremes G_tau and F_tau (where the set is thin, only they reach
/// it). None when the next set is empty there.
fn candidates<A: ArmModel>(
    st: &Stepper<A>,
    v: &Viability,
    e: usize,
    node: &Node<A::Point>,
    held: Option<f64>,
) -> Vec<Choice> {
    let dt = st.track.dt;
    let r = node.point.state_derivative(0.0);
    // Rx' = Rx + dt Sigma qd does not depend on Ra (10)
    let target = lookup(&v.sets[node.k + 1][e], node.x.rx + dt * r[0]);
    if target.is_empty() {
        return Vec::new();
    }
    let width = target.hi - target.lo;
    // Rv' = Rv + dt (r_v + Ra) by (10)
    let ra = |rv1: f64| (rv1 - node.x.rv) / dt - r[1];
    let mut out: Vec<Choice> = AIMS
        .iter()
        .map(|f| Choice::Value(ra(target.lo + f * width)))
        .collect();
    // Rv' at Ra held over the interval, by (10)
    let lands = |ra: f64| (target.lo..=target.hi).contains(&(node.x.rv + dt * (r[1] + ra)));
    if lands(0.0) {
        out.push(Choice::Value(0.0));
    }
    if let Some(ra) = held.filter(|&ra| ra != 0.0 && lands(ra)) {
        out.push(Choice::Value(ra));
    }
    out.extend([Choice::Fraction(1.0), Choice::Fraction(0.0)]);
    out
}

/// The step of the last interval that ends at rest (Rv = 0 to 1e-12 rad/s), Ra by the secant
/// method from the Ra that (10) predicts: Rv' = Rv + dt (r_v + Ra) = 0.
fn to_rest<A: ArmModel>(st: &Stepper<A>, node: &Node<A::Point>) -> Option<Step<A::Point>> {
    let r = node.point.state_derivative(0.0);
    let guess = -node.x.rv / st.track.dt - r[1];
    let predicted = st.predicted(node)?;
    let step = |ra: f64| st.step_with(node, Choice::Value(ra), &predicted);
    let ra = last_interval(|ra| step(ra).map(|s| s.next.x.rv), guess)?;
    step(ra)
}

/// A motion found by the extraction: a node per sample and the Ra held on each interval.
struct Extracted<P> {
    e: usize,
    nodes: Vec<Node<P>>,
    ras: Vec<f64>,
}

/// One state of the beam: its branch (index into `Elbow::BOTH`), its node, the state of the
/// previous sample it came from (index into the previous layer), the Ra it came with and the
/// cost of its motion from rest: sum ((Ra_k - Ra_k-1) dt)^2, (rad/s)^2.
#[derive(Debug, Clone, Copy)]
struct Kept<P> {
    e: usize,
    node: Node<P>,
    parent: usize,
    ra: f64,
    cost: f64,
}

/// A child with its room and slot ([`placement`]).
type Placed<P> = ((f64, i64), Kept<P>);

/// Where `node` lies in its own viable interval: how far inside (rad/s; -inf outside the set),
/// the beam keeping the states with the most room, which the sets' approximation errs least
/// about; and which of RV_SLOTS equal parts of the interval its Rv lies in (the beam keeps one
/// state per part: states low and high in the interval go on apart).
fn placement<P>(v: &Viability, e: usize, node: &Node<P>) -> (f64, i64) {
    let c = lookup(&v.sets[node.k][e], node.x.rx);
    if c.is_empty() {
        return (f64::NEG_INFINITY, 0);
    }
    let room = (node.x.rv - c.lo).min(c.hi - node.x.rv);
    if c.hi <= c.lo {
        return (room, 0);
    }
    // (Rv - lo) / (hi - lo) RV_SLOTS, within 0..RV_SLOTS - 1
    let f = (node.x.rv - c.lo) / (c.hi - c.lo) * RV_SLOTS as f64;
    (room, (f.floor() as i64).clamp(0, RV_SLOTS as i64 - 1))
}

/// The children of one layer of the beam: every candidate step of every state (the last
/// interval solved to end at rest), at most one per branch, Rx bin and Rv slot (the least cost
/// among those with ROOM_KEPT of the most room there), the [`BEAM`] with the most room.
fn next_layer<A: ArmModel>(
    steppers: &[Stepper<A>; 2],
    v: &Viability,
    layer: &[Kept<A::Point>],
) -> Vec<Kept<A::Point>> {
    use rayon::prelude::*;
    let n = steppers[0].track.intervals();
    let children: Vec<Placed<A::Point>> = layer
        .par_iter()
        .enumerate()
        .flat_map_iter(|(parent, kept)| {
            let (st, node) = (&steppers[kept.e], &kept.node);
            let steps: Vec<Step<A::Point>> = if node.k + 1 == n {
                to_rest(st, node).into_iter().collect()
            } else {
                // the candidates of one node share the predictor's configurations
                let choices = candidates(st, v, kept.e, node, Some(kept.ra));
                let predicted = (!choices.is_empty()).then(|| st.predicted(node)).flatten();
                predicted.map_or_else(Vec::new, |p| {
                    choices
                        .iter()
                        .filter_map(|&c| st.step_with(node, c, &p))
                        .collect()
                })
            };
            let dt = st.track.dt;
            steps.into_iter().map(move |s| {
                // cost + ((Ra - Ra_before) dt)^2: the Rv a change of Ra moves by in one interval
                let child = Kept {
                    e: kept.e,
                    node: s.next,
                    parent,
                    ra: s.ra,
                    cost: kept.cost + ((s.ra - kept.ra) * dt).powi(2),
                };
                (placement(v, kept.e, &s.next), child)
            })
        })
        .collect();
    kept_per_cell(v, children)
}

/// Of a layer's children, one per (branch, Rx bin, Rv slot): among those with at least
/// ROOM_KEPT of the most room there, the smoothest motion (least cost); then the [`BEAM`] with
/// the most room.
fn kept_per_cell<P: Copy>(v: &Viability, children: Vec<Placed<P>>) -> Vec<Kept<P>> {
    use std::collections::BTreeMap;
    let key = |slot: i64, c: &Kept<P>| {
        let bin = bin_position(c.node.x.rx, v.sets[c.node.k][c.e].len()).floor() as i64;
        (c.e, bin, slot)
    };
    let keyed: Vec<_> = children
        .into_iter()
        .map(|((room, slot), c)| (key(slot, &c), room, c))
        .collect();
    let mut most: BTreeMap<(usize, i64, i64), f64> = BTreeMap::new();
    for (k, room, _) in &keyed {
        let m = most.entry(*k).or_insert(f64::NEG_INFINITY);
        *m = m.max(*room);
    }
    let mut best: BTreeMap<(usize, i64, i64), (f64, Kept<P>)> = BTreeMap::new();
    for (k, room, c) in keyed {
        let m = most[&k];
        // room >= ROOM_KEPT m where the cell has room (m > 0), else the most room itself
        let floor = if m > 0.0 { ROOM_KEPT * m } else { m };
        if room < floor {
            continue;
        }
        // the least cost, the more room between equal costs
        let better = |(r, b): &(f64, Kept<P>)| c.cost < b.cost || (c.cost == b.cost && room > *r);
        if best.get(&k).is_none_or(better) {
            best.insert(k, (room, c));
        }
    }
    let mut out: Vec<(f64, Kept<P>)> = best.into_values().collect();
    out.sort_by(|a, b| b.0.total_cmp(&a.0));
    out.into_iter().take(BEAM).map(|(_, c)| c).collect()
}

/// The beam search forwards from the rest starts to the end at rest, the smoothest motion kept
/// at the last sample; `None` when the beam empties (no kept state has a step into the next
/// set).
fn search<A: ArmModel>(
    steppers: &[Stepper<A>; 2],
    v: &Viability,
    starts: &[(usize, State)],
    along: &dyn Fn(f64),
) -> Option<Extracted<A::Point>> {
    let track = steppers[0].track;
    let n = track.intervals();
    let first: Vec<Kept<A::Point>> = starts
        .iter()
        .filter_map(|&(e, x)| {
            let node = steppers[e].node(0, x)?;
            Some(Kept {
                e,
                node,
                parent: 0,
                ra: 0.0,
                cost: 0.0,
            })
        })
        .take(BEAM)
        .collect();
    let mut layers = vec![first];
    while layers.len() <= n {
        if layers.len() % ALONG_EVERY == 0 {
            along(track.samples[layers.len()].s);
        }
        let next = next_layer(steppers, v, layers.last()?);
        if next.is_empty() {
            return None;
        }
        layers.push(next);
    }
    // back from the end: the smoothest motion kept at the last sample
    let last = layers.last()?;
    let mut at = (0..last.len()).min_by(|&a, &b| last[a].cost.total_cmp(&last[b].cost))?;
    let e = last[at].e;
    let mut nodes = Vec::with_capacity(n + 1);
    let mut ras = Vec::with_capacity(n);
    for layer in layers.iter().rev() {
        let kept = layer.get(at)?;
        nodes.push(kept.node);
        ras.push(kept.ra);
        at = kept.parent;
    }
    nodes.reverse();
    ras.reverse();
    // the first layer's Ra is no interval's
    ras.remove(0);
    Some(Extracted { e, nodes, ras })
}

/// Steps the depth-first search may take per sample of the track, per start, backtracking
/// included.
const BUDGET_PER_SAMPLE: usize = 8;
/// Starts the depth-first search tries, most room first.
const DEPTH_STARTS: usize = 12;

/// A depth-first search from one start, the candidates in order; `None` when the budget runs
/// out or every branch fails. A sample whose candidates all fail sends the search back one
/// sample, then twice as far at every further failure short of the deepest sample reached (a
/// bad choice is usually made well before the sample where it shows).
fn depth_first<A: ArmModel>(
    st: &Stepper<A>,
    v: &Viability,
    e: usize,
    start: State,
) -> Option<Extracted<A::Point>> {
    let n = st.track.intervals();
    let mut budget = BUDGET_PER_SAMPLE * n;
    // per depth: the node, its candidates and the next one to try
    let first = st.node(0, start)?;
    let mut stack: Vec<(Node<A::Point>, Vec<Choice>, usize)> =
        vec![(first, candidates(st, v, e, &first, None), 0)];
    let mut ras: Vec<f64> = Vec::with_capacity(n);
    let (mut deepest, mut jump) = (0, 1);
    while let Some((node, cands, next)) = stack.last_mut() {
        if node.k == n {
            let nodes = stack.iter().map(|(node, _, _)| *node).collect();
            return Some(Extracted { e, nodes, ras });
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
        // the last interval ends exactly at rest
        let step = if node.k + 1 == n {
            to_rest(st, node)
        } else {
            st.step(node, choice)
        };
        let Some(step) = step else { continue };
        let child = step.next;
        // before the last interval one candidate: it is solved to end at rest
        let child_cands = match child.k + 1 {
            k if k < n => candidates(st, v, e, &child, Some(step.ra)),
            k if k == n => vec![Choice::Value(0.0)],
            _ => Vec::new(),
        };
        ras.push(step.ra);
        stack.push((child, child_cands, 0));
    }
    None
}

/// Extracts a motion from rest to rest through the viable sets `v` of `whole`, by a beam search
/// from the rest starts, else a depth-first search from the best of them (every step taken by
/// the stepper, limits held over every interval), with its motion: the chain is its part on
/// the path.
pub fn extract<A: ArmModel>(
    problem: &Problem<A>,
    whole: &RestToRest,
    v: &Viability,
    along: &dyn Fn(f64),
) -> Option<Generated<VectorOf<A::Point>>> {
    let track = &whole.track;
    let hold = (problem.ramp.hold / problem.dt).round() as usize;
    let steppers = Elbow::BOTH.map(|elbow| problem.stepper(track, elbow));
    let starts = starts(v);
    let Extracted { e, nodes, ras } = search(&steppers, v, &starts, along).or_else(|| {
        starts
            .iter()
            .take(DEPTH_STARTS)
            .find_map(|&(e, x)| depth_first(&steppers[e], v, e, x))
    })?;
    let on_path = whole.n_in..whole.n_in + whole.n_path;
    let chain = Chain {
        elbow: Elbow::BOTH[e],
        speed: whole.sd,
        start: nodes[whole.n_in].x,
        ras: ras[on_path].to_vec(),
    };
    let motion = whole.motion(problem.arm, &nodes, &ras, hold);
    Some(Generated { chain, motion })
}
