//! `summary.csv`: per (case, formula, method, oracle, metric) the counts and the error
//! statistics ([`crate::numeric::stats`]), in first-appearance order.

use crate::numeric::stats::summarize;
use crate::rows::summary::SummaryRow;
use crate::rows::Check;
use std::collections::HashMap;

/// The summary rows of `checks`.
pub fn summary(checks: &[Check]) -> Vec<SummaryRow> {
    type Key = (String, String, String, String, crate::rows::Metric);
    let mut order: Vec<Key> = vec![];
    let mut groups: HashMap<Key, Vec<&Check>> = HashMap::new();
    for c in checks {
        let k = (c.case.clone(), c.label.to_string(), c.method.to_string(), c.oracle.to_string(), c.metric);
        let g = groups.entry(k.clone()).or_default();
        if g.is_empty() {
            order.push(k);
        }
        g.push(c);
    }
    order
        .into_iter()
        .map(|k| {
            let g = &groups[&k];
            let errs: Vec<f64> = g.iter().map(|c| c.error).collect();
            let s = summarize(&errs);
            let worst = g.iter().max_by(|a, b| a.error.total_cmp(&b.error)).expect("non-empty");
            let pass = g.iter().filter(|c| c.pass).count();
            SummaryRow {
                case: k.0,
                formula: k.1,
                method: k.2,
                oracle: k.3,
                metric: k.4,
                n: g.len(),
                pass,
                fail: g.len() - pass,
                err_max: s.max,
                err_p99: s.p99,
                err_median: s.median,
                worst_input: worst.input_text(),
            }
        })
        .collect()
}
