//! The architecture, checked on the source of every crate of the workspace: folders depend
//! only downward in the layer order below, no files import each other in a circle, and no
//! source file grows past 600 lines. The import graph is read from the `crate::…`,
//! `super::…`, `self::…` and `surfbench_core::…` paths of every `.rs` file (comments aside).
//!
//! A folder's `mod.rs` declares and re-exports its files, so an edge from a module to one of
//! its own submodules is not counted; every other edge is, between any two files.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layers, lowest first (the CLI and the facade `src/lib.rs` sit on top).
const LAYERS: [&str; 17] = [
    "names",
    "numeric",
    "geom",
    "solver",
    "intersect",
    "tolerance",
    "exercise",
    "plugin",
    "spec",
    "inputs",
    "rows",
    "checks",
    "hunt",
    "run",
    "analysis",
    "history",
    "report",
];

/// Each library crate: its source folder, the module path its root stands for, and the
/// other crates it may name by their crate name.
const CRATES: [(&str, &str); 3] = [("crates/core/src", ""), ("crates/exercise/src", "exercise"), ("crates/harness/src", "")];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// One source file: its path and its module path in the workspace's one module tree (the
/// crates' roots merged: `geom::normal`, `exercise::expr`, `checks::embree`).
struct File {
    path: PathBuf,
    module: Vec<String>,
    /// A `mod.rs` or `lib.rs` (shown in messages only).
    #[allow(dead_code)]
    is_folder_root: bool,
}

fn workspace_files() -> Vec<File> {
    let mut out = vec![];
    for (dir, prefix) in CRATES {
        let dir = root().join(dir);
        let mut all = vec![];
        files(&dir, &mut all);
        for p in all {
            let rel = p.strip_prefix(&dir).unwrap();
            let mut parts: Vec<String> = prefix.split('/').filter(|s| !s.is_empty()).map(String::from).collect();
            parts.extend(rel.iter().map(|s| s.to_string_lossy().trim_end_matches(".rs").to_string()));
            let last = parts.last().cloned().unwrap_or_default();
            let is_folder_root = last == "mod" || last == "lib";
            if is_folder_root {
                parts.pop();
            }
            out.push(File { path: p, module: parts, is_folder_root });
        }
    }
    out
}

/// The module paths a file names, resolved to absolute segment lists: `crate::` (and the
/// core's crate name) from the tree's root, `self::` from the file's module, each `super::`
/// one level up. `in_exercise`: the exercise crate's `crate::` is the `exercise` folder,
/// except for the core's modules it imports at its root.
fn paths_of(text: &str, f: &File) -> Vec<Vec<String>> {
    let mut out = vec![];
    let in_exercise = f.module.first().is_some_and(|m| m == "exercise");
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        let bytes = code.as_bytes();
        let mut i = 0;
        while i < code.len() {
            let starts = |w: &str| {
                bytes[i..].starts_with(w.as_bytes())
                    && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_' || bytes[i - 1] == b':'))
            };
            let (base, skip): (Vec<String>, usize) = if starts("crate::") {
                (if in_exercise { vec!["exercise".into()] } else { vec![] }, 7)
            } else if starts("surfbench_core::") {
                (vec![], 16)
            } else if starts("self::") {
                (f.module.clone(), 6)
            } else if starts("super::") {
                // `super` of `run::execute` (run/execute.rs) and of `checks::embree`
                // (checks/embree/mod.rs) alike: the module one level up.
                let mut m = f.module.clone();
                m.pop();
                let mut k = i + 7;
                while code[k..].starts_with("super::") {
                    m.pop();
                    k += 7;
                }
                (m, k - i)
            } else {
                i += 1;
                continue;
            };
            let tail = &code[i + skip..];
            let seg: Vec<String> = tail
                .split(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .next()
                .unwrap_or("")
                .split("::")
                .filter(|s| !s.is_empty())
                .map(String::from)
                .collect();
            let mut path = base;
            path.extend(seg);
            // The exercise crate names the core's modules through its root.
            if in_exercise && path.len() >= 2 && LAYERS[..6].contains(&path[1].as_str()) {
                path.remove(0);
            }
            out.push(path);
            i += skip;
        }
    }
    out
}

/// The layer of a module path (its first segment), if it is one.
fn rank(m: &[String]) -> Option<usize> {
    m.first().and_then(|top| LAYERS.iter().position(|l| l == top))
}

/// The arrows up the layers and the circles between files, as messages (none when the
/// architecture holds), for files with their texts.
fn violations(all: &[File], texts: &[String]) -> (Vec<String>, Vec<String>) {
    let modules: BTreeMap<Vec<String>, usize> = all.iter().enumerate().map(|(i, f)| (f.module.clone(), i)).collect();
    let mut upward = vec![];
    let mut edges: BTreeSet<(usize, usize)> = BTreeSet::new();
    for (i, f) in all.iter().enumerate() {
        for path in paths_of(&texts[i], f) {
            if let (Some(from), Some(to)) = (rank(&f.module), rank(&path)) {
                if to > from {
                    upward.push(format!("{} ({}) uses {} ({})", f.path.display(), f.module[0], path.join("::"), path[0]));
                }
            }
            // The deepest module file the path names.
            let mut target = None;
            for k in 1..=path.len() {
                if let Some(&j) = modules.get(&path[..k]) {
                    target = Some(j);
                }
            }
            let Some(j) = target else { continue };
            let to = &all[j].module;
            let own_submodule = to.len() > f.module.len() && to[..f.module.len()] == f.module[..];
            if j != i && !own_submodule {
                edges.insert((i, j));
            }
        }
    }
    // Circles among files, by depth-first search (at least one per strongly connected part).
    fn visit(n: usize, e: &BTreeSet<(usize, usize)>, stack: &mut Vec<usize>, done: &mut BTreeSet<usize>, found: &mut Vec<Vec<usize>>) {
        if let Some(i) = stack.iter().position(|x| *x == n) {
            found.push(stack[i..].iter().copied().chain([n]).collect());
            return;
        }
        if done.contains(&n) {
            return;
        }
        stack.push(n);
        for &(_, b) in e.range((n, 0)..(n + 1, 0)) {
            visit(b, e, stack, done, found);
        }
        stack.pop();
        done.insert(n);
    }
    let mut done = BTreeSet::new();
    let mut found = vec![];
    for n in 0..all.len() {
        visit(n, &edges, &mut vec![], &mut done, &mut found);
    }
    let show = |c: &Vec<usize>| c.iter().map(|&k| all[k].path.display().to_string()).collect::<Vec<_>>().join(" → ");
    (upward, found.iter().map(show).collect())
}

#[test]
fn folders_depend_only_downward_and_files_have_no_circles() {
    let all = workspace_files();
    assert!(all.len() > 100, "the crates' files are found ({})", all.len());
    let texts: Vec<String> = all.iter().map(|f| std::fs::read_to_string(&f.path).unwrap()).collect();
    let (upward, circles) = violations(&all, &texts);
    assert!(upward.is_empty(), "arrows up the layers:\n{}", upward.join("\n"));
    assert!(circles.is_empty(), "{} circles of imports between files:\n{}", circles.len(), circles.join("\n"));
}

/// Planted violations are found: the circle this check once missed (two sibling files
/// importing each other through `super::`), one through `crate::` paths, and an arrow up
/// the layers; a file using its folder's `mod.rs`, which re-exports it, is not a circle.
#[test]
fn planted_circles_and_upward_arrows_are_found() {
    let file =
        |p: &str, m: &[&str], root: bool| File { path: p.into(), module: m.iter().map(|s| s.to_string()).collect(), is_folder_root: root };
    let files = [
        file("run/mod.rs", &["run"], true),
        file("run/execute.rs", &["run", "execute"], false),
        file("run/worker.rs", &["run", "worker"], false),
        file("geom/mod.rs", &["geom"], true),
        file("geom/a.rs", &["geom", "a"], false),
        file("checks/mod.rs", &["checks"], true),
        file("checks/x.rs", &["checks", "x"], false),
        file("checks/y.rs", &["checks", "y"], false),
    ];
    let texts = |t: [&str; 8]| t.map(String::from).to_vec();
    let clean = texts([
        "pub use execute::one;",
        "use super::worker::call;",
        "use crate::rows::Check;",
        "pub use a::A;",
        "use super::B;",
        "pub use x::X;",
        "use super::y::Y;",
        "",
    ]);
    assert_eq!(violations(&files, &clean), (vec![], vec![]));
    let sibling = texts(["", "use super::worker::call;", "fn f() { super::execute::one() }", "", "", "", "", ""]);
    assert_eq!(violations(&files, &sibling).1, vec!["run/execute.rs → run/worker.rs → run/execute.rs".to_string()]);
    let via_mod = texts(["", "", "", "", "", "use self::z::Z; fn g() { y::f() }", "use super::y::Y;", "use crate::checks::x::X;"]);
    assert_eq!(violations(&files, &via_mod).1, vec!["checks/x.rs → checks/y.rs → checks/x.rs".to_string()]);
    let up = texts(["", "", "", "", "use crate::report::html;", "", "", ""]);
    assert_eq!(violations(&files, &up).0.len(), 1);
}

#[test]
fn the_resolver_sees_super_and_self_paths() {
    let f = File { path: "x.rs".into(), module: vec!["run".into(), "execute".into()], is_folder_root: false };
    let p = paths_of("use super::worker::{one, Output};\nuse self::inner::X; // crate::report\nlet s = \"a\";", &f);
    assert_eq!(p, vec![vec!["run".to_string(), "worker".into()], vec!["run".into(), "execute".into(), "inner".into(), "X".into()]]);
    let m = File { path: "mod.rs".into(), module: vec!["checks".into(), "embree".into()], is_folder_root: true };
    assert_eq!(paths_of("use super::super::rows::Check;", &m), vec![vec!["rows".to_string(), "Check".into()]]);
    let e = File { path: "grade.rs".into(), module: vec!["exercise".into(), "grade".into()], is_folder_root: false };
    assert_eq!(
        paths_of("use crate::geom::kind::Kind; use crate::expr::parse;", &e),
        vec![vec!["geom".to_string(), "kind".into(), "Kind".into()], vec!["exercise".into(), "expr".into(), "parse".into()]]
    );
}

#[test]
fn files_stay_small_and_folders_hold_few_files() {
    let all = workspace_files();
    for f in &all {
        let n = std::fs::read_to_string(&f.path).unwrap().lines().count();
        assert!(n <= 600, "{} has {n} lines (at most about 600)", f.path.display());
    }
    for (dir, _) in CRATES {
        let direct = std::fs::read_dir(root().join(dir)).unwrap().filter(|e| e.as_ref().unwrap().path().is_file()).count();
        assert!(direct <= 10, "{dir} holds {direct} files directly");
    }
}
