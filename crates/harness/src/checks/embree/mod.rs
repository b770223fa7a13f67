//! The Embree triangle-mesh oracle (issue: "an independent mesh oracle"): each surface is
//! tessellated at the case's resolutions, traced by Embree, and compared with the certified
//! nearest hit.
//!
//! **Expected agreement.** A triangle inscribed in a sphere of radius 1/κ deviates from it
//! by κρ²/2 to first order, ρ its circumradius when the circumcentre lies inside (acute
//! triangles: ρ ≤ h/√3 for longest edge h, so ≤ κh²/6), and by the chord sagitta κh²/8 at the
//! longest edge otherwise. With κ the largest principal curvature at the reference hit and a
//! 1.5× margin for its variation across the triangle, s = κh²/4. Along a ray meeting the
//! surface at angle θ to its normal that moves the hit by about s/|cos θ|; f32 vertices and
//! ray add ~2⁻²² of the coordinates' size. So a hit agrees when |t_embree − t_ref| ≤
//! (s + f32)/|cos θ|. Near the silhouette (|cos θ| ≤ hκ,
//! where the ray passes within s of the outline) a hit/miss disagreement is expected; any
//! other disagreement is genuine (a bug on one side) and fails, naming the ray in hex.

use crate::checks::ctx::{CheckCtx, Measured};
use crate::geom::curvature::{h_implicit_std, k_implicit_std};
use crate::geom::derivative::implicit_autodiff;
use crate::geom::formula::Formula;
use crate::geom::implicit::Implicit;
use crate::geom::surface::Model;
use crate::inputs::rays::random_ray;
use crate::intersect::{intersect, Method, Ray, Target};
use crate::rows::{Input, Label, MethodId, Metric, Oracle, Value};
use crate::spec::EmbreeSpec;
pub mod oracle;
use crate::checks::ray_reference::reference;
use crate::geom::parametric::Parametric;
use crate::numeric::stats::summarize;
use nalgebra::Vector3;
pub use oracle::{first_hit, first_hits, with_scene};
use oracle::{trace, Mesh};

pub use crate::rows::embree::{Agreement, EmbreeRow, COLUMNS};

/// A latitude–longitude sphere: n around, n/2 from pole to pole.
pub fn uv_sphere(center: [f64; 3], r: f64, n: usize) -> Mesh {
    let m = (n / 2).max(2);
    let mut vertices = vec![];
    for i in 0..=m {
        let th = std::f64::consts::PI * i as f64 / m as f64;
        for j in 0..n {
            let ph = std::f64::consts::TAU * j as f64 / n as f64;
            let p = Vector3::from(center) + Vector3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()) * r;
            vertices.push([p[0] as f32, p[1] as f32, p[2] as f32]);
        }
    }
    let id = |i: usize, j: usize| (i * n + j % n) as u32;
    let mut triangles = vec![];
    for i in 0..m {
        for j in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            // Ring 0 and ring m are the poles (n copies of one point): skip the degenerate half.
            if i + 1 < m {
                triangles.push([a, b, c]);
            }
            if i > 0 {
                triangles.push([a, c, d]);
            }
        }
    }
    Mesh { vertices, triangles }
}

fn transform(mesh: &mut Mesh, map: &crate::geom::affine::Affine) {
    for v in mesh.vertices.iter_mut() {
        let p = map.point(&Vector3::new(v[0] as f64, v[1] as f64, v[2] as f64));
        *v = [p[0] as f32, p[1] as f32, p[2] as f32];
    }
}

/// The mesh of a model at resolution n: sphere (lat–long), torus (its (s, t) grid), each
/// deformed by transforming the vertices by M; anything else by marching tetrahedra over its
/// bounding box.
pub fn tessellate(m: &Model, n: usize) -> Option<Mesh> {
    let base = m.deformation.as_ref().and_then(|d| d.old_implicit.as_ref()).or(m.implicit.as_ref())?;
    let mut mesh = match base {
        Implicit::Sphere { center, r } => uv_sphere(*center, *r, n),
        Implicit::Torus { major, minor } => Mesh::grid(&Parametric::Torus { major: *major, minor: *minor }, n, n, true, true),
        _ => {
            let imp = m.implicit.as_ref()?;
            return Some(Mesh::isosurface(&|p| imp.value(p), m.bound.0, m.bound.1 * 1.05, n));
        }
    };
    if let Some(d) = &m.deformation {
        transform(&mut mesh, &d.map);
    }
    Some(mesh)
}

fn analytic_method(m: &Model) -> Method {
    use crate::solver::builtin::{QUARTIC_ODM, STURM_BISECT};
    match (&m.implicit, m.deformation.as_ref().and_then(|d| d.old_implicit.as_ref())) {
        (_, Some(Implicit::Sphere { .. })) => Method::Deformed(Box::new(Method::SphereGeometric)),
        (_, Some(Implicit::Torus { .. })) => Method::Deformed(Box::new(Method::TorusShifted(QUARTIC_ODM))),
        (Some(Implicit::Sphere { .. }), _) => crate::rows::embree::sphere_method(),
        (Some(Implicit::Torus { .. }), _) => crate::rows::embree::torus_method(),
        _ => Method::ImplicitF64(STURM_BISECT),
    }
}

/// Run the oracle on one surface; returns check rows and table rows.
pub fn run(ctx: &mut CheckCtx, m: &Model, spec: &EmbreeSpec) -> Vec<EmbreeRow> {
    let mut rng = ctx.rng("embree");
    let center = Vector3::from(m.bound.0);
    let rays: Vec<Ray> = (0..spec.rays)
        .map(|_| {
            let (o, d) = random_ray(&mut rng, m.bound.1);
            Ray { origin: o + center, dir: d, t_min: 0.0, t_max: f64::INFINITY }
        })
        .collect();
    let Some(imp) = m.implicit.as_ref() else {
        return vec![];
    };
    // Reference nearest hits (once per ray) and the geometry there.
    let (refs, used) = crate::solver::reference::traced(|| {
        rays.iter()
            .map(|r| {
                let roots = reference(m, r)?.ok()?.roots;
                let t = roots.into_iter().find(|t| *t >= 0.0)?;
                let p = r.at(t);
                let (_, g, h) = implicit_autodiff(imp, &p);
                let (k, hh) = (k_implicit_std(&g, &h), h_implicit_std(&g, &h));
                let kappa = hh.abs() + (hh * hh - k).max(0.0).sqrt();
                let cos = (g.normalize().dot(&r.dir.normalize())).abs();
                Some((t, cos, kappa))
            })
            .collect::<Vec<Option<(f64, f64, f64)>>>()
    });
    ctx.count_reference(crate::rows::env::SourceKind::Embree, "random".into(), &used);
    // The analytic method on the same rays: time and error.
    let method = analytic_method(m);
    let target = Target::of(m);
    let t0 = std::time::Instant::now();
    let analytic: Vec<Option<f64>> = rays.iter().map(|r| intersect(target, r, &method).ok().and_then(|h| h.first().map(|x| x.t))).collect();
    let analytic_ns = t0.elapsed().as_nanos() as f64 / rays.len() as f64;
    // t only: the bare closed form / quartic, without hit records. Each ray's first t is
    // stored (NaN: no hit) in a slot allocated before the clock starts, so that its error is
    // measured with the rest at the cost of one store.
    let mut t_only = vec![f64::NAN; rays.len()];
    let mut hits: Vec<Result<Option<f64>, crate::intersect::IntersectError>> = vec![Ok(None); rays.len()];
    let t0 = std::time::Instant::now();
    match (imp, m.deformation.as_ref(), &method) {
        (Implicit::Sphere { center, r }, None, _) => {
            let c = Vector3::from(*center);
            for (ray, slot) in rays.iter().zip(t_only.iter_mut()) {
                let f = ray.origin - c;
                let a = ray.dir.norm_squared();
                let bp = -f.dot(&ray.dir);
                let perp = f + ray.dir * (bp / a);
                let disc = r * r - perp.norm_squared();
                if disc >= 0.0 {
                    let q = bp + bp.signum() * (a * disc).sqrt();
                    *slot = (f.norm_squared() - r * r) / q;
                }
            }
        }
        (Implicit::Torus { major, minor }, None, Method::TorusCulled(solver)) => {
            // The analytic method's own path, first hit only: on quartic-fast, two rays at a
            // time in the lanes of one register, each ray's result the one-ray path's.
            crate::intersect::torus::first_hits(*major, *minor, &rays, *solver, &mut hits);
            for (hit, slot) in hits.iter().zip(t_only.iter_mut()) {
                if let Ok(Some(t)) = hit {
                    *slot = *t;
                }
            }
        }
        _ => {
            for (ray, slot) in rays.iter().zip(t_only.iter_mut()) {
                if let Some(h) = intersect(target, ray, &method).ok().and_then(|h| h.first().map(|x| x.t)) {
                    *slot = h;
                }
            }
        }
    }
    let analytic_ns_t_only = t0.elapsed().as_nanos() as f64 / rays.len() as f64;
    std::hint::black_box(&t_only);
    let t_only: Vec<Option<f64>> = t_only.into_iter().map(|t| (!t.is_nan()).then_some(t)).collect();
    let analytic_err_max = analytic
        .iter()
        .chain(&t_only)
        .zip(refs.iter().chain(&refs))
        .filter_map(|(a, r)| match (a, r) {
            (Some(a), Some((t, _, _))) => Some((a - t).abs()),
            _ => None,
        })
        .fold(0.0, f64::max);
    let f32rays: Vec<([f32; 3], [f32; 3])> =
        rays.iter().map(|r| (r.origin.map(|x| x as f32).into(), r.dir.map(|x| x as f32).into())).collect();
    let mut rows = vec![];
    for &n in &spec.resolutions {
        let Some(mesh) = tessellate(m, n) else {
            continue;
        };
        let h = mesh.max_edge();
        let tr = trace(&mesh, &f32rays);
        let (mut agree, mut sil, mut gen) = (0, 0, 0);
        let mut errs = vec![];
        for (i, ((ray, e), r)) in rays.iter().zip(&tr.hits).zip(&refs).enumerate() {
            let f32err = 2f64.powi(-22) * (ray.origin.norm() + e.map(|t| t as f64).unwrap_or(0.0) * ray.dir.norm() + m.bound.1);
            let (verdict, err, bound) = match (e.map(|t| t as f64), r) {
                (None, None) => (Agreement::Agree, 0.0, 0.0),
                (Some(te), Some((t, cos, kappa))) => {
                    let sag = kappa * h * h / 4.0;
                    let bound = (sag + f32err) / cos.max(1e-12);
                    let err = (te - t).abs();
                    if *cos > h * kappa {
                        errs.push(err);
                    }
                    if err <= bound {
                        (Agreement::Agree, err, bound)
                    } else if *cos <= h * kappa {
                        (Agreement::Silhouette, err, bound)
                    } else {
                        (Agreement::Genuine, err, bound)
                    }
                }
                (None, Some((t, cos, kappa))) => {
                    (if *cos <= h * kappa { Agreement::Silhouette } else { Agreement::Genuine }, f64::INFINITY, *t)
                }
                (Some(te), None) => {
                    let q = ray.at(te);
                    let (f, g, _) = implicit_autodiff(imp, &q);
                    let dist = (f / g.norm()).abs();
                    let kappa = 1.0 / m.scale;
                    (
                        if dist <= 2.0 * (kappa * h * h / 4.0 + f32err) { Agreement::Silhouette } else { Agreement::Genuine },
                        f64::INFINITY,
                        dist,
                    )
                }
            };
            match verdict {
                Agreement::Agree => agree += 1,
                Agreement::Silhouette => sil += 1,
                Agreement::Genuine => gen += 1,
            }
            ctx.push(Measured {
                label: Label::Formula(Formula::OracleEmbree),
                method: MethodId::Embree(n),
                oracle: Oracle::Certified,
                sample: i,
                metric: Metric::GenuineDisagreement,
                error: if verdict == Agreement::Genuine { 1.0 } else { 0.0 },
                tolerance: 0.0,
                value: Value::Text(format!(
                    "{verdict}: embree {} ref {} err {err:.3e} bound {bound:.3e}",
                    e.map(|t| format!("{t:e}")).unwrap_or("miss".into()),
                    r.map(|x| format!("{:e}", x.0)).unwrap_or("miss".into())
                )),
                reference: Value::text("agree or silhouette"),
                sweep: None,
                input: Input::Ray { origin: ray.origin, dir: ray.dir, range: None },
            });
        }
        let s = summarize(&errs);
        rows.push(EmbreeRow {
            case: ctx.case.to_string(),
            surface: ctx.subject.to_string(),
            resolution: n,
            triangles: mesh.triangles.len(),
            max_edge: h,
            rays: rays.len(),
            agree,
            silhouette: sil,
            genuine: gen,
            t_err_max: s.max,
            t_err_p99: s.p99,
            embree_ns_single: tr.ns_single,
            embree_ns_stream: tr.ns_stream,
            embree_ns_all_threads: tr.ns_all_threads,
            analytic_method: method.name(),
            analytic_ns,
            analytic_ns_t_only,
            analytic_err_max,
        });
    }
    rows
}
