//! The planner's parts against properties that can fail: a backward step undone by a forward
//! step of (10); a path grown backwards replayed forwards; the evaluation function (15) built
//! from the velocity bounds for its first term and the torque room for its second; the
//! 8-neighbour expansion; the viable sets' lookup between bins; and the work counters of the
//! partitioned search against the whole-path one.

use crate::common;

use redundant_plan::arm::{Arm, Elbow};
use redundant_plan::path::HandPath;
use redundant_plan::planner::difficult::evaluation;
use redundant_plan::planner::easy::grow_back;
use redundant_plan::planner::optimal::grid::{bin_rx, lookup, Cell, Front};
use redundant_plan::planner::problem::rx_grid;
use redundant_plan::planner::search::expand;
use redundant_plan::planner::step::{Choice, State, Stepper};
use redundant_plan::planner::track::Track;
use redundant_plan::planner::{EdgeState, Problem, SearchConfig};

fn frame() -> HandPath {
    HandPath::from_file(&common::root().join("paths/frame.json")).unwrap()
}

#[test]
fn a_backward_step_is_undone_by_a_forward_step() {
    let (_, arm) = common::load();
    let path = frame();
    let config = SearchConfig::default();
    let problem = redundant_plan::robot::table1::problem(&arm, &path, &config);
    let track = problem.track(0.2);
    let mut checked = 0;
    for elbow in Elbow::BOTH {
        let st = problem.stepper(&track, elbow);
        for k in (1..track.intervals()).step_by(97) {
            for rx in rx_grid(12) {
                let Some(to) = st.node(k, State { rx, rv: 0.3 }) else {
                    continue;
                };
                let Some((from, step)) = st.step_back(&to, Choice::Value(0.0)) else {
                    continue;
                };
                assert_eq!(from.k + 1, k);
                let again = st
                    .step(&from, Choice::Exact(step.ra))
                    .expect("the Ra found backwards is admissible forwards");
                let (ex, ev) = (again.next.x.rx - rx, again.next.x.rv - 0.3);
                assert!(
                    ex.abs() < 1e-9 && ev.abs() < 1e-7,
                    "k {k}: {ex:e} rad, {ev:e} rad/s"
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 40, "only {checked} backward steps checked");
}

/// Runs `f` with the frame's problem (default settings), its track at 0.2 m/s and the stepper
/// of the positive elbow branch.
fn on_frame(f: impl FnOnce(&Problem<Arm>, &Track, &Stepper<Arm>)) {
    let (_, arm) = common::load();
    let path = frame();
    let problem = redundant_plan::robot::table1::problem(&arm, &path, &SearchConfig::default());
    let track = problem.track(0.2);
    let st = problem.stepper(&track, Elbow::Positive);
    f(&problem, &track, &st);
}

#[test]
fn a_path_grown_backwards_replays_forwards() {
    on_frame(|_, _, st| replays(st));
}

fn replays(st: &Stepper<Arm>) {
    let mut checked = 0;
    for rx in rx_grid(8) {
        let Some(origin) = st.node(600, State { rx, rv: 0.0 }) else {
            continue;
        };
        for choice in [Choice::Value(0.0), Choice::MinTorque] {
            let back = grow_back(st, &origin, 400, choice);
            assert_eq!(back.k_hi(), 600);
            assert!(back.k_lo >= 400 && back.states.len() == back.ras.len() + 1);
            let mut node = st.node(back.k_lo, back.states[0]).expect("its first state");
            for (i, &ra) in back.ras.iter().enumerate() {
                node = st.step(&node, Choice::Exact(ra)).expect("replays").next;
                let want = back.states[i + 1];
                assert!(
                    (node.x.rx - want.rx).abs() < 1e-8 && (node.x.rv - want.rv).abs() < 1e-6,
                    "sample {}: {:?} against {want:?}",
                    node.k,
                    node.x
                );
            }
            checked += back.ras.len();
        }
    }
    assert!(checked >= 200, "only {checked} intervals replayed");
}

#[test]
fn the_evaluation_is_the_velocity_margin_term_plus_the_torque_room_term() {
    on_frame(evaluation_terms);
}

fn evaluation_terms(problem: &Problem<Arm>, track: &Track, st: &Stepper<Arm>) {
    let mut checked = 0;
    for k in (0..track.intervals()).step_by(113) {
        for rx in rx_grid(36) {
            let Some(mid) = st.node(k, State { rx, rv: 0.0 }) else {
                continue;
            };
            let task = &track.samples[k].task;
            let vb = mid
                .point
                .config
                .velocity_bounds(&task.rd, &problem.limits.velocity);
            // at Rv = 0 and just inside the upper velocity bound G_v
            for rv in [0.0, vb.hi - 1e-6] {
                let Some(node) = st.node(k, State { rx, rv }) else {
                    continue;
                };
                let tb = node.point.torque_bounds(&problem.limits.torque);
                // (15): E = (1 - exp(-min(G_v - Rv, Rv - F_v))) + (1 - exp(-(G_tau - F_tau)))
                let velocity_term = 1.0 - (-(vb.hi - rv).min(rv - vb.lo)).exp();
                let torque_term = 1.0 - (-tb.width()).exp();
                let e = evaluation(st, &node);
                assert!(
                    (e - velocity_term - torque_term).abs() < 1e-12,
                    "k {k} rx {rx}: {e}"
                );
                // with the terms swapped (the paper's labels) or a bound taken from the other
                // limit, E would differ by far more than 1e-12 at one of the two states
                checked += 1;
            }
        }
    }
    assert!(checked >= 20, "only {checked} states checked");
}

#[test]
fn expansion_keeps_each_state_and_its_eight_neighbours_once() {
    let w = [0.2, 1.0];
    let a = EdgeState {
        elbow: Elbow::Positive,
        x: State { rx: 0.4, rv: 2.0 },
    };
    let b = EdgeState {
        elbow: Elbow::Positive,
        x: State { rx: 0.6, rv: 2.0 },
    };
    let c = EdgeState {
        elbow: Elbow::Negative,
        x: State { rx: 0.4, rv: 2.0 },
    };
    assert_eq!(expand(&[a], w, 24).len(), 9);
    // a and b are neighbours: 6 of their 18 states are shared; c is on the other branch
    let out = expand(&[a, b, c], w, 24);
    assert_eq!(out.len(), 9 + 9 - 6 + 9);
    for e in [a, b, c] {
        // b may come back as a's neighbour 0.4 + 0.2: the same state to rounding
        let kept = out.iter().any(|o| {
            o.elbow == e.elbow && (o.x.rx - e.x.rx).abs() < 1e-12 && (o.x.rv - e.x.rv).abs() < 1e-12
        });
        assert!(kept, "{e:?} kept");
    }
    for e in &out {
        let near = [a, b, c].iter().any(|s| {
            s.elbow == e.elbow
                && (s.x.rx - e.x.rx).abs() <= w[0] + 1e-12
                && (s.x.rv - e.x.rv).abs() <= w[1] + 1e-12
        });
        assert!(near, "{e:?} is no neighbour");
    }
    // only the best `keep` are expanded
    let first = expand(&[a, b, c], w, 1);
    assert_eq!(first.len(), 9);
    // the first one (a) and its neighbours, not c's branch
    let around_a =
        |e: &EdgeState| e.elbow == Elbow::Positive && (e.x.rx - 0.4).abs() <= 0.2 + 1e-12;
    assert!(first.iter().all(around_a), "{first:?}");
}

/// A cell of viable Rv [lo, hi] with no reach beyond its centre.
fn cell(lo: f64, hi: f64) -> Cell {
    let none = Front { reach: 0.0, lo, hi };
    Cell {
        lo,
        hi,
        left: none,
        right: none,
    }
}

#[test]
fn the_lookup_interpolates_between_bins_and_stops_at_empty_ones() {
    let bins = 8;
    let mut set = vec![Cell::EMPTY; bins];
    set[2] = cell(-1.0, 1.0);
    set[3] = cell(0.0, 3.0);
    // at a bin's centre, that bin; half-way, the mean of the two
    let at2 = lookup(&set, bin_rx(2, bins));
    assert!(
        (at2.lo + 1.0).abs() < 1e-12 && (at2.hi - 1.0).abs() < 1e-12,
        "{at2:?}"
    );
    let half = lookup(&set, 0.5 * (bin_rx(2, bins) + bin_rx(3, bins)));
    assert!(
        (half.lo + 0.5).abs() < 1e-12 && (half.hi - 2.0).abs() < 1e-12,
        "{half:?}"
    );
    // towards an empty neighbour a front of 0 reaches nowhere beyond the centre
    let beyond = lookup(
        &set,
        bin_rx(3, bins) + 0.25 * (bin_rx(4, bins) - bin_rx(3, bins)),
    );
    assert!(beyond.is_empty(), "{beyond:?}");
    // a front of half a bin reaches a quarter of the way, the interval half-way from the
    // cell's [0, 3] to the front's [1, 2]
    set[3].right = Front {
        reach: 0.5,
        lo: 1.0,
        hi: 2.0,
    };
    let reached = lookup(
        &set,
        bin_rx(3, bins) + 0.25 * (bin_rx(4, bins) - bin_rx(3, bins)),
    );
    assert!(
        (reached.lo - 0.5).abs() < 1e-12 && (reached.hi - 2.5).abs() < 1e-12,
        "{reached:?}"
    );
    // and no further
    let past = lookup(
        &set,
        bin_rx(3, bins) + 0.6 * (bin_rx(4, bins) - bin_rx(3, bins)),
    );
    assert!(past.is_empty(), "{past:?}");
    // towards lower Rx the left front, here across the wrap at -pi: bin 0's set reaches a
    // quarter of a spacing below its centre, i.e. into the half-bin above +pi's last centre
    set[0] = cell(-2.0, 2.0);
    set[0].left = Front {
        reach: 0.5,
        lo: -1.0,
        hi: 1.0,
    };
    let h = 2.0 * std::f64::consts::PI / bins as f64;
    let wrapped = lookup(
        &set,
        bin_rx(0, bins) - 0.25 * h + 2.0 * std::f64::consts::PI,
    );
    assert!(
        (wrapped.lo + 1.5).abs() < 1e-12 && (wrapped.hi - 1.5).abs() < 1e-12,
        "{wrapped:?}"
    );
    assert!(lookup(&set, bin_rx(0, bins) - 0.75 * h).is_empty());
    // between two empty bins, and at a NaN, nothing
    assert!(lookup(&set, bin_rx(6, bins)).is_empty());
    assert!(lookup(&set, f64::NAN).is_empty());
    // disjoint intervals are different pieces of the set: the nearer one holds, not a blend
    set[3] = cell(5.0, 6.0);
    let near2 = lookup(
        &set,
        bin_rx(2, bins) + 0.1 * (bin_rx(3, bins) - bin_rx(2, bins)),
    );
    assert!(near2.lo == -1.0 && near2.hi == 1.0, "{near2:?}");
}

#[test]
fn the_partitioned_search_connects_easy_sections_the_whole_path_search_has_none() {
    use redundant_plan::planner::{Method, PlannerConfig, Quiet};
    use redundant_plan::robot::table1::plan;
    let (_, arm) = common::load();
    let path = frame();
    let run = |method| {
        let config = PlannerConfig {
            method,
            ..PlannerConfig::default()
        };
        plan(&arm, &path, &config, &Quiet).unwrap()
    };
    let (proposed, previous) = (run(Method::Proposed), run(Method::Previous));
    let (p, q) = (proposed.stats, previous.stats);
    eprintln!(
        "frame: proposed {p:?} at {:.4} m/s; previous {q:?} at {:.4} m/s; edge states \
         proposed/previous {:.2}",
        proposed.speed,
        previous.speed,
        p.edge_states as f64 / q.edge_states.max(1) as f64
    );
    // previous: one difficult section, nothing to connect; proposed: 4 difficult sections
    // joined over easy ones
    assert_eq!((q.connections, q.surfaces), (0, 0));
    assert!(p.connections > 0 && p.surfaces > 0, "{p:?}");
    assert_eq!(proposed.sections.len(), 8);
    assert_eq!(previous.sections.len(), 1);
    // both searched edge states at every speed they tried, some surviving their section
    for s in [p, q] {
        assert!(
            s.speeds >= 5 && s.edge_states >= s.speeds && s.survivors > 0,
            "{s:?}"
        );
        assert!(s.survivors <= s.edge_states, "{s:?}");
    }
}
