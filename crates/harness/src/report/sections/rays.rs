//! The intersection sections: the breakdown points of the sweeps, the recommendation and
//! the Pareto tables per problem family, the timings and the error images.

use super::sci;
use crate::analysis::Analysis;
use crate::report::doc::{bold, cell, code, prose, text, Block, Figure, Inline, Section, Table, Tone};
use crate::report::plots::{Group, Plot};
use crate::rows::Results;

/// Rays and failing rays per ray class and method.
pub fn classes(a: &Analysis) -> Option<Section> {
    if a.classes.is_empty() {
        return None;
    }
    let mut t = Table::new(&["case", "class", "method", "rays", "failed"]);
    for x in &a.classes {
        t.row(vec![x.case.clone(), x.class.name().to_string(), x.method.clone(), x.rays.to_string(), x.failed.to_string()]);
    }
    let failing = a.classes.iter().filter(|x| x.failed > 0).count();
    let mut s = Section::new("Ray classes");
    s.push(Block::Para(prose(&format!("The random rays of each case, by class (`[rays] classes`, `cases/README.md`): outside, scaled directions (|d| = 2^±k, non-dyadic, axis-aligned with ±0 components), inside, on and near the surface, segments (t_min > 0, finite t_max) and tangent to the surface. A ray fails when its `t-rel`, `misclassified` or (plugins) `contract` row fails. {failing} of {} (case, class, method) rows have a failing ray.", a.classes.len()))));
    s.push(Block::Details { summary: format!("{} rows", a.classes.len()), blocks: vec![Block::Table(t)] });
    Some(s)
}

/// The worst ray of each in-run hunt (`[hunt] budget`), judged as ordinary rows.
pub fn hunt(a: &Analysis) -> Option<Section> {
    if a.hunted.is_empty() {
        return None;
    }
    let mut t = Table::new(&["case", "surface", "method", "verdict", "error / tolerance", "metric", "worst input (hex)"]);
    for h in &a.hunted {
        let verdict = match (h.fails, h.expected) {
            (true, true) => Inline::Status(Tone::Warn, "fail (declared)".into()),
            (true, false) => Inline::Status(Tone::Bad, "fail".into()),
            (false, _) => Inline::Status(Tone::Good, "pass".into()),
        };
        t.row_cells(vec![
            cell(&h.case),
            cell(&h.surface),
            cell(&h.method),
            vec![verdict],
            cell(if h.ratio.is_finite() { format!("{:.3}", h.ratio) } else { "∞".into() }),
            cell(&h.metric),
            vec![code(&h.input)],
        ]);
    }
    let failing = a.hunted.iter().filter(|h| h.fails).count();
    let declared = a.hunted.iter().filter(|h| h.fails && h.expected).count();
    let mut s = Section::new("Hunt");
    s.push(Block::Para(prose(&format!(
        "Cases with `[hunt] budget = N` search each ray method of each surface, and each solver of each `[solvers]` family, for the input where its error is worst against its conditioning-aware tolerance (the search of `surfbench hunt`, from the run's seed), shrink a failing one, and judge it as ordinary check rows tagged `sweep=hunt:drawn` (the summary, the nightly comparison and the history take them like any other). {failing} of {} hunted methods fail on their worst input, {declared} of them as declared in `expect_fail`.",
        a.hunted.len()
    ))));
    s.push(Block::Table(t));
    Some(s)
}

pub fn sweeps(a: &Analysis, plots: &[Plot]) -> Option<Section> {
    if a.breakdowns.is_empty() {
        return None;
    }
    let mut t = Table::new(&[
        "case",
        "surface",
        "sweep",
        "method",
        "first k > 1e-12",
        "first k > 1e-6",
        "sustained > 1e-12",
        "sustained > 1e-6",
        "missed + spurious",
    ]);
    let f = |x: Option<f64>| x.map(|k| format!("{k}")).unwrap_or_else(|| "—".into());
    for x in &a.breakdowns {
        t.row(vec![
            x.case.clone(),
            x.surface.clone(),
            x.sweep.to_string(),
            x.method.clone(),
            f(x.first[0]),
            f(x.first[1]),
            f(x.sustained[0]),
            f(x.sustained[1]),
            x.missed_or_spurious.to_string(),
        ]);
    }
    let mut s = Section::new("Sweeps: breakdown points");
    s.push(Block::Para(prose("The first sweep parameter k at which a method's relative t error exceeds 1e-12 and 1e-6 (— : never within the sweep; a wrong hit count counts as an error), the k from which it stays above the threshold to the end of the sweep (sustained; — : it recovers), and the total missed plus spurious hits over the sweep (tangent and just-outside rays included). Larger k is always the more extreme end. Ray sweeps: distance (origin at R·10^k from the centre; k = 0 puts the origin on the sphere, an isolated early failure), grazing (impact parameter b*(1 − 10^−k), b* where the line leaves the surface itself); surface sweeps (`vary`): scale-up/-down (lengths × 10^±k), thin (r = R·10^−k), aspect (c = a·10^−k), condition (cond M = 10^k); solver sweeps: pair-gap (roots 10^−k apart), multiplicity (k-fold root). The plots draw the thresholds as dashed lines.")));
    s.push(Block::Details { summary: format!("{} rows (also `sweeps.csv`)", a.breakdowns.len()), blocks: vec![Block::Table(t)] });
    if let Some(b) = crate::report::sections::figures(plots, Group::Sweeps, "sweep") {
        s.push(b);
    }
    Some(s)
}

fn recommendation_line(r: &crate::analysis::pareto::Recommendation) -> Vec<crate::report::doc::Inline> {
    use crate::analysis::pareto::Choice;
    use crate::report::doc::code;
    let mut v = vec![bold(&r.family), text(" — ")];
    for (i, (need, c)) in r.choices.iter().enumerate() {
        if i > 0 {
            v.push(text("; "));
        }
        v.push(text(format!("≤ {need:e}: ")));
        match c {
            Choice::Fastest(m, ns) => {
                v.push(code(m));
                v.push(text(format!(" ({ns:.0} ns)")));
            }
            Choice::HoldsFurthest(m, Some(k)) => {
                v.push(text("no method over the whole sweep; "));
                v.push(code(m));
                v.push(text(format!(" holds it furthest (above it from k = {k} on)")));
            }
            Choice::HoldsFurthest(m, None) => {
                v.push(text("no method on every ray; "));
                v.push(code(m));
                v.push(text(" fails it only at isolated points (no sustained breakdown)"));
            }
            Choice::None => v.push(text("none of the methods run here")),
        }
    }
    v
}

pub fn pareto(a: &Analysis) -> Vec<Section> {
    let rows = &a.pareto;
    if rows.is_empty() {
        return vec![];
    }
    let rec = crate::analysis::pareto::recommendation(rows, &a.breakdowns);
    let first = Section::new("Intersections: what to use for what accuracy")
        .para(vec![text("Generated from this run's tables below: per problem family, the fastest method whose max relative t error is within the need with no failed ray.")])
        .block(Block::List(rec.iter().map(recommendation_line).collect()));
    let mut second = Section::new("Intersections: speed–accuracy per problem family").para(prose("A family is a ray sweep of one case (over its surfaces) or the random and explicit rays of one surface. ns: median over the family's surfaces of the per-ray median time (rays run in parallel, so times are indicative; compare within one run). Errors: relative t error against the certified reference (∞: wrong hit count). ★: on the Pareto front of median ns against max error (a failed ray counts as ∞). Also in `pareto.csv`."));
    for f in crate::numeric::unique(rows.iter().map(|r| r.family.as_str())) {
        let mut t = Table::new(&["method", "rays", "median ns", "median err", "p99 err", "max err", "failed rays", "front"]);
        for x in rows.iter().filter(|r| r.family == f) {
            t.row(vec![
                x.method.clone(),
                x.rays.to_string(),
                format!("{:.0}", x.ns_median),
                sci(x.err_median),
                sci(x.err_p99),
                sci(x.err_max),
                x.failures.to_string(),
                if x.front { "★".into() } else { String::new() },
            ]);
        }
        second.push(Block::Details { summary: f.to_string(), blocks: vec![Block::Table(t)] });
    }
    vec![first, second]
}

pub fn timings(r: &Results) -> Option<Section> {
    let min = crate::analysis::compare::MIN_TIMING_RAYS;
    let rows: Vec<_> = r.timings.iter().filter(|x| x.n >= min).collect();
    if rows.is_empty() {
        return None;
    }
    let mut t = Table::new(&["case", "formula", "surface", "method", "ray family", "rays", "median ns", "p10", "p90"]);
    for x in &rows {
        t.row(vec![
            x.case.clone(),
            x.formula.label().into(),
            x.surface.to_string(),
            x.method.clone(),
            x.family.to_string(),
            x.n.to_string(),
            format!("{:.0}", x.ns_median),
            format!("{:.0}", x.ns_p10),
            format!("{:.0}", x.ns_p90),
        ]);
    }
    Some(Section::new("Intersection timings")
        .para(prose(&format!("Per ray, one thread, from this run (timings vary between runs). Only rows of at least {min} rays; the single-ray sweep timings are in `timings.csv` and, per family, in the Pareto tables above.")))
        .block(Block::Details {
            summary: format!("{} rows", rows.len()),
            blocks: vec![Block::Table(t)],
        }))
}

pub fn images(r: &Results) -> Option<Section> {
    if r.images.is_empty() {
        return None;
    }
    let mut s = Section::new("Error images")
        .para(vec![text("Per pixel, log10 of the relative t error of the nearest hit against the certified reference; magenta: missed hit, black: spurious hit, white: no hit. One row per surface and camera: each method, then the reference hit shaded by its normal, K and H.")])
        .block(Block::Figures(vec![Figure {
            src: "images/legend.png".into(),
            svg: None,
            title: "colour scale".into(),
        }]));
    for (surface, camera) in crate::numeric::unique(r.images.iter().map(|i| (i.surface.clone(), i.camera.clone()))) {
        let figs = r
            .images
            .iter()
            .filter(|i| i.surface == surface && i.camera == camera)
            .map(|i| Figure { src: format!("images/{}.png", i.file), svg: None, title: i.title.clone() })
            .collect();
        s.push(Block::Para(vec![bold(format!("{surface}, camera {camera}"))]));
        s.push(Block::Gallery(figs));
    }
    Some(s)
}
