//! Surfaces swept from curves: the generalized cylinder D(s) + t v (exercise 2), the
//! generalized cone (1 − t) D(s) + t Q (exercise 3) and the ruled surface
//! (1 − t) U1(s) + t U2(s) (exercise 4).

use super::{finite, need, positive, FieldError, Kind};
use crate::geom::parametric::{Curve, Parametric};
use crate::geom::surface::Model;
use crate::numeric::hexfloat::Num;
use serde::Deserialize;

/// A curve: `ellipse` (or `circle`) with `center`, `a`, `b`; `poly` with `coeffs`; `helix`
/// with `r`, `pitch`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurveSpec {
    /// `kind`: `ellipse`, `circle`, `poly` or `helix`.
    pub kind: String,
    /// `center` of an ellipse or circle.
    pub center: Option<[Num; 3]>,
    /// `a`: an ellipse's first semi-axis vector.
    pub a: Option<[Num; 3]>,
    /// `b`: an ellipse's second semi-axis vector.
    pub b: Option<[Num; 3]>,
    /// `coeffs` of a `poly` curve, lowest power first.
    pub coeffs: Option<Vec<[Num; 3]>>,
    /// `r`: a circle's or helix's radius.
    pub r: Option<Num>,
    /// `pitch`: a helix's rise per turn.
    pub pitch: Option<Num>,
}

impl CurveSpec {
    /// Build the curve; `field` names it in messages (`curve`, `curve2`).
    pub fn build(&self, field: &str) -> Result<Curve, FieldError> {
        let k = self.kind.as_str();
        let ctx = |e: FieldError| FieldError::new(&format!("{field}.{}", e.field), format!("`{field}`: {}", e.msg));
        let need = |v: Option<[Num; 3]>, f: &str, what: &str| {
            v.ok_or_else(|| FieldError::new(f, format!("kind `{k}` requires field `{f}` ({what})")))
        };
        Ok(match k {
            "ellipse" | "circle" => {
                let a = finite(need(self.a, "a", "first axis vector").map_err(ctx)?, "a").map_err(ctx)?;
                let b = finite(need(self.b, "b", "second axis vector").map_err(ctx)?, "b").map_err(ctx)?;
                for (f, v) in [("a", a), ("b", b)] {
                    if v.iter().all(|x| x.abs() < f64::MIN_POSITIVE) {
                        return Err(ctx(FieldError::new(f, format!("field `{f}` has only zero or subnormal entries; accepted is an axis vector with a component of at least 2.2e-308"))));
                    }
                }
                // a × b of the power-of-two scaled axes: 0 only when they are parallel.
                let unit = |v: [f64; 3]| {
                    let e = crate::numeric::exponent(v.iter().fold(0.0f64, |m, x| m.max(x.abs())));
                    nalgebra::Vector3::from(v.map(|x| crate::numeric::pow2(x, -e)))
                };
                if unit(a).cross(&unit(b)) == nalgebra::Vector3::zeros() {
                    return Err(ctx(FieldError::new(
                        "b",
                        "fields `a` and `b` are parallel: the ellipse would be a segment; accepted are two axes spanning a plane",
                    )));
                }
                Curve::Ellipse { center: finite(self.center.unwrap_or_default(), "center").map_err(ctx)?, a, b }
            }
            "poly" => {
                let coeffs = self.coeffs.clone().ok_or_else(|| ctx(FieldError::new("coeffs", "kind `poly` requires `coeffs`")))?;
                if coeffs.len() < 2 || coeffs.iter().flatten().any(|x| !x.0.is_finite()) {
                    return Err(ctx(FieldError::new("coeffs", "`coeffs` needs at least 2 finite 3-vectors")));
                }
                Curve::Poly { coeffs: coeffs.into_iter().map(|c| c.map(Num::get)).collect() }
            }
            "helix" => {
                let r = self.r.ok_or_else(|| ctx(FieldError::new("r", "kind `helix` requires field `r` (radius)")))?;
                let pitch =
                    self.pitch.ok_or_else(|| ctx(FieldError::new("pitch", "kind `helix` requires field `pitch` (rise per radian)")))?;
                Curve::Helix { r: positive(r, "r").map_err(ctx)?, pitch: super::finite1(pitch, "pitch").map_err(ctx)? }
            }
            _ => return Err(ctx(FieldError::new("kind", format!("unknown curve kind `{k}`; accepted: ellipse, circle, poly, helix")))),
        })
    }
}

/// `generalized-cylinder`: `curve` D and direction `v`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GenCylinderSpec {
    /// `curve`: the directrix D(s).
    pub curve: Option<CurveSpec>,
    /// `v`: the direction of the rulings.
    pub v: Option<[Num; 3]>,
}

impl GenCylinderSpec {
    /// The model of the case's surface, or the key that is wrong.
    pub fn build(&self) -> Result<Model, FieldError> {
        let k = Kind::GeneralizedCylinder;
        let c =
            self.curve.as_ref().ok_or_else(|| FieldError::new("curve", "kind `generalized-cylinder` requires `curve`"))?.build("curve")?;
        let v = finite(need(self.v, "v", k, "direction vector")?, "v")?;
        if v.iter().all(|x| x.abs() < f64::MIN_POSITIVE) {
            return Err(FieldError::new(
                "v",
                "field `v` must not be the zero vector: the cylinder C(s,t) = D(s) + t·v would be the curve itself",
            ));
        }
        let mut m = Model::new(k);
        m.parametric = Some(Parametric::Cylinder { curve: c, v });
        m.developable = true;
        super::with_patch_bound(m, "curve")
    }
}

/// `generalized-cone`: `curve` D and `apex` Q.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GenConeSpec {
    /// `curve`: the directrix D(s).
    pub curve: Option<CurveSpec>,
    /// `apex`: the point Q.
    pub apex: Option<[Num; 3]>,
}

impl GenConeSpec {
    /// The model of the case's surface, or the key that is wrong.
    pub fn build(&self) -> Result<Model, FieldError> {
        let k = Kind::GeneralizedCone;
        let c = self.curve.as_ref().ok_or_else(|| FieldError::new("curve", "kind `generalized-cone` requires `curve`"))?.build("curve")?;
        let apex = finite(need(self.apex, "apex", k, "apex point")?, "apex")?;
        let mut m = Model::new(k);
        m.parametric = Some(Parametric::Cone { curve: c, apex });
        m.developable = true;
        super::with_patch_bound(m, "curve")
    }
}

/// `ruled`: curves `curve` (U1) and `curve2` (U2).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuledSpec {
    /// `curve`: U1(s).
    pub curve: Option<CurveSpec>,
    /// `curve2`: U2(s).
    pub curve2: Option<CurveSpec>,
}

impl RuledSpec {
    /// The model of the case's surface, or the key that is wrong.
    pub fn build(&self) -> Result<Model, FieldError> {
        let u1 = self
            .curve
            .as_ref()
            .ok_or_else(|| FieldError::new("curve", "kind `ruled` requires `curve` (U1) and `curve2` (U2)"))?
            .build("curve")?;
        let u2 = self.curve2.as_ref().ok_or_else(|| FieldError::new("curve2", "kind `ruled` requires `curve2` (U2)"))?.build("curve2")?;
        let mut m = Model::new(Kind::Ruled);
        m.parametric = Some(Parametric::Ruled { u1, u2 });
        super::with_patch_bound(m, "curve")
    }
}
