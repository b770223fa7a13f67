//! `surfbench hunt`: search each work item's worst ray, shrink failures, write hunt.csv,
//! hunt.md, hunt.toml and plots/ into --out.

use super::{outln, usage};
use std::path::PathBuf;

pub struct HuntArgs {
    pub paths: Vec<PathBuf>,
    pub out: PathBuf,
    pub seed: u64,
    pub budget: usize,
    pub filter: Option<String>,
    pub threads: Option<i64>,
    pub plugin_timeout: f64,
    pub json: bool,
    pub quiet: bool,
}

/// Most evaluations per work item `--budget` accepts.
pub const MAX_BUDGET: usize = 10_000_000;

pub fn hunt(a: HuntArgs) -> u8 {
    if a.budget == 0 || a.budget > MAX_BUDGET {
        return usage(format!("--budget {}: accepted is 1 to {MAX_BUDGET} evaluations per work item", a.budget));
    }
    if !(a.plugin_timeout.is_finite() && a.plugin_timeout > 0.0 && a.plugin_timeout <= 86400.0) {
        return usage(format!("--plugin-timeout {}: accepted is a number of seconds above 0, at most 86400", a.plugin_timeout));
    }
    if let Some(n) = a.threads.filter(|n| *n < 1 || *n > super::run::MAX_THREADS) {
        return usage(format!("--threads {n}: accepted is 1 to {}", super::run::MAX_THREADS));
    }
    let filter = match a.filter.as_deref().map(glob::Pattern::new).transpose() {
        Ok(f) => f,
        Err(e) => return usage(format!("--filter: {e}")),
    };
    let cases = match super::load_cases(&a.paths, "nothing was hunted and nothing was written") {
        Ok(c) => c,
        Err(code) => return code,
    };
    let n = surfbench::hunt::items(&cases, filter.as_ref()).len() + surfbench::hunt::poly::items(&cases, filter.as_ref()).len();
    if n == 0 {
        let why = if filter.is_some() {
            "--filter matches no surface with [rays] and an implicit form, and no [solvers] family"
        } else {
            "no case has [rays] on a surface with an implicit form, or a [solvers] family"
        };
        return usage(format!("nothing to hunt: {why} (work items are `case/surface` and `case/family`)"));
    }
    let files: Vec<PathBuf> = cases.iter().map(|c| c.file.clone()).collect();
    let dir = match surfbench::report::OutDir::claim_kind(&a.out, &files, surfbench::report::FolderKind::Hunt) {
        Ok(d) => d,
        Err(e) => return usage(e),
    };
    if let Some(n) = a.threads {
        if rayon::ThreadPoolBuilder::new().num_threads(n as usize).build_global().is_err() {
            dir.abandon(None);
            return usage("could not start the worker threads");
        }
    }
    let opt = surfbench::hunt::HuntOptions { seed: a.seed, budget: a.budget, filter, plugin_timeout: a.plugin_timeout };
    let bar = super::Progress::new(a.quiet);
    let progress = |done: usize, total: usize, label: &str| bar.report(done, total, label);
    let t0 = std::time::Instant::now();
    let rows = surfbench::hunt::run(&cases, &opt, &progress);
    bar.finish();
    let secs = t0.elapsed().as_secs_f64();
    let write = || -> Result<(), String> {
        let tmp = dir.temp()?;
        surfbench::report::hunt::write(&tmp, &a.out, &cases, &rows).map_err(|e| format!("{}: {e}", tmp.display()))?;
        dir.replace(&tmp)
    };
    if let Err(e) = write() {
        dir.abandon(dir.temp().ok().as_deref());
        return usage(format!("writing {}: {e}", a.out.display()));
    }
    let verdict = surfbench::report::hunt::verdict;
    let fails = rows.iter().filter(|r| verdict(r) == "fail").count();
    let evals: usize = rows.iter().map(|r| r.evals + r.shrink_evals).sum();
    if a.json {
        let v: Vec<serde_json::Value> = rows
            .iter()
            .map(|r| {
                serde_json::json!({
                    "case": r.case, "surface": r.surface, "method": r.method, "evals": r.evals,
                    "verdict": surfbench::report::hunt::verdict(r),
                    "ratio": r.score.map(|s| if s.ratio.is_finite() { serde_json::json!(s.ratio) } else { serde_json::json!("inf") }),
                    "metric": r.score.map(|s| surfbench::spec::names::Named::name(s.metric)),
                    "input": surfbench::report::hunt::input_text(r),
                    "evals_per_s": r.evals_per_s,
                    "note": r.note,
                })
            })
            .collect();
        outln(serde_json::to_string_pretty(&serde_json::json!({ "fails": fails, "items": v, "seconds": secs })).unwrap_or_default());
    } else {
        for r in rows.iter().filter(|r| verdict(r) == "fail") {
            let ratio = r.score.map_or("—".to_string(), |s| if s.ratio.is_finite() { format!("{:.3e}", s.ratio) } else { "inf".into() });
            let what = if r.note.is_empty() { surfbench::report::hunt::input_text(r) } else { r.note.clone() };
            outln(format!("FAIL {}/{}/{}: ratio {ratio} after {} evaluations: {what}", r.case, r.surface, r.method, r.evals));
        }
        outln(format!(
            "{}: {fails} of {} work items fail; {evals} evaluations in {secs:.1} s ({:.0} per second); {}/hunt.md, hunt.csv{}",
            if fails > 0 { "FAIL" } else { "PASS" },
            rows.len(),
            evals as f64 / secs.max(1e-9),
            a.out.display(),
            if fails > 0 { ", and the repro case hunt.toml (`surfbench run` on it reproduces each failure)" } else { "" }
        ));
    }
    u8::from(fails > 0)
}
