//! The manifest of a report folder (in `run.json`): what it is a report of (the case set's
//! hash, the seed, the shard, the number of work items in the whole run) and, per file, its
//! row count and SHA-256. `merge` verifies every shard against its manifest and the shards
//! against each other, so a missing, duplicate, foreign or truncated shard is refused.

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::Path;

/// One file of a report folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FileSum {
    /// The file's name in the folder.
    pub name: String,
    /// CSV records (not counting the header); 0 for other files.
    pub rows: usize,
    /// Its SHA-256, hex.
    pub sha256: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
/// `run.json`'s list of the files written and what they were written from.
pub struct Manifest {
    /// SHA-256 of the cases run (their names and file contents, in order).
    pub cases_hash: String,
    /// The run's seed.
    pub seed: u64,
    /// (K, N) for a shard.
    pub shard: Option<(usize, usize)>,
    /// Work items of the whole (unsharded) run.
    pub items_total: usize,
    /// The files written.
    pub files: Vec<FileSum>,
}

use crate::numeric::hexfloat::bytes_hex as hex;

/// A reader that hashes what passes through it.
struct Hashing<R> {
    inner: R,
    hash: Sha256,
}

impl<R: std::io::Read> std::io::Read for Hashing<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.hash.update(&buf[..n]);
        Ok(n)
    }
}

/// A file's row count (CSV) and hash, read as a stream (a report's checks.csv can be GBs).
fn sum(dir: &Path, name: &str) -> Result<FileSum, String> {
    let p = dir.join(name);
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", p.display());
    let f = std::fs::File::open(&p).map_err(|e| err(&e))?;
    let mut r = Hashing { inner: std::io::BufReader::new(f), hash: Sha256::new() };
    let mut rows = 0;
    if name.ends_with(".csv") {
        let mut c = csv::Reader::from_reader(&mut r);
        for rec in c.records() {
            rec.map_err(|e| err(&e))?;
            rows += 1;
        }
    }
    std::io::copy(&mut r, &mut std::io::sink()).map_err(|e| err(&e))?;
    let sha256 = hex(&r.hash.finalize());
    Ok(FileSum { name: name.into(), rows, sha256 })
}

/// The files a manifest covers: the merge inputs and every image.
pub fn covered(dir: &Path, images: &[String]) -> Vec<String> {
    let mut v: Vec<String> = ["work.csv", "expect.csv", "checks.csv", "timings.csv", "solvers.csv", "embree.csv", "images.csv"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    v.extend(images.iter().map(|f| format!("images/{f}.png")));
    v.retain(|f| dir.join(f).exists() || !f.starts_with("images/"));
    v
}

/// The manifest of the files just written into `dir`.
pub fn make(
    dir: &Path,
    cases_hash: &str,
    seed: u64,
    shard: Option<(usize, usize)>,
    items_total: usize,
    images: &[String],
) -> Result<Manifest, String> {
    let files = covered(dir, images).iter().map(|f| sum(dir, f)).collect::<Result<_, _>>()?;
    Ok(Manifest { cases_hash: cases_hash.into(), seed, shard, items_total, files })
}

/// Check every file of `dir` against `m`.
pub fn verify(dir: &Path, m: &Manifest) -> Result<(), String> {
    for f in &m.files {
        let p = dir.join(&f.name);
        if !p.is_file() {
            return Err(format!("{}: missing or not a file (listed in its manifest, run.json)", p.display()));
        }
        let now = sum(dir, &f.name)?;
        if now.sha256 != f.sha256 {
            return Err(format!(
                "{}: its content changed since the run wrote it ({} rows now, {} written): truncated or edited",
                p.display(),
                now.rows,
                f.rows
            ));
        }
    }
    Ok(())
}

/// A file name from a report's own CSV (an image stem): letters, digits, `.`, `_`, `-`,
/// `@`, `=`, never a path.
pub fn safe_stem(s: &str) -> bool {
    !s.is_empty() && s != "." && s != ".." && !s.contains("..") && s.chars().all(|c| c.is_ascii_alphanumeric() || "._-@=".contains(c))
}
