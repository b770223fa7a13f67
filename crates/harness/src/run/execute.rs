//! Executing work items: in parallel (rayon), each in `catch_unwind` (a panic becomes one
//! failed row naming it), gathered back in the plan's order. With a spool folder each item
//! writes its check rows to its own part file as it makes them (memory stays flat in the
//! number of rays); only the digests come back ([`crate::rows::CheckTable`]).

use super::output::Output;
use crate::checks::ctx::Select;
use crate::checks::CheckCtx;
use crate::rows::{Label, PluginOutput, Results, Subject, TimingRow, WorkItem};
use crate::run::plan::Job;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

fn panic_text(e: Box<dyn std::any::Any + Send>) -> String {
    e.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| e.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// The position of a job among its case's work items (the order of [`crate::run::plan::all`]).
fn local_index(job: &Job) -> usize {
    match job {
        Job::Surface(c, s) => c.surfaces.iter().position(|x| std::ptr::eq(x, *s)).unwrap_or(0),
        Job::Exercises(c) => c.surfaces.len(),
        Job::Solvers(c, _) => c.surfaces.len() + usize::from(!c.answers.is_empty()),
    }
}

fn case_of<'a>(job: &Job<'a>) -> &'a crate::spec::Case {
    match job {
        Job::Surface(c, _) | Job::Exercises(c) | Job::Solvers(c, _) => c,
    }
}

/// The spool part of work item `item` in the spool folder.
fn part(spool: &Path, item: &WorkItem) -> PathBuf {
    spool.join(format!("{}.csv", item.index))
}

/// A context for `item`'s rows: in memory, or writing to its spool part.
fn context<'a>(case: &'a crate::spec::Case, subject: Subject, seed: u64, spool: Option<&Path>, item: &WorkItem) -> CheckCtx<'a> {
    let ctx = CheckCtx::new(case, subject, seed);
    match spool {
        Some(dir) => ctx.spool_to(&part(dir, item)),
        None => ctx,
    }
}

/// The plugin methods a surface of a case runs (`plugin:NAME`, `implicit/plugin:NAME`, …).
fn plugin_methods(case: &crate::spec::Case, s: &crate::spec::CaseSurface) -> Vec<String> {
    let Some(r) = &case.rays else { return vec![] };
    crate::checks::rays::methods_for(&s.model, &r.methods, &case.plugin_names)
        .into_iter()
        .filter(|m| m.plugin().is_some())
        .map(|m| m.name())
        .collect()
}

/// What a plugin printed, as rows of `plugins.csv`.
fn said_rows(item: &WorkItem, method: &str, said: &crate::run::worker::Said) -> Vec<PluginOutput> {
    [("stdout", &said.stdout), ("stderr", &said.stderr)]
        .into_iter()
        .filter(|(_, c)| c.bytes > 0)
        .map(|(stream, c)| PluginOutput {
            case: item.case.clone(),
            item: item.label(),
            method: method.to_string(),
            stream: stream.into(),
            bytes: c.bytes,
            text: c.text(),
        })
        .collect()
}

/// Run a job of a case with plugins so that plugin code never runs in this process: a
/// surface's built-in checks here, each of its plugin methods in a worker of its own; a
/// `[solvers]` item in one worker, rerun here without the plugin solvers if that worker
/// fails. A worker that crashes, hangs or exits costs only the plugin method(s) it ran:
/// each gets a failed row saying what happened.
fn isolated(item: &WorkItem, job: Job, seed: u64, timeout: std::time::Duration, spool: Option<&Path>) -> Output {
    let case = case_of(&job);
    let Some(exe) = crate::plugin::worker().filter(|_| !case.plugins.is_empty()) else {
        return one(item, job, seed, spool, &Select::All);
    };
    let k = local_index(&job);
    match job {
        Job::Surface(c, s) => {
            let methods = plugin_methods(c, s);
            let mut out = one(item, job, seed, spool, &Select::BuiltIn);
            for m in methods {
                let (r, said) = crate::run::worker::call(exe, &case.file, k, seed, timeout, Some(&m));
                out.plugin_output.extend(said_rows(item, &m, &said));
                match r {
                    Ok((rows, o)) => {
                        rows.into_iter().for_each(|c| out.checks.push(c));
                        out.timings.extend(o.timings);
                    }
                    Err(why) => {
                        let mut ctx = CheckCtx::new(case, item.subject(), seed);
                        let label = crate::intersect::Method::parse(&m).map_or(Label::Run, |x| Label::Formula(x.formula()));
                        ctx.method_failed(label, &m, why);
                        ctx.rows().all().unwrap_or_default().iter().for_each(|c| out.checks.push(c.clone()));
                    }
                }
            }
            out.checks.finish();
            out
        }
        Job::Solvers(..) => {
            let (r, said) = crate::run::worker::call(exe, &case.file, k, seed, timeout, None);
            let mut ctx = context(case, item.subject(), seed, spool, item);
            let logs = said_rows(item, "", &said);
            match r {
                Ok((rows, mut o)) => {
                    ctx.extend(rows);
                    o.checks = ctx.rows();
                    o.plugin_output = logs;
                    o
                }
                Err(why) => {
                    drop(ctx);
                    let mut o = one(item, job, seed, spool, &Select::BuiltIn);
                    let mut ctx = CheckCtx::new(case, item.subject(), seed);
                    for p in &case.plugin_names {
                        ctx.method_failed(
                            Label::Run,
                            &format!("plugin:{p}"),
                            format!("{why}; the built-in solvers were rerun without the plugins"),
                        );
                    }
                    ctx.rows().all().unwrap_or_default().iter().for_each(|c| o.checks.push(c.clone()));
                    o.checks.finish();
                    o.plugin_output = logs;
                    o
                }
            }
        }
        Job::Exercises(_) => one(item, job, seed, spool, &Select::All),
    }
}

/// Run one job; a panic anywhere in it leaves one failed row for the item. With `spool`, the
/// rows go to the item's part file there.
/// `select` says which intersection methods (and solvers) run.
pub fn one(item: &WorkItem, job: Job, seed: u64, spool: Option<&Path>, select: &Select) -> Output {
    let (case, subject) = match &job {
        Job::Surface(c, s) => (*c, Subject::Surface(s.name.clone())),
        Job::Exercises(c) => (*c, Subject::Exercises),
        Job::Solvers(c, _) => (*c, Subject::Solvers),
    };
    debug_assert_eq!(item.case, case.name);
    let k = local_index(&job);
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut ctx = context(case, subject.clone(), seed, spool, item);
        ctx.select = select.clone();
        let mut out = Output::default();
        match job {
            Job::Surface(case, s) => {
                let o = crate::checks::surface::surface_checks(&mut ctx, case, s);
                crate::hunt::in_run::hunt_rows(&mut ctx, case, k);
                out.timings = o.timings.iter().map(TimingRow::from_samples).collect();
                out.embree = o.embree;
                out.images = o.images;
            }
            Job::Exercises(case) => crate::checks::answers::answer_checks(&mut ctx, &case.answers),
            Job::Solvers(_, spec) => {
                for &sw in &spec.sweeps {
                    crate::checks::clusters::cluster_checks(&mut ctx, sw);
                }
                let plugins: &[String] = if *select == Select::BuiltIn { &[] } else { &case.plugin_names };
                let (rows, used) = crate::checks::solvers::table(&spec.families, spec.count, ctx.seed, &crate::solver::for_case(plugins));
                out.solvers = rows;
                for (f, t) in used {
                    ctx.count_reference(crate::rows::env::SourceKind::SolverFamily, f.to_string(), &t);
                }
                for r in out.solvers.iter_mut() {
                    r.case = case.name.clone();
                }
                crate::checks::solvers::plugin_rows(&mut ctx, &out.solvers);
                crate::hunt::in_run::poly_rows(&mut ctx, case);
            }
        }
        out.reference = ctx.take_reference();
        out.checks = ctx.rows();
        out
    }));
    // The panicking context is dropped by now: a new one empties the item's part.
    r.unwrap_or_else(|e| {
        let mut ctx = context(case, subject, seed, spool, item);
        ctx.failed(panic_text(e));
        Output { checks: ctx.rows(), ..Output::default() }
    })
}

/// Run the jobs in parallel; results in job order (check rows spooled to `spool` when given).
pub fn execute(
    jobs: Vec<(WorkItem, Job)>,
    seed: u64,
    timeout: std::time::Duration,
    spool: Option<&Path>,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Results {
    let total = jobs.len();
    let done = AtomicUsize::new(0);
    let outs: Vec<(WorkItem, Output)> = jobs
        .into_par_iter()
        .map(|(item, job)| {
            let out = isolated(&item, job, seed, timeout, spool);
            let n = done.fetch_add(1, Ordering::SeqCst) + 1;
            progress(n, total, &item.label());
            (item, out)
        })
        .collect();
    let mut r = Results::default();
    for (item, o) in outs {
        r.items.push(item);
        r.checks.append(o.checks);
        r.timings.extend(o.timings);
        r.solvers.extend(o.solvers);
        r.embree.extend(o.embree);
        r.images.extend(o.images);
        r.plugin_output.extend(o.plugin_output);
        r.reference.extend(o.reference);
    }
    r
}
