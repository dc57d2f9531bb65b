//! Plans the default path (the display frame, `paths/frame.json`) with the optimal method,
//! prints the speed and what binds, and runs the plan in the MuJoCo harness:
//! `cargo run --release --example plan_frame` from the repository's root.

use redundant_plan::{checked_plan, read_path, simulate, HarnessConfig, Method, PlannerConfig};
use std::path::Path;

fn main() -> Result<(), redundant_plan::Error> {
    let path = read_path(Path::new("paths/frame.json"), None)?;
    // the command line's defaults: optimal, margin 0.1, 64 bins; the path's own model
    let config = PlannerConfig {
        method: Method::Optimal,
        ..PlannerConfig::default()
    };
    let (plan, report) = checked_plan(&path, None, &config, &redundant_plan::Quiet)?;
    println!(
        "{:.4} m/s, {} samples; peak |tau|/(tau_lim (1 - margin)) per joint {:?}",
        plan.hand_speed,
        plan.len(),
        report.torque_ratio
    );
    let model = plan.locate_model(Path::new("plan.json"), None)?;
    let run = simulate(&plan, &model, &HarnessConfig::default())?;
    let peaks: Vec<String> = run
        .summary
        .joints
        .iter()
        .map(|j| format!("{:.3}", j.peak_torque_ratio))
        .collect();
    println!(
        "simulated: peak |tau|/tau_lim {} ({})",
        peaks.join(" / "),
        if run.summary.pass { "pass" } else { "FAIL" }
    );
    Ok(())
}
