//! A verdict over a range of servos: the harness's servo parameters are assumptions (a user's
//! real servo is neither the default nor the ideal one), so a plan is run at every corner of a
//! stated range (the speed-loop gains and the joints' friction as factors on the settings' and
//! the model's, the current-loop lag and the encoder resolution as values) and passes only when
//! it passes at all of them. The runs are independent and run in parallel.

use super::arm::SimArm;
use super::config::HarnessConfig;
use super::scenario::{fig8, Fig8Summary};
use crate::error::{Error, Result};
use crate::mujoco::Model;
use crate::plan::Plan;
use serde::Deserialize;
use std::path::Path;

/// The range a plan must pass over: each entry [low, high]; the corners take every
/// combination of the ends. Defaults: gains x0.5 to x2, current lag 0.1 to 0.5 ms, encoders
/// 2^13 to 2^17 counts per revolution, friction -20 % to +20 %.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ServoRange {
    /// Factor on both velocity-loop gains (kp and ki, every joint) of the settings.
    pub gain_scale: [f64; 2],
    /// Current-loop time constant, s.
    pub current_lag: [f64; 2],
    /// Encoder counts per revolution.
    pub encoder_counts: [u64; 2],
    /// Factor on every joint's Coulomb and viscous friction in the model.
    pub friction_scale: [f64; 2],
}

impl Default for ServoRange {
    fn default() -> Self {
        ServoRange {
            gain_scale: [0.5, 2.0],
            current_lag: [1e-4, 5e-4],
            encoder_counts: [1 << 13, 1 << 17],
            friction_scale: [0.8, 1.2],
        }
    }
}

/// One servo of the range: a value of each parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servo {
    /// Factor on the velocity-loop gains.
    pub gain_scale: f64,
    /// Current-loop time constant, s.
    pub current_lag: f64,
    /// Encoder counts per revolution.
    pub encoder_counts: u64,
    /// Factor on the joints' friction.
    pub friction_scale: f64,
}

impl std::fmt::Display for Servo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "gains x{}, current lag {} ms, {} counts/rev, friction x{}",
            self.gain_scale,
            self.current_lag * 1e3,
            self.encoder_counts,
            self.friction_scale
        )
    }
}

/// The most a factor of the range may be (a gain or friction 100 times the model's is no servo
/// of it any more).
const MAX_SCALE: f64 = 100.0;

impl ServoRange {
    /// The range in a TOML file (missing keys take the defaults), checked.
    pub fn from_file(path: &Path) -> Result<ServoRange> {
        let text = std::fs::read_to_string(path).map_err(crate::error::io(path))?;
        let range: ServoRange = toml::from_str(&text).map_err(|e| {
            // one line: "TOML parse error at line L, column C: what"
            let at = e.to_string().lines().next().unwrap_or_default().to_string();
            Error::File {
                path: path.to_path_buf(),
                reason: format!("servo range: {at}: {}", e.message().replace('\n', "; ")),
            }
        })?;
        range.check().map_err(|e| Error::InFile {
            path: path.to_path_buf(),
            source: Box::new(e),
        })?;
        Ok(range)
    }

    /// The range a `--servo-range [FILE]` option asks for: none without the option, the
    /// built-in one without FILE, else FILE's.
    pub fn chosen(option: Option<Option<&Path>>) -> Result<Option<ServoRange>> {
        match option {
            None => Ok(None),
            Some(None) => Ok(Some(ServoRange::default())),
            Some(Some(f)) => ServoRange::from_file(f).map(Some),
        }
    }

    /// Every end finite, low <= high; factors in (0, 100], lags in [0, 10 ms], encoders of
    /// 16 to 2^30 counts per revolution.
    pub fn check(&self) -> Result<()> {
        // (whether min <= lo <= hi <= max, false for NaN; the end that breaks it, else lo)
        let ordered = |[lo, hi]: [f64; 2], (min, max): (f64, f64)| {
            let lo_ok = min <= lo && lo <= max;
            (lo_ok && lo <= hi && hi <= max, if lo_ok { hi } else { lo })
        };
        let [c0, c1] = self.encoder_counts.map(|c| c as f64);
        let items = [
            (
                "gain_scale",
                self.gain_scale,
                (1e-3, MAX_SCALE),
                "0.001 <= low <= high <= 100",
            ),
            (
                "current_lag",
                self.current_lag,
                (0.0, 1e-2),
                "0 <= low <= high <= 0.01 s",
            ),
            (
                "encoder_counts",
                [c0, c1],
                (16.0, (1u64 << 30) as f64),
                "16 <= low <= high <= 2^30",
            ),
            (
                "friction_scale",
                self.friction_scale,
                (0.0, MAX_SCALE),
                "0 <= low <= high <= 100",
            ),
        ];
        let checks = items.map(|(name, ends, bounds, reason)| {
            let (ok, end) = ordered(ends, bounds);
            (name, end, ok, reason)
        });
        crate::error::check_settings(&checks)
    }

    /// The 16 corners of the range, in a fixed order (gains slowest, friction fastest).
    pub fn corners(&self) -> Vec<Servo> {
        let mut out = Vec::new();
        for gain_scale in self.gain_scale {
            for current_lag in self.current_lag {
                for encoder_counts in self.encoder_counts {
                    for friction_scale in self.friction_scale {
                        out.push(Servo {
                            gain_scale,
                            current_lag,
                            encoder_counts,
                            friction_scale,
                        });
                    }
                }
            }
        }
        out
    }
}

/// Whether the settings `config` (its gains filled in for `arm`) stay in their ranges at every
/// servo of `range` (a gain scaled past its largest value is refused naming the servo), so that
/// a run refuses them before anything is planned or simulated.
pub fn check_settings(range: &ServoRange, arm: &SimArm, config: &HarnessConfig) -> Result<()> {
    range.check()?;
    for servo in range.corners() {
        settings_of(arm, config, &servo)?;
    }
    Ok(())
}

/// The harness settings of `servo`, from the settings `config` (its gains filled in for
/// `arm`), checked (a setting out of its range refused naming the servo).
fn settings_of(arm: &SimArm, config: &HarnessConfig, servo: &Servo) -> Result<HarnessConfig> {
    let named = |e| Error::ServoRangeSetting {
        servo: servo.to_string(),
        source: Box::new(e),
    };
    let mut c = config.for_arm(arm).map_err(named)?;
    let scale = |g: &mut Option<Vec<f64>>| {
        if let Some(g) = g {
            g.iter_mut().for_each(|x| *x *= servo.gain_scale);
        }
    };
    scale(&mut c.velocity_kp);
    scale(&mut c.velocity_ki);
    c.current_lag = servo.current_lag;
    c.encoder_counts = servo.encoder_counts;
    c.validate().map_err(named)?;
    Ok(c)
}

/// The harness settings and the model of `servo`, from the settings `config` (its gains filled
/// in for `arm`) and the model.
fn servo_of(
    model: &Model,
    arm: &SimArm,
    config: &HarnessConfig,
    servo: &Servo,
) -> Result<(Model, HarnessConfig)> {
    let c = settings_of(arm, config, servo)?;
    let mut m = model.copied().ok_or(Error::ModelCopy)?;
    m.scale_friction(servo.friction_scale);
    Ok((m, c))
}

/// `plan` run at every corner of `range` (in parallel), each with its summary, in the corners'
/// order.
pub fn run_range(
    model: &Model,
    arm: &SimArm,
    plan: &Plan,
    config: &HarnessConfig,
    range: &ServoRange,
) -> Result<Vec<(Servo, Fig8Summary)>> {
    use rayon::prelude::*;
    // each servo's settings are checked as it is set up
    range.check()?;
    range
        .corners()
        .par_iter()
        .map(|servo| {
            let (m, c) = servo_of(model, arm, config, servo)?;
            let (_, summary) = fig8(&m, arm, plan, &c)?;
            Ok((*servo, summary))
        })
        .collect()
}

/// The largest peak |tau| / tau_lim of a run over its joints, with the joint (0-based).
pub fn peak(summary: &Fig8Summary) -> (usize, f64) {
    summary
        .joints
        .iter()
        .map(|j| j.peak_torque_ratio)
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a })
}

/// The run of `runs` with the largest peak ([`peak`]); `None` when there is none.
pub fn worst(runs: &[(Servo, Fig8Summary)]) -> Option<&(Servo, Fig8Summary)> {
    runs.iter()
        .max_by(|a, b| peak(&a.1).1.total_cmp(&peak(&b.1).1))
}

/// What the runs over a range say: how many of them exceed tau_lim, of how many, and the worst
/// one (its servo, the joint it drives furthest, 0-based, and that joint's peak |tau| / tau_lim).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verdict {
    /// Runs over tau_lim.
    pub failed: usize,
    /// Runs.
    pub total: usize,
    /// The run with the largest peak: servo, joint, peak; `None` without runs.
    pub worst: Option<(Servo, usize, f64)>,
}

impl Verdict {
    /// Whether every run passed.
    pub fn pass(&self) -> bool {
        self.failed == 0
    }
}

/// The [`Verdict`] of `runs`.
pub fn verdict(runs: &[(Servo, Fig8Summary)]) -> Verdict {
    Verdict {
        failed: runs.iter().filter(|(_, s)| !s.pass).count(),
        total: runs.len(),
        worst: worst(runs).map(|(servo, s)| {
            let (j, r) = peak(s);
            (*servo, j, r)
        }),
    }
}
