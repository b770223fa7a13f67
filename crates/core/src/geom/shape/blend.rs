//! The procedural blend (§1.4): a smooth union of two spheres.

use super::{finite, need, positive, FieldError, Kind};
use crate::geom::implicit::Implicit;
use crate::geom::procedural::Blend;
use crate::geom::surface::Model;
use crate::numeric::hexfloat::Num;
use nalgebra::Vector3;
use serde::Deserialize;

/// `blend`: spheres (c1, r1) and (c2, r2), blend radius k.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlendSpec {
    /// `c1`: the first sphere's centre.
    pub c1: Option<[Num; 3]>,
    /// `r1`: the first sphere's radius.
    pub r1: Option<Num>,
    /// `c2`: the second sphere's centre.
    pub c2: Option<[Num; 3]>,
    /// `r2`: the second sphere's radius.
    pub r2: Option<Num>,
    /// `k`: the blend radius, > 0.
    pub k: Option<Num>,
}

impl BlendSpec {
    /// The model of the case's surface (its implicit form), or the key that is wrong.
    pub fn build(&self) -> Result<Model, FieldError> {
        let kd = Kind::Blend;
        let b = Blend::two_spheres(
            finite(need(self.c1, "c1", kd, "first centre")?, "c1")?,
            positive(need(self.r1, "r1", kd, "first radius")?, "r1")?,
            finite(need(self.c2, "c2", kd, "second centre")?, "c2")?,
            positive(need(self.r2, "r2", kd, "second radius")?, "r2")?,
            positive(need(self.k, "k", kd, "blend radius")?, "k")?,
        );
        let mut m = Model::new(kd);
        m.scale = b.r1.min(b.r2);
        let mid = [0.5 * (b.c1[0] + b.c2[0]), 0.5 * (b.c1[1] + b.c2[1]), 0.5 * (b.c1[2] + b.c2[2])];
        let half = 0.5 * (Vector3::from(b.c1) - Vector3::from(b.c2)).norm();
        m.bound = (mid, half + b.r1.max(b.r2) + b.k);
        m.implicit = Some(Implicit::Blend(b));
        Ok(m)
    }
}
