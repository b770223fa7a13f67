//! `surfbench compare`: the regressions and improvements of a report against a baseline, as
//! a plain-text table (the default), Markdown or JSON on stdout; compare.md and compare.csv
//! are written into the new report folder either way.

use super::{out, outln, usage};
use std::path::Path;
use surfbench::analysis::compare::{compare_dirs, Change, Changes, Factors, COLUMNS};

/// What `compare` prints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Text,
    Md,
    Json,
}

pub fn compare(base: &Path, new: &Path, ef: f64, tf: f64, format: Format) -> u8 {
    let f = match Factors::new(ef, tf) {
        Ok(f) => f,
        Err(e) => return usage(e),
    };
    let changes = match compare_dirs(base, new, f) {
        Ok(r) => r,
        Err(e) => return usage(e),
    };
    let doc = surfbench::report::sections::compare_doc(&base.display().to_string(), &new.display().to_string(), &changes);
    let md = surfbench::report::markdown::render(&doc);
    let write = || -> anyhow::Result<()> {
        std::fs::write(new.join("compare.md"), &md)?;
        surfbench::report::dir::write_csv(&new.join("compare.csv"), &changes.all(), &COLUMNS)?;
        Ok(())
    };
    if let Err(e) = write() {
        return usage(format!("writing into {}: {e}", new.display()));
    }
    match format {
        Format::Md => out(&md),
        Format::Json => out(&surfbench::report::json::changes_json(&base.display().to_string(), &changes)),
        Format::Text => text(base, new, &changes),
    }
    u8::from(!changes.regressions.is_empty())
}

/// The plain-text form: a verdict line, then an aligned table per kind of change.
fn text(base: &Path, new: &Path, c: &Changes) {
    // The leading word is coloured by `out` (--color).
    let verdict = if c.regressions.is_empty() { "PASS" } else { "REGRESSION" };
    let count = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    outln(format!(
        "{verdict}: {}, {}; {} against {}",
        count(c.regressions.len(), "regression"),
        count(c.improvements.len(), "improvement"),
        new.display(),
        base.display()
    ));
    for (title, rows) in [("regressions", &c.regressions), ("improvements", &c.improvements)] {
        if rows.is_empty() {
            continue;
        }
        outln(format!("\n{title}:"));
        for line in table(rows) {
            outln(line.trim_end());
        }
    }
}

/// Rows padded to their columns' widths (characters, not bytes).
fn table(rows: &[Change]) -> Vec<String> {
    let head = ["kind", "key", "base", "new", "new/base", "p (U-test)"].map(String::from).to_vec();
    let cells: Vec<Vec<String>> = std::iter::once(head)
        .chain(rows.iter().map(|r| {
            vec![
                r.kind.name().to_string(),
                super::safe(&r.key.to_string()),
                r.base.clone(),
                r.new.clone(),
                if r.ratio.is_nan() { "-".into() } else { surfbench::numeric::factor_text(r.ratio) },
                if r.p_value.is_nan() { "-".into() } else { format!("{:.2e}", r.p_value) },
            ]
        }))
        .collect();
    let widths: Vec<usize> = (0..6).map(|j| cells.iter().map(|r| r[j].chars().count()).max().unwrap_or(0)).collect();
    cells
        .iter()
        .map(|r| r.iter().zip(&widths).map(|(c, w)| format!("{c}{}", " ".repeat(w - c.chars().count()))).collect::<Vec<_>>().join("  "))
        .collect()
}
