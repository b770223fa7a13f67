//! The failing rows against the declared expectations (`expect_fail`), judged once here for
//! every page and file that shows them: how many fail as declared, which summary groups
//! fail unexpectedly, and the counts per area of the lecture.

use crate::geom::formula::Formula;
use crate::rows::summary::SummaryRow;
use crate::rows::table::Group;
use crate::rows::{GroupKey, Label, Results, Subject};
use std::collections::BTreeSet;

/// The area of the lecture a group of rows belongs to, for the counts.
pub fn area(c: &Group) -> &'static str {
    match c.label {
        Label::Run => "could not run",
        Label::Exercise(_) => "exercise checker",
        Label::Formula(Formula::OracleEmbree) => "Embree oracle",
        Label::Formula(f) if f.is_intersection() && c.subject == Subject::Solvers => "root solvers",
        Label::Formula(f) if f.is_intersection() => "intersections (§3)",
        Label::Formula(_) => "formulas (§1, §2, §4)",
    }
}

/// The check rows of one area.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AreaCounts {
    /// The area's name.
    pub area: &'static str,
    /// Check rows.
    pub n: usize,
    /// Rows that pass.
    pub pass: usize,
    /// Rows that fail as declared in `expect_fail`.
    pub fail_expected: usize,
    /// Rows that fail undeclared.
    pub fail_unexpected: usize,
    /// Rows neither passed nor failed (a tolerance that is not finite).
    pub unconditioned: usize,
}

/// The rows against the expectations.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Expected {
    /// Failing rows declared as expected failures.
    pub failing_as_declared: usize,
    /// The groups with undeclared failing rows.
    pub unexpected: BTreeSet<GroupKey>,
    /// Per area, in the order the areas first appear among the groups.
    pub areas: Vec<AreaCounts>,
}

impl Expected {
    /// Judge the rows of `r`.
    pub fn of(r: &Results) -> Expected {
        let mut e = Expected::default();
        for g in r.checks.groups() {
            let declared = crate::run::expect::expected_group(&r.expectations, g);
            let name = area(g);
            let i = match e.areas.iter().position(|a| a.area == name) {
                Some(i) => i,
                None => {
                    e.areas.push(AreaCounts { area: name, ..Default::default() });
                    e.areas.len() - 1
                }
            };
            let a = &mut e.areas[i];
            a.n += g.n;
            a.pass += g.pass;
            a.unconditioned += g.unconditioned();
            if declared {
                a.fail_expected += g.fail;
                if g.fail > 0 {
                    e.failing_as_declared += g.fail;
                }
            } else {
                a.fail_unexpected += g.fail;
                if g.fail > 0 {
                    e.unexpected.insert(GroupKey::of_group(g));
                }
            }
        }
        e
    }

    /// Does this summary row fail unexpectedly?
    pub fn fails_unexpectedly(&self, x: &SummaryRow) -> bool {
        x.fail > 0 && self.unexpected.contains(&x.key())
    }
}
