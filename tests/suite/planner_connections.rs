//! The connections over an easy section (Fig. 3-4) and the viable sets' cells, against
//! properties that can fail: following a state's own natural path to its own end gives back
//! that path; a steered path ends exactly on its target; the switching surface's paths each end
//! on the terminal state (through the path they were grown from), with the accelerative path a
//! and the decelerative path b on either side of the minimum-torque path; a connection through
//! the surface ends on its target; and a state in a viable cell has an admissible Ra into the
//! next sample's viable set.

use crate::common;

use redundant_plan::arm::{Arm, Elbow};
use redundant_plan::path::HandPath;
use redundant_plan::planner::easy::{connect, follow_path, forward_reference, BackPath, Surface};
use redundant_plan::planner::optimal::grid::{bin_rx, lookup, Cell};
use redundant_plan::planner::optimal::viability::sample_cells;
use redundant_plan::planner::problem::rx_grid;
use redundant_plan::planner::step::{Choice, Node, State, Step, Stepper};
use redundant_plan::planner::SearchConfig;

/// Sample where the connections start and end (an easy stretch of the frame at 0.2 m/s).
const K0: usize = 200;
const K1: usize = 320;

/// Runs `f` on the stepper of the frame at 0.2 m/s, positive elbow, default settings.
fn on_frame(f: impl FnOnce(&Stepper<Arm>)) {
    let (_, arm) = common::load();
    let path = HandPath::from_file(&common::root().join("paths/frame.json")).unwrap();
    let problem = redundant_plan::robot::table1::problem(&arm, &path, &SearchConfig::default());
    let track = problem.track(0.2);
    f(&problem.stepper(&track, Elbow::Positive));
}

/// Start nodes at K0 (Rv = 0) with their natural path to K1.
fn starts(st: &Stepper<Arm>) -> Vec<(Node, BackPath)> {
    rx_grid(24)
        .filter_map(|rx| {
            let x0 = st.node(K0, State { rx, rv: 0.0 })?;
            Some((x0, forward_reference(st, &x0, K1)?))
        })
        .collect()
}

/// The steps run from `x0` sample by sample, each replayed by the stepper with its own Ra, and
/// end on `x1` (1e-10 rad, 1e-8 rad/s).
fn ends_on(st: &Stepper<Arm>, x0: &Node, steps: &[Step], x1: &State) {
    let mut node = *x0;
    for s in steps {
        let again = st.step(&node, Choice::Exact(s.ra)).expect("replays");
        assert_eq!(again.next.k, node.k + 1);
        let (erx, erv) = (again.next.x.rx - s.next.x.rx, again.next.x.rv - s.next.x.rv);
        assert!(
            erx.abs() < 1e-12 && erv.abs() < 1e-9,
            "{erx:e} rad, {erv:e} rad/s"
        );
        node = again.next;
    }
    assert_eq!(node.k, K1);
    let (erx, erv) = (node.x.rx - x1.rx, node.x.rv - x1.rv);
    assert!(
        erx.abs() < 1e-10 && erv.abs() < 1e-8,
        "{erx:e} rad, {erv:e} rad/s"
    );
}

#[test]
fn following_the_own_natural_path_to_its_end_gives_it_back() {
    on_frame(|st| {
        let all = starts(st);
        assert!(all.len() >= 6, "only {} natural paths", all.len());
        for (x0, reference) in &all {
            let end = *reference.states.last().unwrap();
            let steps = follow_path(st, reference, x0, &end).expect("its own end");
            ends_on(st, x0, &steps, &end);
            for (s, ra) in steps.iter().zip(&reference.ras) {
                assert!((s.ra - ra).abs() < 1e-9, "{} against {ra}", s.ra);
            }
        }
    });
}

#[test]
fn a_steered_path_ends_exactly_on_its_target() {
    on_frame(|st| {
        let mut reached = 0;
        for (x0, reference) in starts(st) {
            let end = *reference.states.last().unwrap();
            let target = State {
                rx: end.rx + 0.01,
                rv: end.rv - 0.05,
            };
            if let Some(steps) = follow_path(st, &reference, &x0, &target) {
                ends_on(st, &x0, &steps, &target);
                reached += 1;
            }
        }
        assert!(reached >= 3, "only {reached} steered paths");
    });
}

#[test]
fn the_surface_ends_on_its_terminal_state_between_a_and_b() {
    on_frame(|st| {
        let (_, reference) = &starts(st)[0];
        let x1 = st.node(K1, *reference.states.last().unwrap()).unwrap();
        let surface = Surface::build(st, K0, &x1);
        let paths = &surface.paths;
        assert!(paths.len() >= 5, "{} paths", paths.len());
        for (i, p) in paths.iter().enumerate() {
            let last = *p.head.states.last().unwrap();
            match p.tail {
                // b, the minimum-torque path and a start at x1
                None => assert!(p.head.k_hi() == K1 && last == x1.x, "path {i}"),
                // a path grown from a or b starts on it
                Some(t) => assert_eq!(Some(last), paths[t].head.at(p.head.k_hi()), "path {i}"),
            }
        }
        let (b, a) = (&paths[0].head, &paths[paths.len() - 1].head);
        let centre = &paths
            .iter()
            .find(|p| p.tail.is_none() && p.head != *a && p.head != *b)
            .expect("the minimum-torque path from x1")
            .head;
        // a holds Ra near its upper bound, b near its lower one: going back from x1, a's Rv
        // falls below the minimum-torque path's and b's stays above it
        let (ra_a, ra_b) = (a.ras.last().unwrap(), b.ras.last().unwrap());
        assert!(ra_a > ra_b, "a's Ra {ra_a} not above b's {ra_b}");
        let from = a.k_lo.max(b.k_lo).max(centre.k_lo);
        assert!(
            from + 3 <= K1,
            "a, b and the centre share {} samples",
            K1 - from
        );
        for k in from..K1 {
            let (xa, xc, xb) = (a.at(k).unwrap(), centre.at(k).unwrap(), b.at(k).unwrap());
            assert!(
                xa.rv < xc.rv && xc.rv < xb.rv,
                "k {k}: {xa:?} {xc:?} {xb:?}"
            );
        }
    });
}

#[test]
fn a_connection_through_the_surface_ends_on_its_target() {
    on_frame(|st| {
        let all = starts(st);
        let mut connected = 0;
        for (x0, _) in &all {
            // the target is another start's natural end: reachable, but not on x0's own path
            for (_, other) in all.iter().filter(|(o, _)| o.x.rx > x0.x.rx).take(2) {
                let x1 = st.node(K1, *other.states.last().unwrap()).unwrap();
                let surface = Surface::build(st, K0, &x1);
                if let Some(steps) = connect(st, &surface, x0, &x1.x) {
                    ends_on(st, x0, &steps, &x1.x);
                    connected += 1;
                }
            }
        }
        assert!(connected >= 2, "only {connected} connections");
    });
}

/// Whether some admissible Ra steps `node` into `next` (the viable cells of the next sample).
/// The Rv reached grows with Ra (by dt per unit, (10)) and the Rx reached hardly moves: the
/// distance from the next set at the Rx reached is sampled over the fraction of [F, G] (where
/// the stepper takes a step there) and bisected where it changes sign.
fn lands(st: &Stepper<Arm>, node: &Node, next: &[Cell]) -> bool {
    // how far the step at fraction f lands below (< 0) or above (> 0) the next set
    let miss = |f: f64| -> Option<f64> {
        let x = st.step(node, Choice::Fraction(f))?.next.x;
        let want = lookup(next, x.rx);
        if want.is_empty() {
            return None;
        }
        Some((x.rv - want.lo).min(0.0) + (x.rv - want.hi).max(0.0))
    };
    let samples: Vec<(f64, Option<f64>)> = (0..=100)
        .map(|i| {
            let f = f64::from(i) / 100.0;
            (f, miss(f))
        })
        .collect();
    if samples.iter().any(|s| s.1 == Some(0.0)) {
        return true;
    }
    samples.windows(2).any(|w| match (w[0], w[1]) {
        ((mut a, Some(da)), (mut b, Some(db))) if da < 0.0 && db > 0.0 => {
            for _ in 0..50 {
                let m = 0.5 * (a + b);
                match miss(m) {
                    Some(0.0) => return true,
                    Some(d) if d < 0.0 => a = m,
                    Some(_) => b = m,
                    None => return false,
                }
            }
            false
        }
        _ => false,
    })
}

#[test]
fn a_state_in_a_viable_cell_has_a_step_into_the_next_viable_set() {
    let (_, arm) = common::load();
    let path = HandPath::from_file(&common::root().join("paths/frame.json")).unwrap();
    let problem = redundant_plan::robot::table1::problem(&arm, &path, &SearchConfig::default());
    let track = problem.track(0.2);
    let steppers = Elbow::BOTH.map(|e| problem.stepper(&track, e));
    let (n, bins) = (track.intervals(), 64);
    let last = sample_cells(&steppers, n, bins, None);
    let mut next = last.clone();
    // [middles, ends] of the cells
    let (mut checked, mut held) = ([0; 2], [0; 2]);
    // at the last sample the middle of every cell keeps the limits
    for (e, st) in steppers.iter().enumerate() {
        for (j, c) in last[e].iter().enumerate().filter(|(_, c)| !c.is_empty()) {
            let mid = State {
                rx: bin_rx(j, bins),
                rv: 0.5 * (c.lo + c.hi),
            };
            assert!(st.node(n, mid).is_some(), "bin {j}: {c:?}");
        }
    }
    for k in (n - 40..n).rev() {
        let cells = sample_cells(&steppers, k, bins, Some(&next));
        for (e, st) in steppers.iter().enumerate() {
            for (j, c) in cells[e].iter().enumerate().filter(|(_, c)| !c.is_empty()) {
                // the middle, then both ends (just inside)
                for (i, rv) in [0.5 * (c.lo + c.hi), c.lo + 1e-6, c.hi - 1e-6]
                    .into_iter()
                    .enumerate()
                {
                    let ok = st
                        .node(
                            k,
                            State {
                                rx: bin_rx(j, bins),
                                rv,
                            },
                        )
                        .is_some_and(|node| lands(st, &node, &next[e]));
                    let at = usize::from(i > 0);
                    checked[at] += 1;
                    held[at] += usize::from(ok);
                }
            }
        }
        next = cells;
    }
    assert!(checked[0] >= 500, "only {} cells checked", checked[0]);
    assert_eq!(
        held[0], checked[0],
        "a cell's middle without a step into the next set"
    );
    // the sets are a grid's approximation: at an end, where the set may be thin, the cell may
    // claim a little more than there is (measured: 9829 of 10070 ends hold, 97.6 %, over the last 40 samples at 64 bins), not often
    assert!(
        held[1] as f64 >= 0.97 * checked[1] as f64,
        "{} of {} cell ends have a step into the next set",
        held[1],
        checked[1]
    );
}
