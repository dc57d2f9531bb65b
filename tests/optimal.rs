//! The viable-set method (`--method optimal`): its plans pass the independent check, it beats
//! the Ra = 0 baseline and stays below the pointwise bound on every shipped path, and a finer
//! grid changes its speed on the default path by less than the stated tolerance.

mod common;

use redundant_plan::path::HandPath;
use redundant_plan::plan::{check::check, Plan};
use redundant_plan::planner::search::Quiet;
use redundant_plan::planner::{plan, Method, PlannerConfig};

fn speed(path: &HandPath, method: Method, bins: usize) -> (f64, Plan) {
    let (_, arm) = common::load();
    let config = PlannerConfig {
        method,
        bins,
        ..PlannerConfig::default()
    };
    let planned = plan(&arm, path, &config, &Quiet).unwrap();
    let p = Plan::from_planned(&planned, &config, &common::model_path(), path).unwrap();
    check(&p, &arm, &common::model_path()).unwrap();
    (planned.speed, p)
}

#[test]
fn optimal_beats_ra0_and_stays_below_the_bound_on_every_shipped_path() {
    let (_, arm) = common::load();
    for name in ["frame", "frame3", "freeform"] {
        let path = HandPath::from_file(&common::root().join(format!("paths/{name}.json"))).unwrap();
        let (opt, _) = speed(&path, Method::Optimal, 64);
        let (ra0, _) = speed(&path, Method::Ra0, 64);
        let bound = redundant_plan::planner::bound::pointwise_bound(&arm, &path, 0.1, 1e-2);
        let min = bound.iter().map(|b| b.speed).fold(f64::INFINITY, f64::min);
        assert!(
            opt > ra0 && opt < min,
            "{name}: optimal {opt}, ra0 {ra0}, bound {min}"
        );
    }
}

#[test]
fn a_finer_grid_changes_the_optimal_speed_on_the_frame_by_under_2_mm_per_s() {
    // measured: 0.2419 m/s at 64 bins, 0.2425 at 128
    let path = HandPath::from_file(&common::root().join("paths/frame.json")).unwrap();
    let (coarse, _) = speed(&path, Method::Optimal, 64);
    let (fine, _) = speed(&path, Method::Optimal, 128);
    assert!(
        (fine - coarse).abs() < 0.002,
        "64 bins {coarse}, 128 bins {fine}"
    );
}
