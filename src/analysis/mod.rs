//! Tables derived from the rows of a run: the summary, the lecture verdicts and findings,
//! sweeps and breakdown points, Pareto tables and the recommendation, the FD-step U-curve,
//! and the comparison with a baseline. [`Analysis::of`] computes them once for every output.

pub mod compare;
pub mod fd_step;
pub mod pareto;
pub mod summary;
pub mod sweeps;
pub mod verdicts;

use crate::rows::summary::SummaryRow;
use crate::rows::verdict::{Finding, Verdict};
use crate::rows::Results;

/// Everything derived from a run's rows, computed once per report.
pub struct Analysis {
    pub summary: Vec<SummaryRow>,
    pub verdicts: Vec<Verdict>,
    pub findings: Vec<Finding>,
    pub sweeps: Vec<sweeps::SweepPoint>,
    pub breakdowns: Vec<sweeps::Breakdown>,
    pub pareto: Vec<pareto::ParetoRow>,
    pub fd: Vec<fd_step::FdPoint>,
    pub fd_optima: Vec<fd_step::FdOptimum>,
    pub outcome: crate::run::Outcome,
}

impl Analysis {
    pub fn of(r: &Results) -> Analysis {
        let sweeps = sweeps::points(&r.checks);
        let fd = fd_step::points(&r.checks);
        let (verdicts, findings) = verdicts::verdicts(&r.checks, &r.items);
        Analysis {
            summary: summary::summary(&r.checks),
            verdicts,
            findings,
            breakdowns: sweeps::breakdowns(&sweeps),
            pareto: pareto::tables(&r.checks, &r.timings),
            fd_optima: fd_step::optima(&fd),
            sweeps,
            fd,
            outcome: crate::run::outcome(r),
        }
    }
}
