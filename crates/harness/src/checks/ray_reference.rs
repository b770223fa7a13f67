//! The reference hits of a ray: the certified real roots of F(L(t)) composed exactly from the
//! f64 inputs (polynomial surfaces), or a dense scan of F with bisection (the blend); and
//! the first-order condition number of a root, which sets the t tolerance.

use crate::geom::surface::Model;
use crate::intersect::Ray;
use crate::numeric::certified::expanded;
use crate::numeric::poly::horner_d;
use crate::rows::Oracle;
use crate::solver::reference::real_roots as real_roots_int;
use nalgebra::Vector3;

/// First-order condition number of a root t of p, relative to max(|t|, L):
/// Σ|cᵢ||t|ⁱ / (|p′(t)| · max(|t|, L)). +∞ at a multiple root.
pub fn root_condition(c: &[f64], t: f64, scale: f64) -> f64 {
    let mag = crate::numeric::poly::abs_horner(c, t);
    let (_, d) = horner_d(c, t);
    let k = mag / (d.abs() * t.abs().max(scale));
    if k.is_nan() {
        f64::INFINITY
    } else {
        k
    }
}

/// Samples of the dense scan of a non-polynomial F.
pub const DENSE_SAMPLES: usize = 20_000;

/// First-order condition number of a hit t of the ray problem itself, relative to
/// max(|t|, L/|v|): a backward error of one rounding in each input (the origin P, the
/// direction v, the surface's own lengths, of size L) moves the surface along its normal by
/// ε·(|P| + |t||v| + L), and so t by that over |∇F·v|/|∇F|. This is the floor of any method
/// that computes from the f64 ray (composing F(L(t)) in f64, shifting the origin), beside
/// [`root_condition`], the floor of the exactly composed polynomial rounded once: near the
/// surface the polynomial's constant term is tiny and its root very well conditioned, while
/// F(P) itself cannot be evaluated in f64 to better than ε·|P|²-ish. +∞ at a tangent hit.
pub fn ray_condition(imp: &crate::geom::implicit::Implicit, ray: &Ray, t: f64, scale: f64) -> f64 {
    let p = ray.at(t);
    let g = imp.grad_analytic(&p);
    let v = crate::numeric::norm3(&ray.dir);
    let size = crate::numeric::norm3(&ray.origin) + t.abs() * v + scale;
    let k = size * crate::numeric::norm3(&g) / (g.dot(&ray.dir).abs() * t.abs().max(scale / v));
    if k.is_nan() {
        f64::INFINITY
    } else {
        k
    }
}

/// The reference hits of one ray.
pub struct RayReference {
    /// The certified hits in the ray's range, ascending.
    pub roots: Vec<f64>,
    /// f64 coefficients of F(L(t)) when polynomial, for the condition-number tolerance.
    pub coeffs: Option<Vec<f64>>,
    /// What certified them.
    pub oracle: Oracle,
}

/// The reference hits of `ray` on `m`: certified (polynomial F) or a dense scan; None
/// without an implicit form.
pub fn reference(m: &Model, ray: &Ray) -> Option<Result<RayReference, String>> {
    reference_in(m, ray, (ray.t_min, ray.t_max))
}

/// The same, with the certified roots taken over `range` instead of the ray's (the ray
/// checks ask for the whole line, to see the roots just beyond the ends of the ray's range).
pub fn reference_in(m: &Model, ray: &Ray, range: (f64, f64)) -> Option<Result<RayReference, String>> {
    let imp = m.implicit.as_ref()?;
    if let Some((p, k)) = imp.line_poly_int(ray.origin.into(), ray.dir.into()) {
        let (kn, kd) = (k.numer().clone(), k.denom().clone());
        let coeffs: Vec<f64> = p.iter().map(|c| crate::numeric::exact::div_to_f64(&(c * &kd), &kn)).collect();
        return Some(match real_roots_int(&p, range.0, range.1) {
            Ok(r) => Ok(RayReference { roots: expanded(&r), coeffs: Some(coeffs), oracle: Oracle::Certified }),
            Err(e) => Err(e.to_string()),
        });
    }
    let far = (Vector3::from(m.bound.0) - ray.origin).norm() / ray.dir.norm() + 2.0 * m.bound.1 / ray.dir.norm();
    Some(Ok(RayReference { roots: crate::intersect::dense_scan(imp, ray, far, DENSE_SAMPLES), coeffs: None, oracle: Oracle::DenseScan }))
}
