//! The rays of the intersection checks (§3): seeded random rays at a bounding sphere, the
//! ray sweeps (`[[rays.sweep]]`: distance, grazing) and the fixed rays of the surface sweeps
//! (`vary`), each sweep ray with its [`SweepTag`].

use crate::geom::implicit::Implicit;
use crate::geom::surface::Model;
use crate::intersect::Ray;
use crate::spec::names::{RaySweep, Sweep, SweepAt, SweepTag, SweepTarget, VaryKind, VaryRay};
use crate::spec::rays::RaySweepSpec;
use crate::spec::vary::Vary;
use nalgebra::Vector3;
use rand::Rng;

/// A unit-ish ray aimed at a point inside the bounding sphere of radius `rad` (seeded).
pub fn random_ray(rng: &mut impl Rng, rad: f64) -> (Vector3<f64>, Vector3<f64>) {
    let dir_on_sphere = |rng: &mut dyn rand::RngCore| -> Vector3<f64> {
        loop {
            let v = Vector3::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
            let n = v.norm();
            if n > 0.1 && n <= 1.0 {
                return v / n;
            }
        }
    };
    let origin = dir_on_sphere(rng) * (3.0 * rad);
    let target = dir_on_sphere(rng) * (rad * rng.gen_range(0.0..1.0f64).cbrt());
    (origin, (target - origin).normalize())
}

/// The fixed direction u of the sweep rays and a unit vector w ⟂ u.
pub fn frame() -> (Vector3<f64>, Vector3<f64>) {
    let u = Vector3::new(1.0, 0.3, 0.2).normalize();
    let w = u.cross(&Vector3::z()).normalize();
    (u, w)
}

fn ray(origin: Vector3<f64>, dir: Vector3<f64>) -> Ray {
    Ray { origin, dir, t_min: 0.0, t_max: f64::INFINITY }
}

/// The rays of a ray sweep about the bounding sphere (c, R) of `m`, tagged. The grazing
/// family grazes the surface itself: its impact parameter is b = b*(1 − 10^−k), where b* is
/// the largest b at which the line c − 3R·u + b·w + s·u still meets the surface (the
/// bounding radius R for a sphere; found by bisection on the certified root count
/// otherwise), with the last hitting line (`tangent`) and one at b*(1 + 10⁻¹²) (`outside`).
pub fn sweep_rays(sw: &RaySweepSpec, m: &Model) -> Vec<(Ray, SweepTag)> {
    let (c, r) = (Vector3::from(m.bound.0), m.bound.1);
    let (u, w) = frame();
    let sweep = match sw.kind {
        RaySweep::Distance => Sweep::Ray(RaySweep::Distance, sw.target),
        RaySweep::Grazing => Sweep::Ray(RaySweep::Grazing, SweepTarget::Centre),
    };
    let tag = |at| SweepTag { sweep, at };
    let graze = |b: f64| ray(c - u * (3.0 * r) + w * b, u);
    let b_tan = match (sw.kind, &m.implicit) {
        (RaySweep::Grazing, Some(imp)) if !matches!(imp, Implicit::Sphere { .. }) => grazing_bound(imp, r, &graze),
        _ => Some(r),
    };
    let mut out = vec![];
    for k in sw.exponents[0]..=sw.exponents[1] {
        let rk = match sw.kind {
            RaySweep::Distance => {
                let o = c + u * (r * 10f64.powi(k));
                let aim = match sw.target {
                    SweepTarget::Edge => c + w * (r * (1.0 - 1e-3)),
                    SweepTarget::Centre => c,
                };
                ray(o, (aim - o).normalize())
            }
            RaySweep::Grazing => match b_tan {
                Some(b) => graze(b * (1.0 - 10f64.powi(-k))),
                None => continue,
            },
        };
        out.push((rk, tag(SweepAt::K(k as f64))));
    }
    if let (RaySweep::Grazing, Some(b)) = (sw.kind, b_tan) {
        for (at, b) in [(SweepAt::Tangent, b), (SweepAt::Outside, b * (1.0 + 1e-12))] {
            out.push((graze(b), tag(at)));
        }
    }
    out
}

/// The largest impact parameter b in (0, R] at which the line `graze(b)` meets the surface
/// (by its certified root count), to the last bit; None when no line of the family meets it.
fn grazing_bound(imp: &Implicit, r: f64, graze: &dyn Fn(f64) -> Ray) -> Option<f64> {
    let hits = |b: f64| -> bool {
        match crate::intersect::reference_roots(imp, &graze(b)) {
            Ok(Some(t)) => !t.is_empty(),
            // Not polynomial: a sign change of F within the bounding sphere's chord.
            Ok(None) => !crate::intersect::dense_scan(imp, &graze(b), 6.0 * r, 4096).is_empty(),
            Err(_) => false,
        }
    };
    // A hitting b below R, from the top down (a torus line through the centre may miss).
    let mut lo = (1..=64).map(|j| r * (1.0 - j as f64 / 64.0)).find(|b| hits(*b))?;
    let mut hi = r;
    if hits(hi) {
        return Some(hi);
    }
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return Some(lo);
        }
        if hits(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

/// The ray from c + B·from at c + B·to, its direction normalised in unit coordinates
/// (normalising (to − from)·B itself overflows |·|² for B > 1e154).
fn aimed(c: Vector3<f64>, b: f64, from: Vector3<f64>, to: Vector3<f64>) -> Ray {
    ray(c + from * b, (to - from).normalize())
}

/// The fixed rays of a surface of a `vary` sweep, tagged. Generic kinds use the bounding
/// sphere (c, B): `centre` from c + 3B·u at c, `offset` from c + 3B·u at c + B/2·w;
/// `aspect` adds `face`, from 3B above the equator plane at c. `thin` (torus about z, major
/// R, minor r): `hole` along x through the centre (four hits), `axis` down the z axis
/// (none), `tube` parallel to z through the tube centre x = R (hits at z = ±r) and `graze`
/// parallel to z at x = R + r(1 − 10⁻³) (two hits 0.09r apart). `scale-up`/`scale-down`
/// add `stretched`: the `centre` ray with direction −3B·u, not of unit length.
pub fn vary_rays(m: &Model, v: &Vary) -> Vec<(Ray, SweepTag)> {
    let (c, b) = (Vector3::from(m.bound.0), m.bound.1);
    let (u, w) = frame();
    let mut out: Vec<(VaryRay, Ray)> = vec![];
    if v.kind == VaryKind::Thin {
        if let Some(Implicit::Torus { major, minor }) = &m.implicit {
            let (rr, r) = (*major, *minor);
            let down = Vector3::new(0.0, 0.0, -1.0);
            let at = |x: f64| ray(Vector3::new(x, 0.0, 3.0 * b), down);
            out.push((VaryRay::Hole, ray(Vector3::new(-3.0 * b, 0.0, 0.0), Vector3::x())));
            out.push((VaryRay::Axis, at(0.0)));
            out.push((VaryRay::Tube, at(rr)));
            out.push((VaryRay::Graze, at(rr + r * (1.0 - 1e-3))));
        }
    } else {
        let zero = Vector3::zeros();
        out.push((VaryRay::Centre, aimed(c, b, u * 3.0, zero)));
        out.push((VaryRay::Offset, aimed(c, b, u * 3.0, w * 0.5)));
        if v.kind == VaryKind::Aspect {
            let f = Vector3::new(0.2, 0.1, 1.0).normalize();
            out.push((VaryRay::Face, aimed(c, b, f * 3.0, zero)));
        }
        if matches!(v.kind, VaryKind::ScaleUp | VaryKind::ScaleDown) {
            // |v| = 3B: |v|² leaves the f64 range from B ≈ 1e±154 (t stays ≈ 1).
            out.push((VaryRay::Stretched, ray(c + u * (3.0 * b), u * (-3.0 * b))));
        }
    }
    out.into_iter()
        .map(|(r, rk)| {
            let tag = SweepTag { sweep: Sweep::Vary(v.kind, r), at: SweepAt::K(v.k) };
            (rk, tag)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vary_rays_stay_valid_at_1e300() {
        let text = "name='v'\n[[surface]]\nname='s'\nkind='sphere'\nradius=1.0\nvary={kind='scale-up', exponents=[300, 300]}\n";
        let case = crate::spec::parse(text, std::path::Path::new("v.toml")).unwrap();
        let s = &case.surfaces[0];
        let rays = vary_rays(&s.model, s.vary.as_ref().unwrap());
        assert_eq!(rays.len(), 3);
        for (r, tag) in rays {
            let ok = Ray::new(r.origin, r.dir, r.t_min, r.t_max);
            assert!(ok.is_ok(), "{tag}: {ok:?}");
            if tag.sweep != Sweep::Vary(VaryKind::ScaleUp, VaryRay::Stretched) {
                assert!((r.dir.norm() - 1.0).abs() < 1e-15, "{tag}");
            }
        }
    }
}
