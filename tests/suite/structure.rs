//! The code's layering, checked on the source: no module cycles in `src/` (each file depends only
//! on files below it), the planner never reaches the simulator, and only `src/mujoco/` holds
//! `unsafe`.
//!
//! A file's dependencies are the modules its paths name: `crate::a::b`, `super::x` (also inside
//! `use` groups, nested ones too, globs, and in code), and, in a `mod.rs`, the child modules it
//! names directly (`child::`). Inside an inline `mod tests { .. }`, `super::` is the file itself.
//! A path is resolved to the longest prefix that is a module file; naming an item of a parent
//! module (`super::Plan`) is a dependency on the parent's file. `pub mod x;` declarations are
//! not dependencies.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Module path (e.g. ["planner", "optimal", "viability"]) of a file under src/.
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut segs: Vec<String> = rel
        .iter()
        .map(|s| s.to_string_lossy().into_owned())
        .collect();
    if segs.last().is_some_and(|s| s == "mod" || s == "lib") {
        segs.pop();
    }
    segs
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            // the binaries are crates of their own
            if p.file_name().is_some_and(|n| n != "bin") {
                rust_files(&p, out);
            }
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The source without comments (line comments and doc comments; block comments are not used).
fn code_of(text: &str) -> String {
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every path `root::a::b...` (root "crate", "super" or a child module's name) in the code, as
/// its segments after the root, following `{` groups, nested ones too (`super::{a, b::{c, d}}`).
fn paths_from(code: &str, root: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let pat = format!("{root}::");
    let bytes = code.as_bytes();
    let mut from = 0;
    while let Some(i) = code[from..].find(&pat) {
        let at = from + i;
        from = at + pat.len();
        let before_ok = at == 0
            || !(bytes[at - 1].is_ascii_alphanumeric()
                || bytes[at - 1] == b'_'
                || bytes[at - 1] == b':');
        if !before_ok {
            continue;
        }
        let rest = &code[from..];
        if let Some(group) = rest.strip_prefix('{') {
            out.extend(group_paths(&group[..matching(group)]));
            continue;
        }
        let segs: Vec<String> = rest
            .split("::")
            .map_while(|s| {
                let id: String = s
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                (!id.is_empty() && id.len() == s.len().min(id.len())).then_some(id)
            })
            .collect();
        // stop at the first segment that is followed by something other than "::"
        let mut kept = Vec::new();
        let mut tail = rest;
        for s in segs {
            kept.push(s.clone());
            tail = &tail[s.len()..];
            if !tail.starts_with("::") {
                break;
            }
            tail = &tail[2..];
        }
        // a glob (`super::*`, `step::*`) names the module before it
        if tail.starts_with('*') {
            kept.push("*".into());
        }
        if !kept.is_empty() {
            out.push(kept);
        }
    }
    out
}

/// The length of `text` up to the `}` that closes a group opened just before it.
fn matching(text: &str) -> usize {
    let mut depth = 0;
    for (i, c) in text.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => return i,
            '}' => depth -= 1,
            _ => {}
        }
    }
    text.len()
}

/// The paths of a `use` group's inside (`a::B, c::{d, e::F}, self`), nested groups expanded:
/// [a, B], [c, d], [c, e, F], [self].
fn group_paths(group: &str) -> Vec<Vec<String>> {
    let mut items = Vec::new();
    let (mut depth, mut start) = (0, 0);
    for (i, c) in group.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&group[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    items.push(&group[start..]);
    let mut out = Vec::new();
    for item in items.iter().map(|i| i.trim()).filter(|i| !i.is_empty()) {
        match item.find("::{") {
            Some(at) => {
                let prefix: Vec<String> = item[..at].split("::").map(|s| s.trim().into()).collect();
                let inner = &item[at + 3..];
                for tail in group_paths(&inner[..matching(inner)]) {
                    out.push([prefix.clone(), tail].concat());
                }
            }
            None => out.push(item.split("::").map(|s| s.trim().to_string()).collect()),
        }
    }
    out
}

/// The code outside inline `mod name { ... }` blocks (a file's `mod tests`), and the blocks'
/// bodies: inside one, `super::` names the file's own module, not its parent.
fn split_inline_mods(code: &str) -> (String, Vec<String>) {
    let (mut outside, mut inside) = (String::new(), Vec::new());
    let mut rest = code;
    while let Some(at) = find_inline_mod(rest) {
        outside.push_str(&rest[..at.0]);
        let body = &rest[at.1..];
        let end = matching(body);
        inside.push(body[..end].to_string());
        rest = body.get(end + 1..).unwrap_or("");
    }
    outside.push_str(rest);
    (outside, inside)
}

/// Where the next `mod name {` starts, and where its body starts (after the `{`).
fn find_inline_mod(code: &str) -> Option<(usize, usize)> {
    let mut from = 0;
    while let Some(i) = code[from..].find("mod ") {
        let at = from + i;
        from = at + 4;
        let word_start = at == 0 || !code.as_bytes()[at - 1].is_ascii_alphanumeric();
        let after = code[from..].trim_start();
        let name_len = after
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .count();
        let tail = after[name_len..].trim_start();
        if word_start && name_len > 0 && tail.starts_with('{') {
            let body = code.len() - tail.len() + 1;
            return Some((at, body));
        }
    }
    None
}

/// The module a `super::` path starts from, in the file of module `m`: its parent, one level
/// further per extra `super::` (`ups`), one level less inside an inline module (`inset` 1).
fn super_base(m: &[String], ups: usize, inset: usize) -> Vec<String> {
    // levels up from the file's module: one for super::, one more per super::
    let up = (1 + ups).saturating_sub(inset);
    m[..m.len().saturating_sub(up)].to_vec()
}

/// The module file a path names: the longest prefix of `module` + `segs` that is a module.
fn resolve(
    modules: &BTreeSet<Vec<String>>,
    base: &[String],
    segs: &[String],
) -> Option<Vec<String>> {
    let mut full: Vec<String> = base.to_vec();
    full.extend(segs.iter().cloned());
    (0..=full.len())
        .rev()
        .map(|n| full[..n].to_vec())
        .find(|m| modules.contains(m))
}

/// Items lib.rs re-exports at the crate root (`pub use error::{Error, ...}`), with the module
/// each comes from: `crate::Error` is a dependency on `error`.
fn root_reexports(src: &Path) -> BTreeMap<String, String> {
    let lib = code_of(&std::fs::read_to_string(src.join("lib.rs")).unwrap());
    let mut out = BTreeMap::new();
    // pub use module::{A, B}; or pub use module::A;
    for line in lib
        .lines()
        .filter_map(|l| l.trim().strip_prefix("pub use "))
    {
        let line = line.trim_end_matches(';');
        let Some((module, items)) = line.split_once("::") else {
            continue;
        };
        for item in items.trim_matches(|c| c == '{' || c == '}').split(',') {
            out.insert(item.trim().to_string(), module.to_string());
        }
    }
    out
}

fn dependencies() -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let modules: BTreeSet<Vec<String>> = files.iter().map(|f| module_of(&src, f)).collect();
    let reexports = root_reexports(&src);
    let mut deps = BTreeMap::new();
    for f in &files {
        let m = module_of(&src, f);
        if m.is_empty() {
            continue; // lib.rs declares every module
        }
        let code = code_of(&std::fs::read_to_string(f).unwrap());
        let is_mod_file = f.file_name().is_some_and(|n| n == "mod.rs");
        let mut set = BTreeSet::new();
        for segs in paths_from(&code, "crate") {
            match reexports.get(&segs[0]) {
                Some(from) => set.extend(resolve(&modules, &[], std::slice::from_ref(from))),
                None => set.extend(resolve(&modules, &[], &segs)),
            }
        }
        // super:: in a.rs or a/mod.rs both name a's parent; super::super:: its parent's parent;
        // inside an inline `mod tests { .. }` one level less
        let (outside, inline) = split_inline_mods(&code);
        let supers = paths_from(&outside, "super").into_iter().map(|p| (p, 0));
        let inner = inline
            .iter()
            .flat_map(|b| paths_from(b, "super"))
            .map(|p| (p, 1));
        for (segs, inset) in supers.chain(inner) {
            let ups = segs.iter().take_while(|s| *s == "super").count();
            set.extend(resolve(&modules, &super_base(&m, ups, inset), &segs[ups..]));
        }
        // self:: names the module's own children
        for segs in paths_from(&code, "self") {
            set.extend(resolve(&modules, &m, &segs));
        }
        if is_mod_file {
            let children: Vec<String> = modules
                .iter()
                .filter(|c| c.len() == m.len() + 1 && c.starts_with(&m))
                .map(|c| c[m.len()].clone())
                .collect();
            for child in children {
                for segs in paths_from(&code, &child) {
                    let mut s = vec![child.clone()];
                    s.extend(segs);
                    set.extend(resolve(&modules, &m, &s));
                }
            }
        }
        set.remove(&m);
        set.remove(&Vec::new());
        deps.insert(m, set);
    }
    deps
}

/// The cycles (strongly connected components of more than one module).
fn cycles(deps: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Vec<Vec<String>> {
    let reach = |from: &Vec<String>| {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.clone()];
        while let Some(m) = stack.pop() {
            for d in deps.get(&m).into_iter().flatten() {
                if seen.insert(d.clone()) {
                    stack.push(d.clone());
                }
            }
        }
        seen
    };
    let closure: BTreeMap<_, _> = deps.keys().map(|m| (m.clone(), reach(m))).collect();
    let mut out: Vec<Vec<String>> = Vec::new();
    let mut done = BTreeSet::new();
    for m in deps.keys() {
        if done.contains(m) || !closure[m].contains(m) {
            continue;
        }
        let scc: Vec<String> = deps
            .keys()
            .filter(|o| closure[m].contains(*o) && closure[*o].contains(m))
            .inspect(|o| {
                done.insert((*o).clone());
            })
            .map(|o| o.join("::"))
            .collect();
        out.push(scc);
    }
    out
}

#[test]
fn the_dependency_reader_sees_a_cycle_when_there_is_one() {
    let m = |s: &str| s.split("::").map(String::from).collect::<Vec<_>>();
    // the reader itself can fail: a made-up graph with a cycle, and paths as the files write them
    let code =
        "use super::{step::Stepper, track::Track};\nlet x = crate::planner::chain::sample_of(1);\n";
    let p = paths_from(code, "super");
    assert_eq!(
        p,
        vec![
            vec!["step".to_string(), "Stepper".into()],
            vec!["track".into(), "Track".into()]
        ]
    );
    assert_eq!(
        paths_from(code, "crate"),
        vec![vec![
            "planner".to_string(),
            "chain".into(),
            "sample_of".into()
        ]]
    );
    // nested groups, and super:: inside an inline test module (the file's own module)
    let nested = "use super::{a::{b::C, d}, e};";
    let want: Vec<Vec<String>> = vec![m("a::b::C"), m("a::d"), m("e")];
    assert_eq!(paths_from(nested, "super"), want);
    let (outside, inline) = split_inline_mods(
        "use super::x;\n#[cfg(test)]\nmod tests {\n use super::*;\n fn f() { }\n}\nfn g() {}",
    );
    assert_eq!(paths_from(&outside, "super"), vec![m("x")]);
    assert!(
        outside.contains("fn g()") && !outside.contains("fn f()"),
        "{outside}"
    );
    assert_eq!(inline.len(), 1);
    assert_eq!(paths_from(&inline[0], "super"), vec![m("*")]);
    // super:: from planner::speed names planner, super::super:: the crate root; inside its
    // `mod tests`, super:: names planner::speed itself
    let speed = m("planner::speed");
    assert_eq!(super_base(&speed, 0, 0), m("planner"));
    assert_eq!(super_base(&speed, 1, 0), Vec::<String>::new());
    assert_eq!(super_base(&speed, 0, 1), speed);
    assert_eq!(super_base(&speed, 1, 1), m("planner"));
    // the crate root's re-exports name their modules, and real dependencies are seen
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    assert_eq!(
        root_reexports(&src).get("Error").map(String::as_str),
        Some("error")
    );
    let deps = dependencies();
    assert!(
        deps[&m("error")].contains(&m("error::stop")),
        "{:?}",
        deps[&m("error")]
    );
    assert!(deps[&m("planner::attempt")].contains(&m("planner::problem")));
    assert!(deps[&m("output")].contains(&m("error")));
    let mut deps = BTreeMap::new();
    deps.insert(m("a"), [m("b")].into_iter().collect());
    deps.insert(m("b"), [m("c")].into_iter().collect());
    deps.insert(m("c"), [m("a")].into_iter().collect());
    deps.insert(m("d"), [m("a")].into_iter().collect());
    assert_eq!(
        cycles(&deps),
        vec![vec!["a".to_string(), "b".into(), "c".into()]]
    );
}

#[test]
fn no_module_depends_on_itself_through_others() {
    let deps = dependencies();
    assert!(deps.len() > 30, "{} modules read", deps.len());
    let found = cycles(&deps);
    assert!(found.is_empty(), "module cycles: {found:?}");
}

#[test]
fn the_planner_never_reaches_the_simulator() {
    let deps = dependencies();
    let mut seen = BTreeSet::new();
    let mut stack: Vec<Vec<String>> = deps.keys().filter(|m| m[0] == "planner").cloned().collect();
    while let Some(m) = stack.pop() {
        assert!(
            m[0] != "sim" && m[0] != "validate",
            "the planner reaches {}",
            m.join("::")
        );
        for d in deps.get(&m).into_iter().flatten() {
            if seen.insert(d.clone()) {
                stack.push(d.clone());
            }
        }
    }
}

#[test]
fn unsafe_code_is_only_in_the_mujoco_binding() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    for f in files {
        let code = code_of(&std::fs::read_to_string(&f).unwrap());
        let has_unsafe = code
            .split(|c: char| !(c.is_alphanumeric() || c == '_'))
            .any(|w| w == "unsafe");
        assert!(
            !has_unsafe || f.starts_with(src.join("mujoco")),
            "unsafe in {}",
            f.display()
        );
    }
}

/// The graph of top-level modules: `a` depends on `b` when a file of `a` depends on a file of
/// `b` (a module's own files among themselves do not count).
fn top_level(
    deps: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let mut out: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (m, ds) in deps {
        let Some(top) = m.first() else { continue };
        let set = out.entry(vec![top.clone()]).or_default();
        for d in ds {
            if let Some(t) = d.first().filter(|t| *t != top) {
                set.insert(vec![t.clone()]);
            }
        }
    }
    out
}

#[test]
fn no_top_level_module_depends_on_itself_through_others() {
    let m = |s: &str| s.split("::").map(String::from).collect::<Vec<_>>();
    // the collapse can fail: a cycle between two top-level modules made of acyclic files
    let mut made = BTreeMap::new();
    made.insert(m("a::x"), [m("b::y")].into_iter().collect());
    made.insert(m("b::y"), [m("a::z")].into_iter().collect());
    made.insert(m("a::z"), BTreeSet::new());
    assert!(cycles(&made).is_empty());
    assert_eq!(
        cycles(&top_level(&made)),
        vec![vec!["a".to_string(), "b".into()]]
    );
    let deps = top_level(&dependencies());
    assert!(deps.len() > 10, "{} top-level modules read", deps.len());
    let found = cycles(&deps);
    assert!(found.is_empty(), "top-level module cycles: {found:?}");
}

/// Whether `code` has `word` as a whole identifier.
fn has_word(code: &str, word: &str) -> bool {
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    code.match_indices(word).any(|(i, _)| {
        let before = code[..i].chars().next_back().is_none_or(|c| !ident(c));
        let after = code[i + word.len()..]
            .chars()
            .next()
            .is_none_or(|c| !ident(c));
        before && after
    })
}

/// The files outside the arms' own modules (`arm` and `redundancy`: the Table I arm;
/// `multibody`: the chain; `robot`: the front door) that still name a concrete arm type (the
/// Table I arm's `Arm`, the chain's `multibody::robot::Robot`): the twin stacks of issue 24,
/// not taken apart yet. The list may only shrink: a new file naming an arm fails, and so does
/// a listed one that no longer does (take it off the list).
const STILL_NAMING_AN_ARM: [&str; 4] = [
    "planner/spatial.rs",
    "sim/arm.rs",
    "sim/scenario.rs",
    "sim/self_motion.rs",
];

#[test]
fn below_the_robot_module_only_the_listed_files_name_a_concrete_arm() {
    assert!(has_word("use a::Arm;", "Arm") && !has_word("ArmModel SimArm", "Arm"));
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    // the library's files and the binaries' (crates of their own, but code all the same)
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut dirs = vec![src.join("bin")];
    while let Some(dir) = dirs.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
    let own = ["arm.rs", "redundancy.rs", "multibody/", "robot/"];
    let mut naming: Vec<String> = files
        .iter()
        .map(|f| f.strip_prefix(&src).unwrap().to_string_lossy().into_owned())
        .filter(|rel| !own.iter().any(|o| rel.starts_with(o)))
        .filter(|rel| {
            let code = code_of(&std::fs::read_to_string(src.join(rel)).unwrap());
            let chain_robot = code.contains("multibody::robot::Robot")
                || (code.contains("multibody::robot::{") && has_word(&code, "Robot"));
            has_word(&code, "Arm") || chain_robot
        })
        .collect();
    naming.sort();
    assert_eq!(naming, STILL_NAMING_AN_ARM, "files naming a concrete arm");
}
