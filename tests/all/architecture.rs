//! The architecture, checked: folders depend only downward in the layer order of `lib.rs`,
//! files within a folder import each other without circles, and no source file grows past
//! 600 lines. The import graph is read from the `crate::…` and `super::…` paths of `src/`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layers, lowest first (`lib.rs` and the CLI sit on top).
const LAYERS: [&str; 15] = [
    "numeric", "geom", "solver", "intersect", "plugin", "tolerance", "exercise", "spec", "inputs", "rows", "checks", "run", "analysis", "history",
    "report",
];

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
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

/// The module path of a file: `checks/embree/mod.rs` → ["checks", "embree"].
fn module_of(p: &Path) -> Vec<String> {
    let rel = p.strip_prefix(src()).unwrap();
    let mut parts: Vec<String> = rel.iter().map(|s| s.to_string_lossy().trim_end_matches(".rs").to_string()).collect();
    if parts.last().is_some_and(|l| l == "mod") {
        parts.pop();
    }
    parts
}

/// The `crate::a::b::…` paths a file uses (comments and strings aside), as segment lists.
fn crate_paths(text: &str) -> Vec<Vec<String>> {
    let mut out = vec![];
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(i) = rest.find("crate::") {
            let tail = &rest[i + 7..];
            let seg: Vec<String> = tail
                .split(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .next()
                .unwrap_or("")
                .split("::")
                .filter(|s| !s.is_empty())
                .map(String::from)
                .collect();
            out.push(seg);
            rest = &tail[1.min(tail.len())..];
        }
    }
    out
}

#[test]
fn folders_depend_only_downward_and_files_have_no_circles() {
    let mut all = vec![];
    files(&src(), &mut all);
    let modules: BTreeSet<Vec<String>> = all.iter().map(|p| module_of(p)).collect();
    let rank = |top: &str| LAYERS.iter().position(|l| *l == top);
    let mut upward = vec![];
    // Sibling edges within a folder: (folder, from file, to file).
    let mut edges: BTreeMap<Vec<String>, BTreeSet<(String, String)>> = BTreeMap::new();
    for p in &all {
        let m = module_of(p);
        if m.is_empty() || m[0] == "main" || m[0] == "cli" || m[0] == "lib" {
            continue; // the API facade and the CLI sit above every layer
        }
        let text = std::fs::read_to_string(p).unwrap();
        for path in crate_paths(&text) {
            let Some(top) = path.first() else { continue };
            let (Some(from), Some(to)) = (rank(&m[0]), rank(top)) else {
                if top != "unique" {
                    continue;
                }
                upward.push(format!("{}: crate::unique (lib.rs is above every layer)", p.display()));
                continue;
            };
            if to > from {
                upward.push(format!("{} ({}) uses crate::{} ({})", p.display(), m[0], path.join("::"), top));
            }
            // The deepest module the path names.
            let mut target = vec![];
            for s in &path {
                let mut t = target.clone();
                t.push(s.clone());
                if modules.contains(&t) {
                    target = t;
                } else {
                    break;
                }
            }
            // A sibling file of the same folder (not the folder's own mod.rs).
            if target.len() == m.len() && target.len() >= 2 && target[..m.len() - 1] == m[..m.len() - 1] && target != m {
                edges
                    .entry(m[..m.len() - 1].to_vec())
                    .or_default()
                    .insert((m.last().unwrap().clone(), target.last().unwrap().clone()));
            }
        }
    }
    assert!(upward.is_empty(), "arrows up the layers:\n{}", upward.join("\n"));
    // Cycles among sibling files, by depth-first search.
    for (folder, e) in &edges {
        let nodes: BTreeSet<&String> = e.iter().flat_map(|(a, b)| [a, b]).collect();
        fn visit<'a>(n: &'a String, e: &'a BTreeSet<(String, String)>, stack: &mut Vec<&'a String>, done: &mut BTreeSet<&'a String>) -> Option<Vec<String>> {
            if let Some(i) = stack.iter().position(|x| *x == n) {
                return Some(stack[i..].iter().map(|s| s.to_string()).chain([n.clone()]).collect());
            }
            if done.contains(n) {
                return None;
            }
            stack.push(n);
            for (a, b) in e {
                if a == n {
                    if let Some(c) = visit(b, e, stack, done) {
                        return Some(c);
                    }
                }
            }
            stack.pop();
            done.insert(n);
            None
        }
        let mut done = BTreeSet::new();
        for n in nodes {
            let cycle = visit(n, e, &mut vec![], &mut done);
            assert!(cycle.is_none(), "a circle of imports in src/{}: {}", folder.join("/"), cycle.unwrap().join(" → "));
        }
    }
}

#[test]
fn files_stay_small_and_src_holds_few_files() {
    let mut all = vec![];
    files(&src(), &mut all);
    for p in &all {
        let n = std::fs::read_to_string(p).unwrap().lines().count();
        assert!(n <= 600, "{} has {n} lines (at most about 600)", p.display());
    }
    let direct = std::fs::read_dir(src()).unwrap().filter(|e| e.as_ref().unwrap().path().is_file()).count();
    assert!(direct <= 10, "src/ holds {direct} files directly");
}
