//! The history schema and its migrations. `PRAGMA user_version` holds the version; each
//! migration takes the database from version i to i + 1, inside the opening transaction.

/// `PRAGMA application_id` of a surfbench history database ("SBH1"), set by migration 3:
/// a file with another application id is another program's and is never written.
pub const APPLICATION_ID: i64 = 0x5342_4831;

/// The migrations, in order: `MIGRATIONS[i]` takes version i to i + 1.
pub const MIGRATIONS: [&str; 4] = [
    // 1: runs, their summary rows and timing rows.
    "CREATE TABLE runs (
        id INTEGER PRIMARY KEY,
        commit_id TEXT NOT NULL, branch TEXT NOT NULL, date TEXT NOT NULL, host TEXT NOT NULL,
        seed INTEGER NOT NULL, threads INTEGER NOT NULL, run_seconds REAL NOT NULL,
        version TEXT NOT NULL, shard TEXT,
        checks INTEGER NOT NULL, failed INTEGER NOT NULL, unexpected INTEGER NOT NULL
     );
     CREATE TABLE summary (
        run INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
        case_name TEXT NOT NULL, formula TEXT NOT NULL, method TEXT NOT NULL, oracle TEXT NOT NULL,
        metric TEXT NOT NULL, n INTEGER NOT NULL, fail INTEGER NOT NULL,
        err_max REAL, err_p99 REAL, err_median REAL
     );
     CREATE TABLE timings (
        run INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
        case_name TEXT NOT NULL, formula TEXT NOT NULL, surface TEXT NOT NULL, method TEXT NOT NULL,
        family TEXT NOT NULL, n INTEGER NOT NULL, ns_median REAL, ns_p10 REAL, ns_p90 REAL
     );",
    // 2: indexes for the series queries, and the run's exit status.
    "CREATE INDEX summary_key ON summary (case_name, formula, method, oracle, metric, run);
     CREATE INDEX timings_key ON timings (case_name, surface, method, family, run);
     ALTER TABLE runs ADD COLUMN exit_code INTEGER NOT NULL DEFAULT 0;",
    // 3: each run's unique id (`run.json`'s `env.run_id`), so one report is recorded once;
    // the application id that marks the file as surfbench's.
    "ALTER TABLE runs ADD COLUMN run_uid TEXT;
     CREATE UNIQUE INDEX runs_uid ON runs (run_uid);
     PRAGMA application_id = 1396852785;",
    // 4: the hash of each run's case files, so a step where they changed is said so, not
    // blamed on a commit.
    "ALTER TABLE runs ADD COLUMN cases_hash TEXT;",
];

/// The version this build writes.
pub const VERSION: i64 = MIGRATIONS.len() as i64;
