//! Judging the rows against the declared expectations (`expect_fail`): unexpected failures,
//! and expected failures that now pass (both fail the run).

use crate::rows::{Label, Results};
use std::collections::BTreeMap;

/// A group of rows the expectations speak of: (case, surface, formula), optionally one method.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Group {
    /// The case.
    pub case: String,
    /// The surface; a `vary` sweep (`name@k=…`) is one measurement, named by `name`.
    pub surface: String,
    /// The `formula` column.
    pub formula: Label,
    /// A method as `expect_fail` names it (the `method` column's text).
    pub method: Option<String>,
}

impl std::fmt::Display for Group {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "{} / {} / {}", self.case, self.surface, self.formula)?;
        if let Some(m) = &self.method {
            write!(f, " [{m}]")?;
        }
        Ok(())
    }
}

/// How the rows relate to the declared expectations.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Outcome {
    /// Failing groups that were not declared as expected failures.
    pub unexpected_failures: Vec<Group>,
    /// Declared expected failures whose rows all pass: reported, and they fail the run.
    pub unexpected_passes: Vec<Group>,
    /// `expect_fail` entries that match no judged check row of a whole run (a formula the
    /// case never runs, a method that checks nothing): a warning, in the report, on stderr and
    /// in summary.json. Not judged for a shard or a `--filter`ed run, which hold only part of
    /// the rows.
    pub stale: Vec<String>,
}

impl Outcome {
    /// 0 when every check passes or fails as declared, 1 otherwise.
    pub fn exit_code(&self) -> i32 {
        if self.unexpected_failures.is_empty() && self.unexpected_passes.is_empty() {
            0
        } else {
            1
        }
    }
}

/// Are the failing rows of a group declared as expected failures (for its formula, surface,
/// method)?
pub fn expected_group(exps: &[crate::spec::Expectation], g: &crate::rows::table::Group) -> bool {
    let Some(f) = g.label.formula() else {
        return false;
    };
    let surface = g.subject.base();
    let method = g.method.to_string();
    exps.iter().any(|e| e.case == g.case && e.declares(f, &surface, &method))
}

/// Compare the rows with the expectations.
pub fn outcome(r: &Results) -> Outcome {
    // Per group: (label, every judged row passes); unconditioned rows are not judged, and a
    // group with none judged is neither a failure nor a pass.
    let mut by_formula: BTreeMap<(String, String, String), (Label, bool)> = BTreeMap::new();
    let mut by_method: BTreeMap<(String, String, String, String), (Label, bool)> = BTreeMap::new();
    for c in r.checks.groups().iter().filter(|g| g.pass + g.fail > 0) {
        let surface = c.subject.base();
        let f = c.label.to_string();
        let ok = c.fail == 0;
        by_formula.entry((c.case.clone(), surface.clone(), f.clone())).or_insert((c.label, true)).1 &= ok;
        by_method.entry((c.case.clone(), surface, f, c.method.to_string())).or_insert((c.label, true)).1 &= ok;
    }
    let declared = |case: &str, label: Label, surface: &str| {
        label.formula().is_some_and(|f| r.expectations.iter().any(|e| e.case == case && e.covers(f, surface)))
    };
    let declared_method = |case: &str, label: Label, surface: &str, method: &str| {
        label.formula().is_some_and(|f| r.expectations.iter().any(|e| e.case == case && e.covers_method(f, surface, method)))
    };
    let mut o = Outcome::default();
    if r.shard.is_none() && r.items.len() == r.items_total {
        for e in &r.expectations {
            let fires = by_method.iter().any(|((case, surface, _, method), (label, _))| {
                *case == e.case && label.formula().is_some_and(|f| e.declares(f, surface, method))
            });
            if !fires {
                o.stale.push(format!("{} / {e}", e.case));
            }
        }
    }
    for ((case, surface, _), (label, all_pass)) in &by_formula {
        if *all_pass && declared(case, *label, surface) {
            o.unexpected_passes.push(Group { case: case.clone(), surface: surface.clone(), formula: *label, method: None });
        }
    }
    for ((case, surface, _, method), (label, all_pass)) in &by_method {
        let whole = declared(case, *label, surface);
        let this = declared_method(case, *label, surface, method);
        let g = || Group { case: case.clone(), surface: surface.clone(), formula: *label, method: Some(method.clone()) };
        match (whole || this, *all_pass) {
            (false, false) => o.unexpected_failures.push(g()),
            (true, true) if this => o.unexpected_passes.push(g()),
            _ => {}
        }
    }
    o
}
