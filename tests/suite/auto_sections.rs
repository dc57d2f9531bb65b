//! Automatic partitioning (`--sections auto`): the proposed method with difficult sections
//! chosen where the natural motion breaks a limit reaches the speed it reaches with the manual
//! sections (each arc plus a 10 mm lead), within the 1 mm/s resolution of the speed search, on
//! every shipped path; its plans pass the independent check.

use crate::common;

use redundant_plan::path::HandPath;
use redundant_plan::planner::{PlannerConfig, SectionMode};

fn speed(path: &HandPath, sections: SectionMode) -> f64 {
    let config = PlannerConfig {
        sections,
        ..PlannerConfig::default()
    };
    common::checked_speed(path, &config)
}

#[test]
fn automatic_sections_reach_the_speed_of_manual_ones_on_every_shipped_path() {
    // measured (auto / manual): frame 0.2444 / 0.2444, frame3 0.2163 / 0.2150,
    // freeform 0.2656 / 0.2663 m/s
    for name in ["frame", "frame3", "freeform"] {
        let path = HandPath::from_file(&common::root().join(format!("paths/{name}.json"))).unwrap();
        let auto = speed(&path, SectionMode::Auto);
        let manual = speed(&path, SectionMode::Manual);
        assert!(
            auto >= manual - 1e-3,
            "{name}: auto {auto}, manual {manual}"
        );
    }
}
