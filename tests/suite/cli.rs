//! The `plan` front end as a user meets it: the default summary, and clear errors with exit 2.

use crate::common;

use std::process::Command;

fn plan(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_plan"))
        .args(args)
        .current_dir(common::root())
        .output()
        .unwrap()
}

#[test]
fn info_summarises_model_and_default_path() {
    let out = plan(&["--info"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("model models/arm3.xml"), "{text}");
    assert!(
        text.contains("path frame: length 0.2664 m, 8 segments (4 lines, 4 arcs)"),
        "{text}"
    );
    assert!(text.contains("every point within reach"), "{text}");
}

#[test]
fn bad_input_exits_2_with_one_clear_line() {
    let dir = std::env::temp_dir().join(format!("rp-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        r#"{"start": [0.25, 0], "heading_deg": 0, "segments": [{"line": -1}]}"#,
    )
    .unwrap();
    let cases = [
        (
            vec!["--info", bad.to_str().unwrap()],
            "path segment 1 of 1 (counted from 1): line length must be positive",
        ),
        (vec!["--info", "no/such/path.json"], "no/such/path.json"),
        (
            vec!["--info", "--model", "no/such/model.xml"],
            "model no/such/model.xml: no such model file (looked for",
        ),
        (
            vec![
                "--method",
                "optimal",
                "--bins",
                "0",
                "-o",
                "/dev/null/never.json",
            ],
            "invalid setting bins = 0",
        ),
    ];
    for (args, want) in cases {
        let out = plan(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.starts_with("error: ") && err.contains(want),
            "{args:?}: {err}"
        );
    }
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rp-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Plans the path `text` (written to `dir/p<i>.json`) into `dir/plan<i>.json`, quietly.
fn plan_text(
    dir: &std::path::Path,
    i: usize,
    text: &str,
) -> (std::process::Output, std::path::PathBuf) {
    plan_text_with(dir, i, text, &[])
}

/// As [`plan_text`], with more arguments for `plan`.
fn plan_text_with(
    dir: &std::path::Path,
    i: usize,
    text: &str,
    more: &[&str],
) -> (std::process::Output, std::path::PathBuf) {
    let path = dir.join(format!("p{i}.json"));
    std::fs::write(&path, text).unwrap();
    let out_file = dir.join(format!("plan{i}.json"));
    let args = [
        &[
            path.to_str().unwrap(),
            "-o",
            out_file.to_str().unwrap(),
            "--quiet",
        ],
        more,
    ]
    .concat();
    (plan(&args), out_file)
}

#[test]
fn a_path_beyond_reach_ends_with_exit_2_and_a_0_2_mm_corner_is_planned() {
    let dir = temp("untrackable");
    // beyond the outer reach half-way along
    let text = r#"{"start": [0.35, 0.0], "heading_deg": 0, "segments": [{"line": 0.1}]}"#;
    let (out, out_file) = plan_text(&dir, 0, text);
    assert_eq!(out.status.code(), Some(2), "{text}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("at s = 0.05"), "{err}");
    assert!(!out_file.exists(), "no plan is written on failure");
    // a 0.2 mm corner, passed in 4 samples (0.0817 m/s): the check allows the trapezoid rule
    // its own error on the turn, and the harness follows it (sim: 0.945 tau_lim, the hand within
    // 0.066 mm, measured)
    let text = r#"{"start": [0.25, 0], "heading_deg": 0, "segments": [{"line": 0.02},
        {"arc": {"radius": 0.0002, "angle_deg": 90}}, {"line": 0.02}]}"#;
    let (out, out_file) = plan_text(&dir, 1, text);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let check = plan(&["--check", out_file.to_str().unwrap()]);
    assert_eq!(
        check.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    // the allowance does not hide a defect inside the corner: qd bent by 10 mrad/s there
    let mut bent: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
    let s = bent["s"].as_array().unwrap();
    let k = (0..s.len())
        .find(|&k| s[k].as_f64().is_some_and(|s| s > 0.02 && s < 0.0203))
        .expect("a sample on the arc");
    let qd = bent["qd"][k][1].as_f64().unwrap();
    bent["qd"][k][1] = serde_json::json!(qd + 1e-2);
    let bent_file = dir.join("bent.json");
    std::fs::write(&bent_file, bent.to_string()).unwrap();
    let check = plan(&["--check", bent_file.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&check.stderr);
    assert_eq!(check.status.code(), Some(1), "{err}");
    assert!(err.contains("does not integrate"), "{err}");
}

#[test]
fn a_path_without_an_arc_is_one_easy_section_of_the_papers_method() {
    let dir = temp("no-arc");
    // one 45 mm line; and a 20 mm line near full stretch (once "no edge state in the
    // operational area": a path without a difficult section had nothing to search)
    let cases = [
        r#"{"start": [0.25, -0.02], "heading_deg": 90, "segments": [{"line": 0.045}]}"#,
        r#"{"start": [0.3985, -0.01], "heading_deg": 90, "segments": [{"line": 0.02}]}"#,
    ];
    for (i, text) in cases.iter().enumerate() {
        let (out, out_file) = plan_text_with(&dir, i, text, &["--method", "proposed"]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(text.contains("sections 1 (0 difficult)"), "{text}");
        let check = plan(&["--check", out_file.to_str().unwrap()]);
        assert!(
            check.status.success(),
            "{}",
            String::from_utf8_lossy(&check.stderr)
        );
    }
}

#[test]
fn plan_then_check_from_the_command_line() {
    let dir = temp("check");
    let file = dir.join("plan.json");
    let out = plan(&["--quiet", "-o", file.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    // the default method is the fastest one, optimal
    assert!(
        text.contains("method optimal:") && text.contains("check passed"),
        "{text}"
    );
    let ok = plan(&["--check", file.to_str().unwrap()]);
    assert!(ok.status.success());
    // a plan whose q was moved fails the check with exit 1
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    json["q"][700][0] = serde_json::json!(json["q"][700][0].as_f64().unwrap() + 0.01);
    let bad = dir.join("bad.json");
    std::fs::write(&bad, json.to_string()).unwrap();
    let out = plan(&["--check", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("plan check failed"));
    // not a plan at all: exit 2
    std::fs::write(&bad, "{\"format\": 3}").unwrap();
    assert_eq!(
        plan(&["--check", bad.to_str().unwrap()]).status.code(),
        Some(2)
    );
}

#[test]
fn table2_writes_markdown_and_csv_with_the_papers_figures() {
    let dir = temp("table2");
    let out = plan(&[
        "--table2",
        "--quiet",
        "-o",
        dir.join("plan.json").to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = std::fs::read_to_string(dir.join("table2.md")).unwrap();
    let csv = std::fs::read_to_string(dir.join("table2.csv")).unwrap();
    for m in ["proposed", "previous", "ra0"] {
        assert!(md.contains(&format!("| {m} |")), "{md}");
    }
    assert_eq!(csv.lines().count(), 4, "{csv}");
    // what the run computed: per method its speed, time and counters, the same in both files
    let rows: Vec<Vec<String>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let num = |r: &[String], i: usize| r[i].parse::<f64>().unwrap_or(f64::NAN);
    for r in &rows {
        let (speed, secs) = (num(r, 1), num(r, 2));
        assert!(speed > 0.1 && speed < 1.0 && secs > 0.0, "{r:?}");
        let md_row = format!("| {} | {} |", r[0], r[1]);
        assert!(md.contains(&md_row), "{md_row} not in {md}");
    }
    let by = |m: &str| rows.iter().find(|r| r[0] == m).cloned().unwrap_or_default();
    let (proposed, previous, ra0) = (by("proposed"), by("previous"), by("ra0"));
    // the whole path is one difficult section for previous: no easy connection; proposed
    // connects its easy sections; Ra = 0 has neither edge states nor connections
    assert!(num(&proposed, 4) > 0.0 && num(&previous, 4) == 0.0, "{csv}");
    assert!(num(&proposed, 3) > 0.0 && num(&previous, 3) > 0.0, "{csv}");
    assert!(num(&ra0, 3) == 0.0 && num(&ra0, 4) == 0.0, "{csv}");
    // Ra = 0 is the slowest of the three here (5 % below proposed, not the paper's 16x)
    assert!(
        num(&ra0, 1) < num(&proposed, 1) && num(&ra0, 1) < num(&previous, 1),
        "{csv}"
    );
}

#[test]
fn optimal_sets_profile_is_written_beside_the_plan() {
    let dir = temp("sets");
    let file = dir.join("plan.json");
    let out = plan(&[
        "--method",
        "optimal",
        "--sets",
        "--quiet",
        "-o",
        file.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("viability.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // one row per sample of the constant-speed part (0.2831 m/s over 0.29 m: ~1000)
    assert!(rows.len() > 500, "{} rows", rows.len());
    assert!(rows
        .iter()
        .all(|r| (0.0..=1.0).contains(&r[1]) && (0.0..=1.0).contains(&r[2])));
    // the sets narrow somewhere (a corner) and are wide somewhere else
    let least = rows.iter().map(|r| r[1].max(r[2])).fold(1.0, f64::min);
    let most = rows.iter().map(|r| r[1].max(r[2])).fold(0.0, f64::max);
    assert!(least < 0.5 * most, "shares {least}..{most}");
    assert!(dir.join("viability.svg").exists());
}

/// The modes (--check, --info, --bound, --table2) are one each: two together, or the optimal
/// method's --sets and --convergence with another method, are refused before anything runs.
#[test]
fn modes_are_exclusive_and_optimal_flags_need_optimal() {
    let dir = std::env::temp_dir().join(format!("rp-cli-modes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("r").join("plan.json");
    let o = out.to_str().unwrap();
    let cases: [(&[&str], &str); 7] = [
        (&["--check", "x.json", "--table2"], "cannot be used with"),
        (&["--bound", "--info"], "cannot be used with"),
        (&["--table2", "--bound"], "cannot be used with"),
        (
            &["--sets", "--bound", "--method", "optimal"],
            "cannot be used with",
        ),
        (
            &["--sets", "--method", "proposed"],
            "--sets needs --method optimal",
        ),
        (
            &["--convergence", "--method", "ra0"],
            "--convergence needs --method optimal",
        ),
        // the default method is optimal, which has no sections
        (
            &["--sections", "auto"],
            "--sections auto needs --method proposed",
        ),
    ];
    for (args, want) in cases {
        let mut all = args.to_vec();
        all.extend(["-o", o]);
        let r = plan(&all);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(
            !dir.join("r").exists(),
            "{args:?} wrote into {}",
            dir.display()
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
