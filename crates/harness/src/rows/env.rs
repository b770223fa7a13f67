//! The environment of a run (`run.json`, the report's header, `summary.json`): when, where,
//! from which commit, with which seed and threads, and how long it took.

use serde::{Deserialize, Serialize};

/// Where and how a run happened.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
pub struct Environment {
    /// Start of the run, UTC, RFC 3339.
    pub date: String,
    /// The git commit of the working directory (or `$SURFBENCH_COMMIT`, `$GITHUB_SHA`), else `unknown`.
    pub commit: String,
    /// The git branch (or `$GITHUB_REF_NAME`), else `unknown`.
    pub branch: String,
    /// The host name of the machine that ran it.
    pub host: String,
    /// surfbench's version.
    pub version: String,
    /// The `--seed` mixed into every case's own seed.
    pub seed: u64,
    /// Worker threads.
    pub threads: usize,
    /// Wall-clock seconds of the run (of the slowest shard after a merge).
    pub run_seconds: f64,
    /// `K/N` for a shard; after a merge, the shards merged (`1..N/N`).
    pub shard: Option<String>,
    /// Peak resident memory of the run's process, MB (of the largest shard after a merge;
    /// 0 in reports written before it was recorded).
    #[serde(default)]
    pub peak_rss_mb: f64,
    /// The certified reference: its path and what its filter decided (absent in older reports).
    #[serde(default)]
    pub reference: ReferenceUse,
    /// A unique id of the run (32 hex digits; empty in reports written before it was
    /// recorded): the history records one report once.
    #[serde(default)]
    pub run_id: String,
}

/// A fresh run id: 128 bits from the clock, the process id and the standard library's
/// per-process random hash keys.
pub fn new_run_id() -> String {
    use std::hash::{BuildHasher, Hasher};
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_nanos()).unwrap_or(0);
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u128(nanos);
    h.write_u32(std::process::id());
    format!("{:016x}{:016x}", h.finish(), (nanos as u64) ^ ((std::process::id() as u64) << 40))
}

/// The certified reference of a run (issue #30): the exact path only (`--reference exact`)
/// or filtered, and how many polynomials the filter decided and how many went to the exact
/// path, counted in the run's own process (plugin work items run in worker processes,
/// whose references are not counted; after a merge, the shards' sums).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
pub struct ReferenceUse {
    /// `--reference exact`: every polynomial went the exact path.
    pub exact_only: bool,
    /// Polynomials the floating-point filter decided (a count).
    pub filtered: u64,
    /// Polynomials decided by the exact path (a count).
    pub exact: u64,
    /// Nanoseconds spent on the polynomials the filter decided (summed over threads; 0 in
    /// reports written before it was recorded).
    #[serde(default)]
    pub filtered_ns: u64,
    /// Nanoseconds spent on the others: the filter's try, then the exact path.
    #[serde(default)]
    pub exact_ns: u64,
}

/// A UTC date-time from seconds since the Unix epoch (proleptic Gregorian calendar).
pub fn rfc3339(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    // Howard Hinnant's civil_from_days.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + (m <= 2) as i64;
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}

/// Seconds since the Unix epoch of `YYYY-MM-DDTHH:MM:SSZ` (what [`rfc3339`] writes; a
/// fraction of a second is ignored); None for anything else.
pub fn parse_rfc3339(t: &str) -> Option<u64> {
    let b = t.as_bytes();
    if b.len() < 20 || b[4] != b'-' || b[7] != b'-' || b[10] != b'T' || b[13] != b':' || b[16] != b':' || !t.ends_with('Z') {
        return None;
    }
    let num = |r: std::ops::Range<usize>| t.get(r)?.parse::<i64>().ok();
    let (y, m, d) = (num(0..4)?, num(5..7)?, num(8..10)?);
    let (hh, mm, ss) = (num(11..13)?, num(14..16)?, num(17..19)?);
    if !(1..=12).contains(&m) || !(1..=31).contains(&d) || hh > 23 || mm > 59 || ss > 60 {
        return None;
    }
    // Howard Hinnant's days_from_civil.
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y.rem_euclid(400);
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    u64::try_from(days * 86_400 + hh * 3600 + mm * 60 + ss).ok()
}

#[cfg(test)]
mod tests {
    #[test]
    fn dates_read_back() {
        for s in [0u64, 951_782_400, 1_797_375_599, 4_102_444_800, 1_234_567_890] {
            assert_eq!(super::parse_rfc3339(&super::rfc3339(s)), Some(s), "{s}");
        }
        assert_eq!(super::parse_rfc3339("2026-12-20T07:23:12.5Z"), Some(super::parse_rfc3339("2026-12-20T07:23:12Z").unwrap()));
        assert_eq!(super::parse_rfc3339("yesterday"), None);
        assert_eq!(super::parse_rfc3339("2026-13-01T00:00:00Z"), None);
    }

    #[test]
    fn dates() {
        assert_eq!(super::rfc3339(0), "1970-01-01T00:00:00Z");
        assert_eq!(super::rfc3339(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(super::rfc3339(1_797_375_599), "2026-12-15T22:59:59Z");
    }
}
