//! The report's sections, built once from a run's [`Results`] and their [`Analysis`] as a
//! [`Doc`], rendered to both `report.md` and `index.html`.

mod lecture;
mod measured;
mod rays;

use crate::analysis::Analysis;
use crate::report::doc::{text, Doc, Figure, Block};
use crate::report::plots::Plot;
use crate::rows::Results;

/// `x` in two significant digits, `—` for NaN.
pub(crate) fn sci(x: f64) -> String {
    if x.is_nan() {
        "—".into()
    } else {
        format!("{x:.2e}")
    }
}

/// The whole report.
pub fn document(r: &Results, a: &Analysis, plots: &[Plot]) -> Doc {
    let (pass, fail) = r.checks.iter().fold((0, 0), |(p, f), c| if c.pass { (p + 1, f) } else { (p, f + 1) });
    let lead = vec![Block::Para(vec![text(format!(
        "{} checks: {pass} pass, {fail} fail; {} unexpected failures, {} expected failures that now pass.",
        r.checks.len(),
        a.outcome.unexpected_failures.len(),
        a.outcome.unexpected_passes.len()
    ))])];
    let mut sections = vec![lecture::findings(a), lecture::verdicts(a), lecture::expectations(a), lecture::summary(a)];
    sections.extend(rays::sweeps(a));
    sections.extend(rays::pareto(a));
    sections.extend(measured::fd(a));
    sections.extend(measured::embree(r));
    sections.extend(measured::solvers(r));
    sections.extend(measured::exercises(r));
    sections.extend(rays::timings(r));
    sections.extend(rays::images(r));
    if !plots.is_empty() {
        let figs = plots
            .iter()
            .map(|p| Figure {
                src: format!("plots/{}.png", p.file),
                svg: Some(format!("plots/{}.svg", p.file)),
                title: p.title.clone(),
            })
            .collect();
        sections.push(crate::report::doc::Section::new("Plots").block(Block::Figures(figs)));
    }
    sections.push(measured::modelled(r));
    sections.push(measured::tolerances());
    Doc {
        title: "surfbench report".into(),
        lead,
        sections,
    }
}
