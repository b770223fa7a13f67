//! What the report shows of the history: the last runs, sparklines of the headline
//! figures, and the step changes found in every series.

use super::steps::Step;
#[cfg(feature = "history")]
use super::steps::{detect, Detector};
#[cfg(feature = "history")]
use super::Store;
use super::{RunInfo, SeriesKind};
use crate::rows::SeriesKey;

/// A step found in one series.
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    /// What the series measures.
    pub kind: SeriesKind,
    /// Which row it follows.
    pub key: SeriesKey,
    /// The step.
    pub step: Step,
    /// The first run after the step, and its commit.
    pub run: i64,
    /// That run's commit.
    pub commit: String,
    /// The case files changed between the run before the step and this one: the step is
    /// theirs, not the commit's.
    pub cases_changed: bool,
}

impl Found {
    /// A step up: an error or a time that grew (a regression).
    pub fn is_regression(&self) -> bool {
        self.step.after > self.step.before
    }
}

/// The history section's data.
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    /// The last runs, newest first.
    pub runs: Vec<RunInfo>,
    /// Runs recorded in all.
    pub total_runs: usize,
    /// Steps in every series, the newest first.
    pub steps: Vec<Found>,
    /// The series of the first [`SHOWN_STEPS`] steps, each once, in the order they are
    /// first named: the report draws each against date (`plots/trend-<k>.svg`, k from 1).
    pub series: Vec<TrendSeries>,
}

/// Steps the report lists (all are in `surfbench history steps`).
pub const SHOWN_STEPS: usize = 30;

/// One recorded series against date.
#[derive(Debug, Clone, PartialEq)]
pub struct TrendSeries {
    /// What the series measures.
    pub kind: SeriesKind,
    /// Which row it follows.
    pub key: SeriesKey,
    /// Its values, oldest run first.
    pub points: Vec<TrendPoint>,
}

/// One run's value of a series.
#[derive(Debug, Clone, PartialEq)]
pub struct TrendPoint {
    /// The run's id.
    pub run: i64,
    /// The run's start, seconds since the Unix epoch (UTC).
    pub secs: f64,
    /// The run's commit.
    pub commit: String,
    /// The series' value in that run.
    pub value: f64,
}

impl View {
    /// The file stem of the trend plot of `key` (`trend-<k>`), when the report draws one.
    pub fn trend_stem(&self, key: &SeriesKey) -> Option<String> {
        self.series.iter().position(|s| s.key == *key).map(|i| format!("trend-{}", i + 1))
    }
}

/// The series `store` holds under (kind, key) against the runs' dates.
#[cfg(feature = "history")]
pub fn dated(store: &Store, kind: SeriesKind, filter: Option<&glob::Pattern>) -> Result<Vec<TrendSeries>, String> {
    let dates: std::collections::HashMap<i64, f64> =
        store.list()?.into_iter().map(|r| (r.id, crate::rows::env::parse_rfc3339(&r.date).map_or(f64::NAN, |s| s as f64))).collect();
    Ok(store
        .series(kind, filter)?
        .into_iter()
        .map(|s| TrendSeries {
            kind,
            points: s
                .points
                .iter()
                .map(|p| TrendPoint { run: p.0, secs: dates.get(&p.0).copied().unwrap_or(f64::NAN), commit: p.1.clone(), value: p.2 })
                .collect(),
            key: s.key,
        })
        .collect())
}

/// How many runs a series is fitted over (the newest ones): O(n²) per series.
pub const WINDOW: usize = 200;

/// Every step in the series matching `filter`, newest first.
#[cfg(feature = "history")]
pub fn steps(store: &Store, filter: Option<&glob::Pattern>) -> Result<Vec<Found>, String> {
    let mut found = vec![];
    let hashes = store.cases_hashes()?;
    for kind in [SeriesKind::Error, SeriesKind::Time] {
        let d = match kind {
            SeriesKind::Error => Detector::ERROR,
            SeriesKind::Time => Detector::TIME,
        };
        for s in store.series(kind, filter)? {
            let pts = &s.points[s.points.len().saturating_sub(WINDOW)..];
            let values: Vec<f64> = pts.iter().map(|p| p.2).collect();
            for step in detect(&values, d) {
                let (run, commit) = (pts[step.at].0, pts[step.at].1.clone());
                let before = step.at.checked_sub(1).map(|i| pts[i].0);
                let cases_changed = before.is_some_and(|b| matches!((hashes.get(&b), hashes.get(&run)), (Some(x), Some(y)) if x != y));
                found.push(Found { kind, key: s.key.clone(), step, run, commit, cases_changed });
            }
        }
    }
    found.sort_by(|a, b| b.run.cmp(&a.run).then(a.key.cmp(&b.key)));
    Ok(found)
}

/// The view of the last `last` runs.
#[cfg(feature = "history")]
pub fn view(store: &Store, last: usize) -> Result<View, String> {
    let all = store.list()?;
    let steps = steps(store, None)?;
    let mut series: Vec<TrendSeries> = vec![];
    for kind in [SeriesKind::Error, SeriesKind::Time] {
        let wanted: Vec<&Found> = steps.iter().take(SHOWN_STEPS).filter(|f| f.kind == kind).collect();
        if wanted.is_empty() {
            continue;
        }
        for s in dated(store, kind, None)? {
            if wanted.iter().any(|f| f.key == s.key) {
                series.push(s);
            }
        }
    }
    // In the order the step table first names them.
    let order = |k: &SeriesKey| steps.iter().position(|f| f.key == *k).unwrap_or(usize::MAX);
    series.sort_by_key(|s| order(&s.key));
    Ok(View { total_runs: all.len(), runs: all.into_iter().take(last).collect(), steps, series })
}

/// A sparkline of values (oldest first): ▁▂▃▄▅▆▇█, scaled to their range.
pub fn sparkline(values: &[f64]) -> String {
    const BARS: [char; 8] = ['▁', '▂', '▃', '▄', '▅', '▆', '▇', '█'];
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let (lo, hi) = finite.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    values
        .iter()
        .map(|v| {
            if !v.is_finite() {
                '·'
            } else if hi > lo {
                BARS[(((v - lo) / (hi - lo)) * 7.0).round() as usize]
            } else {
                BARS[0]
            }
        })
        .collect()
}
