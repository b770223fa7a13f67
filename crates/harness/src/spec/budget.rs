//! What a whole case may ask for: a bounded amount of work (so no case file makes a run
//! unbounded in time or memory), and expectations that can fire (an `expect_fail` entry must
//! name a surface and a method the case has).
//!
//! The budget, per case (README, "Bad input and faults"): at most [`MAX_CASE_CHECKS`]
//! estimated check rows (samples × derivative methods × 16 per surface; rays × methods × 2
//! per surface; Embree rays × resolutions per surface), [`MAX_CASE_PIXELS`] image pixel
//! evaluations (size² × cameras × (methods + 1) per surface), [`MAX_MESH_CELLS`] mesh cells
//! (Σ n³ over resolutions and surfaces) and [`MAX_SOLVER_POLYNOMIALS`] solver polynomials.

use crate::spec::names::Tag;
use crate::spec::surfaces::Located;
use crate::spec::Case;

pub(crate) const MAX_CASE_CHECKS: usize = 10_000_000;
pub(crate) const MAX_CASE_PIXELS: usize = 16_000_000;
pub(crate) const MAX_MESH_CELLS: usize = 300_000_000;
pub(crate) const MAX_SOLVER_POLYNOMIALS: usize = 200_000;
/// Hunt evaluations of an in-run hunt per case (`[hunt] budget` × surfaces × ray methods):
/// a few minutes at the hunt's 2 000–50 000 evaluations per second.
pub(crate) const MAX_HUNT_EVALUATIONS: usize = 5_000_000;
/// Most mesh resolutions one `[embree]` may list.
pub const MAX_RESOLUTIONS: usize = 8;

fn at(path: &str, msg: String) -> Located {
    Located { path: path.into(), msg }
}

/// The methods a case's surface runs, by name (derivative, intersection, structural tags).
fn methods(case: &Case) -> Vec<String> {
    let mut v: Vec<String> = case.methods.iter().map(|m| m.name()).collect();
    v.extend(Tag::ALL.iter().map(|t| t.name().to_string()));
    for s in &case.surfaces {
        let listed = case.rays.as_ref().map(|r| r.methods.clone()).unwrap_or_default();
        v.extend(crate::spec::default_ray_methods(&s.model, &listed, &case.plugin_names).iter().map(|m| m.name()));
    }
    if case.solvers.as_ref().is_some_and(|s| !s.sweeps.is_empty()) {
        v.extend(crate::solver::for_case(&case.plugin_names).iter().map(|s| s.name().to_string()));
    }
    // A plugin solver of a [solvers] item has check rows of its own (contract, complex roots).
    if case.solvers.is_some() {
        v.extend(case.plugin_names.iter().map(|p| format!("plugin:{p}")));
    }
    if let Some(e) = &case.embree {
        v.extend(e.resolutions.iter().map(|n| format!("embree-n{n}")));
    }
    crate::numeric::unique(v.into_iter())
}

/// Every `expect_fail` entry names a surface (a `vary` family by its name) and a method
/// the case has.
pub fn expectations(case: &Case) -> Result<(), Located> {
    let surfaces = crate::numeric::unique(case.surfaces.iter().map(|s| s.name.base.clone()));
    let known = methods(case);
    for (i, e) in case.expect_fail.iter().enumerate() {
        let p = format!("expect_fail[{i}]");
        if let Some(s) = &e.surface {
            if !surfaces.contains(s) && !(s == "[solvers]" && case.solvers.is_some()) {
                let hint = crate::spec::error::closest(s, surfaces.iter().map(String::as_str))
                    .map(|b| format!(" (did you mean `{b}`?)"))
                    .unwrap_or_default();
                return Err(at(
                    &p,
                    format!(
                        "`expect_fail` entry `{e}` names the surface `{s}`, which the case does not have{hint}; its surfaces: {}",
                        surfaces.join(", ")
                    ),
                ));
            }
        }
        if let Some(m) = &e.method {
            if !known.contains(m) {
                let hint = crate::spec::error::closest(m, known.iter().map(String::as_str))
                    .map(|b| format!(" (did you mean `{b}`?)"))
                    .unwrap_or_default();
                return Err(at(&p, format!("`expect_fail` entry `{e}` names the method `{m}`, which no surface of the case runs{hint}; an expectation that can never fire is refused")));
            }
        }
    }
    Ok(())
}

/// The case's estimated work stays within the budget.
pub fn budget(case: &Case) -> Result<(), Located> {
    let mut checks = 0usize;
    let mut pixels = 0usize;
    let mut cells = 0usize;
    let mut hunted = 0usize;
    for s in &case.surfaces {
        let samples = case.samples + s.points.len() + s.params.len();
        checks = checks.saturating_add(samples.saturating_mul(case.methods.len()).saturating_mul(16));
        let listed = case.rays.as_ref().map(|r| r.methods.clone()).unwrap_or_default();
        let n_methods = crate::spec::default_ray_methods(&s.model, &listed, &case.plugin_names).len();
        if let Some(r) = &case.rays {
            let sweeps: usize = r.sweeps.iter().map(|w| (w.exponents[1] - w.exponents[0] + 1) as usize + 2).sum();
            let rays = r.random + r.explicit.len() + sweeps + 4;
            checks = checks.saturating_add(rays.saturating_mul(n_methods.max(1)).saturating_mul(2));
            hunted = hunted.saturating_add(case.hunt.budget.unwrap_or(0).saturating_mul(n_methods));
        }
        if let Some(e) = &case.embree {
            checks = checks.saturating_add(e.rays.saturating_mul(e.resolutions.len()));
            cells = cells.saturating_add(e.resolutions.iter().map(|n| n * n * n).sum());
        }
        if let Some(im) = &case.image {
            pixels = pixels.saturating_add((im.size * im.size).saturating_mul(im.cameras.len()).saturating_mul(n_methods + 1));
        }
    }
    let over = |what: &str, n: usize, cap: usize, field: &str| {
        at(field, format!("the case asks for about {n} {what} (its surfaces × samples, rays, methods, resolutions); accepted is at most {cap} per case: use fewer samples, rays, methods or surfaces, or split the case"))
    };
    if checks > MAX_CASE_CHECKS {
        return Err(over("check rows", checks, MAX_CASE_CHECKS, "samples"));
    }
    if pixels > MAX_CASE_PIXELS {
        return Err(over("image pixel evaluations", pixels, MAX_CASE_PIXELS, "image.size"));
    }
    if cells > MAX_MESH_CELLS {
        return Err(over("mesh cells", cells, MAX_MESH_CELLS, "embree.resolutions"));
    }
    if hunted > MAX_HUNT_EVALUATIONS {
        return Err(over("hunt evaluations", hunted, MAX_HUNT_EVALUATIONS, "hunt.budget"));
    }
    if let Some(sv) = &case.solvers {
        let n = sv.count.saturating_mul(sv.families.len());
        if n > MAX_SOLVER_POLYNOMIALS {
            return Err(over("solver polynomials", n, MAX_SOLVER_POLYNOMIALS, "solvers.count"));
        }
    }
    Ok(())
}
