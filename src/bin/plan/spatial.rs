//! `plan` on an arm beyond the Table I arm (a chain read from its model): planning with any
//! method (and `--table2`'s three, `--sets`, `--convergence`), checked by MuJoCo alone, and
//! `--info`.

use super::{config_of, Cli};
use redundant_plan::mujoco::Model;
use redundant_plan::multibody::placed::PlacedRobot;
use redundant_plan::multibody::robot::{robot_for_planning, Robot};
use redundant_plan::output::OutFile;
use redundant_plan::path::HandPath;
use redundant_plan::plan::spatial_check::SpatialReport;
use redundant_plan::plan::Plan;
use redundant_plan::planner;
use redundant_plan::report::{self, progress::SpeedProgress};
use redundant_plan::Error;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

/// `plan` on an arm other than the Table I arm (`planar`: why that one refused the model):
/// any method, the plan checked by MuJoCo and written, its summary printed; with optimal,
/// `--sets` and `--convergence` as on the Table I arm.
pub(super) fn run_plan_spatial(
    cli: &Cli,
    (model, file): (&Model, &Path),
    path: &HandPath,
    planar: Error,
) -> Result<ExitCode, Error> {
    let robot = robot_for_planning(model, file, planar)?;
    let n = robot.chain.dof();
    let out = OutFile::new(&cli.output)?;
    let sets = super::sets_outputs(cli)?;
    let (plan, r, secs) = plan_checked(cli, (&robot, file), path, cli.method)?;
    plan.write_to(&out)?;
    println!(
        "method {}: {:.4} m/s constant hand speed, planned in {secs:.2} s ({n} joints, {}, {} sections)",
        plan.method,
        plan.hand_speed,
        file.display(),
        plan.sections.len()
    );
    println!(
        "  check by MuJoCo passed: nozzle within {:.2e} m of the path, orientation within {:.1e} rad, speed error {:.1e}, tau error {:.1e} N m",
        r.path_deviation_m, r.orientation_error_rad, r.speed_error, r.tau_error
    );
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.3}"))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    println!("  peak |tau|/limit per joint: {}", list(&r.torque_ratio));
    println!("  peak |qd|/limit per joint: {}", list(&r.velocity_ratio));
    println!(
        "  {} samples ({:.3} s with ramps) written to {}",
        plan.len(),
        plan.len() as f64 * plan.dt,
        cli.output.display()
    );
    if let Some(files) = &sets {
        let points = planner::profile_chain(&robot, path, &plan, cli.bins)?;
        super::print_written(&report::write_viability(&points, files)?);
    }
    if cli.convergence {
        let fine = super::finer(cli);
        let (p2, _, s2) = plan_checked(&fine, (&robot, file), path, planner::Method::Optimal)?;
        super::print_convergence(cli, &plan, &p2, s2);
    }
    Ok(ExitCode::SUCCESS)
}

/// `method`'s plan of `path` on the chain arm `robot` (its model `file`), checked by MuJoCo, with
/// the check's report and the planning time (s).
pub(super) fn plan_checked(
    cli: &Cli,
    (robot, file): (&Robot, &Path),
    path: &HandPath,
    method: planner::Method,
) -> Result<(Plan, SpatialReport, f64), Error> {
    let config = config_of(cli, method);
    let progress = SpeedProgress::new(cli.quiet);
    let t0 = Instant::now();
    let checked = planner::checked_plan_chain(robot, path, &config, file, &progress);
    progress.finish();
    let (plan, report) = checked?;
    let secs = t0.elapsed().as_secs_f64();
    Ok((plan, report, secs))
}

/// `--info` on an arm other than the planar 3R one: what its model declares, and the path
/// followed from its start key (refused where the path leaves its reach).
pub(super) fn info_robot(model: &Model, file: &Path, path: &HandPath) -> Result<ExitCode, Error> {
    let robot = Robot::from_model(model)?;
    print!(
        "{}",
        report::robot::robot_summary(&robot, &file.display().to_string())
    );
    let followed = PlacedRobot::new(&robot, path.spec.frame).follow(path, 1e-3)?;
    print!("{}", report::path_summary_plain(path));
    print!("{}", report::robot::follow_summary(&robot, &followed));
    Ok(ExitCode::SUCCESS)
}
