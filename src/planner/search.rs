//! The motion planning algorithm of Fig. 2: edge states on a grid at the start of every
//! difficult section, path finding on the difficult sections, connection on the easy sections,
//! then the speed stepped up with edge states added around those that had a path.
//!
//! One speed is one [`attempt`]; [`search`] drives the speeds: from the initial speed (halved
//! until feasible), up by the speed step while a complete motion exists, then bisection between
//! the last success and the first failure down to the resolution (the paper stops at sd - dsd).

use super::difficult::{find_path, Dead};
use super::easy::{connect, follow_path, forward_reference, run_in, run_out, BackPath, Surface, Tried};
use super::sections::{Section, SectionKind};
use super::step::{Limits, Node, State, Step, Stepper};
use super::track::Track;
use crate::arm::{Arm, Elbow, Vec3};
use crate::error::{Error, Result};
use crate::path::HandPath;
use rayon::prelude::*;
use std::collections::BTreeSet;

/// Settings of the search (defaults in [`SearchConfig::default`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchConfig {
    /// Sample period, s.
    pub dt: f64,
    /// Fraction of tau_lim held back while planning.
    pub margin: f64,
    /// First constant hand speed tried, m/s (the paper's 0.15).
    pub initial_speed: f64,
    /// Speed step, m/s (the paper's 0.01).
    pub speed_step: f64,
    /// Bisection resolution on the speed, m/s.
    pub resolution: f64,
    /// Lowest speed tried before giving up, m/s.
    pub lowest_speed: f64,
    /// Initial edge-state spacing w = [w_Rx rad, w_Rv rad/s].
    pub grid: [f64; 2],
    /// Edge states with a path kept per section for the 8-neighbour expansion.
    pub keep: usize,
    /// x0 candidates tried per terminal edge state on an easy section.
    pub tries_per_terminal: usize,
    /// Sigma (1x3).
    pub sigma: [f64; 3],
}

impl Default for SearchConfig {
    fn default() -> Self {
        SearchConfig {
            dt: 1e-3,
            margin: 0.1,
            initial_speed: 0.15,
            speed_step: 0.01,
            resolution: 0.001,
            lowest_speed: 0.002,
            grid: [0.4, 2.0],
            keep: 12,
            tries_per_terminal: 6,
            sigma: crate::redundancy::SIGMA_HAND_ANGLE,
        }
    }
}

/// An edge state: (Rx, Rv) at a section switching point, on one elbow branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeState {
    /// Elbow branch.
    pub elbow: Elbow,
    /// The state.
    pub x: State,
}

/// Counters over a whole search.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct Stats {
    /// Speeds tried.
    pub speeds: usize,
    /// Edge states from which a difficult-section path was searched.
    pub edge_states: usize,
    /// Of those, paths that reached the section's end.
    pub survivors: usize,
    /// Easy-section connections attempted.
    pub connections: usize,
    /// Switching surfaces built.
    pub surfaces: usize,
}

/// A complete motion at one speed: the state at s = 0 and the Ra held on every interval.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// Elbow branch.
    pub elbow: Elbow,
    /// Hand speed, m/s.
    pub speed: f64,
    /// State at sample 0.
    pub start: State,
    /// Ra per interval 0..n, rad/s^2.
    pub ras: Vec<f64>,
}

/// Where the deepest failed attempt stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Arc length, m.
    pub s: f64,
    /// What bound.
    pub cause: String,
}

/// The outcome at one speed.
#[derive(Debug, Clone)]
pub struct Attempt {
    /// A complete motion, when one was found.
    pub chain: Option<Chain>,
    /// Per difficult section, edge states whose path was part of a motion from s0 (or, where
    /// none was, every edge state whose path survived the section).
    pub alive: Vec<Vec<EdgeState>>,
    /// The deepest failure, for diagnostics.
    pub failure: Option<Failure>,
}

/// A piece of motion from s0 to the end of a difficult section.
#[derive(Debug, Clone)]
struct Piece {
    prev: Option<usize>,
    start: Option<State>,
    ras: Vec<f64>,
    end: Node,
    edge: EdgeState,
}

/// The sample index of arc length s at speed sd.
fn sample_of(s: f64, sd: f64, dt: f64, n: usize) -> usize {
    ((s / (sd * dt)).round() as usize).min(n)
}

/// Sample ranges [k0, k1] of the sections at this speed (the last ends at the track's end).
fn sample_ranges(sections: &[Section], sd: f64, dt: f64, n: usize) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> =
        sections.iter().map(|s| (sample_of(s.s0, sd, dt, n), sample_of(s.s1, sd, dt, n))).collect();
    if let Some(last) = out.last_mut() {
        last.1 = n;
    }
    out
}

/// Context shared by the steps of one attempt.
struct AttemptCtx<'a> {
    arm: &'a Arm,
    track: &'a Track,
    limits: Limits,
    sigma: Vec3,
    config: &'a SearchConfig,
}

impl<'a> AttemptCtx<'a> {
    fn stepper(&self, elbow: Elbow) -> Stepper<'_> {
        Stepper {
            arm: self.arm,
            sigma: self.sigma,
            limits: self.limits,
            elbow,
            track: self.track,
        }
    }

    /// Difficult-section paths from every edge state (in parallel): (edge, start node, steps),
    /// and the deepest death.
    fn difficult(&self, edges: &[EdgeState], k0: usize, k1: usize) -> (Vec<(EdgeState, Node, Vec<Step>)>, Option<Dead>) {
        let results: Vec<_> = edges
            .par_iter()
            .map(|e| {
                let st = self.stepper(e.elbow);
                let node = st.node(k0, e.x).ok_or(Dead { k: k0, cause: "edge state outside the operational area".into() })?;
                find_path(&st, node, k1).map(|steps| (*e, node, steps))
            })
            .collect();
        let mut deepest: Option<Dead> = None;
        let mut alive = Vec::new();
        for r in results {
            match r {
                Ok(v) => alive.push(v),
                Err(d) if deepest.as_ref().is_none_or(|x| d.k > x.k) => deepest = Some(d),
                Err(_) => {}
            }
        }
        (alive, deepest)
    }

    /// Connects pieces ending at k0 to the difficult paths starting at k1 through the easy
    /// section between them; returns, per difficult path, the connection steps and the piece.
    /// Terminal edge states are tried nearest-first (to the pieces' own (18)-paths) until
    /// `keep` of them are connected: only those seed the next speed.
    fn easy(&self, pieces: &[Piece], starts: &[(EdgeState, Node, Vec<Step>)], tried: &mut Tried) -> Vec<Option<(usize, Vec<Step>)>> {
        let mut out = vec![None; starts.len()];
        let Some(k1) = starts.first().map(|s| s.1.k) else { return out };
        let refs: Vec<Option<BackPath>> = pieces
            .par_iter()
            .take(2 * self.config.keep)
            .map(|p| forward_reference(&self.stepper(p.edge.elbow), &p.end, k1))
            .collect();
        let ends: Vec<(usize, Elbow, State)> = refs
            .iter()
            .enumerate()
            .filter_map(|(i, r)| r.as_ref().and_then(|r| r.states.last()).map(|x| (i, pieces[i].edge.elbow, *x)))
            .collect();
        let dist = |a: &State, b: &State| (a.rx - b.rx).powi(2) + (0.1 * (a.rv - b.rv)).powi(2);
        let nearest = |e: &EdgeState| -> Vec<usize> {
            let mut c: Vec<(f64, usize)> = ends.iter().filter(|x| x.1 == e.elbow).map(|x| (dist(&x.2, &e.x), x.0)).collect();
            c.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            c.into_iter().map(|x| x.1).collect()
        };
        let mut order: Vec<(f64, usize)> = starts
            .iter()
            .enumerate()
            .map(|(i, (e, _, _))| (nearest(e).first().and_then(|&j| ends.iter().find(|x| x.0 == j)).map_or(f64::INFINITY, |x| dist(&x.2, &e.x)), i))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut connected = 0;
        for chunk in order.chunks(2 * rayon::current_num_threads().max(1)) {
            if connected >= self.config.keep {
                break;
            }
            let surfaces_allowed = tried.surfaces < self.config.keep;
            let results: Vec<_> = chunk
                .par_iter()
                .map(|&(_, i)| self.connect_one(pieces, &refs, &nearest(&starts[i].0), &starts[i], surfaces_allowed))
                .collect();
            for (&(_, i), (r, t)) in chunk.iter().zip(results) {
                tried.connections += t.connections;
                tried.surfaces += t.surfaces;
                connected += r.is_some() as usize;
                out[i] = r;
            }
        }
        out
    }

    /// Tries the nearest pieces, first by following their own (18)-paths steered onto x1, then
    /// (when allowed) through the switching surface of x1.
    fn connect_one(&self, pieces: &[Piece], refs: &[Option<BackPath>], order: &[usize], start: &(EdgeState, Node, Vec<Step>), surface: bool) -> (Option<(usize, Vec<Step>)>, Tried) {
        let (edge, x1, _) = start;
        let mut tried = Tried::default();
        let st = self.stepper(edge.elbow);
        let order = &order[..order.len().min(self.config.tries_per_terminal)];
        for &i in order {
            tried.connections += 1;
            let Some(reference) = &refs[i] else { continue };
            if let Some(steps) = follow_path(&st, reference, &pieces[i].end, &x1.x) {
                return (Some((i, steps)), tried);
            }
        }
        if !surface {
            return (None, tried);
        }
        let k0 = pieces[order.first().copied().unwrap_or(0)].end.k;
        tried.surfaces += 1;
        let surface = Surface::build(&st, k0, x1);
        for &i in order {
            tried.connections += 1;
            if let Some(steps) = connect(&st, &surface, &pieces[i].end, &x1.x) {
                return (Some((i, steps)), tried);
            }
        }
        (None, tried)
    }
}

fn ras_of(steps: &[Step]) -> impl Iterator<Item = f64> + '_ {
    steps.iter().map(|s| s.ra)
}

/// One speed: every section in order, chaining pieces from s0.
pub fn attempt(arm: &Arm, path: &HandPath, sections: &[Section], edges: &[Vec<EdgeState>], sd: f64, config: &SearchConfig, stats: &mut Stats) -> Attempt {
    let track = Track::constant_speed(path, sd, config.dt);
    let n = track.intervals();
    let ctx = AttemptCtx {
        arm,
        track: &track,
        limits: Limits::new(arm, config.margin),
        sigma: Vec3::from(config.sigma),
        config,
    };
    let ranges = sample_ranges(sections, sd, config.dt, n);
    let mut pieces: Vec<Piece> = Vec::new();
    let mut layer: Vec<usize> = Vec::new(); // pieces ending at the current boundary
    let mut alive_out = Vec::new();
    let mut failure: Option<(usize, String)> = None;
    let mut note = |k: usize, cause: String| {
        if failure.as_ref().is_none_or(|f| k > f.0) {
            failure = Some((k, cause));
        }
    };
    let mut d_index = 0;
    let mut tried = Tried::default();
    for (i, sec) in sections.iter().enumerate() {
        if sec.kind == SectionKind::Easy {
            continue;
        }
        let (k0, k1) = ranges[i];
        let edges_here = edges.get(d_index).map(Vec::as_slice).unwrap_or(&[]);
        d_index += 1;
        stats.edge_states += edges_here.len();
        let (survivors, dead) = ctx.difficult(edges_here, k0, k1);
        stats.survivors += survivors.len();
        if let Some(d) = dead {
            note(d.k, d.cause);
        }
        let preceded_by_easy = i > 0 && sections[i - 1].kind == SectionKind::Easy;
        let first = pieces.is_empty() && layer.is_empty() && i <= 1;
        let mut new_layer = Vec::new();
        if first {
            for (edge, node, steps) in &survivors {
                let st = ctx.stepper(edge.elbow);
                let (start, mut ras) = if preceded_by_easy {
                    match run_in(&st, node, 0) {
                        Some(bp) => (bp.states[0], bp.ras),
                        None => {
                            note(k0, "no free start reaches this edge state".into());
                            continue;
                        }
                    }
                } else {
                    (node.x, Vec::new())
                };
                ras.extend(ras_of(steps));
                let end = steps.last().map_or(*node, |s| s.next);
                pieces.push(Piece { prev: None, start: Some(start), ras, end, edge: *edge });
                new_layer.push(pieces.len() - 1);
            }
        } else {
            let from: Vec<Piece> = layer.iter().map(|&p| pieces[p].clone()).collect();
            let links = ctx.easy(&from, &survivors, &mut tried);
            for ((edge, node, steps), link) in survivors.iter().zip(links) {
                let Some((j, conn)) = link else {
                    note(sample_of(sections[i - 1].s0, sd, config.dt, n), "no connection on the easy section before this edge state".into());
                    continue;
                };
                let ras = ras_of(&conn).chain(ras_of(steps)).collect();
                let end = steps.last().map_or(*node, |s| s.next);
                pieces.push(Piece { prev: Some(layer[j]), start: None, ras, end, edge: *edge });
                new_layer.push(pieces.len() - 1);
            }
        }
        alive_out.push(if new_layer.is_empty() {
            survivors.iter().map(|s| s.0).collect()
        } else {
            new_layer.iter().map(|&p| pieces[p].edge).collect()
        });
        layer = new_layer;
        if layer.is_empty() {
            // nothing reaches past this section: the rest keeps its edge states unchanged
            for e in edges.iter().skip(d_index) {
                alive_out.push(e.clone());
            }
            break;
        }
    }
    stats.connections += tried.connections;
    stats.surfaces += tried.surfaces;
    let last_easy = sections.last().is_some_and(|s| s.kind == SectionKind::Easy);
    let chain = layer.iter().find_map(|&p| {
        let mut tail = Vec::new();
        if last_easy {
            let st = ctx.stepper(pieces[p].edge.elbow);
            tail = ras_of(&run_out(&st, &pieces[p].end, n)?).collect();
        }
        Some(assemble(&pieces, p, tail, sd))
    });
    if chain.is_none() && !layer.is_empty() {
        note(n, "no free end from the last difficult section".into());
    }
    Attempt {
        chain,
        alive: alive_out,
        failure: failure.map(|(k, cause)| Failure { s: track.samples[k.min(n)].s, cause }),
    }
}

/// Follows the pieces back from `last` to s0 and joins their Ra.
fn assemble(pieces: &[Piece], last: usize, tail: Vec<f64>, speed: f64) -> Chain {
    let mut order = vec![last];
    while let Some(prev) = pieces[*order.last().unwrap_or(&last)].prev {
        order.push(prev);
    }
    order.reverse();
    let first = &pieces[order[0]];
    let mut ras = Vec::new();
    for &i in &order {
        ras.extend_from_slice(&pieces[i].ras);
    }
    ras.extend(tail);
    Chain {
        elbow: first.edge.elbow,
        speed,
        start: first.start.unwrap_or(first.end.x),
        ras,
    }
}

/// The initial grid of edge states with spacing w over the operational area at sample k.
pub fn initial_edges<'a>(stepper_of: &dyn Fn(Elbow) -> Stepper<'a>, k: usize, w: [f64; 2]) -> Vec<EdgeState> {
    let mut out = Vec::new();
    let pi = std::f64::consts::PI;
    let n_rx = (2.0 * pi / w[0]).round() as usize;
    for elbow in Elbow::BOTH {
        let st = stepper_of(elbow);
        for i in 0..n_rx {
            let rx = -pi + (i as f64 + 0.5) * (2.0 * pi / n_rx as f64);
            let Some(probe) = st.node(k, State { rx, rv: 0.0 }).map(|n| n.point.config).or_else(|| {
                crate::redundancy::Configuration::new(st.arm, &st.sigma, &st.track.samples[k].task.r, rx, elbow).ok()
            }) else {
                continue;
            };
            let vb = probe.velocity_bounds(&st.track.samples[k].task.rd, &st.limits.velocity);
            let (lo, hi) = ((vb.lo / w[1]).ceil() as i64, (vb.hi / w[1]).floor() as i64);
            for j in lo..=hi {
                let x = State { rx, rv: j as f64 * w[1] };
                if st.node(k, x).is_some() {
                    out.push(EdgeState { elbow, x });
                }
            }
        }
    }
    out
}

/// The edge states that had a path plus their 8 neighbours at spacing w (deduplicated, in a
/// fixed order), from the best `keep` of them.
pub fn expand(alive: &[EdgeState], w: [f64; 2], keep: usize) -> Vec<EdgeState> {
    let mut seen = BTreeSet::new();
    let mut out = Vec::new();
    let key = |e: &EdgeState| ((e.elbow == Elbow::Negative) as i8, (e.x.rx / w[0] * 2.0).round() as i64, (e.x.rv / w[1] * 2.0).round() as i64);
    for e in alive.iter().take(keep) {
        for (di, dj) in [(0, 0), (-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)] {
            let n = EdgeState {
                elbow: e.elbow,
                x: State { rx: e.x.rx + di as f64 * w[0], rv: e.x.rv + dj as f64 * w[1] },
            };
            if seen.insert(key(&n)) {
                out.push(n);
            }
        }
    }
    out
}

/// Progress of a search, for a progress line.
pub trait Progress: Sync {
    /// Called before each speed is tried.
    fn speed(&self, sd: f64, edge_states: usize);
}

/// No progress output.
pub struct Quiet;
impl Progress for Quiet {
    fn speed(&self, _: f64, _: usize) {}
}

/// The result of a search.
#[derive(Debug, Clone)]
pub struct SearchResult {
    /// The fastest complete motion found.
    pub chain: Chain,
    /// Counters.
    pub stats: Stats,
}

/// Fig. 2 over the given sections.
pub fn search(arm: &Arm, path: &HandPath, sections: &[Section], config: &SearchConfig, progress: &dyn Progress) -> Result<SearchResult> {
    let mut stats = Stats::default();
    let limits = Limits::new(arm, config.margin);
    let sigma = Vec3::from(config.sigma);
    let n_difficult = sections.iter().filter(|s| s.kind == SectionKind::Difficult).count();
    let grid_at = |sd: f64| -> Vec<Vec<EdgeState>> {
        let track = Track::constant_speed(path, sd, config.dt);
        let n = track.intervals();
        let stepper_of = |elbow| Stepper { arm, sigma, limits, elbow, track: &track };
        sections
            .iter()
            .filter(|s| s.kind == SectionKind::Difficult)
            .map(|s| initial_edges(&stepper_of, sample_of(s.s0, sd, config.dt, n), config.grid))
            .collect()
    };
    let run = |sd: f64, edges: &[Vec<EdgeState>], stats: &mut Stats| {
        stats.speeds += 1;
        progress.speed(sd, edges.iter().map(Vec::len).sum());
        attempt(arm, path, sections, edges, sd, config, stats)
    };
    // a proper slow initial speed: halve until a motion exists
    let mut sd = config.initial_speed;
    let (mut best, mut alive) = loop {
        let edges = grid_at(sd);
        let a = run(sd, &edges, &mut stats);
        if let Some(chain) = a.chain {
            break (chain, a.alive);
        }
        if sd / 2.0 < config.lowest_speed {
            let f = a.failure.unwrap_or(Failure { s: 0.0, cause: "no edge state in the operational area".into() });
            return Err(Error::Infeasible { speed: sd, s: f.s, cause: f.cause });
        }
        sd /= 2.0;
    };
    let mut w = config.grid;
    let (mut lo, mut hi) = (sd, f64::INFINITY);
    let mut step = config.speed_step;
    while hi - lo > config.resolution + 1e-12 {
        w = [w[0] / 2.0, w[1] / 2.0];
        let edges: Vec<Vec<EdgeState>> = (0..n_difficult).map(|d| expand(&alive[d], w, config.keep)).collect();
        let next = if hi.is_finite() { 0.5 * (lo + hi) } else { lo + step };
        let a = run(next, &edges, &mut stats);
        match a.chain {
            Some(chain) => {
                best = chain;
                lo = next;
                alive = a.alive;
            }
            None => {
                hi = next;
                step = 0.0;
            }
        }
    }
    Ok(SearchResult { chain: best, stats })
}
