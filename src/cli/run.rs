//! `surfbench run` and `surfbench merge`.

use super::{outln, usage};
use std::path::{Path, PathBuf};
use surfbench::analysis::compare::{Baseline, Comparison, Factors};
use surfbench::rows::Results;

pub struct RunArgs {
    pub paths: Vec<PathBuf>,
    pub out: PathBuf,
    pub seed: u64,
    pub shard: Option<String>,
    pub filter: Option<String>,
    pub threads: Option<i64>,
    pub quiet: bool,
    pub plugin_timeout: f64,
    pub report: ReportArgs,
}

/// Most worker threads `--threads` starts (a larger request is capped, with a warning).
pub const MAX_THREADS: i64 = 256;

fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// How a report is judged and announced: against a baseline, in text or JSON.
pub struct ReportArgs {
    pub baseline: Option<PathBuf>,
    pub error_factor: f64,
    pub time_factor: f64,
    pub json: bool,
    pub history: Option<PathBuf>,
}

impl ReportArgs {
    /// `--history` must not lie inside the report folder: the report replaces that folder.
    fn check_history(&self, out: &Path) -> Result<(), String> {
        let Some(h) = &self.history else { return Ok(()) };
        let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
        let (h, o) = (abs(h), abs(out));
        if h.starts_with(&o) {
            return Err(format!(
                "--history {} lies inside --out {}, which each report replaces; keep the database beside it (e.g. reports/history.sqlite)",
                h.display(),
                o.display()
            ));
        }
        #[cfg(feature = "history")]
        surfbench::history::Store::check(&h).map_err(|e| format!("--history {e}"))?;
        Ok(())
    }

    /// The comparison to make, read before any work so a bad baseline costs nothing.
    fn comparison(&self) -> Result<Option<Comparison>, String> {
        let factors = Factors::new(self.error_factor, self.time_factor)?;
        let Some(dir) = &self.baseline else {
            return Ok(None);
        };
        Ok(Some(Comparison { baseline: Baseline::read(dir).map_err(|e| format!("--baseline: {e}"))?, factors }))
    }
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("--shard `{s}`: accepted is K/N with 1 ≤ K ≤ N, e.g. 1/4");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if n == 0 || k == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

pub fn run(a: RunArgs) -> u8 {
    let shard = match a.shard.as_deref().map(parse_shard).transpose() {
        Ok(s) => s,
        Err(e) => return usage(e),
    };
    let filter = match a.filter.as_deref().map(glob::Pattern::new).transpose() {
        Ok(f) => f,
        Err(e) => return usage(format!("--filter: {e}")),
    };
    if !(a.plugin_timeout.is_finite() && a.plugin_timeout > 0.0 && a.plugin_timeout <= 86400.0) {
        return usage(format!("--plugin-timeout {}: accepted is a number of seconds above 0, at most 86400", a.plugin_timeout));
    }
    if let Some(n) = a.threads.filter(|n| *n < 1) {
        return usage(format!("--threads {n}: accepted is 1 or more"));
    }
    let threads = a.threads.map(|n| {
        if n > MAX_THREADS {
            eprintln!("warning: --threads {n}: capped at {MAX_THREADS} (each thread is a real one; this machine has {} cores)", cores());
        }
        n.min(MAX_THREADS)
    });
    surfbench::plugin::set_timeout(std::time::Duration::from_secs_f64(a.plugin_timeout));
    let base = match a.report.comparison().and_then(|b| a.report.check_history(&a.out).map(|_| b)) {
        Ok(b) => b,
        Err(e) => return usage(e),
    };
    let cases = match super::load_cases(&a.paths, "no case was run and no report was written") {
        Ok(c) => c,
        Err(code) => return code,
    };
    if let Some(pattern) = &filter {
        let items = surfbench::run::plan::all(&cases);
        if !items.iter().any(|(it, _)| pattern.matches(&it.label())) {
            let some: Vec<String> = items.iter().take(3).map(|(it, _)| it.label()).collect();
            return usage(format!("--filter `{pattern}` matches no work item; items are `case/surface`, e.g. {}", some.join(", ")));
        }
    }
    let files: Vec<PathBuf> = cases.iter().map(|c| c.file.clone()).collect();
    let out_dir = match surfbench::report::OutDir::claim(&a.out, &files) {
        Ok(o) => o,
        Err(e) => return usage(e),
    };
    if let Some(n) = threads {
        if rayon::ThreadPoolBuilder::new().num_threads(n as usize).build_global().is_err() {
            return usage("could not start the worker threads");
        }
    }
    // The check rows stream into the new report as work items make them.
    let spool = match out_dir.spool() {
        Ok(s) => s,
        Err(e) => return usage(format!("--out {}: {e}", a.out.display())),
    };
    let opt = surfbench::RunOptions { seed: a.seed, shard, filter, plugin_timeout: Some(a.plugin_timeout), spool: Some(spool) };
    let bar = super::Progress::new(a.quiet);
    let progress = |done: usize, total: usize, label: &str| bar.report(done, total, label);
    let result = surfbench::run::run(&cases, &opt, &progress);
    bar.finish();
    finish(&out_dir, &result, base.as_ref(), &a.report)
}

pub fn merge(dirs: &[PathBuf], out_dir: &Path, report: ReportArgs) -> u8 {
    let base = match report.comparison().and_then(|b| report.check_history(out_dir).map(|_| b)) {
        Ok(b) => b,
        Err(e) => return usage(e),
    };
    // (Two paths that do not exist are not the same folder: both canonicalize to an error.)
    let same = |a: &Path, b: &Path| matches!((std::fs::canonicalize(a), std::fs::canonicalize(b)), (Ok(x), Ok(y)) if x == y);
    if dirs.iter().any(|d| same(d, out_dir)) {
        return usage(format!("--out {} is one of the shards being merged; write the merge elsewhere", out_dir.display()));
    }
    let out = match surfbench::report::OutDir::claim(out_dir, dirs) {
        Ok(o) => o,
        Err(e) => return usage(e),
    };
    let spool = match out.spool() {
        Ok(s) => s,
        Err(e) => return usage(format!("--out {}: {e}", out_dir.display())),
    };
    match surfbench::report::merge(dirs, Some(&spool)) {
        Ok(r) => finish(&out, &r, base.as_ref(), &report),
        Err(e) => {
            out.abandon(spool.parent());
            usage(format!("merge refused: {e}"))
        }
    }
}

fn finish(out: &surfbench::report::OutDir, result: &Results, base: Option<&Comparison>, report: &ReportArgs) -> u8 {
    let json = report.json;
    let dir = out.path.as_path();
    let a = match surfbench::report::dir::write_recorded(out, result, base, report.history.as_deref()) {
        Ok(a) => a,
        Err(e) => return usage(format!("writing {}: {e}", dir.display())),
    };
    if json {
        super::out(&surfbench::report::json::summary_json(result, &a));
        return a.exit_code() as u8;
    }
    let fails = result.checks.failed();
    let regressions = match &a.regressions {
        Some((b, r)) => format!("; {} regressions and {} improvements against {b}", r.len(), a.improvements.len()),
        None => String::new(),
    };
    outln(format!(
        "{}: {} checks, {} fail ({} as declared){regressions}; report in {} (open {}/index.html)",
        if a.exit_code() == 0 { "PASS" } else { "FAIL" },
        result.checks.len(),
        fails,
        a.expected.failing_as_declared,
        dir.display(),
        dir.display()
    ));
    for g in &a.outcome.unexpected_failures {
        // The group's worst unexpectedly failing summary row: its error and its repro.
        let worst = a
            .summary
            .iter()
            .filter(|x| x.case == g.case && x.label == g.formula && g.method.as_ref().is_none_or(|m| *m == x.method.to_string()))
            .filter(|x| a.expected.fails_unexpectedly(x))
            .max_by(|x, y| x.err_max.total_cmp(&y.err_max));
        match worst {
            Some(x) => outln(format!(
                "FAIL {g}: {} of {} {} checks fail, max error {:.3e}{}",
                x.fail,
                x.n,
                x.metric,
                x.err_max,
                if x.repro.is_empty() { String::new() } else { format!("; reproduce: {}", x.repro) }
            )),
            None => outln(format!("FAIL {g}")),
        }
    }
    for g in &a.outcome.unexpected_passes {
        outln(format!("EXPECTED FAILURE NOW PASSES {g}"));
    }
    for e in &a.outcome.stale {
        eprintln!("warning: expect_fail {} matches no check row of this run; remove or correct it", super::safe(e));
    }
    if let Some((_, regs)) = &a.regressions {
        for r in regs {
            outln(format!("REGRESSION {} {}: {} → {}", r.kind.name(), r.key, r.base, r.new));
        }
    }
    a.exit_code() as u8
}
