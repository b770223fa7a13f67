//! [`CheckTable`]: the check rows of a work item or a run, held so that memory stays flat
//! in the number of rays.
//!
//! Every row is folded into the digest of its group (case, surface, formula, method, oracle,
//! metric, sweep family): its counts, its error values (8 bytes a row: the exact quantiles of
//! `summary.csv` need them all) and its worst row. Only the rows an analysis reads one by one
//! are kept whole: failing rows, sweep rows, finite-difference rows and verdicts. The rows
//! themselves go either to memory (every row, for library use and tests) or, when the run
//! spools, to one headerless CSV part per work item on disk, concatenated in the plan's
//! order into `checks.csv` when the report is written: the parts are the reorder buffer.
//!
//! Whichever way the rows go, every analysis reads the same digest, so the two give the same
//! report byte for byte (tested in `tests/all/streaming.rs`).

use crate::geom::derivative::Method;
use crate::rows::check::{Check, CHECK_COLUMNS};
use crate::rows::fields::{Label, MethodId, Oracle, Subject};
use crate::rows::metric::{Metric, Pass};
use crate::spec::names::Sweep;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The digest of one group of rows.
#[derive(Debug, Clone)]
pub struct Group {
    /// The case.
    pub case: String,
    /// What the rows are about.
    pub subject: Subject,
    /// The `formula` column.
    pub label: Label,
    /// The `method` column.
    pub method: MethodId,
    /// The `oracle` column.
    pub oracle: Oracle,
    /// The metric.
    pub metric: Metric,
    /// The sweep family of the rows (None: random, explicit or sample rows).
    pub sweep: Option<Sweep>,
    /// Rows.
    pub n: usize,
    /// Rows that pass.
    pub pass: usize,
    /// Rows that fail.
    pub fail: usize,
    /// The error of every row, in row order.
    pub errors: Vec<f64>,
    /// The row of the largest error (`f64::total_cmp`); of equal ones, the last.
    pub worst: Check,
    /// The position of `worst` among all the rows of the table.
    pub worst_seq: u64,
    /// The position of the group's first row.
    pub first_seq: u64,
}

impl Group {
    /// Rows with a non-finite tolerance: neither passed nor failed.
    pub fn unconditioned(&self) -> usize {
        self.n - self.pass - self.fail
    }

    /// Is `c` a row of this group?
    fn holds(&self, c: &Check) -> bool {
        self.label == c.label
            && self.metric == c.metric
            && self.oracle == c.oracle
            && self.sweep == c.sweep.map(|t| t.sweep)
            && self.method == c.method
            && self.subject == c.subject
            && self.case == c.case
    }

    fn new(c: &Check, seq: u64) -> Group {
        Group {
            case: c.case.clone(),
            subject: c.subject.clone(),
            label: c.label,
            method: c.method.clone(),
            oracle: c.oracle,
            metric: c.metric,
            sweep: c.sweep.map(|t| t.sweep),
            n: 0,
            pass: 0,
            fail: 0,
            errors: vec![],
            worst: c.clone(),
            worst_seq: seq,
            first_seq: seq,
        }
    }

    /// Count the row `c` (at position `seq`) in this group.
    fn add(&mut self, c: &Check, seq: u64) {
        self.n += 1;
        self.pass += c.pass.passed() as usize;
        self.fail += c.pass.failed() as usize;
        self.errors.push(c.error);
        if Group::worse(c.error, seq, self.worst.error, self.worst_seq) {
            self.worst = c.clone();
            self.worst_seq = seq;
        }
    }

    /// Count the rows of `g`, a later digest of the same group, in this one.
    fn absorb(&mut self, g: Group) {
        self.n += g.n;
        self.pass += g.pass;
        self.fail += g.fail;
        self.errors.extend(g.errors);
        if Group::worse(g.worst.error, g.worst_seq, self.worst.error, self.worst_seq) {
            self.worst = g.worst;
            self.worst_seq = g.worst_seq;
        }
    }

    /// The worst row of several groups: as `max_by` over all their rows would find it.
    pub fn worst_of<'a>(groups: impl IntoIterator<Item = &'a Group>) -> Option<&'a Check> {
        groups
            .into_iter()
            .reduce(|a, b| if Group::worse(b.worst.error, b.worst_seq, a.worst.error, a.worst_seq) { b } else { a })
            .map(|g| &g.worst)
    }

    /// Is (error, seq) the worst so far: larger, or equal and later (`Iterator::max_by`)?
    pub fn worse(error: f64, seq: u64, than: f64, than_seq: u64) -> bool {
        error.total_cmp(&than).then(seq.cmp(&than_seq)).is_ge()
    }
}

/// Does an analysis read this row one by one (so it is kept whole)?
pub fn kept(c: &Check) -> bool {
    c.pass == Pass::No
        || c.sweep.is_some_and(|t| !t.sweep.is_class())
        || c.metric == Metric::Verdict
        || matches!(c.method, MethodId::Derivative(Method::Fd(_)))
}

/// Where the rows go. One per table, so the size of the spool variant does not matter.
#[derive(Debug)]
#[allow(clippy::large_enum_variant)]
enum Store {
    /// Every row, in memory.
    Memory(Vec<Check>),
    /// Headerless CSV parts on disk, in order; rows go to the writer of the last one.
    Spool { parts: Vec<PathBuf>, writer: Option<csv::Writer<BufWriter<File>>> },
}

/// The rows of a work item or of a run: group digests, the rows kept whole, and the rows
/// themselves in memory or on disk.
#[derive(Debug)]
pub struct CheckTable {
    groups: Vec<Group>,
    /// Index of the groups by (label, metric): a row's group is found among few.
    by_label: std::collections::HashMap<(Label, Metric), Vec<usize>>,
    kept: Vec<Check>,
    store: Store,
    rows: u64,
    /// The first error writing a spool part (reported when the table is written).
    error: Option<String>,
}

impl Default for CheckTable {
    fn default() -> CheckTable {
        CheckTable::in_memory()
    }
}

impl CheckTable {
    /// A table holding every row in memory.
    pub fn in_memory() -> CheckTable {
        CheckTable { groups: vec![], by_label: Default::default(), kept: vec![], store: Store::Memory(vec![]), rows: 0, error: None }
    }

    /// A table writing its rows to the CSV part `path` (created, or emptied).
    pub fn spooled(path: &Path) -> CheckTable {
        let mut t = CheckTable::in_memory();
        let writer = match File::create(path) {
            Ok(f) => Some(csv::WriterBuilder::new().has_headers(false).from_writer(BufWriter::new(f))),
            Err(e) => {
                t.error = Some(format!("{}: {e}", path.display()));
                None
            }
        };
        t.store = Store::Spool { parts: vec![path.to_path_buf()], writer };
        t
    }

    /// A table of `rows`, in memory.
    pub fn of(rows: impl IntoIterator<Item = Check>) -> CheckTable {
        let mut t = CheckTable::in_memory();
        rows.into_iter().for_each(|c| t.push(c));
        t
    }

    /// The group holding rows like `c`, if there is one.
    fn find(&self, c: &Check) -> Option<usize> {
        self.by_label.get(&(c.label, c.metric))?.iter().copied().find(|&i| self.groups[i].holds(c))
    }

    /// A new group, after the others.
    fn insert(&mut self, g: Group) -> usize {
        self.by_label.entry((g.label, g.metric)).or_default().push(self.groups.len());
        self.groups.push(g);
        self.groups.len() - 1
    }

    /// Add a row.
    pub fn push(&mut self, c: Check) {
        let seq = self.rows;
        self.rows += 1;
        let gi = match self.find(&c) {
            Some(i) => i,
            None => self.insert(Group::new(&c, seq)),
        };
        self.groups[gi].add(&c, seq);
        if kept(&c) {
            self.kept.push(c.clone());
        }
        match &mut self.store {
            Store::Memory(all) => all.push(c),
            Store::Spool { writer: Some(w), .. } => {
                if let Err(e) = w.serialize(&c) {
                    self.error.get_or_insert(e.to_string());
                }
            }
            Store::Spool { writer: None, .. } => {}
        }
    }

    /// Close the spool part (rows pushed after this go nowhere in a spooled table).
    pub fn finish(&mut self) {
        if let Store::Spool { writer, .. } = &mut self.store {
            if let Some(mut w) = writer.take() {
                if let Err(e) = w.flush() {
                    self.error.get_or_insert(e.to_string());
                }
            }
        }
    }

    /// Append the rows of `other` after these (digests merged, positions kept in order).
    pub fn append(&mut self, mut other: CheckTable) {
        other.finish();
        self.finish();
        let offset = self.rows;
        self.rows += other.rows;
        for mut g in other.groups {
            g.worst_seq += offset;
            g.first_seq += offset;
            match self.find(&g.worst) {
                Some(i) => self.groups[i].absorb(g),
                None => {
                    self.insert(g);
                }
            }
        }
        self.kept.extend(other.kept);
        if let Some(e) = other.error {
            self.error.get_or_insert(e);
        }
        self.store = match (std::mem::replace(&mut self.store, Store::Memory(vec![])), other.store) {
            (Store::Memory(mut a), Store::Memory(b)) => {
                a.extend(b);
                Store::Memory(a)
            }
            (Store::Memory(a), Store::Spool { parts, .. }) if a.is_empty() => Store::Spool { parts, writer: None },
            (Store::Spool { mut parts, .. }, Store::Spool { parts: more, .. }) => {
                parts.extend(more);
                Store::Spool { parts, writer: None }
            }
            (Store::Spool { parts, .. }, Store::Memory(b)) if b.is_empty() => Store::Spool { parts, writer: None },
            (a, _) => {
                self.error.get_or_insert("in-memory and spooled rows mixed in one table".into());
                a
            }
        };
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.rows as usize
    }

    /// No rows.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// The failing rows' count.
    pub fn failed(&self) -> usize {
        self.groups.iter().map(|g| g.fail).sum()
    }

    /// The passing rows' count.
    pub fn passed(&self) -> usize {
        self.groups.iter().map(|g| g.pass).sum()
    }

    /// The count of rows with a non-finite tolerance (neither passed nor failed).
    pub fn unconditioned(&self) -> usize {
        self.groups.iter().map(|g| g.unconditioned()).sum()
    }

    /// The group digests, in the order of their first rows.
    pub fn groups(&self) -> &[Group] {
        &self.groups
    }

    /// The groups gathered by `key` (a summary over surfaces, say), each key in the order of
    /// its first row.
    pub fn gathered<K: Eq + std::hash::Hash + Clone>(&self, key: impl Fn(&Group) -> K) -> Vec<(K, Vec<&Group>)> {
        let mut out: Vec<(K, Vec<&Group>)> = vec![];
        let mut index: std::collections::HashMap<K, usize> = Default::default();
        for g in &self.groups {
            let k = key(g);
            let i = *index.entry(k.clone()).or_insert_with(|| {
                out.push((k, vec![]));
                out.len() - 1
            });
            out[i].1.push(g);
        }
        out
    }

    /// The rows kept whole ([`kept`]), in row order.
    pub fn kept(&self) -> &[Check] {
        &self.kept
    }

    /// Every row, when the table holds them in memory.
    pub fn all(&self) -> Option<&[Check]> {
        match &self.store {
            Store::Memory(all) => Some(all),
            Store::Spool { .. } => None,
        }
    }

    /// Write `checks.csv`: from memory, or the spool parts concatenated in order (each part is
    /// removed once copied; a part still open is an error: [`CheckTable::finish`] it first).
    pub fn write_csv(&self, path: &Path) -> Result<(), String> {
        if let Some(e) = &self.error {
            return Err(format!("the check rows could not be spooled: {e}"));
        }
        if let Store::Spool { writer: Some(_), .. } = &self.store {
            return Err("the check rows' spool part is still open".into());
        }
        let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
        let mut out = BufWriter::new(File::create(path).map_err(|e| err(&e))?);
        match &self.store {
            Store::Memory(all) => {
                let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(&mut out);
                w.write_record(CHECK_COLUMNS).map_err(|e| err(&e))?;
                for c in all {
                    w.serialize(c).map_err(|e| err(&e))?;
                }
                w.flush().map_err(|e| err(&e))?;
            }
            Store::Spool { parts, .. } => {
                let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(&mut out);
                w.write_record(CHECK_COLUMNS).map_err(|e| err(&e))?;
                w.flush().map_err(|e| err(&e))?;
                drop(w);
                for p in parts {
                    let mut f = File::open(p).map_err(|e| err(&format!("{}: {e}", p.display())))?;
                    std::io::copy(&mut f, &mut out).map_err(|e| err(&e))?;
                    let _ = std::fs::remove_file(p);
                }
            }
        }
        out.flush().map_err(|e| err(&e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rows::fields::{Input, Value};

    fn row(method: &str, sample: usize, error: f64, pass: Pass) -> Check {
        Check {
            case: "c".into(),
            subject: Subject::Exercises,
            label: Label::Run,
            method: MethodId::from(method),
            oracle: Oracle::None,
            sample,
            metric: Metric::Rel,
            error,
            tolerance: 1.0,
            pass,
            value: Value::text(""),
            reference: Value::text(""),
            sweep: None,
            input: Input::None,
        }
    }

    fn rows() -> Vec<Check> {
        vec![
            row("a", 0, 1.0, Pass::Yes),
            row("b", 1, 3.0, Pass::No),
            row("a", 2, 2.0, Pass::Yes),
            row("a", 3, 2.0, Pass::Unconditioned),
            row("b", 4, 3.0, Pass::Yes),
        ]
    }

    #[test]
    fn digests_count_and_keep_the_last_worst() {
        let t = CheckTable::of(rows());
        assert_eq!((t.len(), t.passed(), t.failed(), t.unconditioned()), (5, 3, 1, 1));
        let g = t.groups();
        assert_eq!(g.len(), 2);
        assert_eq!((g[0].n, g[0].errors.clone(), g[0].worst.sample, g[0].worst_seq), (3, vec![1.0, 2.0, 2.0], 3, 3));
        assert_eq!((g[1].n, g[1].fail, g[1].worst.sample, g[1].first_seq), (2, 1, 4, 1));
        // Only the failing row is kept whole.
        assert_eq!(t.kept().iter().map(|c| c.sample).collect::<Vec<_>>(), vec![1]);
    }

    #[test]
    fn appending_tables_is_pushing_their_rows() {
        let all = CheckTable::of(rows());
        let mut t = CheckTable::of(rows()[..2].to_vec());
        t.append(CheckTable::of(rows()[2..].to_vec()));
        assert_eq!(t.len(), all.len());
        for (a, b) in t.groups().iter().zip(all.groups()) {
            assert_eq!(
                (a.n, a.pass, a.fail, &a.errors, a.worst_seq, a.first_seq),
                (b.n, b.pass, b.fail, &b.errors, b.worst_seq, b.first_seq)
            );
            assert_eq!(a.worst, b.worst);
        }
        assert_eq!(t.all(), all.all());
    }

    #[test]
    fn spooled_parts_write_the_same_csv_as_memory() {
        let dir = std::env::temp_dir().join(format!("surfbench-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mem = CheckTable::of(rows());
        mem.write_csv(&dir.join("mem.csv")).unwrap();
        let mut spool = CheckTable::in_memory();
        for (i, chunk) in rows().chunks(2).enumerate() {
            let mut part = CheckTable::spooled(&dir.join(format!("{i}.part")));
            chunk.iter().cloned().for_each(|c| part.push(c));
            spool.append(part);
        }
        assert!(spool.all().is_none());
        let mut open = CheckTable::spooled(&dir.join("open.part"));
        open.push(rows()[0].clone());
        assert!(open.write_csv(&dir.join("open.csv")).unwrap_err().contains("still open"));
        open.finish();
        open.write_csv(&dir.join("open.csv")).unwrap();
        spool.write_csv(&dir.join("spool.csv")).unwrap();
        let a = std::fs::read(dir.join("mem.csv")).unwrap();
        assert_eq!(a, std::fs::read(dir.join("spool.csv")).unwrap());
        assert!(!dir.join("0.part").exists(), "parts are removed once copied");
        // The header is the serde one of a row.
        let mut w = csv::Writer::from_writer(vec![]);
        w.serialize(&rows()[0]).unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        assert!(String::from_utf8(a).unwrap().starts_with(text.lines().next().unwrap()));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn an_unwritable_spool_is_an_error_when_written() {
        let mut t = CheckTable::spooled(Path::new("/nonexistent-surfbench/part.csv"));
        t.push(rows()[0].clone());
        t.finish();
        let e = t.write_csv(&std::env::temp_dir().join("never.csv")).unwrap_err();
        assert!(e.contains("/nonexistent-surfbench/part.csv"), "{e}");
    }
}
