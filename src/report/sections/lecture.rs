//! The lecture's sections: the findings (printed formulas that fail), the verdict table,
//! the expectations, and the per-formula summary.

use super::sci;
use crate::analysis::Analysis;
use crate::geom::formula::Formula;
use crate::report::doc::{bold, code, text, Block, Inline, Section, Table};

pub fn findings(a: &Analysis) -> Section {
    let mut s = Section::new("Findings: printed formulas that fail");
    if a.findings.is_empty() {
        return s.para(vec![text("None.")]);
    }
    s.push(Block::Para(vec![text("Each row is the worst sample of a printed formula on one surface, with the value the independent reference gives there.")]));
    let mut labels: Vec<&str> = a.findings.iter().map(|f| f.label.as_str()).collect();
    labels.sort_unstable();
    labels.dedup();
    let forms = labels
        .iter()
        .map(|l| {
            let form = Formula::parse(l).map(Formula::correct_form).unwrap_or("");
            vec![bold(format!("({l})")), text(format!(" → {form}"))]
        })
        .collect();
    s.push(Block::List(forms));
    let mut t = Table::new(&["label", "surface", "point (hex)", "printed value", "correct value", "printed/correct"]);
    for f in &a.findings {
        t.row_cells(vec![
            vec![text(&f.label)],
            vec![text(&f.surface)],
            vec![code(&f.point)],
            vec![text(&f.printed)],
            vec![text(&f.correct)],
            vec![text(&f.ratio)],
        ]);
    }
    s.block(Block::Table(t))
}

pub fn verdicts(a: &Analysis) -> Section {
    let mut t = Table::new(&["label", "surface", "verdict", "max error"]);
    for x in &a.verdicts {
        t.row(vec![x.label.clone(), x.surface.clone(), x.verdict.to_string(), x.max_err.clone()]);
    }
    Section::new("Lecture verdicts")
        .para(vec![text("Verdicts use exact (autodiff) derivatives. Orientation: implicit H is for n = −∇F/|∇F|, parametric H for n = P_s×P_t/|P_s×P_t|, with κ = x″·n (the sphere has H = +1/R for the inward normal).")])
        .block(Block::Table(t))
}

pub fn expectations(a: &Analysis) -> Section {
    let o = &a.outcome;
    let list = |v: &[crate::run::Group], suffix: &str| -> Block {
        if v.is_empty() {
            Block::Para(vec![text("None.")])
        } else {
            Block::List(v.iter().map(|g| vec![text(format!("{g}{suffix}"))]).collect())
        }
    };
    let mut s = Section::new("Expectations");
    s.subsections.push(Section::new("Expected failures that now pass").block(list(&o.unexpected_passes, ": declared in `expect_fail` but every check passes")));
    s.subsections.push(Section::new("Unexpected failures").block(list(&o.unexpected_failures, "")));
    s
}

pub fn summary(a: &Analysis) -> Section {
    let mut t = Table::new(&["case", "formula", "method", "oracle", "metric", "n", "fail", "max", "p99", "median"]);
    for x in &a.summary {
        t.row(vec![
            x.case.clone(),
            x.formula.clone(),
            x.method.clone(),
            x.oracle.clone(),
            x.metric.to_string(),
            x.n.to_string(),
            x.fail.to_string(),
            sci(x.err_max),
            sci(x.err_p99),
            sci(x.err_median),
        ]);
    }
    let _: Vec<Inline> = vec![];
    Section::new("Summary per case, formula, method and oracle").block(Block::Table(t))
}
