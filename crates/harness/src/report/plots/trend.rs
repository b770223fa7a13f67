//! Trend plots: max error and median time against the date of each recorded run, with the
//! regressions (steps up) marked and labelled with the first commit after them.
//! `surfbench history trend` draws one plot per (formula, method), each series one (case,
//! oracle, metric) or (case, surface, family); the report's History section draws one plot
//! per series of the steps it lists ([`for_view`]), linked from the step table.

use super::chart::{self, Chart, Series};
use crate::history::view::{Found, TrendSeries, View};
use crate::history::SeriesKind;
use std::path::Path;

fn what(kind: SeriesKind) -> (&'static str, &'static str) {
    match kind {
        SeriesKind::Error => ("max error", "max error"),
        SeriesKind::Time => ("median time", "median ns per ray"),
    }
}

/// The chart of `series` (one or more of one kind) against date, regressions marked.
fn chart(kind: SeriesKind, title: String, series: &[(String, &TrendSeries)], found: &[Found]) -> Chart {
    let (_, y) = what(kind);
    let lines = series
        .iter()
        .map(|(name, s)| Series { name: name.clone(), points: s.points.iter().map(|p| (p.secs, p.value)).collect() })
        .collect();
    let mut c = Chart::new(title, "date of the run (UTC)", y, lines);
    c.x_dates = true;
    for f in found.iter().filter(|f| f.kind == kind && f.is_regression()) {
        let Some((_, s)) = series.iter().find(|(_, s)| s.key == f.key) else { continue };
        let Some(p) = s.points.iter().find(|p| p.run == f.run) else { continue };
        let why = if f.cases_changed { "case files changed".to_string() } else { f.commit.chars().take(8).collect() };
        c.marks.push((p.secs, f.step.after, format!("{} at {why}", crate::numeric::factor_text(f.step.factor()))));
    }
    c
}

/// The report's trend plots: `dir/trend-<k>.svg` and `.png` for the view's series (see
/// [`View::trend_stem`]).
pub fn for_view(dir: &Path, v: &View) -> anyhow::Result<()> {
    for s in &v.series {
        let Some(stem) = v.trend_stem(&s.key) else { continue };
        let (w, _) = what(s.kind);
        let last = s.points.last().map(|p| format!(" (now {})", p.commit.chars().take(8).collect::<String>())).unwrap_or_default();
        let c = chart(s.kind, format!("{w} of {}{last}", s.key), &[("this series".into(), s)], &v.steps);
        chart::write(dir, &stem, &c)?;
    }
    Ok(())
}

/// `surfbench history trend`: write the trend plots into `dir`; returns the file stems.
#[cfg(feature = "history")]
pub fn write(dir: &Path, store: &crate::history::Store, filter: Option<&glob::Pattern>) -> Result<Vec<String>, String> {
    use super::FACET;
    use crate::rows::image::file_stem;
    use std::collections::BTreeMap;
    let found = crate::history::view::steps(store, filter)?;
    let mut files = vec![];
    for kind in [SeriesKind::Error, SeriesKind::Time] {
        let all = crate::history::view::dated(store, kind, filter)?;
        // (formula, method) → its series.
        let mut groups: BTreeMap<(String, String), Vec<&TrendSeries>> = BTreeMap::new();
        for s in &all {
            groups.entry(s.key.formula_method()).or_default().push(s);
        }
        let (w, _) = what(kind);
        for ((formula, method), series) in groups {
            let parts: Vec<&[&TrendSeries]> = series.chunks(FACET).collect();
            for (i, part) in parts.iter().enumerate() {
                let tag = if kind == SeriesKind::Error { "error" } else { "time" };
                let stem = file_stem(&if parts.len() == 1 {
                    format!("{tag}-{formula}-{method}")
                } else {
                    format!("{tag}-{formula}-{method}-{}", i + 1)
                });
                let named: Vec<(String, &TrendSeries)> = part.iter().map(|s| (s.key.series_name(), *s)).collect();
                let title = format!(
                    "{w} of {method} ({formula}) against date{}",
                    if parts.len() > 1 { format!(", part {} of {}", i + 1, parts.len()) } else { String::new() }
                );
                chart::write(dir, &stem, &chart(kind, title, &named, &found)).map_err(|e| e.to_string())?;
                files.push(stem);
            }
        }
    }
    Ok(files)
}
