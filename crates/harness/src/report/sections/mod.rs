//! The report's sections, built once from a run's [`Results`] and their [`Analysis`] as a
//! [`Doc`], rendered to both `report.md` and `index.html`. The top says how the run went
//! (verdict, counts by area, environment), then the table of contents, then the details.

mod head;
mod history;
mod lecture;
mod measured;
mod rays;

pub use head::regression_table;

use crate::analysis::Analysis;
use crate::report::doc::{prose, text, Block, Doc, Figure, Section};
use crate::report::plots::{Group, Plot};
use crate::rows::Results;

/// `x` in two significant digits; ∞ for infinities, — for NaN (never 1e308).
pub(crate) fn sci(x: f64) -> String {
    if x.is_nan() {
        "—".into()
    } else if x.is_infinite() {
        if x > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        }
    } else {
        format!("{x:.2e}")
    }
}

/// The plots of one group, as figures (folded when there are many).
pub(crate) fn figures(plots: &[Plot], group: Group, what: &str) -> Option<Block> {
    let figs: Vec<Figure> = plots
        .iter()
        .filter(|p| p.group == group)
        .map(|p| Figure { src: format!("plots/{}.png", p.file), svg: Some(format!("plots/{}.svg", p.file)), title: p.title.clone() })
        .collect();
    match figs.len() {
        0 => None,
        1..=2 => Some(Block::Figures(figs)),
        n => Some(Block::Details { summary: format!("{n} {what} plots (PNG and SVG in `plots/`)"), blocks: vec![Block::Figures(figs)] }),
    }
}

/// The whole report.
pub fn document(r: &Results, a: &Analysis, plots: &[Plot], hist: Option<&crate::history::view::View>) -> Doc {
    let mut sections = vec![head::verdict(r, a), head::counts(a), head::environment(r)];
    if let Some(v) = hist {
        sections.push(history::history(v));
    }
    sections.push(lecture::findings(a));
    sections.push(lecture::verdicts(a));
    sections.push(lecture::failing(a, r));
    sections.extend(rays::pareto(a));
    sections.extend(rays::classes(a));
    sections.extend(rays::hunt(a));
    sections.extend(rays::sweeps(a, plots));
    sections.extend(measured::fd(a, plots));
    sections.extend(measured::embree(r, a, plots));
    sections.extend(measured::solvers(r, a, plots));
    sections.extend(measured::exercises(r));
    if let Some(b) = figures(plots, Group::Distributions, "distribution") {
        sections.push(
            Section::new("Error distributions")
                .para(vec![text(
                    "Empirical CDFs of the errors; methods beyond eight per plot are in further parts, so every method appears.",
                )])
                .block(b),
        );
    }
    sections.extend(rays::images(r));
    sections.extend(rays::timings(r));
    sections.push(lecture::summary(a));
    sections.push(measured::modelled(r));
    sections.push(measured::tolerances());
    Doc { title: "surfbench report".into(), lead: vec![], sections, toc_after: 3 }
}

/// `compare.md`: the regressions and the improvements of a report against a baseline.
pub fn compare_doc(base: &str, new: &str, changes: &crate::analysis::compare::Changes) -> Doc {
    let mut sections = vec![];
    for (title, rows, none) in
        [("Regressions", &changes.regressions, "No regressions."), ("Improvements", &changes.improvements, "No improvements.")]
    {
        let mut s = Section::new(title);
        if rows.is_empty() {
            s.push(Block::Para(vec![text(none)]));
        } else {
            s.push(Block::Para(vec![text(format!("{} {}.", rows.len(), title.to_lowercase()))]));
            s.push(Block::Table(regression_table(rows)));
        }
        sections.push(s);
    }
    Doc {
        title: "surfbench compare".into(),
        lead: vec![Block::Para(prose(&format!("base: `{base}`, new: `{new}`.")))],
        sections,
        toc_after: usize::MAX,
    }
}
