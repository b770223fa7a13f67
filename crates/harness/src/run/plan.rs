//! The plan of a run: cases → work items (one per case surface, one per `[[answer]]` list,
//! one per `[solvers]` section), numbered in the unsharded order, then sharded and filtered.

use crate::rows::{Subject, WorkItem, WorkKind};
use crate::spec::{Case, CaseSurface, SolverSpec};

/// What a work item runs.
pub enum Job<'a> {
    /// One surface of a case.
    Surface(&'a Case, &'a CaseSurface),
    /// A case's `[[answer]]` exercises.
    Exercises(&'a Case),
    /// A case's `[solvers]` section.
    Solvers(&'a Case, &'a SolverSpec),
}

/// Options of `surfbench run`.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// The run's seed (each item's is derived from it).
    pub seed: u64,
    /// (K, N): run items with index % N == K − 1.
    pub shard: Option<(usize, usize)>,
    /// Glob on `case/surface` (e.g. `torus/*`, `*/ellipsoid*`).
    pub filter: Option<glob::Pattern>,
    /// Seconds a work item with plugins may take in its worker (None: 60).
    pub plugin_timeout: Option<f64>,
    /// A folder for the check rows of each work item as they are made (None: memory). The
    /// report concatenates them into `checks.csv`; `surfbench run` puts it in the new report.
    pub spool: Option<std::path::PathBuf>,
}

impl RunOptions {
    /// The plugin timeout per work item (default 60 s).
    pub fn plugin_timeout(&self) -> std::time::Duration {
        std::time::Duration::from_secs_f64(self.plugin_timeout.unwrap_or(60.0))
    }
}

/// Every work item of the cases, in order.
pub fn all(cases: &[Case]) -> Vec<(WorkItem, Job<'_>)> {
    let mut jobs = vec![];
    let mut add = |case: &Case, kind: WorkKind, job| {
        let index = jobs.len();
        jobs.push((WorkItem { index, case: case.name.clone(), kind }, job));
    };
    for case in cases {
        for s in &case.surfaces {
            let kind = WorkKind::Surface { subject: Subject::Surface(s.name.clone()), modelled: s.model.modelled() };
            add(case, kind, Job::Surface(case, s));
        }
        if !case.answers.is_empty() {
            add(case, WorkKind::Exercises, Job::Exercises(case));
        }
        if let Some(spec) = &case.solvers {
            add(case, WorkKind::Solvers, Job::Solvers(case, spec));
        }
    }
    jobs
}

/// The items this run executes: its shard, matching its filter.
pub fn select<'a>(jobs: Vec<(WorkItem, Job<'a>)>, opt: &RunOptions) -> Vec<(WorkItem, Job<'a>)> {
    jobs.into_iter()
        .filter(|(it, _)| opt.shard.is_none_or(|(k, n)| it.index % n == k - 1))
        .filter(|(it, _)| opt.filter.as_ref().is_none_or(|p| p.matches(&it.label())))
        .collect()
}
