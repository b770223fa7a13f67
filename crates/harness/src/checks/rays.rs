//! The intersection checks (§3): every requested method on every ray of a surface (explicit,
//! sweeps, `vary` rays, random), against the reference hits ([`crate::checks::ray_reference`]);
//! two rows per ray and method (`t-rel`, `misclassified`) and the time of each call.

use crate::checks::ctx::{CheckCtx, Measured};
use crate::checks::ray_reference::{ray_condition, reference_in, root_condition};
use crate::checks::roots::{compare_ray, FloorRoot};
use crate::geom::surface::Model;
use crate::inputs::classes::class_ray;
use crate::inputs::rays::{sweep_rays, vary_rays};
use crate::intersect::{intersect, locate, Hit, IntersectError, Method, Ray, Target};
use crate::rows::{Input, Label, MethodId, Metric, RayFamily, Timing, Value};
use crate::solver::reference::Tally;
use crate::spec::names::{RayClass, Sweep, SweepAt, SweepTag};
use crate::spec::{CaseSurface, RaySpec};
use crate::tolerance;
use rayon::prelude::*;
use std::time::Instant;

pub use crate::intersect::defaults::{applies, default_methods, methods_for};

/// The rays of one surface, in order: explicit, sweeps, `vary` rays, random. The random
/// rays are drawn a chunk at a time (from the one stream, so the rays do not depend on the
/// chunk size), so memory does not grow with their number.
pub struct SurfaceRays<'a> {
    fixed: std::vec::IntoIter<(Ray, Option<SweepTag>)>,
    rng: rand_chacha::ChaCha8Rng,
    random_left: usize,
    /// The random rays drawn so far (ray i is of class i mod |classes|).
    drawn: usize,
    classes: Vec<RayClass>,
    model: &'a Model,
    range: (f64, f64),
    /// The families of the rays, in first-appearance order.
    pub families: Vec<RayFamily>,
}

impl<'a> SurfaceRays<'a> {
    /// The rays of surface `s` for `spec`, drawn from the item's seed.
    pub fn new(ctx: &CheckCtx, s: &'a CaseSurface, spec: &RaySpec) -> SurfaceRays<'a> {
        let m = &s.model;
        let mut rays: Vec<(Ray, Option<SweepTag>)> = spec.explicit.iter().map(|r| (*r, None)).collect();
        for sw in &spec.sweeps {
            rays.extend(sweep_rays(sw, m).into_iter().map(|(r, t)| (r, Some(t))));
        }
        if let Some(v) = &s.vary {
            rays.extend(vary_rays(m, v).into_iter().map(|(r, t)| (r, Some(t))));
        }
        let mut families = crate::numeric::unique(rays.iter().map(|(_, t)| family(t)));
        let classes = spec.classes.clone();
        // The one class of today's random rays keeps their family (and baselines) as before.
        let drawn_families: Vec<RayFamily> = match classes.as_slice() {
            [RayClass::Outside] => vec![RayFamily::Random],
            _ => classes.iter().map(|c| RayFamily::Sweep(Sweep::Class(*c))).collect(),
        };
        // `outside` stands in for a class that cannot be drawn on the surface.
        let fallback = (classes.as_slice() != [RayClass::Outside]).then_some(RayFamily::Sweep(Sweep::Class(RayClass::Outside)));
        for f in drawn_families.into_iter().take(spec.random).chain(fallback.filter(|_| spec.random > 0)) {
            if !families.contains(&f) {
                families.push(f);
            }
        }
        SurfaceRays {
            fixed: rays.into_iter(),
            rng: ctx.rng("rays"),
            random_left: spec.random,
            drawn: 0,
            classes,
            model: m,
            range: (spec.t_min, spec.t_max),
            families,
        }
    }

    /// The next rays, at most `n` (none at the end).
    pub fn chunk(&mut self, n: usize) -> Vec<(Ray, Option<SweepTag>)> {
        let mut out: Vec<(Ray, Option<SweepTag>)> = self.fixed.by_ref().take(n).collect();
        while out.len() < n && self.random_left > 0 {
            self.random_left -= 1;
            let class = self.classes[self.drawn % self.classes.len()];
            self.drawn += 1;
            // A class that cannot be drawn on this surface (no point on it found) leaves an
            // `outside` ray in its place, tagged as such.
            let (ray, class) = match class_ray(class, self.model, &mut self.rng, self.range) {
                Some(r) => (r, class),
                None => (
                    class_ray(RayClass::Outside, self.model, &mut self.rng, self.range).expect("outside rays always exist"),
                    RayClass::Outside,
                ),
            };
            let tag = match self.classes.as_slice() {
                [RayClass::Outside] => None,
                _ => Some(SweepTag { sweep: Sweep::Class(class), at: SweepAt::Drawn }),
            };
            out.push((ray, tag));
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

/// What one ray's checks need besides the ray: the surface, the methods and the tolerances.
pub struct RayJudge<'a> {
    /// The surface's model.
    pub m: &'a Model,
    /// Its forms, for the intersection methods.
    pub target: Target<'a>,
    /// The ray methods to judge.
    pub methods: &'a [Method],
    /// The `intersect-t` and `dense-scan-t` tolerances (the case's values).
    pub t_int: f64,
    /// The `dense-scan-t` tolerance.
    pub t_ref: f64,
}

/// One ray judged: its rows, the time of each method's call (method index, ns), whether its
/// reference has a hit in its range, and what the certified reference did for it.
pub struct JudgedRay {
    /// The check rows.
    pub rows: Vec<Measured>,
    /// Each method's call time: (method index, ns).
    pub times: Vec<(usize, f64)>,
    /// The reference has a hit in the ray's range.
    pub hit_in_range: bool,
    /// What the certified reference did for this ray.
    pub tally: Tally,
}

/// The rows of ray number `i` (its sample index) through every method of `j`.
pub fn judge_ray(j: &RayJudge, i: usize, ray: &Ray, tag: &Option<SweepTag>) -> JudgedRay {
    let RayJudge { m, target, methods, t_int, t_ref } = *j;

    let mut rows = vec![];
    let mut times = vec![];
    let input = Input::Ray { origin: ray.origin, dir: ray.dir, range: Some((ray.t_min, ray.t_max)) };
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
    // The certified roots of the whole line: the ones just beyond t_min and t_max decide
    // whether a hit at an end of the range may go either way.
    let (reference, tally) = crate::solver::reference::traced(|| reference_in(m, ray, (f64::NEG_INFINITY, f64::INFINITY)));
    let Some(reference) = reference else {
        return JudgedRay { rows, times, hit_in_range: false, tally };
    };
    // The surface's length scale L in units of t: L/|v| (t is a length only when |v| = 1).
    let t_scale = m.scale / crate::numeric::norm3(&ray.dir);
    let reference = match reference {
        Ok(r) => r,
        Err(why) => {
            let l = Label::Formula(crate::geom::formula::Formula::IntersectImplicit);
            rows.push(row(
                l,
                MethodId::None,
                crate::rows::Oracle::Certified,
                Metric::Reference,
                f64::INFINITY,
                0.0,
                Value::Text(why),
                Value::text(""),
            ));
            return JudgedRay { rows, times, hit_in_range: false, tally };
        }
    };
    let range = (ray.t_min, ray.t_max);
    let in_range = |t: &f64| *t >= ray.t_min && *t <= ray.t_max;
    let hit_in_range = reference.roots.iter().any(in_range);
    // The tolerance of a root (relative) and its floor (absolute, in t).
    // `implicit/<solver>` solves the exactly composed polynomial rounded once: its floor
    // is that polynomial's. Every other method computes from the f64 ray, and has the
    // ray problem's floor too (the larger of the two).
    let tol_of = |t: f64, exact: bool| match (&reference.coeffs, &m.implicit) {
        (Some(c), Some(imp)) => {
            let k = root_condition(c, t, t_scale);
            (t_int * f64::EPSILON * if exact { k } else { k.max(ray_condition(imp, ray, t, m.scale)) }).max(4.0 * f64::EPSILON)
        }
        _ => t_ref,
    };
    // The floor that decides whether a root may go either way, and the backward error
    // within which a hit with no reference root is no error, are those of the method's
    // own problem. For `implicit/<solver>` that is the exactly composed polynomial
    // rounded once: its floor 64·ε·cond(t), and |p(x)| ≤ 64·ε·Σ|cᵢ||x|ⁱ. Every other
    // method computes from the f64 ray: the ray problem's floor (one rounding of each
    // input), and a hit whose point lies within that backward error of the surface,
    // |F(L(x))|/|∇F| ≤ 64·ε·(|P| + |x||v| + L). Not the polynomial's, which is far
    // larger wherever composing F(L(t)) cancels (a ray from 10¹² radii): a method that
    // loses such hits is wrong, not ambiguous.
    let floor_of = |t: f64, exact: bool| match (&reference.coeffs, &m.implicit) {
        (Some(c), Some(_)) if exact => tol_of(t, true) * t.abs().max(t_scale),
        (_, Some(imp)) => (t_int * f64::EPSILON * ray_condition(imp, ray, t, m.scale)).max(4.0 * f64::EPSILON) * t.abs().max(t_scale),
        _ => t_ref * t.abs().max(t_scale),
    };
    let backward_ok = |x: f64, exact: bool| match (&reference.coeffs, &m.implicit) {
        (Some(c), Some(_)) if exact => {
            crate::numeric::eft::comp_horner(c, x).abs() <= t_int * f64::EPSILON * crate::numeric::poly::abs_horner(c, x)
        }
        (_, Some(imp)) => {
            let q = ray.at(x);
            let size = crate::numeric::norm3(&ray.origin) + x.abs() * crate::numeric::norm3(&ray.dir) + m.scale;
            imp.value(&q).abs() / crate::numeric::norm3(&imp.grad_analytic(&q)) <= t_int * f64::EPSILON * size
        }
        _ => false,
    };
    for (k, method) in methods.iter().enumerate() {
        let label = Label::Formula(method.formula());
        let name = MethodId::named(method.name());
        // User code (a plugin, or an intersector registered from Rust): its contract is judged.
        let plugin = method.plugin().is_some() || method.external().is_some();
        if plugin {
            crate::plugin::take_violations();
        }
        let t0 = Instant::now();
        let got = intersect(target, ray, method);
        let dt = t0.elapsed().as_nanos() as f64;
        let mut broken: Vec<String> = if plugin { crate::plugin::take_violations() } else { vec![] };
        let hits: Vec<Hit> = match got {
            Ok(h) => h,
            Err(IntersectError::NotApplicable { .. }) => continue,
            Err(e) => {
                rows.push(row(
                    label,
                    name.clone(),
                    reference.oracle,
                    Metric::TRel,
                    f64::INFINITY,
                    0.0,
                    Value::Text(format!("error: {e}")),
                    Value::List(reference.roots.clone()),
                ));
                if plugin {
                    rows.push(contract_row(&row, label, name, reference.oracle, &broken));
                }
                continue;
            }
        };
        times.push((k, dt));
        // What the method returned, as it returned it: a plugin's hits are judged, not repaired.
        let found: Vec<f64> = hits.iter().map(|h| h.t).collect();
        if method.external().is_some() {
            broken.extend(contract_violations(&found, ray));
        }
        // What this method can see: a parametric patch only its own domain, sphere tracing the nearest hit.
        let mut want: Vec<f64> = reference.roots.clone();
        if let (Method::ParametricNewton | Method::ParametricSubdivision, Some(p)) = (method, &m.parametric) {
            want.retain(|t| locate(p, &ray.at(*t), m.scale).is_some());
            want.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * t_scale);
        }
        if matches!(method, Method::SphereTrace) {
            want.retain(in_range);
            want.truncate(1);
        }
        let exact = matches!(method, Method::Implicit(_));
        let floors: Vec<FloorRoot> = want.iter().map(|t| FloorRoot { t: *t, floor: floor_of(*t, exact) }).collect();
        let cmp = compare_ray(&found, &floors, range, t_scale, &|x| backward_ok(x, exact));
        let tol = cmp.matched.iter().map(|t| tol_of(*t, exact)).fold(4.0 * f64::EPSILON, f64::max);
        let shown: Vec<f64> = want.iter().copied().filter(in_range).collect();
        rows.push(row(
            label,
            name.clone(),
            reference.oracle,
            Metric::TRel,
            cmp.max_rel,
            tol,
            Value::List(found),
            Value::List(shown.clone()),
        ));
        let miscl = (cmp.missed + cmp.spurious) as f64;
        rows.push(row(
            label,
            name.clone(),
            reference.oracle,
            Metric::Misclassified,
            miscl,
            0.0,
            Value::Text(format!("missed {} spurious {}", cmp.missed, cmp.spurious)),
            Value::Text(if cmp.optional > 0 {
                format!("{} hits ({} either way)", shown.len(), cmp.optional)
            } else {
                format!("{} hits", shown.len())
            }),
        ));
        if plugin {
            rows.push(contract_row(&row, label, name, reference.oracle, &broken));
        }
    }
    JudgedRay { rows, times, hit_in_range, tally }
}

/// Every ray of `spec` through every method, on one surface; returns the timings.
pub fn ray_checks(ctx: &mut CheckCtx, s: &CaseSurface, spec: &RaySpec) -> Vec<Timing> {
    let m = &s.model;
    let mut rays = SurfaceRays::new(ctx, s, spec);
    // The methods this item runs (a plugin worker runs its plugin alone): the timings are
    // laid out by this list, the one `judge_ray` indexes its times by.
    let select = ctx.select.clone();
    let methods: Vec<Method> = methods_for(m, &spec.methods, ctx.plugins).into_iter().filter(|x| select.keeps(x)).collect();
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
    let judge = RayJudge { m, target, methods: &methods, t_int, t_ref };
    let nf = fams.len();
    let per_ray = |(i, (ray, tag)): (usize, &(Ray, Option<SweepTag>))| -> JudgedRay {
        let mut r = judge_ray(&judge, i, ray, tag);
        for t in r.times.iter_mut() {
            t.0 = t.0 * nf + fam_index(tag);
        }
        r
    };
    // Rays in parallel, a chunk at a time; results gathered in ray order, so the output is
    // deterministic.
    let mut first = 0;
    // Per family: rays, and rays whose reference has a hit in range.
    let mut reach = vec![(0usize, 0usize); fams.len()];
    let mut used = vec![Tally::ZERO; fams.len()];
    loop {
        let chunk = rays.chunk(RAY_CHUNK);
        if chunk.is_empty() {
            break;
        }
        let results: Vec<JudgedRay> = chunk.par_iter().enumerate().map(|(i, r)| per_ray((first + i, r))).collect();
        for (JudgedRay { rows: r, times: t, hit_in_range: hit, tally }, (_, tag)) in results.into_iter().zip(&chunk) {
            used[fam_index(tag)] += tally;
            let f = &mut reach[fam_index(tag)];
            f.0 += 1;
            f.1 += usize::from(hit);
            for x in r {
                ctx.push(x);
            }
            for (k, dt) in t {
                times[k].ns.push(dt);
            }
        }
        first += chunk.len();
    }
    for (f, t) in fams.iter().zip(&used) {
        ctx.count_reference(crate::rows::env::SourceKind::Rays, f.to_string(), t);
    }
    // A class or ray sweep whose every ray misses cannot fail: the family itself fails.
    if !methods.is_empty() && select.keeps_builtins() {
        for (f, (n, hit)) in fams.iter().zip(&reach) {
            // (Tangent rays graze by construction: whether the f64 ray touches is rounding's.)
            let RayFamily::Sweep(sw @ (Sweep::Class(_) | Sweep::Ray(..))) = f else { continue };
            if *sw == Sweep::Class(RayClass::Tangent) {
                continue;
            }
            if *n > 0 && *hit == 0 {
                ctx.push(Measured {
                    label: Label::Formula(crate::geom::formula::Formula::IntersectImplicit),
                    method: MethodId::None,
                    oracle: crate::rows::Oracle::Certified,
                    sample: 0,
                    metric: Metric::Vacuous,
                    error: *n as f64,
                    tolerance: 0.0,
                    value: Value::Text(format!("every one of the {n} rays of `{sw}` misses the surface: its rows could not fail")),
                    reference: Value::text(""),
                    sweep: Some(SweepTag { sweep: *sw, at: SweepAt::Drawn }),
                    input: Input::None,
                });
            }
        }
    }
    times.into_iter().filter(|t| !t.ns.is_empty()).collect()
}

/// The contract a plugin's hits break on `ray`: each hit a finite t in [t_min, t_max], in
/// ascending order (the header's rules; the count is checked at the call).
pub fn contract_violations(found: &[f64], ray: &Ray) -> Vec<String> {
    use crate::numeric::hexfloat::hex;
    let mut v = vec![];
    for t in found {
        if !t.is_finite() {
            v.push(format!("returned t = {t}"));
        } else if *t < ray.t_min || *t > ray.t_max {
            v.push(format!("returned t = {} outside [t_min, t_max] = [{}, {}]", hex(*t), hex(ray.t_min), hex(ray.t_max)));
        }
    }
    if found.windows(2).any(|w| !(w[0] <= w[1])) {
        v.push(format!("hits not ascending: {found:?}"));
    }
    v
}

/// The `contract` row of one plugin call: the number of violations, each named.
fn contract_row(
    row: &dyn Fn(Label, MethodId, crate::rows::Oracle, Metric, f64, f64, Value, Value) -> Measured,
    label: Label,
    name: MethodId,
    oracle: crate::rows::Oracle,
    broken: &[String],
) -> Measured {
    let text = if broken.is_empty() { "kept".to_string() } else { broken.join("; ") };
    row(
        label,
        name,
        oracle,
        Metric::Contract,
        broken.len() as f64,
        0.0,
        Value::Text(text),
        Value::text("the plugin contract (cases/README.md)"),
    )
}
