//! The rows of an in-run hunt (`[hunt] budget`, tagged `sweep=hunt:drawn`): per case,
//! surface and method, the worst ray the hunt found and its worst row as error / tolerance,
//! what the report's Hunt section lists.

use crate::rows::Check;
use crate::spec::names::Sweep;

/// One hunted (case, surface, method): its worst row.
#[derive(Debug, Clone, PartialEq)]
pub struct Hunted {
    /// The case.
    pub case: String,
    /// The surface, or `[solvers]`.
    pub surface: String,
    /// The ray method or the solver.
    pub method: String,
    /// The worst row's error / tolerance (> 1: it fails; ∞: a wrong count).
    pub ratio: f64,
    /// Its metric's name.
    pub metric: String,
    /// The row fails.
    pub fails: bool,
    /// The case declares it failing (`expect_fail`, for the formula on the surface, or
    /// for this method there).
    pub expected: bool,
    /// The ray or the polynomial, in the hex floats `run` prints.
    pub input: String,
}

/// The hunted items of the rows kept whole, in row order.
pub fn hunted(kept: &[Check], expectations: &[crate::spec::Expectation]) -> Vec<Hunted> {
    let mut out: Vec<Hunted> = vec![];
    for c in kept.iter().filter(|c| c.sweep.is_some_and(|t| t.sweep == Sweep::Hunt)) {
        let ratio = crate::hunt::ratio(c.metric, c.error, c.tolerance);
        let (surface, method) = (c.subject.to_string(), c.method.to_string());
        let base = c.subject.base();
        let expected = c.label.formula().is_some_and(|f| expectations.iter().any(|e| e.case == c.case && e.declares(f, &base, &method)));
        let row = Hunted {
            case: c.case.clone(),
            surface,
            method,
            ratio,
            metric: c.metric.to_string(),
            fails: c.pass.failed(),
            expected,
            input: c.input.to_string(),
        };
        match out.iter_mut().find(|h| h.case == row.case && h.surface == row.surface && h.method == row.method) {
            Some(h) if row.ratio > h.ratio => *h = row,
            Some(_) => {}
            None => out.push(row),
        }
    }
    out
}
