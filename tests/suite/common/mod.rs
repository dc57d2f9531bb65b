//! Shared test helpers: a seeded random generator and the model loader.
#![allow(dead_code)]

pub mod page;

use redundant_plan::arm::{Arm, Vec3};
use redundant_plan::mujoco::Model;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// SplitMix64: small, seeded, reproducible across platforms.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn vec3(&mut self, lo: f64, hi: f64) -> Vec3 {
        Vec3::new(
            self.uniform(lo, hi),
            self.uniform(lo, hi),
            self.uniform(lo, hi),
        )
    }
}

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn model_path() -> PathBuf {
    root().join("models/arm3.xml")
}

pub fn load() -> (Model, Arm) {
    Arm::from_file(&model_path()).expect("models/arm3.xml loads")
}

/// Plans `path` with `config` on the Table I arm and checks the plan independently: the plan
/// file. The suite is one binary: tests asking for the same plan (the frame's optimal at the
/// defaults is asked for by several) share one planning.
pub fn checked_plan(
    path: &redundant_plan::path::HandPath,
    config: &redundant_plan::planner::PlannerConfig,
) -> std::sync::Arc<redundant_plan::plan::Plan> {
    use redundant_plan::plan::Plan;
    use std::sync::{Arc, Mutex, OnceLock};
    type Plans = BTreeMap<String, Arc<OnceLock<Arc<Plan>>>>;
    static PLANS: Mutex<Plans> = Mutex::new(BTreeMap::new());
    let key = format!("{:?} {config:?}", path.spec);
    let cell = PLANS
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .entry(key)
        .or_default()
        .clone();
    cell.get_or_init(|| {
        let (_, arm) = load();
        let quiet = &redundant_plan::planner::Quiet;
        let planned = redundant_plan::robot::table1::plan(&arm, path, config, quiet).unwrap();
        let (plan, _) =
            redundant_plan::robot::table1::checked_plan(&planned, config, &model_path(), path)
                .unwrap();
        Arc::new(plan)
    })
    .clone()
}

/// [`checked_plan`]'s hand speed, m/s.
pub fn checked_speed(
    path: &redundant_plan::path::HandPath,
    config: &redundant_plan::planner::PlannerConfig,
) -> f64 {
    checked_plan(path, config).hand_speed
}

/// `config` with ramps of 8 m/s^2 (the default 2 m/s^2 makes the ramps most of a short
/// corner's samples): for tests of what a plan of a corner shows, not of the defaults.
pub fn steep_ramps(
    mut config: redundant_plan::planner::PlannerConfig,
) -> redundant_plan::planner::PlannerConfig {
    config.search.ramp.acceleration = 8.0;
    config
}

/// What a binary printed and how it exited.
#[derive(Debug)]
pub struct Run {
    /// Exit code (None: killed by a signal).
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
}

/// Runs one of the crate's binaries ("plan", "sim", "validate") with `args` in folder `cwd`.
pub fn run_bin(name: &str, args: &[&str], cwd: &std::path::Path) -> Run {
    let exe = match name {
        "plan" => env!("CARGO_BIN_EXE_plan"),
        "sim" => env!("CARGO_BIN_EXE_sim"),
        "validate" => env!("CARGO_BIN_EXE_validate"),
        other => panic!("no binary {other}"),
    };
    let out = std::process::Command::new(exe)
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap();
    Run {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Everything under `dir`, by path relative to it: a regular file's bytes, a folder as
/// "name/" (empty), a symbolic link as "name -> target", anything else as "name (kind)". Never
/// opens a FIFO or a device.
pub fn snapshot(dir: &std::path::Path) -> std::collections::BTreeMap<PathBuf, Vec<u8>> {
    let mut out = std::collections::BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let e = e.unwrap();
            let rel = e.path().strip_prefix(dir).unwrap().to_path_buf();
            let t = e.file_type().unwrap();
            if t.is_symlink() {
                let to = std::fs::read_link(e.path()).unwrap();
                out.insert(
                    PathBuf::from(format!("{} -> {}", rel.display(), to.display())),
                    Vec::new(),
                );
            } else if t.is_dir() {
                out.insert(PathBuf::from(format!("{}/", rel.display())), Vec::new());
                stack.push(e.path());
            } else if t.is_file() {
                out.insert(rel, std::fs::read(e.path()).unwrap());
            } else {
                out.insert(
                    PathBuf::from(format!("{} (special)", rel.display())),
                    Vec::new(),
                );
            }
        }
    }
    out
}

/// A 45 mm line: planned by every method in well under a second.
pub const LINE_PATH: &str =
    r#"{"start": [0.25, -0.02], "heading_deg": 90, "segments": [{"line": 0.045}]}"#;

/// A plan of [`LINE_PATH`] by `method`, made once per test process by the `plan` binary run
/// from the project folder (so it records the model as "models/arm3.xml").
fn line_plan(method: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rp-line-plans-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("line.json");
    std::fs::write(&path, LINE_PATH).unwrap();
    let file = dir.join(format!("line_{method}.json"));
    let r = run_bin(
        "plan",
        &[
            path.to_str().unwrap(),
            "--method",
            method,
            "-o",
            file.to_str().unwrap(),
            "--quiet",
        ],
        &root(),
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    file
}

/// The default plan of a shipped path of the Table I arm (`paths/{name}.json`), as `plan` and
/// `sim` without options make it: optimal at the default settings, checked (made once).
#[allow(dead_code)]
pub fn shipped_optimal_plan(name: &str) -> std::sync::Arc<redundant_plan::plan::Plan> {
    use redundant_plan::planner::{Method, PlannerConfig};
    let path =
        redundant_plan::path::HandPath::from_file(&root().join(format!("paths/{name}.json")))
            .unwrap();
    let config = PlannerConfig {
        method: Method::Optimal,
        ..PlannerConfig::default()
    };
    checked_plan(&path, &config)
}

/// The default plan of the default path, as `sim` without arguments makes it.
#[allow(dead_code)]
pub fn frame_optimal_plan() -> std::sync::Arc<redundant_plan::plan::Plan> {
    shipped_optimal_plan("frame")
}

/// The proposed plan of [`LINE_PATH`] (made once).
pub fn short_plan() -> PathBuf {
    static P: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    P.get_or_init(|| line_plan("proposed")).clone()
}

/// The optimal plan of [`LINE_PATH`] (made once).
pub fn short_plan_optimal() -> PathBuf {
    static P: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    P.get_or_init(|| line_plan("optimal")).clone()
}

/// The iiwa's path (paths/iiwa_frame.json: its model, work frame and start) cut to a corner:
/// a line of `line` m, a 10 mm arc of 90 degrees, a line of `line` m; JSON text.
#[allow(dead_code)]
pub fn iiwa_corner(line: f64) -> String {
    let text = std::fs::read_to_string(root().join("paths/iiwa_frame.json")).unwrap();
    let mut spec: serde_json::Value = serde_json::from_str(&text).unwrap();
    spec["name"] = serde_json::json!("corner");
    spec["segments"] = serde_json::json!([
        {"line": line}, {"arc": {"radius": 0.01, "angle_deg": 90}}, {"line": line}
    ]);
    spec.to_string()
}

/// A scratch working folder with models/ (both shipped arms) and paths/ holding `paths`
/// (file name, JSON text), as a run from a checkout would see it.
#[allow(dead_code)]
pub fn scratch(paths: &[(&str, String)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let work = dir.path();
    std::fs::create_dir_all(work.join("models")).unwrap();
    std::fs::create_dir_all(work.join("paths")).unwrap();
    for m in ["arm3.xml", "iiwa14.xml"] {
        std::fs::copy(root().join("models").join(m), work.join("models").join(m)).unwrap();
    }
    for (name, text) in paths {
        std::fs::write(work.join("paths").join(name), text).unwrap();
    }
    dir
}

/// The independent check of a Table I arm's plan against models/arm3.xml, the hand judged by
/// the planar task.
pub fn check(
    plan: &redundant_plan::plan::Plan,
) -> Result<redundant_plan::plan::check::CheckReport, redundant_plan::Error> {
    redundant_plan::plan::check::check(plan, &model_path(), Some(planar()))
}

/// The Table I arm's task.
pub fn planar() -> std::sync::Arc<dyn redundant_plan::multibody::task::Task> {
    std::sync::Arc::new(redundant_plan::multibody::task::Planar)
}
