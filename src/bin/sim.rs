//! `sim`: the simulation-in-the-loop harness's command-line front end.

use clap::{Parser, ValueEnum};
use redundant_plan::arm::DEFAULT_MODEL;
use redundant_plan::mujoco::Model;
use redundant_plan::output::{OutDir, OutFile};
use redundant_plan::path::HandPath;
use redundant_plan::plan::Plan;
use redundant_plan::planner::{self, PlannerConfig};
use redundant_plan::report::progress::SpeedProgress;
use redundant_plan::report::simfiles::{run_files, write_fig6, write_fig8};
use redundant_plan::sim::arm::SimArm;
use redundant_plan::sim::config::HarnessConfig;
use redundant_plan::sim::scenario::{fig6, fig8, Fig6Scenario, Fig8Summary, OverLimit};
use redundant_plan::sim::servo_range::{check_settings, run_range, verdict, Servo, ServoRange};
use redundant_plan::Error;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Scenario {
    /// The whole plan with its ramps (the paper's Fig. 8 and Fig. 9).
    Fig8,
    /// The hand held still, bang-bang redundant acceleration (the paper's Fig. 6).
    Fig6,
}

/// Runs a plan on the MuJoCo model of the arm through a 1 ms host controller and speed-mode
/// servos; writes CSV, summary.json and SVG plots; exits 1 when a joint's torque leaves tau_lim.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    /// Plan file; without one, a path is planned first (into results/plan.json): `--path`,
    /// else the first JSON path in paths/ made for the model.
    plan: Option<PathBuf>,
    /// Results folder (default results/<plan name>/, or results/fig6/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Harness settings (TOML; keys of HarnessConfig, missing ones take the defaults).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Which experiment.
    #[arg(long, value_enum, default_value = "fig8")]
    scenario: Scenario,
    /// fig6 on the Table I arm: hand point held still, "x,y" in m (an arm from its chain holds
    /// its start key's pose).
    #[arg(long, value_name = "X,Y", default_value = "0.25,0.0", value_parser = parse_point)]
    point: [f64; 2],
    /// Arm model (MJCF or URDF). Default: the plan's own model (as recorded, found relative to the
    /// plan file's folder or a folder above it, or the working folder, checked by its
    /// SHA-256); without a plan, the path's model, else models/arm3.xml.
    #[arg(long)]
    model: Option<PathBuf>,
    /// Without a plan file: the hand path planned first (JSON, G-code or DXF). Default: the
    /// first JSON path in paths/ (by name) made for the model (paths/frame.json for the
    /// Table I arm).
    #[arg(long, value_name = "PATH", conflicts_with = "plan")]
    path: Option<PathBuf>,
    /// Also run the plan at the 16 corners of a range of servos around the settings' (in
    /// parallel): the range in a TOML file (keys gain_scale, current_lag, encoder_counts,
    /// friction_scale, each [low, high]), or without FILE the built-in one (gains x0.5 to x2,
    /// current lag 0.1 to 0.5 ms, 2^13 to 2^17 counts/rev, friction -20 % to +20 %). Exit 1
    /// unless every run passes; servo_range.csv in the results folder. Give FILE as
    /// --servo-range=FILE, or the option after the plan (a FILE after it is read as the range).
    #[arg(long, value_name = "FILE", num_args = 0..=1)]
    servo_range: Option<Option<PathBuf>>,
}

/// Where `sim` without a plan writes the plan it makes.
const DEFAULT_PLAN: &str = "results/plan.json";

fn parse_point(text: &str) -> Result<[f64; 2], String> {
    let v: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    match v[..] {
        [x, y] if x.is_finite() && y.is_finite() => Ok([x, y]),
        _ => Err(format!("expected two numbers \"x,y\", got {text:?}")),
    }
}

/// Where `sim` without a plan file finds the paths it may plan.
const PATHS: &str = "paths";

/// A file and what was read from it.
type Loaded<T> = (PathBuf, T);

/// What `sim` without a plan file plans: the path and its file, the model and its file, the
/// model judged by `judge` (the harness settings for its arm) as soon as it is read. With
/// `--path` (a G-code or DXF path as `plan` reads it, without --fillet), the model is
/// `--model` or the path's own; without, the model is `--model` (or models/arm3.xml), read
/// first, and the path the first JSON path in paths/ by name made for it (its "model" field,
/// else models/arm3.xml).
fn what_to_plan(
    cli: &Cli,
    judge: &dyn Fn(&Model) -> Result<(), Error>,
) -> Result<(Loaded<HandPath>, Loaded<Model>), Error> {
    if let Some(file) = &cli.path {
        let (path, _) = redundant_plan::cad::read_path(file, None)?;
        let model_file = path.model_file(cli.model.as_deref());
        let model = Model::from_xml(&model_file)?;
        judge(&model)?;
        return Ok(((file.clone(), path), (model_file, model)));
    }
    let model_file = cli.model.clone().unwrap_or_else(|| DEFAULT_MODEL.into());
    let model = Model::from_xml(&model_file)?;
    judge(&model)?;
    let path = path_for(&model_file)?;
    Ok((path, (model_file, model)))
}

/// The first JSON path in paths/ by name made for `model` (a file), and its file.
fn path_for(model: &Path) -> Result<(PathBuf, HandPath), Error> {
    let none = || Error::NoPathForModel {
        model: model.to_path_buf(),
        folder: PATHS.into(),
    };
    let mut files: Vec<PathBuf> = match std::fs::read_dir(PATHS) {
        Ok(entries) => entries,
        // no paths/ here: no path is made for the model
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(none()),
        Err(source) => {
            return Err(Error::Io {
                path: PATHS.into(),
                source,
            })
        }
    }
    .filter_map(|e| e.ok().map(|e| e.path()))
    .filter(|p| p.extension().is_some_and(|x| x == "json"))
    .collect();
    files.sort();
    for file in files {
        // a path that does not read is not this arm's default
        let Ok(path) = HandPath::from_file(&file) else {
            continue;
        };
        if path.made_for(model) {
            return Ok((file, path));
        }
    }
    Err(none())
}

/// Plans `path` (read from `path_file`) on the model's arm (`model`, read from `model_file`)
/// with the optimal method into `out` (no plan given), checked as `plan` checks it, and
/// returns the plan written.
fn plan_default(
    (model, model_file): (&Model, &Path),
    (path_file, path): (&Path, &HandPath),
    out: &OutFile,
) -> Result<Plan, Error> {
    eprintln!("no plan given: planning {} first", path_file.display());
    // the fastest method (the library's default stays the paper's own)
    let config = PlannerConfig {
        method: planner::Method::Optimal,
        ..PlannerConfig::default()
    };
    eprintln!("planning with the optimal method (viable sets over the redundant state)");
    let arm = redundant_plan::robot::load(model)?;
    let progress = SpeedProgress::new(false).along_path(path.length);
    let plan = arm.checked_plan(path, &config, model_file, &progress);
    progress.finish();
    let (plan, _) = plan?;
    plan.write_to(out)?;
    eprintln!(
        "planned {:.4} m/s, written to {}",
        plan.hand_speed,
        out.path.display()
    );
    Ok(plan)
}

fn run(cli: &Cli) -> Result<ExitCode, Error> {
    let config = match &cli.config {
        Some(f) => HarnessConfig::from_file(f)?,
        None => HarnessConfig::default(),
    };
    // the range read before anything is planned, simulated or written
    let range = ServoRange::chosen(cli.servo_range.as_ref().map(Option::as_deref))?;
    if cli.scenario == Scenario::Fig6 {
        if cli.plan.is_some() || cli.path.is_some() || range.is_some() {
            // fig6 holds the hand still: it plans nothing and runs no plan
            use clap::CommandFactory;
            Cli::command()
                .error(
                    clap::error::ErrorKind::ArgumentConflict,
                    "--scenario fig6 takes no plan file, no --path and no --servo-range (the hand is held still)",
                )
                .exit();
        }
        return run_fig6(cli, &config);
    }
    // every destination is checked before planning or simulating
    let plan_out = match &cli.plan {
        Some(_) => None,
        None => Some(OutFile::new(Path::new(DEFAULT_PLAN))?),
    };
    let plan_file = cli.plan.clone().unwrap_or_else(|| DEFAULT_PLAN.into());
    let name = plan_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "plan".into());
    let out_dir = cli
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(name));
    let out_dir = OutDir::new(&out_dir, &run_files())?;
    // the plan given is read once; the one planned here is used as made
    let (model_file, model, plan) = match &plan_out {
        Some(out) => {
            // the harness settings judged for the arm before a path is sought or planned
            let judge = |m: &Model| {
                let arm = SimArm::from_model(m, None)?;
                let c = config.for_arm_from(&arm, cli.config.as_deref())?;
                range.map_or(Ok(()), |r| check_settings(&r, &arm, &c))
            };
            let ((path_file, path), (model_file, model)) = what_to_plan(cli, &judge)?;
            let plan = plan_default((&model, &model_file), (&path_file, &path), out)?;
            (model_file, model, plan)
        }
        None => {
            let plan = Plan::read(&plan_file)?;
            let model_file = plan.locate_model(&plan_file, cli.model.as_deref())?;
            let model = Model::from_xml(&model_file)?;
            (model_file, model, plan)
        }
    };
    let arm = SimArm::from_model(&model, plan.path.frame)?;
    let config = config.for_arm_from(&arm, cli.config.as_deref())?;
    if let Some(r) = &range {
        check_settings(r, &arm, &config)?;
    }
    consistent(&plan, &model, &model_file).map_err(|e| Error::InFile {
        path: plan_file.clone(),
        source: Box::new(e),
    })?;
    simulate((&model, &arm), &plan, &config, range.as_ref(), &out_dir)
}

/// The plan run at the settings (and, with a range, at its servos), written into `out_dir`;
/// the exit code of the gate (over the range, when one is given).
fn simulate(
    (model, arm): (&Model, &SimArm),
    plan: &Plan,
    config: &HarnessConfig,
    range: Option<&ServoRange>,
    out_dir: &OutDir,
) -> Result<ExitCode, Error> {
    let (out, summary) = fig8(model, arm, plan, config)?;
    let runs = match range {
        Some(r) => {
            eprintln!("running the plan at the 16 servos of the range");
            run_range(model, arm, plan, config, r)?
        }
        None => Vec::new(),
    };
    let dir = out_dir.write(|tmp| write_fig8(tmp, (arm, plan), &out, &summary, (&[], &runs)))?;
    print_fig8(plan, &summary, &dir);
    let nominal = gate(&arm.torque_limit, summary.failure);
    match range {
        // the worst servo reported whatever the settings' run gave; exit 0 only when both pass
        Some(_) => {
            let over = range_verdict(&runs);
            Ok(if nominal == ExitCode::SUCCESS {
                over
            } else {
                nominal
            })
        }
        None => Ok(nominal),
    }
}

/// The verdict over the servo range: how many of its runs pass, the worst one (its joint, its
/// peak and its servo); exit 1 unless every run passes.
fn range_verdict(runs: &[(Servo, Fig8Summary)]) -> ExitCode {
    let v = verdict(runs);
    if let Some((servo, j, ratio)) = v.worst {
        redundant_plan::say!(
            "servo range: worst peak |tau|/tau_lim {ratio:.3} on joint {} at {servo}",
            j + 1
        );
    }
    if v.pass() {
        redundant_plan::say!("PASS over the servo range: all {} servos", v.total);
        ExitCode::SUCCESS
    } else {
        eprintln!(
            "FAIL over the servo range: {} of {} servos exceed tau_lim (servo_range.csv)",
            v.failed, v.total
        );
        ExitCode::from(1)
    }
}

/// An inconsistent plan is refused (exit 2) by the check's consistency part (its limits are
/// what the simulation judges).
fn consistent(plan: &Plan, model: &Model, model_file: &Path) -> Result<(), Error> {
    let robot = redundant_plan::robot::load(model)?;
    robot.check_consistency(plan, model_file).map(|_| ())
}

/// The fig6 scenario: the hand held still at --point (the Table I arm) or at the start key's
/// pose (a chain arm), the elbow swung by a bang-bang redundant acceleration.
fn run_fig6(cli: &Cli, config: &HarnessConfig) -> Result<ExitCode, Error> {
    let dir = cli
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results/fig6"));
    let out_dir = OutDir::new(&dir, &run_files())?;
    let model_file = cli.model.clone().unwrap_or_else(|| DEFAULT_MODEL.into());
    let model = Model::from_xml(&model_file)?;
    let sim_arm = SimArm::from_model(&model, None)?;
    let config = &config.for_arm_from(&sim_arm, cli.config.as_deref())?;
    let scenario = Fig6Scenario::for_arm(&sim_arm, cli.point);
    let (reference, out, est, summary) = fig6(&model, &scenario, config)?;
    let dir = out_dir.write(|tmp| write_fig6(tmp, &reference, &out, &est, &summary))?;
    let peaks: Vec<String> = summary
        .peak_torque_ratio
        .iter()
        .map(|r| format!("{r:.3}"))
        .collect();
    redundant_plan::say!(
        "fig6: RMS error / range: Rx {:.3}, Rv {:.3}, Ra {:.3}; peak |tau|/tau_lim {}",
        summary.rx_rms_rel,
        summary.rv_rms_rel,
        summary.ra_rms_rel,
        peaks.join(" / ")
    );
    redundant_plan::say!("files in {}", dir.display());
    Ok(gate(&sim_arm.torque_limit, summary.failure))
}

/// The fig8 run's lines on stdout.
fn print_fig8(plan: &Plan, summary: &Fig8Summary, dir: &Path) {
    redundant_plan::say!(
        "{} plan at {:.4} m/s (margin {}), {} physics steps",
        plan.method,
        plan.hand_speed,
        plan.torque_margin,
        summary.steps
    );
    for (j, s) in summary.joints.iter().enumerate() {
        redundant_plan::say!(
            "  joint {}: peak |tau|/tau_lim {:.3} ({:+.1} % over the planned bound) at {:.3} s; tracking RMS {:.2e} max {:.2e} rad",
            j + 1,
            s.peak_torque_ratio,
            100.0 * s.overshoot_above_planned,
            s.peak_time_s,
            s.rms_tracking_error_rad,
            s.max_tracking_error_rad
        );
    }
    redundant_plan::say!(
        "  hand: max deviation {:.3} mm, speed error RMS {:.2} % max {:.2} %",
        summary.max_hand_deviation_mm,
        summary.hand_speed_error_rms_pct,
        summary.hand_speed_error_max_pct
    );
    redundant_plan::say!("  files in {}", dir.display());
}

/// The torque gate: exit 0 with PASS when no joint left tau_lim (N m, per joint), else exit 1
/// with one line naming the joint, its torque (N m) and the time (s).
fn gate(torque_limit: &[f64], failure: Option<OverLimit>) -> ExitCode {
    match failure {
        None => {
            redundant_plan::say!("PASS: every joint's torque stays within tau_lim");
            ExitCode::SUCCESS
        }
        Some(OverLimit {
            joint,
            time_s,
            torque_nm,
        }) => {
            eprintln!(
                "FAIL: joint {joint} torque {torque_nm:.4} N m exceeds tau_lim {:.3} N m at t = {time_s:.3} s",
                torque_limit[joint - 1]
            );
            ExitCode::from(1)
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // an interrupted run removes what it was writing
    redundant_plan::staging::remove_on_interrupt();
    redundant_plan::exit_code(run(&cli))
}
