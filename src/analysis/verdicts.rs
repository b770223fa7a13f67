//! The lecture verdict table (`lecture.csv`) and the findings: one row per (label,
//! surface), `holds`, `fails` or `not-applicable`, derived from the `checks.csv` rows.

use crate::rows::check::Check;
use crate::geom::surface::Model;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// (label, statement) for every lecture label surfbench verifies.
pub const LABELS: &[(&str, &str)] = &[
    ("1.1", "F_new(P) = F_old(P*M^-1)"),
    ("1.2", "S_new = S_old*M"),
    ("2.1", "N = grad F"),
    ("2.2", "N = P_s x P_t"),
    ("2.3", "N_new = N_old*M_u^-T"),
    (
        "2.3-tangent-rule",
        "N_new = N_old*M_u holds for conformal M and fails for some non-conformal M",
    ),
    (
        "2.3-w",
        "(N,0)*M^-T has a non-zero fourth coordinate in general",
    ),
    ("4.1a", "K = grad F*hess*(F)*grad F^T / |grad F|^3"),
    (
        "4.1b",
        "K = -Det[[hess F, grad F^T],[grad F, 0]] / |grad F|^4",
    ),
    (
        "4.2a",
        "H = (|grad F|^2 Trace(hess F) - grad F*hess F*grad F^T) / |grad F|^3",
    ),
    ("4.2b", "H = div(grad F/|grad F|)"),
    ("4.3", "K = Det(II)/Det(I)"),
    ("4.4", "H = Trace(I*II^*) / (2 Det(I))"),
    (
        "S4.3",
        "curvature of a deformed surface from F_new or S_new (section 4.3)",
    ),
    (
        "5.1-H",
        "H = Trace(I*II^*) / (2 Det(I)), printed under 5.1 for implicit surfaces",
    ),
];

/// Why 5.1-H cannot be evaluated on an implicit surface.
pub const NA_51H: &str = "not applicable: I and II are the parametric fundamental forms of 4.2 and an implicit surface \
F(x,y,z)=0 has no parameters (s,t); the formula is (4.4) copied under the implicit summary, where (4.2) belongs";

/// One row of `lecture.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    pub label: String,
    pub statement: String,
    pub surface: String,
    pub verdict: String,
    pub max_err: String,
    pub worst_input: String,
}

/// A printed formula that failed: formula, surface, point, printed and correct values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    pub label: String,
    pub surface: String,
    pub point: String,
    pub printed: String,
    pub correct: String,
    pub ratio: String,
    /// The standard correct form, implemented beside the printed one, and the diagnosis.
    pub correct_form: String,
}

/// The standard form surfbench implements beside a printed formula that can fail, with
/// the diagnosis of the misprint. Checked numerically by the `*-std` rows and the tests.
pub fn correct_form(label: &str) -> &'static str {
    match label {
        "4.1a" => "4.1-std: K = grad F*hess*(F)*grad F^T / |grad F|^4; the printed power 3 makes printed/correct = |grad F| (the formula is right only where |grad F| = 1)",
        "4.2a" => "4.2-std: H = (|grad F|^2 Trace(hess F) - grad F*hess F*grad F^T) / (2|grad F|^3); the printed quotient is k1+k2 = 2H",
        "4.2b" => "H = (1/2) div(grad F/|grad F|); the divergence of the unit normal is k1+k2 = 2H",
        _ => "",
    }
}

/// Rows that decide a label: exact derivatives only (autodiff, or `exact`/`generic`/
/// conformal-tag rows that have no derivative method), so a verdict speaks of the
/// formula and not of a finite-difference step.
fn decisive(c: &Check) -> bool {
    !c.method.starts_with("fd-") && c.method != "analytic" && c.metric != "ulp"
}

/// Build the verdict rows and findings for the given rows and models (in model order).
pub fn verdicts(rows: &[Check], models: &[(String, Model)]) -> (Vec<Verdict>, Vec<Finding>) {
    let mut groups: BTreeMap<(&str, &str), Vec<&Check>> = BTreeMap::new();
    for c in rows.iter().filter(|c| decisive(c)) {
        groups
            .entry((c.surface.as_str(), c.formula.as_str()))
            .or_default()
            .push(c);
    }
    let mut out = vec![];
    let mut findings = vec![];
    for (_, m) in models {
        for (label, statement) in LABELS {
            if *label == "5.1-H" {
                if m.implicit.is_some() {
                    out.push(Verdict {
                        label: label.to_string(),
                        statement: format!("{statement} [{NA_51H}]"),
                        surface: m.name.clone(),
                        verdict: "not-applicable".into(),
                        max_err: String::new(),
                        worst_input: String::new(),
                    });
                }
                continue;
            }
            let Some(g) = groups.get(&(m.name.as_str(), *label)) else {
                continue;
            };
            let worst = g
                .iter()
                .max_by(|a, b| a.error.total_cmp(&b.error))
                .expect("non-empty");
            let all_pass = g.iter().all(|c| c.pass);
            let any_pass = g.iter().any(|c| c.pass);
            let holds = match *label {
                // The claim has two parts: conformal maps pass, some non-conformal map fails.
                "2.3-tangent-rule" => {
                    if g[0].method == "conformal" {
                        all_pass
                    } else {
                        !all_pass
                    }
                }
                "2.3-w" => any_pass,
                _ => all_pass,
            };
            let (max_err, worst_input) = if *label == "2.3-w" {
                let best = g
                    .iter()
                    .max_by(|a, b| a.error.total_cmp(&b.error))
                    .expect("non-empty");
                (format!("{:.3e}", best.error), best.input.clone())
            } else {
                (format!("{:.3e}", worst.error), worst.input.clone())
            };
            let statement = match (*label, g[0].method.as_str()) {
                ("2.3-tangent-rule", m) => format!("{statement} [this M is {m}]"),
                _ => statement.to_string(),
            };
            out.push(Verdict {
                label: label.to_string(),
                statement,
                surface: m.name.clone(),
                verdict: if holds { "holds" } else { "fails" }.into(),
                max_err,
                worst_input,
            });
            if !holds && !label.starts_with("2.3-") {
                let ratio = match (worst.value.parse::<f64>(), worst.reference.parse::<f64>()) {
                    (Ok(v), Ok(r)) if r != 0.0 => format!("{:.6}", v / r),
                    _ => String::new(),
                };
                findings.push(Finding {
                    label: label.to_string(),
                    surface: m.name.clone(),
                    point: worst.input.clone(),
                    printed: worst.value.clone(),
                    correct: worst.reference.clone(),
                    ratio,
                    correct_form: correct_form(label).into(),
                });
            }
        }
    }
    (out, findings)
}
