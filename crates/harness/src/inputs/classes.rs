//! The classes of the random rays (§3; `[rays] classes`): a renderer traces primary rays
//! from outside, but also secondary rays from on and near the surface, refraction rays
//! from inside, shadow rays over a segment, directions of any length, and rays that graze
//! the surface. `random = N` draws ray i from class i mod |classes|, from the one seeded
//! stream, so the rays do not depend on how they are chunked.
//!
//! Points on the surface come from the certified roots of F(L(t)) on random lines
//! ([`crate::intersect::reference_roots`]; a sign-change scan for a non-polynomial F), or
//! from the parametric form when the lines keep missing (a thin torus).

use crate::geom::implicit::Implicit;
use crate::geom::surface::Model;
use crate::inputs::rays::random_ray;
use crate::intersect::Ray;
use crate::spec::names::RayClass;
use nalgebra::Vector3;
use rand::Rng;

/// Lines tried for a point on the surface before the parametric form is asked.
const LINE_TRIES: usize = 32;

fn unit(rng: &mut impl Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

fn ray(origin: Vector3<f64>, dir: Vector3<f64>) -> Ray {
    Ray { origin, dir, t_min: 0.0, t_max: f64::INFINITY }
}

/// The real roots of F along `ray` in its range: certified for a polynomial F, else the
/// sign changes of F at 4 096 samples over the bounding sphere, bisected.
fn line_roots(m: &Model, imp: &Implicit, r: &Ray) -> Vec<f64> {
    match crate::intersect::reference_roots(imp, r) {
        Ok(Some(t)) => t,
        Ok(None) => {
            let far = (Vector3::from(m.bound.0) - r.origin).norm() / r.dir.norm() + 2.0 * m.bound.1 / r.dir.norm();
            crate::intersect::dense_scan(imp, r, far.min(r.t_max), 4096)
        }
        Err(_) => vec![],
    }
}

/// A point on the surface (the f64 point nearest a certified root on a random line) and the
/// unit normal there; None when no line meets the surface and there is no parametric form.
pub fn surface_point(m: &Model, rng: &mut impl Rng) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let imp = m.implicit.as_ref()?;
    let c = Vector3::from(m.bound.0);
    let normal = |p: &Vector3<f64>| {
        let g = imp.grad_analytic(p);
        let n = g.norm();
        (n > 0.0 && n.is_finite()).then(|| g / n)
    };
    for _ in 0..LINE_TRIES {
        let (o, d) = random_ray(rng, m.bound.1);
        let l = ray(o + c, d);
        let roots = line_roots(m, imp, &l);
        if roots.is_empty() {
            continue;
        }
        let p = l.at(roots[rng.gen_range(0..roots.len())]);
        if let Some(n) = normal(&p) {
            return Some((p, n));
        }
    }
    let par = m.parametric.as_ref()?;
    let [[s0, s1], [t0, t1]] = par.domain();
    for _ in 0..LINE_TRIES {
        let p = par.point(rng.gen_range(s0..=s1), rng.gen_range(t0..=t1));
        if let Some(n) = normal(&p) {
            return Some((p, n));
        }
    }
    None
}

/// A direction in the half space of `n` (sign +1) or of −n (sign −1), at least 0.1 off
/// tangent.
fn hemisphere(rng: &mut impl Rng, n: &Vector3<f64>, sign: f64) -> Vector3<f64> {
    loop {
        let v = unit(rng);
        let c = v.dot(n) * sign;
        if c.abs() >= 0.1 {
            return if c > 0.0 { v } else { -v };
        }
    }
}

/// A unit vector ⟂ n.
fn tangent_to(rng: &mut impl Rng, n: &Vector3<f64>) -> Vector3<f64> {
    loop {
        let t = unit(rng).cross(n);
        let l = t.norm();
        if l > 0.1 {
            return t / l;
        }
    }
}

/// One step of one ulp in every coordinate, toward +n (sign +1) or −n (sign −1).
fn ulp_step(p: &Vector3<f64>, n: &Vector3<f64>, sign: f64) -> Vector3<f64> {
    p.zip_map(n, |x, ni| {
        let up = ni * sign > 0.0;
        match (ni == 0.0, up) {
            (true, _) => x,
            (false, true) => x.next_up(),
            (false, false) => x.next_down(),
        }
    })
}

/// A ray of class `class` on `m` (`range`: the case's t_min, t_max for the classes that do
/// not set their own). None when the class cannot be drawn on this surface (no point on it
/// was found): the caller draws an `outside` ray instead.
pub fn class_ray(class: RayClass, m: &Model, rng: &mut impl Rng, range: (f64, f64)) -> Option<Ray> {
    let c = Vector3::from(m.bound.0);
    let rad = m.bound.1;
    let l = m.scale;
    let ranged = |r: Ray| Ray { t_min: range.0, t_max: range.1, ..r };
    match class {
        RayClass::Outside => {
            let (o, d) = random_ray(rng, rad);
            Some(ranged(ray(o + c, d)))
        }
        RayClass::Scaled => {
            // Aimed at a point of the surface (a thin one is easily missed from outside):
            // from three bounding radii, or along an axis.
            let (p, _) = surface_point(m, rng)?;
            let o = p + unit(rng) * (3.0 * rad);
            let d = (p - o).normalize();
            let r = match rng.gen_range(0..3) {
                0 => {
                    let k = rng.gen_range(1..=30) * if rng.gen_bool(0.5) { 1 } else { -1 };
                    ray(o, d * crate::numeric::pow2(1.0, k))
                }
                1 => ray(o, d * 10f64.powf(rng.gen_range(-8.0..8.0))),
                _ => {
                    // Along an axis: the other components exact zeros of either sign.
                    let axis = rng.gen_range(0..3);
                    let sign = if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
                    let mut e = Vector3::zeros();
                    e[axis] = sign;
                    let mut dir = Vector3::from_fn(|_, _| if rng.gen_bool(0.5) { 0.0 } else { -0.0 });
                    dir[axis] = sign * 10f64.powi(rng.gen_range(-8..=8));
                    ray(p - e * (3.0 * rad), dir)
                }
            };
            Some(ranged(r))
        }
        RayClass::Inside => {
            let imp = m.implicit.as_ref()?;
            // The midpoint of a chord between two consecutive roots where F < 0.
            for _ in 0..LINE_TRIES {
                let (o, d) = random_ray(rng, rad);
                let line = ray(o + c, d);
                let t = line_roots(m, imp, &line);
                for w in t.windows(2) {
                    let p = line.at(0.5 * (w[0] + w[1]));
                    if imp.value(&p) < 0.0 {
                        return Some(ranged(ray(p, unit(rng))));
                    }
                }
            }
            // A thin surface: just inside a point on it.
            let (p, n) = surface_point(m, rng)?;
            let q = p - n * (1e-3 * l);
            (imp.value(&q) < 0.0).then(|| ranged(ray(q, unit(rng))))
        }
        RayClass::Near => {
            let (p, n) = surface_point(m, rng)?;
            let side = if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
            let o = match rng.gen_range(0..4) {
                0 => p,
                1 => ulp_step(&p, &n, side),
                _ => p + n * (side * l * 10f64.powi(-rng.gen_range(1..=15))),
            };
            // Aimed in three times in four: out of a convex surface a ray meets only its origin.
            let aim = if rng.gen_bool(0.25) { 1.0 } else { -1.0 };
            Some(ranged(ray(o, hemisphere(rng, &n, aim))))
        }
        RayClass::Segment => {
            let imp = m.implicit.as_ref()?;
            let (p, _) = surface_point(m, rng)?;
            let o = p + unit(rng) * (3.0 * rad);
            let line = ray(o, (p - o).normalize());
            let t = line_roots(m, imp, &line);
            if t.is_empty() {
                return None;
            }
            let i = rng.gen_range(0..t.len());
            let step = |rng: &mut dyn rand::RngCore| l * 10f64.powi(-rng.gen_range(3..=9));
            let t_max = match rng.gen_range(0..3) {
                0 => t[i] - step(rng),
                1 => t[i],
                _ => t[i] + step(rng),
            };
            let t_min = match (i, rng.gen_range(0..3)) {
                (0, _) | (_, 0) => l * 10f64.powi(-rng.gen_range(2..=6)),
                (_, 1) => t[i - 1],
                _ => t[i - 1] + step(rng),
            };
            Some(Ray { t_min: t_min.min(t_max), t_max, ..line })
        }
        RayClass::Tangent => {
            let (p, d) = match (&m.implicit, rng.gen_range(0..2)) {
                (Some(Implicit::Torus { major, minor }), 0) => torus_tangent(*major, *minor, rng),
                _ => {
                    let (p, n) = surface_point(m, rng)?;
                    (p, tangent_to(rng, &n))
                }
            };
            Some(ranged(ray(p - d * (3.0 * rad), d)))
        }
    }
}

/// A tangent point and direction on a torus about z: the outer equator (vertical or along
/// it), the inner equator (along it: the line then crosses the tube beyond), or the top
/// circle (along it: F(L(t)) has a quadruple root there).
fn torus_tangent(major: f64, minor: f64, rng: &mut impl Rng) -> (Vector3<f64>, Vector3<f64>) {
    let phi = rng.gen_range(0.0..std::f64::consts::TAU);
    let (s, c) = phi.sin_cos();
    let along = Vector3::new(-s, c, 0.0);
    match rng.gen_range(0..4) {
        0 => (Vector3::new((major + minor) * c, (major + minor) * s, 0.0), Vector3::z()),
        1 => (Vector3::new((major + minor) * c, (major + minor) * s, 0.0), along),
        2 => (Vector3::new((major - minor) * c, (major - minor) * s, 0.0), along),
        _ => (Vector3::new(major * c, major * s, minor), along),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn model(text: &str) -> Model {
        let case = format!("name='c'\n[[surface]]\nname='s'\n{text}\n");
        crate::spec::parse(&case, std::path::Path::new("c.toml")).unwrap().surfaces[0].model.clone()
    }

    #[test]
    fn every_class_draws_rays_of_its_kind() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        for text in ["kind='sphere'\nradius=1.0", "kind='torus'\nmajor=1.0\nminor=0.25", "kind='ellipsoid'\naxes=[2.0, 1.0, 0.5]"] {
            let m = model(text);
            let imp = m.implicit.as_ref().unwrap();
            for class in RayClass::ALL {
                for _ in 0..20 {
                    let r = class_ray(class, &m, &mut rng, (0.0, f64::INFINITY)).expect("drawn");
                    assert!(Ray::new(r.origin, r.dir, r.t_min, r.t_max).is_ok(), "{class:?}: {r:?}");
                    match class {
                        RayClass::Inside => assert!(imp.value(&r.origin) < 0.0, "{text}: {r:?}"),
                        RayClass::Near => {
                            let g = imp.grad_analytic(&r.origin).norm();
                            assert!(imp.value(&r.origin).abs() / g <= 0.2 * m.scale, "{text}: {r:?}");
                        }
                        RayClass::Segment => assert!(r.t_min > 0.0 && r.t_max.is_finite() && r.t_min <= r.t_max, "{r:?}"),
                        RayClass::Tangent => {
                            // The ray passes within rounding of the surface, and is tangent there.
                            let p = r.at(3.0 * m.bound.1);
                            let g = imp.grad_analytic(&p);
                            assert!(imp.value(&p).abs() / g.norm() < 1e-12, "{text}: {r:?}");
                            assert!(g.normalize().dot(&r.dir.normalize()).abs() < 1e-12, "{text}: {r:?}");
                        }
                        RayClass::Outside | RayClass::Scaled => assert!(
                            (r.origin - Vector3::from(m.bound.0)).norm() > m.bound.1 || r.dir.iter().filter(|x| **x == 0.0).count() == 2
                        ),
                    }
                }
            }
        }
    }

    #[test]
    fn scaled_directions_reach_every_length_and_signed_zeros() {
        let m = model("kind='sphere'\nradius=1.0");
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let (mut small, mut large, mut neg_zero) = (false, false, false);
        for _ in 0..300 {
            let r = class_ray(RayClass::Scaled, &m, &mut rng, (0.0, f64::INFINITY)).unwrap();
            let n = r.dir.norm();
            small |= n < 1e-6;
            large |= n > 1e6;
            neg_zero |= r.dir.iter().any(|x| *x == 0.0 && x.is_sign_negative());
        }
        assert!(small && large && neg_zero);
    }
}
