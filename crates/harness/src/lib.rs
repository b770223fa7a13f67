//! The surfbench harness: case files ([`spec`]), their inputs ([`inputs`]), the check rows
//! ([`rows`], built by [`checks`]), the run ([`run`]), its [`analysis`], the run history and
//! the [`report`]. Folders depend only downward in that order, on `surfbench-core` and
//! `surfbench-exercise` (re-exported here as [`geom`], [`exercise`], ...). The `surfbench`
//! crate re-exports this one; its documentation shows the use from Rust.

// `!(x > 0.0)` and `!(a && x <= hi)` are used on purpose: they are also true for NaN, which
// must be rejected; the "simplified" forms are not.
#![warn(missing_docs)]
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::nonminimal_bool)]

pub mod analysis;
pub mod checks;
pub mod history;
pub mod hunt;
pub mod inputs;
pub mod plugin;
pub mod report;
pub mod rows;
pub mod run;
pub mod spec;

pub use surfbench_core::{geom, intersect, names, numeric, solver, tolerance};
pub use surfbench_exercise as exercise;

pub use analysis::Analysis;
pub use geom::formula::Formula;
pub use geom::implicit::Implicit;
pub use geom::parametric::Parametric;
pub use geom::surface::Model;
pub use numeric::unique;
pub use rows::{Check, Metric, Results};
pub use run::{Outcome, RunOptions};
pub use spec::{Case, CaseError};

use std::path::{Path, PathBuf};

/// What can go wrong before or after a run; every variant is the user's to fix (the CLI
/// exits with status 2 and writes nothing).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Case files that cannot be read or are invalid, each with file, line and field.
    #[error("{}", .0.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("\n"))]
    Cases(Vec<CaseError>),
    /// A path, option or input that is not accepted.
    #[error("{0}")]
    Usage(String),
    /// Writing or reading a report.
    #[error("{0}")]
    Report(String),
}

/// The case files under `paths` (directories are searched recursively for `*.toml`, in
/// sorted order).
pub fn case_files(paths: &[impl AsRef<Path>]) -> Result<Vec<PathBuf>, Error> {
    fn walk(p: &Path, out: &mut Vec<PathBuf>) -> Result<(), Error> {
        if p.is_dir() {
            let mut entries: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| Error::Usage(format!("{}: cannot read directory: {e}", p.display())))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .collect();
            entries.sort();
            for e in entries {
                if e.is_dir() || e.extension().is_some_and(|x| x == "toml") {
                    walk(&e, out)?;
                }
            }
            Ok(())
        } else if p.is_file() {
            out.push(p.to_path_buf());
            Ok(())
        } else if let Ok(m) = std::fs::metadata(p) {
            // Never opened: reading a FIFO would wait for a writer.
            let what = {
                use std::os::unix::fs::FileTypeExt;
                let t = m.file_type();
                if t.is_fifo() {
                    "a FIFO (named pipe)"
                } else if t.is_socket() {
                    "a socket"
                } else if t.is_block_device() || t.is_char_device() {
                    "a device"
                } else {
                    "not a regular file"
                }
            };
            Err(Error::Usage(format!("{}: {what}, not a case file; accepted are .toml files and folders of them", p.display())))
        } else {
            // Say where it was looked for: the default `cases` is relative to the working
            // directory, so a run from outside the repository finds nothing.
            let here = std::env::current_dir().map(|d| d.display().to_string()).unwrap_or_else(|_| "?".into());
            let hint = if p.is_relative() {
                format!(" (looked in {here}; run from the repository, or give the case files or folders)")
            } else {
                String::new()
            };
            Err(Error::Usage(format!("{}: no such file or directory{hint}", p.display())))
        }
    }
    let mut out = vec![];
    for p in paths {
        walk(p.as_ref(), &mut out)?;
    }
    Ok(out)
}

/// Load and validate every case under `paths`. All invalid files are reported together;
/// case names and surface names must be unique across the run.
pub fn load_cases(paths: &[impl AsRef<Path>]) -> Result<Vec<Case>, Error> {
    let files = case_files(paths)?;
    let mut cases: Vec<Case> = vec![];
    let mut errors = vec![];
    let mut surfaces: std::collections::BTreeMap<String, String> = Default::default();
    for f in &files {
        match run::load(f) {
            Ok(c) => {
                let at = |msg: String| CaseError { file: f.display().to_string(), line: None, msg };
                if let Some(prev) = cases.iter().find(|p| p.name == c.name) {
                    errors.push(at(format!("duplicate case name `{}` (also in {})", c.name, prev.file.display())));
                    continue;
                }
                for s in &c.surfaces {
                    if let Some(other) = surfaces.insert(s.name.to_string(), c.name.clone()) {
                        errors.push(at(format!(
                            "surface name `{}` is also used by case `{other}`; surface names key lecture.csv and must be unique in a run",
                            s.name
                        )));
                    }
                }
                cases.push(c);
            }
            Err(e) => errors.push(e),
        }
    }
    if !errors.is_empty() {
        return Err(Error::Cases(errors));
    }
    if cases.is_empty() {
        let shown: Vec<String> = paths.iter().map(|p| p.as_ref().display().to_string()).collect();
        return Err(Error::Usage(format!("no case files found in {}", shown.join(", "))));
    }
    Ok(cases)
}

/// Run the cases (in parallel, deterministic order).
pub fn run(cases: &[Case], opt: &RunOptions) -> Results {
    run::run(cases, opt, &|_, _, _| {})
}

/// Write the report directory `dir` (replaced atomically): the rows, their analysis and,
/// when a baseline is given, the comparison with it. The analysis says how the run went
/// (`exit_code()`: 0 pass, 1 a failure or a regression).
pub fn write_report(dir: &Path, results: &Results, baseline: Option<&analysis::compare::Comparison>) -> Result<Analysis, Error> {
    let inputs: Vec<PathBuf> = results.cases.iter().map(|c| PathBuf::from(&c.file)).collect();
    let out = report::OutDir::claim(dir, &inputs).map_err(Error::Usage)?;
    report::write(&out, results, baseline).map_err(|e| Error::Report(format!("writing {}: {e}", dir.display())))
}
