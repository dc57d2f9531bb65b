//! `plan`: the planner's command-line front end.

use clap::{ArgGroup, CommandFactory, Parser};
use redundant_plan::cad;
use redundant_plan::mujoco::Model;
use redundant_plan::output::{not_an_input, OutFile};
use redundant_plan::path::HandPath;
use redundant_plan::plan::Plan;
use redundant_plan::planner::bound::BoundPoint;
use redundant_plan::planner::RampConfig;
use redundant_plan::planner::SearchConfig;
use redundant_plan::planner::{self, Method, PlannerConfig};
use redundant_plan::report::progress::SpeedProgress;
use redundant_plan::robot::{self, CheckReport, Robot};
use redundant_plan::{report, Error};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Plans the fastest constant-hand-speed motion of an arm with one redundant degree of freedom
/// (the Table I 3-link arm, or a chain of 3 to 7 joints such as models/iiwa14.xml and
/// models/ur5e.xml) along a hand path
/// (Okabe & Aiyama), writes it as plan.json and checks it independently.
///
/// --check, --info, --bound and --table2 are modes of their own instead of planning: at most
/// one of them.
#[derive(Parser, Debug, Clone)]
#[command(version, about)]
#[command(group(ArgGroup::new("mode").args(["check", "table2", "bound", "info"]).multiple(false)))]
struct Cli {
    /// Hand path file: JSON (see DESIGN.md), G-code (.nc, .ngc, .gcode, .tap) or DXF (.dxf);
    /// a G-code or DXF path is written as JSON beside the plan (PLAN.path.json).
    #[arg(default_value = "paths/frame.json")]
    path: PathBuf,
    /// Round each corner between two lines of a G-code or DXF path by an arc of this radius
    /// (m); without it such a corner is refused, named.
    #[arg(long, value_name = "R")]
    fillet: Option<f64>,
    /// Planner: proposed (partitioned, the paper's), previous (whole path difficult, [3]),
    /// ra0 (Ra = 0, minimum joint-acceleration norm) or optimal (viable sets over the redundant
    /// state, beyond the paper: the fastest on every shipped path, so the default).
    #[arg(long, value_enum, default_value = "optimal")]
    method: Method,
    /// Fraction of the torque limits held back while planning (the paper's V-C safety margin).
    #[arg(long, default_value_t = PlannerConfig::default().search.margin, allow_negative_numbers = true)]
    margin: f64,
    /// Output plan file.
    #[arg(short, long, default_value = "results/plan.json")]
    output: PathBuf,
    /// Arm model (MJCF, or a URDF with its sidecar NAME.urdf.toml); the single source of truth
    /// for the arm [default: models/arm3.xml; with --check, the plan's own model, found as
    /// `sim` finds it].
    #[arg(long)]
    model: Option<PathBuf>,
    /// How the proposed method partitions the path: manual (arcs plus --lead) or auto (where
    /// the natural Ra = 0 motion breaks a limit, measured).
    #[arg(long, value_enum, default_value = "manual")]
    sections: planner::SectionMode,
    /// Rx bins per elbow branch of the optimal method's viable sets (finer is slower).
    #[arg(long, default_value_t = PlannerConfig::default().bins)]
    bins: usize,
    /// With --method optimal: plan again at twice the bins and report both speeds.
    #[arg(long, conflicts_with = "mode")]
    convergence: bool,
    /// With --method optimal: write viability.csv and .svg beside the plan (where the viable
    /// sets narrow along s, and the plan's Rv against the viable interval at its Rx).
    #[arg(long, conflicts_with = "mode")]
    sets: bool,
    /// Lead before and after each arc in its difficult section, m (the proposed method's).
    #[arg(long, default_value_t = PlannerConfig::default().lead)]
    lead: f64,
    /// First constant hand speed tried, m/s (halved automatically while infeasible).
    #[arg(long, default_value_t = PlannerConfig::default().search.initial_speed)]
    initial_speed: f64,
    /// Speed step between attempts, m/s (then bisection to 0.001 m/s).
    #[arg(long, default_value_t = PlannerConfig::default().search.speed_step)]
    speed_step: f64,
    /// Hand acceleration of the trapezoidal ramps in and out, m/s^2 (halved when needed).
    #[arg(long, default_value_t = PlannerConfig::default().search.ramp.acceleration)]
    ramp_acceleration: f64,
    /// Check an existing plan file instead of planning (exit 1 when it fails).
    #[arg(long, value_name = "PLAN.json")]
    check: Option<PathBuf>,
    /// Run the three methods on the path and write results/table2.md and .csv (Table II).
    #[arg(long)]
    table2: bool,
    /// Compute the pointwise physical upper bound on the hand speed along the path and write
    /// results/bound.csv and .svg (where the path is hard, and what binds there).
    #[arg(long)]
    bound: bool,
    /// Print a summary of the model and the path, and stop.
    #[arg(long)]
    info: bool,
    /// No progress on stderr.
    #[arg(long)]
    quiet: bool,
}

/// What one run does: one mode, chosen by its flag (clap refuses two together), else planning.
#[derive(Debug, Clone, PartialEq)]
enum Mode {
    /// `--check PLAN.json`: the independent check of a plan file.
    Check(PathBuf),
    /// `--info`: the model and the path, summarised.
    Info,
    /// `--bound`: the pointwise upper bound on the hand speed.
    Bound,
    /// `--table2`: the paper's three methods side by side.
    Table2,
    /// Plan with `--method` (and, for optimal, `--sets` and `--convergence`).
    Plan,
}

impl Mode {
    /// The mode of `cli`; exits with clap's usage error (status 2) when --sets or
    /// --convergence is given without --method optimal.
    fn of(cli: &Cli) -> Mode {
        let mode = match (&cli.check, cli.info, cli.bound, cli.table2) {
            (Some(file), ..) => Mode::Check(file.clone()),
            (None, true, ..) => Mode::Info,
            (None, false, true, _) => Mode::Bound,
            (None, false, false, true) => Mode::Table2,
            _ => Mode::Plan,
        };
        let conflict = |message: String| {
            Cli::command()
                .error(clap::error::ErrorKind::ArgumentConflict, message)
                .exit()
        };
        let auto = cli.sections == planner::SectionMode::Auto;
        if mode == Mode::Plan && auto && cli.method != Method::Proposed {
            conflict(
                "--sections auto needs --method proposed (the sections are the paper's method's)"
                    .into(),
            );
        }
        if (cli.sets || cli.convergence) && cli.method != Method::Optimal {
            let flag = match (cli.sets, cli.convergence) {
                (true, true) => "--sets (and --convergence)",
                (true, false) => "--sets",
                _ => "--convergence",
            };
            conflict(format!(
                "{flag} needs --method optimal (the viable sets are its own)"
            ));
        }
        mode
    }
}

fn config_of(cli: &Cli, method: Method) -> PlannerConfig {
    PlannerConfig {
        method,
        search: SearchConfig {
            margin: cli.margin,
            initial_speed: cli.initial_speed,
            speed_step: cli.speed_step,
            ramp: RampConfig {
                acceleration: cli.ramp_acceleration,
                ..RampConfig::default()
            },
            ..SearchConfig::default()
        },
        lead: cli.lead,
        sections: cli.sections,
        bins: cli.bins,
    }
}

/// A checked plan, how long planning took and what the check measured.
struct Planned {
    plan: Plan,
    /// Planning time, s.
    secs: f64,
    report: CheckReport,
}

/// Plans and checks.
fn plan_one(cli: &Cli, arm: &dyn Robot, path: &HandPath, method: Method) -> Result<Planned, Error> {
    let progress = SpeedProgress::new(cli.quiet).along_path(path.length);
    let config = config_of(cli, method);
    let t0 = Instant::now();
    let model = model_of(cli, path);
    let checked = arm.checked_plan(path, &config, &model, &progress);
    progress.finish();
    let (plan, report) = checked?;
    let secs = t0.elapsed().as_secs_f64();
    Ok(Planned { plan, secs, report })
}

fn print_summary(plan: &Plan, secs: f64, r: &CheckReport, out: &std::path::Path) {
    let stats = &plan.stats;
    redundant_plan::say!(
        "method {}: {:.4} m/s constant hand speed, planned in {:.2} s ({} joints)",
        plan.method,
        plan.hand_speed,
        secs,
        plan.joints()
    );
    if plan.method == planner::Method::Optimal.name() {
        redundant_plan::say!(
            "  viable sets over (Rx, Rv), both elbow branches; speeds tried {}",
            stats["speeds"]
        );
    } else {
        redundant_plan::say!(
            "  sections {} ({} difficult); speeds tried {}, edge states {}, connections {}",
            plan.sections.len(),
            plan.sections
                .iter()
                .filter(|s| s.kind == redundant_plan::plan::SectionKind::Difficult)
                .count(),
            stats["speeds"],
            stats["edge_states"],
            stats["connections"]
        );
    }
    let ratio = |v: &[f64]| {
        let each: Vec<String> = v.iter().map(|x| format!("{x:.3}")).collect();
        each.join(" / ")
    };
    let turn = r
        .orientation_error_rad
        .map(|e| format!(", orientation error {e:.1e} rad"))
        .unwrap_or_default();
    redundant_plan::say!(
        "  check passed: path deviation {:.2e} m{turn}, speed error {:.1e}, tau error {:.1e} N m",
        r.path_deviation_m,
        r.speed_error,
        r.tau_error
    );
    redundant_plan::say!(
        "  peak |tau|/limit per joint: samples {}, intervals {}",
        ratio(&r.torque_ratio),
        ratio(&r.interval_torque_ratio)
    );
    redundant_plan::say!("  peak |qd|/limit per joint: {}", ratio(&r.velocity_ratio));
    if let Some(steps) = &r.torque_steps {
        let away = steps.away.map_or("none".into(), |a| {
            format!(
                "{:.3} tau_lim (joint {} at s = {:.4} m)",
                a.ratio, a.joint, a.s
            )
        });
        let at = steps
            .at_jumps
            .map_or("none".into(), |a| format!("{:.3}", a.ratio));
        redundant_plan::say!(
            "  largest torque change between samples: {away} away from the hand's acceleration \
             jumps, {at} at them"
        );
    }
    redundant_plan::say!(
        "  {} samples ({:.3} s with ramps) written to {}",
        plan.len(),
        (plan.len() - 1) as f64 * plan.dt,
        out.display()
    );
}

/// One line naming the files written.
fn print_written(files: &[PathBuf]) {
    let names: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
    redundant_plan::say!("written: {}", names.join(", "));
}

/// The optimal method's sets along `plan` at `--bins`, into viability.csv and .svg beside it
/// (`out`).
fn write_sets(
    cli: &Cli,
    arm: &dyn Robot,
    path: &HandPath,
    plan: &Plan,
    out: &[OutFile; 2],
) -> Result<(), Error> {
    let points = arm.profile(path, plan, cli.bins)?;
    print_written(&report::write_viability(&points, out)?);
    Ok(())
}

/// The viability.csv and .svg `--sets` writes, checked before planning (None without it).
fn sets_outputs(cli: &Cli) -> Result<Option<[OutFile; 2]>, Error> {
    if !cli.sets {
        return Ok(None);
    }
    Ok(Some(report::outputs(
        &results_dir(cli),
        "viability",
        ["csv", "svg"],
    )?))
}

/// The folder of the output plan (results/ by default), where tables and bounds go too.
fn results_dir(cli: &Cli) -> PathBuf {
    cli.output
        .parent()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("results"))
}

/// The model file of a planning run: `--model`, else the path's own, else the default arm.
fn model_of(cli: &Cli, path: &HandPath) -> PathBuf {
    path.model_file(cli.model.as_deref())
}

/// `--check`: the independent check of an existing plan (exit 1 when it fails).
fn run_check(cli: &Cli, file: &Path) -> Result<ExitCode, Error> {
    let plan = Plan::read(file)?;
    let model = plan.locate_model(file, cli.model.as_deref())?;
    // by MuJoCo alone, the hand judged by the arm's task
    let report = robot::load_file(&model)?
        .check(&plan, &model)
        .and_then(|r| json(&r));
    Ok(match report {
        Ok(r) => {
            redundant_plan::say!(
                "{}: check passed ({:.4} m/s, {} samples)",
                file.display(),
                plan.hand_speed,
                plan.len()
            );
            redundant_plan::say!("{r}");
            ExitCode::SUCCESS
        }
        Err(e @ Error::Check { .. }) => {
            eprintln!("error: {}: {e}", file.display());
            ExitCode::from(1)
        }
        Err(e) => return Err(e),
    })
}

/// A check's report as pretty JSON.
fn json(r: &impl serde::Serialize) -> Result<String, Error> {
    Ok(serde_json::to_string_pretty(r).unwrap_or_default())
}

/// `--bound`: the pointwise upper bound along the path (`bound`: computes it every `ds`, m)
/// into bound.csv and .svg.
fn run_bound(
    cli: &Cli,
    bound: impl FnOnce(f64) -> Result<Vec<BoundPoint>, Error>,
) -> Result<ExitCode, Error> {
    let out = report::outputs(&results_dir(cli), "bound", ["csv", "svg"])?;
    let t0 = Instant::now();
    let points = bound(1e-3)?;
    let written = report::write_bound(&points, &out)?;
    let worst = points.iter().min_by(|a, b| a.speed.total_cmp(&b.speed));
    if let Some(w) = worst {
        redundant_plan::say!("pointwise bound (margin {}): minimum {:.4} m/s at s = {:.4} m ({}), {} points in {:.1} s", cli.margin, w.speed, w.s, w.binding.short(), points.len(), t0.elapsed().as_secs_f64());
    }
    print_written(&written);
    Ok(ExitCode::SUCCESS)
}

/// A method's checked plan and its planning time (s), on whichever arm `--table2` runs.
type PlanMethod<'a> = &'a dyn Fn(Method) -> Result<(Plan, f64), Error>;

/// `--table2`: the paper's three methods (each planned and checked by `plan_method`) into
/// table2.md and .csv, their folder checked before anything is planned.
fn run_table2(cli: &Cli, plan_method: PlanMethod) -> Result<ExitCode, Error> {
    let out = report::outputs(&results_dir(cli), "table2", ["md", "csv"])?;
    let mut rows = Vec::new();
    for method in [Method::Proposed, Method::Previous, Method::Ra0] {
        let (plan, secs) = plan_method(method)?;
        rows.push(report::Table2Row {
            method: method.name(),
            speed: plan.hand_speed,
            seconds: secs,
            stats: plan.stats.clone(),
        });
    }
    let written = report::write_table2(&rows, &out)?;
    redundant_plan::say!(part:
        "{}",
        std::fs::read_to_string(&written[0]).unwrap_or_default()
    );
    print_written(&written);
    Ok(ExitCode::SUCCESS)
}

/// What reading a G-code or DXF path did, on stderr (nothing for a JSON path).
fn report_import(cli: &Cli, imported: &cad::Imported) {
    if let Some(r) = imported.rounded {
        eprintln!(
            "fillet: {} corners rounded by arcs of {} m; the path departs up to {:.4} mm from the drawing",
            r.corners,
            cli.fillet.unwrap_or_default(),
            r.departure * 1e3
        );
    }
    if cad::Format::of(&cli.path) != cad::Format::Json {
        eprintln!(
            "{}: the path planned passes within {:.4} mm of every drawn end and arc middle",
            cli.path.display(),
            imported.off * 1e3
        );
    }
}

fn run(cli: &Cli, mode: Mode) -> Result<ExitCode, Error> {
    // the check reads its arm from the plan; every other mode reads the model and the path,
    // and the planning modes check the settings before any output or planning
    // the path and the model, each read once: a model named by --model before the path (it is
    // refused first), else the path's own after it
    let read = || -> Result<(HandPath, PathBuf, Model), Error> {
        let given = cli.model.as_ref().map(|f| Model::from_xml(f)).transpose()?;
        let (path, imported) = cad::read_path(&cli.path, cli.fillet)?;
        if !cli.quiet {
            report_import(cli, &imported);
        }
        let file = model_of(cli, &path);
        let model = match given {
            Some(m) => m,
            None => Model::from_xml(&file)?,
        };
        Ok((path, file, model))
    };
    match mode {
        Mode::Check(file) => run_check(cli, &file),
        Mode::Info => {
            let (path, file, model) = read()?;
            let arm = robot::load(&model)?;
            redundant_plan::say!(part: "{}", arm.summary(&file.display().to_string(), &path)?);
            Ok(ExitCode::SUCCESS)
        }
        Mode::Bound => {
            let (path, _, model) = read()?;
            planner::check_config(&config_of(cli, cli.method))?;
            let arm = robot::load(&model)?;
            run_bound(cli, |ds| arm.bound(&path, cli.margin, ds))
        }
        Mode::Table2 => {
            let (path, _, model) = read()?;
            let arm = robot::load(&model)?;
            planner::check_config(&config_of(cli, cli.method))?;
            run_table2(cli, &|m| {
                plan_one(cli, arm.as_ref(), &path, m).map(|p| (p.plan, p.secs))
            })
        }
        Mode::Plan => {
            // neither output is a file given on the command line, before anything is read (the
            // model a path names is checked once it is read)
            let given: Vec<&Path> = [Some(cli.path.as_path()), cli.model.as_deref()]
                .into_iter()
                .flatten()
                .collect();
            not_an_input(&cli.output, &given)?;
            not_an_input(&cli.output.with_extension("path.json"), &given)?;
            let (path, _, model) = read()?;
            let arm = robot::load(&model)?;
            planner::check_config(&config_of(cli, cli.method))?;
            run_plan(cli, arm.as_ref(), &path)
        }
    }
}

/// Plans with `--method`, writes the plan (and with optimal the sets and the convergence).
fn run_plan(cli: &Cli, arm: &dyn Robot, path: &HandPath) -> Result<ExitCode, Error> {
    // every destination is checked before planning, none of them an input of the run
    // the path file and every file the model is read from (its includes, its sidecar)
    let read = redundant_plan::plan::run_inputs(&cli.path, &model_of(cli, path))?;
    let inputs: Vec<&Path> = read.iter().map(PathBuf::as_path).collect();
    let out = OutFile::apart_from(&cli.output, &inputs)?;
    // the path planned, beside the plan, when it was not a JSON spec already
    let path_out = match cad::Format::of(&cli.path) {
        cad::Format::Json => None,
        _ => Some(OutFile::apart_from(
            &cli.output.with_extension("path.json"),
            &inputs,
        )?),
    };
    let sets = sets_outputs(cli)?;
    let Planned {
        plan,
        secs,
        report: r,
    } = plan_one(cli, arm, path, cli.method)?;
    // both written whole to temporaries first, then renamed one right after the other (the
    // path, then the plan): a failure before the renames leaves neither, an interrupt waits
    let staged = match &path_out {
        Some(file) => {
            let text = serde_json::to_string_pretty(&path.spec).map_err(|source| Error::Json {
                what: file.path.display().to_string(),
                source,
            })?;
            Some((file, file.stage((text + "\n").as_bytes())?))
        }
        None => None,
    };
    let staged_plan = out.stage(plan.to_json()?.as_bytes())?;
    // the two renames as one step: an interrupt comes after both
    let path_written = redundant_plan::staging::uninterrupted(|| {
        let written = match staged {
            Some((file, staged)) => {
                staged.commit()?;
                Some(file)
            }
            None => None,
        };
        staged_plan.commit()?;
        Ok::<_, Error>(written)
    })?;
    print_summary(&plan, secs, &r, &cli.output);
    if let Some(file) = path_written {
        let from = cli.path.display();
        redundant_plan::say!(
            "  the path planned (from {from}) written to {}",
            file.path.display()
        );
    }
    if let Some(files) = &sets {
        write_sets(cli, arm, path, &plan, files)?;
    }
    if cli.convergence {
        let fine = finer(cli);
        let Planned {
            plan: p2, secs: s2, ..
        } = plan_one(&fine, arm, path, Method::Optimal)?;
        print_convergence(cli, &plan, &p2, s2);
    }
    Ok(ExitCode::SUCCESS)
}

/// `--convergence`'s settings: `cli` at twice the bins, quiet.
fn finer(cli: &Cli) -> Cli {
    Cli {
        bins: 2 * cli.bins,
        quiet: true,
        ..cli.clone()
    }
}

/// `--convergence`'s line: the optimal speed of `plan` at `--bins` and of `fine` at twice the
/// bins (planned in `secs` s), and the change.
fn print_convergence(cli: &Cli, plan: &Plan, fine: &Plan, secs: f64) {
    redundant_plan::say!(
        "convergence: {:.4} m/s at {} bins, {:.4} m/s at {} bins ({secs:.2} s); change {:+.4} m/s",
        plan.hand_speed,
        cli.bins,
        fine.hand_speed,
        2 * cli.bins,
        fine.hand_speed - plan.hand_speed
    );
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // an interrupted run removes what it was writing
    redundant_plan::staging::remove_on_interrupt();
    let mode = Mode::of(&cli);
    redundant_plan::exit_code(run(&cli, mode))
}
