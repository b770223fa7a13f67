//! What the history holds, read back: runs and series of one quantity across runs.

/// One recorded run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    pub id: i64,
    pub commit: String,
    pub branch: String,
    pub date: String,
    pub host: String,
    pub seed: u64,
    pub threads: usize,
    pub run_seconds: f64,
    pub version: String,
    pub shard: Option<String>,
    pub checks: usize,
    pub failed: usize,
    /// Failing groups not declared (plus declared ones that passed).
    pub unexpected: usize,
    pub exit_code: i32,
}

/// What a series measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesKind {
    /// A summary row's max error, keyed `case | formula | method | oracle | metric`.
    Error,
    /// A timing row's median ns, keyed `case | formula | surface | method | family`.
    Time,
}

/// One quantity across the runs that have it, oldest first.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub kind: SeriesKind,
    pub key: crate::rows::SeriesKey,
    /// (run id, commit, value); for errors also the failing-row count.
    pub points: Vec<(i64, String, f64, usize)>,
}
