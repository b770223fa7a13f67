//! surfbench: a numerical verification and benchmarking harness for the formulas of the
//! lecture "Surfaces I — The General Theory" (implicit, parametric, deformed and
//! procedural surfaces; their normals, intersections and curvatures).
//!
//! # Use from Rust
//!
//! Load case files, run them, read the rows, write the report:
//!
//! ```no_run
//! # fn main() -> Result<(), surfbench::Error> {
//! let cases = surfbench::load_cases(&["cases/lecture/sphere.toml"])?;
//! let results = surfbench::run(&cases, &surfbench::RunOptions::default());
//! let analysis = surfbench::Analysis::of(&results);
//! for row in analysis.summary.iter().filter(|r| r.fail > 0) {
//!     println!("{} {} {}: {} of {} fail", row.case, row.label, row.method, row.fail, row.n);
//! }
//! let written = surfbench::write_report("reports/mine".as_ref(), &results, None)?;
//! std::process::exit(written.exit_code());
//! # }
//! ```
//!
//! # Your own solver or intersector
//!
//! Implement [`solver::Solver`] or [`intersect::external::Intersector`] and register it
//! before loading the cases ([`solver::register`], [`intersect::external::register`]): it
//! then runs in every case's solver families, cluster sweeps and ray methods, against the
//! same certified references (`examples/own_solver.rs`). C, C++ or any language with a C
//! ABI goes through `[[plugin]]` instead (`plugins/surfbench_plugin.h`).
//!
//! # Crates and layers
//!
//! This facade re-exports the harness. The workspace has three library crates below the
//! CLI, and folders depend only downward (a test checks it):
//!
//! - `surfbench-core` (`crates/core`, no I/O): [`numeric`] → [`geom`] → [`solver`] →
//!   [`intersect`], and the [`tolerance`] table;
//! - `surfbench-exercise` (`crates/exercise`): the exercise checker, on the geometry and the
//!   tolerance table only;
//! - `surfbench-harness` (`crates/harness`): [`plugin`] → [`spec`] → [`inputs`] → [`rows`] →
//!   [`checks`] → [`run`] → [`analysis`] → `history` → [`report`].

pub use surfbench_harness::*;
