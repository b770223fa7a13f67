//! The intersection checks (§3): every requested method on every ray of a surface (explicit,
//! sweeps, `vary` rays, random), against the reference hits ([`crate::checks::ray_reference`]);
//! two rows per ray and method (`t-rel`, `misclassified`) and the time of each call.

use crate::checks::ctx::{CheckCtx, Measured};
use crate::checks::ray_reference::{reference, root_condition};
use crate::checks::roots::compare;
use crate::inputs::rays::{random_ray, sweep_rays, vary_rays};
use crate::intersect::{intersect, locate, Hit, IntersectError, Method, Ray, Target};
use crate::rows::{Input, Label, Metric, MethodId, RayFamily, Timing, Value};
use crate::spec::names::SweepTag;
use crate::spec::{CaseSurface, RaySpec};
use crate::tolerance;
use nalgebra::Vector3;
use rayon::prelude::*;
use std::time::Instant;

pub use crate::intersect::defaults::{applies, default_methods, methods_for};

/// The rays of one surface, in order: explicit, sweeps, `vary` rays, random. The random
/// rays are drawn a chunk at a time (from the one stream, so the rays do not depend on the
/// chunk size), so memory does not grow with their number.
pub struct SurfaceRays {
    fixed: std::vec::IntoIter<(Ray, Option<SweepTag>)>,
    rng: rand_chacha::ChaCha8Rng,
    random_left: usize,
    center: Vector3<f64>,
    radius: f64,
    range: (f64, f64),
    /// The families of the rays, in first-appearance order.
    pub families: Vec<RayFamily>,
}

impl SurfaceRays {
    pub fn new(ctx: &CheckCtx, s: &CaseSurface, spec: &RaySpec) -> SurfaceRays {
        let m = &s.model;
        let center = Vector3::from(m.bound.0);
        let mut rays: Vec<(Ray, Option<SweepTag>)> = spec.explicit.iter().map(|r| (*r, None)).collect();
        for sw in &spec.sweeps {
            rays.extend(sweep_rays(sw, center, m.bound.1).into_iter().map(|(r, t)| (r, Some(t))));
        }
        if let Some(v) = &s.vary {
            rays.extend(vary_rays(m, v).into_iter().map(|(r, t)| (r, Some(t))));
        }
        let mut families = crate::numeric::unique(rays.iter().map(|(_, t)| family(t)));
        if spec.random > 0 && !families.contains(&RayFamily::Random) {
            families.push(RayFamily::Random);
        }
        SurfaceRays {
            fixed: rays.into_iter(),
            rng: ctx.rng("rays"),
            random_left: spec.random,
            center,
            radius: m.bound.1,
            range: (spec.t_min, spec.t_max),
            families,
        }
    }

    /// The next rays, at most `n` (none at the end).
    pub fn chunk(&mut self, n: usize) -> Vec<(Ray, Option<SweepTag>)> {
        let mut out: Vec<(Ray, Option<SweepTag>)> = self.fixed.by_ref().take(n).collect();
        while out.len() < n && self.random_left > 0 {
            self.random_left -= 1;
            let (o, d) = random_ray(&mut self.rng, self.radius);
            let ray = Ray {
                origin: o + self.center,
                dir: d,
                t_min: self.range.0,
                t_max: self.range.1,
            };
            out.push((ray, None));
        }
        out
    }
}

/// Rays checked at a time: their rows are made in parallel, then handed to the context.
pub const RAY_CHUNK: usize = 4096;

fn family(tag: &Option<SweepTag>) -> RayFamily {
    match tag {
        Some(t) => RayFamily::Sweep(t.sweep),
        None => RayFamily::Random,
    }
}

/// Every ray of `spec` through every method, on one surface; returns the timings.
pub fn ray_checks(ctx: &mut CheckCtx, s: &CaseSurface, spec: &RaySpec) -> Vec<Timing> {
    let m = &s.model;
    let mut rays = SurfaceRays::new(ctx, s, spec);
    let methods = methods_for(m, &spec.methods, ctx.plugins);
    // F's f64 polynomial once per surface, not per ray (implicit-f64 composes it with each ray).
    let poly = m.implicit.as_ref().and_then(|i| i.poly());
    let target = Target::of(m).with_poly(poly.as_ref());
    let fams = rays.families.clone();
    let fam_index = |t: &Option<SweepTag>| fams.iter().position(|f| *f == family(t)).unwrap_or(0);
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
        // The surface's length scale L in units of t: L/|v| (t is a length only when |v| = 1).
        let t_scale = m.scale / crate::numeric::norm3(&ray.dir);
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
            times.push((k * fams.len() + fam_index(tag), dt));
            let found: Vec<f64> = hits.iter().map(|h| h.t).collect();
            // What this method can see: a parametric patch only its own domain, sphere tracing the nearest hit.
            let mut want: Vec<f64> = reference.roots.clone();
            if let (Method::ParametricNewton | Method::ParametricSubdivision, Some(p)) = (method, &m.parametric) {
                want.retain(|t| locate(p, &ray.at(*t), m.scale).is_some());
                want.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * t_scale);
            }
            if matches!(method, Method::SphereTrace) {
                want.truncate(1);
            }
            let cmp = compare(&found, &want, t_scale);
            let tol = match &reference.coeffs {
                Some(c) => {
                    let cond = want.iter().map(|t| root_condition(c, *t, t_scale)).fold(0.0, f64::max);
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
    // Rays in parallel, a chunk at a time; results gathered in ray order, so the output is
    // deterministic.
    type PerRay = (Vec<Measured>, Vec<(usize, f64)>);
    let mut first = 0;
    loop {
        let chunk = rays.chunk(RAY_CHUNK);
        if chunk.is_empty() {
            break;
        }
        let results: Vec<PerRay> = chunk.par_iter().enumerate().map(|(i, r)| per_ray((first + i, r))).collect();
        first += chunk.len();
        for (r, t) in results {
            for x in r {
                ctx.push(x);
            }
            for (k, dt) in t {
                times[k].ns.push(dt);
            }
        }
    }
    times.into_iter().filter(|t| !t.ns.is_empty()).collect()
}
