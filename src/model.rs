//! What one case surface is modelled as: only the representations a check needs
//! (implicit, parametric), the closed-form reference when one exists, and the
//! deformation when the surface is deformed (§1.3).

use crate::affine::Affine;
use crate::implicit::Implicit;
use crate::parametric::Parametric;
use crate::reference::{ClosedForm, Reference};
use nalgebra::Vector3;

/// The deformation of a deformed surface, with the original (old) surface's forms.
#[derive(Debug, Clone, PartialEq)]
pub struct Deformation {
    pub map: Affine,
    pub old_implicit: Option<Implicit>,
    pub old_parametric: Option<Parametric>,
}

/// A surface as a case models it.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub name: String,
    /// The surface kind in the case file, e.g. `torus`.
    pub kind: String,
    pub implicit: Option<Implicit>,
    pub parametric: Option<Parametric>,
    /// A closed form valid in the surface's own coordinates (before `closed_map`).
    pub closed: Option<ClosedForm>,
    /// A conformal map (rotation, uniform scale s, translation) applied after the closed
    /// form: K scales by 1/s², H by 1/s, the normal by §2.3.
    pub closed_map: Option<(Affine, f64)>,
    pub deformation: Option<Deformation>,
    /// K = 0 identically (developable: generalized cylinders and cones).
    pub developable: bool,
    /// Length scale L: FD steps, residuals and curvature floors are relative to it.
    pub scale: f64,
    /// A bounding sphere (centre, radius) that random rays are aimed at.
    pub bound: ([f64; 3], f64),
    /// Explicit sample points (x, y, z), checked besides the random ones.
    pub points: Vec<[f64; 3]>,
    /// Explicit sample parameters (s, t) of the parametric form.
    pub params: Vec<[f64; 2]>,
}

impl Model {
    /// The closed-form reference at `p`, if the surface has one.
    pub fn closed_reference(&self, p: &Vector3<f64>) -> Option<Reference> {
        let cf = self.closed.as_ref()?;
        match &self.closed_map {
            None => Some(cf.reference(p)),
            Some((map, s)) => {
                let r = cf.reference(&map.point_inv(p));
                Some(Reference {
                    k: r.k / (s * s),
                    h: r.h / s,
                    n: map.normal(&r.n).normalize(),
                })
            }
        }
    }

    /// Which representations this model built, for the report ("model only what a case requires").
    pub fn modelled(&self) -> String {
        let mut parts = vec![];
        if self.implicit.is_some() {
            parts.push("implicit");
        }
        if self.parametric.is_some() {
            parts.push("parametric");
        }
        if self.closed.is_some() {
            parts.push("closed-form");
        }
        if self.deformation.is_some() {
            parts.push("deformed");
        }
        parts.join("+")
    }
}
