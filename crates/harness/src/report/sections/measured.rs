//! The measured sections: the FD-step U-curve, the Embree oracle and its targets, the root
//! solvers and their targets, the exercise checker's sample answers, what each case
//! modelled, and the tolerance table.

use super::sci;
use crate::analysis::Analysis;
use crate::report::doc::{bold, code, prose, text, Block, Section, Table};
use crate::report::plots::{Group, Plot};
use crate::report::sections::figures;
use crate::rows::solver::SolverTiming;
use crate::rows::{Label, Metric, Results, WorkKind};

pub fn fd(a: &Analysis, plots: &[Plot]) -> Option<Section> {
    if a.fd_optima.is_empty() {
        return None;
    }
    let mut t = Table::new(&["case", "surface", "formula", "best h", "worst error at best h", "at the largest h", "at the smallest h"]);
    for x in &a.fd_optima {
        t.row(vec![
            x.case.clone(),
            x.surface.clone(),
            x.formula.clone(),
            format!("{:e}", x.h_best),
            sci(x.err_best),
            sci(x.err_largest_h),
            sci(x.err_smallest_h),
        ]);
    }
    Some(Section::new("Finite-difference step: the U-curve")
        .para(vec![text("Worst error over the samples for each step h (relative to the surface's length scale): truncation O(h²) on the left arm, rounding O(ε/h) (normals) or O(ε/h²) (curvatures) on the right; theory puts the optimum near ε^(1/3) ≈ 6e-6 for normals and ε^(1/4) ≈ 1e-4 for curvatures. ")])
        .block(Block::Table(t))
        .blocks_opt(figures(plots, Group::FdStep, "FD-step")))
}

fn met(ok: bool) -> &'static str {
    if ok {
        "met"
    } else {
        "missed"
    }
}

pub fn embree(r: &Results, a: &Analysis, plots: &[Plot]) -> Option<Section> {
    let rows = &r.embree;
    if rows.is_empty() {
        return None;
    }
    let mut t = Table::new(&[
        "surface",
        "n",
        "triangles",
        "h",
        "agree",
        "silhouette",
        "genuine",
        "max |Δt|",
        "p99 |Δt|",
        "Embree 1 thread",
        "stream",
        "all threads",
        "analytic",
        "analytic ns",
        "t only",
        "analytic max |Δt|",
    ]);
    for x in rows {
        t.row(vec![
            x.surface.clone(),
            x.resolution.to_string(),
            x.triangles.to_string(),
            format!("{:.2e}", x.max_edge),
            x.agree.to_string(),
            x.silhouette.to_string(),
            x.genuine.to_string(),
            sci(x.t_err_max),
            sci(x.t_err_p99),
            format!("{:.0}", x.embree_ns_single),
            format!("{:.0}", x.embree_ns_stream),
            format!("{:.0}", x.embree_ns_all_threads),
            x.analytic_method.clone(),
            format!("{:.0}", x.analytic_ns),
            format!("{:.0}", x.analytic_ns_t_only),
            sci(x.analytic_err_max),
        ]);
    }
    let mut s = Section::new("Embree mesh oracle")
        .para(vec![text("Each surface tessellated (lat–long sphere, torus (s, t) grid, vertices transformed by M for deformed surfaces; marching tetrahedra otherwise) and traced by Embree 3 (ROBUST scene, f32). A hit agrees when |t_embree − t_ref| ≤ (κh²/4 + f32 rounding)/|cos θ| (the deviation of an inscribed triangle with longest edge h at the largest principal curvature κ, with a 1.5× margin; derivation in crates/harness/src/checks/embree/mod.rs); hit/miss disagreements within |cos θ| ≤ hκ of the silhouette are expected; any other is genuine and fails. Times are ns per ray on this machine, from one run.")])
        .block(Block::Table(t));
    // Targets, measured in this run (analysis::targets).
    use crate::analysis::targets::{EMBREE_SPHERE_SPEEDUP, EMBREE_TORUS_ERROR, EMBREE_TORUS_SPEEDUP};
    let mut targets = vec![];
    if let Some(t) = &a.targets.embree_sphere {
        let sp = &t.row;
        targets.push(prose(&format!("Sphere ({} triangles): analytic `{}` {:.0} ns/ray t only ({:.0} with hit records and normals) against Embree's {:.0} ns/ray on one thread: {:.1}× (target {}: {}).", sp.triangles, sp.analytic_method, sp.analytic_ns_t_only, sp.analytic_ns, sp.embree_ns_single, t.speedup, EMBREE_SPHERE_SPEEDUP.shown, met(t.speedup_met))));
    }
    if let Some(t) = &a.targets.embree_torus {
        let to = &t.row;
        let err_ratio = to.t_err_max / to.analytic_err_max.max(f64::MIN_POSITIVE);
        let stream = to.embree_ns_stream / to.analytic_ns_t_only;
        targets.push(vec![text(format!("Torus ({} triangles): analytic `{}` {:.0} ns/ray t only (cull, origin-shifted quartic, first hit; two rays at a time) against Embree's {:.0} ns/ray, one ray at a time on one thread: {:.2}× (target {}: {}); against Embree's stream of rays, {:.0} ns/ray: {:.2}×. Max error {:.2e} (target {}: {}) against Embree's {:.2e}, {:.1e}× smaller.", to.triangles, to.analytic_method, to.analytic_ns_t_only, to.embree_ns_single, t.speedup, EMBREE_TORUS_SPEEDUP.shown, met(t.speedup_met), to.embree_ns_stream, stream, to.analytic_err_max, EMBREE_TORUS_ERROR.shown, met(t.error_met), to.t_err_max, err_ratio))]);
    }
    if !targets.is_empty() {
        s.push(Block::Para(vec![bold("Targets, measured in this run.")]));
        s.push(Block::List(targets));
    }
    Some(s.blocks_opt(figures(plots, Group::Embree, "Embree")))
}

pub fn solvers(r: &Results, a: &Analysis, plots: &[Plot]) -> Option<Section> {
    let rows = &r.solvers;
    if rows.is_empty() {
        return None;
    }
    let mut s = Section::new("Root solvers").para(vec![text("Every solver on the same seeded polynomials; errors are max relative root errors per polynomial against the certified roots of the f64 polynomial (∞ when the real-root count is wrong); p99 and median are statrs quantiles (Hyndman–Fan 8). ★ marks the Pareto front of median time against max error, a wrong, missed or spurious root counting as ∞ (the plots draw the front). `plugin:NAME` rows are the case's plugins (peers such as GSL, Boost.Math, numpy, or your own); a time marked \"process, not comparable\" includes a batch peer's process and is never on the front. p99 ns is over the polynomials, each timed alone: the tail a rare slow path adds. `fallbacks` counts the polynomials a solver sent to its robust path (quartic-fast's, when its a-posteriori test does not prove the fast answer at the floor). `ABI ns` is the plugin path's own share of a plugin's time, measured in the same loop (surfbench's empty solver through it, less a direct one): read a peer's time net of it.")]);
    for f in crate::numeric::unique(rows.iter().map(|r| r.family.as_str())) {
        let mut t = Table::new(&[
            "solver",
            "n",
            "median ns",
            "p99 ns",
            "median err",
            "p99 err",
            "max err",
            "wrong count",
            "missed",
            "spurious",
            "off floor",
            "fallbacks",
            "ABI ns",
            "max err vs nominal",
            "front",
        ]);
        for x in rows.iter().filter(|r| r.family == f) {
            t.row(vec![
                x.solver.clone(),
                x.n.to_string(),
                match &x.timing {
                    SolverTiming::Here => format!("{:.0}", x.ns_median),
                    SolverTiming::NotComparable(why) => format!("{:.0} ({why})", x.ns_median),
                },
                if x.ns_p99.is_nan() { String::new() } else { format!("{:.0}", x.ns_p99) },
                sci(x.err_median),
                sci(x.err_p99),
                sci(x.err_max),
                x.wrong_count.to_string(),
                x.missed.to_string(),
                x.spurious.to_string(),
                x.off_floor.to_string(),
                x.fallbacks.map(|f| f.to_string()).unwrap_or_default(),
                if x.abi_ns.is_nan() { String::new() } else { format!("{:.1}", x.abi_ns) },
                sci(x.nominal_err_max),
                if x.pareto { "★".into() } else { String::new() },
            ]);
        }
        s.push(Block::Details {
            summary: format!("{f} ({} solvers)", rows.iter().filter(|r| r.family == f).count()),
            blocks: vec![Block::Table(t)],
        });
    }
    use crate::analysis::targets::{FAST_ACCURATE, ODM_SAMPLE_B_ERROR, ODM_SAMPLE_B_TIME, ODM_SAMPLE_B_WRONG};
    if let Some(t) = &a.targets.sample_b {
        let (o, rc) = (&t.odm, &t.roots_crate);
        s.push(Block::Para(vec![
            bold("Targets, measured in this run"),
            text(format!(" (sample B): quartic-odm median relative error {:.2e} (target {}: {}), wrong root counts {} (target {}: {}); median time {:.0} ns against roots-crate's {:.0} ns, ratio {:.2} (target {}: {}).", o.err_median, ODM_SAMPLE_B_ERROR.shown, met(t.error_met), o.wrong_count, ODM_SAMPLE_B_WRONG.shown, met(t.wrong_met), o.ns_median, rc.ns_median, t.ratio, ODM_SAMPLE_B_TIME.shown, met(t.time_met))),
        ]));
    }
    if let Some(t) = &a.targets.fast_accurate {
        let rc = &t.roots_crate;
        let line = match &t.fastest {
            Some((f, ratio, ok)) => {
                format!(" (torus-rays): the fastest solver with max relative error ≤ 1e-12 and no wrong root count is {} at {:.0} ns (max error {:.2e}) against roots-crate's {:.0} ns (max error {:.2e}): {:.2}× (target {}: {}).", f.solver, f.ns_median, f.err_max, rc.ns_median, rc.err_max, ratio, FAST_ACCURATE.shown, met(*ok))
            }
            None => " (torus-rays): no solver has max relative error ≤ 1e-12 and no wrong root count (target: one as fast as roots-crate: missed).".into(),
        };
        s.push(Block::Para(vec![bold("Fast and accurate"), text(line)]));
    }
    if let Some(t) = &a.targets.quartic_fast {
        use crate::analysis::targets::{QUARTIC_FAST_FLOOR, QUARTIC_FAST_VS_ODM, QUARTIC_FAST_VS_ROOTS};
        let fams: Vec<String> = t.families.iter().map(|(f, n, off, fb)| format!("{f} {off} of {n} off, {fb} sent on")).collect();
        let ratios: Vec<String> = t.ratios.iter().map(|(f, rc, odm)| format!("{f} {rc:.2}× roots-crate, {odm:.2}× quartic-odm")).collect();
        s.push(Block::Para(vec![
            bold("quartic-fast at the floor, at its speed"),
            text(format!(
                ": off the floor {} (target {}: {}) — {}; the fallback counts are the polynomials its a-posteriori test sent to the robust path. Time: {} (targets {} and {}: {}, {}).",
                t.off_floor.0,
                QUARTIC_FAST_FLOOR.shown,
                met(t.off_floor.1),
                fams.join("; "),
                if ratios.is_empty() { "not measured (no torus-rays or sample-b rows)".into() } else { ratios.join("; ") },
                QUARTIC_FAST_VS_ROOTS.shown,
                QUARTIC_FAST_VS_ODM.shown,
                met(t.speed_met.0),
                met(t.speed_met.1),
            )),
        ]));
    }
    if let Some((ns, ok)) = a.targets.abi_solve {
        s.push(Block::Para(vec![
            bold("The plugin ABI path"),
            text(format!(
                ": its own share of a solve is {ns:.1} ns on torus-rays (target {}: {}), measured in the same loop as the plugins (the `ABI ns` column has it per family: more where the coefficients need scaling).",
                crate::analysis::targets::ABI_SOLVE.shown,
                met(ok)
            )),
        ]));
    }
    s.push(Block::Para(vec![
        bold("General-degree solvers at the floor"),
        text(format!(
            " (target: one solver of any degree at the conditioning floor on every polynomial of every family, {} floors + ulps): {}.",
            crate::tolerance::SOLVER_FLOOR.value,
            general_at_floor(&a.general_floor)
        )),
    ]));
    Some(s.blocks_opt(figures(plots, Group::Solvers, "solver")))
}

/// The general-degree solvers against the floor target, as judged in the analysis.
fn general_at_floor(g: &crate::analysis::solver_floor::GeneralFloor) -> String {
    let list = g.per.iter().map(|(n, off, tot)| format!("{n} off the floor on {off} of {tot}")).collect::<Vec<_>>().join(", ");
    format!(
        "{list}; {}",
        if g.winners.is_empty() {
            "**missed**: none is at the floor everywhere".to_string()
        } else {
            format!("met by {}", g.winners.join(", "))
        }
    )
}

pub fn exercises(r: &Results) -> Option<Section> {
    // Verdict rows are kept whole (`rows::table::kept`).
    let ex: Vec<_> = r.checks.kept().iter().filter(|c| c.metric == Metric::Verdict).collect();
    if ex.is_empty() {
        return None;
    }
    let mut t = Table::new(&["exercise", "answer", "expected", "checker says", "ok"]);
    for c in ex {
        let id = match c.label {
            Label::Exercise(id) => id.to_string(),
            l => l.to_string(),
        };
        t.row_cells(vec![
            vec![text(id)],
            vec![code(c.input_text())],
            vec![text(c.reference.to_string())],
            vec![text(c.value.to_string())],
            vec![if c.pass.passed() { text("yes") } else { bold("no") }],
        ]);
    }
    Some(
        Section::new("Exercise checker")
            .para(prose("Sample answers from `cases/exercises/`, each with the verdict the checker must give."))
            .block(Block::Table(t)),
    )
}

pub fn modelled(r: &Results) -> Section {
    let mut t = Table::new(&["case", "surface", "representations"]);
    for i in &r.items {
        let what = match &i.kind {
            WorkKind::Surface { modelled, .. } => modelled.to_string(),
            WorkKind::Solvers => "solver families".into(),
            WorkKind::Exercises => "exercise checker".into(),
        };
        t.row(vec![i.case.clone(), i.subject().to_string(), what]);
    }
    Section::new("What each case modelled").block(Block::Details {
        summary: format!("{} work items (\"model only what a case requires\")", r.items.len()),
        blocks: vec![Block::Table(t)],
    })
}

pub fn tolerances() -> Section {
    let mut t = Table::new(&["name", "value", "reason"]);
    for x in crate::tolerance::TABLE {
        t.row(vec![x.name.into(), format!("{:e}", x.value), x.reason.split_whitespace().collect::<Vec<_>>().join(" ")]);
    }
    Section::new("Tolerances").block(Block::Details {
        summary: format!("{} entries, each with its reason (`surfbench tolerances`)", crate::tolerance::TABLE.len()),
        blocks: vec![Block::Table(t)],
    })
}
