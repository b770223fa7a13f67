//! What the history holds, read back: runs and series of one quantity across runs.

/// One recorded run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    /// Its id in the database.
    pub id: i64,
    /// The commit it ran at.
    pub commit: String,
    /// The branch.
    pub branch: String,
    /// The start, RFC 3339 UTC.
    pub date: String,
    /// The machine.
    pub host: String,
    /// The seed.
    pub seed: u64,
    /// Worker threads.
    pub threads: usize,
    /// Wall time of the run, s.
    pub run_seconds: f64,
    /// surfbench's version.
    pub version: String,
    /// `K/N` for one shard of a run.
    pub shard: Option<String>,
    /// Check rows.
    pub checks: usize,
    /// Failing check rows.
    pub failed: usize,
    /// Failing groups not declared (plus declared ones that passed).
    pub unexpected: usize,
    /// The run's exit status.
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
    /// What the series measures.
    pub kind: SeriesKind,
    /// Which row it follows.
    pub key: crate::rows::SeriesKey,
    /// (run id, commit, value); for errors also the failing-row count.
    pub points: Vec<(i64, String, f64, usize)>,
}
