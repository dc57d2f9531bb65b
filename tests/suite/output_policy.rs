//! The output policy's own failure paths (`output`): a failed rename leaves no temporary
//! file, the rename fallback replaces or keeps the old output, an exchange that meets a foreign
//! file gives the folder back.

use redundant_plan::output::{OutDir, OutFile};
use redundant_plan::{Error, Refusal};
use std::fs;
use std::path::{Path, PathBuf};

/// A fresh folder for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rp-output-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap_or_else(|e| panic!("{e}"));
    d
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .map(|r| {
            r.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

#[test]
fn a_failed_rename_removes_its_temporary_file() {
    let d = scratch("persist");
    // the destination becomes a folder with content after the file was staged: the rename
    // fails
    let target = d.join("x.json");
    let staged = OutFile::new(&target)
        .and_then(|f| f.stage(b"plan"))
        .unwrap_or_else(|e| panic!("{e}"));
    fs::create_dir_all(target.join("inside")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        names(&d).len(),
        2,
        "the staged temporary exists: {:?}",
        names(&d)
    );
    assert!(staged.commit().is_err());
    assert_eq!(names(&d), ["x.json"], "no temporary left");
    // and a staged file dropped uncommitted leaves nothing either
    let other = OutFile::new(&d.join("y.json")).unwrap_or_else(|e| panic!("{e}"));
    drop(other.stage(b"plan").unwrap_or_else(|e| panic!("{e}")));
    assert_eq!(names(&d), ["x.json"]);
}

#[test]
fn the_rename_fallback_replaces_the_old_output_or_keeps_it() {
    let d = scratch("fallback");
    let out = OutDir::new(&d.join("run"), &["a.csv"]).unwrap_or_else(|e| panic!("{e}"));
    for (i, text) in ["first", "second"].iter().enumerate() {
        let staging = d.join(format!("staging{i}"));
        fs::create_dir_all(&staging).unwrap_or_else(|e| panic!("{e}"));
        fs::write(staging.join("a.csv"), text).unwrap_or_else(|e| panic!("{e}"));
        out.swap_in_by_renames(&staging)
            .unwrap_or_else(|e| panic!("{e}"));
        let got = fs::read_to_string(d.join("run/a.csv")).unwrap_or_default();
        assert_eq!(got, *text);
    }
    // a staging folder that cannot be renamed into place: the old output is put back
    let missing = d.join("no-such-staging");
    assert!(out.swap_in_by_renames(&missing).is_err());
    assert_eq!(
        fs::read_to_string(d.join("run/a.csv")).unwrap_or_default(),
        "second"
    );
    // an old output holding a foreign file is not moved aside
    fs::write(d.join("run/mine.txt"), "mine").unwrap_or_else(|e| panic!("{e}"));
    let staging = d.join("staging3");
    fs::create_dir_all(&staging).unwrap_or_else(|e| panic!("{e}"));
    assert!(out.swap_in_by_renames(&staging).is_err());
    assert!(d.join("run/mine.txt").is_file());
    let hidden: Vec<String> = names(&d)
        .into_iter()
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "left aside: {hidden:?}");
}

#[test]
fn an_exchange_that_meets_a_foreign_file_gives_the_folder_back() {
    let d = scratch("swapback");
    let out = OutDir::new(&d.join("run"), &["a.csv"]).unwrap_or_else(|e| panic!("{e}"));
    // a foreign file appears in the destination after the check
    fs::create_dir_all(d.join("run")).unwrap_or_else(|e| panic!("{e}"));
    fs::write(d.join("run/mine.txt"), "mine").unwrap_or_else(|e| panic!("{e}"));
    let staging = d.join("staging");
    fs::create_dir_all(&staging).unwrap_or_else(|e| panic!("{e}"));
    fs::write(staging.join("a.csv"), "new").unwrap_or_else(|e| panic!("{e}"));
    let r = out.swap_in(&staging);
    assert!(
        matches!(
            r,
            Err(Error::Output {
                why: Refusal::ForeignEntry { .. },
                ..
            })
        ),
        "{r:?}"
    );
    assert_eq!(
        names(&d.join("run")),
        ["mine.txt"],
        "the user's folder is back"
    );
    assert_eq!(names(&staging), ["a.csv"]);
}
