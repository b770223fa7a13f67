//! The hunt inside `surfbench run` (`[hunt] budget = N` in a case): each ray method of a
//! surface is hunted with the case's budget and seed, and the worst ray found (shrunk when
//! it fails) is judged once more, as ordinary check rows of the same formula and metrics,
//! tagged `sweep=hunt:drawn` in their input. The nightly compares them and the history
//! records them like any other row; the report lists them in its Hunt section.

use super::{surface_items, with_evaluator, HuntOptions};
use crate::checks::ctx::CheckCtx;
use crate::checks::rays::judge_ray;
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
        let row = super::hunt_item(&it, &opt);
        let Some(ray) = row.input else { continue };
        let judged = with_evaluator(&it, |ev| judge_ray(&ev.judge, i, &ray.ray(), &Some(TAG)));
        used += judged.tally;
        for x in judged.rows {
            ctx.push(x);
        }
    }
    ctx.count_reference(crate::rows::env::SourceKind::Rays, Sweep::Hunt.to_string(), &used);
}
