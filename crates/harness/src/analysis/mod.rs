//! Tables derived from the rows of a run: the summary, the lecture verdicts and findings,
//! sweeps and breakdown points, Pareto tables and the recommendation, the FD-step U-curve,
//! and the comparison with a baseline. [`Analysis::of`] computes them once for every output.

pub mod classes;
pub mod compare;
pub mod expected;
pub mod fd_step;
pub mod hunted;
pub mod pareto;
pub mod solver_floor;
pub mod summary;
pub mod sweeps;
pub mod targets;
pub mod verdicts;

use crate::rows::summary::SummaryRow;
use crate::rows::verdict::{Finding, Verdict};
use crate::rows::Results;

/// Everything derived from a run's rows, computed once per report.
pub struct Analysis {
    /// The rows of `summary.csv`.
    pub summary: Vec<SummaryRow>,
    /// The lecture verdicts (`lecture.csv`).
    pub verdicts: Vec<Verdict>,
    /// The printed formulas that fail (`findings.csv`).
    pub findings: Vec<Finding>,
    /// The sweep points (`sweeps.csv`).
    pub sweeps: Vec<sweeps::SweepPoint>,
    /// The breakdown points of each sweep.
    pub breakdowns: Vec<sweeps::Breakdown>,
    /// The ray methods' speed–accuracy table (`pareto.csv`).
    pub pareto: Vec<pareto::ParetoRow>,
    /// Rays and failures per ray class and method.
    pub classes: Vec<classes::ClassRow>,
    /// The finite-difference step curves.
    pub fd: Vec<fd_step::FdPoint>,
    /// The worst ray of each in-run hunt (`[hunt] budget`).
    pub hunted: Vec<hunted::Hunted>,
    /// The optimum step of each curve.
    pub fd_optima: Vec<fd_step::FdOptimum>,
    /// The rows against the declared expectations.
    pub outcome: crate::run::Outcome,
    /// The failing rows against the declared expectations.
    pub expected: expected::Expected,
    /// The general-degree solvers against the floor target.
    pub general_floor: solver_floor::GeneralFloor,
    /// The performance and accuracy targets, measured in this run.
    pub targets: targets::Measured,
    /// The comparison with a baseline, when one was given: (baseline directory, regressions).
    pub regressions: Option<(String, Vec<compare::Change>)>,
    /// The improvements against the baseline (none without one).
    pub improvements: Vec<compare::Change>,
}

impl Analysis {
    /// Everything derived from `r`, compared with a baseline when one is given.
    pub fn of(r: &Results) -> Analysis {
        Analysis::with_baseline(r, None)
    }

    pub(crate) fn with_baseline(r: &Results, base: Option<&compare::Comparison>) -> Analysis {
        // Sweep and finite-difference rows are kept whole (`rows::table::kept`).
        let sweeps = sweeps::points(r.checks.kept());
        let fd = fd_step::points(r.checks.kept());
        let (verdicts, findings) = verdicts::verdicts(&r.checks, &r.items);
        let summary = summary::summary(&r.checks, r);
        let changes = base.map(|c| (c.baseline.dir.clone(), compare::compare(&c.baseline, &summary, &r.timings, c.factors)));
        let improvements = changes.as_ref().map(|(_, c)| c.improvements.clone()).unwrap_or_default();
        let regressions = changes.map(|(dir, c)| (dir, c.regressions));
        Analysis {
            summary,
            regressions,
            improvements,
            verdicts,
            findings,
            breakdowns: sweeps::breakdowns(&sweeps),
            pareto: pareto::tables(&r.checks, &r.timings),
            classes: classes::rows(&r.checks),
            fd_optima: fd_step::optima(&fd),
            hunted: hunted::hunted(r.checks.kept(), &r.expectations),
            sweeps,
            fd,
            outcome: crate::run::outcome(r),
            expected: expected::Expected::of(r),
            general_floor: solver_floor::general_at_floor(&r.solvers),
            targets: targets::measure(&r.embree, &r.solvers),
        }
    }

    /// 0 when every check passes or fails as declared and nothing regressed, 1 otherwise.
    pub fn exit_code(&self) -> i32 {
        let regressed = self.regressions.as_ref().is_some_and(|(_, r)| !r.is_empty());
        self.outcome.exit_code().max(regressed as i32)
    }
}
