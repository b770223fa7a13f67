//! What the report shows of the history: the last runs, sparklines of the headline
//! figures, and the step changes found in every series.

use super::steps::Step;
#[cfg(feature = "history")]
use super::steps::{detect, Detector};
#[cfg(feature = "history")]
use super::Store;
use super::{RunInfo, SeriesKind};

/// A step found in one series.
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    pub kind: SeriesKind,
    pub key: String,
    pub step: Step,
    /// The first run after the step, and its commit.
    pub run: i64,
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
    pub total_runs: usize,
    /// Steps in every series, the newest first.
    pub steps: Vec<Found>,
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
    Ok(View { total_runs: all.len(), runs: all.into_iter().take(last).collect(), steps: steps(store, None)? })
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
