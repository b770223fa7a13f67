//! Speed–accuracy tables of the intersection methods, one per problem family, and the
//! recommendation generated from them.
//!
//! A problem family is a ray sweep of one case (`<case>/<sweep>`, over all its surfaces) or
//! the random and explicit rays of one surface (`<case>/<surface>`). Per method: the median
//! of its per-surface median ns, the median / p99 / max relative t error (statrs,
//! Hyndman–Fan 8; ∞ for a wrong hit count), and the failed rays (t or classification).
//! A method is on the front when no other method is both at least as fast and at least as
//! accurate in max error (a failed ray counts as ∞), and strictly better in one.

use crate::numeric::stats::summarize;
use crate::rows::{CheckTable, Label, Metric, RayFamily, Subject, TimingRow};
use crate::spec::names::Sweep;
use serde::{Deserialize, Serialize};

/// One row of `pareto.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoRow {
    /// The ray family.
    pub family: String,
    /// The ray method.
    pub method: String,
    /// Rays timed.
    pub rays: usize,
    #[serde(serialize_with = "crate::rows::missing::ser", deserialize_with = "crate::rows::missing::de")]
    /// Median ns per intersect call (no value: not timed).
    pub ns_median: f64,
    /// Median relative error of t.
    pub err_median: f64,
    /// 99th-percentile relative error of t.
    pub err_p99: f64,
    /// Largest relative error of t.
    pub err_max: f64,
    /// Rays with a missed or spurious hit.
    pub failures: usize,
    /// On the speed–accuracy front of its family.
    pub front: bool,
}

/// The columns of `pareto.csv`.
pub const COLUMNS: [&str; 9] = ["family", "method", "rays", "ns_median", "err_median", "err_p99", "err_max", "failures", "front"];

/// The family key of a row or timing: sweep families span the case's surfaces.
fn key(case: &str, surface_base: &str, fam: RayFamily) -> String {
    match fam {
        RayFamily::Random => format!("{case}/{surface_base}"),
        // A ray class is drawn per surface, like the random rays it refines.
        RayFamily::Sweep(s @ Sweep::Class(_)) => format!("{case}/{surface_base}/{s}"),
        RayFamily::Sweep(s) => format!("{case}/{s}"),
    }
}

fn family(sweep: Option<Sweep>) -> RayFamily {
    match sweep {
        Some(s) => RayFamily::Sweep(s),
        None => RayFamily::Random,
    }
}

fn ray_row(subject: &Subject, label: Label) -> bool {
    *subject != Subject::Solvers && label.formula().is_some_and(|f| f.is_intersection())
}

/// The tables, from intersection checks (§3: their group digests, and the failing rows kept
/// whole) and their timings.
pub fn tables(checks: &CheckTable, timings: &[TimingRow]) -> Vec<ParetoRow> {
    // (family, method) → (errors, failed rays)
    let mut groups: Vec<(String, String, Vec<f64>, usize)> = vec![];
    for c in checks.groups().iter().filter(|c| ray_row(&c.subject, c.label) && c.metric == Metric::TRel) {
        let fam = key(&c.case, &c.subject.base(), family(c.sweep));
        let method = c.method.to_string();
        let i = match groups.iter().position(|g| g.0 == fam && g.1 == method) {
            Some(i) => i,
            None => {
                groups.push((fam, method, vec![], 0));
                groups.len() - 1
            }
        };
        groups[i].2.extend_from_slice(&c.errors);
        groups[i].3 += c.fail;
    }
    // Classification failures count as failed rays too (one per ray at most).
    let t_failed: std::collections::HashSet<(&str, String, String, usize)> = checks
        .kept()
        .iter()
        .filter(|t| t.metric == Metric::TRel && t.pass.failed())
        .map(|t| (t.case.as_str(), t.subject.to_string(), t.method.to_string(), t.sample))
        .collect();
    for c in checks.kept().iter().filter(|c| ray_row(&c.subject, c.label) && c.metric == Metric::Misclassified && c.pass.failed()) {
        let fam = key(&c.case, &c.subject.base(), family(c.sweep.map(|t| t.sweep)));
        let k = (c.case.as_str(), c.subject.to_string(), c.method.to_string(), c.sample);
        if !t_failed.contains(&k) {
            let method = c.method.to_string();
            if let Some(g) = groups.iter_mut().find(|g| g.0 == fam && g.1 == method) {
                g.3 += 1;
            }
        }
    }
    let mut rows: Vec<ParetoRow> = groups
        .into_iter()
        .map(|(family, method, errs, failures)| {
            let mut ns: Vec<f64> = timings
                .iter()
                .filter(|t| t.method == method && key(&t.case, &t.surface.base, t.family) == family)
                .map(|t| t.ns_median)
                .collect();
            ns.sort_by(f64::total_cmp);
            let sm = summarize(&errs);
            ParetoRow {
                family,
                method,
                rays: errs.len(),
                ns_median: ns.get(ns.len() / 2).copied().unwrap_or(f64::NAN),
                err_median: sm.median,
                err_p99: sm.p99,
                err_max: sm.max,
                failures,
                front: false,
            }
        })
        .collect();
    mark_front(&mut rows);
    rows
}

/// The error a method is ranked by on the front: its max relative t error, ∞ when a ray
/// failed (a wrong hit count or a misclassified hit).
pub fn front_error(r: &ParetoRow) -> f64 {
    if r.failures > 0 {
        f64::INFINITY
    } else {
        r.err_max
    }
}

/// Mark the front within each family (median ns against the max error, see [`front_error`]).
pub fn mark_front(rows: &mut [ParetoRow]) {
    for i in 0..rows.len() {
        let (ei, ni) = (front_error(&rows[i]), rows[i].ns_median);
        let dominated = (0..rows.len()).any(|j| {
            let (ej, nj) = (front_error(&rows[j]), rows[j].ns_median);
            j != i && rows[j].family == rows[i].family && nj <= ni && ej <= ei && (nj < ni || ej < ei)
        });
        rows[i].front = !dominated && ei.is_finite() && ni.is_finite();
    }
}

/// The accuracy needs the recommendation answers (max relative t error, no failed ray).
pub const NEEDS: [f64; 2] = [1e-12, 1e-6];

/// The fastest method of `family` whose max error is ≤ `need` with no failed ray.
pub fn fastest_within<'a>(rows: &'a [ParetoRow], family: &str, need: f64) -> Option<&'a ParetoRow> {
    rows.iter()
        .filter(|r| r.family == family && r.err_max <= need && r.failures == 0)
        .filter(|r| r.ns_median.is_finite())
        .min_by(|a, b| a.ns_median.total_cmp(&b.ns_median))
}

/// For a sweep family that no method meets over its whole range: the method whose
/// sustained breakdown at `NEEDS[j]` (the k from which it stays above the need) comes
/// latest, minimum over the family's surfaces, ties to the faster; with that k (None: on
/// every surface it recovers, so its failures are isolated points such as k = 0).
pub fn holds_furthest<'a>(
    rows: &'a [ParetoRow],
    breakdowns: &[crate::analysis::sweeps::Breakdown],
    family: &str,
    j: usize,
) -> Option<(&'a ParetoRow, Option<f64>)> {
    let first = |m: &str| -> Option<Option<f64>> {
        let mine: Vec<Option<f64>> =
            breakdowns.iter().filter(|b| b.method == m && format!("{}/{}", b.case, b.sweep) == family).map(|b| b.sustained[j]).collect();
        if mine.is_empty() {
            return None;
        }
        // The earliest breakdown over the surfaces (None = never).
        Some(mine.into_iter().fold(None, |acc: Option<f64>, k| match (acc, k) {
            (None, k) => k,
            (a, None) => a,
            (Some(a), Some(b)) => Some(a.min(b)),
        }))
    };
    let key = |k: Option<f64>| k.unwrap_or(f64::INFINITY);
    rows.iter()
        .filter(|r| r.family == family)
        .filter_map(|r| first(&r.method).map(|k| (r, k)))
        .max_by(|a, b| key(a.1).total_cmp(&key(b.1)).then(b.0.ns_median.total_cmp(&a.0.ns_median)))
}

/// What to use in one family for one accuracy need.
#[derive(Debug, Clone, PartialEq)]
pub enum Choice {
    /// The fastest method within the need on every ray, and its median ns.
    Fastest(String, f64),
    /// No method meets it on every ray of the sweep; this one holds it furthest (the k from
    /// which it stays above; None: it fails only at isolated points).
    HoldsFurthest(String, Option<f64>),
    /// None of the methods run here meets it.
    None,
}

/// The recommendation for one family: a choice per need of [`NEEDS`].
#[derive(Debug, Clone, PartialEq)]
pub struct Recommendation {
    /// The ray family.
    pub family: String,
    /// Per accuracy need (its max error), the method chosen.
    pub choices: Vec<(f64, Choice)>,
}

/// One recommendation per family with more than one method.
pub fn recommendation(rows: &[ParetoRow], breakdowns: &[crate::analysis::sweeps::Breakdown]) -> Vec<Recommendation> {
    let fams = crate::numeric::unique(rows.iter().map(|r| r.family.as_str()));
    fams.iter()
        .filter(|f| rows.iter().filter(|r| &r.family == *f).count() > 1)
        .map(|f| Recommendation {
            family: f.to_string(),
            choices: NEEDS
                .iter()
                .enumerate()
                .map(|(j, need)| {
                    let c = match fastest_within(rows, f, *need) {
                        Some(r) => Choice::Fastest(r.method.clone(), r.ns_median),
                        None => match holds_furthest(rows, breakdowns, f, j) {
                            Some((r, k)) => Choice::HoldsFurthest(r.method.clone(), k),
                            None => Choice::None,
                        },
                    };
                    (*need, c)
                })
                .collect(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(family: &str, method: &str, ns: f64, p99: f64, max: f64, failures: usize) -> ParetoRow {
        ParetoRow {
            family: family.into(),
            method: method.into(),
            rays: 10,
            ns_median: ns,
            err_median: p99 / 10.0,
            err_p99: p99,
            err_max: max,
            failures,
            front: false,
        }
    }

    #[test]
    fn front_and_recommendation() {
        let mut rows = vec![
            row("f", "fast-rough", 10.0, 1e-8, 1e-7, 0),
            row("f", "slow-exact", 100.0, 1e-16, 1e-15, 0),
            row("f", "slow-rough", 200.0, 1e-8, 1e-7, 0),
            row("f", "fast-broken", 5.0, f64::INFINITY, f64::INFINITY, 3),
        ];
        mark_front(&mut rows);
        let front: Vec<bool> = rows.iter().map(|r| r.front).collect();
        assert_eq!(front, [true, true, false, false]);
        assert_eq!(fastest_within(&rows, "f", 1e-12).map(|r| r.method.as_str()), Some("slow-exact"));
        assert_eq!(fastest_within(&rows, "f", 1e-6).map(|r| r.method.as_str()), Some("fast-rough"));
        let rec = recommendation(&rows, &[]);
        assert_eq!(rec.len(), 1);
        assert_eq!(rec[0].choices[0], (1e-12, Choice::Fastest("slow-exact".into(), 100.0)));
        assert_eq!(rec[0].choices[1], (1e-6, Choice::Fastest("fast-rough".into(), 10.0)));
        rows[1].failures = 1;
        assert_eq!(recommendation(&rows, &[])[0].choices[0].1, Choice::None);
        // In a sweep family, the method that breaks latest is named.
        let b = |m: &str, k: Option<f64>| crate::analysis::sweeps::Breakdown {
            case: "c".into(),
            surface: "s".into(),
            sweep: "pair-gap".parse().unwrap(),
            method: m.into(),
            first: [k, k],
            sustained: [k, k],
            missed_or_spurious: 0.0,
        };
        for r in rows.iter_mut() {
            r.family = "c/pair-gap".into();
        }
        let bd = [b("fast-rough", Some(3.0)), b("slow-exact", Some(7.0)), b("slow-rough", Some(5.0))];
        let (r, k) = holds_furthest(&rows, &bd, "c/pair-gap", 0).unwrap();
        assert_eq!((r.method.as_str(), k), ("slow-exact", Some(7.0)));
    }
}
