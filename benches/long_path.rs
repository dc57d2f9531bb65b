//! The optimal method against the path's length: the default path (paths/frame.json, 0.27 m)
//! and a 9.91 m path (31 turns and 200 degrees of a 50 mm circle about (0.25, 0) m), the
//! default configuration, medians over runs in one run, and their ratio beside the ratio of
//! the lengths. `cargo bench --bench long_path [-- RUNS]`.

use redundant_plan::arm::Arm;
use redundant_plan::path::{ArcSpec, HandPath, PathSpec, SegmentSpec};
use redundant_plan::planner::{Method, PlannerConfig, Quiet};
use redundant_plan::robot::table1::plan;
use std::path::Path;
use std::time::Instant;

mod common;

use common::{median, runs};

/// 31 full turns and 200 degrees of a circle of radius 50 mm from (0.3, 0) m, heading +y.
fn long_circle() -> HandPath {
    let turn = |angle_deg: f64| {
        SegmentSpec::Arc(ArcSpec {
            radius: 0.05,
            angle_deg,
        })
    };
    let mut segments: Vec<SegmentSpec> = (0..31).map(|_| turn(360.0)).collect();
    segments.push(turn(200.0));
    HandPath::from_spec(PathSpec {
        name: Some("circle 10 m".into()),
        description: None,
        start: [0.3, 0.0],
        heading_deg: 90.0,
        segments,
        model: None,
        frame: None,
    })
    .expect("the long circle is a path")
}

fn main() {
    let runs = runs(3).max(1);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (_model, arm) = Arm::from_file(&root.join("models/arm3.xml")).expect("model loads");
    let frame = HandPath::from_file(&root.join("paths/frame.json")).expect("path loads");
    let config = PlannerConfig {
        method: Method::Optimal,
        ..PlannerConfig::default()
    };
    println!("optimal against the path's length, {runs} runs each (median)");
    let mut medians = Vec::new();
    for (name, path) in [("frame", frame), ("circle 10 m", long_circle())] {
        let mut times = Vec::with_capacity(runs);
        let mut speed = 0.0;
        for _ in 0..runs {
            let t0 = Instant::now();
            speed = plan(&arm, &path, &config, &Quiet).expect("plans").speed;
            times.push(t0.elapsed().as_secs_f64());
        }
        let t = median(&mut times);
        println!(
            "{name:<12} {:7.3} m long: {speed:.4} m/s, {t:8.2} s",
            path.length
        );
        medians.push((path.length, t));
    }
    let ((l0, t0), (l1, t1)) = (medians[0], medians[1]);
    println!(
        "time ratio {:.1} for a length ratio {:.1} ({:.1} s per m against {:.1})",
        t1 / t0,
        l1 / l0,
        t1 / l1,
        t0 / l0
    );
}
