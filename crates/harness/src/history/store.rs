//! The SQLite store: open (and migrate), record a run in one transaction, list and read.

use super::schema::{APPLICATION_ID, MIGRATIONS, VERSION};
use super::series::{RunInfo, Series, SeriesKind};
use crate::analysis::Analysis;
use crate::geom::formula::Formula;
use crate::rows::{GroupKey, MethodId, Metric, Oracle, Results, SeriesKey, TimingKey};
use rusqlite::{params, Connection, OptionalExtension};
use std::path::Path;

/// The history database.
pub struct Store {
    conn: Connection,
    /// The schema version of the file (older ones are read, never written, by
    /// [`Store::open_existing`]).
    version: i64,
    /// The file, for the errors that name it.
    path: std::path::PathBuf,
}

/// How long a writer waits for another's lock (a concurrent run recording).
const BUSY: std::time::Duration = std::time::Duration::from_secs(30);

fn db_err(path: &Path) -> impl Fn(rusqlite::Error) -> String + '_ {
    move |e| format!("{}: {e}", path.display())
}

/// Whether the file of `conn` is a surfbench history (or empty), read without writing:
/// its schema version, or why it is refused.
fn inspect(conn: &Connection, path: &Path) -> Result<i64, String> {
    let shown = path.display();
    // One snapshot for the four reads (a writer may commit between them otherwise); inside a
    // caller's transaction already when it holds one.
    let own = conn.is_autocommit();
    if own {
        conn.execute_batch("BEGIN").map_err(|e| format!("{shown}: {e}"))?;
    }
    let r = inspect_now(conn, path);
    if own {
        let _ = conn.execute_batch("COMMIT");
    }
    r
}

fn inspect_now(conn: &Connection, path: &Path) -> Result<i64, String> {
    let shown = path.display();
    let not_ours = |why: &str| {
        format!("{shown}: not a surfbench history database ({why}); surfbench never writes another program's database. Give another --db")
    };
    let pragma = |name: &str| conn.query_row(&format!("PRAGMA {name}"), [], |r| r.get::<_, i64>(0)).map_err(|e| not_ours(&e.to_string()));
    let (version, app) = (pragma("user_version")?, pragma("application_id")?);
    let tables: i64 = conn.query_row("SELECT count(*) FROM sqlite_master", [], |r| r.get(0)).map_err(|e| not_ours(&e.to_string()))?;
    let has_runs: i64 = conn
        .query_row("SELECT count(*) FROM pragma_table_info('runs') WHERE name = 'commit_id'", [], |r| r.get(0))
        .map_err(|e| not_ours(&e.to_string()))?;
    if app != 0 && app != APPLICATION_ID {
        return Err(not_ours(&format!("its application id is {app:#x}")));
    }
    if version == 0 && tables > 0 {
        return Err(not_ours("it holds tables and no surfbench schema version"));
    }
    if version > VERSION {
        return Err(format!("{shown}: schema version {version} is newer than this surfbench's {VERSION}; use a newer surfbench"));
    }
    if version > 0 && has_runs == 0 {
        return Err(not_ours(&format!("schema version {version} but no surfbench `runs` table")));
    }
    Ok(version)
}

impl Store {
    /// Open the database at `path` (created when absent) and migrate it to [`VERSION`]: the
    /// migration runs in one `BEGIN IMMEDIATE` transaction (two first runs into a new file
    /// take turns: the second sees the first's schema), and a file that is not a surfbench
    /// history is refused before anything is written.
    pub fn open(path: &Path) -> Result<Store, String> {
        let err = db_err(path);
        if path.is_dir() {
            return Err(format!("{}: is a folder; --db takes a database file (e.g. reports/history.sqlite)", path.display()));
        }
        let mut conn = Connection::open(path).map_err(&err)?;
        conn.busy_timeout(BUSY).map_err(&err)?;
        // Under the write lock (nothing is written before `inspect` accepts the file): another
        // process may be migrating the same new file, and the reads must see one state.
        let tx = conn.transaction_with_behavior(rusqlite::TransactionBehavior::Immediate).map_err(&err)?;
        let version = inspect(&tx, path)?;
        for (i, m) in MIGRATIONS.iter().enumerate().skip(version as usize) {
            tx.execute_batch(m).map_err(|e| format!("{}: migration to schema version {}: {e}", path.display(), i + 1))?;
        }
        if version < VERSION {
            tx.pragma_update(None, "user_version", VERSION).map_err(&err)?;
        }
        tx.commit().map_err(&err)?;
        conn.execute_batch("PRAGMA foreign_keys = ON").map_err(&err)?;
        Ok(Store { conn, version: VERSION, path: path.to_path_buf() })
    }

    /// Open a database for reading only (`history list`, `show`, `trend`, `steps`): it must
    /// exist and be a surfbench history of this or an older schema; nothing is written, so a
    /// read-only file (a downloaded CI artifact) can be read.
    pub fn open_existing(path: &Path) -> Result<Store, String> {
        if !path.is_file() {
            return Err(format!(
                "{}: no history database here (runs are recorded by `surfbench run --history FILE` and `make report`)",
                path.display()
            ));
        }
        let err = db_err(path);
        let conn = Connection::open_with_flags(path, rusqlite::OpenFlags::SQLITE_OPEN_READ_ONLY).map_err(&err)?;
        conn.busy_timeout(BUSY).map_err(&err)?;
        let version = inspect(&conn, path)?;
        if version == 0 {
            return Err(format!("{}: an empty database; no runs recorded yet", path.display()));
        }
        Ok(Store { conn, version, path: path.to_path_buf() })
    }

    /// Refuse, before any work, a `--history` file that [`Store::open`] would refuse: another
    /// program's database or a newer schema. An absent file is fine (it is created).
    pub fn check(path: &Path) -> Result<(), String> {
        if path.is_dir() {
            return Err(format!("{}: is a folder; --history takes a database file (e.g. reports/history.sqlite)", path.display()));
        }
        if !path.exists() {
            return Ok(());
        }
        let err = db_err(path);
        let conn = Connection::open_with_flags(path, rusqlite::OpenFlags::SQLITE_OPEN_READ_ONLY).map_err(&err)?;
        conn.busy_timeout(BUSY).map_err(&err)?;
        inspect(&conn, path).map(|_| ())
    }

    /// The schema version of the open database.
    pub fn version(&self) -> i64 {
        self.version
    }

    /// Record one run with its summary and timing rows, in one transaction. Returns its id.
    pub fn record(&mut self, r: &Results, a: &Analysis) -> Result<i64, String> {
        self.record_then(r, a, |_| Ok(())).map(|(id, ())| id)
    }

    /// Record one run, then call `then` (which sees the new run) before the transaction
    /// commits: an error from `then`, or a kill before it returns, records nothing.
    pub fn record_then<T>(
        &mut self,
        r: &Results,
        a: &Analysis,
        then: impl FnOnce(&Store) -> Result<T, String>,
    ) -> Result<(i64, T), String> {
        let e = |e: rusqlite::Error| format!("recording the run: {e}");
        self.conn.execute_batch("BEGIN IMMEDIATE").map_err(e)?;
        let id = match self.insert(r, a).and_then(|id| then(self).map(|t| (id, t))) {
            Ok(x) => x,
            Err(why) => {
                let _ = self.conn.execute_batch("ROLLBACK");
                return Err(why);
            }
        };
        self.conn.execute_batch("COMMIT").map_err(e)?;
        Ok(id)
    }

    fn insert(&self, r: &Results, a: &Analysis) -> Result<i64, String> {
        let e = |e: rusqlite::Error| format!("recording the run: {e}");
        let tx = &self.conn;
        let env = &r.env;
        let failed = r.checks.failed();
        let unexpected = a.outcome.unexpected_failures.len() + a.outcome.unexpected_passes.len();
        let uid = run_uid(env);
        let earlier: Option<i64> = tx.query_row("SELECT id FROM runs WHERE run_uid = ?1", [&uid], |r| r.get(0)).optional().map_err(e)?;
        if let Some(n) = earlier {
            return Err(format!("this report (run id {uid}) is already recorded, as run {n}; a report is recorded once"));
        }
        tx.execute(
            "INSERT INTO runs (commit_id, branch, date, host, seed, threads, run_seconds, version, shard, checks, failed, unexpected, exit_code, run_uid, cases_hash)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)",
            params![
                env.commit,
                env.branch,
                env.date,
                env.host,
                env.seed as i64,
                env.threads as i64,
                env.run_seconds,
                env.version,
                env.shard,
                r.checks.len() as i64,
                failed as i64,
                unexpected as i64,
                a.exit_code(),
                uid,
                r.cases_hash
            ],
        )
        .map_err(e)?;
        let id = tx.last_insert_rowid();
        {
            let mut st = tx
                .prepare("INSERT INTO summary (run, case_name, formula, method, oracle, metric, n, fail, err_max, err_p99, err_median) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)")
                .map_err(e)?;
            for s in &a.summary {
                st.execute(params![
                    id,
                    s.case,
                    s.label.to_string(),
                    s.method.to_string(),
                    s.oracle.name(),
                    s.metric.name(),
                    s.n as i64,
                    s.fail as i64,
                    s.err_max,
                    s.err_p99,
                    s.err_median
                ])
                .map_err(e)?;
            }
            let mut st = tx
                .prepare("INSERT INTO timings (run, case_name, formula, surface, method, family, n, ns_median, ns_p10, ns_p90) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)")
                .map_err(e)?;
            for t in &r.timings {
                st.execute(params![
                    id,
                    t.case,
                    t.formula.label(),
                    t.surface.to_string(),
                    t.method,
                    t.family.to_string(),
                    t.n as i64,
                    t.ns_median,
                    t.ns_p10,
                    t.ns_p90
                ])
                .map_err(e)?;
            }
        }
        Ok(id)
    }

    /// The columns of a run, for this file's schema (version 1 had no exit status).
    fn columns(&self) -> String {
        if self.version >= 2 {
            Store::COLUMNS.to_string()
        } else {
            Store::COLUMNS.replace(", exit_code", ", 0")
        }
    }

    fn info(r: &rusqlite::Row) -> rusqlite::Result<RunInfo> {
        Ok(RunInfo {
            id: r.get(0)?,
            commit: r.get(1)?,
            branch: r.get(2)?,
            date: r.get(3)?,
            host: r.get(4)?,
            seed: r.get::<_, i64>(5)? as u64,
            threads: r.get::<_, i64>(6)? as usize,
            run_seconds: r.get(7)?,
            version: r.get(8)?,
            shard: r.get(9)?,
            checks: r.get::<_, i64>(10)? as usize,
            failed: r.get::<_, i64>(11)? as usize,
            unexpected: r.get::<_, i64>(12)? as usize,
            exit_code: r.get(13)?,
        })
    }

    const COLUMNS: &'static str =
        "id, commit_id, branch, date, host, seed, threads, run_seconds, version, shard, checks, failed, unexpected, exit_code";

    /// Every run, newest first.
    pub fn list(&self) -> Result<Vec<RunInfo>, String> {
        let mut st = self.conn.prepare(&format!("SELECT {} FROM runs ORDER BY id DESC", self.columns())).map_err(|e| e.to_string())?;
        let rows = st.query_map([], Store::info).map_err(|e| e.to_string())?;
        rows.collect::<Result<Vec<_>, _>>().map_err(|e| e.to_string())
    }

    /// One run.
    pub fn run(&self, id: i64) -> Result<Option<RunInfo>, String> {
        self.conn
            .query_row(&format!("SELECT {} FROM runs WHERE id = ?1", self.columns()), [id], Store::info)
            .optional()
            .map_err(|e| e.to_string())
    }

    /// The summary rows of a run with failing checks: (key, n, fail, err_max).
    pub fn failing(&self, id: i64) -> Result<Vec<(GroupKey, usize, usize, f64)>, String> {
        let mut st = self
            .conn
            .prepare("SELECT case_name, formula, method, oracle, metric, n, fail, err_max FROM summary WHERE run = ?1 AND fail > 0 ORDER BY case_name, formula, method")
            .map_err(|e| e.to_string())?;
        let rows = st
            .query_map([id], |r| {
                Ok((
                    [r.get::<_, String>(0)?, r.get(1)?, r.get(2)?, r.get(3)?, r.get(4)?],
                    r.get::<_, i64>(5)? as usize,
                    r.get::<_, i64>(6)? as usize,
                    r.get::<_, Option<f64>>(7)?.unwrap_or(f64::NAN),
                ))
            })
            .map_err(|e| e.to_string())?;
        let mut out = vec![];
        for row in rows {
            let (k, n, fail, err) = row.map_err(|e| e.to_string())?;
            out.push((self.group_key(k)?, n, fail, err));
        }
        Ok(out)
    }

    /// A summary key read back from its columns; a name this version does not know (a
    /// formula renamed since the run was recorded) is an error naming the file and the value.
    fn group_key(&self, [case, formula, method, oracle, metric]: [String; 5]) -> Result<GroupKey, String> {
        let bad = |field: &str, v: &str, accepted: String| {
            format!(
                "{}: summary row of case `{case}`: {field} `{v}` is not known to this version (accepted: {accepted})",
                self.path.display()
            )
        };
        Ok(GroupKey {
            label: formula.parse().map_err(|_| bad("formula", &formula, Formula::accepted()))?,
            method: MethodId::from(method.as_str()),
            oracle: Oracle::parse(&oracle).ok_or_else(|| bad("oracle", &oracle, Oracle::accepted()))?,
            metric: Metric::parse(&metric).ok_or_else(|| bad("metric", &metric, Metric::accepted()))?,
            case,
        })
    }

    /// A timing key read back from its columns (see [`Store::group_key`]).
    fn timing_key(&self, [case, formula, surface, method, family]: [String; 5]) -> Result<TimingKey, String> {
        let bad = |field: &str, v: &str, why: String| {
            format!("{}: timing row of case `{case}`: {field} `{v}` is not known to this version ({why})", self.path.display())
        };
        Ok(TimingKey {
            formula: Formula::parse(&formula).ok_or_else(|| bad("formula", &formula, format!("accepted: {}", Formula::accepted())))?,
            surface: surface.parse().map_err(|e| bad("surface", &surface, e))?,
            family: family.parse().map_err(|e| bad("family", &family, e))?,
            method,
            case,
            occurrence: 1,
        })
    }

    /// Each run's case-file hash (runs recorded before it was, and files older than schema
    /// version 4, have none).
    pub fn cases_hashes(&self) -> Result<std::collections::HashMap<i64, String>, String> {
        if self.version < 4 {
            return Ok(Default::default());
        }
        let mut st = self
            .conn
            .prepare("SELECT id, cases_hash FROM runs WHERE cases_hash IS NOT NULL AND cases_hash != ''")
            .map_err(|e| e.to_string())?;
        let rows = st.query_map([], |r| Ok((r.get::<_, i64>(0)?, r.get::<_, String>(1)?))).map_err(|e| e.to_string())?;
        rows.collect::<Result<_, _>>().map_err(|e| e.to_string())
    }

    /// Every series of one kind whose key matches `filter` (a glob on the key's text),
    /// oldest run first.
    pub fn series(&self, kind: SeriesKind, filter: Option<&glob::Pattern>) -> Result<Vec<Series>, String> {
        let sql = match kind {
            SeriesKind::Error => "SELECT s.case_name, s.formula, s.method, s.oracle, s.metric, s.run, r.commit_id, s.err_max, s.fail FROM summary s JOIN runs r ON r.id = s.run ORDER BY 1, 2, 3, 4, 5, s.run",
            SeriesKind::Time => "SELECT t.case_name, t.formula, t.surface, t.method, t.family, t.run, r.commit_id, t.ns_median, 0 FROM timings t JOIN runs r ON r.id = t.run WHERE t.n >= ?1 ORDER BY 1, 2, 3, 4, 5, t.run",
        };
        let mut st = self.conn.prepare(sql).map_err(|e| e.to_string())?;
        // Timing rows of fewer rays than compare judges (a sweep point is one ray) are
        // noise, not a series: one preemption makes a "step".
        let params: Vec<i64> = if kind == SeriesKind::Time { vec![crate::analysis::compare::MIN_TIMING_RAYS as i64] } else { vec![] };
        let rows = st
            .query_map(rusqlite::params_from_iter(params), |r| {
                Ok((
                    [r.get::<_, String>(0)?, r.get(1)?, r.get(2)?, r.get(3)?, r.get(4)?],
                    r.get::<_, i64>(5)?,
                    r.get::<_, String>(6)?,
                    r.get::<_, Option<f64>>(7)?.unwrap_or(f64::NAN),
                    r.get::<_, i64>(8)? as usize,
                ))
            })
            .map_err(|e| e.to_string())?;
        let mut out: Vec<Series> = vec![];
        // The columns of the series being read, and whether the filter keeps it.
        let mut last: Option<([String; 5], bool)> = None;
        for row in rows {
            let (cols, run, commit, v, fail) = row.map_err(|e| e.to_string())?;
            match &last {
                Some((c, keep)) if *c == cols => {
                    if let (true, Some(s)) = (*keep, out.last_mut()) {
                        s.points.push((run, commit, v, fail));
                    }
                }
                _ => {
                    let key = match kind {
                        SeriesKind::Error => SeriesKey::Error(self.group_key(cols.clone())?),
                        SeriesKind::Time => SeriesKey::Time(self.timing_key(cols.clone())?),
                    };
                    let keep = filter.is_none_or(|p| p.matches(&key.to_string()));
                    if keep {
                        out.push(Series { kind, key, points: vec![(run, commit, v, fail)] });
                    }
                    last = Some((cols, keep));
                }
            }
        }
        Ok(out)
    }
}

/// The id a run is recorded under: `env.run_id`, or for a report written before run ids were
/// recorded, its date, host, commit, seed and duration.
fn run_uid(env: &crate::rows::env::Environment) -> String {
    if env.run_id.is_empty() {
        format!("legacy:{}:{}:{}:{}:{}", env.date, env.host, env.commit, env.seed, env.run_seconds)
    } else {
        env.run_id.clone()
    }
}
