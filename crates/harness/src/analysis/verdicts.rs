//! The lecture verdict table (`lecture.csv`) and the findings: one row per (lecture label,
//! surface), `holds`, `fails` or `not-applicable`, derived from the check rows of each
//! surface work item (so a merge of shards derives the same table).

use crate::geom::derivative::Method;
use crate::geom::formula::Formula;
use crate::rows::table::Group;
use crate::rows::verdict::{Finding, Verdict, VerdictKind};
use crate::rows::{CheckTable, Label, MethodId, Metric, WorkItem, WorkKind};
use std::collections::HashMap;

/// Why 5.1-H cannot be evaluated on an implicit surface.
pub const NA_51H: &str = "not applicable: I and II are the parametric fundamental forms of 4.2 and an implicit surface \
F(x,y,z)=0 has no parameters (s,t); the formula is (4.4) copied under the implicit summary, where (4.2) belongs";

/// Rows that decide a label: exact derivatives only (autodiff, or rows that have no
/// derivative method), so a verdict speaks of the formula and not of a finite-difference step.
fn decisive(g: &Group) -> bool {
    !matches!(g.method, MethodId::Derivative(Method::Fd(_) | Method::Analytic)) && g.metric != Metric::Ulp
}

/// The verdicts and findings of every surface item, in item order (from the group digests:
/// a label's rows on a surface are the decisive groups of it, the first group's method is
/// its first row's).
pub fn verdicts(rows: &CheckTable, items: &[WorkItem]) -> (Vec<Verdict>, Vec<Finding>) {
    let mut groups: HashMap<(String, Formula), Vec<&Group>> = HashMap::new();
    for c in rows.groups().iter().filter(|c| decisive(c)) {
        if let Label::Formula(f) = c.label {
            groups.entry((c.subject.to_string(), f)).or_default().push(c);
        }
    }
    let mut out = vec![];
    let mut findings = vec![];
    for it in items {
        let WorkKind::Surface { subject, modelled } = &it.kind else {
            continue;
        };
        let surface = subject.to_string();
        for f in Formula::ALL {
            let Some(statement) = f.statement() else { continue };
            if f == Formula::SummaryImplicitH {
                if modelled.implicit {
                    out.push(Verdict {
                        label: f,
                        statement: format!("{statement} [{NA_51H}]"),
                        surface: surface.clone(),
                        verdict: VerdictKind::NotApplicable,
                        max_err: None,
                        worst_input: String::new(),
                    });
                }
                continue;
            }
            let Some(g) = groups.get(&(surface.clone(), f)) else {
                continue;
            };
            let worst = Group::worst_of(g.iter().copied()).expect("non-empty");
            // Unconditioned rows (a non-finite tolerance) decide nothing.
            let all_pass = !g.iter().any(|c| c.fail > 0);
            let holds = match f {
                // The claim has two parts: conformal maps pass, some non-conformal map fails.
                Formula::TangentRule => {
                    if g[0].method == MethodId::Tag(crate::rows::Tag::Conformal) {
                        all_pass
                    } else {
                        !all_pass
                    }
                }
                // A non-zero exists: the largest magnitude speaks for the claim.
                Formula::AffineW => g.iter().any(|c| c.pass > 0),
                _ => all_pass,
            };
            let statement = match f {
                Formula::TangentRule => format!("{statement} [this M is {}]", g[0].method),
                _ => statement.to_string(),
            };
            out.push(Verdict {
                label: f,
                statement,
                surface: surface.clone(),
                verdict: if holds { VerdictKind::Holds } else { VerdictKind::Fails },
                max_err: Some(worst.error),
                worst_input: worst.input_text(),
            });
            if !holds && !matches!(f, Formula::TangentRule | Formula::AffineW) {
                let ratio = match (worst.value.as_num(), worst.reference.as_num()) {
                    (Some(v), Some(r)) if r != 0.0 => Some(v / r),
                    _ => None,
                };
                findings.push(Finding {
                    label: f,
                    surface: surface.clone(),
                    point: worst.input_text(),
                    printed: worst.value.clone(),
                    correct: worst.reference.clone(),
                    ratio,
                    correct_form: f.correct_form().into(),
                });
            }
        }
    }
    (out, findings)
}
