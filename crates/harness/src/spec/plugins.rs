//! `[[plugin]]`: user code a case puts through the same checks as surfbench's own. Each
//! entry is validated, its library resolved against the case file's folder, probed and
//! registered as `plugin:NAME` ([`crate::plugin::declare`]) before anything runs.

use crate::plugin::{PluginSpec, Source};
use crate::spec::schema::PluginFile;
use crate::spec::surfaces::Located;
use std::path::Path;

/// Validate and declare the plugins of the case file at `case`.
pub fn plugins(raw: &[PluginFile], case: &Path) -> Result<Vec<PluginSpec>, Located> {
    let dir = case.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let mut out: Vec<PluginSpec> = vec![];
    for (i, p) in raw.iter().enumerate() {
        let here = |f: &str, msg: String| Located { path: format!("plugin[{i}].{f}"), msg: format!("[[plugin]] #{}: {msg}", i + 1) };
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
                Source::Library(if path.is_absolute() { path.to_path_buf() } else { dir.join(path) })
            }
            (None, Some(argv)) if !argv.is_empty() && !argv[0].is_empty() => Source::Command { argv: argv.clone(), dir: dir.to_path_buf() },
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
        let spec = PluginSpec { name: p.name.clone(), source };
        let field = if p.library.is_some() { "library" } else { "command" };
        crate::plugin::declare(&spec).map_err(|m| here(field, format!("plugin `{}`: {m}", p.name)))?;
        out.push(spec);
    }
    Ok(out)
}
