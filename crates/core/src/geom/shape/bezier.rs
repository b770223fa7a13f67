//! The bicubic Bézier patch on [0, 1]².

use super::{FieldError, Kind};
use crate::geom::parametric::Parametric;
use crate::geom::surface::Model;
use crate::numeric::hexfloat::Num;
use serde::Deserialize;

/// `bezier`: `ctrl`, 4 rows of 4 control points.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BezierSpec {
    /// The 4 × 4 control points (`ctrl`), row by row.
    pub ctrl: Option<Vec<Vec<[Num; 3]>>>,
}

impl BezierSpec {
    /// The model of the case's surface (its parametric form), or the key that is wrong.
    pub fn build(&self) -> Result<Model, FieldError> {
        let c = self.ctrl.as_ref().ok_or_else(|| FieldError::new("ctrl", "kind `bezier` requires `ctrl` (4 rows of 4 control points)"))?;
        if c.len() != 4 || c.iter().any(|r| r.len() != 4) || c.iter().flatten().flatten().any(|x| !x.0.is_finite()) {
            return Err(FieldError::new("ctrl", "field `ctrl`: accepted is 4 rows of 4 finite control points [x, y, z]"));
        }
        let ctrl = std::array::from_fn(|i| std::array::from_fn(|j| c[i][j].map(Num::get)));
        let mut m = Model::new(Kind::Bezier);
        m.parametric = Some(Parametric::Bezier { ctrl });
        super::with_patch_bound(m, "ctrl")
    }
}
