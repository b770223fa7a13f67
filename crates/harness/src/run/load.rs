//! Loading a case: read its file, declare its `[[plugin]]`s (the one side effect of
//! loading: each plugin is probed in a child process and registered as `plugin:NAME`),
//! then parse the rest ([`crate::spec::parse`], which has none). The worker processes
//! load their case the same way.

use crate::spec::{self, Case, CaseError};
use std::path::Path;

/// Read, declare the plugins of, and parse the case file at `path`.
pub fn load(path: &Path) -> Result<Case, CaseError> {
    load_text(&spec::read(path)?, path)
}

/// [`load`] of case text (`path` names it in messages and anchors relative plugin paths).
pub fn load_text(text: &str, path: &Path) -> Result<Case, CaseError> {
    declare_plugins(text, path)?;
    spec::parse(text, path)
}

/// Probe and register each `[[plugin]]` of the case text; an error names the entry's
/// `library` or `command` line.
pub fn declare_plugins(text: &str, path: &Path) -> Result<(), CaseError> {
    for (i, p) in spec::plugin_entries(text, path)?.iter().enumerate() {
        crate::plugin::declare(p).map_err(|m| {
            let field = spec::plugins::source_field(p);
            spec::located(text, path, spec::plugins::at(i, field, format!("plugin `{}`: {m}", p.name)))
        })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const MISSING: &str = "name='p'\n[solvers]\nfamilies=['kahan']\n[[plugin]]\nname='gone'\nlibrary='no-such-lib.so'\n";

    #[test]
    fn parsing_loads_nothing_and_refuses_an_undeclared_plugin_at_its_line() {
        let e = spec::parse(MISSING, Path::new("cases/p.toml")).unwrap_err();
        assert_eq!(e.line, Some(6), "{e}");
        assert!(e.msg.contains("plugin `gone` is not loaded"), "{e}");
        // The loader is what looks at the library, and its refusal names the same line.
        let e = load_text(MISSING, Path::new("cases/p.toml")).unwrap_err();
        assert_eq!(e.line, Some(6), "{e}");
        assert!(e.msg.contains("[[plugin]] #1: plugin `gone`: library cases/no-such-lib.so: no such file"), "{e}");
    }

    #[test]
    fn the_loader_declares_then_parses_and_a_method_may_name_the_plugin() {
        let text = "name='q'\n[solvers]\nfamilies=['kahan']\n[[plugin]]\nname='load-test-peer'\ncommand=['python3', '-c', 'import sys; [print(\"error\\n\") for l in sys.stdin]']\n";
        assert!(spec::parse(text, Path::new("q.toml")).is_err(), "not declared yet");
        let c = load_text(text, Path::new("q.toml")).unwrap();
        assert_eq!(c.plugin_names, ["load-test-peer"]);
        assert!(crate::plugin::is_declared(&c.plugins[0]));
        // Declared once, the same case parses again (the worker processes reload it).
        assert!(spec::parse(text, Path::new("q.toml")).is_ok());
    }
}
