//! `validate`: the fastest plan whose simulated torques stay within tau_lim (margin search).

use clap::Parser;
use redundant_plan::arm::Arm;
use redundant_plan::path::HandPath;
use redundant_plan::planner::PlannerConfig;
use redundant_plan::report::simfiles::{atomically, write_fig8};
use redundant_plan::sim::config::HarnessConfig;
use redundant_plan::validate::{validate, Trial};
use redundant_plan::Error;
use std::path::PathBuf;
use std::process::ExitCode;

/// Plans at a margin, simulates, and bisects the margin to the fastest plan that passes the
/// harness's torque gate; writes that plan (results/validated.json) and its results
/// (results/validated/).
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    /// Hand path file.
    #[arg(default_value = "paths/frame.json")]
    path: PathBuf,
    /// Harness settings (TOML).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Smallest and largest margin searched.
    #[arg(long, num_args = 2, default_values_t = [0.0, 0.3])]
    margins: Vec<f64>,
    /// Margin resolution of the bisection.
    #[arg(long, default_value_t = 0.005)]
    resolution: f64,
    /// Output plan file (its results go beside it, in a folder of the same name).
    #[arg(short, long, default_value = "results/validated.json")]
    output: PathBuf,
    /// Arm model (MJCF).
    #[arg(long, default_value = "models/arm3.xml")]
    model: PathBuf,
}

fn run(cli: &Cli) -> Result<(), Error> {
    let (model, arm) = Arm::from_file(&cli.model)?;
    let path = HandPath::from_file(&cli.path)?;
    let harness = match &cli.config {
        Some(f) => HarnessConfig::from_file(f)?,
        None => HarnessConfig::default(),
    };
    let show = |t: &Trial| match (t.speed, t.peak_torque_ratio) {
        (Some(v), Some(r)) => eprintln!(
            "margin {:.4}: {:.4} m/s, simulated peak |tau|/tau_lim {:.3} / {:.3} / {:.3}: {}",
            t.margin,
            v,
            r[0],
            r[1],
            r[2],
            if t.pass { "pass" } else { "fail" }
        ),
        _ => eprintln!("margin {:.4}: no plan", t.margin),
    };
    let range = [cli.margins[0], cli.margins[1]];
    let v = validate(
        &model,
        &arm,
        &cli.model,
        &path,
        &PlannerConfig::default(),
        &harness,
        range,
        cli.resolution,
        &show,
    )?;
    v.plan.write(&cli.output)?;
    let dir = cli.output.with_extension("");
    let dir = atomically(&dir, |tmp| {
        write_fig8(tmp, &arm, &v.plan, &v.outcome, &v.summary)
    })?;
    let r: Vec<f64> = v
        .summary
        .joints
        .iter()
        .map(|j| j.peak_torque_ratio)
        .collect();
    println!("validated speed {:.4} m/s at margin {:.4}; simulated peak |tau|/tau_lim {:.3} / {:.3} / {:.3}", v.plan.hand_speed, v.plan.torque_margin, r[0], r[1], r[2]);
    println!(
        "{} margins tried; plan {}, results in {}",
        v.trials.len(),
        cli.output.display(),
        dir.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
