use super::*;
use crate::solver::by_name;

fn ray(o: [f64; 3], d: [f64; 3]) -> Ray {
    Ray::new(Vector3::from(o), Vector3::from(d), 0.0, f64::INFINITY).unwrap()
}

fn ts(h: &[Hit]) -> Vec<f64> {
    h.iter().map(|x| x.t).collect()
}

#[test]
fn sphere_hits_in_closed_form() {
    // Unit sphere, ray from (−5, 0, 0.6) along +x: t = 5 ∓ 0.8 (both hits in the
    // rational patch's domain [−2, 2]², which covers z > −0.6).
    let s = Implicit::Sphere { center: [0.0; 3], r: 1.0 };
    let p = Parametric::RationalSphere { r: 1.0 };
    let r = ray([-5.0, 0.0, 0.6], [1.0, 0.0, 0.0]);
    let tgt = Target { implicit: Some(&s), parametric: Some(&p), scale: 1.0, poly: None };
    for m in [
        "implicit/quadratic-stable",
        "implicit-f64/quadratic-naive",
        "sphere-geometric",
        "implicit/companion-eigen",
        "parametric-newton",
        "parametric-subdivision",
    ] {
        let h = intersect(tgt, &r, &Method::parse(m).unwrap()).unwrap();
        let t = ts(&h);
        assert_eq!(t.len(), 2, "{m}: {t:?}");
        assert!((t[0] - 4.2).abs() < 1e-12 && (t[1] - 5.8).abs() < 1e-12, "{m}: {t:?}");
        // The normal at the first hit points along the surface normal (up to sign).
        let n = h[0].normal.normalize();
        assert!(crate::geom::normal::line_angle(&n, &h[0].point) < 1e-9, "{m}");
    }
    assert_eq!(reference_roots(&s, &r).unwrap().unwrap().len(), 2);
}

#[test]
fn ellipsoid_direct_and_deformed_agree_with_closed_form() {
    // x²/4 + y² + z² = 1, ray along x from (−5, 0.5, 0): x = ±2√(0.75).
    let m = crate::geom::affine::Affine::scale([2.0, 1.0, 1.0]).unwrap();
    let e = Implicit::Deformed { base: Box::new(Implicit::Sphere { center: [0.0; 3], r: 1.0 }), map: m.clone() };
    let ep = Parametric::Deformed { base: Box::new(Parametric::RationalSphere { r: 1.0 }), map: m };
    let r = ray([-5.0, 0.5, 0.0], [1.0, 0.0, 0.0]);
    let x = 2.0 * 0.75f64.sqrt();
    let tgt = Target { implicit: Some(&e), parametric: Some(&ep), scale: 1.0, poly: None };
    for name in
        ["implicit/quadratic-stable", "deformed:sphere-geometric", "deformed:implicit/quadratic-stable", "deformed:parametric-newton"]
    {
        let t = ts(&intersect(tgt, &r, &Method::parse(name).unwrap()).unwrap());
        assert!((t[0] - (5.0 - x)).abs() < 1e-12 && (t[1] - (5.0 + x)).abs() < 1e-12, "{name}: {t:?}");
    }
}

#[test]
fn torus_hits_match_the_certified_reference() {
    let t = Implicit::Torus { major: 1.0, minor: 0.25 };
    let tp = Parametric::Torus { major: 1.0, minor: 0.25 };
    let tgt = Target { implicit: Some(&t), parametric: Some(&tp), scale: 0.25, poly: None };
    let r = ray([-3.0, 0.1, 0.05], [1.0, 0.0, 0.0]);
    let reference = reference_roots(&t, &r).unwrap().unwrap();
    assert_eq!(reference.len(), 4);
    for m in ["implicit/quartic-odm", "torus-shifted/quartic-odm", "implicit-f64/sturm-bisect", "implicit/aberth", "parametric-subdivision"]
    {
        let got = ts(&intersect(tgt, &r, &Method::parse(m).unwrap()).unwrap());
        assert_eq!(got.len(), 4, "{m}: {got:?}");
        for (g, r) in got.iter().zip(&reference) {
            assert!((g - r).abs() <= 1e-9 * r.abs(), "{m}: {got:?} vs {reference:?}");
        }
    }
    // A ray through the hole along the axis misses.
    let down = ray([0.0, 0.0, 3.0], [0.0, 0.0, -1.0]);
    assert!(intersect(tgt, &down, &Method::parse("implicit/quartic-odm").unwrap()).unwrap().is_empty());
    assert!(reference_roots(&t, &down).unwrap().unwrap().is_empty());
}

#[test]
fn blend_sphere_trace_finds_the_nearest_hit() {
    // With a tiny blend radius the blend is the union of the spheres, offset by at most k·ln 2.
    let k = 1e-3;
    let b = Implicit::Blend(crate::geom::procedural::Blend::two_spheres([-0.6, 0.0, 0.0], 0.7, [0.6, 0.1, 0.0], 0.5, k));
    let tgt = Target { implicit: Some(&b), parametric: None, scale: 0.5, poly: None };
    let r = ray([-3.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    let h = intersect(tgt, &r, &Method::SphereTrace).unwrap();
    assert_eq!(h.len(), 1);
    // Sphere 1 is hit at x = −1.3, t = 1.7.
    assert!((h[0].t - 1.7).abs() <= k * 2f64.ln() + 1e-9, "{:?}", h[0]);
    assert!(b.value(&h[0].point).abs() < 1e-10);
}

#[test]
fn methods_refuse_surfaces_they_do_not_apply_to() {
    let t = Implicit::Torus { major: 1.0, minor: 0.25 };
    let tgt = Target { implicit: Some(&t), parametric: None, scale: 1.0, poly: None };
    let r = ray([-3.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    assert!(matches!(intersect(tgt, &r, &Method::SphereGeometric), Err(IntersectError::NotApplicable { .. })));
    assert!(matches!(intersect(tgt, &r, &Method::ParametricNewton), Err(IntersectError::NotApplicable { .. })));
    assert!(matches!(
        intersect(tgt, &r, &Method::Implicit(by_name("quadratic-stable").unwrap())),
        Err(IntersectError::Solve(SolveError::Degree { degree: 4, .. }))
    ));
    assert_eq!(Ray::new(Vector3::zeros(), Vector3::zeros(), 0.0, 1.0), Err(RayError::ZeroDirection));
    assert!(matches!(Ray::new(Vector3::zeros(), Vector3::x(), 2.0, 1.0), Err(RayError::Range(..))));
    for name in ["implicit/quartic-odm", "deformed:torus-shifted/aberth", "sphere-trace", "parametric-subdivision"] {
        assert_eq!(Method::parse(name).unwrap().name(), name);
    }
    assert!(Method::parse("implicit/nope").is_none());
}

#[test]
fn torus_shift_handles_unnormalised_directions() {
    // t scales as 1/|v|: the shift −(o·v)/|v|² must use the squared norm.
    let s = Implicit::Torus { major: 1.0, minor: 0.25 };
    let tgt = Target { implicit: Some(&s), parametric: None, scale: 0.25, poly: None };
    let m = Method::TorusShifted(by_name("quartic-odm").unwrap());
    let o = [-3.0, 0.2, 0.1];
    let unit = ts(&intersect(tgt, &ray(o, [1.0, 0.0, 0.0]), &m).unwrap());
    assert_eq!(unit.len(), 4);
    for k in [0.25, 3.0, 1e3] {
        let scaled = ts(&intersect(tgt, &ray(o, [k, 0.0, 0.0]), &m).unwrap());
        assert_eq!(scaled.len(), 4, "k = {k}");
        for (a, b) in unit.iter().zip(&scaled) {
            assert!((a / k - b).abs() <= 1e-12 * a.abs() / k, "k = {k}: {a} vs {b}");
        }
    }
}

#[test]
fn sphere_trace_gives_up_inside_and_far_away() {
    let b = Implicit::Blend(crate::geom::procedural::Blend::two_spheres([-0.6, 0.0, 0.0], 0.7, [0.6, 0.1, 0.0], 0.5, 1e-3));
    let tgt = Target { implicit: Some(&b), parametric: None, scale: 0.5, poly: None };
    // Started inside (F < 0): sphere tracing works from outside only.
    assert!(intersect(tgt, &ray([-0.6, 0.0, 0.0], [1.0, 0.0, 0.0]), &Method::SphereTrace).unwrap().is_empty());
    // Started beyond F > 1e6·scale, it gives up (documented), even aimed at the blend.
    assert!(intersect(tgt, &ray([-1e7, 0.0, 0.0], [1.0, 0.0, 0.0]), &Method::SphereTrace).unwrap().is_empty());
    // Aimed away, no hit within the step budget.
    assert!(intersect(tgt, &ray([-3.0, 0.0, 0.0], [-1.0, 0.0, 0.0]), &Method::SphereTrace).unwrap().is_empty());
    // A hit beyond t_max is not reported.
    let mut r = ray([-3.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    r.t_max = 1.0;
    assert!(intersect(tgt, &r, &Method::SphereTrace).unwrap().is_empty());
}

#[test]
fn torus_shift_keeps_far_rays_accurate() {
    // From 1e5 radii the unshifted quartic has lost every digit; moving the origin to the
    // closest approach −(o·v)/|v|² (and not, say, to the mirror point) restores them.
    let s = Implicit::Torus { major: 1.0, minor: 0.25 };
    let tgt = Target { implicit: Some(&s), parametric: None, scale: 0.25, poly: None };
    let m = Method::TorusShifted(by_name("quartic-odm").unwrap());
    let aim = Vector3::new(1.0, 0.05, 0.1);
    let o = Vector3::new(-3.0e4, 8.0e4, 5.0e4);
    let r = Ray { origin: o, dir: (aim - o).normalize(), t_min: 0.0, t_max: f64::INFINITY };
    let want = reference_roots(&s, &r).unwrap().unwrap();
    let got = ts(&intersect(tgt, &r, &m).unwrap());
    assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).abs() <= 1e-12 * w.abs(), "{got:?} vs {want:?}");
    }
}

#[test]
fn hearn_baker_from_1e308_sees_misses_and_hits_beside_the_centre() {
    // P − C ≈ 1e308 while r and the miss distance are ~1: scaled once by |P − C| their
    // squares underflow to a false tangent (two spurious hits at 1e308, found by the
    // edge-value corpus). The second scaling keeps them.
    let (c, o) = (Vector3::zeros(), [1e308, 0.0, 5.0]);
    assert_eq!(sphere_geometric(&c, 1.0, &ray(o, [-1.0, 0.0, 0.0])), Vec::<f64>::new());
    let hits = sphere_geometric(&c, 1.0, &ray([1e308, 0.0, 0.5], [-1.0, 0.0, 0.0]));
    assert_eq!(hits, vec![1e308, 1e308], "1e308 ∓ √0.75 round to 1e308");
    // And a tangent ray just outside, at 1 + 2⁻⁵⁰, misses.
    let z = 1.0 + 2f64.powi(-50);
    assert_eq!(sphere_geometric(&c, 1.0, &ray([1e300, 0.0, z], [-1.0, 0.0, 0.0])), Vec::<f64>::new());
}

#[test]
fn a_cached_polynomial_gives_the_same_hits_bit_for_bit() {
    // implicit-f64 with F's polynomial built once (Target::with_poly) against building it per ray.
    let s = Implicit::Torus { major: 1.0, minor: 0.25 };
    let poly = s.poly();
    let plain = Target { implicit: Some(&s), parametric: None, scale: 1.0, poly: None };
    let cached = plain.with_poly(poly.as_ref());
    let m = Method::parse("implicit-f64/quartic-odm").unwrap();
    let mut hits = 0;
    for k in 0..200 {
        let a = k as f64 * 0.031;
        let r = ray([-3.0, a.sin() * 0.9, a.cos() * 0.2], [1.0, 0.01 * a, -0.02]);
        let (x, y) = (intersect(plain, &r, &m).unwrap(), intersect(cached, &r, &m).unwrap());
        assert_eq!(x.iter().map(|h| h.t.to_bits()).collect::<Vec<_>>(), y.iter().map(|h| h.t.to_bits()).collect::<Vec<_>>());
        hits += x.len();
    }
    assert!(hits > 100, "{hits}");
}

#[test]
fn aberth_keeps_a_grazing_rays_two_close_hits_on_a_thin_tube() {
    // The thin-torus sweep's grazing ray at r = R·10^-5.75: two real hits 1.6e-7 apart,
    // inside the polynomial's double-root floor. Aberth converged to a conjugate pair with
    // im ~1e-7 there and the ray lost both hits; such a pair is now two real roots.
    let hx = |s: &str| crate::numeric::hexfloat::parse_hex(s).unwrap();
    let s = Implicit::Torus { major: 1.0, minor: 10f64.powf(-5.75) };
    let r = Ray::new(
        Vector3::new(hx("0x1.00001dce03a66p+0"), 0.0, hx("0x1.80002cc07a554p+1")),
        Vector3::new(0.0, 0.0, -1.0),
        0.0,
        f64::INFINITY,
    )
    .unwrap();
    let want = reference_roots(&s, &r).unwrap().unwrap();
    assert_eq!(want.len(), 2, "{want:?}");
    let tgt = Target { implicit: Some(&s), parametric: None, scale: 1.0, poly: None };
    let got = intersect(tgt, &r, &Method::parse("implicit/aberth").unwrap()).unwrap();
    assert_eq!(got.len(), 2, "{:?} vs {want:?}", ts(&got));
    for (g, w) in ts(&got).iter().zip(&want) {
        assert!((g - w).abs() <= 1e-6 * w, "{g} vs {w}");
    }
}

/// Found by `surfbench hunt`: a ray from the unit sphere (rounded), |v| = 2^-21, that misses
/// it by a hair. The discriminant rounds to 0; Vieta's c/q then put the second hit where c's
/// rounding noise over a tiny q said, 3·10^-14 off the sphere (beyond the backward error of
/// 64ε that the ray checks allow). Now both hits are the closest approach, on the surface.
#[test]
fn sphere_geometric_keeps_a_grazing_ray_from_the_surface_on_the_surface() {
    let h = |s: &str| crate::numeric::hexfloat::parse_hex(s).unwrap();
    let r = Ray {
        origin: Vector3::new(h("0x1.c8afa078418bcp-1"), h("0x1.3a906c9772a8bp-2"), h("0x1.53abf0e62f988p-2")),
        dir: Vector3::new(h("0x1.8cca7bc9529f1p-23"), h("-0x1.20d2f586c9d8p-23"), h("-0x1.8fbeb8452a488p-22")),
        t_min: 0.0,
        t_max: f64::INFINITY,
    };
    let hits = sphere_geometric(&Vector3::zeros(), 1.0, &r);
    assert!(!hits.is_empty());
    for t in hits {
        let p = r.at(t);
        let off = (p.norm_squared() - 1.0).abs() / 2.0;
        let allowed = 64.0 * f64::EPSILON * (r.origin.norm() + t.abs() * r.dir.norm() + 1.0);
        assert!(off <= allowed, "hit t = {t} is {off:e} off the sphere (allowed {allowed:e})");
    }
}
