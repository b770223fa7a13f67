//! Surface-parameter sweeps (`vary` on a `[[surface]]`): one surface per exponent k, each
//! with a fixed set of rays tagged `sweep=<kind>-<ray>:k=<k>`, so the sweep tables and plots
//! show each method's error against k (larger k is always the more extreme end).
//!
//! Kinds (L = 10^k):
//! - `scale-up` / `scale-down`: every length of the surface (radius, major, minor, axes,
//!   center) multiplied by L / by 1/L, from 1e-150 to 1e+150 where b² and 4ac of (3.1)
//!   and the quartic's R⁴ overflow or underflow;
//! - `thin`: torus tube radius r = R/L (r/R from 1 towards 1e-6);
//! - `aspect`: ellipsoid third semi-axis c = a/L (aspect ratio L);
//! - `condition`: deformation (1.1) M = Q·diag(1, L^-½, L^-1)·Qᵀ with Q a fixed rotation
//!   (30° about (1,1,1)), so cond(M) = L.

use crate::intersect::Ray;
use crate::geom::surface::Model;
use nalgebra::Vector3;

/// Every `vary` kind a case may name.
pub const KINDS: &[&str] = &["scale-up", "scale-down", "thin", "aspect", "condition"];

/// Largest number of surfaces one `vary` may generate.
pub const MAX_STEPS: usize = 400;

/// The sweep parameter of one generated surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    pub kind: String,
    pub k: f64,
}

/// The exponents a..=b by `step` (validated: finite, a ≤ b, step > 0, at most MAX_STEPS).
pub fn exponents(a: f64, b: f64, step: f64) -> Result<Vec<f64>, String> {
    if !(a.is_finite() && b.is_finite() && a <= b && step > 0.0 && step.is_finite()) {
        return Err(format!(
            "field `vary`: exponents = [{a}, {b}], step = {step}: accepted is a finite increasing range and a step > 0"
        ));
    }
    let n = ((b - a) / step + 1e-9).floor() as usize + 1;
    if n > MAX_STEPS {
        return Err(format!(
            "field `vary`: {n} steps; accepted is at most {MAX_STEPS}"
        ));
    }
    // Rounded to 1e-9 so k prints as written (0.5, not 0.49999999999999994).
    Ok((0..n)
        .map(|i| ((a + step * i as f64) * 1e9).round() / 1e9)
        .collect())
}

/// The fixed direction u of the generic rays and a unit vector w ⟂ u, shared with the ray
/// sweeps (`[[rays.sweep]]`).
pub fn frame() -> (Vector3<f64>, Vector3<f64>) {
    let u = Vector3::new(1.0, 0.3, 0.2).normalize();
    let w = u.cross(&Vector3::z()).normalize();
    (u, w)
}

/// The ray from c + B·from at c + B·to, its direction normalised in unit coordinates
/// (normalising (to − from)·B itself overflows |·|² for B > 1e154).
fn aimed(c: Vector3<f64>, b: f64, from: Vector3<f64>, to: Vector3<f64>) -> Ray {
    Ray {
        origin: c + from * b,
        dir: (to - from).normalize(),
        t_min: 0.0,
        t_max: f64::INFINITY,
    }
}

/// The rays of a generated surface, tagged. Generic kinds use the bounding sphere (c, B):
/// `centre` from c + 3B·u at c, `offset` from c + 3B·u at c + B/2·w; `aspect` adds `face`,
/// from 3B above the equator plane at c. `thin` (torus about z, major R, minor r):
/// `hole` along x through the centre (four hits), `axis` down the z axis (none),
/// `tube` parallel to z through the tube centre x = R (hits at z = ±r) and `graze`
/// parallel to z at x = R + r(1 − 10⁻³) (two hits 0.09r apart).
pub fn rays(m: &Model) -> Vec<(Ray, String)> {
    let Some(v) = &m.vary else {
        return vec![];
    };
    let (c, b) = (Vector3::from(m.bound.0), m.bound.1);
    let (u, w) = frame();
    let mut out: Vec<(&str, Ray)> = vec![];
    if v.kind == "thin" {
        if let Some(crate::geom::implicit::Implicit::Torus { major, minor }) = &m.implicit {
            let (rr, r) = (*major, *minor);
            let down = Vector3::new(0.0, 0.0, -1.0);
            let at = |x: f64| Ray {
                origin: Vector3::new(x, 0.0, 3.0 * b),
                dir: down,
                t_min: 0.0,
                t_max: f64::INFINITY,
            };
            out.push((
                "hole",
                Ray {
                    origin: Vector3::new(-3.0 * b, 0.0, 0.0),
                    dir: Vector3::x(),
                    t_min: 0.0,
                    t_max: f64::INFINITY,
                },
            ));
            out.push(("axis", at(0.0)));
            out.push(("tube", at(rr)));
            out.push(("graze", at(rr + r * (1.0 - 1e-3))));
        }
    } else {
        let zero = Vector3::zeros();
        out.push(("centre", aimed(c, b, u * 3.0, zero)));
        out.push(("offset", aimed(c, b, u * 3.0, w * 0.5)));
        if v.kind == "aspect" {
            let f = Vector3::new(0.2, 0.1, 1.0).normalize();
            out.push(("face", aimed(c, b, f * 3.0, zero)));
        }
    }
    out.into_iter()
        .map(|(label, r)| (r, format!("sweep={}-{label}:k={}", v.kind, v.k)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rays_stay_valid_at_1e300() {
        let text = "name='v'\n[[surface]]\nname='s'\nkind='sphere'\nradius=1.0\nvary={kind='scale-up', exponents=[300, 300]}\n";
        let case = crate::spec::parse(text, std::path::Path::new("v.toml")).unwrap();
        let rays = rays(&case.surfaces[0]);
        assert_eq!(rays.len(), 2);
        for (r, tag) in rays {
            let ok = Ray::new(r.origin, r.dir, r.t_min, r.t_max);
            assert!(ok.is_ok(), "{tag}: {ok:?}");
            assert!((r.dir.norm() - 1.0).abs() < 1e-15, "{tag}");
        }
    }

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
