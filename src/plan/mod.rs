//! The plan file (`plan.json`, format "redundant-plan/1" of DESIGN.md): what the planner
//! writes and the simulator reads. Arrays are per sample, sample k at t = k dt.

pub mod check;
pub mod smoothness;

use crate::error::{Error, Result};
use crate::output::OutFile;
use crate::path::PathSpec;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// Where the plan file holds objects (read by named fields only, [`crate::json`]).
const PLAN_OBJECTS: [&str; 6] = [
    "",
    "model",
    "path",
    "path.segments[]",
    "path.segments[].arc",
    "sections[]",
];

/// The format tag.
pub const FORMAT: &str = "redundant-plan/1";

/// Which part of the motion a sample belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// At rest before the lead-in, or accelerating along it.
    RampIn,
    /// The constant-speed part on the path.
    Path,
    /// Decelerating along the lead-out, or at rest after it.
    RampOut,
}

/// Kind of a section.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SectionKind {
    /// Easy to move fast: connected by the switching-surface method (Fig. 3, Fig. 4).
    Easy,
    /// Difficult: searched from a grid of edge states with the evaluation function (15).
    Difficult,
}

/// A section [s0, s1] of the path, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Section {
    /// Easy or difficult.
    pub kind: SectionKind,
    /// Start arc length, m.
    pub s0: f64,
    /// End arc length, m.
    pub s1: f64,
}

/// The model a plan was made for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelRef {
    /// MJCF file as given to the planner.
    pub file: String,
    /// The same file's absolute path when it was planned (a plan moved out of the project
    /// still finds its model; none in plans that did not record it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub absolute: Option<String>,
    /// SHA-256 of its bytes, hex.
    pub sha256: String,
}

/// A plan: header, sections, and per-sample trajectories.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// Always [`FORMAT`].
    pub format: String,
    /// The model.
    pub model: ModelRef,
    /// What produced it: "proposed", "previous", "ra0" or "optimal".
    pub method: String,
    /// Constant hand speed of the path phase, m/s.
    pub hand_speed: f64,
    /// Fraction of tau_lim held back while planning.
    pub torque_margin: f64,
    /// Sigma (1x3).
    pub sigma: Vec<f64>,
    /// Elbow branch of the whole motion.
    pub elbow: crate::arm::Elbow,
    /// Sample period, s.
    pub dt: f64,
    /// The hand path (the constant-speed part).
    pub path: PathSpec,
    /// Easy and difficult sections along s.
    pub sections: Vec<Section>,
    /// Ramp hand accelerations used (in, out), m/s^2.
    pub ramp_acceleration: [f64; 2],
    /// Planner statistics.
    pub stats: serde_json::Value,
    /// SHA-256 of what the plan check cannot verify from the motion (method, elbow, sections
    /// and stats, [`Plan::metadata_digest`]), hex: an edit of them is refused on reading (empty
    /// in a plan an older version wrote, which is refused too).
    #[serde(default)]
    pub metadata_sha256: String,
    /// Time of each sample, s.
    pub t: Vec<f64>,
    /// Arc length of each sample, m.
    pub s: Vec<f64>,
    /// Phase of each sample.
    pub phase: Vec<Phase>,
    /// Joint angles, rad.
    pub q: Vec<Vec<f64>>,
    /// Joint velocities, rad/s.
    pub qd: Vec<Vec<f64>>,
    /// Joint accelerations, rad/s^2.
    pub qdd: Vec<Vec<f64>>,
    /// Planned joint torques of (1), N m.
    pub tau: Vec<Vec<f64>>,
    /// Redundant pose, rad.
    pub rx: Vec<f64>,
    /// Redundant velocity, rad/s.
    pub rv: Vec<f64>,
    /// Redundant acceleration held over each interval, rad/s^2.
    pub ra: Vec<f64>,
}

/// The files a model is read from: an MJCF and the files it includes and names as assets
/// ([`crate::mujoco::files::model_files`]); a URDF and its sidecar.
pub fn model_files(path: &Path) -> Result<Vec<PathBuf>> {
    // a URDF's model is the URDF and its sidecar together
    if crate::mujoco::urdf::is_urdf(path) {
        return Ok(vec![
            path.to_path_buf(),
            crate::mujoco::urdf::sidecar_of(path),
        ]);
    }
    crate::mujoco::files::model_files(path)
}

/// The files a run reads: its path file and every file its model is read from
/// ([`model_files`]), for the outputs to keep apart from.
pub fn run_inputs(path: &Path, model: &Path) -> Result<Vec<PathBuf>> {
    let mut files = vec![path.to_path_buf()];
    files.extend(model_files(model)?);
    Ok(files)
}

/// SHA-256 of a model, hex: of its files' bytes one after the other ([`model_files`]).
pub fn sha256_file(path: &Path) -> Result<String> {
    let read = |p: &Path| {
        std::fs::read(p).map_err(|source| Error::Io {
            path: p.to_path_buf(),
            source,
        })
    };
    let mut bytes = Vec::new();
    for file in model_files(path)? {
        bytes.extend(read(&file)?);
    }
    Ok(Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

fn bad(what: &str, reason: String) -> Error {
    Error::Plan {
        what: what.to_string(),
        reason,
    }
}

impl Plan {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Joints n (Sigma's length; every row of q, qd, qdd, tau has n values once validated).
    pub fn joints(&self) -> usize {
        self.sigma.len()
    }

    /// Refuses a plan for another number of joints than `n`.
    pub fn require_joints(&self, n: usize) -> Result<()> {
        if self.joints() == n {
            return Ok(());
        }
        Err(bad(
            "sigma",
            format!("the plan is for {} joints, this arm has {n}", self.joints()),
        ))
    }

    /// Whether the plan has no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Reads a plan and checks its structure (format, lengths, finite numbers).
    pub fn read(path: &Path) -> Result<Plan> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Plan::from_json(&text, &path.display().to_string())
    }

    /// Parses a plan from JSON text and checks its structure; `what` names the source in
    /// errors. The text must be one JSON object (serde would also take a positional array).
    pub fn from_json(text: &str, what: &str) -> Result<Plan> {
        let plan: Plan = crate::json::from_named(text, what, &PLAN_OBJECTS)?;
        plan.validate_structure()?;
        plan.check_metadata()?;
        Ok(plan)
    }

    /// SHA-256 of the fields the plan check cannot verify from the motion, hex: the JSON
    /// array [method, elbow, sections, stats] as serde_json writes it.
    pub fn metadata_digest(&self) -> String {
        let fields = (&self.method, self.elbow, &self.sections, &self.stats);
        let text = serde_json::to_string(&fields).unwrap_or_default();
        Sha256::digest(text.as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    }

    /// Refuses a plan whose method, elbow, sections or stats were edited after planning.
    fn check_metadata(&self) -> Result<()> {
        if self.metadata_sha256.is_empty() {
            return Err(bad(
                "metadata_sha256",
                "missing: the plan was written by an older version of this tool, whose plans do not record what was checked; plan again".into(),
            ));
        }
        let digest = self.metadata_digest();
        if digest == self.metadata_sha256 {
            return Ok(());
        }
        Err(bad(
            "metadata_sha256",
            "the plan's method, elbow, sections or stats were edited after planning (their SHA-256 is not the one recorded); plan again".into(),
        ))
    }

    /// The structure is valid and the plan was made for `model_file` (its SHA-256 matches).
    pub fn check_model(&self, model_file: &Path) -> Result<()> {
        self.validate_structure()?;
        let sha = sha256_file(model_file)?;
        if sha != self.model.sha256 {
            return Err(bad(
                "model.sha256",
                format!(
                    "the plan was made for another model ({}), not {} ({sha})",
                    self.model.sha256,
                    model_file.display()
                ),
            ));
        }
        Ok(())
    }

    /// The model file this plan was made for: `given` when the user named one (its hash is
    /// checked later), else the recorded file, found as recorded when absolute, otherwise
    /// relative to the plan file's folder or any folder above it, then to the working folder;
    /// the first candidate whose SHA-256 matches the plan's.
    pub fn locate_model(&self, plan_file: &Path, given: Option<&Path>) -> Result<PathBuf> {
        if let Some(g) = given {
            return Ok(g.to_path_buf());
        }
        let recorded = Path::new(&self.model.file);
        let mut looked = Vec::new();
        if recorded.is_absolute() {
            looked.push(recorded.to_path_buf());
        } else {
            // a bare file name's folder is the working folder
            let folder = match plan_file.parent() {
                Some(p) if !p.as_os_str().is_empty() => p,
                _ => Path::new("."),
            };
            let folder = std::path::absolute(folder).unwrap_or_else(|_| folder.to_path_buf());
            looked.extend(folder.ancestors().map(|a| a.join(recorded)));
            let here = std::path::absolute(recorded).unwrap_or_else(|_| recorded.to_path_buf());
            if !looked.contains(&here) {
                looked.push(here);
            }
        }
        // where it was when planned: a plan moved out of the project still finds it
        if let Some(at) = self.model.absolute.as_ref().map(PathBuf::from) {
            if !looked.contains(&at) {
                looked.push(at);
            }
        }
        let matches = |c: &&PathBuf| sha256_file(c).is_ok_and(|h| h == self.model.sha256);
        if let Some(found) = looked.iter().filter(|c| c.is_file()).find(matches) {
            return Ok(found.clone());
        }
        // a file of that name with another hash: say so ("made for another model")
        if let Some(other) = looked.iter().find(|c| c.is_file()) {
            self.check_model(other)?;
        }
        Err(Error::ModelNotFound {
            file: self.model.file.clone(),
            looked,
        })
    }

    /// Every row of q, qd, qdd and tau with one value per joint (Sigma's length, at least 1).
    fn validate_rows(&self) -> Result<()> {
        let joints = self.joints();
        if joints == 0 {
            return Err(bad("sigma", "needs one value per joint, got none".into()));
        }
        let rows = [
            ("q", &self.q),
            ("qd", &self.qd),
            ("qdd", &self.qdd),
            ("tau", &self.tau),
        ];
        for (name, v) in rows {
            if let Some(k) = v.iter().position(|row| row.len() != joints) {
                let why = format!("sample {k} has {} values, sigma {joints}", v[k].len());
                return Err(bad(name, why));
            }
        }
        Ok(())
    }

    /// Format tag, equal array lengths, finite values, dt > 0, t = k dt.
    pub fn validate_structure(&self) -> Result<()> {
        if self.format != FORMAT {
            return Err(bad(
                "format",
                format!("expected {FORMAT:?}, got {:?}", self.format),
            ));
        }
        if !(self.dt > 0.0 && self.dt.is_finite()) {
            return Err(bad("dt", format!("must be positive, got {}", self.dt)));
        }
        let n = self.t.len();
        let lens = [
            ("s", self.s.len()),
            ("phase", self.phase.len()),
            ("q", self.q.len()),
            ("qd", self.qd.len()),
            ("qdd", self.qdd.len()),
            ("tau", self.tau.len()),
            ("rx", self.rx.len()),
            ("rv", self.rv.len()),
            ("ra", self.ra.len()),
        ];
        if n < 2 {
            return Err(bad("t", format!("needs at least 2 samples, got {n}")));
        }
        for (name, len) in lens {
            if len != n {
                return Err(bad(name, format!("has {len} samples, t has {n}")));
            }
        }
        self.validate_rows()?;
        let scalars = [
            ("t", &self.t),
            ("s", &self.s),
            ("rx", &self.rx),
            ("rv", &self.rv),
            ("ra", &self.ra),
        ];
        for (name, v) in scalars {
            if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                return Err(bad(name, format!("sample {k} is not finite ({})", v[k])));
            }
        }
        let vectors = [
            ("q", &self.q),
            ("qd", &self.qd),
            ("qdd", &self.qdd),
            ("tau", &self.tau),
        ];
        for (name, v) in vectors {
            if let Some(k) = v.iter().position(|x| x.iter().any(|c| !c.is_finite())) {
                return Err(bad(name, format!("sample {k} is not finite ({:?})", v[k])));
            }
        }
        if let Some(k) = (0..n).find(|&k| (self.t[k] - k as f64 * self.dt).abs() > 1e-9) {
            return Err(bad(
                "t",
                format!(
                    "sample {k} is at {} s, not k dt = {} s",
                    self.t[k],
                    k as f64 * self.dt
                ),
            ));
        }
        Ok(())
    }

    /// Checks `path` as an output ([`OutFile::new`]) and writes the plan there
    /// ([`Plan::write_to`]).
    pub fn write(&self, path: &Path) -> Result<()> {
        self.write_to(&OutFile::new(path)?)
    }

    /// Writes the plan as JSON, atomically: no half-written plan is ever seen.
    pub fn write_to(&self, out: &OutFile) -> Result<()> {
        out.write(self.to_json()?.as_bytes())
    }

    /// The plan file's text (compact JSON).
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string(self).map_err(|source| Error::Json {
            what: "plan".into(),
            source,
        })
    }
}
