//! The viable-set method (`--method optimal`): its plans pass the independent check; on every
//! shipped path it is at least as fast as `proposed`, which beats the Ra = 0 baseline, all below
//! the pointwise bound; a finer grid does not lower its speed by more than the stated tolerance
//! on any shipped path; its search on the extraction itself (the fallback where the sets hold
//! speeds no motion is extracted through), started above the optimum, comes back to it.

use crate::common;

use redundant_plan::path::HandPath;
use redundant_plan::planner::{Method, PlannerConfig};

fn speed(path: &HandPath, method: Method, bins: usize) -> f64 {
    let config = PlannerConfig {
        method,
        bins,
        ..PlannerConfig::default()
    };
    common::checked_speed(path, &config)
}

fn shipped(name: &str) -> HandPath {
    HandPath::from_file(&common::root().join(format!("paths/{name}.json"))).unwrap()
}

#[test]
fn optimal_is_at_least_proposed_which_beats_ra0_below_the_bound_on_every_shipped_path() {
    // measured: frame 0.2831 / 0.2444 / 0.2325, frame3 0.2365 / 0.2150 / 0.1819,
    // freeform 0.2726 / 0.2663 / 0.2138 (optimal / proposed / ra0)
    let (_, arm) = common::load();
    for name in ["frame", "frame3", "freeform"] {
        let path = shipped(name);
        let opt = speed(&path, Method::Optimal, 64);
        let proposed = speed(&path, Method::Proposed, 64);
        let ra0 = speed(&path, Method::Ra0, 64);
        let bound = redundant_plan::robot::table1::pointwise_bound(&arm, &path, 0.1, 1e-2);
        let min = bound.iter().map(|b| b.speed).fold(f64::INFINITY, f64::min);
        assert!(
            opt >= proposed && proposed > ra0 && opt < min,
            "{name}: optimal {opt}, proposed {proposed}, ra0 {ra0}, bound {min}"
        );
    }
}

#[test]
fn a_finer_grid_does_not_lower_the_optimal_speed_by_over_2_mm_per_s() {
    // measured (64 / 128 bins): frame 0.2831 / 0.2838, frame3 0.2365 / 0.2409,
    // freeform 0.2726 / 0.2733 m/s
    for name in ["frame", "frame3", "freeform"] {
        let path = shipped(name);
        let coarse = speed(&path, Method::Optimal, 64);
        let fine = speed(&path, Method::Optimal, 128);
        assert!(
            fine > coarse - 0.002,
            "{name}: 64 bins {coarse}, 128 bins {fine}"
        );
    }
}

#[test]
fn on_the_default_path_a_larger_margin_never_plans_faster() {
    // a tighter limit cannot allow a faster motion: non-increasing in the margin within the
    // planner's speed resolution, at neighbouring margins where it used to jump (measured at 64
    // bins: 0.2916, 0.2892, 0.2873, 0.2831, 0.2782, 0.2740 m/s at 0.08, 0.085, 0.09, 0.10,
    // 0.11, 0.12; before issue 14, 0.2916, 0.2670, 0.2733, 0.2824 at 0.08 to 0.10)
    let path = shipped("frame");
    let mut last = f64::INFINITY;
    for margin in [0.08, 0.085, 0.09, 0.10, 0.11, 0.12] {
        let mut config = PlannerConfig {
            method: Method::Optimal,
            ..PlannerConfig::default()
        };
        config.search.margin = margin;
        let v = common::checked_speed(&path, &config);
        assert!(
            v <= last + 0.001,
            "margin {margin}: {v:.4} m/s after {last:.4} at a smaller margin"
        );
        last = v;
    }
}

#[test]
fn the_search_on_extraction_finds_the_fastest_extracted_speed_below_a_failed_one() {
    use redundant_plan::planner::optimal::{extracted_below, optimal};
    use redundant_plan::planner::{sections, Planned, Quiet, RampConfig};
    use redundant_plan::robot::table1::checked_plan;
    // a corner of the frame (6 mm, a 5 mm arc through 90 degrees, 6 mm), steep ramps: seconds
    let (_, arm) = common::load();
    let path = HandPath::from_json(
        r#"{"start": [0.25, -0.03], "heading_deg": 0.0,
            "segments": [{"line": 0.006}, {"arc": {"radius": 0.005, "angle_deg": 90}},
                         {"line": 0.006}]}"#,
        "corner",
    )
    .unwrap();
    let mut settings = PlannerConfig {
        method: Method::Optimal,
        ..PlannerConfig::default()
    };
    settings.search.ramp = RampConfig {
        acceleration: 4.0,
        ..RampConfig::default()
    };
    let config = settings.search;
    let problem = redundant_plan::robot::table1::problem(&arm, &path, &config);
    let v = optimal(&problem, &config, 64, &Quiet)
        .unwrap()
        .generated
        .chain
        .speed;
    // from 30 % above it: steps down to a motion, then bisection back up to the extraction's
    // own boundary, which on this arm is optimal's speed to its resolution (measured: optimal
    // 0.3152 m/s, the search 0.3157 after 8 speeds: its bisection grid is not optimal's)
    let (below, tried) = extracted_below(&problem, &config, 64, 1.3 * v, &Quiet).unwrap();
    let w = below.chain.speed;
    assert!(
        (w - v).abs() <= 2.0 * config.resolution,
        "{w} m/s after {tried} speeds, optimal {v}"
    );
    // a real motion: it passes the independent check
    let planned = Planned {
        motion: below.motion,
        sigma: config.sigma.to_vec(),
        speed: w,
        elbow: below.chain.elbow,
        sections: sections::whole(&path),
        stats: Default::default(),
    };
    checked_plan(&planned, &settings, &common::model_path(), &path)
        .expect("the motion passes the independent check");
    // nothing extracted down to its floor (half the failed speed, above the optimum): the
    // search gives up, infeasible
    let far = extracted_below(&problem, &config, 64, 3.0 * v, &Quiet);
    assert!(
        matches!(far, Err(redundant_plan::Error::Infeasible { .. })),
        "expected infeasible, got {:?}",
        far.map(|g| g.0.chain.speed)
    );
}
