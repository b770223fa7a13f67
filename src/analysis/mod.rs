//! Tables derived from the rows: verdicts, sweeps, Pareto fronts, the FD step, comparison.

pub mod compare;
pub mod fd_step;
pub mod pareto;
pub mod sweeps;
pub mod verdicts;
