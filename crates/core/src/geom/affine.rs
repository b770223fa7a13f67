//! Affine maps in the lecture's row-vector convention (§1.3, §2.3).
//!
//! A point is the row `(P, 1)` and maps as `(P_new, 1) = (P_old, 1) * M` with
//!
//! ```text
//!     M = | M_u  0 |
//!         | w    1 |      (translation w in the bottom row)
//! ```
//!
//! Tangent vectors map as `v_new = v_old * M_u`; normals as `N_new = N_old * M_u^{-T}` (§2.3).

use nalgebra::{Matrix3, Matrix4, RowVector3, Vector3};
use num_dual::DualNum;

/// Largest accepted 2-norm condition number of `M_u`. Past it, `P * M^{-1}` loses more
/// than ~14 of f64's ~16 significant digits and the deformed formulas (1.1), (2.3) stop
/// being meaningful to check, so the map is rejected.
pub const MAX_CONDITION: f64 = 1e14;

/// Why a matrix is not accepted as a deformation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AffineError {
    #[error(
        "M_u⁻¹ has entries beyond the f64 range (the map shrinks by more than 1e-308); accepted are maps whose inverse is representable"
    )]
    /// M_u⁻¹ is not representable in f64.
    InverseOverflows,
    #[error("matrix has a non-finite entry at row {row}, column {col}; every entry must be a finite number")]
    /// An entry is NaN or infinite.
    NonFinite {
        /// Its row, from 0.
        row: usize,
        /// Its column, from 0.
        col: usize,
    },
    #[error("last column must be (0, 0, 0, 1) in the row-vector convention (translation in the bottom row); found {found:?}")]
    /// The last column is not (0, 0, 0, 1).
    NotAffine {
        /// The last column as given.
        found: [f64; 4],
    },
    #[error("upper 3x3 part M_u is singular (its exact determinant is 0); a deformation must be nonsingular")]
    /// M_u is exactly singular.
    Singular,
    #[error("upper 3x3 part M_u has condition number {}, past the limit {limit:e}", if cond.is_finite() { format!("{cond:e}") } else { "beyond 1.8e308 (its smallest singular value underflows)".into() })]
    /// M_u's condition number passes the limit.
    IllConditioned {
        /// The 2-norm condition number of M_u (∞ when σ_min underflows).
        cond: f64,
        /// The largest accepted condition number.
        limit: f64,
    },
}

/// A nonsingular affine map `M` with its precomputed inverse, `M_u` and `M_u^{-T}`.
#[derive(Debug, Clone, PartialEq)]
pub struct Affine {
    /// The 4x4 matrix, row-vector convention.
    pub m: Matrix4<f64>,
    /// `M^{-1}`.
    pub inv: Matrix4<f64>,
    /// The 2-norm condition number of `M_u`.
    pub condition: f64,
    /// σ_max(M_u) and |det M_u|^(1/3), computed from the power-of-two scaled M_u, so they
    /// neither under- nor overflow where the map itself is representable (diag(1e-300, …)
    /// has det 1e-900).
    pub sigma_max: f64,
    /// σ_min(M_u), computed like `sigma_max`.
    pub sigma_min: f64,
    /// |det M_u|^(1/3), computed like `sigma_max`.
    pub det_cbrt: f64,
    /// The exact inverse of `m` in rationals (for the exact F(L(t)) of (1.1), §3.1).
    pub exact_inv: std::sync::Arc<[[num_rational::BigRational; 4]; 4]>,
}

impl Affine {
    /// Accepts `m` if it is finite, affine (last column `(0,0,0,1)`), and `M_u` has a
    /// condition number at most [`MAX_CONDITION`]. nalgebra's `try_inverse` alone accepts
    /// `diag(1,1,1e-300)`, so the conditioning is checked from the singular values.
    pub fn new(m: Matrix4<f64>) -> Result<Self, AffineError> {
        for row in 0..4 {
            for col in 0..4 {
                if !m[(row, col)].is_finite() {
                    return Err(AffineError::NonFinite { row, col });
                }
            }
        }
        let last = [m[(0, 3)], m[(1, 3)], m[(2, 3)], m[(3, 3)]];
        if last != [0.0, 0.0, 0.0, 1.0] {
            return Err(AffineError::NotAffine { found: last });
        }
        let mu: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
        // SVD, determinant and inverse of M_u / 2^e with 2^e ≈ max |entry| (an exact
        // scaling), so a well-conditioned map of any magnitude is accepted: diag(1e-120, …)
        // has det 1e-360, and the SVD of diag(1e200, …) would overflow.
        let amax = mu.amax();
        if amax == 0.0 {
            return Err(AffineError::Singular);
        }
        // Singular only when it is, in exact arithmetic: a floating determinant underflows
        // for diag(1, 1e-200, 1e-200), which is merely ill-conditioned.
        let exact_inv = std::sync::Arc::new(crate::numeric::poly::exact_affine_inverse(&m).ok_or(AffineError::Singular)?);
        // M_u / 2^e, computed in steps so neither the power nor the quotient leaves the range.
        let e = crate::numeric::exponent(amax);
        let mu_n = mu.map(|x| crate::numeric::pow2(x, -e));
        // cond₂ = σ_max/σ_min of the power-of-two scaled M_u; where σ_min is subnormal or 0
        // (diag(1, 1e-308, 1e-308): the SVD loses it), ‖A‖₂·‖A⁻¹‖₂ with each factor from the
        // SVD of a scaled matrix; an inverse that overflows means a condition beyond f64.
        let sv = mu_n.singular_values();
        let (smax, smin) = (sv.max(), sv.min());
        let condition = if smin >= f64::MIN_POSITIVE {
            smax / smin
        } else {
            match mu_n.lu().try_inverse() {
                Some(i) if i.iter().all(|x| x.is_finite()) => {
                    let f = crate::numeric::exponent(i.amax());
                    let s = i.map(|x| crate::numeric::pow2(x, -f)).singular_values().max();
                    crate::numeric::pow2(smax * s, f)
                }
                _ => f64::INFINITY,
            }
        };
        if !(condition <= MAX_CONDITION) {
            return Err(AffineError::IllConditioned { cond: condition, limit: MAX_CONDITION });
        }
        // nalgebra's cofactor inverse (bit for bit the earlier maps'), or LU where its
        // determinant underflows.
        let mu_inv = mu_n
            .try_inverse()
            .or_else(|| mu_n.lu().try_inverse())
            .ok_or(AffineError::IllConditioned { cond: f64::INFINITY, limit: MAX_CONDITION })?
            .map(|x| crate::numeric::pow2(x, -e));
        if mu_inv.iter().any(|x| !x.is_finite()) {
            return Err(AffineError::InverseOverflows);
        }
        let w = RowVector3::new(m[(3, 0)], m[(3, 1)], m[(3, 2)]);
        // M^{-1} = | M_u^{-1}        0 |
        //          | -w M_u^{-1}     1 |
        let winv = -(w * mu_inv);
        let mut inv = Matrix4::identity();
        inv.fixed_view_mut::<3, 3>(0, 0).copy_from(&mu_inv);
        for j in 0..3 {
            inv[(3, j)] = winv[j];
        }
        let sigma_max = crate::numeric::pow2(smax, e);
        let det_cbrt = crate::numeric::pow2(mu_n.determinant().abs().cbrt(), e);
        let smin = crate::numeric::pow2(smin, e);
        let sigma_min = if smin > 0.0 { smin } else { sigma_max / condition };
        Ok(Affine { m, inv, condition, sigma_max, sigma_min, det_cbrt, exact_inv })
    }

    /// The identity map.
    pub fn identity() -> Self {
        Affine::new(Matrix4::identity()).expect("identity is a valid map")
    }

    /// Uniform or non-uniform scaling `diag(sx, sy, sz)`.
    pub fn scale(s: [f64; 3]) -> Result<Self, AffineError> {
        Affine::new(Matrix4::new_nonuniform_scaling(&Vector3::from(s)))
    }

    /// Translation by the row vector `w` (bottom row).
    pub fn translate(w: [f64; 3]) -> Result<Self, AffineError> {
        let mut m = Matrix4::identity();
        for j in 0..3 {
            m[(3, j)] = w[j];
        }
        Affine::new(m)
    }

    /// Rotation by `angle` radians about the unit `axis`, acting on row vectors.
    pub fn rotate(axis: [f64; 3], angle: f64) -> Result<Self, AffineError> {
        let ax = Vector3::from(axis);
        let n = ax.norm();
        if !(n > 0.0) || !n.is_finite() {
            return Err(AffineError::Singular);
        }
        // nalgebra's rotation acts on column vectors: p' = R p. For rows p' = p R^T.
        let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(ax), angle);
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r.matrix().transpose());
        Affine::new(m)
    }

    /// Shear: `x_j += k * x_i` for the pair (i -> j), as a row-vector matrix with `M[i][j] = k`.
    pub fn shear(from: usize, to: usize, k: f64) -> Result<Self, AffineError> {
        let mut m = Matrix4::identity();
        if from < 3 && to < 3 && from != to {
            m[(from, to)] = k;
        }
        Affine::new(m)
    }

    /// `self` then `next`: `(P * self) * next`.
    pub fn then(&self, next: &Affine) -> Result<Self, AffineError> {
        Affine::new(self.m * next.m)
    }

    /// `M_u`, the upper 3x3 block.
    pub fn mu(&self) -> Matrix3<f64> {
        self.m.fixed_view::<3, 3>(0, 0).into_owned()
    }

    /// `M_u^{-T}` (§2.3).
    pub fn mu_inv_t(&self) -> Matrix3<f64> {
        self.inv.fixed_view::<3, 3>(0, 0).transpose()
    }

    /// True when `M_u` is conformal: `M_u M_u^T = s^2 I` (rotation and uniform scale).
    pub fn is_conformal(&self, rel_tol: f64) -> bool {
        let mu = self.mu();
        let g = mu * mu.transpose();
        let s2 = g.trace() / 3.0;
        (g - Matrix3::identity() * s2).norm() <= rel_tol * s2.abs()
    }

    /// `(P, 1) * M`: a point under the map (1.2).
    pub fn point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        apply_point(&self.m, p)
    }

    /// `(P, 1) * M^{-1}` (1.1).
    pub fn point_inv(&self, p: &Vector3<f64>) -> Vector3<f64> {
        apply_point(&self.inv, p)
    }

    /// `v * M_u`: a tangent vector under the map (§2.3).
    pub fn tangent(&self, v: &Vector3<f64>) -> Vector3<f64> {
        (v.transpose() * self.mu()).transpose()
    }

    /// `v * M_u^{-1}`: a direction under the inverse map (§3.3 step 1).
    pub fn tangent_inv(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let mu_inv: Matrix3<f64> = self.inv.fixed_view::<3, 3>(0, 0).into_owned();
        (v.transpose() * mu_inv).transpose()
    }

    /// `N * M_u^{-T}`: a normal under the map (§2.3).
    pub fn normal(&self, n: &Vector3<f64>) -> Vector3<f64> {
        (n.transpose() * self.mu_inv_t()).transpose()
    }
}

/// `(P, 1) * A`, dropping the fourth coordinate (A affine).
pub fn apply_point(a: &Matrix4<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    Vector3::from_fn(|j, _| p[0] * a[(0, j)] + p[1] * a[(1, j)] + p[2] * a[(2, j)] + a[(3, j)])
}

/// `(P, 1) * A` for any number type, used to compose F_old(P * M^{-1}) generically (1.1).
pub fn apply_point_generic<D: DualNum<Primitive = f64> + Copy>(a: &Matrix4<f64>, p: [D; 3]) -> [D; 3] {
    let mut out = [D::from(0.0); 3];
    for (j, o) in out.iter_mut().enumerate() {
        *o = p[0] * a[(0, j)] + p[1] * a[(1, j)] + p[2] * a[(2, j)] + a[(3, j)];
    }
    out
}

/// `(v, 0) * A` for a 4-vector row, returning all four coordinates (§2.3, the `(N,0)·M^{-T}` remark).
pub fn apply_row4(v: &Vector3<f64>, w: f64, a: &Matrix4<f64>) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (j, o) in out.iter_mut().enumerate() {
        *o = v[0] * a[(0, j)] + v[1] * a[(1, j)] + v[2] * a[(2, j)] + w * a[(3, j)];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_round_trip() {
        let m = Affine::rotate([1.0, 2.0, 3.0], 0.7)
            .unwrap()
            .then(&Affine::scale([2.0, 0.5, 3.0]).unwrap())
            .unwrap()
            .then(&Affine::translate([1.0, -2.0, 0.25]).unwrap())
            .unwrap();
        let p = Vector3::new(0.3, -1.2, 2.5);
        let q = m.point_inv(&m.point(&p));
        assert!((q - p).norm() < 1e-14, "{q:?} vs {p:?}");
    }

    #[test]
    fn rejects_bad_matrices() {
        assert!(matches!(Affine::scale([1.0, 1.0, 1e-300]), Err(AffineError::IllConditioned { .. })));
        assert!(matches!(Affine::scale([1.0, 1.0, 1e-15]), Err(AffineError::IllConditioned { .. })));
        assert!(Affine::scale([1.0, 1.0, 1e-13]).is_ok());
        assert!(matches!(Affine::scale([1.0, 1.0, 0.0]), Err(AffineError::Singular)));
        let mut m = Matrix4::identity();
        m[(1, 2)] = f64::NAN;
        assert!(matches!(Affine::new(m), Err(AffineError::NonFinite { row: 1, col: 2 })));
        let mut m = Matrix4::identity();
        m[(0, 3)] = 1.0;
        assert!(matches!(Affine::new(m), Err(AffineError::NotAffine { .. })));
    }

    #[test]
    fn rotation_acts_on_rows() {
        // pi/2 about z maps the row (1,0,0) to (0,1,0).
        let r = Affine::rotate([0.0, 0.0, 1.0], std::f64::consts::FRAC_PI_2).unwrap();
        let q = r.point(&Vector3::new(1.0, 0.0, 0.0));
        assert!((q - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-15, "{q:?}");
        assert!(r.is_conformal(1e-12));
        assert!(!Affine::scale([1.0, 2.0, 1.0]).unwrap().is_conformal(1e-12));
    }

    #[test]
    fn affine_composition_matches_pointwise() {
        let f: crate::numeric::poly::Poly3<f64> = crate::numeric::poly::Poly3::from_terms(&[(1.0, [1, 1, 1]), (-1.0, [0, 0, 0])]);
        let a = Affine::rotate([0.0, 0.0, 1.0], 0.5).unwrap().then(&Affine::translate([1.0, 3.0, 2.0]).unwrap()).unwrap();
        let g = f.compose_affine(&a.inv);
        let p = nalgebra::Vector3::new(0.7, -1.1, 2.3);
        let q = a.point_inv(&p);
        let direct = f.eval([q[0], q[1], q[2]]);
        let composed = g.eval([p[0], p[1], p[2]]);
        assert!((direct - composed).abs() < 1e-13, "{direct} vs {composed}");
    }

    #[test]
    fn exact_inverse_composes_back_to_identity() {
        let m = Affine::scale([3.0, 0.1, 7.0])
            .unwrap()
            .then(&Affine::shear(0, 2, 0.3).unwrap())
            .unwrap()
            .then(&Affine::translate([0.1, 2.0, -5.0]).unwrap())
            .unwrap();
        let inv = crate::numeric::poly::exact_affine_inverse(&m.m).unwrap();
        // x∘(M⁻¹)∘M = x exactly: compose the coordinate x with M⁻¹, then with M.
        let x: crate::numeric::poly::Poly3<num_rational::BigRational> = crate::numeric::poly::Poly3::var(0);
        let back = x.compose_affine_with(&inv).compose_affine(&m.m);
        assert_eq!(back, crate::numeric::poly::Poly3::var(0));
    }
}
