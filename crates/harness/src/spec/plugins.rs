//! `[[plugin]]`: user code a case puts through the same checks as surfbench's own. Each
//! entry is validated and its library resolved against the case file's folder here; nothing
//! is loaded. Probing and registering it as `plugin:NAME` ([`crate::plugin::declare`]) is
//! the loader's job (`run::load`), before the rest of the case is parsed.

use crate::plugin::{PluginSpec, Source};
use crate::spec::schema::PluginFile;
use crate::spec::surfaces::Located;
use std::path::Path;

/// Where the `i`-th entry's error is reported: its `library` or `command` field, and the
/// message prefixed with the entry's number.
pub fn at(i: usize, field: &str, msg: String) -> Located {
    Located { path: format!("plugin[{i}].{field}"), msg: format!("[[plugin]] #{}: {msg}", i + 1) }
}

/// The field an entry's source came from (where a loading error is reported).
pub fn source_field(p: &PluginSpec) -> &'static str {
    match p.source {
        Source::Library(_) => "library",
        Source::Command { .. } => "command",
    }
}

/// Validate the plugins of the case file at `case` (no side effect: nothing is loaded).
pub fn plugins(raw: &[PluginFile], case: &Path) -> Result<Vec<PluginSpec>, Located> {
    let dir = case.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let mut out: Vec<PluginSpec> = vec![];
    for (i, p) in raw.iter().enumerate() {
        let here = |f: &str, msg: String| at(i, f, msg);
        if p.name.is_empty() || p.name.len() > 64 || !p.name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_') {
            return Err(here(
                "name",
                format!("field `name` = `{}`: accepted are 1 to 64 letters, digits, `-` and `_`", crate::spec::names::shown_name(&p.name)),
            ));
        }
        if out.iter().any(|q| q.name == p.name) {
            return Err(here("name", format!("field `name` = `{}` is declared twice in this case", p.name)));
        }
        let source = match (&p.library, &p.command) {
            (Some(lib), None) => {
                let path = Path::new(lib);
                Source::Library(canonical(if path.is_absolute() { path.to_path_buf() } else { dir.join(path) }))
            }
            (None, Some(argv)) if !argv.is_empty() && !argv[0].is_empty() => {
                Source::Command { argv: argv.clone(), dir: canonical(dir.to_path_buf()) }
            }
            (None, Some(_)) => {
                return Err(here(
                    "command",
                    "field `command` is empty; accepted is a program and its arguments, e.g. [\"python3\", \"peer.py\"]".into(),
                ))
            }
            _ => {
                return Err(here(
                    "library",
                    format!(
                        "plugin `{}` needs exactly one of `library` (a shared library with the C ABI) and `command` (a batch peer)",
                        p.name
                    ),
                ))
            }
        };
        out.push(PluginSpec { name: p.name.clone(), source });
    }
    Ok(out)
}

/// Every plugin of a case is declared before the case's methods are read (they may name
/// `plugin:NAME`): a case parsed without its loader is refused, never half-read.
pub fn all_declared(specs: &[PluginSpec]) -> Result<(), Located> {
    match specs.iter().position(|p| !crate::plugin::is_declared(p)) {
        None => Ok(()),
        Some(i) => Err(at(
            i,
            source_field(&specs[i]),
            format!(
                "plugin `{}` is not loaded: a case with [[plugin]] is read by `surfbench::load_cases` (or `run::load`), which probes and declares its plugins first",
                specs[i].name
            ),
        )),
    }
}

/// A path as the file system resolves it (`a/../lib.so` and `./lib.so` are one library), or
/// as given when it does not exist (the loader then says so).
fn canonical(p: std::path::PathBuf) -> std::path::PathBuf {
    std::fs::canonicalize(&p).unwrap_or(p)
}
