//! Seeded fuzzing of every reader and validator: valid path files, plan files and harness
//! settings mutated (byte flips, truncation, numbers swapped for huge, tiny, negative and
//! non-numeric values, values swapped for other types, keys duplicated, removed and invented)
//! and fed to the readers (and, for accepted inputs, the validators behind them). Each case must
//! be accepted or give one error on one line; a panic fails the test. Then a CLI-level sample:
//! mutated files through the binaries, exit 2 with one `error:` line and nothing written, or a
//! complete run.

use crate::common;

use common::Rng;
use redundant_plan::arm::Arm;
use redundant_plan::path::HandPath;
use redundant_plan::plan::Plan;
use redundant_plan::sim::config::HarnessConfig;
use serde_json::Value;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

/// Values a number or any other value is swapped for.
const SWAPS: [&str; 20] = [
    "0",
    "-0",
    "-1",
    "1e308",
    "-1e308",
    "1e-308",
    "5e-324",
    "1e999",
    "1e300",
    "1e-9",
    "NaN",
    "\"1\"",
    "null",
    "true",
    "[]",
    "{}",
    "[1, 2, 3]",
    "{\"x\": 1}",
    "123456789012345678901234567890",
    "-0.0000001",
];

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
}

/// Byte-level mutations: a byte replaced, a range deleted, the text truncated, a swap value
/// put at a random place, or the start of a number replaced.
fn mutate_text(text: &str, rng: &mut Rng) -> String {
    let mut b = text.as_bytes().to_vec();
    let at = rng.below(b.len());
    match rng.below(5) {
        0 => {
            let set = b"0123456789-+.eE\"{}[],: ntfaxZ\\\x00\xff";
            b[at] = set[rng.below(set.len())];
        }
        1 => {
            let end = (at + 1 + rng.below(16)).min(b.len());
            b.drain(at..end);
        }
        2 => b.truncate(at),
        3 => {
            let s = SWAPS[rng.below(SWAPS.len())].as_bytes();
            b.splice(at..at, s.iter().copied());
        }
        _ => {
            // the number that starts at or after `at`, replaced whole
            let start = (at..b.len()).find(|&i| b[i].is_ascii_digit() || b[i] == b'-');
            if let Some(s) = start {
                let end = (s + 1..b.len())
                    .find(|&i| !(b[i].is_ascii_digit() || b"+-.eE".contains(&b[i])))
                    .unwrap_or(b.len());
                let v = SWAPS[rng.below(SWAPS.len())].as_bytes();
                b.splice(s..end, v.iter().copied());
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// All nodes of a JSON tree, depth first, as paths of keys and indices.
fn nodes(v: &Value, at: Vec<Value>, out: &mut Vec<Vec<Value>>) {
    out.push(at.clone());
    match v {
        Value::Object(m) => m.iter().for_each(|(k, c)| {
            let mut p = at.clone();
            p.push(Value::String(k.clone()));
            nodes(c, p, out);
        }),
        Value::Array(a) => a.iter().enumerate().for_each(|(i, c)| {
            // long arrays: a few of their elements only
            if i < 3 || i + 2 >= a.len() {
                let mut p = at.clone();
                p.push(Value::from(i));
                nodes(c, p, out);
            }
        }),
        _ => {}
    }
}

fn node_mut<'a>(v: &'a mut Value, path: &[Value]) -> &'a mut Value {
    path.iter().fold(v, |v, key| match key {
        Value::String(k) => &mut v[k.as_str()],
        _ => &mut v[key.as_u64().unwrap_or(0) as usize],
    })
}

/// Tree-level mutations: a node replaced by another type or an extreme number, a key removed,
/// an unknown key added, an array shortened or lengthened; then a key may be duplicated in the
/// text.
fn mutate_tree(base: &Value, rng: &mut Rng) -> String {
    let mut v = base.clone();
    let mut all = Vec::new();
    nodes(&v, Vec::new(), &mut all);
    let target = all[rng.below(all.len())].clone();
    let node = node_mut(&mut v, &target);
    match rng.below(5) {
        0 | 1 => {
            let s = SWAPS[rng.below(SWAPS.len())];
            *node = serde_json::from_str(s).unwrap_or(Value::String(s.into()));
        }
        2 => {
            if let Value::Object(m) = node {
                let keys: Vec<String> = m.keys().cloned().collect();
                if !keys.is_empty() {
                    m.remove(&keys[rng.below(keys.len())]);
                }
            }
        }
        3 => {
            if let Value::Object(m) = node {
                m.insert("unexpected".into(), Value::from(1));
            }
        }
        _ => {
            if let Value::Array(a) = node {
                if rng.below(2) == 0 {
                    a.pop();
                } else if let Some(x) = a.last().cloned() {
                    a.push(x);
                }
            }
        }
    }
    let text = serde_json::to_string(&v).unwrap();
    if rng.below(4) == 0 {
        // a key written twice: copy the first key of the top object to the front
        if let Some(k) = base.as_object().and_then(|m| m.keys().next()) {
            return text.replacen('{', &format!("{{\"{k}\": 0, "), 1);
        }
    }
    text
}

/// Mutant `i` of a JSON text: byte-level for even i, tree-level for odd i.
fn mutant(i: usize, text: &str, tree: &Value, rng: &mut Rng) -> String {
    if i.is_multiple_of(2) {
        mutate_text(text, rng)
    } else {
        mutate_tree(tree, rng)
    }
}

/// Runs `f` on a mutated input; a panic is recorded as a failure, an error must be one line.
fn run_case(
    label: &str,
    input: &str,
    f: impl FnOnce() -> Result<(), String>,
    bad: &mut Vec<String>,
) {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => {}
        Ok(Err(msg)) if !msg.contains('\n') && !msg.is_empty() => {}
        Ok(Err(msg)) => bad.push(format!("{label}: error not on one line: {msg:?}")),
        Err(_) => bad.push(format!(
            "{label}: panic on {:?}",
            &input[..input.len().min(300)]
        )),
    }
}

/// A small consistent plan (a 10 mm line, steep ramps): the plan-file base of the fuzzing.
fn small_plan(arm: &Arm) -> Plan {
    let path = HandPath::from_json(
        r#"{"start": [0.25, -0.005], "heading_deg": 90, "segments": [{"line": 0.01}]}"#,
        "small",
    )
    .unwrap();
    let mut config = redundant_plan::planner::PlannerConfig::default();
    config.search.ramp.acceleration = 20.0;
    let planned =
        redundant_plan::robot::table1::plan(arm, &path, &config, &redundant_plan::planner::Quiet)
            .unwrap();
    let (plan, _) = redundant_plan::robot::table1::checked_plan(
        &planned,
        &config,
        &common::model_path(),
        &path,
    )
    .unwrap();
    plan
}

#[test]
fn mutated_paths_plans_and_settings_are_accepted_or_refused_in_one_line() {
    let (_, arm) = common::load();
    let mut rng = Rng::new(0x5eed_f022);
    let mut bad = Vec::new();
    let mut count = 0usize;
    let mut accepted = 0usize;
    // paths: every shipped path, 20,000 mutants each
    for name in ["frame", "frame3", "freeform"] {
        let text =
            std::fs::read_to_string(common::root().join(format!("paths/{name}.json"))).unwrap();
        let tree: Value = serde_json::from_str(&text).unwrap();
        for i in 0..20_000 {
            let m = mutant(i, &text, &tree, &mut rng);
            count += 1;
            run_case(
                name,
                &m,
                || {
                    let p = HandPath::from_json(&m, "fuzz").map_err(|e| e.to_string())?;
                    accepted += 1;
                    p.check_reach(arm.reach(), 1e-3).map_err(|e| e.to_string())
                },
                &mut bad,
            );
        }
    }
    // harness settings: 30,000 mutants of the defaults written out in full
    let toml_text = toml::to_string(&HarnessConfig::default()).unwrap();
    for _ in 0..30_000 {
        let m = mutate_text(&toml_text, &mut rng);
        count += 1;
        run_case(
            "settings",
            &m,
            || {
                HarnessConfig::from_toml(&m, Path::new("fuzz.toml"))
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
            &mut bad,
        );
    }
    // plan files: 12,000 mutants of a small plan; the first 300 accepted ones that differ from
    // it also through the consistency check
    let plan = small_plan(&arm);
    let text = serde_json::to_string(&plan).unwrap();
    let tree: Value = serde_json::from_str(&text).unwrap();
    let model = common::model_path();
    let mut checked = 0usize;
    for i in 0..12_000 {
        let m = mutant(i, &text, &tree, &mut rng);
        count += 1;
        run_case(
            "plan",
            &m,
            || {
                let p = Plan::from_json(&m, "fuzz").map_err(|e| e.to_string())?;
                if checked < 300 && p != plan {
                    checked += 1;
                    redundant_plan::plan::check::check_consistency(
                        &p,
                        &model,
                        Some(common::planar()),
                    )
                    .map_err(|e| e.to_string())?;
                }
                Ok(())
            },
            &mut bad,
        );
    }
    eprintln!("{count} cases, {accepted} mutated paths accepted, {checked} mutated plans checked");
    assert!(count >= 100_000);
    assert!(
        bad.is_empty(),
        "{} of {count} cases:\n{}",
        bad.len(),
        bad[..bad.len().min(20)].join("\n")
    );
}

#[test]
fn mutated_gcode_and_dxf_are_accepted_or_refused_in_one_line() {
    use redundant_plan::cad;
    let mut rng = Rng::new(0xcad_f022);
    let mut bad = Vec::new();
    let root = common::root();
    let nc = std::fs::read_to_string(root.join("paths/frame.nc")).unwrap();
    let dxf = std::fs::read_to_string(root.join("paths/cover.dxf")).unwrap();
    let (mut accepted, mut count) = (0usize, 0usize);
    // each reader, then the chain into a path spec and its validation
    let to_path = |pieces: Vec<cad::Piece>| -> Result<(), String> {
        let spec = cad::spec(&pieces, "fuzz", String::new()).map_err(|e| e.to_string())?;
        HandPath::from_spec(spec)
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    for (label, text, n) in [("gcode", &nc, 20_000), ("dxf", &dxf, 4_000)] {
        for _ in 0..n {
            let m = mutate_text(text, &mut rng);
            count += 1;
            run_case(
                label,
                &m,
                || {
                    let pieces = match label {
                        "gcode" => cad::gcode::parse(&m),
                        _ => cad::dxf::parse(m.as_bytes()),
                    }
                    .map_err(|e| e.to_string())?;
                    accepted += 1;
                    to_path(pieces)
                },
                &mut bad,
            );
        }
    }
    eprintln!("{count} CAD cases, {accepted} read");
    assert!(accepted > 100, "the mutants are not all refused");
    assert!(
        bad.is_empty(),
        "{} of {count} cases:\n{}",
        bad.len(),
        bad[..bad.len().min(20)].join("\n")
    );
}

/// Waits for a child for at most `secs` s (a hang is a failure, not a stuck test run).
fn wait(mut child: std::process::Child, secs: u64) -> Option<std::process::Output> {
    let t0 = std::time::Instant::now();
    while t0.elapsed().as_secs() < secs {
        if child.try_wait().ok()?.is_some() {
            return child.wait_with_output().ok();
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let _ = child.kill();
    None
}

#[test]
fn mutated_files_through_the_binaries_exit_2_in_one_line_or_run_whole() {
    let dir = std::env::temp_dir().join(format!("rp-fuzz-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let model = common::model_path();
    let plan_text = std::fs::read_to_string(common::short_plan()).unwrap();
    let plan_tree: Value = serde_json::from_str(&plan_text).unwrap();
    let path_tree: Value = serde_json::from_str(common::LINE_PATH).unwrap();
    let toml_text = toml::to_string(&HarnessConfig::default()).unwrap();
    let mut rng = Rng::new(0xc11_f022);
    let mut bad = Vec::new();
    let (mut refused, mut ran) = (0, 0);
    for i in 0..300 {
        let case = dir.join(format!("c{i}"));
        std::fs::create_dir_all(&case).unwrap();
        let (input, args): (String, Vec<String>) = match i % 3 {
            0 => (
                mutant(i / 3, common::LINE_PATH, &path_tree, &mut rng),
                vec![
                    "plan".into(),
                    "in.txt".into(),
                    "-o".into(),
                    "out/plan.json".into(),
                    // the paper's method: an accepted mutant plans in under a second
                    // (optimal takes ~14 s on the 45 mm line in the test profile)
                    "--method".into(),
                    "proposed".into(),
                    "--quiet".into(),
                ],
            ),
            1 => (
                mutant(i / 3, &plan_text, &plan_tree, &mut rng),
                vec!["sim".into(), "in.txt".into(), "--out".into(), "out".into()],
            ),
            _ => {
                std::fs::write(case.join("plan.json"), &plan_text).unwrap();
                (
                    mutate_text(&toml_text, &mut rng),
                    vec![
                        "sim".into(),
                        "plan.json".into(),
                        "--config".into(),
                        "in.txt".into(),
                        "--out".into(),
                        "out".into(),
                    ],
                )
            }
        };
        std::fs::write(case.join("in.txt"), &input).unwrap();
        let before = common::snapshot(&case);
        let exe = if args[0] == "plan" {
            env!("CARGO_BIN_EXE_plan")
        } else {
            env!("CARGO_BIN_EXE_sim")
        };
        let child = std::process::Command::new(exe)
            .args(&args[1..])
            .args(["--model", model.to_str().unwrap()])
            .current_dir(&case)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let Some(out) = wait(child, 60) else {
            bad.push(format!(
                "case {i} ({}): no answer in 60 s on {input:?}",
                args[0]
            ));
            continue;
        };
        let err = String::from_utf8_lossy(&out.stderr);
        let after = common::snapshot(&case);
        match out.status.code() {
            Some(2) => {
                refused += 1;
                let one = err.starts_with("error: ") && err.lines().count() == 1;
                if !one || before != after {
                    bad.push(format!(
                        "case {i} ({}): exit 2 with {err:?}, folder {}",
                        args[0],
                        if before == after {
                            "unchanged"
                        } else {
                            "CHANGED"
                        }
                    ));
                }
            }
            Some(0) | Some(1) => {
                ran += 1;
                let whole = if args[0] == "plan" {
                    case.join("out/plan.json").is_file()
                } else {
                    redundant_plan::report::simfiles::FIG8_FILES
                        .iter()
                        .all(|f| case.join("out").join(f).is_file())
                };
                if !whole {
                    bad.push(format!(
                        "case {i} ({}): exit {:?} without its whole output",
                        args[0],
                        out.status.code()
                    ));
                }
            }
            other => bad.push(format!(
                "case {i} ({}): exit {other:?} (a panic?) with {err:?}",
                args[0]
            )),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    eprintln!("300 mutated files: {refused} refused, {ran} ran");
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
