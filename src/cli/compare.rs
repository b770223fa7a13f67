//! `surfbench compare`.

use super::{out, usage};
use std::path::Path;
use surfbench::analysis::compare::{compare_dirs, Factors, COLUMNS};

pub fn compare(base: &Path, new: &Path, ef: f64, tf: f64) -> u8 {
    let f = match Factors::new(ef, tf) {
        Ok(f) => f,
        Err(e) => return usage(e),
    };
    let regs = match compare_dirs(base, new, f) {
        Ok(r) => r,
        Err(e) => return usage(e),
    };
    let doc = surfbench::report::sections::compare_doc(&base.display().to_string(), &new.display().to_string(), &regs);
    let md = surfbench::report::markdown::render(&doc);
    let write = || -> anyhow::Result<()> {
        std::fs::write(new.join("compare.md"), &md)?;
        surfbench::report::dir::write_csv(&new.join("compare.csv"), &regs, &COLUMNS)?;
        Ok(())
    };
    if let Err(e) = write() {
        return usage(format!("writing into {}: {e}", new.display()));
    }
    out(&md);
    if regs.is_empty() {
        0
    } else {
        1
    }
}
