//! The surface kinds of the case files: each kind's keys (a serde struct) beside the
//! factory that builds its [`Model`] (as pbrt-v4 keeps a shape's factory beside its
//! geometry). A key that does not belong to the kind is refused when the case is read.
//!
//! Adding a kind: a variant of [`Kind`] and [`ShapeSpec`], its spec struct and `build` in
//! one file of this folder, and — when its F is new — its variant in `implicit.rs`.

mod algebraic;
mod bezier;
mod blend;
mod deform;
mod quadrics;
mod swept;
mod torus;

pub use algebraic::{HeartSpec, XyzSpec};
pub use bezier::BezierSpec;
pub use blend::BlendSpec;
pub use deform::{DeformSpec, RotateSpec, ShearSpec, StepSpec};
pub use quadrics::{ConeSpec, CylinderSpec, EllipsoidSpec, PlaneSpec, QuadricSpec, SphereSpec};
pub use swept::{CurveSpec, GenConeSpec, GenCylinderSpec, RuledSpec};
pub use torus::TorusSpec;

pub use crate::geom::kind::Kind;
use crate::geom::surface::Model;
use crate::numeric::hexfloat::Num;
use serde::Deserialize;

/// A surface's kind-specific keys (read by [`ShapeSpec::deserialize_as`] once `kind` is known).
#[derive(Debug, Clone, PartialEq)]
pub enum ShapeSpec {
    /// `kind = "plane"`.
    Plane(PlaneSpec),
    /// `kind = "sphere"`.
    Sphere(SphereSpec),
    /// `kind = "cylinder"`.
    Cylinder(CylinderSpec),
    /// `kind = "cone"`.
    Cone(ConeSpec),
    /// `kind = "torus"`.
    Torus(TorusSpec),
    /// `kind = "ellipsoid"`.
    Ellipsoid(EllipsoidSpec),
    /// `kind = "quadric"`.
    Quadric(QuadricSpec),
    /// `kind = "xyz-1"` (xyz − 1 = 0, exercise 5).
    Xyz(XyzSpec),
    /// `kind = "heart"`.
    Heart(HeartSpec),
    /// `kind = "blend"`.
    Blend(BlendSpec),
    /// `kind = "generalized-cylinder"`.
    GeneralizedCylinder(GenCylinderSpec),
    /// `kind = "generalized-cone"`.
    GeneralizedCone(GenConeSpec),
    /// `kind = "ruled"`.
    Ruled(RuledSpec),
    /// `kind = "bezier"`.
    Bezier(BezierSpec),
}

/// A refused field value: the field (a dotted path below the surface table) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    /// The case-file key that is wrong.
    pub field: String,
    /// What is wrong with it and what is accepted.
    pub msg: String,
}

impl std::fmt::Display for FieldError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(&self.msg)
    }
}

impl FieldError {
    /// An error about key `field`.
    pub fn new(field: &str, msg: impl Into<String>) -> FieldError {
        FieldError { field: field.into(), msg: msg.into() }
    }
}

impl ShapeSpec {
    /// Read the keys of `kind` (every other key is refused).
    pub fn deserialize_as<'de, D: serde::Deserializer<'de>>(kind: Kind, d: D) -> Result<ShapeSpec, D::Error> {
        Ok(match kind {
            Kind::Plane => ShapeSpec::Plane(PlaneSpec::deserialize(d)?),
            Kind::Sphere => ShapeSpec::Sphere(SphereSpec::deserialize(d)?),
            Kind::Cylinder => ShapeSpec::Cylinder(CylinderSpec::deserialize(d)?),
            Kind::Cone => ShapeSpec::Cone(ConeSpec::deserialize(d)?),
            Kind::Torus => ShapeSpec::Torus(TorusSpec::deserialize(d)?),
            Kind::Ellipsoid => ShapeSpec::Ellipsoid(EllipsoidSpec::deserialize(d)?),
            Kind::Quadric => ShapeSpec::Quadric(QuadricSpec::deserialize(d)?),
            Kind::Xyz => ShapeSpec::Xyz(XyzSpec::deserialize(d)?),
            Kind::Heart => ShapeSpec::Heart(HeartSpec::deserialize(d)?),
            Kind::Blend => ShapeSpec::Blend(BlendSpec::deserialize(d)?),
            Kind::GeneralizedCylinder => ShapeSpec::GeneralizedCylinder(GenCylinderSpec::deserialize(d)?),
            Kind::GeneralizedCone => ShapeSpec::GeneralizedCone(GenConeSpec::deserialize(d)?),
            Kind::Ruled => ShapeSpec::Ruled(RuledSpec::deserialize(d)?),
            Kind::Bezier => ShapeSpec::Bezier(BezierSpec::deserialize(d)?),
        })
    }

    /// Its surface kind.
    pub fn kind(&self) -> Kind {
        match self {
            ShapeSpec::Plane(_) => Kind::Plane,
            ShapeSpec::Sphere(_) => Kind::Sphere,
            ShapeSpec::Cylinder(_) => Kind::Cylinder,
            ShapeSpec::Cone(_) => Kind::Cone,
            ShapeSpec::Torus(_) => Kind::Torus,
            ShapeSpec::Ellipsoid(_) => Kind::Ellipsoid,
            ShapeSpec::Quadric(_) => Kind::Quadric,
            ShapeSpec::Xyz(_) => Kind::Xyz,
            ShapeSpec::Heart(_) => Kind::Heart,
            ShapeSpec::Blend(_) => Kind::Blend,
            ShapeSpec::GeneralizedCylinder(_) => Kind::GeneralizedCylinder,
            ShapeSpec::GeneralizedCone(_) => Kind::GeneralizedCone,
            ShapeSpec::Ruled(_) => Kind::Ruled,
            ShapeSpec::Bezier(_) => Kind::Bezier,
        }
    }

    /// Build the model (validating every value).
    pub fn build(&self) -> Result<Model, FieldError> {
        match self {
            ShapeSpec::Plane(s) => s.build(),
            ShapeSpec::Sphere(s) => s.build(),
            ShapeSpec::Cylinder(s) => s.build(),
            ShapeSpec::Cone(s) => s.build(),
            ShapeSpec::Torus(s) => s.build(),
            ShapeSpec::Ellipsoid(s) => s.build(),
            ShapeSpec::Quadric(s) => s.build(),
            ShapeSpec::Xyz(s) => s.build(),
            ShapeSpec::Heart(s) => s.build(),
            ShapeSpec::Blend(s) => s.build(),
            ShapeSpec::GeneralizedCylinder(s) => s.build(),
            ShapeSpec::GeneralizedCone(s) => s.build(),
            ShapeSpec::Ruled(s) => s.build(),
            ShapeSpec::Bezier(s) => s.build(),
        }
    }

    /// Every length multiplied by `f` (the `scale-up`/`scale-down` sweeps), for the kinds
    /// that support it (sphere, torus, ellipsoid); None otherwise.
    pub fn scaled(&self, f: f64) -> Option<ShapeSpec> {
        let m = |x: Option<Num>| x.map(|v| Num(v.0 * f));
        let m3 = |x: Option<[Num; 3]>| x.map(|a| a.map(|v| Num(v.0 * f)));
        Some(match self {
            ShapeSpec::Sphere(s) => ShapeSpec::Sphere(SphereSpec { radius: m(s.radius), center: m3(s.center) }),
            ShapeSpec::Torus(s) => ShapeSpec::Torus(TorusSpec { major: m(s.major), minor: m(s.minor) }),
            ShapeSpec::Ellipsoid(s) => ShapeSpec::Ellipsoid(EllipsoidSpec { axes: m3(s.axes) }),
            ShapeSpec::Plane(_)
            | ShapeSpec::Cylinder(_)
            | ShapeSpec::Cone(_)
            | ShapeSpec::Quadric(_)
            | ShapeSpec::Xyz(_)
            | ShapeSpec::Heart(_)
            | ShapeSpec::Blend(_)
            | ShapeSpec::GeneralizedCylinder(_)
            | ShapeSpec::GeneralizedCone(_)
            | ShapeSpec::Ruled(_)
            | ShapeSpec::Bezier(_) => return None,
        })
    }
}

/// A required field.
pub(crate) fn need<T: Copy>(v: Option<T>, field: &str, kind: Kind, what: &str) -> Result<T, FieldError> {
    v.ok_or_else(|| FieldError::new(field, format!("kind `{kind}` requires field `{field}` ({what})")))
}

/// The bounding sphere of a parametric-only model, from its points on a 33 × 33 grid of
/// its domain (centre of their box, radius half its diagonal, plus 10% for what lies
/// between grid points); a point that leaves the f64 range is refused, naming `field`.
pub(crate) fn with_patch_bound(mut m: Model, field: &str) -> Result<Model, FieldError> {
    let Some(par) = &m.parametric else {
        return Ok(m);
    };
    let [[s0, s1], [t0, t1]] = par.domain();
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for i in 0..=32 {
        for j in 0..=32 {
            let (s, t) = (s0 + (s1 - s0) * i as f64 / 32.0, t0 + (t1 - t0) * j as f64 / 32.0);
            let p = par.point(s, t);
            if !p.iter().all(|x| x.is_finite()) {
                return Err(FieldError::new(field, format!("the surface leaves the f64 range: its point at (s, t) = ({s}, {t}) is ({}, {}, {}); accepted are curves and control points whose surface stays finite", p.x, p.y, p.z)));
            }
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
    }
    let centre = std::array::from_fn(|k| lo[k] / 2.0 + hi[k] / 2.0);
    let half = nalgebra::Vector3::from(std::array::from_fn::<f64, 3, _>(|k| hi[k] / 2.0 - lo[k] / 2.0));
    m.bound = (centre, 1.1 * crate::numeric::norm3(&half).max(f64::MIN_POSITIVE));
    Ok(m)
}

/// A finite number > 0, not subnormal (a length whose square would vanish).
pub(crate) fn positive(x: Num, field: &str) -> Result<f64, FieldError> {
    let x = x.0;
    if x >= f64::MIN_POSITIVE && x.is_finite() {
        Ok(x)
    } else if x > 0.0 && x.is_finite() {
        Err(FieldError::new(field, format!("field `{field}` = {x:e} is subnormal: accepted is a finite number > 0 of at least 2.2e-308")))
    } else {
        Err(FieldError::new(field, format!("field `{field}` = {}: accepted is a finite number > 0", crate::numeric::shown(x))))
    }
}

/// A finite number.
pub(crate) fn finite1(x: Num, field: &str) -> Result<f64, FieldError> {
    if x.0.is_finite() {
        Ok(x.0)
    } else {
        Err(FieldError::new(field, format!("field `{field}` = {}: accepted is a finite number", crate::numeric::shown(x.0))))
    }
}

/// Finite numbers.
pub(crate) fn finite<const N: usize>(v: [Num; N], field: &str) -> Result<[f64; N], FieldError> {
    if v.iter().all(|x| x.0.is_finite()) {
        Ok(v.map(Num::get))
    } else {
        Err(FieldError::new(field, format!("field `{field}` has a non-finite entry: accepted are finite numbers")))
    }
}
