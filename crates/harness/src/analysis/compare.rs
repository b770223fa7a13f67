//! The nightly comparison: a report against a baseline. New failures, errors that grew past
//! a factor, slowdowns past a (generous) factor, and rows that disappeared are regressions.

use crate::rows::summary::SummaryRow;
use crate::rows::TimingRow;
use std::collections::BTreeMap;
use std::path::Path;

/// Errors at or below this are treated as equal to it before taking ratios: a baseline
/// error of exactly 0 must not make a new rounding error a regression. 4ε, a few roundings
/// of a relative error or an angle in radians (the metrics compared here).
pub const ERROR_FLOOR: f64 = 4.0 * f64::EPSILON;

/// Timing rows with fewer rays than this (in the baseline or the new run) are not compared.
pub const MIN_TIMING_RAYS: usize = 16;

/// The kinds of regression.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    NewFailure,
    ErrorGrowth,
    Slowdown,
    Missing,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::NewFailure => "new-failure",
            Kind::ErrorGrowth => "error-growth",
            Kind::Slowdown => "slowdown",
            Kind::Missing => "missing",
        }
    }
}

/// One regression (a row of `compare.csv`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Regression {
    pub kind: Kind,
    /// `case | formula | method | oracle | metric`, or for timings `case | formula | surface:method | family`.
    pub key: String,
    pub base: String,
    pub new: String,
    /// new / base: failures, max error (floored) or median time; NaN for a missing row.
    pub ratio: f64,
}

pub const COLUMNS: [&str; 5] = ["kind", "key", "base", "new", "ratio"];

/// The factors beyond which a change is a regression.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factors {
    pub error: f64,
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
    pub dir: String,
    pub summary: Vec<SummaryRow>,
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
        let mut seen: BTreeMap<String, usize> = BTreeMap::new();
        for (i, r) in summary.iter().enumerate() {
            if let Some(first) = seen.insert(key(r), i + 2) {
                return Err(format!(
                    "{}: line {}: the row `{}` repeats line {first}; a baseline holds each key once",
                    path.display(),
                    i + 2,
                    key(r)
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

fn key(r: &SummaryRow) -> String {
    format!("{} | {} | {} | {} | {}", r.case, r.formula, r.method, r.oracle, r.metric)
}

fn tkey(t: &TimingRow) -> String {
    format!("{} | {} | {}:{} | {}", t.case, t.formula, t.surface, t.method, t.family)
}

/// The keys of timing rows, unique: a method timed beside each of several plugins (in the
/// same loop as each) has one row per item, in item order; its k-th row (k ≥ 2) is keyed
/// `… #k`, so base and new are compared occurrence by occurrence and a repeated row in a
/// baseline can never stand in for another.
fn tkeys(rows: &[TimingRow]) -> Vec<String> {
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    rows.iter()
        .map(|t| {
            let k = tkey(t);
            let n = seen.entry(k.clone()).or_default();
            *n += 1;
            if *n == 1 {
                k
            } else {
                format!("{k} #{n}")
            }
        })
        .collect()
}

/// The regressions of (summary, timings) against `base`.
pub fn compare(base: &Baseline, summary: &[SummaryRow], timings: &[TimingRow], f: Factors) -> Vec<Regression> {
    let bmap: BTreeMap<String, &SummaryRow> = base.summary.iter().map(|r| (key(r), r)).collect();
    let nmap: BTreeMap<String, &SummaryRow> = summary.iter().map(|r| (key(r), r)).collect();
    let mut out = vec![];
    for r in summary {
        let k = key(r);
        match bmap.get(&k) {
            None if r.fail > 0 => out.push(Regression {
                kind: Kind::NewFailure,
                key: k,
                base: "absent".into(),
                new: format!("{} of {} fail", r.fail, r.n),
                ratio: f64::INFINITY,
            }),
            None => {}
            Some(b) => {
                if r.fail > b.fail {
                    out.push(Regression {
                        kind: Kind::NewFailure,
                        key: k.clone(),
                        base: format!("{} of {} fail", b.fail, b.n),
                        new: format!("{} of {} fail", r.fail, r.n),
                        ratio: r.fail as f64 / b.fail as f64,
                    });
                }
                let (x, y) = (b.err_max.max(ERROR_FLOOR), r.err_max.max(ERROR_FLOOR));
                let grew = y > f.error * x || (r.err_max.is_nan() && !b.err_max.is_nan());
                // "nonzero" rows measure a magnitude that should stay large, not an error.
                if r.metric.is_error() && grew {
                    out.push(Regression {
                        kind: Kind::ErrorGrowth,
                        key: k,
                        base: format!("{:e}", b.err_max),
                        new: format!("{:e}", r.err_max),
                        ratio: y / x,
                    });
                }
            }
        }
    }
    for (k, b) in &bmap {
        if !nmap.contains_key(k) {
            out.push(Regression {
                kind: Kind::Missing,
                key: k.clone(),
                base: format!("{} checks", b.n),
                new: "absent".into(),
                ratio: f64::NAN,
            });
        }
    }
    let tmap: BTreeMap<String, &TimingRow> = tkeys(&base.timings).into_iter().zip(&base.timings).collect();
    for (k, t) in tkeys(timings).into_iter().zip(timings) {
        if let Some(b) = tmap.get(&k) {
            // A median of a handful of rays (a sweep family has one ray per surface) is
            // one preemption away from a 50× outlier: only rows with enough rays count.
            if t.n < MIN_TIMING_RAYS || b.n < MIN_TIMING_RAYS {
                continue;
            }
            if t.ns_median > f.time * b.ns_median {
                out.push(Regression {
                    kind: Kind::Slowdown,
                    key: k.clone(),
                    base: format!("{:.0} ns", b.ns_median),
                    new: format!("{:.0} ns", t.ns_median),
                    ratio: t.ns_median / b.ns_median,
                });
            }
        }
    }
    out
}

/// A baseline and the factors to judge a run against it.
#[derive(Debug, Clone)]
pub struct Comparison {
    pub baseline: Baseline,
    pub factors: Factors,
}

/// Compare report directory `new` (its `summary.csv`, `timings.csv`) with `base`.
pub fn compare_dirs(base: &Path, new: &Path, f: Factors) -> Result<Vec<Regression>, String> {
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
            formula: "4.1b".into(),
            method: "autodiff".into(),
            oracle: "closed-form".into(),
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
        assert!(compare(&base, &[row(0, 3e-16)], &[], f).is_empty(), "below the 4ε floor");
        let r = compare(&base, &[row(2, 1e-12)], &[], f);
        assert_eq!(r.iter().map(|x| x.kind).collect::<Vec<_>>(), [Kind::NewFailure, Kind::ErrorGrowth]);
        assert!((r[1].ratio - 1e-12 / ERROR_FLOOR).abs() < 1e-6 * r[1].ratio);
        assert_eq!(compare(&base, &[], &[], f)[0].kind, Kind::Missing);
        assert!(Factors::new(f64::INFINITY, 20.0).is_err() && Factors::new(0.5, 20.0).is_err());
    }
}
