//! The nightly comparison: a new report against a baseline. New failures, errors that
//! grew past a factor, and slowdowns past a (generous) factor are regressions.

use crate::rows::summary::SummaryRow;
use crate::rows::TimingRow;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// Errors at or below this are treated as equal to it before taking ratios: a baseline
/// error of exactly 0 must not make a new rounding error a regression. 4ε, a few roundings
/// of a relative error or an angle in radians (the metrics compared here).
pub const ERROR_FLOOR: f64 = 4.0 * f64::EPSILON;

/// Timing rows with fewer rays than this (in the baseline or the new run) are not compared.
pub const MIN_TIMING_RAYS: usize = 16;

/// One regression (a row of `compare.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Regression {
    /// `new-failure`, `error-growth`, `slowdown`, `missing`.
    pub kind: String,
    pub key: String,
    pub base: String,
    pub new: String,
}

fn key(r: &SummaryRow) -> String {
    format!(
        "{} | {} | {} | {} | {}",
        r.case, r.formula, r.method, r.oracle, r.metric
    )
}

fn read<T: for<'de> serde::Deserialize<'de>>(p: &Path) -> anyhow::Result<Vec<T>> {
    let mut r = csv::Reader::from_path(p).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
    let mut out = vec![];
    for (i, row) in r.deserialize().enumerate() {
        out.push(row.map_err(|e| anyhow::anyhow!("{}: line {}: {e}", p.display(), i + 2))?);
    }
    Ok(out)
}

/// Compare NEW against BASE (directories with `summary.csv`, optionally `timings.csv`).
pub fn compare(
    base: &Path,
    new: &Path,
    error_factor: f64,
    time_factor: f64,
) -> anyhow::Result<Vec<Regression>> {
    let b: Vec<SummaryRow> = read(&base.join("summary.csv"))?;
    let n: Vec<SummaryRow> = read(&new.join("summary.csv"))?;
    let bmap: BTreeMap<String, &SummaryRow> = b.iter().map(|r| (key(r), r)).collect();
    let nmap: BTreeMap<String, &SummaryRow> = n.iter().map(|r| (key(r), r)).collect();
    let mut out = vec![];
    for r in &n {
        let k = key(r);
        match bmap.get(&k) {
            None => {
                if r.fail > 0 {
                    out.push(Regression {
                        kind: "new-failure".into(),
                        key: k,
                        base: "absent".into(),
                        new: format!("{} of {} fail", r.fail, r.n),
                    });
                }
            }
            Some(bb) => {
                if r.fail > bb.fail {
                    out.push(Regression {
                        kind: "new-failure".into(),
                        key: k.clone(),
                        base: format!("{} of {} fail", bb.fail, bb.n),
                        new: format!("{} of {} fail", r.fail, r.n),
                    });
                }
                let grew = |x: f64, y: f64| {
                    y.max(ERROR_FLOOR) > error_factor * x.max(ERROR_FLOOR)
                        || (y.is_nan() && !x.is_nan())
                };
                // "nonzero" rows measure a magnitude that should stay large, not an error.
                if r.metric.is_error() && grew(bb.err_max, r.err_max) {
                    out.push(Regression {
                        kind: "error-growth".into(),
                        key: k,
                        base: format!("{:e}", bb.err_max),
                        new: format!("{:e}", r.err_max),
                    });
                }
            }
        }
    }
    for (k, bb) in &bmap {
        if !nmap.contains_key(k) {
            out.push(Regression {
                kind: "missing".into(),
                key: k.clone(),
                base: format!("{} checks", bb.n),
                new: "absent".into(),
            });
        }
    }
    if base.join("timings.csv").exists() && new.join("timings.csv").exists() {
        let bt: Vec<TimingRow> = read(&base.join("timings.csv"))?;
        let nt: Vec<TimingRow> = read(&new.join("timings.csv"))?;
        let tk = |t: &TimingRow| format!("{} | {} | {}:{} | {}", t.case, t.formula, t.surface, t.method, t.family);
        let bmap: BTreeMap<String, &TimingRow> = bt.iter().map(|t| (tk(t), t)).collect();
        for t in &nt {
            if let Some(b) = bmap.get(&tk(t)) {
                // A median of a handful of rays (a sweep family has one ray per surface) is
                // one preemption away from a 50× outlier: only rows with enough rays count.
                if t.n < MIN_TIMING_RAYS || b.n < MIN_TIMING_RAYS {
                    continue;
                }
                if t.ns_median > time_factor * b.ns_median {
                    out.push(Regression {
                        kind: "slowdown".into(),
                        key: tk(t),
                        base: format!("{:.0} ns", b.ns_median),
                        new: format!("{:.0} ns", t.ns_median),
                    });
                }
            }
        }
    }
    Ok(out)
}

/// `compare.md`.
pub fn markdown(base: &Path, new: &Path, regs: &[Regression], ef: f64, tf: f64) -> String {
    let mut s = format!(
        "# surfbench compare\n\nbase: `{}`, new: `{}`; error factor {ef}, time factor {tf}.\n\n",
        base.display(),
        new.display()
    );
    if regs.is_empty() {
        s.push_str("No regressions.\n");
        return s;
    }
    let _ = writeln!(s, "{} regressions.\n\n| kind | case · formula · method · oracle · metric | base | new |\n|---|---|---|---|", regs.len());
    for r in regs {
        let _ = writeln!(s, "| {} | {} | {} | {} |", r.kind, r.key, r.base, r.new);
    }
    s
}
