//! All the checks of one surface of a case: the formulas (§1, §2, §4), the intersections
//! (§3) when the case has `[rays]`, the Embree oracle when it has `[embree]`, and the error
//! images when it has `[image]`.

use crate::checks::ctx::CheckCtx;
use crate::intersect::{intersect, IntersectError, Method, Ray, Target};
use crate::rows::embree::EmbreeRow;
use crate::rows::image::Image;
use crate::rows::Timing;
use crate::spec::{Case, CaseSurface};
use nalgebra::Vector3;

/// What one surface produced besides its check rows.
#[derive(Default)]
pub struct SurfaceOutput {
    /// The intersection timings.
    pub timings: Vec<Timing>,
    /// The Embree oracle's rows.
    pub embree: Vec<EmbreeRow>,
    /// The error images.
    pub images: Vec<Image>,
}

/// Run every check the case asks for on `s`.
pub fn surface_checks(ctx: &mut CheckCtx, case: &Case, s: &CaseSurface) -> SurfaceOutput {
    let mut out = SurfaceOutput::default();
    // A plugin method's worker runs that method's rays and nothing else.
    if !ctx.select.keeps_builtins() {
        if let Some(spec) = &case.rays {
            out.timings = crate::checks::rays::ray_checks(ctx, s, spec);
        }
        return out;
    }
    crate::checks::formulas::formula_checks(ctx, case, s);
    if let Some(spec) = &case.rays {
        out.timings = crate::checks::rays::ray_checks(ctx, s, spec);
    }
    if let Some(spec) = &case.embree {
        out.embree = embree(ctx, s, spec);
    }
    match images(case, s, &ctx.select) {
        Ok((im, used)) => {
            out.images = im;
            ctx.count_reference(crate::rows::env::SourceKind::Image, "pixels".into(), &used);
        }
        Err(why) => ctx.failed(format!("image: {why}")),
    }
    // The parent of plugin workers runs the built-in methods only: a surface whose ray
    // methods are all plugins is checked in the workers, not "nothing checked" here.
    let in_workers = ctx.select == crate::checks::ctx::Select::BuiltIn
        && case.rays.as_ref().is_some_and(|r| r.methods.iter().any(|m| m.plugin().is_some()));
    if ctx.is_empty() && out.embree.is_empty() && out.images.is_empty() && !in_workers {
        let f = s.model.modelled();
        let labels: Vec<&str> = case.formulas.iter().map(|f| f.label()).collect();
        ctx.nothing_checked(format!(
            "nothing was checked on this surface: none of the case's formulas ({}) applies to it (implicit form: {}, parametric form: {}), and no [rays], [embree] or [image] acts on it",
            if labels.is_empty() { "all".to_string() } else { labels.join(", ") },
            if f.implicit { "yes" } else { "no" },
            if f.parametric { "yes" } else { "no" },
        ));
    }
    out
}

/// The Embree oracle for one surface (a failed row when built without the `embree` feature).
fn embree(ctx: &mut CheckCtx, s: &CaseSurface, spec: &crate::spec::EmbreeSpec) -> Vec<EmbreeRow> {
    #[cfg(feature = "embree")]
    {
        crate::checks::embree::run(ctx, &s.model, spec)
    }
    #[cfg(not(feature = "embree"))]
    {
        let _ = (s, spec);
        ctx.failed("the case asks for [embree] but surfbench was built without the `embree` feature".into());
        vec![]
    }
}

/// The error images of one surface, when the case has an `[image]` section: every ray
/// method of the case (or the surface's defaults) that applies to it.
fn images(
    case: &Case,
    s: &CaseSurface,
    select: &crate::checks::ctx::Select,
) -> Result<(Vec<Image>, crate::solver::reference::Tally), String> {
    let Some(spec) = &case.image else {
        return Ok((vec![], crate::solver::reference::Tally::ZERO));
    };
    let listed = case.rays.as_ref().map(|r| r.methods.clone()).unwrap_or_default();
    let m = &s.model;
    let methods: Vec<Method> = crate::checks::rays::methods_for(m, &listed, &case.plugin_names)
        .into_iter()
        .filter(|x| select.keeps(x))
        .filter(|x| {
            // Only methods that act on this surface: ask each on a trivial ray.
            let probe = Ray { origin: Vector3::new(0.0, 0.0, 1e3), dir: -Vector3::z(), t_min: 0.0, t_max: f64::INFINITY };
            !matches!(intersect(Target::of(m), &probe, x), Err(IntersectError::NotApplicable { .. }))
        })
        .collect();
    crate::checks::images::render(&case.name, &s.name.to_string(), m, spec, &methods)
}
