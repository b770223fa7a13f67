//! The intersection checks (§3): every requested method on every ray, against the certified
//! reference (polynomial surfaces) or a dense scan (the blend).

use crate::spec::{Case, RaySpec};
use crate::numeric::certified::{expanded, real_roots_int};
use crate::rows::check::{hex, hex3, num, Check};
use crate::inputs::families::{compare, random_ray};
use crate::geom::implicit::Implicit;
use crate::intersect::{intersect, locate, Hit, IntersectError, Method, Ray};
use crate::geom::surface::Model;
use crate::inputs::samples::rng_for;
use crate::solver::horner_d;
use crate::tolerance;
use nalgebra::Vector3;
use rayon::prelude::*;
use std::time::Instant;

/// Intersection timings of one method on one surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Timing {
    pub case: String,
    pub surface: String,
    pub formula: String,
    pub method: String,
    /// The problem family of the rays: a sweep name, or `random` (random and explicit rays).
    pub family: String,
    /// ns per intersect call, one entry per ray.
    pub ns: Vec<f64>,
}

/// The problem family of a ray from its tag (`sweep=<family>:…`), `random` when untagged.
pub fn family_of(tag: &str) -> &str {
    match tag.strip_prefix("sweep=") {
        Some(rest) => rest.split([':', ';']).next().unwrap_or(rest),
        None => "random",
    }
}

/// The lecture label of a method: 3.2 parametric, 3.3 deformed, 3.1 otherwise.
pub fn label(m: &Method) -> &'static str {
    match m {
        Method::ParametricNewton | Method::ParametricSubdivision => "3.2",
        Method::Deformed(_) => "3.3",
        _ => "3.1",
    }
}

/// The methods run when a case does not list any, by what the surface is.
pub fn default_methods(m: &Model) -> Vec<String> {
    let deg = m
        .implicit
        .as_ref()
        .and_then(|i| i.poly())
        .map(|p| p.degree());
    let mut v: Vec<String> = match deg {
        Some(2) => [
            "quadratic-naive",
            "quadratic-stable",
            "roots-crate",
            "companion-eigen",
        ]
        .iter()
        .map(|s| format!("implicit/{s}"))
        .collect(),
        Some(3) => [
            "cubic-cardano",
            "cubic-blinn",
            "roots-crate",
            "sturm-bisect",
        ]
        .iter()
        .map(|s| format!("implicit/{s}"))
        .collect(),
        Some(4) => [
            "quartic-ferrari",
            "quartic-odm",
            "roots-crate",
            "companion-eigen",
            "sturm-bisect",
            "aberth",
        ]
        .iter()
        .map(|s| format!("implicit/{s}"))
        .collect(),
        Some(_) => ["sturm-bisect", "aberth", "companion-eigen"]
            .iter()
            .map(|s| format!("implicit/{s}"))
            .collect(),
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
    v
}

/// The intersection methods run on `m`: the case's `names` (the surface's defaults when
/// empty), keeping those that apply to its degree. A case may list methods for several
/// surface kinds: a solver method applies to the surfaces whose F has a degree the solver
/// supports.
pub fn methods_for(m: &Model, names: &[String]) -> Vec<Method> {
    let names = if names.is_empty() {
        default_methods(m)
    } else {
        names.to_vec()
    };
    let degree = m
        .implicit
        .as_ref()
        .and_then(|i| i.poly())
        .map(|p| p.degree() as usize);
    names
        .iter()
        .filter_map(|n| Method::parse(n))
        .filter(|x| applies(x, degree))
        .collect()
}

/// Does `m` apply to a surface whose F has total degree `degree` (None: not polynomial)?
/// Solver-based methods need a degree their solver supports; other methods decide per ray.
pub fn applies(m: &Method, degree: Option<usize>) -> bool {
    match m {
        Method::Implicit(s) | Method::ImplicitF64(s) | Method::TorusShifted(s) => {
            degree.is_none_or(|d| s.supports(d))
        }
        Method::Deformed(inner) => applies(inner, degree),
        _ => true,
    }
}

/// First-order condition number of a root t of p, relative to max(|t|, L):
/// Σ|cᵢ||t|ⁱ / (|p′(t)| · max(|t|, L)). +∞ at a multiple root.
pub fn root_condition(c: &[f64], t: f64, scale: f64) -> f64 {
    let abs: Vec<f64> = c.iter().map(|x| x.abs()).collect();
    let (mag, _) = horner_d(&abs, t.abs());
    let (_, d) = horner_d(c, t);
    let k = mag / (d.abs() * t.abs().max(scale));
    if k.is_nan() {
        f64::INFINITY
    } else {
        k
    }
}

/// Reference roots by a dense scan of F along the ray (non-polynomial F): 20 000 samples
/// over [t_min, t_far], each sign change bisected to the last bit.
pub fn dense_scan(s: &Implicit, ray: &Ray, t_far: f64) -> Vec<f64> {
    let t0 = if ray.t_min.is_finite() {
        ray.t_min
    } else {
        0.0
    };
    let t1 = ray.t_max.min(t_far);
    let n = 20_000;
    let f = |t: f64| s.value(&ray.at(t));
    let mut out = vec![];
    let mut prev = (t0, f(t0));
    for i in 1..=n {
        let t = t0 + (t1 - t0) * i as f64 / n as f64;
        let v = f(t);
        if (v > 0.0) != (prev.1 > 0.0) {
            let (mut a, mut b) = (prev.0, t);
            let sa = prev.1 > 0.0;
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if m <= a || m >= b {
                    break;
                }
                if (f(m) > 0.0) == sa {
                    a = m;
                } else {
                    b = m;
                }
            }
            out.push(0.5 * (a + b));
        }
        prev = (t, v);
    }
    out
}

/// The reference hits of one ray.
pub struct Reference {
    pub roots: Vec<f64>,
    /// f64 coefficients of F(L(t)) when polynomial, for the condition-number tolerance.
    pub coeffs: Option<Vec<f64>>,
    pub oracle: &'static str,
}

/// The reference hits of `ray` on `m`: certified (polynomial F) or a dense scan; None without an implicit form.
pub fn reference(m: &Model, ray: &Ray) -> Option<Result<Reference, String>> {
    let imp = m.implicit.as_ref()?;
    if let Some((p, k)) = imp.line_poly_int(ray.origin.into(), ray.dir.into()) {
        let (kn, kd) = (k.numer().clone(), k.denom().clone());
        let coeffs: Vec<f64> = p
            .iter()
            .map(|c| crate::numeric::exact::div_to_f64(&(c * &kd), &kn))
            .collect();
        return Some(match real_roots_int(&p, ray.t_min, ray.t_max) {
            Ok(r) => Ok(Reference {
                roots: expanded(&r),
                coeffs: Some(coeffs),
                oracle: "certified",
            }),
            Err(e) => Err(e.to_string()),
        });
    }
    let far = (Vector3::from(m.bound.0) - ray.origin).norm() / ray.dir.norm()
        + 2.0 * m.bound.1 / ray.dir.norm();
    Some(Ok(Reference {
        roots: dense_scan(imp, ray, far),
        coeffs: None,
        oracle: "dense-scan",
    }))
}

/// The rays of a sweep family, each with its tag `sweep=<kind>[-edge]:k=<k>`.
pub fn sweep_rays(sw: &crate::spec::SweepSpec, c: Vector3<f64>, r: f64) -> Vec<(Ray, String)> {
    let (u, w) = crate::spec::vary::frame();
    let mut out = vec![];
    let name = if sw.kind == "distance" && sw.target == "edge" {
        "distance-edge".to_string()
    } else {
        sw.kind.clone()
    };
    for k in sw.exponents[0]..=sw.exponents[1] {
        let ray = match sw.kind.as_str() {
            "distance" => {
                let o = c + u * (r * 10f64.powi(k));
                let aim = if sw.target == "edge" {
                    c + w * (r * (1.0 - 1e-3))
                } else {
                    c
                };
                Ray {
                    origin: o,
                    dir: (aim - o).normalize(),
                    t_min: 0.0,
                    t_max: f64::INFINITY,
                }
            }
            _ => {
                let b = r * (1.0 - 10f64.powi(-k));
                Ray {
                    origin: c - u * (3.0 * r) + w * b,
                    dir: u,
                    t_min: 0.0,
                    t_max: f64::INFINITY,
                }
            }
        };
        out.push((ray, format!("sweep={name}:k={k}")));
    }
    if sw.kind == "grazing" {
        for (label, b) in [("tangent", r), ("outside", r * (1.0 + 1e-12))] {
            out.push((
                Ray {
                    origin: c - u * (3.0 * r) + w * b,
                    dir: u,
                    t_min: 0.0,
                    t_max: f64::INFINITY,
                },
                format!("sweep=grazing:{label}"),
            ));
        }
    }
    out
}

fn ray_input(r: &Ray) -> String {
    format!(
        "o={};d={};t={},{}",
        hex3(&r.origin),
        hex3(&r.dir),
        hex(r.t_min),
        hex(r.t_max)
    )
}

fn ts_text(t: &[f64]) -> String {
    t.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ")
}

/// Every ray of `spec` through every method, on one surface; also the per-method times.
pub fn run_rays(case: &Case, m: &Model, seed: u64, spec: &RaySpec) -> (Vec<Check>, Vec<Timing>) {
    let mut rng = rng_for(seed ^ case.seed, &format!("{}/rays", case.name), &m.name);
    let center = Vector3::from(m.bound.0);
    let mut rays = spec.explicit.clone();
    let mut tags: Vec<String> = vec![String::new(); rays.len()];
    for sw in &spec.sweeps {
        for (ray, tag) in sweep_rays(sw, center, m.bound.1) {
            rays.push(ray);
            tags.push(tag);
        }
    }
    for (ray, tag) in crate::spec::vary::rays(m) {
        rays.push(ray);
        tags.push(tag);
    }
    for _ in 0..spec.random {
        tags.push(String::new());
        let (o, d) = random_ray(&mut rng, m.bound.1);
        rays.push(Ray {
            origin: o + center,
            dir: d,
            t_min: spec.t_min,
            t_max: spec.t_max,
        });
    }
    let methods = methods_for(m, &spec.methods);
    let target = m.target();
    let mut rows = vec![];
    let fams = crate::unique(tags.iter().map(|t| family_of(t).to_string()));
    let fam_index: Vec<usize> = tags
        .iter()
        .map(|t| fams.iter().position(|f| f == family_of(t)).unwrap_or(0))
        .collect();
    // One timing per (method, family): index k·|fams| + family.
    let mut times: Vec<Timing> = methods
        .iter()
        .flat_map(|x| {
            fams.iter().map(|f| Timing {
                case: case.name.clone(),
                surface: m.name.clone(),
                formula: label(x).into(),
                method: x.name(),
                family: f.clone(),
                ns: vec![],
            })
        })
        .collect();
    let per_ray = |(i, ray): (usize, &Ray)| -> (Vec<Check>, Vec<(usize, f64)>) {
        let mut rows = vec![];
        let mut times = vec![];
        let input = if tags[i].is_empty() {
            ray_input(ray)
        } else {
            format!("{};{}", tags[i], ray_input(ray))
        };
        let Some(reference) = reference(m, ray) else {
            return (rows, times);
        };
        let reference = match reference {
            Ok(r) => r,
            Err(why) => {
                rows.push(row(
                    case,
                    m,
                    "3.1",
                    "-",
                    "certified",
                    i,
                    "reference",
                    f64::INFINITY,
                    0.0,
                    false,
                    why,
                    String::new(),
                    &input,
                ));
                return (rows, times);
            }
        };
        for (k, method) in methods.iter().enumerate() {
            let t0 = Instant::now();
            let got = intersect(target, ray, method);
            let dt = t0.elapsed().as_nanos() as f64;
            let hits: Vec<Hit> = match got {
                Ok(h) => h,
                Err(IntersectError::NotApplicable { .. }) => continue,
                Err(e) => {
                    rows.push(row(
                        case,
                        m,
                        label(method),
                        &method.name(),
                        reference.oracle,
                        i,
                        "t-rel",
                        f64::INFINITY,
                        0.0,
                        false,
                        format!("error: {e}"),
                        ts_text(&reference.roots),
                        &input,
                    ));
                    continue;
                }
            };
            times.push((k * fams.len() + fam_index[i], dt));
            let found: Vec<f64> = hits.iter().map(|h| h.t).collect();
            // What this method can see: a parametric patch only its own domain, sphere tracing the nearest hit.
            let mut want: Vec<f64> = reference.roots.clone();
            if let (Method::ParametricNewton | Method::ParametricSubdivision, Some(p)) =
                (method, &m.parametric)
            {
                want.retain(|t| locate(p, &ray.at(*t), m.scale).is_some());
                want.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * m.scale);
            }
            if matches!(method, Method::SphereTrace) {
                want.truncate(1);
            }
            let cmp = compare(&found, &want, m.scale);
            let cond = match &reference.coeffs {
                Some(c) => want
                    .iter()
                    .map(|t| root_condition(c, *t, m.scale))
                    .fold(0.0, f64::max),
                None => 0.0,
            };
            let tol = match reference.coeffs {
                Some(_) => (case.tol(tolerance::INTERSECT_T).value * f64::EPSILON * cond)
                    .max(4.0 * f64::EPSILON),
                None => case.tol(tolerance::DENSE_SCAN_T).value,
            };
            let name = method.name();
            let err = cmp.max_rel;
            rows.push(row(
                case,
                m,
                label(method),
                &name,
                reference.oracle,
                i,
                "t-rel",
                err,
                tol,
                err <= tol,
                ts_text(&found),
                ts_text(&want),
                &input,
            ));
            let miscl = (cmp.missed + cmp.spurious) as f64;
            rows.push(row(
                case,
                m,
                label(method),
                &name,
                reference.oracle,
                i,
                "misclassified",
                miscl,
                0.0,
                miscl == 0.0,
                format!("missed {} spurious {}", cmp.missed, cmp.spurious),
                format!("{} hits", want.len()),
                &input,
            ));
        }
        (rows, times)
    };
    // Rays in parallel; results gathered in ray order, so the output is deterministic.
    let results: Vec<(Vec<Check>, Vec<(usize, f64)>)> =
        rays.par_iter().enumerate().map(per_ray).collect();
    for (r, t) in results {
        rows.extend(r);
        for (k, dt) in t {
            times[k].ns.push(dt);
        }
    }
    (
        rows,
        times.into_iter().filter(|t| !t.ns.is_empty()).collect(),
    )
}

#[allow(clippy::too_many_arguments)]
fn row(
    case: &Case,
    m: &Model,
    formula: &str,
    method: &str,
    oracle: &str,
    sample: usize,
    metric: &str,
    error: f64,
    tol: f64,
    pass: bool,
    value: String,
    reference: String,
    input: &str,
) -> Check {
    Check {
        case: case.name.clone(),
        surface: m.name.clone(),
        formula: formula.into(),
        method: method.into(),
        oracle: oracle.into(),
        sample,
        metric: metric.into(),
        error,
        tolerance: tol,
        pass,
        value,
        reference,
        input: input.into(),
    }
}
