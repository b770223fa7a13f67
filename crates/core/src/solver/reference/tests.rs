//! The filtered reference against the exact path, bit for bit (t and multiplicity), and the
//! fast exact composition against the rational one (the same F(L(t)) = P/K).

use super::*;
use crate::geom::affine::Affine;
use crate::geom::implicit::Implicit;
use crate::numeric::exact::from_rational;
use nalgebra::Matrix4;
use num_rational::BigRational;
use rand::{Rng, SeedableRng};

/// What one comparison saw.
#[derive(Default, Debug)]
struct Tally {
    inputs: usize,
    decided: usize,
    why: std::collections::BTreeMap<(String, Undecided), usize>,
}

/// Compare the filter with the exact path on p over the range; count what it decided.
fn compare(p: &IPoly, t_min: f64, t_max: f64, tally: &mut Tally, what: &str) {
    tally.inputs += 1;
    let exact = certified::real_roots_int(p, t_min, t_max);
    let d = decide(p, t_min, t_max);
    if let Err(w) = d {
        *tally.why.entry((what.to_string(), w)).or_default() += 1;
    }
    if let Ok(f) = d {
        tally.decided += 1;
        let e = exact.expect("the filter decided where the exact path fails");
        let bits = |r: &[CertifiedRoot]| r.iter().map(|x| (x.t.to_bits(), x.multiplicity)).collect::<Vec<_>>();
        assert_eq!(bits(&f), bits(&e), "{what}: filtered {f:?} against exact {e:?} on {p:?} over [{t_min}, {t_max}]");
    }
}

fn surfaces() -> Vec<(&'static str, Implicit)> {
    let shear = Matrix4::new(1.0, 0.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 0.0, 0.7, 0.0, 0.2, 0.0, -0.1, 1.0);
    let q = Matrix4::from_diagonal(&nalgebra::Vector4::new(1.0 / 2.25, 1.0, 1.0 / 0.49, -1.0));
    vec![
        ("sphere", Implicit::Sphere { center: [0.1, -0.2, 0.3], r: 1.0 }),
        ("torus", Implicit::Torus { major: 1.0, minor: 0.3 }),
        ("ellipsoid", Implicit::Quadric { q }),
        ("cylinder", Implicit::Cylinder { r: 0.5 }),
        ("cone", Implicit::Cone { k: 0.75 }),
        ("cubic", Implicit::CubicXyz),
        ("heart", Implicit::Heart),
        (
            "torus-sheared",
            Implicit::Deformed { base: Box::new(Implicit::Torus { major: 1.0, minor: 0.4 }), map: Affine::new(shear).unwrap() },
        ),
    ]
}

fn rng() -> rand_chacha::ChaCha8Rng {
    rand_chacha::ChaCha8Rng::seed_from_u64(30)
}

fn v3(r: &mut impl Rng, s: f64) -> [f64; 3] {
    [s * r.gen_range(-1.0..1.0), s * r.gen_range(-1.0..1.0), s * r.gen_range(-1.0..1.0)]
}

#[test]
fn the_fast_exact_composition_is_the_rational_one() {
    let mut r = rng();
    for (name, s) in surfaces() {
        for _ in 0..300 {
            let (o, d) = (v3(&mut r, 3.0), v3(&mut r, 1.0));
            let (p1, k1) = s.line_poly_int(o, d).unwrap();
            let (p2, k2) = s.line_poly_int_rational(o, d).unwrap();
            assert_eq!(p1.len(), p2.len(), "{name}");
            for (a, b) in p1.iter().zip(&p2) {
                let (x, y) = (BigRational::from_integer(a.clone()) / &k1, BigRational::from_integer(b.clone()) / &k2);
                assert_eq!(x, y, "{name}: {o:?} {d:?}");
            }
        }
    }
}

#[test]
fn the_filter_gives_the_exact_answer_bit_for_bit_on_rays_of_every_class_and_scale() {
    let mut r = rng();
    let mut random = Tally::default();
    let mut hard = Tally::default();
    for (name, s) in surfaces() {
        // Random rays, the whole line and the ray's own half-line.
        for _ in 0..4000 {
            let (o, d) = (v3(&mut r, 3.0), v3(&mut r, 1.0));
            let p = s.line_poly_int(o, d).unwrap().0;
            compare(&p, 0.0, f64::INFINITY, &mut random, name);
            compare(&p, f64::NEG_INFINITY, f64::INFINITY, &mut random, name);
        }
        // Inside rays, rays from points on the surface (t = 0 a root, up to rounding), tangent
        // rays of the sphere and the torus, short ranges that cut a hit.
        for _ in 0..1500 {
            let d = v3(&mut r, 1.0);
            let o = v3(&mut r, 0.05);
            compare(&s.line_poly_int(o, d).unwrap().0, 0.0, f64::INFINITY, &mut hard, name);
            let on = match &s {
                Implicit::Sphere { center: c, r: rr } => {
                    let u = v3(&mut r, 1.0);
                    let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
                    [c[0] + rr * u[0] / n, c[1] + rr * u[1] / n, c[2] + rr * u[2] / n]
                }
                _ => [1.3, 0.0, 0.0],
            };
            let p = s.line_poly_int(on, d).unwrap().0;
            compare(&p, 0.0, f64::INFINITY, &mut hard, name);
            let (lo, hi): (f64, f64) = (r.gen_range(-2.0..2.0), r.gen_range(-2.0..4.0));
            compare(&p, lo.min(hi), lo.max(hi), &mut hard, name);
        }
        for k in 0..200 {
            let z = [0.0, 0.3, 1.0, 0.7][k % 4] + (k as f64) * 1e-17;
            let p = s.line_poly_int([-3.0, 0.0, z], [1.0, 0.0, 0.0]).unwrap().0;
            compare(&p, 0.0, f64::INFINITY, &mut hard, name);
            let y = 1.0 + (k as f64 - 100.0) * f64::EPSILON;
            let p = s.line_poly_int([-3.0, y - 0.2, 0.3], [1.0, 0.0, 0.0]).unwrap().0;
            compare(&p, f64::NEG_INFINITY, f64::INFINITY, &mut hard, name);
        }
    }
    // Scale: a sphere and a torus of size 2^±1000, their rays scaled alike.
    for e in [-1000, -500, 500, 1000] {
        let k = 2f64.powi(e);
        for (name, s) in [
            ("sphere-scaled", Implicit::Sphere { center: [0.1 * k, -0.2 * k, 0.3 * k], r: k }),
            ("torus-scaled", Implicit::Torus { major: k, minor: 0.3 * k }),
        ] {
            for _ in 0..2000 {
                let (o, d) = (v3(&mut r, 3.0 * k), v3(&mut r, 1.0));
                compare(&s.line_poly_int(o, d).unwrap().0, 0.0, f64::INFINITY, &mut random, name);
            }
        }
    }
    eprintln!("random rays: {random:?}; hard rays: {hard:?}");
    assert!(random.inputs + hard.inputs >= 100_000, "{random:?} {hard:?}");
    // The filter must decide almost every ordinary ray (target: 99 %); degree 6 (the heart)
    // always goes to the exact path.
    let heart = 8000.0;
    assert!(random.decided as f64 >= 0.99 * (random.inputs as f64 - heart), "{random:?}");
}

#[test]
fn the_filter_gives_the_exact_answer_on_the_solver_families() {
    let mut r = rng();
    let mut random = Tally::default();
    let mut hard = Tally::default();
    let big = |x: f64| BigRational::from_float(x).unwrap();
    for _ in 0..12_000 {
        // Random coefficients, degrees 2 to 4.
        let n = r.gen_range(2..=4);
        let c: Vec<BigRational> = (0..=n).map(|_| big(r.gen_range(-1.0..1.0))).collect();
        compare(&from_rational(&c), f64::NEG_INFINITY, f64::INFINITY, &mut random, "random-coeffs");
        // Products of chosen roots: clusters 2^-k apart, repeated roots, wide ranges.
        let (x, k) = (r.gen_range(-2.0..2.0), r.gen_range(1..60));
        let w = 2f64.powi(-k);
        let roots = [x, x + w, r.gen_range(-1e3..1e3), [x, x + 2.0 * w, -x, 1e-9][r.gen_range(0..4)]];
        let mut p: Vec<BigRational> = vec![big(1.0)];
        for root in roots {
            let mut q = vec![BigRational::zero(); p.len() + 1];
            for (i, a) in p.iter().enumerate() {
                q[i + 1] += a;
                q[i] -= a * big(root);
            }
            p = q;
        }
        compare(&from_rational(&p), f64::NEG_INFINITY, f64::INFINITY, &mut hard, "clustered");
        compare(&from_rational(&p[1..]), -1.0, 1.0, &mut hard, "deflated");
    }
    eprintln!("random families: {random:?}; clustered: {hard:?}");
    assert!(random.decided as f64 >= 0.99 * random.inputs as f64, "{random:?}");
}

#[test]
fn the_real_root_count_agrees_with_the_roots_it_is_built_from() {
    let i = |v: &[i64]| -> IPoly { v.iter().map(|x| BigInt::from(*x)).collect() };
    // (t−1)(t−2)(t−3)(t−4), (t²+1)(t−1)(t−2), (t²+1)(t²+2), (t−1)²(t−3)(t+5), t² − 2, t²+1.
    assert_eq!(distinct_real_roots(&i(&[24, -50, 35, -10, 1])), Some(4));
    assert_eq!(distinct_real_roots(&i(&[2, -3, 3, -3, 1])), Some(2));
    assert_eq!(distinct_real_roots(&i(&[2, 0, 3, 0, 1])), Some(0));
    assert_eq!(distinct_real_roots(&i(&[-15, 32, -18, 0, 1])), None);
    assert_eq!(distinct_real_roots(&i(&[-2, 0, 1])), Some(2));
    assert_eq!(distinct_real_roots(&i(&[1, 0, 1])), Some(0));
    // (t−1)(t−2)(t−3), (t−1)(t²+1).
    assert_eq!(distinct_real_roots(&i(&[-6, 11, -6, 1])), Some(3));
    assert_eq!(distinct_real_roots(&i(&[-1, 1, -1, 1])), Some(1));
    // The discriminant is a⁶ Π (rᵢ − rⱼ)² for roots 1, 2, 3, 4 and leading 2.
    let d = quartic_discriminant(&BigInt::from(2), &BigInt::from(-20), &BigInt::from(70), &BigInt::from(-100), &BigInt::from(48));
    assert_eq!(d, BigInt::from(64 * 144));
}
