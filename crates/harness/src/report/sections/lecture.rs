//! The lecture's sections: the findings (printed formulas that fail), the verdict grid,
//! the failing checks with the command that reproduces each, and the per-formula summary.

use super::sci;
use crate::analysis::Analysis;
use crate::geom::formula::Formula;
use crate::report::doc::{bold, cell, code, prose, text, Block, Inline, Section, Table, Tone};
use crate::rows::verdict::VerdictKind;

pub fn findings(a: &Analysis) -> Section {
    let mut s = Section::new("Findings: printed formulas that fail");
    if a.findings.is_empty() {
        return s.para(vec![text("None.")]);
    }
    s.push(Block::Para(vec![text("Each row is the worst sample of a printed formula on one surface, with the value the independent reference gives there. The standard forms are implemented beside them:")]));
    let mut labels: Vec<Formula> = a.findings.iter().map(|f| f.label).collect();
    labels.sort_unstable_by_key(|f| f.label());
    labels.dedup();
    let forms = labels.iter().map(|l| vec![bold(format!("({l})")), text(format!(" → {}", l.correct_form()))]).collect();
    s.push(Block::List(forms));
    let mut t = Table::new(&["label", "surface", "printed/correct", "printed value", "correct value", "point (hex)"]);
    for f in &a.findings {
        t.row_cells(vec![
            cell(f.label.label()),
            cell(&f.surface),
            cell(crate::rows::verdict::ratio_text(f.ratio)),
            cell(f.printed.to_string()),
            cell(f.correct.to_string()),
            vec![code(&f.point)],
        ]);
    }
    s.push(Block::Details {
        summary: format!("The {} worst samples (also `findings.csv`)", a.findings.len()),
        blocks: vec![Block::Table(t)],
    });
    s
}

/// The verdicts as a grid: one row per surface, one column per lecture label.
pub fn verdicts(a: &Analysis) -> Section {
    let labels: Vec<Formula> = Formula::ALL.into_iter().filter(|f| f.statement().is_some()).collect();
    let surfaces = crate::numeric::unique(a.verdicts.iter().map(|v| v.surface.as_str()));
    let mut header = vec!["surface"];
    header.extend(labels.iter().map(|f| f.label()));
    let mut t = Table::new(&header);
    let mut only_na = 0;
    for s in &surfaces {
        let mine: Vec<_> = a.verdicts.iter().filter(|v| v.surface == *s).collect();
        if mine.iter().all(|v| v.verdict == VerdictKind::NotApplicable) {
            only_na += 1;
            continue;
        }
        let mut row = vec![cell(*s)];
        for f in &labels {
            row.push(match mine.iter().find(|v| v.label == *f) {
                Some(v) => match v.verdict {
                    VerdictKind::Holds => vec![Inline::Status(Tone::Good, "holds".into())],
                    VerdictKind::Fails => vec![Inline::Status(Tone::Bad, "fails".into())],
                    VerdictKind::NotApplicable => cell("n/a"),
                },
                None => cell("—"),
            });
        }
        t.row_cells(row);
    }
    let mut legend = Table::new(&["label", "statement as printed"]);
    for f in &labels {
        legend.row_cells(vec![vec![bold(f.label())], cell(f.statement().unwrap_or(""))]);
    }
    let mut s = Section::new("Lecture verdicts")
        .para(prose("Verdicts use exact (autodiff) derivatives; — : the label does not apply to the surface; 5.1-H is not applicable to any implicit surface (the parametric (4.4) copied under 5.1). Orientation: implicit H is for n = −∇F/|∇F|, parametric H for n = P_s×P_t/|P_s×P_t|, with κ = x″·n. Every row, with its worst error and input, is in `lecture.csv`."))
        .block(Block::Table(t));
    if only_na > 0 {
        s.push(Block::Para(vec![text(format!(
            "{only_na} surfaces of intersection-only cases have no formula verdict (only 5.1-H, not applicable) and are not listed."
        ))]));
    }
    s.push(Block::Details { summary: "The labels, as printed".into(), blocks: vec![Block::Table(legend)] });
    s
}

/// The summary rows that fail: unexpected ones first, each with its worst input and a
/// command that reruns its work item.
pub fn failing(a: &Analysis, _r: &crate::rows::Results) -> Section {
    let table = |rows: Vec<&crate::rows::summary::SummaryRow>| {
        let mut t = Table::new(&[
            "case",
            "formula",
            "method",
            "metric",
            "fail / n",
            "max error",
            "worst surface",
            "worst input (hex)",
            "reproduce",
        ]);
        for x in rows {
            t.row_cells(vec![
                cell(&x.case),
                cell(x.label.to_string()),
                cell(x.method.to_string()),
                cell(x.metric.to_string()),
                cell(format!("{} / {}", x.fail, x.n)),
                cell(sci(x.err_max)),
                cell(&x.worst_surface),
                vec![code(&x.worst_input)],
                vec![code(&x.repro)],
            ]);
        }
        t
    };
    let failing: Vec<_> = a.summary.iter().filter(|x| x.fail > 0).collect();
    let (bad, expected): (Vec<_>, Vec<_>) = failing.into_iter().partition(|x| a.expected.fails_unexpectedly(x));
    let mut s = Section::new("Failing checks").para(prose("Summary rows with failing checks. The command reruns the work item of the worst row with the same seed (deterministic); every number of the worst input is an exact hex float, and case files accept hex floats (`radius = \"0x1.8p+0\"`)."));
    if bad.is_empty() {
        s.push(Block::Para(vec![Inline::Status(Tone::Good, "No unexpected failures.".into())]));
    } else {
        s.push(Block::Para(vec![Inline::Status(Tone::Bad, format!("{} summary rows fail unexpectedly:", bad.len()))]));
        s.push(Block::Table(table(bad)));
    }
    if !expected.is_empty() {
        s.push(Block::Details {
            summary: format!("{} summary rows fail as declared in `expect_fail`", expected.len()),
            blocks: vec![Block::Table(table(expected))],
        });
    }
    s
}

pub fn summary(a: &Analysis) -> Section {
    let mut t = Table::new(&["case", "formula", "method", "oracle", "metric", "n", "fail", "max", "p99", "median"]);
    for x in &a.summary {
        t.row(vec![
            x.case.clone(),
            x.label.to_string(),
            x.method.to_string(),
            x.oracle.to_string(),
            x.metric.to_string(),
            x.n.to_string(),
            x.fail.to_string(),
            sci(x.err_max),
            sci(x.err_p99),
            sci(x.err_median),
        ]);
    }
    Section::new("Summary per case, formula, method and oracle").block(Block::Details {
        summary: format!("{} rows (also `summary.csv`, `summary.json`)", a.summary.len()),
        blocks: vec![Block::Table(t)],
    })
}
