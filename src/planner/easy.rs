//! Path finding on an easy section (Section IV-B-2, Fig. 3 and Fig. 4): connect an initial edge
//! state x0 (sample k0) to a terminal edge state x1 (sample k1) through the switching surface.
//!
//! The surface is built backwards from x1: the accelerative path a (Ra near G_tau) and the
//! decelerative path b (Ra near F_tau), then from points of a and b the paths of minimum joint
//! torque norm (18), surface c. Forwards from x0: phase 1 drives with G_tau or F_tau towards the
//! surface; phase 2 lands on it (the surface between two neighbouring paths approximated by a
//! line, Fig. 4); phase 3 follows it (18) and then a or b to x1. The paths a and b use
//! Ra = F + 0.98 (G - F) and F + 0.02 (G - F) rather than the bounds themselves, so that the
//! follower keeps a little authority to correct the drift that interpolating between surface
//! paths leaves; the last samples are then adjusted so the path ends exactly on x1.

use super::model::{ArmModel, ModelPoint};
use super::step::{Choice, Node, State, Step, Stepper};

/// How far inside [F, G] the accelerative and decelerative paths run (fraction of G - F).
pub const BANG_MARGIN: f64 = 0.02;

/// A path built backwards: states at samples k_lo..=k_hi and the Ra held on each interval.
#[derive(Debug, Clone, PartialEq)]
pub struct BackPath {
    /// First sample reached (the path could not be extended below it).
    pub k_lo: usize,
    /// States at k_lo, k_lo + 1, ..., k_hi.
    pub states: Vec<State>,
    /// Ra on intervals k_lo.., one fewer than states, rad/s^2.
    pub ras: Vec<f64>,
}

impl BackPath {
    /// Last sample (the origin the path was grown from).
    pub fn k_hi(&self) -> usize {
        self.k_lo + self.states.len() - 1
    }
    /// State at sample k, if the path reaches it.
    pub fn at(&self, k: usize) -> Option<State> {
        k.checked_sub(self.k_lo)
            .and_then(|i| self.states.get(i).copied())
    }
}

/// Grows a path backwards from `origin` down to sample `k_stop` with Ra chosen by `choice`.
pub fn grow_back<A: ArmModel>(
    stepper: &Stepper<A>,
    origin: &Node<A::Point>,
    k_stop: usize,
    choice: Choice,
) -> BackPath {
    let mut states = vec![origin.x];
    let mut ras = Vec::new();
    let mut node = *origin;
    let mut jacobian = None;
    while node.k > k_stop {
        let Some((prev, step)) = stepper.step_back_with(&node, choice, &mut jacobian) else {
            break;
        };
        states.push(prev.x);
        ras.push(step.ra);
        node = prev;
    }
    states.reverse();
    ras.reverse();
    BackPath {
        k_lo: node.k,
        states,
        ras,
    }
}

/// The switching surface towards one terminal edge state, ordered from the decelerative side
/// to the accelerative side: b, the (18)-paths grown from b, the (18)-path from x1, those grown
/// from a, and a.
#[derive(Debug, Clone)]
pub struct Surface {
    /// Initial sample of the section.
    pub k0: usize,
    /// Terminal sample.
    pub k1: usize,
    /// Surface paths, ordered across the surface; every path ends on x1 when followed forwards
    /// (through a or b beyond its origin).
    pub paths: Vec<SurfacePath>,
}

/// One path of the surface, followed forwards to x1 through `tail` from its origin.
#[derive(Debug, Clone)]
pub struct SurfacePath {
    /// The (18)-path, or a or b themselves.
    pub head: BackPath,
    /// The a or b path it was grown from (empty for a, b and the path from x1).
    pub tail: Option<usize>,
}

/// Paths grown per side of the surface.
pub const SURFACE_PATHS_PER_SIDE: usize = 12;

impl Surface {
    /// Builds the surface towards `x1` over samples k0..=x1.k.
    pub fn build<A: ArmModel>(stepper: &Stepper<A>, k0: usize, x1: &Node<A::Point>) -> Surface {
        let a = grow_back(stepper, x1, k0, Choice::Fraction(1.0 - BANG_MARGIN));
        let b = grow_back(stepper, x1, k0, Choice::Fraction(BANG_MARGIN));
        let centre = grow_back(stepper, x1, k0, Choice::MinTorque);
        let mut paths = vec![SurfacePath {
            head: b.clone(),
            tail: None,
        }];
        let grown = |side: &BackPath, tail: usize| -> Vec<SurfacePath> {
            let span = side.k_hi() - side.k_lo;
            let stride = (span / SURFACE_PATHS_PER_SIDE).max(1);
            (1..=SURFACE_PATHS_PER_SIDE)
                .filter_map(|i| {
                    side.k_lo
                        .checked_add(i * stride)
                        .filter(|&j| j < side.k_hi())
                })
                .filter_map(|j| stepper.node(j, side.at(j)?))
                .map(|origin| SurfacePath {
                    head: grow_back(stepper, &origin, k0, Choice::MinTorque),
                    tail: Some(tail),
                })
                .collect()
        };
        // index 0 is b; the a path is appended last
        paths.extend(grown(&b, 0));
        paths.push(SurfacePath {
            head: centre,
            tail: None,
        });
        let mut from_a = grown(&a, usize::MAX);
        from_a.reverse();
        paths.extend(from_a);
        paths.push(SurfacePath {
            head: a,
            tail: None,
        });
        let a_index = paths.len() - 1;
        for p in paths.iter_mut().filter(|p| p.tail == Some(usize::MAX)) {
            p.tail = Some(a_index);
        }
        Surface {
            k0,
            k1: x1.k,
            paths,
        }
    }

    /// The surface at sample k: (path index, state) in order across the surface.
    fn cut(&self, k: usize) -> Vec<(usize, State)> {
        self.paths
            .iter()
            .enumerate()
            .filter_map(|(i, p)| p.head.at(k).map(|x| (i, x)))
            .collect()
    }

    /// Signed Rx distance of `x` from the surface at sample k, along Rx at the same Rv (the
    /// paper's phase-1 test), with the surface path nearest the crossing; `None` without surface.
    fn side(&self, k: usize, x: &State) -> Option<(f64, usize)> {
        let cut = self.cut(k);
        let mut best: Option<(f64, usize)> = None;
        for w in cut.windows(2) {
            let ((i0, p0), (i1, p1)) = (w[0], w[1]);
            let (lo, hi) = (p0.rv.min(p1.rv), p0.rv.max(p1.rv));
            if x.rv < lo || x.rv > hi || hi == lo {
                continue;
            }
            let lambda = (x.rv - p0.rv) / (p1.rv - p0.rv);
            let d = x.rx - (p0.rx + lambda * (p1.rx - p0.rx));
            let nearer = if lambda < 0.5 { i0 } else { i1 };
            if best.is_none_or(|(bd, _)| d.abs() < bd.abs()) {
                best = Some((d, nearer));
            }
        }
        best.or_else(|| {
            // the tip's Rv lies beyond the surface's range: compare with the nearest end
            cut.iter()
                .min_by(|a, b| (a.1.rv - x.rv).abs().total_cmp(&(b.1.rv - x.rv).abs()))
                .map(|(i, p)| (x.rx - p.rx, *i))
        })
    }

    /// The state and Ra that following path `i` forwards gives at sample k (k < k1).
    fn reference(&self, i: usize, k: usize) -> Option<(State, f64)> {
        let p = &self.paths[i];
        if k < p.head.k_hi() {
            let j = k.checked_sub(p.head.k_lo)?;
            return Some((p.head.states[j], p.head.ras[j]));
        }
        self.reference(p.tail?, k)
    }
}

/// Statistics of one connection attempt.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tried {
    /// Forward connections attempted.
    pub connections: usize,
    /// Surfaces built.
    pub surfaces: usize,
}

/// A reference motion to follow: state and Ra at sample k.
type Reference<'r> = &'r dyn Fn(usize) -> Option<(State, f64)>;

/// Follows `reference` from `node` to x1 with min-energy guidance on the deviation from it
/// (steering the deviation to x1 - reference(k1) by k1), then adjusts the last samples so the
/// path ends exactly on x1.
fn follow<A: ArmModel>(
    stepper: &Stepper<A>,
    reference: Reference,
    k1: usize,
    mut node: Node<A::Point>,
    x1: &State,
) -> Option<Vec<Step<A::Point>>> {
    let dt = stepper.track.dt;
    let end = reference(k1).map_or(*x1, |r| r.0);
    let window = 12usize.min(k1 - node.k);
    let mut steps = Vec::new();
    while node.k + window < k1 {
        let (r, ra_ref) = reference(node.k)?;
        // deviation as a double integrator y'' = dRa with y = dRx / (Sigma U)
        let t = (k1 - node.k) as f64 * dt;
        let y = (node.x.rx - r.rx) / node.point.sigma_u();
        let v = node.x.rv - r.rv;
        let (y1, v1) = ((x1.rx - end.rx) / node.point.sigma_u(), x1.rv - end.rv);
        // min-energy law reaching (y1, v1) at t: u = (6 (y1 - y - v t) - 2 t (v1 - v)) / t^2
        let u = (6.0 * (y1 - y - v * t) - 2.0 * t * (v1 - v)) / (t * t);
        let step = stepper.step(&node, Choice::Value(ra_ref + u))?;
        node = step.next;
        steps.push(step);
    }
    steps.extend(finish(stepper, reference, k1, &node, x1)?);
    Some(steps)
}

/// The last samples to x1: the reference Ra plus alpha + beta (j / (n - 1)), with (alpha, beta)
/// solved by Newton's method so the state at k1 is x1.
fn finish<A: ArmModel>(
    stepper: &Stepper<A>,
    reference: Reference,
    k1: usize,
    start: &Node<A::Point>,
    x1: &State,
) -> Option<Vec<Step<A::Point>>> {
    let n = k1 - start.k;
    let refs: Vec<f64> = (start.k..k1)
        .map(|k| reference(k).map(|r| r.1))
        .collect::<Option<_>>()?;
    let roll = |alpha: f64, beta: f64| -> Option<Vec<Step<A::Point>>> {
        let mut node = *start;
        let mut out = Vec::with_capacity(n);
        for (j, ra) in refs.iter().enumerate() {
            let ramp = if n > 1 {
                j as f64 / (n - 1) as f64
            } else {
                0.0
            };
            let step = stepper.step(&node, Choice::Value(ra + alpha + beta * ramp))?;
            node = step.next;
            out.push(step);
        }
        Some(out)
    };
    let residual = |steps: &[Step<A::Point>]| {
        let x = steps.last().map_or(start.x, |s| s.next.x);
        [x.rx - x1.rx, x.rv - x1.rv]
    };
    let (mut alpha, mut beta) = (0.0, 0.0);
    for _ in 0..8 {
        let steps = roll(alpha, beta)?;
        let r = residual(&steps);
        if r[0].abs() < 1e-11 && r[1].abs() < 1e-9 {
            return Some(steps);
        }
        let h = 1e-3;
        let ra_ = residual(&roll(alpha + h, beta)?);
        let rb_ = residual(&roll(alpha, beta + h)?);
        let jac = nalgebra::Matrix2::new(
            (ra_[0] - r[0]) / h,
            (rb_[0] - r[0]) / h,
            (ra_[1] - r[1]) / h,
            (rb_[1] - r[1]) / h,
        );
        let delta = jac.try_inverse()? * nalgebra::Vector2::new(r[0], r[1]);
        alpha -= delta[0];
        beta -= delta[1];
    }
    None
}

/// The natural path forwards from x0 to sample k1 ([`run_out`]): the reference of [`follow_path`].
pub fn forward_reference<A: ArmModel>(
    stepper: &Stepper<A>,
    x0: &Node<A::Point>,
    k1: usize,
) -> Option<BackPath> {
    let steps = run_out(stepper, x0, k1)?;
    let mut states = vec![x0.x];
    states.extend(steps.iter().map(|s| s.next.x));
    Some(BackPath {
        k_lo: x0.k,
        states,
        ras: steps.iter().map(|s| s.ra).collect(),
    })
}

/// Fast path: from x0 follow its own natural path, steered onto x1 by the end.
pub fn follow_path<A: ArmModel>(
    stepper: &Stepper<A>,
    reference: &BackPath,
    x0: &Node<A::Point>,
    x1: &State,
) -> Option<Vec<Step<A::Point>>> {
    let at = |k: usize| -> Option<(State, f64)> {
        let i = k.checked_sub(reference.k_lo)?;
        Some((
            *reference.states.get(i)?,
            reference.ras.get(i).copied().unwrap_or(0.0),
        ))
    };
    follow(stepper, &at, reference.k_hi(), *x0, x1)
}

/// Phase 1 forwards from `x0`: Ra = G where the tip lies below the surface in Rx, F above,
/// until the tip crosses it; then phase 2 lands on it (bisection on Ra over the crossing
/// interval) and phase 3 follows it to x1.
pub fn connect<A: ArmModel>(
    stepper: &Stepper<A>,
    surface: &Surface,
    x0: &Node<A::Point>,
    x1: &State,
) -> Option<Vec<Step<A::Point>>> {
    let mut node = *x0;
    let mut steps = Vec::new();
    let (mut d, _) = surface.side(node.k, &node.x)?;
    while node.k < surface.k1 {
        let choice = Choice::Fraction(if d < 0.0 { 1.0 } else { 0.0 });
        let step = stepper.step(&node, choice)?;
        let (d_next, _) = surface.side(step.next.k, &step.next.x)?;
        if d_next.signum() != d.signum() || d_next == 0.0 {
            let (landing, i) = land(stepper, surface, &node, &step)?;
            steps.push(landing);
            let reference = |k: usize| surface.reference(i, k);
            steps.extend(follow(stepper, &reference, surface.k1, landing.next, x1)?);
            return Some(steps);
        }
        d = d_next;
        node = step.next;
        steps.push(step);
    }
    None
}

/// Phase 2: the Ra over the crossing interval that puts the tip on the surface (bisection
/// between the bang value and the other bound), and the surface path nearest the landing point.
fn land<A: ArmModel>(
    stepper: &Stepper<A>,
    surface: &Surface,
    node: &Node<A::Point>,
    bang: &Step<A::Point>,
) -> Option<(Step<A::Point>, usize)> {
    let side_of = |step: &Step<A::Point>| surface.side(step.next.k, &step.next.x);
    let (d_bang, _) = side_of(bang)?;
    let (mut lo, mut hi) = (bang.bounds.lo, bang.bounds.hi);
    // keep `hi` on the bang side
    if (bang.ra - lo).abs() < (bang.ra - hi).abs() {
        std::mem::swap(&mut lo, &mut hi);
    }
    let mut best = (*bang, side_of(bang)?.1);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        let step = stepper.step(node, Choice::Value(mid))?;
        let (d, i) = side_of(&step)?;
        best = (step, i);
        if d.signum() == d_bang.signum() {
            hi = mid;
        } else {
            lo = mid;
        }
        if d.abs() < 1e-12 {
            break;
        }
    }
    Some(best)
}

/// The natural path forwards from x0 to sample k_end: Ra = 0 (minimum joint-acceleration norm)
/// wherever that is admissible, the nearest admissible value elsewhere. Used for an easy section
/// that ends the path (free end) and as the reference followed across easy sections.
pub fn run_out<A: ArmModel>(
    stepper: &Stepper<A>,
    x0: &Node<A::Point>,
    k_end: usize,
) -> Option<Vec<Step<A::Point>>> {
    let mut node = *x0;
    let mut steps = Vec::new();
    while node.k < k_end {
        let step = stepper.step(&node, Choice::Value(0.0))?;
        node = step.next;
        steps.push(step);
    }
    Some(steps)
}

/// Backward path from x1 to sample k0 for an easy section that starts the path (free start):
/// the natural path (Ra = 0 where admissible), then (18), then the accelerative and
/// decelerative paths. Returns the path forwards.
pub fn run_in<A: ArmModel>(
    stepper: &Stepper<A>,
    x1: &Node<A::Point>,
    k0: usize,
) -> Option<BackPath> {
    [
        Choice::Value(0.0),
        Choice::MinTorque,
        Choice::Fraction(1.0 - BANG_MARGIN),
        Choice::Fraction(BANG_MARGIN),
    ]
    .into_iter()
    .map(|c| grow_back(stepper, x1, k0, c))
    .find(|p| p.k_lo == k0)
}
