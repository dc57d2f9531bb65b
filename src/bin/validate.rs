//! `validate`: the fastest plan whose simulated torques stay within tau_lim (margin search).

use clap::Parser;
use redundant_plan::output::{OutDir, OutFile};
use redundant_plan::path::HandPath;
use redundant_plan::planner::Quiet;
use redundant_plan::planner::{Method, PlannerConfig};
use redundant_plan::report::methods::MethodRow;
use redundant_plan::report::simfiles::{run_files, write_fig8};
use redundant_plan::robot::Robot;
use redundant_plan::sim::arm::SimArm;
use redundant_plan::sim::config::HarnessConfig;
use redundant_plan::sim::servo_range::{check_settings, ServoRange};
use redundant_plan::validate::{validate, Setup, Trial, Validated};
use redundant_plan::Error;
use redundant_plan::Refusal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Plans at a margin, simulates, and bisects the margin to the fastest plan that passes the
/// harness's torque gate; writes that plan (results/validated.json) and its results
/// (results/validated/).
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    /// Hand path file: JSON, G-code or DXF (as `plan` reads them; corners are refused).
    #[arg(default_value = "paths/frame.json")]
    path: PathBuf,
    /// Harness settings (TOML).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Smallest and largest margin searched.
    #[arg(long, num_args = 2, default_values_t = [0.0, 0.3], allow_negative_numbers = true)]
    margins: Vec<f64>,
    /// Margin resolution of the bisection.
    #[arg(long, default_value_t = 0.005)]
    resolution: f64,
    /// Output plan file (its results go beside it, in a folder of the same name).
    #[arg(short, long, default_value = "results/validated.json")]
    output: PathBuf,
    /// Arm model (MJCF or URDF) [default: the path's own `model`, else models/arm3.xml].
    #[arg(long)]
    model: Option<PathBuf>,
    /// Planner whose margin is searched (optimal, the fastest, by default; proposed is the
    /// paper's).
    #[arg(long, value_enum, default_value = "optimal")]
    method: Method,
    /// For every path in paths/ made for the arm (its own model is the model's: `--model`,
    /// else the path argument's): each method's speed, its ratio to the pointwise bound, its
    /// time, and the validated speeds of proposed and optimal, into results/methods.md and .csv.
    #[arg(long)]
    methods: bool,
    /// Every trial must also pass at the 16 corners of a range of servos (as `sim
    /// --servo-range`: the range in a TOML file, or without FILE the built-in one); the speed
    /// validated is the fastest that passes them all. Give FILE as --servo-range=FILE, or the
    /// option after the path.
    #[arg(long, value_name = "FILE", num_args = 0..=1, conflicts_with = "methods")]
    servo_range: Option<Option<PathBuf>>,
    /// Hand acceleration of the trapezoidal ramps in and out, m/s^2 (halved when needed), as
    /// `plan --ramp-acceleration`: every plan tried uses it.
    #[arg(long, default_value_t = PlannerConfig::default().search.ramp.acceleration)]
    ramp_acceleration: f64,
}

/// The margin range searched, [smallest, largest] (clap gives exactly two).
fn margins(cli: &Cli) -> [f64; 2] {
    [cli.margins[0], cli.margins[1]]
}

/// The planner settings every plan of this run uses: `method` at the defaults, with the
/// command line's ramp acceleration (m/s^2).
fn planner(cli: &Cli, method: Method) -> PlannerConfig {
    let mut config = PlannerConfig {
        method,
        ..PlannerConfig::default()
    };
    config.search.ramp.acceleration = cli.ramp_acceleration;
    config
}

/// `--methods`: every method on every path in paths/ made for the arm, with the pointwise bound
/// and the validated speeds of proposed and optimal, into results/methods.md and .csv; a path
/// that does not read is skipped, named, and one the bound refuses gets that row's error (the
/// rest of the table still runs). No path made for the arm: [`Error::NoPathForModel`].
fn methods_table(
    cli: &Cli,
    (model, model_file): (&redundant_plan::mujoco::Model, &std::path::Path),
    arm: &dyn Robot,
    harness: &HarnessConfig,
) -> Result<(), Error> {
    let out =
        redundant_plan::report::outputs(std::path::Path::new("results"), "methods", ["md", "csv"])?;
    let mut files: Vec<PathBuf> = std::fs::read_dir("paths")
        .map_err(|source| Error::Io {
            path: "paths".into(),
            source,
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    let mut rows = Vec::new();
    for file in files {
        let path = match HandPath::from_file(&file) {
            Ok(path) => path,
            Err(e) => {
                eprintln!("{}: skipped: {e}", file.display());
                continue;
            }
        };
        if !path.made_for(model_file) {
            let (p, m) = (file.display(), path.model_file(None));
            eprintln!("{p}: made for {}, not this arm: skipped", m.display());
            continue;
        }
        let (bound, mut here) = bound_row(arm, &path);
        here.extend(method_rows(cli, model_file, arm, &path));
        here.extend(validated_rows(
            cli,
            (model, model_file),
            arm,
            harness,
            &path,
        ));
        for r in &here {
            eprintln!("{}", r.line(bound));
        }
        rows.extend(here.into_iter().map(|r| (r, bound)));
    }
    if rows.is_empty() {
        return Err(Error::NoPathForModel {
            model: model_file.to_path_buf(),
            folder: "paths".into(),
        });
    }
    let md = redundant_plan::report::methods::write_methods(&rows, &out)?;
    redundant_plan::say!(part: "{md}");
    redundant_plan::say!("written: results/methods.md, results/methods.csv");
    Ok(())
}

/// The path's pointwise bound (its minimum, m/s; NaN where it is refused) and its row (with
/// the refusal).
fn bound_row(arm: &dyn Robot, path: &HandPath) -> (f64, Vec<MethodRow>) {
    let t0 = std::time::Instant::now();
    let margin = PlannerConfig::default().search.margin;
    let bound = arm
        .bound(path, margin, 1e-3)
        .map(|b| b.iter().map(|b| b.speed).fold(f64::INFINITY, f64::min));
    let row = MethodRow {
        path: path.name().to_string(),
        method: "pointwise bound".into(),
        speed: bound.as_ref().copied().map_err(|e| e.to_string()),
        seconds: t0.elapsed().as_secs_f64(),
    };
    (bound.unwrap_or(f64::NAN), vec![row])
}

/// Each method's checked speed on the path (proposed with manual and automatic sections).
fn method_rows(
    cli: &Cli,
    model_file: &std::path::Path,
    arm: &dyn Robot,
    path: &HandPath,
) -> Vec<MethodRow> {
    use redundant_plan::planner::SectionMode;
    let variants = [
        ("proposed", Method::Proposed, SectionMode::Manual),
        (
            "proposed, auto sections",
            Method::Proposed,
            SectionMode::Auto,
        ),
        ("previous", Method::Previous, SectionMode::Manual),
        ("ra0", Method::Ra0, SectionMode::Manual),
        (
            "optimal (viable sets, 64 bins)",
            Method::Optimal,
            SectionMode::Manual,
        ),
    ];
    variants
        .into_iter()
        .map(|(label, method, sections)| {
            let config = PlannerConfig {
                sections,
                ..planner(cli, method)
            };
            let t0 = std::time::Instant::now();
            let speed = arm
                .checked_plan(path, &config, model_file, &Quiet)
                .map(|(p, _)| p.hand_speed)
                .map_err(|e| e.to_string());
            MethodRow {
                path: path.name().to_string(),
                method: label.into(),
                speed,
                seconds: t0.elapsed().as_secs_f64(),
            }
        })
        .collect()
}

/// The validated speeds (margin search in the harness) of proposed and optimal on the path.
fn validated_rows(
    cli: &Cli,
    (model, model_file): (&redundant_plan::mujoco::Model, &std::path::Path),
    arm: &dyn Robot,
    harness: &HarnessConfig,
    path: &HandPath,
) -> Vec<MethodRow> {
    [Method::Proposed, Method::Optimal]
        .into_iter()
        .map(|method| {
            let t0 = std::time::Instant::now();
            let base = planner(cli, method);
            let setup = Setup {
                model,
                arm,
                model_file,
                path,
                base: &base,
                harness,
                servos: None,
                planning: &redundant_plan::planner::Quiet,
            };
            let v = validate(&setup, margins(cli), cli.resolution, &|_| {});
            let (label, speed) = match v {
                Ok(v) => (
                    format!(
                        "validated ({}, margin {:.3})",
                        method.name(),
                        v.plan.torque_margin
                    ),
                    Ok(v.plan.hand_speed),
                ),
                Err(e) => (format!("validated ({})", method.name()), Err(e.to_string())),
            };
            MethodRow {
                path: path.name().to_string(),
                method: label,
                speed,
                seconds: t0.elapsed().as_secs_f64(),
            }
        })
        .collect()
}

/// The validated plan's file and its results folder (the file's path without `.json`); the
/// file is none of `inputs`.
fn destinations(
    output: &std::path::Path,
    inputs: &[&std::path::Path],
) -> Result<(OutFile, OutDir), Error> {
    let file = OutFile::apart_from(output, inputs)?;
    if output.extension().is_none_or(|e| e != "json") {
        return Err(Error::Output {
            path: output.to_path_buf(),
            why: Refusal::Extension {
                expected: ".json",
                why: "the results folder beside the plan is named without it",
            },
        });
    }
    Ok((file, OutDir::new(&output.with_extension(""), &run_files())?))
}

/// `--methods` on the arm of `model_file`: its model read, the harness settings judged for it
/// before anything is planned, then the table.
fn methods_of(cli: &Cli, model_file: &std::path::Path) -> Result<(), Error> {
    let model = redundant_plan::mujoco::Model::from_xml(model_file)?;
    let harness = match &cli.config {
        Some(f) => HarnessConfig::from_file(f)?,
        None => HarnessConfig::default(),
    };
    let sim_arm = SimArm::from_model(&model, None)?;
    let harness = harness.for_arm_from(&sim_arm, cli.config.as_deref())?;
    let loaded = redundant_plan::robot::load(&model)?;
    // the settings every row shares, judged before the first row is planned
    redundant_plan::planner::check_config(&planner(cli, Method::Optimal))?;
    redundant_plan::validate::check_range(margins(cli), cli.resolution)?;
    methods_table(cli, (&model, model_file), loaded.as_ref(), &harness)
}

/// One margin tried, as a line above the bar (on a terminal) or on stderr.
fn show_trial(bar: Option<&indicatif::ProgressBar>, t: &Trial) {
    let line = match (t.speed, &t.peak_torque_ratio) {
        (Some(v), Some(r)) => format!(
            "margin {:.4}: {v:.4} m/s, simulated peak |tau|/tau_lim {}{}: {}",
            t.margin,
            peaks(r),
            t.servo_peak
                .map_or(String::new(), |p| format!(", over the servo range {p:.3}")),
            gate(t)
        ),
        _ => format!("margin {:.4}: no plan", t.margin),
    };
    match bar {
        Some(b) => {
            b.println(line);
            b.inc(1);
        }
        None => eprintln!("{line}"),
    }
}

fn run(cli: &Cli) -> Result<(), Error> {
    if let (true, Some(model_file)) = (cli.methods, &cli.model) {
        // the table's paths are paths/'s: the path argument is not read
        return methods_of(cli, model_file);
    }
    // a G-code or DXF path as `plan` reads it (without --fillet: corners are refused)
    let (path, _) = redundant_plan::cad::read_path(&cli.path, None)?;
    let model_file = path.model_file(cli.model.as_deref());
    if cli.methods {
        return methods_of(cli, &model_file);
    }
    let model = redundant_plan::mujoco::Model::from_xml(&model_file)?;
    let harness = match &cli.config {
        Some(f) => HarnessConfig::from_file(f)?,
        None => HarnessConfig::default(),
    };
    let servos = ServoRange::chosen(cli.servo_range.as_ref().map(Option::as_deref))?;
    let loaded = redundant_plan::robot::load(&model)?;
    // the harness settings judged for this arm before anything is planned
    let sim_arm = SimArm::from_model(&model, path.spec.frame)?;
    let harness = harness.for_arm_from(&sim_arm, cli.config.as_deref())?;
    if let Some(r) = &servos {
        check_settings(r, &sim_arm, &harness)?;
    }
    let range = margins(cli);
    let base = planner(cli, cli.method);
    redundant_plan::planner::check_config(&base)?;
    let bar = margin_bar(range, cli.resolution);
    let show = |t: &Trial| show_trial(bar.as_ref(), t);
    // every destination is checked now, not after the search, and none is an input
    let mut read = redundant_plan::plan::run_inputs(&cli.path, &model_file)?;
    read.extend(cli.config.clone());
    read.extend(cli.servo_range.clone().flatten());
    let inputs: Vec<&std::path::Path> = read.iter().map(PathBuf::as_path).collect();
    let (out, dir) = destinations(&cli.output, &inputs)?;
    let setup = Setup {
        model: &model,
        arm: loaded.as_ref(),
        model_file: &model_file,
        path: &path,
        base: &base,
        harness: &harness,
        servos: servos.as_ref(),
        planning: &redundant_plan::planner::Quiet,
    };
    let v = validate(&setup, range, cli.resolution, &show);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let v = v?;
    // the plan staged, the folder swapped in, then the plan renamed, the two renames as one
    // step: a failure before them leaves neither, an interrupt waits for both
    let staged = out.stage(v.plan.to_json()?.as_bytes())?;
    let dir = dir.write_then(
        |tmp| {
            let files = (&sim_arm, &v.plan);
            write_fig8(tmp, files, &v.outcome, &v.summary, (&v.trials, &[]))
        },
        || staged.commit(),
    )?;
    print_validated(&v, &cli.output, &dir);
    Ok(())
}

/// The validated plan's speed, margin and peaks (and over the servo range, when there is one),
/// the margin curve, and where the files went.
fn print_validated(v: &Validated, output: &Path, dir: &Path) {
    let r: Vec<f64> = v
        .summary
        .joints
        .iter()
        .map(|j| j.peak_torque_ratio)
        .collect();
    // the validated margin's worst peak over the servo range
    let over = v
        .trials
        .iter()
        .find(|t| t.margin == v.plan.torque_margin)
        .and_then(|t| t.servo_peak)
        .map_or(String::new(), |p| format!(", over the servo range {p:.3}"));
    redundant_plan::say!(
        "validated speed {:.4} m/s at margin {:.4}; simulated peak |tau|/tau_lim {}{over}",
        v.plan.hand_speed,
        v.plan.torque_margin,
        peaks(&r)
    );
    print_curve(v);
    redundant_plan::say!(
        "{} margins tried (curve.csv); plan {}, results in {}",
        v.trials.len(),
        output.display(),
        dir.display()
    );
}

/// On a terminal, a bar over the margins the search will try (the default margin, both ends,
/// then halvings of the range down to the resolution); None in a log, where each margin is a
/// plain line.
fn margin_bar(range: [f64; 2], resolution: f64) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let halvings = ((range[1] - range[0]) / resolution).max(1.0).log2().ceil();
    let bar = indicatif::ProgressBar::new(3 + halvings as u64);
    let style = indicatif::ProgressStyle::with_template(
        "[{elapsed_precise}] {bar:30} {pos}/{len} margins (plan, then simulate each)",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    Some(bar)
}

/// Peak |tau| / tau_lim per joint, as "a / b / c" (three decimals each).
fn peaks(r: &[f64]) -> String {
    let each: Vec<String> = r.iter().map(|x| format!("{x:.3}")).collect();
    each.join(" / ")
}

/// The harness gate's verdict on a trial.
fn gate(t: &Trial) -> &'static str {
    if t.pass {
        "pass"
    } else {
        "fail"
    }
}

/// The margin curve (margin, planned speed, simulated peaks), and how far the validated speed
/// lies below the plan at margin 0 when that was tried.
fn print_curve(v: &redundant_plan::validate::Validated) {
    redundant_plan::say!("margin  speed [m/s]  simulated peak |tau|/tau_lim  gate");
    for t in &redundant_plan::validate::by_margin(&v.trials) {
        match (t.speed, &t.peak_torque_ratio) {
            (Some(s), Some(r)) => {
                redundant_plan::say!(
                    "{:.4}  {s:.4}       {}          {}",
                    t.margin,
                    peaks(r),
                    gate(t)
                )
            }
            _ => redundant_plan::say!("{:.4}  no motion", t.margin),
        }
    }
    let v_plan = v.plan.hand_speed;
    if let Some((m, below)) = redundant_plan::validate::below_least_margin(v_plan, &v.trials) {
        redundant_plan::say!(
            "validated speed {v_plan:.4} m/s is {below:.1} % below the plan at margin {m:.4} (the smallest tried)"
        );
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // an interrupted run removes what it was writing
    redundant_plan::staging::remove_on_interrupt();
    redundant_plan::exit_code(run(&cli).map(|()| ExitCode::SUCCESS))
}
