//! Planner benchmark: each method (optimal included) on paths/frame.json, several runs, medians
//! and the previous/proposed time ratio measured in one run.
//! `cargo bench --bench planner [-- RUNS]`.

use redundant_plan::arm::Arm;
use redundant_plan::path::HandPath;
use redundant_plan::planner::Quiet;
use redundant_plan::planner::{Method, PlannerConfig};
use redundant_plan::robot::table1::plan;
use std::path::Path;
use std::time::Instant;

mod common;

use common::{median, runs};

fn main() {
    let runs = runs(5);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (_model, arm) = Arm::from_file(&root.join("models/arm3.xml")).expect("model loads");
    let path = HandPath::from_file(&root.join("paths/frame.json")).expect("path loads");
    println!(
        "planner benchmark on paths/frame.json, {runs} runs per method, {} threads",
        rayon::current_num_threads()
    );
    println!(
        "{:<10} {:>10} {:>10} {:>10} {:>10}",
        "method", "speed m/s", "median s", "min s", "max s"
    );
    let mut medians = Vec::new();
    for method in [
        Method::Proposed,
        Method::Previous,
        Method::Ra0,
        Method::Optimal,
    ] {
        let config = PlannerConfig {
            method,
            ..PlannerConfig::default()
        };
        let mut times = Vec::with_capacity(runs);
        let mut speed = 0.0;
        for _ in 0..runs {
            let t0 = Instant::now();
            let planned = plan(&arm, &path, &config, &Quiet).expect("plans");
            times.push(t0.elapsed().as_secs_f64());
            speed = planned.speed;
        }
        let (min, max) = (
            times.iter().copied().fold(f64::INFINITY, f64::min),
            times.iter().copied().fold(0.0, f64::max),
        );
        let m = median(&mut times);
        println!(
            "{:<10} {:>10.4} {:>10.3} {:>10.3} {:>10.3}",
            method.name(),
            speed,
            m,
            min,
            max
        );
        medians.push(m);
    }
    println!(
        "time ratio previous / proposed (medians): {:.2}",
        medians[1] / medians[0]
    );
}
