//! What one surface is modelled as: only the representations a check needs (implicit,
//! parametric), the closed-form reference when one exists, and the deformation when the
//! surface is deformed (§1.3). Built by the factories in [`crate::geom::shape`].

use crate::geom::affine::Affine;
use crate::geom::closed::{ClosedForm, Reference};
use crate::geom::implicit::Implicit;
use crate::geom::kind::Kind;
use crate::geom::parametric::Parametric;
use nalgebra::Vector3;

/// The deformation of a deformed surface, with the original (old) surface's forms.
#[derive(Debug, Clone, PartialEq)]
pub struct Deformation {
    /// The map M.
    pub map: Affine,
    /// F_old, when the old surface has an implicit form.
    pub old_implicit: Option<Implicit>,
    /// S_old, when the old surface has a parametric form.
    pub old_parametric: Option<Parametric>,
}

/// A surface as a case models it.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The surface kind of the case file.
    pub kind: Kind,
    /// The implicit form F = 0, when the surface has one.
    pub implicit: Option<Implicit>,
    /// The parametric form P(s, t), when the surface has one.
    pub parametric: Option<Parametric>,
    /// A closed form valid in the surface's own coordinates (before `closed_map`).
    pub closed: Option<ClosedForm>,
    /// A conformal map (rotation, uniform scale s, translation) applied after the closed
    /// form: K scales by 1/s², H by 1/s, the normal by §2.3.
    pub closed_map: Option<(Affine, f64)>,
    /// The deformation, for a deformed surface (§1.3).
    pub deformation: Option<Deformation>,
    /// K = 0 identically (developable: generalized cylinders and cones).
    pub developable: bool,
    /// Length scale L: FD steps, residuals and curvature floors are relative to it.
    pub scale: f64,
    /// A bounding sphere (centre, radius) that random rays are aimed at.
    pub bound: ([f64; 3], f64),
}

/// Which representations a model holds, for the report ("model only what a case requires").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Modelled {
    /// The case checks the implicit form.
    pub implicit: bool,
    /// The case checks the parametric form.
    pub parametric: bool,
    /// The case has a closed-form reference.
    pub closed_form: bool,
    /// The surface is deformed.
    pub deformed: bool,
}

impl std::fmt::Display for Modelled {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let parts: Vec<&str> =
            [(self.implicit, "implicit"), (self.parametric, "parametric"), (self.closed_form, "closed-form"), (self.deformed, "deformed")]
                .iter()
                .filter(|x| x.0)
                .map(|x| x.1)
                .collect();
        f.write_str(&parts.join("+"))
    }
}

impl std::str::FromStr for Modelled {
    type Err = String;
    fn from_str(s: &str) -> Result<Modelled, String> {
        let mut m = Modelled::default();
        for p in s.split('+').filter(|p| !p.is_empty()) {
            match p {
                "implicit" => m.implicit = true,
                "parametric" => m.parametric = true,
                "closed-form" => m.closed_form = true,
                "deformed" => m.deformed = true,
                _ => return Err(format!("unknown representation `{p}`")),
            }
        }
        Ok(m)
    }
}

impl Model {
    /// An empty model of `kind` (the factories fill it in).
    pub fn new(kind: Kind) -> Model {
        Model {
            kind,
            implicit: None,
            parametric: None,
            closed: None,
            closed_map: None,
            deformation: None,
            developable: false,
            scale: 1.0,
            bound: ([0.0; 3], 2.0),
        }
    }

    /// The closed-form reference at `p`, if the surface has one.
    pub fn closed_reference(&self, p: &Vector3<f64>) -> Option<Reference> {
        let cf = self.closed.as_ref()?;
        match &self.closed_map {
            None => Some(cf.reference(p)),
            Some((map, s)) => {
                let r = cf.reference(&map.point_inv(p));
                Some(Reference { k: r.k / (s * s), h: r.h / s, n: map.normal(&r.n).normalize() })
            }
        }
    }

    /// Which representations this model built.
    pub fn modelled(&self) -> Modelled {
        Modelled {
            implicit: self.implicit.is_some(),
            parametric: self.parametric.is_some(),
            closed_form: self.closed.is_some(),
            deformed: self.deformation.is_some(),
        }
    }

    /// Drop the parametric form (a case that needs none: samples then come from Newton
    /// projection onto F = 0).
    pub fn without_parametric(mut self) -> Model {
        if self.implicit.is_some() {
            self.parametric = None;
            if let Some(d) = self.deformation.as_mut() {
                d.old_parametric = None;
            }
        }
        self
    }

    /// Deform by `map` (1.1), (1.2): F_new(P) = F_old(P·M⁻¹), S_new = S_old·M.
    pub fn deformed(mut self, map: Affine) -> Model {
        let (old_i, old_p) = (self.implicit.take(), self.parametric.take());
        self.implicit = old_i.clone().map(|b| Implicit::Deformed { base: Box::new(b), map: map.clone() });
        self.parametric = old_p.clone().map(|b| Parametric::Deformed { base: Box::new(b), map: map.clone() });
        // A closed form survives a conformal map (K/s², H/s); any other map drops it.
        if self.closed.is_some() && self.closed_map.is_none() && map.is_conformal(1e-12) {
            let s = map.det_cbrt;
            self.closed_map = Some((map.clone(), s));
            self.scale *= s;
        } else {
            self.closed = None;
            self.closed_map = None;
            self.scale *= map.sigma_min;
        }
        // The bounding sphere maps to a sphere of radius R·σ_max(M_u) about the mapped centre.
        let c = map.point(&Vector3::from(self.bound.0));
        self.bound = ([c[0], c[1], c[2]], self.bound.1 * map.sigma_max);
        self.deformation = Some(Deformation { map, old_implicit: old_i, old_parametric: old_p });
        self
    }
}
