//! Quadrics: plane, sphere, cylinder, cone, ellipsoid (a deformed unit sphere, §1.3) and
//! the general quadric F = (P,1)·Q·(P,1)ᵀ.

use super::{finite, finite1, need, positive, FieldError, Kind};
use crate::geom::affine::Affine;
use crate::geom::closed::ClosedForm;
use crate::geom::implicit::Implicit;
use crate::geom::parametric::{Curve, Parametric};
use crate::geom::surface::{Deformation, Model};
use crate::numeric::hexfloat::Num;
use nalgebra::{Matrix4, Vector4};
use serde::Deserialize;

/// `plane`: n·P = d.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneSpec {
    /// `normal`: the plane's normal n (need not be unit).
    pub normal: Option<[Num; 3]>,
    /// `offset`: d in n·P = d.
    pub offset: Option<Num>,
}

impl PlaneSpec {
    /// The model of the case's surface, or the key that is wrong.
    pub fn build(&self) -> Result<Model, FieldError> {
        let k = Kind::Plane;
        let n = finite(need(self.normal, "normal", k, "normal vector")?, "normal")?;
        if n.iter().all(|x| x.abs() < f64::MIN_POSITIVE) {
            return Err(FieldError::new("normal", "field `normal` must not be the zero vector (nor have only subnormal entries)"));
        }
        let d = match self.offset {
            Some(d) => finite1(d, "offset")?,
            None => 0.0,
        };
        // n·P = d and (n·P = d)/2^e are one plane: divide both by the power of two nearest
        // max |nᵢ| (exact), so F and its coefficients along a ray stay in range for any |n|.
        let e = crate::numeric::exponent(n.iter().fold(0.0f64, |a, x| a.max(x.abs())));
        let (n, d) = (n.map(|x| crate::numeric::pow2(x, -e)), crate::numeric::pow2(d, -e));
        let mut m = Model::new(k);
        m.implicit = Some(Implicit::Plane { n, d });
        m.closed = Some(ClosedForm::Plane { n });
        // Rays are aimed at the plane's point nearest the origin, n·d/|n|².
        let nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        m.bound = (n.map(|x| x * d / nn), m.bound.1);
        Ok(m)
    }
}

/// `sphere`: |P − c|² = R², and the lecture's rational parametrization.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereSpec {
    /// `radius`, > 0.
    pub radius: Option<Num>,
    /// `center` (default the origin).
    pub center: Option<[Num; 3]>,
}

impl SphereSpec {
    /// The model of the case's surface, or the key that is wrong.
    pub fn build(&self) -> Result<Model, FieldError> {
        let k = Kind::Sphere;
        let r = positive(need(self.radius, "radius", k, "radius > 0")?, "radius")?;
        let center = finite(self.center.unwrap_or_default(), "center")?;
        let mut m = Model::new(k);
        m.implicit = Some(Implicit::Sphere { center, r });
        let base = Parametric::RationalSphere { r };
        m.parametric = Some(if center == [0.0; 3] {
            base
        } else {
            Parametric::Deformed {
                base: Box::new(base),
                map: Affine::translate(center).map_err(|e| FieldError::new("center", e.to_string()))?,
            }
        });
        m.closed = Some(ClosedForm::Sphere { center, r });
        m.scale = r;
        m.bound = (center, r);
        Ok(m)
    }
}

/// `cylinder`: x² + y² = r² about the z axis.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderSpec {
    /// `radius`, > 0.
    pub radius: Option<Num>,
}

impl CylinderSpec {
    /// The model of the case's surface, or the key that is wrong.
    pub fn build(&self) -> Result<Model, FieldError> {
        let k = Kind::Cylinder;
        let r = positive(need(self.radius, "radius", k, "radius > 0")?, "radius")?;
        let mut m = Model::new(k);
        m.implicit = Some(Implicit::Cylinder { r });
        m.parametric =
            Some(Parametric::Cylinder { curve: Curve::Ellipse { center: [0.0; 3], a: [r, 0.0, 0.0], b: [0.0, r, 0.0] }, v: [0.0, 0.0, r] });
        m.closed = Some(ClosedForm::Cylinder { r });
        m.developable = true;
        m.scale = r;
        m.bound = ([0.0; 3], 2.0 * r);
        Ok(m)
    }
}

/// `cone`: x² + y² = k²z².
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConeSpec {
    /// `slope`: k in x² + y² = k²z², > 0.
    pub slope: Option<Num>,
}

impl ConeSpec {
    /// The model of the case's surface, or the key that is wrong.
    pub fn build(&self) -> Result<Model, FieldError> {
        let k = Kind::Cone;
        let kk = positive(need(self.slope, "slope", k, "tan of the half-angle, > 0")?, "slope")?;
        let mut m = Model::new(k);
        m.implicit = Some(Implicit::Cone { k: kk });
        m.parametric = Some(Parametric::Cone {
            curve: Curve::Ellipse { center: [0.0, 0.0, 1.0], a: [kk, 0.0, 0.0], b: [0.0, kk, 0.0] },
            apex: [0.0; 3],
        });
        m.closed = Some(ClosedForm::Cone { k: kk });
        m.developable = true;
        m.bound = ([0.0, 0.0, 0.5], 0.5 + kk);
        Ok(m)
    }
}

/// `ellipsoid`: the unit sphere deformed by M = diag(a, b, c) (§1.3).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EllipsoidSpec {
    /// `axes`: the three semi-axes, each > 0.
    pub axes: Option<[Num; 3]>,
}

impl EllipsoidSpec {
    /// The model of the case's surface, or the key that is wrong.
    pub fn build(&self) -> Result<Model, FieldError> {
        let k = Kind::Ellipsoid;
        let [a, b, c] = need(self.axes, "axes", k, "semi-axes [a, b, c] > 0")?;
        let (a, b, c) = (positive(a, "axes[0]")?, positive(b, "axes[1]")?, positive(c, "axes[2]")?);
        let map = Affine::scale([a, b, c]).map_err(|e| FieldError::new("axes", format!("field `axes`: {e}")))?;
        let unit = Implicit::Sphere { center: [0.0; 3], r: 1.0 };
        let mut m = Model::new(k);
        m.implicit = Some(Implicit::Deformed { base: Box::new(unit.clone()), map: map.clone() });
        m.parametric = Some(Parametric::Deformed { base: Box::new(Parametric::RationalSphere { r: 1.0 }), map: map.clone() });
        m.deformation = Some(Deformation { map, old_implicit: Some(unit), old_parametric: Some(Parametric::RationalSphere { r: 1.0 }) });
        m.closed = Some(ClosedForm::Ellipsoid { a, b, c });
        m.scale = a.min(b).min(c);
        m.bound = ([0.0; 3], a.max(b).max(c));
        Ok(m)
    }
}

/// `quadric`: a symmetric 4×4 `matrix`, or the 10 `coeffs` A..J of
/// Ax² + By² + Cz² + Dxy + Eyz + Fxz + Gx + Hy + Iz + J.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuadricSpec {
    /// `matrix`: the symmetric 4 × 4 matrix Q.
    pub matrix: Option<[[Num; 4]; 4]>,
    /// `coeffs`: the ten coefficients of the quadric polynomial, instead of `matrix`.
    pub coeffs: Option<[Num; 10]>,
}

impl QuadricSpec {
    /// The symmetric matrix Q.
    pub fn matrix(&self) -> Result<Matrix4<f64>, FieldError> {
        match (self.matrix, self.coeffs) {
            (Some(q), None) => {
                let q = Matrix4::from_fn(|i, j| q[i][j].0);
                if q.iter().any(|x| !x.is_finite()) || (q - q.transpose()).norm() > 0.0 {
                    return Err(FieldError::new("matrix", "field `matrix` must be a finite symmetric 4x4 matrix"));
                }
                Ok(q)
            }
            (None, Some(c)) => {
                let c = finite(c, "coeffs")?;
                let mut q = Matrix4::from_diagonal(&Vector4::new(c[0], c[1], c[2], c[9]));
                let mut put = |i: usize, j: usize, v: f64| {
                    q[(i, j)] = v / 2.0;
                    q[(j, i)] = v / 2.0;
                };
                put(0, 1, c[3]);
                put(1, 2, c[4]);
                put(0, 2, c[5]);
                put(0, 3, c[6]);
                put(1, 3, c[7]);
                put(2, 3, c[8]);
                Ok(q)
            }
            _ => Err(FieldError::new("matrix", "kind `quadric` requires exactly one of `matrix` (symmetric 4x4) or `coeffs` (10 numbers)")),
        }
    }

    /// F and λF have the same zero set: Q is scaled by an exact power of two so its largest
    /// entry is about 1 (a subnormal or a 1e308 quadric is the same surface as a normal one).
    pub fn build(&self) -> Result<Model, FieldError> {
        let q = self.matrix()?;
        let f = if self.matrix.is_some() { "matrix" } else { "coeffs" };
        if q.fixed_view::<3, 3>(0, 0).iter().all(|x| *x == 0.0) {
            return Err(FieldError::new(f, "quadric has no quadratic part (the upper 3x3 block is zero)"));
        }
        let e = crate::numeric::exponent(q.amax());
        let q = q.map(|x| crate::numeric::pow2(x, -e));
        let mut m = Model::new(Kind::Quadric);
        m.implicit = Some(Implicit::Quadric { q });
        Ok(m)
    }
}
