//! Validated speed: plan at a margin, simulate it in the harness, and search the margin until
//! the fastest plan whose simulated torques stay within tau_lim is found (the paper's V-C says a
//! margin is needed, not how large). Uses both the planner and the simulator; the planner
//! itself still knows nothing of the simulator.

use crate::arm::Arm;
use crate::error::{Error, Result};
use crate::mujoco::Model;
use crate::path::HandPath;
use crate::plan::Plan;
use crate::planner::Quiet;
use crate::planner::{plan, PlannerConfig};
use crate::sim::config::HarnessConfig;
use crate::sim::harness::Outcome;
use crate::sim::scenario::{fig8, Fig8Summary};
use serde::Serialize;
use std::path::Path;

/// One margin tried.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trial {
    /// Planning margin.
    pub margin: f64,
    /// Speed planned at it, m/s (None when planning failed).
    pub speed: Option<f64>,
    /// Simulated peak |tau| / tau_lim per joint.
    pub peak_torque_ratio: Option<[f64; 3]>,
    /// Whether the simulated torques stayed within tau_lim.
    pub pass: bool,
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

/// A plan, its simulated run and the run's summary.
type Run = (Plan, Outcome, Fig8Summary);

/// What every margin trial shares, and the trials so far.
struct Trials<'a> {
    model: &'a Model,
    arm: &'a Arm,
    model_file: &'a Path,
    path: &'a HandPath,
    base: &'a PlannerConfig,
    harness: &'a HarnessConfig,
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
            speed: r.as_ref().map(|x| x.0.hand_speed),
            peak_torque_ratio: r
                .as_ref()
                .map(|x| [0, 1, 2].map(|j| x.2.joints[j].peak_torque_ratio)),
            pass: r.as_ref().is_some_and(|x| x.2.pass),
        };
        (self.progress)(&t);
        self.done.push(t);
        Ok(r)
    }

    fn run(&self, margin: f64) -> Result<Option<Run>> {
        let mut config = *self.base;
        config.search.margin = margin;
        let planned = match plan(self.arm, self.path, &config, &Quiet) {
            Ok(p) => p,
            Err(Error::Infeasible { .. }) => return Ok(None),
            Err(e) => return Err(e),
        };
        let (p, _) =
            crate::planner::checked_plan(&planned, &config, self.arm, self.model_file, self.path)?;
        let (out, summary) = fig8(self.model, self.arm, &p, self.harness)?;
        Ok(Some((p, out, summary)))
    }

    /// Whether `margin` was tried already.
    fn tried(&self, margin: f64) -> bool {
        self.done.iter().any(|t| (t.margin - margin).abs() <= 1e-12)
    }
}

/// Bisection on the margin in [lo, hi] down to `resolution` for the smallest margin whose plan
/// passes the harness gate (a larger margin plans slower and overshoots less, though the
/// planner's speed is not strictly monotone in the margin), then the base config's margin if
/// not tried yet; returns the fastest passing plan.
#[allow(clippy::too_many_arguments)]
pub fn validate(
    model: &Model,
    arm: &Arm,
    model_file: &Path,
    path: &HandPath,
    base: &PlannerConfig,
    harness: &HarnessConfig,
    range: [f64; 2],
    resolution: f64,
    progress: &dyn Fn(&Trial),
) -> Result<Validated> {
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
    let mut trials = Trials {
        model,
        arm,
        model_file,
        path,
        base,
        harness,
        progress,
        done: Vec::new(),
    };
    let (mut lo, mut hi) = (range[0], range[1]);
    let mut best = match trials.at(hi)? {
        Some(b) if b.2.pass => b,
        other => {
            let reason = match other.as_ref().and_then(|b| b.2.failure.map(|f| (b, f))) {
                Some((b, (j, t, tau))) => format!(
                    "its plan at {:.4} m/s drives joint {j} to {tau:.4} N m at t = {t:.3} s",
                    b.0.hand_speed
                ),
                None => "no motion is feasible there".into(),
            };
            return Err(Error::Unvalidated { margin: hi, reason });
        }
    };
    // the planner is not monotone in the margin: keep the fastest passing plan seen
    let keep = |best: &mut Run, b: Run| {
        if b.0.hand_speed > best.0.hand_speed {
            *best = b;
        }
    };
    if let Some(b) = trials.at(lo)?.filter(|b| b.2.pass) {
        keep(&mut best, b);
        hi = lo;
    }
    while hi - lo > resolution + 1e-12 {
        let mid = 0.5 * (lo + hi);
        match trials.at(mid)? {
            Some(b) if b.2.pass => {
                keep(&mut best, b);
                hi = mid;
            }
            _ => lo = mid,
        }
    }
    // the base margin too, inside the range and not tried yet: a larger margin can plan faster
    let m = base.search.margin;
    if (range[0]..=range[1]).contains(&m) && !trials.tried(m) {
        // best effort: an error here leaves the passing plan already found
        if let Some(b) = trials.at(m).unwrap_or(None).filter(|b| b.2.pass) {
            keep(&mut best, b);
        }
    }
    let (plan, outcome, summary) = best;
    Ok(Validated {
        plan,
        outcome,
        summary,
        trials: trials.done,
    })
}
