//! The reference hits of a ray: the certified real roots of F(L(t)) composed exactly from the
//! f64 inputs (polynomial surfaces), or a dense scan of F with bisection (the blend); and
//! the first-order condition number of a root, which sets the t tolerance.

use crate::geom::implicit::Implicit;
use crate::geom::surface::Model;
use crate::intersect::Ray;
use crate::numeric::certified::{expanded, real_roots_int};
use crate::numeric::poly::horner_d;
use crate::rows::Oracle;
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

/// Reference roots by a dense scan of F along the ray (non-polynomial F): 20 000 samples
/// over [t_min, t_far], each sign change bisected to the last bit.
pub fn dense_scan(s: &Implicit, ray: &Ray, t_far: f64) -> Vec<f64> {
    let t0 = if ray.t_min.is_finite() { ray.t_min } else { 0.0 };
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
pub struct RayReference {
    pub roots: Vec<f64>,
    /// f64 coefficients of F(L(t)) when polynomial, for the condition-number tolerance.
    pub coeffs: Option<Vec<f64>>,
    pub oracle: Oracle,
}

/// The reference hits of `ray` on `m`: certified (polynomial F) or a dense scan; None
/// without an implicit form.
pub fn reference(m: &Model, ray: &Ray) -> Option<Result<RayReference, String>> {
    let imp = m.implicit.as_ref()?;
    if let Some((p, k)) = imp.line_poly_int(ray.origin.into(), ray.dir.into()) {
        let (kn, kd) = (k.numer().clone(), k.denom().clone());
        let coeffs: Vec<f64> = p.iter().map(|c| crate::numeric::exact::div_to_f64(&(c * &kd), &kn)).collect();
        return Some(match real_roots_int(&p, ray.t_min, ray.t_max) {
            Ok(r) => Ok(RayReference {
                roots: expanded(&r),
                coeffs: Some(coeffs),
                oracle: Oracle::Certified,
            }),
            Err(e) => Err(e.to_string()),
        });
    }
    let far = (Vector3::from(m.bound.0) - ray.origin).norm() / ray.dir.norm() + 2.0 * m.bound.1 / ray.dir.norm();
    Some(Ok(RayReference {
        roots: dense_scan(imp, ray, far),
        coeffs: None,
        oracle: Oracle::DenseScan,
    }))
}
