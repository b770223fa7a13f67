use super::*;

fn from_roots(r: &[f64]) -> Vec<f64> {
    // Expand Π (t − r_i), lowest first.
    let mut c = vec![1.0];
    for &x in r {
        let mut n = vec![0.0; c.len() + 1];
        for (i, a) in c.iter().enumerate() {
            n[i + 1] += a;
            n[i] -= a * x;
        }
        c = n;
    }
    c
}

#[test]
fn every_solver_finds_well_separated_real_roots() {
    for roots in [vec![-1.5, 2.0], vec![-2.0, 0.5, 3.0], vec![-1.7, -0.3, 0.4, 2.5], vec![-1.0, 0.25, 1.5, 2.0, 3.5]] {
        let c = from_roots(&roots);
        for s in registry().iter().filter(|s| s.name() != "roots-sturm") {
            if !s.supports(roots.len()) {
                assert!(matches!(s.solve(&c), Err(SolveError::Degree { .. })), "{}", s.name());
                continue;
            }
            let got = s.solve(&c).unwrap();
            assert_eq!(got.real.len(), roots.len(), "{} on {roots:?}: {got:?}", s.name());
            for (g, r) in got.real.iter().zip(&roots) {
                assert!((g - r).abs() < 1e-9, "{} on {roots:?}: {got:?}", s.name());
            }
        }
    }
}

/// Found by the in-run hunt: a ray from near a sphere's centre with a subnormal-range
/// origin coordinate gives x² + 2^−1021·x − 1 (coefficients spanning 2^1021). The scaling
/// centred the exponents (a, c at 2^511), b² − 4ac overflowed, the naive quadratic
/// returned −∞ and `interval` no root. Now the smallest goes to 2^−960 and the largest
/// stays at 2^(span − 960): every solver finds ±1 on the quadratic and 1 on the cubic.
#[test]
fn coefficients_spanning_more_than_2_960_are_scaled_without_overflow() {
    let tiny = 2f64.powi(-1021);
    for (c, roots) in [(vec![-1.0, tiny, 1.0], vec![-1.0, 1.0]), (vec![-1.0, tiny, tiny, 1.0], vec![1.0])] {
        // roots-crate is a peer (it returns ±0 here: its finding, not ours to repair).
        for s in registry().iter().filter(|s| !s.name().starts_with("roots-") && s.supports(c.len() - 1)) {
            let got = s.solve(&c).unwrap_or_else(|e| panic!("{} on {c:?}: {e}", s.name()));
            assert_eq!(got.real.len(), roots.len(), "{} on {c:?}: {got:?}", s.name());
            for (g, r) in got.real.iter().zip(&roots) {
                assert!((g - r).abs() < 1e-12, "{} on {c:?}: {got:?}", s.name());
            }
        }
    }
    // The scaled quartic: the smallest coefficient normal, the largest ≤ 2^(span − 960 + 1).
    let (scaled, e) = scale_for_solving(&[-1.0, tiny, 0.0, tiny, 1.0]);
    let scaled = scaled.expect("spanning 2^1021, it is scaled");
    let ex: Vec<i32> = scaled.iter().filter(|x| **x != 0.0).map(|x| crate::numeric::exponent(*x)).collect();
    assert_eq!(e, 0);
    assert!(ex.iter().min() == Some(&-960) && *ex.iter().max().unwrap() <= 1021 - 960 + 1, "{scaled:?}");
}

#[test]
fn complex_roots_are_reported_where_the_method_yields_them() {
    // t² + 1 and (t² + 1)(t − 2)(t + 3)
    let r = QuadraticStable.solve(&[1.0, 0.0, 1.0]).unwrap();
    assert!(r.real.is_empty() && r.complex.len() == 2);
    let c = [-6.0, 1.0, -5.0, 1.0, 1.0];
    for s in [&QuarticOdm as &dyn Solver, &QuarticFerrari, &CompanionEigen, &Aberth] {
        let r = s.solve(&c).unwrap();
        assert_eq!(r.real.len(), 2, "{}: {r:?}", s.name());
        assert_eq!(r.complex.len(), 2, "{}: {r:?}", s.name());
        assert!(r.complex.iter().all(|(re, im)| re.abs() < 1e-9 && (im.abs() - 1.0).abs() < 1e-9), "{}: {r:?}", s.name());
    }
}

#[test]
fn input_validation() {
    assert_eq!(QuadraticNaive.solve(&[0.0, 0.0, 0.0]), Err(SolveError::Zero));
    assert!(matches!(QuadraticNaive.solve(&[1.0, f64::NAN, 1.0]), Err(SolveError::NonFinite { index: 1, .. })));
    // A zero leading coefficient drops the degree: 2t − 4 is linear, which the quadratic refuses.
    assert!(matches!(QuadraticNaive.solve(&[-4.0, 2.0, 0.0]), Err(SolveError::Degree { degree: 1, .. })));
    assert_eq!(registry().len(), if faults::injected() { 16 } else { 14 });
    let names: Vec<&str> = registry().iter().map(|s| s.name()).collect();
    let mut sorted = names.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(sorted.len(), names.len(), "names are unique");
    // The names are an interface (case files, the CLI, the report): pinned.
    assert_eq!(
        &names[..14],
        [
            "quadratic-naive",
            "quadratic-stable",
            "cubic-cardano",
            "cubic-blinn",
            "quartic-ferrari",
            "quartic-odm",
            "quartic-fast",
            "roots-crate",
            "roots-sturm",
            "companion-eigen",
            "sturm-bisect",
            "aberth",
            "interval",
            "interval-fast"
        ]
    );
    // And so is what each accepts, with its text for messages.
    let degrees: Vec<String> = registry().iter().take(14).map(|s| s.supported()).collect();
    assert_eq!(
        degrees,
        [
            "degree 2",
            "degree 2",
            "degree 3",
            "degree 3",
            "degree 4",
            "degree 4",
            "degree 4",
            "degrees 1 to 4",
            "any degree ≥ 1",
            "any degree ≥ 1",
            "any degree ≥ 1",
            "any degree ≥ 1",
            "degrees 1 to 10",
            "degrees 1 to 10"
        ]
    );
    assert!(by_name("quartic-odm").is_some() && by_name("nope").is_none());
}

#[test]
fn stable_quadratic_beats_naive_on_cancellation() {
    // t² − 1e8 t + 1: small root ≈ 1e-8.
    let c = [1.0, -1e8, 1.0];
    let small = 1e-8 + 1e-24;
    let n = QuadraticNaive.solve(&c).unwrap().real[0];
    let s = QuadraticStable.solve(&c).unwrap().real[0];
    assert!(((s - small) / small).abs() < 1e-15, "{s}");
    assert!(((n - small) / small).abs() > 1e-9, "naive happened to be accurate: {n}");
}

#[test]
fn roots_sturm_misses_the_largest_root() {
    // A recorded defect of the peer: if this starts passing 4 roots, the peer was fixed.
    let c = from_roots(&[-1.7, -0.3, 0.4, 2.5]);
    let r = RootsSturm.solve(&c).unwrap();
    assert_eq!(r.real.len(), 3, "roots-sturm's behaviour changed: {r:?}");
    assert!(r.real.iter().all(|x| (x - 2.5).abs() > 0.1));
    // It does find all roots of the quadratic and cubic cases.
    assert_eq!(RootsSturm.solve(&from_roots(&[-1.5, 2.0])).unwrap().real.len(), 2);
}

#[test]
fn scaling_keeps_the_smallest_coefficient_normal_when_they_span_far() {
    // Roots 1e44, -1e-38, 1e-74, 1e-73 (wide-range): σ ≈ 1e44 puts the scaled roots at or below
    // 1 and, with the largest coefficient normalised to 1, c₀ ≈ 1e-317: subnormal. Centred
    // exponents keep every coefficient normal, and every coefficient is still the exact
    // power-of-two multiple of the original.
    let k = crate::numeric::poly::from_roots(&[-1e44, -1e-38, 1e-74, 1e-73]);
    let (s, e) = super::scale_for_solving(&k);
    let s = s.expect("scaled");
    assert!(s.iter().filter(|c| **c != 0.0).all(|c| c.abs() >= f64::MIN_POSITIVE), "{s:?}");
    assert!(s.iter().all(|c| c.abs() < 2f64.powi(1000)), "{s:?}");
    let mu = (s[4] / k[4]).log2().round() as i32 - 4 * e;
    for i in 0..=4 {
        assert_eq!(s[i], crate::numeric::pow2(k[i], i as i32 * e + mu), "coefficient {i}");
    }
    // Coefficients spanning less than 2^960 keep the old rule: the largest about 1.
    let (s, _) = super::scale_for_solving(&crate::numeric::poly::from_roots(&[1e30, 1e20, 1e10]));
    let top = s.unwrap().iter().fold(0.0f64, |m, c| m.max(c.abs()));
    assert!((0.5..=2.0).contains(&top), "{top}");
}

#[test]
fn plain_polynomials_need_no_scaling() {
    // `plain` lets solve skip trim and scale_for_solving: wherever it holds, neither may
    // change anything. Random degrees 1–10, exponents in [−18, 18] (some outside the plain
    // range, to exercise both answers; and down to 2^-1030, subnormal), random signs and
    // zeros, and the range's edges.
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let top = 2f64.powi(32) * (1.0 - f64::EPSILON / 2.0);
    let mut cases: Vec<Vec<f64>> = vec![
        vec![1.0, top],
        vec![top, 0.0, 0.0, 2f64.powi(-31)],
        vec![-top, 2f64.powi(-930), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -2f64.powi(-31)],
    ];
    for _ in 0..50_000 {
        let n = rng.gen_range(1..=10);
        cases.push(
            (0..=n)
                .map(|_| match rng.gen_range(0..6) {
                    0 => 0.0,
                    1 => rng.gen_range(1.0..2.0) * 2f64.powi(rng.gen_range(-1030..=18)),
                    2 => rng.gen_range(1.0..2.0) * 2f64.powi(rng.gen_range(-100..=100)),
                    _ => rng.gen_range(1.0..2.0) * 2f64.powi(rng.gen_range(-18..=18)) * if rng.gen() { 1.0 } else { -1.0 },
                })
                .collect(),
        );
    }
    let mut plain_seen = 0;
    for c in &cases {
        if super::plain(c) {
            plain_seen += 1;
            assert_eq!(super::scale_for_solving(c), (None, 0), "{c:?}");
            assert_eq!(super::trim(c).unwrap(), c.as_slice(), "{c:?}");
        }
    }
    assert!(plain_seen > 1000 && plain_seen < cases.len(), "{plain_seen}");
    assert!(!super::plain(&[1.0, 2f64.powi(33)]) && !super::plain(&[1.0, 0.0]) && !super::plain(&[f64::NAN, 1.0]) && !super::plain(&[2.0]));
    // A tiny coefficient beside ones in range (the shifted torus quartic's t³ term), and
    // the edges of the leading exponent's range.
    assert!(super::plain(&[0.5, 3.0, 2.0, 1e-17, 1.0]) && !super::plain(&[1e-300, 1.0]));
    assert!(super::plain(&[2f64.powi(33), 2f64.powi(33)]) && !super::plain(&[2f64.powi(34), 2f64.powi(34)]));
    assert!(super::plain(&[2f64.powi(-64), 2f64.powi(-64)]) && !super::plain(&[2f64.powi(-65), 2f64.powi(-65)]));
}

#[test]
fn companion_eigen_converges_when_the_roots_have_equal_modulus() {
    // Reliability III: nalgebra's shifts cycled on these (no exceptional shifts).
    use super::companion::CompanionEigen;
    let monic = |pairs: &[(usize, f64)], n: usize| {
        let mut c = vec![0.0; n + 1];
        c[n] = 1.0;
        for &(k, v) in pairs {
            c[k] = v;
        }
        c
    };
    // (coefficients lowest first, the roots' modulus, the accuracy their multiplicity allows)
    let cases: [(Vec<f64>, f64, f64); 5] = [
        (monic(&[(0, 1.0), (2, 1.0)], 4), 1.0, 1e-12),
        (monic(&[(0, 1.0), (2, 2.0)], 4), 1.0, 1e-6),
        (monic(&[(0, 0.5)], 6), 0.5f64.powf(1.0 / 6.0), 1e-12),
        (monic(&[(0, -1.0)], 20), 1.0, 1e-12),
        (monic(&[(0, 1.0), (4, 1.0)], 8), 1.0, 1e-12),
    ];
    for (c, modulus, tol) in cases {
        let r = CompanionEigen.solve(&c).unwrap_or_else(|e| panic!("{c:?}: {e}"));
        let n = c.len() - 1;
        assert_eq!(r.real.len() + r.complex.len(), n, "{c:?}: {r:?}");
        for z in r.real.iter().map(|&x| (x, 0.0)).chain(r.complex.iter().copied()) {
            assert!((z.0.hypot(z.1) - modulus).abs() <= tol, "{c:?}: root {z:?} off the circle of radius {modulus}");
        }
    }
}

#[test]
fn cubics_with_a_subnormal_leading_coefficient_and_representable_roots_are_solved() {
    // Reliability III: cubic-cardano gave −∞ on a cubic whose leading coefficient is
    // subnormal and whose roots are representable; cubic-blinn gave no root at all when one
    // root is exactly 0 (d = 0, a ray that starts on the surface).
    use super::cubic::{CubicBlinn, CubicCardano};
    let mut tried = 0;
    for a in [5e-324f64, 1e-320, 3e-315, 1e-310, 2e-308, 1.0] {
        for r1 in [0.0f64, 1e-10, 1.0, 3.0, 1e50, 1e100] {
            for r2 in [-2.0f64, 1e-5, 1e20, -1e101] {
                for r3 in [0.5f64, -7.0, 1e3] {
                    let c = [-a * r1 * r2 * r3, a * (r1 * r2 + r1 * r3 + r2 * r3), -a * (r1 + r2 + r3), a];
                    if c.iter().any(|x| !x.is_finite()) || c[0] == 0.0 && r1 != 0.0 {
                        continue;
                    }
                    tried += 1;
                    for s in [&CubicCardano as &dyn Solver, &CubicBlinn] {
                        let r = s.solve(&c).unwrap_or_else(|e| panic!("{}: {c:?} (roots {r1}, {r2}, {r3}): {e}", s.name()));
                        assert!(!r.real.is_empty(), "{}: {c:?}: a cubic has a real root", s.name());
                    }
                }
            }
        }
    }
    assert!(tried > 300, "{tried}");
    let r = CubicBlinn.solve(&[0.0, 0.0, -1.0, 1.0]).unwrap();
    assert_eq!(r.real, vec![0.0, 0.0, 1.0]);
}
