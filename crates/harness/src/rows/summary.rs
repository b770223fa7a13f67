//! The rows of `summary.csv`: per (case, formula, method, oracle, metric), the counts and
//! error statistics. The nightly comparison reads these (and old baselines).

use crate::rows::metric::Metric;
use serde::{Deserialize, Serialize};

/// One row of `summary.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    pub case: String,
    pub formula: String,
    pub method: String,
    pub oracle: String,
    #[serde(with = "metric_name")]
    pub metric: Metric,
    pub n: usize,
    pub pass: usize,
    pub fail: usize,
    pub err_max: f64,
    pub err_p99: f64,
    pub err_median: f64,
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

pub const SUMMARY_COLUMNS: [&str; 15] = [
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

mod metric_name {
    use crate::rows::metric::Metric;
    pub fn serialize<S: serde::Serializer>(m: &Metric, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(m.name())
    }
    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Metric, D::Error> {
        let s: String = serde::Deserialize::deserialize(d)?;
        Metric::parse(&s).ok_or_else(|| serde::de::Error::custom(format!("unknown metric `{s}`")))
    }
}
