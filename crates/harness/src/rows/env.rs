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
    /// Why the filter left the polynomials it did not decide (empty in older reports).
    #[serde(default)]
    pub undecided: Undecided,
    /// The same counts per case, surface and input family (a ray class or sweep, a solver
    /// family, a cluster sweep, the images, the Embree rays): `reference.csv`. Calls made
    /// elsewhere (the formula checks' hits) are in the totals only.
    #[serde(default)]
    pub by_source: Vec<SourceUse>,
}

/// Polynomials the filter left to the exact path, by reason (see
/// `crates/core/src/solver/reference/mod.rs`, `Undecided`).
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
pub struct Undecided {
    /// An empty or single-point range.
    pub range: u64,
    /// Degree 0 or above 4.
    pub degree: u64,
    /// A multiple root whose square-free parts the filter could not decide, or an open
    /// classification.
    pub multiple: u64,
    /// Coefficients that do not survive the scaling to f64.
    pub coefficients: u64,
    /// Real roots the break points did not separate (a tight cluster).
    pub isolate: u64,
    /// A root beyond the f64 range, an exact zero at a break point, or a tie.
    pub certify: u64,
}

impl Undecided {
    /// From the reference's counts (in the order of its reasons).
    pub fn from_counts(w: &[u64; 6]) -> Undecided {
        Undecided { range: w[0], degree: w[1], multiple: w[2], coefficients: w[3], isolate: w[4], certify: w[5] }
    }

    /// The counts, named by the reference's own list of reasons, in its order.
    pub fn named(&self) -> [(&'static str, u64); 6] {
        let n = [self.range, self.degree, self.multiple, self.coefficients, self.isolate, self.certify];
        std::array::from_fn(|i| (crate::solver::reference::Undecided::ALL[i].name(), n[i]))
    }

    /// The sum of two.
    pub fn plus(&self, o: &Undecided) -> Undecided {
        Undecided {
            range: self.range + o.range,
            degree: self.degree + o.degree,
            multiple: self.multiple + o.multiple,
            coefficients: self.coefficients + o.coefficients,
            isolate: self.isolate + o.isolate,
            certify: self.certify + o.certify,
        }
    }
}

surfbench_core::named! {
    /// What kind of input called the certified reference.
    #[derive(PartialOrd, Ord, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
    #[serde(rename_all = "kebab-case")]
    pub enum SourceKind {
        /// A surface's rays (the family is the ray class or sweep, or `random`).
        Rays => "rays",
        /// A `[solvers]` family's polynomials.
        SolverFamily => "solver-family",
        /// A `[solvers]` cluster sweep.
        Cluster => "cluster",
        /// The error images' pixels.
        Image => "image",
        /// The Embree oracle's rays.
        Embree => "embree",
    }
}

/// The certified reference's use by one input family of one work item (a row of
/// `reference.csv`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
pub struct SourceUse {
    /// The case.
    pub case: String,
    /// The surface, or `solvers`.
    pub surface: String,
    /// The kind of input family.
    pub source: SourceKind,
    /// The family as the other tables name it (`timings.csv`'s family, `solvers.csv`'s).
    pub family: String,
    /// Polynomials the filter decided (a count).
    pub filtered: u64,
    /// Polynomials decided by the exact path (a count).
    pub exact: u64,
    /// Nanoseconds on the filtered ones (summed).
    pub filtered_ns: u64,
    /// Nanoseconds on the others (summed).
    pub exact_ns: u64,
    /// Why the filter left the others.
    pub undecided: Undecided,
}

impl SourceUse {
    /// A row from the reference's tally.
    pub fn new(case: &str, surface: &str, source: SourceKind, family: String, t: &crate::solver::reference::Tally) -> SourceUse {
        SourceUse {
            case: case.to_string(),
            surface: surface.to_string(),
            source,
            family,
            filtered: t.decided,
            exact: t.exact,
            filtered_ns: t.decided_ns,
            exact_ns: t.exact_ns,
            undecided: Undecided::from_counts(&t.why),
        }
    }

    /// Add another row's counts to this one (the same source and family).
    pub fn add(&mut self, o: &SourceUse) {
        self.filtered += o.filtered;
        self.exact += o.exact;
        self.filtered_ns += o.filtered_ns;
        self.exact_ns += o.exact_ns;
        self.undecided = self.undecided.plus(&o.undecided);
    }

    /// The filter's share of the calls, 0 to 1 (None without calls).
    pub fn share(&self) -> Option<f64> {
        let n = self.filtered + self.exact;
        (n > 0).then(|| self.filtered as f64 / n as f64)
    }

    /// Its row of `reference.csv` (flat: one column per reason).
    pub fn csv_row(&self) -> SourceCsvRow {
        let mean = |ns: u64, n: u64| if n == 0 { None } else { Some(ns as f64 / n as f64) };
        let u = &self.undecided;
        SourceCsvRow {
            case: self.case.clone(),
            surface: self.surface.clone(),
            source: self.source,
            family: self.family.clone(),
            filtered: self.filtered,
            exact: self.exact,
            share: self.share(),
            filtered_ns_mean: mean(self.filtered_ns, self.filtered),
            exact_ns_mean: mean(self.exact_ns, self.exact),
            range: u.range,
            degree: u.degree,
            multiple: u.multiple,
            coefficients: u.coefficients,
            isolate: u.isolate,
            certify: u.certify,
        }
    }
}

/// A row of `reference.csv`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SourceCsvRow {
    /// The case.
    pub case: String,
    /// The surface, or `solvers`.
    pub surface: String,
    /// The kind of input family.
    pub source: SourceKind,
    /// The family.
    pub family: String,
    /// Inputs the filter decided.
    pub filtered: u64,
    /// Inputs that went to the exact path.
    pub exact: u64,
    /// The filtered share of the inputs (no value: no inputs).
    pub share: Option<f64>,
    /// Mean ns per filtered input.
    pub filtered_ns_mean: Option<f64>,
    /// Mean ns per exact input.
    pub exact_ns_mean: Option<f64>,
    /// Left to the exact path: an empty range or no polynomial.
    pub range: u64,
    /// Left to the exact path: degree 0 or above 4.
    pub degree: u64,
    /// Left to the exact path: a multiple root.
    pub multiple: u64,
    /// Left to the exact path: coefficients not finite once scaled.
    pub coefficients: u64,
    /// Left to the exact path: the roots were not isolated.
    pub isolate: u64,
    /// Left to the exact path: a root not certified (beyond f64, a zero at a break point, a tie).
    pub certify: u64,
}

/// The columns of `reference.csv`.
pub const REFERENCE_COLUMNS: [&str; 15] = [
    "case",
    "surface",
    "source",
    "family",
    "filtered",
    "exact",
    "share",
    "filtered_ns_mean",
    "exact_ns_mean",
    "range",
    "degree",
    "multiple",
    "coefficients",
    "isolate",
    "certify",
];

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

#[cfg(test)]
mod reference_tests {
    use super::*;

    /// The report's reason columns follow the reference's own list, in its order.
    #[test]
    fn the_reasons_are_the_references_own() {
        let u = Undecided::from_counts(&[1, 2, 3, 4, 5, 6]);
        let named = u.named();
        let cols = &REFERENCE_COLUMNS[9..];
        for (i, r) in crate::solver::reference::Undecided::ALL.iter().enumerate() {
            assert_eq!(named[i], (r.name(), i as u64 + 1));
            assert_eq!(cols[i], r.name());
        }
    }
}
