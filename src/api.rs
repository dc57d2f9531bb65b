//! The library's front door: read a path and an arm, plan and check, simulate, as the
//! commands do them (the Python package calls exactly these). Above every other module; nothing
//! below depends on it.
//!
//! ```no_run
//! use redundant_plan::{checked_plan, read_path, simulate};
//! use redundant_plan::{HarnessConfig, Method, PlannerConfig, Quiet};
//! use std::path::Path;
//!
//! let path = read_path(Path::new("paths/frame.json"), None)?;
//! // the path's own model (models/arm3.xml), the command line's method and margin (0.1)
//! let config = PlannerConfig { method: Method::Optimal, ..PlannerConfig::default() };
//! let (plan, report) = checked_plan(&path, None, &config, &Quiet)?;
//! println!("{:.4} m/s, peak |tau|/limit {:?}", plan.hand_speed, report.torque_ratio);
//! let model = plan.locate_model(Path::new("plan.json"), None)?;
//! let run = simulate(&plan, &model, &HarnessConfig::default())?;
//! assert!(run.summary.pass);
//! # Ok::<(), redundant_plan::Error>(())
//! ```

use crate::error::Result;
use crate::mujoco::Model;
use crate::output::OutDir;
use crate::path::HandPath;
use crate::plan::Plan;
use crate::planner::{check_config, PlannerConfig, Progress};
use crate::robot::CheckReport;
use crate::sim::arm::SimArm;
use crate::sim::config::HarnessConfig;
use crate::sim::harness::Outcome;
use crate::sim::scenario::{fig8, Fig8Summary};
use crate::validate::{Setup, Trial};
use std::path::{Path, PathBuf};

/// The hand path in `file`: a JSON spec, G-code or DXF (by its extension, as `plan` reads it);
/// with `fillet` (m), a drawing's square corners are rounded by arcs of that radius (refused on
/// a JSON spec, which draws its own arcs).
pub fn read_path(file: &Path, fillet: Option<f64>) -> Result<HandPath> {
    crate::cad::read_path(file, fillet).map(|(path, _)| path)
}

/// Plans `path` with `config` (its settings checked first, as `plan` checks them) on the arm of
/// `model_file` (`None`: the path's own `model`, else models/arm3.xml) and checks the plan
/// independently by MuJoCo: the plan as `plan` writes it and the check's report. The speeds
/// tried are reported to `progress`; when [`Progress::cancelled`] turns true, planning stops
/// at the next speed ([`crate::Error::Interrupted`]).
pub fn checked_plan(
    path: &HandPath,
    model_file: Option<&Path>,
    config: &PlannerConfig,
    progress: &dyn Progress,
) -> Result<(Plan, CheckReport)> {
    let file = path.model_file(model_file);
    let robot = crate::robot::load(&Model::from_xml(&file)?)?;
    check_config(config)?;
    robot.checked_plan(path, config, &file, progress)
}

/// One run of a plan in the MuJoCo harness ([`simulate`]).
#[derive(Debug)]
pub struct Simulated {
    /// The arm as the harness drives it.
    pub arm: SimArm,
    /// What was recorded (per 1 ms tick: q, qd, the observer's estimates, tau; rad, rad/s,
    /// N m) and the peaks.
    pub outcome: Outcome,
    /// The measures `sim` prints and writes as summary.json, with the gate's verdict.
    pub summary: Fig8Summary,
}

impl Simulated {
    /// Writes the folder `sim` writes (report.html, fig8.csv and .svg, hand.csv and .svg,
    /// summary.json) at `dir`, whole or not at all (a folder holding other files is refused);
    /// the folder written.
    pub fn write_report(&self, plan: &Plan, dir: &Path) -> Result<PathBuf> {
        let out = OutDir::new(dir, &crate::report::simfiles::run_files())?;
        out.write(|tmp| {
            crate::report::simfiles::write_fig8(
                tmp,
                (&self.arm, plan),
                &self.outcome,
                &self.summary,
                (&[], &[]),
            )
        })
    }
}

/// Runs `plan` in the MuJoCo harness on the arm of `model_file` with the harness settings
/// `config` (the arm's own servo gains filled in), after the plan check's consistency part (an
/// inconsistent plan is refused, as `sim` refuses it).
pub fn simulate(plan: &Plan, model_file: &Path, config: &HarnessConfig) -> Result<Simulated> {
    let model = Model::from_xml(model_file)?;
    crate::robot::load(&model)?.check_consistency(plan, model_file)?;
    let arm = SimArm::from_model(&model, plan.path.frame)?;
    let config = config.for_arm(&arm)?;
    let (outcome, summary) = fig8(&model, &arm, plan, &config)?;
    Ok(Simulated {
        arm,
        outcome,
        summary,
    })
}

/// The fastest plan the harness's servo holds ([`validate_path`]): the plan, its run, and every
/// margin tried.
#[derive(Debug)]
pub struct ValidatedPlan {
    /// The fastest plan that passed the gate.
    pub plan: Plan,
    /// Its run in the harness.
    pub run: Simulated,
    /// Every trial (margin, speed m/s, peaks |tau|/tau_lim, verdict), in the order tried.
    pub trials: Vec<Trial>,
}

/// Where a margin search reports: each trial's planning (and whose
/// [`Progress::cancelled`] stops the search), and each finished trial.
pub type SearchProgress<'a> = (&'a dyn Progress, &'a dyn Fn(&Trial));

/// The margin search `validate` makes: plans `path` with `base` at margins in `margins` (the
/// fraction of tau_lim held back, [lo, hi]) bisected to `resolution`, each plan simulated
/// with `harness`, for the smallest margin whose plan passes the gate; on the arm of
/// `model_file` (`None`: the path's own). Each trial's planning reports to `progress` (its
/// [`Progress::cancelled`] stops the search), each finished trial to `on_trial`.
pub fn validate_path(
    path: &HandPath,
    model_file: Option<&Path>,
    (base, harness): (&PlannerConfig, &HarnessConfig),
    (margins, resolution): ([f64; 2], f64),
    (progress, on_trial): SearchProgress<'_>,
) -> Result<ValidatedPlan> {
    let file = path.model_file(model_file);
    let model = Model::from_xml(&file)?;
    let robot = crate::robot::load(&model)?;
    let arm = SimArm::from_model(&model, path.spec.frame)?;
    let harness = harness.for_arm(&arm)?;
    check_config(base)?;
    let setup = Setup {
        model: &model,
        arm: robot.as_ref(),
        model_file: &file,
        path,
        base,
        harness: &harness,
        servos: None,
        planning: progress,
    };
    let v = crate::validate::validate(&setup, margins, resolution, on_trial)?;
    Ok(ValidatedPlan {
        plan: v.plan,
        run: Simulated {
            arm,
            outcome: v.outcome,
            summary: v.summary,
        },
        trials: v.trials,
    })
}
