//! Property tests at the extremes (issue: numerical stability), in the style of pbrt-v4's
//! shape tests: radii, distances and offsets drawn log-uniformly, 10^U(−8, 8).
//! Set SURFBENCH_PROPTEST_SEED to vary the seed, PROPTEST_CASES to change the count.
//!
//! A sphere whose centre is more than ~1e15 radii from the origin cannot be represented
//! relative to its own size (its radius is below one ulp of its centre), so the centre
//! offset is drawn relative to the radius, |c| = R·10^U(−8, 6).

use crate::common;
use nalgebra::Vector3;
use proptest::prelude::*;
use proptest::test_runner::Config;

fn config(cases: u32) -> Config {
    common::proptest_config(cases, 0x5eed_e7e7)
}
use surfbench::geom::affine::Affine;
use surfbench::geom::implicit::Implicit;
use surfbench::intersect::{intersect, Method, Ray, Target};
use surfbench::tolerance::{RIGID_T, SPAWN_OFFSET};

/// 10^U(a, b).
fn log_uniform(a: f64, b: f64) -> impl Strategy<Value = f64> {
    (a..b).prop_map(|e| 10f64.powf(e))
}

fn unit() -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(-1.0f64..1.0)
        .prop_filter("inside the unit ball, not tiny", |v| {
            let n = Vector3::from(*v).norm();
            n > 0.1 && n <= 1.0
        })
        .prop_map(|v| Vector3::from(v).normalize())
}

/// A point of the unit ball.
fn ball() -> impl Strategy<Value = Vector3<f64>> {
    (unit(), 0.0f64..1.0).prop_map(|(u, s)| u * s.cbrt())
}

/// A sphere (centre, R) and a ray from 10^U(0.5, 8)·R away, aimed within `aim`·R of the centre.
fn sphere_and_ray(aim: f64) -> impl Strategy<Value = (Vector3<f64>, f64, Ray)> {
    (log_uniform(-8.0, 8.0), log_uniform(-8.0, 6.0), unit(), log_uniform(0.5, 8.0), unit(), ball()).prop_map(
        move |(r, coff, cu, dist, ou, b)| {
            let c = cu * (r * coff);
            let o = c + ou * (r * dist);
            let target = c + b * (aim * r);
            let ray = Ray { origin: o, dir: (target - o).normalize(), t_min: 0.0, t_max: f64::INFINITY };
            (c, r, ray)
        },
    )
}

/// The sphere methods the properties hold for over the whole range: the geometric form
/// (f64) and the stable quadratic in double-double.
fn sphere_methods() -> Vec<Method> {
    ["sphere-geometric", "sphere-stable@dd"].iter().map(|n| Method::parse(n).expect("a registered method")).collect()
}

/// The quadratic in f64 coefficients (exactly composed, rounded once): its discriminant
/// b² − 4ac cancels to a relative error ~ε(d/R)² at distance d, so it misses interior-aimed
/// rays beyond d ≈ 1e7·R and its t moves by far more than RIGID_T beyond d ≈ 10·R (see
/// `quadratic_form_is_not_rigid_motion_invariant_far_away`). Properties use it up to here.
const QUADRATIC_MAX_DISTANCE: f64 = 1e6;

fn hits(s: &Implicit, ray: &Ray, m: &Method, scale: f64) -> Vec<surfbench::intersect::Hit> {
    let t = Target { implicit: Some(s), parametric: None, scale, poly: None };
    intersect(t, ray, m).expect("the method applies")
}

proptest! {
    #![proptest_config(config(256))]

    /// Rays aimed at the interior of a closed surface always hit it (sphere).
    #[test]
    fn interior_aimed_rays_hit_the_sphere((c, r, ray) in sphere_and_ray(0.9)) {
        let s = Implicit::Sphere { center: c.into(), r };
        let mut methods = sphere_methods();
        if (ray.origin - c).norm() <= QUADRATIC_MAX_DISTANCE * r {
            methods.push(Method::parse("implicit/quadratic-stable").unwrap());
        }
        for m in methods {
            let h = hits(&s, &ray, &m, r);
            prop_assert!(!h.is_empty(), "{} missed: R = {r:e}, c = {c:?}, ray = {ray:?}", m.name());
        }
    }

    /// A ray spawned from a hit point, offset along the outward normal by the error bound,
    /// and leaving into the outer hemisphere, does not hit the same (convex) sphere again.
    #[test]
    fn spawned_rays_do_not_self_hit((c, r, ray) in sphere_and_ray(0.9), d in unit()) {
        let s = Implicit::Sphere { center: c.into(), r };
        let geometric = Method::parse("sphere-geometric").unwrap();
        let first = hits(&s, &ray, &geometric, r);
        prop_assume!(!first.is_empty());
        let p = first[0].point;
        // Reproject onto the sphere, then offset by the documented bound.
        let n = (p - c).normalize();
        let q = c + n * r;
        let delta = SPAWN_OFFSET.value * f64::EPSILON * (c.norm() + r);
        let origin = q + n * (2.0 * delta);
        let dir = if d.dot(&n) > 0.0 { d } else { -d };
        prop_assume!(dir.dot(&n) > 1e-9);
        let spawned = Ray { origin, dir, t_min: 0.0, t_max: f64::INFINITY };
        // The spawned origin is on the surface, d ≈ 0: the quadratic form applies too.
        let mut methods = sphere_methods();
        methods.push(Method::parse("implicit/quadratic-stable").unwrap());
        for m in methods {
            let again = hits(&s, &spawned, &m, r);
            prop_assert!(again.is_empty(), "{} self-hit at t = {:?}: R = {r:e}, c = {c:?}, origin = {origin:?}, dir = {dir:?}", m.name(), again.iter().map(|h| h.t).collect::<Vec<_>>());
        }
    }

    /// The nearest hit is invariant under a rigid motion of the whole scene, within RIGID_T.
    #[test]
    fn nearest_hit_is_invariant_under_rigid_motion(
        (c, r, ray) in sphere_and_ray(0.5),
        axis in unit(), angle in -3.0f64..3.0, tu in unit(), tmag in log_uniform(-8.0, 6.0),
    ) {
        let shift = tu * (r * tmag);
        let map = Affine::rotate(axis.into(), angle).unwrap().then(&Affine::translate(shift.into()).unwrap()).unwrap();
        let c2 = map.point(&c);
        let ray2 = Ray { origin: map.point(&ray.origin), dir: map.tangent(&ray.dir), ..ray };
        let s1 = Implicit::Sphere { center: c.into(), r };
        let s2 = Implicit::Sphere { center: c2.into(), r };
        for m in sphere_methods() {
            let (h1, h2) = (hits(&s1, &ray, &m, r), hits(&s2, &ray2, &m, r));
            prop_assert!(!h1.is_empty() && !h2.is_empty(), "{}: a hit vanished", m.name());
            let (t1, t2) = (h1[0].t, h2[0].t);
            let size = ray.origin.norm() + c.norm() + ray2.origin.norm() + c2.norm() + shift.norm() + r;
            let bound = RIGID_T.value * f64::EPSILON * (size + t1.abs());
            prop_assert!((t1 - t2).abs() <= bound, "{}: t = {t1:e} vs {t2:e}, |Δ| = {:e} > {bound:e}", m.name(), (t1 - t2).abs());
        }
    }
}

proptest! {
    #![proptest_config(config(64))]

    /// Rays aimed inside the tube of a ring torus always hit it (origin-shifted quartic).
    #[test]
    fn interior_aimed_rays_hit_the_torus(
        big in log_uniform(-8.0, 8.0), frac in 0.1f64..0.9, phi in 0.0f64..std::f64::consts::TAU,
        b in ball(), ou in unit(), dist in log_uniform(0.5, 6.0),
    ) {
        let minor = big * frac;
        let s = Implicit::Torus { major: big, minor };
        let tube = Vector3::new(big * phi.cos(), big * phi.sin(), 0.0);
        let target = tube + b * (0.9 * minor);
        let o = ou * ((big + minor) * dist);
        let ray = Ray { origin: o, dir: (target - o).normalize(), t_min: 0.0, t_max: f64::INFINITY };
        // The unshifted quartic's coefficients grow like d⁴ and cancel: it misses rays from
        // beyond ~10³ bounding radii (seen at 4e3 with r/R = 0.1); the origin shift removes
        // the distance. The unshifted form is held to the property up to 10 radii only.
        let mut names = vec!["torus-shifted/quartic-odm"];
        if dist <= 10.0 {
            names.push("implicit/quartic-odm");
        }
        for name in names {
            let m = Method::parse(name).unwrap();
            let h = hits(&s, &ray, &m, minor);
            prop_assert!(!h.is_empty(), "{name} missed: R = {big:e}, r = {minor:e}, ray = {ray:?}");
        }
    }
}

/// The recorded limit of the quadratic form (an expected failure: if it starts passing, this
/// test says so): far from the sphere, moving the scene rigidly moves its t by far more than
/// RIGID_T, while the geometric form stays within it.
#[test]
fn quadratic_form_is_not_rigid_motion_invariant_far_away() {
    let (c, r) = (Vector3::new(0.3, -0.2, 0.1), 1.0);
    let o = c + Vector3::new(1.0, 0.3, 0.2).normalize() * 1e6;
    let aim = c + Vector3::new(0.0, 0.3, -0.1);
    let ray = Ray { origin: o, dir: (aim - o).normalize(), t_min: 0.0, t_max: f64::INFINITY };
    let map = Affine::rotate([0.2, 1.0, -0.4], 0.7).unwrap().then(&Affine::translate([12.5, -3.25, 7.0]).unwrap()).unwrap();
    let c2 = map.point(&c);
    let ray2 = Ray { origin: map.point(&ray.origin), dir: map.tangent(&ray.dir), ..ray };
    let (s1, s2) = (Implicit::Sphere { center: c.into(), r }, Implicit::Sphere { center: c2.into(), r });
    let size = ray.origin.norm() + c.norm() + ray2.origin.norm() + c2.norm() + 12.5f64.hypot(7.0) + 3.25 + r;
    let delta = |name: &str| {
        let m = Method::parse(name).unwrap();
        let (t1, t2) = (hits(&s1, &ray, &m, r)[0].t, hits(&s2, &ray2, &m, r)[0].t);
        ((t1 - t2).abs(), RIGID_T.value * f64::EPSILON * (size + t1.abs()))
    };
    let (dq, bound) = delta("implicit/quadratic-stable");
    assert!(dq > bound, "the quadratic form now meets the rigid-motion bound: |Δt| = {dq:e} ≤ {bound:e}");
    let (dg, bound) = delta("sphere-geometric");
    assert!(dg <= bound, "geometric: |Δt| = {dg:e} > {bound:e}");
}
