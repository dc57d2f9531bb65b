//! Validated speed: plan at a margin, simulate it in the harness, and search the margin until
//! the fastest plan whose simulated torques stay within tau_lim is found (the paper's V-C says a
//! margin is needed, not how large). Uses both the planner and the simulator; the planner
//! itself still knows nothing of the simulator.

use crate::error::{Error, Result};
use crate::mujoco::Model;
use crate::path::HandPath;
use crate::plan::Plan;
use crate::planner::speed::{fastest, Schedule};
use crate::planner::PlannerConfig;
use crate::planner::Progress;
use crate::robot::Robot;
use crate::sim::arm::SimArm;
use crate::sim::config::HarnessConfig;
use crate::sim::harness::Outcome;
use crate::sim::scenario::{fig8, Fig8Summary};
use crate::sim::servo_range::{run_range, verdict, ServoRange};
use serde::Serialize;
use std::path::Path;

/// One margin tried.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trial {
    /// Planning margin.
    pub margin: f64,
    /// Speed planned at it, m/s (None when planning failed).
    pub speed: Option<f64>,
    /// Simulated peak |tau| / tau_lim per joint (n).
    pub peak_torque_ratio: Option<Vec<f64>>,
    /// Whether the simulated torques stayed within tau_lim (at the settings' servo and, with a
    /// range, at every servo of it).
    pub pass: bool,
    /// With a servo range: the largest simulated peak |tau| / tau_lim over its servos and
    /// joints (None without a range, without a plan, or where the settings' servo failed: the
    /// range is not run there).
    pub servo_peak: Option<f64>,
}

/// The trials by margin, smallest first.
pub fn by_margin(trials: &[Trial]) -> Vec<Trial> {
    let mut sorted = trials.to_vec();
    sorted.sort_by(|a, b| a.margin.total_cmp(&b.margin));
    sorted
}

/// How far `speed` (m/s) lies below the speed planned at the smallest margin tried that
/// planned (margin 0 by default: the planned optimum): (that margin, (v0 - v) / v0 in %).
pub fn below_least_margin(speed: f64, trials: &[Trial]) -> Option<(f64, f64)> {
    let least = trials
        .iter()
        .filter(|t| t.speed.is_some())
        .min_by(|a, b| a.margin.total_cmp(&b.margin))?;
    let v0 = least.speed?;
    // (v0 - v) / v0, %
    Some((least.margin, 100.0 * (v0 - speed) / v0))
}

/// The fastest validated plan.
#[derive(Debug, Clone)]
pub struct Validated {
    /// Its plan.
    pub plan: Plan,
    /// Its harness run.
    pub outcome: Outcome,
    /// Its summary.
    pub summary: Fig8Summary,
    /// Every margin tried, in order.
    pub trials: Vec<Trial>,
}

/// A plan, its simulated run, the run's summary, and with a servo range the worst peak over it
/// and whether every servo of it passed.
struct Run {
    plan: Plan,
    outcome: Outcome,
    summary: Fig8Summary,
    range: Option<(f64, bool)>,
}

impl Run {
    /// The gate at the settings' servo and over the range.
    fn pass(&self) -> bool {
        self.summary.pass && self.range.is_none_or(|(_, all)| all)
    }
}

/// What a margin search plans and simulates: the model (and its file, recorded in the plans),
/// the arm read from it, the path, the planner settings whose margin is searched, and the
/// harness.
#[derive(Clone, Copy)]
pub struct Setup<'a> {
    /// The MuJoCo model the harness simulates.
    pub model: &'a Model,
    /// The arm read from it.
    pub arm: &'a dyn Robot,
    /// The model's file.
    pub model_file: &'a Path,
    /// The hand path.
    pub path: &'a HandPath,
    /// Planner settings (their margin is the one searched).
    pub base: &'a PlannerConfig,
    /// Harness settings.
    pub harness: &'a HarnessConfig,
    /// A range of servos every trial must pass at too (None: the settings' servo alone).
    pub servos: Option<&'a ServoRange>,
    /// Where each trial's planning reports the speeds it tries; its
    /// [`Progress::cancelled`] stops the search ([`Error::Interrupted`]).
    pub planning: &'a dyn Progress,
}

/// What every margin trial shares, and the trials so far.
struct Trials<'a> {
    setup: Setup<'a>,
    sim_arm: SimArm,
    progress: &'a dyn Fn(&Trial),
    done: Vec<Trial>,
}

impl Trials<'_> {
    /// Plans at `margin`, simulates the plan, and records the trial; `None` when no motion is
    /// feasible at that margin.
    fn at(&mut self, margin: f64) -> Result<Option<Run>> {
        let r = self.run(margin)?;
        let t = Trial {
            margin,
            speed: r.as_ref().map(|x| x.plan.hand_speed),
            peak_torque_ratio: r.as_ref().map(|x| {
                x.summary
                    .joints
                    .iter()
                    .map(|j| j.peak_torque_ratio)
                    .collect()
            }),
            pass: r.as_ref().is_some_and(Run::pass),
            servo_peak: r.as_ref().and_then(|x| x.range.map(|(p, _)| p)),
        };
        (self.progress)(&t);
        self.done.push(t);
        Ok(r)
    }

    fn run(&self, margin: f64) -> Result<Option<Run>> {
        let Setup {
            model,
            arm,
            model_file,
            path,
            base,
            harness,
            servos,
            planning,
        } = self.setup;
        let mut config = *base;
        config.search.margin = margin;
        let p = match arm.checked_plan(path, &config, model_file, planning) {
            Ok((p, _)) => p,
            Err(Error::Infeasible { .. }) => return Ok(None),
            Err(e) => return Err(e),
        };
        let (outcome, summary) = fig8(model, &self.sim_arm, &p, harness)?;
        // the range only where the settings' servo passes (a failure there decides the trial)
        let range = match servos {
            Some(r) if summary.pass => {
                let v = verdict(&run_range(model, &self.sim_arm, &p, harness, r)?);
                Some((v.worst.map_or(0.0, |w| w.2), v.pass()))
            }
            _ => None,
        };
        Ok(Some(Run {
            plan: p,
            outcome,
            summary,
            range,
        }))
    }

    /// Whether `margin` was tried already.
    fn tried(&self, margin: f64) -> bool {
        self.done.iter().any(|t| (t.margin - margin).abs() <= 1e-12)
    }
}

/// Bisection on the margin in [lo, hi] down to `resolution` for the smallest margin whose plan
/// passes the harness gate (a larger margin plans slower and overshoots less, though the
/// planner's speed is not strictly monotone in the margin), by the planner's speed driver,
/// then the base config's margin if not tried yet; returns the fastest passing plan seen.
pub fn validate(
    setup: &Setup,
    range: [f64; 2],
    resolution: f64,
    progress: &dyn Fn(&Trial),
) -> Result<Validated> {
    check_range(range, resolution)?;
    let mut trials = Trials {
        setup: *setup,
        sim_arm: SimArm::from_model(setup.model, setup.path.spec.frame)?,
        progress,
        done: Vec::new(),
    };
    let mut best: Option<Run> = None;
    let (mut error, mut at_hi) = (None, None);
    let mut probe = |margin: f64| {
        if error.is_some() {
            return None;
        }
        match trials.at(margin) {
            Err(e) => error = Some(e),
            Ok(Some(b)) if b.pass() => {
                keep(&mut best, b);
                return Some(());
            }
            // the largest margin, tried first: why nothing passes
            Ok(other) if best.is_none() => at_hi = Some(other),
            Ok(_) => {}
        }
        None
    };
    let (hi, lo) = (range[1], range[0]);
    let found = fastest(
        &Schedule::Between { good: hi, bad: lo },
        resolution,
        &mut probe,
    );
    if let Some(e) = error {
        return Err(e);
    }
    if setup.planning.cancelled() {
        return Err(Error::Interrupted);
    }
    if found.is_err() {
        return Err(Error::Unvalidated {
            margin: hi,
            reason: why_not(at_hi.flatten()),
        });
    }
    // the base margin too, inside the range and not tried yet: a larger margin can plan faster
    let m = setup.base.search.margin;
    if (range[0]..=range[1]).contains(&m) && !trials.tried(m) {
        // best effort: an error here leaves the passing plan already found
        if let Some(b) = trials.at(m).unwrap_or(None).filter(Run::pass) {
            keep(&mut best, b);
        }
        if setup.planning.cancelled() {
            return Err(Error::Interrupted);
        }
    }
    let Run {
        plan,
        outcome,
        summary,
        ..
    } = best.ok_or(Error::Unvalidated {
        margin: hi,
        reason: "no plan passed".into(),
    })?;
    Ok(Validated {
        plan,
        outcome,
        summary,
        trials: trials.done,
    })
}

/// Keeps the faster of the plan so far and `b` (the planner is not monotone in the margin).
fn keep(best: &mut Option<Run>, b: Run) {
    if best
        .as_ref()
        .is_none_or(|x| b.plan.hand_speed > x.plan.hand_speed)
    {
        *best = Some(b);
    }
}

/// Why the largest margin's run failed the gate (or that no motion is feasible there).
fn why_not(run: Option<Run>) -> String {
    let Some(b) = run else {
        return "no motion is feasible there".into();
    };
    match (b.summary.failure, b.range) {
        (Some(f), _) => format!(
            "its plan at {:.4} m/s drives joint {} to {:.4} N m at t = {:.3} s",
            b.plan.hand_speed, f.joint, f.torque_nm, f.time_s
        ),
        (None, Some((worst, _))) => format!(
            "its plan at {:.4} m/s exceeds tau_lim at a servo of the range (worst peak {worst:.3} \
             tau_lim)",
            b.plan.hand_speed
        ),
        // a run with no failure and no range passed: no reason to give
        (None, None) => "its plan passed".into(),
    }
}

/// The margin range and resolution are usable: resolution > 0, margins in [0, 1), lo < hi
/// (an [`Error::Setting`] naming the first that is not).
pub fn check_range(range: [f64; 2], resolution: f64) -> Result<()> {
    if !(resolution > 0.0 && resolution.is_finite()) {
        return Err(Error::Setting {
            name: "margin resolution",
            value: resolution,
            reason: "must be > 0 and finite",
        });
    }
    for m in range {
        if !(0.0..1.0).contains(&m) {
            return Err(Error::Setting {
                name: "margins",
                value: m,
                reason: "each margin must be in [0, 1)",
            });
        }
    }
    if range[0] >= range[1] {
        return Err(Error::Setting {
            name: "margins",
            value: range[0],
            reason: "the first (smallest) margin must be below the second (--margins LO HI)",
        });
    }
    Ok(())
}
