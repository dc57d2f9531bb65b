//! The output policy as a user meets it (docs/output-safety.md): what is refused before any
//! work, symbolic links written through, no temporary file left or consumed, concurrent runs
//! into one folder, the model found from the plan, an inconsistent plan refused by `sim`.

use crate::common;

use common::{run_bin, snapshot, Run};
use std::path::{Path, PathBuf};

/// A fresh folder for one test.
fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rp-out-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A fresh folder holding the short path `line.json`, and that file.
fn with_line(name: &str) -> (PathBuf, PathBuf) {
    let dir = temp(name);
    let path = dir.join("line.json");
    std::fs::write(&path, common::LINE_PATH).unwrap();
    (dir, path)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Exit 2 with exactly one line on stderr, `error: ` and `want` in it (no progress line before:
/// the refusal came before any planning).
fn refused(r: &Run, want: &str) {
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(
        r.stderr.lines().count() == 1
            && r.stderr.starts_with("error: ")
            && r.stderr.ends_with('\n'),
        "not one error line: {:?}",
        r.stderr
    );
    assert!(r.stderr.contains(want), "{:?} lacks {want:?}", r.stderr);
}

#[test]
fn a_destination_that_is_not_a_regular_file_is_refused_before_any_work() {
    let (dir, path) = with_line("kinds");
    let fifo = dir.join("fifo.json");
    assert!(std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let socket = dir.join("socket.json");
    let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
    let folder = dir.join("folder.json");
    std::fs::create_dir(&folder).unwrap();
    let mut cases = vec![
        (fifo.clone(), "it is a FIFO"),
        (socket.clone(), "it is a socket"),
        (folder.clone(), "it is a folder"),
    ];
    if Path::new("/dev/full").exists() {
        cases.push((PathBuf::from("/dev/full"), "it is a device"));
    }
    let before = snapshot(&dir);
    for (out, want) in &cases {
        // no --quiet: a progress line would show that planning started
        refused(
            &run_bin("plan", &[s(&path), "-o", s(out)], &common::root()),
            want,
        );
        refused(
            &run_bin("validate", &[s(&path), "-o", s(out)], &common::root()),
            want,
        );
    }
    assert!(
        std::fs::metadata("/dev/full").is_ok_and(|m| {
            use std::os::unix::fs::FileTypeExt;
            m.file_type().is_char_device()
        }) || !Path::new("/dev/full").exists()
    );
    // the report files of --table2, --bound and --sets are checked before the work too
    let plan_out = dir.join("r").join("plan.json");
    for (flag, name) in [
        ("--table2", "table2.md"),
        ("--bound", "bound.svg"),
        ("--sets", "viability.csv"),
    ] {
        std::fs::create_dir_all(dir.join("r").join(name)).unwrap();
        let mut args = vec![s(&path), flag, "-o", s(&plan_out)];
        if flag == "--sets" {
            args.extend(["--method", "optimal"]);
        }
        let r = run_bin("plan", &args, &common::root());
        refused(&r, "refusing to write a file here: it is a folder");
        std::fs::remove_dir(dir.join("r").join(name)).unwrap();
    }
    assert!(!plan_out.exists());
    // a results folder where a file is, and a validated plan without .json
    let file = dir.join("file");
    std::fs::write(&file, "mine").unwrap();
    let plan = common::short_plan();
    let r = run_bin("sim", &[s(&plan), "--out", s(&file)], &common::root());
    refused(
        &r,
        "refusing to replace this with a results folder: it is a regular file",
    );
    let r = run_bin(
        "validate",
        &[s(&path), "-o", s(&dir.join("noext"))],
        &common::root(),
    );
    refused(&r, "must end in .json");
    // a name ending in '/' is no file: refused before the search, not after it
    let slash = format!("{}/", s(&dir.join("v.json")));
    let r = run_bin("validate", &[s(&path), "-o", &slash], &common::root());
    refused(&r, "names no file or folder of its own");
    let mut after_expected = before.clone();
    after_expected.insert(PathBuf::from("file"), b"mine".to_vec());
    after_expected.insert(PathBuf::from("r/"), Vec::new());
    assert_eq!(snapshot(&dir), after_expected, "nothing else is written");
}

#[test]
fn a_symbolic_link_is_written_through_and_stays_a_link() {
    let (dir, path) = with_line("links");
    // a link to an existing file, and a dangling one (its target is created)
    std::fs::write(dir.join("old.json"), "old").unwrap();
    std::os::unix::fs::symlink("old.json", dir.join("to_old.json")).unwrap();
    std::os::unix::fs::symlink("new.json", dir.join("to_new.json")).unwrap();
    for (link, target) in [("to_old.json", "old.json"), ("to_new.json", "new.json")] {
        let r = run_bin(
            "plan",
            // the output policy is the same for every method: the cheapest on this line
            &[
                s(&path),
                "-o",
                s(&dir.join(link)),
                "--quiet",
                "--method",
                "proposed",
            ],
            &common::root(),
        );
        assert_eq!(r.code, Some(0), "{}", r.stderr);
        let meta = std::fs::symlink_metadata(dir.join(link)).unwrap();
        assert!(meta.file_type().is_symlink(), "{link} was replaced");
        assert_eq!(
            std::fs::read_link(dir.join(link)).unwrap(),
            Path::new(target)
        );
        let text = std::fs::read_to_string(dir.join(target)).unwrap();
        assert!(
            text.starts_with("{\"format\":\"redundant-plan/1\""),
            "{target}"
        );
    }
    // a results folder behind a link
    std::fs::create_dir(dir.join("runs")).unwrap();
    std::os::unix::fs::symlink("runs", dir.join("runs_link")).unwrap();
    let plan = common::short_plan();
    let r = run_bin(
        "sim",
        &[s(&plan), "--out", s(&dir.join("runs_link"))],
        &common::root(),
    );
    assert!(r.code == Some(0) || r.code == Some(1), "{}", r.stderr);
    assert!(std::fs::symlink_metadata(dir.join("runs_link"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(dir.join("runs").join("summary.json").is_file());
    // a loop of links is refused
    std::os::unix::fs::symlink("b.json", dir.join("a.json")).unwrap();
    std::os::unix::fs::symlink("a.json", dir.join("b.json")).unwrap();
    let r = run_bin(
        "plan",
        &[s(&path), "-o", s(&dir.join("a.json"))],
        &common::root(),
    );
    refused(&r, "a loop of symbolic links");
}

#[test]
fn temporary_files_are_unique_never_left_and_never_consumed() {
    let (dir, path) = with_line("tmpfiles");
    // the user's own X.json.partial is theirs
    std::fs::write(dir.join("x.json.partial"), "mine").unwrap();
    let r = run_bin(
        "plan",
        &[
            s(&path),
            "-o",
            s(&dir.join("x.json")),
            "--quiet",
            "--method",
            "proposed",
        ],
        &common::root(),
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    let mut names = names;
    names.sort();
    assert_eq!(
        names,
        ["line.json", "x.json", "x.json.partial"],
        "no temporary file is left"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("x.json.partial")).unwrap(),
        "mine"
    );
    // a refused write into an existing folder leaves nothing beside or inside it
    std::fs::create_dir(dir.join("taken.json")).unwrap();
    let before = snapshot(&dir);
    let r = run_bin(
        "plan",
        &[s(&path), "-o", s(&dir.join("taken.json"))],
        &common::root(),
    );
    refused(&r, "it is a folder");
    let r = run_bin(
        "validate",
        &[s(&path), "-o", s(&dir.join("taken.json"))],
        &common::root(),
    );
    refused(&r, "it is a folder");
    assert_eq!(snapshot(&dir), before);
    assert!(
        !dir.join("taken").exists(),
        "no results folder from a refused validate"
    );
}

/// Every file of a results folder, byte for byte.
fn folder(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn concurrent_sim_runs_into_one_folder_leave_one_complete_output() {
    let dir = temp("concurrent");
    let plans = [common::short_plan(), common::short_plan_optimal()];
    // each plan alone: the output a run into the shared folder must equal, byte for byte
    let solo: Vec<_> = plans
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let out = dir.join(format!("solo{i}"));
            let r = run_bin("sim", &[s(p), "--out", s(&out)], &common::root());
            assert!(r.code == Some(0) || r.code == Some(1), "{}", r.stderr);
            folder(&out)
        })
        .collect();
    assert_ne!(solo[0], solo[1]);
    let shared = dir.join("shared");
    for round in 0..3 {
        let children: Vec<_> = (0..6)
            .map(|k| {
                std::process::Command::new(env!("CARGO_BIN_EXE_sim"))
                    .args([s(&plans[k % 2]), "--out", s(&shared)])
                    .current_dir(common::root())
                    .stdout(std::process::Stdio::null())
                    .stderr(std::process::Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for c in children {
            let out = c.wait_with_output().unwrap();
            let code = out.status.code();
            assert!(
                code == Some(0) || code == Some(1),
                "round {round}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        let got = folder(&shared);
        assert!(
            got == solo[0] || got == solo[1],
            "round {round}: a mix of runs"
        );
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with('.'))
            .collect();
        assert!(leftovers.is_empty(), "staging folders left: {leftovers:?}");
    }
}

#[test]
fn sim_refuses_an_inconsistent_plan_and_judges_a_consistent_one() {
    let dir = temp("consistency");
    let good = common::short_plan();
    let text = std::fs::read_to_string(&good).unwrap();
    let plan: serde_json::Value = serde_json::from_str(&text).unwrap();
    let speed = plan["hand_speed"].as_f64().unwrap();
    let edits: [(&str, serde_json::Value, &str); 3] = [
        (
            "hand_speed",
            serde_json::json!(speed * 1.5),
            "plan check failed",
        ),
        (
            "sigma",
            serde_json::json!([1.0, 2.0, 1.0]),
            "Rx, Rv inconsistent with q, qd",
        ),
        (
            "hand_speed",
            serde_json::json!(speed * 1.0001),
            "plan check failed",
        ),
    ];
    for (i, (key, value, want)) in edits.into_iter().enumerate() {
        let mut p = plan.clone();
        p[key] = value;
        let file = dir.join(format!("edited{i}.json"));
        std::fs::write(&file, serde_json::to_string(&p).unwrap()).unwrap();
        let out = dir.join(format!("run{i}"));
        let r = run_bin("sim", &[s(&file), "--out", s(&out)], &common::root());
        refused(&r, want);
        assert!(!out.exists(), "nothing written for an inconsistent plan");
    }
    // a consistent plan that breaks the limits (planned at margin 0 on the frame) is simulated
    // and judged: exit 1, not 2
    let fast = dir.join("margin0.json");
    let r = run_bin(
        "plan",
        &[
            "paths/frame.json",
            "--margin",
            "0",
            "-o",
            s(&fast),
            "--quiet",
        ],
        &common::root(),
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let r = run_bin(
        "sim",
        &[s(&fast), "--out", s(&dir.join("fast"))],
        &common::root(),
    );
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    assert!(r.stderr.contains("FAIL: joint"), "{}", r.stderr);
    // summary.json names the failure by field: the joint the gate names, its peak over tau_lim
    let text = std::fs::read_to_string(dir.join("fast").join("summary.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    let failure = &summary["failure"];
    let joint = failure["joint"].as_u64().unwrap_or(0);
    assert!((1..=3).contains(&joint), "{failure}");
    assert!(
        r.stderr.contains(&format!("FAIL: joint {joint} ")),
        "{}",
        r.stderr
    );
    let ratio = summary["joints"][joint as usize - 1]["peak_torque_ratio"].as_f64();
    assert!(ratio.is_some_and(|x| x > 1.0), "{summary}");
    assert!(failure["time_s"].as_f64().is_some() && failure["torque_nm"].as_f64().is_some());
}

#[test]
fn the_model_is_found_from_the_plan_not_the_working_folder() {
    // a plan inside the project, made from the project folder (model "models/arm3.xml")
    let inside = common::root()
        .join("target")
        .join(format!("rp-model-{}", std::process::id()));
    std::fs::create_dir_all(&inside).unwrap();
    let plan = inside.join("plan.json");
    std::fs::copy(common::short_plan(), &plan).unwrap();
    let elsewhere = temp("elsewhere");
    let r = run_bin(
        "sim",
        &[s(&plan), "--out", s(&elsewhere.join("run"))],
        &elsewhere,
    );
    assert!(r.code == Some(0) || r.code == Some(1), "{}", r.stderr);
    let r = run_bin("plan", &["--check", s(&plan)], &elsewhere);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    // named by its bare file name from its own folder
    let r = run_bin("plan", &["--check", "plan.json"], &inside);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let r = run_bin(
        "sim",
        &["plan.json", "--out", s(&elsewhere.join("bare"))],
        &inside,
    );
    assert!(r.code == Some(0) || r.code == Some(1), "{}", r.stderr);
    // the same plan outside the project finds its model where it was when planned
    let lost = elsewhere.join("lost.json");
    std::fs::copy(&plan, &lost).unwrap();
    let r = run_bin(
        "sim",
        &[s(&lost), "--out", s(&elsewhere.join("moved"))],
        &elsewhere,
    );
    assert!(r.code == Some(0) || r.code == Some(1), "{}", r.stderr);
    // and when that is gone too, the error says where it looked, on one line
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&lost).unwrap()).unwrap();
    let gone = elsewhere.join("gone/arm3.xml");
    v["model"]["absolute"] = serde_json::json!(s(&gone));
    std::fs::write(&lost, v.to_string()).unwrap();
    let r = run_bin(
        "sim",
        &[s(&lost), "--out", s(&elsewhere.join("lost"))],
        &elsewhere,
    );
    refused(
        &r,
        "the plan's model models/arm3.xml (with the plan's SHA-256) was not found; looked for",
    );
    for looked in [elsewhere.join("models/arm3.xml"), gone] {
        assert!(r.stderr.contains(s(&looked)), "{}", r.stderr);
    }
    assert!(!elsewhere.join("lost").exists());
    // --model names it
    let model = common::model_path();
    let r = run_bin(
        "sim",
        &[
            s(&lost),
            "--model",
            s(&model),
            "--out",
            s(&elsewhere.join("found")),
        ],
        &elsewhere,
    );
    assert!(r.code == Some(0) || r.code == Some(1), "{}", r.stderr);
    // a missing model file: one line saying where it looked
    let r = run_bin("plan", &["--info", "--model", "nowhere.xml"], &elsewhere);
    refused(
        &r,
        &format!(
            "no such model file (looked for {})",
            s(&elsewhere.join("nowhere.xml"))
        ),
    );
    std::fs::remove_dir_all(&inside).unwrap();
}

#[test]
fn a_model_with_impossible_physics_is_refused_naming_the_joint() {
    let dir = temp("physics");
    let xml = std::fs::read_to_string(common::model_path()).unwrap();
    let cases = [
        (
            r#"<joint name="j1" damping="0.10""#,
            r#"<joint name="j1" damping="-0.10""#,
            "joint 1 damping: must be finite and not negative, got -0.1",
        ),
        (
            r#"<joint name="j2" damping="0.10" frictionloss="0.3""#,
            r#"<joint name="j2" damping="0.10" frictionloss="-0.3""#,
            "joint 2 frictionloss: must be finite and not negative, got -0.3",
        ),
        (
            r#"<joint name="j3" damping="0.02""#,
            r#"<joint name="j3" damping="0.02" armature="-0.001""#,
            "joint 3 armature: must be finite and not negative",
        ),
        (
            r#"<joint name="j2" damping="0.10""#,
            r#"<joint name="j2" damping="inf""#,
            "joint 2 damping: must be finite and not negative, got inf",
        ),
    ];
    for (i, (from, to, want)) in cases.into_iter().enumerate() {
        assert!(xml.contains(from), "{from}");
        let model = dir.join(format!("bad{i}.xml"));
        std::fs::write(&model, xml.replacen(from, to, 1)).unwrap();
        let r = run_bin("plan", &["--info", "--model", s(&model)], &common::root());
        refused(&r, want);
        let out = dir.join(format!("p{i}.json"));
        let r = run_bin(
            "plan",
            &["--model", s(&model), "-o", s(&out)],
            &common::root(),
        );
        refused(&r, want);
        assert!(!out.exists());
    }
}

#[test]
fn a_closed_stdout_loses_the_report_not_the_verdict() {
    // as `sim PLAN | true`: the reader gone before the command prints (println! panicked with
    // exit 101 there); the command's own exit code (the short plan passes the gate) and its
    // files stay
    let (dir, line) = with_line("closed-stdout");
    let (plan, run, again) = (
        common::short_plan(),
        dir.join("run"),
        dir.join("again.json"),
    );
    let cases = [
        (
            env!("CARGO_BIN_EXE_sim"),
            vec![s(&plan), "--out", s(&run)],
            &run,
        ),
        (
            env!("CARGO_BIN_EXE_plan"),
            vec![s(&line), "--method", "proposed", "-o", s(&again)],
            &again,
        ),
    ];
    for (exe, args, made) in cases {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let r = std::process::Command::new(exe)
            .args(&args)
            .current_dir(common::root())
            .stdout(writer)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(0), "{exe}: {err}");
        assert!(made.exists() && !err.contains("panicked"), "{exe}: {err}");
    }
}

#[test]
fn an_interrupted_sim_leaves_the_folder_as_it_was() {
    let dir = temp("interrupt");
    let plan = common::short_plan();
    let model = common::model_path();
    let before = snapshot(&dir);
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_sim"))
        .args([s(&plan), "--model", s(&model), "--out", "run"])
        .current_dir(&dir)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Ctrl-C once the results are being staged (a hidden ".run." folder beside them)
    let staging = || {
        std::fs::read_dir(&dir).unwrap().any(|e| {
            e.unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with(".run.")
        })
    };
    let t0 = std::time::Instant::now();
    while !staging() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    assert!(staging(), "no staging folder within 60 s");
    let pid = child.id().to_string();
    let kill = std::process::Command::new("kill")
        .args(["-INT", &pid])
        .status();
    assert!(kill.unwrap().success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.ends_with("interrupted: the outputs being written were removed\n"),
        "{stderr}"
    );
    assert_eq!(snapshot(&dir), before, "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}
