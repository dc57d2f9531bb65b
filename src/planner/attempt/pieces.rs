//! What an attempt chains and how it orders it: a piece of motion through a difficult section
//! (`Piece`), how an edge state is reached (`Link`, `Arrival`, `Entry`, `Pieces`) and what
//! trying it gave (`EdgeTry`), a section's samples (`Span`, `section_samples`), the edge states'
//! nearest pieces and their order (`dist`, `nearest_pieces`, `by_rank`), and the chain from s0
//! joined from the pieces (`assemble`).

use crate::error::stop::Failure;
use crate::plan::Section;
use crate::planner::chain::{sample_of, Chain, EdgeState};
use crate::planner::easy::{BackPath, Tried};
use crate::planner::step::{Node, State};

/// A piece of motion from s0 to the end of a difficult section.
#[derive(Debug, Clone)]
pub(super) struct Piece<P> {
    pub(super) prev: Option<usize>,
    pub(super) start: Option<State>,
    pub(super) ras: Vec<f64>,
    pub(super) end: Node<P>,
    pub(super) edge: EdgeState,
}

/// How the motion reaches an edge state: the piece before it, or the start state at s0, and
/// the Ra of every interval before the section.
pub(super) struct Link {
    /// The arena index of the previous piece (None from s0).
    pub(super) prev: Option<usize>,
    /// The state at s0, rad and rad/s (None when a previous piece is given).
    pub(super) start: Option<State>,
    /// Ra per interval from `start` (or the previous piece's end) to the section, rad/s^2.
    pub(super) ras: Vec<f64>,
}

/// The outcome of one edge state (`Ctx::try_edge`).
pub(super) struct EdgeTry<P> {
    /// The piece through the section, or where and why it stopped.
    pub(super) piece: Result<Piece<P>, Failure>,
    /// Whether the difficult path got through the section (the paper's survivors).
    pub(super) survived: bool,
    /// Connections and surfaces tried.
    pub(super) tried: Tried,
}

/// The pieces an edge state may connect back to, nearest first (indices into [`Pieces`]), and
/// whether a switching surface may still be built for it.
#[derive(Clone, Copy)]
pub(super) struct Nearest<'a> {
    /// Indices into the entry's pieces, nearest first.
    pub(super) order: &'a [usize],
    /// Whether the connection may go through a switching surface (Fig. 4).
    pub(super) surface_ok: bool,
}

/// How a difficult section is entered.
pub(super) enum Entry<'p, P> {
    /// From rest-free s0 through an easy section (`true`) or directly at s0 (`false`).
    Start { through_easy: bool },
    /// From these pieces through the easy section before it.
    From(Pieces<'p, P>),
}

/// The pieces that reach the end of the previous difficult section: arena indices and each
/// one's natural path (forward reference) over the easy section.
pub(super) struct Pieces<'p, P> {
    /// Every piece of the attempt so far.
    pub(super) arena: &'p [Piece<P>],
    /// Indices into `arena` of the pieces that reach the section.
    pub(super) ids: &'p [usize],
    /// Per id, its natural path to the section's start (None where it breaks a limit).
    pub(super) refs: Vec<Option<BackPath>>,
}

/// One difficult section as an attempt runs it: samples k0..k1 and how it is entered.
#[derive(Clone, Copy)]
pub(super) struct Span<'e, P> {
    /// First sample of the section.
    pub(super) k0: usize,
    /// Last sample of the section (n for the last one).
    pub(super) k1: usize,
    /// How the section is entered.
    pub(super) entry: &'e Entry<'e, P>,
}

/// Squared distance between states, Rv weighted by 0.1 s.
pub(super) fn dist(a: &State, b: &State) -> f64 {
    (a.rx - b.rx).powi(2) + (0.1 * (a.rv - b.rv)).powi(2)
}

/// The first and last sample of section i at speed sd (m/s), time step dt (s), n intervals;
/// the last section runs to the path's end.
pub(super) fn section_samples(
    sections: &[Section],
    i: usize,
    sd: f64,
    dt: f64,
    n: usize,
) -> (usize, usize) {
    let k0 = sample_of(sections[i].s0, sd, dt, n);
    if i + 1 == sections.len() {
        (k0, n)
    } else {
        (k0, sample_of(sections[i].s1, sd, dt, n))
    }
}

/// How a natural arrival was reached.
#[derive(Debug, Clone)]
pub(super) enum Arrival {
    /// Along the reference (natural path) of piece `ids[j]`.
    FromPiece(usize),
    /// From this state at s0 (at rest in Rv) with these Ra.
    FromStart { start: State, ras: Vec<f64> },
}

/// For each edge state, the pieces of `entry` on its branch nearest it (by the end of their
/// natural path), nearest first; none when the section is entered from s0.
pub(super) fn nearest_pieces<P>(entry: &Entry<P>, edges: &[EdgeState]) -> Vec<Vec<usize>> {
    edges
        .iter()
        .map(|e| match entry {
            Entry::From(Pieces { arena, ids, refs }) => {
                let mut c: Vec<(f64, usize)> = (0..ids.len())
                    .filter(|&j| arena[ids[j]].edge.elbow == e.elbow)
                    .filter_map(|j| {
                        refs[j]
                            .as_ref()
                            .and_then(|r| r.states.last())
                            .map(|x| (dist(x, &e.x), j))
                    })
                    .collect();
                c.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                c.into_iter().map(|x| x.1).collect()
            }
            Entry::Start { .. } => Vec::new(),
        })
        .collect()
}

/// The edge states in the order they are tried: by the distance to their nearest piece
/// (ties by index), as (distance, index); all at distance 0 from s0.
pub(super) fn by_rank<P>(
    entry: &Entry<P>,
    edges: &[EdgeState],
    nearest: &[Vec<usize>],
) -> Vec<(f64, usize)> {
    let rank = |i: usize| match entry {
        Entry::From(Pieces { refs, .. }) => nearest[i]
            .first()
            .and_then(|&j| refs[j].as_ref())
            .and_then(|r| r.states.last())
            .map_or(f64::INFINITY, |x| dist(x, &edges[i].x)),
        Entry::Start { .. } => 0.0,
    };
    let mut order: Vec<(f64, usize)> = (0..edges.len()).map(|i| (rank(i), i)).collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    order
}

/// Follows the pieces back from `last` to s0 and joins their Ra.
pub(super) fn assemble<P>(arena: &[Piece<P>], last: usize, tail: Vec<f64>, speed: f64) -> Chain {
    let mut order = vec![last];
    let mut at = last;
    while let Some(prev) = arena[at].prev {
        order.push(prev);
        at = prev;
    }
    order.reverse();
    let first = &arena[order[0]];
    let mut ras: Vec<f64> = order
        .iter()
        .flat_map(|&i| arena[i].ras.iter().copied())
        .collect();
    ras.extend(tail);
    Chain {
        elbow: first.edge.elbow,
        speed,
        start: first.start.unwrap_or(first.end.x),
        ras,
    }
}
