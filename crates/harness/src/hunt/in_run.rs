//! The hunt inside `surfbench run` (`[hunt] budget = N` in a case): each ray method of a
//! surface, and each solver × family of its `[solvers]`, is hunted with the case's budget
//! and the run's seed, and the worst input found (shrunk when it fails) is judged once more,
//! as ordinary check rows, tagged `sweep=hunt:drawn` in their input: a ray's rows, or a
//! polynomial's `t-rel` row (its floor score: the error over the conditioning-aware
//! tolerance) or `misclassified` row (a root count the solver got wrong). The nightly compares them and the history
//! records them like any other row; the report lists them in its Hunt section.

use super::{surface_items, with_evaluator, HuntOptions};
use crate::checks::ctx::CheckCtx;
use crate::checks::rays::judge_ray;
use crate::rows::{Input, Label, MethodId, Oracle, Value};
use crate::spec::names::{Sweep, SweepAt, SweepTag};
use crate::spec::Case;

/// The tag of the rows an in-run hunt adds.
pub const TAG: SweepTag = SweepTag { sweep: Sweep::Hunt, at: SweepAt::Drawn };

/// Hunt surface `k`'s ray methods (those `ctx.select` keeps) and add the worst ray of each
/// as check rows; nothing when the case has no `[hunt] budget`.
pub fn hunt_rows(ctx: &mut CheckCtx, case: &Case, k: usize) {
    let Some(budget) = case.hunt.budget else { return };
    // The run's own seed (the context's is mixed with the case's): `surfbench hunt --seed S`
    // and `surfbench run --seed S` search the same inputs.
    let opt = HuntOptions { seed: ctx.seed ^ case.seed, budget, filter: None, plugin_timeout: 0.0 };
    let mut used = crate::solver::reference::Tally::ZERO;
    let select = ctx.select.clone();
    for (i, it) in surface_items(case, k).into_iter().filter(|it| select.keeps(&it.method)).enumerate() {
        // One evaluator for the search and the final judging (F's polynomial built once).
        let Some(judged) = with_evaluator(&it, |ev| {
            let row = super::hunt_with(&it, ev, &opt);
            row.input.map(|ray| judge_ray(&ev.judge, i, &ray.ray(), &Some(TAG)))
        }) else {
            continue;
        };
        used += judged.tally;
        for x in judged.rows {
            ctx.push(x);
        }
    }
    ctx.count_reference(crate::rows::env::SourceKind::Rays, Sweep::Hunt.to_string(), &used);
}

/// Hunt the case's `[solvers]` families × solvers (those `ctx.select` keeps: a plugin
/// solver in its worker) and add the worst polynomial of each as one check row; nothing
/// without a `[hunt] budget`.
pub fn poly_rows(ctx: &mut CheckCtx, case: &Case) {
    let Some(budget) = case.hunt.budget else { return };
    let opt = HuntOptions { seed: ctx.seed ^ case.seed, budget, filter: None, plugin_timeout: 0.0 };
    let builtin_only = ctx.select == crate::checks::ctx::Select::BuiltIn;
    let cases = std::slice::from_ref(case);
    for (i, it) in super::poly::items(cases, None).into_iter().enumerate() {
        if builtin_only && it.solver.name().starts_with("plugin:") {
            continue;
        }
        let row = super::poly::hunt_item(&it, &opt);
        let (Some(c), Some(s)) = (row.coeffs, row.score) else { continue };
        ctx.push(crate::checks::ctx::Measured {
            label: Label::Formula(crate::geom::formula::Formula::IntersectImplicit),
            method: MethodId::named(it.solver.name()),
            oracle: Oracle::Certified,
            sample: i,
            metric: s.metric,
            error: s.error,
            tolerance: s.tolerance,
            value: Value::Text(format!("the hunt's worst {} polynomial: error / tolerance {}", it.family, s.ratio)),
            reference: Value::text("the certified roots of these f64 coefficients"),
            sweep: Some(TAG),
            input: Input::Coeffs(c),
        });
    }
}
