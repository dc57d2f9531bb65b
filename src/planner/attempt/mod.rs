//! One speed of Fig. 2: path finding on every difficult section from its edge states and the
//! connections over the easy sections between them, chained from s0 to s1.
//!
//! Sections are taken in order. For each difficult section its edge states are tried nearest
//! first (to where the motion so far can go: the (18)-paths of the pieces that reach the
//! section), each with its difficult path (15) and its connection back (Fig. 3, Fig. 4), until
//! `keep` of them join the motion: only those seed the next speed, so the rest need no search.

use super::chain::{Chain, EdgeState, Stats};
use super::config::SearchConfig;
use super::difficult::find_path_or_natural;
use super::easy::{connect, follow_path, forward_reference, run_in, run_out, Surface, Tried};
use super::model::{ArmModel, VectorOf};
use super::motion::{first_with_ramps, ramp_in_feasible, Generated};
use super::problem::{start_grid, Problem};
use super::progress::Progress;
use super::step::{Node, State, Step, Stepper};
use super::track::Track;
use crate::arm::{Elbow, Vec3};
use crate::error::stop::{Failure, Stop};
use crate::plan::{Section, SectionKind};
use pieces::{
    assemble, by_rank, nearest_pieces, section_samples, Arrival, EdgeTry, Entry, Link, Nearest,
    Piece, Pieces, Span,
};
use rayon::prelude::*;

mod pieces;

/// The outcome at one speed.
#[derive(Debug, Clone)]
pub struct Attempt<V = Vec3> {
    /// A complete motion (its chain and the motion generated with ramps), when one was found.
    pub generated: Option<Generated<V>>,
    /// Per difficult section, the edge states whose path joined the motion from s0 (the
    /// previous ones where the search did not get that far).
    pub alive: Vec<Vec<EdgeState>>,
    /// The deepest failure, for diagnostics.
    pub failure: Option<Failure>,
}

struct Ctx<'a, A: ArmModel> {
    problem: &'a Problem<'a, A>,
    track: &'a Track,
    config: &'a SearchConfig,
}

impl<A: ArmModel> Ctx<'_, A> {
    /// The pieces `ids` of `arena` that reach sample k0, with their natural paths over the
    /// easy section before it (their forward references).
    fn pieces<'p>(
        &self,
        arena: &'p [Piece<A::Point>],
        ids: &'p [usize],
        k0: usize,
    ) -> Pieces<'p, A::Point> {
        let refs = ids
            .par_iter()
            .map(|&p| forward_reference(&self.stepper(arena[p].edge.elbow), &arena[p].end, k0))
            .collect();
        Pieces { arena, ids, refs }
    }

    /// The complete chains at speed sd (m/s) of the pieces `ids` that end the last difficult
    /// section: with the natural path to the free end when an easy section follows
    /// (`last_easy`).
    fn free_ends(
        &self,
        arena: &[Piece<A::Point>],
        ids: &[usize],
        last_easy: bool,
        sd: f64,
    ) -> Vec<Chain> {
        let n = self.track.intervals();
        ids.iter()
            .filter_map(|&p| {
                let tail = if last_easy {
                    let st = self.stepper(arena[p].edge.elbow);
                    run_out(&st, &arena[p].end, n)?
                        .iter()
                        .map(|s| s.ra)
                        .collect()
                } else {
                    Vec::new()
                };
                Some(assemble(arena, p, tail, sd))
            })
            .collect()
    }

    /// Why an attempt that got to the end found no motion: no natural path (no difficult
    /// section), no free end from the last one, or no ramps for the complete motions.
    fn no_motion(&self, no_difficult: bool, none_complete: bool) -> Failure {
        let n = self.track.intervals();
        match (no_difficult, none_complete) {
            (true, true) => self.at(n, Stop::NoNaturalPath),
            (_, true) => self.at(n, Stop::NoFreeEnd),
            _ => self.at(0, Stop::NoRamps),
        }
    }

    /// A failure at sample k of the track.
    fn at(&self, k: usize, stop: Stop) -> Failure {
        let n = self.track.intervals();
        Failure {
            s: self.track.samples[k.min(n)].s,
            stop,
        }
    }

    fn stepper(&self, elbow: Elbow) -> Stepper<'_, A> {
        self.problem.stepper(self.track, elbow)
    }

    /// One edge state: its difficult path from k0 to k1, then its connection back to s0.
    fn try_edge(
        &self,
        edge: &EdgeState,
        arrival: Option<&Arrival>,
        span: Span<A::Point>,
        nearest: Nearest,
    ) -> EdgeTry<A::Point> {
        let Span { k0, k1, entry } = span;
        let mut tried = Tried::default();
        let st = self.stepper(edge.elbow);
        let stopped = |k: usize, stop: Stop, survived: bool, tried: Tried| EdgeTry {
            piece: Err(self.at(k, stop)),
            survived,
            tried,
        };
        let Some(node) = st.node(k0, edge.x) else {
            return stopped(k0, Stop::OutsideOperationalArea, false, tried);
        };
        let steps = match find_path_or_natural(&st, node, k1) {
            Ok(s) => s,
            Err(f) => {
                return EdgeTry {
                    piece: Err(f),
                    survived: false,
                    tried,
                }
            }
        };
        let end = steps.last().map_or(node, |s| s.next);
        let link = self.link(&st, entry, arrival, &node, nearest, &mut tried);
        let Some(Link {
            prev,
            start,
            mut ras,
        }) = link
        else {
            return stopped(k0, Stop::NoConnection, true, tried);
        };
        ras.extend(steps.iter().map(|s| s.ra));
        // a start the ramp from rest cannot reach is no start (not even one at Rv = 0: at speed
        // the limits may force Rv to change at s0 faster than a ramp can follow)
        let reachable = start.is_none_or(|start| {
            st.node(0, start).is_some_and(|n| {
                ramp_in_feasible(
                    self.problem.path,
                    &st,
                    &n,
                    self.track.samples[0].sd,
                    &self.config.ramp,
                )
            })
        });
        if !reachable {
            return stopped(0, Stop::NoRampToStart, true, tried);
        }
        let piece = Piece {
            prev,
            start,
            ras,
            end,
            edge: *edge,
        };
        EdgeTry {
            piece: Ok(piece),
            survived: true,
            tried,
        }
    }

    /// How the motion reaches `node` (an edge state at the section's first sample): from s0
    /// directly, through the first easy section, along a piece's natural arrival, or by a
    /// connection back to the nearest pieces (`order`).
    fn link(
        &self,
        st: &Stepper<A>,
        entry: &Entry<A::Point>,
        arrival: Option<&Arrival>,
        node: &Node<A::Point>,
        nearest: Nearest,
        tried: &mut Tried,
    ) -> Option<Link> {
        let from_start = |start: State, ras: Vec<f64>| Link {
            prev: None,
            start: Some(start),
            ras,
        };
        let from_piece = |id: usize, ras: Vec<f64>| Link {
            prev: Some(id),
            start: None,
            ras,
        };
        match (entry, arrival) {
            (Entry::Start { .. }, Some(Arrival::FromStart { start, ras })) => {
                Some(from_start(*start, ras.clone()))
            }
            (
                Entry::Start {
                    through_easy: false,
                },
                _,
            ) => Some(from_start(node.x, Vec::new())),
            (Entry::Start { through_easy: true }, _) => {
                run_in(st, node, 0).map(|bp| from_start(bp.states[0], bp.ras))
            }
            (Entry::From(Pieces { ids, refs, .. }), Some(Arrival::FromPiece(j))) => refs[*j]
                .as_ref()
                .map(|r| from_piece(ids[*j], r.ras.clone())),
            (Entry::From(pieces), _) => self
                .connect_back(pieces, nearest, node, st.elbow, tried)
                .map(|(j, conn)| from_piece(pieces.ids[j], conn.iter().map(|s| s.ra).collect())),
        }
    }

    /// Connects the nearest pieces to x1: first by following their own (18)-paths steered onto
    /// x1, then (when allowed) through the switching surface of x1.
    fn connect_back(
        &self,
        pieces: &Pieces<A::Point>,
        nearest: Nearest,
        x1: &Node<A::Point>,
        elbow: Elbow,
        tried: &mut Tried,
    ) -> Option<(usize, Vec<Step<A::Point>>)> {
        let Pieces { arena, ids, refs } = pieces;
        let st = self.stepper(elbow);
        let Nearest { order, surface_ok } = nearest;
        let order = &order[..order.len().min(self.config.tries_per_terminal)];
        for &j in order {
            tried.connections += 1;
            let Some(reference) = &refs[j] else { continue };
            if let Some(steps) = follow_path(&st, reference, &arena[ids[j]].end, &x1.x) {
                return Some((j, steps));
            }
        }
        if !surface_ok || order.is_empty() {
            return None;
        }
        tried.surfaces += 1;
        let surface = Surface::build(&st, arena[ids[order[0]]].end.k, x1);
        for &j in order {
            tried.connections += 1;
            if let Some(steps) = connect(&st, &surface, &arena[ids[j]].end, &x1.x) {
                return Some((j, steps));
            }
        }
        None
    }
}

/// One speed sd (m/s): every section in order, chaining pieces from s0; `edges` holds the
/// edge states of each difficult section (Rx rad, Rv rad/s).
pub fn attempt<A: ArmModel>(
    problem: &Problem<A>,
    sections: &[Section],
    edges: &[Vec<EdgeState>],
    sd: f64,
    config: &SearchConfig,
    stats: &mut Stats,
    progress: &dyn Progress,
) -> Attempt<VectorOf<A::Point>> {
    let track = problem.track(sd);
    let n = track.intervals();
    let ctx = Ctx {
        problem,
        track: &track,
        config,
    };
    let mut arena: Vec<Piece<A::Point>> = Vec::new();
    let mut layer: Vec<usize> = Vec::new();
    let mut alive_out: Vec<Vec<EdgeState>> = Vec::new();
    let mut failure: Option<Failure> = None;
    let mut tried = Tried::default();
    let difficult: Vec<usize> = (0..sections.len())
        .filter(|&i| sections[i].kind == SectionKind::Difficult)
        .collect();
    for (d, &i) in difficult.iter().enumerate() {
        let (k0, k1) = section_samples(sections, i, sd, problem.dt, n);
        let edges_here = edges.get(d).map(Vec::as_slice).unwrap_or(&[]);
        let entry = if d == 0 {
            Entry::Start {
                through_easy: i > 0,
            }
        } else {
            Entry::From(ctx.pieces(&arena, &layer, k0))
        };
        // edge states where the motion so far arrives on its own, beside the grid
        let arrivals = natural_arrivals(&ctx, &entry, k0);
        let span = Span {
            k0,
            k1,
            entry: &entry,
        };
        let (pieces, f) = run_layer(&ctx, &arrivals, edges_here, span, stats, &mut tried);
        if let Some(f) = f.filter(|f| failure.as_ref().is_none_or(|g| f.s > g.s)) {
            failure = Some(f);
        }
        progress.section(sd, d + 1, difficult.len(), pieces.len());
        alive_out.push(pieces.iter().map(|p| p.edge).collect());
        layer = (arena.len()..arena.len() + pieces.len()).collect();
        arena.extend(pieces);
        if layer.is_empty() {
            alive_out.pop();
            alive_out.extend(edges.iter().skip(d).cloned());
            break;
        }
    }
    stats.connections += tried.connections;
    stats.surfaces += tried.surfaces;
    let last_easy = sections.last().is_some_and(|s| s.kind == SectionKind::Easy);
    let complete: Vec<Chain> = if difficult.is_empty() {
        natural_chains(&ctx, sd, n)
    } else {
        ctx.free_ends(&arena, &layer, last_easy, sd)
    };
    // a motion counts only when its ramps from and to rest keep the limits too
    let chain = first_with_ramps(problem, &complete);
    if chain.is_none() && (!layer.is_empty() || difficult.is_empty()) {
        failure = Some(ctx.no_motion(difficult.is_empty(), complete.is_empty()));
    }
    Attempt {
        generated: chain,
        alive: alive_out,
        failure,
    }
}

/// Initial Rx values per branch for the natural arrivals at the first difficult section.
pub const ARRIVAL_GRID: usize = 72;

/// States at sample k0 where natural paths (Ra = 0 where admissible) arrive: from the pieces
/// that reach the easy section before k0 (their references), or, for the first difficult
/// section, from a grid of Rx at s0 with Rv = 0 (kept only where a ramp from rest reaches the
/// start: see `try_edge`).
fn natural_arrivals<A: ArmModel>(
    ctx: &Ctx<A>,
    entry: &Entry<A::Point>,
    k0: usize,
) -> Vec<(EdgeState, Arrival)> {
    match entry {
        Entry::From(Pieces { arena, ids, refs }) => (0..ids.len())
            .filter_map(|j| {
                let x = *refs[j].as_ref()?.states.last()?;
                Some((
                    EdgeState {
                        elbow: arena[ids[j]].edge.elbow,
                        x,
                    },
                    Arrival::FromPiece(j),
                ))
            })
            .collect(),
        Entry::Start { .. } => {
            let starts = start_grid(ARRIVAL_GRID);
            starts
                .par_iter()
                .filter_map(|&(elbow, rx)| {
                    let st = ctx.stepper(elbow);
                    let start = State { rx, rv: 0.0 };
                    let node = st.node(0, start)?;
                    let steps = run_out(&st, &node, k0)?;
                    let x = steps.last().map_or(node.x, |s| s.next.x);
                    Some((
                        EdgeState { elbow, x },
                        Arrival::FromStart {
                            start,
                            ras: steps.iter().map(|s| s.ra).collect(),
                        },
                    ))
                })
                .collect()
        }
    }
}

/// Tries the edge states of one difficult section, nearest first, in parallel chunks, until
/// `keep` of them join the motion. Returns the new pieces and the deepest failure.
fn run_layer<A: ArmModel>(
    ctx: &Ctx<A>,
    arrivals: &[(EdgeState, Arrival)],
    grid: &[EdgeState],
    span: Span<A::Point>,
    stats: &mut Stats,
    tried: &mut Tried,
) -> (Vec<Piece<A::Point>>, Option<Failure>) {
    let entry = span.entry;
    // natural arrivals first, then the grid
    let edges: Vec<EdgeState> = arrivals
        .iter()
        .map(|a| a.0)
        .chain(grid.iter().copied())
        .collect();
    let edges = &edges[..];
    let arrival_of = |i: usize| arrivals.get(i).map(|a| &a.1);
    let nearest = nearest_pieces(entry, edges);
    let order = by_rank(entry, edges, &nearest);
    let mut pieces = Vec::new();
    let mut failure: Option<Failure> = None;
    let chunk = 2 * rayon::current_num_threads().max(1);
    for group in order.chunks(chunk) {
        if pieces.len() >= ctx.config.keep {
            break;
        }
        let surface_ok = tried.surfaces < ctx.config.keep;
        let results: Vec<_> = group
            .par_iter()
            .map(|&(_, i)| {
                let near = Nearest {
                    order: &nearest[i],
                    surface_ok,
                };
                ctx.try_edge(&edges[i], arrival_of(i), span, near)
            })
            .collect();
        for EdgeTry {
            piece,
            survived,
            tried: t,
        } in results
        {
            stats.edge_states += 1;
            stats.survivors += survived as usize;
            tried.connections += t.connections;
            tried.surfaces += t.surfaces;
            match piece {
                Ok(p) => pieces.push(p),
                Err(f) if failure.as_ref().is_none_or(|g| f.s > g.s) => failure = Some(f),
                Err(_) => {}
            }
        }
    }
    (pieces, failure)
}

/// A path without a difficult section is one easy section: the complete motions are the
/// natural paths (Ra = 0) from the start grid of [`natural_arrivals`] to the end (sample n).
fn natural_chains<A: ArmModel>(ctx: &Ctx<A>, sd: f64, n: usize) -> Vec<Chain> {
    let whole = Entry::Start { through_easy: true };
    natural_arrivals(ctx, &whole, n)
        .into_iter()
        .filter_map(|(edge, arrival)| match arrival {
            Arrival::FromStart { start, ras } => Some(Chain {
                elbow: edge.elbow,
                speed: sd,
                start,
                ras,
            }),
            Arrival::FromPiece(_) => None,
        })
        .collect()
}
