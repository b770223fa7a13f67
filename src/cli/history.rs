//! `surfbench history`: list, show, record, trend and steps over the history database.

use super::{outln, usage};
use std::path::Path;
use surfbench::history::{view, RunInfo, Store};

/// The database (it must exist) and the `--filter` glob; Err: the exit status, reported.
fn open_filtered(db: &Path, filter: Option<&str>) -> Result<(Store, Option<glob::Pattern>), u8> {
    let pattern = filter.map(glob::Pattern::new).transpose().map_err(|e| usage(format!("--filter: {e}")))?;
    let store = Store::open_existing(db).map_err(usage)?;
    Ok((store, pattern))
}

fn line(r: &RunInfo) -> String {
    format!(
        "{:>5}  {:<20}  {:<10}  {:<12}  {:>8}  {:>8}  {:>10}  {:>4}  {:>7.0}",
        r.id,
        r.date,
        r.commit.chars().take(10).collect::<String>(),
        r.branch.chars().take(12).collect::<String>(),
        r.checks,
        r.failed,
        r.unexpected,
        r.exit_code,
        r.run_seconds
    )
}

pub fn list(db: &Path) -> u8 {
    let store = match Store::open_existing(db) {
        Ok(s) => s,
        Err(e) => return usage(e),
    };
    match store.list() {
        Ok(runs) => {
            outln(format!("{} runs in {} (newest first)", runs.len(), db.display()));
            outln(format!(
                "{:>5}  {:<20}  {:<10}  {:<12}  {:>8}  {:>8}  {:>10}  {:>4}  {:>7}",
                "run", "date (UTC)", "commit", "branch", "checks", "failing", "unexpected", "exit", "seconds"
            ));
            for r in &runs {
                outln(line(r));
            }
            0
        }
        Err(e) => usage(e),
    }
}

pub fn show(db: &Path, run: &str) -> u8 {
    let store = match Store::open_existing(db) {
        Ok(s) => s,
        Err(e) => return usage(e),
    };
    let id = if run == "latest" {
        match store.list() {
            Ok(v) if !v.is_empty() => v[0].id,
            Ok(_) => return usage(format!("{}: no runs recorded yet", db.display())),
            Err(e) => return usage(e),
        }
    } else {
        match run.parse::<i64>() {
            Ok(i) => i,
            Err(_) => return usage(format!("history show `{run}`: accepted is a run id from `surfbench history list`, or `latest`")),
        }
    };
    let r = match store.run(id) {
        Ok(Some(r)) => r,
        Ok(None) => return usage(format!("history show {id}: no such run in {} (`surfbench history list` lists them)", db.display())),
        Err(e) => return usage(e),
    };
    outln(format!("run {}: {} on {} ({}), commit {}, branch {}", r.id, r.date, r.host, r.version, r.commit, r.branch));
    outln(format!(
        "seed {}, {} threads, {:.1} s{}",
        r.seed,
        r.threads,
        r.run_seconds,
        r.shard.as_ref().map(|s| format!(", {s}")).unwrap_or_default()
    ));
    outln(format!("{} checks, {} failing, {} unexpected (exit {})", r.checks, r.failed, r.unexpected, r.exit_code));
    match store.failing(id) {
        Ok(rows) => {
            for (key, n, fail, max) in rows {
                outln(format!("  {fail:>6} of {n:<6} fail  max {max:.3e}  {key}"));
            }
            0
        }
        Err(e) => usage(e),
    }
}

/// `history record DIR`: the whole report, its check rows included (read back and verified
/// against its manifest, as `merge` reads a shard), recorded once.
pub fn record(db: &Path, dir: &Path) -> u8 {
    if let Err(e) = Store::check(db) {
        return usage(e);
    }
    let r = match surfbench::report::merge(&[dir.to_path_buf()], None) {
        Ok(r) => r,
        Err(e) => return usage(format!("history record {}: {e}", dir.display())),
    };
    let a = surfbench::Analysis::of(&r);
    let mut store = match Store::open(db) {
        Ok(s) => s,
        Err(e) => return usage(e),
    };
    match store.record(&r, &a) {
        Ok(id) => {
            outln(format!("recorded {} as run {id} in {}", dir.display(), db.display()));
            0
        }
        Err(e) => usage(e),
    }
}

pub fn trend(db: &Path, out: &Path, filter: Option<&str>) -> u8 {
    let (store, pattern) = match open_filtered(db, filter) {
        Ok(x) => x,
        Err(code) => return code,
    };
    match surfbench::report::plots::trend::write(out, &store, pattern.as_ref()) {
        Ok(files) if files.is_empty() => {
            usage(format!("no series{} in {}", filter.map(|f| format!(" match `{f}`")).unwrap_or_default(), db.display()))
        }
        Ok(files) => {
            outln(format!("{} plots (PNG and SVG) in {}", files.len(), out.display()));
            0
        }
        Err(e) => usage(e),
    }
}

pub fn steps(db: &Path, filter: Option<&str>) -> u8 {
    let (store, pattern) = match open_filtered(db, filter) {
        Ok(x) => x,
        Err(code) => return code,
    };
    match view::steps(&store, pattern.as_ref()) {
        Ok(found) => {
            if found.is_empty() {
                outln("no step changes");
                return 0;
            }
            for f in &found {
                outln(format!(
                    "{} since run {} ({}): {} {:.3e} -> {:.3e} ({})",
                    if f.is_regression() { "UP  " } else { "down" },
                    f.run,
                    if f.cases_changed {
                        format!("the case files changed at this run; commit {}", f.commit)
                    } else {
                        format!("first commit after: {}", f.commit)
                    },
                    f.key,
                    f.step.before,
                    f.step.after,
                    surfbench::numeric::factor_text(f.step.factor())
                ));
            }
            u8::from(found.iter().any(|f| f.is_regression()))
        }
        Err(e) => usage(e),
    }
}
