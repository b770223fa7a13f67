//! Surface-parameter sweeps (`vary` on a `[[surface]]`): one surface per exponent k, each
//! traced with a fixed set of rays (`crate::inputs::rays::vary_rays`), so the sweep tables
//! and plots show each method's error against k (larger k is always the more extreme end).
//!
//! Kinds (L = 10^k):
//! - `scale-up` / `scale-down`: every length of the surface (radius, major, minor, axes,
//!   center) multiplied by L / by 1/L, from 1e-150 to 1e+150 where b² and 4ac of (3.1)
//!   and the quartic's R⁴ overflow or underflow;
//! - `thin`: torus tube radius r = R/L (r/R from 1 towards 1e-6);
//! - `aspect`: ellipsoid third semi-axis c = a/L (aspect ratio L);
//! - `condition`: deformation (1.1) M = Q·diag(1, L^-½, L^-1)·Qᵀ with Q a fixed rotation
//!   (30° about (1,1,1)), so cond(M) = L.

use crate::geom::shape::{DeformSpec, EllipsoidSpec, ShapeSpec, StepSpec, TorusSpec};
use crate::numeric::hexfloat::Num;
use crate::spec::names::VaryKind;

/// Largest number of surfaces one `vary` may generate.
pub const MAX_STEPS: usize = 400;

/// The sweep parameter of one generated surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vary {
    /// The quantity varied.
    pub kind: VaryKind,
    /// Its value at this step.
    pub k: f64,
}

/// The exponents a..=b by `step` (validated: finite, a ≤ b, step > 0, at most MAX_STEPS).
pub fn exponents(a: f64, b: f64, step: f64) -> Result<Vec<f64>, String> {
    if !(a.is_finite() && b.is_finite() && a <= b && step > 0.0 && step.is_finite() && a >= -300.0 && b <= 300.0) {
        return Err(format!(
            "field `vary`: exponents = [{a}, {b}], step = {step}: accepted is an increasing range within [-300, 300] (10^k stays finite) and a step > 0"
        ));
    }
    let n = ((b - a) / step + 1e-9).floor() as usize + 1;
    if n > MAX_STEPS {
        return Err(format!("field `vary`: {n} steps; accepted is at most {MAX_STEPS}"));
    }
    // Rounded to 1e-9 so k prints as written (0.5, not 0.49999999999999994).
    Ok((0..n).map(|i| ((a + step * i as f64) * 1e9).round() / 1e9).collect())
}

/// The shape and deformation of the surface at sweep parameter k (L = 10^k).
pub fn apply(kind: VaryKind, k: f64, shape: &ShapeSpec) -> Result<(ShapeSpec, Option<DeformSpec>), String> {
    let l = 10f64.powf(k);
    let mismatch = || {
        format!(
            "field `vary.kind` = `{}` applies to surface kinds {}; this surface is `{}`",
            kind.name(),
            kind.kinds().iter().map(|k| k.name()).collect::<Vec<_>>().join(", "),
            shape.kind()
        )
    };
    if !kind.kinds().contains(&shape.kind()) {
        return Err(mismatch());
    }
    Ok(match (kind, shape) {
        (VaryKind::ScaleUp, s) => (s.scaled(l).ok_or_else(mismatch)?, None),
        (VaryKind::ScaleDown, s) => (s.scaled(1.0 / l).ok_or_else(mismatch)?, None),
        (VaryKind::Thin, ShapeSpec::Torus(t)) => {
            (ShapeSpec::Torus(TorusSpec { major: t.major, minor: t.major.map(|x| Num(x.0 / l)) }), None)
        }
        (VaryKind::Aspect, ShapeSpec::Ellipsoid(e)) => {
            (ShapeSpec::Ellipsoid(EllipsoidSpec { axes: e.axes.map(|a| [a[0], a[1], Num(a[0].0 / l)]) }), None)
        }
        (VaryKind::Condition, s) => {
            (s.clone(), Some(DeformSpec { matrix: None, steps: Some(StepSpec::conditioned([1.0, 1.0 / l.sqrt(), 1.0 / l])) }))
        }
        _ => return Err(mismatch()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponents_are_inclusive_and_exact() {
        assert_eq!(exponents(0.5, 2.0, 0.5).unwrap(), vec![0.5, 1.0, 1.5, 2.0]);
        assert_eq!(exponents(-150.0, 150.0, 15.0).unwrap().len(), 21);
        assert!(exponents(2.0, 1.0, 1.0).is_err());
        assert!(exponents(0.0, 1.0, 0.0).is_err());
        assert!(exponents(0.0, 1e6, 1.0).is_err());
        assert!(exponents(0.0, f64::NAN, 1.0).is_err());
    }
}
