//! `summary.json` (also `surfbench run --format json`) as typed documents: totals, verdict,
//! environment, regressions, and per-formula and per-method figures. The JSON Schema in
//! `docs/summary.schema.json` is derived from these types ([`schema`]; a test keeps the
//! shipped file equal to it and validates a report against it).
//!
//! One convention for values, everywhere in the document: "no value" is `null`; an infinite
//! number is the string `"inf"` or `"-inf"` ([`Num`]); every other number is a JSON number.
//! Units: counts are numbers of checks (or rows, polynomials); errors are in the unit of their
//! row's `metric` (`rel`, `t-rel`, `residual`: relative, dimensionless; `angle`: radians;
//! `ulp`: units in the last place; the others: counts); times in seconds, memory in MiB.

use crate::analysis::compare::Kind;
use crate::analysis::Analysis;
use crate::numeric::stats::summarize;
use crate::rows::env::Environment;
use crate::rows::table::Group;
use crate::rows::{CheckTable, Results};
use schemars::JsonSchema;
use serde::Serialize;
use std::borrow::Cow;

/// The layout's version: bumped on every change a reader could trip on (1: the untyped
/// document before issue #34, with `"nan"` strings).
pub const SCHEMA_VERSION: u32 = 2;

/// A measured number: finite → a JSON number, ±∞ → `"inf"` / `"-inf"`, no value (NaN) → `null`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl Serialize for Num {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let x = self.0;
        if x.is_finite() {
            s.serialize_f64(x)
        } else if x.is_nan() {
            s.serialize_none()
        } else if x > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }
}

impl JsonSchema for Num {
    fn schema_name() -> Cow<'static, str> {
        "Num".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "A measured number: a JSON number when finite, the string \"inf\" or \"-inf\" when infinite, null when there is no value.",
            "anyOf": [{ "type": "number" }, { "enum": ["inf", "-inf"] }, { "type": "null" }]
        })
    }
}

/// The verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Every check passed (declared expected failures excepted), nothing regressed.
    Pass,
    /// A check failed unexpectedly, an expected failure passed, or a row regressed.
    Fail,
}

/// summary.json of a surfbench report: the verdict, the totals, the environment, the
/// comparison with a baseline, and error figures. Units: counts are numbers of checks;
/// errors (`err_*`) are in the unit of their row's `metric` (columns.csv lists each metric's
/// unit: rel, t-rel and residual are relative, angle is in radians, ulp in units in the
/// last place); `run_seconds` in seconds, `peak_rss_mb` in MiB. No value is null; an
/// infinite number is "inf" or "-inf".
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Summary {
    /// [`SCHEMA_VERSION`]: the version of this layout.
    pub schema_version: u32,
    /// surfbench's version.
    pub surfbench: String,
    /// PASS or FAIL, and why.
    pub status: Status,
    /// The exit status of the run: 0 pass, 1 fail.
    pub exit_code: i32,
    /// Where and how the run happened.
    pub environment: Environment,
    /// The check counts.
    pub totals: Totals,
    /// Per area of the lecture (formulas, intersections, solvers, Embree, exercises).
    pub areas: Vec<Area>,
    /// Failing groups not declared in `expect_fail`.
    pub unexpected_failures: Vec<GroupKey>,
    /// Declared expected failures whose checks all pass.
    pub unexpected_passes: Vec<GroupKey>,
    /// `expect_fail` entries that match no judged check (warnings).
    pub stale_expectations: Vec<String>,
    /// The comparison with a baseline; null when the run was not compared with one.
    pub regressions: Option<Regressions>,
    /// Error figures per formula (and metric).
    pub formulas: Vec<Figure>,
    /// Error figures per method (and metric).
    pub methods: Vec<Figure>,
    /// The rows of `summary.csv`.
    pub summary: Vec<SummaryEntry>,
}

/// Counts of checks over the whole run.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Totals {
    /// Check rows.
    pub checks: usize,
    /// Rows that pass.
    pub pass: usize,
    /// Checks whose tolerance is not finite: neither pass nor fail.
    pub unconditioned: usize,
    /// Rows that fail.
    pub fail: usize,
    /// Failing rows declared in `expect_fail`.
    pub fail_expected: usize,
    /// Failing rows not declared.
    pub fail_unexpected: usize,
    /// Groups (case, surface, formula, method) failing unexpectedly.
    pub unexpected_failure_groups: usize,
    /// Groups declared as expected failures whose checks all pass.
    pub unexpected_passes: usize,
    /// Regressions against the baseline; null when the run was not compared with one.
    pub regressions: Option<usize>,
    /// Rows of findings.csv: printed formulas that fail their independent check.
    pub findings: usize,
}

/// Counts of checks in one area.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Area {
    /// The lecture area.
    pub area: String,
    /// Check rows.
    pub checks: usize,
    /// Rows that pass.
    pub pass: usize,
    /// Failing rows declared in `expect_fail`.
    pub fail_expected: usize,
    /// Failing rows not declared.
    pub fail_unexpected: usize,
    /// Rows neither passed nor failed (a tolerance that is not finite).
    pub unconditioned: usize,
}

/// A group of checks, as `expect_fail` names them.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct GroupKey {
    /// The case.
    pub case: String,
    /// The surface.
    pub surface: String,
    /// The formula.
    pub formula: String,
    /// Null for a formula checked without a method.
    pub method: Option<String>,
}

/// The comparison with one baseline.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Regressions {
    /// The baseline folder.
    pub baseline: String,
    /// The regressions.
    pub rows: Vec<RegressionEntry>,
    /// The improvements (fewer failures, errors shrunk, speedups).
    pub improvements: Vec<RegressionEntry>,
}

/// One regression (a row of compare.csv).
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct RegressionEntry {
    /// The kind of change.
    pub kind: Kind,
    /// The row's key, as compare.csv writes it.
    pub key: String,
    /// The baseline's value, as text with its unit.
    pub base: String,
    /// The new value, as text with its unit.
    pub new: String,
    /// new / base; null for a row that disappeared.
    pub ratio: Num,
    /// Timings: the two-sided p-value of the Mann–Whitney U-test on the rounds; null when
    /// there were no rounds to test.
    pub p_value: Num,
}

/// Error statistics of the checks of one formula or one method, in one metric.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Figure {
    /// The formula (in `formulas`) or the method (in `methods`).
    pub name: String,
    /// The metric.
    pub metric: String,
    /// Check rows.
    pub n: usize,
    /// Failing rows.
    pub fail: usize,
    /// The largest error.
    pub err_max: Num,
    /// The 99th-percentile error.
    pub err_p99: Num,
    /// The median error.
    pub err_median: Num,
}

/// One row of summary.csv.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct SummaryEntry {
    /// The case.
    pub case: String,
    /// The formula.
    pub formula: String,
    /// The method.
    pub method: String,
    /// The oracle.
    pub oracle: String,
    /// The metric.
    pub metric: String,
    /// Check rows.
    pub n: usize,
    /// Rows that pass.
    pub pass: usize,
    /// Rows that fail.
    pub fail: usize,
    /// Rows neither passed nor failed (a tolerance that is not finite).
    pub unconditioned: usize,
    /// The largest error.
    pub err_max: Num,
    /// The 99th-percentile error.
    pub err_p99: Num,
    /// The median error.
    pub err_median: Num,
    /// The worst row's input, hex floats where it has numbers.
    pub worst_input: String,
    /// The surface of the worst row.
    pub worst_surface: String,
    /// A command that reruns the worst row's work item (failing rows; else empty).
    pub repro: String,
}

fn key(g: &crate::run::Group) -> GroupKey {
    GroupKey { case: g.case.clone(), surface: g.surface.clone(), formula: g.formula.to_string(), method: g.method.clone() }
}

/// Statistics of rows grouped by a key, in first-appearance order (from the group digests).
fn figures(checks: &CheckTable, key: impl Fn(&Group) -> (String, String)) -> Vec<Figure> {
    checks
        .gathered(key)
        .into_iter()
        .map(|(k, g)| {
            let s = summarize(&g.iter().flat_map(|c| c.errors.iter().copied()).collect::<Vec<_>>());
            Figure {
                name: k.0,
                metric: k.1,
                n: g.iter().map(|c| c.n).sum(),
                fail: g.iter().map(|c| c.fail).sum(),
                err_max: Num(s.max),
                err_p99: Num(s.p99),
                err_median: Num(s.median),
            }
        })
        .collect()
}

fn entry(x: &crate::analysis::compare::Change) -> RegressionEntry {
    RegressionEntry {
        kind: x.kind,
        key: x.key.to_string(),
        base: x.base.clone(),
        new: x.new.clone(),
        ratio: Num(x.ratio),
        p_value: Num(x.p_value),
    }
}

/// `surfbench compare --format json`: the comparison alone (the `regressions` member of
/// summary.json).
pub fn changes_json(baseline: &str, c: &crate::analysis::compare::Changes) -> String {
    let doc = Regressions {
        baseline: baseline.to_string(),
        rows: c.regressions.iter().map(entry).collect(),
        improvements: c.improvements.iter().map(entry).collect(),
    };
    serde_json::to_string_pretty(&doc).unwrap_or_else(|_| "{}".into()) + "\n"
}

/// The document of a run.
pub fn summary(r: &Results, a: &Analysis) -> Summary {
    let fails = r.checks.failed();
    let expected = a.expected.failing_as_declared;
    let areas = a
        .expected
        .areas
        .iter()
        .map(|x| {
            let f = x.fail_expected + x.fail_unexpected;
            Area {
                area: x.area.to_string(),
                checks: x.n,
                pass: x.pass,
                fail_expected: x.fail_expected,
                fail_unexpected: f - x.fail_expected,
                unconditioned: x.n - x.pass - f,
            }
        })
        .collect();
    let regressions = a.regressions.as_ref().map(|(base, regs)| Regressions {
        baseline: base.clone(),
        rows: regs.iter().map(entry).collect(),
        improvements: a.improvements.iter().map(entry).collect(),
    });
    let summary = a
        .summary
        .iter()
        .map(|x| SummaryEntry {
            case: x.case.clone(),
            formula: x.label.to_string(),
            method: x.method.to_string(),
            oracle: x.oracle.to_string(),
            metric: x.metric.name().to_string(),
            n: x.n,
            pass: x.pass,
            fail: x.fail,
            unconditioned: x.unconditioned,
            err_max: Num(x.err_max),
            err_p99: Num(x.err_p99),
            err_median: Num(x.err_median),
            worst_input: x.worst_input.clone(),
            worst_surface: x.worst_surface.clone(),
            repro: x.repro.clone(),
        })
        .collect();
    Summary {
        schema_version: SCHEMA_VERSION,
        surfbench: env!("CARGO_PKG_VERSION").to_string(),
        status: if a.exit_code() == 0 { Status::Pass } else { Status::Fail },
        exit_code: a.exit_code(),
        environment: r.env.clone(),
        totals: Totals {
            checks: r.checks.len(),
            pass: r.checks.passed(),
            unconditioned: r.checks.unconditioned(),
            fail: fails,
            fail_expected: expected,
            fail_unexpected: fails - expected,
            unexpected_failure_groups: a.outcome.unexpected_failures.len(),
            unexpected_passes: a.outcome.unexpected_passes.len(),
            regressions: a.regressions.as_ref().map(|(_, x)| x.len()),
            findings: a.findings.len(),
        },
        areas,
        unexpected_failures: a.outcome.unexpected_failures.iter().map(key).collect(),
        unexpected_passes: a.outcome.unexpected_passes.iter().map(key).collect(),
        stale_expectations: a.outcome.stale.clone(),
        regressions,
        formulas: figures(&r.checks, |c| (c.label.to_string(), c.metric.to_string())),
        methods: figures(&r.checks, |c| (c.method.to_string(), c.metric.to_string())),
        summary,
    }
}

/// `summary.json`'s text.
pub fn summary_json(r: &Results, a: &Analysis) -> String {
    serde_json::to_string_pretty(&summary(r, a)).unwrap_or_else(|_| "{}".into()) + "\n"
}

/// The JSON Schema of `summary.json` (`docs/summary.schema.json`, `surfbench schema`).
pub fn schema() -> String {
    let mut s = schemars::schema_for!(Summary);
    s.insert("$id".into(), "https://surfbench.invalid/docs/summary.schema.json".into());
    serde_json::to_string_pretty(&s).unwrap_or_else(|_| "{}".into()) + "\n"
}

#[cfg(test)]
mod tests {
    use super::Num;

    #[test]
    fn numbers_have_one_form_each() {
        let j = |x: f64| serde_json::to_string(&Num(x)).unwrap();
        assert_eq!(j(1.5), "1.5");
        assert_eq!(j(f64::INFINITY), "\"inf\"");
        assert_eq!(j(f64::NEG_INFINITY), "\"-inf\"");
        assert_eq!(j(f64::NAN), "null");
        assert_eq!(j(0.0), "0.0");
    }
}
