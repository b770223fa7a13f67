//! Ray–surface intersection (§3): implicit (3.1), parametric (3.2) and deformed (3.3)
//! surfaces, plus sphere tracing for the procedural blend (§1.4).
//!
//! Every method returns the sorted hits in [t_min, t_max], each with t, the point and the
//! normal ((2.1), (2.2) or §2.3).

pub mod defaults;
pub mod external;
mod line;
mod parametric;
pub mod precision;
pub mod torus;

use crate::geom::affine::Affine;
use crate::geom::formula::Formula;
use crate::geom::implicit::Implicit;
use crate::geom::parametric::Parametric;
use crate::geom::surface::Model;
use crate::numeric::certified::CertifyError;
use crate::numeric::lanes::Lane;
use crate::numeric::poly::Poly3;
use crate::solver::{by_name, registry, SolveError, Solver};
use nalgebra::Vector3;

pub use line::{dense_scan, reference_roots};
pub use parametric::{locate, newton_hits, subdivision_hits};

/// A ray L(t) = P + t v restricted to [t_min, t_max].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// The origin O of L(t) = O + t·d.
    pub origin: Vector3<f64>,
    /// The direction d (not necessarily unit).
    pub dir: Vector3<f64>,
    /// The smallest t accepted.
    pub t_min: f64,
    /// The largest t accepted.
    pub t_max: f64,
}

/// Why a ray is not accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RayError {
    #[error("ray direction is the zero vector; accepted is any non-zero finite vector")]
    /// d = 0.
    ZeroDirection,
    #[error("ray origin or direction has a non-finite component")]
    /// An origin or direction component is not finite.
    NonFinite,
    #[error("t_min = {0} > t_max = {1}; accepted is t_min ≤ t_max")]
    /// The t range is empty or not ordered: (t_min, t_max).
    Range(f64, f64),
}

impl Ray {
    /// A ray, or why it is not one.
    pub fn new(origin: Vector3<f64>, dir: Vector3<f64>, t_min: f64, t_max: f64) -> Result<Ray, RayError> {
        if !origin.iter().chain(dir.iter()).all(|x| x.is_finite()) {
            return Err(RayError::NonFinite);
        }
        if dir.iter().all(|x| *x == 0.0) {
            return Err(RayError::ZeroDirection);
        }
        if t_min.is_nan() || t_max.is_nan() || t_min > t_max {
            return Err(RayError::Range(t_min, t_max));
        }
        Ok(Ray { origin, dir, t_min, t_max })
    }

    /// L(t) = O + t·d.
    pub fn at(&self, t: f64) -> Vector3<f64> {
        self.origin + self.dir * t
    }
}

/// One intersection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// The ray parameter.
    pub t: f64,
    /// The point L(t).
    pub point: Vector3<f64>,
    /// The surface normal there (unnormalized).
    pub normal: Vector3<f64>,
}

/// An intersection method.
#[derive(Clone)]
pub enum Method {
    /// §3.1: F(L(t)) composed exactly in rationals, rounded once to f64, solved by a solver.
    Implicit(&'static dyn Solver),
    /// §3.1 with F(L(t)) composed in f64 arithmetic (the fast path).
    ImplicitF64(&'static dyn Solver),
    /// The geometric sphere test (Hearn & Baker; Ray Tracing Gems ch. 7): the discriminant
    /// from the squared distance of the centre to the line, then q = b′ + sign(b′)√(aΔ).
    SphereGeometric,
    /// The torus quartic with the ray origin first moved to the point of closest approach
    /// to the torus centre, and the roots shifted back (as POV-Ray does).
    TorusShifted(&'static dyn Solver),
    /// The same after a cull against the torus's bounding slab and cylinder, keeping the
    /// roots inside them ([`torus::culled_roots`]).
    TorusCulled(&'static dyn Solver),
    /// §3.3: intersect the ray L·M⁻¹ with the original surface by `inner`; t is preserved.
    Deformed(Box<Method>),
    /// §3.2: (S(u,v) − P)·N₁ = (S(u,v) − P)·N₂ = 0 by 2-D Newton from an 8 × 8 grid of seeds.
    ParametricNewton,
    /// §3.2: recursive subdivision of the parameter domain with sampled bounds, then Newton.
    ParametricSubdivision,
    /// Sphere tracing with the surface's Lipschitz bound (nearest hit only).
    SphereTrace,
    /// The sphere quadratic (3.1) by one form in one number type (`sphere-<form>@<precision>`).
    Precision(crate::intersect::precision::Form, crate::intersect::precision::Precision),
    /// An intersector from outside: a plugin (`plugin:NAME`) or a registered Rust type.
    External(&'static dyn external::Intersector),
}

impl std::fmt::Debug for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(&self.name())
    }
}

impl Method {
    /// Its name as the case files write it.
    pub fn name(&self) -> String {
        match self {
            Method::Implicit(s) => format!("implicit/{}", s.name()),
            Method::ImplicitF64(s) => format!("implicit-f64/{}", s.name()),
            Method::SphereGeometric => "sphere-geometric".into(),
            Method::TorusShifted(s) => format!("torus-shifted/{}", s.name()),
            Method::TorusCulled(s) => format!("torus-culled/{}", s.name()),
            Method::Deformed(m) => format!("deformed:{}", m.name()),
            Method::ParametricNewton => "parametric-newton".into(),
            Method::ParametricSubdivision => "parametric-subdivision".into(),
            Method::SphereTrace => "sphere-trace".into(),
            Method::Precision(f, p) => format!("sphere-{}@{}", f.name(), p.name()),
            Method::External(x) => x.name().into(),
        }
    }

    /// Parse a method name (see [`Method::name`]).
    pub fn parse(s: &str) -> Option<Method> {
        if let Some((f, p)) = crate::intersect::precision::parse(s) {
            return Some(Method::Precision(f, p));
        }
        if let Some(inner) = s.strip_prefix("deformed:") {
            return Some(Method::Deformed(Box::new(Method::parse(inner)?)));
        }
        if let Some((head, solver)) = s.split_once('/') {
            let sv = by_name(solver)?;
            return match head {
                "implicit" => Some(Method::Implicit(sv)),
                "implicit-f64" => Some(Method::ImplicitF64(sv)),
                "torus-shifted" => Some(Method::TorusShifted(sv)),
                "torus-culled" => Some(Method::TorusCulled(sv)),
                _ => None,
            };
        }
        match s {
            "sphere-geometric" => Some(Method::SphereGeometric),
            "parametric-newton" => Some(Method::ParametricNewton),
            "parametric-subdivision" => Some(Method::ParametricSubdivision),
            "sphere-trace" => Some(Method::SphereTrace),
            _ => external::by_name(s).map(Method::External),
        }
    }

    /// The plugin (`plugin:NAME`) whose code this method runs, as its solver or intersector.
    pub fn plugin(&self) -> Option<&'static str> {
        let name = match self {
            Method::Implicit(s) | Method::ImplicitF64(s) | Method::TorusShifted(s) | Method::TorusCulled(s) => s.name(),
            Method::External(x) => x.name(),
            Method::Deformed(inner) => return inner.plugin(),
            _ => return None,
        };
        name.starts_with("plugin:").then_some(name)
    }

    /// The external intersector this method calls (its hits are the intersector's own).
    pub fn external(&self) -> Option<&'static dyn external::Intersector> {
        match self {
            Method::External(x) => Some(*x),
            Method::Deformed(inner) => inner.external(),
            _ => None,
        }
    }

    /// The lecture's label of the method: 3.2 parametric, 3.3 deformed, 3.1 otherwise.
    pub fn formula(&self) -> Formula {
        match self {
            Method::ParametricNewton | Method::ParametricSubdivision => Formula::IntersectParametric,
            Method::Deformed(_) => Formula::IntersectDeformed,
            _ => Formula::IntersectImplicit,
        }
    }

    /// Every method family name, for messages.
    pub fn accepted() -> String {
        let mut solvers: Vec<&str> = registry().iter().map(|s| s.name()).collect();
        let extra = crate::solver::extras();
        solvers.extend(extra.iter().map(|s| s.name()));
        format!(
            "implicit/<solver>, implicit-f64/<solver>, torus-shifted/<solver>, torus-culled/<solver>, sphere-geometric, deformed:<method>, \
             parametric-newton, parametric-subdivision, sphere-trace, \
             sphere-<naive|stable|geometric>@<f32|f64|dd>, plugin:<name> (a [[plugin]] of the case){}; solvers: {}",
            external::extras().iter().filter(|x| !x.name().starts_with("plugin:")).map(|x| format!(", {}", x.name())).collect::<String>(),
            solvers.join(", ")
        )
    }
}

/// Why a method could not intersect.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntersectError {
    #[error("method `{method}` does not apply to this surface ({why})")]
    /// The method does not apply to this surface.
    NotApplicable {
        /// The method's name.
        method: String,
        /// Why not.
        why: &'static str,
    },
    #[error(transparent)]
    /// The root solver failed.
    Solve(#[from] SolveError),
    #[error(transparent)]
    /// The certified reference failed.
    Certify(#[from] CertifyError),
    #[error("F(L(t)) has the coefficient c{index} = {value} in f64: the polynomial itself leaves the f64 range (the ray or the surface is too far from scale 1 for this method)")]
    /// A coefficient of the ray polynomial overflowed.
    Overflow {
        /// Its power.
        index: usize,
        /// Its value.
        value: f64,
    },
    #[error("`{method}` failed: {why}")]
    /// A user intersector failed.
    External {
        /// Its name.
        method: String,
        /// Its message.
        why: String,
    },
}

/// The ray's polynomial, refused when a coefficient left the f64 range.
fn in_range(c: &[f64]) -> Result<&[f64], IntersectError> {
    match c.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(IntersectError::Overflow { index, value: c[index] }),
        None => Ok(c),
    }
}

fn na(m: &Method, why: &'static str) -> IntersectError {
    IntersectError::NotApplicable { method: m.name(), why }
}

fn implicit_hits(s: &Implicit, ray: &Ray, ts: &[f64]) -> Vec<Hit> {
    let mut hits: Vec<Hit> = ts
        .iter()
        .copied()
        .filter(|t| *t >= ray.t_min && *t <= ray.t_max)
        .map(|t| {
            let p = ray.at(t);
            Hit { t, point: p, normal: s.grad_analytic(&p) }
        })
        .collect();
    hits.sort_by(|a, b| a.t.total_cmp(&b.t));
    hits
}

/// f64 coefficients of the torus quartic F(o + t d), lowest first, hand-derived:
/// with s = |d|², e = o·d, f₀ = |o|² + R² − r², s_xy = d_x² + d_y², e_xy = o_x d_x + o_y d_y,
/// o_xy = o_x² + o_y²: c₄ = s², c₃ = 4se, c₂ = 4e² + 2sf₀ − 4R²s_xy, c₁ = 4ef₀ − 8R²e_xy,
/// c₀ = f₀² − 4R²o_xy.
pub fn torus_quartic(major: f64, minor: f64, o: &Vector3<f64>, d: &Vector3<f64>) -> [f64; 5] {
    torus_quartic_lanes(major, minor, &(*o).into(), &(*d).into())
}

/// [`torus_quartic`] over lanes (one ray per lane), the same arithmetic step for step.
#[inline(always)]
pub fn torus_quartic_lanes<T: Lane>(major: f64, minor: f64, o: &[T; 3], d: &[T; 3]) -> [T; 5] {
    let c = T::splat;
    let s = dot3(d, d);
    let e = dot3(o, d);
    let f0 = dot3(o, o) + c(major * major) - c(minor * minor);
    let sxy = d[0] * d[0] + d[1] * d[1];
    let exy = o[0] * d[0] + o[1] * d[1];
    let oxy = o[0] * o[0] + o[1] * o[1];
    let r4 = c(4.0 * major * major);
    [f0 * f0 - r4 * oxy, c(4.0) * e * f0 - c(2.0) * r4 * exy, c(4.0) * e * e + c(2.0) * s * f0 - r4 * sxy, c(4.0) * s * e, s * s]
}

/// a·b as nalgebra's `dot` sums a 3-vector's: (a₀b₀ + a₁b₁) + a₂b₂.
#[inline(always)]
fn dot3<T: Lane>(a: &[T; 3], b: &[T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The parameter of the line o + t·d closest to the origin, −(o·d)/|d|² (the shift of the
/// origin-shifted quartics).
#[inline(always)]
pub fn closest_approach<T: Lane>(o: &[T; 3], d: &[T; 3]) -> T {
    -dot3(o, d) / dot3(d, d)
}

/// The geometric (Hearn–Baker) sphere intersection. Lengths (P − C, R) and the direction v
/// are first scaled by separate powers of two, so |P − C|², R² and |v|² stay in range
/// whatever the scene's scale and |v|; every step is homogeneous, so the result is the
/// unscaled computation's, bit for bit, wherever that does not over- or underflow.
pub fn sphere_geometric(center: &Vector3<f64>, r: f64, ray: &Ray) -> Vec<f64> {
    use crate::numeric::{exponent, pow2};
    let f0 = ray.origin - center;
    let p = exponent(f0.amax().max(r));
    let dm = ray.dir.amax();
    let q = if dm > 0.0 { exponent(dm) } else { 0 };
    let f = f0.map(|x| pow2(x, -p));
    let r = pow2(r, -p);
    let d = ray.dir.map(|x| pow2(x, -q));
    let a = d.norm_squared();
    let bp = -f.dot(&d);
    let perp = f + d * (bp / a);
    // r² − |perp|² at a second power of two 2^s, that of max(r, |perp|): both can be far
    // below |P − C| (a ray from 1e308 passing 5 from a unit sphere), and their squares
    // would underflow to a false tangent. Exact, so unchanged wherever nothing underflows.
    let s = exponent(perp.amax().max(r));
    let (rs, ps) = (pow2(r, -s), perp.map(|x| pow2(x, -s)));
    let disc_s = rs * rs - ps.norm_squared();
    if disc_s < 0.0 {
        return vec![];
    }
    let c = f.norm_squared() - r * r;
    let h = pow2((a * disc_s).sqrt(), s);
    let qq = bp + bp.signum() * h;
    if qq == 0.0 {
        return vec![0.0, 0.0];
    }
    // The near root by Vieta, c/q, is accurate only where c itself is: c = |f|² − r² carries
    // an absolute error of a few ε(|f|² + r²), which c/q divides by q, small at a
    // near-tangent ray from (near) the surface. There the root is (bp − sign(bp)·h)/a, the
    // closest approach less the half chord (a tangent ray's double root bp/a), found by
    // `surfbench hunt`: a ray from the surface with |v| = 2^-21, where Vieta put the second
    // hit 3·10^-14 off the sphere, beyond the backward error.
    let noisy = c.abs() <= 8.0 * f64::EPSILON * (f.norm_squared() + r * r);
    let near = if noisy { (bp - bp.signum() * h) / a } else { c / qq };
    let mut v = vec![pow2(near, p - q), pow2(qq / a, p - q)];
    v.sort_by(f64::total_cmp);
    v
}

/// The surfaces a method may act on: the implicit and/or parametric form of one surface.
#[derive(Clone, Copy)]
pub struct Target<'a> {
    /// The surface's implicit form, when it has one.
    pub implicit: Option<&'a Implicit>,
    /// The surface's parametric form, when it has one.
    pub parametric: Option<&'a Parametric>,
    /// Length scale (for tolerances of iterative methods).
    pub scale: f64,
    /// F of `implicit` as an f64 polynomial, built once by the caller for many rays
    /// ([`Target::with_poly`]); None: `implicit-f64` builds it per ray.
    pub poly: Option<&'a Poly3<f64>>,
}

impl<'a> Target<'a> {
    /// What the methods act on for a modelled surface: its forms and length scale.
    pub fn of(m: &'a Model) -> Target<'a> {
        Target { implicit: m.implicit.as_ref(), parametric: m.parametric.as_ref(), scale: m.scale, poly: None }
    }

    /// The same with F's f64 polynomial cached (from `Implicit::poly` of the same surface).
    pub fn with_poly(self, poly: Option<&'a Poly3<f64>>) -> Target<'a> {
        Target { poly, ..self }
    }
}

/// Does `method` act on the target at all (as [`intersect`] would not answer
/// `NotApplicable`), judged without calling user code?
pub fn applies_to(target: Target, method: &Method) -> bool {
    let degree = || target.implicit.and_then(|s| s.poly()).map(|p| p.degree() as usize);
    match method {
        Method::Implicit(sv) | Method::ImplicitF64(sv) => degree().is_some_and(|d| sv.supports(d)),
        Method::SphereGeometric | Method::Precision(..) => matches!(target.implicit, Some(Implicit::Sphere { .. })),
        Method::TorusShifted(sv) | Method::TorusCulled(sv) => matches!(target.implicit, Some(Implicit::Torus { .. })) && sv.supports(4),
        Method::Deformed(inner) => {
            let (bi, bp) = match (target.implicit, target.parametric) {
                (Some(Implicit::Deformed { base, .. }), p) => (
                    Some(base.as_ref()),
                    match p {
                        Some(Parametric::Deformed { base: b, .. }) => Some(b.as_ref()),
                        _ => None,
                    },
                ),
                (None, Some(Parametric::Deformed { base, .. })) => (None, Some(base.as_ref())),
                _ => return false,
            };
            applies_to(Target { implicit: bi, parametric: bp, scale: target.scale, poly: None }, inner)
        }
        Method::ParametricNewton | Method::ParametricSubdivision => target.parametric.is_some(),
        Method::SphereTrace => matches!(target.implicit, Some(Implicit::Blend(_))),
        Method::External(x) => target.implicit.is_some_and(|s| external::covers(*x, s)),
    }
}

/// Intersect `ray` with the target by `method`.
pub fn intersect(target: Target, ray: &Ray, method: &Method) -> Result<Vec<Hit>, IntersectError> {
    match method {
        Method::Implicit(solver) => {
            let s = target.implicit.ok_or_else(|| na(method, "needs an implicit form"))?;
            let c = s.line_poly_rounded(ray.origin.into(), ray.dir.into()).ok_or_else(|| na(method, "needs a polynomial F"))?;
            let r = solver.solve(in_range(&c)?)?;
            Ok(implicit_hits(s, ray, &r.real))
        }
        Method::ImplicitF64(solver) => {
            let s = target.implicit.ok_or_else(|| na(method, "needs an implicit form"))?;
            let built;
            let f = match target.poly {
                Some(f) => f,
                None => {
                    built = s.poly().ok_or_else(|| na(method, "needs a polynomial F"))?;
                    &built
                }
            };
            let p = f.compose_line(ray.origin.into(), ray.dir.into());
            let r = solver.solve(in_range(&p.c)?)?;
            Ok(implicit_hits(s, ray, &r.real))
        }
        Method::SphereGeometric => match target.implicit {
            Some(s @ Implicit::Sphere { center, r }) => Ok(implicit_hits(s, ray, &sphere_geometric(&Vector3::from(*center), *r, ray))),
            _ => Err(na(method, "needs a sphere")),
        },
        Method::Precision(form, prec) => match target.implicit {
            Some(s @ Implicit::Sphere { center, r }) => Ok(implicit_hits(
                s,
                ray,
                &crate::intersect::precision::roots_at(*form, *prec, &Vector3::from(*center), *r, &ray.origin, &ray.dir),
            )),
            _ => Err(na(method, "needs a sphere")),
        },
        Method::TorusShifted(solver) => match target.implicit {
            Some(s @ Implicit::Torus { major, minor }) => {
                let ts = -ray.origin.dot(&ray.dir) / ray.dir.norm_squared();
                let o = ray.at(ts);
                let c = torus_quartic(*major, *minor, &o, &ray.dir);
                let r = solver.solve(in_range(&c)?)?;
                let shifted: Vec<f64> = r.real.iter().map(|t| t + ts).collect();
                Ok(implicit_hits(s, ray, &shifted))
            }
            _ => Err(na(method, "needs a torus")),
        },
        Method::TorusCulled(solver) => match target.implicit {
            Some(s @ Implicit::Torus { major, minor }) => Ok(implicit_hits(s, ray, &torus::culled_roots(*major, *minor, ray, *solver)?)),
            _ => Err(na(method, "needs a torus")),
        },
        Method::Deformed(inner) => {
            let (map, base_i, base_p): (&Affine, Option<&Implicit>, Option<&Parametric>) = match (target.implicit, target.parametric) {
                (Some(Implicit::Deformed { base, map }), p) => {
                    let bp = match p {
                        Some(Parametric::Deformed { base: b, .. }) => Some(b.as_ref()),
                        _ => None,
                    };
                    (map, Some(base.as_ref()), bp)
                }
                (None, Some(Parametric::Deformed { base, map })) => (map, None, Some(base.as_ref())),
                _ => return Err(na(method, "needs a deformed surface")),
            };
            // Step 1: L(t)·M⁻¹ = P·M⁻¹ + t (v·M_u⁻¹); step 2: intersect the original surface.
            let local = Ray { origin: map.point_inv(&ray.origin), dir: map.tangent_inv(&ray.dir), ..*ray };
            let inner_target = Target { implicit: base_i, parametric: base_p, scale: target.scale, poly: None };
            let hits = intersect(inner_target, &local, inner)?;
            // Step 3: R_i = L(t_i); normals by §2.3.
            Ok(hits.into_iter().map(|h| Hit { t: h.t, point: ray.at(h.t), normal: map.normal(&h.normal) }).collect())
        }
        Method::ParametricNewton => {
            let p = target.parametric.ok_or_else(|| na(method, "needs a parametric form"))?;
            Ok(newton_hits(p, ray, target.scale, 8))
        }
        Method::ParametricSubdivision => {
            let p = target.parametric.ok_or_else(|| na(method, "needs a parametric form"))?;
            Ok(subdivision_hits(p, ray, target.scale))
        }
        Method::External(x) => {
            let s = target.implicit.ok_or_else(|| na(method, "needs an implicit form"))?;
            match external::hits(*x, s, ray) {
                None => Err(na(method, "its shapes do not include this surface")),
                Some(Err(e)) => Err(IntersectError::External { method: x.name().into(), why: e.to_string() }),
                // As returned: order, range and NaNs are the caller's to judge, not to repair.
                Some(Ok(ts)) => Ok(ts
                    .iter()
                    .map(|&t| {
                        let p = ray.at(t);
                        Hit { t, point: p, normal: s.grad_analytic(&p) }
                    })
                    .collect()),
            }
        }
        Method::SphereTrace => {
            let s = target.implicit.ok_or_else(|| na(method, "needs an implicit form"))?;
            let lip = match s {
                Implicit::Blend(_) => crate::geom::procedural::Blend::LIPSCHITZ,
                _ => return Err(na(method, "needs a Lipschitz bound (the blend)")),
            };
            Ok(sphere_trace(s, lip, ray, target.scale).into_iter().collect())
        }
    }
}

/// Sphere tracing: step by F(P)/(L|v|) from t_min (or 0) until F ≤ 1e-12·scale, then two
/// Newton steps on t. Gives up past t_max, after 100 000 steps, or when F exceeds 1e6·scale.
pub fn sphere_trace(s: &Implicit, lipschitz: f64, ray: &Ray, scale: f64) -> Option<Hit> {
    let speed = ray.dir.norm();
    let mut t = if ray.t_min.is_finite() { ray.t_min } else { 0.0 };
    for _ in 0..100_000 {
        if t > ray.t_max {
            return None;
        }
        let p = ray.at(t);
        let f = s.value(&p);
        if f.abs() <= 1e-12 * scale {
            for _ in 0..2 {
                let q = ray.at(t);
                let g = s.grad_analytic(&q).dot(&ray.dir);
                if g != 0.0 {
                    t -= s.value(&q) / g;
                }
            }
            let q = ray.at(t);
            return (t >= ray.t_min && t <= ray.t_max).then(|| Hit { t, point: q, normal: s.grad_analytic(&q) });
        }
        if f > 1e6 * scale || f < 0.0 {
            // Far away, or started inside: sphere tracing from outside only.
            return None;
        }
        t += f / (lipschitz * speed);
    }
    None
}

#[cfg(test)]
mod tests;
