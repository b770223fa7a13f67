//! Sweep families (`[[rays.sweep]]`): the error of each intersection method against the
//! sweep parameter k, and each method's breakdown point — the first k where its error
//! exceeds 1e-12 and 1e-6 relative — plus its missed and spurious hits.

use crate::rows::{Check, Metric};
use crate::spec::names::Sweep;
use serde::Serialize;
use std::collections::HashMap;

/// The documented breakdown thresholds (relative t error).
pub const THRESHOLDS: [f64; 2] = [1e-12, 1e-6];

/// One point of a sweep (a row of `sweeps.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    /// The case.
    pub case: String,
    /// The surface (a `vary` family by its base name).
    pub surface: String,
    #[serde(serialize_with = "display")]
    /// The sweep family.
    pub sweep: Sweep,
    /// The ray method.
    pub method: String,
    /// The sweep parameter k (no value, an empty field, for the grazing family's `tangent`
    /// and `outside` rays).
    #[serde(serialize_with = "crate::rows::missing::ser")]
    pub k: f64,
    /// The point's label (the sweep's own name of k, e.g. `tangent`).
    pub label: String,
    /// The relative error of t.
    pub t_rel: f64,
    #[serde(serialize_with = "crate::rows::missing::ser")]
    /// The share of the point's rays with a wrong hit count (no value: not counted).
    pub misclassified: f64,
}

fn display<S: serde::Serializer>(x: &Sweep, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&x.to_string())
}

pub(crate) const SWEEP_COLUMNS: [&str; 8] = ["case", "surface", "sweep", "method", "k", "label", "t_rel", "misclassified"];

/// Sweep points from the rows of sweep inputs.
pub fn points(checks: &[Check]) -> Vec<SweepPoint> {
    type Key = (String, String, String, String, String, usize);
    let mut map: HashMap<Key, SweepPoint> = HashMap::new();
    let mut order = vec![];
    for c in checks {
        // Ray classes have no parameter: they are counted per class, not plotted against k.
        let Some(tag) = c.sweep.filter(|t| t.sweep.has_parameter()) else {
            continue;
        };
        let surface = c.subject.base();
        let label = tag.at.to_string();
        let key = (c.case.clone(), surface.clone(), tag.sweep.to_string(), c.method.to_string(), label.clone(), c.sample);
        let p = map.entry(key.clone()).or_insert_with(|| {
            order.push(key);
            SweepPoint {
                case: c.case.clone(),
                surface,
                sweep: tag.sweep,
                method: c.method.to_string(),
                k: tag.at.k().unwrap_or(f64::NAN),
                label,
                t_rel: f64::NAN,
                misclassified: f64::NAN,
            }
        });
        match c.metric {
            Metric::TRel => p.t_rel = c.error,
            Metric::Misclassified => p.misclassified = c.error,
            _ => {}
        }
    }
    order.into_iter().map(|k| map.remove(&k).expect("present")).collect()
}

/// One breakdown row: per (case, surface, sweep, method).
#[derive(Debug, Clone, PartialEq)]
pub struct Breakdown {
    /// The case.
    pub case: String,
    /// The surface.
    pub surface: String,
    /// The sweep family.
    pub sweep: Sweep,
    /// The ray method.
    pub method: String,
    /// First k with error > THRESHOLDS[i] (None: never within the sweep).
    pub first: [Option<f64>; 2],
    /// Smallest k from which the error stays > THRESHOLDS[i] to the end of the sweep
    /// (None: it recovers by the last k). Differs from `first` when an isolated point, such
    /// as an origin on the surface, fails early.
    pub sustained: [Option<f64>; 2],
    /// The share of rays with a missed or spurious hit over the sweep.
    pub missed_or_spurious: f64,
}

/// Breakdown points from sweep points.
pub fn breakdowns(p: &[SweepPoint]) -> Vec<Breakdown> {
    let mut out: Vec<Breakdown> = vec![];
    // Per breakdown row: (k, bad at each threshold), for the sustained breakdown.
    let mut seen: Vec<Vec<(f64, [bool; 2])>> = vec![];
    for x in p {
        let i = match out.iter().position(|b| b.case == x.case && b.surface == x.surface && b.sweep == x.sweep && b.method == x.method) {
            Some(i) => i,
            None => {
                out.push(Breakdown {
                    case: x.case.clone(),
                    surface: x.surface.clone(),
                    sweep: x.sweep,
                    method: x.method.clone(),
                    first: [None, None],
                    sustained: [None, None],
                    missed_or_spurious: 0.0,
                });
                seen.push(vec![]);
                out.len() - 1
            }
        };
        if x.k.is_finite() {
            seen[i].push((x.k, THRESHOLDS.map(|th| !(x.t_rel <= th))));
        }
        let b = &mut out[i];
        if x.misclassified.is_finite() {
            b.missed_or_spurious += x.misclassified;
        }
        if x.k.is_finite() {
            for (j, th) in THRESHOLDS.iter().enumerate() {
                let bad = !(x.t_rel <= *th);
                if bad && b.first[j].is_none_or(|f| x.k < f) {
                    b.first[j] = Some(x.k);
                }
            }
        }
    }
    for (b, pts) in out.iter_mut().zip(seen.iter_mut()) {
        pts.sort_by(|a, c| a.0.total_cmp(&c.0));
        for j in 0..THRESHOLDS.len() {
            // Walk back from the last k while the points stay bad.
            let mut from = None;
            for (k, bad) in pts.iter().rev() {
                if !bad[j] {
                    break;
                }
                from = Some(*k);
            }
            b.sustained[j] = from;
        }
    }
    out
}
