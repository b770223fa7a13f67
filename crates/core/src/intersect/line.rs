//! The real roots of F along a whole ray, for references and for drawing inputs: certified
//! for a polynomial F, a dense sign-change scan otherwise.

use crate::geom::implicit::Implicit;
use crate::intersect::Ray;
use crate::numeric::certified::{expanded, CertifyError};

/// The roots of F along the ray by a dense scan (non-polynomial F): `n` samples over
/// [t_min, t_far], each sign change bisected to the last bit.
pub fn dense_scan(s: &Implicit, ray: &Ray, t_far: f64, n: usize) -> Vec<f64> {
    let t0 = if ray.t_min.is_finite() { ray.t_min } else { 0.0 };
    let t1 = ray.t_max.min(t_far);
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

/// The certified reference t values (with multiplicity) for a polynomial implicit surface.
pub fn reference_roots(s: &Implicit, ray: &Ray) -> Result<Option<Vec<f64>>, CertifyError> {
    let Some((p, _)) = s.line_poly_int(ray.origin.into(), ray.dir.into()) else {
        return Ok(None);
    };
    Ok(Some(expanded(&crate::solver::reference::real_roots(&p, ray.t_min, ray.t_max)?)))
}
