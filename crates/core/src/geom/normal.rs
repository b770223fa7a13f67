//! Surface normals (§2): (2.1) N = ∇F, (2.2) N = P_s × P_t, §2.3 N_new = N_old·M_u⁻ᵀ,
//! and the two claims of §2.3 that surfbench checks (the tangent rule for conformal maps,
//! and the fourth coordinate of (N, 0)·M⁻ᵀ).

use crate::geom::affine::{apply_row4, Affine};
use crate::geom::derivative::{parametric_derivs, Method};
use crate::geom::parametric::Parametric;
use nalgebra::Vector3;

/// (2.2) N = ∂P/∂s × ∂P/∂t at (s, t), by `method`.
pub fn parametric_normal(s: &Parametric, st: [f64; 2], method: Method) -> Vector3<f64> {
    let j = parametric_derivs(s, st, method);
    j.ps.cross(&j.pt)
}

/// §2.3: N_new = N_old·M_u⁻ᵀ, the general rule for normals.
pub fn deformed_normal(map: &Affine, n_old: &Vector3<f64>) -> Vector3<f64> {
    map.normal(n_old)
}

/// §2.3: the tangent rule applied to a normal, N_old·M_u. The lecture says this is right
/// for conformal maps (rotation, translation, uniform scaling) and wrong in general.
pub fn tangent_rule_normal(map: &Affine, n_old: &Vector3<f64>) -> Vector3<f64> {
    map.tangent(n_old)
}

/// §2.3: the full row (N_old, 0)·M⁻ᵀ. The lecture says its fourth coordinate is
/// non-zero in general, so normals cannot be treated as affine vectors with w = 0.
pub fn normal_as_affine_vector(map: &Affine, n_old: &Vector3<f64>) -> [f64; 4] {
    apply_row4(n_old, 0.0, &map.inv.transpose())
}

/// The angle in radians between the lines spanned by `a` and `b` (normals are defined up
/// to sign by (2.1) and (2.2)). Uses atan2(|a×b|, |a·b|), accurate near 0 and π/2.
/// Returns NaN when either vector is zero or non-finite.
///
/// Each vector is divided by its largest |component| first, so |·|² cannot overflow or
/// underflow (gradients of surfaces of size 1e±200 still compare).
pub fn line_angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let (ma, mb) = (a.amax(), b.amax());
    if !(ma > 0.0 && mb > 0.0 && ma.is_finite() && mb.is_finite()) {
        return f64::NAN;
    }
    let (ua, ub) = ((a / ma).normalize(), (b / mb).normalize());
    ua.cross(&ub).norm().atan2(ua.dot(&ub).abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_angle_is_nan_for_degenerate_vectors() {
        let x = Vector3::new(1.0, 0.0, 0.0);
        let z = Vector3::zeros();
        let inf = Vector3::new(f64::INFINITY, 0.0, 0.0);
        for (a, b) in [(x, z), (z, x), (x, inf), (inf, x), (z, z)] {
            assert!(line_angle(&a, &b).is_nan(), "{a:?} {b:?}");
        }
        // Scale-invariant, including magnitudes whose squares overflow or underflow.
        let y = Vector3::new(1.0, 1.0, 0.0);
        let a = line_angle(&x, &y);
        assert!((a - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert!((line_angle(&(x * 1e200), &(y * 1e-200)) - a).abs() < 1e-15);
    }

    #[test]
    fn line_angle_basics() {
        let x = Vector3::new(1.0, 0.0, 0.0);
        assert_eq!(line_angle(&x, &(-x * 3.0)), 0.0);
        let y = Vector3::new(0.0, 2.0, 0.0);
        assert!((line_angle(&x, &y) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!(line_angle(&x, &Vector3::zeros()).is_nan());
    }

    #[test]
    fn fourth_coordinate_is_minus_n_dot_w_mu_inv() {
        let m = Affine::scale([2.0, 1.0, 3.0]).unwrap().then(&Affine::translate([1.0, 2.0, 3.0]).unwrap()).unwrap();
        let n = Vector3::new(0.3, -0.4, 0.5);
        let row = normal_as_affine_vector(&m, &n);
        let first3 = deformed_normal(&m, &n);
        for i in 0..3 {
            assert!((row[i] - first3[i]).abs() < 1e-15);
        }
        // -(N · w M_u^{-1}) with w = (1,2,3), M_u^{-1} = diag(1/2, 1, 1/3): -(0.15 - 0.8 + 0.5)
        assert!((row[3] - 0.15).abs() < 1e-15, "{row:?}");
    }
}
