//! The intersection checks (§3): every requested method on every ray of a surface (explicit,
//! sweeps, `vary` rays, random), against the reference hits ([`crate::checks::ray_reference`]);
//! two rows per ray and method (`t-rel`, `misclassified`) and the time of each call.

use crate::checks::ctx::{CheckCtx, Measured};
use crate::checks::ray_reference::{reference, root_condition};
use crate::checks::roots::compare;
use crate::geom::implicit::Implicit;
use crate::geom::surface::Model;
use crate::inputs::rays::{random_ray, sweep_rays, vary_rays};
use crate::intersect::{intersect, locate, Hit, IntersectError, Method, Ray, Target};
use crate::rows::{Input, Label, Metric, MethodId, RayFamily, Timing, Value};
use crate::spec::names::SweepTag;
use crate::spec::{CaseSurface, RaySpec};
use crate::tolerance;
use nalgebra::Vector3;
use rayon::prelude::*;
use std::time::Instant;

/// The methods run when a case does not list any, by what the surface is.
pub fn default_methods(m: &Model) -> Vec<Method> {
    let deg = m.implicit.as_ref().and_then(|i| i.poly()).map(|p| p.degree());
    let implicit = |names: &[&str]| -> Vec<String> { names.iter().map(|s| format!("implicit/{s}")).collect() };
    let mut v: Vec<String> = match deg {
        Some(2) => implicit(&["quadratic-naive", "quadratic-stable", "roots-crate", "companion-eigen"]),
        Some(3) => implicit(&["cubic-cardano", "cubic-blinn", "roots-crate", "sturm-bisect"]),
        Some(4) => implicit(&["quartic-ferrari", "quartic-odm", "roots-crate", "companion-eigen", "sturm-bisect", "aberth"]),
        Some(_) => implicit(&["sturm-bisect", "aberth", "companion-eigen"]),
        None if m.implicit.is_some() => vec!["sphere-trace".into()],
        None => vec![],
    };
    match &m.implicit {
        Some(Implicit::Sphere { .. }) => {
            v.push("sphere-geometric".into());
            v.push("implicit-f64/quadratic-stable".into());
        }
        Some(Implicit::Torus { .. }) => {
            v.push("torus-shifted/quartic-odm".into());
            v.push("implicit-f64/quartic-odm".into());
        }
        Some(Implicit::Deformed { base, .. }) => {
            match base.as_ref() {
                Implicit::Sphere { .. } => v.push("deformed:sphere-geometric".into()),
                Implicit::Torus { .. } => v.push("deformed:torus-shifted/quartic-odm".into()),
                _ => {}
            }
            if deg == Some(2) {
                v.push("deformed:implicit/quadratic-stable".into());
            } else if deg == Some(4) {
                v.push("deformed:implicit/quartic-odm".into());
            }
        }
        _ => {}
    }
    if m.parametric.is_some() && m.implicit.is_some() {
        v.push("parametric-newton".into());
        v.push("parametric-subdivision".into());
    }
    v.iter().filter_map(|n| Method::parse(n)).collect()
}

/// The intersection methods run on `m`: the case's (the surface's defaults when none),
/// keeping those that apply to its degree. A case may list methods for several surface
/// kinds: a solver method applies to the surfaces whose F has a degree it supports.
pub fn methods_for(m: &Model, listed: &[Method]) -> Vec<Method> {
    let all = if listed.is_empty() { default_methods(m) } else { listed.to_vec() };
    let degree = m.implicit.as_ref().and_then(|i| i.poly()).map(|p| p.degree() as usize);
    all.into_iter().filter(|x| applies(x, degree)).collect()
}

/// Does `m` apply to a surface whose F has total degree `degree` (None: not polynomial)?
/// Solver-based methods need a degree their solver supports; other methods decide per ray.
pub fn applies(m: &Method, degree: Option<usize>) -> bool {
    match m {
        Method::Implicit(s) | Method::ImplicitF64(s) | Method::TorusShifted(s) => degree.is_none_or(|d| s.supports(d)),
        Method::Deformed(inner) => applies(inner, degree),
        _ => true,
    }
}

/// The rays of one surface, in order: explicit, sweeps, `vary` rays, random.
pub fn surface_rays(ctx: &CheckCtx, s: &CaseSurface, spec: &RaySpec) -> Vec<(Ray, Option<SweepTag>)> {
    let m = &s.model;
    let center = Vector3::from(m.bound.0);
    let mut rays: Vec<(Ray, Option<SweepTag>)> = spec.explicit.iter().map(|r| (*r, None)).collect();
    for sw in &spec.sweeps {
        rays.extend(sweep_rays(sw, center, m.bound.1).into_iter().map(|(r, t)| (r, Some(t))));
    }
    if let Some(v) = &s.vary {
        rays.extend(vary_rays(m, v).into_iter().map(|(r, t)| (r, Some(t))));
    }
    let mut rng = ctx.rng("rays");
    for _ in 0..spec.random {
        let (o, d) = random_ray(&mut rng, m.bound.1);
        rays.push((
            Ray {
                origin: o + center,
                dir: d,
                t_min: spec.t_min,
                t_max: spec.t_max,
            },
            None,
        ));
    }
    rays
}

fn family(tag: &Option<SweepTag>) -> RayFamily {
    match tag {
        Some(t) => RayFamily::Sweep(t.sweep),
        None => RayFamily::Random,
    }
}

/// Every ray of `spec` through every method, on one surface; returns the timings.
pub fn ray_checks(ctx: &mut CheckCtx, s: &CaseSurface, spec: &RaySpec) -> Vec<Timing> {
    let m = &s.model;
    let rays = surface_rays(ctx, s, spec);
    let methods = methods_for(m, &spec.methods);
    let target = Target::of(m);
    let fams = crate::numeric::unique(rays.iter().map(|(_, t)| family(t)));
    let fam_index: Vec<usize> = rays.iter().map(|(_, t)| fams.iter().position(|f| *f == family(t)).unwrap_or(0)).collect();
    // One timing per (method, family): index k·|fams| + family.
    let mut times: Vec<Timing> = methods
        .iter()
        .flat_map(|x| {
            fams.iter().map(|f| Timing {
                case: ctx.case.to_string(),
                surface: s.name.clone(),
                formula: x.formula(),
                method: x.name(),
                family: *f,
                ns: vec![],
            })
        })
        .collect();
    let (t_int, t_ref) = (ctx.tol(tolerance::INTERSECT_T), ctx.tol(tolerance::DENSE_SCAN_T));
    let per_ray = |(i, (ray, tag)): (usize, &(Ray, Option<SweepTag>))| -> (Vec<Measured>, Vec<(usize, f64)>) {
        let mut rows = vec![];
        let mut times = vec![];
        let input = Input::Ray {
            origin: ray.origin,
            dir: ray.dir,
            range: Some((ray.t_min, ray.t_max)),
        };
        let row = |label: Label, method: MethodId, oracle, metric, error, tolerance, value, reference| Measured {
            label,
            method,
            oracle,
            sample: i,
            metric,
            error,
            tolerance,
            value,
            reference,
            sweep: *tag,
            input: input.clone(),
        };
        let Some(reference) = reference(m, ray) else {
            return (rows, times);
        };
        let reference = match reference {
            Ok(r) => r,
            Err(why) => {
                let l = Label::Formula(crate::geom::formula::Formula::IntersectImplicit);
                rows.push(row(l, MethodId::None, crate::rows::Oracle::Certified, Metric::Reference, f64::INFINITY, 0.0, Value::Text(why), Value::text("")));
                return (rows, times);
            }
        };
        for (k, method) in methods.iter().enumerate() {
            let label = Label::Formula(method.formula());
            let name = MethodId::named(method.name());
            let t0 = Instant::now();
            let got = intersect(target, ray, method);
            let dt = t0.elapsed().as_nanos() as f64;
            let hits: Vec<Hit> = match got {
                Ok(h) => h,
                Err(IntersectError::NotApplicable { .. }) => continue,
                Err(e) => {
                    rows.push(row(label, name, reference.oracle, Metric::TRel, f64::INFINITY, 0.0, Value::Text(format!("error: {e}")), Value::List(reference.roots.clone())));
                    continue;
                }
            };
            times.push((k * fams.len() + fam_index[i], dt));
            let found: Vec<f64> = hits.iter().map(|h| h.t).collect();
            // What this method can see: a parametric patch only its own domain, sphere tracing the nearest hit.
            let mut want: Vec<f64> = reference.roots.clone();
            if let (Method::ParametricNewton | Method::ParametricSubdivision, Some(p)) = (method, &m.parametric) {
                want.retain(|t| locate(p, &ray.at(*t), m.scale).is_some());
                want.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * m.scale);
            }
            if matches!(method, Method::SphereTrace) {
                want.truncate(1);
            }
            let cmp = compare(&found, &want, m.scale);
            let tol = match &reference.coeffs {
                Some(c) => {
                    let cond = want.iter().map(|t| root_condition(c, *t, m.scale)).fold(0.0, f64::max);
                    (t_int * f64::EPSILON * cond).max(4.0 * f64::EPSILON)
                }
                None => t_ref,
            };
            rows.push(row(label, name.clone(), reference.oracle, Metric::TRel, cmp.max_rel, tol, Value::List(found), Value::List(want.clone())));
            let miscl = (cmp.missed + cmp.spurious) as f64;
            rows.push(row(
                label,
                name,
                reference.oracle,
                Metric::Misclassified,
                miscl,
                0.0,
                Value::Text(format!("missed {} spurious {}", cmp.missed, cmp.spurious)),
                Value::Text(format!("{} hits", want.len())),
            ));
        }
        (rows, times)
    };
    // Rays in parallel; results gathered in ray order, so the output is deterministic.
    type PerRay = (Vec<Measured>, Vec<(usize, f64)>);
    let results: Vec<PerRay> = rays.par_iter().enumerate().map(per_ray).collect();
    for (r, t) in results {
        for x in r {
            ctx.push(x);
        }
        for (k, dt) in t {
            times[k].ns.push(dt);
        }
    }
    times.into_iter().filter(|t| !t.ns.is_empty()).collect()
}
