//! The History section: the last runs, sparklines of the headline figures, and the step
//! changes found in the recorded series (with the first commit after each).

use crate::history::view::{sparkline, View, SHOWN_STEPS};
use crate::history::SeriesKind;
use crate::report::doc::{code, prose, text, Block, Inline, Section, Table};

fn short(commit: &str) -> String {
    commit.chars().take(10).collect()
}

fn level(kind: SeriesKind, v: f64) -> String {
    match kind {
        SeriesKind::Error => format!("{v:.2e}"),
        SeriesKind::Time => format!("{v:.0} ns"),
    }
}

pub fn history(v: &View) -> Section {
    let mut s = Section::new("History").para(prose(&format!(
        "{} recorded in the history database (this one included); the last {} below, newest first. Step changes are found per series by a piecewise-constant fit with a penalty (asv-style; errors: a factor ≥ 2, times: ≥ 1.5). `surfbench history list`, `show`, `trend` and `steps` read the same database.",
        if v.total_runs == 1 { "1 run".to_string() } else { format!("{} runs", v.total_runs) },
        v.runs.len()
    )));
    let oldest_first: Vec<_> = v.runs.iter().rev().collect();
    let spark = |f: &dyn Fn(&crate::history::RunInfo) -> f64| sparkline(&oldest_first.iter().map(|r| f(r)).collect::<Vec<_>>());
    let mut t = Table::new(&["figure", "trend (oldest → newest)", "now"]);
    if let Some(now) = v.runs.first() {
        t.row(vec!["unexpected failures".into(), spark(&|r| r.unexpected as f64), now.unexpected.to_string()]);
        t.row(vec!["failing checks".into(), spark(&|r| r.failed as f64), now.failed.to_string()]);
        t.row(vec!["checks".into(), spark(&|r| r.checks as f64), now.checks.to_string()]);
        t.row(vec!["run time (s)".into(), spark(&|r| r.run_seconds), format!("{:.1}", now.run_seconds)]);
    }
    s.push(Block::Table(t));
    let mut runs = Table::new(&["run", "date", "commit", "branch", "checks", "failing", "unexpected", "exit", "seconds"]);
    for r in &v.runs {
        runs.row(vec![
            r.id.to_string(),
            r.date.clone(),
            short(&r.commit),
            r.branch.clone(),
            r.checks.to_string(),
            r.failed.to_string(),
            r.unexpected.to_string(),
            r.exit_code.to_string(),
            format!("{:.1}", r.run_seconds),
        ]);
    }
    s.push(Block::Details { summary: format!("the last {} runs", v.runs.len()), blocks: vec![Block::Table(runs)] });
    if v.steps.is_empty() {
        s.push(Block::Para(vec![text("No step changes in the recorded series.")]));
    } else {
        let ups = v.steps.iter().filter(|f| f.is_regression()).count();
        s.push(Block::Para(vec![text(format!("{} step changes ({ups} up: regressions), the newest first:", v.steps.len()))]));
        s.push(Block::Para(prose("Each series' plot against date (its regressions marked with the first commit after them) is linked; `surfbench history trend -o DIR` draws every series.")));
        let mut t = Table::new(&["since run", "first commit after", "series", "before", "after", "factor", "trend"]);
        for f in v.steps.iter().take(SHOWN_STEPS) {
            t.row_cells(vec![
                vec![text(f.run.to_string())],
                if f.cases_changed { vec![text("the case files changed")] } else { vec![code(short(&f.commit))] },
                vec![code(f.key.to_string())],
                vec![text(level(f.kind, f.step.before))],
                vec![text(level(f.kind, f.step.after))],
                vec![text(format!("{}{}", crate::numeric::factor_text(f.step.factor()), if f.is_regression() { " ↑" } else { " ↓" }))],
                match v.trend_stem(&f.key) {
                    Some(stem) => vec![
                        Inline::Link { text: "SVG".into(), href: format!("plots/{stem}.svg") },
                        text(" "),
                        Inline::Link { text: "PNG".into(), href: format!("plots/{stem}.png") },
                    ],
                    None => vec![text("—")],
                },
            ]);
        }
        s.push(Block::Table(t));
    }
    s
}
