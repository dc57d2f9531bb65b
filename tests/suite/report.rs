//! What a person sees: the report.html of a sim, fig6 and validate folder, read with an HTML5
//! parser: the banner, the per-joint table equal to summary.json, the run's facts, every
//! figure inline, every link resolving to a file of the folder.

use crate::common;

use common::page;
use redundant_plan::plan::Plan;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rp-report-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// The joint (from 1) with the highest peak |tau|/tau_lim in summary.json.
fn nearest_joint(ratios: &[f64]) -> usize {
    (0..ratios.len())
        .max_by(|&a, &b| ratios[a].total_cmp(&ratios[b]))
        .unwrap()
        + 1
}

#[test]
fn the_sim_page_shows_what_summary_json_holds() {
    let dir = temp("sim");
    let plan_file = common::short_plan();
    let r = common::run_bin(
        "sim",
        &[plan_file.to_str().unwrap(), "--out", dir.to_str().unwrap()],
        &common::root(),
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let s = summary(&dir);
    let p = page::read(&dir);
    // the banner: passed, naming the joint nearest its limit
    let joints = s["joints"].as_array().unwrap();
    let ratios: Vec<f64> = joints
        .iter()
        .map(|j| j["peak_torque_ratio"].as_f64().unwrap())
        .collect();
    let banner = page::text(&p, "#banner");
    assert!(page::class(&p, "#banner").contains("pass"), "{banner}");
    let named = format!("joint {}", nearest_joint(&ratios));
    assert!(
        banner.starts_with("PASS") && banner.contains(&named),
        "{banner}"
    );
    // the table: one row per joint, each value as summary.json has it
    let rows = page::rows(&p, "joints");
    assert_eq!(rows.len(), joints.len());
    let keys = [
        ("peak_torque_ratio", 1.0),
        ("overshoot_above_planned", 100.0),
        ("peak_time_s", 1.0),
        ("rms_tracking_error_rad", 1.0),
        ("max_tracking_error_rad", 1.0),
        ("time_in_creep_band_s", 1.0),
    ];
    for (row, j) in rows.iter().zip(joints) {
        for (c, (key, scale)) in keys.iter().enumerate() {
            let v = j[key].as_f64().unwrap() * scale;
            assert!(page::shows(&row[c + 1], v), "{key}: {} vs {v}", row[c + 1]);
        }
    }
    for key in [
        "max_hand_deviation_mm",
        "hand_speed_error_rms_pct",
        "hand_speed_error_max_pct",
    ] {
        let v = s[key].as_f64().unwrap();
        assert!(page::shows(&page::fact(&p, key), v), "{key}");
    }
    // the plan's facts: its method, speed, margin, model and the model's hash
    let plan = Plan::read(&plan_file).unwrap();
    assert_eq!(page::fact(&p, "method"), plan.method);
    assert!(page::shows(&page::fact(&p, "hand_speed"), plan.hand_speed));
    assert_eq!(page::fact(&p, "model_sha256"), plan.model.sha256);
    assert_eq!(page::fact(&p, "model_file"), plan.model.file);
    assert_eq!(page::fact(&p, "host_period"), "0.001");
    // both figures inline, every link to a file of the folder, the CSVs among them
    assert_eq!(page::figures(&p), ["fig8.svg", "hand.svg"]);
    let links = page::links_resolve(&p, &dir);
    for f in ["fig8.csv", "hand.csv", "summary.json"] {
        assert!(links.iter().any(|l| l == f), "no link to {f}: {links:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failing_fig6_run_names_the_joint_over_its_limit() {
    use redundant_plan::report::simfiles::write_fig6;
    use redundant_plan::sim::config::HarnessConfig;
    use redundant_plan::sim::scenario::{fig6, Fig6Config, Fig6Scenario};
    let (m, _) = common::load();
    // four times the bang-bang amplitude asks more torque than the motors may give
    let hard = Fig6Config {
        amplitude: 80.0,
        ..Fig6Config::default()
    };
    let (reference, out, est, s) =
        fig6(&m, &Fig6Scenario::Planar(hard), &HarnessConfig::default()).unwrap();
    let dir = temp("fig6");
    std::fs::create_dir_all(&dir).unwrap();
    write_fig6(&dir, &reference, &out, &est, &s).unwrap();
    let p = page::read(&dir);
    assert!(s.failure.is_some(), "the hard scenario fails the gate");
    let banner = page::text(&p, "#banner");
    assert!(page::class(&p, "#banner").contains("fail"), "{banner}");
    // the joint furthest over its limit is named, and every joint over it listed
    let worst = nearest_joint(&s.peak_torque_ratio);
    let named = format!("joint {worst} exceeds τ_lim most");
    assert!(
        banner.starts_with("FAIL") && banner.contains(&named),
        "{banner}"
    );
    let over: Vec<String> = (0..3)
        .filter(|&j| s.peak_torque_ratio[j] > 1.0)
        .map(|j| (j + 1).to_string())
        .collect();
    let listed = format!("(joints over: {})", over.join(", "));
    assert!(banner.contains(&listed), "{banner}");
    let rows = page::rows(&p, "joints");
    assert_eq!(rows.len(), 3);
    for (j, row) in rows.iter().enumerate() {
        assert!(page::shows(&row[1], s.peak_torque_ratio[j]));
    }
    assert!(page::shows(&page::fact(&p, "ra_rms_rel"), s.ra_rms_rel));
    assert_eq!(page::figures(&p), ["fig6.svg"]);
    page::links_resolve(&p, &dir);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn csv_fields_are_quoted_where_they_need_it() {
    let rows = [["a,b", "say \"hi\"", "1.5"], ["plain", "", "-2"]];
    let text = redundant_plan::report::csv_text(Path::new("t.csv"), &["x", "y", "z"], rows)
        .unwrap_or_default();
    assert_eq!(text, "x,y,z\n\"a,b\",\"say \"\"hi\"\"\",1.5\nplain,,-2\n");
}
