//! The runner: cases → work items (one per case surface, one per solver-family section),
//! run in parallel with rayon in a deterministic order, optionally sharded.

use crate::spec::Case;
use crate::rows::check::Check;
use crate::analysis::verdicts::{verdicts, Finding, Verdict};
use crate::checks::rays::Timing;
use crate::checks::solvers::SolverRow;
use crate::checks::formulas::run_surface;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};

/// One unit of work, its outputs, and what the report needs to know of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorkItem {
    /// Position in the unsharded order.
    pub index: usize,
    pub case: String,
    /// The surface name, or `[solvers]` for a solver-family section.
    pub surface: String,
    /// Representations the case built for this surface ("model only what a case requires").
    pub modelled: String,
    /// The case's `expect_fail` entries, `;`-joined.
    pub expect_fail: String,
}

/// A summarized timing row of `timings.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimingRow {
    pub case: String,
    pub formula: String,
    pub method: String,
    pub n: usize,
    pub ns_median: f64,
    pub ns_p10: f64,
    pub ns_p90: f64,
    /// The problem family of the rays (a sweep name, or `random`); absent in old baselines.
    #[serde(default)]
    pub family: String,
}

impl TimingRow {
    pub fn from_samples(t: &Timing) -> TimingRow {
        use statrs::statistics::{Data, OrderStatistics};
        let mut d = Data::new(t.ns.clone());
        TimingRow {
            case: t.case.clone(),
            formula: t.formula.clone(),
            method: format!("{}:{}", t.surface, t.method),
            n: t.ns.len(),
            ns_median: d.median(),
            ns_p10: d.quantile(0.1),
            ns_p90: d.quantile(0.9),
            family: t.family.clone(),
        }
    }
}

/// Everything a run (or a merge of shard runs) produced.
#[derive(Debug, Clone, Default)]
pub struct Report {
    pub items: Vec<WorkItem>,
    pub checks: Vec<Check>,
    pub verdicts: Vec<Verdict>,
    pub findings: Vec<Finding>,
    pub timings: Vec<TimingRow>,
    pub solvers: Vec<SolverRow>,
    pub embree: Vec<crate::rows::embree::EmbreeRow>,
    pub images: Vec<crate::checks::images::Image>,
}

/// Options of `surfbench run`.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub seed: u64,
    /// (K, N): run items with index % N == K − 1.
    pub shard: Option<(usize, usize)>,
    /// Glob on `case/surface` (e.g. `torus/*`, `*/ellipsoid*`).
    pub filter: Option<glob::Pattern>,
}

struct Output {
    item: WorkItem,
    checks: Vec<Check>,
    verdicts: Vec<Verdict>,
    findings: Vec<Finding>,
    timings: Vec<TimingRow>,
    solvers: Vec<SolverRow>,
    embree: Vec<crate::rows::embree::EmbreeRow>,
    images: Vec<crate::checks::images::Image>,
}

impl Output {
    /// An output carrying only check rows (and optionally solver rows).
    fn rows(item: WorkItem, checks: Vec<Check>, solvers: Vec<SolverRow>) -> Output {
        Output {
            item,
            checks,
            verdicts: vec![],
            findings: vec![],
            timings: vec![],
            solvers,
            embree: vec![],
            images: vec![],
        }
    }
}

/// The Embree oracle for one surface (a failed row when built without the `embree` feature).
fn embree_for(
    case: &Case,
    m: &crate::geom::surface::Model,
    seed: u64,
) -> (Vec<Check>, Vec<crate::rows::embree::EmbreeRow>) {
    let Some(spec) = &case.embree else {
        return (vec![], vec![]);
    };
    #[cfg(feature = "embree")]
    {
        crate::checks::embree::run(case, m, spec, seed)
    }
    #[cfg(not(feature = "embree"))]
    {
        let _ = (spec, seed);
        (
            vec![failed_row(
                &case.name,
                &m.name,
                "the case asks for [embree] but surfbench was built without the `embree` feature"
                    .into(),
            )],
            vec![],
        )
    }
}

fn panic_text(e: Box<dyn std::any::Any + Send>) -> String {
    e.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| e.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// The error images of one surface, when the case has an `[image]` section: every ray
/// method of the case (or the surface's defaults) that applies to it.
fn images_for(case: &Case, m: &crate::geom::surface::Model) -> Result<Vec<crate::checks::images::Image>, String> {
    let Some(spec) = &case.image else {
        return Ok(vec![]);
    };
    let names = case
        .rays
        .as_ref()
        .map(|r| r.methods.clone())
        .unwrap_or_default();
    let methods: Vec<crate::intersect::Method> = crate::checks::rays::methods_for(m, &names)
        .into_iter()
        .filter(|x| {
            // Only methods that act on this surface (the first pixel decides nothing: ask
            // the method on a trivial ray whether it applies at all).
            let probe = crate::intersect::Ray {
                origin: nalgebra::Vector3::new(0.0, 0.0, 1e3),
                dir: -nalgebra::Vector3::z(),
                t_min: 0.0,
                t_max: f64::INFINITY,
            };
            let t = m.target();
            !matches!(
                crate::intersect::intersect(t, &probe, x),
                Err(crate::intersect::IntersectError::NotApplicable { .. })
            )
        })
        .collect();
    crate::checks::images::render(&case.name, m, spec, &methods)
}

fn failed_row(case: &str, surface: &str, why: String) -> Check {
    Check {
        case: case.into(),
        surface: surface.into(),
        formula: "run".into(),
        method: "-".into(),
        oracle: "-".into(),
        sample: 0,
        metric: "panic".into(),
        error: f64::INFINITY,
        tolerance: 0.0,
        pass: false,
        value: format!("panic: {why}"),
        reference: String::new(),
        input: String::new(),
    }
}

enum Job<'a> {
    Surface(&'a Case, &'a crate::geom::surface::Model),
    Solvers(&'a Case, &'a crate::spec::SolverSpec),
    Exercises(&'a Case),
}

/// Run the cases. `progress` is called with (done, total, label) as items finish.
pub fn run(
    cases: &[Case],
    opt: &RunOptions,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Report {
    let mut jobs: Vec<(WorkItem, Job)> = vec![];
    for case in cases {
        let expect = case.expect_fail.join(";");
        for m in &case.surfaces {
            let item = WorkItem {
                index: 0,
                case: case.name.clone(),
                surface: m.name.clone(),
                modelled: m.modelled(),
                expect_fail: expect.clone(),
            };
            jobs.push((item, Job::Surface(case, m)));
        }
        if !case.answers.is_empty() {
            let item = WorkItem {
                index: 0,
                case: case.name.clone(),
                surface: "[exercises]".into(),
                modelled: "exercise checker".into(),
                expect_fail: expect.clone(),
            };
            jobs.push((item, Job::Exercises(case)));
        }
        if let Some(spec) = &case.solvers {
            let item = WorkItem {
                index: 0,
                case: case.name.clone(),
                surface: "[solvers]".into(),
                modelled: "solver families".into(),
                expect_fail: expect.clone(),
            };
            jobs.push((item, Job::Solvers(case, spec)));
        }
    }
    for (i, (item, _)) in jobs.iter_mut().enumerate() {
        item.index = i;
    }
    let jobs: Vec<(WorkItem, Job)> = jobs
        .into_iter()
        .filter(|(it, _)| opt.shard.is_none_or(|(k, n)| it.index % n == k - 1))
        .filter(|(it, _)| {
            opt.filter
                .as_ref()
                .is_none_or(|p| p.matches(&format!("{}/{}", it.case, it.surface)))
        })
        .collect();
    let total = jobs.len();
    let done = AtomicUsize::new(0);
    let outs: Vec<Output> = jobs
        .into_par_iter()
        .map(|(item, job)| {
            let out = match job {
                Job::Surface(case, m) => {
                    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        let (mut checks, times) = run_surface(case, m, opt.seed);
                        let (ec, er) = embree_for(case, m, opt.seed);
                        checks.extend(ec);
                        let images = match images_for(case, m) {
                            Ok(im) => im,
                            Err(why) => {
                                checks.push(failed_row(
                                    &case.name,
                                    &m.name,
                                    format!("image: {why}"),
                                ));
                                vec![]
                            }
                        };
                        (checks, times, er, images)
                    }));
                    let (checks, times, embree, images) = match r {
                        Ok(x) => x,
                        Err(e) => (
                            vec![failed_row(&case.name, &m.name, panic_text(e))],
                            vec![],
                            vec![],
                            vec![],
                        ),
                    };
                    let (v, f) = verdicts(&checks, &[(case.name.clone(), m.clone())]);
                    Output {
                        item,
                        checks,
                        verdicts: v,
                        findings: f,
                        timings: times.iter().map(TimingRow::from_samples).collect(),
                        solvers: vec![],
                        embree,
                        images,
                    }
                }
                Job::Exercises(case) => {
                    let r =
                        std::panic::catch_unwind(|| crate::exercise::answer_checks(case, opt.seed));
                    let checks = r.unwrap_or_else(|e| {
                        vec![failed_row(&case.name, "[exercises]", panic_text(e))]
                    });
                    Output::rows(item, checks, vec![])
                }
                Job::Solvers(case, spec) => {
                    let fams: Vec<&str> = spec.families.iter().map(String::as_str).collect();
                    let r = std::panic::catch_unwind(|| {
                        let seed = opt.seed ^ case.seed;
                        let checks: Vec<Check> = spec
                            .sweeps
                            .iter()
                            .flat_map(|sw| crate::checks::clusters::checks(case, sw, seed))
                            .collect();
                        (crate::checks::solvers::table(&fams, spec.count, seed), checks)
                    });
                    let (solvers, checks) = match r {
                        Ok(x) => x,
                        Err(e) => (
                            vec![],
                            vec![failed_row(&case.name, "[solvers]", panic_text(e))],
                        ),
                    };
                    Output::rows(item, checks, solvers)
                }
            };
            let n = done.fetch_add(1, Ordering::SeqCst) + 1;
            progress(n, total, &format!("{}/{}", out.item.case, out.item.surface));
            out
        })
        .collect();
    let mut rep = Report::default();
    for o in outs {
        rep.items.push(o.item);
        rep.checks.extend(o.checks);
        rep.verdicts.extend(o.verdicts);
        rep.findings.extend(o.findings);
        rep.timings.extend(o.timings);
        rep.solvers.extend(o.solvers);
        rep.embree.extend(o.embree);
        rep.images.extend(o.images);
    }
    rep
}
