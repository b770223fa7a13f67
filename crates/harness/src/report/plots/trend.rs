//! `surfbench history trend`: max error and median time against run, one plot per
//! (formula, method), each series one (case, oracle, metric) or (case, surface, family), with
//! the regressions (steps up) marked. PNG and SVG.

use super::chart::{self, Chart, Series};
use super::FACET;
use crate::history::view::steps;
use crate::history::{SeriesKind, Store};
use crate::rows::image::file_stem;
use std::collections::BTreeMap;
use std::path::Path;

/// Write the trend plots into `dir`; returns the file stems written.
pub fn write(dir: &Path, store: &Store, filter: Option<&glob::Pattern>) -> Result<Vec<String>, String> {
    let found = steps(store, filter)?;
    let mut files = vec![];
    for kind in [SeriesKind::Error, SeriesKind::Time] {
        // (formula, method) → [(series name, key)].
        let mut groups: BTreeMap<(String, String), Vec<crate::history::Series>> = BTreeMap::new();
        for s in store.series(kind, filter)? {
            let parts: Vec<&str> = s.key.split(" | ").collect();
            let (formula, method) = match kind {
                SeriesKind::Error => (parts.get(1), parts.get(2)),
                SeriesKind::Time => (parts.get(1), parts.get(3)),
            };
            let (Some(f), Some(m)) = (formula, method) else { continue };
            groups.entry((f.to_string(), m.to_string())).or_default().push(s);
        }
        for ((formula, method), series) in groups {
            let what = match kind {
                SeriesKind::Error => "error",
                SeriesKind::Time => "time",
            };
            let parts: Vec<&[crate::history::Series]> = series.chunks(FACET).collect();
            for (i, part) in parts.iter().enumerate() {
                let stem = file_stem(&if parts.len() == 1 {
                    format!("{what}-{formula}-{method}")
                } else {
                    format!("{what}-{formula}-{method}-{}", i + 1)
                });
                let name = |key: &str| {
                    let p: Vec<&str> = key.split(" | ").collect();
                    match kind {
                        SeriesKind::Error => format!("{} {} {}", p[0], p.get(3).unwrap_or(&""), p.get(4).unwrap_or(&"")),
                        SeriesKind::Time => format!("{} {} {}", p[0], p.get(2).unwrap_or(&""), p.get(4).unwrap_or(&"")),
                    }
                };
                let chart_series: Vec<Series> = part
                    .iter()
                    .map(|s| Series { name: name(&s.key), points: s.points.iter().map(|p| (p.0 as f64, p.2)).collect() })
                    .collect();
                let mut c = Chart::new(
                    format!(
                        "{} of {method} ({formula}) against run{}",
                        if kind == SeriesKind::Error { "max error" } else { "median time" },
                        if parts.len() > 1 { format!(", part {} of {}", i + 1, parts.len()) } else { String::new() }
                    ),
                    "run",
                    if kind == SeriesKind::Error { "max error" } else { "median ns per ray" },
                    chart_series,
                );
                for f in found.iter().filter(|f| f.kind == kind && f.is_regression() && part.iter().any(|s| s.key == f.key)) {
                    c.marks.push((
                        f.run as f64,
                        f.step.after,
                        format!("×{:.1} at {}", f.step.factor(), f.commit.chars().take(8).collect::<String>()),
                    ));
                }
                chart::write(dir, &stem, &c).map_err(|e| e.to_string())?;
                files.push(stem);
            }
        }
    }
    Ok(files)
}
