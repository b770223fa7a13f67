//! Every integration test of the `surfbench` package, in one binary (one link instead of
//! eighteen). Each module is one former test file; `common` holds the shared helpers.

mod common;

mod architecture;
mod cli;
mod docs;
mod edges;
mod exercise_cli;
mod extremes;
mod faults;
mod grade;
mod history;
mod hunt;
mod loader_fuzz;
mod plugins;
mod properties;
mod reliability;
mod report;
mod serve;
mod solve_cli;
mod solver_bounds;
mod solver_certificate;
mod streaming;
