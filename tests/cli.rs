//! The `plan` front end as a user meets it: the default summary, and clear errors with exit 2.

mod common;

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
            "path segment 0: line length must be positive",
        ),
        (vec!["--info", "no/such/path.json"], "no/such/path.json"),
        (
            vec!["--info", "--model", "no/such/model.xml"],
            "MuJoCo could not load no/such/model.xml",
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
