//! `plan`: the planner's command-line front end.

use clap::Parser;
use redundant_plan::arm::Arm;
use redundant_plan::path::HandPath;
use redundant_plan::report;
use std::path::PathBuf;
use std::process::ExitCode;

/// Plans the fastest constant-hand-speed motion of the redundant 3-link arm along a hand path.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    /// Hand path file (JSON, see DESIGN.md).
    #[arg(default_value = "paths/frame.json")]
    path: PathBuf,
    /// Arm model (MJCF); the single source of truth for the arm.
    #[arg(long, default_value = "models/arm3.xml")]
    model: PathBuf,
    /// Print a summary of the model and the path, and stop.
    #[arg(long)]
    info: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let loaded = Arm::from_file(&cli.model)
        .and_then(|(m, arm)| Ok((m, arm, HandPath::from_file(&cli.path)?)));
    let (_model, arm, path) = match loaded {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    print!(
        "{}",
        report::arm_summary(&arm, &cli.model.display().to_string())
    );
    print!("{}", report::path_summary(&path, &arm));
    if !cli.info {
        eprintln!("note: the planner is not built yet; only --info is available");
    }
    ExitCode::SUCCESS
}
