//! `deform`: an affine map in the lecture's row-vector convention, (P_new, 1) = (P_old, 1)·M,
//! given as a 4×4 `matrix` or as `steps` applied in order.

use super::{finite, finite1, FieldError};
use crate::geom::affine::Affine;
use crate::numeric::hexfloat::Num;
use nalgebra::Matrix4;
use serde::Deserialize;

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
/// A case file's `deform` table: a 4 × 4 `matrix`, or `steps` composed in order.
pub struct DeformSpec {
    /// `matrix`: the 4 × 4 matrix M, row-vector convention (translation in the bottom row).
    pub matrix: Option<[[Num; 4]; 4]>,
    /// `steps`: scale, rotate, shear and translate steps, applied in order.
    pub steps: Option<Vec<StepSpec>>,
}

/// One step: exactly one of `scale`, `rotate`, `shear`, `translate`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepSpec {
    /// `scale`: per-axis factors.
    pub scale: Option<[Num; 3]>,
    /// `rotate`: a rotation about an axis.
    pub rotate: Option<RotateSpec>,
    /// `shear`: one axis sheared along another.
    pub shear: Option<ShearSpec>,
    /// `translate`: a translation.
    pub translate: Option<[Num; 3]>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
/// A `rotate` step: `axis` and `degrees`.
pub struct RotateSpec {
    /// The axis (need not be unit).
    pub axis: [Num; 3],
    /// The angle in degrees, right-handed about the axis.
    pub degrees: Num,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
/// A `shear` step: `from` axis shears `to` by factor `k`.
pub struct ShearSpec {
    /// The axis the shear is proportional to (`x`, `y` or `z`).
    pub from: String,
    /// The axis that moves (`x`, `y` or `z`).
    pub to: String,
    /// The factor.
    pub k: Num,
}

fn axis(s: &str) -> Result<usize, FieldError> {
    match s {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" => Ok(2),
        _ => Err(FieldError::new("deform.steps.shear", format!("shear axis `{s}`: accepted are x, y, z"))),
    }
}

impl StepSpec {
    /// The steps of the `condition` sweep: M = Q·diag(s)·Qᵀ with Q = 30° about (1, 1, 1).
    pub fn conditioned(scale: [f64; 3]) -> Vec<StepSpec> {
        let rot = |deg: f64| StepSpec {
            scale: None,
            rotate: Some(RotateSpec { axis: [Num(1.0); 3], degrees: Num(deg) }),
            shear: None,
            translate: None,
        };
        vec![rot(-30.0), StepSpec { scale: Some(scale.map(Num)), rotate: None, shear: None, translate: None }, rot(30.0)]
    }
}

impl DeformSpec {
    /// The map (validated: finite, nonsingular, cond(M_u) ≤ 1e14).
    pub fn build(&self) -> Result<Affine, FieldError> {
        let bad = |e: crate::geom::affine::AffineError| FieldError::new("deform", format!("field `deform`: {e}"));
        match (&self.matrix, &self.steps) {
            (Some(m), None) => Affine::new(Matrix4::from_fn(|i, j| m[i][j].0)).map_err(bad),
            (None, Some(steps)) => {
                let mut acc = Affine::identity();
                for (i, st) in steps.iter().enumerate() {
                    let n = [st.scale.is_some(), st.rotate.is_some(), st.shear.is_some(), st.translate.is_some()]
                        .iter()
                        .filter(|x| **x)
                        .count();
                    let here = |e: String| FieldError::new("deform.steps", format!("deform step #{}: {e}", i + 1));
                    if n != 1 {
                        return Err(here("give exactly one of scale, rotate, shear, translate".into()));
                    }
                    let step = if let Some(s) = st.scale {
                        Affine::scale(finite(s, "deform.steps.scale")?)
                    } else if let Some(r) = &st.rotate {
                        Affine::rotate(
                            finite(r.axis, "deform.steps.rotate.axis")?,
                            finite1(r.degrees, "deform.steps.rotate.degrees")?.to_radians(),
                        )
                    } else if let Some(sh) = &st.shear {
                        let (f, t) = (axis(&sh.from)?, axis(&sh.to)?);
                        if f == t {
                            return Err(here("shear `from` and `to` must differ".into()));
                        }
                        Affine::shear(f, t, finite1(sh.k, "deform.steps.shear.k")?)
                    } else {
                        Affine::translate(finite(st.translate.unwrap_or_default(), "deform.steps.translate")?)
                    }
                    .map_err(|e| here(e.to_string()))?;
                    acc = acc.then(&step).map_err(bad)?;
                }
                Ok(acc)
            }
            _ => Err(FieldError::new("deform", "field `deform`: give exactly one of `matrix` (4x4, row-vector convention) or `steps`")),
        }
    }
}
