//! Harness benchmark: the fig8 run of the default plan against a bare mj_step loop of the same
//! number of steps (same model, same torques held per tick), medians of several runs in one
//! process. `cargo bench --bench harness [-- RUNS]`.

use redundant_plan::arm::Arm;
use redundant_plan::mujoco::Data;
use redundant_plan::path::HandPath;
use redundant_plan::planner::PlannerConfig;
use redundant_plan::planner::Quiet;
use redundant_plan::robot::table1::plan;
use redundant_plan::sim::config::HarnessConfig;
use redundant_plan::sim::harness::{run, Reference};
use std::path::Path;
use std::time::Instant;

mod common;

use common::{median, runs};

fn main() {
    let runs = runs(11);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let model_file = root.join("models/arm3.xml");
    let (model, arm) = Arm::from_file(&model_file).expect("model loads");
    let path = HandPath::from_file(&root.join("paths/frame.json")).expect("path loads");
    let config = PlannerConfig::default();
    let planned = plan(&arm, &path, &config, &Quiet).expect("plans");
    let p = planned
        .plan_file(&config, &model_file, &path)
        .expect("plan file");
    let reference = Reference::from_plan(&p);
    let harness = HarnessConfig::default();
    let per_tick = (harness.host_period / model.timestep()).round() as usize;
    let (mut bare, mut full) = (Vec::new(), Vec::new());
    let mut steps = 0;
    let sim_arm = redundant_plan::sim::arm::SimArm::planar(&arm);
    for _ in 0..runs {
        let t0 = Instant::now();
        let mut data = Data::new(&model);
        data.qpos_mut().copy_from_slice(reference.q[0].as_slice());
        for tau in &reference.tau {
            data.ctrl_mut().copy_from_slice(tau.as_slice());
            for _ in 0..per_tick {
                data.step().expect("steps");
            }
        }
        bare.push(t0.elapsed().as_secs_f64());
        let t0 = Instant::now();
        let out = run(&model, &sim_arm, &harness, &reference).expect("runs");
        full.push(t0.elapsed().as_secs_f64());
        steps = out.steps;
    }
    let (b, f) = (median(&mut bare), median(&mut full));
    println!(
        "harness benchmark: {steps} physics steps ({:.3} s simulated), {runs} runs",
        p.len() as f64 * p.dt
    );
    println!(
        "bare mj_step loop: median {:.1} ms ({:.0} steps/s)",
        1e3 * b,
        steps as f64 / b
    );
    println!(
        "harness (servo, encoder, observer, recording): median {:.1} ms",
        1e3 * f
    );
    println!("overhead: {:+.1} %", 100.0 * (f / b - 1.0));
}
