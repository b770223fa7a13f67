//! The rows of `summary.csv`: per (case, formula, method, oracle, metric), the counts and
//! error statistics. The nightly comparison reads these (and old baselines).

use crate::rows::fields::{Label, MethodId, Oracle};
use crate::rows::key::GroupKey;
use crate::rows::metric::Metric;
use serde::{Deserialize, Serialize};

/// One row of `summary.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    /// The case.
    pub case: String,
    /// The `formula` column.
    #[serde(rename = "formula", with = "crate::rows::text::by_text")]
    pub label: Label,
    #[serde(with = "crate::rows::text::by_text")]
    /// The `method` column.
    pub method: MethodId,
    #[serde(with = "crate::rows::text::by_name")]
    /// The `oracle` column.
    pub oracle: Oracle,
    #[serde(with = "crate::rows::text::by_name")]
    /// The metric.
    pub metric: Metric,
    /// Check rows.
    pub n: usize,
    /// Rows that pass.
    pub pass: usize,
    /// Rows that fail.
    pub fail: usize,
    /// The largest error.
    pub err_max: f64,
    /// The 99th-percentile error.
    pub err_p99: f64,
    /// The median error.
    pub err_median: f64,
    /// The worst row's input, hex floats where it has numbers.
    pub worst_input: String,
    /// The surface (or section) of the worst row (absent in old baselines).
    #[serde(default)]
    pub worst_surface: String,
    /// A command that reruns the worst row's work item, for failing rows (else empty).
    #[serde(default)]
    pub repro: String,
    /// Rows whose tolerance is not finite: neither pass nor fail (absent in old baselines).
    #[serde(default)]
    pub unconditioned: usize,
}

pub(crate) const SUMMARY_COLUMNS: [&str; 15] = [
    "case",
    "formula",
    "method",
    "oracle",
    "metric",
    "n",
    "pass",
    "fail",
    "err_max",
    "err_p99",
    "err_median",
    "worst_input",
    "worst_surface",
    "repro",
    "unconditioned",
];

impl SummaryRow {
    /// The row's key (case, formula, method, oracle, metric).
    pub fn key(&self) -> GroupKey {
        GroupKey { case: self.case.clone(), label: self.label, method: self.method.clone(), oracle: self.oracle, metric: self.metric }
    }
}
