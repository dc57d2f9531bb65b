//! Shared test helpers: a seeded random generator and the model loader.
#![allow(dead_code)]

use redundant_plan::arm::{Arm, Vec3};
use redundant_plan::mujoco::Model;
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

/// Plans `path` with `config`, checks the plan independently, and returns its hand speed, m/s.
pub fn checked_speed(
    path: &redundant_plan::path::HandPath,
    config: &redundant_plan::planner::PlannerConfig,
) -> f64 {
    let (_, arm) = load();
    let planned =
        redundant_plan::planner::plan(&arm, path, config, &redundant_plan::planner::search::Quiet)
            .unwrap();
    redundant_plan::plan::check::checked_plan(&planned, config, &arm, &model_path(), path).unwrap();
    planned.speed
}
