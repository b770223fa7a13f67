//! The nightly comparison: a report against a baseline. New failures, errors that grew past
//! a factor, slowdowns past a (generous) factor, and rows that disappeared are regressions;
//! fewer failures, errors shrunk past the factor and speedups past the factor are
//! improvements. A time change counts only when the Mann–Whitney U-test on the rows' round
//! medians (8 rounds each, [`crate::rows::timing::ROUNDS`]) says it is significant at
//! [`ALPHA`], as Google Benchmark's compare.py tests its repetitions; a baseline without
//! rounds (written before they were recorded) is judged by the factor alone.

use crate::rows::summary::SummaryRow;
use crate::rows::{GroupKey, SeriesKey, TimingKey, TimingRow};
use std::collections::BTreeMap;
use std::path::Path;

/// Errors at or below this are treated as equal to it before taking ratios: a baseline
/// error of exactly 0 must not make a new rounding error a regression. 4ε, a few roundings
/// of a relative error or an angle in radians (the metrics compared here).
pub const ERROR_FLOOR: f64 = 4.0 * f64::EPSILON;

/// Timing rows with fewer rays than this (in the baseline or the new run) are not compared.
pub const MIN_TIMING_RAYS: usize = 16;

/// Significance level of the U-test on a timing row's rounds.
pub const ALPHA: f64 = 0.05;

surfbench_core::named! {
    /// The kinds of change: the first four are regressions, the last three improvements.
    #[derive(serde::Serialize, schemars::JsonSchema)]
    #[serde(rename_all = "kebab-case")]
    pub enum Kind {
        /// More failing checks than the baseline.
        NewFailure => "new-failure",
        /// A max error grew past the error factor.
        ErrorGrowth => "error-growth",
        /// A median time grew past the time factor, significantly.
        Slowdown => "slowdown",
        /// A baseline row the run does not have.
        Missing => "missing",
        /// Fewer failing checks.
        Fixed => "fixed",
        /// A max error shrank past the error factor.
        ErrorShrink => "error-shrink",
        /// A median time shrank past the time factor, significantly.
        Speedup => "speedup",
    }
}

impl Kind {
    /// Is it a regression (else an improvement)?
    pub fn is_regression(self) -> bool {
        matches!(self, Kind::NewFailure | Kind::ErrorGrowth | Kind::Slowdown | Kind::Missing)
    }
}

/// One change (a row of `compare.csv`): a regression or an improvement ([`Kind`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Change {
    /// What changed.
    pub kind: Kind,
    /// A summary row's key, or a timing row's (written `case | formula | method | oracle |
    /// metric`, or `case | formula | surface | method | family`).
    #[serde(serialize_with = "as_text")]
    pub key: SeriesKey,
    /// The baseline's value, with its unit (3 significant digits).
    pub base: String,
    /// The new value, with its unit (3 significant digits).
    pub new: String,
    /// new / base: failures, max error (floored) or median time; NaN for a missing row.
    #[serde(serialize_with = "crate::rows::missing::ser")]
    pub ratio: f64,
    /// Timings: the two-sided p-value of the U-test on the rounds (empty: no rounds to test).
    #[serde(serialize_with = "crate::rows::missing::ser")]
    pub p_value: f64,
}

fn as_text<S: serde::Serializer>(k: &SeriesKey, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(k)
}

/// The columns of `compare.csv`.
pub const COLUMNS: [&str; 6] = ["kind", "key", "base", "new", "ratio", "p_value"];

/// The changes of a comparison.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Changes {
    /// The regressions, summary rows first, then timings.
    pub regressions: Vec<Change>,
    /// The improvements, in the same order.
    pub improvements: Vec<Change>,
}

impl Changes {
    /// Regressions first, then improvements (the rows of `compare.csv`).
    pub fn all(&self) -> Vec<Change> {
        self.regressions.iter().chain(&self.improvements).cloned().collect()
    }
}

/// x with 3 significant digits (`1.23e-14`, `4.56e3`; 0 and ∞ as themselves).
pub fn sig3(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return if x.is_nan() { "n/a".into() } else { format!("{x}") };
    }
    format!("{x:.2e}")
}

/// The factors beyond which a change is a regression.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factors {
    /// A max error that grew by more than this factor is a regression.
    pub error: f64,
    /// A median time that grew by more than this factor (and significantly) is a regression.
    pub time: f64,
}

impl Factors {
    /// Finite and ≥ 1 (an infinite factor would turn a check off).
    pub fn new(error: f64, time: f64) -> Result<Factors, String> {
        for (name, v) in [("--error-factor", error), ("--time-factor", time)] {
            if !(v.is_finite() && v >= 1.0) {
                return Err(format!("{name} {v}: accepted is a finite number ≥ 1"));
            }
        }
        Ok(Factors { error, time })
    }
}

impl Default for Factors {
    fn default() -> Factors {
        Factors { error: 10.0, time: 20.0 }
    }
}

/// A baseline: the summary and timing rows of a report directory.
#[derive(Debug, Clone, Default)]
pub struct Baseline {
    /// The baseline's folder.
    pub dir: String,
    /// Its `summary.csv`.
    pub summary: Vec<SummaryRow>,
    /// Its `timings.csv`.
    pub timings: Vec<TimingRow>,
}

fn read<T: for<'de> serde::Deserialize<'de>>(p: &Path) -> Result<Vec<T>, String> {
    let mut r = csv::Reader::from_path(p).map_err(|e| format!("{}: {e}", p.display()))?;
    let mut out = vec![];
    for (i, row) in r.deserialize().enumerate() {
        out.push(row.map_err(|e| format!("{}: line {}: {e}", p.display(), i + 2))?);
    }
    Ok(out)
}

impl Baseline {
    /// Read `summary.csv` (required) and `timings.csv` (optional) of `dir`; refuse error
    /// statistics that are negative or NaN, naming the file and line.
    pub fn read(dir: &Path) -> Result<Baseline, String> {
        let path = dir.join("summary.csv");
        let summary: Vec<SummaryRow> = read(&path)?;
        for (i, r) in summary.iter().enumerate() {
            for (f, v) in [("err_max", r.err_max), ("err_p99", r.err_p99), ("err_median", r.err_median)] {
                if v.is_nan() || v < 0.0 {
                    return Err(format!("{}: line {}: field `{f}` = {v}: accepted is a number ≥ 0 (or inf)", path.display(), i + 2));
                }
            }
            if r.pass + r.fail + r.unconditioned != r.n {
                return Err(format!(
                    "{}: line {}: pass {} + fail {} + unconditioned {} ≠ n {}",
                    path.display(),
                    i + 2,
                    r.pass,
                    r.fail,
                    r.unconditioned,
                    r.n
                ));
            }
        }
        // A repeated key would let the last row win and hide a new failure.
        let mut seen: BTreeMap<GroupKey, usize> = BTreeMap::new();
        for (i, r) in summary.iter().enumerate() {
            if let Some(first) = seen.insert(r.key(), i + 2) {
                return Err(format!(
                    "{}: line {}: the row `{}` repeats line {first}; a baseline holds each key once",
                    path.display(),
                    i + 2,
                    r.key()
                ));
            }
        }
        let tp = dir.join("timings.csv");
        let timings: Vec<TimingRow> = if tp.exists() { read(&tp)? } else { vec![] };
        for (i, t) in timings.iter().enumerate() {
            for (f, v) in [("ns_median", t.ns_median), ("ns_p10", t.ns_p10), ("ns_p90", t.ns_p90)] {
                if !v.is_finite() || v < 0.0 {
                    return Err(format!("{}: line {}: field `{f}` = {v}: accepted is a finite number of ns ≥ 0", tp.display(), i + 2));
                }
            }
        }
        Ok(Baseline { dir: dir.display().to_string(), summary, timings })
    }
}

fn change(kind: Kind, key: SeriesKey, base: String, new: String, ratio: f64) -> Change {
    Change { kind, key, base, new, ratio, p_value: f64::NAN }
}

/// The regressions and improvements of (summary, timings) against `base`.
pub fn compare(base: &Baseline, summary: &[SummaryRow], timings: &[TimingRow], f: Factors) -> Changes {
    let bmap: BTreeMap<GroupKey, &SummaryRow> = base.summary.iter().map(|r| (r.key(), r)).collect();
    let nmap: BTreeMap<GroupKey, &SummaryRow> = summary.iter().map(|r| (r.key(), r)).collect();
    let mut out = vec![];
    let fails = |r: &SummaryRow| format!("{} of {} fail", r.fail, r.n);
    for r in summary {
        let k = r.key();
        let sk = || SeriesKey::Error(k.clone());
        match bmap.get(&k) {
            None if r.fail > 0 => out.push(change(Kind::NewFailure, sk(), "absent".into(), fails(r), f64::INFINITY)),
            None => {}
            Some(b) => {
                if r.fail > b.fail {
                    out.push(change(Kind::NewFailure, sk(), fails(b), fails(r), r.fail as f64 / b.fail as f64));
                } else if r.fail < b.fail {
                    out.push(change(Kind::Fixed, sk(), fails(b), fails(r), r.fail as f64 / b.fail as f64));
                }
                let (x, y) = (b.err_max.max(ERROR_FLOOR), r.err_max.max(ERROR_FLOOR));
                let grew = y > f.error * x || (r.err_max.is_nan() && !b.err_max.is_nan());
                let shrank = x > f.error * y;
                // "nonzero" rows measure a magnitude that should stay large, not an error.
                if r.metric.is_error() && (grew || shrank) {
                    let kind = if grew { Kind::ErrorGrowth } else { Kind::ErrorShrink };
                    out.push(change(kind, sk(), sig3(b.err_max), sig3(r.err_max), y / x));
                }
            }
        }
    }
    for (k, b) in &bmap {
        if !nmap.contains_key(k) {
            out.push(change(Kind::Missing, SeriesKey::Error(k.clone()), format!("{} checks", b.n), "absent".into(), f64::NAN));
        }
    }
    let tmap: BTreeMap<TimingKey, &TimingRow> = TimingKey::of_rows(&base.timings).into_iter().zip(&base.timings).collect();
    for (k, t) in TimingKey::of_rows(timings).into_iter().zip(timings) {
        let Some(b) = tmap.get(&k) else { continue };
        // A median of a handful of rays (a sweep family has one ray per surface) is
        // one preemption away from a 50× outlier: only rows with enough rays count.
        if t.n < MIN_TIMING_RAYS || b.n < MIN_TIMING_RAYS {
            continue;
        }
        let ratio = t.ns_median / b.ns_median;
        let kind = if ratio > f.time {
            Kind::Slowdown
        } else if ratio < 1.0 / f.time {
            Kind::Speedup
        } else {
            continue;
        };
        let (rb, rn) = (b.round_samples(), t.round_samples());
        let p = if rb.len() >= 2 && rn.len() >= 2 {
            surfbench_core::numeric::mann_whitney::u_test(&rb, &rn).map_or(f64::NAN, |u| u.p)
        } else {
            f64::NAN
        };
        // Not significant: the rounds overlap too much to call it a change of the method.
        if p >= ALPHA {
            continue;
        }
        let mut c = change(kind, SeriesKey::Time(k), crate::numeric::ns_text(b.ns_median), crate::numeric::ns_text(t.ns_median), ratio);
        c.p_value = p;
        out.push(c);
    }
    let (regressions, improvements) = out.into_iter().partition(|c| c.kind.is_regression());
    Changes { regressions, improvements }
}

/// A baseline and the factors to judge a run against it.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The baseline.
    pub baseline: Baseline,
    /// The regression factors.
    pub factors: Factors,
}

/// Compare report directory `new` (its `summary.csv`, `timings.csv`) with `base`.
pub fn compare_dirs(base: &Path, new: &Path, f: Factors) -> Result<Changes, String> {
    let b = Baseline::read(base)?;
    let n = Baseline::read(new)?;
    Ok(compare(&b, &n.summary, &n.timings, f))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rows::Metric;

    fn row(fail: usize, err: f64) -> SummaryRow {
        SummaryRow {
            case: "c".into(),
            label: "4.1b".parse().unwrap(),
            method: "autodiff".into(),
            oracle: crate::rows::Oracle::ClosedForm,
            metric: Metric::Rel,
            n: 10,
            pass: 10 - fail,
            fail,
            err_max: err,
            err_p99: err,
            err_median: err,
            worst_input: String::new(),
            worst_surface: String::new(),
            repro: String::new(),
            unconditioned: 0,
        }
    }

    #[test]
    fn regressions_and_their_ratios() {
        let base = Baseline { dir: "b".into(), summary: vec![row(0, 1e-16)], timings: vec![] };
        let f = Factors::default();
        assert_eq!(compare(&base, &[row(0, 3e-16)], &[], f), Changes::default(), "below the 4ε floor");
        let r = compare(&base, &[row(2, 1e-12)], &[], f).regressions;
        assert_eq!(r.iter().map(|x| x.kind).collect::<Vec<_>>(), [Kind::NewFailure, Kind::ErrorGrowth]);
        assert!((r[1].ratio - 1e-12 / ERROR_FLOOR).abs() < 1e-6 * r[1].ratio);
        assert_eq!(r[1].base, "1.00e-16");
        assert_eq!(compare(&base, &[], &[], f).regressions[0].kind, Kind::Missing);
        // The other way round: improvements, and no regression.
        let back = Baseline { dir: "b".into(), summary: vec![row(2, 1e-12)], timings: vec![] };
        let c = compare(&back, &[row(0, 1e-16)], &[], f);
        assert!(c.regressions.is_empty());
        assert_eq!(c.improvements.iter().map(|x| x.kind).collect::<Vec<_>>(), [Kind::Fixed, Kind::ErrorShrink]);
        assert!(Factors::new(f64::INFINITY, 20.0).is_err() && Factors::new(0.5, 20.0).is_err());
    }

    fn timing(median: f64, rounds: [f64; 8]) -> TimingRow {
        TimingRow {
            case: "c".into(),
            formula: crate::geom::formula::Formula::parse("3.1").unwrap(),
            surface: "s".parse().unwrap(),
            method: "m".into(),
            n: 64,
            ns_median: median,
            ns_p10: median,
            ns_p90: median,
            family: crate::rows::timing::RayFamily::Random,
            rounds,
        }
    }

    #[test]
    fn a_time_change_counts_only_when_the_rounds_differ_significantly() {
        let f = Factors { error: 10.0, time: 2.0 };
        let slow = [300.0, 310.0, 290.0, 305.0, 295.0, 302.0, 298.0, 301.0];
        let fast = [100.0, 103.0, 97.0, 101.0, 99.0, 102.0, 98.0, 104.0];
        let base = Baseline { dir: "b".into(), summary: vec![], timings: vec![timing(100.0, fast)] };
        let c = compare(&base, &[], &[timing(300.0, slow)], f);
        assert_eq!(c.regressions.len(), 1, "{c:?}");
        assert_eq!(c.regressions[0].kind, Kind::Slowdown);
        assert!((c.regressions[0].p_value - 2.0 / 12870.0).abs() < 1e-12, "{}", c.regressions[0].p_value);
        assert_eq!((c.regressions[0].base.as_str(), c.regressions[0].new.as_str()), ("100 ns", "300 ns"));
        // The other way: a speedup, an improvement.
        let back = Baseline { dir: "b".into(), summary: vec![], timings: vec![timing(300.0, slow)] };
        assert_eq!(compare(&back, &[], &[timing(100.0, fast)], f).improvements[0].kind, Kind::Speedup);
        // The medians differ 3×, but the rounds overlap (one slow outlier round in the
        // baseline's favour and noise): not significant, no regression.
        let noisy = [100.0, 900.0, 95.0, 800.0, 110.0, 700.0, 105.0, 1000.0];
        let mixed = [300.0, 90.0, 850.0, 100.0, 750.0, 98.0, 650.0, 120.0];
        let base = Baseline { dir: "b".into(), summary: vec![], timings: vec![timing(100.0, noisy)] };
        assert!(compare(&base, &[], &[timing(300.0, mixed)], f).regressions.is_empty());
        // A baseline without rounds: the factor alone.
        let old = Baseline { dir: "b".into(), summary: vec![], timings: vec![timing(100.0, [f64::NAN; 8])] };
        let c = compare(&old, &[], &[timing(300.0, slow)], f);
        assert_eq!(c.regressions.len(), 1);
        assert!(c.regressions[0].p_value.is_nan());
    }
}
