//! Every parameter of the simulation-in-the-loop harness, with documented defaults; read from a
//! TOML file (`sim --config servo.toml`, unknown keys refused) and echoed into the summary.

use super::arm::SimArm;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The harness model of DESIGN.md: host controller, speed-mode servo, encoder, observer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HarnessConfig {
    /// Host controller period (zero-order hold between), s. The paper's 1 ms.
    pub host_period: f64,
    /// Position correction of the speed command, 1/s: v_cmd = qd_ref + k (q_ref - q_meas).
    pub position_gain: f64,
    /// Send the plan's torque to the servo as feed-forward.
    pub feed_forward: bool,
    /// Velocity-loop proportional gain per joint (n), N m s/rad; unset: the model's
    /// `servo_kp`, or for a 3-joint model without one [`TABLE1_KP`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_kp: Option<Vec<f64>>,
    /// Velocity-loop integral gain per joint (n), N m/rad; unset: the model's `servo_ki`, or
    /// for a 3-joint model without one [`TABLE1_KI`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_ki: Option<Vec<f64>>,
    /// Bandwidth of the servo's own speed estimate (tracking loop on its encoder), rad/s.
    pub servo_speed_bandwidth: f64,
    /// Time constant of the current loop: torque follows the demand with this first-order lag,
    /// s (0: no lag).
    pub current_lag: f64,
    /// Encoder counts per revolution (0: no quantisation). 2^17 by default.
    pub encoder_counts: u64,
    /// Bandwidth of the host's observer estimating qd and qdd from the angles, rad/s.
    pub observer_bandwidth: f64,
    /// Half window (samples) of the offline zero-lag smoother whose qd and qdd are added to
    /// fig8.csv for analysis; 0 leaves it out.
    pub smoother_half_window: usize,
}

/// The largest velocity-loop gain kp, N m s/rad: far above any servo's (the shipped arms'
/// largest is 584), and low enough that the loop's command to MuJoCo stays finite (a gain of
/// 1e300 made it raise BADCTRL, which named no setting).
pub const MAX_KP: f64 = 1e5;
/// The largest velocity-loop gain ki, N m/rad (the shipped arms' largest is 11690).
pub const MAX_KI: f64 = 1e7;

/// The Table I arm's velocity-loop proportional gains, N m s/rad (joint 3 chatters above about
/// 2 M33 / dt = 0.6 at a 0.1 ms servo loop).
pub const TABLE1_KP: [f64; 3] = [1.0, 0.3, 0.03];
/// The Table I arm's velocity-loop integral gains, N m/rad.
pub const TABLE1_KI: [f64; 3] = [20.0, 6.0, 0.6];

impl Default for HarnessConfig {
    fn default() -> Self {
        HarnessConfig {
            host_period: 1e-3,
            position_gain: 30.0,
            feed_forward: true,
            velocity_kp: None,
            velocity_ki: None,
            servo_speed_bandwidth: 3000.0,
            current_lag: 2e-4,
            encoder_counts: 1 << 17,
            observer_bandwidth: 300.0,
            smoother_half_window: 0,
        }
    }
}

impl HarnessConfig {
    /// The ideal servo: no current lag, no quantisation, feed-forward on.
    pub fn ideal() -> Self {
        HarnessConfig {
            current_lag: 0.0,
            encoder_counts: 0,
            feed_forward: true,
            ..HarnessConfig::default()
        }
    }

    /// Reads a TOML file; missing keys take the defaults.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        HarnessConfig::from_toml(&text, path)
    }

    /// Parses settings from TOML text (missing keys take the defaults) and validates them;
    /// `source` names the file in errors.
    pub fn from_toml(text: &str, source: &Path) -> Result<Self> {
        let path = source;
        let config: HarnessConfig = toml::from_str(text).map_err(|e| {
            // one line: "TOML parse error at line L, column C: what"
            let at = e.to_string().lines().next().unwrap_or_default().to_string();
            Error::File {
                path: path.to_path_buf(),
                reason: format!(
                    "harness settings: {at}: {}",
                    e.message().replace('\n', "; ")
                ),
            }
        })?;
        config.validate()?;
        Ok(config)
    }

    /// Positive periods and bandwidths, non-negative gains and lag, all finite.
    pub fn validate(&self) -> Result<()> {
        let positive = |x: f64| x > 0.0 && x.is_finite();
        let non_negative = |x: f64| x >= 0.0 && x.is_finite();
        let checks: [(&'static str, f64, bool, &'static str); 5] = [
            (
                "host_period",
                self.host_period,
                positive(self.host_period),
                "must be positive and finite",
            ),
            (
                "position_gain",
                self.position_gain,
                non_negative(self.position_gain),
                "must be finite and >= 0",
            ),
            (
                "servo_speed_bandwidth",
                self.servo_speed_bandwidth,
                positive(self.servo_speed_bandwidth),
                "must be positive and finite",
            ),
            (
                "current_lag",
                self.current_lag,
                non_negative(self.current_lag),
                "must be finite and >= 0 (0: torque follows at once)",
            ),
            (
                "observer_bandwidth",
                self.observer_bandwidth,
                positive(self.observer_bandwidth),
                "must be positive and finite",
            ),
        ];
        crate::error::check_settings(&checks)?;
        self.check_gains()
    }

    /// Every velocity-loop gain within its range ([`MAX_KP`], [`MAX_KI`]).
    fn check_gains(&self) -> Result<()> {
        let gains = [
            (
                "velocity_kp",
                &self.velocity_kp,
                MAX_KP,
                "0 to 1e5 N m s/rad",
            ),
            ("velocity_ki", &self.velocity_ki, MAX_KI, "0 to 1e7 N m/rad"),
        ];
        for (name, gains, max, reason) in gains {
            if let Some(value) = out_of_range(gains, max) {
                return Err(Error::Setting {
                    name,
                    value,
                    reason,
                });
            }
        }
        Ok(())
    }

    /// [`HarnessConfig::for_arm`], a wrong gain count named with the settings file it came
    /// from (`file`, when the settings were read from one).
    pub fn for_arm_from(&self, arm: &SimArm, file: Option<&Path>) -> Result<HarnessConfig> {
        self.for_arm(arm).map_err(|e| match (e, file) {
            (e @ Error::Length { .. }, Some(f)) => Error::InFile {
                path: f.to_path_buf(),
                source: Box::new(e),
            },
            (e, _) => e,
        })
    }

    /// These settings with the velocity-loop gains of `arm` (n joints) filled in where unset:
    /// the model's own, else for 3 joints the Table I arm's; gains not of n values refused.
    pub fn for_arm(&self, arm: &SimArm) -> Result<HarnessConfig> {
        let n = arm.joints();
        let (kp, ki) = match (arm.servo_gains.clone(), n) {
            (Some((kp, ki)), _) => (Some(kp), Some(ki)),
            (None, 3) => (Some(TABLE1_KP.to_vec()), Some(TABLE1_KI.to_vec())),
            (None, _) => (None, None),
        };
        // the model's own gains in the settings' ranges, named as the model's
        let model_gains = [("servo_kp", &kp, MAX_KP), ("servo_ki", &ki, MAX_KI)];
        for (name, gains, max) in model_gains {
            if let Some(g) = out_of_range(gains, max) {
                return Err(Error::ModelField {
                    field: format!("numeric {name}"),
                    reason: format!("{g} is outside 0 to {max:e}"),
                });
            }
        }
        let mut out = self.clone();
        out.velocity_kp = out.velocity_kp.or(kp);
        out.velocity_ki = out.velocity_ki.or(ki);
        for (what, gains) in [
            ("velocity_kp", &out.velocity_kp),
            ("velocity_ki", &out.velocity_ki),
        ] {
            match gains {
                Some(g) if g.len() == n => {}
                Some(g) => {
                    return Err(Error::Length {
                        what,
                        expected: n,
                        got: g.len(),
                    })
                }
                None => return Err(Error::ServoGainsMissing { joints: n }),
            }
        }
        Ok(out)
    }
}

/// The first gain outside 0 to `max` (NaN included), if any.
fn out_of_range(gains: &Option<Vec<f64>>, max: f64) -> Option<f64> {
    let gains = gains.as_deref().unwrap_or_default();
    gains.iter().copied().find(|g| !(0.0..=max).contains(g))
}
