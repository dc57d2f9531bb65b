//! The stepper on the iiwa (the inner loop of every method on a chain arm): one interval of
//! (10) with its limits, `Stepper::step`, from states on a grid of samples and Rx along
//! paths/iiwa_frame.json at 0.3 m/s; the node at a state (`Stepper::node`: the inverse
//! kinematics, J+, U, M, the torque affine in Ra) beside it. Medians over rounds, in one run.
//! `cargo bench --bench stepper [-- ROUNDS]`.

use redundant_plan::arm::Elbow;
use redundant_plan::multibody::robot::Robot;
use redundant_plan::path::HandPath;
use redundant_plan::planner::spatial::SpatialArm;
use redundant_plan::planner::step::{Choice, State};
use redundant_plan::planner::{Problem, SearchConfig};
use std::path::Path;
use std::time::Instant;

mod common;

use common::{median, runs};

fn main() {
    let rounds = runs(7).max(1);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let model = redundant_plan::mujoco::Model::from_xml(&root.join("models/iiwa14.xml"))
        .expect("model loads");
    let robot = Robot::from_model(&model).expect("the iiwa is plannable");
    let path = HandPath::from_file(&root.join("paths/iiwa_frame.json")).expect("path loads");
    let arm = SpatialArm::<7>::new(&robot, &path).expect("the seed table builds");
    let config = SearchConfig::default();
    let problem = Problem::of(&arm, &path, &config, arm.sigma());
    let track = problem.track(0.3);
    let st = problem.stepper(&track, Elbow::Positive);
    // states every 50 samples along the path, Rx over the turn every 0.05 rad, at rest in Rv
    let states: Vec<(usize, State)> = (0..track.intervals())
        .step_by(50)
        .flat_map(|k| {
            (0..126).map(move |i| {
                (
                    k,
                    State {
                        rx: -3.15 + 0.05 * i as f64,
                        rv: 0.0,
                    },
                )
            })
        })
        .collect();
    let nodes: Vec<_> = states.iter().filter_map(|&(k, x)| st.node(k, x)).collect();
    println!(
        "stepper benchmark on paths/iiwa_frame.json at 0.3 m/s: {} nodes of {} states, {rounds} rounds",
        nodes.len(),
        states.len()
    );
    let time = |f: &mut dyn FnMut() -> usize| {
        let mut per = Vec::with_capacity(rounds);
        let mut count = 0;
        for _ in 0..rounds {
            let t0 = Instant::now();
            count = f();
            per.push(t0.elapsed().as_secs_f64() * 1e6 / count.max(1) as f64);
        }
        (median(&mut per), count)
    };
    let (node_us, _) = time(&mut || {
        for &(k, x) in &states {
            std::hint::black_box(st.node(k, x));
        }
        states.len()
    });
    let (step_us, steps) = time(&mut || {
        nodes
            .iter()
            .filter(|n| std::hint::black_box(st.step(n, Choice::Fraction(0.5))).is_some())
            .count()
    });
    println!("node: {node_us:.2} us per state tried (median)");
    println!(
        "step: {step_us:.2} us per step taken (median, failed steps' time included; {steps} of {} nodes step)",
        nodes.len()
    );
}
