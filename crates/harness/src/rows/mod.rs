//! The data contract: the rows of the report's CSV files, which `merge` reads back.
//! [`Results`] is everything one run (or a merge of shard runs) produced.

pub mod check;
pub mod embree;
pub mod env;
pub mod fields;
pub mod image;
pub mod key;
pub mod metric;
pub mod missing;
pub mod solver;
pub mod summary;
pub mod table;
pub mod text;
pub mod timing;
pub mod verdict;
pub mod work;

pub use check::{Check, CHECK_COLUMNS};
pub use fields::{Input, Label, MethodId, Oracle, Subject, Tag, Value};
pub use key::{GroupKey, SeriesKey, TimingKey};
pub use metric::{Metric, Pass};
pub use table::CheckTable;
pub use timing::{RayFamily, Timing, TimingRow};
pub use work::{WorkItem, WorkKind};

use crate::spec::Expectation;

/// Everything a run (or a merge of shard runs) produced: the raw rows, before analysis.
#[derive(Debug, Default)]
pub struct Results {
    /// Where and how the run happened.
    pub env: env::Environment,
    /// The work items run.
    pub items: Vec<WorkItem>,
    /// SHA-256 of the cases run (names and file contents): shards of one run share it.
    pub cases_hash: String,
    /// (K, N) when this is one shard of a run.
    pub shard: Option<(usize, usize)>,
    /// Work items of the whole (unsharded) run.
    pub items_total: usize,
    /// The cases run: name and file (for the repro commands).
    pub cases: Vec<CaseRef>,
    /// The declared expected failures of the cases run.
    pub expectations: Vec<Expectation>,
    /// The check rows: group digests, the rows kept whole, and the rows (memory or spool).
    pub checks: CheckTable,
    /// The intersection timings.
    pub timings: Vec<TimingRow>,
    /// The root-solver rows.
    pub solvers: Vec<solver::SolverRow>,
    /// The Embree oracle's rows.
    pub embree: Vec<embree::EmbreeRow>,
    /// The error images.
    pub images: Vec<image::Image>,
    /// What plugins printed to stdout and stderr (`plugins.csv`).
    pub plugin_output: Vec<PluginOutput>,
    /// The items' reference counts per input family, until [`crate::run::run`] moves them
    /// into `env.reference.by_source`.
    pub reference: Vec<env::SourceUse>,
}

/// What a plugin printed during one work item: the first bytes of its stdout or stderr
/// (a row of `plugins.csv`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PluginOutput {
    /// The case.
    pub case: String,
    /// The work item (`case/surface`, `case/solvers`).
    pub item: String,
    /// The plugin method that ran (empty: every plugin of a `[solvers]` item).
    pub method: String,
    /// `stdout` or `stderr`.
    pub stream: String,
    /// Bytes written in all.
    pub bytes: u64,
    /// The first 4 KiB, as text.
    pub text: String,
}

/// The columns of `plugins.csv`.
pub const PLUGIN_OUTPUT_COLUMNS: [&str; 6] = ["case", "item", "method", "stream", "bytes", "text"];

/// A case of a run, by name and file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CaseRef {
    /// The case's name.
    pub name: String,
    /// Its file.
    pub file: String,
}
